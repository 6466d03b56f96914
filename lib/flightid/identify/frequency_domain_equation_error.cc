// Frequency-domain equation error (flightid/identify/frequency_estimators.h):
// complex least squares on the transformed state equations, exactly by
// integration by parts (Klein & Morelli 2006, ch. 7; SIDPAC's fdee).
#include <chrono>
#include <cmath>
#include <limits>

#include "flightid/core/error.h"
#include "flightid/core/format.h"
#include "flightid/identify/frequency_estimators.h"
#include "flightid/identify/internal/frequency_core.h"
#include "flightid/identify/internal/frequency_fit_common.h"
#include "flightid/identify/internal/state_regressors.h"

namespace flightid {

namespace {
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
}  // namespace

FitSummary EstimateFrequencyDomainEquationError(
    const Experiment& e,
    const ParameterSet& start,
    const FrequencyEstimatorOptions& options) {
  const internal::FrequencyFitStart fit_start =
      internal::StartFrequencyFit(e, start, options);
  const CompiledModel& model = *e.model;
  const ModelDefinition& def = model.definition();
  const int n = model.num_states();
  const std::vector<double>& values = fit_start.values;
  const std::vector<int>& free = fit_start.free;
  if (free.empty())
    throw InputError(e.spec.path, 0, 0,
                     "nothing to estimate: every parameter is fixed");
  FitSummary s;
  s.method = FitMethod::kFrequencyEquationError;
  const std::vector<Eigen::MatrixXd> states =
      internal::StatesForEquationError(e, values, free, &s.log);
  const internal::StateRegressors regressors(model, free, values);
  Eigen::VectorXd free_start(static_cast<Eigen::Index>(free.size()));
  for (size_t j = 0; j < free.size(); ++j)
    free_start[static_cast<Eigen::Index>(j)] =
        values[static_cast<size_t>(free[j])];
  const internal::RegressorLayout layout = internal::AnalyzeRegressors(
      regressors, states[0].row(0).transpose(),
      e.segments[0].inputs.row(0).transpose(), free_start);
  const int k = static_cast<int>(layout.estimated.size());
  if (k == 0)
    throw InputError(e.spec.path, 0, 0,
                     "frequency_equation_error: no free parameter enters the "
                     "state equations at nonzero frequency");
  FourierTransformOptions transform;
  transform.rule = options.rule;
  std::vector<internal::EquationRows> rows;
  internal::ZeroFrequencyRows zero_rows(layout);
  Eigen::MatrixXd phi;
  Eigen::VectorXd c;
  int frequencies = 0;
  for (size_t g = 0; g < e.segments.size(); ++g) {
    const Segment& seg = e.segments[g];
    const Eigen::VectorXd w = internal::FrequenciesOf(e, seg, options);
    frequencies += static_cast<int>(w.size());
    const Eigen::MatrixXd& x = states[g];
    Eigen::MatrixXd channels(seg.samples(), layout.channels());
    Eigen::VectorXd row(layout.channels());
    for (Eigen::Index t = 0; t < seg.samples(); ++t) {
      const Eigen::VectorXd xt = x.row(t).transpose();
      const Eigen::VectorXd ut = seg.inputs.row(t).transpose();
      if (!regressors.EvaluateLinear(xt.data(), ut.data(), &phi, &c)) {
        throw InputError(def.file, 0, 0,
                         "frequency_equation_error needs state equations "
                         "linear in the free parameters; " +
                             def.name + " is not (use method: output_error)");
      }
      if (!layout.Fill(xt.data(), phi, c, row.data())) {
        throw InputError(
            def.file, 0, 0,
            "frequency_equation_error: a regressor of " + def.name +
                " that is zero at the first sample " + "is not zero at t = " +
                FormatNumber("%.4g", seg.time[static_cast<size_t>(t)]) +
                " s of segment " + seg.name);
      }
      channels.row(t) = row.transpose();
    }
    const Eigen::MatrixXcd T =
        FiniteFourierTransform(channels, seg.dt, w, transform);
    std::vector<internal::EquationRows> r = internal::TransformedEquations(
        layout, T, w, x.row(0).transpose(),
        x.row(seg.samples() - 1).transpose(), internal::Duration(seg),
        internal::RowScale(seg));
    for (auto& item : r) rows.push_back(std::move(item));
    zero_rows.Add(FiniteFourierTransform(channels, seg.dt,
                                         Eigen::VectorXd::Zero(1), transform),
                  x.row(0).transpose(), x.row(seg.samples() - 1).transpose(),
                  internal::Duration(seg), internal::RowScale(seg));
  }
  const internal::FrequencyEquationSolution solution =
      internal::SolveFrequencyEquations(rows, n, k);
  s.termination = FitTermination::kConverged;
  for (int i = 0; i < model.num_parameters(); ++i) {
    EstimatedParameter est = EstimatedParameter::Declared(start[i]);
    est.standard_error = 0.0;
    est.corrected_standard_error = kNaN;
    s.estimates.push_back(est);
  }
  for (int a = 0; a < k; ++a) {
    const int i =
        free[static_cast<size_t>(layout.estimated[static_cast<size_t>(a)])];
    EstimatedParameter& est = s.estimates[static_cast<size_t>(i)];
    est.value = solution.theta[a];
    est.identifiable = !solution.unidentifiable[static_cast<size_t>(a)];
    est.standard_error =
        est.identifiable ? std::sqrt(solution.covariance(a, a)) : kNaN;
    s.free_indices.push_back(i);
  }
  s.covariance = solution.covariance;
  Eigen::VectorXd zero_theta;
  Eigen::MatrixXd zero_covariance, zero_cross;
  if (zero_rows.Solve(solution, &zero_theta, &zero_covariance, &zero_cross)) {
    internal::EstimateAtZeroFrequency(def, free, layout.zero_frequency,
                                      zero_theta, zero_covariance, zero_cross,
                                      &s);
  } else {
    internal::KeepAtStart(def, free, layout.zero_frequency,
                          internal::kZeroFrequency, &s);
  }
  internal::KeepAtStart(def, free, layout.absent, "enter no state equation",
                        &s);
  for (const auto& st : def.states) {
    s.output_names.push_back(st.name + "_dot");
    s.output_units.push_back(
        st.unit.dimension.SiUnit() == "-" ? "1/s" : st.DisplayUnit() + "/s");
  }
  s.noise_variance = solution.equation_variance;
  std::string r2;
  for (int i = 0; i < n; ++i) {
    if (!std::isfinite(solution.equation_r_squared[i])) continue;
    r2 += (r2.empty() ? "" : ", ") + def.states[static_cast<size_t>(i)].name +
          "_dot " + FormatNumber("%.4f", solution.equation_r_squared[i]);
  }
  s.message = "complex least squares on " + std::to_string(frequencies) +
              " frequencies (" + internal::BandText(options) + ") of " +
              std::to_string(e.segments.size()) +
              " maneuver(s), each state equation weighted by its residual "
              "variance; R^2 " +
              r2;
  if (!solution.usable) s.warnings.push_back(solution.message);
  internal::WarnAboutEstimates(options, &s);
  s.wall_time_s = std::chrono::duration<double>(
                      std::chrono::steady_clock::now() - fit_start.started)
                      .count();
  return s;
}

}  // namespace flightid
