// Pose and forward kinematics (pose.h): hand-built skeletons with exact expectations, bone lengths kept
// under seeded random poses, hinge axes and joint angles on constructed limbs, joint-limit violations.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "chairfit/body/pose.h"

using namespace chairfit;

namespace {

constexpr float kPi = 3.14159265358979323846f;
float rad(float deg) { return deg * kPi / 180.0f; }
float deg(float r) { return r * 180.0f / kPi; }

// A standing test skeleton, metres, facing +Z, the person's left at +X, straight legs, arms hanging
// straight down, the feet pointing forward and down to the toes:
//
//              head  (0, 1.65)
//               |
//   r_sh ---- neck ---- l_sh      shoulders (-+0.18, 1.45), neck (0, 1.50)
//    |          |         |
//   r_el      chest      l_el     chest (0, 1.25), elbows (+-0.18, 1.17)
//    |          |         |
//   r_wr      pelvis     l_wr     pelvis (0, 0.95), wrists (+-0.18, 0.92)
//            /     \     (pelvis to hips)
//        r_hip     l_hip          hips (+-0.09, 0.92)
//          |         |
//        r_knee    l_knee         knees (+-0.09, 0.50)
//          |         |
//        r_ank     l_ank          ankles (+-0.09, 0.08), toes (+-0.09, 0.0, 0.15)
JointPositions standingSkeleton() {
  JointPositions j{};
  auto set = [&j](Joint joint, float x, float y, float z) { j[jointIndex(joint)] = glm::vec3(x, y, z); };
  set(Joint::Pelvis, 0, 0.95f, 0);
  set(Joint::Chest, 0, 1.25f, 0);
  set(Joint::Neck, 0, 1.50f, 0);
  set(Joint::Head, 0, 1.65f, 0);
  for (int side = -1; side <= 1; side += 2) {
    const float x = side < 0 ? 1.0f : -1.0f;  // left (side -1) at +X
    const bool left = side < 0;
    set(left ? Joint::LShoulder : Joint::RShoulder, 0.18f * x, 1.45f, 0);
    set(left ? Joint::LElbow : Joint::RElbow, 0.18f * x, 1.17f, 0);
    set(left ? Joint::LWrist : Joint::RWrist, 0.18f * x, 0.92f, 0);
    set(left ? Joint::LHip : Joint::RHip, 0.09f * x, 0.92f, 0);
    set(left ? Joint::LKnee : Joint::RKnee, 0.09f * x, 0.50f, 0);
    set(left ? Joint::LAnkle : Joint::RAnkle, 0.09f * x, 0.08f, 0);
    set(left ? Joint::LToe : Joint::RToe, 0.09f * x, 0.0f, 0.15f);
  }
  return j;
}

glm::vec3 at(const JointPositions& p, Joint j) { return p[jointIndex(j)]; }

void expectVecNear(const glm::vec3& a, const glm::vec3& b, float tol) {
  EXPECT_NEAR(a.x, b.x, tol);
  EXPECT_NEAR(a.y, b.y, tol);
  EXPECT_NEAR(a.z, b.z, tol);
}

glm::quat randomRotation(std::mt19937& rng, float maxDeg) {
  std::uniform_real_distribution<float> u(-1, 1);
  glm::vec3 axis;
  do axis = glm::vec3(u(rng), u(rng), u(rng));
  while (glm::length(axis) < 0.1f || glm::length(axis) > 1.0f);
  return glm::angleAxis(rad(maxDeg) * u(rng), glm::normalize(axis));
}

}  // namespace

TEST(Pose, ParentsPrecedeChildren) {
  EXPECT_EQ(jointParent(Joint::Pelvis), Joint::Pelvis);
  for (int j = 1; j < kJointCount; ++j) EXPECT_LT(jointIndex(jointParent(jointAt(j))), j) << jointName(jointAt(j));
  for (int j = 0; j < kJointCount; ++j) {
    const Joint c = boneChild(jointAt(j));
    if (c != jointAt(j)) {
      EXPECT_EQ(jointParent(c), jointAt(j)) << jointName(jointAt(j));
    }
  }
  EXPECT_EQ(boneChild(Joint::Head), Joint::Head);
  EXPECT_EQ(boneChild(Joint::LWrist), Joint::LWrist);
  EXPECT_EQ(boneChild(Joint::LKnee), Joint::LAnkle);
}

