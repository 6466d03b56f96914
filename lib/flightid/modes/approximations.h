// Reduced-order mode approximations (Nelson, "Flight Stability and Automatic
// Control", 2nd ed., sec. 4.4-4.5 and 5.4-5.5; McRuer, Ashkenas & Graham,
// "Aircraft Dynamics and Automatic Control", ch. 6-7), printed beside the full
// model so the user sees which physics dominate.
//
// Longitudinal (stability-axis derivatives):
//   short period, 2-state   alpha' = (Za/V) alpha + q,  q' = (Ma + Madot Za/V)
//   alpha + (Mq + Madot) q short period, crude     lambda^2 - (Mq + Madot)
//   lambda - Ma = 0:
//                           wn = sqrt(-Ma), zeta = -(Mq + Madot) / (2 wn)
//   phugoid, 2-state        x = [u/V, theta], A = [[Xu, -g/V], [-Zu, 0]]:
//                           lambda^2 - Xu lambda - g Zu / V = 0
//   phugoid, Lanchester     wn = sqrt(2) g / V, zeta = 0
// Lateral (primed derivatives):
//   roll, 1-state           lambda = Lp (tau = -1/Lp), steady roll rate p_ss =
//   -Lda da / Lp spiral                  lambda = -a0/a1 of the full lateral
//   characteristic polynomial
//                           (the small root when the roots are well separated,
//                           MAG ch. 7)
//   Dutch roll, 2-state     x = [beta, r], A = [[Yv, Yr* - 1], [N'b, N'r]]
#pragma once

#include <string>
#include <vector>

#include "flightid/models/linear_models.h"
#include "flightid/modes/modal_analysis.h"

namespace flightid {

struct ModeApproximation {
  std::string name;  // e.g. "2-state short period"
  ModeKind kind;
  std::vector<ModeCharacteristics>
      roots;         // one (real root or upper member of a pair) or two reals
  std::string note;  // e.g. "p_ss = 3.0 (rad/s)/rad of aileron"
};

std::vector<ModeApproximation> LongitudinalApproximations(
    const FlightCondition& fc, const LongitudinalStabilityDerivatives& d);

// `full_lateral` supplies the characteristic polynomial for the spiral root.
std::vector<ModeApproximation> LateralApproximations(
    const FlightCondition& fc,
    const LateralPrimedDerivatives& d,
    const StateSpaceModel& full_lateral);

// Roots of the 2x2 matrix [[a, b], [c, d]], as characteristics (one pair or two
// reals).
std::vector<ModeCharacteristics> RootsOf2x2(double a,
                                            double b,
                                            double c,
                                            double d);

}  // namespace flightid
