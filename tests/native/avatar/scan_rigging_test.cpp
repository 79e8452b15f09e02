// Rigging raw body scans (scan_rigging.h), on the procedural mannequin with known joints
// (support/mannequin.h): all three poses, two statures, other units, height 1, Z up, turned, and bad inputs;
// and the body model's bare mesh rigged as a scan (joints and seated measurements against its own).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <string>

#include "chairfit/body/anthropometry.h"
#include "chairfit/avatar/avatar_import.h"
#include "chairfit/body/body_calibration.h"
#include "chairfit/body/body_pack.h"
#include "chairfit/io/gltf_loader.h"
#include "chairfit/io/mesh_io.h"
#include "chairfit/avatar/scan_rigging.h"
#include "support/files.h"
#include "support/generated.h"
#include "support/mannequin.h"

using namespace chairfit;
using chairfit::testing::buildMannequin;
using chairfit::testing::Mannequin;
using chairfit::testing::MannequinOptions;
using chairfit::testing::MannequinPose;

namespace {

const char* poseName(MannequinPose p) { return p == MannequinPose::T ? "T" : p == MannequinPose::A ? "A" : "down"; }

Mannequin mannequin(float H, MannequinPose pose, int segments = 24, float bendDeg = 0) {
  MannequinOptions mo;
  mo.stature_m = H;
  mo.pose = pose;
  mo.segments = segments;
  mo.elbowBendDeg = bendDeg;
  return buildMannequin(mo);
}

// Rigs `file` (the mannequin `m` mapped into a file frame, with its joints `fileJoints` mapped the same
// way) and checks every joint within 3 cm of the truth (mapped into the avatar frame with the transform
// rigScan reports), the stature, labels and weights. Returns the per-joint errors as a line.
std::string checkRig(const Mannequin& m, const TriangleMesh& file, const JointPositions& fileJoints,
                     const ScanRigOptions& o, const std::string& what, ScanRigInfo* infoOut = nullptr) {
  Avatar a;
  ScanRigInfo info;
  Status s = rigScan(file, o, &a, &info);
  EXPECT_TRUE(s.ok()) << what << ": " << s.message;
  if (!s.ok()) return what + ": " + s.message;
  if (infoOut) *infoOut = info;
  const float H = boundsOf(m.mesh.positions).size().y;
  EXPECT_NEAR(a.anthropometry.stature_m, H, 0.002f) << what;
  EXPECT_EQ(a.source, AvatarSource::Scan);
  std::string line = what + " (cm):";
  for (int j = 0; j < kJointCount; ++j) {
    const glm::vec3 t = info.rotation * (fileJoints[size_t(j)] - info.fileOrigin) * info.scale;
    const float e = glm::length(a.joints[size_t(j)] - t);
    char buf[64];
    std::snprintf(buf, sizeof(buf), " %s %.1f", jointName(jointAt(j)), 100 * e);
    line += buf;
    EXPECT_LT(e, 0.03f) << what << " " << jointName(jointAt(j)) << " at (" << a.joints[size_t(j)].x << ", "
                        << a.joints[size_t(j)].y << ", " << a.joints[size_t(j)].z << ") want (" << t.x << ", " << t.y
                        << ", " << t.z << ")";
  }
  // The avatar frame: Y up, feet on y = 0, facing +Z (the toes ahead of the ankles), left at +X.
  const Aabb box = boundsOf(a.mesh.positions);
  EXPECT_NEAR(box.min.y, 0.0f, 1e-4f) << what;
  EXPECT_GT(a.joints[jointIndex(Joint::LToe)].z, a.joints[jointIndex(Joint::LAnkle)].z + 0.05f) << what;
  EXPECT_GT(a.joints[jointIndex(Joint::LShoulder)].x, a.joints[jointIndex(Joint::RShoulder)].x) << what;
  // Labels: every part present; weights: 4 slots, valid joints, sum 1.
  EXPECT_EQ(a.vertexParts.size(), a.mesh.positions.size());
  EXPECT_EQ(a.skin.weights.size(), a.mesh.positions.size());
  int counts[kBodyPartCount] = {};
  for (BodyPart p : a.vertexParts) ++counts[int(p)];
  for (int p = 0; p < kBodyPartCount; ++p) EXPECT_GT(counts[p], 0) << what << " no " << bodyPartName(BodyPart(p));
  for (size_t v = 0; v < a.skin.weights.size(); ++v) {
    float sum = 0;
    for (int k = 0; k < 4; ++k) {
      EXPECT_LT(a.skin.joints[v][size_t(k)], kJointCount);
      EXPECT_GE(a.skin.weights[v][size_t(k)], 0.0f);
      sum += a.skin.weights[v][size_t(k)];
    }
    EXPECT_NEAR(sum, 1.0f, 1e-5f) << what << " vertex " << v;
    if (std::fabs(sum - 1.0f) > 1e-5f) break;
  }
  return line;
}

std::string checkRig(const Mannequin& m, const ScanRigOptions& o, const std::string& what) {
  return checkRig(m, m.mesh, m.joints, o, what);
}

// The mannequin mapped by p -> R p * scale + offset (mesh and joints).
Mannequin mapped(Mannequin m, const glm::mat3& R, float scale, glm::vec3 offset = glm::vec3(0)) {
  for (glm::vec3& p : m.mesh.positions) p = R * p * scale + offset;
  for (glm::vec3& j : m.joints) j = R * j * scale + offset;
  return m;
}

glm::mat3 rotationY(float deg) {
  const float c = std::cos(deg * 3.14159265f / 180), s = std::sin(deg * 3.14159265f / 180);
  return glm::mat3(glm::vec3(c, 0, -s), glm::vec3(0, 1, 0), glm::vec3(s, 0, c));  // columns
}

// Y up, facing +Z  ->  Z up, facing -Y (Blender's convention): (x, y, z) -> (x, -z, y).
const glm::mat3 kToZUp(glm::vec3(1, 0, 0), glm::vec3(0, 0, 1), glm::vec3(0, -1, 0));  // columns

Status rig(const TriangleMesh& mesh, ScanRigOptions o = {}) {
  Avatar a;
  return rigScan(mesh, o, &a);
}

}  // namespace

