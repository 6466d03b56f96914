#include "flightid/identify/cost_functions/segment_cost.h"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <utility>

#include "flightid/core/error.h"

namespace flightid {
namespace {

// The simulated outputs of the last samples, for the residuals of outputs
// with an estimated shift: output j's row k compares z_j(t_k) with the model
// at t_k + s_j, the Catmull-Rom spline over the simulated samples around
// position k + s_j / dt (channel_shift.h), samples floor(s_j / dt) - 1 ..
// floor(s_j / dt) + 2 from k (one more each way for the rounding of the
// position). Row k can be formed once sample k + lead() is simulated (or the
// simulation has ended); the window keeps lead() + lag + 1 samples, a ring.
template <typename T>
class OutputWindow {
 public:
  // offsets: s_j / dt of each shifted output (samples).
  OutputWindow(int ny, int samples, const std::vector<double>& offsets)
      : ny_(ny), samples_(samples) {
    int lag = 0;
    for (double offset : offsets) {
      const int whole = static_cast<int>(std::floor(offset));
      lead_ = std::max(lead_, whole + 3);
      lag = std::max(lag, 2 - whole);
    }
    size_ = std::min(lead_ + lag + 1, std::max(samples, 1));
    window_.resize(static_cast<size_t>(size_) * static_cast<size_t>(ny));
  }

  int lead() const { return lead_; }
  void Push(int k, const T* yk) {
    std::copy(yk, yk + ny_, window_.begin() + Slot(k));
  }
  const T& At(int k, int j) const { return window_[Slot(k) + j]; }
  // Output j at sample position `position` (within the window).
  T Shifted(int j, const T& position) const {
    return CatmullRomOf<T>([&](int i) -> const T& { return At(i, j); },
                           samples_, position);
  }

 private:
  std::ptrdiff_t Slot(int k) const {
    return static_cast<std::ptrdiff_t>(k % size_) * ny_;
  }
  const int ny_, samples_;
  int lead_ = 0, size_ = 1;
  std::vector<T> window_;
};

}  // namespace

namespace {

// Every `interval` samples the measured states replace the simulated ones
// (constants: no sensitivity), where they are finite.
class MeasuredStateRestart {
 public:
  MeasuredStateRestart(const Segment& segment, int interval)
      : states_(segment.measured_states),
        interval_(states_.rows() > 0 ? interval : 0) {}
  template <typename T>
  void operator()(Eigen::Index k, T* x) const {
    if (interval_ <= 0 || k % interval_ != 0) return;
    for (Eigen::Index i = 0; i < states_.cols(); ++i) {
      const double v = states_(k, i);
      if (std::isfinite(v)) x[i] = T(v);
    }
  }

