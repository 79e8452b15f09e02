// Parametric bodies (body_model.h) from the body pack (body_pack.h): the pack parser's validation, the
// stature and mass solve on ANSUR II percentile bodies, anatomical joint order, skin weights, body-part
// labels and a closed mesh. Reads public/data/body-pack.bin (written by npm run setup).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <limits>
#include <map>
#include <set>
#include <tuple>

#include "chairfit/body/body_model.h"
#include "chairfit/body/body_pack.h"
#include "support/files.h"
#include "support/generated.h"

using namespace chairfit;

namespace {

std::string packPath() { return std::string(CHAIRFIT_DATA_DIR) + "/body-pack.bin"; }

const std::vector<uint8_t>& packBytes() {
  static const std::vector<uint8_t> bytes = [] {
    std::vector<uint8_t> b;
    chairfit::testing::readFileBytes(packPath(), &b);
    return b;
  }();
  return bytes;
}

// The parsed pack, or null (the test then fails with a hint).
const BodyPack* pack() {
  static BodyPack p;
  static const bool ok = parseBodyPack(packBytes().data(), packBytes().size(), &p).ok();
  return ok ? &p : nullptr;
}

#define REQUIRE_PACK()                                                                                  \
  const BodyPack* pk = pack();                                                                          \
  ASSERT_NE(pk, nullptr) << "cannot read " << packPath() << " (npm run setup builds it)";

uint32_t crc32(const uint8_t* d, size_t n) {
  uint32_t c = 0xFFFFFFFFu;
  for (size_t i = 0; i < n; ++i) {
    c ^= d[i];
    for (int k = 0; k < 8; ++k) c = (c & 1) ? 0xEDB88320u ^ (c >> 1) : c >> 1;
  }
  return c ^ 0xFFFFFFFFu;
}

// Rewrites the header checksum so that a structural corruption gets past the CRC check.
void fixCrc(std::vector<uint8_t>* b) {
  const uint32_t c = crc32(b->data() + 64, b->size() - 64);
  std::memcpy(b->data() + 48, &c, 4);
}

// Offset of a section's payload, from the section table.
size_t sectionOffset(const std::vector<uint8_t>& b, const char* tag) {
  uint32_t count;
  std::memcpy(&count, b.data() + 56, 4);
  for (uint32_t i = 0; i < count; ++i) {
    const uint8_t* e = b.data() + 64 + i * 12;
    if (std::memcmp(e, tag, 4) == 0) {
      uint32_t off;
      std::memcpy(&off, e + 4, 4);
      return off;
    }
  }
  return 0;
}

Status parse(const std::vector<uint8_t>& b) {
  BodyPack p;
  return parseBodyPack(b.data(), b.size(), &p);
}

using chairfit::testing::kReferenceBodies;
using chairfit::testing::paramsOf;
using chairfit::testing::ReferenceBody;

float statureOf(const TriangleMesh& m) { return boundsOf(m.positions).size().y; }

}  // namespace

TEST(BodyPack, ParsesAndHasWhatTheModelNeeds) {
  REQUIRE_PACK();
  EXPECT_EQ(pk->formatVersion, kBodyPackFormatVersion);
  EXPECT_EQ(pk->meshVertexCount, 13380u);
  EXPECT_EQ(pk->indices.size(), 3u * 26756u);
  EXPECT_GT(pk->rigVertexCount, 0u);
  EXPECT_EQ(pk->skin.joints.size(), pk->meshVertexCount);
  EXPECT_EQ(pk->parts.size(), pk->meshVertexCount);
  EXPECT_NE(pk->info.find("CC0"), std::string::npos);
  for (const char* m : {"legs/lowerlegs-height", "legs/upperlegs-height", "hip/hip-scale-horiz"}) {
    const int i = pk->findModifier(m);
    ASSERT_GE(i, 0) << m;
    EXPECT_GE(pk->modifiers[i].decr, 0) << m;
    EXPECT_GE(pk->modifiers[i].incr, 0) << m;
  }
  EXPECT_EQ(pk->ageAnchors.size(), 2u);
  std::printf("body pack: %zu bytes, %zu half vertices, %zu targets, %zu macro combinations, %zu modifiers\n",
              packBytes().size(), pk->halfCount(), pk->targets.size(), pk->macro.size(), pk->modifiers.size());
}

