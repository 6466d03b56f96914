// CompressedSegmentCost: output error in square-root information form (see
// segment_cost.h for the algebra).
#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>

#include "flightid/identify/cost_functions/segment_cost.h"

namespace flightid {
OutputNormalSums::OutputNormalSums(const SegmentCost& cost,
                                   std::vector<Eigen::MatrixXd>* A,
                                   std::vector<Eigen::VectorXd>* b,
                                   std::vector<double>* c)
    : cost_(cost),
      ny_(cost.num_outputs()),
      p_(cost.num_unknowns()),
      A_(*A),
      b_(*b),
      c_(*c) {
  A_.assign(static_cast<size_t>(ny_), Eigen::MatrixXd::Zero(p_, p_));
  b_.assign(static_cast<size_t>(ny_), Eigen::VectorXd::Zero(p_));
  c_.assign(static_cast<size_t>(ny_), 0.0);
  // Blocks no longer than the segment (short pieces of multiple shooting).
  block_ = std::max(1, std::min(kBlock, cost.segment_samples()));
  G_.assign(static_cast<size_t>(ny_), Eigen::MatrixXd(p_, block_));
  r_.assign(static_cast<size_t>(ny_), Eigen::VectorXd(block_));
}

void OutputNormalSums::Sample(
    int k, int c0, int c1, const double* residuals, const double* derivatives) {
  // One chunk holds every unknown (SegmentCost::SimulateRows chunks only
  // past 32 unknowns; Accumulate takes those through full rows).
  const int width = c1 - c0;
  for (int j = 0; j < ny_; ++j) {
    const double s = cost_.SampleWeight(k * ny_ + j);
    auto& G = G_[static_cast<size_t>(j)];
    for (int c = 0; c < width; ++c)
      G(c0 + c, filled_) = s * derivatives[j * width + c];
    r_[static_cast<size_t>(j)][filled_] = s * residuals[j];
  }
  if (++filled_ == block_) Flush();
}

void OutputNormalSums::Flush() {
  for (int j = 0; j < ny_; ++j) {
    const auto G = G_[static_cast<size_t>(j)].leftCols(filled_);
    const auto r = r_[static_cast<size_t>(j)].head(filled_);
    A_[static_cast<size_t>(j)].selfadjointView<Eigen::Lower>().rankUpdate(G);
    b_[static_cast<size_t>(j)].noalias() += G * r;
    c_[static_cast<size_t>(j)] += r.squaredNorm();
  }
  filled_ = 0;
}

CompressedSegmentCost::CompressedSegmentCost(const SegmentCost* cost,
                                             bool combine_outputs)
    : cost_(cost), combine_outputs_(combine_outputs) {
  set_num_residuals(cost->num_unknowns() + 1);
  *mutable_parameter_block_sizes() = cost->parameter_block_sizes();
}

bool CompressedSegmentCost::Accumulate(const double* theta,
                                       const double* local) const {
  Sums& s = sums_;
  s.valid = false;
  const int p = cost_->num_unknowns(), ny = cost_->num_outputs();
  s.theta.assign(theta, theta + cost_->num_shared());
  s.local.assign(local, local + cost_->layout().size());
  OutputNormalSums sums(*cost_, &s.A, &s.b, &s.c);
  if (p <= 32) {
    if (!cost_->SimulateRows(theta, local, &sums)) return false;
  } else {
    // More unknowns than one Jet holds come in chunks of columns: form the
    // rows whole first (the one case that stores them), without the output
    // weights, which Evaluate applies.
    const int m = cost_->num_residuals();
    std::vector<double> r(static_cast<size_t>(m)),
        J(static_cast<size_t>(m) * static_cast<size_t>(p));
    if (!cost_->WeightedJacobian(theta, local, r.data(), J.data()))
      return false;
    std::vector<double> rk(static_cast<size_t>(ny)),
        gk(static_cast<size_t>(ny * p));
    for (int k = 0; k < m / ny; ++k) {
      for (int j = 0; j < ny; ++j) {
        const size_t row = static_cast<size_t>(k * ny + j);
        const double w = cost_->OutputWeight(j),
                     s_row = cost_->SampleWeight(static_cast<int>(row));
        // Sample() applies the sample weight again: divide it out too.
        const double undo = w * s_row > 0 ? 1.0 / (w * s_row) : 0.0;
        rk[static_cast<size_t>(j)] = undo * r[row];
        for (int c = 0; c < p; ++c)
          gk[static_cast<size_t>(j * p + c)] =
              undo * J[row * static_cast<size_t>(p) + static_cast<size_t>(c)];
      }
      sums.Sample(k, 0, p, rk.data(), gk.data());
    }
  }
  sums.Flush();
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
  s.valid = true;
  return true;
}

bool CompressedSegmentCost::Evaluate(double const* const* parameters,
                                     double* residuals,
                                     double** jacobians) const {
  const int k = cost_->num_shared(), p = cost_->num_unknowns(), nl = p - k;
  const double* theta = k > 0 ? parameters[0] : nullptr;
  const double* local = cost_->Local(parameters);
  const bool cached =
      sums_.valid &&
      std::equal(sums_.theta.begin(), sums_.theta.end(), theta) &&
      std::equal(sums_.local.begin(), sums_.local.end(), local);
  std::fill(residuals, residuals + p + 1, 0.0);
  if (jacobians == nullptr && !cached) {
    // The cost alone: one simulation with doubles; |r| as the first residual.
    std::vector<double> r(static_cast<size_t>(cost_->num_residuals()));
    if (!cost_->WeightedResiduals(theta, local, r.data(), true)) return false;
    double c = 0;
    for (double v : r) c += v * v;
    residuals[0] = std::sqrt(c);
    return std::isfinite(c);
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
  // With S = diag(A)^-1/2 the unit-diagonal S A S = P^T L D L^T P (pivoted
  // LDL^T: A may be singular, an unidentifiable direction); then
  // R = D^1/2 L^T P S^-1 and R^-T b = D^-1/2 L^-1 P S b. The scaling makes
  // the rank decision independent of the parameters' units.
  Eigen::VectorXd S(p);
  for (int i = 0; i < p; ++i)
    S[i] = A(i, i) > 0 ? 1.0 / std::sqrt(A(i, i)) : 1.0;
  const Eigen::MatrixXd scaled = S.asDiagonal() * A * S.asDiagonal();
  const Eigen::LDLT<Eigen::MatrixXd, Eigen::Lower> ldlt(scaled);
  const Eigen::VectorXd D = ldlt.vectorD();
  const Eigen::VectorXd y =
      ldlt.matrixL().solve(ldlt.transpositionsP() * S.cwiseProduct(b));
  const Eigen::MatrixXd PtL =
      ldlt.transpositionsP().transpose() * Eigen::MatrixXd(ldlt.matrixL());
  Eigen::MatrixXd R = Eigen::MatrixXd::Zero(p, p);
  double explained = 0;
  for (int i = 0; i < p; ++i) {
    if (!(D[i] > 1e-14)) continue;
    const double d = std::sqrt(D[i]);
    residuals[i] = y[i] / d;
    explained += residuals[i] * residuals[i];
    R.row(i) = d * PtL.col(i).transpose().cwiseQuotient(S.transpose());
  }
  residuals[p] = std::sqrt(std::max(0.0, c - explained));
  double* jt = k > 0 ? jacobians[0] : nullptr;
  double* jl = nl > 0 ? jacobians[k > 0 ? 1 : 0] : nullptr;
  for (int i = 0; i <= p; ++i) {
    for (int q = 0; q < p; ++q) {
      const double v = i < p ? R(i, q) : 0.0;
      if (q < k) {
        if (jt) jt[i * k + q] = v;
      } else if (jl) {
        jl[i * nl + q - k] = v;
      }
    }
  }
  return true;
}

}  // namespace flightid
