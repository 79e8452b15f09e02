// Rig mapping (rig_mapping.h): tables of bone names per convention, and whole skeletons named in each
// convention (and unnamed, for the geometry) mapped onto the 18 joints.
#include <gtest/gtest.h>

#include <map>

#include "chairfit/avatar/rig_mapping.h"

using namespace chairfit;

namespace {

struct NameCase {
  const char* name;
  BoneRole role;
  int side;
};

void expectNames(RigConvention c, const std::vector<NameCase>& cases) {
  for (const auto& k : cases) {
    const BoneName b = parseBoneName(k.name, c);
    EXPECT_EQ(static_cast<int>(b.role), static_cast<int>(k.role)) << k.name;
    if (k.role != BoneRole::None) {
      EXPECT_EQ(b.side, k.side) << k.name;
    }
  }
}

// A skeleton with keys; each convention names the keys. Positions: metres, Y up, facing +Z, left at +X.
//   hips 0.98 - spine 1.08 - spine1 1.18 - spine2 1.30 - neck 1.48 - head 1.58 - headEnd 1.75
//   spine2 - clav - arm - fore - hand - finger ;  hips - upleg - leg - foot - toe - toeEnd
struct KeyBone {
  std::string key, parent;
  glm::vec3 pos;
  float weight;
};

std::vector<KeyBone> keySkeleton() {
  std::vector<KeyBone> k = {{"hips", "", {0, 0.98f, 0}, 1},       {"spine", "hips", {0, 1.08f, 0}, 1},
                            {"spine1", "spine", {0, 1.18f, 0}, 1}, {"spine2", "spine1", {0, 1.30f, 0}, 1},
                            {"neck", "spine2", {0, 1.48f, 0}, 1},  {"head", "neck", {0, 1.58f, 0}, 1},
                            {"headEnd", "head", {0, 1.75f, 0}, 0}};
  for (int s : {1, -1}) {
    const std::string S = s > 0 ? "L" : "R";
    const float x = float(s);
    k.push_back({S + "clav", "spine2", {0.04f * x, 1.42f, 0}, 1});
    k.push_back({S + "arm", S + "clav", {0.18f * x, 1.42f, 0}, 1});
    k.push_back({S + "fore", S + "arm", {0.46f * x, 1.42f, 0}, 1});
    k.push_back({S + "hand", S + "fore", {0.71f * x, 1.42f, 0}, 1});
    k.push_back({S + "finger1", S + "hand", {0.80f * x, 1.42f, 0}, 1});
    k.push_back({S + "finger2", S + "hand", {0.79f * x, 1.42f, 0.03f}, 1});
    k.push_back({S + "upleg", "hips", {0.09f * x, 0.93f, 0}, 1});
    k.push_back({S + "leg", S + "upleg", {0.09f * x, 0.50f, 0}, 1});
    k.push_back({S + "foot", S + "leg", {0.09f * x, 0.08f, 0}, 1});
    k.push_back({S + "toe", S + "foot", {0.09f * x, 0.02f, 0.13f}, 1});
    k.push_back({S + "toeEnd", S + "toe", {0.09f * x, 0.02f, 0.20f}, 0});
  }
  return k;
}

std::vector<RigBone> bonesNamed(const std::map<std::string, std::string>& names, std::vector<std::string>* keys = nullptr) {
  const auto ks = keySkeleton();
  std::map<std::string, int> index;
  std::vector<RigBone> bones;
  if (keys) keys->clear();
  for (const auto& k : ks) {
    index[k.key] = static_cast<int>(bones.size());
    RigBone b;
    auto it = names.find(k.key);
    b.name = it == names.end() ? "extra_" + k.key : it->second;
    b.parent = k.parent.empty() ? -1 : index[k.parent];
    b.position = k.pos;
    b.weight = k.weight;
    bones.push_back(b);
    if (keys) keys->push_back(k.key);
  }
  return bones;
}

// Key names from a pattern per key: "%s" is the side word.
std::map<std::string, std::string> sided(const std::map<std::string, std::string>& mid, const std::map<std::string, std::string>& limb,
                                         const std::string& left, const std::string& right) {
  std::map<std::string, std::string> out = mid;
  for (const auto& [key, pattern] : limb)
    for (int s : {0, 1}) {
      std::string n = pattern;
      const size_t p = n.find("%s");
      n.replace(p, 2, s == 0 ? left : right);
      out[(s == 0 ? "L" : "R") + key] = n;
    }
  return out;
}

// The joint -> key every mapping of keySkeleton() must give.
const std::map<Joint, std::string>& expectedKeys() {
  static const std::map<Joint, std::string> m = {
      {Joint::Pelvis, "hips"},   {Joint::Chest, "spine1"},  {Joint::Neck, "neck"},     {Joint::Head, "head"},
      {Joint::LShoulder, "Larm"}, {Joint::LElbow, "Lfore"}, {Joint::LWrist, "Lhand"}, {Joint::RShoulder, "Rarm"},
      {Joint::RElbow, "Rfore"},  {Joint::RWrist, "Rhand"},  {Joint::LHip, "Lupleg"},  {Joint::LKnee, "Lleg"},
      {Joint::LAnkle, "Lfoot"},  {Joint::LToe, "Ltoe"},     {Joint::RHip, "Rupleg"},  {Joint::RKnee, "Rleg"},
      {Joint::RAnkle, "Rfoot"},  {Joint::RToe, "Rtoe"}};
  return m;
}

void expectMapping(const RigMapping& m, const std::vector<std::string>& keys, bool sidesKnown = true) {
  for (const auto& [joint, key] : expectedKeys()) {
    ASSERT_GE(m.bone[jointIndex(joint)], 0) << jointName(joint);
    std::string want = key;
    if (!sidesKnown && jointSide(joint) != 0) {  // geometry: sides are settled by the importer, either is fine here
      const std::string got = keys[m.bone[jointIndex(joint)]];
      EXPECT_EQ(got.substr(1), key.substr(1)) << jointName(joint);
      continue;
    }
    EXPECT_EQ(keys[m.bone[jointIndex(joint)]], want) << jointName(joint);
  }
  // Folding.
  auto fold = [&](const std::string& key) {
    for (size_t i = 0; i < keys.size(); ++i)
      if (keys[i] == key) return m.foldedInto[i];
    return Joint::Pelvis;
  };
  EXPECT_EQ(fold("spine"), Joint::Pelvis);
  EXPECT_EQ(fold("spine2"), Joint::Chest);
  EXPECT_EQ(fold("Lclav"), Joint::Chest);
  EXPECT_EQ(fold("headEnd"), Joint::Head);
  if (sidesKnown) {
    EXPECT_EQ(fold("Lfinger1"), Joint::LWrist);
    EXPECT_EQ(fold("Rtoe"), Joint::RToe);
    EXPECT_EQ(fold("RtoeEnd"), Joint::RToe);
  }
}

}  // namespace

