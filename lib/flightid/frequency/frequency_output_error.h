// clang-format off
// Output error in the frequency domain (Klein & Morelli, "Aircraft System
// Identification", AIAA 2006, ch. 7, frequency-domain output error; the
// relaxation of the noise covariance as in time-domain output error, Maine &
// Iliff, NASA RP-1168, 1986).
//
// With U(w), Z(w) the finite Fourier transforms of the measured inputs and
// outputs (flightid/frequency/fourier_transform.h) and G(jw; theta) the
// transfer-function matrix of a parameterized linear model
// (flightid/frequency/transfer_function.h), the residual at frequency w_m is
//   v(w_m) = Z(w_m) - G(j w_m; theta) U(w_m)            (one complex value per output).
// For white measurement noise the v_i(w_m) are circular complex Gaussian,
// independent over outputs and (at frequencies spaced by 2 pi / T or more)
// over frequency, E|v_i|^2 = R_i (R_i = dt T r_i for noise variance r_i per
// sample and the Euler rule). The negative log-likelihood is, up to constants,
//   J(theta, R) = sum_m sum_i |v_i(w_m)|^2 / R_i + M sum_i ln R_i,
// minimized by relaxation: theta by Ceres (Levenberg-Marquardt) for fixed R,
// then
//   R_i = (1/M) sum_m |v_i(w_m)|^2,
// until every R_i changes by less than `relaxation_tolerance` (relative).
// Ceres sees 2 real residuals per output and frequency, Re v_i and Im v_i
// times sqrt(2 / R_i) (unit variance), so its cost 1/2 sum r^2 is the first
// sum of J and its Gauss-Newton matrix the Fisher information:
//   F = sum_m sum_i (2 / R_i) Re(dv_i/dtheta^H dv_i/dtheta),   Cov(theta) = F^-1
// (the Cramer-Rao bounds sqrt(diag F^-1)). The input transforms are taken as
// exact (noise on the inputs biases output error, here as in the time domain).
//
// The model relation Y = G U holds for the finite transforms only up to the
// initial- and final-condition terms C (jwI - A)^-1 (x(0) - x(T) e^{-jwT}): the
// record should start and end at trim.
// clang-format on
#pragma once

#include <ceres/ceres.h>

#include <Eigen/Core>
#include <memory>
#include <string>
#include <vector>

#include "flightid/frequency/transfer_function.h"

namespace flightid {

// The unweighted residuals of one frequency: [Re v_1, Im v_1, Re v_2, ...]
// over the outputs, v = Z - G(jw; theta) U, for the parameter block theta.
class FrequencyResponseResidual {
 public:
  FrequencyResponseResidual(
      std::shared_ptr<const ParameterizedStateSpace> model,
      double frequency_rad_per_s,
      Eigen::VectorXcd input_transform,
      Eigen::VectorXcd output_transform);

  template <typename T>
  bool operator()(T const* const* parameters, T* residuals) const {
    using Matrix = Eigen::Matrix<T, Eigen::Dynamic, Eigen::Dynamic>;
    Matrix A, B, C, D, Gr, Gi;
    model_->Matrices<T>(parameters[0], &A, &B, &C, &D);
    if (!TransferFunctionAt<T>(A, B, C, D, frequency_rad_per_s_, &Gr, &Gi))
      return false;
    for (Eigen::Index i = 0; i < Gr.rows(); ++i) {
      T re(output_(i).real()), im(output_(i).imag());
      for (Eigen::Index j = 0; j < Gr.cols(); ++j) {
        // (Gr + j Gi)(Ur + j Ui) = (Gr Ur - Gi Ui) + j (Gr Ui + Gi Ur).
        const double ur = input_(j).real(), ui = input_(j).imag();
        re -= Gr(i, j) * ur - Gi(i, j) * ui;
        im -= Gr(i, j) * ui + Gi(i, j) * ur;
      }
      residuals[2 * i] = re;
      residuals[2 * i + 1] = im;
    }
    return true;
  }

  // A DynamicAutoDiffCostFunction with one parameter block of
  // model->num_parameters() values and 2 num_outputs residuals. The model is
  // shared, not copied.
  static ceres::CostFunction* Create(
      std::shared_ptr<const ParameterizedStateSpace> model,
      double frequency_rad_per_s,
      const Eigen::VectorXcd& input_transform,
      const Eigen::VectorXcd& output_transform);

 private:
  const std::shared_ptr<const ParameterizedStateSpace> model_;
  const double frequency_rad_per_s_;
  const Eigen::VectorXcd input_;
  const Eigen::VectorXcd output_;
};

// Residual i times weights[i], with its Jacobian rows (the measurement-noise
// weighting as a wrapper around any cost function, like COLMAP's
// covariance-weighted cost functor). Owns `inner`.
class ResidualWeightedCostFunction : public ceres::CostFunction {
 public:
  ResidualWeightedCostFunction(std::unique_ptr<ceres::CostFunction> inner,
                               Eigen::VectorXd weights);
  bool Evaluate(double const* const* parameters,
                double* residuals,
                double** jacobians) const override;

 private:
  const std::unique_ptr<ceres::CostFunction> inner_;
  const Eigen::VectorXd weights_;
};

struct FrequencyOutputErrorOptions {
  // Defaults set by the constructor: Levenberg-Marquardt, DENSE_QR, at most
  // 100 iterations, no console output.
  ceres::Solver::Options solver;
  // Noise updates (R relaxations); each is one Ceres solve.
  int max_relaxations = 20;
  // Converged when every R_i changes by less than this fraction.
  double relaxation_tolerance = 1e-4;
  // false: R is noise_spectral_variance, fixed.
  bool estimate_noise = true;
  // E|v_i|^2 per output, (output unit x s)^2; used when !estimate_noise.
  Eigen::VectorXd noise_spectral_variance;

  FrequencyOutputErrorOptions();
  bool IsValid(std::string* why) const;
};

enum class FrequencyOutputErrorTermination {
  kConverged,       // R settled within the tolerance
  kMaxRelaxations,  // still changing after max_relaxations
  kSolverFailure,   // Ceres failed, or the model is singular at a frequency
};
std::string ToString(FrequencyOutputErrorTermination termination);

struct FrequencyOutputErrorSummary {
  std::vector<std::string> parameter_names;
  Eigen::VectorXd estimates;
  Eigen::MatrixXd covariance;       // F^-1 at the estimates, with the final R
  Eigen::VectorXd standard_errors;  // Cramer-Rao bounds
  Eigen::VectorXd noise_spectral_variance;  // R_i, (output unit x s)^2
  Eigen::MatrixXcd residuals;               // frequency x output, Z - G U
  FrequencyOutputErrorTermination termination =
      FrequencyOutputErrorTermination::kSolverFailure;
  std::string message;
  int relaxations = 0;
  int solver_iterations = 0;
  double cost = 0.0;  // sum_m sum_i |v_i|^2 / R_i at the end

  bool IsSolutionUsable() const;
  std::string BriefReport() const;
  std::string FullReport() const;
};

// frequencies: M values; input_transforms: M x inputs; output_transforms:
// M x outputs (the model's). Throws InputError for invalid options or model,
// or sizes that do not agree.
FrequencyOutputErrorSummary EstimateFrequencyOutputError(
    const ParameterizedStateSpace& model,
    const Eigen::VectorXd& start,
    const Eigen::VectorXd& frequencies_rad_per_s,
    const Eigen::MatrixXcd& input_transforms,
    const Eigen::MatrixXcd& output_transforms,
    const FrequencyOutputErrorOptions& options = FrequencyOutputErrorOptions());

}  // namespace flightid
