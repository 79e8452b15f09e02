// Rig mapping: which bones of a source skeleton (Mixamo, Ready Player Me, VRM 0.x / 1.0, MPFB/Unreal
// game_engine, generic names, the Khronos sample figures, or no usable names at all) are our 18 joints
// (skeleton.h), and which of our joints every other source bone is folded into.
//
// Frame-free: bone positions may be in any units and with any up axis (the importer orients the body
// afterwards), so the geometric fallback works from the hierarchy and the relative positions only.
#pragma once
#include <array>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include <glm/glm.hpp>

#include "chairfit/body/skeleton.h"
#include "chairfit/core/status.h"

namespace chairfit {

// One bone of the source skeleton.
struct RigBone {
  std::string name;
  int parent = -1;        // index into the bone list of the nearest ancestor bone; -1 for a root
  glm::vec3 position{0};  // rest-pose position of the bone's head (the joint), file frame
  float weight = 0;       // total skin weight on the bone over all vertices (0: an end or helper bone)
};

// What a bone name says, before the skeleton is looked at as a whole.
enum class BoneRole : uint8_t {
  None = 0,   // not one of the roles below (fingers, eyes, twist and end bones, roots, props ...)
  Pelvis,     // hips
  Spine,      // a trunk bone between the pelvis and the neck (spine, chest, upper chest); the chest joint is chosen among them
  Neck,
  Head,
  Clavicle,   // folded into the chest (Mixamo's LeftShoulder is the clavicle)
  Shoulder,   // generic "Shoulder_L": the clavicle when the same side also has an upper-arm bone, else the upper arm
  UpperArm,   // -> l/r_shoulder (the glenohumeral joint)
  Forearm,    // -> l/r_elbow
  Hand,       // -> l/r_wrist
  Thigh,      // -> l/r_hip
  Shin,       // -> l/r_knee
  Foot,       // -> l/r_ankle
  Toe,        // -> l/r_toe
  Leg,        // generic "Leg_L": the thigh, unless the same side also has a thigh bone (then the shin, as in Mixamo)
  ArmChain,   // Khronos samples (arm_joint_L_1..3): shoulder, elbow, wrist in hierarchy order
  LegChain,   // Khronos samples (leg_joint_L_1..5): hip, knee, ankle, toe in hierarchy order
  NeckChain,  // Khronos samples (neck_joint_1..2): neck, head in hierarchy order
};

struct BoneName {
  BoneRole role = BoneRole::None;
  int side = 0;   // -1 the person's left, +1 right (as jointSide), 0 midline
  int index = 0;  // the number in the name (spine_02 -> 2, upperarm01 -> 1), 0 when none
};

// Naming conventions, in the order mapRig tries them.
enum class RigConvention : uint8_t {
  Mixamo,         // mixamorig:Hips, mixamorig1:LeftUpLeg ...; without the prefix: Ready Player Me
  GameEngine,     // MPFB/MakeHuman game_engine and the Unreal mannequin: pelvis, spine_01, thigh_l, calf_l, ball_l ...
  KhronosSample,  // CesiumMan / RiggedFigure: torso_joint_1, leg_joint_L_1, Skeleton_arm_joint_L__4_ ...
  Generic,        // word tokens in any case and separator style: Hips, Chest, L_UpperLeg, thigh.L, Thigh_L, J_Bip_L_UpperLeg, Bip01 L Thigh ...
};

// The role of one bone name in one convention (exact names for Mixamo, game_engine and the Khronos
// samples; word tokens for Generic). Names are compared case-insensitively.
BoneName parseBoneName(const std::string& name, RigConvention convention);

// The role of a VRM humanoid bone name ("hips", "leftUpperArm", "leftToes", ...; VRM 0.x and 1.0 share them).
BoneName parseVrmHumanBone(const std::string& vrmBone);

// A humanoid map given by the file (VRM 0.x extensions.VRM.humanoid.humanBones, VRM 1.0
// extensions.VRMC_vrm.humanoid.humanBones): VRM bone name -> index into the bone list.
struct HumanoidMap {
  std::string convention;                        // "vrm0" or "vrm1"
  std::vector<std::pair<std::string, int>> bones;
};

struct RigMapping {
  // "vrm1", "vrm0", "mixamo", "readyplayerme", "game_engine", "khronos-sample", "generic" or "geometry".
  std::string convention;
  // The source bone of each joint; -1 when the rig has no such bone (chest or neck without a bone in
  // between, toes missing): the importer estimates those positions.
  std::array<int, kJointCount> bone;
  // Per source bone: the joint its skin weight goes to (its own joint, else its nearest mapped ancestor's;
  // bones above or beside the pelvis go to the pelvis).
  std::vector<Joint> foldedInto;
  // Per source bone: true when it is one of the 18 joints.
  std::vector<bool> mapped;
  // False when left and right were not taken from names (geometry): the importer decides the sides
  // from the facing direction and calls swapSides() when needed.
  bool sidesFromNames = true;

