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
#include "support/files.h"
#include "support/generated.h"

using namespace chairfit;
using namespace chairfit::testing;

namespace {

const ChairKind kCatalogueKinds[] = {ChairKind::Office, ChairKind::Dining, ChairKind::Armchair, ChairKind::Lounge,
                                     ChairKind::Stool, ChairKind::Bench, ChairKind::Sofa2, ChairKind::Sofa3,
                                     ChairKind::ChaiseLongue, ChairKind::Child};

// The acceptance of a catalogue fit: converged, under 1 cm of penetration, buttocks and thighs on
// the seat over at least 20 cm^2.
bool meetsCatalogueAcceptance(const FitResult& r) {
  return r.converged && r.maxPenetration_m < 0.01f && r.contacts.buttocksSeat + r.contacts.thighsSeat > 0.002f;
}

struct Body {
  Avatar avatar;
  Skinner skinner;
};


const Body& body(const ReferenceBody& p, float bplOverride = 0) {
  static std::map<std::string, std::unique_ptr<Body>> cache;
  const std::string key = std::string(p.name) + std::to_string(bplOverride);
  auto it = cache.find(key);
  if (it != cache.end()) return *it->second;
  auto b = std::make_unique<Body>();
  BodyParams params;
  params.sex = p.sex;
  params.stature_m = p.stature_m;
  params.mass_kg = p.mass_kg;
  if (bplOverride > 0) params.buttockPoplitealLength_m = bplOverride;
  EXPECT_TRUE(buildCalibratedBody(bodyData().pack, bodyData().cal, params, &b->avatar).ok());
  EXPECT_TRUE(b->skinner.build(b->avatar.mesh, b->avatar.joints, b->avatar.skin).ok());
  return *cache.emplace(key, std::move(b)).first->second;
}

ChairAnalysis chairOf(const ChairDesign& design) {
  GeneratedChair chair;
  EXPECT_TRUE(generateChair(design, &chair).ok());
  std::vector<uint8_t> glb;
  EXPECT_TRUE(writeChairGlb(chair, GlbWriteOptions{}, &glb).ok());
  ChairAnalysis a;
  EXPECT_TRUE(analyseChair(glb.data(), glb.size(), {}, ChairAnalysisOptions{}, &a).ok());
  return a;
}

FitResult fit(const ChairAnalysis& chair, const Body& b, size_t seat = 0) {
  FitOptions o;
  o.seatIndex = seat;
  FitResult r;
  const Status s = fitSittingPose(chair, b.avatar, &b.skinner, o, &r);
  EXPECT_TRUE(s.ok()) << s.message;
  return r;
}

float lowestFootY(const FitResult& r, const Avatar& a) {
  float y = 1e30f;
  for (size_t i = 0; i < r.posedMesh.positions.size(); ++i)
    if (a.vertexParts[i] == BodyPart::Feet) y = std::min(y, r.posedMesh.positions[i].y);
  return y;
}

#define REQUIRE_BODIES() REQUIRE_BODY_DATA()

}  // namespace

// The catalogue's ten kinds x four bodies (the acceptance): converged, under 1 cm of penetration,
// buttocks and thighs on the seat over at least 20 cm^2, and on the chaise longue the legs along the
// seat with the back on the backrest.
TEST(SittingPose, CatalogueTimesFourBodies) {
  REQUIRE_BODIES();
  std::printf("%-9s %-10s %6s %6s %6s %6s %7s %7s %7s %5s %s\n", "chair", "body", "knee", "hip", "elbow", "recl", "spread",
              "pen_mm", "seat_m2", "iter", "support");
  int passed = 0, total = 0;
  std::set<std::string> failing;
  for (ChairKind kind : kCatalogueKinds) {
    const ChairAnalysis chair = chairOf(defaultDesign(kind));
    for (const ReferenceBody& p : kReferenceBodies) {
      const Body& b = body(p);
      const FitResult r = fit(chair, b);
      const float seatArea = r.contacts.buttocksSeat + r.contacts.thighsSeat;
      bool ok = meetsCatalogueAcceptance(r);
      if (kind == ChairKind::ChaiseLongue) ok = ok && r.backOnBackrest && r.angles.lKnee < 30 && r.angles.rKnee < 30;
      const std::string key = std::string(chairKindName(kind)) + "/" + p.name;
      ++total;
      if (ok) ++passed;
      else failing.insert(key);
      std::printf("%-9s %-10s %6.1f %6.1f %6.1f %6.1f %7.1f %7.1f %7.4f %5d %s%s%s%s%s\n", chairKindName(kind), p.name, r.angles.lKnee,
                  r.angles.lHipFlexion, r.angles.lElbow, r.angles.trunkRecline, r.angles.thighSpread, r.maxPenetration_m * 1000,
                  seatArea, r.iterations, r.feetOnFloor ? "feet " : "", r.backOnBackrest ? "back " : "",
                  r.forearmsOnArmrests ? "arms " : "", r.handsOnThighs ? "hands-thighs " : "", ok ? "" : "  << FAILS");
    }
  }
  std::printf("%d of %d chair x body fits meet the acceptance\n", passed, total);
  EXPECT_EQ(failing, std::set<std::string>{});
}

