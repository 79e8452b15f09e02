// The checklist table (checklist.h) on hand-built bodies, chairs and poses: each expectation below is
// computed by hand from the row's published range, so a wrong range, tolerance, sentence or unit fails.
//
// The body: popliteal height 40 cm, buttock-popliteal length 48 cm, hip breadth 38 cm, elbow rest height
// 24 cm, lumbar apex 20 cm, sitting shoulder height 60 cm. Its seat-height range (Parcells et al. 1999):
//   (0.40 + 0.025) cos 30 = 0.36806 m  to  (0.40 + 0.025) cos 5 = 0.42338 m;
// seat depth 0.80-0.95 x 0.48 = 0.384-0.456 m; seat width at least 1.10 x 0.38 = 0.418 m.
#include <gtest/gtest.h>

#include <set>

#include "chairfit/rating/checklist.h"

using namespace chairfit;

namespace {

struct Case {
  Anthropometry body;
  DesignParameters chair;
  SeatedFacts seated;
  UnitSystem units = UnitSystem::Metric;

  Case() {
    body.poplitealHeight_m = 0.40f;
    body.buttockPoplitealLength_m = 0.48f;
    body.hipBreadthSitting_m = 0.38f;
    body.sittingElbowHeight_m = 0.24f;
    body.lumbarHeight_m = 0.20f;
    // An office chair inside every range.
    chair.seatHeight_m = 0.40f;
    chair.seatDepth_m = 0.42f;
    chair.seatWidth_m = 0.48f;
    chair.seatAngle_deg = 3;
    chair.seatToBackAngle_deg = 105.0f;
    chair.backrestTop_m = 0.45f;
    chair.lumbarHeight_m = 0.20f;
    chair.armrestHeight_m = 0.255f;
    seated.feet = FeetSupport::Floor;
    seated.feetReachInShoes = true;
    seated.onSeatPan = true;
    seated.backOnBackrest = true;
    seated.backContact_m2 = 0.02f;
  }
  std::vector<ChecklistItem> items() const {
    ChecklistInputs in;
    in.chair = &chair;
    in.body = &body;
    in.seated = &seated;
    in.sittingShoulderHeight_m = 0.60f;
    in.units = units;
    return evaluateChecklist(in);
  }
};

const ChecklistItem* find(const std::vector<ChecklistItem>& items, const std::string& id) {
  for (const auto& i : items)
    if (i.id == id) return &i;
  return nullptr;
}

}  // namespace

TEST(Checklist, AChairInsideEveryRangeScoresGoodOnEveryItem) {
  const auto items = Case().items();
  ASSERT_EQ(items.size(), checklistIds().size());
  for (const auto& i : items) {
    EXPECT_EQ(i.score, kItemGood) << i.id << ": " << i.message;
    EXPECT_NE(i.target.find('('), std::string::npos) << i.id << ": the target names its source";
    EXPECT_FALSE(i.source.empty()) << i.id;
  }
  EXPECT_EQ(find(items, "seatHeight")->message, "The seat height suits your legs.");
  EXPECT_EQ(find(items, "feetOnFloor")->message, "Your feet rest on the floor.");
  EXPECT_EQ(find(items, "seatHeight")->target.rfind("37-42 cm (Parcells", 0), 0u) << find(items, "seatHeight")->target;
  EXPECT_NEAR(*find(items, "seatHeight")->targetMin, 0.36806f, 1e-5f);
  EXPECT_NEAR(*find(items, "seatHeight")->targetMax, 0.42338f, 1e-5f);
}

// 0.3 cm above the range, feet on the floor: a small miss said softly, never "will not rest flat".
TEST(Checklist, AMissInsideTheToleranceIsSaidSoftly) {
  Case c;
  c.chair.seatHeight_m = 0.42338f + 0.003f;
  const auto items = c.items();
  const ChecklistItem* h = find(items, "seatHeight");
  EXPECT_EQ(h->score, kItemFair);
  EXPECT_EQ(h->message, "The seat is 0.3 cm higher than the range for your legs, a small miss: its front edge may press lightly under your thighs.");
  EXPECT_EQ(find(items, "feetOnFloor")->message, "Your feet rest on the floor.");
  for (const auto& i : items) EXPECT_EQ(i.message.find("not rest"), std::string::npos) << i.message;
}