TEST(RigMappingNames, Mixamo) {
  expectNames(RigConvention::Mixamo, {
      {"mixamorig:Hips", BoneRole::Pelvis, 0},       {"mixamorig1:LeftUpLeg", BoneRole::Thigh, -1},
      {"mixamorig:RightLeg", BoneRole::Shin, 1},     {"mixamorig:LeftFoot", BoneRole::Foot, -1},
      {"mixamorig:LeftToeBase", BoneRole::Toe, -1},  {"mixamorig:Spine", BoneRole::Spine, 0},
      {"mixamorig:Spine1", BoneRole::Spine, 0},      {"mixamorig:Spine2", BoneRole::Spine, 0},
      {"mixamorig:Neck", BoneRole::Neck, 0},         {"mixamorig:Head", BoneRole::Head, 0},
      {"mixamorig:LeftShoulder", BoneRole::Clavicle, -1}, {"mixamorig:LeftArm", BoneRole::UpperArm, -1},
      {"mixamorig:RightForeArm", BoneRole::Forearm, 1}, {"mixamorig:LeftHand", BoneRole::Hand, -1},
      {"mixamorig12:RightHand", BoneRole::Hand, 1},  {"mixamorig_LeftArm", BoneRole::UpperArm, -1},
      {"mixamorig:LeftHandIndex1", BoneRole::None, 0}, {"mixamorig:HeadTop_End", BoneRole::None, 0},
      {"mixamorig:LeftToe_End", BoneRole::None, 0},
      // Ready Player Me: the same names without the prefix.
      {"Hips", BoneRole::Pelvis, 0}, {"LeftUpLeg", BoneRole::Thigh, -1}, {"RightToeBase", BoneRole::Toe, 1},
      {"LeftEye", BoneRole::None, 0}, {"Wolf3D_Body", BoneRole::None, 0},
  });
}

