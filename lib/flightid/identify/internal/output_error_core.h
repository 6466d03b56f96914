// Internal to the identify layer: the stages of the output-error estimator
// (flightid/identify/output_error.h), which plain output error, multiple
// shooting (multiple_shooting.cc) and the automatic choice between them
// (output_error.cc) share:
//
//   OutputErrorProblem   set-up: the unknowns (ParameterLayout), one residual
//                        block per segment in square-root information form,
//                        bounds, priors, continuity between pieces
//   GaussNewtonWithNoise the classic iteration: one Gauss-Newton step per
//                        estimate of R, after a start phase on the simulation
//                        restarted from the measured states (ScheduleOf
//                        chooses it or RelaxNoise)
//   RelaxNoise           the relaxation loop: Gauss-Newton for fixed R, then
//                        R = diag((1/N) sum v v^T), until det R settles
//   EstimateUncertainty  Fisher information, Cramer-Rao and colored-residual
//                        covariances, identifiability
//   SummarizeOutputError estimates, fit metrics and warnings
#pragma once

#include <ceres/ceres.h>

#include <Eigen/Core>
#include <algorithm>
#include <atomic>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "flightid/core/fit_summary.h"
#include "flightid/core/parallel_for.h"
#include "flightid/identify/cost_functions/segment_cost.h"
#include "flightid/identify/output_error.h"
#include "flightid/identify/parameter_layout.h"

namespace flightid::internal {

// Consecutive pieces (a, b) tied by continuity residuals, with one weight per
// state.
struct Continuity {
  std::vector<std::pair<int, int>> pairs;
  Eigen::VectorXd weights;
};

// Where the simulation from `start` first fails: non-finite, or (with
// `envelope`) an output more than 10 x its measured range away from the data.
// nullopt when every segment simulates; else the message names the segment,
// its file and the time.
std::optional<std::string> StartDivergence(const Experiment& experiment,
                                           const ParameterSet& start,
                                           InputInterpolation interpolation,
                                           bool envelope = true);

class OutputErrorProblem {
 public:
  // Throws InputError when there is nothing to estimate.
  OutputErrorProblem(const Experiment& experiment,
                     const ParameterSet& start,
                     const OutputErrorOptions& options,
                     const Continuity& continuity);

  const Experiment& experiment() const { return experiment_; }
  const ParameterLayout& layout() const { return layout_; }
  int num_outputs() const { return static_cast<int>(weights_->size()); }
  bool robust() const { return robust_; }

  // The unweighted residuals of every segment at the current values, samples x
  // outputs each.
  std::vector<Eigen::MatrixXd> Residuals() const;
  // The residuals at the current values, simulated outside the problem as
  // Residuals() simulates them (GaussNewtonWithNoise's last trial step):
  // Residuals() returns them while the values stay where they are.
  void AdoptResiduals(std::vector<Eigen::MatrixXd> residuals);
  // w_j = 1/sqrt(R_j).
  void SetNoiseVariance(const Eigen::VectorXd& R);
  // One Ceres solve from the current values.
  void Solve(const ceres::Solver::Options& options,
             ceres::Solver::Summary* summary);
  // Robust reweighting (IRLS) at the current residuals; returns the fraction
  // of samples weighted below 0.5.
  double Reweight(const std::vector<Eigen::MatrixXd>& residuals,
                  const Eigen::VectorXd& R);
  // The robust weighted variance of the residuals, or the pooled one.
  Eigen::VectorXd NoiseVariance(
      const std::vector<Eigen::MatrixXd>& residuals) const;

  // The solver options of this problem's structure (the linear solver that
  // eliminates the per-segment blocks).
  const ceres::Solver::Options& solver_options() const { return solver_; }

  // Moves the current values (sizes as shared() and local()).
  void SetValues(const std::vector<double>& shared,
                 const std::vector<std::vector<double>>& local);
  // Segment s's per-output sums at the current values, formed outside the
  // problem in the form of CompressedSegmentCost::AdoptSums: the next
  // evaluation there with Jacobians combines them instead of simulating.
  void AdoptSums(int s,
                 std::vector<Eigen::MatrixXd> A,
                 std::vector<Eigen::VectorXd> b,
                 std::vector<double> c);
  // The current values.
  const std::vector<double>& shared() const { return theta_; }
  const std::vector<std::vector<double>>& local() const { return local_; }
  const std::vector<std::unique_ptr<SegmentCost>>& costs() const {
    return costs_;
  }
  const std::vector<double>& output_weights() const { return *weights_; }
  // The residual blocks other than the segments' (continuity, priors), and
  // the problem, for their rows of the information matrix.
  const std::vector<ceres::ResidualBlockId>& other_blocks() const {
    return other_blocks_;
  }
  ceres::Problem& problem() { return problem_; }
  std::vector<double*> ParameterBlocks();

