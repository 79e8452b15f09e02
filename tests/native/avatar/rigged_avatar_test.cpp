// Rigged glTF avatars (rigged_avatar.h): the two Khronos sample figures of the corpus, and synthetic
// skinned humanoids built here (boxes on a Mixamo-named skeleton) in the conventions real files use:
// centimetres under a 0.01 armature scale, 1:10 and raw-centimetre exports, a Z-up rotated root, VRM 0.x / 1.0
// humanoid maps, no names at all; and the refusals: no skin, lying down, two people, a skinned chair, broken data.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <functional>
#include <limits>

#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtc/type_ptr.hpp>
#include <nlohmann/json.hpp>

#include "chairfit/avatar/rig_mapping.h"
#include "chairfit/avatar/rigged_avatar.h"
#include "support/files.h"
#include "support/gltf_builder.h"

using namespace chairfit;
using chairfit::testing::GltfBuilder;

namespace {

constexpr float kPi = 3.14159265f;

// ---- a synthetic humanoid: metres, Y up, facing +Z, the person's left at +X, feet on y = 0, 1.75 m ----
//
//            HeadTop_End (1.75)
//            Head (1.58)
//            Neck (1.48)
//   Hand--ForeArm--Arm--Shoulder--Spine2 (1.30)--Shoulder--Arm--ForeArm--Hand     (shoulders at 1.42)
//                         Spine1 (1.18)  <- our chest joint
//                         Spine (1.08)
//                         Hips (0.98)
//                    UpLeg (0.93)   UpLeg
//                    Leg (0.50)     Leg
//                    Foot (0.08)    Foot
//                    ToeBase (0.02, z 0.13)
struct BoneDef {
  std::string name;
  int parent;
  glm::vec3 pos;
};

struct Humanoid {
  std::vector<BoneDef> bones;
  std::vector<glm::vec3> pos;
  std::vector<uint32_t> idx;
  std::vector<int> vertexBone;

