// The paper's 18-joint skeleton (Mao et al. 2021, Sec 4.2, Fig 3b; expanded from Chen et al.): a tree
// rooted at the pelvis with 17 rigid bones, hinge joints at the knees and elbows, and joint limits.
#pragma once
#include <array>
#include <cstdint>
#include <string>

#include <glm/glm.hpp>

namespace chairfit {

enum class Joint : uint8_t {
  Pelvis = 0, Chest, Neck, Head,
  LShoulder, LElbow, LWrist,
  RShoulder, RElbow, RWrist,
  LHip, LKnee, LAnkle, LToe,
  RHip, RKnee, RAnkle, RToe,
};
constexpr int kJointCount = 18;
constexpr int kBoneCount = 17;

// JSON names: "pelvis", "chest", "neck", "head", "l_shoulder", "l_elbow", "l_wrist", "r_shoulder", ...,
// "l_hip", "l_knee", "l_ankle", "l_toe", "r_hip", ...
const char* jointName(Joint joint);
bool parseJointName(const std::string& name, Joint* out);
// Parent in the tree; the pelvis (root) returns itself.
Joint jointParent(Joint joint);
inline int jointIndex(Joint j) { return static_cast<int>(j); }
inline Joint jointAt(int i) { return static_cast<Joint>(i); }
// The side of a limb joint: -1 left, +1 right, 0 on the midline. "Left" is the person's left (+X when
// the person faces +Z).
int jointSide(Joint joint);

// Rest positions of the 18 joints, metres, Y up, the body facing +Z.
using JointPositions = std::array<glm::vec3, kJointCount>;

// Limits of a joint's rotation relative to its parent bone, degrees, in the joint's anatomical frame
// (flexion about the medio-lateral axis, abduction about the antero-posterior axis, rotation about the
// bone). Knees and elbows are hinges: only flexion. Values and sources in skeleton.cpp.
struct JointLimits {
  float flexionMin = 0, flexionMax = 0;
  float abductionMin = 0, abductionMax = 0;
  float twistMin = 0, twistMax = 0;
  bool hinge = false;
};
const JointLimits& jointLimits(Joint joint);

}  // namespace chairfit
