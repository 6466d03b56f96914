#include "flightid/identify/information.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <complex>
#include <limits>
#include <unsupported/Eigen/FFT>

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

namespace {

// The lags that exist (at most n - 1) and the transform length for them: a
// power of two N >= n + lags, so that circular lags up to `lags` equal the
// linear ones (kissfft's radix-5 butterflies made the smaller 2^a 3^b 5^c
// lengths slower, not faster).
Eigen::Index PaddedLength(Eigen::Index n,
                          Eigen::Index max_lag,
                          Eigen::Index* lags) {
  *lags = std::max<Eigen::Index>(0, std::min<Eigen::Index>(n - 1, max_lag));
  Eigen::Index N = 2;
  while (N < n + *lags) N *= 2;
  return N;
}

}  // namespace

std::vector<double> LaggedProducts(const Eigen::VectorXd& a,
                                   const Eigen::VectorXd& b,
                                   Eigen::Index max_lag) {
  using Complex = std::complex<double>;
  const Eigen::Index n = a.size();
  Eigen::Index lags = 0;
  const Eigen::Index N = PaddedLength(n, max_lag, &lags);
  Eigen::FFT<double> fft;
  fft.SetFlag(Eigen::FFT<double>::HalfSpectrum);
  std::vector<double> padded(static_cast<size_t>(N), 0.0), back;
  std::vector<Complex> A, B;
  std::copy(a.data(), a.data() + n, padded.begin());
  fft.fwd(A, padded);
  std::fill(padded.begin(), padded.end(), 0.0);
  std::copy(b.data(), b.data() + n, padded.begin());
  fft.fwd(B, padded);
  // sum_k a_k b_(k+tau) is the circular cross-correlation: conj(A) B; with
  // N >= n + lags the lags -lags..lags do not wrap.
  for (size_t f = 0; f < A.size(); ++f) A[f] = std::conj(A[f]) * B[f];
  fft.inv(back, A, N);
  std::vector<double> out(static_cast<size_t>(2 * max_lag + 1), 0.0);
  for (Eigen::Index t = -lags; t <= lags; ++t) {
    out[static_cast<size_t>(max_lag + t)] =
        back[static_cast<size_t>(t >= 0 ? t : N + t)];
  }
  return out;
}

Eigen::MatrixXd ColoredResidualProduct(std::vector<std::vector<double>> J,
                                       const Eigen::VectorXd& e,
                                       Eigen::Index max_lag) {
  using Complex = std::complex<double>;
  const Eigen::Index p = static_cast<Eigen::Index>(J.size()), n = e.size();
  Eigen::Index lags = 0;
  const Eigen::Index N = PaddedLength(n, max_lag, &lags);
  Eigen::FFT<double> fft;
  // Real sequences: the half spectrum, bins 0..N/2, holds everything.
  fft.SetFlag(Eigen::FFT<double>::HalfSpectrum);
  // Autocovariance by the periodogram of the zero-padded residuals: with
  // N >= n + lags the circular lags 0..lags equal the linear ones.
  std::vector<double> padded(static_cast<size_t>(N), 0.0), back;
  for (Eigen::Index k = 0; k < n; ++k) padded[static_cast<size_t>(k)] = e[k];
  std::vector<Complex> spectrum;
  fft.fwd(spectrum, padded);
  for (auto& s : spectrum) s = std::norm(s);
  fft.inv(back, spectrum, N);
  // The symmetric kernel rho(|tau|), tau = -lags..lags, placed circularly.
  std::fill(padded.begin(), padded.end(), 0.0);
  for (Eigen::Index t = 0; t <= lags; ++t) {
    const double rho = back[static_cast<size_t>(t)] / static_cast<double>(n);
    padded[static_cast<size_t>(t)] = rho;
    if (t > 0) padded[static_cast<size_t>(N - t)] = rho;
  }
  std::vector<Complex> kernel;
  fft.fwd(kernel, padded);
  // The periodogram and the autocovariance are done with: their memory goes
  // before the p column transforms are made.
  std::vector<Complex>().swap(spectrum);
  std::vector<double>().swap(back);
  std::vector<std::vector<Complex>> columns(static_cast<size_t>(p));
  for (Eigen::Index a = 0; a < p; ++a) {
    std::vector<double>& column = J[static_cast<size_t>(a)];
    std::fill(padded.begin(), padded.end(), 0.0);
    std::copy(column.begin(), column.end(), padded.begin());
    std::vector<double>().swap(column);  // released: its transform replaces it
    fft.fwd(columns[static_cast<size_t>(a)], padded);
  }
  // Parseval: a^T (kernel * b) = (1/N) sum_f conj(A_f) K_f B_f over all N
  // bins; K is real and the bins f and N - f are conjugate, so the inner bins
  // of the half spectrum count twice.
  const size_t half = static_cast<size_t>(N / 2);
  Eigen::MatrixXd product(p, p);
  for (Eigen::Index a = 0; a < p; ++a) {
    for (Eigen::Index b = a; b < p; ++b) {
      const auto& A = columns[static_cast<size_t>(a)];
      const auto& B = columns[static_cast<size_t>(b)];
      double sum = 0.0;
      for (size_t f = 0; f <= half; ++f) {
        const double term = kernel[f].real() * (A[f].real() * B[f].real() +
                                                A[f].imag() * B[f].imag());
        sum += (f == 0 || f == half) ? term : 2.0 * term;
      }
      product(a, b) = product(b, a) = sum / static_cast<double>(N);
    }
  }
  return product;
}

}  // namespace flightid
