// Internal to the identify layer: multiple shooting for output error
// (OutputErrorOptions::multiple_shooting; Bock & Plitt 1984, Jategaonkar 2015,
// ch. 9). Every segment is cut into pieces of about shooting_interval_s that
// share their boundary sample; each piece starts from its measured states (0
// where unmeasured), or from the initial states a previous multiple-shooting
// fit `from` estimated, all estimated; continuity residuals tie each piece's
// end to the next one's start. Output biases are not carried over to the
// pieces.
#pragma once

#include "flightid/core/fit_summary.h"
#include "flightid/core/parameter_set.h"
#include "flightid/identify/experiment.h"
#include "flightid/identify/output_error.h"

namespace flightid::internal {

// `uncertainty` as in EstimateOutputErrorCore; `from` may be null.
FitSummary MultipleShootingFit(const Experiment& experiment,
                               const ParameterSet& start,
                               const OutputErrorOptions& options,
                               bool uncertainty,
                               const FitSummary* from);

}  // namespace flightid::internal
