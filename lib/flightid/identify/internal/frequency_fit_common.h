// Internal to the identify layer: what the batch frequency-domain estimators
// (flightid/identify/frequency_estimators.h; equation error in
// frequency_domain_equation_error.cc, output error in
// frequency_domain_output_error.cc) share: the maneuvers' record lengths and
// row scale, their analysis frequencies with the experiment's file in
// messages, the free parameters, and the summary's handling of parameters a
// frequency-domain method does not estimate at nonzero frequency.
#pragma once

#include <Eigen/Core>
#include <chrono>
#include <string>
#include <vector>

#include "flightid/core/fit_summary.h"
#include "flightid/core/model_definition.h"
#include "flightid/core/parameter_set.h"
#include "flightid/identify/experiment.h"
#include "flightid/identify/frequency_estimators.h"

namespace flightid::internal {

// T = (N - 1) dt of a maneuver (s).
double Duration(const Segment& segment);
// The row scale 1/sqrt(dt T): white noise of variance r per sample has
// E|X|^2 = dt^2 r (N - 3/2) ~ dt T r under the trapezoidal rule.
double RowScale(const Segment& segment);
// "0.05 to 1.5 Hz at each maneuver's resolution 1/T".
std::string BandText(const FrequencyEstimatorOptions& options);
// AnalysisFrequencies with the experiment file and its fit: line in the
// message.
Eigen::VectorXd FrequenciesOf(const Experiment& experiment,
                              const Segment& segment,
                              const FrequencyEstimatorOptions& options);
std::vector<int> FreeModelParameters(const ParameterSet& parameters, int count);
// The names of free[positions], "Z0, M0".
std::string Names(const ModelDefinition& definition,
                  const std::vector<int>& free,
                  const std::vector<int>& positions);
// The warnings of the correlations and identifiability of the free estimates.
void WarnAboutEstimates(const FrequencyEstimatorOptions& options,
                        FitSummary* summary);
// Free parameters not estimated by a frequency-domain method: fixed at their
// start values in the summary, with a warning that says `why`.
void KeepAtStart(const ModelDefinition& definition,
                 const std::vector<int>& free,
                 const std::vector<int>& positions,
                 const std::string& why,
                 FitSummary* summary);
// Zero-frequency parameters estimated from the w = 0 rows with the others at
// their estimates, appended to the covariance with their propagated
// (cross-)covariance, with a log line that says how they were estimated.
void EstimateAtZeroFrequency(const ModelDefinition& definition,
                             const std::vector<int>& free,
                             const std::vector<int>& positions,
                             const Eigen::VectorXd& theta,
                             const Eigen::MatrixXd& covariance,
                             const Eigen::MatrixXd& cross,
                             FitSummary* summary);

inline constexpr const char* kZeroFrequency =
    "act at zero frequency only (a constant term: its transform vanishes at "
    "multiples of 1/T)";

// The start of both estimators: the options checked (InputError naming the
// experiment file), the model values and the free model parameters.
struct FrequencyFitStart {
  std::chrono::steady_clock::time_point started;  // for the wall time
  std::vector<double> values;
  std::vector<int> free;
};
FrequencyFitStart StartFrequencyFit(const Experiment& experiment,
                                    const ParameterSet& start,
                                    const FrequencyEstimatorOptions& options);

}  // namespace flightid::internal
