// Identification speed: the cases of issue #5 and the model-file evaluation of
// issue #4.
//   BM_FitLongitudinal6000   NT-33A 4-state longitudinal model file, 10 free
//   parameters, one
//                            maneuver of 6000 samples (100 Hz, 60 s), 4
//                            outputs, start 30 % off
//   BM_FitAttas              the ATTAS short period, real data (skipped without
//   ../shared) BM_FitSamples            one maneuver, 10^3 .. 10^5 samples
//   (cost linear in N) BM_FitManeuvers          1 .. 100 maneuvers of 500
//   samples with per-maneuver initial states BM_ModelFile / BM_HandWritten one
//   evaluation of the short-period dynamics, double and Jet
#include <benchmark/benchmark.h>
#include <ceres/jet.h>

#include <filesystem>
#include <string>

#include "flightid/core/memory.h"
#include "flightid/identify/output_error.h"
#include "flightid/identify/synthetic_experiment.h"
#include "flightid/io/model_file.h"

namespace {

std::string Source(const std::string& p) {
  return std::string(FLIGHTID_SOURCE_DIR) + "/" + p;
}

flightid::Experiment Longitudinal(int samples,
                                  double dt,
                                  int segments,
                                  bool estimate_x0) {
  flightid::SyntheticExperimentOptions o;
  o.model = flightid::io::ReadModelFile(
      Source("datasets/models/nt33a_longitudinal_body.yaml"));
  o.model.outputs.pop_back();  // u, alpha, q, theta: 4 outputs
  // CR-2144 NT-33A values in SI (datasets/aircraft/nt33a/derivatives.csv).
  o.truth = {-0.0391,     0.0815, -0.248,   -0.936,   0.00104331,
             -0.0271325,  -0.694, 0.157277, -4.08432, -4.19,
             -0.00498688, 0.0,    0.0};
  for (size_t i = 0; i < o.truth.size(); ++i)
    o.start.push_back(i < 10 ? 1.3 * o.truth[i] : o.truth[i]);
  o.noise_sigma = {0.1, 0.001, 0.001, 0.001};
  o.dt = dt;
  o.duration_s = (samples - 1) * dt;
  o.segments = segments;
  o.estimate_initial_state = estimate_x0;
  o.amplitude = 0.03;
  return flightid::MakeSyntheticExperiment(o);
}

void Fit(benchmark::State& state, const flightid::Experiment& e) {
  const flightid::OutputErrorOptions options;
  bool converged = true;
  for (auto _ : state) {
    const auto s = flightid::EstimateOutputError(e, options);
    converged = converged && s.converged;
    benchmark::DoNotOptimize(s.estimates.size());
  }
  if (!converged) state.SkipWithError("a fit did not converge");
}

void BM_FitLongitudinal6000(benchmark::State& state) {
  Fit(state, Longitudinal(6000, 0.01, 1, false));
}
BENCHMARK(BM_FitLongitudinal6000)->Unit(benchmark::kMillisecond);

void BM_FitAttas(benchmark::State& state) {
  const std::string exp =
      Source("datasets/experiments/attas-short-period/experiment.yaml");
  if (!std::filesystem::exists(
          Source("../shared/flight-data/attas-short-period/attas_elv1.csv"))) {
    state.SkipWithError("../shared/flight-data is absent");
    return;
  }
  const flightid::Experiment e = flightid::LoadExperiment(exp);
  const auto options = flightid::OutputErrorOptionsFromExperiment(e);
  for (auto _ : state)
    benchmark::DoNotOptimize(
        flightid::EstimateOutputError(e, options).estimates.size());
}
BENCHMARK(BM_FitAttas)->Unit(benchmark::kMillisecond);

void BM_FitSamples(benchmark::State& state) {
  Fit(state, Longitudinal(static_cast<int>(state.range(0)), 0.01, 1, false));
  state.SetComplexityN(state.range(0));
}
BENCHMARK(BM_FitSamples)
    ->Arg(1000)
    ->Arg(10000)
    ->Arg(100000)
    ->Unit(benchmark::kMillisecond)
    ->Complexity(benchmark::oN);

void BM_FitManeuvers(benchmark::State& state) {
  Fit(state, Longitudinal(500, 0.02, static_cast<int>(state.range(0)), true));
  state.SetComplexityN(state.range(0));
}
BENCHMARK(BM_FitManeuvers)
    ->Arg(1)
    ->Arg(10)
    ->Arg(100)
    ->Unit(benchmark::kMillisecond)
    ->Complexity(benchmark::oN);

// The short-period dynamics, from the model file and hand-written.
template <typename T>
void HandWritten(const T* x, const T* u, const T* p, T* xdot) {
  xdot[0] = p[0] + p[1] * x[0] + (T(1.0) + p[2]) * x[1] + p[3] * u[0];
  xdot[1] = p[4] + p[5] * x[0] + p[6] * x[1] + p[7] * u[0];
}

template <typename T>
void BM_ModelFile(benchmark::State& state) {
  const flightid::CompiledModel model(flightid::io::ReadModelFile(
      Source("datasets/models/short_period_bias.yaml")));
  std::vector<T> w(static_cast<size_t>(model.workspace_size())), p(8);
  model.InitializeWorkspace(w.data());
  for (int i = 0; i < 8; ++i) p[static_cast<size_t>(i)] = T(0.1 * (i + 1));
  T x[2] = {T(0.03), T(0.01)}, u[1] = {T(0.02)}, xdot[2];
  for (auto _ : state) {
    model.Derivatives(x, u, p.data(), w.data(), xdot);
    benchmark::DoNotOptimize(xdot);
    x[0] = x[0] + T(1e-12);
  }
}
template <typename T>
void BM_HandWritten(benchmark::State& state) {
  std::vector<T> p(8);
  for (int i = 0; i < 8; ++i) p[static_cast<size_t>(i)] = T(0.1 * (i + 1));
  T x[2] = {T(0.03), T(0.01)}, u[1] = {T(0.02)}, xdot[2];
  for (auto _ : state) {
    HandWritten(x, u, p.data(), xdot);
    benchmark::DoNotOptimize(xdot);
    x[0] = x[0] + T(1e-12);
  }
}
using Jet8 = ceres::Jet<double, 8>;
BENCHMARK_TEMPLATE(BM_ModelFile, double);
BENCHMARK_TEMPLATE(BM_HandWritten, double);
BENCHMARK_TEMPLATE(BM_ModelFile, Jet8);
BENCHMARK_TEMPLATE(BM_HandWritten, Jet8);

}  // namespace

// As the flightid program does (flightid/core/memory.h).
int main(int argc, char** argv) {
  flightid::RetainFreedMemory();
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
