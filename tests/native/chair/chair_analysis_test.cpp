// Chair understanding on generated chairs with known answers: every kind, labelled,
// with labels stripped and everything merged into one mesh, under a Z-up root rotation, and in
// centimetres under a node scale: every design parameter within 1 cm and 2 degrees of the design, and
// the right number of seats.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <optional>

#include "chairfit/chair/chair_analysis.h"
#include "chairfit/chair/chair_generator.h"
#include "chairfit/io/glb_writer.h"
#include "support/gltf_builder.h"

using namespace chairfit;

namespace {

struct Variant {
  const char* name;
  GlbWriteOptions options;
};

std::vector<Variant> variants() {
  GlbWriteOptions labelled;
  GlbWriteOptions merged;
  merged.labelled = false;
  GlbWriteOptions zUp = merged;
  zUp.zUpRoot = true;
  GlbWriteOptions cm = merged;
  cm.centimetres = true;
  GlbWriteOptions cmMatrix = cm;
  cmMatrix.zUpRoot = true;
  cmMatrix.useMatrix = true;
  return {{"labelled", labelled}, {"merged", merged}, {"zUpRoot", zUp}, {"centimetres", cm}, {"cmZupMatrix", cmMatrix}};
}

void expectOptionalNear(const std::optional<float>& got, bool has, float want, float tol, const char* what) {
  EXPECT_EQ(got.has_value(), has) << what;
  if (got && has) EXPECT_NEAR(*got, want, tol) << what;
}

void checkChair(const ChairDesign& design, const Variant& v) {
  GeneratedChair chair;
  ASSERT_TRUE(generateChair(design, &chair).ok());
  std::vector<uint8_t> glb;
  ASSERT_TRUE(writeChairGlb(chair, v.options, &glb).ok());
  ChairAnalysis a;
  const Status s = analyseChair(glb.data(), glb.size(), {}, ChairAnalysisOptions{}, &a);
  ASSERT_TRUE(s.ok()) << s.message;
  const ExpectedParameters e = expectedParameters(design);
  EXPECT_EQ(a.labelsFrom, v.options.labelled ? LabelSource::Extras : LabelSource::Auto);
  ASSERT_EQ(int(a.seats.size()), e.seatCount);
  EXPECT_GT(a.forward.z, 0.999f);
  for (size_t i = 0; i < a.seats.size(); ++i) {
    SCOPED_TRACE("seat " + std::to_string(i));
    const auto& p = a.seats[i].parameters;
    const bool endSeat = i == 0 || i + 1 == a.seats.size();
    EXPECT_NEAR(p.seatHeight_m, e.seatHeight_m, 0.01);
    EXPECT_NEAR(p.seatWidth_m, e.seatWidth_m, 0.01);
    EXPECT_NEAR(p.seatDepth_m, e.seatDepth_m, 0.01);
    EXPECT_NEAR(p.seatAngle_deg, e.seatAngle_deg, 2.0);
    expectOptionalNear(p.seatToBackAngle_deg, e.hasBack, e.seatToBackAngle_deg, 2.0f, "seat-to-back angle");
    expectOptionalNear(p.backrestTop_m, e.hasBack, e.backrestTop_m, 0.01f, "backrest top");
    expectOptionalNear(p.lumbarHeight_m, e.hasLumbar, e.lumbarHeight_m, 0.01f, "lumbar height");
    // Armrests: beside the end seats of multi-seat furniture (a middle sofa seat has none).
    const bool armHere = e.hasArms && (endSeat || e.seatCount == 1);
    if (design.armSides == 1 && e.seatCount == 1) EXPECT_TRUE(p.armrestHeight_m.has_value());
    else expectOptionalNear(p.armrestHeight_m, armHere, e.armrestHeight_m, 0.01f, "armrest height");
    // Each measured seat centre lies within 2 cm (laterally) of one designed seat centre.
    float nearest = 1e30f;
    for (const auto& c : e.seatCentres) nearest = std::min(nearest, std::fabs(a.seats[i].centre.x - c.x));
    EXPECT_LT(nearest, 0.02f);
  }
  size_t counted[7] = {0};
  for (Part p : a.triangleParts) counted[size_t(p)]++;
  EXPECT_GT(counted[size_t(Part::Seat)], 0u);
  EXPECT_EQ(counted[size_t(Part::Back)] > 0, e.hasBack);
  EXPECT_EQ(counted[size_t(Part::Arm)] > 0, e.hasArms);
}

}  // namespace

