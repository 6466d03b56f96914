// Cost of the foundation's building blocks: reading a derivative table,
// building the linear models, the modal analysis with classification, and a
// linear step response.
#include <benchmark/benchmark.h>

#include <string>

#include "flightid/modes/aircraft_modes.h"
#include "flightid/simulate/linear_simulation.h"

namespace {

std::string Nt33a() {
  return std::string(FLIGHTID_SOURCE_DIR) +
         "/datasets/aircraft/nt33a/derivatives.csv";
}

void BM_ReadTableAndAnalyzeModes(benchmark::State& state) {
  for (auto _ : state) {
    const auto modes = flightid::AnalyzeAircraftModes(
        flightid::ReadAircraftTable(Nt33a()), "native");
    benchmark::DoNotOptimize(modes.models.size());
  }
}
BENCHMARK(BM_ReadTableAndAnalyzeModes)->Unit(benchmark::kMicrosecond);

void BM_AnalyzeModes(benchmark::State& state) {
  const auto aircraft = flightid::ReadAircraftTable(Nt33a());
  const auto models = flightid::BuildLinearModels(aircraft, "native");
  for (auto _ : state) {
    benchmark::DoNotOptimize(flightid::AnalyzeModes(models[0]).modes.size());
  }
}
BENCHMARK(BM_AnalyzeModes)->Unit(benchmark::kMicrosecond);

void BM_StepResponse(benchmark::State& state) {
  const auto aircraft = flightid::ReadAircraftTable(Nt33a());
  const auto models = flightid::BuildLinearModels(aircraft, "native");
  const double duration = static_cast<double>(state.range(0)) * 0.01;
  for (auto _ : state) {
    benchmark::DoNotOptimize(
        flightid::StepResponse(models[0], 0, duration, 0.01).outputs.rows());
  }
  state.SetItemsProcessed(state.iterations() * state.range(0));
}
BENCHMARK(BM_StepResponse)
    ->Arg(1000)
    ->Arg(10000)
    ->Arg(100000)
    ->Unit(benchmark::kMicrosecond);

}  // namespace

// main(): bench/bench_main.cc.
