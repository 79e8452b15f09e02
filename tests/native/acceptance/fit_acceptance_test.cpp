// Acceptance of the sitting pose (Mao et al. 2021 Sec 5.2 and Fig 13): the generated catalogue x the four
// reference bodies, every chair of ../shared/corpus/chairs (at real scale) x the four bodies, and the
// deep-seat rule swept over thigh length on generated seats of several depths. Each fit must pass the
// rules of fit/sitting_rules.h, whose bounds come from the literature, not from the fit.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <set>

#include "chairfit/chair/chair_analysis.h"
#include "chairfit/chair/chair_generator.h"
#include "chairfit/fit/sitting_pose.h"
#include "fit/fit_support.h"
#include "fit/sitting_rules.h"
#include "support/files.h"
#include "support/generated.h"

using namespace chairfit;
using namespace chairfit::testing;

namespace {

const ChairKind kCatalogueKinds[] = {ChairKind::Office, ChairKind::Dining, ChairKind::Armchair, ChairKind::Lounge,
                                     ChairKind::Stool, ChairKind::Bench, ChairKind::Sofa2, ChairKind::Sofa3,
                                     ChairKind::ChaiseLongue, ChairKind::Child};

const char* kCorpusChairs[] = {"deck_chair.glb", "dining_chair_01.glb", "folding_chair_01.glb", "kenney_chair.glb",
                               "kenney_chairDesk.glb", "kenney_desk_chairArms.glb", "kenney_loungeSofa.glb",
                               "kenney_stoolBar.glb", "lounge_chair_01.glb", "office_chair.glb", "park_bench.glb",
                               "pub_stool.glb", "wooden_chair_01.glb", "kaykit/armchair.gltf", "kaykit/chair_A.gltf"};

std::optional<float> suspectFactor(const ChairAnalysis& a) {
  for (const auto& w : a.warnings)
    if (w.code == "suspectScale") return w.suggestedFactor ? *w.suggestedFactor : 0.0f;
  return std::nullopt;
}

void printRow(const char* chair, const char* body, const FitResult& r, const std::string& fails) {
  std::printf("%-26s %-10s %5.1f %5.1f %5.1f %5.1f %6.1f %6.1f %4s %4s %4s %s%s%s\n", chair, body, r.angles.lKnee, r.angles.lHipFlexion,
              r.angles.trunkRecline, r.angles.thighSpread, r.maxPenetration_m * 1000, r.contacts.buttocksSeat * 1e4,
              r.feetOnFootrest ? "rest" : r.feetOnFloor ? "yes" : "no", r.backOnBackrest ? "yes" : "no", r.forearmsOnArmrests ? "yes" : "no",
              r.legsOnSeat ? "legs-on-seat " : "", fails.empty() ? "" : " << ", fails.c_str());
}

void printHeader() {
  std::printf("%-26s %-10s %5s %5s %5s %5s %6s %6s %4s %4s %4s\n", "chair", "body", "knee", "hip", "recl", "sprd", "pen_mm",
              "butt2", "feet", "back", "arms");
}

}  // namespace

// The catalogue's ten kinds x four bodies: every fit passes the sitting rules (1 cm penetration).
TEST(FitAcceptance, CatalogueTimesFourBodies) {
  REQUIRE_BODY_DATA();
  printHeader();
  int passed = 0, total = 0;
  std::set<std::string> failing;
  for (ChairKind kind : kCatalogueKinds) {
    const ChairAnalysis chair = generatedChair(defaultDesign(kind));
    for (const ReferenceBody& p : kReferenceBodies) {
      const FitBody& b = fitBody(p);
      const FitResult r = fitOn(chair, b);
      const auto fails = sittingRuleFailures(r, chair, 0, b.avatar, kind == ChairKind::ChaiseLongue, 0.01f);
      ++total;
      if (fails.empty()) ++passed;
      else failing.insert(std::string(chairKindName(kind)) + "/" + p.name + ": " + joined(fails));
      printRow(chairKindName(kind), p.name, r, joined(fails));
    }
  }
  std::printf("%d of %d catalogue x body fits pass the sitting rules\n", passed, total);
  EXPECT_EQ(failing, std::set<std::string>{});
}

