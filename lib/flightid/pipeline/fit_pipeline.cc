#include "flightid/pipeline/fit_pipeline.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <complex>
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
// run (a start that diverges with multiple shooting off, or with it too);
// `path` receives output error's path (OutputErrorPath).
std::optional<FitSummary> TryOutputError(const Experiment& e,
                                         const ParameterSet& start,
                                         const OutputErrorOptions& oe,
                                         std::string* error,
                                         OutputErrorPath* path) {
  try {
    return EstimateOutputError(e, start, oe, path);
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

// The residual whiteness of a fit: its largest colored-residual sigma over
// the Cramer-Rao bound (cross_check.h), in words.
std::string DescribeWhiteness(const FitSummary& fit) {
  std::string name;
  const double ratio = LargestColoredRatio(fit, &name);
  return "colored-residual sigma up to " + FormatNumber("%.3g", ratio) +
         " x the Cramer-Rao bound" + (name.empty() ? "" : " (" + name + ")");
}

// Where output error's automatic path ended, for the filter-error remedy.
struct OutputErrorOutcome {
  const FitSummary* fit = nullptr;  // null: output error could not run
  OutputErrorPath path = OutputErrorPath::kPlain;
  std::string failure;  // why it could not run
  bool stability_disagrees = false;
};

// The filter-error method as the last remedy of the automatic choice for an
// unstable aircraft (Jategaonkar 2015, ch. 9: output error, multiple
// shooting, then filter error, sec. 9.4; README, "The methods"). It applies
// under multiple_shooting: auto when output error's automatic path has no
// usable result: it cannot run from any start (the simulation diverges, and
// multiple shooting's too), or its solution is not usable, or the result is
// the multiple-shooting fit because plain output error still diverges from
// its estimates, or the equation-error cross-check still contradicts its
// stability; and the aircraft is unstable (such a path, or an unstable mode
// of the start, equation-error or output-error model over the record). The
// process noise goes on every state, and is tried only when every state has
// a channel in every segment: each state equation then carries its own
// white noise F_i (the filter-error model, Maine & Iliff 1986, ch. 7), the
// pair (A, C) is detectable and (A, F) stabilizable for any parameters on
// the way, so the Riccati equation has a stabilizing solution and the
// filter's one-step prediction x_k+1 = Phi x_k + K nu_k stays bounded where
// output error's open-loop simulation grows as e^(lambda t). The filter runs
// from output error's estimates where there are some, else from the
// equation-error ones, else from `start`.
//
// Which result is kept: a usable one (converged, every free estimate
// identifiable) before an unusable one; between two usable ones, the one
// whose residuals are whiter (the lower largest colored-residual sigma over
// its Cramer-Rao bound, Morelli & Klein 1997): filter error's innovations
// against the multiple-shooting residuals. Their likelihoods are not one
// cost (one-step predictions against a simulation restarted every piece),
// and plain output error has none over a record its simulation cannot fly,
// so whiteness decides: the residuals of a model that holds the data's
// dynamics are white. Returns the filter-error fit when it is kept, with
// `note` the warning that says the path and why; otherwise nothing, with
// `note` a warning saying what was tried (empty when filter error was not
// tried) and `failure` why filter error could not run.
std::optional<FitSummary> FilterErrorRemedy(const Experiment& e,
                                            const ParameterSet& start,
                                            const OutputErrorOptions& oe,
                                            const FitOptions& fit,
                                            const CrossCheck& check,
                                            const OutputErrorOutcome& outcome,
                                            std::string* note,
                                            std::string* failure,
                                            std::string* log) {
  if (oe.multiple_shooting != MultipleShootingMode::kAuto) return std::nullopt;
  const FitSummary* result = outcome.fit;
  const bool usable = result && result->IsSolutionUsable() &&
                      outcome.path != OutputErrorPath::kMultipleShooting &&
                      !outcome.stability_disagrees;
  if (usable) return std::nullopt;
  const double duration = LongestSegment(e);
  auto unstable = [&](const ParameterSet& p) {
    return !UnstableModes(ModelEigenvalues(e, p), duration).empty();
  };
  const bool unstable_aircraft =
      !result || outcome.path == OutputErrorPath::kMultipleShooting ||
      unstable(start) || unstable(result->FittedParameters()) ||
      (check.available && unstable(check.regression_parameters));
  if (!unstable_aircraft) return std::nullopt;
  std::string why;
  if (!result) {
    why = "output error cannot run: " + outcome.failure;
  } else if (outcome.path == OutputErrorPath::kMultipleShooting) {
    why =
        "plain output error diverges from the multiple-shooting estimates "
        "(an unstable aircraft over this record)";
  } else if (!result->IsSolutionUsable()) {
    why = "output error gave no usable solution (" + result->message + ")";
  } else {
    why =
        "the equation-error cross-check still contradicts output error's "
        "stability";
  }
  // Every state, each with a channel in every segment.
  std::vector<std::string> states;
  std::string missing;
  for (int i = 0; i < e.model->num_states() && missing.empty(); ++i) {
    const std::string& name =
        e.model->definition().states[static_cast<size_t>(i)].name;
    for (const Segment& seg : e.segments) {
      if (seg.measured_states.cols() <= i ||
          seg.measured_states.rows() != seg.samples() ||
          !seg.measured_states.col(i).allFinite()) {
        missing = "state '" + name + "' has no channel in segment " + seg.name;
        break;
      }
    }
    states.push_back(name);
  }
  if (!missing.empty() || !e.shifts.empty()) {
    *log +=
        "filter error not tried automatically (" + why + "): " +
        (missing.empty() ? "an estimated shift needs output error" : missing) +
        "; ask for it with fit: method: filter_error, process_noise: "
        "[states]\n";
    return std::nullopt;
  }
  std::string list;
  for (const std::string& name : states)
    list += (list.empty() ? "" : ", ") + name;
  const std::string what = "filter error with process noise on " + list;
  *log += "automatic choice: " + what + ", because " + why + "\n";
  FitOptions options = fit;
  options.method = FitMethod::kFilterError;
  options.process_noise = states;
  options.process_noise_start.clear();
  options.process_noise_fixed = false;
  FilterErrorOptions fe = FilterErrorOptions::From(options, e);
  fe.solver.num_threads = oe.solver.num_threads;
  const ParameterSet from = result            ? result->MovedTo(start)
                            : check.available ? check.regression_parameters
                                              : start;
  std::optional<FitSummary> filtered;
  try {
    filtered = EstimateFilterError(e, from, fe);
  } catch (const NumericalError& error) {
    *failure = error.what();
  } catch (const InputError& error) {
    *failure = error.what();
  }
  if (filtered && filtered->termination == FitTermination::kFailure) {
    *failure = filtered->message;
    filtered.reset();
  }
  if (!filtered) {
    if (result) *note = what + " was tried too and fails: " + *failure;
    return std::nullopt;
  }
  std::string noise;
  for (const EstimatedParameter& p : filtered->estimates) {
    if (p.kind == ParameterKind::kNoise)
      noise +=
          ", " + p.name + " = " + FormatNumber("%.4g", p.value) + " " + p.unit;
  }
  const std::string described =
      what + " (innovations: " + DescribeWhiteness(*filtered) + noise + ")";
  std::string against, reason;
  const bool oe_usable = result && result->IsSolutionUsable();
  if (!result) {
    reason = "output error has no result";
  } else if (!filtered->IsSolutionUsable()) {
    reason.clear();
  } else if (!oe_usable) {
    against = "output error (" + result->message + ")";
    reason = "output error's solution is not usable";
  } else {
    std::string name_oe, name_fe;
    const double ratio_oe = LargestColoredRatio(*result, &name_oe);
    const double ratio_fe = LargestColoredRatio(*filtered, &name_fe);
    against = std::string(outcome.path == OutputErrorPath::kMultipleShooting
                              ? "the multiple-shooting fit"
                              : "output error") +
              " (" + DescribeWhiteness(*result) + ")";
    if (ratio_fe < ratio_oe)
      reason =
          "its innovations are whiter (the one-step predictions of a filter "
          "and an output-error simulation have no common cost, so the "
          "residuals' whiteness decides)";
  }
  if (reason.empty() && result) {
    *note = described + " was tried too and not taken: " +
            (filtered->IsSolutionUsable()
                 ? "its innovations are not whiter than " + against
                 : "it gave no usable solution (" + filtered->message + ")");
    return std::nullopt;
  }
  *note = "path taken: " + described +
          (against.empty() ? "" : ", not " + against) +
          (reason.empty() ? "" : ": " + reason) +
          "; why filter error was tried: " + why +
          "; process noise on every state, each measured: the filter's "
          "Riccati equation then has a stabilizing solution for any "
          "parameters on the way and its one-step prediction stays bounded "
          "where output error's simulation grows as e^(lambda t) "
          "(Jategaonkar 2015, sec. 9.4)";
  return filtered;
}

// Output error with the checks of flightid/identify/cross_check.h (README,
// "The methods"): an unstable start model is named; where the states are
// measured, equation error runs too and the two are compared (stability of
// both linearizations, the estimates in sigma). On a disagreement, or when
// output error cannot run from `start`, and unless multiple shooting is
// `never`, output error runs again from the other start (`other`: the
// equation-error estimates, or the model's values when `start` already came
// from equation error) and the fit keeps the path of the lower output-error
// cost N/2 ln det R, saying which and why. Where that leaves no usable
// result for an unstable aircraft, filter error is tried
// (FilterErrorRemedy). A stability disagreement that remains makes the
// termination kFailedCheck. Residuals far from white and an unstable
// identified model are warnings, and after a disagreement so are inputs the
// measured states explain (a possible feedback).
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
  OutputErrorPath path = OutputErrorPath::kPlain;
  std::optional<FitSummary> result =
      TryOutputError(e, start, oe, &error, &path);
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
    OutputErrorPath other_path = OutputErrorPath::kPlain;
    std::optional<FitSummary> alternative =
        TryOutputError(e, other, oe, &other_error, &other_path);
    if (!result && !alternative) {
      error += "; from " + second + " too: " + other_error;
    } else {
      // Without a result from `start` the other path's is the only one,
      // usable or not.
      const bool take_other =
          alternative && (!result || (alternative->IsSolutionUsable() &&
                                      OutputErrorCost(*alternative) <
                                          OutputErrorCost(*result) - 0.5));
      std::string taken;
      if (take_other) {
        taken = "path taken: output error from " + second + " (" +
                DescribeFit(*alternative) + ")" +
                (result ? ", not from " + first + " (" + DescribeFit(*result) +
                              "): its output-error cost is lower"
                        : "") +
                "; why another path was tried: " + reason;
        result = std::move(alternative);
        path = other_path;
        CompareWithIndependentEstimate(e, *result, &check);
      } else {
        taken = "path kept: output error from " + first + " (" +
                DescribeFit(*result) + "); output error from " + second +
                (alternative ? " (" + DescribeFit(*alternative) +
                                   ") does not lower the cost"
                             : " cannot run: " + other_error) +
                "; why another path was tried: " + reason;
      }
      warnings.push_back(taken);
    }
  }
  // Filter error where output error leaves an unstable aircraft without a
  // usable result.
  OutputErrorOutcome outcome;
  outcome.fit = result ? &*result : nullptr;
  outcome.path = path;
  outcome.failure = error;
  outcome.stability_disagrees = check.stability_disagrees;
  std::string note, filter_failure;
  std::optional<FitSummary> filtered = FilterErrorRemedy(
      e, start, oe, fit, check, outcome, &note, &filter_failure, log);
  if (!result && !filtered) {
    if (filter_failure.empty()) throw NumericalError(error);
    // Every method of the automatic choice tried, and why each failed.
    throw NumericalError(
        "no method of the automatic choice for an unstable aircraft runs "
        "from these start values: output error, with multiple shooting "
        "(fit: multiple_shooting: auto): " +
        error + "; then filter error with process noise on every state: " +
        filter_failure +
        "; give start values closer to the aircraft (fit: start_values: "
        "equation_error, where the states are measured), shorter pieces "
        "(shooting_interval:) or the control law in the model (README, \"The "
        "methods\")");
  }
  if (filtered) {
    // The output-error path behind it goes to the log; the checks below
    // look at the filter-error fit.
    for (const std::string& w : warnings) {
      if (w.rfind("path ", 0) == 0) *log += "output error: " + w + "\n";
    }
    warnings.erase(std::remove_if(warnings.begin(), warnings.end(),
                                  [](const std::string& w) {
                                    return w.rfind("path ", 0) == 0;
                                  }),
                   warnings.end());
    result = std::move(filtered);
    if (check.available) CompareWithIndependentEstimate(e, *result, &check);
  }
  FitSummary& s = *result;
  if (!note.empty()) warnings.push_back(note);
  if (check.disagrees()) warnings.push_back(check.Warning());
  if (check.stability_disagrees && s.converged()) {
    s.termination = FitTermination::kFailedCheck;
    s.message =
        "the equation-error cross-check contradicts the model's stability "
        "(warnings); the estimates should not be trusted: try fit: "
        "start_values: equation_error, multiple_shooting: always or the "
        "control law in the model (README, \"The methods\")";
  }
  if (s.method == FitMethod::kFilterError) {
    const std::vector<std::complex<double>> modes = UnstableModes(
        ModelEigenvalues(e, s.FittedParameters()), LongestSegment(e));
    if (!modes.empty()) {
      std::string list;
      for (const auto& mode : modes)
        list += (list.empty() ? "" : "; ") + DescribeMode(mode);
      warnings.push_back(
          "the identified model is unstable (modes " + list +
          "): the filter keeps its prediction bounded; flown open loop over "
          "the record it grows by e^(lambda T) = " +
          FormatNumber("%.2g",
                       std::exp(modes.front().real() * LongestSegment(e))));
    }
  } else if (auto w = UnstableModelWarning(e, s.FittedParameters(),
                                           "the identified model")) {
    warnings.push_back(*w);
  }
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
