// The cost functions of the filter-error method (filter_cost.h for the
// equations) on the filter of internal/steady_state_filter.h: with doubles for
// the cost and the relaxations, with Jets for the Jacobian.
#include "flightid/identify/cost_functions/filter_cost.h"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>
#include <limits>
#include <type_traits>
#include <utility>

#include "flightid/identify/internal/steady_state_filter.h"

namespace flightid {

namespace {

using internal::ConcentratedWeighting;
using internal::DynamicMatrix;
using internal::MultiplyAdd;
using internal::RunFilter;
using internal::ScalarValue;

// The unknowns as model parameters, initial state, biases, process-noise
// intensities q_t = F_t^2 and measurement noise.
template <typename T>
struct Unknowns {
  std::vector<T> p, x0, bias, noise, R;
};

// With doubles.
void FillUnknowns(const FilterShared& s,
                  const Segment& seg,
                  const SegmentLayout& layout,
                  const double* shared,
                  const double* local,
                  Unknowns<double>* u) {
  const int k = static_cast<int>(s.free_parameters.size());
  u->p = s.parameter_values;
  for (int i = 0; i < k; ++i)
    u->p[static_cast<size_t>(s.free_parameters[static_cast<size_t>(i)])] =
        shared[i];
  u->noise = s.noise_intensities;
  for (size_t i = 0; i < s.free_noise.size(); ++i)
    u->noise[static_cast<size_t>(s.free_noise[i])] =
        shared[static_cast<size_t>(k) + i];
  u->R.assign(s.measurement_variance.data(),
              s.measurement_variance.data() + s.measurement_variance.size());
  const size_t kr = static_cast<size_t>(k) + s.free_noise.size();
  for (size_t i = 0; i < s.free_measurement_noise.size(); ++i)
    u->R[static_cast<size_t>(s.free_measurement_noise[i])] =
        std::exp(shared[kr + i]);
  u->x0.assign(seg.initial_state.data(),
               seg.initial_state.data() + seg.initial_state.size());
  u->bias.assign(s.outputs.size(), 0.0);
  for (size_t q = 0; q < layout.free_states.size(); ++q)
    u->x0[static_cast<size_t>(layout.free_states[q])] = local[q];
  for (size_t q = 0; q < layout.bias_outputs.size(); ++q)
    u->bias[static_cast<size_t>(layout.bias_outputs[q])] =
        local[layout.free_states.size() + q];
}

}  // namespace

FilterSegmentCost::FilterSegmentCost(const FilterShared* shared,
                                     const Segment* segment,
                                     SegmentLayout layout)
    : shared_(shared), segment_(segment), layout_(std::move(layout)) {
  const int ny = static_cast<int>(shared->outputs.size());
  set_num_residuals(segment->samples() * ny);
  if (shared->num_shared() > 0)
    mutable_parameter_block_sizes()->push_back(shared->num_shared());
  if (layout_.size() > 0)
    mutable_parameter_block_sizes()->push_back(layout_.size());
  whitening_ = Eigen::MatrixXd::Identity(ny, ny);
  mean_input_ = segment->inputs.colwise().mean().transpose();
}

const double* FilterSegmentCost::Local(double const* const* parameters) const {
  if (layout_.size() == 0) return nullptr;
  return parameters[num_shared() > 0 ? 1 : 0];
}

bool FilterSegmentCost::Innovations(const double* shared,
                                    const double* local,
                                    Eigen::MatrixXd* innovations,
                                    FilterDiagnostics* diagnostics,
                                    Eigen::MatrixXd* predicted_states) const {
  Unknowns<double> u;
  FillUnknowns(*shared_, *segment_, layout_, shared, local, &u);
  const int ny = num_outputs();
  innovations->resize(segment_->samples(), ny);
  const int bad = RunFilter(
      *shared_, *segment_, mean_input_, u.p.data(), u.x0.data(), u.bias.data(),
      u.noise, u.R, [](const DynamicMatrix<double>&) { return true; },
      [&](Eigen::Index k, const double* nu) {
        for (int j = 0; j < ny; ++j) (*innovations)(k, j) = nu[j];
      },
      diagnostics, predicted_states);
  return bad == -1;
}

bool FilterSegmentCost::SteadyState(const double* shared,
                                    const double* local,
                                    FilterDiagnostics* diagnostics) const {
  Unknowns<double> u;
  FillUnknowns(*shared_, *segment_, layout_, shared, local, &u);
  bool solved = false;
  // The run ends where the covariance is known (the callback's false).
  RunFilter(
      *shared_, *segment_, mean_input_, u.p.data(), u.x0.data(), u.bias.data(),
      u.noise, u.R,
      [&](const DynamicMatrix<double>&) {
        solved = true;
        return false;
      },
      [](Eigen::Index, const double*) {}, diagnostics);
  return solved;
}

bool FilterSegmentCost::WhitenedResiduals(const double* shared,
                                          const double* local,
                                          double* residuals) const {
  Unknowns<double> u;
  FillUnknowns(*shared_, *segment_, layout_, shared, local, &u);
  const int ny = num_outputs();
  Eigen::MatrixXd L = whitening_;
  const int bad = RunFilter(
      *shared_, *segment_, mean_input_, u.p.data(), u.x0.data(), u.bias.data(),
      u.noise, u.R,
      [&](const DynamicMatrix<double>& B) {
        return !shared_->concentrated || ConcentratedWeighting(B, &L);
      },
      [&](Eigen::Index k, const double* nu) {
        double* r = residuals + k * ny;
        for (int j = 0; j < ny; ++j) {
          double acc = 0;
          for (int l = 0; l <= j; ++l) acc += L(j, l) * nu[l];
          r[j] = acc;
        }
      },
      nullptr);
  return bad == -1;
}

template <int N>
bool FilterSegmentCost::EvaluateWithJets(const double* shared,
                                         const double* local,
                                         SampleRows* rows,
                                         int c0,
                                         int c1,
                                         InnovationCovariance* out) const {
  using J = ceres::Jet<double, N>;
  const FilterShared& s = *shared_;
  const int ny = num_outputs(), ks = static_cast<int>(s.free_parameters.size());
  const int nl = layout_.size();
  Unknowns<double> base;
  FillUnknowns(s, *segment_, layout_, shared, local, &base);
  const Eigen::MatrixXd& L = whitening_;
  DynamicMatrix<J> W;  // the concentrated weighting of this chunk's run
  std::vector<double> r(static_cast<size_t>(ny)),
      d(static_cast<size_t>(ny * N));
  // `out` is sized by SimulateRows: the chunks (and the two threads) fill
  // their own columns.
  for (int chunk = c0; chunk < std::max(c1, c0 + 1); chunk += N) {
    auto seed = [&](double value, int column) {
      J v(value);
      if (column >= chunk && column < chunk + N) v.v[column - chunk] = 1.0;
      return v;
    };
    std::vector<J> p(base.p.size()), x0(base.x0.size()), bias(base.bias.size()),
        noise(base.noise.size()), R(base.R.size());
    for (size_t i = 0; i < p.size(); ++i) p[i] = J(base.p[i]);
    for (int i = 0; i < ks; ++i) {
      const size_t index =
          static_cast<size_t>(s.free_parameters[static_cast<size_t>(i)]);
      p[index] = seed(base.p[index], i);
    }
    for (size_t i = 0; i < noise.size(); ++i) noise[i] = J(base.noise[i]);
    for (size_t i = 0; i < s.free_noise.size(); ++i) {
      const size_t index = static_cast<size_t>(s.free_noise[i]);
      noise[index] = seed(base.noise[index], ks + static_cast<int>(i));
    }
    for (size_t i = 0; i < R.size(); ++i) R[i] = J(base.R[i]);
    const int kr = ks + static_cast<int>(s.free_noise.size());
    for (size_t i = 0; i < s.free_measurement_noise.size(); ++i) {
      using std::exp;
      const size_t j = static_cast<size_t>(s.free_measurement_noise[i]);
      R[j] = exp(seed(std::log(base.R[j]), kr + static_cast<int>(i)));
    }
    for (size_t i = 0; i < x0.size(); ++i) x0[i] = J(base.x0[i]);
    for (size_t i = 0; i < bias.size(); ++i) bias[i] = J(0.0);
    for (int q = 0; q < nl; ++q) {
      const J v = seed(local[q], s.num_shared() + q);
      if (q < static_cast<int>(layout_.free_states.size())) {
        x0[static_cast<size_t>(layout_.free_states[static_cast<size_t>(q)])] =
            v;
      } else {
        bias[static_cast<size_t>(
            layout_.bias_outputs[static_cast<size_t>(q) -
                                 layout_.free_states.size()])] = v;
      }
    }
    const int end = std::min(c1, chunk + N), width = end - chunk;
    auto sink = [&](Eigen::Index k, const J* nu) {
      for (int j = 0; j < ny; ++j) {
        J acc(0.0);
        if (s.concentrated) {
          for (int l = 0; l <= j; ++l) MultiplyAdd(W(j, l), nu[l], &acc);
        } else {
          for (int l = 0; l <= j; ++l) MultiplyAdd(L(j, l), nu[l], &acc);
        }
        r[static_cast<size_t>(j)] = acc.a;
        double* out = d.data() + j * width;
        for (int c = 0; c < width; ++c) out[c] = acc.v[c];
      }
      rows->Sample(static_cast<int>(k), chunk, end,
                   chunk == 0 ? r.data() : nullptr, d.data());
    };
    auto covariance = [&](const DynamicMatrix<J>& B) {
      if (out) {
        if (chunk == 0) {
          for (Eigen::Index i = 0; i < B.size(); ++i) out->B(i) = B(i).a;
        }
        for (Eigen::Index i = 0; i < B.size(); ++i) {
          for (int c = 0; c < width; ++c)
            out->derivatives(i, chunk + c) = B(i).v[c];
        }
      }
      return !s.concentrated || ConcentratedWeighting(B, &W);
    };
    if (RunFilter(s, *segment_, mean_input_, p.data(), x0.data(), bias.data(),
                  noise, R, covariance, sink, nullptr) != -1)
      return false;
  }
  return true;
}

bool FilterSegmentCost::SimulateRows(const double* shared,
                                     const double* local,
                                     SampleRows* rows,
                                     InnovationCovariance* covariance) const {
  if (covariance) {
    const int ny = num_outputs();
    covariance->B.resize(ny, ny);
    covariance->derivatives.resize(ny * ny, num_unknowns());
  }
  return SimulateRowsOnThreads(
      num_outputs(), num_unknowns(), segment_->samples(), column_threads_,
      [&](SampleRows* sink, int c0, int c1) {
        // The filter's Jet widths: 8, 12, 16, 24 or 32 derivative components,
        // without WithJetWidth's 4, 6 and 10. Each width instantiates the
        // filter in Jets, its Riccati solution and gain with Eigen's products
        // of Jet matrices: most of this file's compile time (93 s and 2.4 GB
        // for eight widths, 49 s and 2.1 GB for these five, Release). Each
        // derivative component's arithmetic is its own, so a wider Jet gives
        // the same numbers; its unused components cost arithmetic only (fits
        // of up to 10 unknowns, which are quick).
        return WithJetWidthOf<8, 12, 16, 24, 32>(c1 - c0, [&](auto width) {
          return EvaluateWithJets<decltype(width)::value>(shared, local, sink,
                                                          c0, c1, covariance);
        });
      },
      rows);
}

bool FilterSegmentCost::WhitenedColumns(const double* shared,
                                        const double* local,
                                        SegmentCost::Columns* columns) const {
  ColumnRows rows(num_outputs(), num_unknowns(), segment_->samples(),
                  RowWeights{}, columns);
  return SimulateRows(shared, local, &rows);
}

bool FilterSegmentCost::Evaluate(double const* const* parameters,
                                 double* residuals,
                                 double** jacobians) const {
  const int k = num_shared(), nl = layout_.size();
  const double* shared = k > 0 ? parameters[0] : nullptr;
  const double* local = Local(parameters);
  if (jacobians == nullptr) return WhitenedResiduals(shared, local, residuals);
  BlockRows rows(num_outputs(), k, nl, RowWeights{}, residuals,
                 k > 0 ? jacobians[0] : nullptr,
                 nl > 0 ? jacobians[k > 0 ? 1 : 0] : nullptr);
  return SimulateRows(shared, local, &rows);
}

namespace {

// The curvature of the concentrated weighting that Gauss-Newton misses
// (filter_cost.h). Per sample q = nu^T W^T W nu with W^T W = d B^-1,
// d = (det B)^(1/ny). For innovations of covariance c B (c the common scale)
// the expected Hessian of q is, with G_u = B^-1 dB/du,
//   c d [tr(G_u G_v) - tr G_u tr G_v / ny]
// (the Fisher information of B's shape: the second derivatives of B cancel,
// as in the information of a covariance parameter, N/2 tr(G_u G_v); Maine &
// Iliff, NASA RP-1168, 1986, ch. 5), while the expectation of the part
// |d(W) nu|^2 that J^T J holds falls short of it by
//   c d / 2 [sum_j X_u,jj X_v,jj - tr X_u tr X_v / ny],
// X_u = L^-1 (dB/du) L^-T, B = L L^T: the diagonal of the whitened
// derivatives at half weight (W = d^1/2 L^-1 is triangular; the off-diagonal
// terms are complete). Without it the steps in the directions that change B
// (ln R_j, F, and the model parameters through the gain) are twice Newton's
// and the iterates oscillate about the optimum. Adds the shortfall summed
// over the samples, N c d ~ sum q / ny = r2 / ny, times 1/2 (Ceres' cost is
// half the sum of squares), to the lower triangle of A; it is positive
// semidefinite, so A stays a valid model and the gradient b is unchanged
// (the same optimum).
void AddWeightingCurvature(const InnovationCovariance& covariance,
                           double r2,
                           Eigen::MatrixXd* A) {
  const Eigen::Index ny = covariance.B.rows(),
                     p = covariance.derivatives.cols();
  const Eigen::LLT<Eigen::MatrixXd> llt(covariance.B);
  if (llt.info() != Eigen::Success || !(r2 > 0) || !std::isfinite(r2)) return;
  const Eigen::MatrixXd L = llt.matrixL();
  Eigen::MatrixXd diagonal(ny, p);  // the diagonal of X_u, by column
  for (Eigen::Index u = 0; u < p; ++u) {
    const Eigen::Map<const Eigen::MatrixXd> dB(
        covariance.derivatives.col(u).data(), ny, ny);
    const Eigen::MatrixXd Y =
        L.triangularView<Eigen::Lower>().solve(dB);  // L^-1 dB
    const Eigen::MatrixXd X =
        L.triangularView<Eigen::Lower>().solve(Y.transpose());
    diagonal.col(u) = X.diagonal();
  }
  const Eigen::VectorXd trace = diagonal.colwise().sum().transpose();
  const double scale = r2 / (4.0 * static_cast<double>(ny));
  A->triangularView<Eigen::Lower>() +=
      scale * (diagonal.transpose() * diagonal -
               trace * trace.transpose() / static_cast<double>(ny));
}

}  // namespace

CompressedFilterCost::CompressedFilterCost(const FilterSegmentCost* cost)
    : cost_(cost) {
  set_num_residuals(cost->num_unknowns() + 1);
  *mutable_parameter_block_sizes() = cost->parameter_block_sizes();
}

bool CompressedFilterCost::Accumulate(const double* shared,
                                      const double* local) const {
  Sums& s = sums_;
  s.at.Clear();
  const int p = cost_->num_unknowns(), ny = cost_->num_outputs();
  // All outputs together: the whitening is inside the rows.
  NormalSums sums(ny, p, cost_->segment().samples(), false, RowWeights{}, &s.A,
                  &s.b, &s.c);
  InnovationCovariance covariance;
  InnovationCovariance* with_b = cost_->concentrated() ? &covariance : nullptr;
  if (!AccumulateRows(
          ny, p, cost_->num_residuals(),
          [&](SampleRows* rows) {
            return cost_->SimulateRows(shared, local, rows, with_b);
          },
          &sums))
    return false;
  if (with_b) AddWeightingCurvature(covariance, s.c[0], &s.A[0]);
  s.at.Set(shared, cost_->num_shared(), local, cost_->layout().size());
  return true;
}

bool CompressedFilterCost::Evaluate(double const* const* parameters,
                                    double* residuals,
                                    double** jacobians) const {
  const int k = cost_->num_shared(), p = cost_->num_unknowns(), nl = p - k;
  const double* shared = k > 0 ? parameters[0] : nullptr;
  const double* local = cost_->Local(parameters);
  const bool cached = sums_.at.Is(shared, local);
  std::fill(residuals, residuals + p + 1, 0.0);
  if (jacobians == nullptr && !cached) {
    // The cost alone: one run with doubles; |r| as the first residual.
    Cost& last = last_cost_;
    if (last.at.Is(shared, local)) {
      residuals[0] = last.norm;
      return true;
    }
    last.at.Clear();
    if (!NormOfResiduals(
            cost_->num_residuals(),
            [&](double* r) {
              return cost_->WhitenedResiduals(shared, local, r);
            },
            residuals))
      return false;
    last.at.Set(shared, k, local, nl);
    last.norm = residuals[0];
    return true;
  }
  if (!cached && !Accumulate(shared, local)) return false;
  if (!std::isfinite(sums_.c[0])) return false;
  if (jacobians == nullptr) {
    residuals[0] = std::sqrt(sums_.c[0]);
    return true;
  }
  SquareRootInformationResiduals(sums_.A[0], sums_.b[0], sums_.c[0], k, nl,
                                 residuals, jacobians);
  return true;
}

}  // namespace flightid
