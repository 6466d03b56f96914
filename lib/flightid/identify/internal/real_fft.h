// Internal to the identify layer: the discrete Fourier transform of real
// sequences of one power-of-two length N, for the lagged products of
// flightid/identify/information.h (the colored-residual covariance and the
// residual correlations), where a fit runs tens of transforms of one length.
//
// The real transform of length N = 2M is one complex transform of length M
// (Cooley & Tukey 1965): with z_k = x_2k + i x_2k+1 and Z its transform,
//   E_f = (Z_f + conj Z_(M-f)) / 2,   O_f = (Z_f - conj Z_(M-f)) / (2i),
//   X_f = E_f + W^f O_f,   W = exp(-2 pi i / N),   f = 0 .. M
// (E and O the transforms of the even and odd samples; Press et al.,
// "Numerical Recipes", 3rd ed., sec. 12.3). The inverse runs the same steps
// backwards. The complex transform is Stockham's autosort form (Van Loan,
// "Computational Frameworks for the Fast Fourier Transform", 1992, sec. 1.7),
// radix 4 with one radix-2 pass when log2(N/2) is odd: every pass reads one
// buffer and writes the other in order, so no bit-reversal permutation is
// needed, and the real and imaginary parts are kept in separate arrays, so
// that the butterflies of a pass run in SIMD packets. The twiddles
// exp(-2 pi i f / N) are computed once per length, each directly from its
// angle (no recurrence: their error is that of one cos and one sin). The
// transforms of the ATTAS fit (1024 points) took 14.0e6 instructions in five
// fits against 31.1e6 with Eigen's kissfft.
#pragma once

#include <Eigen/Core>
#include <complex>
#include <vector>

namespace flightid::internal {

class RealFft {
 public:
  // N a power of two, N >= 2.
  explicit RealFft(Eigen::Index N);

  Eigen::Index size() const { return N_; }

  // X_f = sum_k x_k exp(-2 pi i f k / N) for f = 0 .. N/2 (the half
  // spectrum: the other bins are the conjugates) of x_0 .. x_(n-1) followed
  // by N - n zeros (0 <= n <= N).
  void Forward(const double* x, Eigen::Index n, std::complex<double>* X) const;

  // x_k = (1/N) sum_f X_f exp(2 pi i f k / N) over all N bins, the bins
  // above N/2 the conjugates of those below: the inverse of Forward, from
  // its N/2 + 1 bins (the imaginary parts of X_0 and X_(N/2) are taken as 0,
  // as a real sequence has them).
  void Inverse(const std::complex<double>* X, double* x) const;

 private:
  // The forward transform of length M_ of (re, im) in place (scratch_ holds
  // the other buffer).
  void Complex(double* re, double* im) const;

  Eigen::Index N_, M_;
  // exp(-2 pi i f / N), f = 0 .. M_.
  std::vector<double> cos_, sin_;
  // The complex transform's twiddles, (cos, sin) pairs in the order of its
  // passes and butterflies (M - 1 pairs at most).
  std::vector<double> twiddles_;
  // The complex transform's data and the other buffer of its passes.
  mutable std::vector<double> re_, im_, scratch_re_, scratch_im_;
};

}  // namespace flightid::internal
