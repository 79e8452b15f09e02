// The user's units in sentences (user_units.h): hand-computed conversions (1 in = 2.54 cm and
// 1 lb = 0.45359237 kg exactly).
#include <gtest/gtest.h>

#include "chairfit/rating/user_units.h"

using namespace chairfit;

TEST(UserUnits, Lengths) {
  EXPECT_EQ(lengthText(0.08f, UnitSystem::Metric), "8 cm");
  EXPECT_EQ(lengthText(-0.08f, UnitSystem::Metric), "8 cm") << "a miss is said without its sign";
  EXPECT_EQ(lengthText(0.003f, UnitSystem::Metric), "0.3 cm");
  EXPECT_EQ(lengthText(0.0003f, UnitSystem::Metric), "under 1 mm");
  EXPECT_EQ(lengthText(0.05f, UnitSystem::Imperial), "2.0 in");   // 1.969 in
  EXPECT_EQ(lengthText(0.43f, UnitSystem::Imperial), "17 in");    // 16.93 in
  EXPECT_EQ(lengthText(1.00f, UnitSystem::Imperial), "3 ft 3 in");  // 39.37 in
  EXPECT_EQ(lengthRangeText(0.33f, 0.39f, UnitSystem::Metric), "33-39 cm");
  EXPECT_EQ(lengthRangeText(0.33f, 0.39f, UnitSystem::Imperial), "13.0-15.4 in");  // 12.99-15.35 in
}

TEST(UserUnits, AreasMassesAnglesAndNames) {
  EXPECT_EQ(areaText(0.008f, UnitSystem::Metric), "80 cm²");
  EXPECT_EQ(areaText(0.008f, UnitSystem::Imperial), "12.4 in²");  // 0.008 / 0.00064516
  EXPECT_EQ(massText(85.5f, UnitSystem::Metric), "86 kg");
  EXPECT_EQ(massText(85.5f, UnitSystem::Imperial), "188 lb");     // 188.50 -> 188.495 lb
  EXPECT_EQ(angleText(-2.0f), "2°");
  EXPECT_EQ(angleText(0.4f), "0.4°");
  UnitSystem u = UnitSystem::Metric;
  EXPECT_TRUE(parseUnitSystem("imperial", &u));
  EXPECT_EQ(u, UnitSystem::Imperial);
  EXPECT_STREQ(unitSystemName(u), "imperial");
  EXPECT_FALSE(parseUnitSystem("Imperial", &u));
  EXPECT_FALSE(parseUnitSystem("", &u));
}
