// The steady-state filter of the filter-error method, templated on the scalar
// (doubles for the cost and the relaxations, ceres::Jet for the Jacobian):
// the linearization of the model at the segment's initial state and mean
// input (nested Jets for a nonlinear model), the states the fitted outputs
// see, the gain from the discrete Riccati equation (riccati.h), the weighting
// of the concentrated likelihood, and the filter run over a segment
// (flightid/identify/cost_functions/filter_cost.h has the equations). Used by
// filter_cost.cc only.
#pragma once

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>
#include <limits>
#include <type_traits>
#include <utility>
#include <vector>

#include "flightid/identify/cost_functions/filter_cost.h"
#include "flightid/identify/internal/riccati.h"
#include "flightid/simulate/model_simulation.h"

namespace flightid::internal {

// Directions per pass of the nested Jets that linearize a nonlinear model.
constexpr int kLinearizationDirections = 4;

// A Jet over Jets for the tape (second derivatives): ceres::Jet<Inner, K>
// made from a double, and with double operands, which the tape's constants
// and lookup tables use (ceres::Jet takes only its own scalar Inner there).
template <typename Inner, int K>
struct SecondJet : ceres::Jet<Inner, K> {
  using Base = ceres::Jet<Inner, K>;
  SecondJet() = default;
  SecondJet(const Base& b) : Base(b) {}  // NOLINT: results of Jet operators
  explicit SecondJet(double x) : Base(Inner(x)) {}
  explicit SecondJet(const Inner& x) : Base(x) {}
  // Results stay SecondJets, so chains with doubles keep working.
  friend SecondJet operator-(const SecondJet& a) { return -Base(a); }
  friend SecondJet operator+(const SecondJet& a, const SecondJet& b) {
    return Base(a) + Base(b);
  }
  friend SecondJet operator-(const SecondJet& a, const SecondJet& b) {
    return Base(a) - Base(b);
  }
  friend SecondJet operator*(const SecondJet& a, const SecondJet& b) {
    return Base(a) * Base(b);
  }
  friend SecondJet operator/(const SecondJet& a, const SecondJet& b) {
    return Base(a) / Base(b);
  }
  // f^g: exp(g log f) for f > 0; for f <= 0 an integer exponent without
  // derivative (a constant power in the model) by repeated multiplication, as
  // ceres::pow does for Jets of doubles (whose nested form does not compile).
  friend SecondJet pow(const SecondJet& f, const SecondJet& g) {
    using std::exp, std::log;
    if (Value(f) > 0) return exp(Base(g) * log(Base(f)));
    const double n = Value(g);
    if (n == std::floor(n) && std::abs(n) <= 64) {
      SecondJet result(1.0), base = f;
      for (long e = static_cast<long>(std::abs(n)); e > 0; e >>= 1) {
        if (e & 1) result = result * base;
        base = base * base;
      }
      return n < 0 ? SecondJet(1.0) / result : result;
    }
    return exp(Base(g) * log(Base(f)));  // NaN, as for doubles
  }
  friend SecondJet operator+(const SecondJet& a, double b) {
    return Base(a) + Inner(b);
  }
  friend SecondJet operator+(double a, const SecondJet& b) {
    return Inner(a) + Base(b);
  }
  friend SecondJet operator-(const SecondJet& a, double b) {
    return Base(a) - Inner(b);
  }
  friend SecondJet operator-(double a, const SecondJet& b) {
    return Inner(a) - Base(b);
  }
  friend SecondJet operator*(const SecondJet& a, double b) {
    return Base(a) * Inner(b);
  }
  friend SecondJet operator*(double a, const SecondJet& b) {
    return Inner(a) * Base(b);
  }
  friend SecondJet operator/(const SecondJet& a, double b) {
    return Base(a) / Inner(b);
  }
  friend SecondJet operator/(double a, const SecondJet& b) {
    return Inner(a) / Base(b);
  }
  // Comparisons by value (ceres::Jet's do not take a derived class).
  static double Value(const SecondJet& a) {
    return ScalarValue(static_cast<const Base&>(a));
  }
  static double Value(double a) { return a; }
#define FLIGHTID_SECOND_JET_COMPARISON(op)                          \
  friend bool operator op(const SecondJet& a, const SecondJet& b) { \
    return Value(a) op Value(b);                                    \
  }                                                                 \
  friend bool operator op(const SecondJet& a, double b) {           \
    return Value(a) op b;                                           \
  }                                                                 \
  friend bool operator op(double a, const SecondJet& b) {           \
    return a op Value(b);                                           \
  }
  FLIGHTID_SECOND_JET_COMPARISON(<)
  FLIGHTID_SECOND_JET_COMPARISON(>)
  FLIGHTID_SECOND_JET_COMPARISON(<=)
  FLIGHTID_SECOND_JET_COMPARISON(>=)
#undef FLIGHTID_SECOND_JET_COMPARISON
};
// The scalar of the linearization on top of T: a plain Jet over doubles.
template <typename T>
struct LinearizationScalar {
  using type = SecondJet<T, kLinearizationDirections>;
};
template <>
struct LinearizationScalar<double> {
  using type = ceres::Jet<double, kLinearizationDirections>;
};

// A = df/dx, C = dh/dx of the fitted outputs and the columns df/du_j of the
// inputs `noise_inputs` (-1 entries skipped; Bn gets a zero column) at (x, u)
// for parameters p, by Jets over the states and those inputs on top of the
// scalar T (second derivatives when T is a Jet).
template <typename T>
void LinearizeStates(const CompiledModel& model,
                     const std::vector<int>& outputs,
                     const std::vector<int>& noise_inputs,
                     const T* p,
                     const T* x,
                     const double* u,
                     DynamicMatrix<T>* A,
                     DynamicMatrix<T>* C,
                     DynamicMatrix<T>* Bn) {
  using L = typename LinearizationScalar<T>::type;
  const int n = model.num_states(), m = model.num_inputs(),
            np = model.num_parameters();
  const int ny = static_cast<int>(outputs.size()),
            terms = static_cast<int>(noise_inputs.size());
  A->resize(n, n), C->resize(ny, n);
  Bn->setZero(n, terms);
  // The directions: every state, then each input with noise.
  std::vector<int> directions;
  for (int i = 0; i < n; ++i) directions.push_back(i);
  for (int t = 0; t < terms; ++t) {
    if (noise_inputs[static_cast<size_t>(t)] >= 0) directions.push_back(n + t);
  }
  std::vector<L> xl(static_cast<size_t>(n)), ul(static_cast<size_t>(m)),
      pl(static_cast<size_t>(np)), yl(static_cast<size_t>(model.num_outputs())),
      xdot(static_cast<size_t>(n)),
      w(static_cast<size_t>(model.workspace_size()));
  model.InitializeWorkspace(w.data());
  for (int i = 0; i < np; ++i) pl[static_cast<size_t>(i)] = L(p[i]);
  const int nd = static_cast<int>(directions.size());
  for (int chunk = 0; chunk < nd; chunk += kLinearizationDirections) {
    for (int i = 0; i < n; ++i) xl[static_cast<size_t>(i)] = L(x[i]);
    for (int i = 0; i < m; ++i) ul[static_cast<size_t>(i)] = L(T(u[i]));
    const int end = std::min(nd, chunk + kLinearizationDirections);
    for (int d = chunk; d < end; ++d) {
      const int dir = directions[static_cast<size_t>(d)];
      L& seed = dir < n ? xl[static_cast<size_t>(dir)]
                        : ul[static_cast<size_t>(
                              noise_inputs[static_cast<size_t>(dir - n)])];
      seed.v[d - chunk] = T(1.0);
    }
    model.TapeOutputs(xl.data(), ul.data(), pl.data(), w.data(), yl.data(),
                      xdot.data());
    for (int d = chunk; d < end; ++d) {
      const int dir = directions[static_cast<size_t>(d)];
      for (int r = 0; r < n; ++r) {
        const T& v = xdot[static_cast<size_t>(r)].v[d - chunk];
        if (dir < n) {
          (*A)(r, dir) = v;
        } else {
          (*Bn)(r, dir - n) = v;
        }
      }
      if (dir < n) {
        for (int j = 0; j < ny; ++j)
          (*C)(j, dir) =
              yl[static_cast<size_t>(outputs[static_cast<size_t>(j)])]
                  .v[d - chunk];
      }
    }
  }
}

// The states the fitted outputs depend on in the linearization (C x, and
// through A), in state order.
template <typename T>
std::vector<int> FilteredStates(const DynamicMatrix<T>& A,
                                const DynamicMatrix<T>& C) {
  const Eigen::Index n = A.rows();
  std::vector<bool> in(static_cast<size_t>(n), false);
  for (Eigen::Index i = 0; i < n; ++i) {
    for (Eigen::Index j = 0; j < C.rows(); ++j)
      in[static_cast<size_t>(i)] =
          in[static_cast<size_t>(i)] || ScalarValue(C(j, i)) != 0.0;
  }
  for (bool grew = true; grew;) {
    grew = false;
    for (Eigen::Index i = 0; i < n; ++i) {
      if (!in[static_cast<size_t>(i)]) continue;
      for (Eigen::Index c = 0; c < n; ++c) {
        if (!in[static_cast<size_t>(c)] && ScalarValue(A(i, c)) != 0.0) {
          in[static_cast<size_t>(c)] = true;
          grew = true;
        }
      }
    }
  }
  std::vector<int> states;
  for (Eigen::Index i = 0; i < n; ++i) {
    if (in[static_cast<size_t>(i)]) states.push_back(static_cast<int>(i));
  }
  return states;
}

// The steady-state gain K (n x ny; zero rows for the states left out) and the
// filter's covariances, for the linearization (A, C), RK4 transition Phi,
// process-noise intensities q_t = F_t^2 of the columns `noise_columns` and
// measurement noise R.
template <typename T>
bool SteadyStateGain(const DynamicMatrix<T>& A,
                     const DynamicMatrix<T>& C,
                     const DynamicMatrix<T>& Phi,
                     const DynamicMatrix<T>& noise_columns,
                     const std::vector<T>& intensities,
                     const std::vector<T>& R,
                     double h,
                     DynamicMatrix<T>* K,
                     DynamicMatrix<T>* innovation_covariance,
                     FilterDiagnostics* diagnostics) {
  const Eigen::Index n = A.rows(), ny = C.rows();
  const std::vector<int> states = FilteredStates(A, C);
  const Eigen::Index nf = static_cast<Eigen::Index>(states.size());
  std::vector<int> where(static_cast<size_t>(n), -1);
  for (Eigen::Index i = 0; i < nf; ++i)
    where[static_cast<size_t>(states[static_cast<size_t>(i)])] =
        static_cast<int>(i);
  DynamicMatrix<T> Af(nf, nf), Phif(nf, nf), Cf(ny, nf);
  for (Eigen::Index a = 0; a < nf; ++a) {
    for (Eigen::Index b = 0; b < nf; ++b) {
      Af(a, b) =
          A(states[static_cast<size_t>(a)], states[static_cast<size_t>(b)]);
      Phif(a, b) =
          Phi(states[static_cast<size_t>(a)], states[static_cast<size_t>(b)]);
    }
    for (Eigen::Index j = 0; j < ny; ++j)
      Cf(j, a) = C(j, states[static_cast<size_t>(a)]);
  }
  // Qc = sum_t q_t b_t b_t^T on the filtered states.
  DynamicMatrix<T> Qc = DynamicMatrix<T>::Zero(nf, nf);
  bool any_noise = false;
  for (Eigen::Index t = 0; t < noise_columns.cols(); ++t) {
    const T& q = intensities[static_cast<size_t>(t)];
    bool enters = false;
    for (Eigen::Index a = 0; a < nf; ++a) {
      const T& ba = noise_columns(states[static_cast<size_t>(a)], t);
      if (ScalarValue(ba) == 0.0 && !internal::HasDerivative(ba)) continue;
      enters = true;
      for (Eigen::Index b = 0; b < nf; ++b)
        Qc(a, b) += q * ba * noise_columns(states[static_cast<size_t>(b)], t);
    }
    any_noise = any_noise || (enters && ScalarValue(q) != 0.0);
  }
  DynamicMatrix<T> P = DynamicMatrix<T>::Zero(nf, nf);
  int iterations = 0;
  if (any_noise && nf > 0) {
    const DynamicMatrix<T> Phi_half =
        internal::RungeKuttaTransition(Af, 0.5 * h);
    const DynamicMatrix<T> Q =
        (DynamicMatrix<T>(Phif.lazyProduct(
             Qc.lazyProduct(DynamicMatrix<T>(Phif.transpose())))) +
         T(4.0) * DynamicMatrix<T>(Phi_half.lazyProduct(
                      Qc.lazyProduct(DynamicMatrix<T>(Phi_half.transpose())))) +
         Qc) *
        T(h / 6.0);
    DynamicMatrix<T> R_inverse = DynamicMatrix<T>::Zero(ny, ny);
    for (Eigen::Index j = 0; j < ny; ++j)
      R_inverse(j, j) = T(1.0) / R[static_cast<size_t>(j)];
    const internal::RiccatiStatus status =
        internal::SolveFilterRiccati(Phif, Cf, R_inverse, Q, &P);
    if (!status.converged) return false;
    iterations = status.iterations;
  }
  // B = C P C^T + R; K = P C^T B^-1, from B K^T = C P.
  DynamicMatrix<T> CP = Cf.lazyProduct(P);
  DynamicMatrix<T> B = CP.lazyProduct(DynamicMatrix<T>(Cf.transpose()));
  for (Eigen::Index j = 0; j < ny; ++j) B(j, j) += R[static_cast<size_t>(j)];
  DynamicMatrix<T> Kt = CP;
  if (!internal::Solve(B, &Kt)) return false;
  K->setZero(n, ny);
  for (Eigen::Index a = 0; a < nf; ++a) {
    for (Eigen::Index j = 0; j < ny; ++j)
      (*K)(states[static_cast<size_t>(a)], j) = Kt(j, a);
  }
  if (diagnostics) {
    auto values = [](const DynamicMatrix<T>& M) {
      Eigen::MatrixXd v(M.rows(), M.cols());
      for (Eigen::Index i = 0; i < M.size(); ++i) v(i) = ScalarValue(M(i));
      return v;
    };
    diagnostics->gain = values(*K);
    diagnostics->state_covariance = Eigen::MatrixXd::Zero(n, n);
    const Eigen::MatrixXd Pv = values(P);
    for (Eigen::Index a = 0; a < nf; ++a) {
      for (Eigen::Index b = 0; b < nf; ++b)
        diagnostics->state_covariance(states[static_cast<size_t>(a)],
                                      states[static_cast<size_t>(b)]) =
            Pv(a, b);
    }
    diagnostics->innovation_covariance = values(B);
    diagnostics->output_covariance = diagnostics->innovation_covariance;
    for (Eigen::Index j = 0; j < ny; ++j)
      diagnostics->output_covariance(j, j) -=
          ScalarValue(R[static_cast<size_t>(j)]);
    diagnostics->noise_columns = values(noise_columns);
    diagnostics->filtered_states = states;
    diagnostics->riccati_iterations = iterations;
  }
  *innovation_covariance = std::move(B);
  return true;
}

// The weighting of the concentrated likelihood (filter_cost.h):
// W = (det B)^(1/(2 ny)) L^-1 with B = L L^T, lower triangular; false when B
// is not positive definite. With Jets, W carries B's derivatives.
template <typename T>
bool ConcentratedWeighting(const DynamicMatrix<T>& B, DynamicMatrix<T>* W) {
  using std::exp, std::log, std::sqrt;
  const Eigen::Index ny = B.rows();
  DynamicMatrix<T> L = DynamicMatrix<T>::Zero(ny, ny);
  T log_det_half(0.0);  // sum ln L_jj = ln det B / 2
  for (Eigen::Index j = 0; j < ny; ++j) {
    T d = B(j, j);
    for (Eigen::Index l = 0; l < j; ++l) d -= L(j, l) * L(j, l);
    if (!(ScalarValue(d) > 0)) return false;
    L(j, j) = sqrt(d);
    log_det_half += log(L(j, j));
    for (Eigen::Index i = j + 1; i < ny; ++i) {
      T a = B(i, j);
      for (Eigen::Index l = 0; l < j; ++l) a -= L(i, l) * L(j, l);
      L(i, j) = a / L(j, j);
    }
  }
  // L^-1 by forward substitution, column by column.
  W->setZero(ny, ny);
  for (Eigen::Index c = 0; c < ny; ++c) {
    for (Eigen::Index j = c; j < ny; ++j) {
      T a(j == c ? 1.0 : 0.0);
      for (Eigen::Index l = c; l < j; ++l) a -= L(j, l) * (*W)(l, c);
      (*W)(j, c) = a / L(j, j);
    }
  }
  const T scale = exp(log_det_half / T(static_cast<double>(ny)));
  for (Eigen::Index i = 0; i < W->size(); ++i) (*W)(i) *= scale;
  return true;
}

// Runs the filter over a segment with measurement noise R; covariance(B)
// once with the innovation covariance before the first sample (false ends the
// run: -2), then sink(k, nu_k) with the ny innovations at each sample.
// Returns -1, or the first sample at which a state or an output is not
// finite, or -2 when the Riccati equation has no stabilizing solution.
template <typename T, typename Covariance, typename Sink>
int RunFilter(const FilterShared& s,
              const Segment& seg,
              const Eigen::VectorXd& mean_input,
              const T* p,
              const T* x0,
              const T* bias,
              const std::vector<T>& intensities,
              const std::vector<T>& R,
              Covariance&& covariance,
              Sink&& sink,
              FilterDiagnostics* diagnostics,
              Eigen::MatrixXd* states = nullptr) {
  using std::isfinite;
  const CompiledModel& model = *s.model;
  const int n = model.num_states(), m = model.num_inputs(),
            ny = static_cast<int>(s.outputs.size());
  const Eigen::Index samples = seg.samples();
  const double dt = seg.dt;
  std::vector<T> workspace;
  T* w = internal::BindWorkspace(model, p, workspace);
  const bool affine = model.is_affine();
  internal::AffineTransition<T> t;
  DynamicMatrix<T> A, C, Phi, Bn;
  const int terms = static_cast<int>(s.noise_states.size());
  if (affine) {
    t = internal::AffineTransitionOf(model, w, dt, s.interpolation, s.outputs);
    A = t.A, C = t.C, Phi = t.Phi;
    Bn.setZero(n, terms);
    for (int q = 0; q < terms; ++q) {
      const int j = s.noise_inputs[static_cast<size_t>(q)];
      if (j >= 0) Bn.col(q) = t.B.col(j);
    }
  } else {
    LinearizeStates(model, s.outputs, s.noise_inputs, p, x0, mean_input.data(),
                    &A, &C, &Bn);
    Phi = internal::RungeKuttaTransition(A, dt);
  }
  for (int q = 0; q < terms; ++q) {
    const int i = s.noise_states[static_cast<size_t>(q)];
    if (i >= 0) Bn(i, q) = T(1.0);
  }
  DynamicMatrix<T> K, B;
  if (!SteadyStateGain(A, C, Phi, Bn, intensities, R, dt, &K, &B, diagnostics))
    return -2;
  if (!covariance(static_cast<const DynamicMatrix<T>&>(B))) return -2;
  // A nonlinear model's correction by the gain's nonzero entries (the states
  // left out have none); the affine closed loop below holds K in its products.
  struct GainTerm {
    int row, col;
  };
  std::vector<GainTerm> gain_terms;
  for (int r = 0; r < n && !affine; ++r) {
    for (int j = 0; j < ny; ++j) {
      if (ScalarValue(K(r, j)) != 0.0 || internal::HasDerivative(K(r, j)))
        gain_terms.push_back({r, j});
    }
  }
  const bool linear = s.interpolation == InputInterpolation::kLinear;
  // An affine model's filter in closed loop, the correction folded into the
  // prediction:
  //   x_pred,k+1 = Phi (I - K C) x_pred,k + Phi K z_k + (P - Phi K D) u_k
  //                + Q u_k+1 + g - Phi K (e + b),
  // hoisted out of the sample loop: per sample one product by the n x n
  // closed-loop transition and one by the measurements (doubles) instead of
  // the gain's with the innovations and the transition's with the corrected
  // state. The products as lists of their nonzero terms (SplitTerms), those
  // without a derivative as doubles: outputs that are states make C a
  // constant selection.
  std::vector<Term<T>> c_var, d_var, a_var, z_var, u_var, q_var;
  std::vector<Term<double>> c_con, d_con, a_con, z_con, u_con, q_con;
  std::vector<T> closed_g(static_cast<size_t>(n));
  if (affine) {
    const DynamicMatrix<T> PhiK = t.Phi.lazyProduct(K);
    const DynamicMatrix<T> closed =
        t.Phi - DynamicMatrix<T>(PhiK.lazyProduct(t.C));
    const DynamicMatrix<T> closed_u =
        t.P - DynamicMatrix<T>(PhiK.lazyProduct(t.D));
    for (int r = 0; r < n; ++r) {
      T acc = t.g[r];
      for (int j = 0; j < ny; ++j)
        MultiplyAdd(-PhiK(r, j), t.e[j] + bias[j], &acc);
      closed_g[static_cast<size_t>(r)] = acc;
    }
    SplitTerms(t.C, &c_var, &c_con), SplitTerms(t.D, &d_var, &d_con);
    SplitTerms(closed, &a_var, &a_con), SplitTerms(PhiK, &z_var, &z_con);
    SplitTerms(closed_u, &u_var, &u_con);
    if (linear) SplitTerms(t.Q, &q_var, &q_con);
  }
  std::vector<T> xp(x0, x0 + n), xh(static_cast<size_t>(n)),
      nu(static_cast<size_t>(ny)), y(static_cast<size_t>(model.num_outputs())),
      k1(static_cast<size_t>(n)), k2(static_cast<size_t>(n)),
      k3(static_cast<size_t>(n)), k4(static_cast<size_t>(n)),
      tmp(static_cast<size_t>(n));
  std::vector<double> u(static_cast<size_t>(m)), un(static_cast<size_t>(m)),
      z(static_cast<size_t>(ny));
  const double sixth_dt = dt / 6.0;
  for (Eigen::Index k = 0; k < samples; ++k) {
    for (int i = 0; i < m; ++i) u[static_cast<size_t>(i)] = seg.inputs(k, i);
    // The predicted outputs and the innovations.
    if (affine) {
      for (int j = 0; j < ny; ++j) y[static_cast<size_t>(j)] = t.e[j];
      ApplyTerms(c_var, c_con, xp, &y);
      ApplyTerms(d_var, d_con, u, &y);
    } else {
      std::vector<T>& all = y;
      model.BoundOutputs(xp.data(), u.data(), w, all.data());
    }
    for (int j = 0; j < ny; ++j) {
      const T& yj =
          affine ? y[static_cast<size_t>(j)]
                 : y[static_cast<size_t>(s.outputs[static_cast<size_t>(j)])];
      nu[static_cast<size_t>(j)] = T(seg.measured(k, j)) - (yj + bias[j]);
      if (!isfinite(nu[static_cast<size_t>(j)])) return static_cast<int>(k);
    }
    sink(k, nu.data());
    if constexpr (std::is_same_v<T, double>) {
      if (states) {
        if (k == 0) states->resize(samples, n);
        for (int i = 0; i < n; ++i)
          (*states)(k, i) = xp[static_cast<size_t>(i)];
      }
    }
    if (k + 1 == samples) break;
    if (affine) {
      // The closed-loop prediction to the next sample (above).
      for (int i = 0; i < m; ++i)
        un[static_cast<size_t>(i)] = seg.inputs(k + 1, i);
      for (int j = 0; j < ny; ++j)
        z[static_cast<size_t>(j)] = seg.measured(k, j);
      xh = closed_g;
      ApplyTerms(a_var, a_con, xp, &xh);
      ApplyTerms(z_var, z_con, z, &xh);
      ApplyTerms(u_var, u_con, u, &xh);
      ApplyTerms(q_var, q_con, un, &xh);
      xp.swap(xh);
    } else {
      // The correction, then the prediction to the next sample.
      xh = xp;
      for (const GainTerm& g : gain_terms)
        MultiplyAdd(K(g.row, g.col), nu[static_cast<size_t>(g.col)],
                    &xh[static_cast<size_t>(g.row)]);
      model.BoundDerivatives(xh.data(), u.data(), w, k1.data());
      internal::RungeKuttaStages(model, seg.inputs, k, dt, linear, w, xh.data(),
                                 k1.data(), k2.data(), k3.data(), k4.data(),
                                 tmp.data(), un.data());
      xp = xh;
      for (int i = 0; i < n; ++i)
        internal::RungeKuttaUpdate(
            sixth_dt, k1[static_cast<size_t>(i)], k2[static_cast<size_t>(i)],
            k3[static_cast<size_t>(i)], k4[static_cast<size_t>(i)],
            &xp[static_cast<size_t>(i)]);
    }
    for (int r = 0; r < n; ++r) {
      if (!isfinite(xp[static_cast<size_t>(r)])) return static_cast<int>(k + 1);
    }
  }
  return -1;
}

}  // namespace flightid::internal