class GeneratedChairs : public ::testing::TestWithParam<ChairKind> {};

TEST_P(GeneratedChairs, ParametersWithin1cmAnd2Degrees) {
  const ChairDesign design = defaultDesign(GetParam());
  for (const auto& v : variants()) {
    SCOPED_TRACE(std::string(chairKindName(GetParam())) + " " + v.name);
    checkChair(design, v);
  }
}

INSTANTIATE_TEST_SUITE_P(AllKinds, GeneratedChairs, ::testing::ValuesIn(allChairKinds()),
                         [](const ::testing::TestParamInfo<ChairKind>& info) { return std::string(chairKindName(info.param)); });

// Designs away from the defaults: seeded random parameters within realistic ranges (seed in the name).
TEST(GeneratedChairsRandom, Seed2026) {
  uint32_t seed = 2026;
  auto uniform = [&](float lo, float hi) {
    seed = seed * 1664525u + 1013904223u;
    return lo + (hi - lo) * float(seed >> 8) / float(1u << 24);
  };
  const ChairKind kinds[] = {ChairKind::Office, ChairKind::Dining, ChairKind::Armchair, ChairKind::Lounge, ChairKind::Stool};
  GlbWriteOptions merged;
  merged.labelled = false;
  for (int i = 0; i < 15; ++i) {
    ChairDesign d = defaultDesign(kinds[i % 5]);
    d.seatHeight_m = uniform(0.38f, 0.52f) + (d.kind == ChairKind::Stool ? 0.15f : 0.0f);
    d.seatWidth_m = uniform(0.42f, 0.56f);
    d.seatDepth_m = uniform(0.38f, 0.52f);
    d.seatAngle_deg = uniform(-2.0f, 6.0f);
    if (d.backrestTop_m > 0) {
      d.seatToBackAngle_deg = uniform(95.0f, 115.0f);
      d.backrestTop_m = uniform(0.35f, 0.6f);
    }
    if (d.armrestHeight_m > 0) d.armrestHeight_m = uniform(0.17f, 0.26f);
    if (!validateChairDesign(d).ok()) continue;
    SCOPED_TRACE("random design " + std::to_string(i) + ": " + chairDesignToJson(d).dump());
    checkChair(d, {"labelled", GlbWriteOptions{}});
    checkChair(d, {"merged", merged});
  }
}

// ---- label sources and facing direction ----

namespace {

std::vector<uint8_t> generatedGlb(ChairKind kind, bool labelled) {
  GeneratedChair chair;
  EXPECT_TRUE(generateChair(defaultDesign(kind), &chair).ok());
  GlbWriteOptions o;
  o.labelled = labelled;
  std::vector<uint8_t> glb;
  EXPECT_TRUE(writeChairGlb(chair, o, &glb).ok());
  return glb;
}

ChairAnalysis analyse(const std::vector<uint8_t>& glb) {
  ChairAnalysis a;
  const Status s = analyseChair(glb.data(), glb.size(), {}, ChairAnalysisOptions{}, &a);
  EXPECT_TRUE(s.ok()) << s.message;
  return a;
}

// Wraps every scene root under one new root node with the given rotation about Y.
std::vector<uint8_t> rotatedAboutY(const std::vector<uint8_t>& glb, float degrees) {
  return chairfit::testing::editGlbJson(glb, [&](nlohmann::json& d) {
    const float h = degrees * 3.14159265f / 360.0f;
    const int root = int(d["nodes"].size());
    d["nodes"].push_back({{"name", "turntable"}, {"rotation", {0.0f, std::sin(h), 0.0f, std::cos(h)}}, {"children", d["scenes"][0]["nodes"]}});
    d["scenes"][0]["nodes"] = {root};
  });
}

}  // namespace

