// Text and JSON presentation of a modal analysis
// (flightid/modes/aircraft_modes.h). Every number carries its unit in the
// column header.
#pragma once

#include <string>

#include "flightid/modes/aircraft_modes.h"

namespace flightid {

struct ModeReportOptions {
  bool phasors = false;      // print eigenvectors as phasors
  std::string normalize_on;  // state to normalize the phasors on ("" = largest
                             // component)
};

std::string FormatModesText(const AircraftModes& modes,
                            const ModeReportOptions& options);
std::string FormatModesJson(const AircraftModes& modes,
                            const ModeReportOptions& options);

// "-0.9891 ± 1.243j" or "-2.2".
std::string FormatEigenvalue(const ModeCharacteristics& c);
// Number of agreeing significant digits, -log10(|a - b| / |b|), capped at 16
// (Ceres nist.cc).
double AgreeingDigits(double computed, double reference);

}  // namespace flightid
