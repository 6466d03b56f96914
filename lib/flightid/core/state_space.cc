#include "flightid/core/state_space.h"

#include <Eigen/LU>

#include "flightid/core/error.h"

namespace flightid {

int FindSignal(const std::vector<Signal>& signals, const std::string& name) {
  for (size_t i = 0; i < signals.size(); ++i) {
    if (signals[i].name == name) return static_cast<int>(i);
  }
  return -1;
}

bool StateSpaceModel::IsConsistent(std::string* why) const {
  auto fail = [why](const std::string& s) {
    if (why) *why = s;
    return false;
  };
  const Eigen::Index n = A.rows();
  if (A.cols() != n) return fail("A is not square");
  if (B.rows() != n)
    return fail("B has " + std::to_string(B.rows()) + " rows, A has " +
                std::to_string(n));
  if (C.cols() != n) return fail("C has the wrong number of columns");
  if (D.rows() != C.rows() || D.cols() != B.cols())
    return fail("D has the wrong size");
  if (static_cast<Eigen::Index>(states.size()) != n)
    return fail("state names do not match A");
  if (static_cast<Eigen::Index>(inputs.size()) != B.cols())
    return fail("input names do not match B");
  if (static_cast<Eigen::Index>(outputs.size()) != C.rows())
    return fail("output names do not match C");
  return true;
}

StateSpaceModel DescriptorModel::Reduce() const {
  const Eigen::FullPivLU<Eigen::MatrixXd> lu(E);
  if (!lu.isInvertible()) {
    throw NumericalError("descriptor matrix E of the " + description +
                         " model is singular (check V - Zadot, Ix, Iz)");
  }
  StateSpaceModel model;
  model.description = description;
  model.A = lu.solve(A);
  model.B = lu.solve(B);
  const Eigen::Index n = A.rows();
  model.C = Eigen::MatrixXd::Identity(n, n);
  model.D = Eigen::MatrixXd::Zero(n, B.cols());
  model.states = states;
  model.inputs = inputs;
  model.outputs = states;
  return model;
}

StateSpaceModel TransformStates(const StateSpaceModel& model,
                                const Eigen::MatrixXd& T,
                                const std::vector<Signal>& new_states,
                                const std::string& description) {
  const Eigen::FullPivLU<Eigen::MatrixXd> lu(T);
  if (!lu.isInvertible())
    throw NumericalError("state transformation is singular");
  const Eigen::MatrixXd T_inv = lu.inverse();
  StateSpaceModel out = model;
  out.description = description;
  out.A = T * model.A * T_inv;
  out.B = T * model.B;
  out.C = model.C * T_inv;
  out.states = new_states;
  return out;
}

}  // namespace flightid
