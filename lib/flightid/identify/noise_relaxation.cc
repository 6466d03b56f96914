// The relaxation loop of output error (Maine & Iliff, NASA RP-1168, 1986;
// Jategaonkar 2015, sec. 4.10): Gauss-Newton on theta for fixed R, then
// R = diag((1/N) sum v v^T) (or its robust, weighted form), until det R
// changes by less than the convergence tolerance.
#include <algorithm>
#include <cmath>
#include <limits>

#include "flightid/core/format.h"
#include "flightid/identify/internal/output_error_core.h"
#include "flightid/identify/internal/robust_loss.h"

namespace flightid::internal {

ceres::Solver::Options RelaxationPassOptions(
    const ceres::Solver::Options& solver, double carried_radius, bool loose) {
  ceres::Solver::Options pass = solver;
  // Start from Gauss-Newton steps, as the classic output-error programs do:
  // a tiny Levenberg-Marquardt damping, which a failed step increases (a
  // failed step costs one simulation without sensitivities). Ceres' default
  // radius (1e4) damps the directions of highly correlated parameters and
  // makes LM crawl along them, a factor 3 per step.
  // A later pass starts where the last one ended, and with its final
  // radius when that was smaller: a pass that had to damp its steps (an
  // active bound, which the projected steps of LM keep running into) would
  // otherwise spend its first iterations rejecting undamped ones again.
  pass.initial_trust_region_radius = std::min(
      std::max(solver.initial_trust_region_radius, 1e12), carried_radius);
  if (loose) {
    pass.function_tolerance = std::max(solver.function_tolerance, 1e-6);
    pass.parameter_tolerance = std::max(solver.parameter_tolerance, 1e-8);
  }
  return pass;
}

double CarriedRadius(const ceres::Solver::Summary& s, double carried) {
  return s.iterations.empty()
             ? carried
             : std::max(s.iterations.back().trust_region_radius, 1e-8);
}

RelaxationStep RelaxationStepOf(const ceres::Solver::Summary& s) {
  RelaxationStep step;
  step.solver_iterations = static_cast<int>(s.iterations.size());
  step.rejected_steps = s.num_unsuccessful_steps;
  step.cost = s.final_cost;
  return step;
}

PassVerdict JudgeRelaxationPass(double change,
                                bool loose,
                                bool last,
                                int relaxations,
                                double convergence,
                                const ceres::Solver::Summary& s,
                                const std::string& determinant,
                                FitTermination* termination,
                                std::string* message) {
  if (change < convergence && loose && !last) return PassVerdict::kConfirm;
  if (change < convergence) {
    const bool solved = s.termination_type == ceres::CONVERGENCE ||
                        s.termination_type == ceres::NO_CONVERGENCE;
    *termination =
        solved ? FitTermination::kConverged : FitTermination::kNoConvergence;
    *message = determinant + " changed by " + FormatNumber("%.2e", change) +
               " < " + FormatNumber("%.1e", convergence) +
               " (solver: " + s.message + ")";
    if (s.termination_type == ceres::NO_CONVERGENCE) {
      *termination = FitTermination::kNoConvergence;
      *message += "; the last solve hit its iteration limit";
    }
    return PassVerdict::kConverged;
  }
  if (last) {
    *termination = FitTermination::kNoConvergence;
    *message = "stopped after " + std::to_string(relaxations) +
               " relaxations; " + determinant + " still changing by " +
               FormatNumber("%.2e", change);
  }
  return PassVerdict::kNext;
}

RelaxationResult RelaxNoise(OutputErrorProblem* problem,
                            const OutputErrorOptions& options) {
  RelaxationResult result;
  const ceres::Solver::Options& solver = problem->solver_options();
  // The start's R is pooled (the robust weights are all 1 then).
  Eigen::VectorXd R = options.estimate_noise
                          ? PooledVariance(problem->Residuals())
                          : options.noise_variance;
  for (Eigen::Index j = 0; j < R.size(); ++j) {
    if (!(R[j] > 0)) R[j] = 1e-12;  // a perfect start fit: any positive weight
  }
  double det_r = R.prod();
  // While R still moves (the first pass, and any after a change of det(R)
  // over 1e-2) the solve for theta need not be tight: its optimum moves with
  // R. Those passes stop at a relative cost change of 1e-6; the passes that
  // decide convergence run at the solver's own tolerance.
  double last_change = 1.0;
  double carried_radius = std::numeric_limits<double>::infinity();
  for (int relax = 0; relax < options.max_relaxations; ++relax) {
    problem->SetNoiseVariance(R);
    const bool loose = options.estimate_noise && last_change > 1e-2;
    ceres::Solver::Summary s;
    problem->Solve(RelaxationPassOptions(solver, carried_radius, loose), &s);
    carried_radius = CarriedRadius(s, carried_radius);

    result.solver_iterations += static_cast<int>(s.iterations.size());
    result.relaxations = relax + 1;
    RelaxationStep step = RelaxationStepOf(s);
    if (s.termination_type == ceres::FAILURE || !s.IsSolutionUsable()) {
      result.termination = FitTermination::kFailure;
      result.message = "solver failed: " + s.message;
      result.history.push_back(step);
      break;
    }
    if (!options.estimate_noise) {
      step.det_r = det_r;
      result.history.push_back(step);
      result.termination = s.termination_type == ceres::CONVERGENCE
                               ? FitTermination::kConverged
                               : FitTermination::kNoConvergence;
      result.message = s.message;
      break;
    }
    const std::vector<Eigen::MatrixXd> raw = problem->Residuals();
    const Eigen::VectorXd R_new = problem->NoiseVariance(raw);
    if (problem->robust())
      result.downweighted_fraction = problem->Reweight(raw, R_new);
    const double det_new = R_new.prod();
    step.det_r = det_new;
    result.history.push_back(step);
    const double change = std::abs(det_new - det_r) / det_r;
    last_change = change;
    R = R_new;
    det_r = det_new;
    const PassVerdict verdict =
        JudgeRelaxationPass(change, loose, relax + 1 == options.max_relaxations,
                            options.max_relaxations, options.convergence, s,
                            "det(R)", &result.termination, &result.message);
    if (verdict == PassVerdict::kConfirm) {
      last_change = 0.0;  // converged on a loose pass: confirm with a tight one
      continue;
    }
    if (verdict == PassVerdict::kConverged) break;
  }
  result.noise_variance = R;
  problem->SetNoiseVariance(R);
  return result;
}

}  // namespace flightid::internal