// Fig 13: popliteal height below the seat height -> the feet hang; above -> they stand on the floor.
TEST(SittingPose, FeetHangWhenTheSeatIsAbovePoplitealHeight) {
  REQUIRE_BODIES();
  ChairDesign high = defaultDesign(ChairKind::Dining);
  high.seatHeight_m = 0.56f;
  const Body& woman = body(kP5Woman);
  ASSERT_LT(woman.avatar.anthropometry.poplitealHeight_m, 0.50f);
  ChairDesign normal = high;
  normal.seatHeight_m = woman.avatar.anthropometry.poplitealHeight_m - 0.02f;
  const FitResult hang = fit(chairOf(high), woman);
  const FitResult stand = fit(chairOf(normal), woman);
  std::printf("p5 woman PH %.3f: seat 0.56 lowest foot %.3f (floor %d); seat PH - 2 cm lowest foot %.3f (floor %d)\n",
              woman.avatar.anthropometry.poplitealHeight_m, lowestFootY(hang, woman.avatar), hang.feetOnFloor,
              lowestFootY(stand, woman.avatar), stand.feetOnFloor);
  std::printf("  seat PH - 2 cm: knees %.1f, hips %.1f, steps:", stand.angles.lKnee, stand.angles.lHipFlexion);
  for (const auto& st : stand.steps) std::printf(" %s %d", st.name.c_str(), st.iterations);
  std::printf("\n");
  EXPECT_FALSE(hang.feetOnFloor);
  EXPECT_GT(lowestFootY(hang, woman.avatar), 0.03f);
  EXPECT_TRUE(stand.feetOnFloor);
}

