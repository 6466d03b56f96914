// The filter-error method (filter_error.h): the relaxation of R and of the
// weighting, the concentrated fit; the problem is in
// internal/filter_error_problem.h, the uncertainty and the summary in
// filter_error_summary.cc.
#include "flightid/identify/filter_error.h"

#include <Eigen/Cholesky>
#include <Eigen/LU>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <memory>

#include "flightid/core/error.h"
#include "flightid/core/format.h"
#include "flightid/identify/cost_functions/filter_cost.h"
#include "flightid/identify/information.h"
#include "flightid/identify/internal/filter_error_problem.h"
#include "flightid/identify/internal/filter_error_summary.h"
#include "flightid/identify/internal/output_error_core.h"
#include "flightid/identify/parameter_layout.h"

namespace flightid {

bool FilterErrorOptions::IsValid(std::string* why) const {
  auto fail = [why](const std::string& s) {
    if (why) *why = s;
    return false;
  };
  if (!RelaxationOptions::IsValid(why)) return false;
  if (!process_noise_start.empty() &&
      process_noise_start.size() != process_noise.size())
    return fail("one process-noise start value per process-noise term");
  for (double v : process_noise_start) {
    if (!(v >= 0) && !std::isnan(v))
      return fail("process-noise start values must be >= 0");
  }
  for (size_t a = 0; a < process_noise.size(); ++a) {
    for (size_t b = a + 1; b < process_noise.size(); ++b) {
      if (process_noise[a] == process_noise[b])
        return fail("'" + process_noise[a] +
                    "' is named twice in process_noise");
    }
  }
  if (!(minimum_noise_fraction > 0 && minimum_noise_fraction < 1))
    return fail("minimum_noise_fraction must be in (0, 1)");
  return true;
}

FilterErrorOptions FilterErrorOptions::From(const FitOptions& f,
                                            const Experiment& e) {
  FilterErrorOptions o;
  o.SetFrom(f, e);
  o.estimate_process_noise = !f.process_noise_fixed;
  const int line =
      f.process_noise_line > 0 ? f.process_noise_line : f.source_line;
  for (const std::string& name : f.process_noise) {
    if (e.model->FindState(name) < 0 && e.model->FindInput(name) < 0) {
      std::string known;
      for (const auto& s : e.model->definition().states)
        known += (known.empty() ? "" : ", ") + s.name;
      std::string inputs;
      for (const auto& u : e.model->definition().inputs)
        inputs += (inputs.empty() ? "" : ", ") + u.name;
      throw InputError(e.spec.path, line, 0,
                       "process_noise: '" + name +
                           "' is neither a state nor an input of the model "
                           "(states: " +
                           known + "; inputs: " + inputs + ")");
    }
    o.process_noise.push_back(name);
    const auto it = f.process_noise_start.find(name);
    o.process_noise_start.push_back(
        it == f.process_noise_start.end()
            ? std::numeric_limits<double>::quiet_NaN()
            : it->second);
  }
  for (const auto& [name, value] : f.process_noise_start) {
    if (std::find(f.process_noise.begin(), f.process_noise.end(), name) ==
        f.process_noise.end())
      throw InputError(e.spec.path, line, 0,
                       "process_noise: '" + name + "' has no entry");
  }
  return o;
}

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
using internal::FilterErrorProblem;
using internal::FilterPass;
using internal::InputNoiseUnit;
using internal::NoiseTermName;
using internal::NoiseUnit;
using internal::ProblemOptions;
using internal::RelaxationResult;

// The relative sizes of the default starts of the process noise
// (FilterErrorOptions::process_noise_start): for a state 0.1 std(x_i) /
// sqrt(1 s), from the state's measured channel where there is one, else from
// the states predicted from the start values (with no process noise: the
// simulation); for an input the smallest F_j whose column df/du_j gives some
// state that much; 1 (SI) where neither moves (a gust state). `columns` are
// the distribution columns (states x terms) of the start's filter.
std::vector<double> DefaultNoiseStart(
    const Experiment& e,
    const std::vector<int>& states,
    const Eigen::MatrixXd& columns,
    const std::vector<Eigen::MatrixXd>& simulated) {
  const int n = e.model->num_states();
  std::vector<double> sigma(static_cast<size_t>(n), 0.0);
  for (int i = 0; i < n; ++i) {
    double sum = 0, sum2 = 0, count = 0;
    for (size_t s = 0; s < e.segments.size(); ++s) {
      const Segment& seg = e.segments[s];
      const bool measured = seg.measured_states.cols() > i &&
                            seg.measured_states.rows() == seg.samples() &&
                            seg.measured_states.col(i).allFinite();
      const Eigen::VectorXd x =
          measured ? Eigen::VectorXd(seg.measured_states.col(i))
                   : (s < simulated.size() && simulated[s].cols() > i
                          ? Eigen::VectorXd(simulated[s].col(i))
                          : Eigen::VectorXd());
      if (x.size() == 0 || !x.allFinite()) continue;
      sum += x.sum(), sum2 += x.squaredNorm();
      count += static_cast<double>(x.size());
    }
    const double variance =
        count > 1 ? (sum2 - sum * sum / count) / (count - 1) : 0.0;
    sigma[static_cast<size_t>(i)] = std::sqrt(std::max(0.0, variance));
  }
  std::vector<double> start;
  for (size_t t = 0; t < states.size(); ++t) {
    double f = std::numeric_limits<double>::infinity();
    for (int i = 0; i < n; ++i) {
      const double b =
          states[t] >= 0
              ? (i == states[t] ? 1.0 : 0.0)
              : (columns.cols() > static_cast<Eigen::Index>(t)
                     ? std::abs(columns(i, static_cast<Eigen::Index>(t)))
                     : 0.0);
      if (b > 0 && sigma[static_cast<size_t>(i)] > 0)
        f = std::min(f, 0.1 * sigma[static_cast<size_t>(i)] / b);
    }
    start.push_back(std::isfinite(f) ? f : 1.0);
  }
  return start;
}

// Steps 1 and 2 of the relaxation (filter_error.h) at `pass`: the new R, and
// the free F_i rescaled. Returns the outputs whose R_j was held at the floor.
std::vector<int> UpdateNoise(FilterErrorProblem* problem,
                             const FilterPass& pass,
                             const FilterErrorOptions& options,
                             Eigen::VectorXd* R) {
  std::vector<int> held;
  if (!options.estimate_noise) return held;
  const int ny = problem->num_outputs();
  double c = 1.0;
  const bool any_free_noise = !problem->shared().free_noise.empty();
  if (any_free_noise) {
    c = (pass.B.ldlt().solve(pass.S)).trace() / ny;
    if (!(c > 0) || !std::isfinite(c)) c = 1.0;
    problem->ScaleFreeNoise(std::sqrt(c));
  }
  for (int j = 0; j < ny; ++j) {
    const double explained = any_free_noise ? c * pass.M(j, j) : pass.M(j, j);
    const double floor = options.minimum_noise_fraction * pass.S(j, j);
    double r = pass.S(j, j) - explained;
    if (r < floor) {
      r = floor;
      held.push_back(j);
    }
    (*R)[j] = r > 0 ? r : 1e-300;
  }
  problem->SetMeasurementNoise(*R);
  return held;
}

// The warning for output j's R_j held at its floor.
std::string HeldNoiseWarning(const FilterErrorProblem& problem,
                             double fraction,
                             int j) {
  const Experiment& e = problem.experiment();
  return "the measurement noise of " +
         e.model->definition()
             .outputs[static_cast<size_t>(
                 e.fit_outputs[static_cast<size_t>(j)])]
             .name +
         " is held at " + FormatNumber("%.3g", fraction) +
         " of its innovation variance: the process noise would explain "
         "more than there is (the compatibility condition of F and R); "
         "check the process-noise states";
}

RelaxationResult Relax(FilterErrorProblem* problem,
                       const FilterErrorOptions& options,
                       Eigen::VectorXd* R,
                       FilterPass* current) {
  RelaxationResult result;
  const ceres::Solver::Options& solver = problem->solver_options();
  double det_b = current->det_b;
  double last_change = 1.0;
  double carried_radius = std::numeric_limits<double>::infinity();
  std::vector<int> held;
  for (int relax = 0; relax < options.max_relaxations; ++relax) {
    problem->SetWeighting(current->filters);
    // As output error: Gauss-Newton steps from the start of each pass, the
    // last pass's radius carried when it was smaller; loose passes while the
    // noise still moves (flightid/identify/noise_relaxation.cc).
    const bool loose = last_change > 1e-2;
    ceres::Solver::Summary s;
    problem->Solve(
        internal::RelaxationPassOptions(solver, carried_radius, loose), &s);
    carried_radius = internal::CarriedRadius(s, carried_radius);
    result.solver_iterations += static_cast<int>(s.iterations.size());
    result.relaxations = relax + 1;
    RelaxationStep step = internal::RelaxationStepOf(s);
    if (s.termination_type == ceres::FAILURE || !s.IsSolutionUsable()) {
      result.termination = FitTermination::kFailure;
      result.message = "solver failed: " + s.message;
      result.history.push_back(step);
      return result;
    }
    FilterPass after = problem->Run();
    if (!after.ok) {
      result.termination = FitTermination::kFailure;
      result.message = after.failure;
      result.history.push_back(step);
      return result;
    }
    held = UpdateNoise(problem, after, options, R);
    FilterPass next = problem->Run();
    if (!next.ok) {
      result.termination = FitTermination::kFailure;
      result.message = next.failure;
      result.history.push_back(step);
      return result;
    }
    step.det_r = next.det_b;
    result.history.push_back(step);
    const double change = std::abs(next.det_b - det_b) / det_b;
    last_change = change;
    det_b = next.det_b;
    *current = std::move(next);
    const internal::PassVerdict verdict = internal::JudgeRelaxationPass(
        change, loose, relax + 1 == options.max_relaxations,
        options.max_relaxations, options.convergence, s,
        "det(B) of the innovations", &result.termination, &result.message);
    if (verdict == internal::PassVerdict::kConfirm) {
      last_change = 0.0;  // converged on a loose pass: confirm with a tight one
      continue;
    }
    if (verdict == internal::PassVerdict::kConverged) break;
    if (!options.estimate_noise && problem->shared().free_noise.empty()) {
      // Nothing relaxes: the weighting follows the parameters only.
      if (change < 1e-12) break;
    }
  }
  for (int j : held)
    result.warnings.push_back(
        HeldNoiseWarning(*problem, options.minimum_noise_fraction, j));
  return result;
}

// The concentrated likelihood's floor on an estimated R_j, as a fraction of
// its innovation variance: far below any measurement noise a filter tells
// apart (the relaxation's minimum_noise_fraction is 0.01), far above the
// conditioning limit of the Riccati equation's R^-1 in doubles.
constexpr double kConcentratedNoiseFloor = 1e-6;

// The common scale c of F^2 and R at its closed-form optimum for the filter
// of `pass`: c = sum_k nu_k^T B^-1 nu_k / (N ny) (not finite: NaN).
double InnovationScale(const FilterPass& pass, int ny) {
  double weighted = 0, samples = 0;
  for (size_t k = 0; k < pass.innovations.size(); ++k) {
    const Eigen::MatrixXd& nu = pass.innovations[k];
    const Eigen::MatrixXd& B = pass.filters[k].innovation_covariance;
    weighted += B.ldlt().solve(nu.transpose() * nu).trace();
    samples += static_cast<double>(nu.rows());
  }
  const double c = weighted / (samples * ny);
  return c > 0 && std::isfinite(c) ? c
                                   : std::numeric_limits<double>::quiet_NaN();
}

// The concentrated maximum likelihood (filter_error.h): one Gauss-Newton /
// Levenberg-Marquardt solve of sum_k |r_k|^2 with the weighting of each
// evaluation's own filter over theta, q = F^2, ln R_j (j > 0) and the
// per-segment unknowns; then the common scale c of F^2 and R at its closed-form
// optimum c = sum_k nu_k^T B^-1 nu_k / (N ny) (the innovations do not change),
// and R held for the uncertainty. `current` holds the filter at the start
// values (its innovations do not depend on the weighting) and receives the
// filter at the solution.
RelaxationResult ConcentratedFit(FilterErrorProblem* problem,
                                 Eigen::VectorXd* R,
                                 FilterPass* current) {
  RelaxationResult result;
  problem->SetConcentrated(true);
  // The start at its optimal common scale of F^2 and R. The cost does not
  // change (B scales with c, the gain does not), but the unknowns q_t = F_t^2
  // take their size from the data instead of the start's guess, which Ceres'
  // relative parameter tolerance needs: a start q of 2e11 (F of 4e5 from the
  // default start on an unstable aircraft) made any step in the derivatives
  // 1e-12 of |x| and ended the solve after one iteration.
  {
    const FilterPass& start = *current;  // the caller's filter at the start
    const double c = start.ok ? InnovationScale(start, problem->num_outputs())
                              : std::numeric_limits<double>::quiet_NaN();
    if (std::isfinite(c)) problem->ScaleConcentratedNoise(c);
    // A floor on the estimated R_j, kConcentratedNoiseFloor of the start's
    // innovation variance: where the process noise can explain an output
    // whole, the likelihood grows as its R_j -> 0 (the filter takes the
    // output as exact; ln R_az ran to -35 on the Dryden flight, where the
    // filter at the solution then had no Riccati solution in doubles).
    if (start.ok)
      problem->SetMeasurementNoiseFloor(kConcentratedNoiseFloor *
                                        start.S.diagonal());
  }
  ceres::Solver::Options solve = problem->solver_options();
  solve.max_num_iterations = std::max(solve.max_num_iterations, 100);
  // Converged when a step changes the likelihood by less than a change of
  // 1e-3 sigma in the estimates does: the negative log-likelihood is
  // N ny/2 ln(2 J) + const for Ceres' cost J = 1/2 sum |r_k|^2
  // (filter_error.h), so a relative change dJ/J moves it by N ny/2 dJ/J, and a
  // distance of d sigma from its minimum is worth d^2/2: dJ/J < 1e-6 / (N ny).
  // The iterates near the optimum converge linearly here (the Gauss-Newton
  // matrix is not the Hessian in the noise directions): on the benchmark's
  // linear case the last iterations under 1e-12 moved the estimates by
  // 1e-4 sigma each.
  double values = 0;
  for (const Segment& seg : problem->experiment().segments)
    values += static_cast<double>(seg.samples()) * problem->num_outputs();
  solve.function_tolerance =
      std::max(solve.function_tolerance, 1e-6 / std::max(values, 1.0));
  // The bounds q >= 0 make Ceres follow each trust-region step by a line
  // search along its projection on the box (Coleman & Li 1996). Its default
  // cubic interpolation evaluates the gradient, a whole Jacobian of the
  // filter, at every trial point; the quadratic one needs the gradient at the
  // start of the step only (known) and the cost at the trials, a filter run in
  // doubles. bench/filter_error_benchmark: the nonlinear case 50 -> 23
  // iterations (1.55 times fewer instructions), the linear one 42 -> 37 at the
  // same instruction count; the estimates agree within the tolerances.
  solve.line_search_interpolation_type = ceres::QUADRATIC;
  // The line search also shortens a step that reaches less than half the
  // decrease its Gauss-Newton model predicts (Armijo's constant 1/4 along
  // the step d = -A^-1 g, whose slope is g^T d = -2 x the predicted
  // decrease): to the minimum of the quadratic through the cost at the start,
  // its slope and the cost at the full step, 1/(2 - rho) of the step for a
  // quality ratio rho. The concentrated cost's curvature exceeds the model's
  // where the innovations are not those of the model (the model's second
  // derivatives of the innovations times them, which Gauss-Newton drops, do
  // not average out), and there the full steps overshoot and the iterates
  // zigzag at a steady rho (about 0.23 on the body model in turbulence).
  // bench/filter_error_benchmark with the weighting's curvature
  // (filter_cost.cc): the linear case 44 -> 24 iterations, the nonlinear one
  // 12 either way.
  solve.line_search_sufficient_function_decrease = 0.25;
  ceres::Solver::Summary s;
  problem->Solve(solve, &s);
  problem->SetConcentrated(false);
  result.relaxations = 1;
  result.solver_iterations = static_cast<int>(s.iterations.size());
  RelaxationStep step = internal::RelaxationStepOf(s);
  auto fail = [&](const std::string& why) {
    result.termination = FitTermination::kFailure;
    result.message = why;
    result.history.push_back(step);
    return result;
  };
  if (s.termination_type == ceres::FAILURE || !s.IsSolutionUsable())
    return fail("solver failed: " + s.message);
  const FilterPass solved = problem->Run();
  if (!solved.ok) return fail(solved.failure);
  const double c = InnovationScale(solved, problem->num_outputs());
  if (!std::isfinite(c)) return fail("the innovations' scale is not finite");
  const std::vector<int> held = problem->MeasurementNoiseAtFloor();
  *R = c * problem->MeasurementNoise();
  problem->HoldMeasurementNoise(*R);
  problem->ScaleFreeNoise(std::sqrt(c));
  FilterPass final_pass = problem->Run();
  if (!final_pass.ok) return fail(final_pass.failure);
  step.det_r = final_pass.det_b;
  result.history.push_back(step);
  *current = std::move(final_pass);
  for (int j : held)
    result.warnings.push_back(
        HeldNoiseWarning(*problem, kConcentratedNoiseFloor, j));
  const bool converged = s.termination_type == ceres::CONVERGENCE;
  result.termination =
      converged ? FitTermination::kConverged : FitTermination::kNoConvergence;
  result.message = std::string("concentrated likelihood ") +
                   (converged ? "converged" : "NOT converged") + " (" +
                   s.message + "; noise scale c = " + FormatNumber("%.4g", c) +
                   ")";
  return result;
}

}  // namespace

