#include "flightid/simulate/linear_simulation.h"

#include <gtest/gtest.h>

#include <cmath>
#include <unsupported/Eigen/MatrixFunctions>

#include "flightid/models/derivative_table.h"
#include "flightid/modes/modal_analysis.h"
#include "test_util.h"

namespace flightid {
namespace {

StateSpaceModel FirstOrder(double a, double b) {
  StateSpaceModel m;
  m.A = Eigen::MatrixXd::Constant(1, 1, a);
  m.B = Eigen::MatrixXd::Constant(1, 1, b);
  m.C = Eigen::MatrixXd::Constant(1, 1, 1.0);
  m.D = Eigen::MatrixXd::Zero(1, 1);
  m.states = m.outputs = {{"x", "-"}};
  m.inputs = {{"u", "-"}};
  return m;
}

// Phi = e^{a dt}, Gamma = (e^{a dt} - 1) b / a for x' = a x + b u.
TEST(ZeroOrderHold, ExactForAScalarSystem) {
  const DiscreteModel d = DiscretizeZeroOrderHold(FirstOrder(-2.0, 3.0), 0.1);
  EXPECT_NEAR(d.Phi(0, 0), std::exp(-0.2), 1e-15);
  EXPECT_NEAR(d.Gamma(0, 0), (std::exp(-0.2) - 1.0) * 3.0 / -2.0, 1e-15);
}

// The step response of a stable model settles at G(0) = -C A^-1 B + D.
TEST(StepResponse, SettlesAtTheSteadyStateGain) {
  const AircraftData a = ReadAircraftTable(
      testing::SourcePath("datasets/aircraft/nt33a/derivatives.csv"));
  const StateSpaceModel lon = BuildLinearModels(a, "native")[0];
  // Phugoid time to half amplitude is 43 s: after 1500 s the transient is 2^-35
  // of its size.
  const LinearResponse r = StepResponse(lon, 0, 1500.0, 0.05);
  const Eigen::VectorXd gain = SteadyStateGain(lon).col(0);
  const Eigen::VectorXd last = r.outputs.bottomRows(1).transpose();
  EXPECT_TRUE((last - gain).norm() < 1e-8 * gain.norm())
      << last.transpose() << "\n"
      << gain.transpose();
}

TEST(ImpulseResponse, IsTheMatrixExponentialTimesB) {
  const AircraftData a = ReadAircraftTable(
      testing::SourcePath("datasets/aircraft/nt33a/derivatives.csv"));
  const StateSpaceModel lon = BuildLinearModels(a, "native")[0];
  const LinearResponse r = ImpulseResponse(lon, 0, 2.0, 0.01);
  const Eigen::VectorXd expected = (lon.A * 2.0).exp() * lon.B.col(0);
  const Eigen::VectorXd got = r.states.bottomRows(1).transpose();
  EXPECT_TRUE((got - expected).norm() < 1e-10 * expected.norm());
}

TEST(LinearSimulation, RejectsBadInputs) {
  EXPECT_ANY_THROW(DiscretizeZeroOrderHold(FirstOrder(-1, 1), 0.0));
  EXPECT_ANY_THROW(StepResponse(FirstOrder(-1, 1), 1, 1.0, 0.1));
  EXPECT_ANY_THROW(
      SimulateLinear(FirstOrder(-1, 1), Eigen::MatrixXd::Zero(5, 2), 0.1));
}

}  // namespace
}  // namespace flightid
