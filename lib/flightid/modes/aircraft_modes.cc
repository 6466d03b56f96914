#include "flightid/modes/aircraft_modes.h"

#include <cmath>
#include <limits>

namespace flightid {

double ModeQuantity(const ModeCharacteristics& c, const std::string& q) {
  if (q == "wn") return c.natural_frequency;
  if (q == "zeta") return c.damping_ratio;
  if (q == "inverse_time_constant") return c.inverse_time_constant;
  if (q == "time_constant") return c.time_constant;
  if (q == "period") return c.period;
  if (q == "t_half") return c.time_to_half;
  return std::numeric_limits<double>::quiet_NaN();
}

namespace {

void Compare(const AircraftData& aircraft, ModelModes* mm) {
  for (const auto& p : aircraft.published_modes) {
    ModeKind kind;
    if (!FromString(p.mode, &kind)) continue;
    const bool longitudinal =
        kind == ModeKind::kShortPeriod || kind == ModeKind::kPhugoid;
    if (longitudinal != (mm->analysis.family == ModeFamily::kLongitudinal))
      continue;
    const std::string unit = p.quantity == "wn" ? "rad/s" : p.unit;
    ModeComparison c{p.mode,
                     p.quantity,
                     unit,
                     p.value,
                     std::numeric_limits<double>::quiet_NaN(),
                     p.line,
                     p.note};
    if (const Mode* m = mm->analysis.Find(kind))
      c.computed = ModeQuantity(m->characteristics, p.quantity);
    mm->comparisons.push_back(c);
  }
}

}  // namespace

AircraftModes AnalyzeAircraftModes(const AircraftData& aircraft,
                                   const std::string& axes) {
  AircraftModes out;
  out.title = aircraft.title;
  out.source = aircraft.path;
  for (const StateSpaceModel& model : BuildLinearModels(aircraft, axes)) {
    ModelModes mm;
    mm.model = model;
    mm.analysis = AnalyzeModes(model);
    if (mm.analysis.family == ModeFamily::kLongitudinal) {
      if (const auto d = ApproximationLongitudinalSet(aircraft)) {
        mm.approximations = LongitudinalApproximations(aircraft.condition, *d);
      }
    } else if (mm.analysis.family == ModeFamily::kLateral) {
      if (const auto d = ApproximationLateralSet(aircraft)) {
        mm.approximations =
            LateralApproximations(aircraft.condition, *d, model);
      }
    }
    Compare(aircraft, &mm);
    for (const auto& w : mm.analysis.warnings)
      out.warnings.push_back(model.description + ": " + w);
    out.models.push_back(std::move(mm));
  }
  if (out.models.empty())
    out.warnings.push_back("the table defines no linear model");
  return out;
}

AircraftModes AnalyzeStateSpaceModes(const StateSpaceModel& model,
                                     const std::string& source) {
  AircraftModes out;
  out.title = model.description;
  out.source = source;
  ModelModes mm;
  mm.model = model;
  mm.analysis = AnalyzeModes(model);
  for (const auto& w : mm.analysis.warnings) out.warnings.push_back(w);
  out.models.push_back(std::move(mm));
  return out;
}

}  // namespace flightid
