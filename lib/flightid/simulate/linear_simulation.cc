#include "flightid/simulate/linear_simulation.h"

#include <cmath>
#include <string>
#include <unsupported/Eigen/MatrixFunctions>

#include "flightid/core/error.h"

namespace flightid {

DiscreteModel DiscretizeZeroOrderHold(const StateSpaceModel& model, double dt) {
  if (!(dt > 0.0))
    throw InputError("the time step must be positive (got " +
                     std::to_string(dt) + " s)");
  const Eigen::Index n = model.num_states(), m = model.num_inputs();
  Eigen::MatrixXd block = Eigen::MatrixXd::Zero(n + m, n + m);
  block.topLeftCorner(n, n) = model.A * dt;
  block.topRightCorner(n, m) = model.B * dt;
  const Eigen::MatrixXd e = block.exp();
  return {e.topLeftCorner(n, n), e.topRightCorner(n, m), dt};
}

LinearResponse SimulateLinear(const StateSpaceModel& model,
                              const Eigen::MatrixXd& inputs,
                              double dt,
                              const Eigen::VectorXd& x0) {
  const DiscreteModel d = DiscretizeZeroOrderHold(model, dt);
  const Eigen::Index samples = inputs.rows(), n = model.num_states();
  if (inputs.cols() != model.num_inputs()) {
    throw InputError("the input history has " + std::to_string(inputs.cols()) +
                     " columns, the model has " +
                     std::to_string(model.num_inputs()) + " inputs");
  }
  LinearResponse r;
  r.states.resize(samples, n);
  r.outputs.resize(samples, model.num_outputs());
  Eigen::VectorXd x = x0.size() == n ? x0 : Eigen::VectorXd::Zero(n);
  for (Eigen::Index k = 0; k < samples; ++k) {
    r.time.push_back(static_cast<double>(k) * dt);
    r.states.row(k) = x.transpose();
    r.outputs.row(k) =
        (model.C * x + model.D * inputs.row(k).transpose()).transpose();
    x = d.Phi * x + d.Gamma * inputs.row(k).transpose();
    if (!x.allFinite()) {
      throw NumericalError(
          "linear simulation diverged (non-finite state) at t = " +
          std::to_string(static_cast<double>(k + 1) * dt) + " s");
    }
  }
  return r;
}

namespace {
Eigen::Index Samples(double duration, double dt) {
  if (!(duration > 0.0 && dt > 0.0))
    throw InputError("duration and time step must be positive");
  return static_cast<Eigen::Index>(std::floor(duration / dt + 0.5)) + 1;
}
void CheckInput(const StateSpaceModel& model, int input) {
  if (input < 0 || input >= model.num_inputs()) {
    throw InputError("input index " + std::to_string(input) +
                     " is out of range (the model has " +
                     std::to_string(model.num_inputs()) + " inputs)");
  }
}
}  // namespace

LinearResponse StepResponse(const StateSpaceModel& model,
                            int input,
                            double duration,
                            double dt) {
  CheckInput(model, input);
  Eigen::MatrixXd u =
      Eigen::MatrixXd::Zero(Samples(duration, dt), model.num_inputs());
  u.col(input).setOnes();
  return SimulateLinear(model, u, dt);
}

LinearResponse ImpulseResponse(const StateSpaceModel& model,
                               int input,
                               double duration,
                               double dt) {
  CheckInput(model, input);
  const Eigen::MatrixXd u =
      Eigen::MatrixXd::Zero(Samples(duration, dt), model.num_inputs());
  StateSpaceModel free = model;
  return SimulateLinear(free, u, dt, model.B.col(input));
}

}  // namespace flightid