  int find(const std::string& n) const {
    for (size_t i = 0; i < bones.size(); ++i)
      if (bones[i].name == n) return static_cast<int>(i);
    return -1;
  }
  int add(const std::string& name, const std::string& parent, glm::vec3 p) {
    bones.push_back({name, parent.empty() ? -1 : find(parent), p});
    return static_cast<int>(bones.size()) - 1;
  }
  void box(glm::vec3 lo, glm::vec3 hi, const std::string& bone) {
    chairfit::testing::addBox(lo, hi, &pos, &idx);
    vertexBone.resize(pos.size(), find(bone));
  }
  // An oriented box of half-size r around the segment a-b.
  void segment(glm::vec3 a, glm::vec3 b, float r, const std::string& bone) {
    const glm::vec3 u = glm::normalize(b - a);
    glm::vec3 v = glm::cross(u, std::fabs(u.y) < 0.9f ? glm::vec3(0, 1, 0) : glm::vec3(1, 0, 0));
    v = glm::normalize(v) * r;
    const glm::vec3 w = glm::normalize(glm::cross(u, v)) * r;
    const uint32_t base = static_cast<uint32_t>(pos.size());
    for (int i = 0; i < 8; ++i) pos.push_back(((i & 1) ? b : a) + ((i & 2) ? v : -v) + ((i & 4) ? w : -w));
    const uint32_t f[12][3] = {{0, 2, 1}, {1, 2, 3}, {4, 5, 6}, {5, 7, 6}, {0, 1, 4}, {1, 5, 4},
                               {2, 6, 3}, {3, 6, 7}, {0, 4, 2}, {2, 4, 6}, {1, 3, 5}, {3, 7, 5}};
    for (const auto& t : f) idx.insert(idx.end(), {base + t[0], base + t[1], base + t[2]});
    vertexBone.resize(pos.size(), find(bone));
  }
};

// armDown_deg: 0 T-pose, ~40 A-pose, ~80 arms down.
Humanoid makeHumanoid(float armDown_deg = 0) {
  Humanoid h;
  h.add("Hips", "", {0, 0.98f, 0});
  h.add("Spine", "Hips", {0, 1.08f, 0});
  h.add("Spine1", "Spine", {0, 1.18f, 0});
  h.add("Spine2", "Spine1", {0, 1.30f, 0});
  h.add("Neck", "Spine2", {0, 1.48f, 0});
  h.add("Head", "Neck", {0, 1.58f, 0});
  h.add("HeadTop_End", "Head", {0, 1.75f, 0});
  const float a = armDown_deg * kPi / 180;
  for (int s : {1, -1}) {
    const std::string S = s > 0 ? "Left" : "Right";
    const glm::vec3 dir(s * std::cos(a), -std::sin(a), 0);
    const glm::vec3 sh(s * 0.18f, 1.42f, 0);
    h.add(S + "Shoulder", "Spine2", {s * 0.04f, 1.42f, 0});
    h.add(S + "Arm", S + "Shoulder", sh);
    h.add(S + "ForeArm", S + "Arm", sh + 0.28f * dir);
    h.add(S + "Hand", S + "ForeArm", sh + 0.53f * dir);
    h.add(S + "HandMiddle1", S + "Hand", sh + 0.62f * dir);
    h.add(S + "HandIndex1", S + "Hand", sh + 0.61f * dir + glm::vec3(0, 0, 0.03f));
    h.add(S + "HandThumb1", S + "Hand", sh + 0.56f * dir + glm::vec3(0, 0, 0.05f));
    h.add(S + "UpLeg", "Hips", {s * 0.09f, 0.93f, 0});
    h.add(S + "Leg", S + "UpLeg", {s * 0.09f, 0.50f, 0});
    h.add(S + "Foot", S + "Leg", {s * 0.09f, 0.08f, 0});
    h.add(S + "ToeBase", S + "Foot", {s * 0.09f, 0.02f, 0.13f});
    h.add(S + "Toe_End", S + "ToeBase", {s * 0.09f, 0.02f, 0.20f});
  }
  h.box({-0.17f, 0.86f, -0.12f}, {0.17f, 1.05f, 0.11f}, "Hips");
  h.box({-0.15f, 1.05f, -0.10f}, {0.15f, 1.18f, 0.10f}, "Spine");
  h.box({-0.16f, 1.18f, -0.10f}, {0.16f, 1.30f, 0.11f}, "Spine1");
  h.box({-0.18f, 1.30f, -0.10f}, {0.18f, 1.46f, 0.12f}, "Spine2");
  h.box({-0.05f, 1.46f, -0.05f}, {0.05f, 1.56f, 0.05f}, "Neck");
  h.box({-0.09f, 1.56f, -0.10f}, {0.09f, 1.75f, 0.10f}, "Head");
  for (int s : {1, -1}) {
    const std::string S = s > 0 ? "Left" : "Right";
    auto P = [&](const std::string& n) { return h.bones[h.find(S + n)].pos; };
    const glm::vec3 dir = glm::normalize(P("Hand") - P("ForeArm"));
    h.segment(P("Shoulder"), P("Arm"), 0.04f, S + "Shoulder");
    h.segment(P("Arm"), P("ForeArm"), 0.05f, S + "Arm");
    h.segment(P("ForeArm"), P("Hand"), 0.04f, S + "ForeArm");
    h.segment(P("Hand"), P("HandMiddle1"), 0.03f, S + "Hand");
    h.segment(P("HandMiddle1"), P("HandMiddle1") + 0.08f * dir, 0.012f, S + "HandMiddle1");
    h.segment(P("HandIndex1"), P("HandIndex1") + 0.07f * dir, 0.01f, S + "HandIndex1");
    h.segment(P("HandThumb1"), P("HandThumb1") + 0.03f * dir + glm::vec3(0, 0, 0.03f), 0.01f, S + "HandThumb1");
    h.segment(P("UpLeg"), P("Leg"), 0.07f, S + "UpLeg");
    h.segment(P("Leg"), P("Foot"), 0.05f, S + "Leg");
    const float x = s * 0.09f;
    h.box({x - 0.05f, 0.0f, -0.05f}, {x + 0.05f, 0.09f, 0.10f}, S + "Foot");
    h.box({x - 0.05f, 0.0f, 0.10f}, {x + 0.05f, 0.04f, 0.20f}, S + "ToeBase");
  }
  return h;
}

// How one person is written into the file.
struct Variant {
  std::function<std::string(const std::string&)> rename = [](const std::string& n) { return n; };
  glm::mat4 data{1.0f};        // canonical metres -> stored data (vertices and joint translations)
  glm::mat4 root{1.0f};        // matrix of the root node above the skeleton and the mesh
  std::string rootName = "Armature";
  glm::mat4 meshParent{1.0f};  // when not identity: the mesh node sits under its own root with this matrix
  bool naiveIbm = false;       // inverse bind matrices without the mesh node's transform
  bool byteWeights = false;    // UNSIGNED_BYTE joints and normalised UNSIGNED_BYTE weights
  bool blend = false;          // 0.7 own bone + 0.3 parent bone
  glm::vec3 offset{0};         // canonical offset of this person
  glm::vec3 duplicateBody{0};  // when not zero: a second body at this offset on the same skeleton
};

int addAccessor(GltfBuilder& b, const void* data, size_t bytes, int componentType, size_t count, const char* type,
                bool normalized = false) {
  auto& bin = b.bin();
  while (bin.size() % 4) bin.push_back(0);
  const size_t offset = bin.size();
  bin.resize(offset + bytes);
  std::memcpy(bin.data() + offset, data, bytes);
  auto& doc = b.doc();
  doc["bufferViews"].push_back({{"buffer", 0}, {"byteOffset", offset}, {"byteLength", bytes}});
  nlohmann::json acc = {{"bufferView", int(doc["bufferViews"].size()) - 1}, {"componentType", componentType},
                        {"count", count}, {"type", type}};
  if (normalized) acc["normalized"] = true;
  doc["accessors"].push_back(acc);
  return int(doc["accessors"].size()) - 1;
}

nlohmann::json matrixJson(const glm::mat4& m) {
  nlohmann::json a = nlohmann::json::array();
  for (int i = 0; i < 16; ++i) a.push_back(glm::value_ptr(m)[i]);
  return a;
}

void addPerson(GltfBuilder& b, const Humanoid& h, const Variant& v) {
  auto& doc = b.doc();
  if (!doc.contains("skins")) doc["skins"] = nlohmann::json::array();
  const glm::mat3 D(v.data);
  const int rootNode = int(doc["nodes"].size());
  doc["nodes"].push_back({{"name", v.rootName}, {"children", nlohmann::json::array()}});
  if (v.root != glm::mat4(1.0f)) doc["nodes"][rootNode]["matrix"] = matrixJson(v.root);
  doc["scenes"][0]["nodes"].push_back(rootNode);
  int meshParentNode = rootNode;
  glm::mat4 meshWorld = v.root;
  if (v.meshParent != glm::mat4(1.0f)) {
    meshParentNode = int(doc["nodes"].size());
    doc["nodes"].push_back({{"name", "MeshRoot"}, {"matrix", matrixJson(v.meshParent)}, {"children", nlohmann::json::array()}});
    doc["scenes"][0]["nodes"].push_back(meshParentNode);
    meshWorld = v.meshParent;
  }
  const int meshNode = int(doc["nodes"].size());
  doc["nodes"].push_back({{"name", v.rename("Body")}});
  doc["nodes"][meshParentNode]["children"].push_back(meshNode);
  const int firstBone = int(doc["nodes"].size());
  std::vector<glm::mat4> ibm;
  std::vector<glm::mat4> world(h.bones.size());
  for (size_t i = 0; i < h.bones.size(); ++i) {
    const auto& bd = h.bones[i];
    const glm::vec3 p = D * (bd.pos + v.offset);
    const glm::vec3 parentP = bd.parent >= 0 ? D * (h.bones[bd.parent].pos + v.offset) : glm::vec3(0);
    const glm::vec3 t = p - parentP;
    doc["nodes"].push_back({{"name", v.rename(bd.name)}, {"translation", {t.x, t.y, t.z}}});
    world[i] = (bd.parent >= 0 ? world[bd.parent] : v.root) * glm::translate(glm::mat4(1.0f), t);
    ibm.push_back(glm::inverse(world[i]) * (v.naiveIbm ? glm::mat4(1.0f) : meshWorld));
  }
  for (size_t i = 0; i < h.bones.size(); ++i) {
    const int parentNode = h.bones[i].parent >= 0 ? firstBone + h.bones[i].parent : rootNode;
    doc["nodes"][parentNode]["children"].push_back(firstBone + int(i));
  }
  // Mesh: the body, and optionally a second body on the same bones.
  std::vector<glm::vec3> pos;
  std::vector<uint32_t> idx;
  std::vector<int> vb;
  for (int copy = 0; copy < (v.duplicateBody == glm::vec3(0) ? 1 : 2); ++copy) {
    const uint32_t base = uint32_t(pos.size());
    for (size_t k = 0; k < h.pos.size(); ++k) pos.push_back(D * (h.pos[k] + v.offset + (copy ? v.duplicateBody : glm::vec3(0))));
    for (uint32_t i : h.idx) idx.push_back(base + i);
    vb.insert(vb.end(), h.vertexBone.begin(), h.vertexBone.end());
  }
  std::vector<uint16_t> j16;
  std::vector<uint8_t> j8, w8;
  std::vector<float> wf;
  for (int bone : vb) {
    const int parent = h.bones[bone].parent;
    const bool mix = v.blend && parent >= 0;
    const int js[4] = {bone, mix ? parent : 0, 0, 0};
    const float ws[4] = {mix ? 0.7f : 1.0f, mix ? 0.3f : 0.0f, 0, 0};
    for (int k = 0; k < 4; ++k) {
      j16.push_back(uint16_t(js[k]));
      j8.push_back(uint8_t(js[k]));
      wf.push_back(ws[k]);
    }
    const uint8_t a = uint8_t(std::lround(ws[0] * 255));
    w8.insert(w8.end(), {a, uint8_t(255 - a), 0, 0});
  }
  const int posAcc = addAccessor(b, pos.data(), pos.size() * 12, 5126, pos.size(), "VEC3");
  const int idxAcc = addAccessor(b, idx.data(), idx.size() * 4, 5125, idx.size(), "SCALAR");
  const int jAcc = v.byteWeights ? addAccessor(b, j8.data(), j8.size(), 5121, vb.size(), "VEC4")
                                 : addAccessor(b, j16.data(), j16.size() * 2, 5123, vb.size(), "VEC4");
  const int wAcc = v.byteWeights ? addAccessor(b, w8.data(), w8.size(), 5121, vb.size(), "VEC4", true)
                                 : addAccessor(b, wf.data(), wf.size() * 4, 5126, vb.size(), "VEC4");
  const int ibmAcc = addAccessor(b, ibm.data(), ibm.size() * 64, 5126, ibm.size(), "MAT4");
  doc["meshes"].push_back({{"name", v.rename("Body")},
                           {"primitives", {{{"attributes", {{"POSITION", posAcc}, {"JOINTS_0", jAcc}, {"WEIGHTS_0", wAcc}}},
                                            {"indices", idxAcc}}}}});
  nlohmann::json joints = nlohmann::json::array();
  for (size_t i = 0; i < h.bones.size(); ++i) joints.push_back(firstBone + int(i));
  doc["skins"].push_back({{"joints", joints}, {"inverseBindMatrices", ibmAcc}, {"skeleton", firstBone}});
  doc["nodes"][meshNode]["mesh"] = int(doc["meshes"].size()) - 1;
  doc["nodes"][meshNode]["skin"] = int(doc["skins"].size()) - 1;
}

std::vector<uint8_t> humanoidGlb(const Variant& v = {}, const Humanoid& h = makeHumanoid()) {
  GltfBuilder b;
  addPerson(b, h, v);
  return b.glb();
}

Status load(const std::vector<uint8_t>& bytes, Avatar* a, float stature = 0) {
  RiggedAvatarOptions o;
  o.stature_m = stature;
  return loadRiggedAvatar(bytes.data(), bytes.size(), {}, o, a);
}

bool hasWarning(const Avatar& a, const std::string& part) {
  for (const auto& w : a.warnings)
    if (w.find(part) != std::string::npos) return true;
  return false;
}

std::string warnings(const Avatar& a) {
  std::string s;
  for (const auto& w : a.warnings) s += w + " | ";
  return s;
}

// Expected joints of the synthetic humanoid (canonical frame = the normalised frame).
JointPositions expectedJoints(const Humanoid& h) {
  JointPositions j{};
  auto P = [&](const char* n) { return h.bones[h.find(n)].pos; };
  j[jointIndex(Joint::Pelvis)] = P("Hips");
  j[jointIndex(Joint::Chest)] = P("Spine1");
  j[jointIndex(Joint::Neck)] = P("Neck");
  j[jointIndex(Joint::Head)] = P("Head");
  for (int s : {-1, 1}) {
    const std::string S = s < 0 ? "Left" : "Right";
    const int o = s < 0 ? 0 : 3, l = s < 0 ? 0 : 4;
    j[jointIndex(Joint::LShoulder) + o] = P((S + "Arm").c_str());
    j[jointIndex(Joint::LElbow) + o] = P((S + "ForeArm").c_str());
    j[jointIndex(Joint::LWrist) + o] = P((S + "Hand").c_str());
    j[jointIndex(Joint::LHip) + l] = P((S + "UpLeg").c_str());
    j[jointIndex(Joint::LKnee) + l] = P((S + "Leg").c_str());
    j[jointIndex(Joint::LAnkle) + l] = P((S + "Foot").c_str());
    j[jointIndex(Joint::LToe) + l] = P((S + "ToeBase").c_str());
  }
  return j;
}

void expectJointsNear(const Avatar& a, const JointPositions& want, float tol, float scale = 1.0f) {
  for (int j = 0; j < kJointCount; ++j) {
    const glm::vec3 w = glm::vec3(want[j].x * scale, want[j].y * scale, want[j].z * scale);
    EXPECT_NEAR(glm::length(a.joints[j] - w), 0.0f, tol)
        << jointName(jointAt(j)) << " at " << a.joints[j].x << "," << a.joints[j].y << "," << a.joints[j].z << " want " << w.x
        << "," << w.y << "," << w.z;
  }
}

// Standing, Y up, facing +Z, left at +X, feet on the floor, pelvis over the origin, weights normalised.
void expectNormalised(const Avatar& a) {
  const auto& J = a.joints;
  auto y = [&](Joint j) { return J[jointIndex(j)].y; };
  EXPECT_GT(y(Joint::Head), y(Joint::Neck));
  EXPECT_GT(y(Joint::Neck), y(Joint::Chest));
  EXPECT_GT(y(Joint::Chest), y(Joint::Pelvis));
  EXPECT_GT(y(Joint::Pelvis), y(Joint::LKnee));
  EXPECT_GT(y(Joint::LKnee), y(Joint::LAnkle));
  EXPECT_GT(y(Joint::RKnee), y(Joint::RAnkle));
  EXPECT_GT(J[jointIndex(Joint::LToe)].z, J[jointIndex(Joint::LAnkle)].z) << "toes forward (+Z)";
  EXPECT_GT(J[jointIndex(Joint::RToe)].z, J[jointIndex(Joint::RAnkle)].z) << "toes forward (+Z)";
  EXPECT_GT(J[jointIndex(Joint::LHip)].x, J[jointIndex(Joint::RHip)].x) << "left at +X";
  EXPECT_GT(J[jointIndex(Joint::LWrist)].x, J[jointIndex(Joint::RWrist)].x) << "left at +X";
  EXPECT_NEAR(J[jointIndex(Joint::Pelvis)].x, 0.0f, 1e-4f);
  EXPECT_NEAR(J[jointIndex(Joint::Pelvis)].z, 0.0f, 1e-4f);
  const Aabb box = boundsOf(a.mesh.positions);
  EXPECT_NEAR(box.min.y, 0.0f, 1e-5f) << "feet on y = 0";
  EXPECT_NEAR(a.anthropometry.stature_m, box.max.y, 1e-5f);
  EXPECT_GE(a.anthropometry.stature_m, 1.2f);
  EXPECT_LE(a.anthropometry.stature_m, 2.2f);
  EXPECT_EQ(a.source, AvatarSource::Rigged);
  ASSERT_EQ(a.skin.joints.size(), a.mesh.vertexCount());
  ASSERT_EQ(a.skin.weights.size(), a.mesh.vertexCount());
  ASSERT_EQ(a.vertexParts.size(), a.mesh.vertexCount());
  for (size_t v = 0; v < a.mesh.vertexCount(); ++v) {
    const auto& w = a.skin.weights[v];
    ASSERT_NEAR(w[0] + w[1] + w[2] + w[3], 1.0f, 1e-5f) << "vertex " << v;
    for (int k = 0; k < 4; ++k) ASSERT_LT(a.skin.joints[v][k], kJointCount);
  }
}

glm::mat4 zUpRoot() {  // CesiumMan's Z_UP node: (x, y, z) -> (x, z, -y)
  glm::mat4 m(1.0f);
  m[1] = glm::vec4(0, 0, -1, 0);
  m[2] = glm::vec4(0, 1, 0, 0);
  return m;
}

// ---- the corpus ----

struct CorpusFigure {
  const char* file;
  float standingHeight_m;  // POSITION accessor max z (raw vertices are Z-up with the feet at z = 0); skinned = bind pose
};

void checkCorpusFigure(const CorpusFigure& f) {
  std::vector<uint8_t> bytes;
  const std::string path = chairfit::testing::corpusDir() + "/avatars/" + f.file;
  if (!chairfit::testing::readFileBytes(path, &bytes)) GTEST_SKIP() << "corpus absent: " << path << " not found";
  Avatar a;
  Status s = load(bytes, &a);
  ASSERT_TRUE(s.ok()) << s.message;
  EXPECT_EQ(a.mappedFrom, "khronos-sample");
  expectNormalised(a);
  EXPECT_NEAR(a.anthropometry.stature_m, f.standingHeight_m, 0.02f);
  EXPECT_EQ(a.unmapped.size(), 1u);  // 19 joints: torso_joint_3 (the arms' branch) folds into the chest
  EXPECT_TRUE(hasWarning(a, "rest pose: A-pose")) << warnings(a);
  EXPECT_FALSE(hasWarning(a, "units")) << warnings(a);
  std::array<int, kBodyPartCount> counts{};
  for (BodyPart p : a.vertexParts) ++counts[static_cast<int>(p)];
  for (int p = 0; p < kBodyPartCount; ++p) EXPECT_GT(counts[p], 0) << bodyPartName(static_cast<BodyPart>(p));
  // Buttocks behind the hip joints and below the pelvis.
  const float hipZ = 0.5f * (a.joints[jointIndex(Joint::LHip)].z + a.joints[jointIndex(Joint::RHip)].z);
  for (size_t v = 0; v < a.vertexParts.size(); ++v)
    if (a.vertexParts[v] == BodyPart::Buttocks) {
      EXPECT_LT(a.mesh.positions[v].z, hipZ + 1e-6f);
      EXPECT_LT(a.mesh.positions[v].y, a.joints[jointIndex(Joint::Pelvis)].y + 1e-6f);
    }

  // Without names: the geometry finds the same joints.
  auto unnamed = chairfit::testing::editGlbJson(bytes, [](nlohmann::json& doc) {
    for (size_t i = 0; i < doc["nodes"].size(); ++i) doc["nodes"][i]["name"] = "Bone." + std::to_string(i);
  });
  Avatar g;
  s = load(unnamed, &g);
  ASSERT_TRUE(s.ok()) << s.message;
  EXPECT_EQ(g.mappedFrom, "geometry");
  for (int j = 0; j < kJointCount; ++j)
    EXPECT_NEAR(glm::length(g.joints[j] - a.joints[j]), 0.0f, 0.005f) << jointName(jointAt(j));
}

}  // namespace

