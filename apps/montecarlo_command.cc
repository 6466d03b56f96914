// `flightid montecarlo`: does the uncertainty a fit reports match the scatter
// of refits to simulated data, and what will a planned maneuver determine?
// (flightid/identify/monte_carlo.h)
//  - flightid montecarlo experiment.yaml: the fitted model is the truth;
//  - flightid montecarlo experiment.yaml --plan=m.yaml: each run flies m.yaml.
#include <gflags/gflags.h>

#include <cstdio>
#include <iostream>

#include "command.h"
#include "flightid/core/error.h"
#include "flightid/identify/monte_carlo.h"
#include "flightid/io/experiment_file.h"

DEFINE_int32(runs, 100, "Number of simulated flights to refit.");
DEFINE_uint64(noise_seed, 1, "Seed of the simulated measurement noise.");
DEFINE_string(plan,
              "",
              "A planned maneuver (flightid simulate's file): each run flies "
              "it in place of the experiment's data; its parameters are the "
              "truth.");
DEFINE_int32(threads, 0, "Refits run at once (0: one per core).");

namespace flightid::apps {
namespace {

int RunMonteCarloCommand(const std::vector<std::string>& positional) {
  if (positional.size() != 1) {
    std::cerr << "flightid montecarlo: usage: flightid montecarlo "
                 "<experiment.yaml> [--plan=maneuver.yaml] [--runs=N] "
                 "[--noise_seed=S] "
                 "[--threads=T]\n";
    return kExitBadInput;
  }
  return Guarded("montecarlo", std::cerr, [&]() -> int {
    const MonteCarloOptions mc_options{FLAGS_runs, FLAGS_noise_seed,
                                       FLAGS_threads};
    MonteCarloSummary mc;
    std::string truth = "this fit; noise: its R";
    if (!FLAGS_plan.empty()) {
      const io::ExperimentSpec spec = io::ReadExperimentFile(positional[0]);
      if (spec.fit.method != "output_error") {
        throw InputError(spec.path, spec.fit.line, 0,
                         "montecarlo fits by output error (fit: method: "
                         "output_error)");
      }
      mc = RunPlannedMonteCarlo(spec, ReadManeuverFile(FLAGS_plan), mc_options);
      truth = FLAGS_plan + "; noise: its sensors";
    } else {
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
      mc = RunMonteCarlo(e, options, fit, mc_options);
    }
    std::cout << "Monte Carlo of " << positional[0] << ": " << mc.converged_runs
              << " of " << mc.runs << " refits converged (truth: " << truth
              << ")\n";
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
  });
}

}  // namespace

FLIGHTID_REGISTER_COMMAND(
    montecarlo,
    "montecarlo",
    "refit simulated flights (of the fitted model, or of a planned "
    "maneuver): reported sigma against the observed scatter, and coverage",
    "flightid montecarlo <experiment.yaml> [--plan=maneuver.yaml] [--runs=N] "
    "[--noise_seed=S] [--threads=T]",
    __FILE__,
    &RunMonteCarloCommand);

}  // namespace flightid::apps
