// The Fisher information matrix F = J^T W J of an estimate: its inverse (the
// Cramer-Rao covariance) and the directions the data cannot determine. F is
// scaled to unit diagonal (D F D, D = diag(F)^-1/2) so the test does not depend
// on units; eigenvalues below 1e-10 of the largest mark a null space, and every
// parameter with a component over 0.2 in it is reported as not identifiable.
// The covariance is the pseudo-inverse on the remaining space.
#pragma once

#include <Eigen/Core>
#include <complex>
#include <vector>

namespace flightid {

struct InformationAnalysis {
  Eigen::MatrixXd covariance;
  std::vector<bool> unidentifiable;
};

InformationAnalysis AnalyzeInformation(const Eigen::MatrixXd& fisher);

// While one lives on a thread, the FFTs below keep their plans (twiddles and
// buffers, per length: internal::RealFft) on that thread; the last one's end
// frees them. A fit holds one across its transforms; each function below holds
// its own, so without an outer one nothing outlives the call.
class FftPlanScope {
 public:
  FftPlanScope();
  ~FftPlanScope();
  FftPlanScope(const FftPlanScope&) = delete;
  FftPlanScope& operator=(const FftPlanScope&) = delete;
};

// Lagged products s(tau) = sum_k a_k b_(k+tau), tau = -max_lag .. max_lag
// (element max_lag + tau), of many pairs of sequences of one length n, by
// zero-padded FFT: each sequence is transformed once (Transform) and each pair
// costs one inverse transform (Products). Exact to rounding, O(N log N)
// instead of O(n max_lag), with N >= n + max_lag a power of two so that the
// circular lags equal the linear ones. Hold an FftPlanScope across many calls
// so they share their plan.
class LagCorrelator {
 public:
  using Spectrum = std::vector<std::complex<double>>;
  LagCorrelator(Eigen::Index n, Eigen::Index max_lag);
  // The half spectrum (bins 0 .. N/2) of a (n samples) padded with zeros.
  Spectrum Transform(const Eigen::VectorXd& a) const;
  std::vector<double> Products(const Spectrum& a, const Spectrum& b) const;
  Eigen::Index transform_length() const { return N_; }

 private:
  Eigen::Index n_, max_lag_, lags_, N_;
};

// The lagged products of one pair (LagCorrelator); a and b have the same
// length.
std::vector<double> LaggedProducts(const Eigen::VectorXd& a,
                                   const Eigen::VectorXd& b,
                                   Eigen::Index max_lag);

// The middle term of the Morelli & Klein (1997) covariance for colored
// residuals, J^T P J with P_kl = rho(|k - l|) for |k - l| <= max_lag (and 0
// beyond), rho the biased autocovariance of the residual sequence e:
//   rho(tau) = (1/n) sum_k e_k e_{k+tau}.
// J holds the p columns (n samples each) of the sensitivities of one output;
// each column is released once transformed, so the transforms (p x (N/2 + 1)
// complex) take the place of the columns instead of adding to them. Computed
// exactly (to rounding) with zero-padded FFTs, N >= n + max_lag: p + 3
// transforms and one (N + 2) x p matrix product (Parseval) instead of the
// 2 n max_lag p^2 of the direct sum.
Eigen::MatrixXd ColoredResidualProduct(std::vector<std::vector<double>> J,
                                       const Eigen::VectorXd& e,
                                       Eigen::Index max_lag);

}  // namespace flightid