// Every corpus chair x the four bodies, at real scale: a model the analysis flags suspectScale is put under
// a node scaled by the analysis' own suggested factor (the glTF's bytes otherwise untouched) and analysed
// again. Penetration under 2 cm (real files' open shells and thin parts).
TEST(FitAcceptance, CorpusChairsAtRealScaleTimesFourBodies) {
  REQUIRE_BODY_DATA();
  const std::string dir = corpusDir() + "/chairs/";
  std::vector<uint8_t> probe;
  if (!readFileBytes(dir + "office_chair.glb", &probe)) GTEST_SKIP() << dir << " is absent (../shared/corpus): no corpus chairs to fit";
  printHeader();
  std::set<std::string> failing;
  int passed = 0, total = 0;
  for (const char* f : kCorpusChairs) {
    std::vector<uint8_t> bytes;
    ASSERT_TRUE(readFileBytes(dir + f, &bytes)) << f;
    const ExternalFiles ext = externalsBeside(dir + f, bytes);
    ChairAnalysis chair;
    ASSERT_TRUE(analyseChair(bytes.data(), bytes.size(), ext, ChairAnalysisOptions{}, &chair).ok()) << f;
    if (const auto factor = suspectFactor(chair); factor && *factor > 0) {
      const std::vector<uint8_t> scaled = scaledGltf(bytes, *factor);
      chair = ChairAnalysis();
      ASSERT_TRUE(analyseChair(scaled.data(), scaled.size(), ext, ChairAnalysisOptions{}, &chair).ok()) << f;
      std::printf("%s: fitted at %.2f x (the analysis' suggested factor)%s\n", f, *factor,
                  suspectFactor(chair) ? ", still flagged suspectScale" : "");
    }
    for (const ReferenceBody& p : kReferenceBodies) {
      const FitBody& b = fitBody(p);
      const FitResult r = fitOn(chair, b);
      const auto fails = sittingRuleFailures(r, chair, 0, b.avatar, false, 0.02f);
      ++total;
      if (fails.empty()) ++passed;
      else failing.insert(std::string(f) + "/" + p.name + ": " + joined(fails));
      printRow(f, p.name, r, joined(fails));
    }
  }
  std::printf("%d of %d corpus x body fits pass the sitting rules\n", passed, total);
  EXPECT_EQ(failing, std::set<std::string>{});
}

// Game-scale models fitted as they are: the fit says a chair the analysis flags suspectScale is one
// (kenney_loungeSofa), and neither that sofa's 0.93 m deep seat (0.62 m at its suggested scale) nor the
// kaykit armchair's 0.93 m seat lays the legs along it: they are not chaises at real scale.
TEST(FitAcceptance, GameScaleChairsFittedAsTheyAreSaySoAndAreSatOn) {
  REQUIRE_BODY_DATA();
  const std::string dir = corpusDir() + "/chairs/";
  std::vector<uint8_t> probe;
  if (!readFileBytes(dir + "office_chair.glb", &probe)) GTEST_SKIP() << dir << " is absent (../shared/corpus)";
  for (const char* f : {"kenney_loungeSofa.glb", "kaykit/armchair.gltf"}) {
    std::vector<uint8_t> bytes;
    ASSERT_TRUE(readFileBytes(dir + f, &bytes)) << f;
    ChairAnalysis chair;
    ASSERT_TRUE(analyseChair(bytes.data(), bytes.size(), externalsBeside(dir + f, bytes), ChairAnalysisOptions{}, &chair).ok()) << f;
    const bool flagged = suspectFactor(chair).has_value();
    for (const ReferenceBody& p : kReferenceBodies) {
      const FitResult r = fitOn(chair, fitBody(p));
      std::printf("%s as it is, %s: depth %.2f m, flagged %d, fit says suspectScale %d (factor %.2f), legs on seat %d, knee %.1f, ankles %.3f %.3f m up (seat %.3f)\n", f, p.name,
                  chair.seats[0].parameters.seatDepth_m, flagged, r.suspectScale, r.suggestedScale.value_or(0), r.legsOnSeat, r.angles.lKnee,
                  r.joints[jointIndex(Joint::LAnkle)].y - chair.floorY, r.joints[jointIndex(Joint::RAnkle)].y - chair.floorY, chair.seats[0].parameters.seatHeight_m);
      EXPECT_EQ(r.suspectScale, flagged) << f;
      EXPECT_FALSE(r.legsOnSeat) << f << " " << p.name;
      // Legs along a seat hold the ankles up at its height; sat on, they are down by the floor (the
      // sitting rules' own test, fit/sitting_rules.h).
      const float hs = chair.seats[0].parameters.seatHeight_m;
      for (Joint ankle : {Joint::LAnkle, Joint::RAnkle})
        EXPECT_LT(r.joints[jointIndex(ankle)].y - chair.floorY, hs - 0.10f) << f << " " << p.name;
    }
    if (std::string(f) == "kenney_loungeSofa.glb") EXPECT_TRUE(flagged) << "the analysis no longer flags the Kenney sofa";
  }
}

