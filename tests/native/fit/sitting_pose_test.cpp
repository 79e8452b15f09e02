// Sitting pose generation (Mao et al. 2021 Sec 5.2 and the behaviours of its Fig 13), on
// chairs from the project's generator and calibrated bodies of four ANSUR II sizes.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <set>

#include "chairfit/body/body_calibration.h"
#include "chairfit/chair/chair_analysis.h"
#include "chairfit/chair/chair_generator.h"
#include "chairfit/io/glb_writer.h"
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

// The acceptance of a catalogue fit (fit/sitting_rules.h), for the optimisers' comparison.
bool meetsCatalogueAcceptance(const FitResult& r, const ChairAnalysis& chair, const Avatar& a, ChairKind kind) {
  return sittingRuleFailures(r, chair, 0, a, kind == ChairKind::ChaiseLongue, 0.01f).empty();
}

using Body = FitBody;
const Body& body(const ReferenceBody& p, float bplOverride = 0) { return fitBody(p, bplOverride); }
ChairAnalysis chairOf(const ChairDesign& design) { return generatedChair(design); }
FitResult fit(const ChairAnalysis& chair, const Body& b, size_t seat = 0) { return fitOn(chair, b, seat); }

// The least distance between a hand vertex and a thigh vertex of the same side of the posed body.
float handToThigh(const FitResult& r, const Avatar& a, int side) {
  float best = 1e30f;
  for (size_t i = 0; i < a.vertexParts.size(); ++i) {
    if (a.vertexParts[i] != BodyPart::Hands || (a.mesh.positions[i].x >= 0) != (side == 0)) continue;
    for (size_t j = 0; j < a.vertexParts.size(); ++j) {
      if (a.vertexParts[j] != BodyPart::Thighs || (a.mesh.positions[j].x >= 0) != (side == 0)) continue;
      best = std::min(best, glm::length(r.posedMesh.positions[i] - r.posedMesh.positions[j]));
    }
  }
  return best;
}

}  // namespace

#define REQUIRE_BODIES() REQUIRE_BODY_DATA()

// Fig 13 avatar C: popliteal height below the seat's front height -> the feet hang (the body sits back
// on the pan, it does not perch on the front edge nor stretch the legs); reaching -> they stand on the
// floor. The 5th-percentile woman (popliteal height about 0.36 m) on a 0.43 m dining seat, and on a seat
// just under her popliteal height.
TEST(SittingPose, FeetHangWhenTheSeatIsAbovePoplitealHeight) {
  REQUIRE_BODIES();
  const Body& woman = body(kP5Woman);
  const float ph = woman.avatar.anthropometry.poplitealHeight_m;
  ASSERT_LT(ph + kThighCompression_m, 0.43f - kFeetBand_m) << "popliteal height " << ph;
  ChairDesign high = defaultDesign(ChairKind::Dining);
  high.seatHeight_m = 0.43f;
  ChairDesign normal = high;
  normal.seatHeight_m = ph - 0.02f;
  const ChairAnalysis hi = chairOf(high), lo = chairOf(normal);
  const FitResult hang = fit(hi, woman);
  const FitResult stand = fit(lo, woman);
  std::printf("p5 woman PH %.3f: seat %.3f lowest foot %.3f (floor %d, buttocks %.0f cm2, knee %.1f); seat %.3f lowest foot %.3f (floor %d)\n", ph,
              hi.seats[0].parameters.seatHeight_m, lowestFootY(hang, woman.avatar), hang.feetOnFloor, hang.contacts.buttocksSeat * 1e4,
              hang.angles.lKnee, lo.seats[0].parameters.seatHeight_m, lowestFootY(stand, woman.avatar), stand.feetOnFloor);
  EXPECT_FALSE(hang.feetOnFloor);
  EXPECT_FALSE(hang.feetReachFloor);
  EXPECT_GT(lowestFootY(hang, woman.avatar), 0.01f);
  EXPECT_GE(hang.contacts.buttocksSeat, kMinButtockContact_m2);
  EXPECT_TRUE(stand.feetOnFloor);
  EXPECT_TRUE(sittingRuleFailures(hang, hi, 0, woman.avatar, false, 0.01f).empty()) << joined(sittingRuleFailures(hang, hi, 0, woman.avatar, false, 0.01f));
  EXPECT_TRUE(sittingRuleFailures(stand, lo, 0, woman.avatar, false, 0.01f).empty()) << joined(sittingRuleFailures(stand, lo, 0, woman.avatar, false, 0.01f));
}

