// Internal to the identify layer: the regressors of a model's state equations
// in its free parameters, by automatic differentiation of the compiled model
// (flightid/models/compiled_model.h), for the estimators that need the state
// equations linear in theta (time- and frequency-domain equation error):
//   x'_i = c_i(x, u) + sum_j phi_ij(x, u) theta_j,
//   phi_ij = d f_i / d theta_j,  c = f(x, u; theta_free = 0),
// with the fixed parameters at their values. The model may be nonlinear in x
// and u (the regressors are then nonlinear signals); linearity in theta is
// verified, not assumed: f at a second parameter point theta_p must equal
// c + phi theta_p (to 1e-8 relative), at every sample the estimators use.
#pragma once

#include <ceres/jet.h>

#include <Eigen/Core>
#include <vector>

#include "flightid/models/compiled_model.h"

namespace flightid::internal {

class StateRegressors {
 public:
  // `free`: model indices of the free parameters; `values`: every model
  // parameter (the free ones are set to 0 for the regressors).
  StateRegressors(const CompiledModel& model,
                  std::vector<int> free,
                  std::vector<double> values);

  int num_states() const { return n_; }
  int num_free() const { return static_cast<int>(free_.size()); }

  // phi (states x free) and c (states) at one sample. Evaluates the tape in
  // chunks of 8 Jet components; reuses its buffers (not thread-safe).
  void Evaluate(const double* x,
                const double* u,
                Eigen::MatrixXd* phi,
                Eigen::VectorXd* constant) const;

  // True when f(x, u; theta_p) = c + phi theta_p within 1e-8 (1 + |f|), theta_p
  // the free values moved by 0.37 + 0.1 j from `values` (the test of
  // flightid/identify/equation_error.h), for the phi and c of Evaluate at
  // this (x, u).
  bool IsLinearAt(const double* x,
                  const double* u,
                  const Eigen::MatrixXd& phi,
                  const Eigen::VectorXd& constant) const;

  // Evaluate, then IsLinearAt at every sample (a parameter may multiply a
  // signal that is zero at the first ones): false where the equations are
  // not linear in the free parameters at (x, u).
  bool EvaluateLinear(const double* x,
                      const double* u,
                      Eigen::MatrixXd* phi,
                      Eigen::VectorXd* constant) const {
    Evaluate(x, u, phi, constant);
    return IsLinearAt(x, u, *phi, *constant);
  }

 private:
  static constexpr int kJet = 8;
  using Jet = ceres::Jet<double, kJet>;

  const CompiledModel& model_;
  std::vector<int> free_;
  std::vector<double> values_;     // free ones set to 0
  std::vector<double> perturbed_;  // theta_p (every parameter)
  Eigen::VectorXd theta_p_;        // theta_p of the free ones
  int n_ = 0, m_ = 0;
  mutable std::vector<Jet> x_, u_, p_, xdot_, workspace_;
  mutable std::vector<double> xd_, ud_, fd_, workspace_d_;
};

}  // namespace flightid::internal
