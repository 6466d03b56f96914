#include "flightid/io/csv.h"

#include <gtest/gtest.h>

namespace flightid::io {
namespace {

TEST(Csv, SplitsQuotedFieldsAndTracksColumns) {
  std::vector<CsvField> f;
  std::string why;
  ASSERT_TRUE(SplitCsvLine(R"(Xu, -0.0391 ,"1/s","a, ""quoted"" note")", ',',
                           &f, &why));
  ASSERT_EQ(f.size(), 4u);
  EXPECT_EQ(f[0].text, "Xu");
  EXPECT_EQ(f[1].text, "-0.0391");
  EXPECT_EQ(f[1].column, 4);
  EXPECT_EQ(f[2].text, "1/s");
  EXPECT_EQ(f[3].text, "a, \"quoted\" note");
  EXPECT_FALSE(SplitCsvLine("a,\"open", ',', &f, &why));
  EXPECT_NE(why.find("unterminated"), std::string::npos);
}

TEST(Csv, CleansBomAndCarriageReturn) {
  EXPECT_EQ(CleanLine("\xEF\xBB\xBFname,value\r", true), "name,value");
  EXPECT_EQ(CleanLine("x\r", false), "x");
}

TEST(Csv, ParseNumberRejectsPartialAndNonFinite) {
  double v = 0;
  EXPECT_TRUE(ParseNumber("1.5e-3", &v));
  EXPECT_DOUBLE_EQ(v, 1.5e-3);
  EXPECT_FALSE(ParseNumber("1.5x", &v));
  EXPECT_FALSE(ParseNumber("nan", &v));
  EXPECT_FALSE(ParseNumber("inf", &v));
  EXPECT_FALSE(ParseNumber("", &v));
}

}  // namespace
}  // namespace flightid::io
