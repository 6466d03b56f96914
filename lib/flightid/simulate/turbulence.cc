#include "flightid/simulate/turbulence.h"

#include <Eigen/Dense>
#include <cmath>
#include <unsupported/Eigen/MatrixFunctions>

#include "flightid/core/error.h"
#include "flightid/simulate/gaussian_noise.h"

namespace flightid {

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kFoot = 0.3048, kKnot = 1852.0 / 3600.0;

}  // namespace

std::string DrydenTurbulence::Problem() const {
  if (!(airspeed > 0)) return "the airspeed must be positive (m/s)";
  for (double s : {sigma_u, sigma_v, sigma_w}) {
    if (!(s >= 0) || !std::isfinite(s))
      return "the gust intensities (sigma) must be finite and not negative "
             "(m/s)";
  }
  for (double l : {length_u, length_v, length_w}) {
    if (!(l > 0) || !std::isfinite(l))
      return "the scale lengths must be positive (m)";
  }
  if (!(span >= 0) || !std::isfinite(span))
    return "the span must not be negative (m); 0 leaves out the rotary gusts";
  return "";
}

DrydenTurbulence DrydenLowAltitude(const std::string& intensity,
                                   double altitude,
                                   double airspeed,
                                   double span) {
  double w20_kt = 0;
  if (intensity == "light") {
    w20_kt = 15;
  } else if (intensity == "moderate") {
    w20_kt = 30;
  } else if (intensity == "severe") {
    w20_kt = 45;
  } else {
    throw InputError("turbulence intensity '" + intensity +
                     "': use light, moderate or severe, or give sigma and "
                     "length");
  }
  const double h = altitude / kFoot;  // ft
  if (!(h >= 10 && h < 1000)) {
    throw InputError(
        "turbulence: the MIL-F-8785C low-altitude intensities hold for 10 ft "
        "<= h < 1000 ft (3.048 m to 304.8 m); at altitude " +
        FormatNumber("%.6g", altitude) +
        " m give sigma (m/s) and length (m) instead");
  }
  const double f = 0.177 + 0.000823 * h;
  DrydenTurbulence t;
  t.airspeed = airspeed;
  t.span = span;
  t.length_w = h * kFoot;
  t.length_u = t.length_v = h / std::pow(f, 1.2) * kFoot;
  t.sigma_w = 0.1 * w20_kt * kKnot;
  t.sigma_u = t.sigma_v = t.sigma_w / std::pow(f, 0.4);
  return t;
}

DrydenFilter MakeDrydenFilter(const DrydenTurbulence& t) {
  if (const std::string why = t.Problem(); !why.empty())
    throw InputError("turbulence: " + why);
  const double V = t.airspeed;
  const bool rotary = t.span > 0;
  // States: u (1); v (2) and r (1); w (2) and q (1); p (1).
  const int n = rotary ? 8 : 5;
  DrydenFilter f;
  f.A = Eigen::MatrixXd::Zero(n, n);
  f.B = Eigen::MatrixXd::Zero(n, rotary ? 4 : 3);
  f.C = Eigen::MatrixXd::Zero(6, n);
  // u: (K/tau) / (s + 1/tau).
  const double tu = t.length_u / V;
  f.A(0, 0) = -1 / tu;
  f.B(0, 0) = 1;
  f.C(0, 0) = t.sigma_u * std::sqrt(2 * t.length_u / (kPi * V)) / tu;
  // v and w: (K/tau^2) (1 + sqrt(3) tau s) / (s + 1/tau)^2, companion form.
  auto second_order = [&](int row, int noise, int output, double sigma,
                          double length) {
    const double tau = length / V, K = sigma * std::sqrt(length / (kPi * V));
    f.A(row, row + 1) = 1;
    f.A(row + 1, row) = -1 / (tau * tau);
    f.A(row + 1, row + 1) = -2 / tau;
    f.B(row + 1, noise) = 1;
    f.C(output, row) = K / (tau * tau);
    f.C(output, row + 1) = K * std::sqrt(3.0) / tau;
  };
  second_order(1, 1, 1, t.sigma_v, t.length_v);
  second_order(rotary ? 4 : 3, 2, 2, t.sigma_w, t.length_w);
  if (rotary) {
    const double b = t.span;
    // r_g = -(s/V)/(1 + tr s) v_g = -(v_g - z)/(V tr), z' = (v_g - z)/tr;
    // q_g = (w_g - z)/(V tq) likewise.
    auto washout = [&](int z, int gust, int output, double tau, double sign) {
      f.A.row(z) += f.C.row(gust) / tau;
      f.A(z, z) -= 1 / tau;
      f.C.row(output) = sign * f.C.row(gust) / (V * tau);
      f.C(output, z) -= sign / (V * tau);
    };
    washout(3, 1, 5, 3 * b / (kPi * V), -1.0);
    washout(6, 2, 4, 4 * b / (kPi * V), +1.0);
    // p: (K/tau) / (s + 1/tau).
    const double tp = 4 * b / (kPi * V);
    f.A(7, 7) = -1 / tp;
    f.B(7, 3) = 1;
    f.C(3, 7) = t.sigma_w * std::sqrt(0.8 / V) *
                std::pow(kPi / (4 * b), 1.0 / 6) / std::cbrt(t.length_w) / tp;
  }
  return f;
}

