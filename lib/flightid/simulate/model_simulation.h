// Simulation of a compiled model (flightid/models/compiled_model.h) over a
// segment's input history, templated on the scalar so the same code gives
// outputs (double) and exact sensitivities (ceres::Jet) for output-error
// identification.
//
// Fourth-order Runge-Kutta with the step equal to the sample interval dt
// (Jategaonkar 2015, sec. 3.9): with linear interpolation the input is u_k at
// the start of a step, (u_k+u_k+1)/2 at the two midpoints and u_k+1 at the end;
// with zero-order hold u_k throughout. Outputs at sample k are computed from
// the state at sample k.
#pragma once

#include <Eigen/Core>
#include <cmath>
#include <vector>

#include "flightid/models/compiled_model.h"

namespace flightid {

enum class InputInterpolation { kLinear, kZeroOrderHold };

// Fills y (samples x outputs.size(), row-major: y[k * ny + j]) with model
// outputs `outputs`. Returns the first sample index at which the state or an
// output is not finite, or -1.
template <typename T>
int SimulateOutputs(const CompiledModel& model,
                    const Eigen::MatrixXd& inputs,
                    double dt,
                    InputInterpolation interpolation,
                    const T* parameters,
                    const T* x0,
                    const std::vector<int>& outputs,
                    std::vector<T>& workspace,
                    T* y,
                    T* final_state = nullptr) {
  using std::isfinite;
  const int n = model.num_states(), m = model.num_inputs(),
            ny = static_cast<int>(outputs.size());
  const int no = model.num_outputs();
  const Eigen::Index samples = inputs.rows();
  if (static_cast<int>(workspace.size()) < model.workspace_size()) {
    workspace.assign(static_cast<size_t>(model.workspace_size()), T(0.0));
  }
  model.InitializeWorkspace(workspace.data());
  std::vector<T> x(x0, x0 + n), k1(n), k2(n), k3(n), k4(n), tmp(n), u(m),
      all_outputs(no);
  T* w = workspace.data();
  const T half_dt(0.5 * dt), sixth_dt(dt / 6.0), full_dt(dt);
  for (Eigen::Index k = 0; k < samples; ++k) {
    for (int i = 0; i < m; ++i) u[i] = T(inputs(k, i));
    model.Outputs(x.data(), u.data(), parameters, w, all_outputs.data());
    for (int j = 0; j < ny; ++j) {
      y[k * ny + j] = all_outputs[outputs[j]];
      if (!isfinite(y[k * ny + j])) return static_cast<int>(k);
    }
    if (k + 1 == samples) break;
    // k1 at (x, u_k): the output pass above already evaluated the derivatives.
    model.ReadDerivatives(w, k1.data());
    const bool linear = interpolation == InputInterpolation::kLinear;
    for (int i = 0; i < m; ++i)
      u[i] = T(linear ? 0.5 * (inputs(k, i) + inputs(k + 1, i)) : inputs(k, i));
    for (int i = 0; i < n; ++i) tmp[i] = x[i] + half_dt * k1[i];
    model.Derivatives(tmp.data(), u.data(), parameters, w, k2.data());
    for (int i = 0; i < n; ++i) tmp[i] = x[i] + half_dt * k2[i];
    model.Derivatives(tmp.data(), u.data(), parameters, w, k3.data());
    for (int i = 0; i < m; ++i)
      u[i] = T(linear ? inputs(k + 1, i) : inputs(k, i));
    for (int i = 0; i < n; ++i) tmp[i] = x[i] + full_dt * k3[i];
    model.Derivatives(tmp.data(), u.data(), parameters, w, k4.data());
    for (int i = 0; i < n; ++i) {
      x[i] += sixth_dt * (k1[i] + T(2.0) * (k2[i] + k3[i]) + k4[i]);
      if (!isfinite(x[i])) return static_cast<int>(k + 1);
    }
  }
  if (final_state) {
    for (int i = 0; i < n; ++i) final_state[i] = x[i];
  }
  return -1;
}

}  // namespace flightid