TEST(Pose, RestPoseReproducesRestJointsExactly) {
  const JointPositions rest = standingSkeleton();
  JointPositions posed;
  JointRotations global;
  forwardKinematics(rest, restPose(), &posed, &global);
  for (int j = 0; j < kJointCount; ++j) {
    EXPECT_EQ(posed[j].x, rest[j].x);
    EXPECT_EQ(posed[j].y, rest[j].y);
    EXPECT_EQ(posed[j].z, rest[j].z);
    EXPECT_EQ(global[j].w, 1.0f);
    EXPECT_EQ(global[j].x, 0.0f);
  }
  const BodyFrame f = bodyFrame(rest);
  expectVecNear(f.left, {1, 0, 0}, 1e-7f);
  expectVecNear(f.up, {0, 1, 0}, 1e-7f);
  expectVecNear(f.forward, {0, 0, 1}, 1e-7f);
}

// The left leg as a 2-bone chain, seen from the person's left (+X towards the viewer):
//
//   rest            hip flexed 90          + knee flexed 90 (seated)
//   hip o           hip o---o---o          hip o---o knee
//       |               knee   ankle               |
//  knee o                                          o ankle
//       |
// ankle o           (+Z = forward is to the right, +Y up)
TEST(Pose, TwoBoneLegChainExact) {
  const JointPositions rest = standingSkeleton();
  Pose pose;
  pose.local[jointIndex(Joint::LHip)] = glm::angleAxis(rad(-90), glm::vec3(1, 0, 0));
  JointPositions posed;
  forwardKinematics(rest, pose, &posed, nullptr);
  expectVecNear(at(posed, Joint::LHip), {0.09f, 0.92f, 0}, 1e-6f);
  expectVecNear(at(posed, Joint::LKnee), {0.09f, 0.92f, 0.42f}, 1e-6f);
  expectVecNear(at(posed, Joint::LAnkle), {0.09f, 0.92f, 0.84f}, 1e-6f);
  EXPECT_NEAR(jointAngleDeg(rest, pose, JointAngle::LHipFlexion), 90.0f, 1e-4f);
  EXPECT_NEAR(jointAngleDeg(rest, pose, JointAngle::LKneeFlexion), 0.0f, 1e-4f);

  pose.local[jointIndex(Joint::LKnee)] = hingeLocalRotation(rest, Joint::LKnee, 90);
  forwardKinematics(rest, pose, &posed, nullptr);
  expectVecNear(at(posed, Joint::LKnee), {0.09f, 0.92f, 0.42f}, 1e-6f);
  expectVecNear(at(posed, Joint::LAnkle), {0.09f, 0.50f, 0.42f}, 1e-6f);
  EXPECT_NEAR(jointAngleDeg(rest, pose, JointAngle::LKneeFlexion), 90.0f, 1e-4f);
  // The right leg and the rest of the body did not move.
  expectVecNear(at(posed, Joint::RAnkle), at(rest, Joint::RAnkle), 0);
  expectVecNear(at(posed, Joint::Head), at(rest, Joint::Head), 0);

  // Root translation moves everything by the same vector.
  pose.rootTranslation = glm::vec3(0.1f, -0.2f, 0.3f);
  JointPositions moved;
  forwardKinematics(rest, pose, &moved, nullptr);
  for (int j = 0; j < kJointCount; ++j) expectVecNear(moved[j], posed[j] + pose.rootTranslation, 1e-6f);
}

TEST(Pose, ForwardKinematicsKeepsBoneLengthsAndComposesRotationsSeed20261213) {
  const JointPositions rest = standingSkeleton();
  std::mt19937 rng(20261213u);
  std::uniform_real_distribution<float> u(-1, 1);
  for (int trial = 0; trial < 200; ++trial) {
    Pose pose;
    pose.rootTranslation = glm::vec3(u(rng), u(rng), u(rng));
    for (int j = 0; j < kJointCount; ++j) {
      pose.local[j] = randomRotation(rng, 180);
      if (trial % 2) pose.local[j] = pose.local[j] * 3.0f;  // unnormalised input is normalised
    }
    JointPositions posed;
    JointRotations global;
    forwardKinematics(rest, pose, &posed, &global);
    expectVecNear(posed[0], rest[0] + pose.rootTranslation, 1e-6f);
    for (int j = 1; j < kJointCount; ++j) {
      const int p = jointIndex(jointParent(jointAt(j)));
      const float restLen = glm::length(rest[j] - rest[p]);
      EXPECT_NEAR(glm::length(posed[j] - posed[p]), restLen, 2e-6f) << "trial " << trial << " " << jointName(jointAt(j));
      // q_j = the product of the rotations of j and its ancestors (eq. 1), root first.
      glm::quat q = glm::normalize(pose.local[j]);
      for (int a = p;; a = jointIndex(jointParent(jointAt(a)))) {
        q = glm::normalize(pose.local[a]) * q;
        if (a == 0) break;
      }
      EXPECT_NEAR(std::fabs(glm::dot(q, global[j])), 1.0f, 1e-5f) << jointName(jointAt(j));
      // The bone is the rest bone turned by the parent's global rotation.
      expectVecNear(posed[j] - posed[p], global[p] * (rest[j] - rest[p]), 2e-6f);
    }
  }
}

