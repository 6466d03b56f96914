#include "flightid/frequency/frequency_regression.h"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <cmath>
#include <complex>
#include <sstream>

#include "flightid/core/error.h"

namespace flightid {

bool FrequencyRegressionOptions::IsValid(std::string* why) const {
  if (!(max_condition_number > 1.0)) {
    if (why) *why = "frequency regression: max_condition_number must be > 1";
    return false;
  }
  return true;
}

std::string FrequencyRegressionSummary::BriefReport() const {
  std::ostringstream s;
  s << "frequency-domain regression: " << num_parameters << " parameters, "
    << num_frequencies << " frequencies, R^2 "
    << FormatNumber("%.4f", coefficient_of_determination) << ", condition "
    << FormatNumber("%.3g", condition_number)
    << (usable ? "" : " (not usable: " + message + ")");
  return s.str();
}

std::string FrequencyRegressionSummary::FullReport() const {
  std::ostringstream s;
  s << BriefReport() << "\n";
  for (int i = 0; i < num_parameters; ++i) {
    const std::string name = i < static_cast<int>(regressor_names.size())
                                 ? regressor_names[static_cast<size_t>(i)]
                                 : "theta_" + std::to_string(i);
    s << "  " << name << " = " << FormatNumber("%.6g", estimates[i]) << " +- "
      << FormatNumber("%.3g", standard_errors[i]) << "\n";
  }
  s << "  residual variance (per real component) "
    << FormatNumber("%.4g", residual_variance) << "\n";
  return s.str();
}

FrequencyRegressionSummary SolveFrequencyRegression(
    const Eigen::MatrixXcd& X,
    const Eigen::VectorXcd& Z,
    const FrequencyRegressionOptions& options,
    const std::vector<std::string>& names) {
  std::string why;
  if (!options.IsValid(&why)) throw InputError(why);
  const Eigen::Index M = X.rows(), p = X.cols();
  if (Z.size() != M)
    throw InputError("frequency regression: " + std::to_string(M) +
                     " rows of regressors but " + std::to_string(Z.size()) +
                     " of the dependent variable");
  if (2 * M <= p)
    throw InputError("frequency regression: " + std::to_string(M) +
                     " frequencies give " + std::to_string(2 * M) +
                     " real equations for " + std::to_string(p) +
                     " parameters");
  if (!X.allFinite() || !Z.allFinite())
    throw InputError("frequency regression: the transforms are not finite");
  FrequencyRegressionSummary out;
  out.regressor_names = names;
  out.num_frequencies = static_cast<int>(M);
  out.num_parameters = static_cast<int>(p);
  const Eigen::MatrixXd normal = (X.adjoint() * X).real();
  const Eigen::VectorXd rhs = (X.adjoint() * Z).real();
  // Scaled to unit diagonal, so the condition number does not depend on units.
  const Eigen::VectorXd scale =
      normal.diagonal().cwiseMax(1e-300).cwiseSqrt().cwiseInverse();
  const Eigen::MatrixXd scaled =
      scale.asDiagonal() * normal * scale.asDiagonal();
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(scaled);
  const double lmin = eig.eigenvalues().minCoeff(),
               lmax = eig.eigenvalues().maxCoeff();
  out.condition_number = lmin > 0 ? lmax / lmin : INFINITY;
  out.estimates = Eigen::VectorXd::Zero(p);
  out.covariance = Eigen::MatrixXd::Constant(p, p, NAN);
  out.standard_errors = Eigen::VectorXd::Constant(p, NAN);
  if (!(out.condition_number <= options.max_condition_number)) {
    out.message = "the regressors are (nearly) collinear: condition number " +
                  FormatNumber("%.3g", out.condition_number);
    out.residuals = Z;
    return out;
  }
  const Eigen::LDLT<Eigen::MatrixXd> ldlt(scaled);
  out.estimates = scale.asDiagonal() * ldlt.solve(scale.asDiagonal() * rhs);
  out.residuals = Z - X * out.estimates;
  const double rss = out.residuals.squaredNorm();
  out.residual_variance = rss / static_cast<double>(2 * M - p);
  const Eigen::MatrixXd inverse = scale.asDiagonal() *
                                  ldlt.solve(Eigen::MatrixXd::Identity(p, p)) *
                                  scale.asDiagonal();
  out.covariance = out.residual_variance * inverse;
  out.standard_errors = out.covariance.diagonal().cwiseSqrt();
  const double total = Z.squaredNorm();
  out.coefficient_of_determination = total > 0 ? 1.0 - rss / total : 0.0;
  out.usable = true;
  return out;
}

Eigen::MatrixXcd StateDerivativeTransforms(const Eigen::MatrixXcd& X,
                                           const Eigen::VectorXd& w,
                                           const Eigen::VectorXd& first,
                                           const Eigen::VectorXd& last,
                                           double last_time_s,
                                           bool end_terms) {
  const std::complex<double> j(0.0, 1.0);
  Eigen::MatrixXcd Z(X.rows(), X.cols());
  for (Eigen::Index m = 0; m < X.rows(); ++m) {
    const std::complex<double> end = std::polar(1.0, -w[m] * last_time_s);
    for (Eigen::Index i = 0; i < X.cols(); ++i) {
      Z(m, i) = j * w[m] * X(m, i);
      if (end_terms) Z(m, i) += last[i] * end - first[i];
    }
  }
  return Z;
}

bool StateEquationRegressionOptions::IsValid(std::string* why) const {
  return transform.IsValid(why) && regression.IsValid(why);
}

StateEquationEstimate EstimateStateEquations(
    const Eigen::MatrixXd& states,
    const Eigen::MatrixXd& inputs,
    double dt,
    const Eigen::VectorXd& w,
    const StateEquationRegressionOptions& options) {
  std::string why;
  if (!options.IsValid(&why)) throw InputError(why);
  if (states.rows() != inputs.rows())
    throw InputError("state equations: " + std::to_string(states.rows()) +
                     " samples of the states but " +
                     std::to_string(inputs.rows()) + " of the inputs");
  if (states.rows() < 2)
    throw InputError("state equations: at least 2 samples are needed");
  const Eigen::Index n = states.cols(), m = inputs.cols(), N = states.rows();
  Eigen::MatrixXd all(N, n + m);
  all << states, inputs;
  // The end terms are those of the signals transformed: detrended as they are.
  const Eigen::MatrixXd detrended = Detrended(all, options.transform.detrend);
  const Eigen::MatrixXcd T =
      FiniteFourierTransform(all, dt, w, options.transform);
  const Eigen::MatrixXcd Z = StateDerivativeTransforms(
      T.leftCols(n), w, detrended.row(0).head(n).transpose(),
      detrended.row(N - 1).head(n).transpose(), static_cast<double>(N - 1) * dt,
      options.end_terms);
  StateEquationEstimate out;
  out.A.resize(n, n), out.B.resize(n, m);
  out.A_standard_error.resize(n, n), out.B_standard_error.resize(n, m);
  for (Eigen::Index i = 0; i < n; ++i) {
    out.equations.push_back(
        SolveFrequencyRegression(T, Z.col(i), options.regression));
    const FrequencyRegressionSummary& e = out.equations.back();
    out.A.row(i) = e.estimates.head(n).transpose();
    out.B.row(i) = e.estimates.tail(m).transpose();
    out.A_standard_error.row(i) = e.standard_errors.head(n).transpose();
    out.B_standard_error.row(i) = e.standard_errors.tail(m).transpose();
  }
  return out;
}

}  // namespace flightid