TEST(ScanRigging, MannequinJointsAllPosesAndStatures) {
  for (float H : {1.55f, 1.90f})
    for (MannequinPose pose : {MannequinPose::T, MannequinPose::A, MannequinPose::ArmsDown}) {
      const std::string line =
          checkRig(mannequin(H, pose), {}, std::string(poseName(pose)) + " " + std::to_string(H).substr(0, 4) + " m");
      std::printf("%s\n", line.c_str());
    }
}

TEST(ScanRigging, BentElbows) {
  // Forearms bent 45 degrees forward, as in MakeHuman's rest pose.
  std::printf("%s\n", checkRig(mannequin(1.75f, MannequinPose::A, 24, 45), {}, "A bent 1.75 m").c_str());
  std::printf("%s\n", checkRig(mannequin(1.75f, MannequinPose::ArmsDown, 24, 30), {}, "down bent 1.75 m").c_str());
}

TEST(ScanRigging, UnitsAreDetected) {
  const Mannequin m = mannequin(1.72f, MannequinPose::A);
  struct Case { float scale; ScanUnit unit; };
  for (const Case& c : {Case{100, ScanUnit::Centimetre}, Case{1000, ScanUnit::Millimetre}, Case{10, ScanUnit::Decimetre},
                        Case{1 / 0.0254f, ScanUnit::Inch}, Case{1, ScanUnit::Metre}}) {
    const Mannequin f = mapped(m, glm::mat3(1), c.scale, glm::vec3(3, -7, 250) * c.scale);
    ScanRigInfo info;
    const std::string line = checkRig(m, f.mesh, f.joints, {}, std::string("A 1.72 in ") + scanUnitName(c.unit), &info);
    EXPECT_EQ(info.unit, c.unit);
    std::printf("%s\n", line.c_str());
  }
}

TEST(ScanRigging, HeightOneNeedsTheStature) {
  const Mannequin m = mannequin(1.64f, MannequinPose::T);
  const Mannequin f = mapped(m, glm::mat3(1), 1 / 1.64f);
  Status s = rig(f.mesh);
  EXPECT_EQ(s.code, StatusCode::InvalidInput);
  EXPECT_EQ(s.message, "the scan is normalised to height 1: give your stature");
  ScanRigOptions o;
  o.stature_m = 1.64f;
  ScanRigInfo info;
  std::printf("%s\n", checkRig(m, f.mesh, f.joints, o, "T height 1 + stature 1.64", &info).c_str());
  EXPECT_TRUE(info.normalisedHeight);
}