TEST(Pose, DegenerateRotationsCountAsIdentity) {
  const JointPositions rest = standingSkeleton();
  Pose pose;
  pose.local[jointIndex(Joint::LHip)] = glm::quat(0, 0, 0, 0);
  pose.local[jointIndex(Joint::Chest)] = glm::quat(std::nanf(""), 0, 0, 0);
  JointPositions posed;
  forwardKinematics(rest, pose, &posed, nullptr);
  for (int j = 0; j < kJointCount; ++j) expectVecNear(posed[j], rest[j], 0);
}

TEST(Pose, RotationBetweenDirections) {
  const glm::vec3 from(0, -2, 0), to(0, 0, 5);
  const glm::quat q = rotationBetween(from, to);
  expectVecNear(q * glm::vec3(0, -1, 0), {0, 0, 1}, 1e-6f);
  EXPECT_NEAR(deg(glm::angle(q)), 90.0f, 1e-4f);
  // Opposite directions: a half turn about a perpendicular axis.
  const glm::quat h = rotationBetween(glm::vec3(1, 0, 0), glm::vec3(-3, 0, 0));
  expectVecNear(h * glm::vec3(1, 0, 0), {-1, 0, 0}, 1e-6f);
  // Equal directions and zero vectors: identity.
  EXPECT_NEAR(rotationBetween(glm::vec3(0, 1, 1), glm::vec3(0, 2, 2)).w, 1.0f, 1e-7f);
  EXPECT_EQ(rotationBetween(glm::vec3(0), glm::vec3(1, 0, 0)).w, 1.0f);
}

TEST(Pose, AimLocalRotationPointsTheBone) {
  const JointPositions rest = standingSkeleton();
  Pose pose;
  pose.local[jointIndex(Joint::Pelvis)] = glm::angleAxis(rad(30), glm::vec3(0, 1, 0));  // turned pelvis
  JointPositions posed;
  JointRotations global;
  forwardKinematics(rest, pose, &posed, &global);
  const glm::vec3 dir = glm::normalize(glm::vec3(0.2f, -0.1f, 1.0f));
  pose.local[jointIndex(Joint::LHip)] = aimLocalRotation(rest, global, Joint::LHip, dir);
  forwardKinematics(rest, pose, &posed, &global);
  expectVecNear(glm::normalize(at(posed, Joint::LKnee) - at(posed, Joint::LHip)), dir, 1e-6f);
  EXPECT_EQ(aimLocalRotation(rest, global, Joint::Head, dir).w, 1.0f);  // a leaf has no bone
}

TEST(Pose, HingeAxesOfStraightLimbsUseTheLeftRightAxis) {
  const JointPositions rest = standingSkeleton();
  expectVecNear(hingeAxis(rest, Joint::LKnee), {1, 0, 0}, 1e-6f);
  expectVecNear(hingeAxis(rest, Joint::RKnee), {1, 0, 0}, 1e-6f);
  expectVecNear(hingeAxis(rest, Joint::LElbow), {-1, 0, 0}, 1e-6f);
  expectVecNear(hingeAxis(rest, Joint::RElbow), {-1, 0, 0}, 1e-6f);
  // Flexion swings the shank back and the forearm forward.
  Pose pose;
  pose.local[jointIndex(Joint::LKnee)] = hingeLocalRotation(rest, Joint::LKnee, 90);
  pose.local[jointIndex(Joint::RElbow)] = hingeLocalRotation(rest, Joint::RElbow, 90);
  JointPositions posed;
  forwardKinematics(rest, pose, &posed, nullptr);
  expectVecNear(at(posed, Joint::LAnkle), at(rest, Joint::LKnee) + glm::vec3(0, 0, -0.42f), 1e-6f);
  expectVecNear(at(posed, Joint::RWrist), at(rest, Joint::RElbow) + glm::vec3(0, 0, 0.25f), 1e-6f);
  EXPECT_NEAR(jointAngleDeg(rest, pose, JointAngle::RElbowFlexion), 90.0f, 1e-4f);
  EXPECT_NEAR(jointAngleDeg(rest, pose, JointAngle::LElbowFlexion), 0.0f, 1e-4f);
}

