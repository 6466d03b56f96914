#include "flightid/modes/mode_uncertainty.h"

#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <cmath>

namespace flightid {

double ModeWithUncertainty::Sigma(const std::string& q) const {
  if (q == "wn") return natural_frequency_sigma;
  if (q == "zeta") return damping_ratio_sigma;
  if (q == "inverse_time_constant") return inverse_time_constant_sigma;
  if (q == "time_constant") return time_constant_sigma;
  if (q == "period") return period_sigma;
  return std::nan("");
}

std::vector<ModeWithUncertainty> ModesWithUncertainty(
    const std::function<Eigen::MatrixXd(const Eigen::VectorXd&)>& a_of_theta,
    const Eigen::VectorXd& theta,
    const Eigen::MatrixXd& covariance,
    const StateSpaceModel& model) {
  const ModalAnalysis analysis = AnalyzeModes(model);
  const Eigen::Index p = theta.size();
  std::vector<Eigen::MatrixXd> dA;
  for (Eigen::Index i = 0; i < p; ++i) {
    const double h = 1e-6 * std::max(1.0, std::abs(theta[i]));
    Eigen::VectorXd plus = theta, minus = theta;
    plus[i] += h;
    minus[i] -= h;
    dA.push_back((a_of_theta(plus) - a_of_theta(minus)) / (2 * h));
  }
  // Left eigenvectors: rows of V^-1 (w_k^H = row k of V^-1 satisfies w^H v_k =
  // 1).
  const Eigen::EigenSolver<Eigen::MatrixXd> solver(model.A);
  const Eigen::MatrixXcd V = solver.eigenvectors();
  const Eigen::MatrixXcd W = V.inverse();
  std::vector<ModeWithUncertainty> out;
  for (const Mode& m : analysis.modes) {
    const std::complex<double> lambda = m.characteristics.eigenvalue;
    Eigen::Index k = 0;
    double best = 1e300;
    for (Eigen::Index j = 0; j < solver.eigenvalues().size(); ++j) {
      const double d = std::abs(solver.eigenvalues()[j] - lambda);
      if (d < best) best = d, k = j;
    }
    Eigen::VectorXd g_wn(p), g_zeta(p), g_inv(p), g_tau(p), g_period(p);
    const double mag = std::abs(lambda);
    for (Eigen::Index i = 0; i < p; ++i) {
      const std::complex<double> dl =
          (W.row(k) * dA[static_cast<size_t>(i)].cast<std::complex<double>>() *
           V.col(k))(0, 0);
      const double dwn = (std::conj(lambda) * dl).real() / mag;
      g_wn[i] = dwn;
      g_zeta[i] = -dl.real() / mag + lambda.real() * dwn / (mag * mag);
      g_inv[i] = -dl.real();
      g_tau[i] = dl.real() / (lambda.real() * lambda.real());
      g_period[i] = lambda.imag() != 0
                        ? -2 * 3.14159265358979323846 * dl.imag() /
                              (lambda.imag() * lambda.imag())
                        : 0;
      if (lambda.imag() < 0) g_period[i] = -g_period[i];
    }
    auto sigma = [&](const Eigen::VectorXd& g) {
      return std::sqrt(std::max(0.0, g.dot(covariance * g)));
    };
    ModeWithUncertainty u;
    u.mode = m;
    u.natural_frequency_sigma = sigma(g_wn);
    u.damping_ratio_sigma = m.characteristics.oscillatory ? sigma(g_zeta) : 0.0;
    u.inverse_time_constant_sigma = sigma(g_inv);
    u.time_constant_sigma = sigma(g_tau);
    u.period_sigma = m.characteristics.oscillatory ? sigma(g_period) : 0.0;
    out.push_back(u);
  }
  return out;
}

}  // namespace flightid
