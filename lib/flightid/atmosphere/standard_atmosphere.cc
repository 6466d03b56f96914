#include "flightid/atmosphere/standard_atmosphere.h"

#include <array>
#include <cmath>
#include <string>

#include "flightid/core/error.h"

namespace flightid {

namespace {

using namespace atmosphere;

struct Layer {
  double base;         // geopotential altitude, m
  double lapse;        // dT_M/dH, K/m
  double temperature;  // T_M at the base, K
  double pressure;     // Pa at the base
};

constexpr std::array<double, 8> kBases = {0.0,     11000.0, 20000.0, 32000.0,
                                          47000.0, 51000.0, 71000.0, 84852.0};
constexpr std::array<double, 7> kLapse = {-0.0065, 0.0,     0.001, 0.0028,
                                          0.0,     -0.0028, -0.002};

double PressureInLayer(const Layer& layer, double H) {
  const double g_m_over_r = kStandardGravity * kMolarMass / kGasConstant;
  if (layer.lapse == 0.0) {
    return layer.pressure *
           std::exp(-g_m_over_r * (H - layer.base) / layer.temperature);
  }
  const double t = layer.temperature + layer.lapse * (H - layer.base);
  return layer.pressure *
         std::pow(layer.temperature / t, g_m_over_r / layer.lapse);
}

// Base temperatures and pressures chained from sea level, so the profile is
// continuous by construction (the standard tabulates the same values, e.g. P =
// 22632.06 Pa at 11 km).
const std::array<Layer, 7>& Layers() {
  static const std::array<Layer, 7> layers = [] {
    std::array<Layer, 7> l{};
    l[0] = {kBases[0], kLapse[0], 288.15, 101325.0};
    for (size_t i = 1; i < l.size(); ++i) {
      const Layer& below = l[i - 1];
      const double dH = kBases[i] - below.base;
      l[i] = {kBases[i], kLapse[i], below.temperature + below.lapse * dH,
              PressureInLayer(below, kBases[i])};
    }
    return l;
  }();
  return layers;
}

// M/M0 against geometric altitude, 80 to 86 km in 0.5 km steps (1976 standard,
// Table 8).
constexpr std::array<double, 13> kMolecularWeightRatio = {
    1.000000, 0.999996, 0.999989, 0.999971, 0.999941, 0.999909, 0.999870,
    0.999829, 0.999786, 0.999741, 0.999694, 0.999641, 0.999579};

double MolecularWeightRatio(double h) {
  if (h <= 80000.0) return 1.0;
  const double x = (h - 80000.0) / 500.0;
  const size_t i = std::min<size_t>(static_cast<size_t>(x),
                                    kMolecularWeightRatio.size() - 2);
  const double f = x - static_cast<double>(i);
  return kMolecularWeightRatio[i] +
         f * (kMolecularWeightRatio[i + 1] - kMolecularWeightRatio[i]);
}

}  // namespace

double GeopotentialFromGeometric(double h) {
  return kEarthRadius * h / (kEarthRadius + h);
}
double GeometricFromGeopotential(double H) {
  return kEarthRadius * H / (kEarthRadius - H);
}
double GravityAtAltitude(double h) {
  const double ratio = 1.0 + h / kEarthRadius;
  return kStandardGravity / (ratio * ratio);
}

const double* LayerBaseGeopotentialAltitudes(int* count) {
  *count = static_cast<int>(kBases.size());
  return kBases.data();
}

std::vector<AtmosphereLayer> StandardAtmosphereLayers() {
  std::vector<AtmosphereLayer> out;
  const auto& layers = Layers();
  for (size_t i = 0; i < layers.size(); ++i) {
    out.push_back({layers[i].base, kBases[i + 1], layers[i].lapse,
                   layers[i].temperature, layers[i].pressure});
  }
  return out;
}

AtmosphereState StandardAtmosphere(double h) {
  if (!(h >= kMinAltitude && h <= kMaxAltitude)) {
    throw InputError(
        "geometric altitude " + std::to_string(h) +
        " m is outside the U.S. Standard Atmosphere 1976 range 0 to 86000 m");
  }
  const double H = GeopotentialFromGeometric(h);
  const auto& layers = Layers();
  size_t i = layers.size() - 1;
  while (i > 0 && H < layers[i].base) --i;
  const Layer& layer = layers[i];
  const double molecular_temperature =
      layer.temperature + layer.lapse * (H - layer.base);
  AtmosphereState s;
  s.pressure = PressureInLayer(layer, H);
  s.temperature = molecular_temperature * MolecularWeightRatio(h);
  s.density = s.pressure * kMolarMass / (kGasConstant * molecular_temperature);
  s.speed_of_sound =
      std::sqrt(kHeatRatio * kGasConstant * molecular_temperature / kMolarMass);
  s.dynamic_viscosity = kSutherlandBeta * std::pow(s.temperature, 1.5) /
                        (s.temperature + kSutherlandS);
  s.gravity = GravityAtAltitude(h);
  return s;
}

}  // namespace flightid