// T-pose arms (along the left-right axis): the axis that swings the forearm forward.
//        r_wr -- r_el -- r_sh  ...  l_sh -- l_el -- l_wr      (seen from the front; +X to the right)
TEST(Pose, HingeAxesOfTPoseArms) {
  JointPositions rest = standingSkeleton();
  rest[jointIndex(Joint::LElbow)] = glm::vec3(0.46f, 1.45f, 0);
  rest[jointIndex(Joint::LWrist)] = glm::vec3(0.71f, 1.45f, 0);
  rest[jointIndex(Joint::RElbow)] = glm::vec3(-0.46f, 1.45f, 0);
  rest[jointIndex(Joint::RWrist)] = glm::vec3(-0.71f, 1.45f, 0);
  expectVecNear(hingeAxis(rest, Joint::LElbow), {0, -1, 0}, 1e-6f);
  expectVecNear(hingeAxis(rest, Joint::RElbow), {0, 1, 0}, 1e-6f);
  Pose pose;
  pose.local[jointIndex(Joint::LElbow)] = hingeLocalRotation(rest, Joint::LElbow, 90);
  JointPositions posed;
  forwardKinematics(rest, pose, &posed, nullptr);
  expectVecNear(at(posed, Joint::LWrist), glm::vec3(0.46f, 1.45f, 0.25f), 1e-6f);
  // The T-pose arm is abducted 90 degrees: within the shoulder's limits.
  EXPECT_NEAR(anatomicalAnglesDeg(rest, Joint::LShoulder, glm::quat(1, 0, 0, 0)).abduction, 90.0f, 1e-3f);
  EXPECT_EQ(jointLimitViolationsDeg(rest, pose)[jointIndex(Joint::LShoulder)], 0.0f);
}

// A rest knee bent 20 degrees (the ankle behind the knee): the triangle hip-knee-ankle gives the axis,
// and the rest reads 20 degrees of flexion. Seen from the left:
//   hip o
//       |
//  knee o
//        \  20 deg
//         o ankle (behind)
TEST(Pose, HingeAxisFromABentRestTriangle) {
  JointPositions rest = standingSkeleton();
  const glm::vec3 knee = at(rest, Joint::LKnee);
  rest[jointIndex(Joint::LAnkle)] = knee + 0.42f * glm::vec3(0, -std::cos(rad(20)), -std::sin(rad(20)));
  expectVecNear(hingeAxis(rest, Joint::LKnee), {1, 0, 0}, 1e-6f);
  EXPECT_NEAR(jointAngleDeg(rest, restPose(), JointAngle::LKneeFlexion), 20.0f, 1e-3f);
  // Setting 90 degrees rotates the shank by 70 about the knee.
  Pose pose;
  pose.local[jointIndex(Joint::LKnee)] = hingeLocalRotation(rest, Joint::LKnee, 90);
  EXPECT_NEAR(deg(glm::angle(pose.local[jointIndex(Joint::LKnee)])), 70.0f, 1e-3f);
  EXPECT_NEAR(jointAngleDeg(rest, pose, JointAngle::LKneeFlexion), 90.0f, 1e-3f);

  // A bent elbow in an oblique plane: the axis is the triangle's normal (perpendicular to both bones).
  rest[jointIndex(Joint::RWrist)] = at(rest, Joint::RElbow) + 0.25f * glm::normalize(glm::vec3(-0.2f, -0.7f, 0.6f));
  const glm::vec3 a = hingeAxis(rest, Joint::RElbow);
  const glm::vec3 upper = at(rest, Joint::RElbow) - at(rest, Joint::RShoulder);
  const glm::vec3 fore = at(rest, Joint::RWrist) - at(rest, Joint::RElbow);
  EXPECT_NEAR(glm::dot(a, upper), 0.0f, 1e-6f);
  EXPECT_NEAR(glm::dot(a, fore), 0.0f, 1e-6f);
  EXPECT_NEAR(jointAngleDeg(rest, restPose(), JointAngle::RElbowFlexion), deg(std::acos(0.7f / glm::length(glm::vec3(-0.2f, -0.7f, 0.6f)))), 1e-3f);
}

