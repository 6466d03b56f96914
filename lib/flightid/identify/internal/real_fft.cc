#include "flightid/identify/internal/real_fft.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <utility>

namespace flightid::internal {

RealFft::RealFft(Eigen::Index N) : N_(N), M_(N / 2) {
  if (N < 2 || (N & (N - 1)) != 0)
    throw std::invalid_argument("RealFft: the length " + std::to_string(N) +
                                " is not a power of two >= 2");
  const size_t bins = static_cast<size_t>(M_ + 1);
  cos_.resize(bins), sin_.resize(bins);
  const double step = 2.0 * M_PI / static_cast<double>(N_);
  for (size_t f = 0; f < bins; ++f) {
    const double angle = step * static_cast<double>(f);
    cos_[f] = std::cos(angle), sin_[f] = std::sin(angle);
  }
  const size_t m = static_cast<size_t>(M_);
  re_.resize(m), im_.resize(m), scratch_re_.resize(m), scratch_im_.resize(m);
  // The passes' twiddles in the order Complex() uses them: W^(2 s r p) for
  // each butterfly p of each pass and r = 1 .. radix - 1 (W^j = -W^(j - M)
  // past M).
  for (size_t n = m, s = 1; n > 1;) {
    const size_t radix = n % 4 == 0 ? 4 : 2;
    for (size_t p = 0; p < n / radix; ++p) {
      for (size_t r = 1; r < radix; ++r) {
        const size_t j = 2 * s * r * p;
        const double sign = j > m ? -1.0 : 1.0;
        const size_t index = j > m ? j - m : j;
        twiddles_.push_back(sign * cos_[index]);
        twiddles_.push_back(sign * sin_[index]);
      }
    }
    n /= radix, s *= radix;
  }
}

namespace {

using Packet = Eigen::internal::packet_traits<double>::type;

// One source or target of a pass: element q + s i of the real and imaginary
// parts.
struct Lane {
  double* re;
  double* im;
};

// The butterflies (p, q) of one pass for q = q .. s - 1 in steps of V's width
// (V double or an Eigen packet: the same arithmetic in the same order, so the
// same bits either way); returns the q it stopped at. x[r] are the inputs of
// q = 0, y[r] the outputs, w[r - 1] = (c, s) the twiddle c - i s of output r.
// Radix 4 is the DFT of 4 points (X1 = (a - c) - i (b - d), X3 = (a - c) +
// i (b - d)), radix 2 their sum and difference.
template <typename V, int kRadix>
Eigen::Index Butterflies(Eigen::Index q,
                         Eigen::Index s,
                         const Lane* x,
                         const Lane* y,
                         const double (*w)[2]) {
  using Eigen::internal::padd;
  using Eigen::internal::ploadu;
  using Eigen::internal::pmul;
  using Eigen::internal::pset1;
  using Eigen::internal::pstoreu;
  using Eigen::internal::psub;
  constexpr Eigen::Index kWidth = Eigen::internal::unpacket_traits<V>::size;
  // (re + i im)(c - i s), stored at lane r.
  auto rotate_store = [&](int r, const V& re, const V& im, const V& c,
                          const V& sn, Eigen::Index at) {
    pstoreu(y[r].re + at, padd(pmul(re, c), pmul(im, sn)));
    pstoreu(y[r].im + at, psub(pmul(im, c), pmul(re, sn)));
  };
  const V c1 = pset1<V>(w[0][0]), s1 = pset1<V>(w[0][1]);
  if constexpr (kRadix == 2) {
    for (; q + kWidth <= s; q += kWidth) {
      const V a_re = ploadu<V>(x[0].re + q), a_im = ploadu<V>(x[0].im + q);
      const V b_re = ploadu<V>(x[1].re + q), b_im = ploadu<V>(x[1].im + q);
      pstoreu(y[0].re + q, padd(a_re, b_re));
      pstoreu(y[0].im + q, padd(a_im, b_im));
      rotate_store(1, psub(a_re, b_re), psub(a_im, b_im), c1, s1, q);
    }
  } else {
    const V c2 = pset1<V>(w[1][0]), s2 = pset1<V>(w[1][1]);
    const V c3 = pset1<V>(w[2][0]), s3 = pset1<V>(w[2][1]);
    for (; q + kWidth <= s; q += kWidth) {
      const V a_re = ploadu<V>(x[0].re + q), a_im = ploadu<V>(x[0].im + q);
      const V b_re = ploadu<V>(x[1].re + q), b_im = ploadu<V>(x[1].im + q);
      const V c_re = ploadu<V>(x[2].re + q), c_im = ploadu<V>(x[2].im + q);
      const V d_re = ploadu<V>(x[3].re + q), d_im = ploadu<V>(x[3].im + q);
      const V apc_re = padd(a_re, c_re), apc_im = padd(a_im, c_im);
      const V amc_re = psub(a_re, c_re), amc_im = psub(a_im, c_im);
      const V bpd_re = padd(b_re, d_re), bpd_im = padd(b_im, d_im);
      const V bmd_re = psub(b_re, d_re), bmd_im = psub(b_im, d_im);
      pstoreu(y[0].re + q, padd(apc_re, bpd_re));
      pstoreu(y[0].im + q, padd(apc_im, bpd_im));
      rotate_store(1, padd(amc_re, bmd_im), psub(amc_im, bmd_re), c1, s1, q);
      rotate_store(2, psub(apc_re, bpd_re), psub(apc_im, bpd_im), c2, s2, q);
      rotate_store(3, psub(amc_re, bmd_im), padd(amc_im, bmd_re), c3, s3, q);
    }
  }
  return q;
}

}  // namespace

void RealFft::Complex(double* re, double* im) const {
  // Pass by pass, n the length of the sub-transforms still to do and s their
  // number (n s = M), m = n / radix: element q + s (p + r m) of the source is
  // input r of butterfly (p, q), and its output r, times the twiddle
  // exp(-2 pi i r p / n) = W^(2 s r p), goes to q + s (radix p + r)
  // (Stockham's decimation in frequency). Radix 4 while n allows, then one
  // radix-2 pass when log2 M is odd; the twiddles come in order from
  // twiddles_.
  Lane source{re, im}, target{scratch_re_.data(), scratch_im_.data()};
  const double(*w)[2] = reinterpret_cast<const double(*)[2]>(twiddles_.data());
  for (Eigen::Index n = M_, s = 1; n > 1;
       s *= n % 4 == 0 ? 4 : 2, n /= n % 4 == 0 ? 4 : 2) {
    if (n % 4 == 0) {
      const Eigen::Index m = n / 4;
      for (Eigen::Index p = 0; p < m; ++p, w += 3) {
        const Eigen::Index in = s * p, out = 4 * s * p;
        const Lane x[4] = {
            {source.re + in, source.im + in},
            {source.re + in + s * m, source.im + in + s * m},
            {source.re + in + 2 * s * m, source.im + in + 2 * s * m},
            {source.re + in + 3 * s * m, source.im + in + 3 * s * m}};
        const Lane y[4] = {{target.re + out, target.im + out},
                           {target.re + out + s, target.im + out + s},
                           {target.re + out + 2 * s, target.im + out + 2 * s},
                           {target.re + out + 3 * s, target.im + out + 3 * s}};
        // s = 1 (the first pass): one butterfly, no packet.
        const Eigen::Index q =
            s == 1 ? 0 : Butterflies<Packet, 4>(0, s, x, y, w);
        Butterflies<double, 4>(q, s, x, y, w);
      }
    } else {
      const Eigen::Index m = n / 2;
      for (Eigen::Index p = 0; p < m; ++p, ++w) {
        const Eigen::Index in = s * p, out = 2 * s * p;
        const Lane x[2] = {{source.re + in, source.im + in},
                           {source.re + in + s * m, source.im + in + s * m}};
        const Lane y[2] = {{target.re + out, target.im + out},
                           {target.re + out + s, target.im + out + s}};
        const Eigen::Index q = Butterflies<Packet, 2>(0, s, x, y, w);
        Butterflies<double, 2>(q, s, x, y, w);
      }
    }
    std::swap(source, target);
  }
  if (source.re != re) {
    std::copy(source.re, source.re + M_, re);
    std::copy(source.im, source.im + M_, im);
  }
}

void RealFft::Forward(const double* x,
                      Eigen::Index n,
                      std::complex<double>* X) const {
  // z_k = x_2k + i x_2k+1, the samples past n zero.
  n = std::clamp<Eigen::Index>(n, 0, N_);
  Eigen::Index k = 0;
  for (; 2 * k + 1 < n; ++k) re_[k] = x[2 * k], im_[k] = x[2 * k + 1];
  if (2 * k < n) re_[k] = x[2 * k], im_[k] = 0.0, ++k;
  std::fill(re_.begin() + k, re_.end(), 0.0);
  std::fill(im_.begin() + k, im_.end(), 0.0);
  Complex(re_.data(), im_.data());
  X[0] = {re_[0] + im_[0], 0.0};
  X[M_] = {re_[0] - im_[0], 0.0};
  for (Eigen::Index f = 1; f < M_; ++f) {
    const Eigen::Index g = M_ - f;
    // E = (Z_f + conj Z_g) / 2, O = (Z_f - conj Z_g) / (2i).
    const double er = 0.5 * (re_[f] + re_[g]), ei = 0.5 * (im_[f] - im_[g]);
    const double orr = 0.5 * (im_[f] + im_[g]), oi = -0.5 * (re_[f] - re_[g]);
    const double c = cos_[static_cast<size_t>(f)],
                 s = sin_[static_cast<size_t>(f)];
    // E + (c - i s) O
    X[f] = {er + c * orr + s * oi, ei + c * oi - s * orr};
  }
}

void RealFft::Inverse(const std::complex<double>* X, double* x) const {
  for (Eigen::Index f = 0; f < M_; ++f) {
    const Eigen::Index g = M_ - f;
    const double fr = X[f].real(), fi = f == 0 ? 0.0 : X[f].imag();
    const double gr = X[g].real(), gi = f == 0 ? 0.0 : X[g].imag();
    // E = (X_f + conj X_g) / 2, O = (X_f - conj X_g) / 2 (c + i s): the
    // transforms of the even and odd samples; Z = E + i O, conjugated for
    // the forward transform to run the inverse.
    const double er = 0.5 * (fr + gr), ei = 0.5 * (fi - gi);
    const double dr = 0.5 * (fr - gr), di = 0.5 * (fi + gi);
    const double c = cos_[static_cast<size_t>(f)],
                 s = sin_[static_cast<size_t>(f)];
    const double orr = dr * c - di * s, oi = dr * s + di * c;
    re_[f] = er - oi;
    im_[f] = -(ei + orr);
  }
  Complex(re_.data(), im_.data());
  const double scale = 1.0 / static_cast<double>(M_);
  for (Eigen::Index k = 0; k < M_; ++k) {
    x[2 * k] = scale * re_[k];
    x[2 * k + 1] = -scale * im_[k];
  }
}

}  // namespace flightid::internal
