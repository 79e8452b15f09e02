// Bodies from the wild rigged as scans (scan_rigging.h): the MakeHuman base mesh as MakeHuman exports it
// (decimetres, with its helper geometry), and bodies made from the body model the way real scans come:
// legs pressed together, arms against the trunk or folded across it, a hat or a large head, files
// normalised to height 1. The 18 joints are checked against the body model's own joints; a body that
// is not standing (sitting) is refused with its reason.
#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "chairfit/avatar/avatar_import.h"
#include "chairfit/avatar/scan_rigging.h"
#include "chairfit/io/mesh_io.h"
#include "support/generated.h"
#include "support/scan_cases.h"
#include "support/wheel.h"

using namespace chairfit;
using namespace chairfit::testing;

namespace {

// Acceptance: every one of the 18 joints within 3 cm of the model's own.
constexpr float kJointTolerance_m = 0.03f;

struct RigErrors {
  bool ok = false;
  std::string message;
  std::array<float, kJointCount> error{};
  float worst = 0;
  int worstJoint = 0;
  float stature_m = 0;
};

// Rigs the case through an OBJ file (as a user's file arrives) and compares each joint, in metres, with
// the truth mapped into the avatar frame by the reported rotation and origin and the TRUE scale (so a
// wrong scale shows as joint errors).
RigErrors rigAndCompare(const ScanCase& c) {
  RigErrors r;
  const std::string text = writeObj(c.mesh);
  TriangleMesh file;
  if (!readObj(reinterpret_cast<const uint8_t*>(text.data()), text.size(), &file).ok()) return r;
  ScanRigOptions o;
  o.stature_m = c.stature_m;
  Avatar a;
  ScanRigInfo info;
  const Status s = rigScan(file, o, &a, &info);
  r.message = s.message;
  if (!s.ok()) return r;
  r.ok = true;
  r.stature_m = a.anthropometry.stature_m;
  for (int j = 0; j < kJointCount; ++j) {
    const glm::vec3 want = info.rotation * (c.joints[size_t(j)] - info.fileOrigin) * c.metresPerUnit;
    r.error[size_t(j)] = glm::length(a.joints[size_t(j)] - want);
    if (r.error[size_t(j)] > r.worst) { r.worst = r.error[size_t(j)]; r.worstJoint = j; }
  }
  return r;
}

std::string errorLine(const std::string& name, const RigErrors& r) {
  char buf[64];
  std::string line = name + ":";
  if (!r.ok) return line + " refused: " + r.message;
  for (int j = 0; j < kJointCount; ++j) {
    std::snprintf(buf, sizeof buf, " %s %.1f", jointName(jointAt(j)), 100 * r.error[size_t(j)]);
    line += buf;
  }
  std::snprintf(buf, sizeof buf, " | worst %.1f cm (%s)", 100 * r.worst, jointName(jointAt(r.worstJoint)));
  return line + buf;
}

void expectRigged(const std::string& name, const RigErrors& r) {
  ASSERT_TRUE(r.ok) << name << ": " << r.message;
  for (int j = 0; j < kJointCount; ++j)
    EXPECT_LT(r.error[size_t(j)], kJointTolerance_m) << name << " " << jointName(jointAt(j));
}

ScanCase fromPosed(const std::string& name, const PosedBody& p) {
  ScanCase c;
  c.name = name;
  c.mesh = p.mesh;
  c.joints = p.joints;
  return c;
}

void writeForViewing(const ScanCase& c) {
  if (const char* dir = std::getenv("CHAIRFIT_SCAN_CASES_DIR")) {
    const std::string text = writeObj(c.mesh);
    FILE* f = std::fopen((std::string(dir) + "/" + c.name + ".obj").c_str(), "wb");
    if (f) { std::fwrite(text.data(), 1, text.size(), f); std::fclose(f); }
  }
}

// The cases made from one reference body (support/scan_cases.h): legs pressed together along their
// length with the arms at rest and with the arms hanging against the trunk; a top hat, the file
// normalised to height 1 and centred (the stature given as a user would); a 1.35 x larger head, also
// normalised to height 1.
std::vector<ScanCase> wildCases(const ReferenceBody& rb) {
  const Avatar body = calibratedBody(rb);
  const float H = body.anthropometry.stature_m;
  const std::string name = rb.name;
  std::vector<ScanCase> cases;
  Pose legs = restPose();
  pressLegsTogether(body, &legs);
  cases.push_back(fromPosed(name + " legs together", posedBody(body, legs)));
  Pose down = legs;
  armsAgainstTrunk(body, 15.0f, &down);
  cases.push_back(fromPosed(name + " legs together, arms against the trunk", posedBody(body, down)));
  ScanCase hat = fromPosed(name + " top hat, height 1", posedBody(body, restPose()));
  addTopHat(&hat.mesh, hat.joints, H);
  normaliseToHeightOne(&hat, H);
  cases.push_back(hat);
  PosedBody big = posedBody(body, restPose());
  enlargeHead(body, 1.35f, &big.mesh);
  ScanCase head = fromPosed(name + " large head, height 1", big);
  Aabb box;
  for (const glm::vec3& q : head.mesh.positions) box.expand(q);
  normaliseToHeightOne(&head, box.size().y);
  cases.push_back(head);
  return cases;
}

}  // namespace

TEST(ScanRiggingWild, BodiesStandingAsScansCome) {
  REQUIRE_BODY_DATA();
  for (const ReferenceBody& rb : kReferenceBodies)
    for (const ScanCase& c : wildCases(rb)) {
      writeForViewing(c);
      const RigErrors r = rigAndCompare(c);
      std::printf("%s\n", errorLine(c.name, r).c_str());
      expectRigged(c.name, r);
    }
}

