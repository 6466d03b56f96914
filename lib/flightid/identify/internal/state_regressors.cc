#include "flightid/identify/internal/state_regressors.h"

#include <algorithm>

namespace flightid::internal {

StateRegressors::StateRegressors(const CompiledModel& model,
                                 std::vector<int> free,
                                 std::vector<double> values)
    : model_(model),
      free_(std::move(free)),
      values_(std::move(values)),
      n_(model.num_states()),
      m_(model.num_inputs()) {
  perturbed_ = values_;
  theta_p_.resize(num_free());
  for (int j = 0; j < num_free(); ++j) {
    const size_t i = static_cast<size_t>(free_[static_cast<size_t>(j)]);
    perturbed_[i] = values_[i] + 0.37 + 0.1 * j;
    theta_p_[j] = perturbed_[i];
  }
  for (int i : free_) values_[static_cast<size_t>(i)] = 0.0;
  const size_t w = static_cast<size_t>(model.workspace_size());
  x_.resize(static_cast<size_t>(n_));
  u_.resize(static_cast<size_t>(m_));
  p_.resize(values_.size());
  xdot_.resize(static_cast<size_t>(n_));
  workspace_.resize(w);
  model.InitializeWorkspace(workspace_.data());
  xd_.resize(static_cast<size_t>(n_));
  ud_.resize(static_cast<size_t>(m_));
  fd_.resize(static_cast<size_t>(n_));
  workspace_d_.resize(w);
  model.InitializeWorkspace(workspace_d_.data());
}

void StateRegressors::Evaluate(const double* x,
                               const double* u,
                               Eigen::MatrixXd* phi,
                               Eigen::VectorXd* constant) const {
  const int k = num_free();
  for (int i = 0; i < n_; ++i) x_[static_cast<size_t>(i)] = Jet(x[i]);
  for (int i = 0; i < m_; ++i) u_[static_cast<size_t>(i)] = Jet(u[i]);
  phi->resize(n_, k);
  for (int chunk = 0; chunk < std::max(k, 1); chunk += kJet) {
    for (size_t i = 0; i < values_.size(); ++i) p_[i] = Jet(values_[i]);
    for (int j = chunk; j < std::min(k, chunk + kJet); ++j)
      p_[static_cast<size_t>(free_[static_cast<size_t>(j)])].v[j - chunk] = 1.0;
    model_.Derivatives(x_.data(), u_.data(), p_.data(), workspace_.data(),
                       xdot_.data());
    for (int r = 0; r < n_; ++r) {
      for (int j = chunk; j < std::min(k, chunk + kJet); ++j)
        (*phi)(r, j) = xdot_[static_cast<size_t>(r)].v[j - chunk];
    }
  }
  constant->resize(n_);
  for (int r = 0; r < n_; ++r) (*constant)[r] = xdot_[static_cast<size_t>(r)].a;
}

bool StateRegressors::IsLinearAt(const double* x,
                                 const double* u,
                                 const Eigen::MatrixXd& phi,
                                 const Eigen::VectorXd& constant) const {
  std::copy(x, x + n_, xd_.begin());
  std::copy(u, u + m_, ud_.begin());
  model_.Derivatives(xd_.data(), ud_.data(), perturbed_.data(),
                     workspace_d_.data(), fd_.data());
  const Eigen::Map<const Eigen::VectorXd> f(fd_.data(), n_);
  const Eigen::VectorXd predicted = constant + phi * theta_p_;
  return (predicted - f).norm() <= 1e-8 * (1 + f.norm());
}

}  // namespace flightid::internal