TEST(Pose, HingeAxisIgnoresSidewaysAndBackwardRestBends) {
  JointPositions rest = standingSkeleton();
  const glm::vec3 knee = at(rest, Joint::LKnee);
  // Hyperextended 10 degrees (ankle in front): same plane, anatomical orientation, reads -10.
  rest[jointIndex(Joint::LAnkle)] = knee + 0.42f * glm::vec3(0, -std::cos(rad(10)), std::sin(rad(10)));
  expectVecNear(hingeAxis(rest, Joint::LKnee), {1, 0, 0}, 1e-6f);
  EXPECT_NEAR(jointAngleDeg(rest, restPose(), JointAngle::LKneeFlexion), -10.0f, 1e-3f);
  // Knock-kneed 8 degrees (a sideways bend): not a hinge plane; the left-right axis stays.
  rest[jointIndex(Joint::LAnkle)] = knee + 0.42f * glm::vec3(-std::sin(rad(8)), -std::cos(rad(8)), 0);
  expectVecNear(hingeAxis(rest, Joint::LKnee), {1, 0, 0}, 1e-6f);
}

TEST(Pose, TrunkRecline) {
  const JointPositions rest = standingSkeleton();
  EXPECT_NEAR(jointAngleDeg(rest, restPose(), JointAngle::TrunkRecline), 0.0f, 1e-5f);
  // The whole trunk tipped back 20 degrees about the pelvis (a rotation about +X by -20 tips +Y to -Z).
  Pose pose;
  pose.local[jointIndex(Joint::Pelvis)] = glm::angleAxis(rad(-20), glm::vec3(1, 0, 0));
  EXPECT_NEAR(jointAngleDeg(rest, pose, JointAngle::TrunkRecline), 20.0f, 1e-3f);
  // Only the chest tipped back 20: the pelvis->neck line leans atan2(0.25 sin 20, 0.30 + 0.25 cos 20).
  Pose chest;
  chest.local[jointIndex(Joint::Chest)] = glm::angleAxis(rad(-20), glm::vec3(1, 0, 0));
  const float expected = deg(std::atan2(0.25f * std::sin(rad(20)), 0.30f + 0.25f * std::cos(rad(20))));
  EXPECT_NEAR(jointAngleDeg(rest, chest, JointAngle::TrunkRecline), expected, 1e-3f);
  EXPECT_NEAR(anatomicalAnglesDeg(rest, Joint::Chest, chest.local[jointIndex(Joint::Chest)]).flexion, -20.0f, 1e-3f);
  // Leaning forward is negative; turning the whole body about the vertical changes nothing.
  chest.local[jointIndex(Joint::Chest)] = glm::angleAxis(rad(15), glm::vec3(1, 0, 0));
  chest.local[jointIndex(Joint::Pelvis)] = glm::angleAxis(rad(70), glm::vec3(0, 1, 0));
  const float fwd = deg(std::atan2(0.25f * std::sin(rad(15)), 0.30f + 0.25f * std::cos(rad(15))));
  EXPECT_NEAR(jointAngleDeg(rest, chest, JointAngle::TrunkRecline), -fwd, 1e-3f);
}

TEST(Pose, RestPoseIsWithinJointLimits) {
  const JointPositions rest = standingSkeleton();
  const auto v = jointLimitViolationsDeg(rest, restPose());
  for (int j = 0; j < kJointCount; ++j) EXPECT_NEAR(v[j], 0.0f, 1e-4f) << jointName(jointAt(j));
}

