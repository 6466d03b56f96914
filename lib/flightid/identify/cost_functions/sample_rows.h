// Where the sensitivities of a time-domain cost go, sample by sample.
//
// Output error (segment_cost.h) and filter error (filter_cost.h) both run a
// simulation, or a filter, in ceres::Jet and produce, at each sample k, the ny
// residuals r_k and their derivatives on the unknowns. What is made of those
// rows is the same for both and lives here:
//   - BlockRows: the rows into Ceres' residual and Jacobian blocks (the plain
//     least-squares form);
//   - ColumnRows: the Jacobian by output and unknown (the per-output
//     information matrices of the Cramer-Rao bounds);
//   - NormalSums: A = sum g g^T, b = sum g r, c = sum r^2, accumulated in
//     blocks of samples by rank-k updates (the square-root information form,
//     Bierman 1977, ch. 5; Maine & Iliff's data compression), never the
//     m x p Jacobian;
//   - SquareRootInformationResiduals: the p + 1 residuals [R^-T b ; |r_perp|]
//     with Jacobian [R ; 0] that give Levenberg-Marquardt the steps of the m
//     original rows (segment_cost.h has the algebra).
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <atomic>
#include <cmath>
#include <memory>
#include <type_traits>
#include <utility>
#include <vector>

#include "flightid/core/parallel_for.h"

namespace flightid {

// Receives the simulated rows of one sample k: the ny unweighted residuals
// (first chunk only, else null) and d(residual)/d(unknown) for the unknown
// columns [c0, c1), row-major ny x (c1 - c0).
class SampleRows {
 public:
  virtual ~SampleRows() = default;
  virtual void Sample(int k,
                      int c0,
                      int c1,
                      const double* residuals,
                      const double* derivatives) = 0;
};

// The factor on residual row k * ny + j: w_j (per output) times s_row (per
// row: the robust IRLS weights); an absent vector is all ones.
struct RowWeights {
  const std::vector<double>* output = nullptr;
  const std::vector<double>* row = nullptr;

  double operator()(int row_index, int j) const {
    return (output ? (*output)[static_cast<size_t>(j)] : 1.0) *
           (row ? (*row)[static_cast<size_t>(row_index)] : 1.0);
  }
};

// The Jacobian by output and unknown: columns[j][c][k] = d r_j,k / du_c.
using SensitivityColumns = std::vector<std::vector<std::vector<double>>>;

// Weighted rows into Ceres' blocks [shared] (the first `shared` unknowns) and
// [local] (the rest), either of which may be null (a constant block). With
// shared = every unknown, one row-major matrix on all of them.
class BlockRows : public SampleRows {
 public:
  BlockRows(int ny,
            int shared,
            int local,
            RowWeights weights,
            double* residuals,
            double* shared_block,
            double* local_block)
      : ny_(ny),
        shared_(shared),
        local_(local),
        weights_(weights),
        residuals_(residuals),
        shared_block_(shared_block),
        local_block_(local_block) {}

  void Sample(int k,
              int c0,
              int c1,
              const double* residuals,
              const double* derivatives) override;

 private:
  const int ny_, shared_, local_;
  const RowWeights weights_;
  double* residuals_;
  double* shared_block_;
  double* local_block_;
};

// Weighted rows into SensitivityColumns (ny x unknowns x samples).
class ColumnRows : public SampleRows {
 public:
  ColumnRows(int ny,
             int unknowns,
             int samples,
             RowWeights weights,
             SensitivityColumns* columns);

  void Sample(int k,
              int c0,
              int c1,
              const double* residuals,
              const double* derivatives) override;

 private:
  const int ny_;
  const RowWeights weights_;
  SensitivityColumns& columns_;
};

// The normal sums of the weighted rows, per fitted output (`per_output`: the
// output weights are applied later, so one accumulation serves several
// relaxation passes) or of all outputs together: A_g = sum g g^T (lower
// triangle), b_g = sum g r, c_g = sum r^2. The rows of up to kBlock samples
// are gathered and added by one rank-k update (a BLAS-3 product instead of
// one outer product per row). Every Sample() must carry all p columns (one
// chunk: AccumulateRows takes care of larger problems); call Flush() after
// the last one.
class NormalSums : public SampleRows {
 public:
  static constexpr int kBlock = 64;

  NormalSums(int ny,
             int p,
             int samples,
             bool per_output,
             RowWeights weights,
             std::vector<Eigen::MatrixXd>* A,
             std::vector<Eigen::VectorXd>* b,
             std::vector<double>* c);