TEST(ScanRigging, ZUpAndTurnedScans) {
  for (MannequinPose pose : {MannequinPose::T, MannequinPose::A, MannequinPose::ArmsDown}) {
    const Mannequin m = mannequin(1.80f, pose);
    ScanRigInfo info;
    const Mannequin z = mapped(m, kToZUp, 1000, glm::vec3(50, 20, 0));  // a Z-up scan in mm
    std::printf("%s\n", checkRig(m, z.mesh, z.joints, {}, std::string(poseName(pose)) + " Z up mm", &info).c_str());
    EXPECT_EQ(info.upAxis, 'z');
    EXPECT_EQ(info.upSign, 1);
    for (float deg : {90.f, 180.f, -90.f, 30.f}) {
      const Mannequin t = mapped(m, rotationY(deg), 1);
      std::printf("%s\n", checkRig(m, t.mesh, t.joints, {}, std::string(poseName(pose)) + " turned " +
                                   std::to_string(int(deg)), &info).c_str());
    }
  }
}

TEST(ScanRigging, PoseIsReported) {
  ScanRigInfo info;
  Avatar a;
  ASSERT_TRUE(rigScan(mannequin(1.7f, MannequinPose::T).mesh, {}, &a, &info).ok());
  EXPECT_EQ(info.pose, ScanPose::T);
  ASSERT_TRUE(rigScan(mannequin(1.7f, MannequinPose::A).mesh, {}, &a, &info).ok());
  EXPECT_EQ(info.pose, ScanPose::A);
  ASSERT_TRUE(rigScan(mannequin(1.7f, MannequinPose::ArmsDown).mesh, {}, &a, &info).ok());
  EXPECT_EQ(info.pose, ScanPose::ArmsDown);
}

TEST(ScanRigging, LabelsFollowTheBody) {
  const Mannequin m = mannequin(1.75f, MannequinPose::A);
  Avatar a;
  ASSERT_TRUE(rigScan(m.mesh, {}, &a).ok());
  const JointPositions& J = a.joints;
  for (size_t v = 0; v < a.mesh.positions.size(); ++v) {
    const glm::vec3 p = a.mesh.positions[v];
    const BodyPart part = a.vertexParts[v];
    if (p.y > J[jointIndex(Joint::Head)].y + 0.03f) EXPECT_EQ(part, BodyPart::Head) << p.y;
    if (p.y < 0.02f) EXPECT_EQ(part, BodyPart::Feet) << p.y;
    if (part == BodyPart::Buttocks) {
      // Behind the hip joints or the spine (the pelvis joint), as the body model labels them ...
      EXPECT_LT(p.z, std::max(J[jointIndex(Joint::LHip)].z, J[jointIndex(Joint::Pelvis)].z) + 1e-4f);
      // ... and below the top of the buttocks, 0.042 H above the hip joints (the body model's definition,
      // tools/build_body_pack.py: its lowest lumbar joint; H = 1.75 m here), within a centimetre.
      EXPECT_LT(p.y, J[jointIndex(Joint::LHip)].y + 0.042f * 1.75f + 0.01f);
    }
    if (part == BodyPart::Hands) EXPECT_LT(p.y, J[jointIndex(Joint::LWrist)].y + 0.03f);
    // The dominant influence of a hand vertex is the wrist (the bone that starts at the wrist).
    if (part == BodyPart::Hands && p.y < J[jointIndex(Joint::LWrist)].y - 0.08f) {
      const int j = a.skin.joints[v][0];
      EXPECT_TRUE(j == jointIndex(Joint::LWrist) || j == jointIndex(Joint::RWrist)) << jointName(jointAt(j));
    }
  }
}

