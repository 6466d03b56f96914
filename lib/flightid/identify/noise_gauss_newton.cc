// The classic output-error iteration (flightid/identify/internal/
// output_error_core.h, GaussNewtonWithNoise; OutputErrorOptions::schedule):
// one Gauss-Newton step per estimate of R (Maine & Iliff, NASA RP-1168, 1986;
// Jategaonkar 2015, sec. 4.10-4.11, the program ml_oem2).
//
// With v_k the residuals of the N samples (all segments), c_j = sum_k v_kj^2
// and R = diag(c_j / N), the negative log-likelihood with R concentrated out
// is, up to a constant,
//   L(u) = (N/2) sum_j ln(c_j(u) / N) + 1/2 sum_i ((theta_i - mu_i) / s_i)^2
// (the second sum over the Gaussian priors). Its gradient is
// sum_j J_j^T v_j / R_j + priors, and Gauss-Newton approximates its Hessian by
// the information matrix sum_j J_j^T J_j / R_j + priors, which drops the
// second derivatives of the outputs and the change of R along the step. The
// step is therefore the Gauss-Newton step of the weighted least squares with
// R = R(u), re-estimated at every iterate. It is halved until L decreases.
// With the per-output sums A_j = J_j^T J_j, b_j = J_j^T v_j and c_j of every
// segment (OutputNormalSums), the step, and the linearized prediction of L
// after it,
//   L_model(d) = (N/2) sum_j ln((c_j + 2 b_j^T d + d^T A_j d) / N) + priors,
// cost p x p operations per output: one simulation with Jets per iteration,
// one with doubles per trial step. Where a point is nearly always kept (the
// start; the full step after a full step on the plain likelihood; the
// iterate where the restarted phase begins) it is simulated with Jets only:
// L there, and the sums of the next step if it is kept, from one
// simulation. The last trial's residuals are the fit's
// (OutputErrorProblem::AdoptResiduals): no simulation after the iteration
// ends. The per-segment unknowns (initial states, biases) are eliminated by
// their Schur complement; a bound on a parameter that the step pushes
// against holds that parameter (active set), and steps are projected onto
// the bounds.
//
// Converged when the step at an iterate predicts a relative change of det R,
// (2/N)(L - L_model(d)), below the convergence tolerance: the step is taken
// when it does not increase L, and the iteration ends.
//
// The start phase. From values far from the optimum a simulation over the
// whole record drifts (the phugoid of a longitudinal model takes the speed
// 10 m/s away in a minute), the outputs are then strongly nonlinear in theta
// and a Gauss-Newton step predicts the decrease badly. Restarted from the
// measured states every restart_interval_s, each piece of the simulation
// stays near the data, as multiple shooting's pieces do from their measured
// initial values (Bock & Plitt 1984), at the cost of one simulation as
// before and with no extra unknowns. While the restarted simulation fits
// better than the whole one, L is that of the restarted simulation; the
// iteration leaves the phase at the first iterate where the whole record
// fits at least as well, and ends on the plain likelihood.
//
// The choice (NoiseSchedule::kAuto, ScheduleOf). The relaxation converges in
// a few passes from a start in the region where the whole-record simulation
// is close to linear in theta along a Gauss-Newton step: each pass is then
// Gauss-Newton on a nearly quadratic cost, and its result is the published
// one of every bundled experiment. Far from the optimum the schedule pays
// (the hard start of issue 20: 7 iterations against 33 in 5 relaxations).
// kAuto therefore takes the first Gauss-Newton step (one simulation with Jets,
// one with doubles) and looks at the ratio of the decrease of L it achieves
// to the decrease it predicts: at least kNonlinear (or a start that has
// converged already), and the step is declined, the problem left as it was
// and the relaxation runs from the start values, exactly as with
// kRelaxation; below it, the start is far (the full step of a drifting
// simulation achieves little or increases L) and the schedule goes on, into
// the start phase. The same test opens the start phase in kGaussNewton, so
// the two schedules part where the restarts would begin. The price of a
// near start is that first step, about one solver iteration.
#include <Eigen/Cholesky>
#include <algorithm>
#include <atomic>
#include <cmath>
#include <limits>
#include <optional>

#include "flightid/core/format.h"
#include "flightid/identify/internal/output_error_core.h"

