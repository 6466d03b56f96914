// Checks of an output-error result against what the data say on their own:
// the guard against a fit that only looks converged (Jategaonkar 2015, ch. 9,
// "unstable aircraft"; Klein & Morelli 2006, sec. 6.6 and 9.5).
//
// Output error flies the model open loop from the measured inputs. On an
// unstable airframe flown under feedback the measured control surface already
// contains the feedback (de = K x + pilot), and the cost then has a local
// minimum on the stable side of a wall: the stable wrong model that uses the
// elevator as a surrogate for the missing feedback
// (datasets/experiments/closed-loop-unstable/README.md). Equation error
// regresses the measured state derivatives on the measured states and inputs
// and never flies the model, so the instability costs it nothing. The checks
// here compare the two and read the data and the residuals:
//
//   stability   the modes of both linearizations, each classed by
//               Re(lambda) T over the longest segment T: unstable above
//               +kModeGrowth = 1 (growth by e), stable below -1, neutral
//               between (a spiral of a 100 s time constant over a 15 s record
//               is neither). The estimators disagree when their numbers of
//               unstable modes differ.
//   estimates   |theta_OE - theta_EE| > 5 sqrt(sigma_OE,c^2 + sigma_EE^2) and
//               more than 10 % of the larger value (sigma_OE,c the
//               colored-residual standard error): equation error is biased by
//               the noise in its regressors (Klein & Morelli 2006, sec. 5.7),
//               so only a difference of both size and significance is named.
//   whiteness   colored-residual standard errors more than kColoredRatio
//               times the Cramer-Rao bounds: the residuals are far from white
//               (Morelli & Klein 1997). Measured on the bundled fits: 1.0 to
//               1.1 on the simulated NT-33A flights, 3.4 to 7.0 at the truth
//               of the closed-loop case, 3.5 on the real ATTAS data; the
//               closed-loop trap gives 15, output error on turbulence 13.
//   closed loop an input whose variance the measured states explain to
//               R^2 >= kClosedLoopR2 (least squares with a constant; the
//               states the input drives directly, such as an actuator, left
//               out), named when the estimators disagree: fed back from the
//               states, the input lets output error trade the derivatives
//               against the feedback (Klein & Morelli 2006, sec. 9.5). The
//               correlation alone does not tell feedback from response:
//               the states respond to an open-loop input too (the ATTAS
//               pilot's elevator, R^2 0.76; the closed-loop trap's, 0.60).
//   growth      a mode of the model with Re(lambda) T > kModeGrowth: its
//               response, and output error's sensitivities with it, grow as
//               e^(lambda T) over the segment.
#pragma once

#include <complex>
#include <optional>
#include <string>
#include <vector>

#include "flightid/core/fit_summary.h"
#include "flightid/core/parameter_set.h"
#include "flightid/identify/experiment.h"

namespace flightid {

// Re(lambda) T beyond which a mode counts as unstable (stable below the
// negative): growth by e over the record, beyond which output error's
// sensitivities are dominated by the mode.
inline constexpr double kModeGrowth = 1.0;
// Colored-residual sigma over the Cramer-Rao bound beyond which residuals are
// "far from white".
inline constexpr double kColoredRatio = 10.0;
// R^2 of an input on the measured states from which an input is named as a
// possible feedback when the estimators disagree.
inline constexpr double kClosedLoopR2 = 0.5;

// The eigenvalues (1/s) of the model's linearization at the first sample of
// the first segment (its initial state and first input: the trim the
// maneuver starts from), for the values `parameters`; sorted by decreasing
// real part. Empty when the model cannot be linearized there (non-finite).
std::vector<std::complex<double>> ModelEigenvalues(
    const Experiment& experiment, const ParameterSet& parameters);

// The longest segment's duration, s.
double LongestSegment(const Experiment& experiment);

// The modes with Re(lambda) T > kModeGrowth.
std::vector<std::complex<double>> UnstableModes(
    const std::vector<std::complex<double>>& eigenvalues, double duration_s);

// "+0.7321 1/s (doubles in 0.95 s)" or "-1.88 +- 1.71j 1/s (zeta 0.74,
// wn 2.54 rad/s)".
std::string DescribeMode(const std::complex<double>& lambda);

// The independent estimate and its comparison with an output-error fit.
struct CrossCheck {
  // False when equation error cannot run on the experiment (a state not
  // measured, a model not linear in its parameters): `skipped` says why.
  bool available = false;
  std::string skipped;
  // Equation error from the same start values.
  FitSummary regression;
  // Its parameter set, and the fit's.
  ParameterSet regression_parameters;
  std::vector<std::complex<double>> fit_modes, regression_modes;
  double duration_s = 0;
  // The numbers of unstable modes differ.
  bool stability_disagrees = false;
  // "Zde: output error +346.4 +- 139, equation error -14.94 +- 0.05 m/s^2
  // (2.5 sigma)" for each estimate that differs by size and significance.
  std::vector<std::string> disagreeing_estimates;
  bool disagrees() const {
    return stability_disagrees || !disagreeing_estimates.empty();
  }
  // The warning naming the modes and parameters (empty if they agree).
  std::string Warning() const;
};

// Runs equation error from `start` (a CrossCheck with available = false and
// the reason when it cannot run).
CrossCheck RunIndependentEstimate(const Experiment& experiment,
                                  const ParameterSet& start);
// The same from an equation-error fit already made from `start`.
CrossCheck CrossCheckWith(const Experiment& experiment,
                          const ParameterSet& start,
                          FitSummary regression);

// Compares `fit` with the independent estimate held in `check` (fills the
// modes and disagreements).
void CompareWithIndependentEstimate(const Experiment& experiment,
                                    const FitSummary& fit,
                                    CrossCheck* check);

// The largest colored-residual sigma over Cramer-Rao bound among the free
// identifiable estimates (1 when none was computed), and the estimate's name.
double LargestColoredRatio(const FitSummary& fit, std::string* name);

// The other checks, each a warning or nothing.
//   unstable start  the start model has an unstable mode;
//   growth          the fitted model has one (`what` = "the start model",
//                   "the identified model");
std::optional<std::string> UnstableModelWarning(const Experiment& experiment,
                                                const ParameterSet& parameters,
                                                const std::string& what);
std::optional<std::string> WhitenessWarning(const FitSummary& fit);
// One warning per input and segment that the measured states explain to
// R^2 >= kClosedLoopR2 (the pipeline asks only after a disagreement).
std::vector<std::string> ClosedLoopWarnings(const Experiment& experiment);

// N/2 ln det R summed over the segments' samples, with R the fit's: the
// output-error cost at its own noise estimate (Maine & Iliff 1986, eq. 5.3,
// without constants). Infinite when R is not positive.
double OutputErrorCost(const FitSummary& fit);

}  // namespace flightid
