// Trying a chair on: the fit alternated with the seat's deformation (paper Sec 5.3: "two
// iterations are usually enough"), pressure against the literature, the rating of a chair sized for a body,
// E_support against chairs that differ in one known way, and two bodies ranking two chairs made for them.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <tuple>

#include "chairfit/body/body_calibration.h"
#include "chairfit/chair/chair_analysis.h"
#include "chairfit/chair/chair_generator.h"
#include "chairfit/rating/chair_trial.h"
#include "chairfit/rating/design_search.h"
#include "chairfit/io/glb_writer.h"
#include "support/files.h"
#include "support/generated.h"

using namespace chairfit;
using namespace chairfit::testing;

namespace {

ChairAnalysis chairOf(const ChairDesign& design) { return generatedChair(design); }

ChairTrial trial(const ChairAnalysis& chair, const Avatar& body, const std::string& material = "") {
  TrialOptions o;
  o.deformation.material = material;
  ChairTrial t;
  const Status s = tryChair(chair, body, nullptr, o, &t);
  EXPECT_TRUE(s.ok()) << s.message;
  return t;
}

#define REQUIRE_BODIES() REQUIRE_BODY_DATA()

}  // namespace

// A mean man on a medium-foam office seat against the literature. Seat contact:
// BMC Biomed Eng 2018 (s12938-018-0621-2) rear 496-527 + front 342-350 = 838-877 cm2, +-25% for mats and
// thresholds (0.5 kPa here) -> 630-1100 cm2. (PMC7334977's 394 +- 99 cm2 is not used: at the measured
// means of 4-8 kPa it would carry 160-315 N, not the ~630 N this man puts on a seat; area x mean must
// equal the load, and the check below prints it.) Mean 4-8 kPa, peak 20-45 kPa (BMC 2018: rear mean
// 7.1-8.1, peak 36-41; front mean 3.5-4.9). A hard wooden dining seat gives a smaller area, a higher peak
// and more of the load under the ischial tuberosities.
TEST(ChairTrial, PressureAgainstTheLiterature) {
  REQUIRE_BODIES();
  const Avatar man = calibratedBody(kMeanMan);
  ChairDesign office = defaultDesign(ChairKind::Office);
  office.material = "medium-foam";
  const ChairTrial foam = trial(chairOf(office), man, "medium-foam");
  ChairDesign dining = defaultDesign(ChairKind::Dining);
  dining.material = "wood";
  const ChairTrial wood = trial(chairOf(dining), man);
  ASSERT_TRUE(foam.deformed);
  ASSERT_TRUE(wood.deformed);
  const PressureSummary& f = foam.deformation.summary;
  const PressureSummary& w = wood.deformation.summary;
  std::printf("%-26s %10s %10s %10s %10s %8s\n", "", "area_cm2", "mean_kPa", "peak_kPa", "IT_share", "rounds");
  std::printf("%-26s %10s %10s %10s\n", "literature (office seat)", "630-1100", "4-8", "20-45");
  std::printf("%-26s %10.0f %10.2f %10.2f %10.2f %8d\n", "medium-foam office seat", f.seatContact_m2 * 1e4, f.seatMean_kPa, f.seatPeak_kPa,
              f.ischialShare, foam.alternations);
  std::printf("%-26s %10.0f %10.2f %10.2f %10.2f %8d\n", "wooden dining seat", w.seatContact_m2 * 1e4, w.seatMean_kPa, w.seatPeak_kPa,
              w.ischialShare, wood.alternations);
  std::printf("area x mean: foam %.0f N, wood %.0f N (seat force %.0f / %.0f N)\n", f.seatContact_m2 * f.seatMean_kPa * 1000,
              w.seatContact_m2 * w.seatMean_kPa * 1000, f.seatForce_N, w.seatForce_N);
  EXPECT_GE(f.seatContact_m2, 0.063f);
  EXPECT_LE(f.seatContact_m2, 0.110f);
  EXPECT_GE(f.seatMean_kPa, 4.0f);
  EXPECT_LE(f.seatMean_kPa, 8.0f);
  EXPECT_GE(f.seatPeak_kPa, 20.0f);
  EXPECT_LE(f.seatPeak_kPa, 45.0f);
  EXPECT_LT(w.seatContact_m2, f.seatContact_m2);
  EXPECT_GT(w.seatPeak_kPa, f.seatPeak_kPa);
  EXPECT_GT(w.ischialShare, f.ischialShare);
  // The paper's alternation settles within its rounds.
  ASSERT_FALSE(foam.poseChange_m.empty());
  std::printf("pose change per round (MPJPE, mm):");
  for (float c : foam.poseChange_m) std::printf(" %.1f", c * 1000);
  std::printf("\n");
  EXPECT_LT(foam.poseChange_m.back(), 0.01f);
}

