// The information-matrix helpers of flightid/identify/information.h.
#include "flightid/identify/information.h"

#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <limits>
#include <random>

#include "flightid/identify/internal/real_fft.h"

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

// The DFT of x (length N) by its definition, in long double, the angles
// reduced exactly (f k mod N) before their exponentials are looked up.
std::vector<std::complex<long double>> DirectTransform(
    const std::vector<double>& x) {
  const size_t N = x.size();
  std::vector<std::complex<long double>> root(N);
  for (size_t j = 0; j < N; ++j) {
    const long double angle = -2.0L * 3.141592653589793238462643383279503L *
                              static_cast<long double>(j) /
                              static_cast<long double>(N);
    root[j] = {std::cos(angle), std::sin(angle)};
  }
  std::vector<std::complex<long double>> X(N / 2 + 1);
  for (size_t f = 0; f <= N / 2; ++f) {
    for (size_t k = 0; k < N; ++k)
      X[f] += static_cast<long double>(x[k]) * root[(f * k) % N];
  }
  return X;
}

// The norm-wise error bound of a radix-2 FFT (Higham, "Accuracy and Stability
// of Numerical Algorithms", 2nd ed., 2002, Thm 24.2): |X^ - X| <= log2(N) eta
// |X| / (1 - log2(N) eta), eta = mu + gamma_4 (sqrt(2) + mu), mu the error of
// the twiddles (one cos and one sin: about 1 ulp); eta is then about 7 eps.
// The real transform's last step adds two butterflies' worth (log2 N + 2).
double FftBound(size_t N) {
  const double eps = std::numeric_limits<double>::epsilon();
  return (std::log2(static_cast<double>(N)) + 2.0) * 7.0 * eps;
}

TEST(RealFft, ForwardEqualsTheDefinitionWithinHighamsBound) {
  std::mt19937 rng(5);
  std::normal_distribution<double> normal;
  for (size_t N = 2; N <= 2048; N *= 2) {
    // Full and zero-padded (n < N, odd and even n) sequences.
    for (const size_t n : {N, N / 2 + 1, N / 2, size_t{1}}) {
      std::vector<double> x(N, 0.0);
      for (size_t k = 0; k < n; ++k) x[k] = normal(rng) + 0.5;
      const internal::RealFft fft(static_cast<Eigen::Index>(N));
      std::vector<std::complex<double>> X(N / 2 + 1);
      fft.Forward(x.data(), static_cast<Eigen::Index>(n), X.data());
      const auto exact = DirectTransform(x);
      long double error = 0, norm = 0;
      for (size_t f = 0; f <= N / 2; ++f) {
        const std::complex<long double> d =
            std::complex<long double>(X[f].real(), X[f].imag()) - exact[f];
        error += std::norm(d), norm += std::norm(exact[f]);
      }
      EXPECT_LE(std::sqrt(static_cast<double>(error)),
                FftBound(N) * std::sqrt(static_cast<double>(norm)))
          << "N " << N << " n " << n;
      EXPECT_EQ(X[0].imag(), 0.0);
      EXPECT_EQ(X[N / 2].imag(), 0.0);
    }
  }
}

TEST(RealFft, InverseUndoesForwardWithinTwiceTheBound) {
  std::mt19937 rng(9);
  std::normal_distribution<double> normal;
  for (size_t N = 2; N <= 4096; N *= 2) {
    std::vector<double> x(N), back(N);
    for (double& v : x) v = normal(rng);
    const internal::RealFft fft(static_cast<Eigen::Index>(N));
    std::vector<std::complex<double>> X(N / 2 + 1);
    fft.Forward(x.data(), static_cast<Eigen::Index>(N), X.data());
    fft.Inverse(X.data(), back.data());
    double error = 0, norm = 0;
    for (size_t k = 0; k < N; ++k)
      error += std::pow(back[k] - x[k], 2), norm += x[k] * x[k];
    EXPECT_LE(std::sqrt(error), 2.0 * FftBound(N) * std::sqrt(norm))
        << "N " << N;
  }
}

TEST(RealFft, RefusesLengthsThatAreNotPowersOfTwo) {
  EXPECT_THROW(internal::RealFft(0), std::invalid_argument);
  EXPECT_THROW(internal::RealFft(1), std::invalid_argument);
  EXPECT_THROW(internal::RealFft(12), std::invalid_argument);
}

}  // namespace
}  // namespace flightid