TEST(Pose, JointLimitViolations) {
  const JointPositions rest = standingSkeleton();
  auto violation = [&rest](Joint j, const glm::quat& q) {
    Pose pose;
    pose.local[jointIndex(j)] = q;
    return jointLimitViolationsDeg(rest, pose)[jointIndex(j)];
  };
  const glm::vec3 X(1, 0, 0), Y(0, 1, 0), Z(0, 0, 1);
  // Knee (hinge 0..135): 150 flexion, 10 hyperextension, 20 twist about the shank.
  EXPECT_NEAR(violation(Joint::LKnee, hingeLocalRotation(rest, Joint::LKnee, 150)), 15.0f, 1e-3f);
  EXPECT_NEAR(violation(Joint::LKnee, hingeLocalRotation(rest, Joint::LKnee, -10)), 10.0f, 1e-3f);
  EXPECT_NEAR(violation(Joint::LKnee, hingeLocalRotation(rest, Joint::LKnee, 100)), 0.0f, 1e-3f);
  EXPECT_NEAR(violation(Joint::LKnee, glm::angleAxis(rad(20), Y)), 20.0f, 1e-3f);
  EXPECT_NEAR(violation(Joint::LKnee, glm::angleAxis(rad(12), Z)), 12.0f, 1e-3f);  // varus/valgus
  // Hip (flexion -30..120, abduction -20..45): 130 flexion; 60 abduction (left thigh out to +X).
  EXPECT_NEAR(violation(Joint::LHip, glm::angleAxis(rad(-130), X)), 10.0f, 1e-3f);
  EXPECT_NEAR(violation(Joint::LHip, glm::angleAxis(rad(-90), X)), 0.0f, 1e-3f);
  EXPECT_NEAR(violation(Joint::LHip, glm::angleAxis(rad(60), Z)), 15.0f, 1e-3f);
  EXPECT_NEAR(violation(Joint::RHip, glm::angleAxis(rad(-60), Z)), 15.0f, 1e-3f);  // right thigh out to -X
  EXPECT_NEAR(violation(Joint::LHip, glm::angleAxis(rad(-60), Z)), 40.0f, 1e-3f);  // 60 adduction
  EXPECT_NEAR(violation(Joint::LHip, glm::angleAxis(rad(55), Y)), 10.0f, 1e-3f);   // twist 55
  // Shoulder: 70 extension (arm back) against -60.
  EXPECT_NEAR(violation(Joint::LShoulder, glm::angleAxis(rad(70), X)), 10.0f, 1e-3f);
  // Ankle: plantarflexion 60 against 50; inversion 45 against 35 (left: a roll of -45 about the foot).
  const glm::vec3 foot = glm::normalize(at(rest, Joint::LToe) - at(rest, Joint::LAnkle));
  EXPECT_NEAR(violation(Joint::LAnkle, glm::angleAxis(rad(60), X)), 10.0f, 1e-3f);
  EXPECT_NEAR(violation(Joint::LAnkle, glm::angleAxis(rad(-45), foot)), 10.0f, 1e-3f);
  EXPECT_NEAR(violation(Joint::LAnkle, glm::angleAxis(rad(-30), foot)), 0.0f, 1e-3f);
  EXPECT_NEAR(violation(Joint::RAnkle, glm::angleAxis(rad(45), foot)), 10.0f, 1e-3f);
  // Wrist: ulnar deviation 40 against 30 (left hand towards the midline, -X).
  EXPECT_NEAR(violation(Joint::LWrist, glm::angleAxis(rad(-40), Z)), 10.0f, 1e-3f);
  // Leaves allow nothing.
  EXPECT_NEAR(violation(Joint::Head, glm::angleAxis(rad(10), X)), 10.0f, 1e-3f);
  // Two axes at once: the norm of the excesses.
  const glm::quat both = glm::angleAxis(rad(-130), X) * glm::angleAxis(rad(55), Y);
  EXPECT_NEAR(violation(Joint::LHip, both), std::sqrt(200.0f), 0.05f);
}

TEST(Pose, ConstrainToHingeKeepsOnlyTheHingeRotation) {
  const JointPositions rest = standingSkeleton();
  const glm::quat hinge = hingeLocalRotation(rest, Joint::RKnee, 75);
  const glm::quat off = glm::angleAxis(rad(10), glm::vec3(0, 1, 0)) * hinge * glm::angleAxis(rad(-8), glm::vec3(0, 0, 1));
  Pose pose;
  pose.local[jointIndex(Joint::RKnee)] = off;
  EXPECT_GT(jointLimitViolationsDeg(rest, pose)[jointIndex(Joint::RKnee)], 5.0f);
  pose.local[jointIndex(Joint::RKnee)] = constrainToHinge(rest, Joint::RKnee, off);
  EXPECT_NEAR(jointLimitViolationsDeg(rest, pose)[jointIndex(Joint::RKnee)], 0.0f, 1e-3f);
  EXPECT_NEAR(std::fabs(glm::dot(constrainToHinge(rest, Joint::RKnee, hinge), hinge)), 1.0f, 1e-6f);
  // The flexion survives (to first order the off-hinge parts do not change it).
  EXPECT_NEAR(jointAngleDeg(rest, pose, JointAngle::RKneeFlexion), 75.0f, 1.5f);
  // A half turn about an axis perpendicular to the hinge: identity.
  EXPECT_NEAR(constrainToHinge(rest, Joint::RKnee, glm::angleAxis(kPi, glm::vec3(0, 1, 0))).w, 1.0f, 1e-6f);
}