FitSummary EstimateFilterError(const Experiment& e,
                               const ParameterSet& start,
                               const FilterErrorOptions& options) {
  const auto started = std::chrono::steady_clock::now();
  std::string why;
  if (!options.IsValid(&why)) throw InputError("filter-error options: " + why);
  // The filter's residuals are the innovations of the samples as recorded:
  // an estimated shift (channel_shift.h) is output error's alone.
  if (!e.shifts.empty()) {
    throw InputError(e.spec.path, e.shifts.front().line, 0,
                     "channel " + e.shifts.front().channel +
                         ": shift: estimate needs output error (fit: method: "
                         "output_error); filter error uses the samples as "
                         "they are: fix the shift (shift: <seconds>)");
  }
  const int ny = static_cast<int>(e.fit_outputs.size());
  if (!options.estimate_noise && options.noise_variance.size() != ny)
    throw InputError("filter-error options: one noise variance per output");
  // The terms: a state, or an input.
  std::vector<int> states, inputs;
  for (const std::string& name : options.process_noise) {
    const int state = e.model->FindState(name);
    const int input = state < 0 ? e.model->FindInput(name) : -1;
    if (state < 0 && input < 0)
      throw InputError("filter-error options: process noise on '" + name +
                       "', which is neither a state nor an input of " +
                       e.model->definition().name);
    states.push_back(state);
    inputs.push_back(input);
  }
  // The simulation from the start (no process noise yet): R0 from its
  // residuals, the default F from its states.
  FilterErrorProblem probe(e, start, options);
  probe.SetUp(states, inputs, std::vector<double>(states.size(), 0.0), false);
  std::vector<Eigen::MatrixXd> simulated;
  const FilterPass simulation = probe.Run(&simulated);
  Eigen::VectorXd R(ny);
  if (simulation.ok) {
    R = simulation.S.diagonal();
  } else {
    // A start that diverges (an unstable aircraft): the noise from the
    // measured outputs' first differences, var(dz)/2.
    R.setZero();
    double n = 0;
    for (const Segment& seg : e.segments) {
      const Eigen::MatrixXd dz = seg.measured.bottomRows(seg.samples() - 1) -
                                 seg.measured.topRows(seg.samples() - 1);
      R += dz.colwise().squaredNorm().transpose() / 2.0;
      n += static_cast<double>(dz.rows());
    }
    R /= std::max(1.0, n);
  }
  for (Eigen::Index j = 0; j < ny; ++j) {
    if (!(R[j] > 0) || !std::isfinite(R[j])) R[j] = 1e-12;
  }
  if (!options.estimate_noise) R = options.noise_variance;
  // The distribution columns and, without named terms, the states the
  // outputs depend on, from the filter's linearization at the start (every
  // state given noise).
  std::vector<double> noise_values;
  {
    FilterErrorProblem all(e, start, options);
    std::vector<int> every_state = states, every_input = inputs;
    if (states.empty()) {
      for (int i = 0; i < e.model->num_states(); ++i) {
        every_state.push_back(i);
        every_input.push_back(-1);
      }
    }
    all.SetUp(every_state, every_input,
              std::vector<double>(every_state.size(), 1.0), false);
    all.SetMeasurementNoise(R);
    const FilterPass linearized = all.Run();
    if (!linearized.ok || linearized.filters.empty())
      throw NumericalError(
          "filter error: the model's linearization at the start values has "
          "no steady-state filter (" +
          linearized.failure + ")");
    if (states.empty()) {
      for (int i : linearized.filters.front().filtered_states) {
        states.push_back(i);
        inputs.push_back(-1);
      }
    }
    std::vector<double> noise_start = options.process_noise_start;
    noise_start.resize(states.size(), kNaN);
    const Eigen::MatrixXd columns =
        options.process_noise.empty()
            ? Eigen::MatrixXd()
            : linearized.filters.front().noise_columns;
    const std::vector<double> shape = DefaultNoiseStart(
        e, states, columns,
        simulation.ok ? simulated : std::vector<Eigen::MatrixXd>());
    // The terms without a start value: the shape above times the common
    // factor at which the filter's predicted-output variance C P C^T equals
    // the measurement noise R on average (a gain of about 1/2), by bisection
    // on its logarithm.
    std::vector<bool> given(states.size());
    for (size_t t = 0; t < states.size(); ++t)
      given[t] = !std::isnan(noise_start[t]);
    if (std::find(given.begin(), given.end(), false) != given.end()) {
      FilterErrorProblem scale(e, start, options);
      auto trial = [&](double factor) {
        std::vector<double> values = noise_start;
        for (size_t t = 0; t < states.size(); ++t) {
          if (!given[t]) values[t] = factor * shape[t];
        }
        return values;
      };
      scale.SetUp(states, inputs, trial(1.0), false);
      scale.SetMeasurementNoise(R);
      // C P C^T needs the Riccati solution only; a factor where the filter's
      // run fails counts as too large. The bisection first on the Riccati
      // equation alone, then, should the run fail at its result, again with
      // the runs (the same factor wherever they all succeed).
      auto bisect = [&](bool with_runs) {
        double lo = std::log(1e-8), hi = std::log(1e8);
        for (int i = 0; i < 40; ++i) {
          const double mid = 0.5 * (lo + hi);
          scale.SetNoise(trial(std::exp(mid)));
          const FilterPass pass = with_runs ? scale.Run() : scale.SteadyState();
          const double ratio =
              pass.ok ? (pass.M.diagonal().array() / R.array()).mean() : 1e300;
          (ratio > 1.0 ? hi : lo) = mid;
        }
        return trial(std::exp(0.5 * (lo + hi)));
      };
      noise_start = bisect(false);
      scale.SetNoise(noise_start);
      if (!scale.Run().ok) noise_start = bisect(true);
    }
    noise_values = std::move(noise_start);
  }
  FilterErrorProblem problem(e, start, options);
  // Both noises estimated: the concentrated likelihood; else the relaxation.
  const bool concentrated = options.estimate_noise &&
                            options.estimate_process_noise && !states.empty();
  problem.SetUp(states, inputs, noise_values, options.estimate_process_noise,
                concentrated ? &R : nullptr);
  problem.SetMeasurementNoise(R);
  FilterPass current = problem.Run();
  if (!current.ok)
    throw NumericalError("filter error at the start values: " +
                         current.failure);
  RelaxationResult relaxation;
  if (concentrated) {
    relaxation = ConcentratedFit(&problem, &R, &current);
  } else {
    // The start's noise made consistent (relaxation steps 1 and 2), so the
    // first pass weights with the innovation covariance of its own filter.
    UpdateNoise(&problem, current, options, &R);
    current = problem.Run();
    if (!current.ok)
      throw NumericalError("filter error at the start values: " +
                           current.failure);
    relaxation = Relax(&problem, options, &R, &current);
  }
  if (relaxation.termination == FitTermination::kFailure) {
    // The values where the solver stopped, if the filter still runs there.
    FilterPass last = problem.Run();
    if (last.ok) current = std::move(last);
  }
  problem.SetWeighting(current.filters);
  const FftPlanScope fft_plans;
  FitSummary summary;
  if (relaxation.termination != FitTermination::kFailure) {
    const internal::FilterUncertainty uncertainty =
        internal::FilterErrorUncertainty(problem, options);
    summary = internal::SummarizeFilterError(problem, relaxation, current, R,
                                             &uncertainty, options);
  } else {
    summary = internal::SummarizeFilterError(problem, relaxation, current, R,
                                             nullptr, options);
  }
  summary.wall_time_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - started)
          .count();
  return summary;
}

FitSummary EstimateFilterError(const Experiment& e,
                               const FilterErrorOptions& options) {
  return EstimateFilterError(e, e.parameters, options);
}

}  // namespace flightid
