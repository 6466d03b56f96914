#include "flightid/pipeline/fit_pipeline.h"

#include <algorithm>
#include <chrono>
#include <ctime>
#include <optional>
#include <set>
#include <thread>

#include "flightid/core/error.h"
#include "flightid/core/format.h"
#include "flightid/core/sha256.h"
#include "flightid/core/version.h"
#include "flightid/identify/cross_check.h"
#include "flightid/identify/equation_error.h"
#include "flightid/identify/filter_error.h"
#include "flightid/identify/frequency_estimators.h"
#include "flightid/identify/output_error.h"
#include "flightid/identify/prediction.h"
#include "flightid/identify/stabilized_output_error.h"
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
  const ParameterSet fitted = s->MovedTo(parameters);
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

// Output error from `start`, or the NumericalError's message when it cannot
// run (a start that diverges with multiple shooting off, or with it too).
std::optional<FitSummary> TryOutputError(const Experiment& e,
                                         const ParameterSet& start,
                                         const OutputErrorOptions& oe,
                                         std::string* error) {
  try {
    return EstimateOutputError(e, start, oe);
  } catch (const NumericalError& failure) {
    *error = failure.what();
    return std::nullopt;
  }
}

std::string DescribeFit(const FitSummary& fit) {
  std::string name;
  const double ratio = LargestColoredRatio(fit, &name);
  return "N/2 ln det R = " + FormatNumber("%.6g", OutputErrorCost(fit)) +
         ", colored-residual sigma up to " + FormatNumber("%.3g", ratio) +
         " x the Cramer-Rao bound" + (name.empty() ? "" : " (" + name + ")");
}

// Output error with the checks of flightid/identify/cross_check.h (README,
// "The methods"): an unstable start model is named; where the states are
// measured, equation error runs too and the two are compared (stability of
// both linearizations, the estimates in sigma). On a disagreement, or when
// output error cannot run from `start`, and unless multiple shooting is
// `never`, output error runs again from the other start (`other`: the
// equation-error estimates, or the model's values when `start` already came
// from equation error) and the fit keeps the path of the lower output-error
// cost N/2 ln det R, saying which and why. A stability disagreement that
// remains makes the termination kFailedCheck. Residuals far from white and an
// unstable identified model are warnings, and after a disagreement so are
// inputs the measured states explain (a possible feedback).
FitSummary CheckedOutputError(const Experiment& e,
                              const ParameterSet& start,
                              const OutputErrorOptions& oe,
                              const FitOptions& fit,
                              const FitSummary* regression,
                              std::string* log) {
  const auto started = std::chrono::steady_clock::now();
  std::vector<std::string> warnings;
  if (auto w = UnstableModelWarning(e, start, "the start model"))
    warnings.push_back(*w);
  CrossCheck check;
  if (fit.cross_check) {
    check = regression ? CrossCheckWith(e, e.parameters, *regression)
                       : RunIndependentEstimate(e, start);
    if (!check.available) {
      *log += "cross-check by equation error skipped: " + check.skipped + "\n";
    }
  }
  const bool may_switch =
      check.available && oe.multiple_shooting != MultipleShootingMode::kNever;
  std::string error;
  std::optional<FitSummary> result =
      may_switch ? TryOutputError(e, start, oe, &error)
                 : std::optional<FitSummary>(EstimateOutputError(e, start, oe));
  if (result) CompareWithIndependentEstimate(e, *result, &check);
  const bool contradicted = check.disagrees();
  if (may_switch && (!result || check.disagrees())) {
    const bool from_regression = regression == nullptr;
    const ParameterSet other =
        from_regression ? check.regression_parameters : e.parameters;
    const std::string first = from_regression
                                  ? "the model file's start values"
                                  : "the equation-error start values";
    const std::string second = from_regression ? "the equation-error estimates"
                                               : "the model's start values";
    const std::string reason =
        result ? check.Warning()
               : "output error from " + first + " cannot run: " + error;
    std::string other_error;
    std::optional<FitSummary> alternative =
        TryOutputError(e, other, oe, &other_error);
    if (!result && !alternative) {
      throw NumericalError(error + "; from " + second + " too: " + other_error);
    }
    const bool take_other = alternative && alternative->IsSolutionUsable() &&
                            (!result || OutputErrorCost(*alternative) <
                                            OutputErrorCost(*result) - 0.5);
    std::string path;
    if (take_other) {
      path = "path taken: output error from " + second + " (" +
             DescribeFit(*alternative) + ")" +
             (result ? ", not from " + first + " (" + DescribeFit(*result) +
                           "): its output-error cost is lower"
                     : "") +
             "; why another path was tried: " + reason;
      result = std::move(alternative);
      CompareWithIndependentEstimate(e, *result, &check);
    } else {
      path = "path kept: output error from " + first + " (" +
             DescribeFit(*result) + "); output error from " + second +
             (alternative ? " (" + DescribeFit(*alternative) +
                                ") does not lower the cost"
                          : " cannot run: " + other_error) +
             "; why another path was tried: " + reason;
    }
    warnings.push_back(path);
  }
  FitSummary& s = *result;
  if (check.disagrees()) warnings.push_back(check.Warning());
  if (check.stability_disagrees && s.converged()) {
    s.termination = FitTermination::kFailedCheck;
    s.message =
        "the equation-error cross-check contradicts the model's stability "
        "(warnings); the estimates should not be trusted: try fit: "
        "start_values: equation_error, multiple_shooting: always or the "
        "control law in the model (README, \"The methods\")";
  }
  if (auto w =
          UnstableModelWarning(e, s.FittedParameters(), "the identified model"))
    warnings.push_back(*w);
  if (auto w = WhitenessWarning(s)) warnings.push_back(*w);
  if (contradicted || check.disagrees()) {
    for (std::string& w : ClosedLoopWarnings(e))
      warnings.push_back(std::move(w));
  }
  s.warnings.insert(s.warnings.begin(), warnings.begin(), warnings.end());
  // The whole path, checks and other paths included.
  s.wall_time_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - started)
          .count();
  return std::move(s);
}

}  // namespace