TEST(RigMappingNames, GameEngine) {
  expectNames(RigConvention::GameEngine, {
      {"pelvis", BoneRole::Pelvis, 0},   {"spine_01", BoneRole::Spine, 0},    {"spine_03", BoneRole::Spine, 0},
      {"neck_01", BoneRole::Neck, 0},    {"head", BoneRole::Head, 0},         {"clavicle_l", BoneRole::Clavicle, -1},
      {"upperarm_r", BoneRole::UpperArm, 1}, {"lowerarm_l", BoneRole::Forearm, -1}, {"hand_r", BoneRole::Hand, 1},
      {"thigh_l", BoneRole::Thigh, -1},  {"calf_r", BoneRole::Shin, 1},       {"foot_l", BoneRole::Foot, -1},
      {"ball_r", BoneRole::Toe, 1},      {"thigh_twist_01_l", BoneRole::None, 0}, {"index_01_l", BoneRole::None, 0},
      {"Root", BoneRole::None, 0},       {"ik_foot_l", BoneRole::None, 0},
  });
  EXPECT_EQ(parseBoneName("spine_02", RigConvention::GameEngine).index, 2);
}

TEST(RigMappingNames, KhronosSamples) {
  expectNames(RigConvention::KhronosSample, {
      {"Skeleton_torso_joint_1", BoneRole::Pelvis, 0},    {"torso_joint_3", BoneRole::Spine, 0},
      {"Skeleton_torso_joint_2", BoneRole::Spine, 0},     {"Skeleton_neck_joint_1", BoneRole::NeckChain, 0},
      {"neck_joint_2", BoneRole::NeckChain, 0},           {"Skeleton_arm_joint_L__4_", BoneRole::ArmChain, -1},
      {"Skeleton_arm_joint_R", BoneRole::ArmChain, 1},    {"Skeleton_arm_joint_R__3_", BoneRole::ArmChain, 1},
      {"arm_joint_L_1", BoneRole::ArmChain, -1},          {"leg_joint_L_5", BoneRole::LegChain, -1},
      {"leg_joint_R_1", BoneRole::LegChain, 1},           {"Cesium_Man", BoneRole::None, 0},
      {"Z_UP", BoneRole::None, 0},
  });
}

