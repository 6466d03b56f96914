// clang-format off
// Transfer-function matrices of linear state-space models whose entries are
// affine in a parameter vector theta, evaluated once for every scalar type
// (double, ceres::Jet), so output error in the frequency domain gets exact
// sensitivities dG/dtheta from automatic differentiation (STYLE.md: one set of
// equations templated on the scalar).
//
//   x' = A x + B u,  y = C x + D u,
//   G(jw) = C (jw I - A)^-1 B + D,           Y(w) = G(jw) U(w)  (e^{-jwt}),
//   M(theta) = M_nominal + sum_e scale_e theta_{p_e} E_{r_e c_e},  M in {A, B, C, D}.
//
// The complex solve (jw I - A) X = B is done in real arithmetic, so the Jet
// type never enters std::complex: with X = X_r + j X_i,
//   [ -A   -w I ] [X_r]   [B]
//   [ w I   -A  ] [X_i] = [0],     G = (C X_r + D) + j C X_i,
// by Gaussian elimination with partial pivoting on the values (the pivot order
// is that of the double part, so the derivatives follow the same arithmetic).
// clang-format on
#pragma once

#include <Eigen/Core>
#include <cmath>
#include <complex>
#include <string>
#include <utility>
#include <vector>

#include "flightid/core/state_space.h"

namespace flightid {

enum class StateSpaceMatrix { kA, kB, kC, kD };
std::string ToString(StateSpaceMatrix matrix);

// matrix(row, column) += scale * theta[parameter].
struct ParameterEntry {
  StateSpaceMatrix matrix = StateSpaceMatrix::kA;
  int row = 0;
  int column = 0;
  int parameter = 0;
  double scale = 1.0;
};

struct ParameterizedStateSpace {
  // Dimensions, names and units of the model, and the values of the entries
  // that do not depend on theta (entries that do are added to these).
  StateSpaceModel nominal;
  std::vector<std::string> parameter_names;
  std::vector<ParameterEntry> entries;

  int num_parameters() const {
    return static_cast<int>(parameter_names.size());
  }
  // The nominal model is consistent, every entry lies inside its matrix and
  // names a parameter, and every parameter enters some entry.
  bool IsValid(std::string* why) const;
  StateSpaceModel At(const Eigen::VectorXd& theta) const;

  template <typename T>
  using Matrix = Eigen::Matrix<T, Eigen::Dynamic, Eigen::Dynamic>;

  template <typename T>
  void Matrices(const T* theta,
                Matrix<T>* A,
                Matrix<T>* B,
                Matrix<T>* C,
                Matrix<T>* D) const {
    *A = nominal.A.cast<T>();
    *B = nominal.B.cast<T>();
    *C = nominal.C.cast<T>();
    *D = nominal.D.cast<T>();
    for (const ParameterEntry& e : entries) {
      Matrix<T>* M = e.matrix == StateSpaceMatrix::kA   ? A
                     : e.matrix == StateSpaceMatrix::kB ? B
                     : e.matrix == StateSpaceMatrix::kC ? C
                                                        : D;
      (*M)(e.row, e.column) += e.scale * theta[e.parameter];
    }
  }
};

namespace internal {
inline double PivotValue(double x) { return x; }
template <typename Jet>
double PivotValue(const Jet& x) {
  return x.a;
}
}  // namespace internal

// The real and imaginary parts of G(jw) (outputs x inputs) for matrices of
// scalar T. Returns false when jw I - A is singular (w an eigenvalue's
// frequency on the imaginary axis).
template <typename T>
bool TransferFunctionAt(const Eigen::Matrix<T, -1, -1>& A,
                        const Eigen::Matrix<T, -1, -1>& B,
                        const Eigen::Matrix<T, -1, -1>& C,
                        const Eigen::Matrix<T, -1, -1>& D,
                        double frequency_rad_per_s,
                        Eigen::Matrix<T, -1, -1>* real,
                        Eigen::Matrix<T, -1, -1>* imag) {
  const Eigen::Index n = A.rows(), m = B.cols();
  const double w = frequency_rad_per_s;
  Eigen::Matrix<T, -1, -1> M(2 * n, 2 * n), R(2 * n, m);
  M.topLeftCorner(n, n) = -A;
  M.bottomRightCorner(n, n) = -A;
  M.topRightCorner(n, n).setZero();
  M.bottomLeftCorner(n, n).setZero();
  for (Eigen::Index i = 0; i < n; ++i) {
    M(i, n + i) = T(-w);
    M(n + i, i) = T(w);
  }
  R.topRows(n) = B;
  R.bottomRows(n).setZero();
  // Gaussian elimination with partial pivoting (pivots chosen on the values).
  const Eigen::Index N = 2 * n;
  for (Eigen::Index k = 0; k < N; ++k) {
    Eigen::Index pivot = k;
    double best = std::abs(internal::PivotValue(M(k, k)));
    for (Eigen::Index r = k + 1; r < N; ++r) {
      const double v = std::abs(internal::PivotValue(M(r, k)));
      if (v > best) best = v, pivot = r;
    }
    if (!(best > 0.0)) return false;
    if (pivot != k) {
      M.row(k).swap(M.row(pivot));
      R.row(k).swap(R.row(pivot));
    }
    for (Eigen::Index r = k + 1; r < N; ++r) {
      const T f = M(r, k) / M(k, k);
      if (internal::PivotValue(f) == 0.0) continue;
      for (Eigen::Index c = k; c < N; ++c) M(r, c) -= f * M(k, c);
      for (Eigen::Index c = 0; c < m; ++c) R(r, c) -= f * R(k, c);
    }
  }
  for (Eigen::Index k = N - 1; k >= 0; --k) {
    for (Eigen::Index c = 0; c < m; ++c) {
      T s = R(k, c);
      for (Eigen::Index j = k + 1; j < N; ++j) s -= M(k, j) * R(j, c);
      R(k, c) = s / M(k, k);
    }
  }
  *real = C * R.topRows(n) + D;
  *imag = C * R.bottomRows(n);
  return true;
}

// G(jw) of a model with double entries. Throws NumericalError when jw I - A
// is singular.
Eigen::MatrixXcd FrequencyResponse(const StateSpaceModel& model,
                                   double frequency_rad_per_s);

// Magnitude in dB (20 log10 |H|) and phase in degrees, unwrapped along the
// frequency vector (jumps over 180 deg between neighbours removed).
std::pair<Eigen::VectorXd, Eigen::VectorXd> BodeMagnitudeDbAndPhaseDeg(
    const Eigen::VectorXcd& response);

// The phase curve (deg) moved by one multiple of 360 deg to lie within 180 deg
// of `reference` at the first index where both are finite (a model's Bode
// phase beside the data's, both unwrapped).
Eigen::VectorXd AlignPhaseDeg(const Eigen::VectorXd& reference,
                              Eigen::VectorXd curve);

}  // namespace flightid
