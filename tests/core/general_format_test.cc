// internal::FormatGeneral (flightid/core/internal/general_format.h) writes
// exactly what printf's %.Pg writes wherever it writes anything, and it does
// write for nearly every sample-like number at the writers' %.12g (else the
// writers would be no faster). printf (glibc, which rounds the exact binary
// value correctly) is the reference.
#include "flightid/core/internal/general_format.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <limits>
#include <random>
#include <string>
#include <vector>

namespace flightid::internal {
namespace {

std::string Printf(double v, int p) {
  char buffer[512];
  std::snprintf(buffer, sizeof buffer, "%.*g", p, v);
  return buffer;
}

// Whether FormatGeneral wrote; if it did, it must be printf's text.
bool Agrees(double v, int p) {
  char buffer[64];
  char* end = FormatGeneral(v, p, buffer);
  if (!end) return false;
  EXPECT_EQ(std::string(buffer, static_cast<size_t>(end - buffer)),
            Printf(v, p))
      << "value " << std::hexfloat << v << " precision " << p;
  return true;
}

TEST(FormatGeneral, WritesWhatPrintfWritesAtEveryPrecisionAndMagnitude) {
  std::mt19937_64 random(20261218);
  std::uniform_int_distribution<uint64_t> mantissa(0, (uint64_t{1} << 52) - 1);
  std::uniform_int_distribution<int> exponent(-80, 80);  // 2^-80 .. 2^80
  long wrote = 0, tried = 0;  // at %.12g, for 2^-26 <= |v| < 2^27
  for (int i = 0; i < 200000; ++i) {
    const int e = exponent(random);
    const uint64_t bits = (static_cast<uint64_t>(1023 + e) << 52) |
                          mantissa(random) | (i % 2 ? uint64_t{1} << 63 : 0);
    double v;
    std::memcpy(&v, &bits, sizeof v);
    for (int p : {1, 2, 6, 12, 14}) {
      const bool wrote_here = Agrees(v, p);
      if (p == 12 && e >= -26 && e <= 26) {
        ++tried;
        wrote += wrote_here;
      }
    }
  }
  // Sample-like numbers at %.12g leave the fast path only near a
  // half-integer of the 12th digit: a band of relative width about 2^-52 *
  // 10^12 = 2.2e-4 around each, so nearly none.
  EXPECT_GT(wrote, tried * 999 / 1000) << wrote << " of " << tried;
}

TEST(FormatGeneral, DecadeBoundariesTiesAndSpecialValues) {
  std::vector<double> values = {
      0.0,     -0.0,   1.0,    -1.0,  0.5,     1.5,    2.5,
      0.125,   0.375,  1e-5,   1e-4,  9.5,     99.5,   1e14,
      1e15,    123456, 0.1,    0.2,   0.3,     1 / 3., 2 / 3.,
      1e21,    1e-20,  5e-324, 1e300, -1e-300, 4.35,   0.0393750817106,
      129.4868};
  for (int k = -22; k <= 22; ++k) {
    const double t = std::pow(10.0, k);
    values.push_back(t);
    values.push_back(std::nextafter(t, 0.0));
    values.push_back(std::nextafter(t, 1e300));
    // Just under the next decade: %.Pg rounds up to 10^(k+1).
    values.push_back(t * (10 - 1e-13));
    values.push_back(t * 9.9999999999995);
  }
  for (double v : values) {
    for (int p = 1; p <= 14; ++p) Agrees(v, p);
  }
  // Ties are printf's (to even on the exact value): left to it.
  char buffer[64];
  EXPECT_EQ(FormatGeneral(0.25, 1, buffer), nullptr);  // printf: 0.2
  EXPECT_EQ(FormatGeneral(2.5, 1, buffer), nullptr);   // printf: 2
  EXPECT_EQ(FormatGeneral(1.0, 15, buffer), nullptr);
  EXPECT_EQ(FormatGeneral(std::numeric_limits<double>::infinity(), 6, buffer),
            nullptr);
  EXPECT_EQ(FormatGeneral(std::nan(""), 6, buffer), nullptr);
  // And the fast path is the one taken for samples.
  EXPECT_NE(FormatGeneral(0.0393750817106, 12, buffer), nullptr);
  EXPECT_NE(FormatGeneral(-9.60445, 12, buffer), nullptr);
}

}  // namespace
}  // namespace flightid::internal
