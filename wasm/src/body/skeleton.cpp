// The 18-joint skeleton of Mao et al. 2021 (Sec 4.2, Fig 3b): names, tree and joint limits.
#include "chairfit/body/skeleton.h"

namespace chairfit {
namespace {

struct JointInfo {
  const char* name;
  Joint parent;
  int side;
};

constexpr JointInfo kJoints[kJointCount] = {
    {"pelvis", Joint::Pelvis, 0},        {"chest", Joint::Pelvis, 0},         {"neck", Joint::Chest, 0},
    {"head", Joint::Neck, 0},            {"l_shoulder", Joint::Chest, -1},    {"l_elbow", Joint::LShoulder, -1},
    {"l_wrist", Joint::LElbow, -1},      {"r_shoulder", Joint::Chest, 1},     {"r_elbow", Joint::RShoulder, 1},
    {"r_wrist", Joint::RElbow, 1},       {"l_hip", Joint::Pelvis, -1},        {"l_knee", Joint::LHip, -1},
    {"l_ankle", Joint::LKnee, -1},       {"l_toe", Joint::LAnkle, -1},        {"r_hip", Joint::Pelvis, 1},
    {"r_knee", Joint::RHip, 1},          {"r_ankle", Joint::RKnee, 1},        {"r_toe", Joint::RAnkle, 1},
};

// Active ranges of motion of healthy adults, degrees. Hip, knee, elbow, shoulder and ankle: AAOS
// (American Academy of Orthopaedic Surgeons, "Joint Motion: Method of Measuring and Recording", 1965),
// as tabulated in Norkin & White, "Measurement of Joint Motion" (4th ed., 2009), Table A-1. Spine
// (pelvis->chest, chest->neck) and neck: the same source's thoracolumbar and cervical ranges, split.
// Flexion is positive forward (hip and shoulder), knee flexion positive backward, elbow forward.
const JointLimits kLimits[kJointCount] = {
    /* pelvis (root, free) */ {-180, 180, -180, 180, -180, 180, false},
    /* chest  (trunk)      */ {-25, 80, -35, 35, -45, 45, false},
    /* neck                */ {-60, 45, -45, 45, -80, 80, false},
    /* head (end)          */ {0, 0, 0, 0, 0, 0, false},
    /* l_shoulder          */ {-60, 180, -30, 180, -90, 90, false},
    /* l_elbow (hinge)     */ {0, 150, 0, 0, 0, 0, true},
    /* l_wrist             */ {-70, 80, -20, 30, -80, 80, false},
    /* r_shoulder          */ {-60, 180, -30, 180, -90, 90, false},
    /* r_elbow (hinge)     */ {0, 150, 0, 0, 0, 0, true},
    /* r_wrist             */ {-70, 80, -20, 30, -80, 80, false},
    /* l_hip               */ {-30, 120, -20, 45, -45, 45, false},
    /* l_knee (hinge)      */ {0, 135, 0, 0, 0, 0, true},
    /* l_ankle             */ {-50, 20, -20, 35, -10, 10, false},
    /* l_toe (end)         */ {0, 0, 0, 0, 0, 0, false},
    /* r_hip               */ {-30, 120, -20, 45, -45, 45, false},
    /* r_knee (hinge)      */ {0, 135, 0, 0, 0, 0, true},
    /* r_ankle             */ {-50, 20, -20, 35, -10, 10, false},
    /* r_toe (end)         */ {0, 0, 0, 0, 0, 0, false},
};

}  // namespace

const char* jointName(Joint joint) { return kJoints[jointIndex(joint)].name; }

bool parseJointName(const std::string& name, Joint* out) {
  for (int i = 0; i < kJointCount; ++i)
    if (name == kJoints[i].name) { *out = jointAt(i); return true; }
  return false;
}

Joint jointParent(Joint joint) { return kJoints[jointIndex(joint)].parent; }
int jointSide(Joint joint) { return kJoints[jointIndex(joint)].side; }
const JointLimits& jointLimits(Joint joint) { return kLimits[jointIndex(joint)]; }

}  // namespace chairfit
