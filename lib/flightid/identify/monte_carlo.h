// Simulation check of the uncertainty a fit reports (the Monte Carlo of
// Morelli & Klein 2016, sec. 6.5): the fitted model is taken as the truth.
// Each run replaces the measurements of every segment by the truth's outputs
// plus white Gaussian noise of the fitted covariance R, fits again from the
// experiment's start values, and records the estimates. The scatter of the
// estimates is then compared with the mean reported standard error, and the
// 95 % intervals with the truth.
#pragma once

#include <string>
#include <vector>

#include "flightid/identify/output_error.h"

namespace flightid {

struct MonteCarloParameter {
  std::string name, unit;
  double truth = 0;       // the fit's estimate
  double mean = 0;        // of the runs' estimates
  double scatter = 0;     // their sample standard deviation
  double mean_sigma = 0;  // the mean reported standard error
  double coverage = 0;  // fraction of runs with |estimate - truth| < 1.96 sigma
};

struct MonteCarloSummary {
  int runs = 0, converged_runs = 0;
  std::vector<MonteCarloParameter> parameters;  // the free model parameters
  double coverage = 0;                          // over all parameters and runs
};

// Runs that do not converge are left out (counted in converged_runs). Throws
// InputError when runs < 2.
MonteCarloSummary RunMonteCarlo(const Experiment& experiment,
                                const OutputErrorOptions& options,
                                const OutputErrorSummary& fit,
                                int runs,
                                unsigned long long seed);

}  // namespace flightid
