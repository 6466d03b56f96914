#include "flightid/identify/stabilized_output_error.h"

#include <algorithm>
#include <chrono>
#include <cmath>

#include "flightid/core/error.h"
#include "flightid/core/format.h"
#include "flightid/identify/cross_check.h"
#include "flightid/identify/equation_error.h"

namespace flightid {

namespace {

const char kMeasuredPrefix[] = "stabilizer_";
const char kGainPrefix[] = "stabilizer_gain_";

double LargestRealPart(const Experiment& e, const ParameterSet& values) {
  const auto modes = ModelEigenvalues(e, values);
  return modes.empty() ? 0.0 : modes.front().real();
}

}  // namespace

bool StabilizedOutputErrorOptions::IsValid(std::string* why) const {
  auto fail = [why](const char* text) {
    if (why) *why = text;
    return false;
  };
  if (!(gain >= 0) || !std::isfinite(gain))
    return fail("the stabilizer gain must be 0 (automatic) or positive (1/s)");
  if (stages < 1) return fail("the stabilizer needs at least 1 stage");
  if (!(reduction > 1)) return fail("the gain reduction must exceed 1");
  return true;
}

Experiment StabilizedExperiment(const Experiment& e, double gain) {
  ModelDefinition def = e.model->definition();
  const size_t states = def.states.size();
  for (const Segment& s : e.segments) {
    for (size_t i = 0; i < states; ++i) {
      if (static_cast<size_t>(s.measured_states.cols()) != states ||
          !s.measured_states.col(static_cast<Eigen::Index>(i)).allFinite()) {
        throw InputError(e.spec.path, e.spec.fit.source_line, 0,
                         "stabilized output error feeds the measured states "
                         "back: state '" +
                             def.states[i].name + "' of segment " + s.name +
                             " has no channel (map it under channels:, or "
                             "use multiple_shooting: always)");
      }
    }
  }
  std::string why;
  const std::optional<Unit> per_second = ParseUnit("1/s", &why);
  FLIGHTID_CHECK(per_second.has_value());
  Experiment stabilized = e;
  for (size_t i = 0; i < states; ++i) {
    const DeclaredQuantity& x = def.states[i];
    DeclaredQuantity measured = x;
    measured.name = kMeasuredPrefix + x.name;
    def.inputs.push_back(measured);
    ParameterDeclaration k;
    k.name = kGainPrefix + x.name;
    k.unit_text = "1/s";
    k.unit = *per_second;
    k.where = x.where;
    k.value = gain;
    k.free = false;
    def.parameters.push_back(k);
    Parameter p;
    p.name = k.name;
    p.unit = "1/s";
    p.index = static_cast<int>(def.parameters.size()) - 1;
    p.value = gain;
    p.free = false;
    stabilized.parameters.Add(p);
    for (EquationText& equation : def.equations) {
      if (equation.target != x.name + "_dot") continue;
      equation.expression = "(" + equation.expression + ") + " + k.name + "*(" +
                            measured.name + " - " + x.name + ")";
    }
  }
  stabilized.model = CompileCheckedModel(std::move(def));
  for (Segment& s : stabilized.segments) {
    Eigen::MatrixXd inputs(s.inputs.rows(),
                           s.inputs.cols() + static_cast<Eigen::Index>(states));
    inputs << s.inputs, s.measured_states;
    s.inputs = std::move(inputs);
  }
  return stabilized;
}

FitSummary EstimateStabilizedOutputError(
    const Experiment& e,
    const ParameterSet& start,
    const OutputErrorOptions& options,
    const StabilizedOutputErrorOptions& stabilization) {
  const auto started = std::chrono::steady_clock::now();
  std::string why;
  if (!stabilization.IsValid(&why))
    throw InputError(e.spec.path, e.spec.fit.source_line, 0, "fit: " + why);
  double gain = stabilization.gain;
  if (gain == 0) {
    double unstable = LargestRealPart(e, start);
    try {
      const FitSummary regression = EstimateEquationError(e, start);
      unstable =
          std::max(unstable, LargestRealPart(e, regression.MovedTo(start)));
    } catch (const InputError&) {
      // Not linear in its parameters: the start model's roots alone.
    }
    gain = std::max(1.0, 2.0 * unstable);
  }
  Experiment stabilized = StabilizedExperiment(e, gain);
  OutputErrorOptions staged = options;
  staged.multiple_shooting = MultipleShootingMode::kNever;
  ParameterSet current = start;
  std::string stages;
  for (int stage = 0; stage < stabilization.stages; ++stage) {
    ParameterSet values = stabilized.parameters;
    for (int i = 0; i < current.size(); ++i)
      values.SetValue(current[i].name, current[i].value);
    for (int i = 0; i < values.size(); ++i) {
      if (values[i].name.rfind(kGainPrefix, 0) == 0) values[i].value = gain;
    }
    const FitSummary s = EstimateOutputError(stabilized, values, staged);
    current = s.MovedTo(current);
    stages +=
        (stages.empty() ? "" : ", ") + FormatNumber("%.3g", gain) +
        " 1/s (N/2 ln det R = " + FormatNumber("%.6g", OutputErrorCost(s)) +
        (s.converged() ? ")" : ", not converged)");
    gain /= stabilization.reduction;
  }
  FitSummary result = EstimateOutputError(e, current, options);
  result.method = FitMethod::kStabilizedOutputError;
  for (EstimatedParameter& est : result.estimates) {  // the user's start
    const int i = est.kind == ParameterKind::kModel ? start.Find(est.name) : -1;
    if (i >= 0) est.start = start[i].value;
  }
  result.warnings.insert(
      result.warnings.begin(),
      "stabilized output error: the measured states fed back with gains " +
          stages +
          ", then removed; the estimates and sigmas are those of "
          "plain output error from the last stage (N/2 ln det R = " +
          FormatNumber("%.6g", OutputErrorCost(result)) + ")");
  result.wall_time_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - started)
          .count();
  return result;
}

}  // namespace flightid
