// Trim of the nonlinear model files by Ceres (flightid/trim/model_trim.h): both
// must return the level-flight point their parameters were chosen for
// (datasets/models/longitudinal_point_mass.yaml and six_dof.yaml headers).
#include "flightid/trim/model_trim.h"

#include <gtest/gtest.h>

#include <cmath>

#include "flightid/core/error.h"
#include "flightid/io/model_file.h"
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
  TrimSpec spec;
  spec.given = {{"V", 104.67},  {"theta", 0.05}, {"q", 0.0},
                {"alpha", 0.0}, {"de", 0.0},     {"FE", 1000.0}};
  spec.free = {"alpha", "de", "FE"};
  spec.zero = {"V_dot", "alpha_dot", "q_dot"};
  const TrimResult t = TrimModel(model, Values(model), spec);
  ASSERT_TRUE(t.converged);
  EXPECT_LT(t.residual_norm, 1e-9);
  EXPECT_NEAR(t.x[1], 0.05, 1e-7);
  EXPECT_NEAR(t.u[0], -0.02, 1e-7);
  EXPECT_NEAR(t.u[1], 8000.0, 0.05);
}

TEST(ModelTrim, SixDofLevelFlightHoldingAirspeed) {
  const CompiledModel model(
      io::ReadModelFile(testing::SourcePath("datasets/models/six_dof.yaml")));
  TrimSpec spec;
  spec.given = {{"u", 100.0}, {"theta", 0.05}, {"FE", 1000.0}};
  spec.free = {"u", "w", "de", "FE"};
  spec.zero = {"u_dot", "w_dot", "q_dot"};
  spec.hold = {{"V", 104.67}};
  const TrimResult t = TrimModel(model, Values(model), spec);
  ASSERT_TRUE(t.converged);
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
  TrimSpec spec;
  spec.free = {"alpah"};
  spec.zero = {"V_dot"};
  const std::string what = testing::MessageOf<InputError>(
      [&] { TrimModel(model, Values(model), spec); });
  EXPECT_NE(what.find("did you mean 'alpha'"), std::string::npos) << what;
}

}  // namespace
}  // namespace flightid