TEST(ScanRigging, WeightsBlendAcrossTheKnee) {
  const Mannequin m = mannequin(1.75f, MannequinPose::A);
  Avatar a;
  ASSERT_TRUE(rigScan(m.mesh, {}, &a).ok());
  const glm::vec3 K = a.joints[jointIndex(Joint::LKnee)];
  const glm::vec3 A = a.joints[jointIndex(Joint::LAnkle)];
  int blended = 0, rigidShank = 0;
  for (size_t v = 0; v < a.mesh.positions.size(); ++v) {
    const glm::vec3 p = a.mesh.positions[v];
    if (p.x < 0.05f) continue;
    const auto& w = a.skin.weights[v];
    const auto& j = a.skin.joints[v];
    if (std::fabs(p.y - K.y) < 0.01f) {
      // At the knee both the thigh (l_hip) and the shank (l_knee) move the skin.
      const bool both = (j[0] == jointIndex(Joint::LHip) && j[1] == jointIndex(Joint::LKnee)) ||
                        (j[0] == jointIndex(Joint::LKnee) && j[1] == jointIndex(Joint::LHip));
      if (both && w[1] > 0.2f) ++blended;
    }
    // The calf (the mannequin's widest shank ring, 0.35 of the way down) moves with the shank alone.
    const float calfY = K.y - 0.35f * (K.y - A.y);
    if (std::fabs(p.y - calfY) < 0.01f && j[0] == jointIndex(Joint::LKnee) && w[0] > 0.999f) ++rigidShank;
  }
  EXPECT_GT(blended, 10);
  EXPECT_GT(rigidShank, 10);
}

TEST(ScanRigging, ObjRoundTripRigsTheSame) {
  const Mannequin m = mannequin(1.68f, MannequinPose::ArmsDown);
  const std::string text = writeObj(m.mesh);
  TriangleMesh back;
  ASSERT_TRUE(readObj(reinterpret_cast<const uint8_t*>(text.data()), text.size(), &back).ok());
  checkRig(m, back, m.joints, {}, "down via OBJ");
}

TEST(ScanRigging, BadInputs) {
  {
    TriangleMesh empty;
    empty.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
    Status s = rig(empty);
    EXPECT_EQ(s.code, StatusCode::InvalidInput);
    EXPECT_NE(s.message.find("no triangles"), std::string::npos) << s.message;
  }
  {
    Mannequin m = mannequin(1.7f, MannequinPose::A);
    m.mesh.positions[5].y = std::nanf("");
    EXPECT_NE(rig(m.mesh).message.find("NaN"), std::string::npos);
  }
  {
    // A box (as big as a person) is not a person.
    TriangleMesh box;
    chairfit::testing::detail::addEllipsoid(&box, glm::vec3(0, 0.9f, 0),
                                            glm::mat3(glm::vec3(0.3f, 0, 0), glm::vec3(0, 0.9f, 0), glm::vec3(0, 0, 0.2f)), 24);
    Status s = rig(box);
    EXPECT_EQ(s.code, StatusCode::InvalidInput);
    EXPECT_NE(s.message.find("does not look like a standing person"), std::string::npos) << s.message;
  }
  {
    // Two people side by side.
    Mannequin a = mannequin(1.8f, MannequinPose::A), b = mapped(mannequin(1.6f, MannequinPose::ArmsDown), glm::mat3(1), 1,
                                                                glm::vec3(1.2f, 0, 0.1f));
    a.mesh.append(b.mesh);
    Status s = rig(a.mesh);
    EXPECT_EQ(s.code, StatusCode::InvalidInput);
    EXPECT_NE(s.message.find("two people in one file"), std::string::npos) << s.message;
  }
  {
    // Two people holding hands (one connected mesh).
    Mannequin a = mannequin(1.75f, MannequinPose::T);
    const Mannequin b = mapped(mannequin(1.75f, MannequinPose::T), glm::mat3(1), 1, glm::vec3(1.62f, 0, 0));
    a.mesh.append(b.mesh);
    Status s = rig(a.mesh);
    EXPECT_EQ(s.code, StatusCode::InvalidInput);
    EXPECT_NE(s.message.find("two people in one file"), std::string::npos) << s.message;
  }
  {
    // Lying down: the long axis along X.
    const glm::mat3 lie(glm::vec3(0, -1, 0), glm::vec3(1, 0, 0), glm::vec3(0, 0, 1));  // columns: y -> x
    for (MannequinPose pose : {MannequinPose::ArmsDown, MannequinPose::A}) {
      const Mannequin m = mapped(mannequin(1.75f, pose), lie, 1, glm::vec3(0, 0.15f, 0));
      Status s = rig(m.mesh);
      EXPECT_EQ(s.code, StatusCode::InvalidInput);
      EXPECT_NE(s.message.find("the person is lying down"), std::string::npos) << s.message;
    }
  }
  {
    // Units that give no plausible stature (a 5 cm figurine in metres).
    const Mannequin m = mapped(mannequin(1.75f, MannequinPose::A), glm::mat3(1), 0.05f / 1.75f);
    Status s = rig(m.mesh);
    EXPECT_EQ(s.code, StatusCode::InvalidInput);
    EXPECT_NE(s.message.find("cannot tell the units"), std::string::npos) << s.message;
    ScanRigOptions o;
    o.stature_m = 1.75f;
    EXPECT_TRUE(rig(m.mesh, o).ok());
  }
  {
    // Out-of-range options.
    ScanRigOptions o;
    o.stature_m = 7;
    EXPECT_EQ(rig(mannequin(1.7f, MannequinPose::A).mesh, o).code, StatusCode::InvalidInput);
  }
}

