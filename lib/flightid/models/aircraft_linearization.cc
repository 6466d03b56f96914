#include "flightid/models/aircraft_linearization.h"

#include <cmath>

#include "flightid/core/error.h"

namespace flightid {

namespace {

// Rows x of A, B for the states `index` with the scaling x_block = S x.
StateSpaceModel Block(const StateSpaceModel& full,
                      const std::vector<int>& index,
                      const std::vector<double>& scale,
                      const std::vector<Signal>& names) {
  const int n = static_cast<int>(index.size());
  StateSpaceModel b;
  b.A.resize(n, n);
  b.B.resize(n, full.num_inputs());
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j)
      b.A(i, j) = scale[i] * full.A(index[i], index[j]) / scale[j];
    b.B.row(i) = scale[i] * full.B.row(index[i]);
  }
  b.C = Eigen::MatrixXd::Identity(n, n);
  b.D = Eigen::MatrixXd::Zero(n, full.num_inputs());
  b.states = names;
  b.outputs = names;
  b.inputs = full.inputs;
  return b;
}

}  // namespace

AircraftBlocks ExtractAircraftBlocks(const StateSpaceModel& linear,
                                     const std::vector<double>& x0,
                                     double gravity) {
  auto find = [&](const char* name) { return FindSignal(linear.states, name); };
  auto at = [&](int i) { return x0[static_cast<size_t>(i)]; };
  const int u = find("u"), v = find("v"), w = find("w"), V = find("V"),
            alpha = find("alpha"), beta = find("beta"), p = find("p"),
            q = find("q"), r = find("r"), phi = find("phi"),
            theta = find("theta");
  AircraftBlocks out;
  FlightCondition& fc = out.condition;
  fc.gravity = gravity;
  const bool body = u >= 0 && w >= 0, air = V >= 0 && alpha >= 0;
  if (body) {
    const double vv = v >= 0 ? at(v) : 0.0;
    fc.airspeed = std::sqrt(at(u) * at(u) + vv * vv + at(w) * at(w));
    fc.alpha0 = std::atan2(at(w), at(u));
  } else if (air) {
    fc.airspeed = at(V);
    fc.alpha0 = at(alpha);
  }
  if (theta >= 0) fc.gamma0 = at(theta) - fc.alpha0;
  std::vector<int> taken;
  const double Vt = fc.airspeed;
  if ((body || air) && q >= 0 && theta >= 0 && Vt > 0) {
    out.has_longitudinal = true;
    if (body) {
      const StateSpaceModel b =
          Block(linear, {u, w, q, theta}, {1, 1, 1, 1},
                {{"u", "m/s"}, {"w", "m/s"}, {"q", "rad/s"}, {"theta", "rad"}});
      out.longitudinal = LongitudinalBodyToStability(b, fc);
    } else {
      out.longitudinal = Block(linear, {V, alpha, q, theta}, {1 / Vt, 1, 1, 1},
                               {{"u_over_V", "-"},
                                {"alpha", "rad"},
                                {"q", "rad/s"},
                                {"theta", "rad"}});
    }
    out.longitudinal.description =
        "longitudinal, stability axes, x = [u/V, alpha, q, theta]";
    taken.insert(taken.end(), {body ? u : V, body ? w : alpha, q, theta});
    const Eigen::MatrixXd& A = out.longitudinal.A;
    const Eigen::MatrixXd& B = out.longitudinal.B;
    auto add = [&](const std::string& n, const std::string& unit, double x) {
      out.derivatives.push_back({n, unit, x});
    };
    add("Xu", "1/s", A(0, 0));
    add("Xa", "m/s^2", Vt * A(0, 1));
    add("Zu", "1/s", A(1, 0));
    add("Za", "m/s^2", Vt * A(1, 1));
    add("Zq", "m/s", Vt * (A(1, 2) - 1));
    add("Mu", "1/(m*s)", A(2, 0) / Vt);
    add("Ma", "1/s^2", A(2, 1));
    add("Mq", "1/s", A(2, 2));
    for (int k = 0; k < B.cols(); ++k) {
      if (B.col(k).head(3).norm() == 0) continue;
      const Signal& in = linear.inputs[static_cast<size_t>(k)];
      const std::string per = " per " + in.unit;
      add("X" + in.name, "m/s^2" + per, Vt * B(0, k));
      add("Z" + in.name, "m/s^2" + per, Vt * B(1, k));
      add("M" + in.name, "1/s^2" + per, B(2, k));
    }
  }
  const bool sideslip = body ? v >= 0 : beta >= 0;
  if (sideslip && p >= 0 && r >= 0 && phi >= 0 && Vt > 0) {
    out.has_lateral = true;
    const StateSpaceModel b = Block(
        linear, {body ? v : beta, p, r, phi}, {body ? 1 / Vt : 1, 1, 1, 1},
        {{"beta", "rad"}, {"p", "rad/s"}, {"r", "rad/s"}, {"phi", "rad"}});
    out.lateral = LateralBodyToStability(b, fc);
    out.lateral.description =
        "lateral-directional, stability axes, x = [beta, p, phi, r]";
    taken.insert(taken.end(), {body ? v : beta, p, r, phi});
    const Eigen::MatrixXd& A = out.lateral.A;
    const Eigen::MatrixXd& B = out.lateral.B;
    auto add = [&](const std::string& n, const std::string& unit, double x) {
      out.derivatives.push_back({n, unit, x});
    };
    add("Yb", "m/s^2", Vt * A(0, 0));
    add("Yp", "m/s", Vt * A(0, 1));
    add("Yr", "m/s", Vt * (A(0, 3) + 1));
    add("Lb'", "1/s^2", A(1, 0));
    add("Lp'", "1/s", A(1, 1));
    add("Lr'", "1/s", A(1, 3));
    add("Nb'", "1/s^2", A(3, 0));
    add("Np'", "1/s", A(3, 1));
    add("Nr'", "1/s", A(3, 3));
    for (int k = 0; k < B.cols(); ++k) {
      if (B(0, k) == 0 && B(1, k) == 0 && B(3, k) == 0) continue;
      const Signal& in = linear.inputs[static_cast<size_t>(k)];
      const std::string per = " per " + in.unit;
      add("Y" + in.name, "m/s^2" + per, Vt * B(0, k));
      add("L" + in.name + "'", "1/s^2" + per, B(1, k));
      add("N" + in.name + "'", "1/s^2" + per, B(3, k));
    }
  }
  if (!out.has_longitudinal && !out.has_lateral) {
    throw InputError(
        "the model has neither the longitudinal states (u, w or V, alpha; q; "
        "theta) nor the lateral ones (v or beta; p; r; phi) of an aircraft");
  }
  // What the blocks leave out: entries of A between a block's states and any
  // other state.
  std::vector<bool> in_block(static_cast<size_t>(linear.num_states()), false);
  for (int i : taken) in_block[static_cast<size_t>(i)] = true;
  double inside = 0, across = 0;
  const std::vector<int> lon(taken.begin(),
                             taken.begin() + (out.has_longitudinal ? 4 : 0));
  const std::vector<int> lat(taken.begin() + (out.has_longitudinal ? 4 : 0),
                             taken.end());
  for (const auto* group : {&lon, &lat}) {
    for (int i : *group) {
      for (int j = 0; j < linear.num_states(); ++j) {
        bool same = false;
        for (int k : *group) same = same || k == j;
        const double a = std::abs(linear.A(i, j));
        if (same) {
          inside = std::max(inside, a);
        } else {
          across = std::max(across, a);
        }
      }
    }
  }
  out.coupling = inside > 0 ? across / inside : 0.0;
  return out;
}

}  // namespace flightid