// Fig 13: a narrow seat without armrests reduces the thigh spread.
TEST(SittingPose, NarrowSeatReducesThighSpread) {
  REQUIRE_BODIES();
  ChairDesign wide = defaultDesign(ChairKind::Stool);
  wide.seatWidth_m = 0.75f;
  wide.seatDepth_m = 0.40f;
  ChairDesign narrow = wide;
  narrow.seatWidth_m = 0.30f;
  const Body& man = body(kMeanMan);
  const FitResult w = fit(chairOf(wide), man), n = fit(chairOf(narrow), man);
  std::printf("thigh spread: 0.75 m seat %.1f deg, 0.30 m seat %.1f deg\n", w.angles.thighSpread, n.angles.thighSpread);
  EXPECT_NEAR(w.angles.thighSpread, 30.0f, 3.0f);
  EXPECT_LT(n.angles.thighSpread, w.angles.thighSpread - 5.0f);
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
  std::printf("armrests %.3f above SRP: elbow p5 woman %.1f (area %.4f), p95 man %.1f (area %.4f)\n",
              *chair.seats[0].parameters.armrestHeight_m, small.angles.lElbow, small.contacts.forearmsArmrest, big.angles.lElbow,
              big.contacts.forearmsArmrest);
  EXPECT_TRUE(small.forearmsOnArmrests);
  EXPECT_TRUE(big.forearmsOnArmrests);
  EXPECT_GT(small.contacts.forearmsArmrest, 0.0f);
  EXPECT_GT(big.contacts.forearmsArmrest, 0.0f);
  // The elbow angle follows the person: the 5th-percentile woman's elbow rest height is below these
  // armrests, so her forearm rises to them (more flexion); the 95th-percentile man's is above, so his
  // slopes down onto them (less flexion).
  const float smallElbowRest = body(kP5Woman).avatar.anthropometry.sittingElbowHeight_m;
  const float bigElbowRest = body(kP95Man).avatar.anthropometry.sittingElbowHeight_m;
  std::printf("elbow rest height p5 woman %.3f, p95 man %.3f; elbow angle difference %.1f deg\n", smallElbowRest, bigElbowRest,
              small.angles.lElbow - big.angles.lElbow);
  ASSERT_LT(smallElbowRest, *chair.seats[0].parameters.armrestHeight_m);
  ASSERT_GT(bigElbowRest, *chair.seats[0].parameters.armrestHeight_m);
  EXPECT_GT(small.angles.lElbow, big.angles.lElbow + 5.0f);
  EXPECT_GT(small.angles.rElbow, big.angles.rElbow + 5.0f);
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

// Every chair of ../shared/corpus/chairs with the mean man: buttocks on the seat, penetration under 2 cm.
// The two game-scale seats (kenney_loungeSofa, kaykit/armchair: 0.9 m deep) are deeper than the man's
// thigh and shank: his legs lie along them, heels past the front edge.
TEST(SittingPose, CorpusChairsWithTheMeanMan) {
  REQUIRE_BODIES();
  const std::string dir = corpusDir() + "/chairs/";
  std::vector<uint8_t> probe;
  if (!readFileBytes(dir + "office_chair.glb", &probe)) GTEST_SKIP() << dir << " is absent (../shared/corpus): no corpus chairs to fit";
  const char* files[] = {"deck_chair.glb", "dining_chair_01.glb", "folding_chair_01.glb", "kenney_chair.glb", "kenney_chairDesk.glb",
                         "kenney_desk_chairArms.glb", "kenney_loungeSofa.glb", "kenney_stoolBar.glb", "lounge_chair_01.glb",
                         "office_chair.glb", "park_bench.glb", "pub_stool.glb", "wooden_chair_01.glb", "kaykit/armchair.gltf",
                         "kaykit/chair_A.gltf"};
  std::set<std::string> failing;
  const Body& man = body(kMeanMan);
  std::printf("%-26s %8s %8s %7s %6s %6s %s\n", "chair", "butt_m2", "thigh_m2", "pen_mm", "recl", "knee", "support");
  for (const char* f : files) {
    std::vector<uint8_t> bytes;
    ASSERT_TRUE(readFileBytes(dir + f, &bytes)) << f;
    ChairAnalysis chair;
    ASSERT_TRUE(analyseChair(bytes.data(), bytes.size(), externalsBeside(dir + f, bytes), ChairAnalysisOptions{}, &chair).ok()) << f;
    const FitResult r = fit(chair, man);
    const bool ok = r.contacts.buttocksSeat > 0 && r.maxPenetration_m < 0.02f;
    if (!ok) failing.insert(f);
    std::printf("%-26s %8.4f %8.4f %7.1f %6.1f %6.1f %s%s%s%s\n", f, r.contacts.buttocksSeat, r.contacts.thighsSeat, r.maxPenetration_m * 1000,
                r.angles.trunkRecline, r.angles.lKnee, r.feetOnFloor ? "feet " : "", r.backOnBackrest ? "back " : "",
                r.forearmsOnArmrests ? "arms " : "", ok ? "" : " << FAILS");
  }
  EXPECT_EQ(failing, std::set<std::string>{});
}

// Fig 13: in a deep seat a person with short thighs does not reach the backrest and sits upright; a
// longer-thighed person reclines onto it. Swept over the buttock-popliteal length (the mean man's body
// with BPL overridden) on a 0.56 m deep armchair: the reach follows the thigh length one way only. The
// sitter slides back until the calves, feet on the floor, meet the seat's front edge, then leans back
// until the trunk-thigh angle opens to Keegan's 135 degrees. So the flip depends on the gap between
// the buttocks and the backrest (depth - BPL + the calves' depth behind the knee), and the ratio it
// gives is printed beside the paper's "about 0.75" (its chair III, depth not given).
TEST(SittingPose, DeepSeatBackrestReachFollowsThighLength) {
  REQUIRE_BODIES();
  ChairDesign deep = defaultDesign(ChairKind::Armchair);
  deep.seatDepth_m = 0.56f;
  const ChairAnalysis chair = chairOf(deep);
  const float depth = chair.seats[0].parameters.seatDepth_m;
  bool reached = false;
  float flip = 0;
  std::vector<std::pair<float, FitResult>> rows;
  for (float bpl : {0.34f, 0.37f, 0.40f, 0.44f, 0.48f, 0.52f}) {
    const Body& b = body(kMeanMan, bpl);
    const float measured = b.avatar.anthropometry.buttockPoplitealLength_m;
    const FitResult r = fit(chair, b);
    std::printf("seat depth %.3f, BPL %.3f (%.2f x depth): back %d, recline %.1f, knee %.1f, penetration %.1f mm\n", depth, measured,
                measured / depth, r.backOnBackrest, r.angles.trunkRecline, r.angles.lKnee, r.maxPenetration_m * 1000);
    EXPECT_LT(r.maxPenetration_m, 0.01f);
    if (reached) EXPECT_TRUE(r.backOnBackrest) << "BPL " << measured << " lost the backrest a shorter thigh reached";
    if (r.backOnBackrest && !reached) flip = measured / depth;
    reached |= r.backOnBackrest;
    rows.emplace_back(measured, r);
  }
  std::printf("the back reaches the backrest from BPL = %.2f x seat depth (paper: about 0.75)\n", flip);
  EXPECT_FALSE(rows.front().second.backOnBackrest);
  EXPECT_LT(std::fabs(rows.front().second.angles.trunkRecline), 6.0f);
  EXPECT_TRUE(rows.back().second.backOnBackrest);
  EXPECT_GT(rows.back().second.angles.trunkRecline, 20.0f);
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
      const bool ok = meetsCatalogueAcceptance(ps);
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
