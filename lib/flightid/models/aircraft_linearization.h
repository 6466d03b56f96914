// The aircraft view of a linearization (flightid/models/linearize.h): the
// longitudinal and lateral-directional blocks in stability axes and the
// dimensional derivatives read from them (Etkin & Reid 1996, ch. 4; Stevens,
// Lewis & Johnson 2016, sec. 3.5-3.7).
//
// From a model with body velocities (u, v, w) or air data (V, alpha, beta),
// body rates p q r and Euler angles phi theta:
//   longitudinal x = [u/V, alpha, q, theta]: body [u, w, q, theta] rotated by
//     the trim angle of attack (flightid/models/linear_models.h,
//     LongitudinalBodyToStability);
//   lateral x = [beta, p, phi, r]: beta = v / V, stability-axis rates.
// With the longitudinal stability-axis equations of linear_models.h
// (alpha-dot derivatives zero, as for any model without alpha-dot terms):
//   Xu = A11, Xa = V A12, Zu = A21, Za = V A22, Zq = V (A23 - 1),
//   Mu = A31 / V, Ma = A32, Mq = A33; X_d = V B1, Z_d = V B2, M_d = B3;
// lateral: Yb = V A11, Yp = V A12, Yr = V (A14 + 1), and the primed moment
// derivatives L'b = A21, L'p = A22, L'r = A24, N'b = A41, N'p = A42,
// N'r = A44; Y_d = V B1, L'_d = B2, N'_d = B4.
// The blocks are the whole linear model only at a symmetric trim (wings level,
// no sideslip); `coupling` measures what they leave out.
#pragma once

#include <string>
#include <vector>

#include "flightid/core/state_space.h"
#include "flightid/models/linear_models.h"

namespace flightid {

struct NamedDerivative {
  std::string name, unit;
  double value = 0;
};

struct AircraftBlocks {
  FlightCondition condition;  // of the linearization point
  bool has_longitudinal = false, has_lateral = false;
  StateSpaceModel longitudinal, lateral;  // stability axes
  std::vector<NamedDerivative> derivatives;
  // max |A(block, other)| / max |A(block, block)|: 0 when the longitudinal
  // and lateral blocks decouple from each other and from the other states.
  double coupling = 0;
};

// `linear` is the linearization of the model at the state x0 (SI, in the
// model's state order). Throws InputError when the model lacks the states of
// both blocks.
AircraftBlocks ExtractAircraftBlocks(const StateSpaceModel& linear,
                                     const std::vector<double>& x0,
                                     double gravity = 9.80665);

}  // namespace flightid