TEST(ChairLabels, NamesWhenThereAreNoExtras) {
  // The labelled writer names each node after its component ("seat_cushion", "back_panel", "leg_...");
  // without the extras, those names label the parts.
  const auto glb = chairfit::testing::editGlbJson(generatedGlb(ChairKind::Office, true), [](nlohmann::json& d) {
    for (auto& n : d["nodes"]) n.erase("extras");
    for (auto& m : d["meshes"]) m.erase("extras");
  });
  const ChairAnalysis a = analyse(glb);
  EXPECT_EQ(a.labelsFrom, LabelSource::Names);
  const ExpectedParameters e = expectedParameters(defaultDesign(ChairKind::Office));
  ASSERT_EQ(a.seats.size(), 1u);
  EXPECT_NEAR(a.seats[0].parameters.seatHeight_m, e.seatHeight_m, 0.01);
  EXPECT_NEAR(*a.seats[0].parameters.armrestHeight_m, e.armrestHeight_m, 0.01);
}

TEST(ChairLabels, OmiSeatGivesTheFrameAndSeat) {
  // An unlabelled stool (no back: facing is ambiguous) with an OMI_seat whose back->knee line points
  // along +X: the sitter faces +X, and the seat height is the knee point's.
  const auto glb = chairfit::testing::editGlbJson(generatedGlb(ChairKind::Stool, false), [](nlohmann::json& d) {
    d["nodes"][0]["extensions"] = {{"OMI_seat", {{"back", {-0.15, 0.65, 0.0}}, {"knee", {0.15, 0.65, 0.0}}, {"foot", {0.3, 0.0, 0.0}}}}};
    d["extensionsUsed"] = {"OMI_seat"};
  });
  const ChairAnalysis a = analyse(glb);
  EXPECT_EQ(a.labelsFrom, LabelSource::OmiSeat);
  EXPECT_GT(a.forward.x, 0.999f);
  EXPECT_NEAR(a.seats[0].parameters.seatHeight_m, 0.65f, 1e-4);
  EXPECT_NEAR(a.seats[0].parameters.seatDepth_m, 0.30f, 1e-4);
}

TEST(ChairFacing, FollowsTheBackWhenTheChairIsTurned) {
  for (float deg : {90.0f, 180.0f, -90.0f, 30.0f}) {
    SCOPED_TRACE(deg);
    const ChairAnalysis a = analyse(rotatedAboutY(generatedGlb(ChairKind::Dining, false), deg));
    const float r = deg * 3.14159265f / 180.0f;
    // glTF rotation about +Y by r takes +Z to (sin r, 0, cos r).
    EXPECT_NEAR(a.forward.x, std::sin(r), 0.02f);
    EXPECT_NEAR(a.forward.z, std::cos(r), 0.02f);
    const ExpectedParameters e = expectedParameters(defaultDesign(ChairKind::Dining));
    EXPECT_NEAR(a.seats[0].parameters.seatDepth_m, e.seatDepth_m, 0.01);
    EXPECT_NEAR(a.seats[0].parameters.seatWidth_m, e.seatWidth_m, 0.01);
  }
}

TEST(ChairFacing, PlusZWithoutABack) {
  const ChairAnalysis a = analyse(generatedGlb(ChairKind::Stool, false));
  EXPECT_GT(a.forward.z, 0.999f);
  EXPECT_FALSE(a.seats[0].parameters.backrestTop_m.has_value());
  EXPECT_FALSE(a.seats[0].parameters.seatToBackAngle_deg.has_value());
}