// CesiumMan: POSITION max z = 1.5066 (the README's 1.51 m), feet at z = 0; its default pose is its bind pose
// (joint world * inverse bind = the Z_UP rotation for every joint), so the skinned figure stands 1.5066 m.
TEST(RiggedAvatarCorpus, CesiumMan) { checkCorpusFigure({"CesiumMan.glb", 1.5066f}); }
// RiggedFigure: POSITION max z = 1.4499 (the README's 1.45 m).
TEST(RiggedAvatarCorpus, RiggedFigure) { checkCorpusFigure({"RiggedFigure.glb", 1.4499f}); }

TEST(RiggedAvatar, MixamoCentimetresUnderArmatureScale) {
  Variant v;
  v.rename = [](const std::string& n) { return "mixamorig:" + n; };
  v.data = glm::scale(glm::mat4(1.0f), glm::vec3(100));
  v.root = glm::scale(glm::mat4(1.0f), glm::vec3(0.01f));
  v.blend = true;
  const Humanoid h = makeHumanoid();
  Avatar a;
  Status s = load(humanoidGlb(v, h), &a);
  ASSERT_TRUE(s.ok()) << s.message;
  EXPECT_EQ(a.mappedFrom, "mixamo");
  expectNormalised(a);
  expectJointsNear(a, expectedJoints(h), 1e-4f);
  EXPECT_NEAR(a.anthropometry.stature_m, 1.75f, 1e-4f);
  EXPECT_FALSE(hasWarning(a, "units")) << warnings(a);
  EXPECT_TRUE(hasWarning(a, "rest pose: T-pose")) << warnings(a);
  // Clavicles, the lower spine, fingers and end bones are folded into mapped joints.
  for (const char* n : {"mixamorig:LeftShoulder", "mixamorig:Spine", "mixamorig:Spine2", "mixamorig:HeadTop_End",
                        "mixamorig:LeftHandIndex1", "mixamorig:RightToe_End"})
    EXPECT_NE(std::find(a.unmapped.begin(), a.unmapped.end(), n), a.unmapped.end()) << n;
  EXPECT_EQ(a.unmapped.size(), h.bones.size() - 18);
  // Folding: a vertex of the clavicle box (0.7 clavicle + 0.3 Spine2) goes wholly to the chest.
  const int clav = h.find("LeftShoulder");
  for (size_t k = 0; k < h.vertexBone.size(); ++k)
    if (h.vertexBone[k] == clav) {
      EXPECT_EQ(a.skin.joints[k][0], jointIndex(Joint::Chest));
      EXPECT_NEAR(a.skin.weights[k][0], 1.0f, 1e-6f);
      break;
    }
  // A forearm vertex: 0.7 elbow, 0.3 shoulder.
  const int fore = h.find("LeftForeArm");
  for (size_t k = 0; k < h.vertexBone.size(); ++k)
    if (h.vertexBone[k] == fore) {
      EXPECT_EQ(a.skin.joints[k][0], jointIndex(Joint::LElbow));
      EXPECT_NEAR(a.skin.weights[k][0], 0.7f, 1e-5f);
      EXPECT_EQ(a.skin.joints[k][1], jointIndex(Joint::LShoulder));
      break;
    }
}