TEST(BodyPack, RejectsCorruption) {
  ASSERT_FALSE(packBytes().empty()) << "cannot read " << packPath();
  const std::vector<uint8_t>& good = packBytes();
  ASSERT_TRUE(parse(good).ok());

  BodyPack p;
  EXPECT_EQ(parseBodyPack(nullptr, 0, &p).code, StatusCode::InvalidInput);
  EXPECT_EQ(parseBodyPack(good.data(), 10, &p).code, StatusCode::InvalidInput);

  auto expectBad = [](const std::vector<uint8_t>& b, const char* what, const char* word) {
    const Status s = parse(b);
    EXPECT_EQ(s.code, StatusCode::InvalidInput) << what;
    EXPECT_NE(s.message.find(word), std::string::npos) << what << ": " << s.message;
    EXPECT_EQ(s.message.rfind("body pack: ", 0), 0u) << s.message;
  };
  std::vector<uint8_t> b = good;
  b[0] = 'X';
  expectBad(b, "magic", "magic");
  b = good;
  b[8] = 99;
  expectBad(b, "version", "version");
  for (size_t cut : {size_t(64), size_t(100), good.size() / 2, good.size() - 1}) {
    b.assign(good.begin(), good.begin() + cut);
    expectBad(b, "truncated", "truncated");
  }
  b = good;
  b[good.size() / 3] ^= 0x40;
  expectBad(b, "flipped byte", "checksum");

  // Structural damage behind a valid checksum.
  const size_t tris = sectionOffset(good, "TRIS");
  ASSERT_GT(tris, 0u);
  b = good;
  b[tris] ^= 0x01;  // triangle count no longer matches the section size
  fixCrc(&b);
  expectBad(b, "triangle count", "TRIS");
  b = good;
  b[tris + 4] = 0xFF;  // first index far out of range
  b[tris + 5] = 0xFF;
  fixCrc(&b);
  expectBad(b, "triangle index", "index");
  const size_t part = sectionOffset(good, "PART");
  b = good;
  b[part + 7] = 200;
  fixCrc(&b);
  expectBad(b, "part label", "label");
  b = good;
  for (size_t e = 64; e < 64 + 12 * 16 && e + 4 <= b.size(); e += 12)  // rename TRIS: a required section
    if (std::memcmp(b.data() + e, "TRIS", 4) == 0) std::memcpy(b.data() + e, "XXXX", 4);
  fixCrc(&b);
  expectBad(b, "missing section", "missing");
}

TEST(BodyModel, SolvesStatureAndMassForAnsurBodies) {
  REQUIRE_PACK();
  for (const ReferenceBody& person : kReferenceBodies) {
    SCOPED_TRACE(person.name);
    Avatar a;
    const Status st = buildParametricBody(*pk, paramsOf(person), &a);
    ASSERT_TRUE(st.ok()) << st.message;
    const float stature = statureOf(a.mesh);
    const float mass = meshVolume(a.mesh) * kBodyDensity_kg_m3;
    EXPECT_NEAR(stature, person.stature_m, 0.005f);
    EXPECT_NEAR(mass, person.mass_kg, 0.01f * person.mass_kg);
    EXPECT_NEAR(a.anthropometry.stature_m, stature, 1e-5f);
    EXPECT_EQ(a.anthropometry.mass_kg, person.mass_kg);
    EXPECT_TRUE(a.massGiven);
    EXPECT_EQ(a.source, AvatarSource::Parametric);
    EXPECT_EQ(a.anthropometry.sittingHeight_m, 0.0f);
    BodySliders s = initialBodySliders(paramsOf(person));
    BodySolveReport rep;
    ASSERT_TRUE(solveBodySliders(*pk, paramsOf(person), &s, {}, &rep).ok());
    std::printf("%-10s stature %.4f m (asked %.4f), mass %.2f kg (asked %.1f), muscle %.3f weight %.3f height %.3f, "
                "%d iterations\n",
                person.name, stature, person.stature_m, mass, person.mass_kg, s.muscle, s.weight, s.height,
                rep.iterations);
  }
}

TEST(BodyModel, SolverAgreesWithBlend) {
  REQUIRE_PACK();
  const BodyParams p = paramsOf(kReferenceBodies[1]);
  BodySliders s = initialBodySliders(p);
  s.modifiers = {{"legs/lowerlegs-height", -0.4f}, {"hip/hip-scale-horiz", -0.5f}};
  BodySolveReport rep;
  ASSERT_TRUE(solveBodySliders(*pk, p, &s, {}, &rep).ok());
  TriangleMesh m;
  ASSERT_TRUE(blendBody(*pk, s, &m, nullptr).ok());
  EXPECT_NEAR(statureOf(m), rep.stature_m, 1e-4f);
  EXPECT_NEAR(meshVolume(m) * kBodyDensity_kg_m3, rep.mass_kg, 0.01f);
  EXPECT_NEAR(rep.stature_m, p.stature_m, 0.0005f);
  EXPECT_NEAR(rep.mass_kg, p.mass_kg, 0.002f * p.mass_kg);
}

