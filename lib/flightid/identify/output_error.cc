#include "flightid/identify/output_error.h"

#include <chrono>
#include <cmath>
#include <string>

#include "flightid/core/error.h"
#include "flightid/identify/information.h"
#include "flightid/identify/internal/multiple_shooting.h"
#include "flightid/identify/internal/output_error_core.h"

namespace flightid {

OutputErrorOptions::OutputErrorOptions() {
  solver.minimizer_type = ceres::TRUST_REGION;
  solver.trust_region_strategy_type = ceres::LEVENBERG_MARQUARDT;
  // Gauss-Newton on the normal equations (the information matrix J^T W J), as
  // in the classic output-error programs (Maine & Iliff 1986; SIDPAC oe.m);
  // Ceres' Jacobi column scaling keeps them well conditioned.
  solver.linear_solver_type = ceres::DENSE_NORMAL_CHOLESKY;
  solver.max_num_iterations = 100;
  solver.function_tolerance = 1e-12;
  solver.gradient_tolerance = 1e-14;
  solver.parameter_tolerance = 1e-12;
  solver.num_threads = 1;
  solver.logging_type = ceres::SILENT;
}

bool OutputErrorOptions::IsValid(std::string* why) const {
  auto fail = [why](const std::string& s) {
    if (why) *why = s;
    return false;
  };
  if (max_relaxations < 1) return fail("max_relaxations must be at least 1");
  if (robust_loss != RobustLoss::kNone && !estimate_noise) {
    return fail(
        "a robust loss reweights between noise relaxations: it needs the noise "
        "covariance estimated (fit: noise: estimate)");
  }
  if (robust_scale < 0) return fail("robust_scale must be positive");
  if (!(convergence > 0 && convergence < 1))
    return fail("convergence must be in (0, 1)");
  if (!(restart_interval_s >= 0) || !std::isfinite(restart_interval_s))
    return fail("restart_interval_s must be positive (0: no restarts)");
  if (!estimate_noise &&
      (noise_variance.size() == 0 || !(noise_variance.array() > 0).all())) {
    return fail(
        "a fixed noise covariance needs a positive variance for every fitted "
        "output");
  }
  std::string solver_why;
  if (!solver.IsValid(&solver_why))
    return fail("solver options: " + solver_why);
  return true;
}

OutputErrorOptions OutputErrorOptions::From(const FitOptions& f,
                                            const Experiment& e) {
  OutputErrorOptions o;
  o.solver.max_num_iterations = f.max_iterations;
  o.convergence = f.convergence;
  o.interpolation = f.interpolation;
  o.estimate_noise = f.estimate_noise;
  o.robust_loss = f.robust_loss;
  o.robust_scale = f.robust_scale;
  o.multiple_shooting = f.multiple_shooting;
  o.shooting_interval_s = f.shooting_interval_s;
  if (!f.estimate_noise) {
    o.noise_variance.resize(static_cast<Eigen::Index>(e.fit_outputs.size()));
    for (size_t j = 0; j < e.fit_outputs.size(); ++j) {
      const std::string& name =
          e.model->definition()
              .outputs[static_cast<size_t>(e.fit_outputs[j])]
              .name;
      const auto it = f.noise_variance.find(name);
      if (it == f.noise_variance.end()) {
        throw InputError(
            e.spec.path, f.source_line, 0,
            "fit: noise: gives no variance for output '" + name + "'");
      }
      o.noise_variance[static_cast<Eigen::Index>(j)] = it->second;
    }
  }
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
  if (const auto diverged = StartDivergence(e, start, options.interpolation,
                                            continuity.pairs.empty())) {
    throw NumericalError(*diverged);
  }
  OutputErrorProblem problem(e, start, options, continuity);
  RelaxationResult relaxation;
  if (options.schedule == NoiseSchedule::kGaussNewton &&
      continuity.pairs.empty() && options.estimate_noise &&
      options.robust_loss == RobustLoss::kNone) {
    relaxation = GaussNewtonWithNoise(&problem, options);
    if (relaxation.termination != FitTermination::kConverged) {
      // Relaxation from the last iterate.
      RelaxationResult relaxed = RelaxNoise(&problem, options);
      relaxed.message += " (relaxation after " +
                         std::to_string(relaxation.solver_iterations) +
                         " Gauss-Newton iterations with R re-estimated at "
                         "each: " +
                         relaxation.message + ")";
      relaxed.solver_iterations += relaxation.solver_iterations;
      relaxed.relaxations += relaxation.relaxations;
      relaxation.history.insert(relaxation.history.end(),
                                relaxed.history.begin(), relaxed.history.end());
      relaxed.history = std::move(relaxation.history);
      relaxation = std::move(relaxed);
    }
  } else {
    relaxation = RelaxNoise(&problem, options);
  }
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

// The start values moved to a fit's estimates of the model parameters (free,
// bounds and priors as they were): plain output error again, from where
// multiple shooting ended. Only values change; the model stays as compiled.
ParameterSet StartingFrom(const ParameterSet& start, const FitSummary& fit) {
  ParameterSet moved = start;
  for (const auto& est : fit.estimates) {
    if (est.kind == ParameterKind::kModel) moved.SetValue(est.name, est.value);
  }
  return moved;
}

// A multiple-shooting fit without uncertainty is a start for plain output
// error: only its estimates are used (StartingFrom, WithUncertainty). Its time
// histories and fit metrics over every piece go before the plain fit runs.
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
  return MultipleShootingFit(e, StartingFrom(start, ms), options, true, &ms);
}

}  // namespace

