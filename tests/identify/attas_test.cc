// The ATTAS short-period example with real flight data (Jategaonkar 2015,
// flight-data supplement; ../shared/flight-data/attas-short-period/README.md):
// the published output-error estimates to 4 significant digits and their
// Cramer-Rao standard deviations to 2. Skipped, with a message, when ../shared
// is absent (users' clones do not have it).
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <cmath>
#include <filesystem>

#include "flightid/identify/output_error.h"
#include "flightid/report/mode_report.h"
#include "test_util.h"

namespace flightid {
namespace {

struct Published {
  const char* name;
  double value, sigma;
};
// README table "Output-error reference estimates".
const Published kPublished[] = {
    {"Z0", -8.98779e-3, 6.52e-4}, {"Za", -0.483362, 6.59e-3},
    {"Zq", 0.104198, 5.50e-3},    {"Zde", 0.676322, 1.19e-2},
    {"M0", 0.475234, 1.41e-3},    {"Ma", -4.92651, 1.61e-2},
    {"Mq", -2.00573, 1.15e-2},    {"Mde", -7.20806, 2.53e-2}};

// Relative agreement to `digits` significant digits: |a - b| <= 0.5 * 10^(1 -
// digits) * |b|.
bool AgreesTo(double a, double b, int digits) {
  return std::abs(a - b) <= 0.5 * std::pow(10.0, 1 - digits) * std::abs(b);
}

TEST(Attas, PublishedOutputErrorEstimates) {
  if (!std::filesystem::exists(testing::SharedPath(
          "flight-data/attas-short-period/attas_elv1.csv"))) {
    GTEST_SKIP()
        << "../shared/flight-data/attas-short-period is absent (it is not part "
           "of a user's "
           "clone); the ATTAS reference test runs on developer and CI machines";
  }
  const Experiment e = LoadExperiment(testing::SourcePath(
      "datasets/experiments/attas-short-period/experiment.yaml"));
  const FitSummary s =
      EstimateOutputError(e, OutputErrorOptions::From(e.spec.fit, e));
  ASSERT_TRUE(s.converged()) << s.FullReport();
  for (const auto& p : kPublished) {
    const auto it =
        std::find_if(s.estimates.begin(), s.estimates.end(),
                     [&](const auto& x) { return x.name == p.name; });
    ASSERT_NE(it, s.estimates.end());
    std::printf(
        "  %-4s published %-12.6g computed %-12.6g %4.1f digits | sigma "
        "published %-9.3g computed %-9.3g\n",
        p.name, p.value, it->value, AgreeingDigits(it->value, p.value), p.sigma,
        it->standard_error);
    EXPECT_TRUE(AgreesTo(it->value, p.value, 4)) << p.name << " " << it->value;
    EXPECT_TRUE(AgreesTo(it->standard_error, p.sigma, 2))
        << p.name << " sigma " << it->standard_error;
  }
  // diag(R) = [2.7265e-6 rad^2, 7.9391e-6 (rad/s)^2], printed to 5 digits: 4
  // are checked.
  EXPECT_TRUE(AgreesTo(s.noise_variance[0], 2.7265e-6, 4))
      << s.noise_variance[0];
  EXPECT_TRUE(AgreesTo(s.noise_variance[1], 7.9391e-6, 4))
      << s.noise_variance[1];
  // The only strongly correlated pair is (Zde, Z0), |rho| ~ 0.93 (printed to 2
  // digits).
  EXPECT_NEAR(std::abs(s.Correlation()(3, 0)), 0.93, 0.005);
  // Implied short-period mode: eigenvalues of [[Za, 1 + Zq], [Ma, Mq]] =
  // -1.24455 +- 2.20464 i.
  Eigen::Matrix2d A;
  A << s.estimates[1].value, 1 + s.estimates[2].value, s.estimates[5].value,
      s.estimates[6].value;
  const Eigen::Vector2cd ev = A.eigenvalues();
  EXPECT_TRUE(AgreesTo(ev[0].real(), -1.24455, 4));
  EXPECT_TRUE(AgreesTo(std::abs(ev[0].imag()), 2.20464, 4));
}

}  // namespace
}  // namespace flightid