Eigen::MatrixXd StationaryCovariance(const DrydenFilter& f) {
  const Eigen::Index n = f.A.rows();
  const Eigen::MatrixXd I = Eigen::MatrixXd::Identity(n, n);
  // (I (x) A + A (x) I) vec(P) = -vec(pi B B').
  Eigen::MatrixXd K = Eigen::MatrixXd::Zero(n * n, n * n);
  for (Eigen::Index i = 0; i < n; ++i) {
    for (Eigen::Index j = 0; j < n; ++j) {
      K.block(i * n, j * n, n, n) += I(i, j) * f.A;
      K.block(i * n, j * n, n, n) += f.A(i, j) * I;
    }
  }
  const Eigen::MatrixXd Q = kPi * f.B * f.B.transpose();
  const Eigen::VectorXd q = Eigen::Map<const Eigen::VectorXd>(Q.data(), n * n);
  const Eigen::VectorXd p = K.partialPivLu().solve(-q);
  const Eigen::MatrixXd P = Eigen::Map<const Eigen::MatrixXd>(p.data(), n, n);
  return 0.5 * (P + P.transpose());
}

Eigen::MatrixXd SimulateDryden(const DrydenTurbulence& t,
                               double dt,
                               int samples,
                               unsigned long long seed) {
  const DrydenFilter f = MakeDrydenFilter(t);
  const Eigen::Index n = f.A.rows();
  // Van Loan: exp([[-A, Q], [0, A']] dt) = [[., Phi^-1 Qd], [0, Phi']].
  Eigen::MatrixXd M = Eigen::MatrixXd::Zero(2 * n, 2 * n);
  M.topLeftCorner(n, n) = -f.A * dt;
  M.topRightCorner(n, n) = kPi * f.B * f.B.transpose() * dt;
  M.bottomRightCorner(n, n) = f.A.transpose() * dt;
  const Eigen::MatrixXd E = M.exp();
  const Eigen::MatrixXd Phi = E.bottomRightCorner(n, n).transpose();
  Eigen::MatrixXd Qd = Phi * E.topRightCorner(n, n);
  Qd = 0.5 * (Qd + Qd.transpose());
  // Square roots of the (semi-definite) covariances: V sqrt(max(L, 0)).
  auto root = [](const Eigen::MatrixXd& S) {
    Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(S);
    return Eigen::MatrixXd(
        es.eigenvectors() *
        es.eigenvalues().cwiseMax(0.0).cwiseSqrt().asDiagonal());
  };
  const Eigen::MatrixXd Gd = root(Qd), G0 = root(StationaryCovariance(f));
  GaussianNoise noise(seed);
  Eigen::VectorXd x(n), e(n);
  for (Eigen::Index i = 0; i < n; ++i) e[i] = noise();
  x = G0 * e;
  Eigen::MatrixXd gusts(samples, 6);
  for (int k = 0; k < samples; ++k) {
    gusts.row(k) = (f.C * x).transpose();
    for (Eigen::Index i = 0; i < n; ++i) e[i] = noise();
    x = Phi * x + Gd * e;
  }
  return gusts;
}

}  // namespace flightid
