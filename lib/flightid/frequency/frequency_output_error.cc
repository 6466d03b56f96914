#include "flightid/frequency/frequency_output_error.h"

#include <Eigen/Cholesky>
#include <cmath>
#include <sstream>

#include "flightid/core/error.h"

namespace flightid {

FrequencyResponseResidual::FrequencyResponseResidual(
    std::shared_ptr<const ParameterizedStateSpace> model,
    double frequency_rad_per_s,
    Eigen::VectorXcd input_transform,
    Eigen::VectorXcd output_transform)
    : model_(std::move(model)),
      frequency_rad_per_s_(frequency_rad_per_s),
      input_(std::move(input_transform)),
      output_(std::move(output_transform)) {}

ceres::CostFunction* FrequencyResponseResidual::Create(
    std::shared_ptr<const ParameterizedStateSpace> model,
    double frequency_rad_per_s,
    const Eigen::VectorXcd& input_transform,
    const Eigen::VectorXcd& output_transform) {
  const int p = model->num_parameters();
  const int outputs = model->nominal.num_outputs();
  auto* cost =
      new ceres::DynamicAutoDiffCostFunction<FrequencyResponseResidual, 8>(
          new FrequencyResponseResidual(std::move(model), frequency_rad_per_s,
                                        input_transform, output_transform));
  cost->AddParameterBlock(p);
  cost->SetNumResiduals(2 * outputs);
  return cost;
}

ResidualWeightedCostFunction::ResidualWeightedCostFunction(
    std::unique_ptr<ceres::CostFunction> inner, Eigen::VectorXd weights)
    : inner_(std::move(inner)), weights_(std::move(weights)) {
  CHECK_EQ(weights_.size(), inner_->num_residuals());
  set_num_residuals(inner_->num_residuals());
  *mutable_parameter_block_sizes() = inner_->parameter_block_sizes();
}

bool ResidualWeightedCostFunction::Evaluate(double const* const* parameters,
                                            double* residuals,
                                            double** jacobians) const {
  if (!inner_->Evaluate(parameters, residuals, jacobians)) return false;
  const int n = num_residuals();
  for (int i = 0; i < n; ++i) residuals[i] *= weights_[i];
  if (jacobians) {
    const std::vector<int32_t>& sizes = parameter_block_sizes();
    for (size_t b = 0; b < sizes.size(); ++b) {
      if (!jacobians[b]) continue;
      for (int i = 0; i < n; ++i)
        for (int c = 0; c < sizes[b]; ++c)
          jacobians[b][i * sizes[b] + c] *= weights_[i];
    }
  }
  return true;
}

FrequencyOutputErrorOptions::FrequencyOutputErrorOptions() {
  solver.minimizer_type = ceres::TRUST_REGION;
  solver.trust_region_strategy_type = ceres::LEVENBERG_MARQUARDT;
  solver.linear_solver_type = ceres::DENSE_QR;
  solver.max_num_iterations = 100;
  solver.function_tolerance = 1e-10;
  solver.parameter_tolerance = 1e-10;
  solver.gradient_tolerance = 1e-12;
  solver.logging_type = ceres::SILENT;
  solver.minimizer_progress_to_stdout = false;
}

bool FrequencyOutputErrorOptions::IsValid(std::string* why) const {
  auto fail = [&](const std::string& m) {
    if (why) *why = "frequency output error: " + m;
    return false;
  };
  std::string inner;
  if (!solver.IsValid(&inner)) return fail(inner);
  if (max_relaxations < 1) return fail("max_relaxations must be >= 1");
  if (!(relaxation_tolerance > 0))
    return fail("relaxation_tolerance must be > 0");
  if (!estimate_noise && (noise_spectral_variance.size() == 0 ||
                          !(noise_spectral_variance.array() > 0).all()))
    return fail("noise_spectral_variance must be positive when not estimated");
  return true;
}

std::string ToString(FrequencyOutputErrorTermination t) {
  switch (t) {
    case FrequencyOutputErrorTermination::kConverged:
      return "converged";
    case FrequencyOutputErrorTermination::kMaxRelaxations:
      return "max_relaxations";
    case FrequencyOutputErrorTermination::kSolverFailure:
      return "solver_failure";
  }
  return "solver_failure";
}

bool FrequencyOutputErrorSummary::IsSolutionUsable() const {
  return termination != FrequencyOutputErrorTermination::kSolverFailure &&
         estimates.allFinite() && standard_errors.allFinite();
}

std::string FrequencyOutputErrorSummary::BriefReport() const {
  std::ostringstream s;
  s << "frequency-domain output error: " << ToString(termination) << " after "
    << relaxations << " relaxations, " << solver_iterations
    << " solver iterations, cost " << FormatNumber("%.6g", cost);
  if (!message.empty()) s << " (" << message << ")";
  return s.str();
}

std::string FrequencyOutputErrorSummary::FullReport() const {
  std::ostringstream s;
  s << BriefReport() << "\n";
  for (Eigen::Index i = 0; i < estimates.size(); ++i)
    s << "  " << parameter_names[static_cast<size_t>(i)] << " = "
      << FormatNumber("%.6g", estimates[i]) << " +- "
      << FormatNumber("%.3g", standard_errors[i]) << "\n";
  for (Eigen::Index i = 0; i < noise_spectral_variance.size(); ++i)
    s << "  R_" << i << " = "
      << FormatNumber("%.4g", noise_spectral_variance[i]) << "\n";
  return s.str();
}

namespace {

// v = Z - G U at every frequency (frequency x output); false when the model is
// singular at one of them.
bool Residuals(const std::vector<FrequencyResponseResidual>& functors,
               const Eigen::VectorXd& theta,
               int outputs,
               Eigen::MatrixXcd* v) {
  v->resize(static_cast<Eigen::Index>(functors.size()), outputs);
  std::vector<double> r(static_cast<size_t>(2 * outputs));
  const double* blocks[] = {theta.data()};
  for (size_t m = 0; m < functors.size(); ++m) {
    if (!functors[m](blocks, r.data())) return false;
    for (int i = 0; i < outputs; ++i)
      (*v)(static_cast<Eigen::Index>(m), i) = std::complex<double>(
          r[static_cast<size_t>(2 * i)], r[static_cast<size_t>(2 * i + 1)]);
  }
  return true;
}

Eigen::VectorXd SpectralVariance(const Eigen::MatrixXcd& v) {
  return v.cwiseAbs2().colwise().mean().transpose();
}

}  // namespace

FrequencyOutputErrorSummary EstimateFrequencyOutputError(
    const ParameterizedStateSpace& model,
    const Eigen::VectorXd& start,
    const Eigen::VectorXd& w,
    const Eigen::MatrixXcd& U,
    const Eigen::MatrixXcd& Z,
    const FrequencyOutputErrorOptions& options) {
  std::string why;
  if (!options.IsValid(&why)) throw InputError(why);
  if (!model.IsValid(&why)) throw InputError(why);
  const int p = model.num_parameters(), ny = model.nominal.num_outputs(),
            nu = model.nominal.num_inputs();
  const Eigen::Index M = w.size();
  if (start.size() != p)
    throw InputError("frequency output error: " + std::to_string(start.size()) +
                     " start values for " + std::to_string(p) + " parameters");
  if (U.rows() != M || Z.rows() != M || U.cols() != nu || Z.cols() != ny)
    throw InputError("frequency output error: the transforms must be " +
                     std::to_string(M) + " frequencies x " +
                     std::to_string(nu) + " inputs and x " +
                     std::to_string(ny) + " outputs");
  if (!options.estimate_noise && options.noise_spectral_variance.size() != ny)
    throw InputError("frequency output error: noise_spectral_variance needs " +
                     std::to_string(ny) + " values");
  if (2 * M * ny <= p)
    throw InputError("frequency output error: too few frequencies");
  auto shared = std::make_shared<const ParameterizedStateSpace>(model);
  std::vector<FrequencyResponseResidual> functors;
  functors.reserve(static_cast<size_t>(M));
  for (Eigen::Index m = 0; m < M; ++m)
    functors.emplace_back(shared, w[m], U.row(m).transpose(),
                          Z.row(m).transpose());

  FrequencyOutputErrorSummary out;
  out.parameter_names = model.parameter_names;
  out.estimates = start;
  Eigen::MatrixXcd v;
  if (!Residuals(functors, start, ny, &v)) {
    out.message = "the model is singular at a frequency at the start values";
    return out;
  }
  Eigen::VectorXd R = options.estimate_noise ? SpectralVariance(v)
                                             : options.noise_spectral_variance;
  R = R.cwiseMax(1e-300);
  auto weights_of = [&](const Eigen::VectorXd& r) {
    Eigen::VectorXd wts(2 * ny);
    for (int i = 0; i < ny; ++i)
      wts[2 * i] = wts[2 * i + 1] = std::sqrt(2.0 / r[i]);
    return wts;
  };
  auto build = [&](ceres::Problem* problem, double* theta,
                   const Eigen::VectorXd& r) {
    for (Eigen::Index m = 0; m < M; ++m) {
      problem->AddResidualBlock(new ResidualWeightedCostFunction(
                                    std::unique_ptr<ceres::CostFunction>(
                                        FrequencyResponseResidual::Create(
                                            shared, w[m], U.row(m).transpose(),
                                            Z.row(m).transpose())),
                                    weights_of(r)),
                                nullptr, theta);
    }
  };
  Eigen::VectorXd theta = start;
  out.termination = FrequencyOutputErrorTermination::kMaxRelaxations;
  for (int relax = 0; relax < options.max_relaxations; ++relax) {
    ceres::Problem problem;
    build(&problem, theta.data(), R);
    ceres::Solver::Summary s;
    ceres::Solve(options.solver, &problem, &s);
    out.relaxations = relax + 1;
    out.solver_iterations += static_cast<int>(s.iterations.size());
    if (!s.IsSolutionUsable() || !Residuals(functors, theta, ny, &v)) {
      out.termination = FrequencyOutputErrorTermination::kSolverFailure;
      out.message = s.message;
      break;
    }
    if (!options.estimate_noise) {
      out.termination = FrequencyOutputErrorTermination::kConverged;
      break;
    }
    const Eigen::VectorXd R_new = SpectralVariance(v).cwiseMax(1e-300);
    const double change =
        ((R_new - R).cwiseAbs().array() / R.array()).maxCoeff();
    R = R_new;
    if (change < options.relaxation_tolerance) {
      out.termination = FrequencyOutputErrorTermination::kConverged;
      break;
    }
  }
  out.estimates = theta;
  out.noise_spectral_variance = R;
  out.residuals = v;
  out.cost = 0;
  for (int i = 0; i < ny; ++i) out.cost += v.col(i).squaredNorm() / R[i];
  // The Fisher information J^T J of the weighted residuals at the estimates,
  // with the final R.
  ceres::Problem problem;
  build(&problem, theta.data(), R);
  ceres::CRSMatrix jacobian;
  double cost = 0;
  problem.Evaluate(ceres::Problem::EvaluateOptions(), &cost, nullptr, nullptr,
                   &jacobian);
  Eigen::MatrixXd J =
      Eigen::MatrixXd::Zero(jacobian.num_rows, jacobian.num_cols);
  for (int r = 0; r < jacobian.num_rows; ++r)
    for (int k = jacobian.rows[static_cast<size_t>(r)];
         k < jacobian.rows[static_cast<size_t>(r) + 1]; ++k)
      J(r, jacobian.cols[static_cast<size_t>(k)]) =
          jacobian.values[static_cast<size_t>(k)];
  const Eigen::MatrixXd F = J.transpose() * J;
  const Eigen::LDLT<Eigen::MatrixXd> ldlt(F);
  if (ldlt.info() != Eigen::Success || !(ldlt.vectorD().array() > 0).all()) {
    out.covariance = Eigen::MatrixXd::Constant(p, p, NAN);
    out.message = "the Fisher information is singular";
  } else {
    out.covariance = ldlt.solve(Eigen::MatrixXd::Identity(p, p));
  }
  out.standard_errors = out.covariance.diagonal().cwiseSqrt();
  return out;
}

}  // namespace flightid