// Whenever the popliteal height reaches, the feet are on the floor: a 178 cm man on the two-seat sofa
// (0.43 m seat), lowered onto it with the ankles free however far above it step 1 left them.
TEST(SittingPose, FeetReachTheFloorFromATwoSeatSofa) {
  REQUIRE_BODIES();
  const ReferenceBody man178{"man_178", Sex::Male, 1.78f, 80.0f};
  const Body& man = body(man178);
  const ChairAnalysis sofa = chairOf(defaultDesign(ChairKind::Sofa2));
  const float ph = man.avatar.anthropometry.poplitealHeight_m, hs = sofa.seats[0].parameters.seatHeight_m;
  ASSERT_GE(ph + kThighCompression_m, hs + kFeetBand_m) << "popliteal height " << ph << ", seat " << hs;
  const FitResult r = fit(sofa, man);
  std::printf("178 cm man PH %.3f on the two-seat sofa (seat %.3f): feet on floor %d, lowest foot %.3f, knee %.1f, recline %.1f, back %d\n", ph, hs,
              r.feetOnFloor, lowestFootY(r, man.avatar), r.angles.lKnee, r.angles.trunkRecline, r.backOnBackrest);
  EXPECT_TRUE(r.feetReachFloor);
  EXPECT_TRUE(r.feetOnFloor);
  EXPECT_LT(lowestFootY(r, man.avatar), 0.01f);
  EXPECT_TRUE(sittingRuleFailures(r, sofa, 0, man.avatar, false, 0.01f).empty()) << joined(sittingRuleFailures(r, sofa, 0, man.avatar, false, 0.01f));
}

// A 155 cm woman's knee angle follows each chair (it used to be 70 degrees on every catalogue chair: a
// bound of the fit, not the chair, set it). Her knees differ between chairs and none sits at 70.0.
TEST(SittingPose, KneesOfA155cmWomanFollowTheChair) {
  REQUIRE_BODIES();
  const ReferenceBody w155{"woman_155", Sex::Female, 1.55f, 55.0f};
  const Body& w = body(w155);
  float lo = 1e30f, hi = -1e30f;
  int atSeventy = 0;
  for (ChairKind kind : kCatalogueKinds) {
    if (kind == ChairKind::ChaiseLongue) continue;
    const FitResult r = fit(chairOf(defaultDesign(kind)), w);
    std::printf("155 cm woman on %-9s knee %.1f / %.1f, feet %s\n", chairKindName(kind), r.angles.lKnee, r.angles.rKnee,
                r.feetOnFootrest ? "rest" : r.feetOnFloor ? "floor" : "hang");
    lo = std::min(lo, r.angles.lKnee);
    hi = std::max(hi, r.angles.lKnee);
    atSeventy += std::fabs(r.angles.lKnee - 70.0f) < 0.1f;
  }
  EXPECT_GT(hi - lo, 5.0f);
  EXPECT_EQ(atSeventy, 0);
}

// Legs along a chaise lie hip-width apart, not spread as a sitter's thighs are (paper: 30 degrees).
TEST(SittingPose, LegsAlongAChaiseAreNotSpread) {
  REQUIRE_BODIES();
  const FitResult r = fit(chairOf(defaultDesign(ChairKind::ChaiseLongue)), body(kMeanMan));
  std::printf("chaise: legs on seat %d, thigh spread %.1f, knees %.1f\n", r.legsOnSeat, r.angles.thighSpread, r.angles.lKnee);
  EXPECT_TRUE(r.legsOnSeat);
  EXPECT_LT(r.angles.thighSpread, 12.0f);
}

