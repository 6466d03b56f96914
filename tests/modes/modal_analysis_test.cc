#include "flightid/modes/modal_analysis.h"

#include <gtest/gtest.h>

#include <Eigen/LU>
#include <cmath>

#include "flightid/core/error.h"

namespace flightid {
namespace {

// A model with the given eigenvalue blocks, A = T diag(blocks) T^-1 with a
// mixing T, and the given state names.
StateSpaceModel WithBlocks(const Eigen::Matrix4d& blocks,
                           const Eigen::Matrix4d& T,
                           const std::vector<std::string>& names) {
  StateSpaceModel m;
  m.A = T * blocks * T.inverse();
  m.B = Eigen::MatrixXd::Zero(4, 1);
  m.C = Eigen::MatrixXd::Identity(4, 4);
  m.D = Eigen::MatrixXd::Zero(4, 1);
  for (const auto& n : names) m.states.push_back({n, "-"});
  m.outputs = m.states;
  m.inputs = {{"u", "-"}};
  return m;
}

Eigen::Matrix4d Mixing() {
  Eigen::Matrix4d T;
  T << 1, 0.2, 0.1, 0, 0.3, 1, 0, 0.2, 0, 0.1, 1, 0.3, 0.2, 0, 0.4, 1;
  return T;
}

// Real block of the pair sigma +- j w: [[sigma, w], [-w, sigma]].
Eigen::Matrix4d Blocks(double s1, double w1, double s2, double w2) {
  Eigen::Matrix4d b = Eigen::Matrix4d::Zero();
  b.block<2, 2>(0, 0) << s1, w1, -w1, s1;
  b.block<2, 2>(2, 2) << s2, w2, -w2, s2;
  return b;
}

const std::vector<std::string> kLon = {"u", "w", "q", "theta"};
const std::vector<std::string> kLat = {"beta", "p", "r", "phi"};

TEST(Characterize, DefinitionsOfThePairQuantities) {
  const ModeCharacteristics c =
      Characterize({-1.0, -2.0});  // the upper member is kept
  EXPECT_DOUBLE_EQ(c.eigenvalue.imag(), 2.0);
  EXPECT_TRUE(c.oscillatory);
  EXPECT_NEAR(c.natural_frequency, std::sqrt(5.0), 1e-15);
  EXPECT_NEAR(c.damping_ratio, 1.0 / std::sqrt(5.0), 1e-15);
  EXPECT_NEAR(c.period, 3.14159265358979323846, 1e-15);
  EXPECT_NEAR(c.time_constant, 1.0, 1e-15);
  EXPECT_NEAR(c.time_to_half, std::log(2.0), 1e-15);
  EXPECT_TRUE(std::isnan(c.time_to_double));
  const ModeCharacteristics u = Characterize({0.5, 0.0});
  EXPECT_FALSE(u.oscillatory);
  EXPECT_NEAR(u.time_to_double, std::log(2.0) / 0.5, 1e-15);
  EXPECT_DOUBLE_EQ(u.inverse_time_constant, -0.5);
}

TEST(Classification, ClassicLongitudinal) {
  const auto a =
      AnalyzeModes(WithBlocks(Blocks(-0.02, 0.17, -1.0, 1.2), Mixing(), kLon));
  EXPECT_EQ(a.family, ModeFamily::kLongitudinal);
  ASSERT_NE(a.Find(ModeKind::kShortPeriod), nullptr);
  ASSERT_NE(a.Find(ModeKind::kPhugoid), nullptr);
  EXPECT_NEAR(a.Find(ModeKind::kShortPeriod)->characteristics.damped_frequency,
              1.2, 1e-10);
  EXPECT_NEAR(a.Find(ModeKind::kPhugoid)->characteristics.damped_frequency,
              0.17, 1e-10);
  EXPECT_TRUE(a.warnings.empty());
}

TEST(Classification, PhugoidSplitIntoTwoRealRoots) {
  Eigen::Matrix4d b = Blocks(0, 0, -1.0, 1.2);
  b(0, 0) = -0.05, b(1, 1) = 0.02,
       b(0, 1) = b(1, 0) = 0;  // one stable, one unstable real root
  const auto a = AnalyzeModes(WithBlocks(b, Mixing(), kLon));
  int phugoid = 0;
  for (const auto& m : a.modes) phugoid += m.kind == ModeKind::kPhugoid;
  EXPECT_EQ(phugoid, 2);
  EXPECT_EQ(a.Find(ModeKind::kPhugoid)->note,
            "phugoid split into two real roots");
  EXPECT_TRUE(a.Find(ModeKind::kShortPeriod)->characteristics.oscillatory);
  ASSERT_FALSE(a.warnings.empty());  // the unstable real root is reported
  EXPECT_NE(a.warnings[0].find("unstable"), std::string::npos);
}

TEST(Classification, ClassicLateral) {
  Eigen::Matrix4d b = Blocks(0, 0, -0.1, 1.1);
  b(0, 0) = -0.03, b(1, 1) = -2.2, b(0, 1) = b(1, 0) = 0;
  const auto a = AnalyzeModes(WithBlocks(b, Mixing(), kLat));
  EXPECT_EQ(a.family, ModeFamily::kLateral);
  EXPECT_NEAR(a.Find(ModeKind::kSpiral)->characteristics.eigenvalue.real(),
              -0.03, 1e-10);
  EXPECT_NEAR(a.Find(ModeKind::kRoll)->characteristics.eigenvalue.real(), -2.2,
              1e-10);
  EXPECT_NEAR(a.Find(ModeKind::kDutchRoll)->characteristics.damped_frequency,
              1.1, 1e-10);
}

// Roll and spiral coupled into an oscillation: the eigenvector with the large
// phi/beta ratio is the roll-spiral mode, whatever its frequency.
TEST(Classification, CoupledRollSpiralOscillation) {
  Eigen::Matrix4d T = Eigen::Matrix4d::Zero();
  // Columns 0-1 (pair 1, 0.8 rad/s) mostly phi and p; columns 2-3 (pair 2, 1.5
  // rad/s) mostly beta, r.
  T.col(0) << 0.01, 0.5, 0.05, 1.0;
  T.col(1) << 0.0, 1.0, 0.02, 0.3;
  T.col(2) << 1.0, 0.1, 0.5, 0.05;
  T.col(3) << 0.2, 0.0, 1.0, 0.02;
  const auto a =
      AnalyzeModes(WithBlocks(Blocks(-0.5, 0.8, -0.1, 1.5), T, kLat));
  ASSERT_NE(a.Find(ModeKind::kRollSpiral), nullptr);
  EXPECT_NEAR(a.Find(ModeKind::kRollSpiral)->characteristics.damped_frequency,
              0.8, 1e-9);
  EXPECT_NEAR(a.Find(ModeKind::kDutchRoll)->characteristics.damped_frequency,
              1.5, 1e-9);
}

TEST(Classification, SaysWhenItCannotClassify) {
  const auto unknown = AnalyzeModes(
      WithBlocks(Blocks(-1, 1, -2, 2), Mixing(), {"a", "b", "c", "d"}));
  EXPECT_EQ(unknown.family, ModeFamily::kUnknown);
  ASSERT_FALSE(unknown.warnings.empty());
  for (const auto& m : unknown.modes)
    EXPECT_EQ(m.kind, ModeKind::kUnclassified);
  Eigen::Matrix4d reals = Eigen::Matrix4d::Zero();
  reals.diagonal() << -0.1, -0.5, -1.0, -3.0;
  const auto lat = AnalyzeModes(WithBlocks(reals, Mixing(), kLat));
  ASSERT_FALSE(lat.warnings.empty());
  EXPECT_NE(lat.warnings[0].find("cannot classify"), std::string::npos);
}

TEST(Phasors, NormalizedOnTheChosenState) {
  const StateSpaceModel m =
      WithBlocks(Blocks(-0.02, 0.17, -1.0, 1.2), Mixing(), kLon);
  const auto a = AnalyzeModes(m);
  const auto p = EigenvectorPhasors(*a.Find(ModeKind::kPhugoid), m, 3);
  EXPECT_NEAR(p[3].magnitude, 1.0, 1e-14);
  EXPECT_NEAR(p[3].phase_deg, 0.0, 1e-12);
  // Ratios are those of the eigenvector itself.
  const Eigen::VectorXcd& v = a.Find(ModeKind::kPhugoid)->eigenvector;
  EXPECT_NEAR(p[0].magnitude, std::abs(v[0] / v[3]), 1e-12);
}

TEST(SteadyStateGain, FirstOrderSystemAndSingularA) {
  StateSpaceModel m;
  m.A = Eigen::MatrixXd::Constant(1, 1, -2.0);
  m.B = Eigen::MatrixXd::Constant(1, 1, 3.0);
  m.C = Eigen::MatrixXd::Constant(1, 1, 1.0);
  m.D = Eigen::MatrixXd::Zero(1, 1);
  EXPECT_NEAR(SteadyStateGain(m)(0, 0), 1.5, 1e-15);  // -A^-1 B = 3/2
  m.A(0, 0) = 0.0;
  EXPECT_THROW(SteadyStateGain(m), NumericalError);
}

}  // namespace
}  // namespace flightid
