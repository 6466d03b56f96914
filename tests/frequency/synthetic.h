// Synthetic flights for the frequency-domain tests: smooth inputs defined in
// continuous time (so their samples are exact) and linear models integrated by
// classical RK4 with `substeps` steps per sample (local error O(h^5), h =
// dt / substeps: below 1e-10 of the signals here), so the finite Fourier
// transforms see the continuous-time relation Y = G U and no zero-order-hold
// delay.
#pragma once

#include <Eigen/Core>
#include <cmath>
#include <functional>
#include <random>
#include <unsupported/Eigen/FFT>
#include <vector>

#include "flightid/core/state_space.h"

namespace flightid::testing {

// u(t) = e(t) sum_k a sin(w_k (t - t0) + phi_k) on [t0, t1], 0 elsewhere,
// with the envelope e(t) = sin^2(pi (t - t0) / (t1 - t0)) (zero with its
// slope at both ends), w_k spread over [w_low, w_high], Schroeder phases
// phi_k = -pi k^2 / K (low peak factor).
struct Multisine {
  double t0 = 0.5, t1 = 15.0;
  double w_low = 0.5, w_high = 12.0;  // rad/s
  int components = 24;
  double amplitude = 0.01;
  double shift =
      0.0;  // component frequencies offset (a second, different input)
  double operator()(double t) const {
    if (t <= t0 || t >= t1) return 0.0;
    const double e = std::pow(std::sin(M_PI * (t - t0) / (t1 - t0)), 2);
    double s = 0;
    for (int k = 0; k < components; ++k) {
      const double w =
          w_low + (w_high - w_low) * (k + shift) / (components - 1);
      s += std::sin(w * (t - t0) - M_PI * k * k / components);
    }
    return e * amplitude * s;
  }
};

// A random-phase multisine: a sinusoid at every frequency 2 pi k / T_table in
// [0.05, 16] rad/s, random phases, equal amplitudes (a dense, flat input
// spectrum: every analysis bin of 2 pi / 20 rad/s holds about 16 of them, so
// the windowed estimates see a smooth spectrum rather than a few lines),
// scaled to standard deviation `sigma`. Tabulated by one inverse FFT on the
// grid `step` that RK4 reads (t on the grid).
class RandomMultisine {
 public:
  RandomMultisine(unsigned seed, double sigma, double step, double duration) {
    Eigen::Index N = 1;
    while (static_cast<double>(N) * step < duration) N *= 2;
    std::mt19937_64 rng(seed);
    std::uniform_real_distribution<double> phase(0, 2 * M_PI);
    std::vector<std::complex<double>> X(static_cast<size_t>(N)), x;
    const double dw = 2 * M_PI / (static_cast<double>(N) * step);
    for (Eigen::Index k = 1; k < N / 2; ++k) {
      const double w = static_cast<double>(k) * dw;
      if (w >= 0.05 && w <= 16.0)
        X[static_cast<size_t>(k)] = std::polar(1.0, phase(rng));
    }
    Eigen::FFT<double> fft;
    fft.inv(x, X);
    values_.resize(x.size());
    double sum2 = 0;
    for (size_t i = 0; i < x.size(); ++i)
      values_[i] = x[i].real(), sum2 += values_[i] * values_[i];
    const double scale =
        sigma / std::sqrt(sum2 / static_cast<double>(x.size()));
    for (double& v : values_) v *= scale;
    step_ = step;
  }
  double operator()(double t) const {
    const long i = std::lround(t / step_);
    return i >= 0 && i < static_cast<long>(values_.size()) ? values_[i] : 0.0;
  }

