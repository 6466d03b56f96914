// Cost per sample of the real-time frequency-domain estimator of a model file
// (flightid/identify/recursive_frequency_estimator.h, `flightid fit
// --recursive`): the short-period model with biases
// (datasets/models/short_period_bias.yaml; states alpha, q, input de; 6
// parameters with time-varying regressors are estimated, Z0 and M0 act at
// zero frequency) at 20 frequencies from 0.1 to 1.5 Hz. One Update evaluates
// the regressors by autodiff and advances every channel's transforms by one
// rotation; Solve stacks and solves the two state equations on demand.
#include <benchmark/benchmark.h>

#include <cmath>
#include <random>
#include <vector>

#include "flightid/core/parameter_set.h"
#include "flightid/identify/recursive_frequency_estimator.h"
#include "flightid/models/compiled_model.h"

namespace {

std::shared_ptr<const flightid::CompiledModel> ShortPeriod() {
  return flightid::LoadModelFile(FLIGHTID_SOURCE_DIR
                                 "/datasets/models/short_period_bias.yaml");
}

Eigen::VectorXd Frequencies() {
  return Eigen::VectorXd::LinSpaced(20, 2 * M_PI * 0.1, 2 * M_PI * 1.5);
}

std::vector<double> Samples() {
  std::mt19937 rng(1);
  std::normal_distribution<double> normal(0.0, 0.02);
  std::vector<double> x(4096 * 3);
  for (double& v : x) v = normal(rng);
  return x;
}

// One Update per iteration.
void BM_RecursiveModelUpdatePerSample(benchmark::State& state) {
  const auto model = ShortPeriod();
  flightid::RecursiveFrequencyEquationError r(
      model,
      flightid::ParameterSet::FromDeclarations(model->definition().parameters));
  r.StartManeuver(0.02, Frequencies());
  const std::vector<double> x = Samples();
  size_t k = 0;
  for (auto _ : state) {
    r.Update(&x[3 * k], &x[3 * k + 2]);
    k = (k + 1) % 4096;
  }
  benchmark::DoNotOptimize(r.samples());
  state.counters["estimated"] = static_cast<double>(r.estimated().size());
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_RecursiveModelUpdatePerSample)->Unit(benchmark::kNanosecond);

// The estimates and standard errors after 1000 samples.
void BM_RecursiveModelSolve(benchmark::State& state) {
  const auto model = ShortPeriod();
  flightid::RecursiveFrequencyEquationError r(
      model,
      flightid::ParameterSet::FromDeclarations(model->definition().parameters));
  r.StartManeuver(0.02, Frequencies());
  const std::vector<double> x = Samples();
  for (size_t k = 0; k < 1000; ++k) r.Update(&x[3 * k], &x[3 * k + 2]);
  for (auto _ : state) benchmark::DoNotOptimize(r.Solve().values.size());
}
BENCHMARK(BM_RecursiveModelSolve)->Unit(benchmark::kMicrosecond);

}  // namespace