TEST(RigMappingNames, Generic) {
  expectNames(RigConvention::Generic, {
      {"Hips", BoneRole::Pelvis, 0},          {"pelvis", BoneRole::Pelvis, 0},        {"J_Bip_C_Hips", BoneRole::Pelvis, 0},
      {"Bip01 Pelvis", BoneRole::Pelvis, 0},  {"Spine", BoneRole::Spine, 0},          {"Chest", BoneRole::Spine, 0},
      {"UpperChest", BoneRole::Spine, 0},     {"spine.001", BoneRole::Spine, 0},      {"Neck", BoneRole::Neck, 0},
      {"NeckTwist01", BoneRole::Neck, 0},     {"head", BoneRole::Head, 0},            {"L_UpperLeg", BoneRole::Thigh, -1},
      {"thigh.L", BoneRole::Thigh, -1},       {"Thigh_L", BoneRole::Thigh, -1},       {"LeftUpperLeg", BoneRole::Thigh, -1},
      {"LeftUpLeg", BoneRole::Thigh, -1},     {"J_Bip_L_UpperLeg", BoneRole::Thigh, -1}, {"Bip01 L Thigh", BoneRole::Thigh, -1},
      {"Hip_R", BoneRole::Thigh, 1},          {"CC_Base_R_Calf", BoneRole::Shin, 1},  {"shin.R", BoneRole::Shin, 1},
      {"lowerleg_r", BoneRole::Shin, 1},      {"L_Knee", BoneRole::Shin, -1},         {"Leg_L", BoneRole::Leg, -1},
      {"LeftFoot", BoneRole::Foot, -1},       {"ankle_r", BoneRole::Foot, 1},         {"LeftToes", BoneRole::Toe, -1},
      {"toe.L", BoneRole::Toe, -1},           {"Bip01 L Toe0", BoneRole::Toe, -1},    {"J_Bip_R_ToeBase", BoneRole::Toe, 1},
      {"upper_arm.L", BoneRole::UpperArm, -1}, {"RightUpperArm", BoneRole::UpperArm, 1}, {"Bip01 R UpperArm", BoneRole::UpperArm, 1},
      {"L_Elbow", BoneRole::Forearm, -1},     {"forearm.R", BoneRole::Forearm, 1},    {"J_Bip_L_LowerArm", BoneRole::Forearm, -1},
      {"hand.L", BoneRole::Hand, -1},         {"LeftWrist", BoneRole::Hand, -1},      {"lefthand", BoneRole::Hand, -1},
      {"shoulder.L", BoneRole::Shoulder, -1}, {"J_Bip_L_Shoulder", BoneRole::Shoulder, -1}, {"clavicle_r", BoneRole::Clavicle, 1},
      {"Bip01 L Clavicle", BoneRole::Clavicle, -1},
      // Not joints.
      {"HeadTop_End", BoneRole::None, 0},     {"Head_end", BoneRole::None, 0},        {"LeftEye", BoneRole::None, 0},
      {"J_Sec_Hair1_01", BoneRole::None, 0},  {"upperarm_twist_01_l", BoneRole::None, 0}, {"Bone.001", BoneRole::None, 0},
      {"Root", BoneRole::None, 0},            {"LeftHandThumb2", BoneRole::None, 0},  {"Bip01", BoneRole::None, 0},
      {"ik_hand_gun", BoneRole::None, 0},
  });
}

TEST(RigMappingNames, VrmHumanBones) {
  const std::vector<NameCase> cases = {
      {"hips", BoneRole::Pelvis, 0},          {"spine", BoneRole::Spine, 0},          {"chest", BoneRole::Spine, 0},
      {"upperChest", BoneRole::Spine, 0},     {"neck", BoneRole::Neck, 0},            {"head", BoneRole::Head, 0},
      {"leftShoulder", BoneRole::Clavicle, -1}, {"leftUpperArm", BoneRole::UpperArm, -1}, {"rightLowerArm", BoneRole::Forearm, 1},
      {"leftHand", BoneRole::Hand, -1},       {"leftUpperLeg", BoneRole::Thigh, -1},  {"rightLowerLeg", BoneRole::Shin, 1},
      {"leftFoot", BoneRole::Foot, -1},       {"rightToes", BoneRole::Toe, 1},        {"leftThumbProximal", BoneRole::None, 0},
      {"leftEye", BoneRole::None, 0},         {"jaw", BoneRole::None, 0},
  };
  for (const auto& k : cases) {
    const BoneName b = parseVrmHumanBone(k.name);
    EXPECT_EQ(static_cast<int>(b.role), static_cast<int>(k.role)) << k.name;
    if (k.role != BoneRole::None) {
      EXPECT_EQ(b.side, k.side) << k.name;
    }
  }
}

