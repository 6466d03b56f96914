#include "flightid/atmosphere/standard_atmosphere.h"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <sstream>

#include "flightid/core/error.h"
#include "test_util.h"

namespace flightid {
namespace {

// One unit in the last printed digit of `text` ("5529.3" -> 0.1, "101325" ->
// 1).
double LastDigit(const std::string& text) {
  const size_t dot = text.find('.');
  return dot == std::string::npos
             ? 1.0
             : std::pow(10.0, -static_cast<double>(text.size() - dot - 1));
}

// NOAA-S/T 76-1562 Tables I and III (datasets/reference/ussa1976/): every value
// to the digits the table prints, within one unit of the last printed digit
// (the transcription note says the last digit is uncertain).
TEST(StandardAtmosphere, MatchesThePublishedTableToThePrintedDigits) {
  std::ifstream in(testing::SourcePath(
      "datasets/reference/ussa1976/us_standard_atmosphere_1976.csv"));
  ASSERT_TRUE(in)
      << "missing datasets/reference/ussa1976/us_standard_atmosphere_1976.csv";
  std::string line;
  std::getline(in, line);  // header
  int rows = 0;
  while (std::getline(in, line)) {
    std::stringstream ss(line);
    std::string f[5];
    for (auto& x : f) std::getline(ss, x, ',');
    const AtmosphereState s = StandardAtmosphere(std::stod(f[0]));
    const double computed[4] = {s.temperature, s.pressure, s.density,
                                s.speed_of_sound};
    const char* names[4] = {"T", "p", "rho", "a"};
    for (int i = 0; i < 4; ++i) {
      const double published = std::stod(f[i + 1]);
      EXPECT_NEAR(computed[i], published, LastDigit(f[i + 1]))
          << names[i] << " at h = " << f[0] << " m";
      std::printf("  h = %6s m  %-3s published %-9s computed %.6g\n",
                  f[0].c_str(), names[i], f[i + 1].c_str(), computed[i]);
    }
    ++rows;
  }
  EXPECT_EQ(rows, 4);
}

TEST(StandardAtmosphere, ContinuousAtEveryLayerBase) {
  int count = 0;
  const double* bases = LayerBaseGeopotentialAltitudes(&count);
  for (int i = 1; i < count; ++i) {
    const double h = GeometricFromGeopotential(bases[i]);
    if (h > atmosphere::kMaxAltitude) continue;
    const AtmosphereState below = StandardAtmosphere(h - 1e-6),
                          above = StandardAtmosphere(h + 1e-6);
    EXPECT_NEAR(below.temperature / above.temperature, 1.0, 1e-9)
        << "layer base " << bases[i];
    EXPECT_NEAR(below.pressure / above.pressure, 1.0, 1e-9)
        << "layer base " << bases[i];
    EXPECT_NEAR(below.density / above.density, 1.0, 1e-9)
        << "layer base " << bases[i];
  }
}

// Sea-level constants of the standard: mu0 = 1.7894e-5 Pa s (Table III), and
// the tabulated base pressure of the tropopause, 22632 Pa at 11 km
// geopotential.
TEST(StandardAtmosphere, SeaLevelViscosityAndTropopausePressure) {
  EXPECT_NEAR(StandardAtmosphere(0.0).dynamic_viscosity, 1.7894e-5, 0.00005e-5);
  EXPECT_NEAR(StandardAtmosphere(GeometricFromGeopotential(11000.0)).pressure,
              22632.06, 0.01);
}

TEST(StandardAtmosphere, GeopotentialRoundTripAndGravity) {
  for (double h : {0.0, 1000.0, 11000.0, 50000.0, 86000.0}) {
    EXPECT_NEAR(GeometricFromGeopotential(GeopotentialFromGeometric(h)), h,
                1e-8);
  }
  EXPECT_DOUBLE_EQ(GravityAtAltitude(0.0), 9.80665);
  // g(h) = g0 / (1 + h/RE)^2 at 10 km: 9.80665 / (1 + 10000/6356766)^2.
  EXPECT_NEAR(GravityAtAltitude(10000.0),
              9.80665 / std::pow(1.0 + 10000.0 / 6356766.0, 2), 1e-12);
}

TEST(StandardAtmosphere, OutOfRangeIsAnInputError) {
  EXPECT_THROW(StandardAtmosphere(-1.0), InputError);
  EXPECT_THROW(StandardAtmosphere(86000.1), InputError);
  EXPECT_THROW(StandardAtmosphere(std::nan("")), InputError);
  EXPECT_NO_THROW(StandardAtmosphere(86000.0));
}

}  // namespace
}  // namespace flightid
