#include "flightid/identify/cost_functions/sample_rows.h"

#include <Eigen/Cholesky>
#include <algorithm>

namespace flightid {

void BlockRows::Sample(
    int k, int c0, int c1, const double* residuals, const double* derivatives) {
  const int width = c1 - c0;
  for (int j = 0; j < ny_; ++j) {
    const size_t row = static_cast<size_t>(k * ny_ + j);
    const double w = weights_(static_cast<int>(row), j);
    if (residuals) residuals_[row] = w * residuals[j];
    const double* g = derivatives + j * width;
    for (int c = c0; c < c1; ++c) {
      if (c < shared_) {
        if (shared_block_)
          shared_block_[row * static_cast<size_t>(shared_) +
                        static_cast<size_t>(c)] = w * g[c - c0];
      } else if (local_block_) {
        local_block_[row * static_cast<size_t>(local_) +
                     static_cast<size_t>(c - shared_)] = w * g[c - c0];
      }
    }
  }
}

SplitRows::SplitRows(int ny, int p, int h, int samples, SampleRows* sink)
    : ny_(ny),
      p_(p),
      h_(h),
      // At least 2 kPublish rows (or the record), so that the sides' reports
      // every kPublish rows always let the other go on.
      ring_samples_(std::min(
          std::max(1, samples),
          std::max(2 * kPublish,
                   static_cast<int>(std::min<size_t>(
                       kRingBytes / (sizeof(double) * static_cast<size_t>(ny) *
                                     static_cast<size_t>(std::max(1, p - h))),
                       size_t{1} << 30))))),
      sink_(sink),
      ring_(new double[static_cast<size_t>(ring_samples_) *
                       static_cast<size_t>(ny) * static_cast<size_t>(p - h)]),
      row_(static_cast<size_t>(ny) * static_cast<size_t>(p)) {}

void SplitRows::EndFront(bool ok) {
  front_ok_ = ok;
  consumed_.store(taken_, std::memory_order_release);
  front_ended_.store(true, std::memory_order_release);
}

void SplitRows::EndBack(bool ok) {
  back_ok_ = ok;
  produced_.store(written_, std::memory_order_release);
  back_ended_.store(true, std::memory_order_release);
}

bool SplitRows::ok() const {
  return front_ok_ && back_ok_ && !lost_ &&
         consumed_.load(std::memory_order_acquire) ==
             produced_.load(std::memory_order_acquire);
}

void SplitRows::Back::Sample(
    int k, int c0, int c1, const double*, const double* d) {
  SplitRows& s = *split_;
  // A slot is free once the front has passed the row ring_samples_ before
  // it; a front that ended (failed) takes nothing more.
  if (k - s.seen_consumed_ >= s.ring_samples_) {
    bool ended = false;
    SpinUntil([&] {
      s.seen_consumed_ = s.consumed_.load(std::memory_order_acquire);
      ended = s.front_ended_.load(std::memory_order_acquire);
      return k - s.seen_consumed_ < s.ring_samples_ || ended;
    });
    if (ended) return;
  }
  const size_t width = static_cast<size_t>(c1 - c0);
  std::copy(d, d + static_cast<size_t>(s.ny_) * width,
            s.ring_.get() + static_cast<size_t>(k % s.ring_samples_) *
                                static_cast<size_t>(s.ny_) * width);
  s.written_ = k + 1;
  if (s.written_ % kPublish == 0)
    s.produced_.store(s.written_, std::memory_order_release);
}

void SplitRows::Front::Sample(
    int k, int c0, int c1, const double* r, const double* d) {
  SplitRows& s = *split_;
  if (k >= s.seen_produced_) {
    bool ended = false;
    SpinUntil([&] {
      s.seen_produced_ = s.produced_.load(std::memory_order_acquire);
      ended = s.back_ended_.load(std::memory_order_acquire);
      return s.seen_produced_ > k || ended;
    });
    // The back's last count is stored before its end: read it again.
    if (ended) s.seen_produced_ = s.produced_.load(std::memory_order_acquire);
    if (k >= s.seen_produced_) {
      s.lost_ = true;  // the back ended without this row (it failed)
      return;
    }
  }
  const int front = c1 - c0, back = s.p_ - s.h_;
  const double* b = s.ring_.get() + static_cast<size_t>(k % s.ring_samples_) *
                                        static_cast<size_t>(s.ny_) *
                                        static_cast<size_t>(back);
  for (int j = 0; j < s.ny_; ++j) {
    double* out = s.row_.data() + j * s.p_;
    std::copy(d + j * front, d + (j + 1) * front, out);
    std::copy(b + j * back, b + (j + 1) * back, out + front);
  }
  s.taken_ = k + 1;
  if (s.taken_ % kPublish == 0)
    s.consumed_.store(s.taken_, std::memory_order_release);
  s.sink_->Sample(k, 0, s.p_, r, s.row_.data());
}

ColumnRows::ColumnRows(int ny,
                       int unknowns,
                       int samples,
                       RowWeights weights,
                       SensitivityColumns* columns)
    : ny_(ny), weights_(weights), columns_(*columns) {
  columns_.assign(static_cast<size_t>(ny),
                  std::vector<std::vector<double>>(
                      static_cast<size_t>(unknowns),
                      std::vector<double>(static_cast<size_t>(samples))));
}

void ColumnRows::Sample(
    int k, int c0, int c1, const double*, const double* derivatives) {
  const int width = c1 - c0;
  for (int j = 0; j < ny_; ++j) {
    const double w = weights_(k * ny_ + j, j);
    for (int c = c0; c < c1; ++c)
      columns_[static_cast<size_t>(j)][static_cast<size_t>(c)]
              [static_cast<size_t>(k)] = w * derivatives[j * width + c - c0];
  }
}

NormalSums::NormalSums(int ny,
                       int p,
                       int samples,
                       bool per_output,
                       RowWeights weights,
                       std::vector<Eigen::MatrixXd>* A,
                       std::vector<Eigen::VectorXd>* b,
                       std::vector<double>* c)
    : ny_(ny),
      per_output_(per_output),
      weights_(weights),
      A_(*A),
      b_(*b),
      c_(*c) {
  const size_t groups = per_output ? static_cast<size_t>(ny) : 1;
  A_.assign(groups, Eigen::MatrixXd::Zero(p, p));
  b_.assign(groups, Eigen::VectorXd::Zero(p));
  c_.assign(groups, 0.0);
  // Blocks no longer than the segment (short pieces of multiple shooting).
  block_ = std::max(1, std::min(kBlock, samples));
  const int columns = per_output ? block_ : block_ * ny;
  G_.assign(groups, Eigen::MatrixXd(p, columns));
  r_.assign(groups, Eigen::VectorXd(columns));
}

void NormalSums::Sample(
    int k, int c0, int c1, const double* residuals, const double* derivatives) {
  const int width = c1 - c0;
  for (int j = 0; j < ny_; ++j) {
    const size_t group = per_output_ ? static_cast<size_t>(j) : 0;
    const int column = per_output_ ? filled_ : filled_ * ny_ + j;
    const double s = weights_(k * ny_ + j, j);
    auto& G = G_[group];
    for (int c = 0; c < width; ++c)
      G(c0 + c, column) = s * derivatives[j * width + c];
    r_[group][column] = s * residuals[j];
  }
  if (++filled_ == block_) Flush();
}

void NormalSums::Flush() {
  // Nothing since the last block (a segment a multiple of the block long):
  // a rank update of depth 0 would divide by zero in Eigen's blocking
  // heuristic (SIGFPE past 45 unknowns).
  if (filled_ == 0) return;
  const int columns = per_output_ ? filled_ : filled_ * ny_;
  for (size_t g = 0; g < G_.size(); ++g) {
    const auto G = G_[g].leftCols(columns);
    const auto r = r_[g].head(columns);
    A_[g].selfadjointView<Eigen::Lower>().rankUpdate(G);
    b_[g].noalias() += G * r;
    c_[g] += r.squaredNorm();
  }
  filled_ = 0;
}

void SquareRootInformationResiduals(const Eigen::MatrixXd& A_lower,
                                    const Eigen::VectorXd& b,
                                    double c,
                                    int k,
                                    int nl,
                                    double* residuals,
                                    double** jacobians) {
  const int p = k + nl;
  const Eigen::MatrixXd A = A_lower.selfadjointView<Eigen::Lower>();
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
  if (!jacobians) return;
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
}

}  // namespace flightid
