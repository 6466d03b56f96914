#include "flightid/identify/information.h"

#include <Eigen/Eigenvalues>
#include <cmath>
#include <limits>

namespace flightid {

InformationAnalysis AnalyzeInformation(const Eigen::MatrixXd& F) {
  const Eigen::Index p = F.rows();
  const Eigen::VectorXd scale =
      F.diagonal().cwiseMax(1e-300).cwiseSqrt().cwiseInverse();
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(
      scale.asDiagonal() * F * scale.asDiagonal());
  const Eigen::VectorXd lambda = eig.eigenvalues();
  const double lambda_max = p > 0 ? lambda.maxCoeff() : 0.0;
  InformationAnalysis out;
  out.unidentifiable.assign(static_cast<size_t>(p), false);
  Eigen::MatrixXd pinv = Eigen::MatrixXd::Zero(p, p);
  for (Eigen::Index i = 0; i < p; ++i) {
    const Eigen::VectorXd v = eig.eigenvectors().col(i);
    if (lambda[i] > 1e-10 * lambda_max) {
      pinv += v * v.transpose() / lambda[i];
    } else {
      for (Eigen::Index q = 0; q < p; ++q) {
        if (std::abs(v[q]) > 0.2)
          out.unidentifiable[static_cast<size_t>(q)] = true;
      }
    }
  }
  for (Eigen::Index q = 0; q < p; ++q) {
    if (F(q, q) <= 0.0) out.unidentifiable[static_cast<size_t>(q)] = true;
  }
  out.covariance = scale.asDiagonal() * pinv * scale.asDiagonal();
  return out;
}

Eigen::MatrixXd CorrelationFromCovariance(const Eigen::MatrixXd& c) {
  Eigen::MatrixXd r = c;
  for (Eigen::Index a = 0; a < c.rows(); ++a) {
    for (Eigen::Index b = 0; b < c.cols(); ++b) {
      const double d = std::sqrt(c(a, a) * c(b, b));
      r(a, b) = d > 0 ? c(a, b) / d : std::numeric_limits<double>::quiet_NaN();
    }
  }
  return r;
}

}  // namespace flightid
