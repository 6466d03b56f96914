#include "flightid/identify/output_error.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <memory>
#include <sstream>

#include "flightid/core/error.h"
#include "flightid/identify/cost_functions/segment_cost.h"
#include "flightid/identify/information.h"
#include "flightid/identify/output_error_internal.h"
#include "flightid/identify/robust_loss.h"

namespace flightid {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// Residuals of every segment at the current values (unweighted), samples x
// outputs each.
std::vector<Eigen::MatrixXd> RawResiduals(
    const std::vector<std::unique_ptr<SegmentCost>>& costs,
    const std::vector<double>& theta,
    std::vector<std::vector<double>>& local) {
  std::vector<Eigen::MatrixXd> out;
  for (size_t s = 0; s < costs.size(); ++s) {
    out.push_back(costs[s]->Residuals(theta.data(), local[s].data()));
  }
  return out;
}

}  // namespace

OutputErrorOptions::OutputErrorOptions() {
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

bool OutputErrorOptions::Check(std::string* why) const {
  auto fail = [why](const std::string& s) {
    if (why) *why = s;
    return false;
  };
  if (max_relaxations < 1) return fail("max_relaxations must be at least 1");
  if (robust_loss != RobustLoss::kNone && !estimate_noise) {
    return fail(
        "a robust loss reweights between noise relaxations: it needs the noise "
        "covariance estimated (fit: noise: estimate)");
  }
  if (robust_scale < 0) return fail("robust_scale must be positive");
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

OutputErrorOptions OutputErrorOptionsFromExperiment(const Experiment& e) {
  OutputErrorOptions o;
  const io::FitSpec& f = e.spec.fit;
  o.solver.max_num_iterations = f.max_iterations;
  o.convergence = f.convergence;
  o.interpolation = f.interpolation == "zoh"
                        ? InputInterpolation::kZeroOrderHold
                        : InputInterpolation::kLinear;
  o.estimate_noise = f.estimate_noise;
  o.robust_loss =
      f.robust_loss == "huber"    ? OutputErrorOptions::RobustLoss::kHuber
      : f.robust_loss == "cauchy" ? OutputErrorOptions::RobustLoss::kCauchy
                                  : OutputErrorOptions::RobustLoss::kNone;
  o.robust_scale = f.robust_scale;
  if (!f.estimate_noise) {
    o.noise_variance.resize(static_cast<Eigen::Index>(e.fit_outputs.size()));
    for (size_t j = 0; j < e.fit_outputs.size(); ++j) {
      const std::string& name =
          e.model->definition()
              .outputs[static_cast<size_t>(e.fit_outputs[j])]
              .name;
      const auto it = f.noise_variance.find(name);
      if (it == f.noise_variance.end()) {
        throw InputError(
            e.spec.path, f.line, 0,
            "fit: noise: gives no variance for output '" + name + "'");
      }
      o.noise_variance[static_cast<Eigen::Index>(j)] = it->second;
    }
  }
  return o;
}

namespace internal {

OutputErrorSummary EstimateOutputErrorCore(const Experiment& e,
                                           const OutputErrorOptions& options,
                                           const Continuity& continuity,
                                           bool uncertainty) {
  const auto started = std::chrono::steady_clock::now();
  std::string why;
  if (!options.Check(&why)) throw InputError("output-error options: " + why);
  const CompiledModel& model = *e.model;
  const ModelDefinition& def = model.definition();
  if (e.segments.empty())
    throw InputError(e.spec.path, 0, 0, "no data segments to fit");
  const int ny = static_cast<int>(e.fit_outputs.size());

  // Unknowns: the free model parameters (shared), then per segment its free
  // initial states and output biases.
  SharedProblem shared;
  shared.model = &model;
  shared.outputs = e.fit_outputs;
  shared.interpolation = options.interpolation;
  shared.parameter_values.resize(static_cast<size_t>(model.num_parameters()));
  std::vector<double> theta;
  for (int i = 0; i < model.num_parameters(); ++i) {
    const auto& p = def.parameters[static_cast<size_t>(i)];
    shared.parameter_values[static_cast<size_t>(i)] = p.value;
    if (p.free) {
      shared.free_parameters.push_back(i);
      theta.push_back(p.value);
    }
  }
  const int k = static_cast<int>(theta.size());
  std::vector<std::vector<double>> local(e.segments.size());
  std::vector<std::unique_ptr<SegmentCost>> costs;
  auto weights =
      std::make_shared<std::vector<double>>(static_cast<size_t>(ny), 1.0);
  int local_total = 0;
  for (size_t s = 0; s < e.segments.size(); ++s) {
    const Segment& seg = e.segments[s];
    SegmentLayout layout;
    for (int i = 0; i < model.num_states(); ++i) {
      if (seg.initial_state_free[static_cast<size_t>(i)]) {
        layout.free_states.push_back(i);
        local[s].push_back(seg.initial_state[i]);
      }
    }
    for (int j : seg.bias_outputs) {
      layout.bias_outputs.push_back(j);
      local[s].push_back(0.0);
    }
    local_total += layout.size();
    costs.push_back(
        std::make_unique<SegmentCost>(&shared, &seg, layout, weights));
  }
  if (k + local_total == 0)
    throw InputError(e.spec.path, 0, 0,
                     "nothing to estimate: every parameter is fixed");
  const bool robust =
      options.robust_loss != OutputErrorOptions::RobustLoss::kNone;
  std::vector<std::shared_ptr<std::vector<double>>> root_weights;

  for (auto& cost : costs) {
    root_weights.push_back(std::make_shared<std::vector<double>>(
        static_cast<size_t>(cost->num_residuals()), 1.0));
    if (robust) cost->set_sample_weights(root_weights.back());
  }

  // The start values must give a finite simulation.
  for (size_t s = 0; s < costs.size(); ++s) {
    const int bad = costs[s]->FirstNonFiniteSample(
        theta.data(), local[s].data(), continuity.pairs.empty());
    if (bad >= 0) {
      throw internal::DivergedStart(
          def.file + ": segment " + e.segments[s].name + " (" +
          e.segments[s].file +
          "): the simulation with the start values diverges (non-finite state "
          "or output) at t = " +
          FormatNumber("%.4g", e.segments[s].time[static_cast<size_t>(bad)]) +
          " s; give start values closer to the aircraft (an equation-error fit "
          "gives them) or "
          "check the model's signs and divisions");
    }
  }

  ceres::Problem::Options problem_options;
  problem_options.cost_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  ceres::Problem problem(problem_options);
  std::vector<std::unique_ptr<ceres::CostFunction>> owned;
  auto ordering = std::make_shared<ceres::ParameterBlockOrdering>();
  // Each segment enters Ceres in square-root information form: p + 1
  // residuals instead of samples x outputs (segment_cost.h).
  std::vector<std::unique_ptr<CompressedSegmentCost>> compressed;
  for (size_t s = 0; s < costs.size(); ++s) {
    std::vector<double*> blocks;
    if (k > 0) blocks.push_back(theta.data());
    if (!local[s].empty()) {
      blocks.push_back(local[s].data());
      ordering->AddElementToGroup(local[s].data(), 0);
    }
    // A segment with no more samples than unknowns (the pieces of multiple
    // shooting) keeps its sums for the current output weights only: its
    // per-output sums, or its rows (which Ceres' sparse LM copies once more),
    // would be the largest part of the fit's memory.
    compressed.push_back(std::make_unique<CompressedSegmentCost>(
        costs[s].get(), e.segments[s].samples() <= costs[s]->num_unknowns()));
    problem.AddResidualBlock(compressed.back().get(), nullptr, blocks);
  }
  std::vector<std::unique_ptr<ceres::CostFunction>> continuity_costs;
  // The residual blocks other than the segments' (continuity, priors).
  std::vector<ceres::ResidualBlockId> other_blocks;
  for (const auto& [a, b] : continuity.pairs) {
    auto* cost = new ceres::DynamicAutoDiffCostFunction<ContinuityFunctor, 8>(
        new ContinuityFunctor(&shared, &e.segments[static_cast<size_t>(a)],
                              costs[static_cast<size_t>(a)]->layout(),
                              &e.segments[static_cast<size_t>(b)],
                              costs[static_cast<size_t>(b)]->layout(),
                              continuity.weights));
    std::vector<double*> blocks;
    if (k > 0) {
      cost->AddParameterBlock(k);
      blocks.push_back(theta.data());
    }
    cost->AddParameterBlock(
        static_cast<int>(local[static_cast<size_t>(a)].size()));
    cost->AddParameterBlock(
        static_cast<int>(local[static_cast<size_t>(b)].size()));
    blocks.push_back(local[static_cast<size_t>(a)].data());
    blocks.push_back(local[static_cast<size_t>(b)].data());
    cost->SetNumResiduals(static_cast<int>(continuity.weights.size()));
    continuity_costs.emplace_back(cost);
    other_blocks.push_back(problem.AddResidualBlock(cost, nullptr, blocks));
  }
  if (k > 0) {
    ordering->AddElementToGroup(theta.data(), 1);
    for (int i = 0; i < k; ++i) {
      const auto& p = def.parameters[static_cast<size_t>(
          shared.free_parameters[static_cast<size_t>(i)])];
      if (p.lower) problem.SetParameterLowerBound(theta.data(), i, *p.lower);
      if (p.upper) problem.SetParameterUpperBound(theta.data(), i, *p.upper);
      if (p.prior_value) {
        owned.push_back(
            std::make_unique<PriorCost>(k, i, *p.prior_value, *p.prior_sigma));
        other_blocks.push_back(problem.AddResidualBlock(owned.back().get(),
                                                        nullptr, theta.data()));
      }
    }
  }
  ceres::Solver::Options solver = options.solver;
  if (!continuity.pairs.empty()) {
    // Continuity couples the pieces' blocks: no independent set to eliminate
    // first.
    solver.linear_solver_type = ceres::SPARSE_NORMAL_CHOLESKY;
  } else if (local_total > 0) {
    solver.linear_solver_type =
        e.segments.size() > 20 ? ceres::SPARSE_SCHUR : ceres::DENSE_SCHUR;
    solver.linear_solver_ordering = ordering;
  }

  OutputErrorSummary summary;
  if (robust) {
    summary.robust_loss =
        options.robust_loss == OutputErrorOptions::RobustLoss::kHuber
            ? "huber"
            : "cauchy";
  }
  for (int j : e.fit_outputs) {
    summary.output_names.push_back(def.outputs[static_cast<size_t>(j)].name);
    summary.output_units.push_back(
        def.outputs[static_cast<size_t>(j)].DisplayUnit());
  }
  Eigen::VectorXd R =
      options.estimate_noise
          ? internal::PooledVariance(RawResiduals(costs, theta, local))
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
    for (int j = 0; j < ny; ++j)
      (*weights)[static_cast<size_t>(j)] = 1.0 / std::sqrt(R[j]);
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
    const bool loose = options.estimate_noise && last_change > 1e-2;
    if (loose) {
      pass.function_tolerance = std::max(solver.function_tolerance, 1e-6);
      pass.parameter_tolerance = std::max(solver.parameter_tolerance, 1e-8);
    }
    ceres::Solver::Summary s;
    ceres::Solve(pass, &problem, &s);
    if (!s.iterations.empty())
      carried_radius = std::max(s.iterations.back().trust_region_radius, 1e-8);

    summary.solver_iterations += static_cast<int>(s.iterations.size());
    summary.relaxations = relax + 1;
    RelaxationStep step;
    step.solver_iterations = static_cast<int>(s.iterations.size());
    step.rejected_steps = s.num_unsuccessful_steps;
    step.cost = s.final_cost;
    if (s.termination_type == ceres::FAILURE || !s.IsSolutionUsable()) {
      summary.termination = "solver failed: " + s.message;
      summary.history.push_back(step);
      break;
    }
    if (!options.estimate_noise) {
      step.det_r = det_r;
      summary.history.push_back(step);
      summary.converged = s.termination_type == ceres::CONVERGENCE;
      summary.termination = s.message;
      break;
    }
    const std::vector<Eigen::MatrixXd> raw = RawResiduals(costs, theta, local);
    const Eigen::VectorXd R_new =
        robust ? internal::WeightedVariance(raw, root_weights)
               : internal::PooledVariance(raw);
    if (robust) {
      summary.downweighted_fraction =
          internal::UpdateRobustWeights(options, raw, R_new, &root_weights);
      for (auto& c : compressed) c->Invalidate();
    }
    const double det_new = R_new.prod();
    step.det_r = det_new;
    summary.history.push_back(step);
    const double change = std::abs(det_new - det_r) / det_r;
    last_change = change;
    R = R_new;
    det_r = det_new;
    if (change < options.convergence && loose &&
        relax + 1 < options.max_relaxations) {
      last_change = 0.0;  // converged on a loose pass: confirm with a tight one
      continue;
    }
    if (change < options.convergence) {
      summary.converged = s.termination_type == ceres::CONVERGENCE ||
                          s.termination_type == ceres::NO_CONVERGENCE;
      summary.termination = "det(R) changed by " +
                            FormatNumber("%.2e", change) + " < " +
                            FormatNumber("%.1e", options.convergence) +
                            " (solver: " + s.message + ")";
      if (s.termination_type == ceres::NO_CONVERGENCE) {
        summary.converged = false;
        summary.termination += "; the last solve hit its iteration limit";
      }
      break;
    }
    if (relax + 1 == options.max_relaxations) {
      summary.termination = "stopped after " +
                            std::to_string(options.max_relaxations) +
                            " noise relaxations; det(R) still changing by " +
                            FormatNumber("%.2e", change);
    }
  }
  summary.noise_variance = R;
  for (int j = 0; j < ny; ++j)
    (*weights)[static_cast<size_t>(j)] = 1.0 / std::sqrt(R[j]);

  // Estimates: every model parameter, then the per-segment unknowns.
  for (int i = 0; i < model.num_parameters(); ++i) {
    summary.estimates.push_back(
        DeclaredEstimate(def.parameters[static_cast<size_t>(i)]));
  }
  for (int i = 0; i < k; ++i) {
    const int index = shared.free_parameters[static_cast<size_t>(i)];
    auto& est = summary.estimates[static_cast<size_t>(index)];
    est.value = theta[static_cast<size_t>(i)];
    const auto& p = def.parameters[static_cast<size_t>(index)];
    const double tol = 1e-9 * std::max(1.0, std::abs(est.value));
    est.at_bound = (p.lower && est.value - *p.lower < tol) ||
                   (p.upper && *p.upper - est.value < tol);
    summary.free_indices.push_back(index);
  }
  for (size_t s = 0; s < e.segments.size(); ++s) {
    const SegmentLayout& layout = costs[s]->layout();
    size_t c = 0;
    for (int i : layout.free_states) {
      EstimatedParameter est;
      est.kind = "initial_state";
      est.segment = e.segments[s].name;
      est.name = def.states[static_cast<size_t>(i)].name + "0";
      est.unit = def.states[static_cast<size_t>(i)].DisplayUnit();
      est.start = e.segments[s].initial_state[i];
      est.value = local[s][c++];
      summary.free_indices.push_back(
          static_cast<int>(summary.estimates.size()));
      summary.estimates.push_back(est);
    }
    for (int j : layout.bias_outputs) {
      EstimatedParameter est;
      est.kind = "bias";
      est.segment = e.segments[s].name;
      est.name = "bias_" + summary.output_names[static_cast<size_t>(j)];
      est.unit = summary.output_units[static_cast<size_t>(j)];
      est.start = 0.0;
      est.value = local[s][c++];
      summary.free_indices.push_back(
          static_cast<int>(summary.estimates.size()));
      summary.estimates.push_back(est);
    }
  }

  // Fisher information F = J^T J of the weighted sensitivities at the solution.
  // A segment's rows touch only the shared parameters and its own unknowns: its
  // J is kept by output and column on those (memory ~ rows x (k + local)) and F
  // assembled from the blocks; continuity and prior rows are added from a
  // sparse evaluation of those residual blocks alone.
  const Eigen::Index p = uncertainty ? k + local_total : 0;
  std::vector<SegmentJacobian> blocks;
  Eigen::MatrixXd F = Eigen::MatrixXd::Zero(p, p);
  int column = k;
  for (size_t seg = 0; seg < costs.size() && uncertainty; ++seg) {
    const int rows = costs[seg]->num_residuals();
    const int nl = costs[seg]->layout().size();
    SegmentJacobian b;
    for (int c = 0; c < k; ++c) b.cols.push_back(c);
    for (int c = 0; c < nl; ++c) b.cols.push_back(column + c);
    column += nl;
    if (!costs[seg]->WeightedColumns(theta.data(), local[seg].data(),
                                     &b.columns)) {
      throw NumericalError("the simulation of segment '" +
                           e.segments[seg].name +
                           "' failed at the solution (sensitivities)");
    }
    AddSegmentInformation(b, rows / ny, &F);
    blocks.push_back(std::move(b));
  }
  if (!other_blocks.empty() && uncertainty) {
    ceres::Problem::EvaluateOptions eval;
    if (k > 0) eval.parameter_blocks.push_back(theta.data());
    for (auto& l : local) {
      if (!l.empty()) eval.parameter_blocks.push_back(l.data());
    }
    eval.residual_blocks = other_blocks;
    ceres::CRSMatrix crs;
    problem.Evaluate(eval, nullptr, nullptr, nullptr, &crs);
    for (int r = 0; r < crs.num_rows; ++r) {
      for (int q = crs.rows[static_cast<size_t>(r)];
           q < crs.rows[static_cast<size_t>(r) + 1]; ++q) {
        for (int t = crs.rows[static_cast<size_t>(r)];
             t < crs.rows[static_cast<size_t>(r) + 1]; ++t) {
          F(crs.cols[static_cast<size_t>(q)],
            crs.cols[static_cast<size_t>(t)]) +=
              crs.values[static_cast<size_t>(q)] *
              crs.values[static_cast<size_t>(t)];
        }
      }
    }
  }
  // The FFTs of the colored-residual correction and the fit metrics share
  // their plans.
  const FftPlanScope fft_plans;
  // The model outputs, and the residuals for the colored-residual correction,
  // which uses the segment blocks of J (rows in segment order).
  const std::vector<Eigen::MatrixXd> raw = RawResiduals(costs, theta, local);
  for (size_t s = 0; s < costs.size(); ++s)
    summary.model_outputs.push_back(e.segments[s].measured - raw[s]);
  const InformationAnalysis information = AnalyzeInformation(F);
  const std::vector<bool>& unidentifiable = information.unidentifiable;
  summary.covariance = information.covariance;
  const bool correct = options.colored_residual_lags > 0 && uncertainty;
  const Eigen::MatrixXd corrected =
      correct ? Eigen::MatrixXd(
                    summary.covariance *
                    ColoredResidualMiddle(&blocks, raw, *weights, p,
                                          options.colored_residual_lags) *
                    summary.covariance)
              : Eigen::MatrixXd::Constant(p, p, kNaN);
  summary.correlation = CorrelationFromCovariance(summary.covariance);
  for (Eigen::Index a = 0; a < p; ++a) {
    EstimatedParameter& est = summary.estimates[static_cast<size_t>(
        summary.free_indices[static_cast<size_t>(a)])];
    est.identifiable = !unidentifiable[static_cast<size_t>(a)];
    est.standard_error =
        est.identifiable ? std::sqrt(summary.covariance(a, a)) : kNaN;
    est.corrected_standard_error =
        est.identifiable && correct ? std::sqrt(std::max(0.0, corrected(a, a)))
                                    : kNaN;
  }
  // Fit quality per output and segment.
  summary.fits = ComputeFitMetrics(e, summary.model_outputs,
                                   summary.output_names, summary.output_units);
  // Warnings: identifiability, correlations, bounds.
  for (Eigen::Index a = 0; a < p; ++a) {
    const auto& est = summary.estimates[static_cast<size_t>(
        summary.free_indices[static_cast<size_t>(a)])];
    const std::string label =
        est.name + (est.segment.empty() ? "" : " (" + est.segment + ")");
    if (!est.identifiable) {
      summary.warnings.push_back(
          label +
          " is not identifiable from these data (the information "
          "matrix is singular in its direction): fix it or add excitation");
    }
    if (est.at_bound)
      summary.warnings.push_back(
          label + " is at its bound; its standard error is not meaningful");
    for (Eigen::Index b = a + 1; b < p; ++b) {
      const auto& other = summary.estimates[static_cast<size_t>(
          summary.free_indices[static_cast<size_t>(b)])];
      if (std::abs(summary.correlation(a, b)) > options.correlation_warning) {
        summary.warnings.push_back(
            "|correlation(" + label + ", " + other.name +
            (other.segment.empty() ? "" : " (" + other.segment + ")") +
            ")| = " +
            FormatNumber("%.3f", std::abs(summary.correlation(a, b))) + " > " +
            FormatNumber("%.2f", options.correlation_warning));
      }
    }
  }
  if (!summary.converged)
    summary.warnings.push_back(
        "the fit did not converge: " + summary.termination +
        "; the values are the best so far");
  summary.wall_time_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - started)
          .count();
  return summary;
}

}  // namespace internal

