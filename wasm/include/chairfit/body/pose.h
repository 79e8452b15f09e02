// Poses of the 18-joint skeleton (skeleton.h) and their forward kinematics, after Mao et al. 2021,
// Sec 4.2: rigid bones (constraint (2): only rotations, plus one global translation of the root), global
// rotations q_j = the product of the rotations of joint j and all its ancestors (eq. 1), hinge knees and
// elbows moving in the plane of their rest triangle (constraint (3), Fig 3b middle), and joint limits.
//
// Conventions (all metres, Y up, the body facing +Z at rest, "left" = the person's left = +X):
// - A joint's local rotation is relative to its rest orientation (the rest pose has every rotation
//   identity) and is expressed in its parent's rotated frame, so
//       global[j] = global[parent(j)] * local[j],     global[pelvis] = local[pelvis].
// - A joint's rotation turns the bone(s) that start at it about the joint: the l_hip rotation turns the
//   thigh about the hip; the l_knee position depends only on the rotations of its ancestors.
//       posed[pelvis] = rest[pelvis] + rootTranslation
//       posed[j]      = posed[parent] + global[parent] * (rest[j] - rest[parent])
// - The "bone of joint j" is the segment from j to boneChild(j) (pelvis->chest, chest->neck,
//   shoulder->elbow, hip->knee, ankle->toe, ...). The leaves (head, wrists, toes) have no bone of their
//   own: their segment (skull, hand, toes) is taken to continue the parent bone.
#pragma once
#include <array>

#include <glm/glm.hpp>
#include <glm/gtc/quaternion.hpp>

#include "chairfit/body/skeleton.h"