TEST(RiggedAvatar, ReadyPlayerMeNamesWithByteWeights) {
  Variant v;
  v.byteWeights = true;
  v.blend = true;
  const Humanoid h = makeHumanoid(40);
  Avatar a;
  Status s = load(humanoidGlb(v, h), &a);
  ASSERT_TRUE(s.ok()) << s.message;
  EXPECT_EQ(a.mappedFrom, "readyplayerme");
  expectNormalised(a);
  expectJointsNear(a, expectedJoints(h), 1e-4f);
  EXPECT_TRUE(hasWarning(a, "rest pose: A-pose")) << warnings(a);
}

TEST(RiggedAvatar, ArmsDownRestPose) {
  Avatar a;
  ASSERT_TRUE(load(humanoidGlb({}, makeHumanoid(80)), &a).ok());
  EXPECT_TRUE(hasWarning(a, "rest pose: arms down")) << warnings(a);
}

TEST(RiggedAvatar, UnitsFromStature) {
  const Humanoid h = makeHumanoid();
  struct Case { float factor; const char* warning; };
  for (const Case& c : {Case{100.0f, "centimetres"}, Case{10.0f, "1:10"}, Case{1.0f / 0.0254f, "inches"}}) {
    Variant v;
    v.data = glm::scale(glm::mat4(1.0f), glm::vec3(c.factor));
    Avatar a;
    Status s = load(humanoidGlb(v, h), &a);
    ASSERT_TRUE(s.ok()) << s.message;
    expectNormalised(a);
    expectJointsNear(a, expectedJoints(h), 2e-3f);
    EXPECT_TRUE(hasWarning(a, c.warning)) << warnings(a);
  }
  // Height normalised to 1 (no unit fits): the default stature, with a warning.
  Variant v;
  v.data = glm::scale(glm::mat4(1.0f), glm::vec3(1.0f / 1.75f));
  Avatar a;
  ASSERT_TRUE(load(humanoidGlb(v, h), &a).ok());
  EXPECT_NEAR(a.anthropometry.stature_m, 1.70f, 1e-4f);
  EXPECT_TRUE(hasWarning(a, "give the stature")) << warnings(a);
  // The user's stature wins, exactly.
  Avatar b;
  ASSERT_TRUE(load(humanoidGlb(v, h), &b, 1.62f).ok());
  EXPECT_NEAR(b.anthropometry.stature_m, 1.62f, 1e-5f);
  expectJointsNear(b, expectedJoints(h), 1e-4f, 1.62f / 1.75f);
  Avatar c;
  EXPECT_EQ(load(humanoidGlb(v, h), &c, 17.5f).code, StatusCode::InvalidInput);
}

