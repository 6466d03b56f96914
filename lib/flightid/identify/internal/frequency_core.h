// clang-format off
// Internal to the identify layer: the stages the frequency-domain estimators
// share (flightid/identify/frequency_estimators.h, batch, and
// flightid/identify/recursive_frequency_estimator.h, sample by sample):
//
//   AffineBlockInParameters  the local affine model [c A B; e C D] at an
//                            operating point as an affine function of the free
//                            parameters, checked
//   RegressorLayout          which regressor signals phi_ij(t) the state
//                            equations have, as transform channels
//   TransformedEquations     the rows Z_i = X_i theta of each state equation
//                            from the channels' transforms
//   SolveFrequencyEquations  the stacked complex least squares, each equation
//                            weighted by its residual variance (two passes)
// clang-format on
#pragma once

#include <Eigen/Core>
#include <string>
#include <utility>
#include <vector>

#include "flightid/identify/experiment.h"
#include "flightid/identify/internal/state_regressors.h"
#include "flightid/models/compiled_model.h"

namespace flightid::internal {

// The states of each segment of `experiment` (samples x states) for equation
// error: measured, or reconstructed from fitted outputs whose equations are
// affine in the states, do not depend on the free parameters and determine the
// unmeasured states (least squares at every sample); *log says which. Throws
// InputError otherwise.
std::vector<Eigen::MatrixXd> StatesForEquationError(
    const Experiment& experiment,
    const std::vector<double>& values,
    const std::vector<int>& free,
    std::string* log);

// clang-format off
// The local affine form of the model at (x0, u0) for the parameter values v:
//   x' = c + A x + B u,   y = e + C x + D u,
//   c = f(x0, u0) - A x0 - B u0,   e = h(x0, u0) - C x0 - D u0,
// A, B, C, D by autodiff (flightid/models/linearize.h); the rows are the n
// state equations, then the model outputs `outputs`; the columns [1 | x | u]:
//   K(v) = [c A B; e C D]   ((n + outputs) x (1 + n + m)).
// clang-format on
Eigen::MatrixXd AffineBlock(const CompiledModel& model,
                            const std::vector<double>& values,
                            const std::vector<double>& x0,
                            const std::vector<double>& u0,
                            const std::vector<int>& outputs);

// K as an affine function of the free parameters:
//   K(theta) = base + sum_j slopes[j] (theta_j - values[free[j]]),
// slopes[j] = (K(v + h_j e_j) - K(v)) / h_j, h_j = max(|v_j|, 1e-3), exact for
// an affine K to rounding.
struct AffineInParameters {
  std::vector<int> free;
  std::vector<double> values;
  Eigen::MatrixXd base;
  std::vector<Eigen::MatrixXd> slopes;
};

// Throws InputError (naming the model file and `method`) when K is not affine
// in the free parameters: K at the point theta_j + (0.37 + 0.1 j) max(|v_j|,
// 1e-3) must equal the prediction within 1e-8 of its size. Throws
// NumericalError when K is not finite there.
AffineInParameters AffineBlockInParameters(const CompiledModel& model,
                                           const std::vector<double>& values,
                                           const std::vector<int>& free,
                                           const std::vector<double>& x0,
                                           const std::vector<double>& u0,
                                           const std::vector<int>& outputs,
                                           const std::string& method);

// The regressor signals of equation error as transform channels, found at
// probe points (a sample and two points moved from it):
//   channels [x_1..x_n | c_1..c_n | phi_ij of the structural entries],
// where c_i already holds sum_j phi_ij theta_j of the free parameters that are
// not estimated (zero frequency, or in no state equation) at their start
// values.
struct RegressorLayout {
  int num_states = 0;
  int num_free = 0;
  // Positions in the free list: estimated; with constant nonzero regressors
  // (zero frequency: biases); in no state equation.
  std::vector<int> estimated, zero_frequency, absent;
  // (state i, column in `estimated`) of each structurally nonzero regressor
  // of an estimated parameter, and its free position.
  std::vector<std::pair<int, int>> entries;
  std::vector<int> entry_free;
  // Start values of the free parameters (the ones not estimated are used).
  Eigen::VectorXd free_start;
  // The constant regressors of the zero-frequency parameters (states x
  // zero_frequency.size()).
  Eigen::MatrixXd zero_frequency_regressors;

