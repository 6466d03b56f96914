#include "flightid/identify/cost_functions/segment_cost.h"

#include <algorithm>
#include <cmath>
#include <utility>

#include "flightid/core/error.h"

namespace flightid {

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
  const int ny = static_cast<int>(shared_->outputs.size());
  Eigen::MatrixXd r(segment_->samples(), ny);
  std::vector<double> flat(static_cast<size_t>(num_residuals()));
  if (!WeightedResiduals(theta, local, flat.data(), false)) {
    r.setConstant(std::numeric_limits<double>::quiet_NaN());
    return r;
  }
  for (int k = 0; k < segment_->samples(); ++k) {
    for (int j = 0; j < ny; ++j)
      r(k, j) = flat[static_cast<size_t>(k * ny + j)];
  }
  return r;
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

Eigen::MatrixXd SegmentCost::Measured(const double* theta) const {
  Eigen::MatrixXd z = segment_->measured;
  for (int j = 0; j < z.cols(); ++j) {
    const int q = output_shift_[static_cast<size_t>(j)];
    if (q < 0) continue;
    for (int k = 0; k < segment_->samples(); ++k) {
      z(k, j) = ShiftedSample(segment_->shift_sources[static_cast<size_t>(q)],
                              k, segment_->dt, theta[num_model_ + q]);
    }
  }
  return z;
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
  const size_t width = s.outputs.size();
  if (SimulateDoubles(
          theta, p, x0,
          [residuals, width](Eigen::Index k, const double* yk) {
            std::copy(yk, yk + width,
                      residuals + static_cast<size_t>(k) * width);
          },
          restart_interval) >= 0) {
    return false;
  }
  const RowWeights w = weighted ? row_weights(true) : RowWeights{};
  for (int k = 0; k < segment_->samples(); ++k) {
    for (int j = 0; j < ny; ++j) {
      double& r = residuals[k * ny + j];
      const int q = output_shift_[static_cast<size_t>(j)];
      const double z =
          q < 0 ? segment_->measured(k, j)
                : ShiftedSample(segment_->shift_sources[static_cast<size_t>(q)],
                                k, segment_->dt, theta[num_model_ + q]);
      r = w(k * ny + j, j) * (z - (r + bias[static_cast<size_t>(j)]));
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
                                   int restart_interval) const {
  using J = ceres::Jet<double, N>;
  const SharedProblem& s = *shared_;
  const int ny = static_cast<int>(s.outputs.size());
  const int nl = layout_.size(), total = num_free_ + nl;
  std::vector<J> p(s.parameter_values.size()),
      x0(static_cast<size_t>(s.model->num_states()));
  std::vector<J> workspace;
  std::vector<double> r(static_cast<size_t>(ny)),
      d(static_cast<size_t>(ny * N));
  for (int chunk = 0; chunk < std::max(total, 1); chunk += N) {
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
    // Each sample's rows go out as the simulation produces them (no history
    // of Jets is kept). Columns [chunk, c1) of the unknowns: the shared ones,
    // then this segment's; d(residual)/d(unknown) = -(dy + dbias).
    const int c1 = std::min(total, chunk + N), width = c1 - chunk;
    auto sink = [&](Eigen::Index k, const J* yk) {
      for (int j = 0; j < ny; ++j) {
        const J& y = yk[j];
        const J& b = bias[static_cast<size_t>(j)];
        double* out = d.data() + j * width;
        const int q = output_shift_[static_cast<size_t>(j)];
        if (q < 0) {
          r[static_cast<size_t>(j)] = segment_->measured(k, j) - (y.a + b.a);
          for (int c = 0; c < width; ++c) out[c] = -(y.v[c] + b.v[c]);
        } else {
          // A shifted output: z(t_k - s) carries d/ds.
          const J z =
              ShiftedSample(segment_->shift_sources[static_cast<size_t>(q)],
                            static_cast<int>(k), segment_->dt,
                            shifts[static_cast<size_t>(q)]);
          r[static_cast<size_t>(j)] = z.a - (y.a + b.a);
          for (int c = 0; c < width; ++c) out[c] = z.v[c] - (y.v[c] + b.v[c]);
        }
      }
      rows->Sample(static_cast<int>(k), chunk, c1,
                   chunk == 0 ? r.data() : nullptr, d.data());
    };
    const MeasuredStateRestart restart(*segment_, restart_interval);
    const int bad =
        input_shifts_
            ? SimulateModel(
                  *s.model,
                  InputsWithShifts(*segment_, s.shifts, shifts.data()),
                  segment_->dt, s.interpolation, p.data(), x0.data(), s.outputs,
                  workspace, sink, static_cast<J*>(nullptr), true, restart)
            : SimulateModel(*s.model, segment_->inputs, segment_->dt,
                            s.interpolation, p.data(), x0.data(), s.outputs,
                            workspace, sink, static_cast<J*>(nullptr), true,
                            restart);
    if (bad >= 0) return false;
  }
  return true;
}

bool SegmentCost::SimulateRows(const double* theta,
                               const double* local,
                               SampleRows* rows,
                               int restart_interval) const {
  return WithJetWidth(num_unknowns(), [&](auto width) {
    return EvaluateWithJets<decltype(width)::value>(theta, local, rows,
                                                    restart_interval);
  });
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
