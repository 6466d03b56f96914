// Adaptive simulation of a compiled model (flightid/models/compiled_model.h):
// the embedded Runge-Kutta pair of Dormand and Prince, RK5(4)7M (Dormand &
// Prince, "A family of embedded Runge-Kutta formulae", J. Comput. Appl. Math.
// 6, 1980; Hairer, Norsett & Wanner, "Solving Ordinary Differential Equations
// I", 2nd ed., 1993, sec. II.4, table 4.6 and the step-size control of
// sec. II.4, eqs. 4.10-4.13).
//
// Between two samples the integrator takes as many steps as the tolerance asks
// for and always ends a step on the next sample, where the input may have a
// kink (linear interpolation) or a jump (zero-order hold). The fifth-order
// solution is propagated (local extrapolation); the difference to the embedded
// fourth-order one estimates the local error,
//   err = sqrt(mean_i (e_i / (atol + rtol max(|x_i|, |x+_i|)))^2),
// a step is accepted when err <= 1, and the next step is
// h min(5, max(0.2, 0.9 err^(-1/5))). The last stage of an accepted step is
// the first of the next (FSAL).
//
// Templated on the scalar like flightid/simulate/model_simulation.h; the error
// norm uses the values only, so with Jets the step sequence is that of the
// double simulation and the derivatives are those of the discrete scheme.
#pragma once

#include <algorithm>
#include <cmath>
#include <vector>

#include "flightid/simulate/model_simulation.h"

