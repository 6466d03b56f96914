// The filter of the filter-error method (filter_cost.h for the equations),
// templated on the scalar: doubles for the cost and the relaxations, Jets for
// the Jacobian.
#include "flightid/identify/cost_functions/filter_cost.h"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>
#include <limits>
#include <type_traits>
#include <utility>

#include "flightid/identify/internal/riccati.h"
#include "flightid/simulate/model_simulation.h"

namespace flightid {

namespace {

using internal::DynamicMatrix;
using internal::MultiplyAdd;
using internal::ScalarValue;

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
// process-noise intensities F_i on `noise_states` and measurement noise R.
template <typename T>
bool SteadyStateGain(const DynamicMatrix<T>& A,
                     const DynamicMatrix<T>& C,
                     const DynamicMatrix<T>& Phi,
                     const DynamicMatrix<T>& noise_columns,
                     const std::vector<T>& noise,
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
  // Qc = sum_t F_t^2 b_t b_t^T on the filtered states.
  DynamicMatrix<T> Qc = DynamicMatrix<T>::Zero(nf, nf);
  bool any_noise = false;
  for (Eigen::Index t = 0; t < noise_columns.cols(); ++t) {
    const T f2 = noise[static_cast<size_t>(t)] * noise[static_cast<size_t>(t)];
    bool enters = false;
    for (Eigen::Index a = 0; a < nf; ++a) {
      const T& ba = noise_columns(states[static_cast<size_t>(a)], t);
      if (ScalarValue(ba) == 0.0 && !internal::HasDerivative(ba)) continue;
      enters = true;
      for (Eigen::Index b = 0; b < nf; ++b)
        Qc(a, b) += f2 * ba * noise_columns(states[static_cast<size_t>(b)], t);
    }
    any_noise = any_noise ||
                (enters && ScalarValue(noise[static_cast<size_t>(t)]) != 0.0);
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
              const std::vector<T>& noise,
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
  if (!SteadyStateGain(A, C, Phi, Bn, noise, R, dt, &K, &B, diagnostics))
    return -2;
  if (!covariance(static_cast<const DynamicMatrix<T>&>(B))) return -2;
  // The gain's nonzero entries (the states left out have none).
  struct GainTerm {
    int row, col;
  };
  std::vector<GainTerm> gain_terms;
  for (int r = 0; r < n; ++r) {
    for (int j = 0; j < ny; ++j) {
      if (ScalarValue(K(r, j)) != 0.0 || internal::HasDerivative(K(r, j)))
        gain_terms.push_back({r, j});
    }
  }
  std::vector<T> xp(x0, x0 + n), xh(static_cast<size_t>(n)),
      nu(static_cast<size_t>(ny)), y(static_cast<size_t>(model.num_outputs())),
      k1(static_cast<size_t>(n)), k2(static_cast<size_t>(n)),
      k3(static_cast<size_t>(n)), k4(static_cast<size_t>(n)),
      tmp(static_cast<size_t>(n));
  std::vector<double> u(static_cast<size_t>(m)), un(static_cast<size_t>(m));
  const bool linear = s.interpolation == InputInterpolation::kLinear;
  const double sixth_dt = dt / 6.0;
  for (Eigen::Index k = 0; k < samples; ++k) {
    for (int i = 0; i < m; ++i) u[static_cast<size_t>(i)] = seg.inputs(k, i);
    // The predicted outputs and the innovations.
    if (affine) {
      for (int j = 0; j < ny; ++j) {
        T yj = t.e[j];
        for (int i = 0; i < n; ++i)
          MultiplyAdd(t.C(j, i), xp[static_cast<size_t>(i)], &yj);
        for (int i = 0; i < m; ++i)
          MultiplyAdd(t.D(j, i), u[static_cast<size_t>(i)], &yj);
        y[static_cast<size_t>(j)] = yj;
      }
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
    // The correction, then the prediction to the next sample.
    xh = xp;
    for (const GainTerm& g : gain_terms)
      MultiplyAdd(K(g.row, g.col), nu[static_cast<size_t>(g.col)],
                  &xh[static_cast<size_t>(g.row)]);
    if (affine) {
      for (int i = 0; i < m; ++i)
        un[static_cast<size_t>(i)] = seg.inputs(k + 1, i);
      for (int r = 0; r < n; ++r) {
        T acc = t.g[r];
        for (int c = 0; c < n; ++c)
          MultiplyAdd(t.Phi(r, c), xh[static_cast<size_t>(c)], &acc);
        for (int i = 0; i < m; ++i) {
          MultiplyAdd(t.P(r, i), u[static_cast<size_t>(i)], &acc);
          if (linear) MultiplyAdd(t.Q(r, i), un[static_cast<size_t>(i)], &acc);
        }
        xp[static_cast<size_t>(r)] = acc;
      }
    } else {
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

// The unknowns as model parameters, initial state, biases and noise terms.
template <typename T>
struct Unknowns {
  std::vector<T> p, x0, bias, noise, R;
};

// With doubles.
void FillUnknowns(const FilterShared& s,
                  const Segment& seg,
                  const SegmentLayout& layout,
                  const double* shared,
                  const double* local,
                  Unknowns<double>* u) {
  const int k = static_cast<int>(s.free_parameters.size());
  u->p = s.parameter_values;
  for (int i = 0; i < k; ++i)
    u->p[static_cast<size_t>(s.free_parameters[static_cast<size_t>(i)])] =
        shared[i];
  u->noise = s.noise_values;
  for (size_t i = 0; i < s.free_noise.size(); ++i)
    u->noise[static_cast<size_t>(s.free_noise[i])] =
        shared[static_cast<size_t>(k) + i];
  u->R.assign(s.measurement_variance.data(),
              s.measurement_variance.data() + s.measurement_variance.size());
  const size_t kr = static_cast<size_t>(k) + s.free_noise.size();
  for (size_t i = 0; i < s.free_measurement_noise.size(); ++i)
    u->R[static_cast<size_t>(s.free_measurement_noise[i])] =
        std::exp(shared[kr + i]);
  u->x0.assign(seg.initial_state.data(),
               seg.initial_state.data() + seg.initial_state.size());
  u->bias.assign(s.outputs.size(), 0.0);
  for (size_t q = 0; q < layout.free_states.size(); ++q)
    u->x0[static_cast<size_t>(layout.free_states[q])] = local[q];
  for (size_t q = 0; q < layout.bias_outputs.size(); ++q)
    u->bias[static_cast<size_t>(layout.bias_outputs[q])] =
        local[layout.free_states.size() + q];
}

}  // namespace

FilterSegmentCost::FilterSegmentCost(const FilterShared* shared,
                                     const Segment* segment,
                                     SegmentLayout layout)
    : shared_(shared), segment_(segment), layout_(std::move(layout)) {
  const int ny = static_cast<int>(shared->outputs.size());
  set_num_residuals(segment->samples() * ny);
  if (shared->num_shared() > 0)
    mutable_parameter_block_sizes()->push_back(shared->num_shared());
  if (layout_.size() > 0)
    mutable_parameter_block_sizes()->push_back(layout_.size());
  whitening_ = Eigen::MatrixXd::Identity(ny, ny);
  mean_input_ = segment->inputs.colwise().mean().transpose();
}

const double* FilterSegmentCost::Local(double const* const* parameters) const {
  if (layout_.size() == 0) return nullptr;
  return parameters[num_shared() > 0 ? 1 : 0];
}

bool FilterSegmentCost::Innovations(const double* shared,
                                    const double* local,
                                    Eigen::MatrixXd* innovations,
                                    FilterDiagnostics* diagnostics,
                                    Eigen::MatrixXd* predicted_states) const {
  Unknowns<double> u;
  FillUnknowns(*shared_, *segment_, layout_, shared, local, &u);
  const int ny = num_outputs();
  innovations->resize(segment_->samples(), ny);
  const int bad = RunFilter(
      *shared_, *segment_, mean_input_, u.p.data(), u.x0.data(), u.bias.data(),
      u.noise, u.R, [](const DynamicMatrix<double>&) { return true; },
      [&](Eigen::Index k, const double* nu) {
        for (int j = 0; j < ny; ++j) (*innovations)(k, j) = nu[j];
      },
      diagnostics, predicted_states);
  return bad == -1;
}

bool FilterSegmentCost::WhitenedResiduals(const double* shared,
                                          const double* local,
                                          double* residuals) const {
  Unknowns<double> u;
  FillUnknowns(*shared_, *segment_, layout_, shared, local, &u);
  const int ny = num_outputs();
  Eigen::MatrixXd L = whitening_;
  const int bad = RunFilter(
      *shared_, *segment_, mean_input_, u.p.data(), u.x0.data(), u.bias.data(),
      u.noise, u.R,
      [&](const DynamicMatrix<double>& B) {
        return !shared_->concentrated || ConcentratedWeighting(B, &L);
      },
      [&](Eigen::Index k, const double* nu) {
        double* r = residuals + k * ny;
        for (int j = 0; j < ny; ++j) {
          double acc = 0;
          for (int l = 0; l <= j; ++l) acc += L(j, l) * nu[l];
          r[j] = acc;
        }
      },
      nullptr);
  return bad == -1;
}

template <int N>
bool FilterSegmentCost::EvaluateWithJets(const double* shared,
                                         const double* local,
                                         SampleRows* rows) const {
  using J = ceres::Jet<double, N>;
  const FilterShared& s = *shared_;
  const int ny = num_outputs(), ks = static_cast<int>(s.free_parameters.size());
  const int total = num_unknowns(), nl = layout_.size();
  Unknowns<double> base;
  FillUnknowns(s, *segment_, layout_, shared, local, &base);
  const Eigen::MatrixXd& L = whitening_;
  DynamicMatrix<J> W;  // the concentrated weighting of this chunk's run
  std::vector<double> r(static_cast<size_t>(ny)),
      d(static_cast<size_t>(ny * N));
  for (int chunk = 0; chunk < std::max(total, 1); chunk += N) {
    auto seed = [&](double value, int column) {
      J v(value);
      if (column >= chunk && column < chunk + N) v.v[column - chunk] = 1.0;
      return v;
    };
    std::vector<J> p(base.p.size()), x0(base.x0.size()), bias(base.bias.size()),
        noise(base.noise.size()), R(base.R.size());
    for (size_t i = 0; i < p.size(); ++i) p[i] = J(base.p[i]);
    for (int i = 0; i < ks; ++i) {
      const size_t index =
          static_cast<size_t>(s.free_parameters[static_cast<size_t>(i)]);
      p[index] = seed(base.p[index], i);
    }
    for (size_t i = 0; i < noise.size(); ++i) noise[i] = J(base.noise[i]);
    for (size_t i = 0; i < s.free_noise.size(); ++i) {
      const size_t index = static_cast<size_t>(s.free_noise[i]);
      noise[index] = seed(base.noise[index], ks + static_cast<int>(i));
    }
    for (size_t i = 0; i < R.size(); ++i) R[i] = J(base.R[i]);
    const int kr = ks + static_cast<int>(s.free_noise.size());
    for (size_t i = 0; i < s.free_measurement_noise.size(); ++i) {
      using std::exp;
      const size_t j = static_cast<size_t>(s.free_measurement_noise[i]);
      R[j] = exp(seed(std::log(base.R[j]), kr + static_cast<int>(i)));
    }
    for (size_t i = 0; i < x0.size(); ++i) x0[i] = J(base.x0[i]);
    for (size_t i = 0; i < bias.size(); ++i) bias[i] = J(0.0);
    for (int q = 0; q < nl; ++q) {
      const J v = seed(local[q], s.num_shared() + q);
      if (q < static_cast<int>(layout_.free_states.size())) {
        x0[static_cast<size_t>(layout_.free_states[static_cast<size_t>(q)])] =
            v;
      } else {
        bias[static_cast<size_t>(
            layout_.bias_outputs[static_cast<size_t>(q) -
                                 layout_.free_states.size()])] = v;
      }
    }
    const int c1 = std::min(total, chunk + N), width = c1 - chunk;
    auto sink = [&](Eigen::Index k, const J* nu) {
      for (int j = 0; j < ny; ++j) {
        J acc(0.0);
        if (s.concentrated) {
          for (int l = 0; l <= j; ++l) MultiplyAdd(W(j, l), nu[l], &acc);
        } else {
          for (int l = 0; l <= j; ++l) MultiplyAdd(L(j, l), nu[l], &acc);
        }
        r[static_cast<size_t>(j)] = acc.a;
        double* out = d.data() + j * width;
        for (int c = 0; c < width; ++c) out[c] = acc.v[c];
      }
      rows->Sample(static_cast<int>(k), chunk, c1,
                   chunk == 0 ? r.data() : nullptr, d.data());
    };
    auto covariance = [&](const DynamicMatrix<J>& B) {
      return !s.concentrated || ConcentratedWeighting(B, &W);
    };
    if (RunFilter(s, *segment_, mean_input_, p.data(), x0.data(), bias.data(),
                  noise, R, covariance, sink, nullptr) != -1)
      return false;
  }
  return true;
}

bool FilterSegmentCost::SimulateRows(const double* shared,
                                     const double* local,
                                     SampleRows* rows) const {
  return WithJetWidth(num_unknowns(), [&](auto width) {
    return EvaluateWithJets<decltype(width)::value>(shared, local, rows);
  });
}

bool FilterSegmentCost::WhitenedColumns(const double* shared,
                                        const double* local,
                                        SegmentCost::Columns* columns) const {
  ColumnRows rows(num_outputs(), num_unknowns(), segment_->samples(),
                  RowWeights{}, columns);
  return SimulateRows(shared, local, &rows);
}

bool FilterSegmentCost::Evaluate(double const* const* parameters,
                                 double* residuals,
                                 double** jacobians) const {
  const int k = num_shared(), nl = layout_.size();
  const double* shared = k > 0 ? parameters[0] : nullptr;
  const double* local = Local(parameters);
  if (jacobians == nullptr) return WhitenedResiduals(shared, local, residuals);
  BlockRows rows(num_outputs(), k, nl, RowWeights{}, residuals,
                 k > 0 ? jacobians[0] : nullptr,
                 nl > 0 ? jacobians[k > 0 ? 1 : 0] : nullptr);
  return SimulateRows(shared, local, &rows);
}

CompressedFilterCost::CompressedFilterCost(const FilterSegmentCost* cost)
    : cost_(cost) {
  set_num_residuals(cost->num_unknowns() + 1);
  *mutable_parameter_block_sizes() = cost->parameter_block_sizes();
}

bool CompressedFilterCost::Accumulate(const double* shared,
                                      const double* local) const {
  Sums& s = sums_;
  s.valid = false;
  const int p = cost_->num_unknowns(), ny = cost_->num_outputs();
  s.shared.assign(shared, shared + cost_->num_shared());
  s.local.assign(local, local + cost_->layout().size());
  // All outputs together: the whitening is inside the rows.
  NormalSums sums(ny, p, cost_->segment().samples(), false, RowWeights{}, &s.A,
                  &s.b, &s.c);
  if (!AccumulateRows(
          ny, p, cost_->num_residuals(),
          [&](SampleRows* rows) {
            return cost_->SimulateRows(shared, local, rows);
          },
          &sums))
    return false;
  s.valid = true;
  return true;
}

bool CompressedFilterCost::Evaluate(double const* const* parameters,
                                    double* residuals,
                                    double** jacobians) const {
  const int k = cost_->num_shared(), p = cost_->num_unknowns(), nl = p - k;
  const double* shared = k > 0 ? parameters[0] : nullptr;
  const double* local = cost_->Local(parameters);
  const bool cached =
      sums_.valid &&
      std::equal(sums_.shared.begin(), sums_.shared.end(), shared) &&
      std::equal(sums_.local.begin(), sums_.local.end(), local);
  std::fill(residuals, residuals + p + 1, 0.0);
  if (jacobians == nullptr && !cached) {
    // The cost alone: one run with doubles; |r| as the first residual.
    return NormOfResiduals(
        cost_->num_residuals(),
        [&](double* r) { return cost_->WhitenedResiduals(shared, local, r); },
        residuals);
  }
  if (!cached && !Accumulate(shared, local)) return false;
  if (!std::isfinite(sums_.c[0])) return false;
  if (jacobians == nullptr) {
    residuals[0] = std::sqrt(sums_.c[0]);
    return true;
  }
  SquareRootInformationResiduals(sums_.A[0], sums_.b[0], sums_.c[0], k, nl,
                                 residuals, jacobians);
  return true;
}

}  // namespace flightid