namespace flightid::internal {

namespace {

constexpr int kMaxHalvings = 10;
// The regularization of the scaled normal equations (unit diagonal): that of
// Ceres' Levenberg-Marquardt at its undamped start (trust region 1e12).
constexpr double kRegularization = 1e-12;
// Iterations of the start phase at most.
constexpr int kMaxRestartedIterations = 10;
// A full plain step that achieves less than this fraction of the decrease of
// L it predicts starts the restarted phase.
constexpr double kNonlinear = 0.25;

// The unknowns: shared theta, then each segment's local block.
struct Point {
  std::vector<double> theta;
  std::vector<std::vector<double>> local;
};

// Per segment and output: A_j (lower triangle), b_j, c_j on the segment's
// unknowns [theta | local].
struct SegmentSums {
  std::vector<Eigen::MatrixXd> A;
  std::vector<Eigen::VectorXd> b;
  std::vector<double> c;
};

class Iteration {
 public:
  Iteration(const OutputErrorProblem& problem,
            const OutputErrorOptions& options)
      : costs_(problem.costs()),
        layout_(problem.layout()),
        k_(layout_.num_shared()),
        ny_(problem.num_outputs()),
        threads_(std::max(1, options.solver.num_threads)) {
    const Experiment& e = problem.experiment();
    for (size_t s = 0; s < costs_.size(); ++s) {
      samples_ += e.segments[s].samples();
      int interval = 0;
      if (options.restart_interval_s > 0 && costs_[s]->HasMeasuredStates()) {
        interval = static_cast<int>(
            std::lround(options.restart_interval_s / e.segments[s].dt));
        if (interval < 2 || interval >= e.segments[s].samples()) interval = 0;
      }
      restart_intervals_.push_back(interval);
      restartable_ = restartable_ || interval > 0;
    }
    for (int i = 0; i < k_; ++i) {
      const Parameter& p = layout_.SharedUnknown(i);
      lower_.push_back(p.lower ? *p.lower
                               : -std::numeric_limits<double>::infinity());
      upper_.push_back(p.upper ? *p.upper
                               : std::numeric_limits<double>::infinity());
      if (p.prior_mean) priors_.push_back({i, *p.prior_mean, *p.prior_sigma});
    }
  }

  bool restartable() const { return restartable_; }
  // A thread the segments leave free (fewer segments than threads).
  bool spare_thread() const {
    return static_cast<int>(costs_.size()) < threads_;
  }
  double samples() const { return static_cast<double>(samples_); }

  // c_j summed over the segments; false when a simulation is not finite.
  // With `residuals`, each segment's residuals too, samples x outputs, as
  // OutputErrorProblem::Residuals() forms them.
  bool Costs(const Point& u,
             bool restarted,
             Eigen::VectorXd* c,
             std::vector<Eigen::MatrixXd>* residuals = nullptr) const {
    std::vector<Eigen::VectorXd> per(costs_.size());
    if (residuals) residuals->assign(costs_.size(), Eigen::MatrixXd());
    std::atomic<bool> ok{true};
    ParallelFor(static_cast<int>(costs_.size()), threads_, [&](int s) {
      const SegmentCost& cost = *costs_[static_cast<size_t>(s)];
      std::vector<double> r(static_cast<size_t>(cost.num_residuals()));
      if (!cost.WeightedResiduals(u.theta.data(),
                                  u.local[static_cast<size_t>(s)].data(),
                                  r.data(), false, Interval(s, restarted))) {
        ok = false;
        return;
      }
      Eigen::VectorXd sum = Eigen::VectorXd::Zero(ny_);
      for (size_t q = 0; q < r.size(); ++q)
        sum[static_cast<Eigen::Index>(q % static_cast<size_t>(ny_))] +=
            r[q] * r[q];
      per[static_cast<size_t>(s)] = sum;
      if (residuals)
        (*residuals)[static_cast<size_t>(s)] = cost.ResidualMatrix(r.data());
    });
    if (!ok) return false;
    *c = Eigen::VectorXd::Zero(ny_);
    for (const auto& v : per) *c += v;
    return c->allFinite();
  }

