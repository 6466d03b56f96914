// Static longitudinal stability and trim of a linear coefficient model (Nelson
// ch. 2; Etkin & Reid sec. 2.3):
//   Cm = Cm0 + Cma alpha + Cmde de,      CL = CLa (alpha - alpha0L) + CLde de
// Pitch stiffness dCm/dalpha = Cma; with Cma = CLa (h - hn) the neutral point
// is hn = h - Cma/CLa and the static margin hn - h = -Cma/CLa (fractions of
// cbar). Trim: Cm = 0 and CL = CL_trim = W / (1/2 rho V^2 S):
//   de_trim = (CLa Cm0 + Cma (CL_trim + CLa alpha0L)) / (Cma CLde - Cmde CLa)
//   alpha_trim = alpha0L + (CL_trim - CLde de_trim) / CLa
#pragma once

#include <string>
#include <vector>

namespace flightid {

struct LinearCoefficientModel {
  double CLa = 0, alpha0 = 0, CLde = 0;  // 1/rad, rad (zero-lift angle), 1/rad
  double Cm0 = 0, Cma = 0, Cmde = 0;     // -, 1/rad, 1/rad
  double xcg = 0.25;                     // c.g. position, fraction of cbar
  bool Check(std::string* why) const;
};

struct StaticStability {
  double pitch_stiffness;  // dCm/dalpha, 1/rad
  double neutral_point;    // fraction of cbar
  double static_margin;    // fraction of cbar, positive = stable
};

StaticStability AnalyzeStaticStability(const LinearCoefficientModel& model);

struct LinearTrimPoint {
  double airspeed;  // m/s
  double CL_trim;   // -
  double alpha;     // rad
  double elevator;  // rad
};

// Throws NumericalError when Cma CLde - Cmde CLa = 0 (the elevator cannot
// trim).
LinearTrimPoint LinearTrim(const LinearCoefficientModel& model,
                           double weight,     // N
                           double density,    // kg/m^3
                           double wing_area,  // m^2
                           double airspeed);  // m/s
std::vector<LinearTrimPoint> LinearTrimCurve(
    const LinearCoefficientModel& model,
    double weight,
    double density,
    double wing_area,
    const std::vector<double>& airspeeds);

}  // namespace flightid
