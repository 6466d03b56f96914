// `flightid modes`: the modal analysis of a derivative table or state-space
// file, or of the model a fit identified.
#include <gflags/gflags.h>

#include <iostream>

#include "command.h"
#include "commands.h"
#include "flightid/core/error.h"
#include "flightid/io/state_space_file.h"
#include "flightid/modes/aircraft_modes.h"
#include "flightid/pipeline/fitted_model.h"
#include "flightid/report/mode_report.h"

DECLARE_string(model);       // shared_flags.cc
DECLARE_string(parameters);  // shared_flags.cc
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

int RunModes(const ModesCommand& c, std::ostream& out, std::ostream& err) {
  if (c.model.empty() == c.parameters.empty()) {
    err << "flightid modes: give --model=<table.csv> or --parameters=DIR (see "
           "'flightid help modes')\n";
    return kExitBadInput;
  }
  return Guarded("modes", err, [&]() -> int {
    const ModeReportOptions report{c.phasors, c.normalize_on};
    if (!c.parameters.empty()) {
      const FittedModel fitted = LoadFittedModel(c.parameters);
      const OperatingPoint point = OperatingPointOf(fitted);
      const FittedModes modes = ModesOf(fitted, point);
      const AircraftModes analysis =
          AnalyzeStateSpaceModes(modes.linear, c.parameters);
      out << (c.json ? FormatModesJson(analysis, report)
                     : FormatModesText(analysis, report));
      if (!c.json) {
        out << "\nmodes of the identified model (1-sigma, first-order from "
               "the covariance; "
            << point.description << ")\n"
            << FormatModesWithUncertainty(modes.modes);
        for (const auto& n : fitted.notes) out << "note: " << n << "\n";
      }
      return kExitOk;
    }
    AircraftModes modes;
    if (io::LooksLikeStateSpaceFile(c.model)) {
      if (c.axes != "native") {
        err << "flightid modes: --axes applies to derivative tables, not to "
               "the state-space file "
            << c.model << "\n";
        return kExitBadInput;
      }
      modes = AnalyzeStateSpaceModes(io::ReadStateSpaceFile(c.model), c.model);
    } else {
      modes = AnalyzeAircraftModes(ReadAircraftTable(c.model), c.axes);
    }
    out << (c.json ? FormatModesJson(modes, report)
                   : FormatModesText(modes, report));
    return kExitOk;
  });
}

namespace {
int ModesFromFlags(const std::vector<std::string>& positional) {
  if (!positional.empty()) {
    std::cerr << "flightid modes: unexpected argument '" << positional[0]
              << "' (the table is given with --model=)\n";
    return kExitBadInput;
  }
  ModesCommand c;
  c.model = FLAGS_model;
  c.parameters = FLAGS_parameters;
  c.axes = FLAGS_axes;
  c.json = FLAGS_json;
  c.phasors = FLAGS_phasors;
  c.normalize_on = FLAGS_normalize_on;
  return RunModes(c, std::cout, std::cerr);
}
}  // namespace

FLIGHTID_REGISTER_COMMAND(
    modes,
    "modes",
    "modal analysis of a derivative table, a state-space model or a fitted "
    "model, with reduced-order approximations and published values",
    "flightid modes --model=<table.csv|statespace.csv> [--axes=body|stability] "
    "[--json] [--phasors] | flightid modes --parameters=DIR",
    __FILE__,
    &ModesFromFlags,
    {"parameters", "model"});

}  // namespace flightid::apps
