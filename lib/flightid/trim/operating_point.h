// The operating point of a fitted model: where `flightid validate`, `flightid
// modes --parameters=DIR` and `flightid linearize --parameters=DIR` linearize
// a nonlinear model (a linear, affine model has the same linearization
// everywhere and is taken at zero).
//
// The trim nearest the data's mean flight condition: with z = (x, u) and z0
// the mean over the data of the states and inputs (for a fit, the identified
// model's states flown through the data, flightid/pipeline/fitted_model.h),
//   minimize |W (z - z0)|^2  subject to  f_i(z) = 0 for the dynamic states i,
// W = diag(1/s), s the data's standard deviation of each variable (at least
// 1e-6 + 1e-3 |z0|). Solved by Gauss-Newton
// on the constraint with the minimum-norm correction
//   z+ = z0 + W^-1 (J W^-1)^+ (J (z - z0) - f(z)),   J = df/dz,
// which converges quadratically once near the constraint. The dynamic states
// are those some state derivative depends on, found by removing, until none
// is left, each state no derivative of the remaining ones depends on: the
// position and heading of a 6-DOF model go (steady flight changes them), the
// speed, angles and rates stay.
#pragma once

#include <Eigen/Core>
#include <map>
#include <string>
#include <vector>

#include "flightid/models/compiled_model.h"

namespace flightid {

struct OperatingPoint {
  std::vector<double> x, u;  // SI, model order
  std::vector<double> xdot;  // at the point
  // "zero" (affine model), "trim nearest the mean flight condition",
  // "given"
  std::string description;
  double residual_norm = 0;  // |f_i| of the dynamic states, SI
  std::vector<std::string> dynamic_states;
};

// The mean flight condition to trim near, and the spread about it, per state
// and input (SI).
struct MeanFlightCondition {
  std::vector<double> state_mean, state_deviation;
  std::vector<double> input_mean, input_deviation;
};

// Zero states and inputs: where an affine (linear) model, whose
// linearization is the same everywhere, is taken.
OperatingPoint ZeroOperatingPoint(const CompiledModel& model);

// The mean flight condition of samples z = (x, u) (model order, SI) and the
// standard deviation about it (divided by the count).
class MeanFlightConditionSums {
 public:
  MeanFlightConditionSums(int states, int inputs);
  void Add(const Eigen::VectorXd& z);
  double count() const { return count_; }
  // Requires count() > 0.
  MeanFlightCondition Condition() const;

 private:
  int states_, inputs_;
  Eigen::VectorXd sum_, sum2_;
  double count_ = 0;
};

// The point of states and inputs given by name (the others 0), SI, model
// order. Throws InputError naming `source` (a flag, a file) and the closest
// name for one that is neither a state nor an input.
void NamedOperatingPoint(const CompiledModel& model,
                         const std::map<std::string, double>& values,
                         const std::string& source,
                         std::vector<double>* x,
                         std::vector<double>* u);

// Throws NumericalError when the model is not finite near the condition or
// no trim is found within 50 iterations.
OperatingPoint TrimNearMeanCondition(const CompiledModel& model,
                                     const std::vector<double>& parameters,
                                     const MeanFlightCondition& condition);

}  // namespace flightid
