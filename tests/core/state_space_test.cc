#include "flightid/core/state_space.h"

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>

#include "flightid/core/error.h"

namespace flightid {
namespace {

TEST(DescriptorModel, ReduceSolvesTheDescriptorEquation) {
  DescriptorModel d;
  d.description = "test";
  d.E = (Eigen::MatrixXd(2, 2) << 2, 0, -0.5, 1).finished();
  d.A = (Eigen::MatrixXd(2, 2) << -1, 3, -4, -2).finished();
  d.B = (Eigen::MatrixXd(2, 1) << 1, 2).finished();
  d.states = {{"a", "-"}, {"b", "-"}};
  d.inputs = {{"u", "-"}};
  const StateSpaceModel m = d.Reduce();
  EXPECT_TRUE((d.E * m.A - d.A).norm() < 1e-14);
  EXPECT_TRUE((d.E * m.B - d.B).norm() < 1e-14);
  std::string why;
  EXPECT_TRUE(m.IsConsistent(&why)) << why;
}

TEST(DescriptorModel, SingularEIsANumericalError) {
  DescriptorModel d;
  d.description = "test";
  d.E = Eigen::MatrixXd::Zero(2, 2);
  d.A = Eigen::MatrixXd::Identity(2, 2);
  d.B = Eigen::MatrixXd::Zero(2, 0);
  EXPECT_THROW(d.Reduce(), NumericalError);
}

TEST(TransformStates, PreservesEigenvalues) {
  StateSpaceModel m;
  m.A = (Eigen::MatrixXd(2, 2) << 0, 1, -4, -0.4).finished();
  m.B = Eigen::MatrixXd::Ones(2, 1);
  m.C = Eigen::MatrixXd::Identity(2, 2);
  m.D = Eigen::MatrixXd::Zero(2, 1);
  m.states = m.outputs = {{"x", "-"}, {"y", "-"}};
  m.inputs = {{"u", "-"}};
  const Eigen::MatrixXd T = (Eigen::MatrixXd(2, 2) << 2, 1, 0.5, 3).finished();
  const StateSpaceModel t =
      TransformStates(m, T, {{"x2", "-"}, {"y2", "-"}}, "t");
  Eigen::VectorXcd a = m.A.eigenvalues(), b = t.A.eigenvalues();
  // Same characteristic polynomial: trace and determinant.
  EXPECT_NEAR(m.A.trace(), t.A.trace(), 1e-12);
  EXPECT_NEAR(m.A.determinant(), t.A.determinant(), 1e-12);
  // Outputs unchanged for the same physical state: C' x' = C x.
  const Eigen::Vector2d x(0.3, -0.7);
  EXPECT_TRUE((t.C * (T * x) - m.C * x).norm() < 1e-14);
}

}  // namespace
}  // namespace flightid
