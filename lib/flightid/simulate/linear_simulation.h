// Linear simulation by exact zero-order-hold discretization (Franklin, Powell &
// Workman, "Digital Control of Dynamic Systems", sec. 4.3):
//   exp([[A, B], [0, 0]] dt) = [[Phi, Gamma], [0, I]],   x_{k+1} = Phi x_k +
//   Gamma u_k.
// Step response: u = e_j for t >= 0, x(0) = 0. Impulse response: x(0+) = B e_j,
// u = 0.
#pragma once

#include <Eigen/Core>
#include <vector>

#include "flightid/core/state_space.h"

namespace flightid {

struct DiscreteModel {
  Eigen::MatrixXd Phi, Gamma;
  double dt = 0.0;
};

DiscreteModel DiscretizeZeroOrderHold(const StateSpaceModel& model, double dt);

// Sampled outputs: row k is y(t_k), t_k = k dt.
struct LinearResponse {
  std::vector<double> time;  // s
  Eigen::MatrixXd outputs;   // samples x outputs, SI
  Eigen::MatrixXd states;    // samples x states, SI
};

// inputs: samples x inputs, held constant over each step. x0: initial state
// (zeros if empty).
LinearResponse SimulateLinear(const StateSpaceModel& model,
                              const Eigen::MatrixXd& inputs,
                              double dt,
                              const Eigen::VectorXd& x0 = Eigen::VectorXd());
LinearResponse StepResponse(const StateSpaceModel& model,
                            int input,
                            double duration,
                            double dt);
LinearResponse ImpulseResponse(const StateSpaceModel& model,
                               int input,
                               double duration,
                               double dt);

}  // namespace flightid
