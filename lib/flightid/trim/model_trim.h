// Trim of a model file (or native model) by nonlinear least squares (Ceres,
// exact Jacobians by ceres::Jet): find the free states and inputs such that the
// chosen state derivatives vanish and the held outputs take their values,
//   minimize sum_i xdot_i(x, u)^2 + sum_j (y_j(x, u) - target_j)^2
// over the free entries of (x, u), the others fixed at their given values
// (Stevens, Lewis & Johnson 2016, sec. 3.6). A square system (as many free
// entries as conditions) is a trim proper; its residual is zero at a solution.
//
// Example, the level-flight trim of
// datasets/models/longitudinal_point_mass.yaml at V = 104.67 m/s: fix V, theta
// and q, free alpha, de, FE, zero V_dot, alpha_dot, q_dot.
#pragma once

#include <map>
#include <string>
#include <vector>

#include "flightid/models/compiled_model.h"

namespace flightid {

struct TrimSpec {
  std::map<std::string, double> given;  // state or input name -> value (SI):
                                        // fixed, or the start of a free one
  std::vector<std::string> free;        // states and inputs solved for
  std::vector<std::string> zero;        // state derivatives "<state>_dot"
  std::map<std::string, double> hold;   // output name -> value (SI)
};

struct TrimResult {
  std::vector<double> x, u;     // SI, model order
  std::vector<double> xdot, y;  // at the solution
  double residual_norm = 0;     // of the conditions, SI
  bool converged = false;
  int iterations = 0;
};

// Throws InputError for an unknown name (with the closest known one), a
// name both free and not a state or input, or no condition at all.
TrimResult TrimModel(const CompiledModel& model,
                     const std::vector<double>& parameters,
                     const TrimSpec& spec);

}  // namespace flightid
