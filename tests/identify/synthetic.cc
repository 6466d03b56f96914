#include "synthetic.h"

#include "flightid/io/model_file.h"
#include "flightid/simulate/model_simulation.h"
#include "test_util.h"

namespace flightid::testing {

double Input3211(double t, double start, double unit, double a) {
  const double s = t - start;
  if (s < 0) return 0.0;
  if (s < 3 * unit) return a;
  if (s < 5 * unit) return -a;
  if (s < 6 * unit) return a;
  if (s < 7 * unit) return -a;
  return 0.0;
}

Experiment MakeSyntheticExperiment(const SyntheticOptions& o) {
  ModelDefinition def = io::ReadModelFile(SourcePath(o.model_file));
  const CompiledModel truth_model(def);
  std::mt19937 rng(o.seed);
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
        // Each input and segment gets its own 3-2-1-1 timing, so the inputs are
        // not collinear.
        seg.inputs(k, i) =
            Input3211(k * o.dt, 1.0 + 0.7 * i + 0.3 * s, 0.35 + 0.1 * i, 0.02);
      }
    }
    seg.initial_state = Eigen::VectorXd::Zero(truth_model.num_states());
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
    e.segments.push_back(seg);
  }
  const std::vector<double>& start = o.start.empty() ? o.truth : o.start;
  for (size_t i = 0; i < def.parameters.size(); ++i)
    def.parameters[i].value = start[i];
  e.model = std::make_shared<const CompiledModel>(def);
  e.spec.path = "synthetic";
  e.spec.model_file = o.model_file;
  return e;
}

}  // namespace flightid::testing