TEST(Checklist, AMissBeyondTheToleranceSaysByHowMuch) {
  Case c;
  c.chair.seatHeight_m = 0.42338f + 0.05f;  // 5 cm above: beyond the 2.5 cm tolerance
  c.seated.feet = FeetSupport::Hanging;
  c.seated.feetAboveFloor_m = 0.048f;
  c.seated.feetReachInShoes = false;
  const auto items = c.items();
  EXPECT_EQ(find(items, "seatHeight")->score, kItemBad);
  EXPECT_EQ(find(items, "seatHeight")->message, "The seat is 5 cm higher than your legs allow: its front edge presses under your thighs.");
  EXPECT_EQ(find(items, "feetOnFloor")->score, kItemBad);
  EXPECT_EQ(find(items, "feetOnFloor")->message, "Your feet hang 5 cm above the floor.");
}

TEST(Checklist, BareFeetWithinAShoeOfTheFloorAreFair) {
  Case c;
  c.seated.feet = FeetSupport::Hanging;
  c.seated.feetAboveFloor_m = 0.02f;
  c.seated.feetReachInShoes = true;
  const auto items = c.items();
  const ChecklistItem* f = find(items, "feetOnFloor");
  EXPECT_EQ(f->score, kItemFair);
  EXPECT_EQ(f->message, "Your bare feet hang 2 cm above the floor: in shoes they would just reach it.");
}

// A child's chair: too shallow for this body, and the back not on the backrest. Nothing may call it too
// deep (the reason "deeper than your thighs" is given only when the seat is).
TEST(Checklist, AShallowSeatIsNeverAlsoTooDeep) {
  Case c;
  c.chair.seatDepth_m = 0.30f;  // 8.4 cm short of 0.384
  c.seated.backOnBackrest = false;
  c.seated.backContact_m2 = 0;
  const auto items = c.items();
  EXPECT_EQ(find(items, "seatDepth")->message, "The seat is 8 cm too shallow for your thighs: their front lacks support.");
  EXPECT_EQ(find(items, "backSupport")->message, "Your back does not reach the backrest from where you sit.");
  for (const auto& i : items) EXPECT_EQ(i.message.find("deep"), std::string::npos) << i.id << ": " << i.message;
  // The same back on a seat 10 cm deeper than 0.456 m gives the reason.
  c.chair.seatDepth_m = 0.556f;
  const auto deep = c.items();
  EXPECT_EQ(find(deep, "backSupport")->message, "Your back does not reach the backrest from where you sit: the seat is deeper than your thighs.");
}

// Legs along a chaise longue: seat height and depth against the thighs do not apply; the feet item says
// what carries the legs.
TEST(Checklist, NoSeatDepthOrHeightWhenTheLegsLieAlongTheSeat) {
  Case c;
  c.chair.seatDepth_m = 1.25f;
  c.seated.legsAlongSeat = true;
  c.seated.feet = FeetSupport::Seat;
  const auto items = c.items();
  EXPECT_EQ(find(items, "seatDepth"), nullptr);
  EXPECT_EQ(find(items, "seatHeight"), nullptr);
  EXPECT_EQ(items.size(), checklistIds().size() - 2);
  EXPECT_EQ(find(items, "feetOnFloor")->score, kItemGood);
  EXPECT_EQ(find(items, "feetOnFloor")->message, "Your legs lie along the seat.");
}

