// Acceptance: every generated chair kind tried on (fit, seat deformation, rating; chair_trial.h) by the four
// reference bodies. What a shopper is told must follow from the pose and the numbers:
//   - the fit is a sitting one (the seat deformed under the body, the fit settled, the body on the seat,
//     penetration under 1 cm);
//   - no verdict above "fair" (E < 60) when the feet cannot reach the floor in shoes and rest on nothing,
//     or when the buttocks are not on the seat pan; and then a limit says why;
//   - the feet item says what the pose does (hang / rest on the floor or footrest / lie along the seat);
//   - no seat height or depth item when the legs lie along the seat;
//   - one statement per fact: no two items with the same sentence, never "too deep" beside "too shallow",
//     never the feet hanging beside the feet on the floor;
//   - E_support separates the chairs: it never gives every kind the same mark, and a stool without a back
//     scores below the best backed chair for each body.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <set>

#include "chairfit/chair/chair_generator.h"
#include "chairfit/rating/chair_trial.h"
#include "support/generated.h"

using namespace chairfit;
using namespace chairfit::testing;

namespace {

constexpr ChairKind kKinds[] = {ChairKind::Office, ChairKind::Dining, ChairKind::Armchair, ChairKind::Lounge,
                                ChairKind::Stool,  ChairKind::Bench,  ChairKind::Sofa2,    ChairKind::Sofa3,
                                ChairKind::ChaiseLongue, ChairKind::Child};

const ChecklistItem* item(const RatingScores& s, const char* id) {
  for (const auto& i : s.checklist)
    if (i.id == id) return &i;
  return nullptr;
}

bool says(const RatingScores& s, const char* words) {
  for (const auto& i : s.checklist)
    if (i.message.find(words) != std::string::npos) return true;
  return false;
}

void checkFit(const ChairTrial& t) {
  const float seat = t.fit.contacts.buttocksSeat + t.fit.contacts.thighsSeat;
  EXPECT_TRUE(t.deformed) << t.deformationNote;
  EXPECT_TRUE(t.fit.converged);
  EXPECT_GT(seat, 0.002f);
  EXPECT_LT(t.fit.maxPenetration_m, 0.01f);
}

void checkWords(const RatingScores& s) {
  const SeatedFacts& f = s.seated;
  if (!f.feetReachInShoes || !f.onSeatPan) {
    EXPECT_LT(s.total, 60.0f);
    EXPECT_TRUE(s.verdict == "fair" || s.verdict == "poor" || s.verdict == "bad") << s.verdict;
    EXPECT_FALSE(s.limits.empty());
  } else {
    EXPECT_TRUE(s.limits.empty());
  }
  const ChecklistItem* feet = item(s, "feetOnFloor");
  ASSERT_NE(feet, nullptr);
  if (f.feet == FeetSupport::Hanging) EXPECT_NE(feet->message.find("hang"), std::string::npos) << feet->message;
  else EXPECT_EQ(feet->message.find("hang"), std::string::npos) << feet->message;
  if (f.legsAlongSeat) {
    EXPECT_EQ(item(s, "seatDepth"), nullptr);
    EXPECT_EQ(item(s, "seatHeight"), nullptr);
  }
  std::set<std::string> sentences;
  for (const auto& i : s.checklist) {
    EXPECT_FALSE(i.message.empty()) << i.id;
    EXPECT_TRUE(sentences.insert(i.message).second) << "said twice: " << i.message;
  }
  EXPECT_FALSE(says(s, "too deep") && (says(s, "too shallow") || says(s, "shallower")));
  EXPECT_FALSE(says(s, "feet hang") && says(s, "feet rest"));
}

}  // namespace

TEST(CatalogueRating, FourBodiesOnEveryKindAreToldTheTruth) {
  REQUIRE_BODY_DATA();
  std::printf("%-10s %-9s %6s %6s %6s %6s %6s  %-9s %-8s %-5s %s\n", "body", "chair", "pos", "press", "supp", "E", "E(7)", "verdict",
              "feet", "pan", "limits");
  for (const ReferenceBody& rb : kReferenceBodies) {
    const Avatar body = calibratedBody(rb);
    float stool = -1, bestBacked = -1;
    std::set<float> supports;
    for (ChairKind kind : kKinds) {
      SCOPED_TRACE(std::string(rb.name) + " on " + chairKindName(kind));
      const ChairAnalysis chair = generatedChair(defaultDesign(kind));
      ChairTrial t;
      const Status st = tryChair(chair, body, nullptr, TrialOptions{}, &t);
      ASSERT_TRUE(st.ok()) << st.message;
      const RatingScores& s = t.scores;
      std::printf("%-10s %-9s %6.1f %6.1f %6.1f %6.1f %6.1f  %-9s %-8s %-5s %zu\n", rb.name, chairKindName(kind), s.position, s.pressure,
                  s.support, s.total, s.totalBeforeLimits, s.verdict.c_str(), feetSupportName(s.seated.feet), s.seated.onSeatPan ? "yes" : "no",
                  s.limits.size());
      checkFit(t);
      checkWords(s);
      supports.insert(s.support);
      if (kind == ChairKind::Stool) stool = s.support;
      else if (chair.seats[0].parameters.backrestTop_m) bestBacked = std::max(bestBacked, s.support);
    }
    EXPECT_GT(supports.size(), 1u) << rb.name << ": E_support gives every chair the same mark";
    EXPECT_LT(stool, bestBacked) << rb.name;
  }
}