TEST(ChairWarnings, SuspectScaleWithAFactorButNoRescaling) {
  // The dining chair drawn 1.5x too big (a game asset): a warning with a factor near 1/1.5.
  const auto glb = chairfit::testing::editGlbJson(generatedGlb(ChairKind::Dining, false), [](nlohmann::json& d) {
    const int root = int(d["nodes"].size());
    d["nodes"].push_back({{"scale", {1.5, 1.5, 1.5}}, {"children", d["scenes"][0]["nodes"]}});
    d["scenes"][0]["nodes"] = {root};
  });
  const ChairAnalysis a = analyse(glb);
  ASSERT_FALSE(a.warnings.empty());
  EXPECT_EQ(a.warnings[0].code, "suspectScale");
  ASSERT_TRUE(a.warnings[0].suggestedFactor.has_value());
  EXPECT_NEAR(*a.warnings[0].suggestedFactor, 1 / 1.5, 0.05);
  EXPECT_NEAR(a.seats[0].parameters.seatHeight_m, 1.5f * 0.46f, 0.015f);  // measured as drawn
  const ChairAnalysis real = analyse(generatedGlb(ChairKind::Dining, false));
  EXPECT_TRUE(real.warnings.empty());
}

// ---- labelled seats ----

namespace {

// A three-seat sofa whose seat cushions are pressed together (no crease between them), written labelled.
std::vector<uint8_t> touchingCushionSofa(ChairKind kind) {
  ChairDesign d = defaultDesign(kind);
  d.cushionGap_m = 0;
  GeneratedChair chair;
  EXPECT_TRUE(generateChair(d, &chair).ok());
  std::vector<uint8_t> glb;
  EXPECT_TRUE(writeChairGlb(chair, GlbWriteOptions{}, &glb).ok());
  return glb;
}

// The same file with its extras removed and the seat cushions' nodes renamed seat_1, seat_2, ...
std::vector<uint8_t> seatsNamedByNumber(const std::vector<uint8_t>& glb) {
  return chairfit::testing::editGlbJson(glb, [](nlohmann::json& d) {
    int k = 0;
    for (auto& n : d["nodes"]) {
      n.erase("extras");
      if (n.value("name", "").rfind("seat_cushion", 0) == 0) n["name"] = "seat_" + std::to_string(++k);
    }
    for (auto& m : d["meshes"]) {
      m.erase("extras");
      m.erase("name");
    }
  });
}

void expectSeatsOfDesign(const ChairAnalysis& a, const ChairDesign& d) {
  const ExpectedParameters e = expectedParameters(d);
  ASSERT_EQ(int(a.seats.size()), e.seatCount);
  for (size_t i = 0; i < a.seats.size(); ++i) {
    SCOPED_TRACE("seat " + std::to_string(i));
    float nearest = 1e30f;
    for (const auto& c : e.seatCentres) nearest = std::min(nearest, std::fabs(a.seats[i].centre.x - c.x));
    EXPECT_LT(nearest, 0.02f);
    EXPECT_NEAR(a.seats[i].parameters.seatHeight_m, e.seatHeight_m, 0.01);
    EXPECT_NEAR(a.seats[i].parameters.seatDepth_m, e.seatDepth_m, 0.01);
    // Between the arms on a one-seat piece; otherwise each cushion's own width.
    if (e.seatCount > 1 && i > 0 && i + 1 < a.seats.size()) EXPECT_NEAR(a.seats[i].parameters.seatWidth_m, e.seatWidth_m, 0.01);
  }
}

}  // namespace

TEST(LabelledSeats, TouchingCushionsNamedSeat1To3AreThreeSeats) {
  ChairDesign d = defaultDesign(ChairKind::Sofa3);
  d.cushionGap_m = 0;
  const ChairAnalysis a = analyse(seatsNamedByNumber(touchingCushionSofa(ChairKind::Sofa3)));
  EXPECT_EQ(a.labelsFrom, LabelSource::Names);
  expectSeatsOfDesign(a, d);
}

TEST(LabelledSeats, TouchingCushionsLabelledInExtrasAreThreeSeats) {
  ChairDesign d = defaultDesign(ChairKind::Sofa3);
  d.cushionGap_m = 0;
  const ChairAnalysis a = analyse(touchingCushionSofa(ChairKind::Sofa3));
  EXPECT_EQ(a.labelsFrom, LabelSource::Extras);
  expectSeatsOfDesign(a, d);
}

