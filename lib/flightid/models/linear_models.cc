#include "flightid/models/linear_models.h"

#include <cmath>
#include <initializer_list>
#include <utility>

#include "flightid/core/error.h"

namespace flightid {

namespace {

// B and the inputs of a model from its control derivatives: column j holds
// control j's derivatives in the rows of their equations (`rows`: the row and
// the derivative).
template <typename Control>
void SetControls(const std::vector<Control>& controls,
                 std::initializer_list<std::pair<int, double Control::*>> rows,
                 DescriptorModel* m) {
  m->B.setZero(m->A.rows(), static_cast<Eigen::Index>(controls.size()));
  m->inputs.clear();
  for (size_t j = 0; j < controls.size(); ++j) {
    for (const auto& [row, derivative] : rows)
      m->B(row, static_cast<Eigen::Index>(j)) = controls[j].*derivative;
    m->inputs.push_back({controls[j].name, "rad"});
  }
}

// Appends output rows y = c x + d u to a model whose outputs so far are its
// states.
void AppendOutput(StateSpaceModel* m,
                  const Signal& name,
                  const Eigen::RowVectorXd& c,
                  const Eigen::RowVectorXd& d) {
  const Eigen::Index rows = m->C.rows();
  m->C.conservativeResize(rows + 1, Eigen::NoChange);
  m->D.conservativeResize(rows + 1, Eigen::NoChange);
  m->C.row(rows) = c;
  m->D.row(rows) = d;
  m->outputs.push_back(name);
}

Eigen::RowVectorXd Unit(int n, int i) {
  Eigen::RowVectorXd e = Eigen::RowVectorXd::Zero(n);
  e[i] = 1.0;
  return e;
}

void AppendNormalAcceleration(StateSpaceModel* m,
                              const Eigen::RowVectorXd& c,
                              const Eigen::RowVectorXd& d,
                              double g) {
  AppendOutput(m, {"az", "m/s^2"}, c, d);
  AppendOutput(m, {"nz", "-"}, -c / g, -d / g);
}

void CheckAirspeed(const FlightCondition& fc) {
  if (!(fc.airspeed > 0.0)) {
    throw InputError("the flight condition needs a positive airspeed V (got " +
                     std::to_string(fc.airspeed) + " m/s)");
  }
}

// After a similarity transform the first n outputs are again the (new) states.
StateSpaceModel Retarget(const StateSpaceModel& model,
                         const Eigen::MatrixXd& T,
                         const std::vector<Signal>& states,
                         const std::string& description) {
  StateSpaceModel out = TransformStates(model, T, states, description);
  const Eigen::Index n = out.num_states();
  out.C.topRows(n).setIdentity();
  out.D.topRows(n).setZero();
  for (Eigen::Index i = 0; i < n; ++i) out.outputs[i] = states[i];
  return out;
}

}  // namespace

DescriptorModel LongitudinalStabilityDescriptor(
    const FlightCondition& fc, const LongitudinalStabilityDerivatives& d) {
  CheckAirspeed(fc);
  const double V = fc.airspeed, g = fc.gravity, th0 = fc.gamma0;
  DescriptorModel m;
  m.description = "longitudinal, stability axes";
  m.E.setIdentity(4, 4);
  m.E(0, 0) = V;
  m.E(1, 1) = V - d.Zadot;
  m.E(2, 1) = -d.Madot;
  m.A.resize(4, 4);
  // clang-format off
  m.A << V * d.Xu, d.Xa, 0.0, -g * std::cos(th0),
         V * d.Zu, d.Za, V + d.Zq, -g * std::sin(th0),
         V * d.Mu, d.Ma, d.Mq, 0.0,
         0.0, 0.0, 1.0, 0.0;
  // clang-format on
  SetControls(d.controls,
              {{0, &LongitudinalControl::X},
               {1, &LongitudinalControl::Z},
               {2, &LongitudinalControl::M}},
              &m);
  m.states = {
      {"u_over_V", "-"}, {"alpha", "rad"}, {"q", "rad/s"}, {"theta", "rad"}};
  return m;
}

StateSpaceModel LongitudinalStabilityModel(
    const FlightCondition& fc, const LongitudinalStabilityDerivatives& d) {
  StateSpaceModel m = LongitudinalStabilityDescriptor(fc, d).Reduce();
  const double V = fc.airspeed;
  AppendOutput(&m, {"u", "m/s"}, V * Unit(4, 0),
               Eigen::RowVectorXd::Zero(m.num_inputs()));
  // az = V (alpha' - q) + g sin(th0) theta.
  const Eigen::RowVectorXd c = V * (m.A.row(1) - Unit(4, 2)) +
                               fc.gravity * std::sin(fc.gamma0) * Unit(4, 3);
  AppendNormalAcceleration(&m, c, V * m.B.row(1), fc.gravity);
  return m;
}

DescriptorModel LongitudinalBodyDescriptor(
    const FlightCondition& fc, const LongitudinalBodyDerivatives& d) {
  CheckAirspeed(fc);
  const double U0 = fc.airspeed * std::cos(fc.alpha0),
               W0 = fc.airspeed * std::sin(fc.alpha0);
  const double g = fc.gravity, th0 = fc.BodyTheta0();
  DescriptorModel m;
  m.description = "longitudinal, body axes";
  m.E.setIdentity(4, 4);
  m.E(1, 1) = 1.0 - d.Zwdot;
  m.E(2, 1) = -d.Mwdot;
  m.A.resize(4, 4);
  // clang-format off
  m.A << d.Xu, d.Xw, -W0, -g * std::cos(th0),
         d.Zu, d.Zw, U0 + d.Zq, -g * std::sin(th0),
         d.Mu, d.Mw, d.Mq, 0.0,
         0.0, 0.0, 1.0, 0.0;
  // clang-format on
  SetControls(d.controls,
              {{0, &LongitudinalControl::X},
               {1, &LongitudinalControl::Z},
               {2, &LongitudinalControl::M}},
              &m);
  m.states = {{"u", "m/s"}, {"w", "m/s"}, {"q", "rad/s"}, {"theta", "rad"}};
  return m;
}

StateSpaceModel LongitudinalBodyModel(const FlightCondition& fc,
                                      const LongitudinalBodyDerivatives& d) {
  StateSpaceModel m = LongitudinalBodyDescriptor(fc, d).Reduce();
  const double U0 = fc.airspeed * std::cos(fc.alpha0);
  AppendOutput(&m, {"alpha", "rad"}, Unit(4, 1) / fc.airspeed,
               Eigen::RowVectorXd::Zero(m.num_inputs()));
  // az = w' - U0 q + g sin(th0) theta.
  const Eigen::RowVectorXd c =
      m.A.row(1) - U0 * Unit(4, 2) +
      fc.gravity * std::sin(fc.BodyTheta0()) * Unit(4, 3);
  AppendNormalAcceleration(&m, c, m.B.row(1), fc.gravity);
  return m;
}

DescriptorModel LateralStabilityDescriptor(
    const FlightCondition& fc, const LateralStabilityDerivatives& d) {
  CheckAirspeed(fc);
  if (!(d.Ix > 0.0 && d.Iz > 0.0)) {
    throw InputError("the lateral model needs positive inertias Ix and Iz");
  }
  const double V = fc.airspeed, g = fc.gravity, th0 = fc.gamma0;
  DescriptorModel m;
  m.description = "lateral-directional, stability axes";
  m.E.setIdentity(4, 4);
  m.E(0, 0) = V;
  m.E(1, 3) = -d.Ixz / d.Ix;
  m.E(3, 1) = -d.Ixz / d.Iz;
  m.A.resize(4, 4);
  // clang-format off
  m.A << d.Yb, d.Yp, g * std::cos(th0), d.Yr - V,
         d.Lb, d.Lp, 0.0, d.Lr,
         0.0, 1.0, 0.0, 0.0,
         d.Nb, d.Np, 0.0, d.Nr;
  // clang-format on
  SetControls(d.controls,
              {{0, &LateralControl::Y},
               {1, &LateralControl::L},
               {3, &LateralControl::N}},
              &m);
  m.states = {{"beta", "rad"}, {"p", "rad/s"}, {"phi", "rad"}, {"r", "rad/s"}};
  return m;
}

StateSpaceModel LateralStabilityModel(const FlightCondition& fc,
                                      const LateralStabilityDerivatives& d) {
  StateSpaceModel m = LateralStabilityDescriptor(fc, d).Reduce();
  const double V = fc.airspeed;
  // ay = Y/m = V beta' - g cos(th0) phi + V r.
  const Eigen::RowVectorXd c = V * m.A.row(0) -
                               fc.gravity * std::cos(fc.gamma0) * Unit(4, 2) +
                               V * Unit(4, 3);
  AppendOutput(&m, {"ay", "m/s^2"}, c, V * m.B.row(0));
  return m;
}

StateSpaceModel LateralBodyPrimedModel(const FlightCondition& fc,
                                       const LateralPrimedDerivatives& d) {
  CheckAirspeed(fc);
  const double V = fc.airspeed, a0 = fc.alpha0, th0 = fc.BodyTheta0(),
               g = fc.gravity;
  DescriptorModel m;
  m.description = "lateral-directional, body axes (primed derivatives)";
  m.E.setIdentity(4, 4);
  m.A.resize(4, 4);
  // clang-format off
  m.A << d.Yv, d.Yp_star + std::sin(a0), d.Yr_star - std::cos(a0), g * std::cos(th0) / V,
         d.Lb, d.Lp, d.Lr, 0.0,
         d.Nb, d.Np, d.Nr, 0.0,
         0.0, 1.0, std::tan(th0), 0.0;
  // clang-format on
  SetControls(d.controls,
              {{0, &LateralControl::Y},
               {1, &LateralControl::L},
               {2, &LateralControl::N}},
              &m);
  m.states = {{"beta", "rad"}, {"p", "rad/s"}, {"r", "rad/s"}, {"phi", "rad"}};
  StateSpaceModel ss = m.Reduce();
  // ay = Y/m = V beta' - g cos(th0) phi + U0 r - W0 p.
  const Eigen::RowVectorXd c =
      V * ss.A.row(0) - g * std::cos(th0) * Unit(4, 3) +
      V * std::cos(a0) * Unit(4, 2) - V * std::sin(a0) * Unit(4, 1);
  AppendOutput(&ss, {"ay", "m/s^2"}, c, V * ss.B.row(0));
  return ss;
}

MomentPair PrimedFromUnprimed(MomentPair u, double Ix, double Iz, double Ixz) {
  const double G = 1.0 / (1.0 - Ixz * Ixz / (Ix * Iz));
  return {G * (u.L + Ixz / Ix * u.N), G * (u.N + Ixz / Iz * u.L)};
}

MomentPair UnprimedFromPrimed(MomentPair p, double Ix, double Iz, double Ixz) {
  return {p.L - Ixz / Ix * p.N, p.N - Ixz / Iz * p.L};
}

LateralPrimedDerivatives PrimedFromStability(
    const LateralStabilityDerivatives& d, double airspeed) {
  LateralPrimedDerivatives out;
  auto prime = [&](double L, double N) {
    return PrimedFromUnprimed({L, N}, d.Ix, d.Iz, d.Ixz);
  };
  out.Yv = d.Yb / airspeed;
  out.Yp_star = d.Yp / airspeed;
  out.Yr_star = d.Yr / airspeed;
  const MomentPair b = prime(d.Lb, d.Nb), p = prime(d.Lp, d.Np),
                   r = prime(d.Lr, d.Nr);
  out.Lb = b.L, out.Nb = b.N, out.Lp = p.L, out.Np = p.N, out.Lr = r.L,
  out.Nr = r.N;
  for (const auto& c : d.controls) {
    const MomentPair m = prime(c.L, c.N);
    out.controls.push_back({c.name, c.Y / airspeed, m.L, m.N});
  }
  return out;
}

LateralStabilityDerivatives StabilityFromPrimed(
    const LateralPrimedDerivatives& d,
    double airspeed,
    double Ix,
    double Iz,
    double Ixz) {
  LateralStabilityDerivatives out;
  out.Ix = Ix, out.Iz = Iz, out.Ixz = Ixz;
  auto unprime = [&](double L, double N) {
    return UnprimedFromPrimed({L, N}, Ix, Iz, Ixz);
  };
  out.Yb = d.Yv * airspeed;
  out.Yp = d.Yp_star * airspeed;
  out.Yr = d.Yr_star * airspeed;
  const MomentPair b = unprime(d.Lb, d.Nb), p = unprime(d.Lp, d.Np),
                   r = unprime(d.Lr, d.Nr);
  out.Lb = b.L, out.Nb = b.N, out.Lp = p.L, out.Np = p.N, out.Lr = r.L,
  out.Nr = r.N;
  for (const auto& c : d.controls) {
    const MomentPair m = unprime(c.L, c.N);
    out.controls.push_back({c.name, c.Y * airspeed, m.L, m.N});
  }
  return out;
}

StateSpaceModel LongitudinalBodyToStability(const StateSpaceModel& body,
                                            const FlightCondition& fc) {
  const double ca = std::cos(fc.alpha0), sa = std::sin(fc.alpha0),
               V = fc.airspeed;
  Eigen::MatrixXd T(4, 4);
  // clang-format off
  T << ca / V, sa / V, 0, 0,
       -sa / V, ca / V, 0, 0,
       0, 0, 1, 0,
       0, 0, 0, 1;
  // clang-format on
  return Retarget(
      body, T,
      {{"u_over_V", "-"}, {"alpha", "rad"}, {"q", "rad/s"}, {"theta", "rad"}},
      "longitudinal, stability axes (transformed from body axes)");
}

StateSpaceModel LongitudinalStabilityToBody(const StateSpaceModel& stab,
                                            const FlightCondition& fc) {
  const double ca = std::cos(fc.alpha0), sa = std::sin(fc.alpha0),
               V = fc.airspeed;
  Eigen::MatrixXd T(4, 4);
  // clang-format off
  T << ca * V, -sa * V, 0, 0,
       sa * V, ca * V, 0, 0,
       0, 0, 1, 0,
       0, 0, 0, 1;
  // clang-format on
  return Retarget(
      stab, T, {{"u", "m/s"}, {"w", "m/s"}, {"q", "rad/s"}, {"theta", "rad"}},
      "longitudinal, body axes (transformed from stability axes)");
}

StateSpaceModel LateralBodyToStability(const StateSpaceModel& body,
                                       const FlightCondition& fc) {
  const double ca = std::cos(fc.alpha0), sa = std::sin(fc.alpha0);
  // body [beta, p, r, phi] -> stability [beta, p_s, phi, r_s]
  Eigen::MatrixXd T(4, 4);
  // clang-format off
  T << 1, 0, 0, 0,
       0, ca, sa, 0,
       0, 0, 0, 1,
       0, -sa, ca, 0;
  // clang-format on
  return Retarget(
      body, T,
      {{"beta", "rad"}, {"p", "rad/s"}, {"phi", "rad"}, {"r", "rad/s"}},
      "lateral-directional, stability axes (transformed from body axes)");
}

StateSpaceModel LateralStabilityToBody(const StateSpaceModel& stab,
                                       const FlightCondition& fc) {
  const double ca = std::cos(fc.alpha0), sa = std::sin(fc.alpha0);
  // stability [beta, p_s, phi, r_s] -> body [beta, p, r, phi]
  Eigen::MatrixXd T(4, 4);
  // clang-format off
  T << 1, 0, 0, 0,
       0, ca, 0, -sa,
       0, sa, 0, ca,
       0, 0, 1, 0;
  // clang-format on
  return Retarget(
      stab, T,
      {{"beta", "rad"}, {"p", "rad/s"}, {"r", "rad/s"}, {"phi", "rad"}},
      "lateral-directional, body axes (transformed from stability axes)");
}

}  // namespace flightid
