#include "flightid/models/linearize.h"

#include <ceres/jet.h>

#include "flightid/core/error.h"

namespace flightid {

namespace {
constexpr int kJet = 8;  // columns of [dx | du] taken per pass
}

StateSpaceModel LinearizeModel(const CompiledModel& model,
                               const std::vector<double>& parameters,
                               const std::vector<double>& x0_in,
                               const std::vector<double>& u0_in) {
  using J = ceres::Jet<double, kJet>;
  const int n = model.num_states(), m = model.num_inputs(),
            ny = model.num_outputs();
  const std::vector<double> x0 =
      x0_in.empty() ? std::vector<double>(static_cast<size_t>(n), 0.0) : x0_in;
  const std::vector<double> u0 =
      u0_in.empty() ? std::vector<double>(static_cast<size_t>(m), 0.0) : u0_in;
  StateSpaceModel ss;
  ss.description = model.definition().name + " (linearized)";
  ss.A.resize(n, n), ss.B.resize(n, m), ss.C.resize(ny, n), ss.D.resize(ny, m);
  std::vector<J> x(static_cast<size_t>(n)), u(static_cast<size_t>(m)),
      p(parameters.size());
  std::vector<J> xdot(static_cast<size_t>(n)), y(static_cast<size_t>(ny));
  std::vector<J> w(static_cast<size_t>(model.workspace_size()));
  model.InitializeWorkspace(w.data());
  for (size_t i = 0; i < parameters.size(); ++i) p[i] = J(parameters[i]);
  for (int chunk = 0; chunk < n + m; chunk += kJet) {
    for (int i = 0; i < n; ++i) {
      x[static_cast<size_t>(i)] = J(x0[static_cast<size_t>(i)]);
      if (i >= chunk && i < chunk + kJet)
        x[static_cast<size_t>(i)].v[i - chunk] = 1.0;
    }
    for (int i = 0; i < m; ++i) {
      u[static_cast<size_t>(i)] = J(u0[static_cast<size_t>(i)]);
      if (n + i >= chunk && n + i < chunk + kJet)
        u[static_cast<size_t>(i)].v[n + i - chunk] = 1.0;
    }
    model.Outputs(x.data(), u.data(), p.data(), w.data(), y.data());
    model.ReadDerivatives(w.data(), xdot.data());
    for (int c = chunk; c < std::min(chunk + kJet, n + m); ++c) {
      for (int r = 0; r < n; ++r) {
        (c < n ? ss.A(r, c) : ss.B(r, c - n)) =
            xdot[static_cast<size_t>(r)].v[c - chunk];
      }
      for (int r = 0; r < ny; ++r) {
        (c < n ? ss.C(r, c) : ss.D(r, c - n)) =
            y[static_cast<size_t>(r)].v[c - chunk];
      }
    }
  }
  if (!ss.A.allFinite() || !ss.B.allFinite()) {
    throw NumericalError("the linearization of " + model.definition().name +
                         " is not finite at the reference point");
  }
  const auto& d = model.definition();
  for (const auto& s : d.states) ss.states.push_back({s.name, s.DisplayUnit()});
  for (const auto& s : d.inputs) ss.inputs.push_back({s.name, s.DisplayUnit()});
  for (const auto& s : d.outputs)
    ss.outputs.push_back({s.name, s.DisplayUnit()});
  return ss;
}

}  // namespace flightid