EstimatedParameter DeclaredEstimate(const ParameterDeclaration& p) {
  EstimatedParameter est;
  est.name = p.name;
  est.unit = p.DisplayUnit();
  est.start = p.value;
  est.value = p.value;
  est.free = p.free;
  est.standard_error = p.free ? kNaN : 0.0;
  est.corrected_standard_error = est.standard_error;
  return est;
}

bool OutputErrorSummary::IsSolutionUsable() const {
  if (!converged) return false;
  for (const auto& e : estimates) {
    if (e.free && !e.identifiable) return false;
  }
  return true;
}

std::string OutputErrorSummary::BriefReport() const {
  std::ostringstream o;
  if (method != "output_error") {  // equation error, after stepwise or not
    o << (method == "equation_error" ? "" : "stepwise regression, then ")
      << "equation error: " << termination << ", "
      << FormatNumber("%.3g", wall_time_s * 1000.0) << " ms";
    return o.str();
  }
  o << "output error: " << (converged ? "converged" : "NOT converged")
    << " after " << relaxations << " noise relaxations, " << solver_iterations
    << " solver iterations, " << FormatNumber("%.3g", wall_time_s * 1000.0)
    << " ms; " << termination;
  if (robust_loss != "none") {
    o << "; robust " << robust_loss
      << " loss: " << FormatNumber("%.2f", 100.0 * downweighted_fraction)
      << " % of the samples weighted below 0.5";
  }
  return o.str();
}