TEST(BodyModel, JointsInAnatomicalOrder) {
  REQUIRE_PACK();
  for (const ReferenceBody& person : kReferenceBodies) {
    SCOPED_TRACE(person.name);
    Avatar a;
    ASSERT_TRUE(buildParametricBody(*pk, paramsOf(person), &a).ok());
    const auto& j = a.joints;
    auto J = [&](Joint x) { return j[jointIndex(x)]; };
    EXPECT_GT(J(Joint::Head).y, J(Joint::Neck).y);
    EXPECT_GT(J(Joint::Neck).y, J(Joint::Chest).y);
    EXPECT_GT(J(Joint::Chest).y, J(Joint::Pelvis).y);
    EXPECT_LT(J(Joint::Head).y, person.stature_m);
    for (auto [hip, knee, ankle, toe] : {std::tuple{Joint::LHip, Joint::LKnee, Joint::LAnkle, Joint::LToe},
                                         std::tuple{Joint::RHip, Joint::RKnee, Joint::RAnkle, Joint::RToe}}) {
      EXPECT_GT(J(hip).y, J(knee).y);
      EXPECT_GT(J(knee).y, J(ankle).y);
      EXPECT_GT(J(ankle).y, 0.0f);
      EXPECT_GT(J(toe).z, J(ankle).z);  // the feet point forward (+Z)
      EXPECT_LT(J(hip).y, J(Joint::Pelvis).y + 0.05f);
    }
    for (auto [sh, el, wr] : {std::tuple{Joint::LShoulder, Joint::LElbow, Joint::LWrist},
                              std::tuple{Joint::RShoulder, Joint::RElbow, Joint::RWrist}}) {
      EXPECT_GT(J(sh).y, J(el).y);
      EXPECT_GT(J(el).y, J(wr).y);
      EXPECT_LT(J(sh).y, J(Joint::Neck).y);
      EXPECT_GT(J(sh).y, J(Joint::Chest).y);
    }
    for (int i = 0; i < kJointCount; ++i) {
      const int side = jointSide(jointAt(i));
      if (side < 0) {
        EXPECT_GT(j[i].x, 0.02f) << jointName(jointAt(i));  // left at +X
      } else if (side > 0) {
        EXPECT_LT(j[i].x, -0.02f) << jointName(jointAt(i));
      } else {
        EXPECT_NEAR(j[i].x, 0.0f, 1e-4f) << jointName(jointAt(i));
      }
    }
    // The hip joints sit a plausible distance apart and the legs are about half the stature.
    const float hipWidth = J(Joint::LHip).x - J(Joint::RHip).x;
    EXPECT_GT(hipWidth, 0.12f);
    EXPECT_LT(hipWidth, 0.25f);
    EXPECT_NEAR(J(Joint::LHip).y / person.stature_m, 0.5f, 0.06f);
  }
}

