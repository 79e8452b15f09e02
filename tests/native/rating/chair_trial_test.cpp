// Trying a chair on: the fit alternated with the seat's deformation (paper Sec 5.3: "two
// iterations are usually enough"), pressure against the literature, the rating of a chair sized for a body,
// and the catalogue ranked for two bodies with Kendall's tau between the rankings.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>

#include "chairfit/body/body_calibration.h"
#include "chairfit/chair/chair_analysis.h"
#include "chairfit/chair/chair_generator.h"
#include "chairfit/rating/chair_trial.h"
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

// The catalogue ranked for a 5th-percentile woman and a 95th-percentile man; Kendall's tau between them.
TEST(ChairTrial, CatalogueRankedForTwoBodies) {
  REQUIRE_BODIES();
  const Avatar woman = calibratedBody(kP5Woman);
  const Avatar man = calibratedBody(kP95Man);
  std::vector<double> sw, sm;
  std::printf("%-9s %8s %-10s %8s %-10s\n", "chair", "p5 woman", "", "p95 man", "");
  for (ChairKind kind : {ChairKind::Office, ChairKind::Dining, ChairKind::Armchair, ChairKind::Lounge, ChairKind::Stool,
                         ChairKind::Bench, ChairKind::Sofa2, ChairKind::Sofa3, ChairKind::ChaiseLongue, ChairKind::Child}) {
    const ChairAnalysis chair = chairOf(defaultDesign(kind));
    const ChairTrial a = trial(chair, woman), b = trial(chair, man);
    std::printf("%-9s %8.1f %-10s %8.1f %-10s\n", chairKindName(kind), a.scores.total, a.scores.verdict.c_str(), b.scores.total,
                b.scores.verdict.c_str());
    // The alternation with the seat's deformation keeps every fit on the seat (the fit acceptance,
    // on the sunk surface).
    for (const ChairTrial* t : {&a, &b}) {
      const float seat = t->fit.contacts.buttocksSeat + t->fit.contacts.thighsSeat;
      std::printf("          sink %.1f cm, seat contact %.0f cm2, penetration %.1f mm, back %s, %d rounds\n",
                  100 * t->deformation.summary.seatIndentation_m, 1e4 * seat, 1000 * t->fit.maxPenetration_m,
                  t->fit.backOnBackrest ? "on the backrest" : "free", t->alternations);
      EXPECT_TRUE(t->deformed) << chairKindName(kind) << ": " << t->deformationNote;
      EXPECT_TRUE(t->fit.converged) << chairKindName(kind);
      EXPECT_GT(seat, 0.002f) << chairKindName(kind);
      EXPECT_LT(t->fit.maxPenetration_m, 0.01f) << chairKindName(kind);
    }
    for (float v : {a.scores.total, b.scores.total}) {
      EXPECT_GE(v, 0.0f);
      EXPECT_LE(v, 100.0f);
    }
    sw.push_back(a.scores.total);
    sm.push_back(b.scores.total);
  }
  const double tau = kendallTau(sw, sm);
  std::printf("Kendall's tau between the two rankings: %.3f\n", tau);
  EXPECT_GE(tau, -1.0);
  EXPECT_LE(tau, 1.0);
}
