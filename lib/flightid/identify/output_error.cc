#include "flightid/identify/output_error.h"

#include <chrono>
#include <cmath>
#include <string>

#include "flightid/core/error.h"
#include "flightid/identify/information.h"
#include "flightid/identify/internal/multiple_shooting.h"
#include "flightid/identify/internal/output_error_core.h"

namespace flightid {

bool OutputErrorOptions::IsValid(std::string* why) const {
  auto fail = [why](const std::string& s) {
    if (why) *why = s;
    return false;
  };
  if (!RelaxationOptions::IsValid(why)) return false;
  if (robust_loss != RobustLoss::kNone && !estimate_noise) {
    return fail(
        "a robust loss reweights between noise relaxations: it needs the noise "
        "covariance estimated (fit: noise: estimate)");
  }
  if (robust_scale < 0) return fail("robust_scale must be positive");
  if (!(restart_interval_s >= 0) || !std::isfinite(restart_interval_s))
    return fail("restart_interval_s must be positive (0: no restarts)");
  return true;
}

OutputErrorOptions OutputErrorOptions::From(const FitOptions& f,
                                            const Experiment& e) {
  OutputErrorOptions o;
  o.SetFrom(f, e);
  o.robust_loss = f.robust_loss;
  o.robust_scale = f.robust_scale;
  o.multiple_shooting = f.multiple_shooting;
  o.shooting_interval_s = f.shooting_interval_s;
  return o;
}

namespace internal {

FitSummary EstimateOutputErrorCore(const Experiment& e,
                                   const ParameterSet& start,
                                   const OutputErrorOptions& options,
                                   const Continuity& continuity,
                                   bool uncertainty) {
  const auto started = std::chrono::steady_clock::now();
  std::string why;
  if (!options.IsValid(&why)) throw InputError("output-error options: " + why);
  // The callers have simulated the start (StartDivergence) to choose the
  // path: a second simulation here would be the same.
  OutputErrorProblem problem(e, start, options, continuity);
  const RelaxationResult relaxation =
      IterateThetaAndNoise(&problem, options, !continuity.pairs.empty());
  // The FFTs of the colored-residual correction and the fit metrics share
  // their plans.
  const FftPlanScope fft_plans;
  const std::vector<Eigen::MatrixXd> residuals = problem.Residuals();
  Uncertainty information;
  if (uncertainty)
    information = EstimateUncertainty(&problem, residuals, options);
  FitSummary summary =
      SummarizeOutputError(problem, relaxation, residuals,
                           uncertainty ? &information : nullptr, options);
  summary.wall_time_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - started)
          .count();
  return summary;
}

}  // namespace internal

