#include "flightid/frequency/fourier_transform.h"

#include <algorithm>
#include <cmath>
#include <complex>
#include <unsupported/Eigen/FFT>
#include <vector>

#include "flightid/core/error.h"

namespace flightid {

namespace {

using Complex = std::complex<double>;

// The phasor of the recursion is recomputed from cos/sin this often, so the
// rounding of the repeated rotation (about k eps after k steps) stays below
// 1024 eps.
constexpr Eigen::Index kReanchorSamples = 1024;

// Numerical Recipes (3rd ed.) sec. 13.9, for e^{+j w t}: the weight W of the
// interior sum and the end corrections a_0..a_3 of cubic interpolation. W is
// written as (6 + theta^2) / (3 theta^4) 8 sin^4(theta/2) (3 - 4 cos theta +
// cos 2 theta = 8 sin^4(theta/2)), which loses no digits at small theta. The
// closed forms of a_i subtract O(1) terms to O(theta^4); below theta = 0.1 the
// series (to theta^7) are used, whose truncation error there (about 4e-13) is
// below the closed forms' rounding (4e-11).
struct CubicEndCorrection {
  double W = 1.0;
  Complex a[4];
};

CubicEndCorrection CubicWeights(double theta) {
  CubicEndCorrection c;
  const double t = theta, t2 = t * t, t4 = t2 * t2, t6 = t4 * t2;
  const double half_sin = std::sin(0.5 * t);
  c.W = t4 > 0 ? (6.0 + t2) / (3.0 * t4) * 8.0 * std::pow(half_sin, 4) : 1.0;
  if (std::abs(t) < 0.1) {
    c.a[0] = Complex(
        -2.0 / 3.0 + t2 / 45.0 + 103.0 / 15120.0 * t4 - 169.0 / 226800.0 * t6,
        t * (2.0 / 45.0 + 2.0 / 105.0 * t2 - 8.0 / 2835.0 * t4 +
             86.0 / 467775.0 * t6));
    c.a[1] = Complex(
        7.0 / 24.0 - 7.0 / 180.0 * t2 + 5.0 / 3456.0 * t4 - 7.0 / 259200.0 * t6,
        t * (7.0 / 72.0 - t2 / 168.0 + 11.0 / 72576.0 * t4 -
             13.0 / 5987520.0 * t6));
    c.a[2] = Complex(-1.0 / 6.0 + t2 / 45.0 - 5.0 / 6048.0 * t4 + t6 / 64800.0,
                     t * (-7.0 / 90.0 + t2 / 210.0 - 11.0 / 90720.0 * t4 +
                          13.0 / 7484400.0 * t6));
    c.a[3] =
        Complex(1.0 / 24.0 - t2 / 180.0 + 5.0 / 24192.0 * t4 - t6 / 259200.0,
                t * (7.0 / 360.0 - t2 / 840.0 + 11.0 / 362880.0 * t4 -
                     13.0 / 29937600.0 * t6));
    return c;
  }
  const double cth = std::cos(t), sth = std::sin(t), c2 = std::cos(2 * t),
               s2 = std::sin(2 * t), p = 6.0 + t2;
  c.a[0] = Complex((-42.0 + 5.0 * t2 + p * (8.0 * cth - c2)) / (6.0 * t4),
                   (-12.0 * t + 6.0 * t2 * t + p * s2) / (6.0 * t4));
  c.a[1] = Complex((14.0 * (3.0 - t2) - 7.0 * p * cth) / (6.0 * t4),
                   (30.0 * t - 5.0 * p * sth) / (6.0 * t4));
  c.a[2] = Complex((-4.0 * (3.0 - t2) + 2.0 * p * cth) / (3.0 * t4),
                   (-12.0 * t + 2.0 * p * sth) / (3.0 * t4));
  c.a[3] = Complex((2.0 * (3.0 - t2) - p * cth) / (6.0 * t4),
                   (6.0 * t - p * sth) / (6.0 * t4));
  return c;
}

Eigen::Index NextPowerOfTwo(Eigen::Index n) {
  Eigen::Index N = 1;
  while (N < n) N *= 2;
  return N;
}

}  // namespace

std::string ToString(Detrend detrend) {
  switch (detrend) {
    case Detrend::kNone:
      return "none";
    case Detrend::kMean:
      return "mean";
    case Detrend::kLine:
      return "line";
  }
  return "none";
}

bool DetrendFromString(const std::string& name, Detrend* detrend) {
  for (Detrend d : {Detrend::kNone, Detrend::kMean, Detrend::kLine}) {
    if (ToString(d) == name) {
      *detrend = d;
      return true;
    }
  }
  return false;
}

std::string ToString(FourierRule rule) {
  switch (rule) {
    case FourierRule::kEuler:
      return "euler";
    case FourierRule::kTrapezoidal:
      return "trapezoidal";
    case FourierRule::kCubic:
      return "cubic";
  }
  return "euler";
}

bool FourierRuleFromString(const std::string& name, FourierRule* rule) {
  for (FourierRule r :
       {FourierRule::kEuler, FourierRule::kTrapezoidal, FourierRule::kCubic}) {
    if (ToString(r) == name) {
      *rule = r;
      return true;
    }
  }
  return false;
}

std::string ToString(FourierEvaluation evaluation) {
  switch (evaluation) {
    case FourierEvaluation::kAuto:
      return "auto";
    case FourierEvaluation::kRecursion:
      return "recursion";
    case FourierEvaluation::kChirpZ:
      return "chirp_z";
  }
  return "auto";
}

bool FrequencyBand::IsValid(std::string* why) const {
  auto fail = [&](const std::string& m) {
    if (why) *why = m;
    return false;
  };
  if (!std::isfinite(min_frequency_rad_per_s) ||
      !std::isfinite(max_frequency_rad_per_s) || min_frequency_rad_per_s < 0)
    return fail(
        "frequency band: min_frequency_rad_per_s must be finite and >= 0");
  if (max_frequency_rad_per_s < min_frequency_rad_per_s)
    return fail(
        "frequency band: max_frequency_rad_per_s < min_frequency_rad_per_s");
  if (!(spacing_rad_per_s > 0))
    return fail("frequency band: spacing_rad_per_s must be > 0");
  if ((max_frequency_rad_per_s - min_frequency_rad_per_s) / spacing_rad_per_s >
      1e6)
    return fail("frequency band: more than 10^6 frequencies");
  return true;
}

Eigen::VectorXd FrequencyBand::Frequencies() const {
  std::string why;
  if (!IsValid(&why)) throw InputError(why);
  const Eigen::Index count =
      static_cast<Eigen::Index>(
          std::floor((max_frequency_rad_per_s - min_frequency_rad_per_s) /
                         spacing_rad_per_s +
                     1e-9)) +
      1;
  Eigen::VectorXd w(count);
  for (Eigen::Index m = 0; m < count; ++m)
    w[m] = min_frequency_rad_per_s + static_cast<double>(m) * spacing_rad_per_s;
  return w;
}

FrequencyBand FrequencyBand::WithRecordResolution(
    double min_frequency_rad_per_s,
    double max_frequency_rad_per_s,
    double duration_s) {
  FrequencyBand band;
  band.spacing_rad_per_s = 2.0 * M_PI / duration_s;
  // The first multiple of the resolution at or above the minimum.
  band.min_frequency_rad_per_s =
      std::ceil(min_frequency_rad_per_s / band.spacing_rad_per_s - 1e-9) *
      band.spacing_rad_per_s;
  band.max_frequency_rad_per_s = max_frequency_rad_per_s;
  return band;
}

bool FourierTransformOptions::IsValid(std::string* why) const {
  (void)why;
  return true;
}

Eigen::MatrixXd Detrended(const Eigen::MatrixXd& samples, Detrend detrend) {
  Eigen::MatrixXd out = samples;
  const Eigen::Index n = samples.rows();
  if (n == 0 || detrend == Detrend::kNone) return out;
  for (Eigen::Index c = 0; c < samples.cols(); ++c) {
    const double mean = samples.col(c).mean();
    out.col(c).array() -= mean;
    if (detrend == Detrend::kLine && n > 1) {
      // Slope of the least-squares line against k (centered at (n - 1)/2).
      const double kc = 0.5 * static_cast<double>(n - 1);
      double sxy = 0, sxx = 0;
      for (Eigen::Index k = 0; k < n; ++k) {
        const double d = static_cast<double>(k) - kc;
        sxy += d * out(k, c);
        sxx += d * d;
      }
      const double slope = sxy / sxx;
      for (Eigen::Index k = 0; k < n; ++k)
        out(k, c) -= slope * (static_cast<double>(k) - kc);
    }
  }
  return out;
}

bool IsUniformGrid(const Eigen::VectorXd& w, double* step) {
  const Eigen::Index M = w.size();
  *step = M > 1 ? (w[M - 1] - w[0]) / static_cast<double>(M - 1) : 0.0;
  if (M < 2) return true;
  if (!(*step > 0)) return false;
  const double tol = 1e-9 * std::max(w.cwiseAbs().maxCoeff(), *step);
  for (Eigen::Index m = 0; m < M; ++m) {
    if (std::abs(w[m] - (w[0] + static_cast<double>(m) * *step)) > tol)
      return false;
  }
  return true;
}

Eigen::MatrixXcd DirectFourierSums(const Eigen::MatrixXd& x,
                                   const Eigen::VectorXd& theta) {
  const Eigen::Index N = x.rows(), C = x.cols(), M = theta.size();
  Eigen::MatrixXcd S = Eigen::MatrixXcd::Zero(M, C);
  std::vector<Complex> sum(static_cast<size_t>(C));
  for (Eigen::Index m = 0; m < M; ++m) {
    const Complex rotation = std::polar(1.0, -theta[m]);
    Complex phasor(1.0, 0.0);
    std::fill(sum.begin(), sum.end(), Complex(0.0, 0.0));
    for (Eigen::Index k = 0; k < N; ++k) {
      if (k % kReanchorSamples == 0)
        phasor = std::polar(1.0, -theta[m] * static_cast<double>(k));
      for (Eigen::Index c = 0; c < C; ++c)
        sum[static_cast<size_t>(c)] += x(k, c) * phasor;
      phasor *= rotation;
    }
    for (Eigen::Index c = 0; c < C; ++c) S(m, c) = sum[static_cast<size_t>(c)];
  }
  return S;
}

Eigen::MatrixXcd ChirpZFourierSums(const Eigen::MatrixXd& x,
                                   double first,
                                   double step,
                                   Eigen::Index M) {
  // X_m = sum_k x_k e^{-j (first + m step) k}
  //     = c_m sum_k a_k b_{m-k},  a_k = x_k e^{-j first k} c_k,
  //       c_n = e^{-j step n^2 / 2},  b_n = conj(c_n) = e^{+j step n^2 / 2},
  // with n = m - k from -(N-1) to M-1: a linear convolution of length
  // N + M - 1, done circularly with L >= N + M - 1 (a power of two).
  const Eigen::Index N = x.rows(), C = x.cols();
  Eigen::MatrixXcd S(M, C);
  if (M == 0) return S;
  if (N == 0) return Eigen::MatrixXcd::Zero(M, C);
  const Eigen::Index L = NextPowerOfTwo(N + M - 1);
  // n^2 is exact in double (n < 2^26); the phase step n^2 / 2 is rounded to
  // about 1e-16 of itself, 1e-10 rad for a phase of 10^6 rad.
  auto chirp = [&](Eigen::Index n) {
    const double n2 = static_cast<double>(n) * static_cast<double>(n);
    return std::polar(1.0, -0.5 * step * n2);
  };
  Eigen::FFT<double> fft;
  std::vector<Complex> b(static_cast<size_t>(L), Complex(0, 0)), B;
  for (Eigen::Index n = 0; n < M; ++n)
    b[static_cast<size_t>(n)] = std::conj(chirp(n));
  for (Eigen::Index n = 1; n < N; ++n)
    b[static_cast<size_t>(L - n)] = std::conj(chirp(n));
  fft.fwd(B, b);
  std::vector<Complex> a(static_cast<size_t>(L)), A, conv;
  std::vector<Complex> pre(static_cast<size_t>(N));
  for (Eigen::Index k = 0; k < N; ++k)
    pre[static_cast<size_t>(k)] =
        std::polar(1.0, -first * static_cast<double>(k)) * chirp(k);
  for (Eigen::Index c = 0; c < C; ++c) {
    std::fill(a.begin(), a.end(), Complex(0, 0));
    for (Eigen::Index k = 0; k < N; ++k)
      a[static_cast<size_t>(k)] = x(k, c) * pre[static_cast<size_t>(k)];
    fft.fwd(A, a);
    for (size_t i = 0; i < A.size(); ++i) A[i] *= B[i];
    fft.inv(conv, A);
    for (Eigen::Index m = 0; m < M; ++m)
      S(m, c) = chirp(m) * conv[static_cast<size_t>(m)];
  }
  return S;
}

Eigen::MatrixXcd FiniteFourierTransform(
    const Eigen::MatrixXd& samples,
    double dt,
    const Eigen::VectorXd& w,
    const FourierTransformOptions& options) {
  std::string why;
  if (!options.IsValid(&why)) throw InputError(why);
  if (!(dt > 0) || !std::isfinite(dt))
    throw InputError("finite Fourier transform: sample period " +
                     FormatNumber("%.6g", dt) + " s is not positive");
  if (!samples.allFinite())
    throw InputError("finite Fourier transform: the samples are not finite");
  if (!w.allFinite())
    throw InputError(
        "finite Fourier transform: the frequencies are not finite");
  const Eigen::Index N = samples.rows(), C = samples.cols(), M = w.size();
  if (N < (options.rule == FourierRule::kCubic ? 4 : 1))
    throw InputError("finite Fourier transform: " + std::to_string(N) +
                     " samples are too few for the " + ToString(options.rule) +
                     " rule");
  const Eigen::MatrixXd x = Detrended(samples, options.detrend);
  double step = 0;
  const bool uniform = IsUniformGrid(w, &step);
  bool chirp = false;
  switch (options.evaluation) {
    case FourierEvaluation::kRecursion:
      break;
    case FourierEvaluation::kChirpZ:
      if (!uniform)
        throw InputError(
            "finite Fourier transform: the chirp-z transform needs a uniform "
            "frequency grid");
      chirp = true;
      break;
    case FourierEvaluation::kAuto: {
      // Direct: about N M complex multiply-adds per channel; chirp-z: three
      // FFTs of length L, about 15 L log2 L flops.
      const double L = static_cast<double>(NextPowerOfTwo(N + M - 1));
      chirp = uniform && M > 8 &&
              static_cast<double>(N) * static_cast<double>(M) * 8.0 >
                  15.0 * L * std::log2(L);
      break;
    }
  }
  Eigen::MatrixXcd S;
  if (chirp && M > 0) {
    S = ChirpZFourierSums(x, w[0] * dt, step * dt, M);
  } else {
    S = DirectFourierSums(x, w * dt);
  }
  Eigen::MatrixXcd X(M, C);
  for (Eigen::Index m = 0; m < M; ++m) {
    const double theta = w[m] * dt;
    const Complex last_phasor =
        std::polar(1.0, -theta * static_cast<double>(N - 1));
    for (Eigen::Index c = 0; c < C; ++c) {
      Complex value = S(m, c);
      switch (options.rule) {
        case FourierRule::kEuler:
          break;
        case FourierRule::kTrapezoidal:
          value -= 0.5 * (x(0, c) + x(N - 1, c) * last_phasor);
          break;
        case FourierRule::kCubic: {
          const CubicEndCorrection cw = CubicWeights(theta);
          Complex start(0, 0), end(0, 0);
          for (int i = 0; i < 4; ++i) {
            start += std::conj(cw.a[i]) * x(i, c);
            end += cw.a[i] * x(N - 1 - i, c);
          }
          value = cw.W * value + start + last_phasor * end;
          break;
        }
      }
      X(m, c) = dt * value;
    }
  }
  return X;
}

}  // namespace flightid
