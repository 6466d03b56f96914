#include "flightid/identify/information.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <complex>
#include <limits>
#include <memory>

#include "flightid/identify/internal/real_fft.h"

namespace flightid {

InformationAnalysis AnalyzeInformation(const Eigen::MatrixXd& F) {
  const Eigen::Index p = F.rows();
  if (p == 0) return InformationAnalysis{};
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

namespace {

// The lags that exist (at most n - 1) and the transform length for them: a
// power of two N >= n + lags (the lengths internal::RealFft runs), so that
// circular lags up to `lags` equal the linear ones.
Eigen::Index PaddedLength(Eigen::Index n,
                          Eigen::Index max_lag,
                          Eigen::Index* lags) {
  *lags = std::max<Eigen::Index>(0, std::min<Eigen::Index>(n - 1, max_lag));
  Eigen::Index N = 2;
  while (N < n + *lags) N *= 2;
  return N;
}

// The transforms of this thread while an FftPlanScope lives, one per length
// (a RealFft holds its twiddles and buffers: 4 N doubles), so that the
// transforms of a fit compute their twiddles once instead of once per call;
// the outermost scope's end frees them (a 10^6-sample record's, N = 2^21, is
// 64 MB).
thread_local int fft_scopes = 0;
thread_local std::vector<std::unique_ptr<internal::RealFft>> thread_ffts;

const internal::RealFft& ThreadFft(Eigen::Index N) {
  for (const auto& fft : thread_ffts) {
    if (fft->size() == N) return *fft;
  }
  thread_ffts.push_back(std::make_unique<internal::RealFft>(N));
  return *thread_ffts.back();
}

// The half spectrum (N/2 + 1 bins) of the first n values of `values` padded
// with zeros to N.
void PaddedTransform(const double* values,
                     Eigen::Index n,
                     Eigen::Index N,
                     std::vector<std::complex<double>>* spectrum) {
  spectrum->resize(static_cast<size_t>(N / 2 + 1));
  ThreadFft(N).Forward(values, n, spectrum->data());
}

}  // namespace

FftPlanScope::FftPlanScope() { ++fft_scopes; }

FftPlanScope::~FftPlanScope() {
  if (--fft_scopes == 0) thread_ffts.clear();
}

LagCorrelator::LagCorrelator(Eigen::Index n, Eigen::Index max_lag)
    : n_(n),
      max_lag_(max_lag),
      lags_(0),
      N_(PaddedLength(n, max_lag, &lags_)) {}

LagCorrelator::Spectrum LagCorrelator::Transform(
    const Eigen::VectorXd& a) const {
  const FftPlanScope plans;
  Spectrum out;
  PaddedTransform(a.data(), std::min(n_, a.size()), N_, &out);
  return out;
}

std::vector<double> LagCorrelator::Products(const Spectrum& a,
                                            const Spectrum& b) const {
  const FftPlanScope plans;
  // sum_k a_k b_(k+tau) is the circular cross-correlation: conj(A) B; with
  // N >= n + lags the lags -lags..lags do not wrap.
  Spectrum ab(a.size());
  for (size_t f = 0; f < a.size(); ++f) ab[f] = std::conj(a[f]) * b[f];
  std::vector<double> back(static_cast<size_t>(N_));
  ThreadFft(N_).Inverse(ab.data(), back.data());
  std::vector<double> out(static_cast<size_t>(2 * max_lag_ + 1), 0.0);
  for (Eigen::Index t = -lags_; t <= lags_; ++t) {
    out[static_cast<size_t>(max_lag_ + t)] =
        back[static_cast<size_t>(t >= 0 ? t : N_ + t)];
  }
  return out;
}

std::vector<double> LaggedProducts(const Eigen::VectorXd& a,
                                   const Eigen::VectorXd& b,
                                   Eigen::Index max_lag) {
  const FftPlanScope plans;
  const LagCorrelator correlator(a.size(), max_lag);
  return correlator.Products(correlator.Transform(a), correlator.Transform(b));
}

Eigen::MatrixXd ColoredResidualProduct(std::vector<std::vector<double>> J,
                                       const Eigen::VectorXd& e,
                                       Eigen::Index max_lag) {
  using Complex = std::complex<double>;
  const Eigen::Index p = static_cast<Eigen::Index>(J.size()), n = e.size();
  Eigen::Index lags = 0;
  const Eigen::Index N = PaddedLength(n, max_lag, &lags);
  const FftPlanScope plans;
  const internal::RealFft& fft = ThreadFft(N);
  // Autocovariance by the periodogram of the zero-padded residuals: with
  // N >= n + lags the circular lags 0..lags equal the linear ones.
  std::vector<double> padded(static_cast<size_t>(N)), back(padded.size());
  std::vector<Complex> spectrum;
  PaddedTransform(e.data(), n, N, &spectrum);
  for (auto& s : spectrum) s = std::norm(s);
  fft.Inverse(spectrum.data(), back.data());
  // The symmetric kernel rho(|tau|), tau = -lags..lags, placed circularly.
  std::fill(padded.begin(), padded.end(), 0.0);
  for (Eigen::Index t = 0; t <= lags; ++t) {
    const double rho = back[static_cast<size_t>(t)] / static_cast<double>(n);
    padded[static_cast<size_t>(t)] = rho;
    if (t > 0) padded[static_cast<size_t>(N - t)] = rho;
  }
  std::vector<Complex> kernel(static_cast<size_t>(N / 2 + 1));
  fft.Forward(padded.data(), N, kernel.data());
  std::vector<double>().swap(back);
  // Parseval: a^T (kernel * b) = (1/N) sum_f conj(A_f) K_f B_f over all N
  // bins; K is real and the bins f and N - f are conjugate, so the inner bins
  // of the half spectrum count twice. With X the real and imaginary parts of
  // the column transforms stacked (N + 2 rows) and w those weights, the
  // product is X^T diag(w) X: one matrix product.
  const Eigen::Index half = N / 2, rows = 2 * (half + 1);
  Eigen::VectorXd w(rows);
  for (Eigen::Index f = 0; f <= half; ++f) {
    const double weight = kernel[static_cast<size_t>(f)].real() *
                          ((f == 0 || f == half) ? 1.0 : 2.0) /
                          static_cast<double>(N);
    w[2 * f] = w[2 * f + 1] = weight;
  }
  // The kernel and the periodogram are done with: their memory goes before
  // the p column transforms are made.
  std::vector<Complex>().swap(kernel);
  std::vector<Complex>().swap(spectrum);
  // The columns' transforms take the place of the columns: each column is
  // released once transformed, straight into its real/imaginary column.
  std::vector<Eigen::VectorXd> X(static_cast<size_t>(p));
  for (Eigen::Index a = 0; a < p; ++a) {
    std::vector<double>& column = J[static_cast<size_t>(a)];
    Eigen::VectorXd& x = X[static_cast<size_t>(a)];
    x.resize(rows);
    fft.Forward(column.data(), static_cast<Eigen::Index>(column.size()),
                reinterpret_cast<Complex*>(x.data()));
    std::vector<double>().swap(column);
  }
  // In blocks of rows gathered from the transforms (kept small).
  Eigen::MatrixXd product = Eigen::MatrixXd::Zero(p, p);
  constexpr Eigen::Index kBlock = 32;
  Eigen::MatrixXd block(kBlock, p), weighted(kBlock, p);
  for (Eigen::Index r = 0; r < rows; r += kBlock) {
    const Eigen::Index b = std::min(kBlock, rows - r);
    for (Eigen::Index a = 0; a < p; ++a)
      block.col(a).head(b) = X[static_cast<size_t>(a)].segment(r, b);
    weighted.topRows(b) = w.segment(r, b).asDiagonal() * block.topRows(b);
    product.noalias() += block.topRows(b).transpose() * weighted.topRows(b);
  }
  return 0.5 * (product + product.transpose());
}

}  // namespace flightid
