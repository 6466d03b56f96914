// `flightid montecarlo`: does the uncertainty a fit reports match the scatter
// of refits to simulated data? (flightid/identify/monte_carlo.h)
#include <gflags/gflags.h>

#include <cstdio>
#include <iostream>

#include "command.h"
#include "flightid/core/error.h"
#include "flightid/identify/monte_carlo.h"

DEFINE_int32(runs, 100, "Number of simulated flights to refit.");
DEFINE_uint64(noise_seed, 1, "Seed of the simulated measurement noise.");

namespace flightid::apps {
namespace {

int RunMonteCarloCommand(const std::vector<std::string>& positional) {
  if (positional.size() != 1) {
    std::cerr << "flightid montecarlo: usage: flightid montecarlo "
                 "<experiment.yaml> [--runs=N] [--noise_seed=S]\n";
    return kExitBadInput;
  }
  try {
    const Experiment e = LoadExperiment(positional[0]);
    if (e.spec.fit.method != "output_error") {
      throw InputError(e.spec.path, e.spec.fit.line, 0,
                       "montecarlo checks output-error fits (fit: method: "
                       "output_error)");
    }
    const OutputErrorOptions options = OutputErrorOptionsFromExperiment(e);
    const OutputErrorSummary fit = EstimateOutputError(e, options);
    if (!fit.converged) {
      std::cerr << "flightid montecarlo: the fit of the data did not "
                   "converge: "
                << fit.termination << "\n";
      return kExitFailure;
    }
    const MonteCarloSummary mc =
        RunMonteCarlo(e, options, fit, FLAGS_runs, FLAGS_noise_seed);
    std::cout << "Monte Carlo of " << positional[0] << ": " << mc.converged_runs
              << " of " << mc.runs
              << " refits converged (truth: this fit; noise: its R)\n";
    char b[200];
    std::snprintf(b, sizeof(b), "  %-10s %14s %14s %12s %12s %8s %9s  %s\n",
                  "parameter", "truth", "mean", "scatter", "mean sigma",
                  "ratio", "95% cov.", "unit");
    std::cout << b;
    for (const auto& p : mc.parameters) {
      std::snprintf(b, sizeof(b),
                    "  %-10s %14.6g %14.6g %12.3g %12.3g %8.3f %9.3f  %s\n",
                    p.name.c_str(), p.truth, p.mean, p.scatter, p.mean_sigma,
                    p.scatter / p.mean_sigma, p.coverage, p.unit.c_str());
      std::cout << b;
    }
    std::snprintf(b, sizeof(b),
                  "  95 %% intervals cover the truth in %.1f %% of %d cases\n",
                  100 * mc.coverage,
                  mc.converged_runs * static_cast<int>(mc.parameters.size()));
    std::cout << b;
    return kExitOk;
  } catch (const InputError& e) {
    std::cerr << "flightid montecarlo: " << e.what() << "\n";
    return kExitBadInput;
  } catch (const NumericalError& e) {
    std::cerr << "flightid montecarlo: " << e.what() << "\n";
    return kExitFailure;
  }
}

}  // namespace

FLIGHTID_REGISTER_COMMAND(
    montecarlo,
    "montecarlo",
    "refit simulated flights of a fitted model: reported sigma against the "
    "observed scatter, and interval coverage",
    "flightid montecarlo <experiment.yaml> [--runs=N] [--noise_seed=S]",
    __FILE__,
    &RunMonteCarloCommand);

}  // namespace flightid::apps