  // The per-output sums of every segment; false when a simulation is not
  // finite.
  bool Linearize(const Point& u,
                 bool restarted,
                 std::vector<SegmentSums>* sums,
                 Eigen::VectorXd* c) const {
    sums->resize(costs_.size());
    std::atomic<bool> ok{true};
    ParallelFor(static_cast<int>(costs_.size()), threads_, [&](int s) {
      SegmentSums& out = (*sums)[static_cast<size_t>(s)];
      const SegmentCost& cost = *costs_[static_cast<size_t>(s)];
      // Per output, without the output weights (R changes at every iterate).
      NormalSums accumulate(ny_, cost.num_unknowns(), cost.segment_samples(),
                            true, cost.row_weights(false), &out.A, &out.b,
                            &out.c);
      const int interval = Interval(s, restarted);
      if (!AccumulateRows(
              ny_, cost.num_unknowns(), cost.num_residuals(),
              [&](SampleRows* rows) {
                return cost.SimulateRows(u.theta.data(),
                                         u.local[static_cast<size_t>(s)].data(),
                                         rows, interval);
              },
              &accumulate)) {
        ok = false;
      }
    });
    if (!ok) return false;
    *c = Eigen::VectorXd::Zero(ny_);
    for (const auto& s : *sums) {
      for (int j = 0; j < ny_; ++j) (*c)[j] += s.c[static_cast<size_t>(j)];
    }
    return c->allFinite();
  }

  // L(u) from the output sums c.
  double Merit(const Point& u, const Eigen::VectorXd& c) const {
    double l = 0;
    for (Eigen::Index j = 0; j < c.size(); ++j)
      l += std::log(std::max(c[j], kTiny) / samples());
    l *= 0.5 * samples();
    for (const auto& p : priors_) {
      const double z =
          (u.theta[static_cast<size_t>(p.index)] - p.mean) / p.sigma;
      l += 0.5 * z * z;
    }
    return l;
  }

  // The Gauss-Newton step at u for the weights w_j = N / c_j, with the
  // active bounds held; *predicted gets L(u) - L_model(step).
  Point Step(const Point& u,
             const std::vector<SegmentSums>& sums,
             const Eigen::VectorXd& c,
             double* predicted) const {
    const Eigen::VectorXd w = samples() * c.cwiseInverse();
    const size_t segments = sums.size();
    // H_s and g_s of each segment on [theta | local].
    std::vector<Eigen::MatrixXd> H(segments);
    std::vector<Eigen::VectorXd> g(segments);
    for (size_t s = 0; s < segments; ++s) {
      const Eigen::Index p = sums[s].b.front().size();
      Eigen::MatrixXd lower = Eigen::MatrixXd::Zero(p, p);
      g[s] = Eigen::VectorXd::Zero(p);
      for (int j = 0; j < ny_; ++j) {
        lower += w[j] * sums[s].A[static_cast<size_t>(j)];
        g[s] += w[j] * sums[s].b[static_cast<size_t>(j)];
      }
      H[s] = lower.selfadjointView<Eigen::Lower>();
    }
    Eigen::MatrixXd Htt = Eigen::MatrixXd::Zero(k_, k_);
    Eigen::VectorXd gt = Eigen::VectorXd::Zero(k_);
    for (size_t s = 0; s < segments; ++s) {
      Htt += H[s].topLeftCorner(k_, k_);
      gt += g[s].head(k_);
    }
    for (const auto& p : priors_) {
      const double z =
          (u.theta[static_cast<size_t>(p.index)] - p.mean) / p.sigma;
      Htt(p.index, p.index) += 1.0 / (p.sigma * p.sigma);
      gt[p.index] += z / p.sigma;
    }
    // The held parameters: at a bound, with the step pushing out of it.
    std::vector<bool> held(static_cast<size_t>(k_), false);
    Point step;
    for (int round = 0; round <= k_; ++round) {
      step = Solve(H, g, Htt, gt, held);
      bool changed = false;
      for (int i = 0; i < k_; ++i) {
        const size_t q = static_cast<size_t>(i);
        if (held[q]) continue;
        const double x = u.theta[q], d = step.theta[q];
        const double tol = 1e-12 * std::max(1.0, std::abs(x));
        if ((d < 0 && x - lower_[q] <= tol) ||
            (d > 0 && upper_[q] - x <= tol)) {
          held[q] = true;
          changed = true;
        }
      }
      if (!changed) break;
    }
    // Projected onto the bounds.
    for (int i = 0; i < k_; ++i) {
      const size_t q = static_cast<size_t>(i);
      step.theta[q] =
          std::clamp(u.theta[q] + step.theta[q], lower_[q], upper_[q]) -
          u.theta[q];
    }
    *predicted = Merit(u, c) - ModelMerit(u, sums, c, step);
    return step;
  }

