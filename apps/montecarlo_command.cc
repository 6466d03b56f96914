// `flightid montecarlo`: does the uncertainty a fit reports match the scatter
// of refits to simulated data, and what will a planned maneuver determine?
// (flightid/identify/monte_carlo.h)
//  - flightid montecarlo experiment.yaml: the fitted model is the truth;
//  - flightid montecarlo experiment.yaml --plan=m.yaml: each run flies m.yaml.
#include <gflags/gflags.h>

#include <iostream>

#include "command.h"
#include "commands.h"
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

int RunMonteCarlo(const MonteCarloCommand& c,
                  std::ostream& out,
                  std::ostream& err) {
  if (c.experiment.empty()) {
    err << "flightid montecarlo: usage: flightid montecarlo "
           "<experiment.yaml> [--plan=maneuver.yaml] [--runs=N] "
           "[--noise_seed=S] [--threads=T]\n";
    return kExitBadInput;
  }
  return Guarded("montecarlo", err, [&]() -> int {
    const MonteCarloOptions mc_options{c.runs, c.seed, c.threads};
    MonteCarloSummary mc;
    std::string truth = "this fit; noise: its R";
    auto require_output_error = [](const ExperimentSpec& spec) {
      if (spec.fit.method != FitMethod::kOutputError) {
        throw InputError(spec.path, spec.fit.source_line, 0,
                         "montecarlo checks output-error fits (fit: method: "
                         "output_error)");
      }
    };
    if (!c.plan.empty()) {
      const ExperimentSpec spec = io::ReadExperimentFile(c.experiment);
      // A planned flight may be fitted by filter error too (turbulence).
      if (spec.fit.method != FitMethod::kFilterError)
        require_output_error(spec);
      mc = RunPlannedMonteCarlo(spec, ReadManeuverFile(c.plan), mc_options);
      truth = c.plan + "; noise: its sensors";
    } else {
      const Experiment e = LoadExperiment(c.experiment);
      require_output_error(e.spec);
      const OutputErrorOptions options =
          OutputErrorOptions::From(e.spec.fit, e);
      const FitSummary fit = EstimateOutputError(e, options);
      if (!fit.converged()) {
        err << "flightid montecarlo: the fit of the data did not converge: "
            << fit.message << "\n";
        return kExitFailure;
      }
      mc = RunMonteCarlo(e, options, fit, mc_options);
    }
    out << FormatMonteCarlo(mc, c.experiment, truth);
    return kExitOk;
  });
}

namespace {
int MonteCarloFromFlags(const std::vector<std::string>& positional) {
  if (positional.size() != 1) {
    std::cerr << "flightid montecarlo: usage: flightid montecarlo "
                 "<experiment.yaml> [--plan=maneuver.yaml] [--runs=N] "
                 "[--noise_seed=S] [--threads=T]\n";
    return kExitBadInput;
  }
  MonteCarloCommand c;
  c.experiment = positional[0];
  c.plan = FLAGS_plan;
  c.runs = FLAGS_runs;
  c.seed = FLAGS_noise_seed;
  c.threads = FLAGS_threads;
  return RunMonteCarlo(c, std::cout, std::cerr);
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
    &MonteCarloFromFlags);

}  // namespace flightid::apps
