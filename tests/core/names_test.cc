#include "flightid/core/names.h"

#include <gtest/gtest.h>

namespace flightid {
namespace {

TEST(Names, EditDistance) {
  EXPECT_EQ(EditDistance("Mq", "Mq"), 0);
  EXPECT_EQ(EditDistance("Mqq", "Mq"), 1);
  EXPECT_EQ(EditDistance("kitten", "sitting"), 3);  // the textbook example
  EXPECT_EQ(EditDistance("", "abc"), 3);
}

TEST(Names, SuggestsOnlyPlausibleTypos) {
  const std::vector<std::string> known = {"Mq", "Ma", "Madot", "Zalpha",
                                          "Lp_prime"};
  EXPECT_EQ(ClosestName("Madt", known), "Madot");
  EXPECT_EQ(ClosestName("Lp_prim", known), "Lp_prime");
  EXPECT_EQ(ClosestName("airspeed", known), "");
  EXPECT_EQ(DidYouMean("Zalfa", known), " (did you mean 'Zalpha'?)");
}

}  // namespace
}  // namespace flightid