  // L_model(d): the linearized outputs' sums after the step d.
  double ModelMerit(const Point& u,
                    const std::vector<SegmentSums>& sums,
                    const Eigen::VectorXd& c,
                    const Point& d) const {
    Eigen::VectorXd after = c;
    for (size_t s = 0; s < sums.size(); ++s) {
      const Eigen::VectorXd ds = Concatenate(d, s);
      for (int j = 0; j < ny_; ++j) {
        const auto& A = sums[s].A[static_cast<size_t>(j)];
        after[j] += 2.0 * sums[s].b[static_cast<size_t>(j)].dot(ds) +
                    ds.dot(A.selfadjointView<Eigen::Lower>() * ds);
      }
    }
    Point moved = u;
    for (int i = 0; i < k_; ++i)
      moved.theta[static_cast<size_t>(i)] += d.theta[static_cast<size_t>(i)];
    return Merit(moved, after);
  }

  // u + alpha d, projected onto the bounds.
  Point Advance(const Point& u, const Point& d, double alpha) const {
    Point next = u;
    for (int i = 0; i < k_; ++i) {
      const size_t q = static_cast<size_t>(i);
      next.theta[q] =
          std::clamp(u.theta[q] + alpha * d.theta[q], lower_[q], upper_[q]);
    }
    for (size_t s = 0; s < u.local.size(); ++s) {
      for (size_t q = 0; q < u.local[s].size(); ++q)
        next.local[s][q] += alpha * d.local[s][q];
    }
    return next;
  }

 private:
  static constexpr double kTiny = 1e-300;
  struct Prior {
    int index;
    double mean, sigma;
  };

  int Interval(int s, bool restarted) const {
    return restarted ? restart_intervals_[static_cast<size_t>(s)] : 0;
  }

  Eigen::VectorXd Concatenate(const Point& d, size_t s) const {
    const auto& l = d.local[s];
    Eigen::VectorXd v(k_ + static_cast<Eigen::Index>(l.size()));
    for (int i = 0; i < k_; ++i) v[i] = d.theta[static_cast<size_t>(i)];
    for (size_t q = 0; q < l.size(); ++q)
      v[k_ + static_cast<Eigen::Index>(q)] = l[q];
    return v;
  }

  // Solves H d = -g with the per-segment blocks eliminated (Schur
  // complement), in the Jacobi-scaled variables (unit diagonal, so the
  // regularization and the rank decisions do not depend on units), with the
  // held shared unknowns at d_i = 0.
  Point Solve(const std::vector<Eigen::MatrixXd>& H,
              const std::vector<Eigen::VectorXd>& g,
              const Eigen::MatrixXd& Htt,
              const Eigen::VectorXd& gt,
              const std::vector<bool>& held) const {
    auto scale = [](const Eigen::VectorXd& diagonal) {
      Eigen::VectorXd d(diagonal.size());
      for (Eigen::Index i = 0; i < d.size(); ++i)
        d[i] = diagonal[i] > 0 ? 1.0 / std::sqrt(diagonal[i]) : 1.0;
      return d;
    };
    const Eigen::VectorXd Dt = scale(Htt.diagonal());
    Eigen::MatrixXd S = Dt.asDiagonal() * Htt * Dt.asDiagonal();
    Eigen::VectorXd r = Dt.cwiseProduct(gt);
    const size_t segments = H.size();
    std::vector<Eigen::VectorXd> Dl(segments);
    std::vector<Eigen::LDLT<Eigen::MatrixXd>> Hll(segments);
    std::vector<Eigen::MatrixXd> Htl(segments);  // scaled
    std::vector<Eigen::VectorXd> gl(segments);   // scaled
    for (size_t s = 0; s < segments; ++s) {
      const Eigen::Index nl = H[s].rows() - k_;
      if (nl == 0) continue;
      Dl[s] = scale(H[s].diagonal().tail(nl));
      Eigen::MatrixXd ll = Dl[s].asDiagonal() * H[s].bottomRightCorner(nl, nl) *
                           Dl[s].asDiagonal();
      ll.diagonal().array() += kRegularization;
      Hll[s].compute(ll);
      Htl[s] =
          Dt.asDiagonal() * H[s].topRightCorner(k_, nl) * Dl[s].asDiagonal();
      gl[s] = Dl[s].cwiseProduct(g[s].tail(nl));
      if (k_ > 0) {
        S -= Htl[s] * Hll[s].solve(Htl[s].transpose());
        r -= Htl[s] * Hll[s].solve(gl[s]);
      }
    }
    for (int i = 0; i < k_; ++i) {
      if (!held[static_cast<size_t>(i)]) continue;
      S.row(i).setZero();
      S.col(i).setZero();
      S(i, i) = 1.0;
      r[i] = 0.0;
    }
    S.diagonal().array() += kRegularization;
    Point d;
    Eigen::VectorXd dt = Eigen::VectorXd::Zero(k_);
    if (k_ > 0) dt = -S.ldlt().solve(r);
    for (int i = 0; i < k_; ++i) {
      if (held[static_cast<size_t>(i)]) dt[i] = 0.0;
    }
    d.theta.resize(static_cast<size_t>(k_));
    for (int i = 0; i < k_; ++i)
      d.theta[static_cast<size_t>(i)] = Dt[i] * dt[i];
    d.local.resize(segments);
    for (size_t s = 0; s < segments; ++s) {
      const Eigen::Index nl = H[s].rows() - k_;
      if (nl == 0) continue;
      Eigen::VectorXd rhs = gl[s];
      if (k_ > 0) rhs += Htl[s].transpose() * dt;
      const Eigen::VectorXd dl = -Hll[s].solve(rhs);
      d.local[s].resize(static_cast<size_t>(nl));
      for (Eigen::Index q = 0; q < nl; ++q)
        d.local[s][static_cast<size_t>(q)] = Dl[s][q] * dl[q];
    }
    return d;
  }

