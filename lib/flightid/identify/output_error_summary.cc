// The summary of an output-error solution
// (flightid/identify/internal/output_error_core.h): estimates with their
// standard errors, R, the model outputs and fit metrics of every segment, and
// the warnings a reviewer must see (unidentifiable parameters, estimates at a
// bound, high correlations, no convergence).
#include <cmath>
#include <limits>

#include "flightid/core/format.h"
#include "flightid/identify/fit_metrics.h"
#include "flightid/identify/internal/output_error_core.h"

namespace flightid::internal {

namespace {
// The shift estimates of a summary as a parameter set (ShiftValues).
ParameterSet ShiftSet(const FitSummary& s) {
  ParameterSet set;
  for (const auto& est : s.estimates) {
    if (est.kind == ParameterKind::kShift) set.Add(est);
  }
  return set;
}
}  // namespace

bool IsAtBound(const EstimatedParameter& est) {
  const double tol = 1e-9 * std::max(1.0, std::abs(est.value));
  return (est.lower && est.value - *est.lower < tol) ||
         (est.upper && *est.upper - est.value < tol);
}

void FillUncertainty(FitSummary* summary,
                     const Uncertainty& uncertainty,
                     bool corrected) {
  summary->covariance = uncertainty.covariance;
  for (size_t a = 0; a < summary->free_indices.size(); ++a) {
    EstimatedParameter& est =
        summary->estimates[static_cast<size_t>(summary->free_indices[a])];
    const Eigen::Index i = static_cast<Eigen::Index>(a);
    est.identifiable = !uncertainty.unidentifiable[a];
    constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
    est.standard_error =
        est.identifiable ? std::sqrt(summary->covariance(i, i)) : kNaN;
    est.corrected_standard_error =
        est.identifiable && corrected
            ? std::sqrt(std::max(0.0, uncertainty.corrected(i, i)))
            : kNaN;
  }
}

void SetSignalNames(const Experiment& e, FitSummary* summary) {
  const ModelDefinition& def = e.model->definition();
  for (int j : e.fit_outputs) {
    summary->output_names.push_back(def.outputs[static_cast<size_t>(j)].name);
    summary->output_units.push_back(
        def.outputs[static_cast<size_t>(j)].DisplayUnit());
  }
  for (const auto& u : def.inputs) {
    summary->input_names.push_back(u.name);
    summary->input_units.push_back(u.DisplayUnit());
  }
}

void AddEstimateWarnings(FitSummary* summary, double correlation_warning) {
  const Eigen::MatrixXd correlation = summary->Correlation();
  const Eigen::Index p = correlation.rows();
  auto free_estimate = [&](Eigen::Index a) -> const EstimatedParameter& {
    return summary->estimates[static_cast<size_t>(
        summary->free_indices[static_cast<size_t>(a)])];
  };
  for (Eigen::Index a = 0; a < p; ++a) {
    const EstimatedParameter& est = free_estimate(a);
    const std::string label =
        est.name + (est.segment.empty() ? "" : " (" + est.segment + ")");
    if (!est.identifiable) {
      summary->warnings.push_back(
          label +
          " is not identifiable from these data (the information matrix is "
          "singular in its direction)" +
          (est.kind == ParameterKind::kNoise
               ? ": no process noise found on that state; fix it at 0 or "
                 "leave the state out of process_noise"
               : ": fix it or add excitation"));
    }
    if (est.at_bound)
      summary->warnings.push_back(
          label + " is at its bound; its standard error is not meaningful");
    for (Eigen::Index b = a + 1; b < p; ++b) {
      const EstimatedParameter& other = free_estimate(b);
      if (std::abs(correlation(a, b)) > correlation_warning) {
        summary->warnings.push_back(
            "|correlation(" + label + ", " + other.name +
            (other.segment.empty() ? "" : " (" + other.segment + ")") +
            ")| = " + FormatNumber("%.3f", std::abs(correlation(a, b))) +
            " > " + FormatNumber("%.2f", correlation_warning));
      }
    }
  }
}

void AddConvergenceWarning(FitSummary* summary) {
  if (!summary->converged())
    summary->warnings.push_back(
        "the fit did not converge: " + summary->message +
        "; the values are the best so far");
}

void SetModelOutputs(const Experiment& data,
                     const std::vector<Eigen::MatrixXd>& residuals,
                     FitSummary* summary) {
  std::vector<Eigen::MatrixXd> model_outputs;
  for (size_t s = 0; s < data.segments.size(); ++s)
    model_outputs.push_back(data.segments[s].measured - residuals[s]);
  summary->fits = ComputeFitMetrics(data, model_outputs, summary->output_names,
                                    summary->output_units);
  for (size_t s = 0; s < data.segments.size(); ++s) {
    SegmentTimeHistory history;
    history.name = data.segments[s].name;
    history.model = std::move(model_outputs[s]);
    summary->segments.push_back(std::move(history));
  }
}

FitSummary SummaryOfRelaxation(FitMethod method,
                               const RelaxationResult& relaxation) {
  FitSummary summary;
  summary.method = method;
  summary.termination = relaxation.termination;
  summary.message = relaxation.message;
  summary.relaxations = relaxation.relaxations;
  summary.solver_iterations = relaxation.solver_iterations;
  summary.history = relaxation.history;
  summary.noise_variance = relaxation.noise_variance;
  return summary;
}

FitSummary SummarizeOutputError(const OutputErrorProblem& problem,
                                const RelaxationResult& relaxation,
                                const std::vector<Eigen::MatrixXd>& residuals,
                                const Uncertainty* uncertainty,
                                const OutputErrorOptions& options) {
  const Experiment& e = problem.experiment();
  const ParameterLayout& layout = problem.layout();
  FitSummary summary = SummaryOfRelaxation(FitMethod::kOutputError, relaxation);
  summary.robust_loss = options.robust_loss;
  summary.downweighted_fraction = relaxation.downweighted_fraction;
  SetSignalNames(e, &summary);

  // Estimates: every model parameter, then the per-segment unknowns.
  summary.estimates = layout.Estimates(problem.shared().data(), problem.local(),
                                       &summary.free_indices);
  for (int i : layout.shared()) {
    EstimatedParameter& est = summary.estimates[static_cast<size_t>(i)];
    est.at_bound = IsAtBound(est);
  }
  for (auto& est : summary.estimates) {
    if (est.kind != ParameterKind::kShift) continue;
    est.at_bound = IsAtBound(est);
  }
  if (uncertainty)
    FillUncertainty(&summary, *uncertainty, options.colored_residual_lags > 0);
  // The model outputs and the fit quality per output and segment, against
  // the data as the fit used them: inputs shifted where a shift is
  // estimated, outputs as recorded (a shifted output's model is the
  // simulation at t + s).
  const Experiment shifted =
      e.shifts.empty() ? Experiment()
                       : WithShiftsApplied(e, ShiftValues(e, ShiftSet(summary)),
                                           ShiftedChannels::kInputs);
  const Experiment& data = e.shifts.empty() ? e : shifted;
  SetModelOutputs(data, residuals, &summary);
  // Warnings: identifiability, correlations, bounds.
  if (uncertainty) AddEstimateWarnings(&summary, options.correlation_warning);
  AddConvergenceWarning(&summary);
  return summary;
}

}  // namespace flightid::internal