TEST(BodyModel, SkinWeightsAndPartLabels) {
  REQUIRE_PACK();
  Avatar a;
  ASSERT_TRUE(buildParametricBody(*pk, paramsOf(kReferenceBodies[2]), &a).ok());
  ASSERT_EQ(a.skin.joints.size(), a.mesh.vertexCount());
  ASSERT_EQ(a.skin.weights.size(), a.mesh.vertexCount());
  ASSERT_EQ(a.vertexParts.size(), a.mesh.vertexCount());
  for (size_t v = 0; v < a.mesh.vertexCount(); ++v) {
    float sum = 0;
    for (int k = 0; k < 4; ++k) {
      EXPECT_GE(a.skin.weights[v][k], 0.0f);
      EXPECT_LT(a.skin.joints[v][k], kJointCount);
      sum += a.skin.weights[v][k];
    }
    ASSERT_NEAR(sum, 1.0f, 1e-5f) << "vertex " << v;
  }
  std::map<BodyPart, int> count;
  for (BodyPart p : a.vertexParts) {
    ASSERT_LT(static_cast<int>(p), kBodyPartCount);
    ++count[p];
  }
  for (int i = 0; i < kBodyPartCount; ++i)
    EXPECT_GT(count[static_cast<BodyPart>(i)], 20) << bodyPartName(static_cast<BodyPart>(i));

  // Geometry of the labels: mean position of each part.
  std::map<BodyPart, glm::vec3> centre;
  for (size_t v = 0; v < a.mesh.vertexCount(); ++v) centre[a.vertexParts[v]] += a.mesh.positions[v];
  for (auto& [p, c] : centre) c /= float(count[p]);
  auto C = [&](BodyPart p) { return centre[p]; };
  EXPECT_GT(C(BodyPart::Head).y, C(BodyPart::Neck).y);
  EXPECT_GT(C(BodyPart::Neck).y, C(BodyPart::Chest).y);
  EXPECT_GT(C(BodyPart::Chest).y, C(BodyPart::Waist).y);
  EXPECT_GT(C(BodyPart::Waist).y, C(BodyPart::Thighs).y);
  EXPECT_GT(C(BodyPart::Thighs).y, C(BodyPart::Legs).y);
  EXPECT_GT(C(BodyPart::Legs).y, C(BodyPart::Feet).y);
  EXPECT_GT(C(BodyPart::Chest).z, C(BodyPart::Back).z);
  const glm::vec3 pelvis = a.joints[jointIndex(Joint::Pelvis)];
  EXPECT_LT(C(BodyPart::Buttocks).z, pelvis.z);                // behind
  EXPECT_LT(C(BodyPart::Buttocks).y, pelvis.y + 0.02f);        // low on the trunk
  EXPECT_GT(C(BodyPart::Buttocks).y, a.joints[jointIndex(Joint::LKnee)].y);
  // Every labelled vertex is near its joints: hands near the wrists, feet below the ankles.
  for (size_t v = 0; v < a.mesh.vertexCount(); ++v) {
    const glm::vec3 p = a.mesh.positions[v];
    if (a.vertexParts[v] == BodyPart::Feet) {
      ASSERT_LT(p.y, a.joints[jointIndex(Joint::LKnee)].y) << v;
    } else if (a.vertexParts[v] == BodyPart::Head) {
      ASSERT_GT(p.y, a.joints[jointIndex(Joint::LShoulder)].y) << v;
    }
  }
}

TEST(BodyModel, MeshIsClosedAndOutward) {
  REQUIRE_PACK();
  Avatar a;
  ASSERT_TRUE(buildParametricBody(*pk, paramsOf(kReferenceBodies[0]), &a).ok());
  const TriangleMesh& m = a.mesh;
  std::map<std::pair<uint32_t, uint32_t>, int> directed;
  for (size_t t = 0; t < m.triangleCount(); ++t)
    for (int k = 0; k < 3; ++k) ++directed[{m.indices[t * 3 + k], m.indices[t * 3 + (k + 1) % 3]}];
  size_t bad = 0;
  for (const auto& [e, n] : directed)
    if (n != 1 || directed.count({e.second, e.first}) != 1) ++bad;
  EXPECT_EQ(bad, 0u) << "edges not shared by exactly two oppositely wound triangles";
  for (const auto& p : m.positions) ASSERT_TRUE(std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z));
  const Aabb box = boundsOf(m.positions);
  EXPECT_NEAR(box.min.y, 0.0f, 1e-6f);                    // soles on the floor
  EXPECT_NEAR(box.min.x, -box.max.x, 1e-4f);              // symmetric about x = 0
  EXPECT_GT(meshVolume(m), 0.0f);                         // wound outward
  // A plausible body: the arm span of the A pose is wider than the hips, the depth (toes to buttocks
  // and hands) under half a metre.
  EXPECT_GT(box.size().x, 0.6f);
  EXPECT_LT(box.size().z, 0.5f);
}

TEST(BodyModel, ModifiersMoveTheirDimensionAndTheSolveKeepsStature) {
  REQUIRE_PACK();
  const BodyParams p = paramsOf(kReferenceBodies[2]);
  Avatar plain, shortShank;
  ASSERT_TRUE(buildParametricBody(*pk, p, &plain).ok());
  BodyBuildOptions o;
  o.modifiers = {{"legs/lowerlegs-height", -1.0f}};
  ASSERT_TRUE(buildParametricBody(*pk, p, &shortShank, o).ok());
  EXPECT_NEAR(statureOf(shortShank.mesh), p.stature_m, 0.005f);
  const float k0 = plain.joints[jointIndex(Joint::LKnee)].y, k1 = shortShank.joints[jointIndex(Joint::LKnee)].y;
  EXPECT_LT(k1, k0 - 0.02f) << "a shorter shank lowers the knee even with the stature held";
  EXPECT_NEAR(meshVolume(shortShank.mesh) * kBodyDensity_kg_m3, p.mass_kg, 0.01f * p.mass_kg);

  TriangleMesh m;
  BodySliders s;
  s.modifiers = {{"no/such-modifier", 1.0f}};
  EXPECT_EQ(blendBody(*pk, s, &m, nullptr).code, StatusCode::InvalidInput);
  s.modifiers = {{"legs/lowerlegs-height", std::numeric_limits<float>::quiet_NaN()}};
  EXPECT_EQ(blendBody(*pk, s, &m, nullptr).code, StatusCode::InvalidInput);
}

