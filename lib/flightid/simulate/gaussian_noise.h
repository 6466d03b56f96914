// Standard normal samples defined by the C++ standard alone: Box-Muller on a
// std::mt19937_64 stream, whose output sequence the standard fixes. The same
// seed gives the same samples on every platform, so flight-test-like logs and
// turbulence histories are byte-identical for a given seed.
#pragma once

#include <cmath>
#include <random>

namespace flightid {

class GaussianNoise {
 public:
  explicit GaussianNoise(unsigned long long seed) : rng_(seed) {}
  double operator()() {
    if (has_spare_) {
      has_spare_ = false;
      return spare_;
    }
    const double u1 = (static_cast<double>(rng_() >> 11) + 0.5) * 0x1.0p-53;
    const double u2 = static_cast<double>(rng_() >> 11) * 0x1.0p-53;
    const double r = std::sqrt(-2.0 * std::log(u1));
    spare_ = r * std::sin(2.0 * 3.14159265358979323846 * u2);
    has_spare_ = true;
    return r * std::cos(2.0 * 3.14159265358979323846 * u2);
  }

 private:
  std::mt19937_64 rng_;
  bool has_spare_ = false;
  double spare_ = 0.0;
};

}  // namespace flightid
