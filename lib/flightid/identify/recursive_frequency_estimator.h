// clang-format off
// Real-time frequency-domain equation error of a model file (Morelli, "Real-
// time parameter estimation in the frequency domain", J. Guidance, Control,
// and Dynamics 23(5), 2000; Klein & Morelli, AIAA 2006, ch. 7): the estimator
// of flightid/identify/frequency_estimators.h (method
// frequency_equation_error) updated sample by sample.
//
// At sample k of a maneuver the regressors phi_ij(x_k, u_k) and c_i come from
// the compiled model by autodiff (linearity in theta checked at the sample),
// and the transforms of the channels [x | c | phi] at the fixed analysis
// frequencies are advanced by one rotation each
// (flightid/frequency/recursive_fourier.h):
//   X_k(w) = X_{k-1}(w) + dt x_k e^{-j w k dt}.
// On demand (Solve) the trapezoidal end correction X - dt (x_0 + x_k
// e^{-j w t_k}) / 2 is applied, the rows
//   j w X_i + x_i(t_k) e^{-j w t_k} - x_i(0) - C_i = Phi_i theta
// of the maneuvers so far are stacked and solved as the batch estimator does
// (two passes weighted by each equation's residual variance). At the end of a
// maneuver the estimates are those of the batch estimator on the same
// frequencies and rule, to rounding. The zero-frequency parameters (biases)
// are not estimated here (they keep their start values): the analysis
// frequencies are multiples of 1/T only at the end of the record.
//
// Per sample the cost is one model evaluation with Jets (the regressors), one
// with doubles (the linearity check) and (2 n + structural regressors) x
// frequencies complex multiply-adds, independent of the record length
// (bench/frequency_benchmark.cc, BM_RecursiveModelUpdatePerSample).
// clang-format on
#pragma once

#include <Eigen/Core>
#include <memory>
#include <string>
#include <vector>

#include "flightid/core/parameter_set.h"
#include "flightid/frequency/fourier_transform.h"
#include "flightid/frequency/recursive_fourier.h"
#include "flightid/identify/experiment.h"
#include "flightid/identify/frequency_estimators.h"

namespace flightid {

namespace internal {
class StateRegressors;
struct RegressorLayout;
struct EquationRows;
}  // namespace internal

// The estimates after some samples.
struct RecursiveFrequencyEstimate {
  double time_s = 0;  // of the last sample, from the maneuver's first
  int maneuver = 0;   // 0-based
  // Per estimated parameter (RecursiveFrequencyEquationError::estimated()).
  Eigen::VectorXd values, standard_errors;
  Eigen::MatrixXd covariance;
  // False before there are more real equations than parameters, or while
  // the regressors are collinear (values and sigmas NaN then).
  bool usable = false;
  std::string message;
};

class RecursiveFrequencyEquationError {
 public:
  // `start`: the model parameters (values, free/fixed). Throws InputError
  // when every parameter is fixed or `rule` is kCubic (its end weights need
  // the last four samples at every solve).
  RecursiveFrequencyEquationError(std::shared_ptr<const CompiledModel> model,
                                  const ParameterSet& start,
                                  FourierRule rule = FourierRule::kTrapezoidal);
  ~RecursiveFrequencyEquationError();
  RecursiveFrequencyEquationError(const RecursiveFrequencyEquationError&) =
      delete;
  RecursiveFrequencyEquationError& operator=(
      const RecursiveFrequencyEquationError&) = delete;

  // A new maneuver sampled every `sample_period_s`, transformed at
  // `frequencies_rad_per_s` (fixed in advance: real time does not know the
  // record length). The earlier maneuvers' rows are kept.
  void StartManeuver(double sample_period_s,
                     const Eigen::VectorXd& frequencies_rad_per_s);
  // One sample of the states (model order) and inputs. The first sample of the
  // first maneuver fixes the structure of the regressors. Throws InputError
  // when the state equations are not linear in the free parameters there.
  void Update(const double* state, const double* input);
  RecursiveFrequencyEstimate Solve() const;

  // Model indices of the parameters estimated (the free ones with
  // time-varying regressors).
  const std::vector<int>& estimated() const { return estimated_; }
  Eigen::Index samples() const;

 private:
  std::vector<internal::EquationRows> CurrentRows() const;

  std::shared_ptr<const CompiledModel> model_;
  ParameterSet start_;
  FourierRule rule_;
  std::vector<int> free_, estimated_;
  std::unique_ptr<internal::StateRegressors> regressors_;
  std::unique_ptr<internal::RegressorLayout> layout_;
  std::vector<internal::EquationRows> done_;  // earlier maneuvers
  std::unique_ptr<RecursiveFourierTransform> transform_;
  double dt_ = 0;
  Eigen::VectorXd frequencies_;  // of the current maneuver
  int maneuver_ = -1;
  Eigen::VectorXd first_, last_;  // channels at the first and last sample
  Eigen::MatrixXd phi_;
  Eigen::VectorXd constant_;
};

// The maneuvers of an experiment replayed sample by sample (in order, each at
// the analysis frequencies of the batch estimator), with the estimate every
// `interval_s` of each maneuver and at its last sample, and the wall time per
// update. Throws as EstimateFrequencyDomainEquationError.
struct RecursiveFrequencyHistory {
  std::vector<std::string> names, units;  // of the estimated parameters
  std::vector<int> parameters;            // their model indices
  std::vector<std::string> segments;      // name of each maneuver
  std::vector<RecursiveFrequencyEstimate> estimates;
  double update_seconds_per_sample = 0;  // Update only, wall clock
  std::vector<std::string> notes;        // e.g. reconstructed states
};
RecursiveFrequencyHistory ReplayRecursiveFrequencyEquationError(
    const Experiment& experiment,
    const ParameterSet& start,
    const FrequencyEstimatorOptions& options,
    double interval_s);

}  // namespace flightid