namespace {

using internal::EstimateOutputErrorCore;
using internal::MultipleShootingFit;

// A multiple-shooting fit without uncertainty is a start for plain output
// error: only its estimates are used (FitSummary::MovedTo, WithUncertainty).
// Its time histories and fit metrics over every piece go before the plain fit
// runs.
void KeepEstimatesOnly(FitSummary* s) {
  FitSummary slim;
  slim.estimates = std::move(s->estimates);
  slim.termination = s->termination;
  slim.message = std::move(s->message);
  slim.solver_iterations = s->solver_iterations;
  *s = std::move(slim);
}

// The multiple-shooting fit as the result: again from its own estimates,
// now with the information matrix, which the first fit left out.
FitSummary WithUncertainty(const Experiment& e,
                           const ParameterSet& start,
                           const OutputErrorOptions& options,
                           const FitSummary& ms) {
  return MultipleShootingFit(e, ms.MovedTo(start), options, true, &ms);
}

// The choice between plain output error and multiple shooting
// (OutputErrorOptions::multiple_shooting), decided by the simulation from the
// start values and by the usability of the plain solution.
FitSummary ChooseAndEstimate(const Experiment& e,
                             const ParameterSet& start,
                             const OutputErrorOptions& options,
                             OutputErrorPath* path) {
  using Mode = MultipleShootingMode;
  std::string why;
  if (!options.IsValid(&why)) throw InputError("output-error options: " + why);
  *path = OutputErrorPath::kPlain;
  if (options.multiple_shooting == Mode::kAlways) {
    *path = OutputErrorPath::kMultipleShooting;
    return MultipleShootingFit(e, start, options, true, nullptr);
  }
  const std::optional<std::string> diverged =
      internal::StartDivergence(e, start, options.interpolation);
  if (!diverged) {
    FitSummary plain = EstimateOutputErrorCore(e, start, options, {});
    if (plain.IsSolutionUsable() || options.multiple_shooting == Mode::kNever)
      return plain;
    // An unusable solution (not converged, or not identifiable): the classic
    // failure of plain output error on an unstable aircraft. Try multiple
    // shooting, then plain output error from its estimates; keep what is
    // usable.
    why = "plain output error gave no usable solution (" + plain.message + ")";
    FitSummary ms = MultipleShootingFit(e, start, options, false, nullptr);
    if (!ms.converged()) return plain;
    KeepEstimatesOnly(&ms);
    const ParameterSet retry = ms.MovedTo(start);
    if (!internal::StartDivergence(e, retry, options.interpolation)) {
      FitSummary again = EstimateOutputErrorCore(e, retry, options, {});
      if (again.IsSolutionUsable()) {
        again.warnings.insert(again.warnings.begin(),
                              "switched to multiple shooting, then back to "
                              "plain output error from its estimates: " +
                                  why);
        *path = OutputErrorPath::kPlainFromMultipleShooting;
        return again;
      }
    }
    ms = WithUncertainty(e, start, options, ms);
    if (!ms.IsSolutionUsable()) return plain;
    *path = OutputErrorPath::kMultipleShooting;
    ms.warnings.insert(
        ms.warnings.begin(),
        "switched to multiple shooting (" + why +
            "); the values and sigmas are those of the multiple-shooting fit");
    return ms;
  }
  // The start values already diverge.
  if (options.multiple_shooting == Mode::kNever)
    throw NumericalError(*diverged);
  FitSummary ms = MultipleShootingFit(e, start, options, false, nullptr);
  if (ms.termination == FitTermination::kFailure && ms.estimates.empty()) {
    throw NumericalError(*diverged +
                         "; multiple shooting from these start values "
                         "diverges too");
  }
  // Plain output error again, from the multiple-shooting estimates.
  KeepEstimatesOnly(&ms);
  const ParameterSet retry = ms.MovedTo(start);
  why = *diverged;
  if (!internal::StartDivergence(e, retry, options.interpolation)) {
    FitSummary s = EstimateOutputErrorCore(e, retry, options, {});
    s.warnings.insert(s.warnings.begin(),
                      "switched to multiple shooting, then back to plain "
                      "output error from its estimates: " +
                          why);
    s.solver_iterations += ms.solver_iterations;
    *path = OutputErrorPath::kPlainFromMultipleShooting;
    return s;
  }
  const int iterations = ms.solver_iterations;
  ms = WithUncertainty(e, start, options, ms);
  if (ms.estimates.empty()) throw NumericalError(why + "; " + ms.message);
  ms.solver_iterations += iterations;
  *path = OutputErrorPath::kMultipleShooting;
  ms.warnings.insert(ms.warnings.begin(),
                     "switched to multiple shooting, and plain output "
                     "error still diverges from its estimates "
                     "(an unstable aircraft over this record): the values "
                     "and sigmas are those of the "
                     "multiple-shooting fit. " +
                         why);
  return ms;
}

}  // namespace

// The wall time of the fit is that of the whole path: the multiple-shooting
// stages and every plain pass, not only the pass whose estimates are kept.
FitSummary EstimateOutputError(const Experiment& e,
                               const ParameterSet& start,
                               const OutputErrorOptions& options,
                               OutputErrorPath* path) {
  const auto started = std::chrono::steady_clock::now();
  OutputErrorPath taken = OutputErrorPath::kPlain;
  FitSummary s = ChooseAndEstimate(e, start, options, &taken);
  if (path) *path = taken;
  s.wall_time_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - started)
          .count();
  return s;
}

FitSummary EstimateOutputError(const Experiment& e,
                               const OutputErrorOptions& options) {
  return EstimateOutputError(e, e.parameters, options);
}

}  // namespace flightid