// Hands not on armrests rest on the thighs: touching them (skin within 1 cm), not floating above.
TEST(SittingPose, HandsTouchTheThighs) {
  REQUIRE_BODIES();
  for (const ReferenceBody& p : {kP5Woman, kMeanMan}) {
    const Body& b = body(p);
    const FitResult r = fit(chairOf(defaultDesign(ChairKind::Dining)), b);
    const float l = handToThigh(r, b.avatar, 0), rr = handToThigh(r, b.avatar, 1);
    std::printf("%s on the dining chair: hands on thighs %d, hand-thigh gap %.1f / %.1f mm, penetration %.1f mm\n", p.name, r.handsOnThighs,
                l * 1000, rr * 1000, r.maxPenetration_m * 1000);
    EXPECT_TRUE(r.handsOnThighs);
    EXPECT_LT(l, 0.01f);
    EXPECT_LT(rr, 0.01f);
  }
}

// A bar stool's foot ring carries the feet that cannot reach the floor (seat 0.65 m, ring top 0.27 m):
// the two men, whose hanging feet are below the ring's top (so the ring is within a shank's swing),
// rest them on it; the 5th-percentile woman's hang above it and may stay hanging. Nobody's reach the floor.
TEST(SittingPose, AStoolsFootRingCarriesTheFeet) {
  REQUIRE_BODIES();
  const ChairDesign d = defaultDesign(ChairKind::Stool);
  const ChairAnalysis stool = chairOf(d);
  const float ringTop = 0.4f * d.seatHeight_m + 0.01f;
  for (const ReferenceBody& p : {kP5Woman, kMeanMan, kP95Man}) {
    const Body& b = body(p);
    const FitResult r = fit(stool, b);
    const float foot = lowestFootY(r, b.avatar);
    std::printf("%s on the stool: feet on rest %d (rung %d), lowest foot %.3f (ring top %.3f), knee %.1f, thigh spread %.1f\n", p.name,
                r.feetOnFootrest, r.feetOnRung, foot, ringTop, r.angles.lKnee, r.angles.thighSpread);
    EXPECT_FALSE(r.feetReachFloor);
    EXPECT_GT(foot, 0.05f);
    if (std::string(p.name) != kP5Woman.name) EXPECT_TRUE(r.feetOnFootrest) << p.name;
    EXPECT_TRUE(sittingRuleFailures(r, stool, 0, b.avatar, false, 0.01f).empty()) << joined(sittingRuleFailures(r, stool, 0, b.avatar, false, 0.01f));
  }
}

// Fig 13 chair II: a narrow seat without armrests reduces the thigh spread.
TEST(SittingPose, NarrowSeatReducesThighSpread) {
  REQUIRE_BODIES();
  // A one-seat bench low enough for the feet to reach the floor (a stool's foot ring would draw the
  // feet, and the knees, together).
  ChairDesign wide = defaultDesign(ChairKind::Bench);
  wide.seatCount = 1;
  wide.seatWidth_m = 0.75f;
  wide.seatDepth_m = 0.40f;
  ChairDesign narrow = wide;
  narrow.seatWidth_m = 0.30f;
  const Body& man = body(kMeanMan);
  const FitResult w = fit(chairOf(wide), man), n = fit(chairOf(narrow), man);
  std::printf("thigh spread: 0.75 m seat %.1f deg, 0.30 m seat %.1f deg\n", w.angles.thighSpread, n.angles.thighSpread);
  // Step 1 starts both at the paper's 30 degrees; the spread is then a degree of freedom of steps 2-4,
  // so the wide seat's is not pinned at 30, but the narrow seat's is smaller.
  EXPECT_LT(n.angles.thighSpread, w.angles.thighSpread - 5.0f);
  EXPECT_LT(w.maxPenetration_m, 0.01f);
  EXPECT_LT(n.maxPenetration_m, 0.01f);
}