TEST(ScanRigging, OpenScanStillRigs) {
  // Scans often miss the soles and the top of the head: drop those triangles (the mesh has holes).
  const Mannequin m = mannequin(1.70f, MannequinPose::A);
  Mannequin open = m;
  open.mesh.indices.clear();
  for (size_t t = 0; t < m.mesh.triangleCount(); ++t) {
    float lo = 1e9f, hi = -1e9f;
    for (int c = 0; c < 3; ++c) { lo = std::min(lo, m.mesh.vertex(t, c).y); hi = std::max(hi, m.mesh.vertex(t, c).y); }
    if (hi < 0.01f || lo > 1.69f) continue;
    for (int c = 0; c < 3; ++c) open.mesh.indices.push_back(m.mesh.indices[t * 3 + size_t(c)]);
  }
  ASSERT_LT(open.mesh.triangleCount(), m.mesh.triangleCount());
  Avatar a;
  ScanRigInfo info;
  Status s = rigScan(open.mesh, {}, &a, &info);
  ASSERT_TRUE(s.ok()) << s.message;
  for (int j = 0; j < kJointCount; ++j) {
    const glm::vec3 t = info.rotation * (m.joints[size_t(j)] - info.fileOrigin) * info.scale;
    EXPECT_LT(glm::length(a.joints[size_t(j)] - t), 0.03f) << jointName(jointAt(j));
  }
}

TEST(ScanRigging, DebrisAndStrayVerticesAreIgnored) {
  // A scanning artefact (a small blob above and to the side) and an unused vertex far away.
  const Mannequin m = mannequin(1.76f, MannequinPose::ArmsDown);
  Mannequin dirty = m;
  chairfit::testing::detail::addSphere(&dirty.mesh, glm::vec3(0.9f, 2.4f, -0.5f), 0.05f, 16);
  dirty.mesh.positions.push_back(glm::vec3(500, -300, 80));
  Avatar a;
  ScanRigInfo info;
  Status s = rigScan(dirty.mesh, {}, &a, &info);
  ASSERT_TRUE(s.ok()) << s.message;
  EXPECT_NEAR(a.anthropometry.stature_m, 1.76f, 0.005f);
  for (int j = 0; j < kJointCount; ++j) {
    const glm::vec3 t = info.rotation * (m.joints[size_t(j)] - info.fileOrigin) * info.scale;
    EXPECT_LT(glm::length(a.joints[size_t(j)] - t), 0.03f) << jointName(jointAt(j));
  }
}

TEST(ScanRigging, CorpusChairsAreNotPeople) {
  for (const char* name : {"dining_chair_01.glb", "kenney_chair.glb", "office_chair.glb", "park_bench.glb"}) {
    std::vector<uint8_t> bytes;
    const std::string path = chairfit::testing::corpusDir() + "/chairs/" + name;
    if (!chairfit::testing::readFileBytes(path, &bytes)) { GTEST_SKIP() << "no corpus at " << path; }
    LoadedScene scene;
    ASSERT_TRUE(loadGltf(bytes.data(), bytes.size(), {}, {}, &scene).ok()) << name;
    Status s = rig(scene.mesh);
    EXPECT_EQ(s.code, StatusCode::InvalidInput) << name;
    EXPECT_EQ(s.message.find('\n'), std::string::npos);
    std::printf("%s: %s\n", name, s.message.c_str());
  }
}

