// Monte Carlo of output error (Morelli & Klein 2016, sec. 6.5): many simulated
// flights, each fitted from the experiment's start values; the scatter of the
// estimates is compared with the mean reported standard error (the Cramer-Rao
// bound), and the 95 % intervals with the truth.
//
//  - RunMonteCarlo: the check of a fit. The fitted model is the truth; each
//    run replaces the measurements of every segment by its outputs plus white
//    Gaussian noise of the fitted covariance R.
//  - RunPlannedMonteCarlo: the tool for an input design before a flight. Each
//    run flies a maneuver file (flightid/simulate/synthetic_log.h: its inputs,
//    its sensors' noise, biases, delays ...) with its own seed, puts that
//    flight (as data, not text) in place of every data file of the
//    experiment, and fits. The truth is the maneuver's parameter values.
//    An experiment of method filter_error is fitted by filter error
//    (flightid/identify/filter_error.h): flights in turbulence.
//
// Estimated time shifts (shift: estimate) are followed like the model
// parameters: checking a fit, the clean data are the fitted model's outputs
// driven by the inputs as the fit shifted them (a shifted output's record is
// the clean output moved back by its shift); flying a maneuver, the truth of
// shift_<channel> is minus the delay of the maneuver's sensor of that column.
//
// The runs are independent and go on `threads` threads; the noise of run r
// depends on (seed, r) only, so the result does not depend on the thread count.
#pragma once

#include <string>
#include <vector>

#include "flightid/core/fit_summary.h"
#include "flightid/identify/output_error.h"
#include "flightid/simulate/maneuver_file.h"

namespace flightid {

struct MonteCarloOptions {
  int runs = 100;
  unsigned long long seed = 1;
  int threads = 0;  // 0: one per core
};

struct MonteCarloParameter {
  std::string name, unit;
  double truth = 0;       // SI
  double mean = 0;        // of the runs' estimates
  double scatter = 0;     // their sample standard deviation
  double mean_sigma = 0;  // the mean reported standard error
  double coverage = 0;  // fraction of runs with |estimate - truth| < 1.96 sigma
};

struct MonteCarloSummary {
  int runs = 0, converged_runs = 0;
  // The free model parameters, then the estimated shifts.
  std::vector<MonteCarloParameter> parameters;
  double coverage = 0;  // over all parameters and runs
};

// Runs that do not converge are left out (counted in converged_runs). Throws
// InputError when runs < 2.
MonteCarloSummary RunMonteCarlo(const Experiment& experiment,
                                const OutputErrorOptions& options,
                                const FitSummary& fit,
                                const MonteCarloOptions& mc);

// Run r flies `maneuver` with seed mc.seed + r. The maneuver's model may differ
// from the experiment's (a study of model-structure error); every free
// parameter of the experiment's model needs a value of that name in the
// maneuver's truth. Throws InputError otherwise, or when runs < 2.
MonteCarloSummary RunPlannedMonteCarlo(const ExperimentSpec& experiment,
                                       const ManeuverSpec& maneuver,
                                       const MonteCarloOptions& mc);

// The table `flightid montecarlo` prints: per parameter the truth, the mean
// estimate, the scatter, the mean reported sigma, their ratio and the 95 %
// coverage; then the coverage over every parameter and run. `truth` says
// what the truth was.
std::string FormatMonteCarlo(const MonteCarloSummary& mc,
                             const std::string& experiment,
                             const std::string& truth);

}  // namespace flightid