  void Sample(int k,
              int c0,
              int c1,
              const double* residuals,
              const double* derivatives) override;
  void Flush();

 private:
  const int ny_;
  const bool per_output_;
  const RowWeights weights_;
  std::vector<Eigen::MatrixXd>& A_;
  std::vector<Eigen::VectorXd>& b_;
  std::vector<double>& c_;
  std::vector<Eigen::MatrixXd> G_;  // p x (block columns) per group
  std::vector<Eigen::VectorXd> r_;
  int filled_ = 0;  // samples since the last Flush
  int block_ = kBlock;
};

// Feeds `sums` every sample of `simulate_rows(SampleRows*)` (a cost's
// SimulateRows on m residual rows of ny outputs and p unknowns). Past 32
// unknowns the simulation comes in chunks of columns (one Jet each), so the
// rows are formed whole first, the one case that stores them.
template <typename SimulateRows>
bool AccumulateRows(
    int ny, int p, int m, SimulateRows&& simulate_rows, NormalSums* sums) {
  if (p <= 32) {
    if (!simulate_rows(static_cast<SampleRows*>(sums))) return false;
  } else {
    std::vector<double> r(static_cast<size_t>(m)),
        J(static_cast<size_t>(m) * static_cast<size_t>(p));
    BlockRows rows(ny, p, 0, RowWeights{}, r.data(), J.data(), nullptr);
    if (!simulate_rows(static_cast<SampleRows*>(&rows))) return false;
    for (int k = 0; k < m / ny; ++k)
      sums->Sample(k, 0, p, r.data() + k * ny,
                   J.data() + static_cast<size_t>(k) * static_cast<size_t>(ny) *
                                  static_cast<size_t>(p));
  }
  sums->Flush();
  return true;
}

// One segment's sensitivities on two threads: two simulations of the same
// rows, one seeding the unknown columns [0, h), the other [h, p), each in a
// Jet of about half the width. Every Jet operation is elementwise in the
// derivative part, so each column comes out the same to the bit as from one
// simulation of all columns; only the values are computed twice, and a Jet
// of half the width costs a little over half as much per operation. The
// second simulation's rows pass through a ring buffer to the first's thread,
// which hands each whole row, in order, to `sink`: any SampleRows receives
// exactly what one simulation would have given it. The buffer holds the
// whole record up to kRingBytes (8 MB: 10^5 samples of 10 derivatives on one
// output), so the two simulations rarely wait for each other even when the
// machine has more threads to run than cores. Each side tells the other its
// progress every kPublish samples, on a cache line of its own: a sample of a
// small model takes about 100 ns, as long as moving a line between cores.
class SplitRows {
 public:
  static constexpr size_t kRingBytes = size_t{8} << 20;
  static constexpr int kPublish = 32;

  SplitRows(int ny, int p, int h, int samples, SampleRows* sink);

  // The rows of the two simulations: the front (columns [0, h), with the
  // residuals) on the thread that owns the sink, the back ([h, p)) on the
  // other.
  SampleRows* front() { return &front_; }
  SampleRows* back() { return &back_; }
  // Each simulation's end (its result); the other side then stops waiting.
  void EndFront(bool ok);
  void EndBack(bool ok);
  // Whether every row reached the sink.
  bool ok() const;

 private:
  class Front : public SampleRows {
   public:
    explicit Front(SplitRows* split) : split_(split) {}
    void Sample(
        int k, int c0, int c1, const double* r, const double* d) override;

   private:
    SplitRows* split_;
  };
  class Back : public SampleRows {
   public:
    explicit Back(SplitRows* split) : split_(split) {}
    void Sample(
        int k, int c0, int c1, const double* r, const double* d) override;

   private:
    SplitRows* split_;
  };