// Fig 13: on a low bench the knees rise above the hips with the feet on the floor.
TEST(SittingPose, LowBenchRaisesTheKnees) {
  REQUIRE_BODIES();
  ChairDesign low = defaultDesign(ChairKind::Bench);
  low.seatHeight_m = 0.28f;
  low.seatCount = 1;
  const Body& man = body(kMeanMan);
  const FitResult r = fit(chairOf(low), man);
  const float kneeY = r.joints[jointIndex(Joint::LKnee)].y, hipY = r.joints[jointIndex(Joint::LHip)].y;
  std::printf("low bench: knee %.3f above hip %.3f, feet on floor %d, lowest foot %.3f\n", kneeY, hipY, r.feetOnFloor,
              lowestFootY(r, man.avatar));
  EXPECT_GT(kneeY, hipY + 0.03f);
  EXPECT_TRUE(r.feetOnFloor);
  EXPECT_LT(r.maxPenetration_m, 0.01f);
}

// Fig 13: with armrests the forearms rest on them (at an elbow angle that should depend on the person: a
// known gap, printed).
TEST(SittingPose, ForearmsRestOnArmrestsAtAPersonalElbowAngle) {
  REQUIRE_BODIES();
  ChairDesign d = defaultDesign(ChairKind::Office);
  // Armrests between the two people's elbow rest heights (ANSUR II sitting elbow height, as the
  // calibrated bodies carry it: 0.226 m and 0.263 m).
  d.armrestHeight_m = 0.245f;
  const ChairAnalysis chair = chairOf(d);
  ASSERT_TRUE(chair.seats[0].parameters.armrestHeight_m.has_value());
  const FitResult small = fit(chair, body(kP5Woman)), big = fit(chair, body(kP95Man));
  std::printf("armrests %.3f above SRP: elbow p5 woman %.1f (area %.4f, recline %.1f), p95 man %.1f (area %.4f, recline %.1f)\n",
              *chair.seats[0].parameters.armrestHeight_m, small.angles.lElbow, small.contacts.forearmsArmrest, small.angles.trunkRecline,
              big.angles.lElbow, big.contacts.forearmsArmrest, big.angles.trunkRecline);
  EXPECT_TRUE(small.forearmsOnArmrests);
  EXPECT_TRUE(big.forearmsOnArmrests);
  EXPECT_GT(small.contacts.forearmsArmrest, 0.0f);
  EXPECT_GT(big.contacts.forearmsArmrest, 0.0f);
  // Each sitter's elbow, resting on the armrests, stays within what armrests may ask of it: an included
  // angle (180 - flexion) of 70-135 degrees (ANSI/HFES 100-2007). The paper's Fig 13 chair I also reports
  // that its shorter avatars (B, C) rest at a larger elbow angle than A; that ordering is printed here, not
  // asserted: between these two bodies it depends on how far each leans back and raises the upper arm, and
  // no margin for it follows from the armrest height alone.
  const float smallElbowRest = body(kP5Woman).avatar.anthropometry.sittingElbowHeight_m;
  const float bigElbowRest = body(kP95Man).avatar.anthropometry.sittingElbowHeight_m;
  std::printf("elbow rest height p5 woman %.3f, p95 man %.3f; included elbow angle p5 woman %.1f, p95 man %.1f\n", smallElbowRest,
              bigElbowRest, 180 - small.angles.lElbow, 180 - big.angles.lElbow);
  ASSERT_LT(smallElbowRest, *chair.seats[0].parameters.armrestHeight_m);
  ASSERT_GT(bigElbowRest, *chair.seats[0].parameters.armrestHeight_m);
  constexpr float kMinElbow_deg = 70, kMaxElbow_deg = 135;  // ANSI/HFES 100-2007, armrests
  for (const FitResult* r : {&small, &big})
    for (float flexion : {r->angles.lElbow, r->angles.rElbow}) {
      EXPECT_GE(180 - flexion, kMinElbow_deg);
      EXPECT_LE(180 - flexion, kMaxElbow_deg);
    }
  EXPECT_GT(small.angles.trunkRecline, big.angles.trunkRecline) << "the woman, shorter-thighed for this seat, inclines further";
}

