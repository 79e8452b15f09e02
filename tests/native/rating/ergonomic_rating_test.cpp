// The ergonomic rating (Mao et al. 2021 Sec 5.4, eq. 7): the checklist, the normalised terms and
// verdict, a chair sized for a body against a body 30 cm shorter, and Kendall's tau.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <fstream>

#include "chairfit/body/body_calibration.h"
#include "chairfit/chair/chair_analysis.h"
#include "chairfit/chair/chair_generator.h"
#include "chairfit/rating/ergonomic_rating.h"
#include "chairfit/io/glb_writer.h"
#include "chairfit/fit/sitting_pose.h"
#include "support/files.h"
#include "support/generated.h"

using namespace chairfit;
using namespace chairfit::testing;

namespace {

ChairAnalysis chairOf(const ChairDesign& design) { return generatedChair(design); }

RatingScores rate(const ChairAnalysis& chair, const Avatar& body) {
  FitResult fit;
  const Status s = fitSittingPose(chair, body, nullptr, FitOptions{}, &fit);
  EXPECT_TRUE(s.ok()) << s.message;
  return rateChair(chair, 0, body, fit, nullptr);
}

void printScores(const char* title, const RatingScores& r) {
  std::printf("%s: position %.1f pressure %.1f support %.1f total %.1f (%s)\n", title, r.position, r.pressure, r.support, r.total,
              r.verdict.c_str());
  for (const auto& i : r.checklist)
    std::printf("  %-16s %4d  body %7.3f chair %7.3f  %s\n", i.id.c_str(), i.score, i.body.value_or(NAN), i.chair.value_or(NAN),
                i.message.c_str());
}

#define REQUIRE_BODIES() REQUIRE_BODY_DATA()

}  // namespace

TEST(ErgonomicRating, VerdictScale) {
  EXPECT_STREQ(verdictOf(95), "excellent");
  EXPECT_STREQ(verdictOf(80), "excellent");
  EXPECT_STREQ(verdictOf(79.9f), "good");
  EXPECT_STREQ(verdictOf(60), "good");
  EXPECT_STREQ(verdictOf(45), "fair");
  EXPECT_STREQ(verdictOf(25), "poor");
  EXPECT_STREQ(verdictOf(5), "bad");
}

TEST(ErgonomicRating, KendallTau) {
  EXPECT_DOUBLE_EQ(kendallTau({1, 2, 3, 4}, {10, 20, 30, 40}), 1.0);
  EXPECT_DOUBLE_EQ(kendallTau({1, 2, 3, 4}, {4, 3, 2, 1}), -1.0);
  // One swapped pair of six: (C - D) / pairs = (14 - 1) / 15.
  EXPECT_NEAR(kendallTau({1, 2, 3, 4, 5, 6}, {1, 2, 4, 3, 5, 6}), 13.0 / 15.0, 1e-12);
  // tau-b with ties: a = (1, 1, 2), b = (1, 2, 3): C = 2, D = 0, Ta = 1, Tb = 0 -> 2 / sqrt(3 * 2).
  EXPECT_NEAR(kendallTau({1, 1, 2}, {1, 2, 3}), 2.0 / std::sqrt(6.0), 1e-12);
  EXPECT_EQ(kendallTau({1}, {2}), 0.0);
}

// Every item carries its numbers, a target with its source and a sentence; the terms lie in 0-100.
TEST(ErgonomicRating, ChecklistItemsAreComplete) {
  REQUIRE_BODIES();
  const Avatar man = calibratedBody(kMeanMan);
  const RatingScores r = rate(chairOf(defaultDesign(ChairKind::Office)), man);
  printScores("mean man on the office chair", r);
  ASSERT_EQ(r.checklist.size(), 10u);
  for (const auto& i : r.checklist) {
    EXPECT_TRUE(i.score == 20 || i.score == 10 || i.score == -10) << i.id;
    EXPECT_FALSE(i.message.empty()) << i.id;
    EXPECT_NE(i.target.find('('), std::string::npos) << i.id << ": the target names its source";
  }
  for (float v : {r.position, r.pressure, r.support, r.total}) {
    EXPECT_GE(v, 0.0f);
    EXPECT_LE(v, 100.0f);
  }
  EXPECT_NEAR(r.total, 0.5f * r.position + 0.25f * r.pressure + 0.25f * r.support, 1e-4f);
}

