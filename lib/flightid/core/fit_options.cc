#include "flightid/core/fit_options.h"

#include <cmath>

#include "flightid/core/enum_names.h"
#include "flightid/core/error.h"

namespace flightid {

namespace {
constexpr EnumName<FitMethod> kMethods[] = {
    {FitMethod::kOutputError, "output_error"},
    {FitMethod::kEquationError, "equation_error"},
    {FitMethod::kStepwiseRegression, "stepwise_regression"},
    {FitMethod::kFilterError, "filter_error"},
    {FitMethod::kStabilizedOutputError, "stabilized_output_error"},
    {FitMethod::kFrequencyEquationError, "frequency_equation_error"},
    {FitMethod::kFrequencyOutputError, "frequency_output_error"},
    {FitMethod::kFlightPathReconstruction, "flight_path_reconstruction"},
};
constexpr EnumName<StartValues> kStarts[] = {
    {StartValues::kModel, "model"},
    {StartValues::kEquationError, "equation_error"},
};
constexpr EnumName<InitialStateMode> kInitialStates[] = {
    {InitialStateMode::kFirstSample, "first_sample"},
    {InitialStateMode::kEstimate, "estimate"},
};
constexpr EnumName<InputInterpolation> kInterpolations[] = {
    {InputInterpolation::kLinear, "linear"},
    {InputInterpolation::kZeroOrderHold, "zoh"},
};
constexpr EnumName<RobustLoss> kLosses[] = {
    {RobustLoss::kNone, "none"},
    {RobustLoss::kHuber, "huber"},
    {RobustLoss::kCauchy, "cauchy"},
};
constexpr EnumName<MultipleShootingMode> kShooting[] = {
    {MultipleShootingMode::kNever, "never"},
    {MultipleShootingMode::kAuto, "auto"},
    {MultipleShootingMode::kAlways, "always"},
};
}  // namespace

std::string ToString(FitMethod v) { return NameOf(kMethods, v); }
bool FromString(std::string_view s, FitMethod* v) {
  return ValueOf(kMethods, s, v);
}
std::string ValidNames(FitMethod) { return NamesOf(kMethods); }
bool IsFrequencyDomain(FitMethod method) {
  return method == FitMethod::kFrequencyEquationError ||
         method == FitMethod::kFrequencyOutputError;
}

std::string ToString(StartValues v) { return NameOf(kStarts, v); }
bool FromString(std::string_view s, StartValues* v) {
  return ValueOf(kStarts, s, v);
}
std::string ValidNames(StartValues) { return NamesOf(kStarts); }

std::string ToString(InitialStateMode v) { return NameOf(kInitialStates, v); }
bool FromString(std::string_view s, InitialStateMode* v) {
  return ValueOf(kInitialStates, s, v);
}
std::string ValidNames(InitialStateMode) { return NamesOf(kInitialStates); }

std::string ToString(InputInterpolation v) {
  return NameOf(kInterpolations, v);
}
bool FromString(std::string_view s, InputInterpolation* v) {
  return ValueOf(kInterpolations, s, v);
}
std::string ValidNames(InputInterpolation) { return NamesOf(kInterpolations); }

std::string ToString(RobustLoss v) { return NameOf(kLosses, v); }
bool FromString(std::string_view s, RobustLoss* v) {
  return ValueOf(kLosses, s, v);
}
std::string ValidNames(RobustLoss) { return NamesOf(kLosses); }

std::string ToString(MultipleShootingMode v) { return NameOf(kShooting, v); }
bool FromString(std::string_view s, MultipleShootingMode* v) {
  return ValueOf(kShooting, s, v);
}
std::string ValidNames(MultipleShootingMode) { return NamesOf(kShooting); }

bool FitOptions::IsValid(std::string* why) const {
  auto fail = [why](const std::string& s) {
    if (why) *why = s;
    return false;
  };
  if (max_iterations < 1) return fail("max_iterations must be at least 1");
  if (!(convergence > 0 && convergence < 1))
    return fail("convergence must be in (0, 1)");
  if (!(resample_hz >= 0) || !std::isfinite(resample_hz))
    return fail("resample_hz must be positive (0 = off)");
  if (!(robust_scale >= 0)) return fail("robust_scale must be positive");
  if (robust_loss != RobustLoss::kNone && !estimate_noise)
    return fail(
        "a robust loss reweights between noise relaxations: it needs the "
        "noise covariance estimated (fit: noise: estimate)");
  if (!(f_in > 0) || !(f_out > 0))
    return fail("f_in and f_out are partial F thresholds: > 0");
  if (f_out > f_in)
    return fail(
        "f_out must not exceed f_in, or a term could enter and leave forever");
  if (!(shooting_interval_s > 0) || !std::isfinite(shooting_interval_s))
    return fail("shooting_interval must be positive (s)");
  const bool band_given = band_min_hz != 0.0 || band_max_hz != 0.0;
  if (!(band_min_hz >= 0) || !std::isfinite(band_max_hz) ||
      (band_given && !(band_min_hz < band_max_hz)))
    return fail("band must be [f0, f1] in Hz with 0 <= f0 < f1");
  if (!(frequency_spacing_hz >= 0) || !std::isfinite(frequency_spacing_hz))
    return fail(
        "frequency_spacing must be positive (Hz; 0 = the record resolution)");
  if (IsFrequencyDomain(method) && !has_band())
    return fail("method " + ToString(method) +
                " needs the frequency band: band: [f0, f1] (Hz)");
  for (const auto& [name, variance] : noise_variance) {
    if (!(variance > 0))
      return fail("the noise variance of " + name + " must be positive");
  }
  // Filter error.
  if (method == FitMethod::kFilterError) {
    if (robust_loss != RobustLoss::kNone)
      return fail("robust_loss is an output-error option, not filter_error's");
  } else if (!process_noise.empty()) {
    return fail("process_noise is an option of method filter_error");
  }
  for (const auto& [name, start] : process_noise_start) {
    if (!(start >= 0) || !std::isfinite(start))
      return fail("the process noise of " + name +
                  " must be a finite value >= 0 ((state unit)/sqrt(s))");
  }
  return true;
}

Eigen::VectorXd FitOptions::FixedNoiseVariances(
    const std::vector<std::string>& fitted_outputs,
    const std::string& experiment_file) const {
  Eigen::VectorXd r(static_cast<Eigen::Index>(fitted_outputs.size()));
  for (size_t j = 0; j < fitted_outputs.size(); ++j) {
    const auto it = noise_variance.find(fitted_outputs[j]);
    if (it == noise_variance.end())
      throw InputError(experiment_file, source_line, 0,
                       "fit: noise: gives no variance for output '" +
                           fitted_outputs[j] + "'");
    r[static_cast<Eigen::Index>(j)] = it->second;
  }
  return r;
}

}  // namespace flightid
