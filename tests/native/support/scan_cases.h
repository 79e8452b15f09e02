// Unrigged "scans from the wild" made from the body model (test-only), with the model's own joints as the
// truth: the calibrated body posed with pose.h and skinned with skinning.h (optimized centres of
// rotation), then legs pressed together along their length, arms hanging against the trunk or folded
// across it, a hat on or a larger head, a file normalised to height 1 and centred at the origin, or the
// body sitting. Everything is positions and triangles only (no skin, no labels), as a scanner writes.
#pragma once
#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include <glm/glm.hpp>
#include <glm/gtc/quaternion.hpp>

#include "chairfit/body/avatar.h"
#include "chairfit/body/pose.h"
#include "chairfit/body/skinning.h"
#include "chairfit/core/mesh.h"

namespace chairfit::testing {

// A scan file and its truth: `joints` in the file's frame, `metresPerUnit` the file's true scale, and the
// stature the user would type (0: none).
struct ScanCase {
  std::string name;
  TriangleMesh mesh;
  JointPositions joints{};
  float metresPerUnit = 1;
  float stature_m = 0;
};

// The body posed: skinned positions and posed joints, soles put back on y = 0.
struct PosedBody {
  TriangleMesh mesh;
  JointPositions joints{};
};

inline PosedBody posedBody(const Avatar& body, const Pose& pose) {
  PosedBody out;
  Skinner skinner;
  if (!skinner.build(body.mesh, body.joints, body.skin).ok()) return out;
  out.mesh.indices = body.mesh.indices;
  skinner.deform(pose, SkinningMethod::OptimizedCentersOfRotation, &out.mesh.positions);
  forwardKinematics(body.joints, pose, &out.joints, nullptr);
  float minY = 1e30f;
  for (const glm::vec3& p : out.mesh.positions) minY = std::min(minY, p.y);
  for (glm::vec3& p : out.mesh.positions) p.y -= minY;
  for (glm::vec3& j : out.joints) j.y -= minY;
  return out;
}

namespace scan_detail {

inline glm::vec3 J(const JointPositions& j, Joint k) { return j[jointIndex(k)]; }

// Medial half-width of a leg at height y: joint x minus the innermost skin x of that side's leg vertices
// within 1 cm of y (left leg: x > 0).
inline float medialReach(const Avatar& body, float y, float jointX, bool left) {
  float inner = jointX;
  for (size_t v = 0; v < body.mesh.positions.size(); ++v) {
    const glm::vec3 p = body.mesh.positions[v];
    const BodyPart part = body.vertexParts[v];
    if (part != BodyPart::Thighs && part != BodyPart::Legs && part != BodyPart::Feet) continue;
    if ((p.x > 0) != left || std::fabs(p.y - y) > 0.01f) continue;
    inner = left ? std::min(inner, p.x) : std::max(inner, p.x);
  }
  return std::fabs(jointX - inner);
}

inline glm::quat aboutZ(float a) { return glm::angleAxis(a, glm::vec3(0, 0, 1)); }

// The rotation about +Z (radians) that takes the point `p` (relative to the pivot) to lateral offset
// `x`, found by bisection (the nearer of the two solutions, |angle| < 40 degrees).
inline float angleToX(glm::vec3 rel, float x) {
  float lo = -0.7f, hi = 0.7f;
  auto f = [&](float a) { return (aboutZ(a) * rel).x - x; };
  const float flo = f(lo), fhi = f(hi);
  if ((flo > 0) == (fhi > 0)) return std::fabs(flo) < std::fabs(fhi) ? lo : hi;
  for (int i = 0; i < 60; ++i) {
    const float m = 0.5f * (lo + hi);
    if ((f(m) > 0) == (flo > 0)) lo = m; else hi = m;
  }
  return 0.5f * (lo + hi);
}

}  // namespace scan_detail

// Legs pressed together along their length: each hip adducted until the knees press (4 mm into each
// other), each knee turned (valgus, as a standing knee allows) until the ankles press (3 mm), the foot
// turned back level. Added to `pose` (which should leave the legs at rest).
inline void pressLegsTogether(const Avatar& body, Pose* pose) {
  using namespace scan_detail;
  const JointPositions& R = body.joints;
  for (int side = 0; side < 2; ++side) {
    const bool left = side == 0;
    const Joint hip = left ? Joint::LHip : Joint::RHip, knee = left ? Joint::LKnee : Joint::RKnee,
                ankle = left ? Joint::LAnkle : Joint::RAnkle;
    const float s = left ? 1.0f : -1.0f;
    const float kneeReach = medialReach(body, J(R, knee).y, J(R, knee).x, left);
    const float ankleReach = medialReach(body, J(R, ankle).y + 0.02f, J(R, ankle).x, left);
    const float a1 = angleToX(J(R, knee) - J(R, hip), s * (kneeReach - 0.004f) - J(R, hip).x);
    const glm::quat qh = aboutZ(a1);
    const glm::vec3 kneeNew = J(R, hip) + qh * (J(R, knee) - J(R, hip));
    const glm::vec3 shank = qh * (J(R, ankle) - J(R, knee));
    const float a2 = angleToX(shank, s * (ankleReach - 0.003f) - kneeNew.x);
    const glm::quat qk = aboutZ(a2);
    pose->local[jointIndex(hip)] = qh;
    pose->local[jointIndex(knee)] = qk;
    pose->local[jointIndex(ankle)] = glm::inverse(qh * qk);
  }
}

// Arms hanging against the trunk: each upper arm aimed down `abductionDeg` out of the vertical (and 6
// degrees forward), the elbow bent to `elbowDeg`.
inline void armsAtSides(const Avatar& body, float abductionDeg, float elbowDeg, Pose* pose) {
  const JointPositions& R = body.joints;
  JointRotations global;
  for (int side = 0; side < 2; ++side) {
    const bool left = side == 0;
    const float s = left ? 1.0f : -1.0f, a = glm::radians(abductionDeg), f = glm::radians(6.0f);
    forwardKinematics(R, *pose, nullptr, &global);
    const Joint sh = left ? Joint::LShoulder : Joint::RShoulder, el = left ? Joint::LElbow : Joint::RElbow;
    pose->local[jointIndex(sh)] =
        aimLocalRotation(R, global, sh, glm::vec3(s * std::sin(a), -std::cos(a) * std::cos(f), std::sin(f)));
    pose->local[jointIndex(el)] = hingeLocalRotation(R, el, elbowDeg);
  }
}

// How far the posed arms' skin reaches into the trunk and thighs: the largest overlap in x, over 1 cm
// cells of height and depth, between an arm vertex and the outermost trunk or leg vertex on its side.
inline float armPenetration(const Avatar& body, const PosedBody& p) {
  auto isArm = [](BodyPart b) { return b == BodyPart::UpperArms || b == BodyPart::Forearms || b == BodyPart::Hands; };
  std::vector<float> outer[2];
  const int ny = 250, nz = 80;
  for (auto& o : outer) o.assign(size_t(ny * nz), -1e30f);
  auto cell = [&](const glm::vec3& q) {
    const int y = int(q.y / 0.01f), z = int((q.z + 0.4f) / 0.01f);
    return (y < 0 || z < 0 || y >= ny || z >= nz) ? -1 : y * nz + z;
  };
  for (size_t v = 0; v < p.mesh.positions.size(); ++v) {
    const glm::vec3 q = p.mesh.positions[v];
    const int c = cell(q);
    if (c < 0 || isArm(body.vertexParts[v]) || body.vertexParts[v] == BodyPart::Head) continue;
    const int side = q.x > 0 ? 0 : 1;
    outer[side][size_t(c)] = std::max(outer[side][size_t(c)], std::fabs(q.x));
  }
  float worst = 0;
  for (size_t v = 0; v < p.mesh.positions.size(); ++v) {
    const glm::vec3 q = p.mesh.positions[v];
    const int c = cell(q);
    if (c < 0 || !isArm(body.vertexParts[v])) continue;
    worst = std::max(worst, outer[q.x > 0 ? 0 : 1][size_t(c)] - std::fabs(q.x));
  }
  return worst;
}

// Arms hanging as close to the trunk as they go: the smallest abduction (from 2 degrees, in steps of 1)
// at which the arms reach at most 5 mm into the trunk or the hips.
// `extraDeg` more opens a gap.
inline void armsAgainstTrunk(const Avatar& body, float elbowDeg, Pose* pose, float extraDeg = 0) {
  for (float a = 2.0f; a <= 30.0f; a += 1.0f) {
    Pose p = *pose;
    armsAtSides(body, a, elbowDeg, &p);
    if (armPenetration(body, posedBody(body, p)) <= 0.005f || a >= 30.0f) {
      armsAtSides(body, a + extraDeg, elbowDeg, pose);
      return;
    }
  }
}

// Arms folded across the trunk: the upper arms hang 12 degrees out and 14 forward, each forearm reaches
// across the front of the belly toward the other elbow (the left one 0.035 H higher and in front), by
// twisting the upper arm and bending the elbow (searched so the wrist lands at that target).
inline void foldArms(const Avatar& body, Pose* pose) {
  using namespace scan_detail;
  const JointPositions& R = body.joints;
  const float H = body.anthropometry.stature_m;
  for (int side = 0; side < 2; ++side) {
    const bool left = side == 0;
    const float s = left ? 1.0f : -1.0f;
    const Joint sh = left ? Joint::LShoulder : Joint::RShoulder, el = left ? Joint::LElbow : Joint::RElbow,
                wr = left ? Joint::LWrist : Joint::RWrist;
    const float lu = glm::length(J(R, el) - J(R, sh)), lf = glm::length(J(R, wr) - J(R, el));
    const glm::vec3 du = glm::normalize(glm::vec3(s * 0.21f, -1.0f, 0.25f));
    const glm::vec3 E = J(R, sh) + du * lu;
    // The front of the trunk at the forearm's height, on the midline.
    const float yF = E.y + (left ? 0.035f : 0.0f) * H;
    float front = -1e30f;
    for (size_t v = 0; v < body.mesh.positions.size(); ++v) {
      const glm::vec3 p = body.mesh.positions[v];
      const BodyPart part = body.vertexParts[v];
      if (part == BodyPart::UpperArms || part == BodyPart::Forearms || part == BodyPart::Hands) continue;
      if (std::fabs(p.x) < 0.04f && std::fabs(p.y - yF) < 0.02f) front = std::max(front, p.z);
    }
    const glm::vec3 target(-s * 0.06f * H, yF, front + (left ? 0.045f : 0.02f) * H);
    const glm::vec3 W = E + glm::normalize(target - E) * lf;
    const glm::quat aim = rotationBetween(J(R, el) - J(R, sh), du);
    const float flex = glm::degrees(std::acos(std::clamp(glm::dot(du, glm::normalize(W - E)), -1.0f, 1.0f)));
    pose->local[jointIndex(el)] = hingeLocalRotation(R, el, flex);
    float bestTw = 0, bestD = 1e30f;
    for (int k = -180; k < 180; ++k) {
      pose->local[jointIndex(sh)] = glm::angleAxis(glm::radians(float(k)), du) * aim;
      JointPositions P;
      forwardKinematics(R, *pose, &P, nullptr);
      const float d = glm::length(P[jointIndex(wr)] - W);
      if (d < bestD) { bestD = d; bestTw = float(k); }
    }
    pose->local[jointIndex(sh)] = glm::angleAxis(glm::radians(bestTw), du) * aim;
  }
}

// Sitting on a stool: hips flexed 90 degrees, knees 90 (the shanks vertical), the arms down.
inline void sitDown(const Avatar& body, Pose* pose) {
  const JointPositions& R = body.joints;
  JointRotations global;
  forwardKinematics(R, *pose, nullptr, &global);
  for (Joint hip : {Joint::LHip, Joint::RHip}) pose->local[jointIndex(hip)] = aimLocalRotation(R, global, hip, glm::vec3(0, 0, 1));
  for (Joint knee : {Joint::LKnee, Joint::RKnee}) pose->local[jointIndex(knee)] = hingeLocalRotation(R, knee, 90.0f);
  for (Joint ankle : {Joint::LAnkle, Joint::RAnkle}) pose->local[jointIndex(ankle)] = glm::quat(1, 0, 0, 0);
  armsAtSides(body, 15.0f, 20.0f, pose);
}

// A closed cylinder (side and both caps, outward facing) from y0 to y1 about the vertical through c.
inline void addCylinder(TriangleMesh* m, glm::vec3 c, float r, float y0, float y1, int seg = 48) {
  const uint32_t base = uint32_t(m->positions.size());
  for (int e = 0; e < 2; ++e)
    for (int j = 0; j < seg; ++j) {
      const float ph = 6.2831853f * float(j) / float(seg);
      m->positions.push_back(glm::vec3(c.x + r * std::cos(ph), e == 0 ? y0 : y1, c.z + r * std::sin(ph)));
    }
  m->positions.push_back(glm::vec3(c.x, y0, c.z));
  m->positions.push_back(glm::vec3(c.x, y1, c.z));
  const uint32_t cb = base + 2 * uint32_t(seg), ct = cb + 1;
  for (int j = 0; j < seg; ++j) {
    const uint32_t a0 = base + uint32_t(j), a1 = base + uint32_t((j + 1) % seg);
    const uint32_t b0 = a0 + uint32_t(seg), b1 = a1 + uint32_t(seg);
    // (cos, sin) in x-z runs clockwise seen from +Y: outward sides are (a0, b0, a1), (a1, b0, b1).
    m->indices.insert(m->indices.end(), {a0, b0, a1, a1, b0, b1, cb, a0, a1, ct, b1, b0});
  }
}

// The top of the head (the highest vertex) and the head's centre line (x, z of its vertices above the
// head joint).
inline glm::vec3 headTop(const TriangleMesh& mesh, const JointPositions& joints) {
  const glm::vec3 hj = joints[jointIndex(Joint::Head)];
  float top = -1e30f;
  glm::vec2 c(0);
  int n = 0;
  for (const glm::vec3& p : mesh.positions) {
    top = std::max(top, p.y);
    if (p.y > hj.y + 0.02f && std::fabs(p.x - hj.x) < 0.12f) { c += glm::vec2(p.x, p.z); ++n; }
  }
  if (n) c /= float(n);
  return glm::vec3(c.x, top, c.y);
}

// A top hat: a crown 0.12 H tall over the head down to 0.06 H below the vertex, 1.15 x the head's
// half-breadth, and a brim 0.10 H in radius.
inline void addTopHat(TriangleMesh* mesh, const JointPositions& joints, float H) {
  const glm::vec3 top = headTop(*mesh, joints);
  float halfW = 0;
  for (const glm::vec3& p : mesh->positions)
    if (std::fabs(p.y - (top.y - 0.04f * H)) < 0.005f) halfW = std::max(halfW, std::fabs(p.x - top.x));
  const float y0 = top.y - 0.06f * H;
  addCylinder(mesh, top, 1.15f * halfW, y0, y0 + 0.12f * H);
  addCylinder(mesh, top, 0.10f * H, y0, y0 + 0.006f * H);
}

// A larger head: head vertices scaled by `factor` about the head joint, blended by their skin weight on
// the head joint (the neck stays put).
inline void enlargeHead(const Avatar& body, float factor, TriangleMesh* mesh) {
  const glm::vec3 hj = body.joints[jointIndex(Joint::Head)];
  for (size_t v = 0; v < mesh->positions.size(); ++v) {
    float w = 0;
    for (int k = 0; k < 4; ++k)
      if (body.skin.joints[v][size_t(k)] == jointIndex(Joint::Head)) w += body.skin.weights[v][size_t(k)];
    mesh->positions[v] = hj + (mesh->positions[v] - hj) * (1.0f + w * (factor - 1.0f));
  }
}

// The case normalised as many scan tools export: centred on its bounding box and scaled to height 1;
// the stature the user gives is `stature_m`.
inline void normaliseToHeightOne(ScanCase* c, float stature_m) {
  Aabb box;
  for (const glm::vec3& p : c->mesh.positions) box.expand(p);
  const glm::vec3 centre = box.centre();
  const float h = box.size().y;
  for (glm::vec3& p : c->mesh.positions) p = (p - centre) / h;
  for (glm::vec3& j : c->joints) j = (j - centre) / h;
  c->metresPerUnit *= h;
  c->stature_m = stature_m;
}

}  // namespace chairfit::testing
