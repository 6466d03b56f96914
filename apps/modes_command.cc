#include "modes_command.h"

#include <gflags/gflags.h>

#include <iostream>

#include "command.h"
#include "flightid/core/error.h"
#include "flightid/io/state_space_file.h"
#include "flightid/modes/aircraft_modes.h"
#include "flightid/report/mode_report.h"

DEFINE_string(
    model,
    "",
    "Derivative table (CSV name,value,unit[,note]) or state-space file "
    "(states,...; A,...; B,...) to analyse.");
DEFINE_string(
    axes,
    "native",
    "Axes of the linear models: native (as the table gives them), "
    "body or stability (exact similarity transform with the table's alpha0).");
DEFINE_bool(json, false, "Print the analysis as JSON instead of a table.");
DEFINE_bool(phasors, false, "Also print each mode's eigenvector as phasors.");
DEFINE_string(normalize_on,
              "",
              "State to normalize the eigenvector phasors on (default: the "
              "largest component).");

namespace flightid::apps {

int RunModes(const ModesOptions& options,
             std::ostream& out,
             std::ostream& err) {
  if (options.model.empty()) {
    err << "flightid modes: --model=<table.csv> is required (see 'flightid "
           "help modes')\n";
    return kExitBadInput;
  }
  return Guarded("modes", err, [&]() -> int {
    AircraftModes modes;
    if (io::LooksLikeStateSpaceFile(options.model)) {
      if (options.axes != "native") {
        err << "flightid modes: --axes applies to derivative tables, not to "
               "the state-space file "
            << options.model << "\n";
        return kExitBadInput;
      }
      modes = AnalyzeStateSpaceModes(io::ReadStateSpaceFile(options.model),
                                     options.model);
    } else {
      modes =
          AnalyzeAircraftModes(ReadAircraftTable(options.model), options.axes);
    }
    const ModeReportOptions report{options.phasors, options.normalize_on};
    out << (options.json ? FormatModesJson(modes, report)
                         : FormatModesText(modes, report));
    return kExitOk;
  });
}

namespace {
int RunFromFlags(const std::vector<std::string>& positional) {
  if (!positional.empty()) {
    std::cerr << "flightid modes: unexpected argument '" << positional[0]
              << "' (the table is given with --model=)\n";
    return kExitBadInput;
  }
  ModesOptions options;
  options.model = FLAGS_model;
  options.axes = FLAGS_axes;
  options.json = FLAGS_json;
  options.phasors = FLAGS_phasors;
  options.normalize_on = FLAGS_normalize_on;
  return RunModes(options, std::cout, std::cerr);
}
}  // namespace

FLIGHTID_REGISTER_COMMAND(
    modes,
    "modes",
    "modal analysis of a derivative table or state-space model, with "
    "reduced-order approximations and published values",
    "flightid modes --model=<table.csv|statespace.csv> [--axes=body|stability] "
    "[--json] [--phasors]",
    __FILE__,
    &RunFromFlags);

}  // namespace flightid::apps
