// The nonlinear longitudinal point-mass case of the benchmarks
// (identify_benchmark, filter_error_benchmark): the model file
// datasets/models/longitudinal_point_mass.yaml, 11 free coefficients, 600
// samples (60 s at 10 Hz), 7 outputs with sensor noise, elevator and thrust
// 3-2-1-1 about the trim; start values `start_factor` times the truth.
#pragma once

#include <string>

#include "flightid/identify/synthetic_experiment.h"
#include "flightid/io/model_file.h"

namespace flightid::bench {

inline SyntheticExperimentOptions PointMass600(const std::string& source_dir,
                                               double start_factor) {
  SyntheticExperimentOptions o;
  o.model = io::ReadModelFile(source_dir +
                              "/datasets/models/longitudinal_point_mass.yaml");
  for (const auto& p : o.model.parameters) {
    o.truth.push_back(p.value);
    o.start.push_back(start_factor * p.value);
  }
  o.noise_sigma = {0.1, 0.001, 0.001, 0.001, 0.005, 0.05, 0.05};
  o.duration_s = 59.9;
  o.dt = 0.1;
  o.input_scale = {1.0, 40000.0};
  o.initial_state = {104.67, 0.05, 0.05, 0.0};
  o.input_offset = {-0.02, 8000.0};
  return o;
}

}  // namespace flightid::bench
