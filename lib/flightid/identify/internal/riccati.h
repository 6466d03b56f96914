// Internal to the identify layer: the steady-state Kalman filter of the
// filter-error method (flightid/identify/filter_error.h), in any scalar type,
// so that the same code gives the gain (double) and its exact derivatives
// with respect to the parameters (ceres::Jet, and nested Jets for the
// linearization of a nonlinear model).
//
// The discrete algebraic Riccati equation of the one-step predictor
// (Anderson & Moore, "Optimal Filtering", 1979, sec. 4.4):
//   P = Phi P Phi^T - Phi P C^T (C P C^T + R)^-1 C P Phi^T + Q,
// P the covariance of the predicted state, Q the process-noise covariance of
// one step, R the measurement-noise covariance. Its stabilizing solution is
// computed by the structure-preserving doubling algorithm (SDA; Chu, Fan, Lin
// & Wang, J. Phys. A 37, 2004; Lin & Xu, SIAM J. Matrix Anal. Appl. 28,
// 2006): with A0 = Phi^T, G0 = C^T R^-1 C, H0 = Q,
//   W_k     = I + G_k H_k
//   A_{k+1} = A_k W_k^-1 A_k
//   G_{k+1} = G_k + A_k W_k^-1 G_k A_k^T
//   H_{k+1} = H_k + A_k^T H_k W_k^-1 A_k,
// H_k -> P quadratically (the error after k steps is of the order of
// rho(Phi - K C)^(2^k)). No inverse of Phi is needed, so unstable aircraft
// (|eig Phi| > 1) are handled. Run with Jets, the iteration differentiates
// itself: the derivative parts converge with the values (each step is a
// smooth map with the solution as its fixed point), and the loop runs until
// both have settled.
//
// In finite precision the doubling can lose many digits: W_k = I + G_k H_k
// has entries of the size of C^T R^-1 C times P, which for a rate gyro
// (R ~ 1e-7 rad^2/s^2) and gust states (P ~ 1e3 m^2/s^2) is 1e10 and more.
// On the bundled Dryden flight a change of 1e-12 in one derivative moved the
// doubling's P by 3 % (and the likelihood with it), which left the
// optimizer's steps and the Cramer-Rao bounds to the rounding. The doubling's
// result is therefore refined by Newton's method for the Riccati equation
// (Kleinman 1968; Hewer 1971, for the discrete form): from a stabilizing P,
//   B = C P C^T + R,  K_p = Phi P C^T B^-1,  A_c = Phi - K_p C,
//   P_next = A_c P_next A_c^T + K_p R K_p^T + Q,
// a Stein equation, solved by Smith's doubling, X_0 = K_p R K_p^T + Q,
// M_0 = A_c, X_{j+1} = X_j + M_j X_j M_j^T, M_{j+1} = M_j^2: a sum of
// positive semidefinite terms, so nothing cancels, converging as
// rho(A_c)^(2^j). Newton converges quadratically; its fixed point is the
// Riccati solution and, with Jets, its derivative.
//
// The gain and the innovation covariance follow:
//   B = C P C^T + R,   K = P C^T B^-1   (x_hat = x_pred + K (z - y_pred)).
#pragma once

#include <ceres/jet.h>

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <vector>

