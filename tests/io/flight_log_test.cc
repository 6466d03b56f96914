#include "flightid/io/flight_log.h"

#include <gtest/gtest.h>

#include <cmath>

#include "flightid/core/error.h"

namespace flightid::io {
namespace {

std::string ErrorOf(const std::string& text) {
  try {
    ParseFlightLog(text, "log.csv");
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(FlightLog, DelimitersQuotesBomCrlfAndComments) {
  for (const std::string& text :
       {std::string("t,alpha\n0,0.1\n0.04,0.2\n"),
        std::string("t;alpha\r\n0;0.1\r\n0.04;0.2\r\n"),
        std::string("t\talpha\n0\t0.1\n0.04\t0.2\n"),
        std::string("\xEF\xBB\xBF# recorder 7\n\"t\",\"alpha\"\n0,\"0.1\"\n# "
                    "pause\n0.04,+0.2\n")}) {
    const FlightLog log = ParseFlightLog(text, "log.csv");
    ASSERT_EQ(log.columns.size(), 2u) << text;
    EXPECT_EQ(log.columns[1], "alpha");
    ASSERT_EQ(log.rows(), 2u);
    EXPECT_DOUBLE_EQ(log.data[1][1], 0.2);
    EXPECT_DOUBLE_EQ(log.data[0][1], 0.04);
  }
}

TEST(FlightLog, MissingSamplesAreNaNWithTheirLines) {
  const FlightLog log = ParseFlightLog("t,a,b\n0,1,\n1,nan,3\n", "log.csv");
  EXPECT_TRUE(std::isnan(log.data[2][0]));
  EXPECT_TRUE(std::isnan(log.data[1][1]));
  EXPECT_EQ(log.line_of_row, (std::vector<int>{2, 3}));
}

TEST(FlightLog, ErrorsNameLineAndColumn) {
  EXPECT_EQ(ErrorOf(""), "log.csv: empty file: no header row of channel names");
  EXPECT_EQ(ErrorOf("t,a\n"),
            "log.csv: the file has a header but no data rows");
  EXPECT_EQ(ErrorOf("t,a\n0,1\n1,x1\n"),
            "log.csv:3:3: cell 'x1' of column 'a' is not a number");
  EXPECT_EQ(ErrorOf("t,a,b\n0,1\n"),
            "log.csv:2:1: row has 2 fields, the header has 3");
  EXPECT_EQ(ErrorOf("t,a,t\n0,1,2\n"),
            "log.csv:1:5: duplicate column 't' in the header");
  EXPECT_EQ(
      ErrorOf("t,a\n0;1\n"),
      "log.csv:2:1: row has 1 fields, the header has 2 (wrong delimiter?)");
}

}  // namespace
}  // namespace flightid::io