TEST(RiggedAvatar, CentimetreFileWithNaiveInverseBindMatrices) {
  // Mesh in centimetres under a 0.01 armature, inverse binds that ignore the mesh node: under glTF skinning the
  // mesh is 100x the skeleton; with the mesh node transform (three.js's reading) they agree.
  Variant v;
  v.rename = [](const std::string& n) { return "mixamorig1:" + n; };
  v.data = glm::scale(glm::mat4(1.0f), glm::vec3(100));
  v.root = glm::scale(glm::mat4(1.0f), glm::vec3(0.01f));
  v.naiveIbm = true;
  const Humanoid h = makeHumanoid();
  Avatar a;
  Status s = load(humanoidGlb(v, h), &a);
  ASSERT_TRUE(s.ok()) << s.message;
  EXPECT_EQ(a.mappedFrom, "mixamo");
  expectNormalised(a);
  expectJointsNear(a, expectedJoints(h), 1e-4f);
  EXPECT_TRUE(hasWarning(a, "three.js")) << warnings(a);
}

TEST(RiggedAvatar, ZUpRotatedRoot) {
  // Stored Z-up (x, -z, y) under a root rotating it back, as CesiumMan.
  Variant v;
  v.data = glm::inverse(zUpRoot());
  v.root = zUpRoot();
  v.rootName = "Z_UP";
  v.rename = [](const std::string& n) { return n == "Hips" ? std::string("pelvis") : n; };  // generic names
  const Humanoid h = makeHumanoid(30);
  Avatar a;
  Status s = load(humanoidGlb(v, h), &a);
  ASSERT_TRUE(s.ok()) << s.message;
  EXPECT_EQ(a.mappedFrom, "generic");
  expectNormalised(a);
  expectJointsNear(a, expectedJoints(h), 1e-4f);
  EXPECT_FALSE(hasWarning(a, "turned")) << warnings(a);  // already upright after skinning
}

TEST(RiggedAvatar, ZUpExportWithoutRotation) {
  // Z-up data and a root named Z_UP that carries no rotation: the name explains it, turned upright.
  Variant v;
  v.data = glm::inverse(zUpRoot());
  v.rootName = "Z_UP";
  const Humanoid h = makeHumanoid();
  Avatar a;
  Status s = load(humanoidGlb(v, h), &a);
  ASSERT_TRUE(s.ok()) << s.message;
  expectNormalised(a);
  expectJointsNear(a, expectedJoints(h), 1e-4f);
  EXPECT_TRUE(hasWarning(a, "Z-up export")) << warnings(a);
  // The rotation on the mesh node's own root (ignored by skinning) explains it too.
  Variant m;
  m.data = glm::inverse(zUpRoot());
  m.meshParent = zUpRoot();
  m.naiveIbm = true;
  Avatar b;
  s = load(humanoidGlb(m, h), &b);
  ASSERT_TRUE(s.ok()) << s.message;
  expectNormalised(b);
  expectJointsNear(b, expectedJoints(h), 1e-4f);
}