TEST(BodyModel, ValidatesParams) {
  REQUIRE_PACK();
  const float nan = std::numeric_limits<float>::quiet_NaN();
  struct Case { const char* what; BodyParams p; const char* word; };
  auto make = [](float s, float m, float age = 30) {
    BodyParams p;
    p.stature_m = s;
    p.mass_kg = m;
    p.age_years = age;
    return p;
  };
  std::vector<Case> cases = {
      {"nan stature", make(nan, 70), "stature"}, {"nan mass", make(1.7f, nan), "mass"},
      {"nan age", make(1.7f, 70, nan), "age"},   {"short", make(0.9f, 30), "stature"},
      {"tall", make(2.4f, 100), "stature"},      {"light", make(1.0f, 20), "mass"},
      {"heavy", make(2.2f, 260), "mass"},        {"thin", make(2.0f, 45), "BMI"},
      {"obese", make(1.5f, 170), "BMI"},         {"child", make(1.4f, 35, 10), "age"},
  };
  BodyParams ov = make(1.7f, 70);
  ov.poplitealHeight_m = -0.4f;
  cases.push_back({"negative override", ov, "popliteal"});
  ov.poplitealHeight_m = nan;
  cases.push_back({"nan override", ov, "popliteal"});
  for (const auto& c : cases) {
    Avatar a;
    a.warnings.push_back("untouched");
    const Status st = buildParametricBody(*pk, c.p, &a);
    EXPECT_EQ(st.code, StatusCode::InvalidInput) << c.what;
    EXPECT_NE(st.message.find(c.word), std::string::npos) << c.what << ": " << st.message;
    EXPECT_EQ(a.warnings.size(), 1u) << "the avatar is left unchanged on failure";
  }
}

TEST(BodyModel, ReachesTheCornersOfTheValidRange) {
  REQUIRE_PACK();
  struct C { Sex sex; float s, m, age; };
  const C corners[] = {
      {Sex::Female, 1.0f, 25.0f, 30},   {Sex::Male, 1.0f, 60.0f, 30},    {Sex::Female, 1.5f, 27.0f, 20},
      {Sex::Male, 1.9f, 250.0f, 50},    {Sex::Female, 2.3f, 63.5f, 30},  {Sex::Male, 2.3f, 250.0f, 16},
      {Sex::Female, 1.6f, 179.0f, 110}, {Sex::Male, 1.75f, 36.8f, 80},
  };
  for (const C& c : corners) {
    BodyParams p;
    p.sex = c.sex;
    p.stature_m = c.s;
    p.mass_kg = c.m;
    p.age_years = c.age;
    SCOPED_TRACE(std::string(sexName(c.sex)) + " " + std::to_string(c.s) + " m " + std::to_string(c.m) + " kg");
    Avatar a;
    const Status st = buildParametricBody(*pk, p, &a);
    ASSERT_TRUE(st.ok()) << st.message;
    EXPECT_NEAR(statureOf(a.mesh), c.s, 0.005f);
    EXPECT_NEAR(meshVolume(a.mesh) * kBodyDensity_kg_m3, c.m, 0.01f * c.m);
  }
}

TEST(BodyModel, AgeSliderFromYears) {
  EXPECT_FLOAT_EQ(ageSliderFromYears(0), 0.0f);
  EXPECT_FLOAT_EQ(ageSliderFromYears(16), 0.67f);
  EXPECT_FLOAT_EQ(ageSliderFromYears(18), 0.77f);
  EXPECT_NEAR(ageSliderFromYears(30), 0.77f + 12.0f / 46.0f * 0.06f, 1e-6f);
  EXPECT_FLOAT_EQ(ageSliderFromYears(110), 1.0f);
  EXPECT_FLOAT_EQ(ageSliderFromYears(150), 1.0f);
  EXPECT_FLOAT_EQ(defaultMuscleForBmi(21), 0.5f);
  EXPECT_FLOAT_EQ(defaultMuscleForBmi(40), 0.0f);
}