// Fig 13: a reclined backrest reclines the trunk.
TEST(SittingPose, ReclinedBackrestReclinesTheTrunk) {
  REQUIRE_BODIES();
  ChairDesign upright = defaultDesign(ChairKind::Dining);
  upright.seatToBackAngle_deg = 97.0f;
  ChairDesign reclined = upright;
  reclined.seatToBackAngle_deg = 115.0f;
  const Body& man = body(kMeanMan);
  const FitResult u = fit(chairOf(upright), man), r = fit(chairOf(reclined), man);
  std::printf("trunk recline: back 97 deg -> %.1f, back 115 deg -> %.1f\n", u.angles.trunkRecline, r.angles.trunkRecline);
  EXPECT_TRUE(r.backOnBackrest);
  EXPECT_GT(r.angles.trunkRecline, u.angles.trunkRecline + 10.0f);
}

// Multi-seat furniture: seat i puts the body on that seat; a seat that does not exist is a clear error.
TEST(SittingPose, ChosenSeatOfASofa) {
  REQUIRE_BODIES();
  const ChairAnalysis sofa = chairOf(defaultDesign(ChairKind::Sofa3));
  ASSERT_EQ(sofa.seats.size(), 3u);
  const Body& man = body(kMeanWoman);
  for (size_t i = 0; i < 3; ++i) {
    const FitResult r = fit(sofa, man, i);
    const glm::vec3 pelvis = r.joints[jointIndex(Joint::Pelvis)];
    const glm::vec3 centre = sofa.seats[i].centre;
    EXPECT_LT(std::fabs(glm::dot(pelvis - centre, glm::cross(sofa.forward, glm::vec3(0, 1, 0)))), 0.05f) << "seat " << i;
  }
  FitResult r;
  FitOptions o;
  o.seatIndex = 7;
  const Status s = fitSittingPose(sofa, man.avatar, &man.skinner, o, &r);
  EXPECT_EQ(s.code, StatusCode::InvalidInput);
  EXPECT_NE(s.message.find("seat 7"), std::string::npos) << s.message;
}

// A chair facing another direction gives the same pose, turned with it.
TEST(SittingPose, ResultFollowsTheChairsFacing) {
  REQUIRE_BODIES();
  const ChairDesign d = defaultDesign(ChairKind::Dining);
  GeneratedChair chair;
  ASSERT_TRUE(generateChair(d, &chair).ok());
  std::vector<uint8_t> a, b;
  ASSERT_TRUE(writeChairGlb(chair, GlbWriteOptions{}, &a).ok());
  // Turn the chair 90 degrees about Y (its sitter then faces +X).
  GeneratedChair turned = chair;
  for (auto& p : turned.mesh.mesh.positions) p = glm::vec3(p.z, p.y, -p.x);
  ASSERT_TRUE(writeChairGlb(turned, GlbWriteOptions{}, &b).ok());
  ChairAnalysis ca, cb;
  ASSERT_TRUE(analyseChair(a.data(), a.size(), {}, ChairAnalysisOptions{}, &ca).ok());
  ASSERT_TRUE(analyseChair(b.data(), b.size(), {}, ChairAnalysisOptions{}, &cb).ok());
  const Body& man = body(kMeanMan);
  const FitResult ra = fit(ca, man), rb = fit(cb, man);
  JointPositions back;
  for (int j = 0; j < kJointCount; ++j) back[j] = glm::vec3(-rb.joints[j].z, rb.joints[j].y, rb.joints[j].x);
  const float err = meanPerJointPositionError(ra.joints, back);
  std::printf("MPJPE between the fit and the fit on the turned chair, turned back: %.1f mm\n", err * 1000);
  EXPECT_LT(err, 0.01f);
  EXPECT_NEAR(ra.angles.trunkRecline, rb.angles.trunkRecline, 1.0f);
}

