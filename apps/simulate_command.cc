// `flightid simulate`: a flight-test-like log from a model file and a maneuver
// file.
#include <gflags/gflags.h>

#include <iostream>

#include "command.h"
#include "commands.h"
#include "flightid/core/output_set.h"
#include "flightid/pipeline/fitted_model.h"
#include "flightid/pipeline/init_pipeline.h"
#include "flightid/simulate/synthetic_log.h"

DEFINE_string(maneuver,
              "",
              "Maneuver file (YAML: model, truth table, inputs, recorded "
              "channels with noise).");
DEFINE_string(aircraft,
              "",
              "Model file to fly in place of the maneuver's model: one "
              "maneuver, several aircraft.");
DECLARE_string(log);  // shared_flags.cc
DEFINE_uint64(
    seed,
    1,
    "Seed of the sensor noise; the same seed gives a byte-identical log.");
DECLARE_string(parameters);  // shared_flags.cc

namespace flightid::apps {

int RunSimulate(const SimulateCommand& c,
                std::ostream& out,
                std::ostream& err) {
  if (c.maneuver.empty() || c.log.empty()) {
    err << "flightid simulate: usage: flightid simulate "
           "--maneuver=<maneuver.yaml> --log=<log.csv> "
           "[--aircraft=<model.yaml>] [--seed=N] [--parameters=DIR]\n";
    return kExitBadInput;
  }
  return Guarded("simulate", err, [&]() -> int {
    ManeuverSpec maneuver = ReadManeuverFile(c.maneuver);
    if (!c.aircraft.empty()) {
      maneuver.model_file = c.aircraft;
      maneuver.aircraft_override = c.aircraft;
    }
    ParameterSet fitted;
    if (!c.parameters.empty())
      fitted = LoadFittedModel(c.parameters).fit.FittedParameters();
    const SyntheticLog log = GenerateSyntheticLog(
        maneuver, c.seed, c.parameters.empty() ? nullptr : &fitted,
        c.parameters);
    std::string truth = c.log;
    if (truth.size() > 4 && truth.compare(truth.size() - 4, 4, ".csv") == 0)
      truth.resize(truth.size() - 4);
    truth += ".truth.csv";
    // The experiment that fits the log: the maneuver's own channel map.
    const std::string experiment = ExperimentPathForLog(c.log);
    WriteOutputFiles(
        "simulate",
        {{c.log, "--log", SyntheticLogCsv(log)},
         {truth, "", log.truth_table},
         {experiment, "", ExperimentForManeuver(maneuver, c.log, experiment)}});
    out << "wrote " << c.log << " (" << log.samples() << " samples), " << truth
        << " and " << experiment << " (flightid fit " << experiment
        << " --out=DIR fits it)\n";
    return kExitOk;
  });
}

namespace {
int SimulateFromFlags(const std::vector<std::string>& positional) {
  if (!positional.empty()) {
    std::cerr << "flightid simulate: unexpected argument '" << positional[0]
              << "' (the maneuver is given with --maneuver=)\n";
    return kExitBadInput;
  }
  SimulateCommand c;
  c.maneuver = FLAGS_maneuver;
  c.aircraft = FLAGS_aircraft;
  c.log = FLAGS_log;
  c.seed = FLAGS_seed;
  c.parameters = FLAGS_parameters;
  return RunSimulate(c, std::cout, std::cerr);
}
}  // namespace

FLIGHTID_REGISTER_COMMAND(
    simulate,
    "simulate",
    "fly a model file through a maneuver and write a flight-test-like CSV log "
    "with its truth",
    "flightid simulate --maneuver=<maneuver.yaml> --log=<log.csv> "
    "[--aircraft=<model.yaml>] [--seed=N] [--parameters=DIR]",
    __FILE__,
    &SimulateFromFlags,
    {"parameters", "log"});

}  // namespace flightid::apps
