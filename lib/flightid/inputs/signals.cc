#include "flightid/inputs/signals.h"

#include <ceres/ceres.h>

#include <algorithm>
#include <cmath>
#include <utility>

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
  if (kind == "multisine" && MultisineHarmonics(*this).empty()) {
    return fail(
        "the multisine has no harmonic of 1/duration in [f0, f1]: lengthen "
        "the duration or widen the band");
  }
  if (!phases.empty() && phases.size() != MultisineHarmonics(*this).size()) {
    return fail("the multisine has " +
                std::to_string(MultisineHarmonics(*this).size()) +
                " harmonics but " + std::to_string(phases.size()) + " phases");
  }
  return true;
}

std::vector<int> MultisineHarmonics(const SignalSpec& s) {
  const double base = 1.0 / s.duration;
  std::vector<int> harmonics;
  for (int k = 1; k * base <= s.f1 + 1e-12; ++k) {
    if (k * base >= s.f0 - 1e-12 && k >= s.harmonic_offset &&
        (k - s.harmonic_offset) % s.harmonic_stride == 0) {
      harmonics.push_back(k);
    }
  }
  return harmonics;
}

namespace {

// Schroeder's phases phi_i = -pi i^2 / M, i = 1..M (Schroeder, IEEE Trans.
// Inf. Theory 16, 1970).
std::vector<double> SchroederPhases(size_t M) {
  std::vector<double> phases(M);
  for (size_t i = 0; i < M; ++i)
    phases[i] =
        -kPi * static_cast<double>((i + 1) * (i + 1)) / static_cast<double>(M);
  return phases;
}

}  // namespace

namespace {

// The p-norm surrogate of the peak, log((1/N) sum_n u_n^q) / q with u the
// multisine normalized to unit rms, as a function of the phases, with its
// gradient; as q grows it tends to log max |u_n|.
class PeakNorm : public ceres::FirstOrderFunction {
 public:
  PeakNorm(std::vector<double> frequencies, double dt, int samples, int q)
      : w_(std::move(frequencies)), dt_(dt), N_(samples), q_(q) {}
  int NumParameters() const override { return static_cast<int>(w_.size()); }
  bool Evaluate(const double* phases,
                double* cost,
                double* gradient) const override {
    const size_t M = w_.size();
    const double scale = 1.0 / std::sqrt(0.5 * static_cast<double>(M));
    double f = 0;
    std::vector<double> g(M, 0.0);
    for (int n = 0; n < N_; ++n) {
      double u = 0;
      for (size_t i = 0; i < M; ++i) u += std::cos(w_[i] * n * dt_ + phases[i]);
      u *= scale;
      const double u_q1 = std::pow(u, q_ - 1);
      f += u_q1 * u;
      if (gradient) {
        for (size_t i = 0; i < M; ++i)
          g[i] -= q_ * u_q1 * std::sin(w_[i] * n * dt_ + phases[i]) * scale;
      }
    }
    if (!(f > 0)) return false;
    *cost = std::log(f / N_) / q_;
    if (gradient) {
      for (size_t i = 0; i < M; ++i) gradient[i] = g[i] / (f * q_);
    }
    return true;
  }

 private:
  std::vector<double> w_;
  double dt_;
  int N_, q_;
};

}  // namespace