std::string OutputErrorSummary::FullReport() const {
  std::ostringstream o;
  o << BriefReport() << "\n\n";
  char buf[256];
  std::snprintf(buf, sizeof(buf), "  %-12s %-10s %14s %12s %12s %8s %14s  %s\n",
                "parameter", "segment", "estimate", "std error", "corrected",
                "% sigma", "start", "unit");
  o << buf;
  for (const auto& e : estimates) {
    if (!e.free) {
      std::snprintf(buf, sizeof(buf),
                    "  %-12s %-10s %14.6g %12s %12s %8s %14.6g  %s (fixed)\n",
                    e.name.c_str(), e.segment.c_str(), e.value, "-", "-", "-",
                    e.start, e.unit.c_str());
    } else if (!e.identifiable) {
      std::snprintf(buf, sizeof(buf),
                    "  %-12s %-10s %14.6g %12s %12s %8s %14.6g  %s\n",
                    e.name.c_str(), e.segment.c_str(), e.value, "not identif.",
                    "-", "-", e.start, e.unit.c_str());
    } else {
      std::snprintf(
          buf, sizeof(buf),
          "  %-12s %-10s %14.6g %12.3g %12.3g %8.2f %14.6g  %s%s\n",
          e.name.c_str(), e.segment.c_str(), e.value, e.standard_error,
          e.corrected_standard_error,
          100.0 * e.standard_error / std::max(1e-300, std::abs(e.value)),
          e.start, e.unit.c_str(), e.at_bound ? " (at bound)" : "");
    }
    o << buf;
  }
  o << "\n  noise covariance R (diagonal):";
  for (Eigen::Index j = 0; j < noise_variance.size(); ++j) {
    o << " " << output_names[static_cast<size_t>(j)] << " "
      << FormatNumber("%.4g", noise_variance[j]) << " ("
      << output_units[static_cast<size_t>(j)] << ")^2";
  }
  o << "\n\n";
  std::snprintf(buf, sizeof(buf), "  %-10s %-8s %8s %14s %8s %8s\n", "segment",
                "output", "samples", "rms", "Theil", "R^2");
  o << buf;
  for (const auto& f : fits) {
    std::snprintf(buf, sizeof(buf),
                  "  %-10s %-8s %8d %10.4g %-3s %8.4f %8.4f\n",
                  f.segment.c_str(), f.output.c_str(), f.samples, f.rms,
                  f.unit.c_str(), f.theil, f.r_squared);
    o << buf;
  }
  for (const auto& w : warnings) o << "warning: " << w << "\n";
  return o.str();
}

}  // namespace flightid