TEST(LabelledSeats, TwoSeatSofaWithTouchingCushions) {
  ChairDesign d = defaultDesign(ChairKind::Sofa2);
  d.cushionGap_m = 0;
  expectSeatsOfDesign(analyse(seatsNamedByNumber(touchingCushionSofa(ChairKind::Sofa2))), d);
}

namespace {

// A closed box [lo, hi] (12 triangles, counter-clockwise seen from outside) appended to a builder.
int addBox(chairfit::testing::GltfBuilder& b, glm::vec3 lo, glm::vec3 hi, const std::string& name) {
  std::vector<glm::vec3> v;
  for (int i = 0; i < 8; ++i) v.push_back({i & 1 ? hi.x : lo.x, i & 2 ? hi.y : lo.y, i & 4 ? hi.z : lo.z});
  const std::vector<uint32_t> idx = {0, 2, 1, 1, 2, 3,  4, 5, 6, 5, 7, 6,  0, 1, 4, 1, 5, 4,
                                     2, 6, 3, 3, 6, 7,  0, 4, 2, 2, 4, 6,  1, 3, 5, 3, 7, 5};
  return b.addMesh(v, idx, name);
}

// A box sofa, sitter facing +Z:
//
//     +------+--------+--------+--------+------+   back: z -0.45..-0.27, top 0.85
//     | arm  | seat_1 | seat_2 | seat_3 | arm  |   cushions 0.50 x 0.55 m, tops 0.44, flat and
//     +------+--------+--------+--------+------+   pressed together (no crease between them)
//   x -0.95 -0.75    -0.25    0.25     0.75   0.95
//
// With the cushions' names the file says it has three seats; its 1.5 m of flat width alone would say two
// (one person per 0.55 m).
std::vector<uint8_t> boxSofa(bool named) {
  chairfit::testing::GltfBuilder b;
  addBox(b, {-0.95f, 0.0f, -0.45f}, {0.95f, 0.30f, 0.28f}, named ? "base" : "");
  for (int i = 0; i < 3; ++i)
    addBox(b, {-0.75f + 0.5f * i, 0.30f, -0.27f}, {-0.25f + 0.5f * i, 0.44f, 0.28f}, named ? "seat_" + std::to_string(i + 1) : "");
  addBox(b, {-0.95f, 0.30f, -0.45f}, {0.95f, 0.85f, -0.27f}, named ? "back" : "");
  addBox(b, {-0.95f, 0.30f, -0.27f}, {-0.75f, 0.62f, 0.28f}, named ? "arm_left" : "");
  addBox(b, {0.75f, 0.30f, -0.27f}, {0.95f, 0.62f, 0.28f}, named ? "arm_right" : "");
  return b.glb();
}

}  // namespace

TEST(LabelledSeats, FlatBoxCushionsThatTouchCountByTheirNames) {
  const ChairAnalysis named = analyse(boxSofa(true));
  EXPECT_EQ(named.labelsFrom, LabelSource::Names);
  ASSERT_EQ(named.seats.size(), 3u);
  for (size_t i = 0; i < 3; ++i) {
    SCOPED_TRACE("seat " + std::to_string(i));
    const auto& p = named.seats[i].parameters;
    // Ordered from the sitter's left (+X) to right.
    EXPECT_NEAR(named.seats[i].centre.x, 0.5f * (1.0f - float(i)), 0.01f);
    EXPECT_NEAR(p.seatHeight_m, 0.44f, 0.005f);
    EXPECT_NEAR(p.seatDepth_m, 0.55f, 0.01f);
    if (i == 1) EXPECT_NEAR(p.seatWidth_m, 0.50f, 0.01f);  // the end seats measure between an arm and a cushion
  }
  // The same geometry without names: one flat 1.5 m seat, split by the width one person needs.
  const ChairAnalysis unnamed = analyse(boxSofa(false));
  EXPECT_EQ(unnamed.labelsFrom, LabelSource::Auto);
  EXPECT_EQ(unnamed.seats.size(), 2u);
}

// ---- scale ----

