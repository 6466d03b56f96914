#include "flightid/trim/linear_trim.h"

#include <cmath>

#include "flightid/core/error.h"

namespace flightid {

bool LinearCoefficientModel::Check(std::string* why) const {
  if (!(CLa > 0.0)) {
    if (why) *why = "CLa must be positive";
    return false;
  }
  return true;
}

StaticStability AnalyzeStaticStability(const LinearCoefficientModel& m) {
  const double margin = -m.Cma / m.CLa;
  return {m.Cma, m.xcg + margin, margin};
}

LinearTrimPoint LinearTrim(const LinearCoefficientModel& m,
                           double weight,
                           double density,
                           double wing_area,
                           double airspeed) {
  const double cl_trim =
      weight / (0.5 * density * airspeed * airspeed * wing_area);
  const double det = m.Cma * m.CLde - m.Cmde * m.CLa;
  if (std::abs(det) <
      1e-12 * (std::abs(m.Cma * m.CLde) + std::abs(m.Cmde * m.CLa) + 1e-300)) {
    throw NumericalError(
        "cannot trim: Cma*CLde - Cmde*CLa = 0 (the elevator does not change "
        "the "
        "pitching moment independently of lift)");
  }
  const double de =
      (m.CLa * m.Cm0 + m.Cma * (cl_trim + m.CLa * m.alpha0)) / det;
  const double alpha = m.alpha0 + (cl_trim - m.CLde * de) / m.CLa;
  return {airspeed, cl_trim, alpha, de};
}

std::vector<LinearTrimPoint> LinearTrimCurve(
    const LinearCoefficientModel& m,
    double weight,
    double density,
    double wing_area,
    const std::vector<double>& airspeeds) {
  std::vector<LinearTrimPoint> curve;
  for (double v : airspeeds)
    curve.push_back(LinearTrim(m, weight, density, wing_area, v));
  return curve;
}

}  // namespace flightid
