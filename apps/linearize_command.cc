// `flightid linearize`: the linear model of a model file at an operating point
// (flightid/models/linearize.h, exact Jacobians by automatic
// differentiation), its longitudinal and lateral-directional blocks in
// stability axes with the dimensional derivatives and modes
// (flightid/models/aircraft_linearization.h). The operating point is usually
// the one `flightid trim --operating_point=<csv>` wrote.
#include <gflags/gflags.h>

#include <cstdio>
#include <iostream>

#include "command.h"
#include "flightid/core/atomic_file.h"
#include "flightid/core/error.h"
#include "flightid/core/names.h"
#include "flightid/io/model_file.h"
#include "flightid/io/parameter_table.h"
#include "flightid/io/state_space_file.h"
#include "flightid/models/aircraft_linearization.h"
#include "flightid/models/linearize.h"
#include "flightid/modes/aircraft_modes.h"
#include "flightid/report/mode_report.h"

DEFINE_string(at,
              "",
              "The operating point: a table (name,value,unit: flightid trim "
              "--operating_point) or name=value pairs in SI; states and "
              "inputs not given are 0.");
DEFINE_string(state_space,
              "",
              "Also write A and B as a state-space file (flightid modes reads "
              "it).");

namespace flightid::apps {
namespace {

// M with its row and column names; rows of A and B are state derivatives.
std::string Matrix(const Eigen::MatrixXd& M,
                   const std::vector<Signal>& rows,
                   const std::vector<Signal>& columns,
                   const char* row_suffix = "_dot") {
  std::string text = "  " + std::string(14, ' ');
  char cell[64];
  for (const Signal& c : columns) {
    std::snprintf(cell, sizeof(cell), " %13s", c.name.c_str());
    text += cell;
  }
  text += "\n";
  for (Eigen::Index i = 0; i < M.rows(); ++i) {
    std::snprintf(cell, sizeof(cell), "  %-14s",
                  (rows[static_cast<size_t>(i)].name + row_suffix).c_str());
    text += cell;
    for (Eigen::Index j = 0; j < M.cols(); ++j) {
      std::snprintf(cell, sizeof(cell), " %13.6g", M(i, j));
      text += cell;
    }
    text += "\n";
  }
  return text;
}

int RunLinearize(const std::vector<std::string>& positional) {
  if (positional.size() != 1 || FLAGS_at.empty()) {
    std::cerr << "flightid linearize: usage: flightid linearize <model.yaml> "
                 "--at=<point.csv>|name=value,... [--state_space=<out.csv>]\n";
    return kExitBadInput;
  }
  return Guarded("linearize", std::cerr, [&]() -> int {
    std::map<std::string, double> point;
    if (FLAGS_at.find('=') != std::string::npos) {
      point = NameValues("at", FLAGS_at);
    } else {
      const io::ParameterTable table = io::ReadParameterTable(FLAGS_at);
      for (const auto& e : table.entries()) point[e.name] = e.value;
    }
    const CompiledModel model(io::ReadModelFile(positional[0]));
    const ModelDefinition& d = model.definition();
    std::vector<double> x(d.states.size(), 0.0), u(d.inputs.size(), 0.0);
    for (const auto& [name, value] : point) {
      const int i = model.FindState(name), j = model.FindInput(name);
      if (i >= 0) {
        x[static_cast<size_t>(i)] = value;
      } else if (j >= 0) {
        u[static_cast<size_t>(j)] = value;
      } else {
        std::vector<std::string> names;
        for (const auto& q : d.states) names.push_back(q.name);
        for (const auto& q : d.inputs) names.push_back(q.name);
        throw InputError("--at: '" + name + "' is neither a state nor an " +
                         "input of " + positional[0] + DidYouMean(name, names));
      }
    }
    std::vector<double> parameters;
    for (const auto& p : d.parameters) parameters.push_back(p.value);
    const StateSpaceModel ss = LinearizeModel(model, parameters, x, u);
    std::ostringstream out;
    out << "linearization of " << positional[0] << " at " << FLAGS_at
        << " (automatic differentiation: exact to rounding; SI units)\n";
    out << "\nstates:";
    for (const Signal& s : ss.states)
      out << " " << s.name << " [" << s.unit << "]";
    out << "\ninputs:";
    for (const Signal& s : ss.inputs)
      out << " " << s.name << " [" << s.unit << "]";
    out << "\n\nA:\n" << Matrix(ss.A, ss.states, ss.states);
    out << "\nB:\n" << Matrix(ss.B, ss.states, ss.inputs);
    out << "\nC (outputs:";
    for (const Signal& s : ss.outputs)
      out << " " << s.name << " [" << s.unit << "]";
    out << "):\n" << Matrix(ss.C, ss.outputs, ss.states, "");
    out << "\nD:\n" << Matrix(ss.D, ss.outputs, ss.inputs, "");
    AircraftBlocks blocks;
    bool aircraft = true;
    try {
      blocks = ExtractAircraftBlocks(ss, x);
    } catch (const InputError& e) {
      aircraft = false;
      out << "\n(no aircraft blocks: " << e.what() << ")\n";
    }
    if (aircraft) {
      const FlightCondition& fc = blocks.condition;
      out << "\nflight condition: V = " << FormatNumber("%.6g", fc.airspeed)
          << " m/s, alpha0 = "
          << FormatNumber("%.6g", fc.alpha0 * 57.29577951308232)
          << " deg, gamma0 = "
          << FormatNumber("%.6g", fc.gamma0 * 57.29577951308232) << " deg\n";
      for (const auto* b : {&blocks.longitudinal, &blocks.lateral}) {
        if (b->states.empty()) continue;
        out << "\n"
            << b->description << ":\n"
            << Matrix(b->A, b->states, b->states);
        out << "\n"
            << FormatModesText(AnalyzeStateSpaceModes(*b, positional[0]),
                               ModeReportOptions());
      }
      out << "\ndimensional derivatives (stability axes; primed: Ixz "
             "eliminated):\n";
      char line[160];
      for (const NamedDerivative& n : blocks.derivatives) {
        std::snprintf(line, sizeof(line), "  %-8s %14.7g  %s\n", n.name.c_str(),
                      n.value, n.unit.c_str());
        out << line;
      }
      out << "\ncoupling of the blocks to the other states: "
          << FormatNumber("%.3g", blocks.coupling)
          << (blocks.coupling < 1e-9
                  ? " (they are the whole linear model)\n"
                  : " (not a symmetric trim: the blocks leave this out)\n");
    }
    if (!FLAGS_state_space.empty()) {
      WriteFilesAtomically(
          {{FLAGS_state_space,
            io::FormatStateSpaceFile(ss, "linearization of " + positional[0] +
                                             " at " + FLAGS_at +
                                             " (flightid linearize)")}});
      out << "\nwrote " << FLAGS_state_space << "\n";
    }
    std::cout << out.str();
    return kExitOk;
  });
}

}  // namespace

FLIGHTID_REGISTER_COMMAND(
    linearize,
    "linearize",
    "the linear model (A, B, C, D) of a model file at an operating point, its "
    "stability-axis blocks, dimensional derivatives and modes",
    "flightid linearize <model.yaml> --at=<point.csv>|name=value,... "
    "[--state_space=<out.csv>]",
    __FILE__,
    &RunLinearize);

}  // namespace flightid::apps