// Whole skeletons: the same bones named in each convention map to the same joints.
TEST(RigMapping, EveryConventionMapsTheSameSkeleton) {
  struct Case {
    const char* convention;
    std::map<std::string, std::string> names;
  };
  const std::map<std::string, std::string> mixMid = {{"hips", "Hips"}, {"spine", "Spine"}, {"spine1", "Spine1"}, {"spine2", "Spine2"},
                                                     {"neck", "Neck"}, {"head", "Head"}, {"headEnd", "HeadTop_End"}};
  const std::map<std::string, std::string> mixLimb = {{"clav", "%sShoulder"}, {"arm", "%sArm"},   {"fore", "%sForeArm"},
                                                      {"hand", "%sHand"},      {"finger1", "%sHandMiddle1"}, {"finger2", "%sHandIndex1"},
                                                      {"upleg", "%sUpLeg"},    {"leg", "%sLeg"},   {"foot", "%sFoot"},
                                                      {"toe", "%sToeBase"},    {"toeEnd", "%sToe_End"}};
  auto prefixed = [](std::map<std::string, std::string> m, const std::string& p) {
    for (auto& [k, v] : m) v = p + v;
    return m;
  };
  std::vector<Case> cases = {
      {"mixamo", prefixed(sided(mixMid, mixLimb, "Left", "Right"), "mixamorig:")},
      {"readyplayerme", sided(mixMid, mixLimb, "Left", "Right")},
      {"game_engine", sided({{"hips", "pelvis"}, {"spine", "spine_01"}, {"spine1", "spine_02"}, {"spine2", "spine_03"},
                             {"neck", "neck_01"}, {"head", "head"}},
                            {{"clav", "clavicle_%s"}, {"arm", "upperarm_%s"}, {"fore", "lowerarm_%s"}, {"hand", "hand_%s"},
                             {"finger1", "middle_01_%s"}, {"finger2", "index_01_%s"}, {"upleg", "thigh_%s"}, {"leg", "calf_%s"},
                             {"foot", "foot_%s"}, {"toe", "ball_%s"}},
                            "l", "r")},
      {"khronos-sample", sided({{"hips", "torso_joint_1"}, {"spine1", "torso_joint_2"}, {"spine2", "torso_joint_3"},
                                {"neck", "neck_joint_1"}, {"head", "neck_joint_2"}},
                               {{"arm", "arm_joint_%s_1"}, {"fore", "arm_joint_%s_2"}, {"hand", "arm_joint_%s_3"},
                                {"upleg", "leg_joint_%s_1"}, {"leg", "leg_joint_%s_2"}, {"foot", "leg_joint_%s_3"},
                                {"toe", "leg_joint_%s_5"}},
                               "L", "R")},
      {"generic", sided({{"hips", "Hips"}, {"spine", "Spine"}, {"spine1", "Chest"}, {"spine2", "UpperChest"}, {"neck", "Neck"},
                         {"head", "Head"}},
                        {{"clav", "%sShoulder"}, {"arm", "%sUpperArm"}, {"fore", "%sLowerArm"}, {"hand", "%sHand"},
                         {"upleg", "%sUpperLeg"}, {"leg", "%sLowerLeg"}, {"foot", "%sFoot"}, {"toe", "%sToes"}},
                        "Left", "Right")},
      {"generic", sided({{"hips", "pelvis"}, {"spine", "spine"}, {"spine1", "spine.001"}, {"spine2", "chest"}, {"neck", "neck"},
                         {"head", "head"}},
                        {{"clav", "shoulder.%s"}, {"arm", "upper_arm.%s"}, {"fore", "forearm.%s"}, {"hand", "hand.%s"},
                         {"upleg", "thigh.%s"}, {"leg", "shin.%s"}, {"foot", "foot.%s"}, {"toe", "toe.%s"}},
                        "L", "R")},
      {"generic", sided({{"hips", "J_Bip_C_Hips"}, {"spine", "J_Bip_C_Spine"}, {"spine1", "J_Bip_C_Chest"},
                         {"spine2", "J_Bip_C_UpperChest"}, {"neck", "J_Bip_C_Neck"}, {"head", "J_Bip_C_Head"}},
                        {{"clav", "J_Bip_%s_Shoulder"}, {"arm", "J_Bip_%s_UpperArm"}, {"fore", "J_Bip_%s_LowerArm"},
                         {"hand", "J_Bip_%s_Hand"}, {"upleg", "J_Bip_%s_UpperLeg"}, {"leg", "J_Bip_%s_LowerLeg"},
                         {"foot", "J_Bip_%s_Foot"}, {"toe", "J_Bip_%s_ToeBase"}},
                        "L", "R")},
      {"generic", sided({{"hips", "Bip01 Pelvis"}, {"spine", "Bip01 Spine"}, {"spine1", "Bip01 Spine1"}, {"spine2", "Bip01 Spine2"},
                         {"neck", "Bip01 Neck"}, {"head", "Bip01 Head"}},
                        {{"clav", "Bip01 %s Clavicle"}, {"arm", "Bip01 %s UpperArm"}, {"fore", "Bip01 %s Forearm"},
                         {"hand", "Bip01 %s Hand"}, {"upleg", "Bip01 %s Thigh"}, {"leg", "Bip01 %s Calf"},
                         {"foot", "Bip01 %s Foot"}, {"toe", "Bip01 %s Toe0"}},
                        "L", "R")},
      // Bones named after their joints: "shoulder" is the upper arm here, "Leg" the thigh.
      {"generic", sided({{"hips", "pelvis"}, {"spine1", "spine"}, {"neck", "neck"}, {"head", "head"}},
                        {{"clav", "collar_%s"}, {"arm", "shoulder_%s"}, {"fore", "elbow_%s"}, {"hand", "wrist_%s"},
                         {"upleg", "leg_%s"}, {"leg", "knee_%s"}, {"foot", "ankle_%s"}, {"toe", "toe_%s"}},
                        "l", "r")},
  };
  for (const auto& c : cases) {
    SCOPED_TRACE(c.convention);
    std::vector<std::string> keys;
    const auto bones = bonesNamed(c.names, &keys);
    RigMapping m;
    ASSERT_TRUE(mapRig(bones, nullptr, &m).ok());
    EXPECT_EQ(m.convention, c.convention);
    EXPECT_TRUE(m.sidesFromNames);
    expectMapping(m, keys);
  }
}

