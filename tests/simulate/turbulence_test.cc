// Dryden turbulence (flightid/simulate/turbulence.h) against MIL-F-8785C: the
// forming filters carry the spectra of the specification (checked by
// integrating the specification's spectra numerically), the discrete
// histories have the specified variances and correlation, and a seed fixes
// the history; the model file with the Dryden gust states has the time
// constants of the bundled turbulence flight's filters.
#include "flightid/simulate/turbulence.h"

#include <gtest/gtest.h>

#include <cmath>
#include <complex>

#include "flightid/core/error.h"
#include "flightid/io/model_file.h"
#include "test_util.h"

namespace flightid {
namespace {

constexpr double kPi = 3.14159265358979323846;

DrydenTurbulence Field() {
  DrydenTurbulence t;
  t.airspeed = 100.0;
  t.sigma_u = 2.0, t.sigma_v = 1.6, t.sigma_w = 1.2;
  t.length_u = 300.0, t.length_v = 250.0, t.length_w = 150.0;
  t.span = 14.5;
  return t;
}

// The one-sided spectra of MIL-F-8785C 3.7.2 per rad/s of temporal frequency,
// as the specification writes them (not from the filters).
double Spectrum(const DrydenTurbulence& t, int component, double w) {
  const double V = t.airspeed, b = t.span;
  auto lateral = [&](double sigma, double L) {
    const double x = L * w / V;
    return sigma * sigma * L / (kPi * V) * (1 + 3 * x * x) /
           ((1 + x * x) * (1 + x * x));
  };
  switch (component) {
    case 0: {
      const double x = t.length_u * w / V;
      return t.sigma_u * t.sigma_u * 2 * t.length_u / (kPi * V) / (1 + x * x);
    }
    case 1:
      return lateral(t.sigma_v, t.length_v);
    case 2:
      return lateral(t.sigma_w, t.length_w);
    case 3: {
      const double x = 4 * b * w / (kPi * V);
      return t.sigma_w * t.sigma_w / (V * t.length_w) * 0.8 *
             std::cbrt(kPi * t.length_w / (4 * b)) / (1 + x * x);
    }
    case 4: {
      const double x = 4 * b * w / (kPi * V);
      return (w / V) * (w / V) / (1 + x * x) * lateral(t.sigma_w, t.length_w);
    }
    default: {
      const double x = 3 * b * w / (kPi * V);
      return (w / V) * (w / V) / (1 + x * x) * lateral(t.sigma_v, t.length_v);
    }
  }
}

// int_0^inf Phi dw by the trapezoid rule on a logarithmic grid (1e-6 to 1e6
// rad/s, 200k points: relative quadrature error below 1e-6 for these smooth
// spectra; the tails beyond hold less than 1e-5 of q_g and r_g).
double Variance(const DrydenTurbulence& t, int component) {
  const int n = 200000;
  const double a = std::log(1e-6), b = std::log(1e6), h = (b - a) / n;
  double sum = 0;
  for (int i = 0; i <= n; ++i) {
    const double w = std::exp(a + i * h);
    sum += (i == 0 || i == n ? 0.5 : 1.0) * Spectrum(t, component, w) * w;
  }
  return sum * h;
}

TEST(Dryden, FiltersCarryTheSpecifiedSpectra) {
  const DrydenTurbulence t = Field();
  const DrydenFilter f = MakeDrydenFilter(t);
  const Eigen::MatrixXd P = StationaryCovariance(f);
  const Eigen::MatrixXd Y = f.C * P * f.C.transpose();
  // u, v, w: the specification's spectra integrate to sigma^2 exactly.
  EXPECT_NEAR(Y(0, 0), t.sigma_u * t.sigma_u, 1e-12);
  EXPECT_NEAR(Y(1, 1), t.sigma_v * t.sigma_v, 1e-12);
  EXPECT_NEAR(Y(2, 2), t.sigma_w * t.sigma_w, 1e-12);
  // p: in closed form, sigma_w^2 0.8 (pi Lw / 4b)^(1/3) pi^2 / (8 b Lw).
  const double sp2 = t.sigma_w * t.sigma_w * 0.8 *
                     std::cbrt(kPi * t.length_w / (4 * t.span)) * kPi * kPi /
                     (8 * t.span * t.length_w);
  EXPECT_NEAR(Y(3, 3), sp2, 1e-12 * sp2);
  // All six against the numerical integral of the written spectra.
  for (int c = 0; c < 6; ++c) {
    const double v = Variance(t, c);
    EXPECT_NEAR(Y(c, c), v, 2e-5 * v) << "component " << c;
  }
  // The components are independent, except q_g with w_g and r_g with v_g.
  EXPECT_NEAR(Y(0, 1), 0.0, 1e-15);
  EXPECT_NEAR(Y(0, 2), 0.0, 1e-15);
  EXPECT_NEAR(Y(1, 2), 0.0, 1e-15);
}

TEST(Dryden, HistoriesHaveTheSpecifiedStatistics) {
  const DrydenTurbulence t = Field();
  const double dt = 0.02;
  const int n = 1000000;  // 20000 s
  const Eigen::MatrixXd g = SimulateDryden(t, dt, n, 7);
  // The sample variance of a process of correlation time tau over T has a
  // relative standard deviation sqrt(2 tau / T) (tau = L/V for u, less for
  // the others): 4 of those bound it.
  const double sigma[3] = {t.sigma_u, t.sigma_v, t.sigma_w};
  const double L[3] = {t.length_u, t.length_v, t.length_w};
  for (int c = 0; c < 3; ++c) {
    const double var = g.col(c).squaredNorm() / n;
    const double rel = std::sqrt(2 * L[c] / t.airspeed / (n * dt));
    EXPECT_NEAR(var / (sigma[c] * sigma[c]), 1.0, 4 * rel) << c;
  }
  // u_g is first order: its correlation at lag tau is exp(-V tau / Lu).
  const int lag = 100;  // 2 s
  double r = 0;
  for (int k = 0; k + lag < n; ++k) r += g(k, 0) * g(k + lag, 0);
  r /= (n - lag) * t.sigma_u * t.sigma_u;
  const double rel = std::sqrt(2 * t.length_u / t.airspeed / (n * dt));
  EXPECT_NEAR(r, std::exp(-t.airspeed * lag * dt / t.length_u), 4 * rel);
}

TEST(Dryden, SeedFixesTheHistory) {
  const DrydenTurbulence t = Field();
  const Eigen::MatrixXd a = SimulateDryden(t, 0.02, 500, 3),
                        b = SimulateDryden(t, 0.02, 500, 3),
                        c = SimulateDryden(t, 0.02, 500, 4);
  EXPECT_TRUE(a == b);
  EXPECT_FALSE(a == c);
}

TEST(Dryden, LowAltitudeIntensities) {
  // h = 50 ft, moderate (W20 = 30 kt), the MIL-F-8785C formulas by hand:
  // 0.177 + 0.000823 x 50 = 0.21815; Lu = 50 / 0.21815^1.2 = 310.79 ft;
  // sigma_w = 3 kt = 1.5433 m/s; sigma_u = 1.5433 / 0.21815^0.4 = 2.8376 m/s.
  const DrydenTurbulence t =
      DrydenLowAltitude("moderate", 50 * 0.3048, 60.0, 10.0);
  EXPECT_NEAR(t.length_w, 15.24, 1e-9);
  EXPECT_NEAR(t.length_u / 0.3048, 310.79, 0.005);
  EXPECT_NEAR(t.sigma_w, 1.5433, 1e-4);
  EXPECT_NEAR(t.sigma_u, 2.8376, 1e-4);
  EXPECT_EQ(t.sigma_u, t.sigma_v);
  EXPECT_THROW(DrydenLowAltitude("moderate", 500.0, 60.0, 10.0), InputError);
  EXPECT_THROW(DrydenLowAltitude("choppy", 50.0, 60.0, 10.0), InputError);
}

// datasets/models/six_dof_dryden.yaml writes the forming filters of the
// light turbulence of datasets/flights/six-dof-turbulence (maneuver.yaml:
// h = 150 m, V = 104.67 m/s, b = 14.5 m) with their time constants as
// constants: tau = L/V for u, v, w, 4b/(pi V) for p and q, 3b/(pi V) for r
// (MIL-F-8785C 3.7.2), the same doubles to rounding (1e-15 relative).
TEST(Dryden, TheGustStateModelHasTheFlightsTimeConstants) {
  const DrydenTurbulence t = DrydenLowAltitude("light", 150.0, 104.67, 14.5);
  const ModelDefinition model = io::ReadModelFile(
      testing::SourcePath("datasets/models/six_dof_dryden.yaml"));
  const double V = t.airspeed, b = t.span;
  const std::pair<const char*, double> expected[] = {
      {"tau_u", t.length_u / V}, {"tau_v", t.length_v / V},
      {"tau_w", t.length_w / V}, {"tp", 4 * b / (kPi * V)},
      {"tr", 3 * b / (kPi * V)}, {"Vg", V}};
  for (const auto& [name, value] : expected) {
    const ConstantDeclaration* found = nullptr;
    for (const auto& c : model.constants) {
      if (c.name == name) found = &c;
    }
    ASSERT_NE(found, nullptr) << name;
    EXPECT_NEAR(found->value, value, 1e-15 * value) << name;
  }
}

}  // namespace
}  // namespace flightid
