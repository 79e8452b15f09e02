// The ergonomic rating (Mao et al. 2021 Sec 5.4, eq. 7): the checklist, the normalised terms and
// verdict, a chair sized for a body against a body 30 cm shorter, and Kendall's tau.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <fstream>

#include "chairfit/body/body_calibration.h"
#include "chairfit/chair/chair_analysis.h"
#include "chairfit/chair/chair_generator.h"
#include "chairfit/rating/design_search.h"
#include "chairfit/rating/ergonomic_rating.h"
#include "chairfit/rating/checklist.h"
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
  // Five chairs scored 5 4 3 2 1 by one ranking and 4 5 3 1 2 by another: of the ten pairs, (1st, 2nd) and
  // (4th, 5th) are discordant, the other eight concordant: (8 - 2) / 10.
  EXPECT_NEAR(kendallTau({5, 4, 3, 2, 1}, {4, 5, 3, 1, 2}), 0.6, 1e-12);
  // tau-b with ties: a = (1, 1, 2), b = (1, 2, 3): C = 2, D = 0, Ta = 1, Tb = 0 -> 2 / sqrt(3 * 2).
  EXPECT_NEAR(kendallTau({1, 1, 2}, {1, 2, 3}), 2.0 / std::sqrt(6.0), 1e-12);
  EXPECT_EQ(kendallTau({1}, {2}), 0.0);
}

// Every item carries its numbers, a target with its source and a sentence; E is eq. (7) of its terms.
TEST(ErgonomicRating, ChecklistItemsAreComplete) {
  REQUIRE_BODIES();
  const Avatar man = calibratedBody(kMeanMan);
  const RatingScores r = rate(chairOf(defaultDesign(ChairKind::Office)), man);
  printScores("mean man on the office chair", r);
  ASSERT_EQ(r.checklist.size(), checklistIds().size());
  for (const auto& i : r.checklist) {
    EXPECT_TRUE(i.score == 20 || i.score == 10 || i.score == -10) << i.id;
    EXPECT_FALSE(i.message.empty()) << i.id;
    EXPECT_NE(i.target.find('('), std::string::npos) << i.id << ": the target names its source";
  }
  EXPECT_NEAR(r.totalBeforeLimits, 0.5f * r.position + 0.25f * r.pressure + 0.25f * r.support, 1e-4f);
  if (r.limits.empty()) EXPECT_EQ(r.total, r.totalBeforeLimits);
  EXPECT_FALSE(r.pressureRated) << "rated without the deformation";
  EXPECT_EQ(r.pressure, 0.0f);
}