namespace flightid {

struct AdaptiveStepOptions {
  double relative_tolerance = 1e-8;
  double absolute_tolerance = 1e-10;  // SI units of each state
  // A step below min_step_fraction x dt, or more than max_steps steps in all,
  // ends the run as a divergence (the state is then stiff or blowing up).
  double min_step_fraction = 1e-10;
  long max_steps = 10000000;
};

struct AdaptiveStepStatistics {
  long accepted = 0, rejected = 0, evaluations = 0;
};

namespace internal {

// Butcher tableau of RK5(4)7M (Hairer et al. 1993, table 4.6).
struct DormandPrince {
  static constexpr double c[7] = {0, 1.0 / 5, 3.0 / 10, 4.0 / 5, 8.0 / 9, 1, 1};
  static constexpr double a[7][6] = {
      {0, 0, 0, 0, 0, 0},
      {1.0 / 5, 0, 0, 0, 0, 0},
      {3.0 / 40, 9.0 / 40, 0, 0, 0, 0},
      {44.0 / 45, -56.0 / 15, 32.0 / 9, 0, 0, 0},
      {19372.0 / 6561, -25360.0 / 2187, 64448.0 / 6561, -212.0 / 729, 0, 0},
      {9017.0 / 3168, -355.0 / 33, 46732.0 / 5247, 49.0 / 176, -5103.0 / 18656,
       0},
      {35.0 / 384, 0, 500.0 / 1113, 125.0 / 192, -2187.0 / 6784, 11.0 / 84}};
  // Fifth-order weights minus the embedded fourth-order ones.
  static constexpr double e[7] = {
      71.0 / 57600,      0,          -71.0 / 16695, 71.0 / 1920,
      -17253.0 / 339200, 22.0 / 525, -1.0 / 40};
};

}  // namespace internal

// As SimulateModel (flightid/simulate/model_simulation.h): calls sink(k, y_k)
// with the outputs `outputs` at every sample and returns the first sample
// index at which the state or an output is not finite, or at which the step
// size collapsed, else -1. final_state, when given, receives the state at the
// end, or on failure the last state reached.
template <typename T, typename Sink>
int SimulateModelAdaptive(const CompiledModel& model,
                          const Eigen::MatrixXd& inputs,
                          double dt,
                          InputInterpolation interpolation,
                          const T* parameters,
                          const T* x0,
                          const std::vector<int>& outputs,
                          const AdaptiveStepOptions& options,
                          std::vector<T>& workspace,
                          Sink&& sink,
                          AdaptiveStepStatistics* statistics = nullptr,
                          T* final_state = nullptr) {
  using internal::DormandPrince;
  using internal::ValueOf;
  using std::isfinite;
  T* w = internal::BindWorkspace(model, parameters, workspace);
  const int n = model.num_states(), m = model.num_inputs(),
            ny = static_cast<int>(outputs.size());
  const Eigen::Index samples = inputs.rows();
  std::vector<std::vector<T>> k(7, std::vector<T>(static_cast<size_t>(n)));
  std::vector<T> x(x0, x0 + n), next(static_cast<size_t>(n)),
      stage(static_cast<size_t>(n)),
      all_outputs(static_cast<size_t>(model.num_outputs())),
      yk(static_cast<size_t>(ny));
  std::vector<double> u(static_cast<size_t>(m));
  AdaptiveStepStatistics stats;
  const bool linear = interpolation == InputInterpolation::kLinear;
  // The input at fraction s in [0, 1] of the interval from sample j.
  auto input_at = [&](Eigen::Index j, double s) {
    for (int i = 0; i < m; ++i) {
      u[static_cast<size_t>(i)] =
          linear ? (1 - s) * inputs(j, i) + s * inputs(j + 1, i) : inputs(j, i);
    }
  };
  double h = dt;  // the step the controller proposes, carried across samples
  for (Eigen::Index j = 0; j < samples; ++j) {
    for (int i = 0; i < m; ++i) u[static_cast<size_t>(i)] = inputs(j, i);
    model.BoundOutputs(x.data(), u.data(), w, all_outputs.data());
    ++stats.evaluations;
    for (int i = 0; i < ny; ++i) {
      yk[static_cast<size_t>(i)] =
          all_outputs[static_cast<size_t>(outputs[static_cast<size_t>(i)])];
      if (!isfinite(yk[static_cast<size_t>(i)])) {
        if (final_state) std::copy(x.begin(), x.end(), final_state);
        return static_cast<int>(j);
      }
    }
    sink(j, yk.data());
    if (j + 1 == samples) break;
    model.ReadDerivatives(w, k[0].data());  // at (x, u_j): the first stage
    double t = 0;                           // within the interval, s
    while (t < dt) {
      const bool last = t + h >= dt * (1 - 1e-12);
      const double step = last ? dt - t : h;
      for (int s = 1; s < 7; ++s) {
        for (int i = 0; i < n; ++i) {
          T sum = x[static_cast<size_t>(i)];
          for (int r = 0; r < s; ++r) {
            if (DormandPrince::a[s][r] != 0.0)
              sum += (step * DormandPrince::a[s][r]) *
                     k[static_cast<size_t>(r)][static_cast<size_t>(i)];
          }
          (s == 6 ? next : stage)[static_cast<size_t>(i)] = sum;
        }
        input_at(j,
                 last && s == 6 ? 1.0 : (t + DormandPrince::c[s] * step) / dt);
        model.BoundDerivatives((s == 6 ? next : stage).data(), u.data(), w,
                               k[static_cast<size_t>(s)].data());
        ++stats.evaluations;
      }
      double err = 0;
      bool finite = true;
      for (int i = 0; i < n; ++i) {
        double e = 0;
        for (int s = 0; s < 7; ++s)
          e += DormandPrince::e[s] *
               ValueOf(k[static_cast<size_t>(s)][static_cast<size_t>(i)]);
        e *= step;
        const double scale =
            options.absolute_tolerance +
            options.relative_tolerance *
                std::max(std::abs(ValueOf(x[static_cast<size_t>(i)])),
                         std::abs(ValueOf(next[static_cast<size_t>(i)])));
        err += (e / scale) * (e / scale);
        finite = finite && isfinite(ValueOf(next[static_cast<size_t>(i)]));
      }
      err = std::sqrt(err / std::max(n, 1));
      if (!finite || !std::isfinite(err)) err = 1e10;  // shrink and retry
      const double factor = std::min(
          5.0, std::max(0.2, 0.9 * std::pow(std::max(err, 1e-30), -0.2)));
      if (err <= 1.0) {
        ++stats.accepted;
        t = last ? dt : t + step;
        x.swap(next);
        k[0].swap(k[6]);  // FSAL
        // A step shortened to land on the sample says nothing of the next.
        if (!last || factor < 1.0) h = step * factor;
      } else {
        ++stats.rejected;
        h = step * std::min(1.0, factor);
      }
      if (h < options.min_step_fraction * dt ||
          stats.accepted + stats.rejected > options.max_steps) {
        if (statistics) *statistics = stats;
        if (final_state) std::copy(x.begin(), x.end(), final_state);
        return static_cast<int>(j + 1);
      }
    }
  }
  if (statistics) *statistics = stats;
  if (final_state) std::copy(x.begin(), x.end(), final_state);
  return -1;
}

}  // namespace flightid