// A chair the generator sizes for a body (every parameter inside its target range) is rated excellent or
// good for that body and lower for a body 30 cm shorter.
TEST(ChairTrial, SizedChairRatesGoodForItsBodyAndLowerForAShorterOne) {
  REQUIRE_BODIES();
  const Avatar man = calibratedBody(Sex::Male, 1.80f, 80.0f);
  const Avatar shorter = calibratedBody(Sex::Male, 1.50f, 55.0f);
  ChairDesign d = designFittingBody(man, ChairKind::Office);
  d.material = "medium-foam";
  const ChairAnalysis chair = chairOf(d);
  const ChairTrial a = trial(chair, man), b = trial(chair, shorter);
  std::printf("sized for 1.80 m: E %.1f (%s: position %.1f pressure %.1f support %.1f); 1.50 m: E %.1f (%s)\n", a.scores.total,
              a.scores.verdict.c_str(), a.scores.position, a.scores.pressure, a.scores.support, b.scores.total, b.scores.verdict.c_str());
  EXPECT_TRUE(a.scores.verdict == "excellent" || a.scores.verdict == "good") << a.scores.verdict;
  EXPECT_LT(b.scores.total, a.scores.total);
}

// E_support separates chairs (paper Sec 5.4): among medium-foam office chairs alike in all else, sized for
// the body, a higher, better-shaped backrest (0.60 m with a lumbar bulge at the body's own lumbar curve,
// against a flat one 0.40 m high) scores higher; a seat 30 cm deep that leaves the thighs unsupported scores
// lower than the chair's own depth; a stool without a back scores lower still than the shaped back.
TEST(ChairTrial, SupportSeparatesChairsAlikeInAllElse) {
  REQUIRE_BODIES();
  for (const ReferenceBody& rb : {kP5Woman, kMeanWoman}) {
    const Avatar body = calibratedBody(rb);
    ChairDesign shaped = designFittingBody(body, ChairKind::Office);
    shaped.material = shaped.backMaterial = "medium-foam";
    shaped.backStyle = BackStyle::Solid;
    shaped.backrestTop_m = 0.60f;
    shaped.lumbarHeight_m = body.anthropometry.lumbarHeight_m;
    auto support = [&](const char* what, const ChairDesign& d) {
      const ChairTrial t = trial(chairOf(d), body, "medium-foam");
      const FitContacts& c = t.fit.contacts;
      std::printf("%-10s %-34s support %5.1f  (buttocks %4.0f, thighs %4.0f, back %4.0f cm2 within 10 mm)\n", rb.name, what,
                  t.scores.support, c.buttocksSeat * 1e4, c.thighsSeat * 1e4, c.backBackrest * 1e4);
      return t.scores.support;
    };
    ChairDesign flatLow = shaped, shallow = shaped, stool = defaultDesign(ChairKind::Stool);
    flatLow.backrestTop_m = 0.40f;
    flatLow.lumbarHeight_m = 0;
    shallow.seatDepth_m = 0.30f;
    stool.material = "medium-foam";
    const float sShaped = support("0.60 m back, lumbar at the body's", shaped), sFlat = support("0.40 m flat back", flatLow);
    const float sShallow = support("shaped back, seat 0.30 m deep", shallow), sStool = support("stool", stool);
    EXPECT_GT(sShaped, sFlat) << rb.name;
    EXPECT_LT(sShallow, sShaped) << rb.name;
    EXPECT_LT(sStool, sShaped) << rb.name;
  }
}

// Each body ranks the chair made for it above the chair made for the other (chairs sized by
// designFittingBody for a 5th-percentile woman and a 95th-percentile man): the two rankings are opposite,
// Kendall's tau -1.
TEST(ChairTrial, EachBodyRanksTheChairMadeForItFirst) {
  REQUIRE_BODIES();
  const Avatar woman = calibratedBody(kP5Woman), man = calibratedBody(kP95Man);
  ChairDesign forWoman = designFittingBody(woman, ChairKind::Office), forMan = designFittingBody(man, ChairKind::Office);
  forWoman.material = forMan.material = "medium-foam";
  const ChairAnalysis a = chairOf(forWoman), b = chairOf(forMan);
  const ChairTrial wa = trial(a, woman), wb = trial(b, woman), ma = trial(a, man), mb = trial(b, man);
  std::printf("%-22s %-22s %-22s\n", "", "chair for the woman", "chair for the man");
  for (auto [name, x, y] : {std::tuple{"p5 woman", &wa, &wb}, std::tuple{"p95 man", &ma, &mb}})
    std::printf("%-22s %5.1f %-16s %5.1f %-16s\n", name, x->scores.total, x->scores.verdict.c_str(), y->scores.total, y->scores.verdict.c_str());
  EXPECT_GT(wa.scores.total, wb.scores.total);
  EXPECT_GT(mb.scores.total, ma.scores.total);
  EXPECT_DOUBLE_EQ(kendallTau({wa.scores.total, wb.scores.total}, {ma.scores.total, mb.scores.total}), -1.0);
}