// Fig 13 chair III swept: on generated armchairs of three deep seats (0.56, 0.62 and 0.68 m; ordinary
// chairs are 0.40-0.48 m deep), the mean man with his buttock-popliteal length (BPL) set from 0.64 to
// 0.90 x the depth. Below about 0.75 x depth the back stays upright and off
// the backrest; above it the sitter inclines to the backrest. The change must fall at 0.75 +- 0.05 x depth
// on every depth, once (no sitter loses the backrest that a shorter thigh reached), and the incline
// lessens as the thighs lengthen (the paper's avatar A, whose thighs match the seat, is supported upright;
// B and C, shorter, incline): no sitter reclines more than a shorter-thighed one (within 1 degree).
TEST(FitAcceptance, DeepSeatBackrestFollowsThighLengthOverSeveralDepths) {
  REQUIRE_BODY_DATA();
  for (float depthTarget : {0.56f, 0.62f, 0.68f}) {
    ChairDesign d = defaultDesign(ChairKind::Armchair);
    d.seatDepth_m = depthTarget;
    const ChairAnalysis chair = generatedChair(d);
    const float depth = chair.seats[0].parameters.seatDepth_m;
    const float backrest = *chair.seats[0].parameters.seatToBackAngle_deg - 90 + chair.seats[0].parameters.seatAngle_deg;
    float lastFree = 0, firstBack = 10, lastRecline = 90;
    bool monotone = true, reached = false;
    for (float ratio : {0.64f, 0.68f, 0.72f, 0.78f, 0.82f, 0.86f, 0.90f}) {
      const FitBody& b = fitBody(kMeanMan, ratio * depth);
      const float measured = b.avatar.anthropometry.buttockPoplitealLength_m / depth;
      const FitResult r = fitOn(chair, b);
      std::printf("depth %.3f  BPL %.3f (%.2f x depth): back %d, recline %.1f (backrest %.1f), knee %.1f, pen %.1f mm, butt %.0f cm2\n", depth,
                  b.avatar.anthropometry.buttockPoplitealLength_m, measured, r.backOnBackrest, r.angles.trunkRecline, backrest, r.angles.lKnee,
                  r.maxPenetration_m * 1000, r.contacts.buttocksSeat * 1e4);
      EXPECT_LT(r.maxPenetration_m, 0.01f);
      EXPECT_LE(r.angles.trunkRecline, backrest + kReclineBeyondBackrest_deg);
      if (reached && r.backOnBackrest) EXPECT_LE(r.angles.trunkRecline, lastRecline + 1.0f) << "BPL " << measured;
      if (r.backOnBackrest) lastRecline = r.angles.trunkRecline;
      if (reached && !r.backOnBackrest) monotone = false;
      if (r.backOnBackrest) {
        firstBack = std::min(firstBack, measured);
        reached = true;
      } else {
        lastFree = std::max(lastFree, measured);
        if (!reached) {
          EXPECT_LT(std::fabs(r.angles.trunkRecline), 6.0f);
        }
      }
    }
    std::printf("depth %.3f: the back reaches the backrest from BPL = %.2f x depth (last free at %.2f; paper: about 0.75)\n", depth,
                firstBack, lastFree);
    EXPECT_TRUE(monotone) << "depth " << depth;
    EXPECT_TRUE(reached) << "depth " << depth;
    EXPECT_GE(firstBack, 0.70f) << "depth " << depth;
    EXPECT_LE(firstBack, 0.80f) << "depth " << depth;
    EXPECT_GE(lastFree, 0.70f) << "depth " << depth;
  }
}