 private:
  const Eigen::MatrixXd& states_;
  const int interval_;
};

}  // namespace

SegmentCost::SegmentCost(const SharedProblem* shared,
                         const Segment* segment,
                         SegmentLayout layout,
                         std::shared_ptr<const std::vector<double>> weights)
    : shared_(shared),
      segment_(segment),
      layout_(std::move(layout)),
      weights_(std::move(weights)),
      num_free_(static_cast<int>(shared->free_parameters.size() +
                                 shared->shifts.size())),
      num_model_(static_cast<int>(shared->free_parameters.size())) {
  output_shift_.assign(shared->outputs.size(), -1);
  for (size_t i = 0; i < shared->shifts.size(); ++i) {
    const ChannelShift& shift = shared->shifts[i];
    FLIGHTID_CHECK(segment->shift_sources.size() == shared->shifts.size());
    if (shift.input) {
      input_shifts_ = true;
    } else {
      output_shift_[static_cast<size_t>(shift.index)] = static_cast<int>(i);
      output_shifts_ = true;
    }
  }
  set_num_residuals(segment->samples() *
                    static_cast<int>(shared->outputs.size()));
  if (num_free_ > 0) mutable_parameter_block_sizes()->push_back(num_free_);
  if (layout_.size() > 0)
    mutable_parameter_block_sizes()->push_back(layout_.size());
}

const double* SegmentCost::Local(double const* const* parameters) const {
  if (layout_.size() == 0) return nullptr;
  return parameters[num_free_ > 0 ? 1 : 0];
}

Eigen::MatrixXd SegmentCost::Residuals(const double* theta,
                                       const double* local) const {
  std::vector<double> flat(static_cast<size_t>(num_residuals()));
  if (!WeightedResiduals(theta, local, flat.data(), false)) {
    return Eigen::MatrixXd::Constant(segment_->samples(), num_outputs(),
                                     std::numeric_limits<double>::quiet_NaN());
  }
  return ResidualMatrix(flat.data());
}

Eigen::MatrixXd SegmentCost::ResidualMatrix(const double* rows) const {
  return Eigen::Map<const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic,
                                        Eigen::RowMajor>>(
      rows, segment_->samples(), num_outputs());
}

template <typename Sink>
int SegmentCost::SimulateDoubles(const double* theta,
                                 const std::vector<double>& p,
                                 const std::vector<double>& x0,
                                 Sink&& sink,
                                 int restart_interval) const {
  const SharedProblem& s = *shared_;
  std::vector<double> workspace;
  const MeasuredStateRestart restart(*segment_, restart_interval);
  if (input_shifts_) {
    return SimulateModel(
        *s.model, InputsWithShifts(*segment_, s.shifts, theta + num_model_),
        segment_->dt, s.interpolation, p.data(), x0.data(), s.outputs,
        workspace, sink, static_cast<double*>(nullptr), true, restart);
  }
  return SimulateModel(*s.model, segment_->inputs, segment_->dt,
                       s.interpolation, p.data(), x0.data(), s.outputs,
                       workspace, sink, static_cast<double*>(nullptr), true,
                       restart);
}

std::vector<double> SegmentCost::ShiftOffsets(const double* theta) const {
  std::vector<double> offsets;
  for (int q : output_shift_) {
    if (q >= 0) offsets.push_back(theta[num_model_ + q] / segment_->dt);
  }
  return offsets;
}

bool SegmentCost::HasMeasuredStates() const {
  return segment_->measured_states.array().isFinite().any();
}

bool SegmentCost::WeightedResiduals(const double* theta,
                                    const double* local,
                                    double* residuals,
                                    bool weighted,
                                    int restart_interval) const {
  const SharedProblem& s = *shared_;
  const int ny = static_cast<int>(s.outputs.size());
  std::vector<double> p, x0, bias;
  Unknowns(theta, local, &p, &x0, &bias);
  const RowWeights w = weighted ? row_weights(true) : RowWeights{};
  const Eigen::MatrixXd& measured = segment_->measured;
  // r = w (z - (y + b)), sample by sample as the simulation hands them over;
  // with shifted outputs, each output's record first (read at t_k + s).
  auto residual = [&](Eigen::Index k, int j, double y) {
    return w(static_cast<int>(k) * ny + j, j) *
           (measured(k, j) - (y + bias[static_cast<size_t>(j)]));
  };
  if (!output_shifts_) {
    return SimulateDoubles(
               theta, p, x0,
               [&](Eigen::Index k, const double* yk) {
                 double* r = residuals + k * ny;
                 for (int j = 0; j < ny; ++j) r[j] = residual(k, j, yk[j]);
               },
               restart_interval) < 0;
  }
  if (SimulateDoubles(
          theta, p, x0,
          [residuals, ny](Eigen::Index k, const double* yk) {
            std::copy(yk, yk + ny, residuals + k * ny);
          },
          restart_interval) >= 0) {
    return false;
  }
  // A shifted output's model record, read at t_k + s before the residuals
  // overwrite it.
  const int n = segment_->samples();
  std::vector<std::vector<double>> shifted(static_cast<size_t>(ny));
  for (int j = 0; j < ny; ++j) {
    if (output_shift_[static_cast<size_t>(j)] < 0) continue;
    std::vector<double>& y = shifted[static_cast<size_t>(j)];
    y.resize(static_cast<size_t>(n));
    for (int k = 0; k < n; ++k)
      y[static_cast<size_t>(k)] = residuals[k * ny + j];
  }
  for (int k = 0; k < n; ++k) {
    for (int j = 0; j < ny; ++j) {
      double& r = residuals[k * ny + j];
      const int q = output_shift_[static_cast<size_t>(j)];
      r = residual(k, j,
                   q < 0
                       ? r
                       : CatmullRom(shifted[static_cast<size_t>(j)].data(), n,
                                    static_cast<double>(k) +
                                        theta[num_model_ + q] / segment_->dt));
    }
  }
  return true;
}

void SegmentCost::Unknowns(const double* theta,
                           const double* local,
                           std::vector<double>* p,
                           std::vector<double>* x0,
                           std::vector<double>* bias) const {
  const SharedProblem& s = *shared_;
  *p = s.parameter_values;
  for (int i = 0; i < num_model_; ++i)
    (*p)[static_cast<size_t>(s.free_parameters[static_cast<size_t>(i)])] =
        theta[i];
  x0->assign(segment_->initial_state.data(),
             segment_->initial_state.data() + segment_->initial_state.size());
  bias->assign(s.outputs.size(), 0.0);
  for (size_t q = 0; q < layout_.free_states.size(); ++q)
    (*x0)[static_cast<size_t>(layout_.free_states[q])] = local[q];
  for (size_t q = 0; q < layout_.bias_outputs.size(); ++q) {
    (*bias)[static_cast<size_t>(layout_.bias_outputs[q])] =
        local[layout_.free_states.size() + q];
  }
}

int SegmentCost::FirstNonFiniteSample(const double* theta,
                                      const double* local,
                                      bool envelope) const {
  const SharedProblem& s = *shared_;
  std::vector<double> p, x0, bias;
  Unknowns(theta, local, &p, &x0, &bias);
  std::vector<double> y(static_cast<size_t>(num_residuals()));
  const size_t width = s.outputs.size();
  const int bad = SimulateDoubles(
      theta, p, x0, [&y, width](Eigen::Index k, const double* yk) {
        std::copy(yk, yk + width, y.data() + static_cast<size_t>(k) * width);
      });
  if (bad >= 0 || !envelope) return bad;
  // The envelope: an output more than 10 x its measured range away from the
  // data has run away.
  const int ny = static_cast<int>(s.outputs.size());
  for (int j = 0; j < ny; ++j) {
    const double range = segment_->measured.col(j).maxCoeff() -
                         segment_->measured.col(j).minCoeff();
    const double limit = 10.0 * std::max(range, 1e-12);
    for (int k = 0; k < segment_->samples(); ++k) {
      if (std::abs(y[static_cast<size_t>(k * ny + j)] -
                   segment_->measured(k, j)) > limit)
        return k;
    }
  }
  return -1;
}

ContinuityFunctor::ContinuityFunctor(const SharedProblem* shared,
                                     const Segment* piece,
                                     SegmentLayout piece_layout,
                                     const Segment* next,
                                     SegmentLayout next_layout,
                                     Eigen::VectorXd weights)
    : shared_(shared),
      piece_(piece),
      next_(next),
      piece_layout_(std::move(piece_layout)),
      next_layout_(std::move(next_layout)),
      weights_(std::move(weights)) {}

template <int N>
bool SegmentCost::EvaluateWithJets(const double* theta,
                                   const double* local,
                                   SampleRows* rows,
                                   int restart_interval,
                                   int c0,
                                   int c1) const {
  using J = ceres::Jet<double, N>;
  const SharedProblem& s = *shared_;
  const int ny = static_cast<int>(s.outputs.size());
  const int nl = layout_.size();
  std::vector<J> p(s.parameter_values.size()),
      x0(static_cast<size_t>(s.model->num_states()));
  std::vector<J> workspace;
  std::vector<double> r(static_cast<size_t>(ny)),
      d(static_cast<size_t>(ny * N));
  for (int chunk = c0; chunk < std::max(c1, c0 + 1); chunk += N) {
    for (size_t i = 0; i < p.size(); ++i) p[i] = J(s.parameter_values[i]);
    for (int i = 0; i < num_model_; ++i) {
      J& v = p[static_cast<size_t>(s.free_parameters[static_cast<size_t>(i)])];
      v = J(theta[i]);
      if (i >= chunk && i < chunk + N) v.v[i - chunk] = 1.0;
    }
    // The shifts, unknowns num_model_ .. num_free_ - 1.
    std::vector<J> shifts(s.shifts.size());
    for (int i = num_model_; i < num_free_; ++i) {
      J& v = shifts[static_cast<size_t>(i - num_model_)];
      v = J(theta[i]);
      if (i >= chunk && i < chunk + N) v.v[i - chunk] = 1.0;
    }
    for (size_t i = 0; i < x0.size(); ++i)
      x0[i] = J(segment_->initial_state[static_cast<Eigen::Index>(i)]);
    std::vector<J> bias(static_cast<size_t>(ny), J(0.0));
    for (int q = 0; q < nl; ++q) {
      const int global = num_free_ + q;
      J v(local[q]);
      if (global >= chunk && global < chunk + N) v.v[global - chunk] = 1.0;
      if (q < static_cast<int>(layout_.free_states.size())) {
        x0[static_cast<size_t>(layout_.free_states[static_cast<size_t>(q)])] =
            v;
      } else {
        bias[static_cast<size_t>(
            layout_.bias_outputs[static_cast<size_t>(q) -
                                 layout_.free_states.size()])] = v;
      }
    }
    // Each sample's rows go out as the simulation produces them. Columns
    // [chunk, c1) of the unknowns: the shared ones, then this segment's;
    // d(residual)/d(unknown) = -(dy + dbias).
    const int end = std::min(c1, chunk + N), width = end - chunk;
    auto put = [&](int k, int j, const J& y) {
      const J& b = bias[static_cast<size_t>(j)];
      double* out = d.data() + j * width;
      r[static_cast<size_t>(j)] = segment_->measured(k, j) - (y.a + b.a);
      for (int c = 0; c < width; ++c) out[c] = -(y.v[c] + b.v[c]);
    };
    auto emit = [&](int k) {
      rows->Sample(k, chunk, end, chunk == 0 ? r.data() : nullptr, d.data());
    };
    const MeasuredStateRestart restart(*segment_, restart_interval);
    auto simulate = [&](auto&& sink) {
      return input_shifts_
                 ? SimulateModel(
                       *s.model,
                       InputsWithShifts(*segment_, s.shifts, shifts.data()),
                       segment_->dt, s.interpolation, p.data(), x0.data(),
                       s.outputs, workspace, sink, static_cast<J*>(nullptr),
                       true, restart)
                 : SimulateModel(*s.model, segment_->inputs, segment_->dt,
                                 s.interpolation, p.data(), x0.data(),
                                 s.outputs, workspace, sink,
                                 static_cast<J*>(nullptr), true, restart);
    };
    int bad = -1;
    if (!output_shifts_) {
      // No history of Jets is kept.
      bad = simulate([&](Eigen::Index k, const J* yk) {
        for (int j = 0; j < ny; ++j) put(static_cast<int>(k), j, yk[j]);
        emit(static_cast<int>(k));
      });
    } else {
      // A shifted output's row n needs the model at t_n + s, up to
      // window.lead() samples later: the rows follow the simulation by that
      // many samples, and the end's come after it.
      const int n = segment_->samples();
      OutputWindow<J> window(ny, n, ShiftOffsets(theta));
      auto row = [&](int k) {
        for (int j = 0; j < ny; ++j) {
          const int q = output_shift_[static_cast<size_t>(j)];
          put(k, j,
              q < 0 ? window.At(k, j)
                    : window.Shifted(j, J(static_cast<double>(k)) +
                                            shifts[static_cast<size_t>(q)] /
                                                segment_->dt));
        }
        emit(k);
      };
      bad = simulate([&](Eigen::Index k, const J* yk) {
        window.Push(static_cast<int>(k), yk);
        if (k >= window.lead()) row(static_cast<int>(k) - window.lead());
      });
      if (bad < 0) {
        for (int k = std::max(0, n - window.lead()); k < n; ++k) row(k);
      }
    }
    if (bad >= 0) return false;
  }
  return true;
}

bool SegmentCost::SimulateRows(const double* theta,
                               const double* local,
                               SampleRows* rows,
                               int restart_interval) const {
  return SimulateRowsOnThreads(
      num_outputs(), num_unknowns(), segment_samples(), column_threads_,
      [&](SampleRows* sink, int c0, int c1) {
        return WithJetWidth(c1 - c0, [&](auto width) {
          return EvaluateWithJets<decltype(width)::value>(
              theta, local, sink, restart_interval, c0, c1);
        });
      },
      rows);
}

bool SegmentCost::WeightedColumns(const double* theta,
                                  const double* local,
                                  Columns* columns) const {
  ColumnRows rows(num_outputs(), num_unknowns(), segment_samples(),
                  row_weights(true), columns);
  return SimulateRows(theta, local, &rows);
}

bool SegmentCost::Evaluate(double const* const* parameters,
                           double* residuals,
                           double** jacobians) const {
  const double* theta = num_free_ > 0 ? parameters[0] : nullptr;
  const double* local = Local(parameters);
  if (jacobians == nullptr)
    return WeightedResiduals(theta, local, residuals, true);
  const int nl = layout_.size();
  BlockRows rows(num_outputs(), num_free_, nl, row_weights(true), residuals,
                 num_free_ > 0 ? jacobians[0] : nullptr,
                 nl > 0 ? jacobians[num_free_ > 0 ? 1 : 0] : nullptr);
  return SimulateRows(theta, local, &rows);
}

PriorCost::PriorCost(int block_size, int index, double mean, double sigma)
    : index_(index), mean_(mean), sigma_(sigma) {
  set_num_residuals(1);
  mutable_parameter_block_sizes()->push_back(block_size);
}

bool PriorCost::Evaluate(double const* const* parameters,
                         double* residuals,
                         double** jacobians) const {
  residuals[0] = (parameters[0][index_] - mean_) / sigma_;
  if (jacobians && jacobians[0]) {
    const int n = parameter_block_sizes()[0];
    std::fill(jacobians[0], jacobians[0] + n, 0.0);
    jacobians[0][index_] = 1.0 / sigma_;
  }
  return true;
}

}  // namespace flightid
