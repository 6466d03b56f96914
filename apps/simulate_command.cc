// `flightid simulate`: a flight-test-like log from a model file and a maneuver
// file.
#include <gflags/gflags.h>

#include <iostream>

#include "command.h"
#include "flightid/core/atomic_file.h"
#include "flightid/core/error.h"
#include "flightid/simulate/synthetic_log.h"

DEFINE_string(maneuver,
              "",
              "Maneuver file (YAML: model, truth table, inputs, recorded "
              "channels with noise).");
DEFINE_string(aircraft,
              "",
              "Model file to fly in place of the maneuver's model: one "
              "maneuver, several aircraft.");
DEFINE_string(
    log,
    "",
    "Output CSV log; the truth table is written beside it as <log>.truth.csv.");
DEFINE_uint64(
    seed,
    1,
    "Seed of the sensor noise; the same seed gives a byte-identical log.");

namespace flightid::apps {
namespace {

int RunSimulate(const std::vector<std::string>& positional) {
  if (!positional.empty() || FLAGS_maneuver.empty() || FLAGS_log.empty()) {
    std::cerr << "flightid simulate: usage: flightid simulate "
                 "--maneuver=<maneuver.yaml> --log=<log.csv> "
                 "[--aircraft=<model.yaml>] "
                 "[--seed=N]\n";
    return kExitBadInput;
  }
  return Guarded("simulate", std::cerr, [&]() -> int {
    ManeuverSpec maneuver = ReadManeuverFile(FLAGS_maneuver);
    if (!FLAGS_aircraft.empty()) {
      maneuver.model_file = FLAGS_aircraft;
      maneuver.aircraft_override = FLAGS_aircraft;
    }
    const SyntheticLog log = GenerateSyntheticLog(maneuver, FLAGS_seed);
    std::string truth = FLAGS_log;
    if (truth.size() > 4 && truth.compare(truth.size() - 4, 4, ".csv") == 0)
      truth.resize(truth.size() - 4);
    truth += ".truth.csv";
    WriteFilesAtomically({{FLAGS_log, log.csv}, {truth, log.truth}});
    std::cout << "wrote " << FLAGS_log << " (" << log.samples
              << " samples) and " << truth << "\n";
    return kExitOk;
  });
}

}  // namespace

FLIGHTID_REGISTER_COMMAND(
    simulate,
    "simulate",
    "fly a model file through a maneuver and write a flight-test-like CSV log "
    "with its truth",
    "flightid simulate --maneuver=<maneuver.yaml> --log=<log.csv> "
    "[--aircraft=<model.yaml>] [--seed=N]",
    __FILE__,
    &RunSimulate);

}  // namespace flightid::apps