  const std::vector<std::unique_ptr<SegmentCost>>& costs_;
  const ParameterLayout& layout_;
  const int k_, ny_, threads_;
  Eigen::Index samples_ = 0;
  std::vector<int> restart_intervals_;
  bool restartable_ = false;
  std::vector<double> lower_, upper_;
  std::vector<Prior> priors_;
};

}  // namespace

RelaxationResult GaussNewtonWithNoise(OutputErrorProblem* problem,
                                      const OutputErrorOptions& options) {
  RelaxationResult result;
  const Iteration iteration(*problem, options);
  const double N = iteration.samples();
  // Restarts are a shooting method: not with multiple shooting off.
  bool may_restart = iteration.restartable() &&
                     options.multiple_shooting != MultipleShootingMode::kNever;
  Point u{problem->shared(), problem->local()};
  // L at u (c_merit), which decides every step, from the simulation that
  // tried u: with doubles, or with Jets where its sums were wanted too (at
  // the start, and where Linearize tried a point). The step comes from the
  // sums of the simulation with Jets at u (c_linear: c_merit up to rounding).
  Eigen::VectorXd c_merit, c_linear;
  // The residuals of the whole record at u from a simulation with doubles,
  // for OutputErrorProblem::AdoptResiduals; empty when none ran at u.
  std::vector<Eigen::MatrixXd> residuals_at_u;
  std::vector<SegmentSums> sums;
  if (!iteration.Linearize(u, false, &sums, &c_linear)) {
    result.termination = FitTermination::kFailure;
    result.message = "the simulation from the start values is not finite";
    return result;
  }
  c_merit = c_linear;
  double merit = iteration.Merit(u, c_merit);
  bool restarted = false;
  int restarted_iterations = 0;
  // The plain L at the iterate where the start phase last stood.
  double plain_merit = merit;
  bool linearized = true;
  bool full_step_taken = false;  // by the iteration before
  for (int it = 0; it < options.max_relaxations && linearized; ++it) {
    double predicted = 0;
    const Point d = iteration.Step(u, sums, c_linear, &predicted);
    const bool last = !restarted && 2.0 * predicted / N < options.convergence;
    RelaxationStep record;
    record.solver_iterations = 1;
    ++result.solver_iterations;
    ++result.relaxations;
    restarted_iterations += restarted;
    // Halve until L decreases (the last step: until it does not increase).
    const double before = merit;
    Eigen::VectorXd c_new;
    Point next;
    bool accepted = false;
    double alpha = 1.0, full_step_ratio = 0.0;
    // In the start phase the plain L at the iterate decides whether the phase
    // ends: with a spare thread, that of the full step is simulated beside
    // its restarted trial (the same numbers as after it).
    Eigen::VectorXd c_plain_ahead;
    std::optional<bool> plain_ahead;
    // The full step tried with Jets. On the plain likelihood, after a full
    // step was taken, the next full step is nearly always taken too: its
    // simulation with Jets then gives L at the trial point and the sums of
    // the next iteration at once, one simulation with doubles less. Not for
    // the last step (no sums are needed after it), nor in the first
    // iteration, which may open the start phase.
    const bool speculate = full_step_taken && !restarted && !last;
    std::vector<SegmentSums> trial_sums;
    std::vector<Eigen::MatrixXd> trial_residuals;
    for (int h = 0; h <= kMaxHalvings && !accepted; ++h, alpha *= 0.5) {
      next = iteration.Advance(u, d, alpha);
      bool finite = false;
      if (h == 0 && speculate) {
        finite = iteration.Linearize(next, false, &trial_sums, &c_new);
      } else if (h == 0 && restarted && iteration.spare_thread()) {
        bool ahead = false;
        ParallelFor(2, 2, [&](int i) {
          if (i == 0) {
            finite = iteration.Costs(next, true, &c_new);
          } else {
            ahead = iteration.Costs(next, false, &c_plain_ahead);
          }
        });
        plain_ahead = ahead;
      } else {
        finite = iteration.Costs(next, restarted, &c_new,
                                 restarted ? nullptr : &trial_residuals);
      }
      if (finite) {
        const double m = iteration.Merit(next, c_new);
        accepted = last ? m <= merit : m < merit;
        if (h == 0 && predicted > 0) full_step_ratio = (merit - m) / predicted;
      }
      if (!accepted) ++record.rejected_steps;
    }
    if (it == 0 && options.schedule == NoiseSchedule::kAuto &&
        (last || full_step_ratio >= kNonlinear)) {
      // kAuto: the whole-record simulation is near-linear along the first
      // step (or the start has converged): the relaxation's region. Declined,
      // the problem's values untouched; the sums at them, the relaxation's
      // first Jacobian, are handed over (the same numbers its first
      // evaluation would form: one simulation with Jets less).
      for (size_t s = 0; s < sums.size(); ++s) {
        problem->AdoptSums(static_cast<int>(s), std::move(sums[s].A),
                           std::move(sums[s].b), std::move(sums[s].c));
      }
      return RelaxationResult();
    }
    // Accepted at the full step tried with Jets: its sums are those at u.
    const bool trial_linearized =
        speculate && accepted && record.rejected_steps == 0;
    if (accepted) {
      u = std::move(next);
      c_merit = c_new;
      merit = iteration.Merit(u, c_merit);
      residuals_at_u = std::move(trial_residuals);
    }
    full_step_taken = accepted && record.rejected_steps == 0;
    record.cost = 0.5 * N * (c_merit.array() / c_linear.array()).sum();
    record.det_r = (c_merit / N).prod();
    result.history.push_back(record);
    if (last) {
      result.termination = FitTermination::kConverged;
      result.message = "the Gauss-Newton step changes det(R) by " +
                       FormatNumber("%.2e", 2.0 * predicted / N) + " < " +
                       FormatNumber("%.1e", options.convergence) +
                       " (R re-estimated at each of " +
                       std::to_string(result.solver_iterations) + " iterations";
      if (restarted_iterations > 0) {
        result.message += "; " + std::to_string(restarted_iterations) +
                          " on the simulation restarted from the measured "
                          "states every " +
                          FormatNumber("%.3g", options.restart_interval_s) +
                          " s";
      }
      result.message += ")";
      break;
    }
    if (!restarted && may_restart && full_step_ratio < kNonlinear) {
      // The whole-record simulation is far from linear along the step (the
      // full step failed, or achieved less than kNonlinear of its predicted
      // decrease): the start phase, once, where the restarted simulation
      // fits better.
      // Tried with Jets: the phase nearly always begins, and its first sums
      // are then at hand.
      may_restart = false;
      std::vector<SegmentSums> restarted_sums;
      Eigen::VectorXd c_restarted;
      if (iteration.Linearize(u, true, &restarted_sums, &c_restarted) &&
          iteration.Merit(u, c_restarted) < merit) {
        restarted = true;
        plain_merit = merit;
        c_merit = c_restarted;
        merit = iteration.Merit(u, c_merit);
        sums = std::move(restarted_sums);
        c_linear = c_restarted;
        continue;
      }
    } else if (restarted) {
      // Leave the start phase where the whole record fits at least as well,
      // or where the step improved its fit at least as much as the restarted
      // one's (the long simulation no longer drifts away as theta moves), or
      // where the phase stalled or took its share of iterations.
      Eigen::VectorXd c_plain;
      const bool at_full_step = accepted && record.rejected_steps == 0;
      const bool finite = at_full_step && plain_ahead
                              ? *plain_ahead
                              : iteration.Costs(u, false, &c_plain);
      if (at_full_step && plain_ahead) c_plain = c_plain_ahead;
      const double plain_new = finite ? iteration.Merit(u, c_plain)
                                      : std::numeric_limits<double>::infinity();
      if (finite &&
          (!accepted || restarted_iterations >= kMaxRestartedIterations ||
           plain_new <= merit || plain_merit - plain_new >= before - merit)) {
        restarted = false;
        c_merit = c_plain;
        merit = plain_new;
      } else if (!accepted) {
        break;  // no decrease, and the plain simulation is not finite here
      }
      plain_merit = plain_new;
    } else if (!accepted) {
      result.termination = FitTermination::kNoConvergence;
      result.message = "no decrease of det(R) along the Gauss-Newton step";
      break;
    }
    if (trial_linearized && !restarted) {
      sums = std::move(trial_sums);
      c_linear = c_merit;  // the trial's, kept as u's
    } else {
      linearized = iteration.Linearize(u, restarted, &sums, &c_linear);
    }
  }
  if (result.termination != FitTermination::kConverged &&
      result.message.empty()) {
    result.message = "no convergence within " +
                     std::to_string(result.solver_iterations) +
                     " Gauss-Newton iterations";
  }
  problem->SetValues(u.theta, u.local);
  if (restarted && !iteration.Costs(u, false, &c_merit, &residuals_at_u)) {
    c_merit = c_linear;
    residuals_at_u.clear();
  }
  if (!residuals_at_u.empty())
    problem->AdoptResiduals(std::move(residuals_at_u));
  result.noise_variance = c_merit / N;
  for (Eigen::Index j = 0; j < result.noise_variance.size(); ++j) {
    if (!(result.noise_variance[j] > 0)) result.noise_variance[j] = 1e-12;
  }
  problem->SetNoiseVariance(result.noise_variance);
  return result;
}

NoiseSchedule ScheduleOf(const OutputErrorProblem& problem,
                         const OutputErrorOptions& options,
                         bool continuity) {
  if (continuity || !options.estimate_noise ||
      options.robust_loss != RobustLoss::kNone ||
      options.schedule == NoiseSchedule::kRelaxation)
    return NoiseSchedule::kRelaxation;
  if (options.schedule == NoiseSchedule::kGaussNewton)
    return NoiseSchedule::kGaussNewton;
  const Iteration iteration(problem, options);
  if (!iteration.restartable() ||
      options.multiple_shooting == MultipleShootingMode::kNever)
    return NoiseSchedule::kRelaxation;
  return NoiseSchedule::kGaussNewton;
}

RelaxationResult IterateThetaAndNoise(OutputErrorProblem* problem,
                                      const OutputErrorOptions& options,
                                      bool continuity) {
  if (ScheduleOf(*problem, options, continuity) != NoiseSchedule::kGaussNewton)
    return RelaxNoise(problem, options);
  RelaxationResult gauss_newton = GaussNewtonWithNoise(problem, options);
  if (gauss_newton.solver_iterations == 0) return RelaxNoise(problem, options);
  if (gauss_newton.termination == FitTermination::kConverged)
    return gauss_newton;
  // The relaxation from the last iterate.
  RelaxationResult relaxed = RelaxNoise(problem, options);
  relaxed.message += " (relaxation after " +
                     std::to_string(gauss_newton.solver_iterations) +
                     " Gauss-Newton iterations with R re-estimated at each: " +
                     gauss_newton.message + ")";
  relaxed.solver_iterations += gauss_newton.solver_iterations;
  relaxed.relaxations += gauss_newton.relaxations;
  gauss_newton.history.insert(gauss_newton.history.end(),
                              relaxed.history.begin(), relaxed.history.end());
  relaxed.history = std::move(gauss_newton.history);
  return relaxed;
}

}  // namespace flightid::internal