// A seat 6 cm above the range says so in centimetres and that the feet will not rest flat.
TEST(ErgonomicRating, SeatTooHighMessage) {
  REQUIRE_BODIES();
  const Avatar woman = calibratedBody(kP5Woman);
  ChairDesign d = defaultDesign(ChairKind::Dining);
  d.seatHeight_m = woman.anthropometry.poplitealHeight_m + 0.025f + 0.06f;
  const RatingScores r = rate(chairOf(d), woman);
  const ChecklistItem& h = r.checklist[0];
  std::printf("%s\n", h.message.c_str());
  EXPECT_EQ(h.id, "seatHeight");
  EXPECT_EQ(h.score, -10);
  EXPECT_NE(h.message.find("higher"), std::string::npos);
  EXPECT_NE(h.message.find("cm"), std::string::npos);
  EXPECT_NE(h.message.find("feet"), std::string::npos);
}

// A seat a few millimetres above the range gives the miss with one decimal, never "0 cm higher".
TEST(ErgonomicRating, SmallMissSaysMillimetres) {
  REQUIRE_BODIES();
  const Avatar woman = calibratedBody(kP5Woman);
  ChairDesign d = defaultDesign(ChairKind::Dining);
  const ChecklistItem first = rate(chairOf(d), woman).checklist[0];  // the body's range, whatever the seat
  ASSERT_TRUE(first.targetMax.has_value());
  const float hi = *first.targetMax;
  d.seatHeight_m = hi + 0.004f;
  const RatingScores r = rate(chairOf(d), woman);
  const ChecklistItem& h = r.checklist[0];
  std::printf("%s\n", h.message.c_str());
  ASSERT_TRUE(h.chair.has_value());
  const float miss = *h.chair - hi;
  ASSERT_GT(miss, 0.0f) << "the measured seat must be above the range for this test";
  ASSERT_LT(miss, 0.0095f) << "the measured seat must miss by under a centimetre for this test";
  char expected[32];
  std::snprintf(expected, sizeof expected, "The seat is %.1f cm higher", miss * 100.0f);
  EXPECT_EQ(h.message.rfind(expected, 0), 0u) << h.message;
  EXPECT_EQ(h.message.find(" 0 cm"), std::string::npos) << h.message;
}

// A chair the generator sizes for a body has every parameter in range and rates better for that body
// than for a body 30 cm shorter.
TEST(ErgonomicRating, ChairSizedForABodyRatesThatBodyHigher) {
  REQUIRE_BODIES();
  const Avatar man = calibratedBody(Sex::Male, 1.80f, 80.0f);
  const Avatar shorter = calibratedBody(Sex::Male, 1.50f, 55.0f);
  const ChairAnalysis chair = chairOf(designFittingBody(man, ChairKind::Office));
  const RatingScores forMan = rate(chair, man), forShorter = rate(chair, shorter);
  printScores("sized for 1.80 m", forMan);
  printScores("same chair, 1.50 m", forShorter);
  for (const auto& i : forMan.checklist)
    if (i.id == "seatHeight" || i.id == "seatDepth" || i.id == "seatWidth" || i.id == "armrestHeight" || i.id == "seatAngle" ||
        i.id == "seatToBackAngle" || i.id == "backrestHeight")
      EXPECT_EQ(i.score, 20) << i.id << ": " << i.message;
  EXPECT_GT(forMan.position, forShorter.position + 10.0f);
  EXPECT_GT(forMan.total, forShorter.total);
}