// A 50k-triangle scan rigs (its timing: `npm run bench`, avatar-import-scan).
TEST(ScanRigging, Rigs50kTriangles) {
  const Mannequin m = mannequin(1.75f, MannequinPose::A, 34);
  Avatar a;
  ASSERT_TRUE(rigScan(m.mesh, {}, &a).ok());
  EXPECT_GT(m.mesh.triangleCount(), 45000u);
}

// ------------------------------------------------------------------ round trip of the parametric body
// Acceptance: "A generated body exported as an unskinned OBJ and re-imported as a scan: joints
// within 3 cm of the originals, anthropometry within 1.5 cm". The generated body (buildCalibratedBody)
// is written as a bare OBJ (positions and triangles: no skin, no labels, no joints), read back and rigged
// as a scan; its joints and measurements are compared with the body model's own (the MakeHuman rig's
// joint cubes, tools/build_body_pack.py, and the same anthropometry module).

namespace {


struct RoundTripBody {
  const char* name;
  Sex sex;
  float stature_m, mass_kg;
};

// ANSUR II (2012, the even-id rows of the public data, 990 women and 2040 men): the 5th-percentile
// woman (stature p5 152.5 cm, mass p5 50.8 kg), the mean woman (162.8 cm, 67.8 kg), the mean man
// (175.6 cm, 85.4 kg) and the 95th-percentile man (stature p95 186.7 cm, mass p95 109.6 kg), percentiles
// taken separately per variable from those files.
const RoundTripBody kRoundTripBodies[] = {
    {"p5 woman", Sex::Female, 1.525f, 50.8f},
    {"mean woman", Sex::Female, 1.628f, 67.8f},
    {"mean man", Sex::Male, 1.756f, 85.4f},
    {"p95 man", Sex::Male, 1.867f, 109.6f},
};

// The compared measurements (Fig 8 of the paper).
struct Dim { const char* name; float Anthropometry::*field; };
const Dim kRoundTripDims[] = {
    {"poplitealHeight", &Anthropometry::poplitealHeight_m},
    {"buttockPopliteal", &Anthropometry::buttockPoplitealLength_m},
    {"hipBreadthSitting", &Anthropometry::hipBreadthSitting_m},
    {"sittingHeight", &Anthropometry::sittingHeight_m},
    {"kneeHeight", &Anthropometry::kneeHeight_m},
    {"elbowRestHeight", &Anthropometry::sittingElbowHeight_m},
    {"shoulderBreadth", &Anthropometry::shoulderBreadth_m},
};
constexpr int kRoundTripDimCount = int(sizeof(kRoundTripDims) / sizeof(kRoundTripDims[0]));

// Acceptance (above).
constexpr float kRoundTripJointTolerance_m = 0.03f;
constexpr float kRoundTripAnthropometryTolerance_m = 0.015f;

enum class ScanFileKind { Metres, Centimetres, HeightOne };

struct RoundTripResult {
  bool ok = false;
  std::array<float, kJointCount> jointError{};
  std::array<float, kRoundTripDimCount> dimError{};  // scan - body, signed
};

// Writes the body's bare mesh as OBJ (in metres, centimetres, or scaled to height 1), imports it as a
// scan and compares.
RoundTripResult roundTrip(const Avatar& body, ScanFileKind kind) {
  RoundTripResult r;
  TriangleMesh bare;
  bare.positions = body.mesh.positions;
  bare.indices = body.mesh.indices;
  const float H = body.anthropometry.stature_m;
  const float fileScale = kind == ScanFileKind::Centimetres ? 100.0f : kind == ScanFileKind::HeightOne ? 1.0f / H : 1.0f;
  for (glm::vec3& p : bare.positions) p *= fileScale;
  const std::string text = writeObj(bare);
  TriangleMesh file;
  EXPECT_TRUE(readObj(reinterpret_cast<const uint8_t*>(text.data()), text.size(), &file).ok());
  ScanRigOptions o;
  if (kind == ScanFileKind::HeightOne) o.stature_m = H;  // the user's stature
  Avatar scan;
  ScanRigInfo info;
  const Status s = rigScan(file, o, &scan, &info);
  EXPECT_TRUE(s.ok()) << s.message;
  if (!s.ok()) return r;
  EXPECT_TRUE(measureAvatar(&scan).ok());
  // The same file through the avatar importer (what the CLI and the app do) measures the same.
  AvatarImportOptions io;
  io.stature_m = o.stature_m;
  Avatar imported;
  EXPECT_TRUE(importAvatar(reinterpret_cast<const uint8_t*>(text.data()), text.size(), {}, io, &imported).ok());
  EXPECT_EQ(imported.source, AvatarSource::Scan);
  EXPECT_NEAR(imported.anthropometry.poplitealHeight_m, scan.anthropometry.poplitealHeight_m, 1e-4f);
  EXPECT_NEAR(imported.anthropometry.shoulderBreadth_m, scan.anthropometry.shoulderBreadth_m, 1e-4f);
  for (int j = 0; j < kJointCount; ++j) {
    const glm::vec3 want = info.rotation * (body.joints[size_t(j)] * fileScale - info.fileOrigin) * info.scale;
    r.jointError[size_t(j)] = glm::length(scan.joints[size_t(j)] - want);
  }
  for (int d = 0; d < kRoundTripDimCount; ++d)
    r.dimError[size_t(d)] = scan.anthropometry.*kRoundTripDims[d].field - body.anthropometry.*kRoundTripDims[d].field;
  r.ok = true;
  return r;
}

}  // namespace

