#include "flightid/inputs/signals.h"

#include <algorithm>
#include <cmath>

namespace flightid {

namespace {
constexpr double kPi = 3.14159265358979323846;
}

bool SignalSpec::Check(std::string* why) const {
  auto fail = [why](const std::string& s) {
    if (why) *why = s;
    return false;
  };
  static const std::vector<std::string> kinds = {
      "step", "pulse", "doublet", "3211", "sweep", "log_sweep", "multisine"};
  if (std::find(kinds.begin(), kinds.end(), kind) == kinds.end()) {
    return fail("unknown signal '" + kind +
                "' (step, pulse, doublet, 3211, sweep, log_sweep, multisine)");
  }
  if (!(time_unit > 0)) return fail("time_unit must be positive");
  if ((kind == "sweep" || kind == "log_sweep" || kind == "multisine") &&
      !(f0 > 0 && f1 > f0 && duration > 0)) {
    return fail(
        "a sweep or multisine needs 0 < f0 < f1 and a positive duration");
  }
  if (kind == "multisine" && (harmonic_stride < 1 || harmonic_offset < 0)) {
    return fail("multisine harmonics need stride >= 1 and offset >= 0");
  }
  return true;
}

double TimeUnitFor3211(double wn) { return 1.6 / wn; }

double SignalValue(const SignalSpec& s, double t) {
  const double x = t - s.start;
  if (x < 0) return 0.0;
  const double T = s.time_unit, a = s.amplitude;
  if (s.kind == "step") return a;
  if (s.kind == "pulse") return x < T ? a : 0.0;
  if (s.kind == "doublet") return x < T ? a : (x < 2 * T ? -a : 0.0);
  if (s.kind == "3211") {
    if (x < 3 * T) return a;
    if (x < 5 * T) return -a;
    if (x < 6 * T) return a;
    if (x < 7 * T) return -a;
    return 0.0;
  }
  if (x > s.duration) return 0.0;
  if (s.kind == "sweep") {
    // Instantaneous frequency f0 + (f1 - f0) x / D: phase 2 pi (f0 x + (f1 -
    // f0) x^2 / (2 D)).
    return a * std::sin(2 * kPi *
                        (s.f0 * x + (s.f1 - s.f0) * x * x / (2 * s.duration)));
  }
  if (s.kind == "log_sweep") {
    // f(x) = f0 (f1/f0)^(x/D): phase 2 pi f0 D (r^(x/D) - 1) / ln r.
    const double r = s.f1 / s.f0;
    return a * std::sin(2 * kPi * s.f0 * s.duration *
                        (std::pow(r, x / s.duration) - 1) / std::log(r));
  }
  // Multisine on harmonics k of the base frequency 1/D within [f0, f1],
  // Schroeder phases.
  const double base = 1.0 / s.duration;
  std::vector<int> harmonics;
  for (int k = 1; k * base <= s.f1 + 1e-12; ++k) {
    if (k * base >= s.f0 - 1e-12 &&
        (k - s.harmonic_offset) % s.harmonic_stride == 0 &&
        k >= s.harmonic_offset) {
      harmonics.push_back(k);
    }
  }
  if (harmonics.empty()) return 0.0;
  const double M = static_cast<double>(harmonics.size());
  double sum = 0.0;
  for (size_t i = 0; i < harmonics.size(); ++i) {
    const double phase = -kPi * static_cast<double>((i + 1) * (i + 1)) / M;
    sum += std::cos(2 * kPi * harmonics[i] * base * x + phase);
  }
  // Equal power per harmonic, total amplitude scaled so the rms is a / sqrt(2).
  return a * sum / std::sqrt(M);
}

std::vector<double> SampleSignal(const SignalSpec& spec,
                                 double dt,
                                 int samples) {
  std::vector<double> v(static_cast<size_t>(samples));
  for (int k = 0; k < samples; ++k)
    v[static_cast<size_t>(k)] = SignalValue(spec, k * dt);
  return v;
}

double RelativePeakFactor(const std::vector<double>& v) {
  // RPF = (max - min) / (2 sqrt(2) rms): 1 for a single sinusoid (Klein &
  // Morelli 2006, sec. 9.3).
  if (v.empty()) return 0.0;
  double lo = v.front(), hi = v.front(), sum2 = 0;
  for (double x : v) {
    lo = std::min(lo, x);
    hi = std::max(hi, x);
    sum2 += x * x;
  }
  const double rms = std::sqrt(sum2 / static_cast<double>(v.size()));
  return rms > 0 ? (hi - lo) / (2.0 * std::sqrt(2.0) * rms) : 0.0;
}

}  // namespace flightid
