// Confidence intervals on modal characteristics, propagated to first order from
// the parameter covariance (the delta method). For a simple eigenvalue lambda
// of A with right and left eigenvectors v, w (w^H A = lambda w^H), d lambda / d
// theta_i = w^H (dA/dtheta_i) v / (w^H v) (Wilkinson, "The Algebraic Eigenvalue
// Problem", 1965, sec. 2.8). Then
//   d wn = Re(conj(lambda) d lambda) / |lambda|,   zeta = -Re(lambda) /
//   |lambda|, d tau = d lambda / lambda^2 (real roots),      sigma(q) =
//   sqrt(g^T Cov g).
// dA/dtheta_i comes from central differences of the exact (autodiff)
// linearization; A is linear in the derivatives of the linear models, where
// they are exact to rounding.
#pragma once

#include <Eigen/Core>
#include <functional>
#include <string>
#include <vector>

#include "flightid/modes/modal_analysis.h"

namespace flightid {

struct ModeWithUncertainty {
  Mode mode;
  double natural_frequency_sigma = 0;      // rad/s
  double damping_ratio_sigma = 0;          // -
  double inverse_time_constant_sigma = 0;  // 1/s
  double time_constant_sigma = 0;          // s
  double period_sigma = 0;                 // s
  // sigma of ModeQuantity(quantity) ("wn", "zeta", "inverse_time_constant",
  // "time_constant", "period").
  double Sigma(const std::string& quantity) const;
};

// `a_of_theta(theta)` gives the state matrix for a parameter vector; `theta`
// and `covariance` are the free parameters and their covariance.
std::vector<ModeWithUncertainty> ModesWithUncertainty(
    const std::function<Eigen::MatrixXd(const Eigen::VectorXd&)>& a_of_theta,
    const Eigen::VectorXd& theta,
    const Eigen::MatrixXd& covariance,
    const StateSpaceModel& model_at_theta);

}  // namespace flightid
