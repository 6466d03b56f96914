// Filter-error speed (issue #17): the two cases of its speed targets.
//  - BM_FilterErrorLinear1500: the NT-33A linear longitudinal model file (4
//    states, 10 free derivatives, 5 outputs) with process noise on u and w
//    (2 terms, F and R estimated: the concentrated likelihood,
//    flightid/identify/filter_error.h), fitted to the bundled flight in
//    moderate Dryden turbulence (datasets/flights/nt33a-longitudinal-
//    turbulence: 1501 samples at 25 Hz) with the initial states estimated.
//    Target: <= 30 ms per fit.
//  - BM_FilterErrorNonlinear600: the nonlinear longitudinal point-mass model
//    file (datasets/models/longitudinal_point_mass.yaml, 11 free coefficients,
//    7 outputs), 600 samples (60 s at 10 Hz) of a synthetic flight with
//    sensor noise (BM_FitNonlinear600's case at its truth), process noise on
//    alpha and q, the gain of the linearization at the initial state
//    (extended Kalman filter, steady-state). Target: <= 100 ms per fit.
// The arg is the threads of the fit (2: both cores, as `flightid fit` uses
// them here; the one segment's sensitivities as two half-width filter runs at
// once). The label gives the fit's termination and solver iterations.
#include <benchmark/benchmark.h>

#include <string>

#include "flightid/identify/filter_error.h"
#include "flightid/identify/synthetic_experiment.h"
#include "flightid/io/experiment_file.h"
#include "point_mass_case.h"

namespace {

std::string Source(const std::string& p) {
  return std::string(FLIGHTID_SOURCE_DIR) + "/" + p;
}

void Fit(benchmark::State& state,
         const flightid::Experiment& e,
         const flightid::FilterErrorOptions& options) {
  const flightid::FitSummary s = flightid::EstimateFilterError(e, options);
  state.SetLabel(std::string(s.converged() ? "converged" : "NOT converged") +
                 ", " + std::to_string(s.solver_iterations) + " iterations");
  for (auto _ : state) {
    benchmark::DoNotOptimize(flightid::EstimateFilterError(e, options));
  }
}

void BM_FilterErrorLinear1500(benchmark::State& state) {
  flightid::ExperimentSpec spec = flightid::io::ReadExperimentFile(Source(
      "datasets/experiments/nt33a-longitudinal-turbulence/experiment.yaml"));
  spec.model_file = Source("datasets/models/nt33a_longitudinal_body.yaml");
  spec.fit.process_noise = {"u", "w"};
  const flightid::Experiment e = flightid::LoadExperiment(spec);
  flightid::FilterErrorOptions options =
      flightid::FilterErrorOptions::From(e.spec.fit, e);
  options.solver.num_threads = static_cast<int>(state.range(0));
  Fit(state, e, options);
}
BENCHMARK(BM_FilterErrorLinear1500)
    ->ArgName("threads")
    ->Arg(1)
    ->Arg(2)
    ->Unit(benchmark::kMillisecond);

void BM_FilterErrorNonlinear600(benchmark::State& state) {
  const flightid::Experiment e = flightid::MakeSyntheticExperiment(
      flightid::bench::PointMass600(FLIGHTID_SOURCE_DIR, 1.0));
  flightid::FilterErrorOptions options;
  options.process_noise = {"alpha", "q"};
  options.solver.num_threads = static_cast<int>(state.range(0));
  Fit(state, e, options);
}
BENCHMARK(BM_FilterErrorNonlinear600)
    ->ArgName("threads")
    ->Arg(1)
    ->Arg(2)
    ->Unit(benchmark::kMillisecond);

}  // namespace
