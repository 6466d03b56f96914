// Trim of the nonlinear model files by Ceres (flightid/trim/model_trim.h): both
// must return the level-flight point their parameters were chosen for
// (datasets/models/longitudinal_point_mass.yaml and six_dof.yaml headers).
#include "flightid/trim/model_trim.h"

#include <gtest/gtest.h>

#include <cmath>

#include "flightid/core/error.h"
#include "flightid/io/model_file.h"
#include "flightid/trim/linear_trim.h"
#include "test_util.h"

namespace flightid {
namespace {

std::vector<double> Values(const CompiledModel& m) {
  std::vector<double> p;
  for (const auto& d : m.definition().parameters) p.push_back(d.value);
  return p;
}

// CD0 and CL0 are printed to 6 digits (5e-8): the trim differs from the design
// point by qbar S 5e-8 = 0.007 N of thrust and 5e-8/CLa ~ 1e-8 rad of angle.
TEST(ModelTrim, PointMassLevelFlight) {
  const CompiledModel model(io::ReadModelFile(
      testing::SourcePath("datasets/models/longitudinal_point_mass.yaml")));
  TrimOptions spec;
  spec.given = {{"V", 104.67},  {"theta", 0.05}, {"q", 0.0},
                {"alpha", 0.0}, {"de", 0.0},     {"FE", 1000.0}};
  spec.free = {"alpha", "de", "FE"};
  spec.zero = {"V_dot", "alpha_dot", "q_dot"};
  const TrimSummary t = TrimModel(model, Values(model), spec);
  ASSERT_TRUE(t.IsSolutionUsable());
  EXPECT_LT(t.residual_norm, 1e-9);
  EXPECT_NEAR(t.x[1], 0.05, 1e-7);
  EXPECT_NEAR(t.u[0], -0.02, 1e-7);
  EXPECT_NEAR(t.u[1], 8000.0, 0.05);
}

TEST(ModelTrim, SixDofLevelFlightHoldingAirspeed) {
  const CompiledModel model(
      io::ReadModelFile(testing::SourcePath("datasets/models/six_dof.yaml")));
  TrimOptions spec;
  spec.given = {{"u", 100.0}, {"theta", 0.05}, {"FE", 1000.0}};
  spec.free = {"u", "w", "de", "FE"};
  spec.zero = {"u_dot", "w_dot", "q_dot"};
  spec.hold = {{"V", 104.67}};
  const TrimSummary t = TrimModel(model, Values(model), spec);
  ASSERT_TRUE(t.IsSolutionUsable());
  EXPECT_LT(t.residual_norm, 1e-9);
  EXPECT_NEAR(t.x[0], 104.67 * std::cos(0.05), 1e-5);
  EXPECT_NEAR(t.x[2], 104.67 * std::sin(0.05), 1e-5);
  EXPECT_NEAR(t.u[0], -0.02, 1e-7);
  EXPECT_NEAR(t.u[3], 8000.0, 0.05);
  // The nine rigid-body rates vanish; the position rates (north, east, h) are
  // the flight path: ground speed V due north, level.
  for (int i = 0; i < 9; ++i) EXPECT_LT(std::abs(t.xdot[i]), 1e-9) << i;
  EXPECT_NEAR(t.xdot[9], 104.67, 1e-5);
  EXPECT_LT(std::abs(t.xdot[11]), 1e-5);  // as u and w above, m/s
}

TEST(ModelTrim, NamesAreChecked) {
  const CompiledModel model(io::ReadModelFile(
      testing::SourcePath("datasets/models/longitudinal_point_mass.yaml")));
  TrimOptions spec;
  spec.free = {"alpah"};
  spec.zero = {"V_dot"};
  const std::string what = testing::MessageOf<InputError>(
      [&] { TrimModel(model, Values(model), spec); });
  EXPECT_NE(what.find("did you mean 'alpha'"), std::string::npos) << what;
}

const CompiledModel& SixDof() {
  static const CompiledModel model(
      io::ReadModelFile(testing::SourcePath("datasets/models/six_dof.yaml")));
  return model;
}

double Output(const TrimSummary& t, const char* name) {
  return t.y[static_cast<size_t>(SixDof().FindOutput(name))];
}

// The rigid-body rates of a steady flight vanish (the position rates are the
// flight path).
const std::vector<std::string> kSteady = {"u_dot", "v_dot", "w_dot",
                                          "p_dot", "q_dot", "r_dot"};

// A steady climb at gamma = 3 deg: theta = alpha + gamma wings level, more
// thrust than level flight.
TEST(ModelTrim, SixDofSteadyClimb) {
  TrimOptions spec;
  spec.given = {{"u", 104.0}, {"w", 5.0}, {"theta", 0.1}, {"FE", 8000.0}};
  spec.free = {"u", "w", "theta", "de", "FE"};
  spec.zero = {"u_dot", "w_dot", "q_dot"};
  spec.hold = {{"V", 104.67}, {"gamma", 3.0 * M_PI / 180}};
  const TrimSummary t = TrimModel(SixDof(), Values(SixDof()), spec);
  ASSERT_TRUE(t.IsSolutionUsable());
  EXPECT_LT(t.residual_norm, 1e-9);
  EXPECT_NEAR(Output(t, "theta") - Output(t, "alpha"), 3.0 * M_PI / 180, 1e-9);
  // Thrust balances drag plus the weight's component W sin(gamma), less the
  // thrust line's share: at least 7472 kg g sin(3 deg) = 3835 N above level.
  EXPECT_GT(t.u[3], 8000.0 + 3800.0);
}

// A level turn at 3 deg/s with zero sideslip. A steady turn has constant
// Euler rates psi_dot, phi_dot = theta_dot = 0, so the body rates are
// p = -psi_dot sin(theta), q = psi_dot cos(theta) sin(phi), r = psi_dot
// cos(theta) cos(phi) (Stevens, Lewis & Johnson 2016, eq. 3.6-3); and with
// v = 0 the side-force balance reads psi_dot (u cos(theta) cos(phi) + w
// sin(theta)) = g cos(theta) sin(phi) + ay, ay the side force per mass (the
// rudder's; with none it is the textbook tan(phi) = G / cos(alpha)).
TEST(ModelTrim, SixDofCoordinatedTurn) {
  const double rate = 3.0 * M_PI / 180, V = 104.67, g = 9.80665;
  TrimOptions spec;
  spec.given = {
      {"u", 104.0}, {"w", 5.0}, {"theta", 0.05}, {"phi", 0.5}, {"FE", 8000.0}};
  spec.free = {"u",   "v",     "w",  "p",  "q",  "r",
               "phi", "theta", "de", "da", "dr", "FE"};
  spec.zero = kSteady;
  spec.zero.push_back("phi_dot");
  spec.zero.push_back("theta_dot");
  spec.hold = {{"V", V}, {"beta", 0.0}, {"turn_rate", rate}, {"gamma", 0.0}};
  const TrimSummary t = TrimModel(SixDof(), Values(SixDof()), spec);
  ASSERT_TRUE(t.IsSolutionUsable());
  EXPECT_LT(t.residual_norm, 1e-9);
  const double u = t.x[0], w = t.x[2], phi = t.x[6], theta = t.x[7];
  EXPECT_NEAR(t.x[3], -rate * std::sin(theta), 1e-10);
  EXPECT_NEAR(t.x[4], rate * std::cos(theta) * std::sin(phi), 1e-10);
  EXPECT_NEAR(t.x[5], rate * std::cos(theta) * std::cos(phi), 1e-10);
  EXPECT_NEAR(
      rate * (u * std::cos(theta) * std::cos(phi) + w * std::sin(theta)),
      g * std::cos(theta) * std::sin(phi) + Output(t, "ay"), 1e-8);
  // About 29 deg of bank: the textbook tan(phi) = psi_dot V / g = 0.559 to
  // 2 % (the rest is alpha and the rudder's side force), more than 1 g.
  EXPECT_NEAR(std::tan(phi), rate * V / g, 0.01);
  EXPECT_GT(Output(t, "nz"), 1.1);
}

// The bottom of a steady 2 g pull-up, wings level, level path: from w_dot = 0,
// q u = nz g - g cos(theta), and the elevator is further up than in level
// flight (-0.02 rad).
TEST(ModelTrim, SixDofPullUp) {
  TrimOptions spec;
  spec.given = {{"u", 104.0}, {"w", 5.0}, {"theta", 0.1}, {"FE", 8000.0}};
  spec.free = {"u", "w", "theta", "q", "de", "FE"};
  spec.zero = {"u_dot", "w_dot", "q_dot"};
  spec.hold = {{"V", 104.67}, {"nz", 2.0}, {"gamma", 0.0}};
  const TrimSummary t = TrimModel(SixDof(), Values(SixDof()), spec);
  ASSERT_TRUE(t.IsSolutionUsable());
  EXPECT_LT(t.residual_norm, 1e-9);
  const double g = 9.80665;
  EXPECT_NEAR(t.x[4] * t.x[0], 2.0 * g - g * std::cos(t.x[7]), 1e-8);
  EXPECT_LT(t.u[0], -0.02);
}

// In the linear range the Ceres trim of the bundled point-mass aircraft is the
// foundation's linear trim formula (flightid/trim/linear_trim.h) at every
// speed, once the lift carries W cos(gamma) less the lift of the inclined
// thrust, FE sin(alpha + sigmaT): its coefficients are linear in alpha and
// de (CLV, CDV, CmV set to 0 for the comparison), the pitch attitude is held
// at 0.05 rad (so gamma = theta - alpha climbs or descends) and q = 0.
TEST(ModelTrim, PointMassMatchesTheLinearTrimFormulaAgainstSpeed) {
  const CompiledModel model(io::ReadModelFile(
      testing::SourcePath("datasets/models/longitudinal_point_mass.yaml")));
  std::vector<double> p = Values(model);
  auto value = [&](const char* n) {
    return p[static_cast<size_t>(model.FindParameter(n))];
  };
  for (const char* n : {"CLV", "CDV", "CmV"})
    p[static_cast<size_t>(model.FindParameter(n))] = 0.0;
  LinearCoefficientModel lin;
  lin.CLa = value("CLa"), lin.alpha0 = -value("CL0") / value("CLa");
  lin.CLde = 0.0, lin.Cm0 = value("Cm0"), lin.Cma = value("Cma");
  lin.Cmde = value("Cmde");
  const double m = 7472, g = 9.80665, rho = 0.81935, S = 30.48;
  const double sigmaT = 3.0 * M_PI / 180;
  for (double V : {90.0, 104.67, 130.0, 160.0}) {
    TrimOptions spec;
    spec.given = {{"V", V}, {"alpha", 0.05}, {"theta", 0.05}, {"FE", 8000}};
    spec.free = {"alpha", "de", "FE"};
    spec.zero = {"V_dot", "alpha_dot", "q_dot"};
    const TrimSummary t = TrimModel(model, p, spec);
    ASSERT_TRUE(t.IsSolutionUsable()) << V;
    for (double a : t.xdot) EXPECT_LT(std::abs(a), 1e-8) << V;  // residuals
    const double alpha = t.x[1], FE = t.u[1], gamma = 0.05 - alpha;
    const LinearTrimPoint want =
        LinearTrim(lin, m * g * std::cos(gamma) - FE * std::sin(alpha + sigmaT),
                   rho, S, V);
    EXPECT_NEAR(alpha, want.alpha, 1e-9) << V;
    EXPECT_NEAR(t.u[0], want.elevator, 1e-9) << V;
  }
}

}  // namespace
}  // namespace flightid