 private:
  const Experiment& experiment_;
  ParameterLayout layout_;
  SharedProblem shared_problem_;
  std::vector<double> theta_;
  std::vector<std::vector<double>> local_;
  // The per-segment unknowns as Ceres holds them: one array, segment after
  // segment. Ceres orders the blocks it eliminates first by their addresses
  // (a std::set of pointers), and the order of the segments in the Schur
  // complement's sums would otherwise follow the heap: results differing in
  // their last bits with what ran before in the process. local_ is copied in
  // before each solve and out after it.
  std::vector<double> local_storage_;
  std::vector<double*> local_blocks_;  // per segment; null when it has none
  void CopyLocalToBlocks();
  std::shared_ptr<std::vector<double>> weights_;
  std::vector<std::unique_ptr<SegmentCost>> costs_;
  std::vector<std::unique_ptr<CompressedSegmentCost>> compressed_;
  std::vector<std::unique_ptr<ceres::CostFunction>> owned_;
  std::vector<std::shared_ptr<std::vector<double>>> root_weights_;
  std::vector<ceres::ResidualBlockId> other_blocks_;
  // AdoptResiduals' residuals and the values they belong to.
  struct AdoptedResiduals {
    std::vector<double> theta;
    std::vector<std::vector<double>> local;
    std::vector<Eigen::MatrixXd> residuals;
  };
  std::optional<AdoptedResiduals> adopted_residuals_;
  // Evaluates the segments' sums on `threads` threads before Ceres asks for
  // the Jacobian (output_error_problem.cc), so that Ceres itself runs on one
  // thread: its parallel Schur elimination adds the blocks' contributions in
  // the order the threads arrive, and the results would vary in their last
  // bits from run to run.
  class ParallelSegments : public ceres::EvaluationCallback {
   public:
    explicit ParallelSegments(OutputErrorProblem* problem)
        : problem_(problem) {}
    void PrepareForEvaluation(bool evaluate_jacobians,
                              bool new_evaluation_point) override;
    int threads = 1;

