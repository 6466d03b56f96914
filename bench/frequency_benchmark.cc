// Cost of the frequency-domain layer: the real-time recursive Fourier update
// per sample for a 6-parameter short-period model (states alpha, q, input
// elevator: 3 channels at 20 frequencies; 2 state equations of 3 regressors),
// the on-demand solve of its two regressions, and the batch finite Fourier
// transform of a record by recursion and by chirp-z.
#include <benchmark/benchmark.h>

#include <cmath>
#include <random>

#include "flightid/frequency/fourier_transform.h"
#include "flightid/frequency/recursive_fourier.h"

namespace {

flightid::RealTimeFrequencyRegressionOptions ShortPeriodOptions() {
  flightid::RealTimeFrequencyRegressionOptions o;
  o.frequencies_rad_per_s =
      Eigen::VectorXd::LinSpaced(20, 2 * M_PI * 0.1, 2 * M_PI * 1.5);
  o.sample_period_s = 0.02;
  o.num_states = 2;
  o.num_inputs = 1;
  return o;
}

// One Update per iteration: 2 states and 1 input into 3 x 20 transforms.
void BM_RealTimeUpdatePerSample(benchmark::State& state) {
  flightid::RealTimeFrequencyRegression rt(ShortPeriodOptions());
  std::mt19937 rng(1);
  std::normal_distribution<double> normal;
  std::vector<double> x(4096 * 3);
  for (double& v : x) v = normal(rng);
  size_t k = 0;
  for (auto _ : state) {
    rt.Update(&x[3 * k], &x[3 * k + 2]);
    k = (k + 1) % 4096;
  }
  benchmark::DoNotOptimize(rt.transform().transforms().data());
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_RealTimeUpdatePerSample)->Unit(benchmark::kNanosecond);

// Both regressions (estimates and standard errors) on the current transforms.
void BM_RealTimeSolve(benchmark::State& state) {
  flightid::RealTimeFrequencyRegression rt(ShortPeriodOptions());
  std::mt19937 rng(1);
  std::normal_distribution<double> normal;
  for (int k = 0; k < 1000; ++k) {
    const double x[2] = {normal(rng), normal(rng)}, u = normal(rng);
    rt.Update(x, &u);
  }
  for (auto _ : state) benchmark::DoNotOptimize(rt.SolveAll().size());
}
BENCHMARK(BM_RealTimeSolve)->Unit(benchmark::kMicrosecond);

// Batch transform of 3 channels of N samples at 100 uniform frequencies.
void BM_FiniteFourierTransform(benchmark::State& state) {
  const Eigen::Index n = state.range(0);
  const Eigen::MatrixXd x = Eigen::MatrixXd::Random(n, 3);
  const Eigen::VectorXd w = Eigen::VectorXd::LinSpaced(100, 0.5, 15.0);
  flightid::FourierTransformOptions o;
  o.evaluation = state.range(1) == 0 ? flightid::FourierEvaluation::kRecursion
                                     : flightid::FourierEvaluation::kChirpZ;
  for (auto _ : state)
    benchmark::DoNotOptimize(
        flightid::FiniteFourierTransform(x, 0.01, w, o).data());
  state.SetLabel(state.range(1) == 0 ? "recursion" : "chirp-z");
}
BENCHMARK(BM_FiniteFourierTransform)
    ->Args({10000, 0})
    ->Args({10000, 1})
    ->Args({100000, 0})
    ->Args({100000, 1})
    ->Unit(benchmark::kMicrosecond);

}  // namespace

// main(): bench/bench_main.cc.
