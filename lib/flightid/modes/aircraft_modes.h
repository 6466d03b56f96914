// The modal analysis of a whole derivative table: each linear model
// (longitudinal, lateral) with its modes, its reduced-order approximations and
// the comparison with the published modal values the table quotes. This is what
// `flightid modes` prints.
#pragma once

#include <string>
#include <vector>

#include "flightid/models/derivative_table.h"
#include "flightid/modes/approximations.h"
#include "flightid/modes/modal_analysis.h"

namespace flightid {

struct ModeComparison {
  std::string mode;      // "short_period"
  std::string quantity;  // "wn", "zeta", "inverse_time_constant", "period", ...
  std::string unit;      // SI
  double published = 0.0;
  double computed = 0.0;  // NaN when the model has no such mode
  int line = 0;           // line of the table
  std::string note;
  double RelativeError() const { return (computed - published) / published; }
  bool Available() const { return computed == computed; }
};

// The value of `quantity` for a mode ("wn", "zeta", "inverse_time_constant",
// "time_constant", "period", "t_half"); NaN when undefined.
double ModeQuantity(const ModeCharacteristics& c, const std::string& quantity);

struct ModelModes {
  StateSpaceModel model;
  ModalAnalysis analysis;
  std::vector<ModeApproximation> approximations;
  std::vector<ModeComparison> comparisons;
};

struct AircraftModes {
  std::string title;
  std::string source;
  std::vector<ModelModes> models;
  std::vector<std::string> warnings;
};

// axes: "native", "body" or "stability" (flightid/models/derivative_table.h).
AircraftModes AnalyzeAircraftModes(const AircraftData& aircraft,
                                   const std::string& axes);

// A bare state-space model (no derivatives, so no approximations).
AircraftModes AnalyzeStateSpaceModes(const StateSpaceModel& model,
                                     const std::string& source);

}  // namespace flightid
