#include "flightid/identify/synthetic_experiment.h"

#include <cmath>
#include <memory>
#include <random>

#include "flightid/core/error.h"
#include "flightid/inputs/signals.h"
#include "flightid/simulate/model_simulation.h"

namespace flightid {

double Synthetic3211(double t, double t0, double T, double a) {
  SignalSpec s;
  s.kind = "3211";
  s.start = t0, s.time_unit = T, s.amplitude = a;
  return SignalValue(s, t);
}

Experiment MakeSyntheticExperiment(const SyntheticExperimentOptions& o) {
  const auto compiled = std::make_shared<const CompiledModel>(o.model);
  const CompiledModel& truth_model = *compiled;
  const size_t m = static_cast<size_t>(truth_model.num_inputs());
  if (o.truth.size() != static_cast<size_t>(truth_model.num_parameters()) ||
      o.noise_sigma.size() != static_cast<size_t>(truth_model.num_outputs()) ||
      (!o.start.empty() && o.start.size() != o.truth.size()) ||
      (!o.initial_state.empty() &&
       o.initial_state.size() !=
           static_cast<size_t>(truth_model.num_states())) ||
      (!o.input_offset.empty() && o.input_offset.size() != m) ||
      (!o.input_scale.empty() && o.input_scale.size() != m)) {
    throw InputError(
        "synthetic experiment: truth, start and noise sizes do not match the "
        "model " +
        o.model.name);
  }
  std::mt19937_64 rng(o.seed);
  std::normal_distribution<double> normal(0.0, 1.0);
  Experiment e;
  const int n = static_cast<int>(o.duration_s / o.dt + 0.5) + 1;
  for (int i = 0; i < truth_model.num_outputs(); ++i)
    e.fit_outputs.push_back(i);
  for (int s = 0; s < o.segments; ++s) {
    Segment seg;
    seg.name = "m" + std::to_string(s + 1);
    seg.file = "synthetic";
    seg.dt = o.dt;
    seg.inputs.resize(n, truth_model.num_inputs());
    for (int k = 0; k < n; ++k) {
      seg.time.push_back(k * o.dt);
      for (int i = 0; i < truth_model.num_inputs(); ++i) {
        if (o.input == "multisine") {
          SignalSpec m;
          m.kind = "multisine";
          m.f0 = 0.1, m.f1 = 1.0, m.duration = o.duration_s,
          m.amplitude = o.amplitude;
          m.harmonic_offset = i + 1 + s,
          m.harmonic_stride = truth_model.num_inputs();
          seg.inputs(k, i) = SignalValue(m, k * o.dt);
        } else {
          seg.inputs(k, i) = Synthetic3211(k * o.dt, 1.0 + 0.7 * i + 0.3 * s,
                                           0.35 + 0.1 * i, o.amplitude);
        }
        const size_t u = static_cast<size_t>(i);
        if (!o.input_scale.empty()) seg.inputs(k, i) *= o.input_scale[u];
        if (!o.input_offset.empty()) seg.inputs(k, i) += o.input_offset[u];
      }
    }
    seg.initial_state = Eigen::VectorXd::Zero(truth_model.num_states());
    for (size_t i = 0; i < o.initial_state.size(); ++i)
      seg.initial_state[static_cast<Eigen::Index>(i)] = o.initial_state[i];
    seg.initial_state_free.assign(static_cast<size_t>(truth_model.num_states()),
                                  o.estimate_initial_state);
    std::vector<double> y(static_cast<size_t>(n * truth_model.num_outputs())),
        workspace;
    SimulateOutputs(truth_model, seg.inputs, o.dt, InputInterpolation::kLinear,
                    o.truth.data(), seg.initial_state.data(), e.fit_outputs,
                    workspace, y.data());
    seg.measured.resize(n, truth_model.num_outputs());
    for (int k = 0; k < n; ++k) {
      for (int j = 0; j < truth_model.num_outputs(); ++j) {
        seg.measured(k, j) =
            y[static_cast<size_t>(k * truth_model.num_outputs() + j)] +
            o.noise_sigma[static_cast<size_t>(j)] * normal(rng);
      }
    }
    // States measured by an output of the same name (equation error needs
    // them).
    seg.measured_states =
        Eigen::MatrixXd::Constant(n, truth_model.num_states(), std::nan(""));
    for (int i = 0; i < truth_model.num_states(); ++i) {
      const int j =
          truth_model.FindOutput(o.model.states[static_cast<size_t>(i)].name);
      if (j >= 0) seg.measured_states.col(i) = seg.measured.col(j);
    }
    e.segments.push_back(std::move(seg));
  }
  // One model flies the truth and is fitted from the start values.
  e.model = compiled;
  e.parameters = ParameterSet::FromDeclarations(o.model.parameters);
  const std::vector<double>& start = o.start.empty() ? o.truth : o.start;
  for (int i = 0; i < e.parameters.size(); ++i)
    e.parameters[i].value = start[static_cast<size_t>(i)];
  e.spec.path = "synthetic";
  e.spec.model_file = o.model.file;
  return e;
}

}  // namespace flightid
