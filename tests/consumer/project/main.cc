// A program outside the flightid tree: the 2-state short period of a small
// derivative set.
#include <cstdio>

#include "flightid/modes/approximations.h"

int main() {
  flightid::LongitudinalStabilityDerivatives d;
  d.Za = -158.0, d.Ma = -12.97, d.Madot = -0.353, d.Mq = -1.071;
  flightid::FlightCondition fc;
  fc.airspeed = 193.0;
  const auto approx = flightid::LongitudinalApproximations(fc, d);
  std::printf("consumer: short period wn = %.4f rad/s\n",
              approx[0].roots[0].natural_frequency);
  return 0;
}
