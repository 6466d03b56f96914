// `flightid fit <experiment> --recursive`: the real-time frequency-domain
// estimator (flightid/identify/recursive_frequency_estimator.h) replayed over
// the experiment's maneuvers, sample by sample, at the analysis frequencies of
// the experiment's fit: band; its estimates and standard errors every
// interval, the last ones against the batch frequency-domain equation error
// on the same data, frequencies and rule, and the measured cost of an update.
#pragma once

#include <string>

#include "flightid/core/fit_summary.h"
#include "flightid/identify/experiment.h"
#include "flightid/identify/recursive_frequency_estimator.h"

namespace flightid {

struct RecursiveFitReport {
  RecursiveFrequencyHistory history;
  FitSummary batch;  // frequency_equation_error on the same frequencies

  // max_i |recursive_i - batch_i| / |batch_i| at the end of the last
  // maneuver (NaN when the last estimate is not usable).
  double MaxRelativeDifference() const;
  // The convergence table (time, maneuver, each estimate with its sigma),
  // the end against the batch estimate, the cost per update.
  std::string FormatText() const;
};

// Throws InputError when the experiment has no band (fit: band:) or as
// frequency_equation_error does (unmeasured states, nonlinear in the
// parameters).
RecursiveFitReport RunRecursiveFit(const Experiment& experiment,
                                   double interval_s);

}  // namespace flightid
