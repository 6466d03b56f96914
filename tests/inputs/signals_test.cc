#include "flightid/inputs/signals.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <complex>
#include <vector>

namespace flightid {
namespace {

constexpr double kPi = 3.14159265358979323846;

TEST(Signals, ThreeTwoOneOneAndDoubletShapes) {
  SignalSpec s;
  s.kind = "3211";
  s.start = 1.0, s.time_unit = 0.5, s.amplitude = 2.0;
  EXPECT_EQ(SignalValue(s, 0.99), 0.0);
  EXPECT_EQ(SignalValue(s, 1.0), 2.0);
  EXPECT_EQ(SignalValue(s, 2.49), 2.0);   // 3 units
  EXPECT_EQ(SignalValue(s, 2.51), -2.0);  // 2 units
  EXPECT_EQ(SignalValue(s, 3.51), 2.0);   // 1 unit
  EXPECT_EQ(SignalValue(s, 4.01), -2.0);  // 1 unit
  EXPECT_EQ(SignalValue(s, 4.51), 0.0);
  s.kind = "doublet";
  EXPECT_EQ(SignalValue(s, 1.2), 2.0);
  EXPECT_EQ(SignalValue(s, 1.7), -2.0);
  EXPECT_EQ(SignalValue(s, 2.1), 0.0);
  EXPECT_NEAR(TimeUnitFor3211(1.6), 1.0, 1e-15);
}

// The instantaneous frequency of the linear sweep goes from f0 to f1: count
// zero crossings in the first and last second.
TEST(Signals, LinearSweepCoversTheBand) {
  SignalSpec s;
  s.kind = "sweep";
  s.f0 = 0.2, s.f1 = 2.0, s.duration = 30, s.amplitude = 1;
  auto crossings = [&](double a, double b) {
    int n = 0;
    double prev = SignalValue(s, a);
    for (double t = a + 1e-3; t <= b; t += 1e-3) {
      const double v = SignalValue(s, t);
      n += (prev < 0) != (v < 0);
      prev = v;
    }
    return n;
  };
  // Phase 2 pi (f0 t + (f1 - f0) t^2 / 2D): 1.75 cycles in the first 5 s (3.5
  // crossings), 1.97 cycles in the last second (3.9 crossings).
  EXPECT_NEAR(crossings(0.0, 5.0), 3.5, 1.0);
  EXPECT_NEAR(crossings(29.0, 30.0), 3.94, 1.0);
}

// Schroeder phases keep the relative peak factor of a flat-spectrum multisine
// low (a random or zero-phase sum of M cosines reaches sqrt(2M)/2...); and
// inputs on interleaved harmonics are orthogonal over the record.
TEST(Signals, SchroederMultisinesAreFlatAndOrthogonal) {
  SignalSpec a;
  a.kind = "multisine";
  a.f0 = 0.1, a.f1 = 2.0, a.duration = 20, a.amplitude = 1,
  a.harmonic_stride = 2, a.harmonic_offset = 2;
  SignalSpec b = a;
  b.harmonic_offset = 3;
  const double dt = 0.01;
  const int n = 2000;  // one base period
  const auto va = SampleSignal(a, dt, n), vb = SampleSignal(b, dt, n);
  EXPECT_LT(RelativePeakFactor(va), 1.8);
  double dot = 0, na = 0, nb = 0;
  for (int k = 0; k < n; ++k)
    dot += va[k] * vb[k], na += va[k] * va[k], nb += vb[k] * vb[k];
  EXPECT_LT(std::abs(dot) / std::sqrt(na * nb), 1e-9);
  // A single sinusoid has RPF 1 by definition.
  std::vector<double> sine;
  for (int k = 0; k < 1000; ++k) sine.push_back(std::sin(2 * kPi * k / 100.0));
  EXPECT_NEAR(RelativePeakFactor(sine), 1.0, 1e-3);
}

TEST(Signals, CheckRejectsBadSpecs) {
  SignalSpec s;
  std::string why;
  s.kind = "chirp";
  EXPECT_FALSE(s.Check(&why));
  EXPECT_NE(why.find("unknown signal 'chirp'"), std::string::npos);
  s.kind = "sweep";
  s.f0 = 2, s.f1 = 1;
  EXPECT_FALSE(s.Check(&why));
}

// The DFT coefficient of samples v at harmonic k of a period of N samples.
std::complex<double> Bin(const std::vector<double>& v, int k) {
  std::complex<double> sum = 0;
  const double N = static_cast<double>(v.size());
  for (size_t n = 0; n < v.size(); ++n)
    sum += v[n] * std::polar(1.0, -2 * kPi * k * static_cast<double>(n) / N);
  return sum;
}

// Peak-factor minimization changes the phases only: each input keeps its
// harmonics with equal amplitudes and no power elsewhere, so inputs on
// interleaved harmonics stay orthogonal over the period, and the relative peak
// factor drops below Schroeder's.
TEST(Signals, MinimizedPeakFactorKeepsTheSpectrum) {
  const double dt = 0.02;
  const int N = 1000;  // one 20 s period
  std::vector<std::vector<double>> inputs;
  for (int i = 0; i < 3; ++i) {
    SignalSpec s;
    s.kind = "multisine";
    s.f0 = 0.1, s.f1 = 2.0, s.duration = 20.0, s.amplitude = 1.0;
    s.harmonic_offset = 2 + i, s.harmonic_stride = 3;
    const double schroeder = RelativePeakFactor(SampleSignal(s, dt, N));
    s.phases = MinimizePeakFactor(s, dt);
    ASSERT_TRUE(s.Check(nullptr));
    const std::vector<double> v = SampleSignal(s, dt, N);
    EXPECT_LT(RelativePeakFactor(v), schroeder - 0.05) << "input " << i;
    EXPECT_GE(RelativePeakFactor(v), 1.0);  // no signal of these bins beats it
    const std::vector<int> h = MultisineHarmonics(s);
    // Amplitude a / sqrt(M) per harmonic (rms a / sqrt(2)): |bin| = N/2 of it.
    const double want = 0.5 * N / std::sqrt(static_cast<double>(h.size()));
    for (int k = 1; k < N / 2; ++k) {
      const bool excited = std::find(h.begin(), h.end(), k) != h.end();
      EXPECT_NEAR(std::abs(Bin(v, k)), excited ? want : 0.0, 1e-9 * N)
          << "input " << i << ", harmonic " << k;
    }
    inputs.push_back(v);
  }
  for (int i = 0; i < 3; ++i) {
    for (int j = i + 1; j < 3; ++j) {
      double dot = 0;
      for (int n = 0; n < N; ++n) dot += inputs[i][n] * inputs[j][n];
      EXPECT_NEAR(dot / N, 0.0, 1e-12) << i << " and " << j;
    }
  }
}

// A sinusoid over T has the half-power main lobe of the rectangular window,
// 0.886 / T wide (Harris, Proc. IEEE 66(1), 1978, table 1), sampled on the
// band's grid of 1 / (4 T).
TEST(Signals, HalfPowerBandOfASinusoid) {
  const double dt = 0.02, T = 20.0;
  std::vector<double> v;
  for (int n = 0; n < 1000; ++n) v.push_back(std::sin(2 * kPi * 1.0 * n * dt));
  const FrequencyBand band = HalfPowerBand(v, dt);
  EXPECT_NEAR(band.low, 1.0, 0.443 / T + 0.25 / T);
  EXPECT_NEAR(band.high, 1.0, 0.443 / T + 0.25 / T);
  EXPECT_LT(band.low, 1.0);
  EXPECT_GT(band.high, 1.0);
}

TEST(Signals, OffsetAndLength) {
  SignalSpec s;
  s.kind = "3211";
  s.time_unit = 0.5, s.amplitude = 1.0, s.offset = -0.02, s.start = 1.0;
  EXPECT_EQ(SignalValue(s, 0.0), -0.02);  // the trim value before the start
  EXPECT_EQ(SignalValue(s, 1.1), 0.98);
  EXPECT_EQ(SignalLength(s), 3.5);
}

}  // namespace
}  // namespace flightid
