// Poses, forward kinematics, hinge axes, joint angles and joint limits of the 18-joint skeleton.
// Mao et al. 2021, "Sitting pose generation...", Sec 4.2: rigid bones (constraint (2)), hinge knees and
// elbows in the planes of their rest triangles (constraint (3), Fig 3b middle), global rotations as the
// product of a joint's and its ancestors' rotations (eq. 1). Definitions of every angle in pose.h.
#include "chairfit/body/pose.h"

#include <algorithm>
#include <cmath>

namespace chairfit {
namespace {

constexpr float kPi = 3.14159265358979323846f;
constexpr float kDeg = 180.0f / kPi;

float degrees(float radians) { return radians * kDeg; }

bool finiteQuat(const glm::quat& q) {
  return std::isfinite(q.x) && std::isfinite(q.y) && std::isfinite(q.z) && std::isfinite(q.w);
}

glm::quat safeNormalize(const glm::quat& q) {
  if (!finiteQuat(q)) return glm::quat(1, 0, 0, 0);
  const float n2 = q.x * q.x + q.y * q.y + q.z * q.z + q.w * q.w;
  if (n2 < 1e-20f) return glm::quat(1, 0, 0, 0);
  if (n2 == 1.0f) return q;  // keeps identity and unit input bit for bit
  const float inv = 1.0f / std::sqrt(n2);
  return glm::quat(q.w * inv, q.x * inv, q.y * inv, q.z * inv);
}

glm::vec3 safeNormalize(const glm::vec3& v, const glm::vec3& fallback) {
  const float len = glm::length(v);
  return len > 1e-12f ? v / len : fallback;
}

// The component of `v` perpendicular to the unit vector `n`, normalised; `fallback` if none.
glm::vec3 perpendicularPart(const glm::vec3& v, const glm::vec3& n, const glm::vec3& fallback) {
  const glm::vec3 p = v - glm::dot(v, n) * n;
  const float len = glm::length(p);
  return len > 1e-6f ? p / len : fallback;
}

// Any unit vector perpendicular to the unit vector n.
glm::vec3 anyPerpendicular(const glm::vec3& n) {
  const glm::vec3 a = std::fabs(n.x) < 0.9f ? glm::vec3(1, 0, 0) : glm::vec3(0, 1, 0);
  return glm::normalize(glm::cross(n, a));
}

// Twist angle (radians, [-pi, pi]) of q about the unit axis `axis` (swing-twist decomposition).
float twistAngle(const glm::quat& q, const glm::vec3& axis) {
  glm::quat p = q.w < 0 ? glm::quat(-q.w, -q.x, -q.y, -q.z) : q;
  const float s = p.x * axis.x + p.y * axis.y + p.z * axis.z;
  return 2.0f * std::atan2(s, p.w);
}

// Unit rest direction of a joint's segment: its bone, or for a leaf the parent bone it continues.
glm::vec3 segmentDirection(const JointPositions& rest, Joint j, const glm::vec3& fallback) {
  const Joint c = boneChild(j);
  if (c != j) return safeNormalize(rest[jointIndex(c)] - rest[jointIndex(j)], fallback);
  const Joint p = jointParent(j);
  return safeNormalize(rest[jointIndex(j)] - rest[jointIndex(p)], fallback);
}

bool isKnee(Joint j) { return j == Joint::LKnee || j == Joint::RKnee; }

// Rest flexion of a hinge: the signed angle from the proximal to the distal bone seen along the axis.
float restHingeFlexion(const JointPositions& rest, Joint hinge, const glm::vec3& axis) {
  const BodyFrame bf = bodyFrame(rest);
  const glm::vec3 u = safeNormalize(rest[jointIndex(hinge)] - rest[jointIndex(jointParent(hinge))], -bf.up);
  const glm::vec3 v = segmentDirection(rest, hinge, u);
  return std::atan2(glm::dot(glm::cross(u, v), axis), glm::dot(u, v));
}

float smoothstep(float lo, float hi, float x) {
  const float t = glm::clamp((x - lo) / (hi - lo), 0.0f, 1.0f);
  return t * t * (3 - 2 * t);
}

float excess(float value, float lo, float hi) {
  if (value < lo) return lo - value;
  if (value > hi) return value - hi;
  return 0.0f;
}

}  // namespace

JointRotations identityRotations() {
  JointRotations r;
  r.fill(glm::quat(1, 0, 0, 0));
  return r;
}

Pose restPose() { return Pose{}; }

void forwardKinematics(const JointPositions& rest, const Pose& pose, JointPositions* posed,
                       JointRotations* global) {
  JointRotations g;
  JointPositions disp;  // posed - rest
  g[0] = safeNormalize(pose.local[0]);
  disp[0] = pose.rootTranslation;
  // Parents precede children in the Joint enumeration (checked by the tests).
  for (int j = 1; j < kJointCount; ++j) {
    const int p = jointIndex(jointParent(jointAt(j)));
    g[j] = g[p] * safeNormalize(pose.local[j]);
    const glm::vec3 offset = rest[j] - rest[p];
    disp[j] = disp[p] + (g[p] * offset - offset);
  }
  if (posed)
    for (int j = 0; j < kJointCount; ++j) (*posed)[j] = rest[j] + disp[j];
  if (global) *global = g;
}

Joint boneChild(Joint joint) {
  switch (joint) {
    case Joint::Pelvis: return Joint::Chest;
    case Joint::Chest: return Joint::Neck;
    case Joint::Neck: return Joint::Head;
    case Joint::LShoulder: return Joint::LElbow;
    case Joint::LElbow: return Joint::LWrist;
    case Joint::RShoulder: return Joint::RElbow;
    case Joint::RElbow: return Joint::RWrist;
    case Joint::LHip: return Joint::LKnee;
    case Joint::LKnee: return Joint::LAnkle;
    case Joint::LAnkle: return Joint::LToe;
    case Joint::RHip: return Joint::RKnee;
    case Joint::RKnee: return Joint::RAnkle;
    case Joint::RAnkle: return Joint::RToe;
    default: return joint;  // head, wrists, toes
  }
}

BodyFrame bodyFrame(const JointPositions& joints) {
  BodyFrame f;
  glm::vec3 left = joints[jointIndex(Joint::LHip)] - joints[jointIndex(Joint::RHip)];
  if (glm::length(left) < 1e-6f) left = joints[jointIndex(Joint::LShoulder)] - joints[jointIndex(Joint::RShoulder)];
  f.left = safeNormalize(left, glm::vec3(1, 0, 0));
  const glm::vec3 up = joints[jointIndex(Joint::Chest)] - joints[jointIndex(Joint::Pelvis)];
  f.up = perpendicularPart(up, f.left, perpendicularPart(glm::vec3(0, 1, 0), f.left, anyPerpendicular(f.left)));
  f.forward = glm::cross(f.left, f.up);
  return f;
}

glm::quat rotationBetween(glm::vec3 from, glm::vec3 to) {
  const float lf = glm::length(from), lt = glm::length(to);
  if (!(lf > 1e-20f) || !(lt > 1e-20f)) return glm::quat(1, 0, 0, 0);
  from /= lf;
  to /= lt;
  const float d = glm::dot(from, to);
  if (d < -0.999999f) {
    const glm::vec3 axis = anyPerpendicular(from);
    return glm::quat(0, axis.x, axis.y, axis.z);
  }
  const glm::vec3 c = glm::cross(from, to);
  return safeNormalize(glm::quat(1.0f + d, c.x, c.y, c.z));
}

glm::quat aimLocalRotation(const JointPositions& rest, const JointRotations& global, Joint joint,
                           glm::vec3 direction) {
  const Joint child = boneChild(joint);
  if (child == joint) return glm::quat(1, 0, 0, 0);
  const glm::vec3 bone = rest[jointIndex(child)] - rest[jointIndex(joint)];
  const glm::quat parent = joint == Joint::Pelvis ? glm::quat(1, 0, 0, 0) : global[jointIndex(jointParent(joint))];
  return rotationBetween(bone, glm::inverse(parent) * direction);
}

bool isHingeJoint(Joint joint) { return jointLimits(joint).hinge; }

glm::vec3 hingeAxis(const JointPositions& rest, Joint hinge) {
  const BodyFrame bf = bodyFrame(rest);
  if (!isHingeJoint(hinge)) return bf.left;
  const bool knee = isKnee(hinge);
  const glm::vec3 u = safeNormalize(rest[jointIndex(hinge)] - rest[jointIndex(jointParent(hinge))], -bf.up);
  const glm::vec3 v = segmentDirection(rest, hinge, u);

  // Anatomical axis, perpendicular to u: the left-right axis's part perpendicular to the limb plus the
  // axis that swings the distal bone towards its flexion side (they agree for a limb in the frontal
  // plane; the second takes over when the limb lies along the left-right axis, the first when it
  // points forward). Only a limb pointing straight up has neither.
  const glm::vec3 lateral = knee ? bf.left : -bf.left;
  const glm::vec3 flexSide = knee ? -bf.forward : bf.forward;
  const glm::vec3 sum = (lateral - glm::dot(lateral, u) * u) + glm::cross(u, flexSide);
  const glm::vec3 anatomical = perpendicularPart(sum, u, perpendicularPart(lateral, u, anyPerpendicular(u)));

  // The rest triangle's normal, trusted once the limb is bent a few degrees mostly in the anatomical
  // plane (a bend that is mostly sideways is a joint-placement error, not the hinge plane).
  const glm::vec3 c = glm::cross(u, v);
  const float sinBend = glm::length(c);
  if (sinBend <= 1e-6f) return anatomical;
  glm::vec3 tri = c / sinBend;
  if (glm::dot(tri, anatomical) < 0) tri = -tri;
  const float t = smoothstep(std::sin(1.0f / kDeg), std::sin(5.0f / kDeg), sinBend) *
                  smoothstep(0.5f, 0.8660254f, glm::dot(tri, anatomical));
  if (t >= 1.0f) return tri;
  if (t <= 0.0f) return anatomical;
  return perpendicularPart(anatomical * (1 - t) + tri * t, u, anatomical);
}

glm::quat hingeLocalRotation(const JointPositions& rest, Joint hinge, float flexionDeg) {
  if (!isHingeJoint(hinge)) return glm::quat(1, 0, 0, 0);
  const glm::vec3 a = hingeAxis(rest, hinge);
  const float restFlex = restHingeFlexion(rest, hinge, a);
  return glm::angleAxis(flexionDeg / kDeg - restFlex, a);
}

glm::quat constrainToHinge(const JointPositions& rest, Joint hinge, const glm::quat& localIn) {
  const glm::quat local = safeNormalize(localIn);
  if (!isHingeJoint(hinge)) return local;
  const glm::vec3 a = hingeAxis(rest, hinge);
  const float sign = local.w < 0 ? -1.0f : 1.0f;
  const float w = sign * local.w, s = sign * (local.x * a.x + local.y * a.y + local.z * a.z);
  if (w * w + s * s < 1e-10f) return glm::quat(1, 0, 0, 0);
  return safeNormalize(glm::quat(w, s * a.x, s * a.y, s * a.z));
}

namespace {

// anatomicalAnglesDeg, and in *flexionScale the cosine of the latitude of the segment (1 for hinges):
// the length of the circle of latitude along which a flexion excess is measured.
AnatomicalAngles anatomicalAngles(const JointPositions& rest, Joint joint, const glm::quat& localIn,
                                  float* flexionScale) {
  *flexionScale = 1.0f;
  const glm::quat local = safeNormalize(localIn);
  const BodyFrame bf = bodyFrame(rest);
  const int side = jointSide(joint);
  const glm::vec3 out = side < 0 ? bf.left : (side > 0 ? -bf.left : bf.left);
  AnatomicalAngles r;

  if (isHingeJoint(joint)) {
    const glm::vec3 a = hingeAxis(rest, joint);
    const float restFlex = restHingeFlexion(rest, joint, a);
    glm::quat q = local.w < 0 ? glm::quat(-local.w, -local.x, -local.y, -local.z) : local;
    const float sa = q.x * a.x + q.y * a.y + q.z * a.z;
    const glm::quat twistA = safeNormalize(glm::quat(q.w, sa * a.x, sa * a.y, sa * a.z));
    float flex = restFlex + twistAngle(q, a);
    if (flex > kPi) flex -= 2 * kPi;
    if (flex < -kPi) flex += 2 * kPi;
    r.flexion = degrees(flex);
    // What is left, an axis perpendicular to a, as a rotation vector split over the rest distal bone
    // (twist) and the axis perpendicular to it and to the hinge (abduction).
    glm::quat swing = q * glm::conjugate(twistA);
    if (swing.w < 0) swing = glm::quat(-swing.w, -swing.x, -swing.y, -swing.z);
    const glm::vec3 sv(swing.x, swing.y, swing.z);
    const float sl = glm::length(sv);
    const glm::vec3 rotVec = sl > 1e-12f ? sv / sl * (2.0f * std::atan2(sl, swing.w)) : glm::vec3(0);
    const glm::vec3 v = segmentDirection(rest, joint, -bf.up);
    const glm::vec3 e1 = perpendicularPart(v, a, anyPerpendicular(a));
    const glm::vec3 e2 = glm::cross(a, e1);
    r.twist = degrees(glm::dot(rotVec, e1));
    r.abduction = degrees(glm::dot(rotVec, e2));
    return r;
  }

  const glm::vec3 b = segmentDirection(rest, joint, bf.up);  // rest segment, the twist axis
  glm::vec3 n, f, o;
  switch (joint) {
    case Joint::LShoulder: case Joint::RShoulder: case Joint::LHip: case Joint::RHip:
      n = -bf.up; f = bf.forward; o = out;
      break;
    case Joint::LWrist: case Joint::RWrist: {
      const Joint elbow = jointParent(joint);
      const glm::vec3 a = hingeAxis(rest, elbow);
      n = b;
      f = perpendicularPart(glm::cross(a, b), n, perpendicularPart(bf.forward, n, anyPerpendicular(n)));
      o = glm::cross(n, f) * (side < 0 ? 1.0f : -1.0f);  // ulnar side in the anatomical position
      break;
    }
    case Joint::LAnkle: case Joint::RAnkle: {
      n = b;
      const glm::vec3 shin = rest[jointIndex(jointParent(joint))] - rest[jointIndex(joint)];
      f = perpendicularPart(shin, n, perpendicularPart(bf.up, n, anyPerpendicular(n)));
      o = glm::cross(n, f);
      if (glm::dot(o, out) < 0) o = -o;
      break;
    }
    case Joint::LToe: case Joint::RToe:
      n = b;
      f = perpendicularPart(bf.up, n, anyPerpendicular(n));
      o = glm::cross(n, f);
      if (glm::dot(o, out) < 0) o = -o;
      break;
    default:  // pelvis, chest, neck, head
      n = b;
      f = perpendicularPart(bf.forward, n, anyPerpendicular(n));
      o = glm::cross(n, f);
      if (glm::dot(o, bf.left) < 0) o = -o;
      break;
  }
  const glm::vec3 d = glm::normalize(local * b);
  const float dn = glm::dot(d, n), df = glm::dot(d, f);
  const float rho = std::sqrt(dn * dn + df * df);
  *flexionScale = std::min(1.0f, rho);
  const float flex = degrees(std::atan2(df, dn));
  const float side_ = degrees(std::atan2(glm::dot(d, o), rho));  // asin(d.o), well conditioned
  const float roll = degrees(twistAngle(local, b));
  r.flexion = flex;
  if (joint == Joint::LAnkle || joint == Joint::RAnkle) {
    r.abduction = side < 0 ? -roll : roll;  // inversion: see pose.h
    r.twist = side_;                        // toe-out
  } else {
    r.abduction = side_;
    r.twist = roll;
  }
  return r;
}

}  // namespace

AnatomicalAngles anatomicalAnglesDeg(const JointPositions& rest, Joint joint, const glm::quat& local) {
  float scale;
  return anatomicalAngles(rest, joint, local, &scale);
}

std::array<float, kJointCount> jointLimitViolationsDeg(const JointPositions& rest, const Pose& pose) {
  std::array<float, kJointCount> v{};
  for (int j = 1; j < kJointCount; ++j) {  // the root is free
    const Joint joint = jointAt(j);
    const JointLimits& lim = jointLimits(joint);
    float scale;
    const AnatomicalAngles a = anatomicalAngles(rest, joint, pose.local[j], &scale);
    const float ef = excess(a.flexion, lim.flexionMin, lim.flexionMax) * scale;
    const float ea = excess(a.abduction, lim.abductionMin, lim.abductionMax);
    const float et = excess(a.twist, lim.twistMin, lim.twistMax);
    v[j] = std::sqrt(ef * ef + ea * ea + et * et);
  }
  return v;
}

float jointAngleDeg(const JointPositions& rest, const Pose& pose, JointAngle angle) {
  switch (angle) {
    case JointAngle::LKneeFlexion: return anatomicalAnglesDeg(rest, Joint::LKnee, pose.local[jointIndex(Joint::LKnee)]).flexion;
    case JointAngle::RKneeFlexion: return anatomicalAnglesDeg(rest, Joint::RKnee, pose.local[jointIndex(Joint::RKnee)]).flexion;
    case JointAngle::LElbowFlexion: return anatomicalAnglesDeg(rest, Joint::LElbow, pose.local[jointIndex(Joint::LElbow)]).flexion;
    case JointAngle::RElbowFlexion: return anatomicalAnglesDeg(rest, Joint::RElbow, pose.local[jointIndex(Joint::RElbow)]).flexion;
    case JointAngle::LHipFlexion: return anatomicalAnglesDeg(rest, Joint::LHip, pose.local[jointIndex(Joint::LHip)]).flexion;
    case JointAngle::RHipFlexion: return anatomicalAnglesDeg(rest, Joint::RHip, pose.local[jointIndex(Joint::RHip)]).flexion;
    case JointAngle::TrunkRecline: {
      JointPositions posed;
      JointRotations global;
      forwardKinematics(rest, pose, &posed, &global);
      const glm::vec3 trunk = posed[jointIndex(Joint::Neck)] - posed[jointIndex(Joint::Pelvis)];
      const BodyFrame rf = bodyFrame(rest);
      const glm::vec3 left = global[jointIndex(Joint::Pelvis)] * rf.left;
      const glm::vec3 worldUp(0, 1, 0);
      glm::vec3 forward = glm::cross(left, worldUp);
      const float fl = glm::length(forward);
      forward = fl > 1e-6f ? forward / fl : global[jointIndex(Joint::Pelvis)] * rf.forward;
      return degrees(std::atan2(-glm::dot(trunk, forward), glm::dot(trunk, worldUp)));
    }
  }
  return 0.0f;
}

}  // namespace chairfit
