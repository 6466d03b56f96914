// `flightid init`: an experiment file for a user's own log and model, with a
// comment on every guess (flightid/pipeline/init_pipeline.h); then the file is
// loaded as `flightid check` loads it, and what to edit next is printed.
#include <gflags/gflags.h>

#include <filesystem>
#include <iostream>

#include "command.h"
#include "commands.h"
#include "flightid/core/error.h"
#include "flightid/core/output_set.h"
#include "flightid/identify/experiment.h"
#include "flightid/pipeline/init_pipeline.h"

DEFINE_string(experiment,
              "",
              "The experiment file to write (default: <log>.experiment.yaml "
              "beside the first log). An existing file is not replaced.");
DEFINE_string(time,
              "",
              "The log's time column (default: the column named time, t, "
              "Time [s], time_s, ..., else the first).");
DECLARE_string(log);    // shared_flags.cc
DECLARE_string(model);  // shared_flags.cc

namespace flightid::apps {

int RunInit(const InitCommand& c, std::ostream& out, std::ostream& err) {
  if (c.logs.empty() || c.model.empty()) {
    err << "flightid init: usage: flightid init --log=<flight.csv> "
           "--model=<model.yaml> [--experiment=<file.yaml>] [--time=COL]\n";
    return kExitBadInput;
  }
  return Guarded("init", err, [&]() -> int {
    InitOptions options;
    options.logs = SplitList(c.logs);
    options.model = c.model;
    options.experiment = c.experiment.empty()
                             ? ExperimentPathForLog(options.logs.front())
                             : c.experiment;
    options.time_column = c.time;
    if (std::filesystem::exists(options.experiment)) {
      throw InputError(options.experiment, 0, 0,
                       "exists; flightid init does not replace it (give "
                       "--experiment=<new file>, or remove it)");
    }
    const InitSummary summary = InitExperiment(options);
    WriteOutputFiles(
        "init", {{options.experiment,
                  c.experiment.empty() ? "" : "--experiment", summary.yaml}});
    out << "wrote " << options.experiment << ": time column '"
        << summary.time_column << "', " << summary.segments << " segment"
        << (summary.segments == 1 ? "" : "s") << ", " << summary.channels.size()
        << " channels:\n";
    for (const auto& g : summary.channels)
      out << "  " << g.model_name << " <- " << g.why << "\n";
    for (const auto& n : summary.next)
      out << "next: " << options.experiment << ": " << n << "\n";
    if (!summary.complete) {
      out << "the experiment is not complete: edit the line above, then "
             "flightid check "
          << options.experiment << "\n";
      return kExitFailure;
    }
    // Loaded as check and fit load it: a problem the guesses left is named
    // with its file and line.
    try {
      const Experiment e = LoadExperiment(options.experiment);
      out << "ok: the experiment loads (" << e.segments.size() << " segment"
          << (e.segments.size() == 1 ? "" : "s")
          << "); fit it with: flightid fit " << options.experiment
          << " --out=DIR\n";
    } catch (const InputError& e) {
      out << "next: " << e.what() << "\n";
      return kExitFailure;
    }
    return kExitOk;
  });
}

namespace {
int InitFromFlags(const std::vector<std::string>& positional) {
  if (!positional.empty()) {
    std::cerr << "flightid init: unexpected argument '" << positional[0]
              << "' (the log is given with --log=, the model with --model=)\n";
    return kExitBadInput;
  }
  return RunInit({FLAGS_log, FLAGS_model, FLAGS_experiment, FLAGS_time},
                 std::cout, std::cerr);
}
}  // namespace

FLIGHTID_REGISTER_COMMAND(
    init,
    "init",
    "write an experiment file for your own log and model: the channel map "
    "guessed from column names and units, segments from gaps in time, a "
    "comment on every guess",
    "flightid init --log=<flight.csv>[,more.csv] --model=<model.yaml> "
    "[--experiment=<file.yaml>] [--time=COL]",
    __FILE__,
    &InitFromFlags,
    {"log", "model"});

}  // namespace flightid::apps