namespace {

// The dining chair drawn `factor` times too big (as a game asset is): its roots under one scaled node.
std::vector<uint8_t> scaledDining(float factor) {
  return chairfit::testing::editGlbJson(generatedGlb(ChairKind::Dining, false), [&](nlohmann::json& d) {
    const int root = int(d["nodes"].size());
    d["nodes"].push_back({{"scale", {factor, factor, factor}}, {"children", d["scenes"][0]["nodes"]}});
    d["scenes"][0]["nodes"] = {root};
  });
}

Status analyseWith(const std::vector<uint8_t>& glb, const ScaleOptions& scale, ChairAnalysis* a) {
  ChairAnalysisOptions o;
  o.scale = scale;
  return analyseChair(glb.data(), glb.size(), {}, o, a);
}

bool hasSuspectScale(const ChairAnalysis& a) {
  return std::any_of(a.warnings.begin(), a.warnings.end(), [](const ChairWarning& w) { return w.code == "suspectScale"; });
}

// Every measured parameter of seat 0 within 1 cm / 2 degrees of the dining design.
void expectDiningDesign(const ChairAnalysis& a, float tol_m) {
  const ExpectedParameters e = expectedParameters(defaultDesign(ChairKind::Dining));
  ASSERT_EQ(a.seats.size(), 1u);
  const auto& p = a.seats[0].parameters;
  EXPECT_NEAR(p.seatHeight_m, e.seatHeight_m, tol_m);
  EXPECT_NEAR(p.seatWidth_m, e.seatWidth_m, tol_m);
  EXPECT_NEAR(p.seatDepth_m, e.seatDepth_m, tol_m);
  EXPECT_NEAR(p.seatAngle_deg, e.seatAngle_deg, 2.0);
  ASSERT_TRUE(p.backrestTop_m.has_value());
  EXPECT_NEAR(*p.backrestTop_m, e.backrestTop_m, tol_m);
}

}  // namespace

TEST(ChairScale, AStatedFactorScalesBeforeTheAnalysis) {
  ScaleOptions o;
  o.choice = ScaleChoice::Factor;
  o.factor = 1 / 1.5f;
  ChairAnalysis a;
  ASSERT_TRUE(analyseWith(scaledDining(1.5f), o, &a).ok());
  EXPECT_FALSE(hasSuspectScale(a));
  EXPECT_FLOAT_EQ(a.scale.factor, 1 / 1.5f);
  EXPECT_EQ(a.scale.from, ScaleChoice::Factor);
  EXPECT_NEAR(a.scale.seatHeightAsDrawn_m, 1.5f * 0.46f, 0.015f);
  expectDiningDesign(a, 0.01f);
}

TEST(ChairScale, ARealSeatHeightGivesTheFactor) {
  const ExpectedParameters e = expectedParameters(defaultDesign(ChairKind::Dining));
  ScaleOptions o;
  o.choice = ScaleChoice::RealSeatHeight;
  o.realSeatHeight_m = e.seatHeight_m;
  ChairAnalysis a;
  ASSERT_TRUE(analyseWith(scaledDining(1.5f), o, &a).ok());
  EXPECT_NEAR(a.scale.factor, 1 / 1.5f, 0.01f);
  EXPECT_EQ(a.scale.from, ScaleChoice::RealSeatHeight);
  EXPECT_FALSE(hasSuspectScale(a));
  expectDiningDesign(a, 0.01f);
}