FitSummary FitExperiment(const Experiment& e,
                         const FitPipelineOptions& options) {
  std::string why;
  if (!options.IsValid(&why))
    throw InputError(e.spec.path, options.fit.source_line, 0, "fit: " + why);
  const FitOptions& fit = options.fit;
  if (!e.shifts.empty() && fit.method != FitMethod::kOutputError &&
      fit.method != FitMethod::kFlightPathReconstruction) {
    throw InputError(e.spec.path, e.shifts.front().line, 0,
                     "channel " + e.shifts.front().channel +
                         ": shift: estimate needs output error (fit: method: "
                         "output_error); " +
                         ToString(fit.method) +
                         " uses the samples as they are");
  }
  ParameterSet start = e.parameters;
  FitSummary summary;
  std::string log;
  // Every core: output error forms the sums of several maneuvers in
  // parallel, and one maneuver's sensitivities as two half-width simulations
  // at once (SegmentCost::set_column_threads); Ceres itself runs on one thread
  // (internal/output_error_core.h; bench/RESULTS.md, BM_FitManeuversAllCores).
  // Filter error's blocks are evaluated by Ceres on every core. `batch` runs
  // whole fits in parallel instead and asks for one thread each.
  const int solver_threads =
      options.threads > 0
          ? options.threads
          : std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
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
  FitSummary regression_start;
  if (regression || fit.start_values == StartValues::kEquationError) {
    summary = EstimateEquationError(e, start);
    if (regression) {
      summary.method = fit.method;
      FlyRegression(e, start, &summary);
    } else {
      log += "start values from equation error (" +
             std::to_string(summary.estimates.size()) + " parameters)\n";
      start = summary.MovedTo(start);
      regression_start = summary;
    }
  }
  if (fit.method == FitMethod::kOutputError ||
      fit.method == FitMethod::kStabilizedOutputError ||
      fit.method == FitMethod::kFlightPathReconstruction) {
    OutputErrorOptions oe = OutputErrorOptions::From(fit, e);
    oe.solver.num_threads = solver_threads;
    if (fit.method == FitMethod::kStabilizedOutputError) {
      summary = EstimateStabilizedOutputError(e, start, oe);
      for (std::string& w : ClosedLoopWarnings(e))
        summary.warnings.push_back(std::move(w));
    } else if (fit.method == FitMethod::kFlightPathReconstruction) {
      // Kinematics, not aerodynamics: nothing for equation error to check.
      summary = EstimateOutputError(e, start, oe);
    } else {
      summary = CheckedOutputError(
          e, start, oe, fit,
          fit.start_values == StartValues::kEquationError ? &regression_start
                                                          : nullptr,
          &log);
    }
  }
  if (fit.method == FitMethod::kFilterError) {
    FilterErrorOptions fe = FilterErrorOptions::From(fit, e);
    fe.solver.num_threads = solver_threads;
    summary = EstimateFilterError(e, start, fe);
  }
  if (IsFrequencyDomain(fit.method)) {
    // Frequency-domain equation or output error; the estimates (with the
    // estimated initial states) flown through the data for time histories,
    // fit metrics and R, as for equation error.
    const FrequencyEstimatorOptions frequency =
        FrequencyEstimatorOptions::From(fit, e);
    summary = fit.method == FitMethod::kFrequencyEquationError
                  ? EstimateFrequencyDomainEquationError(e, start, frequency)
                  : EstimateFrequencyDomainOutputError(e, start, frequency);
    Experiment flown = e;
    for (const auto& est : summary.estimates) {
      if (est.kind != ParameterKind::kInitialState) continue;
      for (Segment& seg : flown.segments) {
        if (seg.name == est.segment) seg.initial_state[est.index] = est.value;
      }
    }
    FlyRegression(flown, start, &summary);
  }
  if (fit.method == FitMethod::kFlightPathReconstruction)
    summary.method = FitMethod::kFlightPathReconstruction;
  summary.log = log + summary.log;
  AttachProvenance(e, &summary);
  return summary;
}

