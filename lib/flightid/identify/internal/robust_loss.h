// The noise covariance of output error between relaxations
// (flightid/identify/noise_relaxation.cc): pooled over segments, or weighted by
// the IRLS weights of a robust loss (OutputErrorOptions::robust_loss), and
// those weights.
#pragma once

#include <Eigen/Core>
#include <memory>
#include <vector>

#include "flightid/identify/output_error.h"

namespace flightid::internal {

// R_j = (1/N) sum v^2 over the residuals of all segments (samples x outputs).
Eigen::VectorXd PooledVariance(const std::vector<Eigen::MatrixXd>& residuals);

// R_j = sum w v^2 / sum w over the residuals v (samples x outputs, per
// segment) with the robust weights w (rows k * ny + j, stored as square roots).
Eigen::VectorXd WeightedVariance(
    const std::vector<Eigen::MatrixXd>& residuals,
    const std::vector<std::shared_ptr<std::vector<double>>>& root_weights);

// Sets the square roots of the IRLS weights psi(e)/e of the robust loss at
// e = v / sqrt(R_j); returns the fraction of residuals weighted below 0.5.
double UpdateRobustWeights(
    const OutputErrorOptions& options,
    const std::vector<Eigen::MatrixXd>& residuals,
    const Eigen::VectorXd& R,
    std::vector<std::shared_ptr<std::vector<double>>>* root_weights);

}  // namespace flightid::internal