TEST(SittingPose, MeanPerJointPositionError) {
  JointPositions a{}, b{};
  for (int j = 0; j < kJointCount; ++j) {
    a[j] = glm::vec3(float(j), 0, 0);
    b[j] = a[j] + glm::vec3(0, j % 2 ? 0.02f : 0.0f, 0);
  }
  EXPECT_NEAR(meanPerJointPositionError(a, a), 0.0f, 1e-7f);
  EXPECT_NEAR(meanPerJointPositionError(a, b), 0.01f, 1e-6f);
}

TEST(SittingPose, BadInputIsRefused) {
  REQUIRE_BODIES();
  const ChairAnalysis chair = chairOf(defaultDesign(ChairKind::Dining));
  Avatar empty;
  FitResult r;
  EXPECT_EQ(fitSittingPose(chair, empty, nullptr, FitOptions{}, &r).code, StatusCode::InvalidInput);
  Avatar nan = body(kMeanMan).avatar;
  nan.joints[3].x = std::nanf("");
  EXPECT_EQ(fitSittingPose(chair, nan, nullptr, FitOptions{}, &r).code, StatusCode::InvalidInput);
  ChairAnalysis noSeat = chair;
  noSeat.seats.clear();
  EXPECT_EQ(fitSittingPose(noSeat, body(kMeanMan).avatar, nullptr, FitOptions{}, &r).code, StatusCode::NoSeat);
}

// The pattern search (Hooke-Jeeves) beside the paper's hill climbing: on the catalogue x four bodies it
// meets the same acceptance, reaches a summed energy no higher, an energy as low (within 1%) on at
// least as many fits as it loses, with fewer energy evaluations in the median. (The energies of two
// fits are comparable only roughly: each step's contact candidates depend on where the step before
// ended.)
TEST(SittingPose, PatternSearchBesideHillClimbing) {
  REQUIRE_BODIES();
  int lowerOrEqual = 0, higher = 0;
  double sumHill = 0, sumPattern = 0;
  std::vector<double> evalRatio;
  std::set<std::string> failing;
  for (ChairKind kind : kCatalogueKinds) {
    const ChairAnalysis chair = chairOf(defaultDesign(kind));
    for (const ReferenceBody& p : kReferenceBodies) {
      const Body& b = body(p);
      FitOptions o;
      FitResult hc, ps;
      ASSERT_TRUE(fitSittingPose(chair, b.avatar, &b.skinner, o, &hc).ok());
      o.optimizer = FitOptimizer::PatternSearch;
      ASSERT_TRUE(fitSittingPose(chair, b.avatar, &b.skinner, o, &ps).ok());
      const bool ok = meetsCatalogueAcceptance(ps, chair, b.avatar, kind);
      if (!ok) failing.insert(std::string(chairKindName(kind)) + "/" + p.name);
      const double eh = hc.energy.total(), ep = ps.energy.total();
      sumHill += eh;
      sumPattern += ep;
      if (ep <= eh * 1.01 + 1e-9) ++lowerOrEqual;
      else ++higher;
      evalRatio.push_back(double(ps.evaluations) / std::max(1, hc.evaluations));
      std::printf("%-9s %-10s energy hill %.5f pattern %.5f  evaluations hill %6d pattern %6d  %s\n", chairKindName(kind), p.name, eh, ep,
                  hc.evaluations, ps.evaluations, ok ? "" : "<< FAILS");
    }
  }
  std::sort(evalRatio.begin(), evalRatio.end());
  const double medianRatio = evalRatio[evalRatio.size() / 2];
  std::printf("pattern search: energy as low on %d fits, higher on %d; summed energy %.4f vs %.4f (hill climbing); median "
              "evaluations %.2f x hill climbing\n", lowerOrEqual, higher, sumPattern, sumHill, medianRatio);
  EXPECT_LE(sumPattern, sumHill);
  EXPECT_EQ(failing, std::set<std::string>{});
  EXPECT_GE(lowerOrEqual, higher);
  EXPECT_LT(medianRatio, 1.0);
}