  RigMapping() { bone.fill(-1); }
};

// Maps the skeleton: the file's humanoid map when given and complete, else the first naming convention
// that names the core joints (pelvis, head, both upper arms, forearms, hands, thighs, shins and feet),
// else the geometry. InvalidInput when none works (not a humanoid skeleton).
//
// Geometry (from the hierarchy and the rest positions, in any frame): the pelvis is the branching bone
// with two long, parallel child chains of similar length (the legs) and a third chain opposite to them
// that branches again into two mirrored chains (the arms) and one going on (the neck and head); bones
// without skin weight (end bones) are left out. Along a leg: the knee is the bone nearest half-way down
// from the hip to the lowest leg bone, the ankle the one nearest 92% of the way, the toe the next one.
// Along an arm: the shoulder is the first bone more than 6% of the skeleton's height off the trunk axis
// (so a clavicle is skipped), the wrist the first bone with several children (fingers), else the bone
// 0.8 upper-arm lengths past the elbow; the elbow is near 55% of shoulder-to-wrist. Along the head
// chain: the neck is the first bone, the head the most weighted one after it.
//
// The chest joint, in every convention, is the trunk bone between the pelvis and the neck nearest
// kChestFraction of the way up from the pelvis to the neck (the thoracolumbar junction, where the paper's
// chest-waist line lies; Mixamo Spine1, game_engine spine_03, VRM chest).
Status mapRig(const std::vector<RigBone>& bones, const HumanoidMap* humanoid, RigMapping* out);

// Where the chest joint lies between the pelvis and the neck joints, as a fraction of the way: the body
// model's chest joint is the MakeHuman game_engine rig's spine_03 head (joint-spine-2, ~T12/L1;
// tools/build_body_pack.py), 0.41 of the way in MPFB2's default rig (rig.game_engine.json: pelvis,
// spine_03 and neck_01 heads at 0.056, 0.277 and 0.596) and 0.36-0.45 (mean 0.42) on the calibrated
// bodies. The rigged importer (when a rig has no spine bone) and the scan rigger use the same definition.
constexpr float kChestFraction = 0.42f;

// Maps with one convention only (for tests and diagnostics); false when it does not name the core joints.
bool mapRigByNames(const std::vector<RigBone>& bones, RigConvention convention, RigMapping* out);
bool mapRigByHumanoid(const std::vector<RigBone>& bones, const HumanoidMap& humanoid, RigMapping* out);
bool mapRigByGeometry(const std::vector<RigBone>& bones, RigMapping* out);

// Exchanges left and right in the mapping (the arms, the legs or both) and recomputes foldedInto.
void swapSides(const std::vector<RigBone>& bones, RigMapping* mapping, bool arms = true, bool legs = true);

// The mirrored joint (l_knee <-> r_knee); midline joints map to themselves.
Joint mirrorJoint(Joint joint);

}  // namespace chairfit
