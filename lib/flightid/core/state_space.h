// Self-describing linear time-invariant models (STYLE.md, "self-describing
// data"): every state, input and output carries a name and an SI unit, like the
// linearizations JSBSim and Drake return.
//
//   Descriptor form      E x' = A_E x + B_E u        (E invertible)
//   State-space form       x' = A x + B u,   y = C x + D u,   A = E^-1 A_E,  B
//   = E^-1 B_E
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

namespace flightid {

struct Signal {
  std::string name;
  std::string unit;  // SI, e.g. "m/s", "rad", "rad/s", "-"
};

// Index of `name` in `signals`, or -1.
int FindSignal(const std::vector<Signal>& signals, const std::string& name);

struct StateSpaceModel {
  std::string description;  // e.g. "longitudinal, stability axes"
  Eigen::MatrixXd A, B, C, D;
  std::vector<Signal> states, inputs, outputs;

  int num_states() const { return static_cast<int>(A.rows()); }
  int num_inputs() const { return static_cast<int>(B.cols()); }
  int num_outputs() const { return static_cast<int>(C.rows()); }
  // Dimensions and name counts agree.
  bool IsConsistent(std::string* why) const;
};

struct DescriptorModel {
  std::string description;
  Eigen::MatrixXd E, A, B;
  std::vector<Signal> states, inputs;

  // A = E^-1 A_E, B = E^-1 B_E, with C = I (the states as outputs) and D = 0.
  // Throws NumericalError when E is singular.
  StateSpaceModel Reduce() const;
};

// The similarity transform x_new = T x_old: A' = T A T^-1, B' = T B, C' = C
// T^-1. Eigenvalues are unchanged; eigenvectors map as v' = T v.
StateSpaceModel TransformStates(const StateSpaceModel& model,
                                const Eigen::MatrixXd& T,
                                const std::vector<Signal>& new_states,
                                const std::string& description);

}  // namespace flightid