TEST(RiggedAvatar, LyingDownIsRefused) {
  const Humanoid h = makeHumanoid();
  // Head along +Z, nothing in the file says Z-up.
  Variant v;
  v.data = glm::inverse(zUpRoot());
  Avatar a;
  Status s = load(humanoidGlb(v, h), &a);
  EXPECT_EQ(s.code, StatusCode::InvalidInput);
  EXPECT_EQ(s.message, "the person is lying down; stand the avatar up");
  // Head along -X, even under a Z_UP name.
  v.data = glm::rotate(glm::mat4(1.0f), kPi / 2, glm::vec3(0, 0, 1));
  v.rootName = "Z_UP";
  s = load(humanoidGlb(v, h), &a);
  EXPECT_EQ(s.message, "the person is lying down; stand the avatar up");
}

TEST(RiggedAvatar, UpsideDownAndBackwardsAreTurned) {
  const Humanoid h = makeHumanoid();
  Variant v;
  v.data = glm::rotate(glm::mat4(1.0f), kPi, glm::vec3(1, 0, 0));  // head down, facing -Z
  Avatar a;
  Status s = load(humanoidGlb(v, h), &a);
  ASSERT_TRUE(s.ok()) << s.message;
  expectNormalised(a);
  expectJointsNear(a, expectedJoints(h), 1e-4f);
  EXPECT_TRUE(hasWarning(a, "upside down")) << warnings(a);
  // Facing +X, turned 35 degrees off: the toes and the hip line give the facing.
  v.data = glm::rotate(glm::mat4(1.0f), 0.6f, glm::vec3(0, 1, 0));
  s = load(humanoidGlb(v, h), &a);
  ASSERT_TRUE(s.ok()) << s.message;
  expectNormalised(a);
  expectJointsNear(a, expectedJoints(h), 1e-4f);
}

TEST(RiggedAvatar, Vrm1HumanoidMap) {
  // Bone names say nothing; the VRMC_vrm humanoid map names the bones.
  const Humanoid h = makeHumanoid();
  Variant v;
  v.rename = [](const std::string& n) { return "b_" + std::to_string(std::hash<std::string>()(n) % 100000); };
  auto bytes = chairfit::testing::editGlbJson(humanoidGlb(v, h), [&](nlohmann::json& doc) {
    auto node = [&](const std::string& canonical) {
      for (size_t i = 0; i < doc["nodes"].size(); ++i)
        if (doc["nodes"][i]["name"] == v.rename(canonical)) return int(i);
      return -1;
    };
    const std::pair<const char*, const char*> map[] = {
        {"hips", "Hips"}, {"spine", "Spine"}, {"chest", "Spine1"}, {"upperChest", "Spine2"}, {"neck", "Neck"},
        {"head", "Head"}, {"leftShoulder", "LeftShoulder"}, {"leftUpperArm", "LeftArm"}, {"leftLowerArm", "LeftForeArm"},
        {"leftHand", "LeftHand"}, {"rightShoulder", "RightShoulder"}, {"rightUpperArm", "RightArm"},
        {"rightLowerArm", "RightForeArm"}, {"rightHand", "RightHand"}, {"leftUpperLeg", "LeftUpLeg"},
        {"leftLowerLeg", "LeftLeg"}, {"leftFoot", "LeftFoot"}, {"leftToes", "LeftToeBase"}, {"rightUpperLeg", "RightUpLeg"},
        {"rightLowerLeg", "RightLeg"}, {"rightFoot", "RightFoot"}, {"rightToes", "RightToeBase"}};
    nlohmann::json bones = nlohmann::json::object();
    for (const auto& [vrm, n] : map) bones[vrm] = {{"node", node(n)}};
    doc["extensionsUsed"] = {"VRMC_vrm"};
    doc["extensions"] = {{"VRMC_vrm", {{"specVersion", "1.0"}, {"humanoid", {{"humanBones", bones}}}}}};
  });
  Avatar a;
  Status s = load(bytes, &a);
  ASSERT_TRUE(s.ok()) << s.message;
  EXPECT_EQ(a.mappedFrom, "vrm1");
  expectNormalised(a);
  expectJointsNear(a, expectedJoints(h), 1e-4f);
}

TEST(RiggedAvatar, Vrm0FacingMinusZ) {
  // VRM 0.x avatars face -Z: the character's left is at -X in the file.
  const Humanoid h = makeHumanoid();
  Variant v;
  v.data = glm::rotate(glm::mat4(1.0f), kPi, glm::vec3(0, 1, 0));
  v.rename = [](const std::string& n) { return "J_" + std::to_string(std::hash<std::string>()(n) % 100000); };
  auto bytes = chairfit::testing::editGlbJson(humanoidGlb(v, h), [&](nlohmann::json& doc) {
    auto node = [&](const std::string& canonical) {
      for (size_t i = 0; i < doc["nodes"].size(); ++i)
        if (doc["nodes"][i]["name"] == v.rename(canonical)) return int(i);
      return -1;
    };
    nlohmann::json bones = nlohmann::json::array();
    for (const auto& [vrm, n] : std::vector<std::pair<std::string, std::string>>{
             {"hips", "Hips"}, {"spine", "Spine"}, {"chest", "Spine1"}, {"neck", "Neck"}, {"head", "Head"},
             {"leftUpperArm", "LeftArm"}, {"leftLowerArm", "LeftForeArm"}, {"leftHand", "LeftHand"},
             {"rightUpperArm", "RightArm"}, {"rightLowerArm", "RightForeArm"}, {"rightHand", "RightHand"},
             {"leftUpperLeg", "LeftUpLeg"}, {"leftLowerLeg", "LeftLeg"}, {"leftFoot", "LeftFoot"},
             {"rightUpperLeg", "RightUpLeg"}, {"rightLowerLeg", "RightLeg"}, {"rightFoot", "RightFoot"}})
      bones.push_back({{"bone", vrm}, {"node", node(n)}});
    doc["extensionsUsed"] = {"VRM"};
    doc["extensions"] = {{"VRM", {{"humanoid", {{"humanBones", bones}}}}}};
  });
  Avatar a;
  Status s = load(bytes, &a);
  ASSERT_TRUE(s.ok()) << s.message;
  EXPECT_EQ(a.mappedFrom, "vrm0");
  expectNormalised(a);
  // No toes in this map: estimated from the foot mesh, in front of the ankles.
  JointPositions want = expectedJoints(h);
  for (Joint t : {Joint::LToe, Joint::RToe}) want[jointIndex(t)] = a.joints[jointIndex(t)];
  expectJointsNear(a, want, 1e-4f);
  EXPECT_TRUE(hasWarning(a, "turned 180 degrees")) << warnings(a);
  EXPECT_TRUE(hasWarning(a, "no toe bone")) << warnings(a);
}