TEST(RigMapping, VrmHumanoidMapWins) {
  std::vector<std::string> keys;
  const auto bones = bonesNamed({}, &keys);  // all "extra_*": names say nothing
  auto idx = [&](const std::string& k) { return int(std::find(keys.begin(), keys.end(), k) - keys.begin()); };
  HumanoidMap hm;
  hm.convention = "vrm1";
  for (const auto& [vrm, key] : std::vector<std::pair<std::string, std::string>>{
           {"hips", "hips"}, {"spine", "spine"}, {"chest", "spine1"}, {"upperChest", "spine2"}, {"neck", "neck"}, {"head", "head"},
           {"leftShoulder", "Lclav"}, {"leftUpperArm", "Larm"}, {"leftLowerArm", "Lfore"}, {"leftHand", "Lhand"},
           {"rightShoulder", "Rclav"}, {"rightUpperArm", "Rarm"}, {"rightLowerArm", "Rfore"}, {"rightHand", "Rhand"},
           {"leftUpperLeg", "Lupleg"}, {"leftLowerLeg", "Lleg"}, {"leftFoot", "Lfoot"}, {"leftToes", "Ltoe"},
           {"rightUpperLeg", "Rupleg"}, {"rightLowerLeg", "Rleg"}, {"rightFoot", "Rfoot"}, {"rightToes", "Rtoe"}})
    hm.bones.emplace_back(vrm, idx(key));
  RigMapping m;
  ASSERT_TRUE(mapRig(bones, &hm, &m).ok());
  EXPECT_EQ(m.convention, "vrm1");
  expectMapping(m, keys);
  // An incomplete map falls back to the next source (here the geometry).
  hm.bones.resize(5);
  ASSERT_TRUE(mapRig(bones, &hm, &m).ok());
  EXPECT_EQ(m.convention, "geometry");
}

