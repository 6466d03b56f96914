// Interprets a derivative table (flightid/io/parameter_table.h) as an aircraft
// at one flight condition: the flight condition, the longitudinal and lateral
// derivative sets in whichever axes the table uses, and the published modal
// values it quotes.
//
// Names the table may use (SI after conversion; every unit is checked against
// its dimension):
// clang-format off
//   condition   V qbar alpha0 gamma0 W m g S b cbar mach altitude Ix Iy Iz Ixz
//               de_trim
//   stability   Xu Xa Zu Za Zadot Zq Mu Ma Madot Mq  X|Z|M + de|dt
//               (alpha aliases: Xalpha ...)
//   body        Xu Xw Zu Zw Zwdot Zq Mu Mw Mwdot Mq  X|Z|M + de|dt
//   lateral     Yb Yp Yr Lb Lp Lr Nb Np Nr  Y|L|N + da|dr
//               (unprimed, stability axes, with Ixz)
//   primed      Yv Lb_prime ... Nr_prime, Yda_star Ydr_star, Lda_prime ...
//               (body axes, CR-2144)
//   modes       mode.<short_period|phugoid|roll|spiral|dutch_roll|roll_spiral>.<quantity>,
//               quantity = wn zeta inverse_time_constant time_constant period t_half
// clang-format on
// An unknown name is an error naming the line and the closest known name.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "flightid/io/parameter_table.h"
#include "flightid/models/linear_models.h"

namespace flightid {

struct PublishedModeValue {
  std::string mode;      // "short_period", ...
  std::string quantity;  // "wn", "zeta", "inverse_time_constant", ...
  double value = 0.0;    // SI
  std::string unit;      // SI unit
  std::string note;
  int line = 0;
};

struct AircraftData {
  std::string title;
  std::string path;
  FlightCondition condition;
  double mass = 0.0;  // kg, 0 if not given
  double Ix = 0.0, Iy = 0.0, Iz = 0.0, Ixz = 0.0;
  std::optional<LongitudinalStabilityDerivatives> longitudinal_stability;
  std::optional<LongitudinalBodyDerivatives> longitudinal_body;
  std::optional<LateralStabilityDerivatives> lateral_stability;
  std::optional<LateralPrimedDerivatives> lateral_primed;
  std::vector<PublishedModeValue> published_modes;

  bool HasLongitudinal() const {
    return longitudinal_stability || longitudinal_body;
  }
  bool HasLateral() const { return lateral_stability || lateral_primed; }
};

// Throws InputError (file, line, column) for an unknown name, a unit of the
// wrong dimension, a table mixing body- and stability-axis longitudinal
// derivatives, or a missing airspeed.
AircraftData InterpretDerivativeTable(const io::ParameterTable& table);
AircraftData ReadAircraftTable(const std::string& path);

// Stability-axis longitudinal derivatives for the reduced-order approximations:
// the table's own, or from body-axis ones with Za = V Zw, Ma = V Mw, Madot = V
// Mwdot, Zadot = V Zwdot, Xa = V Xw (the body/stability difference of order
// alpha0 is neglected, as in the approximations).
std::optional<LongitudinalStabilityDerivatives> ApproximationLongitudinalSet(
    const AircraftData& a);
// Primed lateral derivatives for the approximations.
std::optional<LateralPrimedDerivatives> ApproximationLateralSet(
    const AircraftData& a);

// The full linear models of the table, in its native axes or transformed to
// `axes`
// ("native", "body", "stability").
std::vector<StateSpaceModel> BuildLinearModels(const AircraftData& a,
                                               const std::string& axes);

}  // namespace flightid