  int channels() const {
    return 2 * num_states + static_cast<int>(entries.size());
  }
  // One sample's channels from the state x and Evaluate's phi and c; false
  // when an estimated parameter's regressor is nonzero off the structure.
  bool Fill(const double* x,
            const Eigen::MatrixXd& phi,
            const Eigen::VectorXd& constant,
            double* channels) const;
};

RegressorLayout AnalyzeRegressors(const StateRegressors& regressors,
                                  const Eigen::VectorXd& x,
                                  const Eigen::VectorXd& u,
                                  const Eigen::VectorXd& free_start);

// State equation i of one maneuver, rows = frequencies, scaled by
// 1/sqrt(dt T): Z = X theta_estimated + v.
struct EquationRows {
  int equation = 0;
  Eigen::MatrixXcd X;
  Eigen::VectorXcd Z;
};

// From the transforms of the channels (frequency x channel), the states at
// t = 0 and at t = T (the last sample), and the row scale:
//   Z_i = scale (j w X_i + x_i(T) e^{-jwT} - x_i(0) - C_i),
//   X_i = scale [Phi_ij] over the estimated parameters.
// Equations without estimated regressors are left out.
std::vector<EquationRows> TransformedEquations(const RegressorLayout& layout,
                                               const Eigen::MatrixXcd& T,
                                               const Eigen::VectorXd& w,
                                               const Eigen::VectorXd& x_first,
                                               const Eigen::VectorXd& x_last,
                                               double duration_s,
                                               double scale);

struct FrequencyEquationSolution {
  Eigen::VectorXd theta;
  Eigen::MatrixXd covariance;  // Cramer-Rao, of the weighted regression
  std::vector<bool> unidentifiable;
  // Per state equation: the residual variance of the real and imaginary parts
  // (scaled transforms: about the variance per sample of the equation's
  // error), NaN for equations left out; and 1 - |v|^2 / |Z|^2.
  Eigen::VectorXd equation_variance, equation_r_squared;
  double condition_number = 0.0;
  int frequencies = 0;  // rows of all equations
  bool usable = false;
  std::string message;
};

// Throws InputError when there are fewer real equations than parameters.
FrequencyEquationSolution SolveFrequencyEquations(
    const std::vector<EquationRows>& rows, int num_states, int num_estimated);

// clang-format off
// The zero-frequency parameters theta_z (constant regressors phi_iz) from the
// w = 0 row of every state equation and maneuver, the integral of the state
// equation over the record,
//   x_i(T) - x_i(0) - integral (c_i + sum_e phi_ie theta_e) dt = T sum_z phi_iz theta_z + v_i,
// with the estimated theta_e at their estimates: least squares weighted by
// each equation's residual variance, which at w = 0 is all in the real part
// (2 s_i^2 of the scaled transforms). With theta_z = G (b - U theta_e), G the
// least-squares solver of the weighted rows, the covariance propagates that of
// theta_e:
//   Cov_zz = G G^T + G U Cov_e U^T G^T,   Cov_ze = -G U Cov_e.
// Rows are added per maneuver.
// clang-format on
class ZeroFrequencyRows {
 public:
  explicit ZeroFrequencyRows(const RegressorLayout& layout) : layout_(layout) {}
  // T0: the channels' transforms at w = 0 (1 x channels) of one maneuver.
  void Add(const Eigen::MatrixXcd& T0,
           const Eigen::VectorXd& x_first,
           const Eigen::VectorXd& x_last,
           double duration_s,
           double scale);
  // Estimates, covariance and cross-covariance with the estimated
  // parameters (zero-frequency x estimated); false when there are fewer rows
  // than parameters or they are collinear.
  bool Solve(const FrequencyEquationSolution& solution,
             Eigen::VectorXd* theta,
             Eigen::MatrixXd* covariance,
             Eigen::MatrixXd* cross_covariance) const;

 private:
  const RegressorLayout& layout_;
  struct Row {
    int equation;
    Eigen::VectorXd x;     // regressors of the zero-frequency parameters
    double z;              // before the estimated terms
    Eigen::VectorXd used;  // the estimated parameters' regressors
  };
  std::vector<Row> rows_;
};

}  // namespace flightid::internal
