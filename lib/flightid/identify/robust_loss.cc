#include "flightid/identify/internal/robust_loss.h"

#include <cmath>

namespace flightid::internal {

Eigen::VectorXd PooledVariance(const std::vector<Eigen::MatrixXd>& residuals) {
  Eigen::VectorXd sum = Eigen::VectorXd::Zero(residuals.front().cols());
  Eigen::Index n = 0;
  for (const auto& v : residuals) {
    sum += v.colwise().squaredNorm().transpose();
    n += v.rows();
  }
  return sum / static_cast<double>(n);
}

Eigen::VectorXd WeightedVariance(
    const std::vector<Eigen::MatrixXd>& residuals,
    const std::vector<std::shared_ptr<std::vector<double>>>& root_weights) {
  const Eigen::Index ny = residuals.front().cols();
  Eigen::VectorXd sum = Eigen::VectorXd::Zero(ny), total = sum;
  for (size_t s = 0; s < residuals.size(); ++s) {
    const auto& v = residuals[s];
    for (Eigen::Index k = 0; k < v.rows(); ++k) {
      for (Eigen::Index j = 0; j < ny; ++j) {
        const double w =
            std::pow((*root_weights[s])[static_cast<size_t>(k * ny + j)], 2);
        sum[j] += w * v(k, j) * v(k, j);
        total[j] += w;
      }
    }
  }
  return sum.cwiseQuotient(total);
}

double UpdateRobustWeights(
    const OutputErrorOptions& o,
    const std::vector<Eigen::MatrixXd>& residuals,
    const Eigen::VectorXd& R,
    std::vector<std::shared_ptr<std::vector<double>>>* root_weights) {
  const bool huber = o.robust_loss == RobustLoss::kHuber;
  const double c = o.robust_scale > 0 ? o.robust_scale : huber ? 1.345 : 2.385;
  size_t low = 0, count = 0;
  for (size_t s = 0; s < residuals.size(); ++s) {
    const auto& v = residuals[s];
    std::vector<double>& w = *(*root_weights)[s];
    for (Eigen::Index k = 0; k < v.rows(); ++k) {
      for (Eigen::Index j = 0; j < v.cols(); ++j) {
        const double e = std::abs(v(k, j)) / std::sqrt(R[j]);
        const double weight =
            huber ? (e <= c ? 1.0 : c / e) : 1.0 / (1.0 + (e / c) * (e / c));
        w[static_cast<size_t>(k * v.cols() + j)] = std::sqrt(weight);
        low += weight < 0.5;
        ++count;
      }
    }
  }
  return count ? static_cast<double>(low) / static_cast<double>(count) : 0.0;
}

}  // namespace flightid::internal