namespace flightid::internal {

template <typename T>
using DynamicMatrix = Eigen::Matrix<T, Eigen::Dynamic, Eigen::Dynamic>;

// The largest magnitude of the value and of each derivative component.
inline void Magnitudes(double x, double* value, double* derivative) {
  *value = std::max(*value, std::abs(x));
  (void)derivative;
}
template <typename S, int N>
inline void Magnitudes(const ceres::Jet<S, N>& x,
                       double* value,
                       double* derivative) {
  double inner = 0.0;
  Magnitudes(x.a, value, &inner);
  *derivative = std::max(*derivative, inner);
  for (int i = 0; i < N; ++i) {
    double v = 0.0, d = 0.0;
    Magnitudes(x.v[i], &v, &d);
    *derivative = std::max(*derivative, std::max(v, d));
  }
}
// The value part of a scalar, however deeply nested.
inline double ScalarValue(double x) { return x; }
template <typename S, int N>
inline double ScalarValue(const ceres::Jet<S, N>& x) {
  return ScalarValue(x.a);
}

// LU with partial pivoting (on the values) of a square matrix, in place; the
// pivots in `pivots`. False when a pivot is zero or not finite.
template <typename T>
bool LuDecompose(DynamicMatrix<T>* a, std::vector<int>* pivots) {
  DynamicMatrix<T>& A = *a;
  const Eigen::Index n = A.rows();
  pivots->resize(static_cast<size_t>(n));
  for (Eigen::Index c = 0; c < n; ++c) {
    Eigen::Index best = c;
    for (Eigen::Index r = c + 1; r < n; ++r) {
      if (std::abs(ScalarValue(A(r, c))) > std::abs(ScalarValue(A(best, c))))
        best = r;
    }
    (*pivots)[static_cast<size_t>(c)] = static_cast<int>(best);
    if (best != c) A.row(c).swap(A.row(best));
    const double pivot = ScalarValue(A(c, c));
    if (!(pivot != 0.0) || !std::isfinite(pivot)) return false;
    const T inverse = T(1.0) / A(c, c);
    for (Eigen::Index r = c + 1; r < n; ++r) {
      const T f = A(r, c) * inverse;
      A(r, c) = f;
      for (Eigen::Index k = c + 1; k < n; ++k) A(r, k) -= f * A(c, k);
    }
  }
  return true;
}

// Solves (LU) X = B in place, for the factors of LuDecompose.
template <typename T>
void LuSolve(const DynamicMatrix<T>& lu,
             const std::vector<int>& pivots,
             DynamicMatrix<T>* b) {
  DynamicMatrix<T>& B = *b;
  const Eigen::Index n = lu.rows();
  for (Eigen::Index r = 0; r < n; ++r) {
    const Eigen::Index p = pivots[static_cast<size_t>(r)];
    if (p != r) B.row(r).swap(B.row(p));
  }
  for (Eigen::Index c = 0; c < B.cols(); ++c) {
    for (Eigen::Index r = 0; r < n; ++r) {
      T s = B(r, c);
      for (Eigen::Index k = 0; k < r; ++k) s -= lu(r, k) * B(k, c);
      B(r, c) = s;
    }
    for (Eigen::Index r = n - 1; r >= 0; --r) {
      T s = B(r, c);
      for (Eigen::Index k = r + 1; k < n; ++k) s -= lu(r, k) * B(k, c);
      B(r, c) = s / lu(r, r);
    }
  }
}

// X = A^-1 B; false when A is singular.
template <typename T>
bool Solve(DynamicMatrix<T> A, DynamicMatrix<T>* B) {
  std::vector<int> pivots;
  if (!LuDecompose(&A, &pivots)) return false;
  LuSolve(A, pivots, B);
  return true;
}

// The Taylor polynomial of RK4's transition, I + hA + (hA)^2/2 + (hA)^3/6 +
// (hA)^4/24: the transition matrix of one RK4 step of x' = A x.
template <typename T>
DynamicMatrix<T> RungeKuttaTransition(const DynamicMatrix<T>& A, double h) {
  const Eigen::Index n = A.rows();
  DynamicMatrix<T> term = DynamicMatrix<T>::Identity(n, n);
  DynamicMatrix<T> sum = term;
  for (int order = 1; order <= 4; ++order) {
    term = DynamicMatrix<T>(A.lazyProduct(term)) * T(h / order);
    sum += term;
  }
  return sum;
}

struct RiccatiStatus {
  bool converged = false;
  int iterations = 0;    // doublings
  int newton_steps = 0;  // refinements (RefineRiccati)
};

// The largest relative change between two matrices, of the values and of the
// derivative parts (each against its own size).
template <typename T>
void RelativeChange(const DynamicMatrix<T>& next,
                    const DynamicMatrix<T>& now,
                    double* value,
                    double* derivative) {
  double change_value = 0, change_derivative = 0, size_value = 0,
         size_derivative = 0;
  for (Eigen::Index i = 0; i < next.size(); ++i) {
    Magnitudes(T(next(i) - now(i)), &change_value, &change_derivative);
    Magnitudes(next(i), &size_value, &size_derivative);
  }
  *value = size_value > 0 ? change_value / size_value : change_value;
  *derivative = size_derivative > 0 ? change_derivative / size_derivative
                                    : change_derivative;
}

// The solution X of the Stein equation X = M X M^T + S by Smith's doubling;
// false when it does not settle (rho(M) >= 1) within `max_doublings`.
template <typename T>
bool SolveStein(DynamicMatrix<T> M,
                DynamicMatrix<T> S,
                DynamicMatrix<T>* X,
                int max_doublings = 60) {
  for (int j = 0; j < max_doublings; ++j) {
    const DynamicMatrix<T> increment =
        M.lazyProduct(DynamicMatrix<T>(S.lazyProduct(M.transpose())));
    S += increment;
    double value = 0, derivative = 0;
    RelativeChange(S, DynamicMatrix<T>(S - increment), &value, &derivative);
    if (!std::isfinite(value) || !std::isfinite(derivative)) return false;
    if (value <= 1e-17 && derivative <= 1e-15) {
      *X = (S + S.transpose()).eval() * T(0.5);
      return true;
    }
    M = DynamicMatrix<T>(M.lazyProduct(M));
  }
  return false;
}

// Newton steps on the Riccati equation above from the stabilizing
// approximation *P, until P changes by less than `tolerance` (values; the
// derivative parts 100 times that), at most `max_steps`. Where rounding keeps
// the last steps from going below that, a change within 1000 times the
// tolerance after `max_steps` is accepted too (Newton converges
// quadratically, so by then it has reached its rounding floor). *P is left as
// it was when a step fails (a closed loop that is not stable, a singular B)
// or the steps do not settle. The number of steps taken, or -1.
template <typename T>
int RefineRiccati(const DynamicMatrix<T>& Phi,
                  const DynamicMatrix<T>& C,
                  const DynamicMatrix<T>& R,
                  const DynamicMatrix<T>& Q,
                  DynamicMatrix<T>* P,
                  double tolerance = 1e-15,
                  int max_steps = 8) {
  DynamicMatrix<T> current = *P;
  double value = 0, derivative = 0;
  for (int step = 1; step <= max_steps; ++step) {
    const DynamicMatrix<T> CP = C.lazyProduct(current);
    DynamicMatrix<T> B = CP.lazyProduct(DynamicMatrix<T>(C.transpose())) + R;
    // K_p^T = B^-1 C P Phi^T.
    DynamicMatrix<T> Kt = CP.lazyProduct(DynamicMatrix<T>(Phi.transpose()));
    if (!Solve(B, &Kt)) return -1;
    const DynamicMatrix<T> K = Kt.transpose();
    const DynamicMatrix<T> closed = Phi - K.lazyProduct(C);
    const DynamicMatrix<T> forcing =
        DynamicMatrix<T>(K.lazyProduct(DynamicMatrix<T>(R.lazyProduct(Kt)))) +
        Q;
    DynamicMatrix<T> next;
    if (!SolveStein(closed, forcing, &next)) return -1;
    RelativeChange(next, current, &value, &derivative);
    current = std::move(next);
    if (value <= tolerance && derivative <= 1e2 * tolerance) {
      *P = std::move(current);
      return step;
    }
  }
  if (value <= 1e3 * tolerance && derivative <= 1e5 * tolerance) {
    *P = std::move(current);
    return max_steps;
  }
  return -1;
}

// The stabilizing solution P of the filter Riccati equation above, by SDA.
// `R_inverse` is R^-1 (ny x ny). Converged when the relative change of H_k
// (values and each derivative component) falls below `tolerance`; at most
// `max_iterations` doublings.
template <typename T>
RiccatiStatus SolveFilterRiccati(const DynamicMatrix<T>& Phi,
                                 const DynamicMatrix<T>& C,
                                 const DynamicMatrix<T>& R_inverse,
                                 const DynamicMatrix<T>& Q,
                                 DynamicMatrix<T>* P,
                                 double tolerance = 1e-13,
                                 int max_iterations = 64) {
  const Eigen::Index n = Phi.rows();
  RiccatiStatus status;
  DynamicMatrix<T> A = Phi.transpose();
  DynamicMatrix<T> G = C.transpose().lazyProduct(R_inverse.lazyProduct(C));
  DynamicMatrix<T> H = Q;
  const DynamicMatrix<T> I = DynamicMatrix<T>::Identity(n, n);
  for (int k = 0; k < max_iterations; ++k) {
    status.iterations = k + 1;
    // W = I + G H; W^-1 [A | G] from one factorization, and H W^-1 =
    // (W^-T H)^T (H symmetric) from the transposed one.
    const DynamicMatrix<T> W = I + G.lazyProduct(H);
    DynamicMatrix<T> right(n, 2 * n);
    right << A, G;
    if (!Solve(W, &right)) return status;
    DynamicMatrix<T> HW = H;
    if (!Solve(DynamicMatrix<T>(W.transpose()), &HW)) return status;
    HW.transposeInPlace();  // H W^-1
    const DynamicMatrix<T> WA = right.leftCols(n), WG = right.rightCols(n);
    DynamicMatrix<T> H_next = H + A.transpose().lazyProduct(HW.lazyProduct(A));
    const DynamicMatrix<T> G_next =
        G + A.lazyProduct(WG.lazyProduct(DynamicMatrix<T>(A.transpose())));
    const DynamicMatrix<T> A_next = A.lazyProduct(WA);
    // Symmetric by construction; symmetrized against rounding.
    H_next = (H_next + H_next.transpose()).eval() * T(0.5);
    double change_value = 0, change_derivative = 0, size_value = 0,
           size_derivative = 0;
    for (Eigen::Index i = 0; i < n * n; ++i) {
      Magnitudes(H_next(i) - H(i), &change_value, &change_derivative);
      Magnitudes(H_next(i), &size_value, &size_derivative);
    }
    H = std::move(H_next);
    G = (G_next + G_next.transpose()).eval() * T(0.5);
    A = A_next;
    if (!std::isfinite(size_value) || !std::isfinite(size_derivative))
      return status;
    if (change_value <= tolerance * size_value &&
        change_derivative <= tolerance * 1e2 * size_derivative) {
      status.converged = true;
      break;
    }
  }
  *P = H;
  if (status.converged) {
    // R from its inverse (diagonal in the filter-error method; general here).
    DynamicMatrix<T> R =
        DynamicMatrix<T>::Identity(R_inverse.rows(), R_inverse.cols());
    if (Solve(R_inverse, &R)) {
      DynamicMatrix<T> refined = H;
      const int steps = RefineRiccati(Phi, C, R, Q, &refined);
      if (steps > 0) {
        *P = std::move(refined);
        status.newton_steps = steps;
      }
    }
  }
  return status;
}

}  // namespace flightid::internal
