#include "flightid/core/csv_writer.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <limits>
#include <random>
#include <string>

namespace flightid {
namespace {

std::string Printf(const char* format, double value) {
  char buffer[1024];
  std::snprintf(buffer, sizeof buffer, format, value);
  return buffer;
}

std::string Written(const char* format, double value) {
  CsvWriter w;
  w.Number(value, format);
  return w.str();
}

// A number cell is what printf writes with the same format, whichever path
// writes it (to_chars for the plain formats, snprintf for the others): values
// over the whole double range, random bit patterns included, and every format
// the toolkit's writers use.
TEST(CsvWriter, NumbersAreWhatPrintfWrites) {
  const char* formats[] = {"%g",    "%.1g",  "%.3g",  "%.4g",  "%.6g",
                           "%.12g", "%.17g", "%.0f",  "%.2f",  "%.4f",
                           "%.0e",  "%.2e",  "%+.4g", "%10.3f"};
  std::mt19937_64 random(20261217);
  for (int i = 0; i < 20000; ++i) {
    double value = 0;
    if (i % 3 == 0) {
      const std::uint64_t bits = random();
      std::memcpy(&value, &bits, sizeof value);
      if (!std::isfinite(value)) value = -0.0;
    } else if (i % 3 == 1) {
      value = std::uniform_real_distribution<double>(-1e3, 1e3)(random);
    } else {
      value = std::pow(10.0,
                       std::uniform_real_distribution<double>(-40, 40)(random));
    }
    for (const char* format : formats) {
      ASSERT_EQ(Written(format, value), Printf(format, value))
          << format << " of " << Printf("%.17g", value);
    }
  }
}

TEST(CsvWriter, NonFiniteAndLongNumbers) {
  EXPECT_EQ(Written("%.3g", std::numeric_limits<double>::quiet_NaN()), "nan");
  EXPECT_EQ(Written("%.3g", std::numeric_limits<double>::infinity()), "inf");
  EXPECT_EQ(Written("%.3g", -std::numeric_limits<double>::infinity()), "-inf");
  // The largest double in fixed notation: 309 digits before the point, all
  // written.
  const double largest = std::numeric_limits<double>::max();
  EXPECT_EQ(Written("%.2f", largest), Printf("%.2f", largest));
  EXPECT_EQ(Written("%.2f", largest).size(), 312u);
}

}  // namespace
}  // namespace flightid