   private:
    OutputErrorProblem* problem_;
  };
  ParallelSegments parallel_segments_{this};
  ceres::Problem problem_;
  ceres::Solver::Options solver_;
  OutputErrorOptions options_;
  bool robust_ = false;
};

struct RelaxationResult {
  FitTermination termination = FitTermination::kNoConvergence;
  std::string message;
  int relaxations = 0;
  int solver_iterations = 0;
  std::vector<RelaxationStep> history;
  Eigen::VectorXd noise_variance;
  double downweighted_fraction = 0.0;
  std::vector<std::string> warnings;
};
// A summary of `method` with the relaxation's termination, message, counts,
// history and R.
FitSummary SummaryOfRelaxation(FitMethod method,
                               const RelaxationResult& relaxation);
// One relaxation pass: the solver settings (Gauss-Newton steps from the
// start, the last pass's trust-region radius when that was smaller, loose
// tolerances while the noise still moves), the radius it leaves for the next
// pass, and its entry in the history. Output error and filter error relax
// the same way.
ceres::Solver::Options RelaxationPassOptions(
    const ceres::Solver::Options& solver, double carried_radius, bool loose);
double CarriedRadius(const ceres::Solver::Summary& s, double carried);
RelaxationStep RelaxationStepOf(const ceres::Solver::Summary& s);
// The verdict on a relaxation pass (solver summary `s`) after which the
// determinant of the noise covariance (`determinant`: "det(R)", or "det(B)
// of the innovations") changed by the relative `change`. Below
// `convergence` on a loose pass, one tight pass is to confirm it
// (kConfirm); on a tight one the relaxation has converged (kConverged, with
// its termination and message); else kNext, and on the `last` pass the
// termination and message of a relaxation that did not settle.
enum class PassVerdict { kNext, kConfirm, kConverged };
PassVerdict JudgeRelaxationPass(double change,
                                bool loose,
                                bool last,
                                int relaxations,
                                double convergence,
                                const ceres::Solver::Summary& s,
                                const std::string& determinant,
                                FitTermination* termination,
                                std::string* message);

RelaxationResult RelaxNoise(OutputErrorProblem* problem,
                            const OutputErrorOptions& options);
// NoiseSchedule::kGaussNewton (noise_gauss_newton.cc) for plain output error
// with R estimated and no robust loss. Leaves the problem at its last iterate
// with R estimated there; a termination other than kConverged means the
// relaxation should continue from there.
RelaxationResult GaussNewtonWithNoise(OutputErrorProblem* problem,
                                      const OutputErrorOptions& options);
// The schedule options.schedule asks for on this problem (kAuto resolved from
// the start values; kRelaxation where the Gauss-Newton schedule does not
// apply: a robust loss, R fixed, or `continuity` between pieces).
NoiseSchedule ScheduleOf(const OutputErrorProblem& problem,
                         const OutputErrorOptions& options,
                         bool continuity);
// The iteration on theta and R of that schedule: GaussNewtonWithNoise, and
// RelaxNoise from its end where it did not converge; or RelaxNoise.
RelaxationResult IterateThetaAndNoise(OutputErrorProblem* problem,
                                      const OutputErrorOptions& options,
                                      bool continuity);

struct Uncertainty {
  Eigen::MatrixXd covariance;        // Cramer-Rao, of the free unknowns
  Eigen::MatrixXd corrected;         // colored residuals (NaN: not done)
  std::vector<bool> unidentifiable;  // per free unknown
};
// At the current values and output weights. The residuals are those of
// OutputErrorProblem::Residuals() there (samples x outputs per segment).
Uncertainty EstimateUncertainty(OutputErrorProblem* problem,
                                const std::vector<Eigen::MatrixXd>& residuals,
                                const OutputErrorOptions& options);

// The summary of a solution: estimates (with the sigmas when `uncertainty`
// is given), R, model outputs, fit metrics, warnings.
FitSummary SummarizeOutputError(const OutputErrorProblem& problem,
                                const RelaxationResult& relaxation,
                                const std::vector<Eigen::MatrixXd>& residuals,
                                const Uncertainty* uncertainty,
                                const OutputErrorOptions& options);

// The fitted outputs and the inputs of `e`, names and display units, appended
// to `summary`.
void SetSignalNames(const Experiment& e, FitSummary* summary);
// The model outputs, the data's measured outputs minus the `residuals` (or
// the filter's innovations; samples x fitted outputs per segment), as the
// summary's segment time histories, and their fit metrics.
void SetModelOutputs(const Experiment& data,
                     const std::vector<Eigen::MatrixXd>& residuals,
                     FitSummary* summary);
// Whether an estimate lies on its bound (to 1e-9 of max(1, |value|)).
bool IsAtBound(const EstimatedParameter& estimate);
// The covariance, standard errors (Cramer-Rao; colored-residual where
// `corrected`) and identifiability of the free estimates of `summary`.
void FillUncertainty(FitSummary* summary,
                     const Uncertainty& uncertainty,
                     bool corrected);

// The warnings a reviewer must read about the free estimates of `summary`
// (its covariance filled): unidentifiable ones (for a process-noise term: no
// process noise on that state), ones at a bound, pairs correlated above
// `correlation_warning`; and, in AddConvergenceWarning, a fit that did not
// converge. Output error and filter error both end with them.
void AddEstimateWarnings(FitSummary* summary, double correlation_warning);
void AddConvergenceWarning(FitSummary* summary);

// The stages in order. With `uncertainty` false the information matrix and
// everything from it (standard errors, correlations, identifiability) are
// left out: multiple shooting's estimates are usually only the start of a
// plain fit, and its information matrix over every piece's initial state is
// the largest thing such a fit would hold. The caller has checked that the
// start simulates (StartDivergence, with the envelope test for plain output
// error and without it for multiple shooting's pieces), as each path does to
// choose the next.
FitSummary EstimateOutputErrorCore(const Experiment& experiment,
                                   const ParameterSet& start,
                                   const OutputErrorOptions& options,
                                   const Continuity& continuity,
                                   bool uncertainty = true);

// The weighted Jacobian of one segment on the columns it touches.
struct SegmentJacobian {
  std::vector<int> cols;  // global column of each block column
  // [output][block column][sample] (SegmentCost::Columns): released by
  // ColoredResidualMiddle
  std::vector<std::vector<std::vector<double>>> columns;
};
// The block of a segment with nl unknowns of its own after the k shared ones:
// its columns are [0, k) and [*column, *column + nl) of the covariance order
// [shared | local[0] | local[1] | ...]; *column moves past them.
SegmentJacobian SegmentBlock(int k, int nl, int* column);

// F += J^T J of the segment's columns (`samples` rows per output), on its
// global columns.
void AddSegmentInformation(const SegmentJacobian& segment,
                           Eigen::Index samples,
                           Eigen::MatrixXd* F);

// Morelli & Klein (1997) correction for colored residuals:
//   Cov = F^-1 [ sum_j J_j^T P_j J_j ] F^-1,   (P_j)_kl = rho_j(k - l)
// with J_j the weighted sensitivities of output j and rho_j the autocovariance
// of its weighted residuals within each segment, for lags up to `max_lag`
// (ColoredResidualProduct, by FFT): the middle term, p x p. Consumes the
// columns of `jacobians` (each is released once transformed).
Eigen::MatrixXd ColoredResidualMiddle(
    std::vector<SegmentJacobian>* jacobians,
    const std::vector<Eigen::MatrixXd>& residuals,  // samples x ny, unweighted
    const std::vector<double>& weights,             // per output
    Eigen::Index p,
    Eigen::Index max_lag,
    int threads = 1);

// The Cramer-Rao bounds of the information matrix F (AnalyzeInformation:
// rank-revealing, with the unidentifiable unknowns named) and, for lags > 0,
// their colored-residual correction F^-1 M F^-1 (ColoredResidualMiddle, which
// consumes the blocks' columns, on `threads` threads), else NaN.
Uncertainty UncertaintyOf(const Eigen::MatrixXd& F,
                          std::vector<SegmentJacobian>* blocks,
                          const std::vector<Eigen::MatrixXd>& residuals,
                          const std::vector<double>& weights,
                          int lags,
                          int threads = 1);

}  // namespace flightid::internal
