// The tape of flightid/core/expression.h run with ceres::Jet. The operator
// form d = a * b builds a Jet temporary and copies it into the slot (d may be
// a or b, so the copy is not elided): a fifth of a nonlinear fit went into
// those copies. Here the common arithmetic is written into the destination
// slot directly, in Eigen's SIMD packets: each packet of derivative
// coefficients is loaded from the operands before the same packet of the
// destination is stored, so d may be a or b (the values are read first). The
// sums, products and quotients are formed in the order of Ceres' operators, so
// the results are the same to the last bit. The other operations run as in the
// generic EvaluateRange. Internal (not the API), but installed: the public
// evaluation templates of compiled_model.h instantiate it.
#pragma once

#include <ceres/jet.h>

#include <Eigen/Core>
#include <cmath>

#include "flightid/core/expression.h"

namespace flightid {

namespace internal {

// d[j] = alpha x[j] + beta y[j] (+ z[j]), j < N, packet by packet.
template <int N>
[[gnu::always_inline]] inline void JetCombine(double alpha,
                                              const double* x,
                                              double beta,
                                              const double* y,
                                              const double* z,
                                              double* d) {
  using Eigen::internal::padd;
  using Eigen::internal::ploadu;
  using Eigen::internal::pmul;
  using Eigen::internal::pset1;
  using Eigen::internal::pstoreu;
  using Packet = Eigen::internal::packet_traits<double>::type;
  constexpr int kSize = Eigen::internal::packet_traits<double>::size;
  const Packet pa = pset1<Packet>(alpha), pb = pset1<Packet>(beta);
  int j = 0;
  for (; j + kSize <= N; j += kSize) {
    Packet r =
        padd(pmul(pa, ploadu<Packet>(x + j)), pmul(pb, ploadu<Packet>(y + j)));
    if (z) r = padd(r, ploadu<Packet>(z + j));
    pstoreu(d + j, r);
  }
  for (; j < N; ++j) d[j] = alpha * x[j] + beta * y[j] + (z ? z[j] : 0.0);
}

// d[j] = (x[j] - q y[j]) s, j < N: the derivative part of Ceres' quotient
// x / y, with s = 1 / y.a and q = x.a s.
template <int N>
[[gnu::always_inline]] inline void JetQuotient(
    const double* x, double q, const double* y, double s, double* d) {
  using Eigen::internal::ploadu;
  using Eigen::internal::pmul;
  using Eigen::internal::pset1;
  using Eigen::internal::psub;
  using Packet = Eigen::internal::packet_traits<double>::type;
  constexpr int kSize = Eigen::internal::packet_traits<double>::size;
  const Packet pq = pset1<Packet>(q), ps = pset1<Packet>(s);
  int j = 0;
  for (; j + kSize <= N; j += kSize) {
    Eigen::internal::pstoreu(
        d + j,
        pmul(psub(ploadu<Packet>(x + j), pmul(pq, ploadu<Packet>(y + j))), ps));
  }
  for (; j < N; ++j) d[j] = (x[j] - q * y[j]) * s;
}

// d[j] = alpha x[j], j < N.
template <int N>
[[gnu::always_inline]] inline void JetScale(double alpha,
                                            const double* x,
                                            double* d) {
  using Packet = Eigen::internal::packet_traits<double>::type;
  constexpr int kSize = Eigen::internal::packet_traits<double>::size;
  const Packet pa = Eigen::internal::pset1<Packet>(alpha);
  int j = 0;
  for (; j + kSize <= N; j += kSize) {
    Eigen::internal::pstoreu(
        d + j,
        Eigen::internal::pmul(pa, Eigen::internal::ploadu<Packet>(x + j)));
  }
  for (; j < N; ++j) d[j] = alpha * x[j];
}

}  // namespace internal

template <int N>
inline void EvaluateRange(const Tape& tape,
                          size_t begin,
                          size_t end,
                          ceres::Jet<double, N>* slots) {
  using internal::JetCombine;
  using internal::JetQuotient;
  using internal::JetScale;
  for (size_t k = begin; k < end; ++k) {
    const Instruction& i = tape.code[k];
    ceres::Jet<double, N>& d = slots[i.dst];
    const ceres::Jet<double, N>& a = slots[i.a];
    switch (i.op) {
      case OpCode::kNeg:
        d.a = -a.a;
        JetScale<N>(-1.0, a.v.data(), d.v.data());
        break;
      case OpCode::kAdd: {
        const ceres::Jet<double, N>& b = slots[i.b];
        d.a = a.a + b.a;
        JetCombine<N>(1.0, a.v.data(), 1.0, b.v.data(), nullptr, d.v.data());
        break;
      }
      case OpCode::kSub: {
        const ceres::Jet<double, N>& b = slots[i.b];
        d.a = a.a - b.a;
        JetCombine<N>(1.0, a.v.data(), -1.0, b.v.data(), nullptr, d.v.data());
        break;
      }
      case OpCode::kMul: {
        const ceres::Jet<double, N>& b = slots[i.b];
        const double x = a.a, y = b.a;
        // Ceres: a.a * b.v + a.v * b.a.
        JetCombine<N>(x, b.v.data(), y, a.v.data(), nullptr, d.v.data());
        d.a = x * y;
        break;
      }
      case OpCode::kDiv: {
        // Ceres: s = 1 / b.a, q = a.a s, (a.v - q b.v) s. As an Eigen
        // expression it was an out-of-line call per division: a tenth of the
        // time of a nonlinear fit (perf).
        const ceres::Jet<double, N>& b = slots[i.b];
        const double s = 1.0 / b.a, q = a.a * s;
        JetQuotient<N>(a.v.data(), q, b.v.data(), s, d.v.data());
        d.a = q;
        break;
      }
      case OpCode::kMulAdd: {
        const ceres::Jet<double, N>& b = slots[i.b];
        const ceres::Jet<double, N>& c = slots[i.c];
        const double x = a.a, y = b.a, z = c.a;
        JetCombine<N>(x, b.v.data(), y, a.v.data(), c.v.data(), d.v.data());
        d.a = x * y + z;
        break;
      }
      case OpCode::kSquare: {
        // Ceres' a * a: a.a a.v + a.v a.a = 2 a.a a.v exactly.
        const double x = a.a;
        JetScale<N>(2.0 * x, a.v.data(), d.v.data());
        d.a = x * x;
        break;
      }
      case OpCode::kSin: {
        const double x = a.a;
        JetScale<N>(std::cos(x), a.v.data(), d.v.data());
        d.a = std::sin(x);
        break;
      }
      case OpCode::kCos: {
        const double x = a.a;
        JetScale<N>(-std::sin(x), a.v.data(), d.v.data());
        d.a = std::cos(x);
        break;
      }
      case OpCode::kSinCos: {
        // Ceres' sin and cos of one Jet with one sincos; d and b are not a.
        const double x = a.a, s = std::sin(x), c = std::cos(x);
        ceres::Jet<double, N>& e = slots[i.b];
        JetScale<N>(-s, a.v.data(), e.v.data());
        e.a = c;
        JetScale<N>(c, a.v.data(), d.v.data());
        d.a = s;
        break;
      }
      default:
        ExecuteInstruction(tape, i, slots);
        break;
    }
  }
}

}  // namespace flightid
