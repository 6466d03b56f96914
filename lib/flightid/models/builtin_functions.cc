#include "flightid/models/builtin_functions.h"

#include <string>

#include "flightid/atmosphere/standard_atmosphere.h"
#include "flightid/core/format.h"

namespace flightid {

namespace {

// A number written so that it reads back to the same double.
std::string N(double v) {
  const std::string s = FormatRoundTrip(v);
  return v < 0 ? "(" + s + ")" : s;
}

// Geopotential altitude H of the geometric altitude h, held within the
// standard's range.
std::string Geopotential() {
  using namespace atmosphere;
  const std::vector<AtmosphereLayer> layers = StandardAtmosphereLayers();
  const std::string h =
      "min(max(h, " + N(kMinAltitude) + "), " + N(kMaxAltitude) + ")";
  return "(" + N(kEarthRadius) + "*" + h + "/(" + N(kEarthRadius) + " + " + h +
         "))";
}

// The layer-clamped altitude Hc_i - H_i of layer i (the top layer is not
// clamped above: h itself is, at 86 km geometric, which is 0.05 m above the
// layer table's 84.852 km geopotential).
std::string Within(const AtmosphereLayer& l, const std::string& H) {
  const bool top = l.top >= StandardAtmosphereLayers().back().top;
  const std::string above = "max(" + H + ", " + N(l.base) + ")";
  return "(" + (top ? above : "min(" + above + ", " + N(l.top) + ")") + " - " +
         N(l.base) + ")";
}

std::string MolecularTemperature() {
  const std::string H = Geopotential();
  std::string t = N(StandardAtmosphereLayers().front().temperature);
  for (const AtmosphereLayer& l : StandardAtmosphereLayers()) {
    if (l.lapse != 0.0) t += " + " + N(l.lapse) + "*" + Within(l, H);
  }
  return "(" + t + ")";
}

std::string Pressure() {
  using namespace atmosphere;
  const double gm_over_r = kStandardGravity * kMolarMass / kGasConstant;
  const std::string H = Geopotential();
  std::string p = N(StandardAtmosphereLayers().front().pressure);
  for (const AtmosphereLayer& l : StandardAtmosphereLayers()) {
    if (l.lapse == 0.0) {
      p += "*exp(" + N(-gm_over_r / l.temperature) + "*" + Within(l, H) + ")";
    } else {
      p += "*((" + N(l.temperature) + " + " + N(l.lapse) + "*" + Within(l, H) +
           ")/" + N(l.temperature) + ")^" + N(-gm_over_r / l.lapse);
    }
  }
  return "(" + p + ")";
}

std::vector<InlineFunction> Make() {
  using namespace atmosphere;
  std::vector<InlineFunction> f;
  const std::string T = MolecularTemperature(), P = Pressure();
  f.push_back({"temperature",
               {"h"},
               {"m"},
               "K",
               T,
               "molecular-scale temperature of the 1976 standard atmosphere"});
  f.push_back({"pressure",
               {"h"},
               {"m"},
               "Pa",
               P,
               "pressure of the 1976 standard atmosphere"});
  f.push_back({"density",
               {"h"},
               {"m"},
               "kg/m^3",
               P + "*" + N(kMolarMass / kGasConstant) + "/" + T,
               "density of the 1976 standard atmosphere"});
  f.push_back(
      {"speed_of_sound",
       {"h"},
       {"m"},
       "m/s",
       "sqrt(" + N(kHeatRatio * kGasConstant / kMolarMass) + "*" + T + ")",
       "speed of sound of the 1976 standard atmosphere"});
  f.push_back({"euler_phi_dot",
               {"phi", "theta", "p", "q", "r"},
               {"rad", "rad", "rad/s", "rad/s", "rad/s"},
               "rad/s",
               "p + (q*sin(phi) + r*cos(phi))*tan(theta)",
               "roll-angle rate of the 3-2-1 Euler angles"});
  f.push_back({"euler_theta_dot",
               {"phi", "q", "r"},
               {"rad", "rad/s", "rad/s"},
               "rad/s",
               "q*cos(phi) - r*sin(phi)",
               "pitch-angle rate of the 3-2-1 Euler angles"});
  f.push_back({"euler_psi_dot",
               {"phi", "theta", "q", "r"},
               {"rad", "rad", "rad/s", "rad/s"},
               "rad/s",
               "(q*sin(phi) + r*cos(phi))/cos(theta)",
               "heading rate of the 3-2-1 Euler angles"});
  return f;
}

}  // namespace

const std::vector<InlineFunction>& BuiltinFunctions() {
  static const std::vector<InlineFunction> functions = Make();
  return functions;
}

}  // namespace flightid
