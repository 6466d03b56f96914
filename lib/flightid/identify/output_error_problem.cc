// Set-up of output error (flightid/identify/internal/output_error_core.h):
// the unknowns, one residual block per segment on [shared | its own], the
// bounds, priors and continuity blocks, and the solver that eliminates the
// per-segment blocks.
#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "flightid/core/error.h"
#include "flightid/identify/internal/output_error_core.h"
#include "flightid/identify/internal/robust_loss.h"

namespace flightid::internal {

std::optional<std::string> StartDivergence(const Experiment& e,
                                           const ParameterSet& start,
                                           InputInterpolation interpolation,
                                           bool envelope) {
  const ParameterLayout layout(e, start);
  SharedProblem shared;
  shared.model = e.model.get();
  shared.outputs = e.fit_outputs;
  shared.interpolation = interpolation;
  shared.parameter_values = layout.parameters().ModelValues();
  shared.free_parameters = layout.shared();
  shared.shifts = e.shifts;
  const std::vector<double> theta = layout.SharedStart();
  const std::vector<std::vector<double>> local = layout.LocalStart();
  for (int s = 0; s < layout.num_segments(); ++s) {
    const Segment& seg = e.segments[static_cast<size_t>(s)];
    const SegmentCost cost(&shared, &seg, layout.segment(s));
    const int bad = cost.FirstNonFiniteSample(
        theta.data(), local[static_cast<size_t>(s)].data(), envelope);
    if (bad >= 0) {
      return e.model->definition().file + ": segment " + seg.name + " (" +
             seg.file +
             "): the simulation with the start values diverges (non-finite "
             "state or output) at t = " +
             FormatNumber("%.4g", seg.time[static_cast<size_t>(bad)]) +
             " s; give start values closer to the aircraft (an "
             "equation-error fit gives them) or check the model's signs and "
             "divisions";
    }
  }
  return std::nullopt;
}

namespace {
ceres::Problem::Options ProblemOptions(ceres::EvaluationCallback* callback) {
  ceres::Problem::Options o;
  o.cost_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  o.evaluation_callback = callback;
  return o;
}
}  // namespace

void OutputErrorProblem::ParallelSegments::PrepareForEvaluation(
    bool evaluate_jacobians, bool /*new_evaluation_point*/) {
  // The sums (with Jets) or, for a trial step, the cost alone (one
  // simulation with doubles) of every segment at once; Ceres then only
  // combines them, in order, on its one thread. Ceres has copied the point
  // into theta_ and the local blocks.
  const auto& compressed = problem_->compressed_;
  if (threads <= 1 || compressed.size() < 2) return;
  // A failed simulation leaves its cache invalid or failed; Evaluate then
  // reports it to Ceres.
  ParallelFor(static_cast<int>(compressed.size()), threads, [&](int s) {
    const CompressedSegmentCost& c = *compressed[static_cast<size_t>(s)];
    const double* local = problem_->local_blocks_[static_cast<size_t>(s)];
    if (evaluate_jacobians) {
      c.Prepare(problem_->theta_.data(), local);
    } else {
      c.PrepareCost(problem_->theta_.data(), local);
    }
  });
}

OutputErrorProblem::OutputErrorProblem(const Experiment& e,
                                       const ParameterSet& start,
                                       const OutputErrorOptions& options,
                                       const Continuity& continuity)
    : experiment_(e),
      layout_(e, start),
      problem_(ProblemOptions(&parallel_segments_)),
      solver_(options.solver),
      options_(options),
      robust_(options.robust_loss != RobustLoss::kNone) {
  if (e.segments.empty())
    throw InputError(e.spec.path, 0, 0, "no data segments to fit");
  const int ny = static_cast<int>(e.fit_outputs.size());
  // Unknowns: the free model parameters (shared), then per segment its free
  // initial states and output biases.
  shared_problem_.model = e.model.get();
  shared_problem_.outputs = e.fit_outputs;
  shared_problem_.interpolation = options.interpolation;
  shared_problem_.parameter_values = layout_.parameters().ModelValues();
  shared_problem_.free_parameters = layout_.shared();
  shared_problem_.shifts = e.shifts;
  theta_ = layout_.SharedStart();
  local_ = layout_.LocalStart();
  size_t local_size = 0;
  for (const auto& l : local_) local_size += l.size();
  local_storage_.resize(local_size);
  local_size = 0;
  for (const auto& l : local_) {
    local_blocks_.push_back(l.empty() ? nullptr
                                      : local_storage_.data() + local_size);
    local_size += l.size();
  }
  CopyLocalToBlocks();
  const int k = layout_.num_shared();
  const int local_total = layout_.num_local_total();
  if (k + local_total == 0)
    throw InputError(e.spec.path, 0, 0,
                     "nothing to estimate: every parameter is fixed");
  weights_ =
      std::make_shared<std::vector<double>>(static_cast<size_t>(ny), 1.0);
  for (int s = 0; s < layout_.num_segments(); ++s) {
    costs_.push_back(std::make_unique<SegmentCost>(
        &shared_problem_, &e.segments[static_cast<size_t>(s)],
        layout_.segment(s), weights_));
  }
  // Fewer segments than threads: each segment's sensitivities on the
  // threads the segments leave (SegmentCost::set_column_threads).
  const int threads = std::max(1, options.solver.num_threads);
  for (auto& cost : costs_) {
    root_weights_.push_back(std::make_shared<std::vector<double>>(
        static_cast<size_t>(cost->num_residuals()), 1.0));
    if (robust_) cost->set_sample_weights(root_weights_.back());
    if (static_cast<int>(costs_.size()) < threads)
      cost->set_column_threads(threads);
  }

  auto ordering = std::make_shared<ceres::ParameterBlockOrdering>();
  // Each segment enters Ceres in square-root information form: p + 1
  // residuals instead of samples x outputs (segment_cost.h).
  for (size_t s = 0; s < costs_.size(); ++s) {
    std::vector<double*> blocks;
    if (k > 0) blocks.push_back(theta_.data());
    if (!local_[s].empty()) {
      blocks.push_back(local_blocks_[s]);
      ordering->AddElementToGroup(local_blocks_[s], 0);
    }
    // A segment with no more samples than unknowns (the pieces of multiple
    // shooting) keeps its sums for the current output weights only: its
    // per-output sums, or its rows (which Ceres' sparse LM copies once more),
    // would be the largest part of the fit's memory.
    compressed_.push_back(std::make_unique<CompressedSegmentCost>(
        costs_[s].get(), e.segments[s].samples() <= costs_[s]->num_unknowns()));
    problem_.AddResidualBlock(compressed_.back().get(), nullptr, blocks);
  }
  for (const auto& [a, b] : continuity.pairs) {
    auto* cost = new ceres::DynamicAutoDiffCostFunction<ContinuityFunctor, 8>(
        new ContinuityFunctor(
            &shared_problem_, &e.segments[static_cast<size_t>(a)],
            costs_[static_cast<size_t>(a)]->layout(),
            &e.segments[static_cast<size_t>(b)],
            costs_[static_cast<size_t>(b)]->layout(), continuity.weights));
    owned_.emplace_back(cost);
    std::vector<double*> blocks;
    if (k > 0) {
      cost->AddParameterBlock(k);
      blocks.push_back(theta_.data());
    }
    cost->AddParameterBlock(
        static_cast<int>(local_[static_cast<size_t>(a)].size()));
    cost->AddParameterBlock(
        static_cast<int>(local_[static_cast<size_t>(b)].size()));
    blocks.push_back(local_blocks_[static_cast<size_t>(a)]);
    blocks.push_back(local_blocks_[static_cast<size_t>(b)]);
    cost->SetNumResiduals(static_cast<int>(continuity.weights.size()));
    other_blocks_.push_back(problem_.AddResidualBlock(cost, nullptr, blocks));
  }
  if (k > 0) {
    ordering->AddElementToGroup(theta_.data(), 1);
    for (int i = 0; i < k; ++i) {
      const Parameter& p = layout_.SharedUnknown(i);
      if (p.lower) problem_.SetParameterLowerBound(theta_.data(), i, *p.lower);
      if (p.upper) problem_.SetParameterUpperBound(theta_.data(), i, *p.upper);
      if (p.prior_mean) {
        owned_.push_back(
            std::make_unique<PriorCost>(k, i, *p.prior_mean, *p.prior_sigma));
        other_blocks_.push_back(problem_.AddResidualBlock(
            owned_.back().get(), nullptr, theta_.data()));
      }
    }
  }
  if (!continuity.pairs.empty()) {
    // Continuity couples the pieces' blocks: no independent set to eliminate
    // first.
    solver_.linear_solver_type = ceres::SPARSE_NORMAL_CHOLESKY;
  } else if (local_total > 0) {
    solver_.linear_solver_type =
        e.segments.size() > 20 ? ceres::SPARSE_SCHUR : ceres::DENSE_SCHUR;
    solver_.linear_solver_ordering = ordering;
  }
}

std::vector<Eigen::MatrixXd> OutputErrorProblem::Residuals() const {
  if (adopted_residuals_ && adopted_residuals_->theta == theta_ &&
      adopted_residuals_->local == local_)
    return adopted_residuals_->residuals;
  std::vector<Eigen::MatrixXd> out(costs_.size());
  ParallelFor(static_cast<int>(costs_.size()), options_.solver.num_threads,
              [&](int s) {
                const size_t q = static_cast<size_t>(s);
                out[q] = costs_[q]->Residuals(theta_.data(), local_[q].data());
              });
  return out;
}

void OutputErrorProblem::AdoptResiduals(
    std::vector<Eigen::MatrixXd> residuals) {
  FLIGHTID_CHECK(residuals.size() == costs_.size());
  adopted_residuals_ = AdoptedResiduals{theta_, local_, std::move(residuals)};
}

void OutputErrorProblem::SetValues(
    const std::vector<double>& shared,
    const std::vector<std::vector<double>>& local) {
  // In place: Ceres holds the addresses of these blocks.
  FLIGHTID_CHECK(shared.size() == theta_.size() &&
                 local.size() == local_.size());
  std::copy(shared.begin(), shared.end(), theta_.begin());
  for (size_t s = 0; s < local_.size(); ++s) {
    FLIGHTID_CHECK(local[s].size() == local_[s].size());
    std::copy(local[s].begin(), local[s].end(), local_[s].begin());
  }
}

void OutputErrorProblem::SetNoiseVariance(const Eigen::VectorXd& R) {
  FLIGHTID_DCHECK(R.size() == static_cast<Eigen::Index>(weights_->size()));
  for (Eigen::Index j = 0; j < R.size(); ++j)
    (*weights_)[static_cast<size_t>(j)] = 1.0 / std::sqrt(R[j]);
}

void OutputErrorProblem::Solve(const ceres::Solver::Options& options,
                               ceres::Solver::Summary* summary) {
  // The segments in parallel through the evaluation callback, Ceres on one
  // thread: the same bits on any number of threads.
  ceres::Solver::Options serial = options;
  parallel_segments_.threads = options.num_threads;
  serial.num_threads = 1;
  CopyLocalToBlocks();
  ceres::Solve(serial, &problem_, summary);
  for (size_t s = 0; s < local_.size(); ++s) {
    if (local_blocks_[s])
      std::copy(local_blocks_[s], local_blocks_[s] + local_[s].size(),
                local_[s].begin());
  }
}

void OutputErrorProblem::AdoptSums(int s,
                                   std::vector<Eigen::MatrixXd> A,
                                   std::vector<Eigen::VectorXd> b,
                                   std::vector<double> c) {
  const size_t i = static_cast<size_t>(s);
  compressed_[i]->AdoptSums(theta_.data(), local_[i].data(), std::move(A),
                            std::move(b), std::move(c));
}

void OutputErrorProblem::CopyLocalToBlocks() {
  for (size_t s = 0; s < local_.size(); ++s)
    std::copy(local_[s].begin(), local_[s].end(), local_blocks_[s]);
}

double OutputErrorProblem::Reweight(
    const std::vector<Eigen::MatrixXd>& residuals, const Eigen::VectorXd& R) {
  const double low =
      UpdateRobustWeights(options_, residuals, R, &root_weights_);
  for (auto& c : compressed_) c->Invalidate();
  return low;
}

Eigen::VectorXd OutputErrorProblem::NoiseVariance(
    const std::vector<Eigen::MatrixXd>& residuals) const {
  return robust_ ? WeightedVariance(residuals, root_weights_)
                 : PooledVariance(residuals);
}

std::vector<double*> OutputErrorProblem::ParameterBlocks() {
  std::vector<double*> blocks;
  if (!theta_.empty()) blocks.push_back(theta_.data());
  CopyLocalToBlocks();
  for (double* l : local_blocks_) {
    if (l) blocks.push_back(l);
  }
  return blocks;
}

}  // namespace flightid::internal
