// The check of the whole forward chain: the nonlinear 6-DOF model
// (datasets/models/six_dof.yaml) given a coefficient table, trimmed by Ceres
// (flightid/trim/model_trim.h), linearized by autodiff and cut into its
// stability-axis blocks, gives back the dimensional derivatives that the
// textbook formulas (flightid/models/coefficients.h) make of the same table,
// and the modes of the foundation's linear models built from them
// (flightid/models/linear_models.h), to 1e-6 relative.
//
// The table trims at alpha = 0 (CL0 carries the weight less the thrust's lift,
// Cm0 = 0 so the elevator trims at 0), where body and stability axes coincide
// and the body-axis coefficients of the model are the stability-axis ones of
// the formulas.
#include "flightid/models/aircraft_linearization.h"

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <complex>

#include "flightid/io/model_file.h"
#include "flightid/models/coefficients.h"
#include "flightid/models/linearize.h"
#include "flightid/trim/model_trim.h"
#include "test_util.h"

namespace flightid {
namespace {

constexpr double kV = 104.67, kRho = 0.81935, kS = 30.48, kMass = 7472,
                 kG = 9.80665, kChord = 2.29, kSpan = 14.5, kIx = 30000,
                 kIy = 49000, kIz = 75000, kIxz = 2000;
const double kSigmaT = 3.0 * 3.14159265358979323846 / 180;

std::vector<std::complex<double>> Sorted(const Eigen::MatrixXd& A) {
  const Eigen::VectorXcd e = A.eigenvalues();
  std::vector<std::complex<double>> v(e.data(), e.data() + e.size());
  std::sort(v.begin(), v.end(), [](auto a, auto b) {
    return std::abs(a) != std::abs(b) ? std::abs(a) < std::abs(b)
                                      : a.imag() < b.imag();
  });
  return v;
}

TEST(AircraftLinearization, TrimmedSixDofGivesBackTheTableDerivativesAndModes) {
  CompiledModel model(
      io::ReadModelFile(testing::SourcePath("datasets/models/six_dof.yaml")));
  std::vector<double> p;
  NamedValues table;  // lift/drag and moment coefficients, per rad
  for (const auto& d : model.definition().parameters) {
    p.push_back(d.value);
    table[d.name] = d.value;
  }
  const double qS = 0.5 * kRho * kV * kV * kS;
  const double thrust = qS * table["CD0"] / std::cos(kSigmaT);
  table["CL0"] = (kMass * kG - thrust * std::sin(kSigmaT)) / qS;
  table["Cm0"] = 0.0;
  for (const char* n : {"CL0", "Cm0"})
    p[static_cast<size_t>(model.FindParameter(n))] = table[n];

  TrimOptions spec;
  spec.given = {{"u", kV}, {"FE", 5000.0}};
  spec.free = {"w", "de", "FE"};
  spec.zero = {"u_dot", "w_dot", "q_dot"};
  const TrimSummary t = TrimModel(model, p, spec);
  ASSERT_TRUE(t.IsSolutionUsable());
  ASSERT_LT(t.residual_norm, 1e-9);
  EXPECT_LT(std::abs(t.x[2]), 1e-9 * kV);  // w: alpha = 0
  EXPECT_NEAR(t.u[3], thrust, 1e-6 * thrust);

  const StateSpaceModel full = LinearizeModel(model, p, t.x, t.u);
  const AircraftBlocks blocks = ExtractAircraftBlocks(full, t.x);
  ASSERT_TRUE(blocks.has_longitudinal && blocks.has_lateral);
  EXPECT_LT(blocks.coupling, 1e-12);  // wings level: the blocks decouple
  EXPECT_NEAR(blocks.condition.airspeed, kV, 1e-9);

  // The textbook derivatives of the same table.
  NamedValues stability = StabilityAxisFromLiftDrag(table);
  for (const auto& [name, value] : table) {
    if (name.rfind("CL", 0) != 0 && name.rfind("CD", 0) != 0)
      stability[name] = value;
  }
  ReferenceQuantities ref;
  ref.dynamic_pressure = 0.5 * kRho * kV * kV;
  ref.wing_area = kS, ref.chord = kChord, ref.span = kSpan, ref.mass = kMass;
  ref.Ix = kIx, ref.Iy = kIy, ref.Iz = kIz, ref.airspeed = kV;
  NamedValues expected = DimensionalFromCoefficients(stability, ref);
  expected["XFE"] = std::cos(kSigmaT) / kMass;
  expected["ZFE"] = -std::sin(kSigmaT) / kMass;
  // The throttle: T = kT rho V^lamT dT, lamT = 0 (a jet), kT = 24400 N m^3/kg.
  expected["XdT"] = 24400 * kRho * std::cos(kSigmaT) / kMass;
  expected["ZdT"] = -24400 * kRho * std::sin(kSigmaT) / kMass;
  // Primed moment derivatives from the unprimed ones (Ixz of the body axes,
  // which are the stability axes here).
  for (const char* x : {"b", "p", "r", "da", "dr"}) {
    const MomentPair primed = PrimedFromUnprimed(
        {expected["L" + std::string(x)], expected["N" + std::string(x)]}, kIx,
        kIz, kIxz);
    expected["L" + std::string(x) + "'"] = primed.L;
    expected["N" + std::string(x) + "'"] = primed.N;
  }
  // The gusts enter through the air-relative velocity and rates (u - ug, ...,
  // p - pg, ...): each gust input's derivatives are minus the aerodynamic part
  // of its state's, here all of it (constant thrust, zero rates at trim);
  // w and v act through alpha = w / V and beta = v / V.
  for (const char* x : {"X", "Z", "M"}) {
    const std::string f(x);
    expected[f + "ug"] = -expected[f + "u"];
    expected[f + "wg"] = -expected[f + "a"] / kV;
    expected[f + "qg"] = -expected[f + "q"];
  }
  for (const char* x : {"Y", "L", "N"}) {
    const std::string f(x), prime = f == "Y" ? "" : "'";
    expected[f + "vg" + prime] = -expected[f + "b" + prime] / kV;
    expected[f + "pg" + prime] = -expected[f + "p" + prime];
    expected[f + "rg" + prime] = -expected[f + "r" + prime];
  }
  int compared = 0;
  for (const NamedDerivative& d : blocks.derivatives) {
    const auto it = expected.find(d.name);
    const double want = it == expected.end() ? 0.0 : it->second;
    // Relative to the derivative, or to its block's scale when it is zero.
    const double scale = std::max(std::abs(want), 1e-6);
    EXPECT_LT(std::abs(d.value - want), 1e-6 * scale)
        << d.name << " = " << d.value << " " << d.unit << ", table gives "
        << want;
    compared += it != expected.end();
  }
  EXPECT_GE(compared, 40);  // states, controls and gusts

  // The modes of the foundation's linear models from the expected values.
  FlightCondition fc;
  fc.airspeed = kV;
  LongitudinalStabilityDerivatives lon;
  lon.Xu = expected["Xu"], lon.Xa = expected["Xa"], lon.Zu = expected["Zu"];
  lon.Za = expected["Za"], lon.Zq = expected["Zq"], lon.Mu = expected["Mu"];
  lon.Ma = expected["Ma"], lon.Mq = expected["Mq"];
  LateralStabilityDerivatives lat;
  lat.Yb = expected["Yb"], lat.Yp = expected["Yp"], lat.Yr = expected["Yr"];
  lat.Lb = expected["Lb"], lat.Lp = expected["Lp"], lat.Lr = expected["Lr"];
  lat.Nb = expected["Nb"], lat.Np = expected["Np"], lat.Nr = expected["Nr"];
  lat.Ix = kIx, lat.Iz = kIz, lat.Ixz = kIxz;
  const StateSpaceModel lon_ref = LongitudinalStabilityModel(fc, lon),
                        lat_ref = LateralStabilityModel(fc, lat);
  for (const auto& [got, want] : {std::pair{&blocks.longitudinal, &lon_ref},
                                  std::pair{&blocks.lateral, &lat_ref}}) {
    EXPECT_LT((got->A - want->A).norm(), 1e-6 * want->A.norm())
        << got->description << "\n"
        << got->A << "\nvs\n"
        << want->A;
    const auto a = Sorted(got->A), b = Sorted(want->A);
    for (size_t i = 0; i < a.size(); ++i)
      EXPECT_LT(std::abs(a[i] - b[i]), 1e-6 * std::abs(b[i]))
          << got->description << ": " << a[i] << " vs " << b[i];
  }
}

// Propeller thrust, T = kT rho V^lamT dT with lamT = -1: trimmed on the
// throttle instead of a measured thrust, the speed derivatives gain
// dT/dV = kT rho lamT V^(lamT - 1) dT along the thrust line (cos and -sin
// sigmaT), and the throttle derivative is kT rho V^lamT cos(sigmaT) / m.
TEST(AircraftLinearization, PropellerThrustEntersTheSpeedDerivatives) {
  CompiledModel model(
      io::ReadModelFile(testing::SourcePath("datasets/models/six_dof.yaml")));
  std::vector<double> p;
  for (const auto& d : model.definition().parameters) p.push_back(d.value);
  auto set = [&](const char* n, double v) {
    p[static_cast<size_t>(model.FindParameter(n))] = v;
  };
  const double qS = 0.5 * kRho * kV * kV * kS, CD0 = 0.0431717, kT = 24400;
  const double thrust = qS * CD0 / std::cos(kSigmaT);
  set("CL0", (kMass * kG - thrust * std::sin(kSigmaT)) / qS);
  set("Cm0", 0.0);
  auto blocks = [&](const char* throttle, double start) {
    TrimOptions spec;
    spec.given = {{"u", kV}, {throttle, start}};
    spec.free = {"w", "de", throttle};
    spec.zero = {"u_dot", "w_dot", "q_dot"};
    const TrimSummary t = TrimModel(model, p, spec);
    EXPECT_TRUE(t.IsSolutionUsable());
    EXPECT_LT(t.residual_norm, 1e-9);
    return std::pair{
        ExtractAircraftBlocks(LinearizeModel(model, p, t.x, t.u), t.x),
        t.u[static_cast<size_t>(model.FindInput(throttle))]};
  };
  auto value = [](const AircraftBlocks& b, const std::string& name) {
    for (const auto& d : b.derivatives) {
      if (d.name == name) return d.value;
    }
    ADD_FAILURE() << name << " missing";
    return 0.0;
  };
  const auto [jet, fe] = blocks("FE", 5000.0);
  set("lamT", -1.0);
  const auto [prop, dT] = blocks("dT", 0.5);
  EXPECT_NEAR(fe, thrust, 1e-6 * thrust);
  EXPECT_NEAR(kT * kRho / kV * dT, thrust, 1e-6 * thrust);  // same thrust
  const double dTdV = kT * kRho * -1.0 / (kV * kV) * dT;
  const double dXu = value(prop, "Xu") - value(jet, "Xu"),
               dZu = value(prop, "Zu") - value(jet, "Zu");
  EXPECT_NEAR(dXu, dTdV * std::cos(kSigmaT) / kMass, 1e-6 * std::abs(dXu));
  EXPECT_NEAR(dZu, -dTdV * std::sin(kSigmaT) / kMass, 1e-6 * std::abs(dZu));
  const double XdT = kT * kRho / kV * std::cos(kSigmaT) / kMass;
  EXPECT_NEAR(value(prop, "XdT"), XdT, 1e-6 * XdT);
  // The aerodynamic derivatives do not change.
  for (const char* n : {"Za", "Ma", "Mq", "Lp'", "Nr'"})
    EXPECT_NEAR(value(prop, n), value(jet, n), 1e-9 * std::abs(value(jet, n)))
        << n;
}

}  // namespace
}  // namespace flightid
