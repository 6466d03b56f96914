#include "flightid/report/linear_report.h"

#include <cstdio>
#include <sstream>

#include "flightid/core/format.h"
#include "flightid/core/units.h"
#include "flightid/modes/aircraft_modes.h"
#include "flightid/report/mode_report.h"

namespace flightid {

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

}  // namespace

std::string FormatStateSpace(const StateSpaceModel& ss,
                             const std::string& title) {
  std::ostringstream out;
  out << title << "\n";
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
  return out.str();
}

std::string FormatAircraftBlocks(const AircraftBlocks& blocks,
                                 const std::string& source) {
  std::ostringstream out;
  const FlightCondition& fc = blocks.condition;
  out << "\nflight condition: V = " << FormatNumber("%.6g", fc.airspeed)
      << " m/s, alpha0 = "
      << FormatNumber("%.6g", fc.alpha0 * kDegreesPerRadian)
      << " deg, gamma0 = "
      << FormatNumber("%.6g", fc.gamma0 * kDegreesPerRadian) << " deg\n";
  for (const auto* b : {&blocks.longitudinal, &blocks.lateral}) {
    if (b->states.empty()) continue;
    out << "\n"
        << b->description << ":\n"
        << Matrix(b->A, b->states, b->states);
    out << "\n"
        << FormatModesText(AnalyzeStateSpaceModes(*b, source),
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
  return out.str();
}

}  // namespace flightid