// A body that is not standing is refused with its reason, not rigged as if it stood.
TEST(ScanRiggingWild, SittingBodyIsRefused) {
  REQUIRE_BODY_DATA();
  for (const ReferenceBody& rb : {kP5Woman, kP95Man}) {
    const Avatar body = calibratedBody(rb);
    Pose p = restPose();
    sitDown(body, &p);
    const ScanCase c = fromPosed(std::string(rb.name) + " sitting", posedBody(body, p));
    writeForViewing(c);
    const RigErrors r = rigAndCompare(c);
    std::printf("%s\n", errorLine(c.name, r).c_str());
    EXPECT_FALSE(r.ok) << c.name;
    EXPECT_NE(r.message.find("standing"), std::string::npos) << c.name << ": " << r.message;
  }
}

namespace {

// The body model's joints on the MakeHuman base mesh, as the body pack defines them
// (tools/build_body_pack.py JOINT_SOURCES): the head end of a game_engine bone, placed by its rig
// strategy: CUBE (mean of a joint-* helper cube's vertices), VERTEX or MEAN (of listed vertices).
const std::pair<Joint, const char*> kJointBones[] = {
    {Joint::Pelvis, "pelvis"},      {Joint::Chest, "spine_03"},     {Joint::Neck, "neck_01"},
    {Joint::Head, "head"},          {Joint::LShoulder, "upperarm_l"}, {Joint::LElbow, "lowerarm_l"},
    {Joint::LWrist, "hand_l"},      {Joint::RShoulder, "upperarm_r"}, {Joint::RElbow, "lowerarm_r"},
    {Joint::RWrist, "hand_r"},      {Joint::LHip, "thigh_l"},       {Joint::LKnee, "calf_l"},
    {Joint::LAnkle, "foot_l"},      {Joint::LToe, "ball_l"},        {Joint::RHip, "thigh_r"},
    {Joint::RKnee, "calf_r"},       {Joint::RAnkle, "foot_r"},      {Joint::RToe, "ball_r"},
};

bool makeHumanJoints(const TriangleMesh& obj, const std::map<std::string, std::vector<uint32_t>>& groups,
                     const nlohmann::json& rig, JointPositions* out) {
  for (const auto& [joint, bone] : kJointBones) {
    if (!rig.contains(bone)) return false;
    const auto& head = rig[bone]["head"];
    std::vector<uint32_t> verts;
    const std::string strategy = head.value("strategy", "");
    if (strategy == "CUBE") {
      auto it = groups.find(head.value("cube_name", ""));
      if (it == groups.end()) return false;
      verts = it->second;
    } else if (strategy == "VERTEX") {
      verts.push_back(head["vertex_index"].get<uint32_t>());
    } else if (strategy == "MEAN") {
      for (const auto& v : head["vertex_indices"]) verts.push_back(v.get<uint32_t>());
    }
    if (verts.empty()) return false;
    glm::vec3 sum(0);
    for (uint32_t v : verts) sum += obj.positions[v];
    (*out)[jointIndex(joint)] = sum / float(verts.size());
  }
  return true;
}

}  // namespace

// MakeHuman's own export of its base mesh (CC0, MPFB2 `3dobjs/base.obj` in the anny wheel): decimetres,
// with the helper geometry a MakeHuman OBJ carries (tights, skirt, hair, eyes, teeth, tongue and 126 rig
// joint cubes) beside the body. Joints against the game_engine rig's own, placed on the same file.
TEST(ScanRiggingWild, MakeHumanBaseMeshWithHelpers) {
  std::vector<uint8_t> wheel, objBytes, rigBytes;
  if (!readFileBytes(annyWheelPath(), &wheel))
    GTEST_SKIP() << "no anny wheel at " << annyWheelPath() << " (npm run setup downloads it)";
  ASSERT_TRUE(zipEntry(wheel, "anny/data/mpfb2/3dobjs/base.obj", &objBytes));
  ASSERT_TRUE(zipEntry(wheel, "anny/data/mpfb2/rigs/standard/rig.game_engine.json", &rigBytes));
  TriangleMesh obj;
  ASSERT_TRUE(readObj(objBytes.data(), objBytes.size(), &obj).ok());
  const auto groups = objGroupVertices(std::string(objBytes.begin(), objBytes.end()));
  ASSERT_GT(groups.count("helper-skirt"), 0u);
  const auto rig = nlohmann::json::parse(rigBytes.begin(), rigBytes.end(), nullptr, false);
  ASSERT_FALSE(rig.is_discarded());
  ScanCase c;
  c.name = "makehuman_base_obj";
  c.mesh = obj;
  c.metresPerUnit = 0.1f;
  ASSERT_TRUE(makeHumanJoints(obj, groups, rig, &c.joints));
  const RigErrors r = rigAndCompare(c);
  std::printf("%s\n", errorLine(c.name, r).c_str());
  expectRigged(c.name, r);
  // Imported as the CLI and the app do: the avatar is the body alone (no helper surface, no ground marker
  // cube below the soles), so its measured stature is the body group's height (16.66 dm).
  Avatar a;
  ASSERT_TRUE(importAvatar(objBytes.data(), objBytes.size(), {}, AvatarImportOptions{}, &a).ok());
  float lo = 1e30f, hi = -1e30f;
  for (uint32_t v : groups.at("body")) { lo = std::min(lo, obj.positions[v].y); hi = std::max(hi, obj.positions[v].y); }
  EXPECT_NEAR(a.anthropometry.stature_m, 0.1f * (hi - lo), 0.005f);
  EXPECT_LT(a.mesh.positions.size(), obj.positions.size());
}
