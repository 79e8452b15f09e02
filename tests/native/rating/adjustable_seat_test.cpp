// The best setting of an adjustable seat for a body (adjustable_seat.h): inside the product's range, the
// chosen setting rates the seat height good; a setting far from it does not.
#include <gtest/gtest.h>

#include "chairfit/chair/chair_generator.h"
#include "chairfit/chair/seat_height.h"
#include "chairfit/rating/adjustable_seat.h"
#include "chairfit/rating/chair_trial.h"
#include "support/generated.h"

using namespace chairfit;
using namespace chairfit::testing;

namespace {
int seatHeightScore(const ChairAnalysis& chair, const Avatar& body) {
  TrialOptions o;
  o.deform = false;  // the seat-height item is geometric: the rigid fit is enough
  ChairTrial t;
  EXPECT_TRUE(tryChair(chair, body, nullptr, o, &t).ok());
  for (const auto& item : t.scores.checklist)
    if (item.id == "seatHeight") return item.score;
  ADD_FAILURE() << "no seatHeight item";
  return 0;
}
}  // namespace

TEST(AdjustableSeat, TheChosenSettingRatesTheSeatHeightGood) {
  REQUIRE_BODY_DATA();
  const ChairAnalysis office = generatedChair(defaultDesign(ChairKind::Office));
  for (const ReferenceBody& b : {kP5Woman, kP95Man}) {
    const Avatar body = calibratedBody(b);
    const float best = bestSeatHeight(body, 0.30f, 0.60f);  // a range wider than any gas lift: the body's own best
    EXPECT_GT(best, 0.30f) << b.name;
    EXPECT_LT(best, 0.60f) << b.name;
    ChairAnalysis at = office;
    ASSERT_TRUE(setSeatHeight(&at, 0, best).ok());
    EXPECT_EQ(seatHeightScore(at, body), 20) << b.name << " at " << best;
    ChairAnalysis far = office;
    ASSERT_TRUE(setSeatHeight(&far, 0, b.sex == Sex::Female ? 0.56f : 0.34f).ok());
    EXPECT_LT(seatHeightScore(far, body), 20) << b.name;
  }
}

TEST(AdjustableSeat, ARangeThatCannotReachTheBodyGivesItsNearestEnd) {
  REQUIRE_BODY_DATA();
  const Avatar small = calibratedBody(kP5Woman);
  EXPECT_EQ(bestSeatHeight(small, 0.50f, 0.60f), 0.50f);
  const Avatar tall = calibratedBody(kP95Man);
  EXPECT_EQ(bestSeatHeight(tall, 0.30f, 0.35f), 0.35f);
}
