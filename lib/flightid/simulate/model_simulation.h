// Simulation of a compiled model (flightid/models/compiled_model.h) over a
// segment's input history, templated on the scalar so the same code gives
// outputs (double) and exact sensitivities (ceres::Jet) for output-error
// identification.
//
// Fourth-order Runge-Kutta with the step equal to the sample interval dt
// (Jategaonkar 2015, sec. 3.9): with linear interpolation the input is u_k at
// the start of a step, (u_k+u_k+1)/2 at the two midpoints and u_k+1 at the end;
// with zero-order hold u_k throughout. Outputs at sample k are computed from
// the state at sample k.
//
// The input history is anything with rows() and inputs(k, i) of a type
// `Scalar` (an Eigen matrix of doubles; or a view whose samples are Jets, as
// for inputs with an estimated time shift, flightid/identify/channel_shift.h,
// whose sensitivity then flows through the simulation).
#pragma once

#include <ceres/jet.h>

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <type_traits>
#include <vector>

#include "flightid/core/fit_options.h"  // InputInterpolation
#include "flightid/models/compiled_model.h"
#include "flightid/simulate/internal/simulation_kernels.h"

namespace flightid {

// The default restart of SimulateModel: none. A restart functor is called as
// restart(k, x) at the start of every sample k >= 1 with the state x there; it
// may overwrite components of x (output error restarts the simulation from
// the measured states in the start phase of its Gauss-Newton schedule,
// flightid/identify/noise_gauss_newton.cc).
struct NoRestart {
  template <typename T>
  void operator()(Eigen::Index, T*) const {}
};

namespace internal {

// The stages k2, k3, k4 of the Runge-Kutta step from sample k at state x,
// given k1 = f(x, u_k), on a bound workspace; the step is then
// x += dt/6 (k1 + 2 (k2 + k3) + k4) (RungeKuttaUpdate). `tmp` holds n and `u`
// m scalars of scratch (of the inputs' scalar). The filter-error method's
// prediction (flightid/identify/filter_error.h) takes the same step.
template <typename T, typename Inputs, typename U>
[[gnu::always_inline]] inline void RungeKuttaStages(const CompiledModel& model,
                                                    const Inputs& inputs,
                                                    Eigen::Index k,
                                                    double dt,
                                                    bool linear,
                                                    T* w,
                                                    const T* x,
                                                    const T* k1,
                                                    T* k2,
                                                    T* k3,
                                                    T* k4,
                                                    T* tmp,
                                                    U* u) {
  const int n = model.num_states(), m = model.num_inputs();
  const double half_dt = 0.5 * dt;
  for (int i = 0; i < m; ++i)
    u[i] = linear ? 0.5 * (inputs(k, i) + inputs(k + 1, i)) : inputs(k, i);
  for (int i = 0; i < n; ++i) Axpy(x[i], half_dt, k1[i], &tmp[i]);
  model.BoundDerivatives(tmp, u, w, k2);
  for (int i = 0; i < n; ++i) Axpy(x[i], half_dt, k2[i], &tmp[i]);
  model.BoundDerivatives(tmp, u, w, k3);
  if (linear) {
    for (int i = 0; i < m; ++i) u[i] = inputs(k + 1, i);
  }
  for (int i = 0; i < n; ++i) Axpy(x[i], dt, k3[i], &tmp[i]);
  model.BoundDerivatives(tmp, u, w, k4);
}

// Runge-Kutta over the tape: four model evaluations per step.
template <typename T,
          typename Inputs,
          typename Sink,
          typename Restart = NoRestart>
int SimulateRungeKutta(const CompiledModel& model,
                       const Inputs& inputs,
                       double dt,
                       InputInterpolation interpolation,
                       const std::vector<int>& outputs,
                       T* w,
                       const T* x0,
                       Sink&& sink,
                       T* final_state,
                       Restart&& restart = Restart()) {
  using std::isfinite;
  const int n = model.num_states(), m = model.num_inputs(),
            ny = static_cast<int>(outputs.size());
  const Eigen::Index samples = inputs.rows();
  std::vector<T> x(x0, x0 + n), k1(n), k2(n), k3(n), k4(n), tmp(n),
      all_outputs(static_cast<size_t>(model.num_outputs())), yk(ny);
  std::vector<typename Inputs::Scalar> u(static_cast<size_t>(m));
  const bool linear = interpolation == InputInterpolation::kLinear;
  const double sixth_dt = dt / 6.0;
  for (Eigen::Index k = 0; k < samples; ++k) {
    if (k > 0) restart(k, x.data());
    for (int i = 0; i < m; ++i) u[i] = inputs(k, i);
    model.BoundOutputs(x.data(), u.data(), w, all_outputs.data());
    for (int j = 0; j < ny; ++j) {
      yk[j] = all_outputs[outputs[j]];
      if (!isfinite(yk[j])) {
        if (final_state) std::copy(x.begin(), x.end(), final_state);
        return static_cast<int>(k);
      }
    }
    sink(k, yk.data());
    if (k + 1 == samples) break;
    // k1 at (x, u_k): the output pass above already evaluated the derivatives.
    model.ReadDerivatives(w, k1.data());
    RungeKuttaStages(model, inputs, k, dt, linear, w, x.data(), k1.data(),
                     k2.data(), k3.data(), k4.data(), tmp.data(), u.data());
    for (int i = 0; i < n; ++i) {
      RungeKuttaUpdate(sixth_dt, k1[i], k2[i], k3[i], k4[i], &x[i]);
      if (!isfinite(x[i])) {
        if (final_state) std::copy(x.begin(), x.end(), final_state);
        return static_cast<int>(k + 1);
      }
    }
  }
  if (final_state) std::copy(x.begin(), x.end(), final_state);
  return -1;
}

// The same Runge-Kutta scheme for a model affine in (x, u):
//   x' = A x + B u + c,   y = C x + D u + e.
// One step of RK4 with the input at the start, midpoints and end of the step
// is linear in (x, w0, wm, w1), w = B u + c:
//   x+ = Phi x + G0 w0 + Gm wm + G1 w1,
// with Phi = I + hA + (hA)^2/2 + (hA)^3/6 + (hA)^4/24 and G0, Gm, G1 its input
// weights; with linear interpolation (w_m the mean of the ends)
//   x+ = Phi x + P u_k + Q u_k+1 + g,   P = (G0 + Gm/2) B, Q = (Gm/2 + G1) B,
// under zero-order hold P = (G0 + Gm + G1) B, Q = 0; g = (G0 + Gm + G1) c.
// The matrices are formed once per parameter set (exactly, from the tape's
// affine decomposition) by AffineTransitionOf; the simulation below and the
// filter-error method's prediction (flightid/identify/filter_error.h) step
// with the same matrices.
template <typename T>
struct AffineTransition {
  using Matrix = Eigen::Matrix<T, Eigen::Dynamic, Eigen::Dynamic>;
  using Vector = Eigen::Matrix<T, Eigen::Dynamic, 1>;
  Matrix A, B, C, D;  // x' = A x + B u + c, y = C x + D u + e (the outputs
  Vector c, e;        // asked for)
  Matrix Phi, P, Q;   // x+ = Phi x + P u_k + Q u_k+1 + g
  Vector g;
};

// The transition of a bound affine model (BindParameters on `w`) at step dt,
// for the model outputs `outputs`.
template <typename T>
AffineTransition<T> AffineTransitionOf(const CompiledModel& model,
                                       const T* w,
                                       double dt,
                                       InputInterpolation interpolation,
                                       const std::vector<int>& outputs) {
  using Matrix = typename AffineTransition<T>::Matrix;
  const int n = model.num_states(), m = model.num_inputs(),
            ny = static_cast<int>(outputs.size());
  AffineTransition<T> t;
  Matrix &A = t.A, &B = t.B, &C = t.C, &D = t.D;
  // The affine decomposition BindParameters formed.
  const T* K = model.AffineCoefficients(w);
  const int stride = 1 + n + m;
  A.resize(n, n), B.resize(n, m), C.resize(ny, n), D.resize(ny, m);
  t.c.resize(n), t.e.resize(ny);
  auto fill = [&](const T* row, T* constant, auto&& state, auto&& input) {
    *constant = row[0];
    for (int i = 0; i < n; ++i) state(i) = row[1 + i];
    for (int i = 0; i < m; ++i) input(i) = row[1 + n + i];
  };
  for (int r = 0; r < n; ++r) {
    fill(
        K + r * stride, &t.c[r], [&](int i) -> T& { return A(r, i); },
        [&](int i) -> T& { return B(r, i); });
  }
  for (int j = 0; j < ny; ++j) {
    fill(
        K + (n + outputs[static_cast<size_t>(j)]) * stride, &t.e[j],
        [&](int i) -> T& { return C(j, i); },
        [&](int i) -> T& { return D(j, i); });
  }
  // The RK4 step's matrices: Phi from (x, 0, 0, 0), G0/Gm/G1 from unit w's.
  // These n x n products run once per simulation: coefficient-wise
  // (lazyProduct), which spares instantiating Eigen's blocked GEMM for every
  // Jet size (a third of the build time of the Jet code).
  const T half(0.5 * dt), full(dt), sixth(dt / 6.0);
  auto step = [&](const Matrix& x_in, const Matrix& w0, const Matrix& wm,
                  const Matrix& w1) -> Matrix {
    const Matrix k1 = A.lazyProduct(x_in) + w0;
    const Matrix k2 = A.lazyProduct(x_in + half * k1) + wm;
    const Matrix k3 = A.lazyProduct(x_in + half * k2) + wm;
    const Matrix k4 = A.lazyProduct(x_in + full * k3) + w1;
    return x_in + sixth * (k1 + T(2.0) * (k2 + k3) + k4);
  };
  const Matrix I = Matrix::Identity(n, n), Z = Matrix::Zero(n, n);
  t.Phi = step(I, Z, Z, Z);
  const Matrix G0 = step(Z, I, Z, Z), Gm = step(Z, Z, I, Z),
               G1 = step(Z, Z, Z, I);
  t.g = (G0 + Gm + G1).lazyProduct(t.c);
  if (interpolation == InputInterpolation::kLinear) {
    t.P = (G0 + T(0.5) * Gm).lazyProduct(B);
    t.Q = (T(0.5) * Gm + G1).lazyProduct(B);
  } else {
    t.P = (G0 + Gm + G1).lazyProduct(B), t.Q = Matrix::Zero(n, m);
  }
  return t;
}

// The affine simulation's loop with doubles, NN states and MM inputs fixed
// at compile time where > 0 (SimulateAffine chooses): the state, inputs and
// outputs of a step in one buffer, and the step's products inlined, where
// the loop with term lists and an out-of-line step took 300 instructions per
// short-period sample, most of them reloading what the calls might have
// changed. The same sums in the same order as that loop: the term lists of
// C and D, then DenseAffineStep (g, Phi, P, Q, the order of the Jet loop's
// term lists).
template <int NN, int MM, typename Inputs, typename Sink, typename Restart>
#if defined(__GNUC__)
// Everything it calls inlined (the sink, the restart, the step): with the
// calls out of line the loop reloaded its pointers after each.
__attribute__((flatten))
#endif
int AffineDoubles(int n_runtime,
                  int m_runtime,
                  int ny,
                  const Inputs& inputs,
                  const std::vector<Term<double>>& c_terms,
                  const std::vector<Term<double>>& d_terms,
                  const double* e,
                  const double* phi,
                  const double* p,
                  const double* q,
                  const double* g,
                  const double* x0,
                  Sink& sink,
                  double* final_state,
                  Restart& restart) {
  const int n = NN > 0 ? NN : n_runtime, m = MM > 0 ? MM : m_runtime;
  const Eigen::Index samples = inputs.rows();
  std::vector<double> buffer(static_cast<size_t>(2 * n + 2 * m + ny));
  double* x = buffer.data();
  double* next = x + n;
  double* u = next + n;
  double* un = u + m;
  double* y = un + m;
  std::copy(x0, x0 + n, x);
  for (Eigen::Index k = 0; k < samples; ++k) {
    if (k > 0) restart(k, x);
    // Sample k's inputs read again rather than kept from the step before:
    // swapping u and un took 0.6e6 more instructions in five ATTAS fits.
    for (int i = 0; i < m; ++i) u[i] = inputs(k, i);
    for (int j = 0; j < ny; ++j) y[j] = e[j];
    for (const Term<double>& t : c_terms) y[t.row] += t.value * x[t.col];
    for (const Term<double>& t : d_terms) y[t.row] += t.value * u[t.col];
    for (int j = 0; j < ny; ++j) {
      if (!std::isfinite(y[j])) {
        if (final_state) std::copy(x, x + n, final_state);
        return static_cast<int>(k);
      }
    }
    sink(k, static_cast<const double*>(y));
    if (k + 1 == samples) break;
    for (int i = 0; i < m; ++i) un[i] = inputs(k + 1, i);
    DenseAffineStep<NN, MM>(n, m, phi, p, q, g, x, u, un, next);
    for (int r = 0; r < n; ++r) {
      if (!std::isfinite(next[r])) {
        if (final_state) std::copy(next, next + n, final_state);
        return static_cast<int>(k + 1);
      }
    }
    std::swap(x, next);
  }
  if (final_state) std::copy(x, x + n, final_state);
  return -1;
}

// AffineDoubles for n states and m inputs: n = 2, 3, 4 and m = 1, 2, 3
// unrolled (short-period, roll-spiral and lateral models), other sizes with
// loops.
template <int NN, typename... Args>
int AffineDoublesWithStates(int m, Args&&... args) {
  switch (m) {
    case 1:
      return AffineDoubles<NN, 1>(std::forward<Args>(args)...);
    case 2:
      return AffineDoubles<NN, 2>(std::forward<Args>(args)...);
    case 3:
      return AffineDoubles<NN, 3>(std::forward<Args>(args)...);
    default:
      return AffineDoubles<NN, -1>(std::forward<Args>(args)...);
  }
}
template <typename... Args>
int AffineDoublesOfSize(int n, int m, Args&&... args) {
  switch (n) {
    case 2:
      return AffineDoublesWithStates<2>(m, n, m, std::forward<Args>(args)...);
    case 3:
      return AffineDoublesWithStates<3>(m, n, m, std::forward<Args>(args)...);
    case 4:
      return AffineDoublesWithStates<4>(m, n, m, std::forward<Args>(args)...);
    default:
      return AffineDoubles<-1, -1>(n, m, std::forward<Args>(args)...);
  }
}

// The affine simulation's loop with Jets: the per-sample products as lists
// of nonzero terms, split into those with derivatives and those without
// (kept as doubles: half the work of a Jet product). Outputs that are states
// make C a constant selection: one term per output instead of a row of Jet
// products.
template <typename T, typename Inputs, typename Sink, typename Restart>
int AffineJets(const AffineTransition<T>& t,
               const Inputs& inputs,
               const T* x0,
               Sink& sink,
               T* final_state,
               Restart& restart) {
  using std::isfinite;
  const int n = static_cast<int>(t.Phi.rows()),
            m = static_cast<int>(t.P.cols()), ny = static_cast<int>(t.C.rows());
  const Eigen::Index samples = inputs.rows();
  std::vector<Term<T>> c_var, d_var, phi_var, p_var, q_var;
  std::vector<Term<double>> c_con, d_con, phi_con, p_con, q_con;
  SplitTerms(t.C, &c_var, &c_con), SplitTerms(t.D, &d_var, &d_con);
  SplitTerms(t.Phi, &phi_var, &phi_con), SplitTerms(t.P, &p_var, &p_con);
  SplitTerms(t.Q, &q_var, &q_con);
  std::vector<T> xk(x0, x0 + n), next(static_cast<size_t>(n)),
      yk(static_cast<size_t>(ny));
  using U = typename Inputs::Scalar;
  static_assert(std::is_same_v<U, double> || std::is_same_v<U, T>,
                "inputs are doubles, or of the simulation's scalar");
  std::vector<U> uk(static_cast<size_t>(m)), un(static_cast<size_t>(m));
  for (Eigen::Index k = 0; k < samples; ++k) {
    if (k > 0) restart(k, xk.data());
    for (int i = 0; i < m; ++i) uk[static_cast<size_t>(i)] = inputs(k, i);
    for (int j = 0; j < ny; ++j) yk[static_cast<size_t>(j)] = t.e[j];
    ApplyTerms(c_var, c_con, xk, &yk);
    ApplyTerms(d_var, d_con, uk, &yk);
    for (int j = 0; j < ny; ++j) {
      if (!isfinite(yk[static_cast<size_t>(j)])) {
        if (final_state) std::copy(xk.begin(), xk.end(), final_state);
        return static_cast<int>(k);
      }
    }
    sink(k, yk.data());
    if (k + 1 == samples) break;
    for (int i = 0; i < m; ++i) un[static_cast<size_t>(i)] = inputs(k + 1, i);
    for (int r = 0; r < n; ++r) next[static_cast<size_t>(r)] = t.g[r];
    ApplyTerms(phi_var, phi_con, xk, &next);
    ApplyTerms(p_var, p_con, uk, &next);
    ApplyTerms(q_var, q_con, un, &next);
    for (int r = 0; r < n; ++r) {
      if (!isfinite(next[static_cast<size_t>(r)])) {
        if (final_state) std::copy(next.begin(), next.end(), final_state);
        return static_cast<int>(k + 1);
      }
    }
    xk.swap(next);
  }
  if (final_state) {
    for (int i = 0; i < n; ++i) final_state[i] = xk[i];
  }
  return -1;
}

// The affine simulation: the transition matrices of AffineTransitionOf, each
// step two small matrix-vector products (AffineDoubles with doubles,
// AffineJets with Jets).
template <typename T,
          typename Inputs,
          typename Sink,
          typename Restart = NoRestart>
int SimulateAffine(const CompiledModel& model,
                   const Inputs& inputs,
                   double dt,
                   InputInterpolation interpolation,
                   const std::vector<int>& outputs,
                   T* w,
                   const T* x0,
                   Sink&& sink,
                   T* final_state,
                   Restart&& restart = Restart()) {
  const AffineTransition<T> t =
      AffineTransitionOf(model, w, dt, interpolation, outputs);
  if constexpr (std::is_same_v<T, double>) {
    const int n = model.num_states(), m = model.num_inputs(),
              ny = static_cast<int>(outputs.size());
    // The outputs' terms as lists (a state output is one term); the step's
    // matrices dense and row-major: the term lists' bookkeeping costs more
    // than the zeros they skip at these sizes.
    std::vector<Term<double>> none, c_terms, d_terms;
    SplitTerms(t.C, &none, &c_terms), SplitTerms(t.D, &none, &d_terms);
    std::vector<double> dense_phi, dense_p, dense_q;
    for (int r = 0; r < n; ++r) {
      for (int c = 0; c < n; ++c) dense_phi.push_back(t.Phi(r, c));
      for (int i = 0; i < m; ++i) {
        dense_p.push_back(t.P(r, i));
        dense_q.push_back(t.Q(r, i));
      }
    }
    const bool zoh = interpolation != InputInterpolation::kLinear;
    return AffineDoublesOfSize(n, m, ny, inputs, c_terms, d_terms, t.e.data(),
                               dense_phi.data(), dense_p.data(),
                               zoh ? nullptr : dense_q.data(), t.g.data(), x0,
                               sink, final_state, restart);
  } else {
    return AffineJets(t, inputs, x0, sink, final_state, restart);
  }
}

// The model's workspace, sized, initialized and bound to the parameters.
template <typename T>
T* BindWorkspace(const CompiledModel& model,
                 const T* parameters,
                 std::vector<T>& workspace) {
  if (static_cast<int>(workspace.size()) < model.workspace_size())
    workspace.assign(static_cast<size_t>(model.workspace_size()), T(0.0));
  T* w = workspace.data();
  model.InitializeWorkspace(w);
  model.BindParameters(parameters, w);
  return w;
}

}  // namespace internal

// Simulates the model over the input history from x0, calling
// sink(k, y_k) with the outputs `outputs` at each sample k. Returns the first
// sample index at which the state or an output is not finite (the sink is not
// called for it), or -1. final_state, when given, receives the state at the
// end, or on failure the state that was not finite (or whose outputs were
// not). Models affine in (x, u) take the transition-matrix
// form of the same scheme (internal::SimulateAffine); `affine = false` forces
// the stage-by-stage evaluation. `restart` (NoRestart) may reset the state at
// the start of each sample.
template <typename T,
          typename Inputs,
          typename Sink,
          typename Restart = NoRestart>
int SimulateModel(const CompiledModel& model,
                  const Inputs& inputs,
                  double dt,
                  InputInterpolation interpolation,
                  const T* parameters,
                  const T* x0,
                  const std::vector<int>& outputs,
                  std::vector<T>& workspace,
                  Sink&& sink,
                  T* final_state = nullptr,
                  bool affine = true,
                  Restart&& restart = Restart()) {
  T* w = internal::BindWorkspace(model, parameters, workspace);
  if (affine && model.is_affine()) {
    return internal::SimulateAffine(model, inputs, dt, interpolation, outputs,
                                    w, x0, sink, final_state, restart);
  }
  return internal::SimulateRungeKutta(model, inputs, dt, interpolation, outputs,
                                      w, x0, sink, final_state, restart);
}

// Fills y (samples x outputs.size(), row-major: y[k * ny + j]) with model
// outputs `outputs`. Returns the first sample index at which the state or an
// output is not finite, or -1.
template <typename T, typename Inputs>
int SimulateOutputs(const CompiledModel& model,
                    const Inputs& inputs,
                    double dt,
                    InputInterpolation interpolation,
                    const T* parameters,
                    const T* x0,
                    const std::vector<int>& outputs,
                    std::vector<T>& workspace,
                    T* y,
                    T* final_state = nullptr,
                    bool affine = true) {
  const size_t ny = outputs.size();
  return SimulateModel(
      model, inputs, dt, interpolation, parameters, x0, outputs, workspace,
      [y, ny](Eigen::Index k, const T* yk) {
        std::copy(yk, yk + ny, y + static_cast<size_t>(k) * ny);
      },
      final_state, affine);
}

}  // namespace flightid