TEST(RiggedAvatar, GameEngineNames) {
  const std::map<std::string, std::string> names = {
      {"Hips", "pelvis"}, {"Spine", "spine_01"}, {"Spine1", "spine_02"}, {"Spine2", "spine_03"}, {"Neck", "neck_01"},
      {"Head", "head"}, {"LeftShoulder", "clavicle_l"}, {"LeftArm", "upperarm_l"}, {"LeftForeArm", "lowerarm_l"},
      {"LeftHand", "hand_l"}, {"LeftUpLeg", "thigh_l"}, {"LeftLeg", "calf_l"}, {"LeftFoot", "foot_l"}, {"LeftToeBase", "ball_l"},
      {"RightShoulder", "clavicle_r"}, {"RightArm", "upperarm_r"}, {"RightForeArm", "lowerarm_r"}, {"RightHand", "hand_r"},
      {"RightUpLeg", "thigh_r"}, {"RightLeg", "calf_r"}, {"RightFoot", "foot_r"}, {"RightToeBase", "ball_r"}};
  Variant v;
  v.rename = [&](const std::string& n) { auto it = names.find(n); return it == names.end() ? n : it->second; };
  const Humanoid h = makeHumanoid();
  Avatar a;
  Status s = load(humanoidGlb(v, h), &a);
  ASSERT_TRUE(s.ok()) << s.message;
  EXPECT_EQ(a.mappedFrom, "game_engine");
  expectJointsNear(a, expectedJoints(h), 1e-4f);
}

TEST(RiggedAvatar, UnnamedBonesByGeometry) {
  Variant v;
  v.rename = [](const std::string& n) { return n == "Body" ? n : std::string("Bone.") + std::to_string(n.size() * 7 % 97); };
  const Humanoid h = makeHumanoid(35);
  Avatar a;
  Status s = load(humanoidGlb(v, h), &a);
  ASSERT_TRUE(s.ok()) << s.message;
  EXPECT_EQ(a.mappedFrom, "geometry");
  expectNormalised(a);
  expectJointsNear(a, expectedJoints(h), 1e-4f);
  // Geometry facing -Z: sides from the toes.
  v.data = glm::rotate(glm::mat4(1.0f), kPi, glm::vec3(0, 1, 0));
  s = load(humanoidGlb(v, h), &a);
  ASSERT_TRUE(s.ok()) << s.message;
  expectNormalised(a);
  expectJointsNear(a, expectedJoints(h), 1e-4f);
}

TEST(RiggedAvatar, MirroredSideNamesFollowTheGeometry) {
  Variant v;
  v.rename = [](const std::string& n) {
    if (n.rfind("Left", 0) == 0) return "Right" + n.substr(4);
    if (n.rfind("Right", 0) == 0) return "Left" + n.substr(5);
    return n;
  };
  const Humanoid h = makeHumanoid();
  Avatar a;
  Status s = load(humanoidGlb(v, h), &a);
  ASSERT_TRUE(s.ok()) << s.message;
  expectNormalised(a);
  expectJointsNear(a, expectedJoints(h), 1e-4f);
  EXPECT_TRUE(hasWarning(a, "mirrored")) << warnings(a);
}

TEST(RiggedAvatar, BodyPartsOfTheBoxFigure) {
  const Humanoid h = makeHumanoid();
  Avatar a;
  ASSERT_TRUE(load(humanoidGlb({}, h), &a).ok());
  auto partOf = [&](const std::string& bone, glm::vec3 where) {
    // The vertex of that bone's boxes nearest `where`.
    size_t best = 0;
    float bestD = 1e30f;
    for (size_t k = 0; k < h.vertexBone.size(); ++k)
      if (h.vertexBone[k] == h.find(bone) && glm::length(h.pos[k] - where) < bestD) { bestD = glm::length(h.pos[k] - where); best = k; }
    return a.vertexParts[best];
  };
  EXPECT_EQ(partOf("Head", {0, 1.75f, 0}), BodyPart::Head);
  EXPECT_EQ(partOf("Neck", {0, 1.5f, 0}), BodyPart::Neck);
  EXPECT_EQ(partOf("Spine2", {0, 1.4f, 0.2f}), BodyPart::Chest);
  EXPECT_EQ(partOf("Spine2", {0, 1.4f, -0.2f}), BodyPart::Back);
  EXPECT_EQ(partOf("Spine", {0, 1.1f, -0.2f}), BodyPart::Waist);
  EXPECT_EQ(partOf("Hips", {0, 0.8f, -0.2f}), BodyPart::Buttocks);
  EXPECT_EQ(partOf("Hips", {0, 0.8f, 0.2f}), BodyPart::Waist);
  EXPECT_EQ(partOf("LeftUpLeg", {0.1f, 0.93f, -0.1f}), BodyPart::Buttocks);
  EXPECT_EQ(partOf("LeftUpLeg", {0.1f, 0.5f, 0}), BodyPart::Thighs);
  EXPECT_EQ(partOf("LeftLeg", {0.1f, 0.3f, 0}), BodyPart::Legs);
  EXPECT_EQ(partOf("LeftToeBase", {0.1f, 0, 0.2f}), BodyPart::Feet);
  EXPECT_EQ(partOf("RightArm", {-0.3f, 1.4f, 0}), BodyPart::UpperArms);
  EXPECT_EQ(partOf("RightForeArm", {-0.6f, 1.4f, 0}), BodyPart::Forearms);
  EXPECT_EQ(partOf("RightHandMiddle1", {-0.9f, 1.4f, 0}), BodyPart::Hands);
}

TEST(RiggedAvatar, TwoPeopleInOneFile) {
  const Humanoid h = makeHumanoid();
  // Two skeletons, each with a pelvis.
  GltfBuilder b;
  Variant left, right;
  left.offset = {-1.2f, 0, 0};
  right.offset = {1.2f, 0, 0};
  addPerson(b, h, left);
  addPerson(b, h, right);
  Avatar a;
  Status s = load(b.glb(), &a);
  EXPECT_EQ(s.code, StatusCode::InvalidInput);
  EXPECT_EQ(s.message, "two people in one file");
  // Two skeletons under one root joint, standing close enough for their bodies to overlap.
  Humanoid two;
  two.add("Root", "", {0, 0, 0});
  for (const auto& [ns, dx] : std::vector<std::pair<std::string, float>>{{"p1:", -0.25f}, {"p2:", 0.25f}}) {
    const size_t firstBone = two.bones.size(), firstVertex = two.pos.size();
    for (const auto& bd : h.bones)
      two.bones.push_back({ns + bd.name, bd.parent >= 0 ? int(firstBone) + bd.parent : 0, bd.pos + glm::vec3(dx, 0, 0)});
    for (size_t k = 0; k < h.pos.size(); ++k) {
      two.pos.push_back(h.pos[k] + glm::vec3(dx, 0, 0));
      two.vertexBone.push_back(int(firstBone) + h.vertexBone[k]);
    }
    for (uint32_t i : h.idx) two.idx.push_back(uint32_t(firstVertex) + i);
  }
  s = load(humanoidGlb({}, two), &a);
  EXPECT_EQ(s.message, "two people in one file");
  // One skeleton driving two disconnected bodies.
  Variant v;
  v.duplicateBody = {2.5f, 0, 0};
  s = load(humanoidGlb(v, h), &a);
  EXPECT_EQ(s.message, "two people in one file");
}

