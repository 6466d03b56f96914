// The information-matrix helpers of flightid/identify/information.h.
#include "flightid/identify/information.h"

#include <gtest/gtest.h>

#include <random>

namespace flightid {
namespace {

// J^T P J summed directly over (k, l), |k - l| <= L: the definition the FFT
// form must reproduce.
Eigen::MatrixXd DirectProduct(const Eigen::MatrixXd& J,
                              const Eigen::VectorXd& e,
                              Eigen::Index lags) {
  const Eigen::Index n = J.rows();
  Eigen::MatrixXd P = Eigen::MatrixXd::Zero(n, n);
  for (Eigen::Index t = 0; t <= lags; ++t) {
    const double rho =
        e.head(n - t).dot(e.tail(n - t)) / static_cast<double>(n);
    for (Eigen::Index k = 0; k + t < n; ++k) P(k, k + t) = P(k + t, k) = rho;
  }
  return J.transpose() * P * J;
}

// J as output error passes it: one vector per column.
Eigen::MatrixXd Product(const Eigen::MatrixXd& J,
                        const Eigen::VectorXd& e,
                        Eigen::Index lags) {
  std::vector<std::vector<double>> columns;
  for (Eigen::Index a = 0; a < J.cols(); ++a)
    columns.emplace_back(J.col(a).data(), J.col(a).data() + J.rows());
  return ColoredResidualProduct(std::move(columns), e, lags);
}

TEST(ColoredResidualProduct, EqualsTheDirectSum) {
  std::mt19937 rng(7);
  std::normal_distribution<double> normal;
  for (const auto& [n, lags] :
       {std::pair<int, int>{300, 40}, {257, 256}, {64, 0}, {100, 500}}) {
    Eigen::MatrixXd J(n, 5);
    Eigen::VectorXd e(n);
    double previous = 0.0;
    for (int k = 0; k < n; ++k) {
      for (int a = 0; a < 5; ++a) J(k, a) = normal(rng) + 0.1 * a;
      previous = 0.8 * previous + normal(rng);  // colored: AR(1)
      e[k] = previous;
    }
    const Eigen::MatrixXd direct = DirectProduct(J, e, std::min(n - 1, lags));
    const Eigen::MatrixXd fft = Product(J, e, lags);
    // Rounding of N-point transforms: a few 1e-16 relative per level.
    EXPECT_LT((fft - direct).norm(), 1e-12 * direct.norm())
        << "n " << n << " lags " << lags;
  }
}

// The lagged products by FFT equal the direct sums sum_k a_k b_(k+tau).
TEST(LaggedProducts, EqualTheDirectSums) {
  std::mt19937 rng(11);
  std::normal_distribution<double> normal;
  for (const auto& [n, lags] :
       {std::pair<int, int>{300, 40}, {64, 63}, {10, 0}, {100, 500}}) {
    Eigen::VectorXd a(n), b(n);
    for (int k = 0; k < n; ++k) a[k] = normal(rng), b[k] = normal(rng) + 0.3;
    const std::vector<double> fft = LaggedProducts(a, b, lags);
    ASSERT_EQ(fft.size(), static_cast<size_t>(2 * lags + 1));
    for (int tau = -lags; tau <= lags; ++tau) {
      double direct = 0;
      for (int k = 0; k < n; ++k) {
        if (k + tau >= 0 && k + tau < n) direct += a[k] * b[k + tau];
      }
      // Lags beyond n - 1 have no terms: 0.
      EXPECT_NEAR(fft[static_cast<size_t>(lags + tau)], direct, 1e-12 * n)
          << "n " << n << " tau " << tau;
    }
  }
}

TEST(ColoredResidualProduct, WhiteResidualsGiveTheFisherTerm) {
  // With lag 0 only, P = rho0 I: J^T P J = rho0 J^T J.
  Eigen::MatrixXd J = Eigen::MatrixXd::Random(50, 3);
  Eigen::VectorXd e = Eigen::VectorXd::Random(50);
  const double rho0 = e.squaredNorm() / 50.0;
  EXPECT_LT((Product(J, e, 0) - rho0 * J.transpose() * J).norm(),
            1e-13 * (J.transpose() * J).norm());
}

}  // namespace
}  // namespace flightid
