// `flightid fit` and `flightid check`.
#include <gflags/gflags.h>

#include <cmath>
#include <iostream>
#include <memory>

#include "command.h"
#include "commands.h"
#include "flightid/core/error.h"
#include "flightid/core/memory.h"
#include "flightid/core/parallel_for.h"
#include "flightid/pipeline/check_pipeline.h"
#include "flightid/pipeline/fit_folder.h"
#include "flightid/pipeline/fit_pipeline.h"
#include "flightid/pipeline/reconstruct_pipeline.h"
#include "flightid/pipeline/recursive_fit_pipeline.h"

DECLARE_string(out);  // shared_flags.cc (fit, reconstruct)
DECLARE_bool(quiet);  // shared_flags.cc (fit, reconstruct)
DEFINE_bool(report, false, "Also write DIR/report.html (needs --out).");
DEFINE_bool(recursive,
            false,
            "Replay the maneuvers through the real-time frequency-domain "
            "estimator (needs fit: band:) and print how the estimates and "
            "their sigmas converge, the end against the batch "
            "frequency_equation_error estimate; writes nothing.");
DEFINE_double(interval,
              1.0,
              "With --recursive: the time between printed estimates, s.");

namespace flightid::apps {

int RunFit(const FitCommand& c, std::ostream& out, std::ostream& err) {
  if (c.experiment.empty()) {
    err << "flightid fit: give the experiment file: flightid fit "
           "experiment.yaml --out=DIR\n";
    return kExitBadInput;
  }
  if (c.report && c.out.empty()) {
    err << "flightid fit: --report needs --out=DIR\n";
    return kExitBadInput;
  }
  return Guarded("fit", err, [&]() -> int {
    // The heap and stack the fit will use, mapped at once (core/memory.h),
    // and the pool's worker started while the inputs are read.
    PrefaultMemory(size_t{1} << 20, size_t{128} << 10);
    StartParallelWorkers();
    const Experiment experiment = LoadExperiment(c.experiment);
    // Opened once the inputs are read (they are then refused as outputs) and
    // before the fit (a refusal costs nothing).
    std::unique_ptr<OutputFolder> folder;
    if (!c.out.empty()) folder = OpenFitFolder(c.out);
    FitPipelineOptions options;
    options.fit = experiment.spec.fit;
    options.threads = c.threads;
    const FittedModel fitted = FitOrReconstruct(
        experiment, options,
        CommandLine().empty() ? "flightid fit " + c.experiment : CommandLine(),
        c.out);
    if (folder) WriteFitFolder(fitted, c.report, folder.get());
    const FitSummary& fit = fitted.fit;
    out << (c.quiet ? fit.BriefReport() + "\n" : fit.log + fit.FullReport());
    if (!c.out.empty() && !c.quiet)
      out << "wrote " << c.out << "/" << FitFolderFiles(fitted, c.report)
          << "\n";
    return fit.converged() ? kExitOk : kExitFailure;
  });
}

int RunRecursiveFit(const RecursiveFitCommand& c,
                    std::ostream& out,
                    std::ostream& err) {
  if (c.experiment.empty()) {
    err << "flightid fit: give the experiment file: flightid fit "
           "experiment.yaml --recursive\n";
    return kExitBadInput;
  }
  if (!(c.interval_s > 0) || !std::isfinite(c.interval_s)) {
    err << "flightid fit: --interval must be a positive time in s\n";
    return kExitBadInput;
  }
  return Guarded("fit", err, [&]() -> int {
    const RecursiveFitReport r =
        RunRecursiveFit(LoadExperiment(c.experiment), c.interval_s);
    out << r.FormatText();
    return std::isfinite(r.MaxRelativeDifference()) ? kExitOk : kExitFailure;
  });
}

int RunCheck(const std::string& path, std::ostream& out, std::ostream& err) {
  if (path.empty()) {
    err << "flightid check: give the file: flightid check experiment.yaml "
           "(or a model, maneuver or reference table)\n";
    return kExitBadInput;
  }
  return Guarded("check", err, [&]() -> int {
    try {
      out << CheckFile(path);
    } catch (const InputError& e) {
      // The one message line on err; what to do about it on out.
      out << CheckNextStep(path, e);
      throw;
    }
    return kExitOk;
  });
}

namespace {

int FitFromFlags(const std::vector<std::string>& positional) {
  if (positional.size() != 1) {
    std::cerr << "flightid fit: expected one experiment file (flightid fit "
                 "experiment.yaml --out=DIR)\n";
    return kExitBadInput;
  }
  if (FLAGS_recursive) {
    if (!FLAGS_out.empty() || FLAGS_report) {
      std::cerr << "flightid fit: --recursive writes nothing; drop --out and "
                   "--report\n";
      return kExitBadInput;
    }
    return RunRecursiveFit({positional[0], FLAGS_interval}, std::cout,
                           std::cerr);
  }
  FitCommand c;
  c.experiment = positional[0];
  c.out = FLAGS_out;
  c.quiet = FLAGS_quiet;
  c.report = FLAGS_report;
  return RunFit(c, std::cout, std::cerr);
}

int CheckFromFlags(const std::vector<std::string>& positional) {
  if (positional.size() != 1) {
    std::cerr << "flightid check: expected one file (flightid check "
                 "experiment.yaml)\n";
    return kExitBadInput;
  }
  return RunCheck(positional[0], std::cout, std::cerr);
}

}  // namespace

FLIGHTID_REGISTER_COMMAND(
    fit,
    "fit",
    "estimate the free parameters of a model from flight data (output error, "
    "equation error, stepwise regression, frequency-domain equation and output "
    "error, filter error, flight-path reconstruction)",
    "flightid fit <experiment.yaml> [--out=DIR] [--report] [--quiet] | "
    "--recursive [--interval=1]",
    __FILE__,
    &FitFromFlags,
    {"out", "quiet"});
// `check` takes no flags of its own; its help lists none.
FLIGHTID_REGISTER_COMMAND(
    check,
    "check",
    "validate an experiment (or a model file, maneuver or reference table) "
    "without fitting, and print what it found",
    "flightid check <experiment.yaml|model.yaml|maneuver.yaml|table.csv>",
    "check (no flags)",
    &CheckFromFlags);

}  // namespace flightid::apps
