// The uncertainty and the summary of a filter-error fit
// (internal/filter_error_summary.h).
#include "flightid/identify/internal/filter_error_summary.h"

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "flightid/core/error.h"
#include "flightid/core/format.h"
#include "flightid/identify/information.h"
#include "flightid/identify/parameter_layout.h"

namespace flightid::internal {

FilterUncertainty FilterErrorUncertainty(const FilterErrorProblem& problem,
                                         const FilterErrorOptions& options) {
  const ParameterLayout& layout = problem.layout();
  const int k = problem.shared().num_shared();
  const Eigen::Index p = k + layout.num_local_total();
  const int ny = problem.num_outputs();
  std::vector<SegmentJacobian> blocks;
  std::vector<Eigen::MatrixXd> whitened;
  Eigen::MatrixXd F = Eigen::MatrixXd::Zero(p, p);
  int column = k;
  const auto& costs = problem.costs();
  for (size_t s = 0; s < costs.size(); ++s) {
    SegmentJacobian b = SegmentBlock(k, costs[s]->layout().size(), &column);
    if (!costs[s]->WhitenedColumns(problem.theta().data(),
                                   problem.local()[s].data(), &b.columns)) {
      throw NumericalError("the filter of segment '" +
                           problem.experiment().segments[s].name +
                           "' failed at the solution (sensitivities)");
    }
    const int samples = costs[s]->segment().samples();
    AddSegmentInformation(b, samples, &F);
    std::vector<double> r(static_cast<size_t>(samples * ny));
    costs[s]->WhitenedResiduals(problem.theta().data(),
                                problem.local()[s].data(), r.data());
    whitened.push_back(
        Eigen::Map<const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic,
                                       Eigen::RowMajor>>(r.data(), samples,
                                                         ny));
    blocks.push_back(std::move(b));
  }
  // Gaussian priors: 1/sigma^2 on their diagonal.
  for (int i = 0; i < layout.num_shared(); ++i) {
    const Parameter& q =
        layout.parameters()[layout.shared()[static_cast<size_t>(i)]];
    if (q.prior_mean) F(i, i) += 1.0 / (*q.prior_sigma * *q.prior_sigma);
  }
  FilterUncertainty u = UncertaintyOf(
      F, &blocks, whitened, std::vector<double>(ny, 1.0),
      options.colored_residual_lags, problem.solver_options().num_threads);
  // The unknowns q_t = F_t^2 to the F_t: dF = dq / (2 F). At F_t = 0 (its
  // bound) the first-order map does not exist: no standard error.
  const int km = layout.num_shared();
  const std::vector<double> noise = problem.NoiseValues();
  Eigen::VectorXd d = Eigen::VectorXd::Ones(u.covariance.rows());
  const std::vector<int>& free_noise = problem.shared().free_noise;
  for (size_t i = 0; i < free_noise.size(); ++i) {
    const double f = noise[static_cast<size_t>(free_noise[i])];
    const Eigen::Index a = km + static_cast<Eigen::Index>(i);
    if (f > 0) {
      d[a] = 1.0 / (2.0 * f);
    } else {
      d[a] = 0.0;
      u.unidentifiable[static_cast<size_t>(a)] = true;
    }
  }
  u.covariance = d.asDiagonal() * u.covariance * d.asDiagonal();
  if (u.corrected.size() == u.covariance.size())
    u.corrected = d.asDiagonal() * u.corrected * d.asDiagonal();
  return u;
}

FitSummary SummarizeFilterError(const FilterErrorProblem& problem,
                                const RelaxationResult& relaxation,
                                const FilterPass& pass,
                                const Eigen::VectorXd& R,
                                const FilterUncertainty* uncertainty,
                                const FilterErrorOptions& options) {
  const Experiment& e = problem.experiment();
  const ModelDefinition& def = e.model->definition();
  const ParameterLayout& layout = problem.layout();
  const FilterShared& shared = problem.shared();
  FitSummary summary = SummaryOfRelaxation(FitMethod::kFilterError, relaxation);
  summary.noise_variance = R;
  SetSignalNames(e, &summary);
  // Estimates: the model parameters and per-segment unknowns of the layout,
  // then the F_i; covariance order [model | F | per-segment].
  std::vector<int> layout_free;
  summary.estimates =
      layout.Estimates(problem.theta().data(), problem.local(), &layout_free);
  const size_t km = static_cast<size_t>(layout.num_shared());
  summary.free_indices.assign(layout_free.begin(), layout_free.begin() + km);
  const std::vector<double> noise = problem.NoiseValues();
  const std::vector<double> start = problem.NoiseStart();
  for (size_t t = 0; t < shared.noise_states.size(); ++t) {
    Parameter p;
    p.kind = ParameterKind::kNoise;
    p.name = "F_" + NoiseTermName(def, shared, t);
    const int state = shared.noise_states[t];
    p.unit =
        state >= 0
            ? NoiseUnit(def.states[static_cast<size_t>(state)].DisplayUnit())
            : InputNoiseUnit(
                  def.inputs[static_cast<size_t>(shared.noise_inputs[t])]
                      .DisplayUnit());
    p.index = state;
    p.value = noise[t];
    p.free = std::find(shared.free_noise.begin(), shared.free_noise.end(),
                       static_cast<int>(t)) != shared.free_noise.end();
    p.lower = 0.0;
    EstimatedParameter est = EstimatedParameter::Declared(p);
    est.start = start[t];
    est.value = noise[t];
    if (p.free)
      summary.free_indices.push_back(
          static_cast<int>(summary.estimates.size()));
    summary.estimates.push_back(est);
  }
  summary.free_indices.insert(summary.free_indices.end(),
                              layout_free.begin() + km, layout_free.end());
  for (int a : summary.free_indices) {
    EstimatedParameter& est = summary.estimates[static_cast<size_t>(a)];
    if (est.kind == ParameterKind::kInitialState ||
        est.kind == ParameterKind::kBias)
      continue;
    est.at_bound = IsAtBound(est);
  }
  if (uncertainty)
    FillUncertainty(&summary, *uncertainty, options.colored_residual_lags > 0);
  // The filter's predicted outputs and the fit quality of the innovations.
  SetModelOutputs(e, pass.innovations, &summary);
  summary.warnings = relaxation.warnings;
  if (uncertainty) AddEstimateWarnings(&summary, options.correlation_warning);
  AddConvergenceWarning(&summary);
  // What the filter found, for the log.
  std::string log = "filter error: innovation covariance B (diagonal):";
  for (Eigen::Index j = 0; j < pass.B.rows(); ++j)
    log += " " + summary.output_names[static_cast<size_t>(j)] + " " +
           FormatNumber("%.4g", pass.B(j, j));
  log += "; det B " + FormatNumber("%.6g", pass.det_b) + "; det R " +
         FormatNumber("%.6g", R.prod()) + "; process noise";
  for (size_t t = 0; t < noise.size(); ++t)
    log += " F_" + NoiseTermName(def, shared, t) + " " +
           FormatNumber("%.4g", noise[t]);
  if (!pass.filters.empty()) {
    log += "; states in the Riccati equation:";
    for (int i : pass.filters.front().filtered_states)
      log += " " + def.states[static_cast<size_t>(i)].name;
  }
  summary.log = log + "\n";
  return summary;
}

}  // namespace flightid::internal