TEST(ScanRigging, ParametricBodyRoundTrip) {
  chairfit::testing::BodyData& fx = chairfit::testing::bodyData();
  ASSERT_TRUE(fx.ok) << "the body pack (npm run setup) and data/body-calibration.json are needed";
  std::string jointTable, dimTable;
  for (const RoundTripBody& rb : kRoundTripBodies) {
    BodyParams p;
    p.sex = rb.sex;
    p.stature_m = rb.stature_m;
    p.mass_kg = rb.mass_kg;
    Avatar body;
    ASSERT_TRUE(buildCalibratedBody(fx.pack, fx.cal, p, &body).ok()) << rb.name;
    for (ScanFileKind kind : {ScanFileKind::Metres, ScanFileKind::Centimetres, ScanFileKind::HeightOne}) {
      const char* kn = kind == ScanFileKind::Metres ? "m" : kind == ScanFileKind::Centimetres ? "cm" : "H=1";
      const RoundTripResult r = roundTrip(body, kind);
      ASSERT_TRUE(r.ok) << rb.name << " " << kn;
      std::string line;
      char buf[96];
      std::snprintf(buf, sizeof(buf), "%-11s %-5s", rb.name, kn);
      line = buf;
      float worst = 0;
      int worstJ = 0;
      for (int j = 0; j < kJointCount; ++j) {
        std::snprintf(buf, sizeof(buf), " %5.1f", 100 * r.jointError[size_t(j)]);
        line += buf;
        if (r.jointError[size_t(j)] > worst) { worst = r.jointError[size_t(j)]; worstJ = j; }
        EXPECT_LT(r.jointError[size_t(j)], kRoundTripJointTolerance_m) << rb.name << " " << kn << " " << jointName(jointAt(j));
      }
      std::snprintf(buf, sizeof(buf), " | %.1f %s\n", 100 * worst, jointName(jointAt(worstJ)));
      jointTable += line + buf;
      std::snprintf(buf, sizeof(buf), "%-11s %-5s", rb.name, kn);
      dimTable += buf;
      for (int d = 0; d < kRoundTripDimCount; ++d) {
        std::snprintf(buf, sizeof(buf), " %+8.1f", 1000 * r.dimError[size_t(d)]);
        dimTable += buf;
        EXPECT_LT(std::fabs(r.dimError[size_t(d)]), kRoundTripAnthropometryTolerance_m)
            << rb.name << " " << kn << " " << kRoundTripDims[d].name;
      }
      dimTable += "\n";
    }
  }
  std::printf("joint errors, cm\n%-11s %-5s", "body", "file");
  for (int j = 0; j < kJointCount; ++j) std::printf(" %5.5s", jointName(jointAt(j)));
  std::printf(" | worst\n%s", jointTable.c_str());
  std::printf("anthropometry, scan - generated body, mm\n%-11s %-5s", "body", "file");
  for (const Dim& d : kRoundTripDims) std::printf(" %8.8s", d.name);
  std::printf("\n%s", dimTable.c_str());
}