SegmentTimeHistory TimeHistoryOf(const Segment& seg) {
  SegmentTimeHistory h;
  h.name = seg.name;
  h.file = seg.file;
  h.dt = seg.dt;
  h.time = seg.time;
  h.inputs = seg.inputs;
  h.measured = seg.measured;
  h.initial_state = seg.initial_state;
  return h;
}

void AttachProvenance(const Experiment& experiment, FitSummary* s) {
  FLIGHTID_CHECK(s->segments.size() == experiment.segments.size());
  // The data as the fit saw them: inputs with an estimated shift shifted by
  // its estimate, outputs as recorded (their shift moves the model).
  ParameterSet shifts;
  for (const auto& est : s->estimates) {
    if (est.kind == ParameterKind::kShift) shifts.Add(est);
  }
  const Experiment shifted =
      experiment.shifts.empty()
          ? Experiment()
          : WithShiftsApplied(experiment, ShiftValues(experiment, shifts),
                              ShiftedChannels::kInputs);
  const Experiment& e = experiment.shifts.empty() ? experiment : shifted;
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
    Eigen::MatrixXd model = std::move(h.model);
    h = TimeHistoryOf(seg);
    h.model = std::move(model);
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
  const std::time_t now = std::time(nullptr);
  std::tm utc{};
  gmtime_r(&now, &utc);
  char date[32];
  std::strftime(date, sizeof(date), "%Y-%m-%dT%H:%M:%SZ", &utc);
  s->date = date;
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
  for (const auto& d : e.spec.data) {
    for (const auto& file : d.Files()) record("data", file);
  }
}

}  // namespace flightid
