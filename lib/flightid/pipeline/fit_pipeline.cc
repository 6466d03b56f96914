#include "flightid/pipeline/fit_pipeline.h"

#include <algorithm>
#include <set>
#include <thread>

#include "flightid/core/error.h"
#include "flightid/core/sha256.h"
#include "flightid/core/version.h"
#include "flightid/identify/equation_error.h"
#include "flightid/identify/filter_error.h"
#include "flightid/identify/output_error.h"
#include "flightid/identify/prediction.h"
#include "flightid/identify/stepwise_regression.h"

namespace flightid {

bool FitPipelineOptions::IsValid(std::string* why) const {
  if (threads < 0) {
    if (why) *why = "threads must be 0 (one per core) or positive";
    return false;
  }
  return fit.IsValid(why);
}

namespace {

// An equation-error result flown through the data: its time histories, fit
// metrics and R of the outputs (the regression's own residuals are per state
// equation).
void FlyRegression(const Experiment& e,
                   const ParameterSet& parameters,
                   FitSummary* s) {
  ParameterSet fitted = parameters;
  for (const auto& est : s->estimates) {
    if (est.kind == ParameterKind::kModel) fitted.SetValue(est.name, est.value);
  }
  const PredictionSummary flown = Predict(e, fitted, e.spec.fit.interpolation);
  s->fits = flown.fits;
  s->output_names = flown.output_names;
  s->output_units = flown.output_units;
  s->noise_variance = Eigen::VectorXd::Zero(
      static_cast<Eigen::Index>(flown.output_names.size()));
  Eigen::Index samples = 0;
  s->segments.clear();
  for (size_t g = 0; g < e.segments.size(); ++g) {
    s->noise_variance += (e.segments[g].measured - flown.model_outputs[g])
                             .colwise()
                             .squaredNorm()
                             .transpose();
    samples += e.segments[g].measured.rows();
    SegmentTimeHistory history;
    history.name = e.segments[g].name;
    history.model = flown.model_outputs[g];
    s->segments.push_back(std::move(history));
  }
  s->noise_variance /= static_cast<double>(samples);
}

}  // namespace

FitSummary FitExperiment(const Experiment& e,
                         const FitPipelineOptions& options) {
  std::string why;
  if (!options.IsValid(&why))
    throw InputError(e.spec.path, options.fit.source_line, 0, "fit: " + why);
  const FitOptions& fit = options.fit;
  ParameterSet start = e.parameters;
  FitSummary summary;
  std::string log;
  if (fit.method == FitMethod::kStepwiseRegression) {
    // Choose the terms, then estimate the chosen model by equation error with
    // the others fixed at 0.
    const StepwiseResult chosen =
        SelectTermsStepwise(e, start, {fit.f_in, fit.f_out});
    log += FormatStepwise(chosen);
    start = WithoutDroppedTerms(start, chosen);
  }
  const bool regression = fit.method == FitMethod::kEquationError ||
                          fit.method == FitMethod::kStepwiseRegression;
  if (regression || fit.start_values == StartValues::kEquationError) {
    summary = EstimateEquationError(e, start);
    if (regression) {
      summary.method = fit.method;
      FlyRegression(e, start, &summary);
    } else {
      log += "start values from equation error (" +
             std::to_string(summary.estimates.size()) + " parameters)\n";
      for (const auto& est : summary.estimates) {
        if (est.kind == ParameterKind::kModel)
          start.SetValue(est.name, est.value);
      }
    }
  }
  if (fit.method == FitMethod::kOutputError) {
    OutputErrorOptions oe = OutputErrorOptions::From(fit, e);
    // Several maneuvers: Ceres evaluates their residual blocks on every core
    // (bench/RESULTS.md, BM_FitManeuversAllCores). `batch` runs whole fits in
    // parallel instead and asks for one thread each.
    if (e.segments.size() > 1) {
      oe.solver.num_threads =
          options.threads > 0
              ? options.threads
              : std::max(1,
                         static_cast<int>(std::thread::hardware_concurrency()));
    }
    summary = EstimateOutputError(e, start, oe);
  }
  if (fit.method == FitMethod::kFilterError) {
    FilterErrorOptions fe = FilterErrorOptions::From(fit, e);
    if (e.segments.size() > 1) {
      fe.solver.num_threads =
          options.threads > 0
              ? options.threads
              : std::max(1,
                         static_cast<int>(std::thread::hardware_concurrency()));
    }
    summary = EstimateFilterError(e, start, fe);
    log += summary.log;
  }
  summary.log = log;
  AttachProvenance(e, &summary);
  return summary;
}

void AttachProvenance(const Experiment& e, FitSummary* s) {
  FLIGHTID_CHECK(s->segments.size() == e.segments.size());
  const ModelDefinition& def = e.model->definition();
  s->input_names.clear();
  s->input_units.clear();
  for (const auto& u : def.inputs) {
    s->input_names.push_back(u.name);
    s->input_units.push_back(u.DisplayUnit());
  }
  for (size_t g = 0; g < e.segments.size(); ++g) {
    const Segment& seg = e.segments[g];
    SegmentTimeHistory& h = s->segments[g];
    h.name = seg.name;
    h.file = seg.file;
    h.dt = seg.dt;
    h.time = seg.time;
    h.inputs = seg.inputs;
    h.measured = seg.measured;
    h.initial_state = seg.initial_state;
    for (const auto& est : s->estimates) {
      if (est.kind == ParameterKind::kInitialState && est.segment == seg.name &&
          est.index >= 0 && est.index < h.initial_state.size())
        h.initial_state[est.index] = est.value;
    }
  }
  s->experiment = e.spec;
  s->model_name = def.name;
  s->notes = e.notes;
  s->version = VersionString();
  s->files.clear();
  auto record = [&](const std::string& role, const std::string& path) {
    if (path.empty()) return;
    for (const auto& f : s->files) {
      if (f.path == path) return;
    }
    const std::string sha = Sha256OfFile(path);
    if (!sha.empty()) s->files.push_back({role, path, sha});
  };
  record("experiment", e.spec.path);
  record("model", e.spec.model_file);
  for (const auto& include : def.includes) record("model include", include);
  for (const auto& d : e.spec.data) record("data", d.file);
}

}  // namespace flightid
