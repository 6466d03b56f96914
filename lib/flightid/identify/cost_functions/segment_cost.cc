#include "flightid/identify/cost_functions/segment_cost.h"

#include <algorithm>

namespace flightid {

SegmentCost::SegmentCost(const SharedProblem* shared,
                         const Segment* segment,
                         SegmentLayout layout)
    : shared_(shared),
      segment_(segment),
      layout_(std::move(layout)),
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
  if (!Evaluate(blocks.data(), flat.data(), nullptr)) {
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
  const int ny = static_cast<int>(s.outputs.size()),
            samples = segment_->samples();
  const int nl = layout_.size(), total = num_free_ + nl;
  std::vector<J> p(s.parameter_values.size()),
      x0(static_cast<size_t>(s.model->num_states()));
  std::vector<J> y(static_cast<size_t>(samples * ny)), workspace;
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
    if (SimulateOutputs(*s.model, segment_->inputs, segment_->dt,
                        s.interpolation, p.data(), x0.data(), s.outputs,
                        workspace, y.data()) >= 0) {
      return false;
    }
    for (int k = 0; k < samples; ++k) {
      for (int j = 0; j < ny; ++j) {
        const int row = k * ny + j;
        const J model =
            y[static_cast<size_t>(row)] + bias[static_cast<size_t>(j)];
        if (chunk == 0) residuals[row] = segment_->measured(k, j) - model.a;
        for (int d = 0; d < N && chunk + d < total; ++d) {
          const int col = chunk + d;
          if (col < num_free_) {
            if (jacobians[0]) jacobians[0][row * num_free_ + col] = -model.v[d];
          } else {
            double* jl = jacobians[num_free_ > 0 ? 1 : 0];
            if (jl) jl[row * nl + (col - num_free_)] = -model.v[d];
          }
        }
      }
    }
  }
  return true;
}

bool SegmentCost::Evaluate(double const* const* parameters,
                           double* residuals,
                           double** jacobians) const {
  const double* theta = num_free_ > 0 ? parameters[0] : nullptr;
  const double* local = Local(parameters);
  if (jacobians == nullptr) {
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
        r = segment_->measured(k, j) - (r + bias[static_cast<size_t>(j)]);
      }
    }
    return true;
  }
  const int total = num_free_ + layout_.size();
  if (total <= 4)
    return EvaluateWithJets<4>(theta, local, residuals, jacobians);
  if (total <= 8)
    return EvaluateWithJets<8>(theta, local, residuals, jacobians);
  if (total <= 12)
    return EvaluateWithJets<12>(theta, local, residuals, jacobians);
  if (total <= 16)
    return EvaluateWithJets<16>(theta, local, residuals, jacobians);
  if (total <= 24)
    return EvaluateWithJets<24>(theta, local, residuals, jacobians);
  return EvaluateWithJets<32>(theta, local, residuals, jacobians);
}

WeightedCost::WeightedCost(const ceres::CostFunction* inner,
                           std::shared_ptr<const std::vector<double>> weights,
                           int outputs)
    : inner_(inner), weights_(std::move(weights)), outputs_(outputs) {
  set_num_residuals(inner->num_residuals());
  *mutable_parameter_block_sizes() = inner->parameter_block_sizes();
}

bool WeightedCost::Evaluate(double const* const* parameters,
                            double* residuals,
                            double** jacobians) const {
  if (!inner_->Evaluate(parameters, residuals, jacobians)) return false;
  const auto& w = *weights_;
  const int rows = num_residuals();
  for (int r = 0; r < rows; ++r)
    residuals[r] *= w[static_cast<size_t>(r % outputs_)];
  if (jacobians) {
    for (size_t b = 0; b < parameter_block_sizes().size(); ++b) {
      if (!jacobians[b]) continue;
      const int cols = parameter_block_sizes()[b];
      for (int r = 0; r < rows; ++r) {
        const double wr = w[static_cast<size_t>(r % outputs_)];
        for (int c = 0; c < cols; ++c) jacobians[b][r * cols + c] *= wr;
      }
    }
  }
  return true;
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
