#include "flightid/io/parameter_table.h"

#include <gtest/gtest.h>

#include "flightid/core/error.h"
#include "test_util.h"

namespace flightid::io {
namespace {

TEST(ParameterTable, ReadsTheBundledNt33aTableInSi) {
  const ParameterTable t = ReadParameterTable(
      testing::SourcePath("datasets/aircraft/nt33a/derivatives.csv"));
  ASSERT_NE(t.Find("V"), nullptr);
  EXPECT_DOUBLE_EQ(t.Find("V")->value, 228.0 * 0.3048);
  EXPECT_DOUBLE_EQ(t.Find("Mu")->value,
                   0.000318 / 0.3048);  // 1/(s*ft) -> 1/(s*m)
  EXPECT_EQ(t.Find("Mq")->note, "Table II-3");
  EXPECT_EQ(t.Find("V")->line, 8);
  EXPECT_NE(t.title().find("NT-33A"), std::string::npos);
}

std::string ErrorOf(const std::string& text) {
  try {
    ParseParameterTable(text, "t.csv");
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(ParameterTable, ErrorsNameFileLineAndColumn) {
  EXPECT_EQ(ErrorOf("name,value,unit\nXu,abc,1/s\n"),
            "t.csv:2:4: value 'abc' of Xu is not a number");
  EXPECT_NE(ErrorOf("name,value,unit\nXu,1,furlong\n")
                .find("t.csv:2:6: column 1 of unit 'furlong'"),
            std::string::npos);
  EXPECT_NE(
      ErrorOf("name,value,unit\nXu,1,1/s\nXu,2,1/s\n")
          .find("t.csv:3:1: duplicate name 'Xu' (first defined on line 2)"),
      std::string::npos);
  EXPECT_NE(ErrorOf("").find("empty table"), std::string::npos);
  EXPECT_NE(ErrorOf("a,b\n").find("t.csv:1:1: expected the header"),
            std::string::npos);
  EXPECT_NE(
      ErrorOf("name,value,unit\nXu,1\n").find("t.csv:2:1: expected 3 fields"),
      std::string::npos);
}

TEST(ParameterTable, RefusesDevices) {
  EXPECT_EQ(
      testing::MessageOf<InputError>([] { ReadParameterTable("/dev/zero"); }),
      "/dev/zero: not a regular file (a character device); flightid "
      "reads its inputs only from regular files");
}

TEST(ParameterTable, ExtraNumericColumnsAreConvertedWithTheUnit) {
  const ParameterTable t = ParseParameterTable(
      "name,value,unit,sigma\nMa,-5,1/s^2,0.2\nV,100,kt,1\n", "t");
  EXPECT_DOUBLE_EQ(t.Find("Ma")->extra_si.at("sigma"), 0.2);
  EXPECT_DOUBLE_EQ(t.Find("V")->extra_si.at("sigma"), 1852.0 / 3600.0);
}

}  // namespace
}  // namespace flightid::io
