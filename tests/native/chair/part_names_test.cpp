// Name-based part labels (part_names.h).
#include <gtest/gtest.h>

#include "chairfit/chair/part_names.h"

using namespace chairfit;

TEST(PartNames, Tokenises) {
  EXPECT_EQ(nameTokens("BackRest01"), (std::vector<std::string>{"back", "rest"}));
  EXPECT_EQ(nameTokens("seat_cushion.001"), (std::vector<std::string>{"seat", "cushion"}));
  EXPECT_EQ(nameTokens("HTMLSeat"), (std::vector<std::string>{"html", "seat"}));
}

TEST(PartNames, CommonVariants) {
  EXPECT_EQ(partFromName("Seat"), Part::Seat);
  EXPECT_EQ(partFromName("seat_cushion"), Part::Seat);
  EXPECT_EQ(partFromName("Cushion.002"), Part::Seat);
  EXPECT_EQ(partFromName("backrest"), Part::Back);
  EXPECT_EQ(partFromName("Back_Cushion"), Part::Back);
  EXPECT_EQ(partFromName("seatBack"), Part::Back);
  EXPECT_EQ(partFromName("ArmRest_L"), Part::Arm);
  EXPECT_EQ(partFromName("left arm"), Part::Arm);
  EXPECT_EQ(partFromName("HeadRest"), Part::Headrest);
  EXPECT_EQ(partFromName("foot_rest"), Part::Footrest);
  EXPECT_EQ(partFromName("wheel_03"), Part::Other);
  EXPECT_EQ(partFromName("chair_base"), Part::Other);
  EXPECT_EQ(partFromName("back_leg_left"), Part::Other);  // a rear leg, not the backrest
  EXPECT_EQ(partFromName("frame"), Part::Other);
}

TEST(PartNames, WholeChairNamesMatchNothing) {
  EXPECT_EQ(partFromName("armchair"), Part::Unknown);
  EXPECT_EQ(partFromName("dining_chair_01"), Part::Unknown);
  EXPECT_EQ(partFromName("RootNode"), Part::Unknown);
  EXPECT_EQ(partFromName(""), Part::Unknown);
}

TEST(PartNames, Upholstery) {
  EXPECT_TRUE(nameSuggestsUpholstery("Fabric_Grey"));
  EXPECT_TRUE(nameSuggestsUpholstery("leather.001"));
  EXPECT_FALSE(nameSuggestsUpholstery("Wood_Oak"));
}