TEST(RiggedAvatar, NoSkinIsUnsupported) {
  GltfBuilder b;
  std::vector<glm::vec3> p;
  std::vector<uint32_t> i;
  chairfit::testing::simpleChair(&p, &i);
  b.addMesh(p, i, "chair");
  Avatar a;
  Status s = load(b.glb(), &a);
  EXPECT_EQ(s.code, StatusCode::Unsupported);
  EXPECT_EQ(s.message, "no skin: not a rigged avatar");
}

TEST(RiggedAvatar, SkinnedChairIsNotHumanoid) {
  // A chair on a four-bone rig (a folding chair's hinge bones).
  Humanoid c;
  c.add("Root", "", {0, 0, 0});
  c.add("Seat", "Root", {0, 0.45f, 0});
  c.add("Back", "Seat", {0, 0.45f, -0.2f});
  c.add("Legs", "Root", {0, 0.2f, 0});
  c.box({-0.22f, 0.42f, -0.21f}, {0.22f, 0.45f, 0.21f}, "Seat");
  c.box({-0.22f, 0.45f, -0.21f}, {0.22f, 0.85f, -0.18f}, "Back");
  for (float x : {-0.2f, 0.17f})
    for (float z : {-0.19f, 0.16f}) c.box({x, 0.0f, z}, {x + 0.03f, 0.42f, z + 0.03f}, "Legs");
  Avatar a;
  Status s = load(humanoidGlb({}, c), &a);
  EXPECT_EQ(s.code, StatusCode::InvalidInput);
  EXPECT_NE(s.message.find("not a humanoid"), std::string::npos) << s.message;
}

TEST(RiggedAvatar, BrokenDataGetsOneLine) {
  const auto good = humanoidGlb();
  auto expectInvalid = [](const std::vector<uint8_t>& bytes, const char* what) {
    Avatar a;
    Status s = load(bytes, &a);
    EXPECT_EQ(s.code, StatusCode::InvalidInput) << what << ": " << s.message;
    EXPECT_FALSE(s.message.empty());
    EXPECT_EQ(s.message.find('\n'), std::string::npos);
    EXPECT_TRUE(a.mesh.positions.empty());
  };
  expectInvalid(std::vector<uint8_t>(good.begin(), good.begin() + good.size() / 2), "truncated");
  expectInvalid(chairfit::testing::editGlbJson(good, [](nlohmann::json& d) { d["skins"][0]["joints"][3] = 999; }), "joint node");
  expectInvalid(chairfit::testing::editGlbJson(good, [](nlohmann::json& d) {
                  d["accessors"][d["skins"][0]["inverseBindMatrices"].get<int>()]["count"] = 3;
                }), "too few inverse binds");
  expectInvalid(chairfit::testing::editGlbJson(good, [](nlohmann::json& d) {
                  d["skins"][0]["joints"] = nlohmann::json::array({d["skins"][0]["joints"][0]});
                }), "joint index out of range");
  expectInvalid(chairfit::testing::editGlbJson(good, [](nlohmann::json& d) {
                  d["meshes"][0]["primitives"][0]["attributes"].erase("WEIGHTS_0");
                }), "joints without weights");
  expectInvalid(chairfit::testing::editGlbJson(good, [](nlohmann::json& d) {
                  d["accessors"][d["meshes"][0]["primitives"][0]["attributes"]["WEIGHTS_0"].get<int>()]["count"] = 1 << 20;
                }), "weights past the buffer");
  // Inverse bind matrices that do not match the joints (all identity).
  expectInvalid(chairfit::testing::editGlbJson(good, [](nlohmann::json& d) { d["skins"][0].erase("inverseBindMatrices"); }),
                "identity inverse binds");
  // NaN weight.
  auto nan = good;
  {
    GltfBuilder b;
    Variant v;
    addPerson(b, makeHumanoid(), v);
    auto& doc = b.doc();
    const int w = doc["meshes"][0]["primitives"][0]["attributes"]["WEIGHTS_0"];
    const size_t off = doc["bufferViews"][doc["accessors"][w]["bufferView"].get<int>()]["byteOffset"];
    const float q = std::numeric_limits<float>::quiet_NaN();
    std::memcpy(b.bin().data() + off, &q, 4);
    nan = b.glb();
  }
  expectInvalid(nan, "NaN weight");
  // Draco: the loader's message.
  Avatar a;
  Status s = load(chairfit::testing::editGlbJson(good, [](nlohmann::json& d) {
                    d["extensionsUsed"] = {"KHR_draco_mesh_compression"};
                  }), &a);
  EXPECT_EQ(s.code, StatusCode::Unsupported);
  EXPECT_NE(s.message.find("KHR_draco_mesh_compression"), std::string::npos);
}

TEST(RiggedAvatar, ClassifyArmPose) {
  for (auto [deg, pose] : std::vector<std::pair<float, ArmPose>>{
           {0, ArmPose::TPose}, {10, ArmPose::TPose}, {45, ArmPose::APose}, {85, ArmPose::ArmsDown}, {-45, ArmPose::ArmsRaised}}) {
    JointPositions j{};
    const float r = deg * kPi / 180;
    j[jointIndex(Joint::LShoulder)] = {0.2f, 1.4f, 0};
    j[jointIndex(Joint::LElbow)] = {0.2f + 0.3f * std::cos(r), 1.4f - 0.3f * std::sin(r), 0};
    j[jointIndex(Joint::RShoulder)] = {-0.2f, 1.4f, 0};
    j[jointIndex(Joint::RElbow)] = {-0.2f - 0.3f * std::cos(r), 1.4f - 0.3f * std::sin(r), 0};
    float angle = 0;
    EXPECT_EQ(classifyArmPose(j, &angle), pose) << deg;
    EXPECT_NEAR(angle, deg, 0.01f);
  }
}
