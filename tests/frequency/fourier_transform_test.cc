#include "flightid/frequency/fourier_transform.h"

#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <cstdio>
#include <random>

#include "flightid/core/error.h"
#include "test_util.h"

namespace flightid {
namespace {

using Complex = std::complex<double>;
const Complex kJ(0.0, 1.0);

// x(t) = e^{-sigma t} sin(w0 t) = (e^{l1 t} - e^{l2 t}) / 2j with
// l = -sigma +- j w0, so f(t) = x(t) e^{-j w t} = (e^{m1 t} - e^{m2 t}) / 2j
// with m_i = l_i - j w:
//   f^(n)(t) = (m1^n e^{m1 t} - m2^n e^{m2 t}) / 2j,
//   integral_0^T f dt = ((e^{m1 T} - 1)/m1 - (e^{m2 T} - 1)/m2) / 2j.
struct DampedSine {
  double sigma = 0.5, w0 = 3.0;
  double operator()(double t) const {
    return std::exp(-sigma * t) * std::sin(w0 * t);
  }
  Complex m1(double w) const { return Complex(-sigma, w0 - w); }
  Complex m2(double w) const { return Complex(-sigma, -w0 - w); }
  Complex Derivative(int n, double t, double w) const {
    const Complex a = m1(w), b = m2(w);
    return (std::pow(a, n) * std::exp(a * t) -
            std::pow(b, n) * std::exp(b * t)) /
           (2.0 * kJ);
  }
  Complex Integral(double T, double w) const {
    const Complex a = m1(w), b = m2(w);
    return ((std::exp(a * T) - 1.0) / a - (std::exp(b * T) - 1.0) / b) /
           (2.0 * kJ);
  }
  // max |x''''| <= |l|^4 (|Im(l^4 e^{l t})| <= |l|^4 e^{-sigma t}).
  double FourthDerivativeBound() const {
    return std::pow(std::abs(Complex(-sigma, w0)), 4);
  }
};

Eigen::MatrixXd Sampled(const DampedSine& x, double dt, Eigen::Index n) {
  Eigen::MatrixXd s(n, 1);
  for (Eigen::Index k = 0; k < n; ++k) s(k, 0) = x(static_cast<double>(k) * dt);
  return s;
}

FourierTransformOptions WithRule(FourierRule rule) {
  FourierTransformOptions o;
  o.rule = rule;
  return o;
}

// Trapezoidal and Euler rules against the Euler-Maclaurin expansion
// (fourier_transform.h): after its leading term the error left is the
// dt^4/720 [f'''(T) - f'''(0)] term plus O(dt^6 f^(5)); with |m| dt <= 0.33
// here the O(dt^6) part is below (|m| dt)^2 / 42 < 0.3 % of the dt^4 term, so
// twice the dt^4 term bounds what is left. The leading terms are what the
// rules are known to make: this checks that the implementation makes exactly
// those and nothing else.
TEST(FiniteFourierTransform,
     TrapezoidalAndEulerErrorsAreTheEulerMaclaurinTerms) {
  const DampedSine x;
  const double dt = 0.01;
  const Eigen::Index n = 1001;
  const double T = static_cast<double>(n - 1) * dt;
  const Eigen::VectorXd w = Eigen::VectorXd::LinSpaced(60, 0.1, 30.0);
  const Eigen::MatrixXd s = Sampled(x, dt, n);
  const Eigen::MatrixXcd trap =
      FiniteFourierTransform(s, dt, w, WithRule(FourierRule::kTrapezoidal));
  const Eigen::MatrixXcd euler =
      FiniteFourierTransform(s, dt, w, WithRule(FourierRule::kEuler));
  double worst_trap = 0, worst_euler = 0;
  for (Eigen::Index m = 0; m < w.size(); ++m) {
    const Complex exact = x.Integral(T, w[m]);
    const Complex lead2 =
        dt * dt / 12.0 * (x.Derivative(1, T, w[m]) - x.Derivative(1, 0, w[m]));
    const double next4 =
        dt * dt * dt * dt / 720.0 *
        std::abs(x.Derivative(3, T, w[m]) - x.Derivative(3, 0, w[m]));
    const double bound = 2.0 * next4 + 1e-14;
    const double e_trap = std::abs(trap(m, 0) - exact - lead2);
    const Complex lead1 =
        0.5 * dt * (x.Derivative(0, 0, w[m]) + x.Derivative(0, T, w[m]));
    const double e_euler = std::abs(euler(m, 0) - exact - lead1 - lead2);
    EXPECT_LE(e_trap, bound) << "w = " << w[m];
    EXPECT_LE(e_euler, bound) << "w = " << w[m];
    worst_trap = std::max(worst_trap, e_trap / bound);
    worst_euler = std::max(worst_euler, e_euler / bound);
  }
  std::printf("  remainder / bound: trapezoidal %.3f, Euler %.3f\n", worst_trap,
              worst_euler);
}

// The cubic rule's error is that of piecewise cubic interpolation of x:
// |x - p| <= max|x''''| / 4! max |prod_i (t - t_i)| <= dt^4 max|x''''| / 24 on
// every interval (the end intervals are the worst, nodes 0..3: max of
// |s(s-1)(s-2)(s-3)| on [0, 1] is 1), and |e^{-j w t}| = 1, so
// |X_cubic - X| <= dt^4 T max|x''''| / 24 at every frequency up to Nyquist.
// Halving dt divides the error by at least about 16 (fourth order; here more,
// since the worst frequency's error has cancellations that depend on dt).
TEST(FiniteFourierTransform, CubicRuleIsFourthOrderUpToNyquist) {
  const DampedSine x;
  const double T = 10.0;
  double previous_error = 0;
  for (double dt : {0.04, 0.02}) {
    const Eigen::Index n = static_cast<Eigen::Index>(std::lround(T / dt)) + 1;
    const double nyquist = M_PI / dt;
    const Eigen::VectorXd w =
        Eigen::VectorXd::LinSpaced(80, 0.05, 0.95 * nyquist);
    const Eigen::MatrixXcd cubic = FiniteFourierTransform(
        Sampled(x, dt, n), dt, w, WithRule(FourierRule::kCubic));
    const Eigen::MatrixXcd trap = FiniteFourierTransform(
        Sampled(x, dt, n), dt, w, WithRule(FourierRule::kTrapezoidal));
    const double bound = std::pow(dt, 4) * T * x.FourthDerivativeBound() / 24.0;
    double worst = 0, worst_trap = 0;
    for (Eigen::Index m = 0; m < w.size(); ++m) {
      const Complex exact = x.Integral(T, w[m]);
      worst = std::max(worst, std::abs(cubic(m, 0) - exact));
      worst_trap = std::max(worst_trap, std::abs(trap(m, 0) - exact));
    }
    std::printf(
        "  dt %.3f s: cubic error %.3g (bound %.3g), trapezoidal %.3g\n", dt,
        worst, bound, worst_trap);
    EXPECT_LE(worst, bound);
    // Near Nyquist the trapezoidal rule is far worse (the point of the rule).
    EXPECT_GT(worst_trap, 100.0 * worst);
    if (previous_error > 0) {
      EXPECT_GT(previous_error / worst, 12.0);
    }
    previous_error = worst;
  }
}

// Cubic interpolation reproduces a cubic, so the rule is exact to rounding for
// x = 1 + 2 t - 0.3 t^2 + 0.05 t^3:
//   I_n = integral_0^T t^n e^{-jwt} dt
//       = (T^n e^{-jwT} - 0^n) / (-jw) + n I_{n-1} / (jw).
TEST(FiniteFourierTransform, CubicRuleIsExactForCubics) {
  const double dt = 0.05, T = 5.0;
  const Eigen::Index n = 101;
  const double c[4] = {1.0, 2.0, -0.3, 0.05};
  Eigen::MatrixXd s(n, 1);
  for (Eigen::Index k = 0; k < n; ++k) {
    const double t = static_cast<double>(k) * dt;
    s(k, 0) = c[0] + t * (c[1] + t * (c[2] + t * c[3]));
  }
  const Eigen::VectorXd w = Eigen::VectorXd::LinSpaced(40, 0.3, 60.0);
  const Eigen::MatrixXcd X =
      FiniteFourierTransform(s, dt, w, WithRule(FourierRule::kCubic));
  for (Eigen::Index m = 0; m < w.size(); ++m) {
    const Complex jw = kJ * w[m], e = std::exp(-jw * T);
    Complex I = (e - 1.0) / (-jw), exact = c[0] * I;
    for (int p = 1; p <= 3; ++p) {
      I = std::pow(T, p) * e / (-jw) + static_cast<double>(p) * I / jw;
      exact += c[p] * I;
    }
    EXPECT_LE(std::abs(X(m, 0) - exact), 1e-11 * std::abs(exact) + 1e-13)
        << "w = " << w[m];
  }
}

// The cubic end corrections switch from the closed forms to their series at
// theta = 0.1: the rule's error (against the exact integral) must be
// continuous there. Both forms hold the corrections to about 4e-11, and they
// weigh four samples of about 0.03 times dt: 1e-13 covers that and the
// change of the error over the 2e-7 rad/s between the two frequencies.
TEST(FiniteFourierTransform, CubicWeightsAreContinuousAtTheSeriesSwitch) {
  const DampedSine x;
  const double dt = 0.01, T = 10.0;
  const Eigen::MatrixXd s = Sampled(x, dt, 1001);
  Eigen::VectorXd w(2);
  w << (0.1 - 1e-9) / dt, (0.1 + 1e-9) / dt;
  const Eigen::MatrixXcd X =
      FiniteFourierTransform(s, dt, w, WithRule(FourierRule::kCubic));
  const Complex below = X(0, 0) - x.Integral(T, w[0]);
  const Complex above = X(1, 0) - x.Integral(T, w[1]);
  EXPECT_LE(std::abs(below - above), 1e-13);
}

// Chirp-z and the recursion compute the same sums (to rounding) on a grid that
// is not the FFT bins.
TEST(FiniteFourierTransform, ChirpZMatchesTheRecursion) {
  std::mt19937 rng(testing::Seed());
  std::normal_distribution<double> normal;
  const Eigen::Index n = 3000;
  Eigen::MatrixXd s(n, 3);
  for (Eigen::Index k = 0; k < n; ++k)
    for (int c = 0; c < 3; ++c) s(k, c) = normal(rng);
  FrequencyBand band;
  band.min_frequency_rad_per_s = 0.37;
  band.max_frequency_rad_per_s = 40.0;
  band.spacing_rad_per_s = 0.1234;
  const Eigen::VectorXd w = band.Frequencies();
  FourierTransformOptions direct, chirp;
  direct.evaluation = FourierEvaluation::kRecursion;
  chirp.evaluation = FourierEvaluation::kChirpZ;
  for (FourierRule rule :
       {FourierRule::kEuler, FourierRule::kTrapezoidal, FourierRule::kCubic}) {
    direct.rule = chirp.rule = rule;
    const Eigen::MatrixXcd a = FiniteFourierTransform(s, 0.01, w, direct);
    const Eigen::MatrixXcd b = FiniteFourierTransform(s, 0.01, w, chirp);
    // Rounding of n-term sums of unit-variance terms: about sqrt(n) eps per
    // term on a result of size sqrt(n); 1e-10 of the largest is ample.
    EXPECT_LE((a - b).cwiseAbs().maxCoeff(), 1e-10 * a.cwiseAbs().maxCoeff())
        << ToString(rule);
  }
}

TEST(FiniteFourierTransform, DetrendRemovesMeanAndLine) {
  const Eigen::Index n = 200;
  Eigen::MatrixXd s(n, 1);
  for (Eigen::Index k = 0; k < n; ++k)
    s(k, 0) = 3.0 - 0.02 * static_cast<double>(k);
  EXPECT_LE(Detrended(s, Detrend::kLine).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_NEAR(Detrended(s, Detrend::kMean).mean(), 0.0, 1e-12);
  FourierTransformOptions o;
  o.detrend = Detrend::kLine;
  const Eigen::VectorXd w = Eigen::VectorXd::LinSpaced(5, 1.0, 5.0);
  EXPECT_LE(FiniteFourierTransform(s, 0.02, w, o).cwiseAbs().maxCoeff(), 1e-12);
  Detrend d;
  EXPECT_TRUE(DetrendFromString("line", &d));
  EXPECT_EQ(d, Detrend::kLine);
  EXPECT_FALSE(DetrendFromString("quadratic", &d));
}

TEST(FiniteFourierTransform, BandAndInputChecks) {
  FrequencyBand band;
  band.min_frequency_rad_per_s = 1.0;
  band.max_frequency_rad_per_s = 2.0;
  band.spacing_rad_per_s = 0.25;
  EXPECT_EQ(band.Frequencies().size(), 5);
  EXPECT_DOUBLE_EQ(band.Frequencies()[4], 2.0);
  std::string why;
  band.spacing_rad_per_s = 0.0;
  EXPECT_FALSE(band.IsValid(&why));
  EXPECT_NE(why.find("spacing_rad_per_s"), std::string::npos);
  const FrequencyBand record =
      FrequencyBand::WithRecordResolution(0.5, 10.0, 20.0);
  EXPECT_NEAR(record.spacing_rad_per_s, 2 * M_PI / 20.0, 1e-15);
  EXPECT_GE(record.min_frequency_rad_per_s, 0.5);
  const Eigen::MatrixXd s = Eigen::MatrixXd::Ones(3, 1);
  const Eigen::VectorXd w = Eigen::VectorXd::Ones(1);
  EXPECT_NE(testing::MessageOf<InputError>([&] {
              FiniteFourierTransform(s, 0.0, w);
            }).find("sample period"),
            std::string::npos);
  EXPECT_NE(testing::MessageOf<InputError>([&] {
              FiniteFourierTransform(s, 0.1, w, WithRule(FourierRule::kCubic));
            }).find("too few"),
            std::string::npos);
  Eigen::VectorXd uneven(3);
  uneven << 1.0, 2.0, 4.0;
  FourierTransformOptions chirp;
  chirp.evaluation = FourierEvaluation::kChirpZ;
  EXPECT_NE(testing::MessageOf<InputError>([&] {
              FiniteFourierTransform(Eigen::MatrixXd::Ones(10, 1), 0.1, uneven,
                                     chirp);
            }).find("uniform"),
            std::string::npos);
}

}  // namespace
}  // namespace flightid
