// Internal to the report layer: the writer of the identification report
// (flightid/report/html_report.h), one function per section, and the table
// cells its sections share. The page, its summary for review, the warnings,
// the data, the model and the provenance are written in html_report.cc; the
// results (estimates, process noise, correlation, time histories, frequency
// responses, modes, prediction, convergence) in html_report_results.cc.
#pragma once

#include <array>
#include <sstream>
#include <string>

#include "flightid/report/html_report.h"

namespace flightid::internal {

// A number in a table cell: "&ndash;" where there is none.
std::string Num(double v, const char* f = "%.4g");

// A mode's natural frequency, damping ratio and inverse time constant, each
// as "value <plus_minus> sigma"; `none` for the first two of a real mode.
std::array<std::string, 3> ModeCells(const ModeWithUncertainty& m,
                                     const std::string& plus_minus,
                                     const std::string& none);

// Markdown cells: a pipe or a line break would end the cell or the row, and
// HTML in a cell would be rendered by most viewers.
std::string MdEscape(const std::string& s);

class ReportWriter {
 public:
  explicit ReportWriter(const ReportInputs& in) : in_(in), fit_(*in.fit) {}

  IdentificationReport Write();

 private:
  // The page, its summary, the inputs and the provenance (html_report.cc).
  void Header();
  void Summary();
  std::string MethodText() const;
  void Warnings();
  void Data();
  void Model();
  void Provenance();
  void InitialStates();

  // The results (html_report_results.cc).
  void Estimates();
  void ProcessNoise();
  void Correlation();
  void TimeHistories();
  void FrequencyResponses();
  void EquivalentSystem(const ReportEquivalentSystem& e);
  void Modes();
  void Prediction();
  void Convergence();

  const ReportInputs& in_;
  const FitSummary& fit_;
  std::ostringstream h_, md_;
};

}  // namespace flightid::internal