// The choice between plain output error and multiple shooting
// (OutputErrorOptions::multiple_shooting), decided by the simulation from the
// start values and by the usability of the plain solution.
FitSummary EstimateOutputError(const Experiment& e,
                               const ParameterSet& start,
                               const OutputErrorOptions& options) {
  using Mode = MultipleShootingMode;
  std::string why;
  if (!options.IsValid(&why)) throw InputError("output-error options: " + why);
  if (options.multiple_shooting == Mode::kAlways)
    return MultipleShootingFit(e, start, options, true, nullptr);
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
    const ParameterSet retry = StartingFrom(start, ms);
    if (!internal::StartDivergence(e, retry, options.interpolation)) {
      FitSummary again = EstimateOutputErrorCore(e, retry, options, {});
      if (again.IsSolutionUsable()) {
        again.warnings.insert(again.warnings.begin(),
                              "switched to multiple shooting, then back to "
                              "plain output error from its estimates: " +
                                  why);
        return again;
      }
    }
    ms = WithUncertainty(e, start, options, ms);
    if (!ms.IsSolutionUsable()) return plain;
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
  const ParameterSet retry = StartingFrom(start, ms);
  why = *diverged;
  if (!internal::StartDivergence(e, retry, options.interpolation)) {
    FitSummary s = EstimateOutputErrorCore(e, retry, options, {});
    s.warnings.insert(s.warnings.begin(),
                      "switched to multiple shooting, then back to plain "
                      "output error from its estimates: " +
                          why);
    s.solver_iterations += ms.solver_iterations;
    return s;
  }
  const int iterations = ms.solver_iterations;
  ms = WithUncertainty(e, start, options, ms);
  if (ms.estimates.empty()) throw NumericalError(why + "; " + ms.message);
  ms.solver_iterations += iterations;
  ms.warnings.insert(ms.warnings.begin(),
                     "switched to multiple shooting, and plain output "
                     "error still diverges from its estimates "
                     "(an unstable aircraft over this record): the values "
                     "and sigmas are those of the "
                     "multiple-shooting fit. " +
                         why);
  return ms;
}

FitSummary EstimateOutputError(const Experiment& e,
                               const OutputErrorOptions& options) {
  return EstimateOutputError(e, e.parameters, options);
}

}  // namespace flightid
