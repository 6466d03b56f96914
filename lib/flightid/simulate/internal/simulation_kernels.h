// Internal to the simulation (flightid/simulate/model_simulation.h): the
// scalar kernels of its inner loops, for doubles and, without the temporaries
// of the ceres::Jet operators, in SIMD packets (flightid/models/internal/
// jet_tape.h), with the same rounding as the operator form. Installed because
// the public simulation templates instantiate them; not part of the API.
#pragma once

#include <ceres/jet.h>

#include <Eigen/Core>
#include <vector>

#include "flightid/models/internal/jet_tape.h"

namespace flightid::internal {

// out = x + h k, for doubles and (without Jet temporaries, in SIMD packets)
// for Jets; the same rounding as the operator form.
inline void Axpy(double x, double h, double k, double* out) {
  *out = x + h * k;
}
template <int N>
inline void Axpy(const ceres::Jet<double, N>& x,
                 double h,
                 const ceres::Jet<double, N>& k,
                 ceres::Jet<double, N>* out) {
  out->a = x.a + h * k.a;
  internal::JetCombine<N>(1.0, x.v.data(), h, k.v.data(), nullptr,
                          out->v.data());
}
// x += h (k1 + 2 (k2 + k3) + k4): the Runge-Kutta update.
inline void RungeKuttaUpdate(
    double h, double k1, double k2, double k3, double k4, double* x) {
  *x += h * (k1 + 2.0 * (k2 + k3) + k4);
}
template <int N>
inline void RungeKuttaUpdate(double h,
                             const ceres::Jet<double, N>& k1,
                             const ceres::Jet<double, N>& k2,
                             const ceres::Jet<double, N>& k3,
                             const ceres::Jet<double, N>& k4,
                             ceres::Jet<double, N>* x) {
  using Eigen::internal::padd;
  using Eigen::internal::ploadu;
  using Eigen::internal::pmul;
  using Eigen::internal::pset1;
  using Packet = Eigen::internal::packet_traits<double>::type;
  constexpr int kSize = Eigen::internal::packet_traits<double>::size;
  x->a += h * (k1.a + 2.0 * (k2.a + k3.a) + k4.a);
  const Packet ph = pset1<Packet>(h), two = pset1<Packet>(2.0);
  int j = 0;
  for (; j + kSize <= N; j += kSize) {
    const Packet inner =
        padd(padd(ploadu<Packet>(k1.v.data() + j),
                  pmul(two, padd(ploadu<Packet>(k2.v.data() + j),
                                 ploadu<Packet>(k3.v.data() + j)))),
             ploadu<Packet>(k4.v.data() + j));
    Eigen::internal::pstoreu(
        x->v.data() + j,
        padd(ploadu<Packet>(x->v.data() + j), pmul(ph, inner)));
  }
  for (; j < N; ++j)
    x->v[j] += h * (k1.v[j] + 2.0 * (k2.v[j] + k3.v[j]) + k4.v[j]);
}

// *acc += a * b; for Jets without the temporaries of the operator form (in
// SIMD packets, internal::JetCombine), and with half the work when a factor
// has no derivative part (a double).
inline void MultiplyAdd(double a, double b, double* acc) { *acc += a * b; }
template <int N>
inline void MultiplyAdd(const ceres::Jet<double, N>& a,
                        const ceres::Jet<double, N>& b,
                        ceres::Jet<double, N>* acc) {
  acc->a += a.a * b.a;
  JetCombine<N>(a.a, b.v.data(), b.a, a.v.data(), acc->v.data(), acc->v.data());
}
template <int N>
inline void MultiplyAdd(const ceres::Jet<double, N>& a,
                        double b,
                        ceres::Jet<double, N>* acc) {
  acc->a += a.a * b;
  JetCombine<N>(1.0, acc->v.data(), b, a.v.data(), nullptr, acc->v.data());
}
template <int N>
inline void MultiplyAdd(double a,
                        const ceres::Jet<double, N>& b,
                        ceres::Jet<double, N>* acc) {
  acc->a += a * b.a;
  JetCombine<N>(1.0, acc->v.data(), a, b.v.data(), nullptr, acc->v.data());
}
template <int N>
inline void MultiplyAdd(double a, double b, ceres::Jet<double, N>* acc) {
  acc->a += a * b;
}

inline bool HasDerivative(double) { return false; }
template <typename S, int N>
inline bool HasDerivative(const ceres::Jet<S, N>& a) {
  return (a.v.array() != 0.0).any();
}
inline double ValueOf(double a) { return a; }
template <typename S, int N>
inline double ValueOf(const ceres::Jet<S, N>& a) {
  return a.a;
}

// One coefficient of a sparse product: out[row] += value * source[col].
template <typename V>
struct Term {
  int row, col;
  V value;
};

// The nonzero entries of M: with a derivative part, and without (as double).
template <typename T>
void SplitTerms(const Eigen::Matrix<T, Eigen::Dynamic, Eigen::Dynamic>& M,
                std::vector<Term<T>>* varying,
                std::vector<Term<double>>* constant) {
  for (Eigen::Index r = 0; r < M.rows(); ++r) {
    for (Eigen::Index c = 0; c < M.cols(); ++c) {
      const T& v = M(r, c);
      const int row = static_cast<int>(r), col = static_cast<int>(c);
      if (HasDerivative(v)) {
        varying->push_back({row, col, v});
      } else if (ValueOf(v) != 0.0) {
        constant->push_back({row, col, ValueOf(v)});
      }
    }
  }
}

// out[row] += value * source[col] for the terms with a derivative, then for
// those without (SplitTerms).
template <typename Var, typename Con, typename Source, typename Out>
inline void ApplyTerms(const Var& var,
                       const Con& con,
                       const Source& source,
                       Out* out) {
  for (const auto& t : var)
    MultiplyAdd(t.value, source[static_cast<size_t>(t.col)],
                &(*out)[static_cast<size_t>(t.row)]);
  for (const auto& t : con)
    MultiplyAdd(t.value, source[static_cast<size_t>(t.col)],
                &(*out)[static_cast<size_t>(t.row)]);
}

// next = g + Phi x + P u + Q un (Q left out under zero-order hold) with dense
// row-major matrices, for doubles; NN > 0 and MM > 0 fix n and m at compile
// time so the loops unroll. Row by row the terms are added in the order of
// the term lists of the Jet path: g, Phi, P, Q.
template <int NN, int MM>
inline void DenseAffineStep(int n_runtime,
                            int m_runtime,
                            const double* __restrict phi,
                            const double* __restrict p,
                            const double* __restrict q,
                            const double* __restrict g,
                            const double* __restrict x,
                            const double* __restrict u,
                            const double* __restrict un,
                            double* __restrict next) {
  const int n = NN > 0 ? NN : n_runtime;
  const int m = MM > 0 ? MM : m_runtime;
  for (int r = 0; r < n; ++r) {
    double acc = g[r];
    for (int c = 0; c < n; ++c) acc += phi[r * n + c] * x[c];
    for (int i = 0; i < m; ++i) acc += p[r * m + i] * u[i];
    if (q) {
      for (int i = 0; i < m; ++i) acc += q[r * m + i] * un[i];
    }
    next[r] = acc;
  }
}

}  // namespace flightid::internal
