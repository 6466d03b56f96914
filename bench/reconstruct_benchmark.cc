// Flight-path reconstruction (issue #19; flightid/pipeline/
// reconstruct_pipeline.h): one `flightid reconstruct` without its files, the
// output-error fit of the kinematic model (datasets/models/
// flight_path_reconstruction.yaml: 7 states, the IMU as 6 inputs) with the
// per-segment initial states, then the corrected log, on one thread:
//  - BM_Reconstruct/0: the bundled simulated flight datasets/experiments/
//    fpr-six-dof (1501 samples at 50 Hz, 7 outputs; 10 sensor errors, 2 delays
//    and 7 initial states free);
//  - BM_Reconstruct/1: the same flight in a constant wind, fpr-six-dof-wind
//    (10 outputs with the GPS velocity; 3 wind components free as well).
// The label gives the fit's termination and solver iterations.
#include <benchmark/benchmark.h>

#include <string>

#include "flightid/identify/experiment.h"
#include "flightid/pipeline/reconstruct_pipeline.h"

namespace {

void BM_Reconstruct(benchmark::State& state) {
  const char* const kExperiments[] = {"fpr-six-dof", "fpr-six-dof-wind"};
  const flightid::Experiment e = flightid::LoadExperiment(
      std::string(FLIGHTID_SOURCE_DIR) + "/datasets/experiments/" +
      kExperiments[state.range(0)] + "/experiment.yaml");
  flightid::FitPipelineOptions options;
  options.fit = e.spec.fit;
  options.threads = 1;
  const flightid::ReconstructionSummary r =
      flightid::ReconstructFlightPath(e, options);
  state.SetLabel(std::string(kExperiments[state.range(0)]) + ", " +
                 (r.fit.converged() ? "converged" : "NOT converged") + ", " +
                 std::to_string(r.fit.solver_iterations) + " iterations");
  for (auto _ : state) {
    benchmark::DoNotOptimize(
        flightid::ReconstructFlightPath(e, options).corrected_log.size());
  }
}
BENCHMARK(BM_Reconstruct)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

}  // namespace
