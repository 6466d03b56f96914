#include "flightid/identify/equation_error.h"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <Eigen/QR>
#include <chrono>
#include <cmath>
#include <cstdio>

#include "flightid/core/error.h"
#include "flightid/identify/information.h"
#include "flightid/identify/internal/state_regressors.h"
#include "flightid/identify/output_error.h"

namespace flightid {

EquationRegression BuildEquationRegression(const Experiment& e,
                                           const ParameterSet& parameters) {
  const CompiledModel& model = *e.model;
  const ModelDefinition& def = model.definition();
  const int n = model.num_states();
  FLIGHTID_CHECK(parameters.num_model() == model.num_parameters());
  const std::vector<double> values = parameters.ModelValues();
  std::vector<int> free;
  for (int i = 0; i < model.num_parameters(); ++i) {
    if (parameters[i].free) free.push_back(i);
  }
  const int k = static_cast<int>(free.size());
  if (k == 0)
    throw InputError(e.spec.path, 0, 0,
                     "nothing to estimate: every parameter is fixed");
  for (const Segment& s : e.segments) {
    for (int i = 0; i < n; ++i) {
      if (s.measured_states.rows() == 0 ||
          !std::isfinite(s.measured_states(0, i))) {
        throw InputError(e.spec.path, 0, 0,
                         "equation error needs every state measured: state '" +
                             def.states[static_cast<size_t>(i)].name +
                             "' of segment " + s.name +
                             " has no channel (map it under channels:)");
      }
    }
  }
  // Rows: every state equation at every interior sample (two samples are lost
  // at each end).
  Eigen::Index rows = 0;
  for (const Segment& s : e.segments) {
    if (s.samples() < 5)
      throw InputError(
          e.spec.path, 0, 0,
          "segment " + s.name +
              " is too short for numerical differentiation (5 samples)");
    rows += s.samples() - 4;
  }
  EquationRegression out;
  out.rows = rows;
  out.states = n;
  out.free = free;
  out.Phi.resize(out.rows * n, k);
  out.Y.resize(out.rows * n);
  out.Xdot.resize(out.rows * n);
  // One set of regressor buffers for every sample (the tape's workspace is
  // initialized once).
  const internal::StateRegressors regressors(model, free, values);
  Eigen::MatrixXd phi;
  Eigen::VectorXd c, x(n), u, xdot(n);
  Eigen::Index r = 0;
  for (const Segment& s : e.segments) {
    for (int t = 2; t + 2 < s.samples(); ++t, ++r) {
      x = s.measured_states.row(t).transpose();
      u = s.inputs.row(t).transpose();
      xdot = (-2 * s.measured_states.row(t - 2) - s.measured_states.row(t - 1) +
              s.measured_states.row(t + 1) + 2 * s.measured_states.row(t + 2))
                 .transpose() /
             (10 * s.dt);
      if (!regressors.EvaluateLinear(x.data(), u.data(), &phi, &c)) {
        throw InputError(def.file, 0, 0,
                         "equation error needs state equations linear in the "
                         "free parameters; " +
                             def.name + " is not (use method: output_error)");
      }
      out.Phi.middleRows(r * n, n) = phi;
      out.Y.segment(r * n, n) = xdot - c;
      out.Xdot.segment(r * n, n) = xdot;
    }
  }
  return out;
}

FitSummary EstimateEquationError(const Experiment& e) {
  return EstimateEquationError(e, e.parameters);
}

FitSummary EstimateEquationError(const Experiment& e,
                                 const ParameterSet& parameters) {
  const auto started = std::chrono::steady_clock::now();
  const CompiledModel& model = *e.model;
  const ModelDefinition& def = model.definition();
  const int n = model.num_states();
  const EquationRegression regression = BuildEquationRegression(e, parameters);
  const Eigen::MatrixXd& Phi = regression.Phi;
  const Eigen::VectorXd& Y = regression.Y;
  const Eigen::Index rows = regression.rows;
  const std::vector<int>& free = regression.free;
  const int k = static_cast<int>(free.size());
  // Two passes: unweighted, then weighted by each equation's residual variance.
  Eigen::VectorXd weight = Eigen::VectorXd::Ones(n), theta, variance(n);
  // Row r of the stacked equations is state r % n's: its weight, repeated.
  auto row_weights = [&] { return weight.replicate(rows, 1); };
  for (int pass = 0; pass < 2; ++pass) {
    const Eigen::VectorXd w = row_weights();
    const Eigen::MatrixXd A = w.asDiagonal() * Phi;
    const Eigen::VectorXd b = w.cwiseProduct(Y);
    theta = A.colPivHouseholderQr().solve(b);
    const Eigen::VectorXd v = Y - Phi * theta;
    for (int i = 0; i < n; ++i) {
      double s2 = 0;
      for (Eigen::Index r = 0; r < rows; ++r) s2 += v[r * n + i] * v[r * n + i];
      variance[i] = std::max(s2 / static_cast<double>(rows), 1e-300);
      weight[i] = 1.0 / std::sqrt(variance[i]);
    }
  }
  const Eigen::MatrixXd A = row_weights().asDiagonal() * Phi;
  const Eigen::MatrixXd F = A.transpose() * A;
  FitSummary s;
  s.method = FitMethod::kEquationError;
  s.termination = FitTermination::kConverged;
  s.message =
      "linear least squares (weighted by each state equation's residual "
      "variance)";
  const InformationAnalysis information = AnalyzeInformation(F);
  const std::vector<bool>& unidentifiable = information.unidentifiable;
  s.covariance = information.covariance;
  for (int i = 0; i < model.num_parameters(); ++i) {
    EstimatedParameter est = EstimatedParameter::Declared(parameters[i]);
    est.standard_error = 0.0;  // the free ones are set below
    est.corrected_standard_error =
        std::nan("");  // no colored-residual correction here
    s.estimates.push_back(est);
  }
  for (int j = 0; j < k; ++j) {
    EstimatedParameter& est =
        s.estimates[static_cast<size_t>(free[static_cast<size_t>(j)])];
    est.value = theta[j];
    est.identifiable = !unidentifiable[static_cast<size_t>(j)];
    est.standard_error =
        est.identifiable ? std::sqrt(s.covariance(j, j)) : std::nan("");
    s.free_indices.push_back(free[static_cast<size_t>(j)]);
    if (!est.identifiable) {
      s.warnings.push_back(est.name +
                           " is not identifiable from these data by equation "
                           "error (collinear regressors)");
    }
  }
  for (const auto& st : def.states) {
    s.output_names.push_back(st.name + "_dot");
    s.output_units.push_back(
        st.unit.dimension.SiUnit() == "-" ? "1/s" : st.DisplayUnit() + "/s");
  }
  s.noise_variance = variance;
  s.wall_time_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - started)
          .count();
  return s;
}

}  // namespace flightid
