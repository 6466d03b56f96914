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

#include <ceres/ceres.h>

#include <map>
#include <string>
#include <vector>

#include "flightid/models/compiled_model.h"

namespace flightid {

struct TrimOptions {
  // State or input name -> value (SI): fixed, or the start of a free one;
  // states and inputs not given are 0.
  std::map<std::string, double> given;
  // States and inputs solved for.
  std::vector<std::string> free;
  // State derivatives that must vanish, "<state>_dot".
  std::vector<std::string> zero;
  // Output name -> the value to hold (SI).
  std::map<std::string, double> hold;
  // The least-squares solver; the constructor sets dense QR, function and
  // gradient tolerances 1e-16, parameter tolerance 1e-14, 200 iterations.
  ceres::Solver::Options solver;
  // The aircraft is trimmed when the norm of the conditions' residuals (SI)
  // is at most this.
  double residual_tolerance = 1e-6;

  TrimOptions();
  bool IsValid(std::string* why) const;
};

enum class TrimTermination {
  kTrimmed,     // the residual norm is within residual_tolerance
  kNotTrimmed,  // the solver ended with a larger residual: no trim there
  kFailure,     // the solver failed, or the model is not finite there
};

struct TrimSummary {
  std::vector<double> x, u;     // SI, model order
  std::vector<double> xdot, y;  // at the solution
  double residual_norm = 0;     // of the conditions, SI
  int iterations = 0;
  TrimTermination termination = TrimTermination::kFailure;
  std::string message;
  bool IsSolutionUsable() const {
    return termination == TrimTermination::kTrimmed;
  }
  // Which of the model's states and inputs were solved for.
  std::vector<bool> state_solved, input_solved;
};

// Throws InputError for an unknown name (with the closest known one), invalid
// options, or no condition at all.
TrimSummary TrimModel(const CompiledModel& model,
                      const std::vector<double>& parameters,
                      const TrimOptions& options);

// The solved states, inputs and outputs, as `flightid trim` prints them.
std::string FormatTrim(const CompiledModel& model, const TrimSummary& trim);
// The operating point as a table (name,value,unit,note; values to 17
// significant digits) that `flightid linearize --at` reads; `source` goes in a
// comment line.
std::string OperatingPointTable(const CompiledModel& model,
                                const TrimSummary& trim,
                                const std::string& source);

}  // namespace flightid
