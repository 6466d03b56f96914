// The nonlinear 6-DOF model file (datasets/models/six_dof.yaml): trim,
// longitudinal/lateral decoupling of its linearization, and agreement with the
// point-mass model (datasets/models/longitudinal_point_mass.yaml), whose
// longitudinal dynamics are the same physics in (V, alpha) coordinates.
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>

#include "flightid/io/model_file.h"
#include "flightid/models/linearize.h"
#include "flightid/simulate/adaptive_simulation.h"
#include "test_util.h"

namespace flightid {
namespace {

constexpr double kV = 104.67, kAlpha = 0.05, kDe = -0.02, kThrust = 8000.0;

std::vector<double> Values(const CompiledModel& m) {
  std::vector<double> p;
  for (const auto& d : m.definition().parameters) p.push_back(d.value);
  return p;
}
void Set(const CompiledModel& m,
         std::vector<double>* p,
         const std::string& name,
         double v) {
  const int i = m.FindParameter(name);
  ASSERT_GE(i, 0) << name;
  (*p)[static_cast<size_t>(i)] = v;
}

// u v w p q r phi theta psi north east h; de da dr FE dT, still air.
const std::vector<double> kTrimState = {kV * std::cos(kAlpha),
                                        0,
                                        kV* std::sin(kAlpha),
                                        0,
                                        0,
                                        0,
                                        0,
                                        kAlpha,
                                        0,
                                        0,
                                        0,
                                        4000};
const std::vector<double> kTrimInput = {kDe, 0, 0, kThrust, 0, 0,
                                        0,   0, 0, 0,       0};

TEST(SixDof, ParametersTrimTheAircraft) {
  const CompiledModel model(
      io::ReadModelFile(testing::SourcePath("datasets/models/six_dof.yaml")));
  const std::vector<double> p = Values(model);
  std::vector<double> w(static_cast<size_t>(model.workspace_size())), xdot(12);
  model.InitializeWorkspace(w.data());
  model.Derivatives(kTrimState.data(), kTrimInput.data(), p.data(), w.data(),
                    xdot.data());
  // CD0 and CL0 are printed to 6 digits: 5e-8 x qbar S / m = 1e-6 m/s^2.
  EXPECT_LT(std::abs(xdot[0]), 1e-6);
  EXPECT_LT(std::abs(xdot[2]), 1e-6);
  for (int i : {1, 3, 4, 5, 6, 7, 8}) EXPECT_LT(std::abs(xdot[i]), 1e-12) << i;
  // Level flight due north at theta = alpha: the ground speed is V, no climb
  // (the NED kinematics, rounding of 1e-16 x V).
  EXPECT_NEAR(xdot[9], kV, 1e-12);
  EXPECT_LT(std::abs(xdot[10]), 1e-12);
  EXPECT_LT(std::abs(xdot[11]), 1e-12);
}

TEST(SixDof, LinearizationDecouplesAndMatchesThePointMassModel) {
  const CompiledModel six(
      io::ReadModelFile(testing::SourcePath("datasets/models/six_dof.yaml")));
  const CompiledModel mass(io::ReadModelFile(
      testing::SourcePath("datasets/models/longitudinal_point_mass.yaml")));
  // The point-mass model's V/V0 terms folded into its constants, and the
  // 6-DOF model without the CL terms the point-mass model lacks: the same
  // longitudinal aircraft, trimmed at the same point.
  std::vector<double> pm = Values(mass), ps = Values(six);
  auto value = [&](const std::string& n) {
    return pm[static_cast<size_t>(mass.FindParameter(n))];
  };
  Set(mass, &pm, "CD0", value("CD0") + value("CDV"));
  Set(mass, &pm, "CL0", value("CL0") + value("CLV"));
  Set(mass, &pm, "Cm0", value("Cm0") + value("CmV"));
  for (const char* n : {"CDV", "CLV", "CmV"}) Set(mass, &pm, n, 0.0);
  Set(six, &ps, "CLq", 0.0);
  Set(six, &ps, "CLde", 0.0);
  Set(six, &ps, "CL0", value("CL0"));  // = 0.310647 - 0.3 x 0.02

  const StateSpaceModel a = LinearizeModel(six, ps, kTrimState, kTrimInput);
  const double scale = a.A.norm();
  const std::vector<int> lon = {0, 2, 4, 7}, lat = {1, 3, 5, 6};
  for (int i : lon) {
    for (int j : lat) {
      EXPECT_LT(std::abs(a.A(i, j)), 1e-12 * scale) << i << "," << j;
      EXPECT_LT(std::abs(a.A(j, i)), 1e-12 * scale) << j << "," << i;
    }
  }
  Eigen::Matrix4d lon_a, lat_a;
  for (int i = 0; i < 4; ++i) {
    for (int j = 0; j < 4; ++j) {
      lon_a(i, j) =
          a.A(lon[static_cast<size_t>(i)], lon[static_cast<size_t>(j)]);
      lat_a(i, j) =
          a.A(lat[static_cast<size_t>(i)], lat[static_cast<size_t>(j)]);
    }
  }
  const StateSpaceModel b =
      LinearizeModel(mass, pm, {kV, kAlpha, kAlpha, 0.0}, {kDe, kThrust});
  auto sorted = [](const Eigen::MatrixXd& m) {
    Eigen::VectorXcd e = m.eigenvalues();
    std::vector<std::complex<double>> v(e.data(), e.data() + e.size());
    std::sort(v.begin(), v.end(), [](auto x, auto y) {
      return std::abs(x) != std::abs(y) ? std::abs(x) < std::abs(y)
                                        : x.imag() < y.imag();
    });
    return v;
  };
  const auto e6 = sorted(lon_a), em = sorted(b.A);
  // Similar matrices (u, w) <-> (V, alpha): equal spectra, to the rounding of
  // the eigenvalue solver.
  for (size_t i = 0; i < 4; ++i) {
    EXPECT_LT(std::abs(e6[i] - em[i]), 1e-9 * std::abs(em[3]))
        << e6[i] << " vs " << em[i];
  }
  // Short period and phugoid: two oscillatory pairs.
  EXPECT_GT(std::abs(em[0].imag()), 0.0);
  EXPECT_GT(std::abs(em[3].imag()), 0.0);
  // Lateral: a Dutch-roll pair and two real roots (roll and spiral).
  const auto el = sorted(lat_a);
  for (const auto& r : el)
    std::printf("  lateral root %+.5f %+.5fj\n", r.real(), r.imag());
  for (const auto& r : em)
    std::printf("  longitudinal root %+.5f %+.5fj\n", r.real(), r.imag());
  int complex_roots = 0;
  for (const auto& r : el) complex_roots += std::abs(r.imag()) > 1e-9;
  EXPECT_EQ(complex_roots, 2);
  // The roll subsidence fast, the spiral slow (either sign): el is sorted by
  // magnitude.
  EXPECT_LT(std::abs(el[0]), 0.05) << el[0];
  EXPECT_DOUBLE_EQ(el[0].imag(), 0.0);
  EXPECT_LT(el[3].real(), -1.0) << el[3];
  EXPECT_DOUBLE_EQ(el[3].imag(), 0.0);
}

// The quaternion model (datasets/models/six_dof_quaternion.yaml) is the same
// aircraft as the Euler-angle one: flown through a rolling, pitching maneuver
// from the same initial attitude, every output agrees to the integration
// tolerance (both by adaptive Dormand-Prince at 1e-11), and its quaternion
// keeps unit norm.
TEST(SixDof, QuaternionModelFliesAsTheEulerModel) {
  const CompiledModel euler(
      io::ReadModelFile(testing::SourcePath("datasets/models/six_dof.yaml")));
  const CompiledModel quat(io::ReadModelFile(
      testing::SourcePath("datasets/models/six_dof_quaternion.yaml")));
  const int n = 501;  // 10 s at 50 Hz
  const double dt = 0.02;
  Eigen::MatrixXd inputs = Eigen::MatrixXd::Zero(n, euler.num_inputs());
  for (int k = 0; k < n; ++k) {
    const double t = k * dt;
    inputs(k, 0) = kDe + (t > 1 && t < 3 ? -0.03 : 0.0);  // de
    inputs(k, 1) = t > 1 && t < 4 ? 0.08 : 0.0;           // da
    inputs(k, 2) = t > 2 && t < 3 ? 0.03 : 0.0;           // dr
    inputs(k, 3) = kThrust;                               // FE
  }
  std::vector<double> p = Values(euler), xe = kTrimState;
  // The quaternion of (phi, theta, psi) = (0, alpha, 0): [cos(a/2), 0,
  // sin(a/2), 0].
  std::vector<double> xq = {xe[0],
                            xe[1],
                            xe[2],
                            xe[3],
                            xe[4],
                            xe[5],
                            std::cos(kAlpha / 2),
                            0,
                            std::sin(kAlpha / 2),
                            0,
                            0,
                            0,
                            4000};
  AdaptiveStepOptions options;
  options.relative_tolerance = options.absolute_tolerance = 1e-11;
  auto fly = [&](const CompiledModel& m, const std::vector<double>& x0) {
    std::vector<int> outputs;
    for (const auto& o : euler.definition().outputs) {
      outputs.push_back(m.FindOutput(o.name));
      if (outputs.back() < 0) {
        ADD_FAILURE() << m.definition().name << " has no output " << o.name;
        return std::vector<double>();
      }
    }
    const size_t ny = outputs.size();
    std::vector<double> y(n * ny), w;
    EXPECT_EQ(SimulateModelAdaptive(m, inputs, dt, InputInterpolation::kLinear,
                                    p.data(), x0.data(), outputs, options, w,
                                    [&](Eigen::Index k, const double* yk) {
                                      std::copy(yk, yk + ny, y.data() + k * ny);
                                    }),
              -1);
    return y;
  };
  const std::vector<double> ye = fly(euler, xe), yq = fly(quat, xq);
  const size_t ny = euler.definition().outputs.size();
  ASSERT_EQ(ye.size(), n * ny);
  ASSERT_EQ(yq.size(), n * ny);
  double bank = 0;
  for (int k = 0; k < n; ++k) {
    for (size_t j = 0; j < ny; ++j) {
      const double a = ye[k * ny + j], b = yq[k * ny + j];
      EXPECT_NEAR(a, b, 1e-7 * (1 + std::abs(a)))
          << euler.definition().outputs[j].name << " at t = " << k * dt;
    }
    bank = std::max(bank, std::abs(ye[k * ny + 9]));  // phi
  }
  EXPECT_GT(bank, 0.3);  // the maneuver rolls past 17 deg
  // The norm, from the model's own output.
  std::vector<double> norm(n), w;
  ASSERT_EQ(
      SimulateOutputs(quat, inputs, dt, InputInterpolation::kLinear, p.data(),
                      xq.data(), {quat.FindOutput("quaternion_norm")}, w,
                      norm.data()),
      -1);
  for (int k = 0; k < n; ++k) EXPECT_NEAR(norm[k], 1.0, 1e-9) << k * dt;
}

}  // namespace
}  // namespace flightid