// A stool: every backrest item scores -10, each with its own sentence (no fact said twice), none saying
// the back rests on anything.
TEST(Checklist, WithoutABackrestEachBackItemSaysItsOwnFact) {
  Case c;
  c.chair.backrestTop_m.reset();
  c.chair.lumbarHeight_m.reset();
  c.chair.seatToBackAngle_deg.reset();
  c.chair.armrestHeight_m.reset();
  c.seated.backOnBackrest = false;
  c.seated.backContact_m2 = 0;
  c.seated.handsOnThighs = true;
  const auto items = c.items();
  std::set<std::string> said;
  for (const char* id : {"backrestHeight", "lumbarSupport", "seatToBackAngle", "backSupport"}) {
    const ChecklistItem* i = find(items, id);
    ASSERT_NE(i, nullptr) << id;
    EXPECT_EQ(i->score, kItemBad) << id;
    EXPECT_EQ(i->message.find("rests on"), std::string::npos) << i->message;
    said.insert(i->message);
  }
  EXPECT_EQ(said.size(), 4u);
  EXPECT_EQ(find(items, "armrestHeight")->score, kItemFair);
  EXPECT_EQ(find(items, "armrestHeight")->message, "The chair has no armrests: your hands rest on your thighs.");
  std::set<std::string> all;
  for (const auto& i : items) all.insert(i.message);
  EXPECT_EQ(all.size(), items.size()) << "one sentence per item, none repeated";
}

// Imperial: 5 cm = 1.97 in; the range 0.36806-0.42338 m = 14.49-16.67 in.
TEST(Checklist, SentencesAndTargetsInTheUsersUnits) {
  Case c;
  c.units = UnitSystem::Imperial;
  c.chair.seatHeight_m = 0.42338f + 0.05f;
  const auto items = c.items();
  const ChecklistItem* h = find(items, "seatHeight");
  EXPECT_EQ(h->message, "The seat is 2.0 in higher than your legs allow: its front edge presses under your thighs.");
  EXPECT_EQ(h->target.rfind("14.5-16.7 in (", 0), 0u) << h->target;
  EXPECT_NEAR(*h->targetMax, 0.42338f, 1e-5f) << "the numbers stay in metres";
  for (const auto& i : items) {
    EXPECT_EQ(i.message.find(" cm"), std::string::npos) << i.id << ": " << i.message;
    const std::string words = i.target.substr(0, i.target.find('('));
    EXPECT_EQ(words.find("cm"), std::string::npos) << i.id << ": " << i.target;
  }
  EXPECT_EQ(find(items, "backSupport")->target.rfind("at least 12.4 in² (", 0), 0u) << find(items, "backSupport")->target;
}

// A level seat measured at -0.02 degrees is level (a miss under the sentences' 0.1 degree is no miss), and a
// depth 0.3 mm short of its range is in range; 0.6 mm short is a miss said as 0.1 cm.
TEST(Checklist, AMissBelowTheSaidResolutionIsNoMiss) {
  Case c;
  c.chair.seatAngle_deg = -0.02f;
  c.chair.seatDepth_m = 0.384f - 0.0003f;
  auto items = c.items();
  EXPECT_EQ(find(items, "seatAngle")->score, kItemGood) << find(items, "seatAngle")->message;
  EXPECT_EQ(find(items, "seatDepth")->score, kItemGood) << find(items, "seatDepth")->message;
  c.chair.seatDepth_m = 0.384f - 0.0006f;
  items = c.items();
  EXPECT_EQ(find(items, "seatDepth")->message, "The seat is 0.1 cm shallower than your thighs suit, a small miss.");
}

TEST(Checklist, AnglesAndLumbarSayTheirDirection) {
  Case c;
  c.chair.seatAngle_deg = -2.0f;          // 2 degrees forward of the 0-7 range: fair
  c.chair.lumbarHeight_m = 0.20f + 0.07f;  // 7 cm above the apex: 4 cm beyond the +-3 cm range, past the 3 cm tolerance
  c.chair.armrestHeight_m = 0.19f;        // 5 cm below the elbow: 4 cm below the 0.23-0.28 m range, past the 3 cm tolerance
  const auto items = c.items();
  EXPECT_EQ(find(items, "seatAngle")->score, kItemFair);
  EXPECT_EQ(find(items, "seatAngle")->message, "The seat tips 2° forward: you tend to slide off it.");
  EXPECT_EQ(find(items, "lumbarSupport")->score, kItemBad);
  EXPECT_EQ(find(items, "lumbarSupport")->message, "The lumbar support sits 7 cm above the curve of your lower back.");
  EXPECT_EQ(find(items, "armrestHeight")->score, kItemBad);
  EXPECT_EQ(find(items, "armrestHeight")->message, "The armrests are 5 cm below your elbows: you lean to reach them.");
}
