// `flightid linearize`: the linear model of a model file at an operating point
// (flightid/models/linearize.h, exact Jacobians by automatic
// differentiation), its longitudinal and lateral-directional blocks in
// stability axes with the dimensional derivatives and modes
// (flightid/models/aircraft_linearization.h). The operating point is usually
// the one `flightid trim --operating_point=<csv>` wrote; with --parameters the
// identified model at the fit's operating point.
#include <gflags/gflags.h>

#include <iostream>

#include "command.h"
#include "commands.h"
#include "flightid/core/error.h"
#include "flightid/core/names.h"
#include "flightid/core/output_set.h"
#include "flightid/io/model_file.h"
#include "flightid/io/parameter_table.h"
#include "flightid/io/state_space_file.h"
#include "flightid/models/aircraft_linearization.h"
#include "flightid/models/linearize.h"
#include "flightid/pipeline/fitted_model.h"
#include "flightid/report/linear_report.h"
#include "flightid/trim/operating_point.h"

DEFINE_string(at,
              "",
              "The operating point: a table (name,value,unit: flightid trim "
              "--operating_point) or name=value pairs in SI; states and "
              "inputs not given are 0. With --parameters and no --at: the "
              "fit's operating point.");
DEFINE_string(state_space,
              "",
              "Also write A and B as a state-space file (flightid modes reads "
              "it).");
DECLARE_string(parameters);  // shared_flags.cc

namespace flightid::apps {

namespace {

// The operating point of --at: a table file or name=value pairs, states and
// inputs by name (others 0).
void ReadPoint(const std::string& at,
               const CompiledModel& model,
               std::vector<double>* x,
               std::vector<double>* u) {
  std::map<std::string, double> point;
  if (at.find('=') != std::string::npos) {
    point = NameValues("at", at);
  } else {
    const io::ParameterTable table = io::ReadParameterTable(at);
    for (const auto& e : table.entries()) point[e.name] = e.value;
  }
  NamedOperatingPoint(model, point, "--at", x, u);
}

}  // namespace

int RunLinearize(const LinearizeCommand& c,
                 std::ostream& out,
                 std::ostream& err) {
  if ((c.model.empty() && c.parameters.empty()) ||
      (c.at.empty() && c.parameters.empty())) {
    err << "flightid linearize: usage: flightid linearize <model.yaml> "
           "--at=<point.csv>|name=value,... [--state_space=<out.csv>] "
           "[--parameters=DIR]\n";
    return kExitBadInput;
  }
  return Guarded("linearize", err, [&]() -> int {
    const ModelAtValues m = LoadModelAtValues(c.model, c.parameters);
    const CompiledModel& model = *m.model;
    const std::string& source = m.description;
    std::vector<double> x, u;
    std::string at = c.at;
    if (m.fitted && at.empty()) {
      const OperatingPoint point = OperatingPointOf(*m.fitted);
      x = point.x, u = point.u;
      at = "the fit's operating point (" + point.description + ")";
    }
    if (!c.at.empty()) ReadPoint(c.at, model, &x, &u);
    const StateSpaceModel ss = LinearizeModel(model, m.values, x, u);
    std::string text = FormatStateSpace(
        ss, "linearization of " + source + " at " + at +
                " (automatic differentiation: exact to rounding; SI units)");
    try {
      text += FormatAircraftBlocks(ExtractAircraftBlocks(ss, x), source);
    } catch (const InputError& e) {
      text += std::string("\n(no aircraft blocks: ") + e.what() + ")\n";
    }
    if (!c.state_space.empty()) {
      WriteOutputFiles(
          "linearize",
          {{c.state_space, "--state_space",
            io::FormatStateSpaceFile(ss, "linearization of " + source + " at " +
                                             at + " (flightid linearize)")}});
      text += "\nwrote " + c.state_space + "\n";
    }
    out << text;
    return kExitOk;
  });
}

namespace {
int LinearizeFromFlags(const std::vector<std::string>& positional) {
  if (positional.size() > 1) {
    std::cerr << "flightid linearize: expected one model file\n";
    return kExitBadInput;
  }
  LinearizeCommand c;
  c.model = positional.empty() ? "" : positional[0];
  c.at = FLAGS_at;
  c.state_space = FLAGS_state_space;
  c.parameters = FLAGS_parameters;
  return RunLinearize(c, std::cout, std::cerr);
}
}  // namespace

FLIGHTID_REGISTER_COMMAND(
    linearize,
    "linearize",
    "the linear model (A, B, C, D) of a model file at an operating point, its "
    "stability-axis blocks, dimensional derivatives and modes",
    "flightid linearize <model.yaml> --at=<point.csv>|name=value,... "
    "[--state_space=<out.csv>] | flightid linearize --parameters=DIR",
    __FILE__,
    &LinearizeFromFlags,
    {"parameters"});

}  // namespace flightid::apps