namespace chairfit {

using JointRotations = std::array<glm::quat, kJointCount>;

// All identity.
JointRotations identityRotations();

struct Pose {
  glm::vec3 rootTranslation{0.0f};          // pelvis displacement from its rest position, metres
  JointRotations local = identityRotations();  // per joint, relative to rest, in the parent's frame
};

// Every rotation identity, no translation: forwardKinematics returns the rest joints exactly.
Pose restPose();

// Posed joint positions and global rotations (eq. 1's q_j). Either output may be null. Local rotations
// are normalised first (a zero or non-finite quaternion counts as identity). Computed in displacement
// form (posed = rest + accumulated displacement) so the rest pose reproduces `rest` bit for bit.
// Every bone keeps its rest length (to float rounding). Cost: 18 quaternion products.
void forwardKinematics(const JointPositions& rest, const Pose& pose, JointPositions* posed,
                       JointRotations* global);

// The joint at the far end of joint j's bone (see the conventions above); leaves return themselves.
Joint boneChild(Joint joint);

// The body's axes from joint positions: `left` from the right hip to the left hip (the shoulders if
// the hips coincide), `up` from the pelvis to the chest made perpendicular to `left`, and
// forward = cross(left, up). Orthonormal and right-handed; for a rest skeleton +X, +Y, +Z. For posed
// joints this is the pelvis frame: global[pelvis] applied to the rest frame.
struct BodyFrame {
  glm::vec3 left{1, 0, 0};
  glm::vec3 up{0, 1, 0};
  glm::vec3 forward{0, 0, 1};
};
BodyFrame bodyFrame(const JointPositions& joints);

// The shortest-arc unit rotation taking direction `from` onto direction `to` (neither need be unit).
// Opposite directions turn 180 degrees about an axis perpendicular to `from`; a zero vector gives
// identity.
glm::quat rotationBetween(glm::vec3 from, glm::vec3 to);

// The local rotation of `joint` that points its bone (joint -> boneChild(joint)) along the world
// direction `direction`, given the global rotations of the current pose (forwardKinematics; only the
// parent's is used, so re-run it after changing an ancestor). The shortest arc from the rest bone, so
// it adds no twist about the bone. Not hinge-aware: for knees and elbows use hingeLocalRotation.
// Leaves return identity.
glm::quat aimLocalRotation(const JointPositions& rest, const JointRotations& global, Joint joint,
                           glm::vec3 direction);

// True for the knees and elbows (jointLimits(j).hinge).
bool isHingeJoint(Joint joint);

// The unit hinge axis of a knee or elbow in the rest frame, oriented so that a positive rotation about
// it is flexion (the shank swings backward, the forearm forward). For a rest limb bent 5 degrees or
// more, in a plane within 30 degrees of the anatomical one, it is the normal of the rest triangle
// (hip-knee-ankle, shoulder-elbow-wrist: the paper's four triangle planes), so the hinge plane is the
// triangle's plane. Otherwise the triangle says little (a straight limb has no normal; a bend that is
// mostly sideways is a joint-placement error) and the axis is anatomical: the body's left-right axis
// made perpendicular to the limb (knee +left, elbow -left), turning smoothly into the axis that swings
// the forearm forward when the arm lies along the left-right axis (T-pose). In between (bends of 1-5
// degrees, planes 30-60 degrees off) the two are blended, so the axis varies continuously with the
// rest joints. Always perpendicular to the proximal bone. A rest limb bent the wrong way
// (hyperextended) keeps its plane but takes the anatomical orientation. Non-hinge joints return
// bodyFrame(rest).left.
glm::vec3 hingeAxis(const JointPositions& rest, Joint hinge);

// The local rotation of a knee or elbow about its hingeAxis that gives it `flexionDeg` of flexion
// (0 = straight), whatever its rest bend. Non-hinge joints return identity.
glm::quat hingeLocalRotation(const JointPositions& rest, Joint hinge, float flexionDeg);

// The pure hinge rotation nearest to `local` for a knee or elbow: its twist part about hingeAxis (the
// swing-twist decomposition), which drops any abduction and twist about the bone: the paper's
// constraint (3). A half turn about an axis perpendicular to the hinge has no nearest one and gives
// identity. Non-hinge joints return `local` normalised.
glm::quat constrainToHinge(const JointPositions& rest, Joint hinge, const glm::quat& local);

// Named joint angles of a posed body, degrees, from their anatomical zero (not from the rest pose).
enum class JointAngle {
  LKneeFlexion, RKneeFlexion,    // in the hinge plane: the rest bend (thigh hip->knee to shank
  LElbowFlexion, RElbowFlexion,  //   knee->ankle, seen along hingeAxis) plus the local rotation's angle
                                 //   about hingeAxis. 0 straight, + flexed, - hyperextended; for a pure
                                 //   hinge motion it is the geometric thigh-shank angle.
                                 //   Equal to anatomicalAnglesDeg(knee/elbow).flexion.
  LHipFlexion, RHipFlexion,      // thigh relative to the pelvis in the pelvis's sagittal plane:
                                 //   atan2(thigh . forward, thigh . -up) in the pelvis frame (bodyFrame);
                                 //   0 standing, 90 thigh level when seated, - extension.
  TrunkRecline,                  // the pelvis->neck line from the world vertical (+Y), seen in the
                                 //   vertical plane perpendicular to the pelvis's left axis: 0 upright,
                                 //   + leaning back (reclined), - leaning forward. Depends on the pelvis
                                 //   and chest rotations, not on the root translation.
};
float jointAngleDeg(const JointPositions& rest, const Pose& pose, JointAngle angle);

// A joint's rotation relative to its parent segment in its anatomical frame, degrees, the frame of
// skeleton.h's JointLimits. Let d be the joint's segment direction after its local rotation (in the
// parent's frame), n the neutral direction, f the direction the segment moves in flexion and o the one
// it moves in abduction (f, o perpendicular to n). Then
//   flexion = atan2(d.f, d.n) (undefined, so noisy, when d is along o),  abduction = asin(d.o),
//   twist = the twist part (swing-twist decomposition) of the local rotation about the rest segment,
//           right-handed about the distal direction (every twist limit is symmetric).
// Per joint (body frame of the rest skeleton: L left, U up, F forward; "out" = away from the midline):
//   pelvis (root): n = rest pelvis->chest, f = F, o = L. Its limits are +-180: never violated.
//   chest, neck, head: n = the rest segment (chest->neck, neck->head, neck->head), f = F, o = L
//     (forward bend +, lateral bend to the left +). The rest trunk counts as neutral.
//   shoulders, hips: n = -U (hanging), f = F, o = out. Abduction is thus the elevation out of the
//     sagittal plane (T-pose arm 90, overhead arm through the front: flexion 180).
//   elbows, knees (hinges): flexion = the rest bend + the angle of the local rotation about hingeAxis
//     (its twist part about that axis); what is left of the rotation (an axis perpendicular to the
//     hinge) is split into twist, about the rest distal bone, and abduction (varus/valgus), about the
//     axis perpendicular to it and to the hinge. Both have limits 0.
//   wrists: n = rest forearm (the hand continues it), f = the elbow's flexion side of the forearm (the
//     palm side in the anatomical position: the skeleton does not know the palm), o = the ulnar side
//     (the little finger) in that position; abduction + = ulnar deviation (the table's 30), - radial.
//   ankles: n = rest ankle->toe, f = towards the shin (dorsiflexion +, plantarflexion -);
//     abduction = inversion (+, sole turned towards the midline) = the roll about the foot's axis;
//     twist = toe-out (+) / toe-in, the turn of the toe line out of the foot's sagittal plane. (For the
//     foot the antero-posterior axis is the bone itself, so the table's abduction -20..35 is read as
//     eversion 20 / inversion 35 and its twist +-10 as the turn about the shank.)
//   toes: n = rest ankle->toe, f = U made perpendicular, o = out. Limits 0.
// The rest pose is taken as neutral in twist: a rest with the feet turned out reads twist 0.
struct AnatomicalAngles {
  float flexion = 0, abduction = 0, twist = 0;
};
AnatomicalAngles anatomicalAnglesDeg(const JointPositions& rest, Joint joint, const glm::quat& local);

// Per joint, how far its anatomical angles lie outside jointLimits(joint), degrees: the Euclidean norm
// of the three per-axis excesses (each max(0, min - angle, angle - max)). 0 inside the limits. Except
// at the hinges the flexion excess is measured along the circle of latitude, i.e. times cos(abduction)
// (cos(toe-out) at the ankles), so a segment near the abduction pole (a T-pose arm), where flexion is
// undefined, carries no flexion violation. Hinge joints count any abduction or twist as a violation
// (their limits are 0), which is the paper's constraint (3); the head and toes count any rotation. The
// root (pelvis) is free: always 0.
std::array<float, kJointCount> jointLimitViolationsDeg(const JointPositions& rest, const Pose& pose);

}  // namespace chairfit