 private:
  double step_ = 0;
  std::vector<double> values_;
};

struct SimulatedRecord {
  Eigen::MatrixXd inputs;   // samples x inputs
  Eigen::MatrixXd states;   // samples x states
  Eigen::MatrixXd outputs;  // samples x outputs (noise-free)
};

// x' = A x + B u(t - delay), y = C x + D u(t - delay), x(0) = 0, sampled at
// t_k = k dt, k = 0 .. n-1. `inputs` holds the commanded u(t_k) (not delayed).
inline SimulatedRecord SimulateRk4(
    const StateSpaceModel& model,
    const std::function<Eigen::VectorXd(double)>& u,
    double dt,
    Eigen::Index n,
    int substeps = 10,
    double delay_s = 0.0) {
  const Eigen::Index ns = model.num_states();
  SimulatedRecord r;
  r.inputs.resize(n, model.num_inputs());
  r.states.resize(n, ns);
  r.outputs.resize(n, model.num_outputs());
  Eigen::VectorXd x = Eigen::VectorXd::Zero(ns);
  auto f = [&](double t, const Eigen::VectorXd& s) -> Eigen::VectorXd {
    return model.A * s + model.B * u(t - delay_s);
  };
  const double h = dt / substeps;
  for (Eigen::Index k = 0; k < n; ++k) {
    const double t = static_cast<double>(k) * dt;
    const Eigen::VectorXd uk = u(t - delay_s);
    r.inputs.row(k) = u(t).transpose();
    r.states.row(k) = x.transpose();
    r.outputs.row(k) = (model.C * x + model.D * uk).transpose();
    for (int s = 0; s < substeps; ++s) {
      const double ts = t + s * h;
      const Eigen::VectorXd k1 = f(ts, x), k2 = f(ts + h / 2, x + h / 2 * k1),
                            k3 = f(ts + h / 2, x + h / 2 * k2),
                            k4 = f(ts + h, x + h * k3);
      x += h / 6 * (k1 + 2 * k2 + 2 * k3 + k4);
    }
  }
  return r;
}

// The short-period model of the tests: states alpha (rad), q (rad/s), input
// elevator (rad), outputs alpha and q; wn = 3.19 rad/s, zeta = 0.50.
//   A = [Za  Zq; Ma  Mq],  B = [Zde; Mde].
inline StateSpaceModel ShortPeriod(const Eigen::VectorXd& theta) {
  StateSpaceModel m;
  m.description = "short period";
  m.A.resize(2, 2);
  m.A << theta[0], theta[1], theta[2], theta[3];
  m.B.resize(2, 1);
  m.B << theta[4], theta[5];
  m.C = Eigen::MatrixXd::Identity(2, 2);
  m.D = Eigen::MatrixXd::Zero(2, 1);
  m.states = {{"alpha", "rad"}, {"q", "rad/s"}};
  m.inputs = {{"elevator", "rad"}};
  m.outputs = m.states;
  return m;
}

inline Eigen::VectorXd ShortPeriodTruth() {
  Eigen::VectorXd t(6);
  //   Za,   Zq,   Ma,   Mq,   Zde,   Mde
  t << -1.2, 0.98, -8.0, -2.0, -0.15, -10.0;
  return t;
}

// White Gaussian noise, samples x columns, standard deviations sigma.
inline Eigen::MatrixXd WhiteNoise(Eigen::Index n,
                                  const Eigen::VectorXd& sigma,
                                  unsigned seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> normal;
  Eigen::MatrixXd e(n, sigma.size());
  for (Eigen::Index k = 0; k < n; ++k)
    for (Eigen::Index c = 0; c < sigma.size(); ++c)
      e(k, c) = sigma[c] * normal(rng);
  return e;
}

// Sample mean and standard deviation (n - 1) of each column.
inline void MeanAndDeviation(const Eigen::MatrixXd& samples,
                             Eigen::VectorXd* mean,
                             Eigen::VectorXd* deviation) {
  const double n = static_cast<double>(samples.rows());
  *mean = samples.colwise().mean().transpose();
  *deviation =
      ((samples.rowwise() - mean->transpose()).colwise().squaredNorm() /
       (n - 1))
          .cwiseSqrt()
          .transpose();
}

}  // namespace flightid::testing
