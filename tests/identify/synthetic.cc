#include "synthetic.h"

#include "flightid/io/model_file.h"
#include "test_util.h"

namespace flightid::testing {

Experiment MakeSyntheticExperiment(const SyntheticOptions& o) {
  SyntheticExperimentOptions s;
  s.model = io::ReadModelFile(SourcePath(o.model_file));
  s.truth = o.truth, s.start = o.start, s.noise_sigma = o.noise_sigma;
  s.segments = o.segments, s.duration_s = o.duration_s, s.dt = o.dt,
  s.seed = o.seed;
  s.estimate_initial_state = o.estimate_initial_state;
  s.input = o.input;
  s.amplitude = o.amplitude;
  s.initial_state = o.initial_state, s.input_offset = o.input_offset,
  s.input_scale = o.input_scale;
  return flightid::MakeSyntheticExperiment(s);
}

}  // namespace flightid::testing
