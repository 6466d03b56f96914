#include "flightid/identify/cost_functions/segment_cost.h"

#include <algorithm>
#include <cmath>
#include <utility>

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
      num_free_(static_cast<int>(shared->free_parameters.size())) {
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
  std::vector<double> workspace;
  const size_t width = static_cast<size_t>(ny);
  if (SimulateModel(
          *s.model, segment_->inputs, segment_->dt, s.interpolation, p.data(),
          x0.data(), s.outputs, workspace,
          [residuals, width](Eigen::Index k, const double* yk) {
            std::copy(yk, yk + width,
                      residuals + static_cast<size_t>(k) * width);
          },
          static_cast<double*>(nullptr), true,
          MeasuredStateRestart(*segment_, restart_interval)) >= 0) {
    return false;
  }
  for (int k = 0; k < segment_->samples(); ++k) {
    for (int j = 0; j < ny; ++j) {
      double& r = residuals[k * ny + j];
      r = RowWeight(k * ny + j, weighted) *
          (segment_->measured(k, j) - (r + bias[static_cast<size_t>(j)]));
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
  for (int i = 0; i < num_free_; ++i)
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
  std::vector<double> y(static_cast<size_t>(num_residuals())), workspace;
  const int bad =
      SimulateOutputs(*s.model, segment_->inputs, segment_->dt, s.interpolation,
                      p.data(), x0.data(), s.outputs, workspace, y.data());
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
    for (int i = 0; i < num_free_; ++i) {
      J& v = p[static_cast<size_t>(s.free_parameters[static_cast<size_t>(i)])];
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
        r[static_cast<size_t>(j)] = segment_->measured(k, j) - (y.a + b.a);
        double* out = d.data() + j * width;
        for (int c = 0; c < width; ++c) out[c] = -(y.v[c] + b.v[c]);
      }
      rows->Sample(static_cast<int>(k), chunk, c1,
                   chunk == 0 ? r.data() : nullptr, d.data());
    };
    if (SimulateModel(*s.model, segment_->inputs, segment_->dt, s.interpolation,
                      p.data(), x0.data(), s.outputs, workspace, sink,
                      static_cast<J*>(nullptr), true,
                      MeasuredStateRestart(*segment_, restart_interval)) >= 0) {
      return false;
    }
  }
  return true;
}

bool SegmentCost::SimulateRows(const double* theta,
                               const double* local,
                               SampleRows* rows,
                               int restart_interval) const {
  // Jet widths in steps of two up to 12 (the SSE2 vector of the portable
  // build holds two doubles: a wider Jet than needed is wasted work in every
  // operation), then coarser.
  const int total = num_unknowns();
  if (total <= 4)
    return EvaluateWithJets<4>(theta, local, rows, restart_interval);
  if (total <= 6)
    return EvaluateWithJets<6>(theta, local, rows, restart_interval);
  if (total <= 8)
    return EvaluateWithJets<8>(theta, local, rows, restart_interval);
  if (total <= 10)
    return EvaluateWithJets<10>(theta, local, rows, restart_interval);
  if (total <= 12)
    return EvaluateWithJets<12>(theta, local, rows, restart_interval);
  if (total <= 16)
    return EvaluateWithJets<16>(theta, local, rows, restart_interval);
  if (total <= 24)
    return EvaluateWithJets<24>(theta, local, rows, restart_interval);
  return EvaluateWithJets<32>(theta, local, rows, restart_interval);
}

double SegmentCost::RowWeight(int row, bool weighted) const {
  if (!weighted) return 1.0;
  const int ny = static_cast<int>(shared_->outputs.size());
  return OutputWeight(row % ny) * SampleWeight(row);
}

namespace {

// Weighted rows into Ceres' blocks [shared] and [local] (either may be null:
// a constant block), or with `combined` into one row-major matrix on all the
// unknowns.
class WeightedRows : public SampleRows {
 public:
  WeightedRows(const SegmentCost& cost,
               int ny,
               int shared,
               double* residuals,
               double* shared_block,
               double* local_block,
               bool combined)
      : cost_(cost),
        ny_(ny),
        shared_(combined ? cost.num_unknowns() : shared),
        local_(cost.num_unknowns() - shared_),
        residuals_(residuals),
        shared_block_(shared_block),
        local_block_(local_block) {}

  void Sample(int k,
              int c0,
              int c1,
              const double* residuals,
              const double* derivatives) override {
    const int width = c1 - c0;
    for (int j = 0; j < ny_; ++j) {
      const size_t row = static_cast<size_t>(k * ny_ + j);
      const double w = cost_.RowWeight(static_cast<int>(row), true);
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

 private:
  const SegmentCost& cost_;
  const int ny_;
  const int shared_, local_;
  double* residuals_;
  double* shared_block_;
  double* local_block_;
};

// Weighted rows into one column per output and unknown.
class WeightedColumnRows : public SampleRows {
 public:
  WeightedColumnRows(const SegmentCost& cost, SegmentCost::Columns* columns)
      : cost_(cost), ny_(cost.num_outputs()), columns_(*columns) {
    columns_.assign(static_cast<size_t>(ny_),
                    std::vector<std::vector<double>>(
                        static_cast<size_t>(cost.num_unknowns()),
                        std::vector<double>(static_cast<size_t>(
                            cost.num_residuals() / std::max(ny_, 1)))));
  }

  void Sample(int k,
              int c0,
              int c1,
              const double*,
              const double* derivatives) override {
    const int width = c1 - c0;
    for (int j = 0; j < ny_; ++j) {
      const double w = cost_.RowWeight(k * ny_ + j, true);
      for (int c = c0; c < c1; ++c) {
        columns_[static_cast<size_t>(j)][static_cast<size_t>(c)]
                [static_cast<size_t>(k)] = w * derivatives[j * width + c - c0];
      }
    }
  }

 private:
  const SegmentCost& cost_;
  const int ny_;
  SegmentCost::Columns& columns_;
};

}  // namespace

bool SegmentCost::WeightedColumns(const double* theta,
                                  const double* local,
                                  Columns* columns) const {
  WeightedColumnRows rows(*this, columns);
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
  WeightedRows rows(*this, static_cast<int>(shared_->outputs.size()), num_free_,
                    residuals, num_free_ > 0 ? jacobians[0] : nullptr,
                    nl > 0 ? jacobians[num_free_ > 0 ? 1 : 0] : nullptr, false);
  return SimulateRows(theta, local, &rows);
}

bool SegmentCost::WeightedJacobian(const double* theta,
                                   const double* local,
                                   double* residuals,
                                   double* jacobian) const {
  WeightedRows rows(*this, static_cast<int>(shared_->outputs.size()), num_free_,
                    residuals, jacobian, nullptr, true);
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