TEST(RigMapping, GeometryWithoutNames) {
  std::vector<std::string> keys;
  auto bones = bonesNamed({}, &keys);
  for (size_t i = 0; i < bones.size(); ++i) bones[i].name = "Bone." + std::to_string(i);
  RigMapping m;
  ASSERT_TRUE(mapRig(bones, nullptr, &m).ok());
  EXPECT_EQ(m.convention, "geometry");
  EXPECT_FALSE(m.sidesFromNames);
  expectMapping(m, keys, false);
  // The same skeleton lying along +Z, in centimetres: the geometry does not care about the frame.
  for (auto& b : bones) b.position = glm::vec3(b.position.x, -b.position.z, b.position.y) * 100.0f;
  RigMapping lying;
  ASSERT_TRUE(mapRig(bones, nullptr, &lying).ok());
  EXPECT_EQ(lying.bone, m.bone);
}

TEST(RigMapping, SwapSides) {
  std::vector<std::string> keys;
  const auto bones = bonesNamed(sided({{"hips", "Hips"}, {"spine", "Spine"}, {"spine1", "Spine1"}, {"spine2", "Spine2"},
                                       {"neck", "Neck"}, {"head", "Head"}},
                                      {{"clav", "%sShoulder"}, {"arm", "%sArm"}, {"fore", "%sForeArm"}, {"hand", "%sHand"},
                                       {"upleg", "%sUpLeg"}, {"leg", "%sLeg"}, {"foot", "%sFoot"}, {"toe", "%sToeBase"}},
                                      "Left", "Right"),
                                &keys);
  RigMapping m;
  ASSERT_TRUE(mapRig(bones, nullptr, &m).ok());
  const RigMapping before = m;
  swapSides(bones, &m, true, false);
  EXPECT_EQ(m.bone[jointIndex(Joint::LShoulder)], before.bone[jointIndex(Joint::RShoulder)]);
  EXPECT_EQ(m.bone[jointIndex(Joint::LWrist)], before.bone[jointIndex(Joint::RWrist)]);
  EXPECT_EQ(m.bone[jointIndex(Joint::LHip)], before.bone[jointIndex(Joint::LHip)]);
  const int lfinger = int(std::find(keys.begin(), keys.end(), "Lfinger1") - keys.begin());
  EXPECT_EQ(m.foldedInto[lfinger], Joint::RWrist);
  EXPECT_EQ(mirrorJoint(Joint::LToe), Joint::RToe);
  EXPECT_EQ(mirrorJoint(Joint::Chest), Joint::Chest);
}

TEST(RigMapping, NotHumanoid) {
  // A chair's rig: root, seat, back, legs.
  std::vector<RigBone> chair = {{"Root", -1, {0, 0, 0}, 0},        {"Seat", 0, {0, 0.45f, 0}, 1},
                                {"Back", 1, {0, 0.45f, -0.2f}, 1}, {"Legs", 0, {0, 0.2f, 0}, 1}};
  RigMapping m;
  Status s = mapRig(chair, nullptr, &m);
  EXPECT_EQ(s.code, StatusCode::InvalidInput);
  EXPECT_NE(s.message.find("not a humanoid"), std::string::npos);
  // Names that lie (a knee above its hip) are not taken.
  std::vector<std::string> keys;
  auto bones = bonesNamed(sided({{"hips", "Hips"}, {"spine1", "Spine"}, {"neck", "Neck"}, {"head", "Head"}},
                                {{"arm", "%sArm"}, {"fore", "%sForeArm"}, {"hand", "%sHand"}, {"upleg", "%sLeg"},
                                 {"leg", "%sUpLeg"}, {"foot", "%sFoot"}},
                                "Left", "Right"),
                      &keys);
  EXPECT_FALSE(mapRigByNames(bones, RigConvention::Mixamo, &m));
  // A cycle.
  std::vector<RigBone> cyc = {{"a", 1, {}, 0}, {"b", 0, {}, 0}};
  EXPECT_EQ(mapRig(cyc, nullptr, &m).code, StatusCode::InvalidInput);
}
