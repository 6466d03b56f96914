#include "flightid/identify/relaxation_options.h"

namespace flightid {

RelaxationOptions::RelaxationOptions() {
  solver.minimizer_type = ceres::TRUST_REGION;
  solver.trust_region_strategy_type = ceres::LEVENBERG_MARQUARDT;
  // Gauss-Newton on the normal equations (the information matrix J^T W J), as
  // in the classic output-error programs (Maine & Iliff 1986; SIDPAC oe.m);
  // Ceres' Jacobi column scaling keeps them well conditioned.
  solver.linear_solver_type = ceres::DENSE_NORMAL_CHOLESKY;
  solver.max_num_iterations = 100;
  solver.function_tolerance = 1e-12;
  solver.gradient_tolerance = 1e-14;
  solver.parameter_tolerance = 1e-12;
  solver.num_threads = 1;
  solver.logging_type = ceres::SILENT;
}

void RelaxationOptions::SetFrom(const FitOptions& f, const Experiment& e) {
  solver.max_num_iterations = f.max_iterations;
  convergence = f.convergence;
  interpolation = f.interpolation;
  estimate_noise = f.estimate_noise;
  if (!f.estimate_noise)
    noise_variance = f.FixedNoiseVariances(e.FittedOutputNames(), e.spec.path);
}

bool RelaxationOptions::IsValid(std::string* why) const {
  auto fail = [why](const std::string& s) {
    if (why) *why = s;
    return false;
  };
  if (max_relaxations < 1) return fail("max_relaxations must be at least 1");
  if (!(convergence > 0 && convergence < 1))
    return fail("convergence must be in (0, 1)");
  if (!estimate_noise &&
      (noise_variance.size() == 0 || !(noise_variance.array() > 0).all())) {
    return fail(
        "a fixed noise covariance needs a positive variance for every fitted "
        "output");
  }
  std::string solver_why;
  if (!solver.IsValid(&solver_why))
    return fail("solver options: " + solver_why);
  return true;
}

}  // namespace flightid