// A seat 6 cm above the range says so in centimetres; the feet item says what the pose does.
TEST(ErgonomicRating, SeatTooHighMessage) {
  REQUIRE_BODIES();
  const Avatar woman = calibratedBody(kP5Woman);
  ChairDesign d = defaultDesign(ChairKind::Dining);
  d.seatHeight_m = woman.anthropometry.poplitealHeight_m + 0.025f + 0.06f;
  const RatingScores r = rate(chairOf(d), woman);
  printScores("p5 woman, dining seat 6 cm too high", r);
  const ChecklistItem& h = r.checklist[0];
  EXPECT_EQ(h.id, "seatHeight");
  EXPECT_EQ(h.score, -10);
  EXPECT_EQ(h.message.rfind("The seat is ", 0), 0u) << h.message;
  EXPECT_NE(h.message.find(" cm higher than your legs allow"), std::string::npos) << h.message;
  const ChecklistItem* feet = nullptr;
  for (const auto& i : r.checklist)
    if (i.id == "feetOnFloor") feet = &i;
  ASSERT_NE(feet, nullptr);
  if (r.seated.feet == FeetSupport::Hanging) EXPECT_NE(feet->message.find("hang"), std::string::npos) << feet->message;
  else EXPECT_NE(feet->message.find("rest on"), std::string::npos) << feet->message;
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
  EXPECT_EQ(h.score, 10) << "inside the tolerance";
  EXPECT_NE(h.message.find("a small miss"), std::string::npos) << h.message;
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

// A 155 cm woman whose feet hang from the office chair is never rated above fair; on a chair sized for
// her, the same fit with the buttocks barely on the seat (4 cm2: perched on the front edge) is held at
// fair too, and says why. Both rated with a soft seat's peak pressure (20 kPa), as after the deformation.
TEST(ErgonomicRating, NoVerdictAboveFairWhenTheFeetHangOrTheBodyPerches) {
  REQUIRE_BODIES();
  const Avatar woman = calibratedBody(Sex::Female, 1.55f, 55.0f);
  const ChairAnalysis office = chairOf(defaultDesign(ChairKind::Office));
  FitResult fit;
  ASSERT_TRUE(fitSittingPose(office, woman, nullptr, FitOptions{}, &fit).ok());
  PressureInputs soft;
  soft.seatPeak_kPa = 20.0f;
  const RatingScores r = rateChair(office, 0, woman, fit, &soft);
  printScores("155 cm woman on the office chair", r);
  std::printf("  feet %s %.1f cm above the floor; limits %zu; E %.1f before the limits\n", feetSupportName(r.seated.feet),
              100 * r.seated.feetAboveFloor_m, r.limits.size(), r.totalBeforeLimits);
  if (!r.seated.feetReachInShoes) {
    ASSERT_FALSE(r.limits.empty());
    EXPECT_EQ(r.limits[0].id, "feetDoNotReach");
    EXPECT_LT(r.total, 60.0f);
    EXPECT_TRUE(r.verdict == "fair" || r.verdict == "poor" || r.verdict == "bad") << r.verdict;
  }
  // Perched: the same pose with 4 cm2 of buttock contact.
  ChairDesign sized = designFittingBody(woman, ChairKind::Office);
  const ChairAnalysis own = chairOf(sized);
  ASSERT_TRUE(fitSittingPose(own, woman, nullptr, FitOptions{}, &fit).ok());
  const RatingScores seated = rateChair(own, 0, woman, fit, &soft);
  fit.contacts.buttocksSeat = 0.0004f;
  const RatingScores perched = rateChair(own, 0, woman, fit, &soft);
  std::printf("chair sized for her: E %.1f (%s, %zu limits); perched: E %.1f (%s), before the limits %.1f\n", seated.total,
              seated.verdict.c_str(), seated.limits.size(), perched.total, perched.verdict.c_str(), perched.totalBeforeLimits);
  bool notOnPan = false;
  for (const auto& l : perched.limits) notOnPan |= l.id == "notOnSeatPan";
  EXPECT_TRUE(notOnPan);
  EXPECT_LT(perched.total, 60.0f);
  EXPECT_LT(perched.total, seated.total);
  EXPECT_TRUE(perched.verdict == "fair" || perched.verdict == "poor" || perched.verdict == "bad") << perched.verdict;
}

// The same fit in imperial units: the same scores, every sentence in inches.
TEST(ErgonomicRating, ImperialSentencesKeepTheScores) {
  REQUIRE_BODIES();
  const Avatar woman = calibratedBody(kP5Woman);
  const ChairAnalysis office = chairOf(defaultDesign(ChairKind::Office));
  FitResult fit;
  ASSERT_TRUE(fitSittingPose(office, woman, nullptr, FitOptions{}, &fit).ok());
  RatingOptions imperial;
  imperial.units = UnitSystem::Imperial;
  const RatingScores m = rateChair(office, 0, woman, fit, nullptr), i = rateChair(office, 0, woman, fit, nullptr, imperial);
  printScores("p5 woman, imperial", i);
  EXPECT_EQ(m.total, i.total);
  ASSERT_EQ(m.checklist.size(), i.checklist.size());
  for (size_t k = 0; k < m.checklist.size(); ++k) {
    EXPECT_EQ(m.checklist[k].score, i.checklist[k].score) << m.checklist[k].id;
    EXPECT_EQ(i.checklist[k].message.find(" cm"), std::string::npos) << i.checklist[k].message;
    if (m.checklist[k].message.find(" cm") != std::string::npos)
      EXPECT_NE(i.checklist[k].message.find(" in"), std::string::npos) << i.checklist[k].message;
  }
}

// E_pressure's scale: 50 at the typical office seat peak (38.5 kPa), 5 points per just-noticeable
// difference (Weber fraction 2.7 / 26.5): one JND higher, 38.5 x 1.1019 = 42.42 kPa, is 45; two lower,
// 38.5 / 1.1019^2 = 31.71 kPa, is 60; 14 kPa (below 14.56) is 100; 110 kPa (above 101.8) is 0.
TEST(ErgonomicRating, PressureScoreFromThePeakOnAJndScale) {
  REQUIRE_BODIES();
  const Avatar man = calibratedBody(kMeanMan);
  const ChairAnalysis office = chairOf(defaultDesign(ChairKind::Office));
  FitResult fit;
  ASSERT_TRUE(fitSittingPose(office, man, nullptr, FitOptions{}, &fit).ok());
  auto scoreAt = [&](float peak) {
    PressureInputs p;
    p.seatPeak_kPa = peak;
    return rateChair(office, 0, man, fit, &p).pressure;
  };
  const float w = 1.0f + 2.7f / 26.5f;
  EXPECT_NEAR(scoreAt(38.5f), 50.0f, 0.01f);
  EXPECT_NEAR(scoreAt(38.5f * w), 45.0f, 0.01f);
  EXPECT_NEAR(scoreAt(38.5f / (w * w)), 60.0f, 0.01f);
  EXPECT_EQ(scoreAt(14.0f), 100.0f);
  EXPECT_EQ(scoreAt(110.0f), 0.0f);
}
