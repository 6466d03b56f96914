// U.S. Standard Atmosphere 1976 (NOAA-S/T 76-1562), 0 to 86 km geometric
// altitude.
//
// Seven layers of linear molecular-scale temperature T_M in geopotential
// altitude H, with the hydrostatic pressure law in each:
//   L != 0:  P = P_b (T_b / (T_b + L (H - H_b)))^(g0 M0 / (R* L))
//   L == 0:  P = P_b exp(-g0 M0 (H - H_b) / (R* T_b))
// H = r0 h / (r0 + h) (r0 = 6 356 766 m). Density rho = P M0 / (R* T_M);
// kinetic temperature T = T_M (M/M0), where M/M0 < 1 only between 80 and 86 km
// (the standard's Table 8); speed of sound a = sqrt(gamma R* T_M / M0); dynamic
// viscosity by Sutherland's law on T. Gravity g(h) = g0 / (1 + h/r0)^2.
#pragma once

#include <vector>

namespace flightid {

struct AtmosphereState {
  double temperature;        // K (kinetic)
  double pressure;           // Pa
  double density;            // kg/m^3
  double speed_of_sound;     // m/s
  double dynamic_viscosity;  // Pa*s
  double gravity;            // m/s^2
};

namespace atmosphere {
inline constexpr double kStandardGravity = 9.80665;  // m/s^2
inline constexpr double kEarthRadius = 6356766.0;  // m, r0 of the 1976 standard
inline constexpr double kGasConstant =
    8.31432;  // J/(mol K), R* of the 1976 standard
inline constexpr double kMolarMass = 0.0289644;  // kg/mol, M0 at sea level
inline constexpr double kHeatRatio = 1.4;
inline constexpr double kSutherlandBeta = 1.458e-6;  // kg/(m s K^0.5)
inline constexpr double kSutherlandS = 110.4;        // K
inline constexpr double kMinAltitude = 0.0;          // m geometric
inline constexpr double kMaxAltitude = 86000.0;      // m geometric
}  // namespace atmosphere

double GeopotentialFromGeometric(double geometric_altitude);
double GeometricFromGeopotential(double geopotential_altitude);
double GravityAtAltitude(double geometric_altitude);

// Throws InputError when the altitude is outside [0, 86 km].
AtmosphereState StandardAtmosphere(double geometric_altitude);

// Geometric altitudes (m) of the bases of the seven layers and the top (for
// tests and plots).
const double* LayerBaseGeopotentialAltitudes(int* count);

// One layer of the standard: linear molecular-scale temperature in
// geopotential altitude from its base, with the base's temperature and
// pressure chained from sea level.
struct AtmosphereLayer {
  double base;         // geopotential altitude, m
  double top;          // geopotential altitude, m
  double lapse;        // dT_M/dH, K/m
  double temperature;  // T_M at the base, K
  double pressure;     // at the base, Pa
};
// The seven layers, from sea level to 84.852 km geopotential (86 km
// geometric): what the model files' built-in atmosphere functions are written
// from (flightid/models/builtin_functions.h).
std::vector<AtmosphereLayer> StandardAtmosphereLayers();

}  // namespace flightid