TEST(ChairScale, AutoTakesTheSuggestedFactorAndIsOneForARealChair) {
  ChairAnalysis drawn;
  ASSERT_TRUE(analyseWith(scaledDining(1.5f), ScaleOptions{}, &drawn).ok());
  ASSERT_TRUE(hasSuspectScale(drawn));
  EXPECT_EQ(drawn.scale.from, ScaleChoice::AsDrawn);
  EXPECT_EQ(drawn.scale.factor, 1.0f);
  const float suggested = *drawn.warnings[0].suggestedFactor;
  ScaleOptions o;
  o.choice = ScaleChoice::Suggested;
  ChairAnalysis a;
  ASSERT_TRUE(analyseWith(scaledDining(1.5f), o, &a).ok());
  EXPECT_FLOAT_EQ(a.scale.factor, suggested);
  EXPECT_FALSE(hasSuspectScale(a));
  // The suggested factor is a guess from typical sizes (a 0.45 m seat), so 2.5 cm rather than 1 cm.
  expectDiningDesign(a, 0.025f);
  ChairAnalysis real;
  ASSERT_TRUE(analyseWith(generatedGlb(ChairKind::Dining, false), o, &real).ok());
  EXPECT_EQ(real.scale.factor, 1.0f);
  expectDiningDesign(real, 0.01f);
}

TEST(ChairScale, RefusedAsDrawnWhenAskedWithTheFactorInTheMessage) {
  ScaleOptions o;
  o.refuseSuspect = true;
  ChairAnalysis a;
  const Status s = analyseWith(scaledDining(1.5f), o, &a);
  EXPECT_EQ(s.code, StatusCode::SuspectScale);
  EXPECT_NE(s.message.find("suggested scale factor 0.6"), std::string::npos) << s.message;
  EXPECT_EQ(s.message.find('\n'), std::string::npos);
  ASSERT_TRUE(analyseWith(generatedGlb(ChairKind::Dining, false), o, &a).ok());  // a real chair is not refused
}

TEST(ChairScale, BadScaleOptionsAreRefusedByName) {
  ChairAnalysis a;
  const auto glb = generatedGlb(ChairKind::Dining, false);
  ScaleOptions f;
  f.choice = ScaleChoice::Factor;
  for (float bad : {0.0f, -1.0f, std::nanf(""), 1e6f}) {
    f.factor = bad;
    const Status s = analyseWith(glb, f, &a);
    EXPECT_EQ(s.code, StatusCode::InvalidInput);
    EXPECT_NE(s.message.find("scale factor"), std::string::npos);
  }
  ScaleOptions h;
  h.choice = ScaleChoice::RealSeatHeight;
  h.realSeatHeight_m = 4.6f;  // centimetres given as metres
  EXPECT_EQ(analyseWith(glb, h, &a).code, StatusCode::InvalidInput);
  ScaleOptions parsed;
  EXPECT_TRUE(scaleOptionsFromJson({{"scale", "auto"}}, &parsed).ok());
  EXPECT_EQ(parsed.choice, ScaleChoice::Suggested);
  EXPECT_TRUE(scaleOptionsFromJson({{"realSeatHeight_m", 0.45}, {"requireScale", true}}, &parsed).ok());
  EXPECT_EQ(parsed.choice, ScaleChoice::RealSeatHeight);
  EXPECT_TRUE(parsed.refuseSuspect);
  EXPECT_EQ(scaleOptionsFromJson({{"scale", "big"}}, &parsed).code, StatusCode::InvalidInput);
  EXPECT_EQ(scaleOptionsFromJson({{"scale", 0.5}, {"realSeatHeight_m", 0.45}}, &parsed).code, StatusCode::InvalidInput);
}

TEST(ChairScale, TheReportSaysWhichScaleWasApplied) {
  ScaleOptions o;
  o.choice = ScaleChoice::Factor;
  o.factor = 0.5f;
  ChairAnalysis a;
  ASSERT_TRUE(analyseWith(scaledDining(2.0f), o, &a).ok());
  const auto j = chairReportJson(a, "x.glb");
  EXPECT_EQ(j["scale"]["from"], "factor");
  EXPECT_NEAR(j["scale"]["factor"].get<double>(), 0.5, 1e-6);
  // Positions are the file's times the factor: the same size as the chair drawn at real scale.
  const auto real = chairReportJson(analyse(generatedGlb(ChairKind::Dining, false)), "y.glb");
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(j["size_m"][k].get<double>(), real["size_m"][k].get<double>(), 2e-4);
  EXPECT_NEAR(j["scale"]["seatHeightAsDrawn_m"].get<double>(), 2.0 * 0.46, 0.02);
}