std::vector<double> MinimizePeakFactor(const SignalSpec& spec,
                                       double dt,
                                       int iterations) {
  const std::vector<int> harmonics = MultisineHarmonics(spec);
  const size_t M = harmonics.size();
  std::vector<double> phases = SchroederPhases(M), best = phases;
  const int N = std::max(8, static_cast<int>(std::lround(spec.duration / dt)));
  const double w0 = 2 * kPi / spec.duration;
  std::vector<double> u(static_cast<size_t>(N));
  auto synthesize = [&](const std::vector<double>& ph) {
    for (int n = 0; n < N; ++n) {
      double sum = 0;
      for (size_t i = 0; i < M; ++i)
        sum += std::cos(w0 * harmonics[i] * n * dt + ph[i]);
      u[static_cast<size_t>(n)] = sum;
    }
    return RelativePeakFactor(u);
  };
  double best_rpf = synthesize(phases);
  // 1. Time-frequency swapping: clip at a level between the rms and the peak,
  // keep the phases of the clipped signal's harmonics (its DFT bins).
  for (int it = 0; it < iterations; ++it) {
    double peak = 0, rms = 0;
    for (double v : u) {
      peak = std::max(peak, std::abs(v));
      rms += v * v;
    }
    rms = std::sqrt(rms / N);
    const double level = rms + 0.6 * (peak - rms);
    for (double& v : u) v = std::max(-level, std::min(level, v));
    for (size_t i = 0; i < M; ++i) {
      double re = 0, im = 0;
      for (int n = 0; n < N; ++n) {
        const double a = w0 * harmonics[i] * n * dt;
        re += u[static_cast<size_t>(n)] * std::cos(a);
        im -= u[static_cast<size_t>(n)] * std::sin(a);
      }
      phases[i] = std::atan2(im, re);
    }
    const double rpf = synthesize(phases);
    if (rpf < best_rpf) best_rpf = rpf, best = phases;
  }
  // 2. From the best of those, descend on the p-norm of the signal with a
  // growing exponent (L-BFGS): a smooth path to the smallest peak.
  std::vector<double> frequencies;
  for (int k : harmonics) frequencies.push_back(w0 * k);
  phases = best;
  for (int q : {8, 16, 32, 64, 128}) {
    ceres::GradientProblem problem(new PeakNorm(frequencies, dt, N, q));
    ceres::GradientProblemSolver::Options options;
    options.max_num_iterations = 200;
    options.logging_type = ceres::SILENT;
    ceres::GradientProblemSolver::Summary summary;
    ceres::Solve(options, problem, phases.data(), &summary);
    const double rpf = synthesize(phases);
    if (rpf < best_rpf) best_rpf = rpf, best = phases;
  }
  return best;
}

double TimeUnitFor3211(double wn) { return 1.6 / wn; }

double SignalLength(const SignalSpec& s) {
  if (s.kind == "step") return s.time_unit;  // constant after the start
  if (s.kind == "pulse") return s.time_unit;
  if (s.kind == "doublet") return 2 * s.time_unit;
  if (s.kind == "3211") return 7 * s.time_unit;
  return s.duration;
}

namespace {

double Shape(const SignalSpec& s, double t) {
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
  // Schroeder phases unless given.
  const double base = 1.0 / s.duration;
  const std::vector<int> harmonics = MultisineHarmonics(s);
  if (harmonics.empty()) return 0.0;
  const std::vector<double> phases =
      s.phases.empty() ? SchroederPhases(harmonics.size()) : s.phases;
  double sum = 0.0;
  for (size_t i = 0; i < harmonics.size(); ++i)
    sum += std::cos(2 * kPi * harmonics[i] * base * x + phases[i]);
  // Equal power per harmonic, total amplitude scaled so the rms is a / sqrt(2).
  return a * sum / std::sqrt(static_cast<double>(harmonics.size()));
}

}  // namespace

double AmplitudeForPeak(SignalSpec s, double peak, double step) {
  s.amplitude = 1.0, s.offset = 0.0;
  const double length = SignalLength(s);
  double largest = 0;
  for (double t = 0; t <= length; t += step)
    largest = std::max(largest, std::abs(SignalValue(s, s.start + t)));
  return largest > 0 ? peak / largest : 0.0;
}

double SignalValue(const SignalSpec& s, double t) {
  return s.offset + Shape(s, t);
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

FrequencyBand HalfPowerBand(const std::vector<double>& v, double dt) {
  const size_t N = v.size();
  if (N < 2) return {};
  const double df = 1.0 / (4.0 * static_cast<double>(N) * dt),
               nyquist = 0.5 / dt;
  std::vector<double> energy;
  for (double f = 0; f <= nyquist + 1e-12; f += df) {
    double re = 0, im = 0;
    // The rotation by 2 pi f dt per sample, as a recurrence.
    const double c = std::cos(2 * kPi * f * dt), s = std::sin(2 * kPi * f * dt);
    double cr = 1, ci = 0;
    for (size_t n = 0; n < N; ++n) {
      re += v[n] * cr;
      im -= v[n] * ci;
      const double next = cr * c - ci * s;
      ci = cr * s + ci * c;
      cr = next;
    }
    energy.push_back(re * re + im * im);
  }
  const double top = *std::max_element(energy.begin(), energy.end());
  if (!(top > 0)) return {};
  FrequencyBand band{-1, 0};
  for (size_t j = 0; j < energy.size(); ++j) {
    if (energy[j] >= 0.5 * top) {
      if (band.low < 0) band.low = static_cast<double>(j) * df;
      band.high = static_cast<double>(j) * df;
    }
  }
  return band;
}

}  // namespace flightid
