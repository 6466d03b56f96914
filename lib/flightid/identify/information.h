// The Fisher information matrix F = J^T W J of an estimate: its inverse (the
// Cramer-Rao covariance) and the directions the data cannot determine. F is
// scaled to unit diagonal (D F D, D = diag(F)^-1/2) so the test does not depend
// on units; eigenvalues below 1e-10 of the largest mark a null space, and every
// parameter with a component over 0.2 in it is reported as not identifiable.
// The covariance is the pseudo-inverse on the remaining space.
#pragma once

#include <Eigen/Core>
#include <vector>

namespace flightid {

struct InformationAnalysis {
  Eigen::MatrixXd covariance;
  std::vector<bool> unidentifiable;
};

InformationAnalysis AnalyzeInformation(const Eigen::MatrixXd& fisher);

// rho_ab = C_ab / sqrt(C_aa C_bb) (NaN where a variance is 0).
Eigen::MatrixXd CorrelationFromCovariance(const Eigen::MatrixXd& covariance);

}  // namespace flightid
