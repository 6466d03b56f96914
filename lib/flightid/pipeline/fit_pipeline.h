// One identification as `flightid fit` runs it (COLMAP's controllers/: the
// estimators stay free functions, the pipeline chooses and chains them):
//
//   method stepwise_regression   choose the terms, fix the others at 0, then
//                                equation error
//   method equation_error        equation error; its estimates flown through
//                                the data for time histories and R
//   method output_error          output error from the model file's values,
//                                or (start_values: equation_error) from an
//                                equation-error fit's estimates
//   method filter_error          filter error (process noise estimated), from
//                                the same start values
//
// The result is one FitSummary whatever the path, with the data, the
// experiment as used and the input files with their SHA-256 attached: what
// flightid/io/fit_files.h writes and every later command reads.
#pragma once

#include <string>

#include "flightid/core/fit_options.h"
#include "flightid/core/fit_summary.h"
#include "flightid/identify/experiment.h"

namespace flightid {

struct FitPipelineOptions {
  // The options of the experiment file's fit: block.
  FitOptions fit;
  // Threads for the residual blocks of a multi-maneuver fit (0: one per
  // core); batch runs whole fits in parallel and asks for 1.
  int threads = 0;
  bool IsValid(std::string* why) const;
};

// Throws InputError for options the experiment cannot meet (e.g. a fixed
// noise variance missing for an output), NumericalError where the method's
// computation is impossible (a start that diverges with multiple shooting
// off).
FitSummary FitExperiment(const Experiment& experiment,
                         const FitPipelineOptions& options);

// The data, experiment, model name, input files (with SHA-256), version and
// date (now, UTC) of a summary, from the experiment it was fitted to.
void AttachProvenance(const Experiment& experiment, FitSummary* summary);

// A segment's data as a fit records them (name, file, dt, time, inputs,
// measured outputs, the initial state it starts from), without the model's
// outputs.
SegmentTimeHistory TimeHistoryOf(const Segment& segment);

}  // namespace flightid
