// CompressedSegmentCost: output error in square-root information form (see
// segment_cost.h for the algebra).
#include <algorithm>
#include <cmath>

#include "flightid/identify/cost_functions/segment_cost.h"

namespace flightid {

CompressedSegmentCost::CompressedSegmentCost(const SegmentCost* cost,
                                             bool combine_outputs)
    : cost_(cost), combine_outputs_(combine_outputs) {
  set_num_residuals(cost->num_unknowns() + 1);
  *mutable_parameter_block_sizes() = cost->parameter_block_sizes();
}

bool CompressedSegmentCost::Accumulate(const double* theta,
                                       const double* local) const {
  Sums& s = sums_;
  s.at.Clear();
  const int p = cost_->num_unknowns(), ny = cost_->num_outputs();
  // Per output, with the robust sample weights and without the output
  // weights, which Evaluate applies.
  NormalSums sums(ny, p, cost_->segment_samples(), true,
                  cost_->row_weights(false), &s.A, &s.b, &s.c);
  if (!AccumulateRows(
          ny, p, cost_->num_residuals(),
          [&](SampleRows* rows) {
            return cost_->SimulateRows(theta, local, rows);
          },
          &sums))
    return false;
  if (combine_outputs_) {
    // One set of sums for the current output weights.
    for (int j = 0; j < ny; ++j) {
      const double w2 = std::pow(cost_->OutputWeight(j), 2);
      if (j == 0) {
        s.A[0] *= w2, s.b[0] *= w2, s.c[0] *= w2;
      } else {
        s.A[0] += w2 * s.A[static_cast<size_t>(j)];
        s.b[0] += w2 * s.b[static_cast<size_t>(j)];
        s.c[0] += w2 * s.c[static_cast<size_t>(j)];
      }
    }
    s.A.resize(1), s.b.resize(1), s.c.resize(1);
    s.A.shrink_to_fit(), s.b.shrink_to_fit(), s.c.shrink_to_fit();
  }
  s.at.Set(theta, cost_->num_shared(), local, cost_->layout().size());
  return true;
}

void CompressedSegmentCost::AdoptSums(const double* theta,
                                      const double* local,
                                      std::vector<Eigen::MatrixXd> A,
                                      std::vector<Eigen::VectorXd> b,
                                      std::vector<double> c) const {
  if (combine_outputs_) return;
  Sums& s = sums_;
  s.A = std::move(A);
  s.b = std::move(b);
  s.c = std::move(c);
  s.at.Set(theta, cost_->num_shared(), local, cost_->layout().size());
}

bool CompressedSegmentCost::Prepare(const double* theta,
                                    const double* local) const {
  if (combine_outputs_) return true;
  return HoldsSumsAt(theta, local) || Accumulate(theta, local);
}

bool CompressedSegmentCost::HoldsSumsAt(const double* theta,
                                        const double* local) const {
  return sums_.at.Is(theta, local);
}

bool CompressedSegmentCost::PrepareCost(const double* theta,
                                        const double* local) const {
  CostCache& c = cost_cache_;
  if (HoldsCostAt(theta, local)) return c.ok;
  // Sums held at this point give Evaluate the cost already.
  if (HoldsSumsAt(theta, local)) return true;
  c.at.Clear();
  c.ok = NormOfResiduals(
      cost_->num_residuals(),
      [&](double* r) {
        return cost_->WeightedResiduals(theta, local, r, true);
      },
      &c.norm);
  c.weights.resize(static_cast<size_t>(cost_->num_outputs()));
  for (int j = 0; j < cost_->num_outputs(); ++j)
    c.weights[static_cast<size_t>(j)] = cost_->OutputWeight(j);
  c.at.Set(theta, cost_->num_shared(), local, cost_->layout().size());
  return c.ok;
}

bool CompressedSegmentCost::HoldsCostAt(const double* theta,
                                        const double* local) const {
  const CostCache& c = cost_cache_;
  if (!c.at.Is(theta, local)) return false;
  for (int j = 0; j < cost_->num_outputs(); ++j) {
    if (c.weights[static_cast<size_t>(j)] != cost_->OutputWeight(j))
      return false;
  }
  return true;
}

bool CompressedSegmentCost::Evaluate(double const* const* parameters,
                                     double* residuals,
                                     double** jacobians) const {
  const int k = cost_->num_shared(), p = cost_->num_unknowns(), nl = p - k;
  const double* theta = k > 0 ? parameters[0] : nullptr;
  const double* local = cost_->Local(parameters);
  const bool cached = HoldsSumsAt(theta, local);
  std::fill(residuals, residuals + p + 1, 0.0);
  if (jacobians == nullptr && !cached) {
    // The cost alone: one simulation with doubles (or the one prepared for
    // this point); |r| as the first residual.
    if (!PrepareCost(theta, local)) return false;
    residuals[0] = cost_cache_.norm;
    return true;
  }
  if (!cached && !Accumulate(theta, local)) return false;
  // Combined sums are formed again at each evaluation (a short segment's
  // simulation is cheap) rather than kept: they hold the output weights of
  // this evaluation, and p^2 numbers per piece would stay in memory.
  struct Release {
    const CompressedSegmentCost* self;
    ~Release() {
      if (self->combine_outputs_) self->sums_ = Sums();
    }
  } release{this};
  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(p, p);
  Eigen::VectorXd b = Eigen::VectorXd::Zero(p);
  double c = 0;
  for (int j = 0; j < static_cast<int>(sums_.A.size()); ++j) {
    const double w2 =
        combine_outputs_ ? 1.0 : std::pow(cost_->OutputWeight(j), 2);
    A += w2 * sums_.A[static_cast<size_t>(j)];  // lower triangles
    b += w2 * sums_.b[static_cast<size_t>(j)];
    c += w2 * sums_.c[static_cast<size_t>(j)];
  }
  if (!std::isfinite(c)) return false;
  if (jacobians == nullptr) {
    residuals[0] = std::sqrt(c);
    return true;
  }
  SquareRootInformationResiduals(A, b, c, k, nl, residuals, jacobians);
  return true;
}

}  // namespace flightid