  const int ny_, p_, h_, ring_samples_;
  SampleRows* sink_;
  Front front_{this};
  Back back_{this};
  // ring_samples_ x ny x (p - h), not zeroed (only written slots are read)
  std::unique_ptr<double[]> ring_;
  std::vector<double> row_;  // ny x p, one whole row
  // Written by the back: rows in the buffer (every kPublish, and at its end).
  alignas(64) std::atomic<int> produced_{0};
  // Written by the front: rows taken from it (likewise).
  alignas(64) std::atomic<int> consumed_{0};
  alignas(64) std::atomic<bool> front_ended_{false}, back_ended_{false};
  // Each side's own counts, and what it last read of the other's.
  alignas(64) int written_ = 0, seen_consumed_ = 0;
  alignas(64) int taken_ = 0, seen_produced_ = 0;
  bool front_ok_ = false, back_ok_ = false, lost_ = false;
};

// The rows of `simulate(SampleRows*, c0, c1)` (one simulation seeding the
// unknown columns [c0, c1)) of `samples` samples on ny outputs and p unknowns
// into `sink`: with `threads` >= 2, p >= 8 and a pool worker free, as two
// half-width simulations at once (SplitRows), else as one.
template <typename SimulateColumns>
bool SimulateRowsOnThreads(int ny,
                           int p,
                           int samples,
                           int threads,
                           SimulateColumns&& simulate,
                           SampleRows* sink) {
  if (threads >= 2 && p >= 8 && p <= 64) {
    // The front takes the even width at or above half (the Jet widths are
    // even up to 12), and the sink's work besides.
    const int h = std::min(32, ((p + 1) / 2 + 1) / 2 * 2);
    SplitRows split(ny, p, h, samples, sink);
    // Each side ends, thrown out of or not, so that the other stops waiting.
    auto side = [&](SampleRows* rows, int c0, int c1,
                    void (SplitRows::*end)(bool)) {
      bool ok = false;
      try {
        ok = simulate(rows, c0, c1);
      } catch (...) {
        (split.*end)(false);
        throw;
      }
      (split.*end)(ok);
    };
    if (RunConcurrently(
            [&] { side(split.front(), 0, h, &SplitRows::EndFront); },
            [&] { side(split.back(), h, p, &SplitRows::EndBack); }))
      return split.ok();
  }
  return simulate(sink, 0, p);
}

// The square-root information residuals of a least-squares term with normal
// sums A = J^T J (lower triangle used), b = J^T r, c = r^T r on p = k + nl
// unknowns: residuals[0, p] = [R^-T b ; sqrt(c - |R^-T b|^2)], and when
// `jacobians` is given their Jacobian [R ; 0] into the blocks [k] and [nl]
// (either may be absent). R from a pivoted LDL^T of the unit-diagonal scaled
// A, so a singular direction (an unidentifiable parameter) gets a zero row.
void SquareRootInformationResiduals(const Eigen::MatrixXd& A,
                                    const Eigen::VectorXd& b,
                                    double c,
                                    int k,
                                    int nl,
                                    double* residuals,
                                    double** jacobians);

// The Jet width of a cost's sensitivities: f(std::integral_constant<int, N>)
// for the smallest compiled N that holds `unknowns`, in steps of two up to 12
// (the SSE2 vector of the portable build holds two doubles: a wider Jet than
// needed is wasted work in every operation), then coarser; past 32 unknowns,
// 32 (the columns in chunks, one simulation each).
//
// WithJetWidthOf<W...>: the same over the widths W... (increasing; the last
// for anything wider), for a cost that compiles fewer of them.
template <int First, int... Rest, typename F>
bool WithJetWidthOf(int unknowns, F&& f) {
  if constexpr (sizeof...(Rest) == 0) {
    return f(std::integral_constant<int, First>{});
  } else {
    if (unknowns <= First) return f(std::integral_constant<int, First>{});
    return WithJetWidthOf<Rest...>(unknowns, std::forward<F>(f));
  }
}

template <typename F>
bool WithJetWidth(int unknowns, F&& f) {
  return WithJetWidthOf<4, 6, 8, 10, 12, 16, 24, 32>(unknowns,
                                                     std::forward<F>(f));
}

// The point a compressed term's cached numbers were formed at: its shared
// unknowns, then its segment's own. The terms keep their sums and their last
// cost alone, which Ceres asks for again at the same point (a trial step
// that is then accepted, a projected line search's full step).
class EvaluationPoint {
 public:
  void Set(const double* shared, int k, const double* local, int nl) {
    shared_.assign(shared, shared + k);
    local_.assign(local, local + nl);
    valid_ = true;
  }
  void Clear() { valid_ = false; }
  bool Is(const double* shared, const double* local) const {
    return valid_ && std::equal(shared_.begin(), shared_.end(), shared) &&
           std::equal(local_.begin(), local_.end(), local);
  }

 private:
  bool valid_ = false;
  std::vector<double> shared_, local_;
};

// The cost alone as the first of a compressed term's residuals: |r| from the
// m residuals that `residuals_of(double*)` fills (one run with doubles).
template <typename ResidualsOf>
bool NormOfResiduals(int m, ResidualsOf&& residuals_of, double* residual) {
  std::vector<double> r(static_cast<size_t>(m));
  if (!residuals_of(r.data())) return false;
  double c = 0;
  for (double v : r) c += v * v;
  residual[0] = std::sqrt(c);
  return std::isfinite(c);
}

}  // namespace flightid
