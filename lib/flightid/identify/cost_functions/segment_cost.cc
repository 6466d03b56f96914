#include "flightid/identify/cost_functions/segment_cost.h"

#include <algorithm>
#include <utility>

namespace flightid {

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
  std::vector<double*> blocks;
  std::vector<double> t(theta, theta + num_free_),
      l(local, local + layout_.size());
  if (num_free_ > 0) blocks.push_back(t.data());
  if (layout_.size() > 0) blocks.push_back(l.data());
  std::vector<double> flat(static_cast<size_t>(num_residuals()));
  if (!EvaluateWeighted(blocks.data(), flat.data(), nullptr, false)) {
    r.setConstant(std::numeric_limits<double>::quiet_NaN());
    return r;
  }
  for (int k = 0; k < segment_->samples(); ++k) {
    for (int j = 0; j < ny; ++j)
      r(k, j) = flat[static_cast<size_t>(k * ny + j)];
  }
  return r;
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
                                   double* residuals,
                                   double** jacobians) const {
  using J = ceres::Jet<double, N>;
  const SharedProblem& s = *shared_;
  const int ny = static_cast<int>(s.outputs.size());
  const int nl = layout_.size(), total = num_free_ + nl;
  std::vector<J> p(s.parameter_values.size()),
      x0(static_cast<size_t>(s.model->num_states()));
  std::vector<J> workspace;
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
    // The residual rows and their Jacobian rows are written as the simulation
    // produces each sample (no history of Jets is kept).
    double* jt = num_free_ > 0 ? jacobians[0] : nullptr;
    double* jl = nl > 0 ? jacobians[num_free_ > 0 ? 1 : 0] : nullptr;
    // Columns [chunk, chunk + N) of the unknowns: the shared ones, then this
    // segment's.
    const int shared_end = std::clamp(num_free_ - chunk, 0, N);
    const int local_end = std::clamp(total - chunk, 0, N);
    auto sink = [&](Eigen::Index k, const J* yk) {
      for (int j = 0; j < ny; ++j) {
        const int row = static_cast<int>(k) * ny + j;
        const J& y = yk[j];
        if (chunk == 0) {
          residuals[row] =
              segment_->measured(k, j) - (y.a + bias[static_cast<size_t>(j)].a);
        }
        // d(residual)/d(unknown) = -(dy + dbias); dbias is a unit vector.
        if (jt) {
          double* out = jt + row * num_free_ + chunk;
          for (int d = 0; d < shared_end; ++d) out[d] = -y.v[d];
        }
        if (jl) {
          double* out = jl + row * nl + (chunk - num_free_);
          for (int d = shared_end; d < local_end; ++d)
            out[d] = -(y.v[d] + bias[static_cast<size_t>(j)].v[d]);
        }
      }
    };
    if (SimulateModel(*s.model, segment_->inputs, segment_->dt, s.interpolation,
                      p.data(), x0.data(), s.outputs, workspace, sink) >= 0) {
      return false;
    }
  }
  return true;
}

bool SegmentCost::Evaluate(double const* const* parameters,
                           double* residuals,
                           double** jacobians) const {
  return EvaluateWeighted(parameters, residuals, jacobians, true);
}

double SegmentCost::RowWeight(int row, bool weighted) const {
  if (!weighted) return 1.0;
  const int ny = static_cast<int>(shared_->outputs.size());
  return (weights_ ? (*weights_)[static_cast<size_t>(row % ny)] : 1.0) *
         (sample_weights_ ? (*sample_weights_)[static_cast<size_t>(row)] : 1.0);
}

bool SegmentCost::EvaluateWeighted(double const* const* parameters,
                                   double* residuals,
                                   double** jacobians,
                                   bool weighted) const {
  const double* theta = num_free_ > 0 ? parameters[0] : nullptr;
  const double* local = Local(parameters);
  const bool cached =
      cache_.valid &&
      std::equal(cache_.theta.begin(), cache_.theta.end(), theta) &&
      std::equal(cache_.local.begin(), cache_.local.end(), local);
  if (jacobians == nullptr && !cached) {
    const SharedProblem& s = *shared_;
    const int ny = static_cast<int>(s.outputs.size());
    std::vector<double> p, x0, bias;
    Unknowns(theta, local, &p, &x0, &bias);
    std::vector<double> workspace;
    if (SimulateOutputs(*s.model, segment_->inputs, segment_->dt,
                        s.interpolation, p.data(), x0.data(), s.outputs,
                        workspace, residuals) >= 0) {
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
  if (!cached && !Linearize(theta, local)) return false;
  const int nl = layout_.size();
  const int rows = num_residuals();
  double* jt = jacobians && num_free_ > 0 ? jacobians[0] : nullptr;
  double* jl = jacobians && nl > 0 ? jacobians[num_free_ > 0 ? 1 : 0] : nullptr;
  for (int r = 0; r < rows; ++r) {
    const double wr = RowWeight(r, weighted);
    residuals[r] = wr * cache_.residuals[static_cast<size_t>(r)];
    if (jt) {
      for (int c = 0; c < num_free_; ++c) {
        const size_t q = static_cast<size_t>(r * num_free_ + c);
        jt[q] = wr * cache_.jt[q];
      }
    }
    if (jl) {
      for (int c = 0; c < nl; ++c) {
        const size_t q = static_cast<size_t>(r * nl + c);
        jl[q] = wr * cache_.jl[q];
      }
    }
  }
  return true;
}

bool SegmentCost::Linearize(const double* theta, const double* local) const {
  const int nl = layout_.size();
  Linearization& c = cache_;
  c.valid = false;
  c.theta.assign(theta, theta + num_free_);
  c.local.assign(local, local + nl);
  const size_t rows = static_cast<size_t>(num_residuals());
  c.residuals.resize(rows);
  c.jt.resize(rows * static_cast<size_t>(num_free_));
  c.jl.resize(rows * static_cast<size_t>(nl));
  double* blocks[2] = {nullptr, nullptr};
  int b = 0;
  if (num_free_ > 0) blocks[b++] = c.jt.data();
  if (nl > 0) blocks[b++] = c.jl.data();
  const int total = num_free_ + nl;
  double* r = c.residuals.data();
  bool ok = false;
  if (total <= 4) {
    ok = EvaluateWithJets<4>(theta, local, r, blocks);
  } else if (total <= 8) {
    ok = EvaluateWithJets<8>(theta, local, r, blocks);
  } else if (total <= 12) {
    ok = EvaluateWithJets<12>(theta, local, r, blocks);
  } else if (total <= 16) {
    ok = EvaluateWithJets<16>(theta, local, r, blocks);
  } else if (total <= 24) {
    ok = EvaluateWithJets<24>(theta, local, r, blocks);
  } else {
    ok = EvaluateWithJets<32>(theta, local, r, blocks);
  }
  c.valid = ok;
  return ok;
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
