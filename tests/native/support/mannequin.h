// A procedural test mannequin with KNOWN joint positions (test-only), for scan_rigging tests.
// The body is a union of overlapping closed parts (ellipsoids, spheres and closed frustums, every one
// watertight and outward-facing), so it is watertight in the sense a scan reconstruction is (the nonzero
// winding rule gives the union). Proportions are fractions of stature, modelled on the MakeHuman MPFB2
// (CC0) "game_engine" rig of a young average adult: joint heights as in that rig, segment girths close to
// an average adult's. Facing +Z, Y up, feet on y = 0, the person's left at +X.
#pragma once
#include <cmath>
#include <vector>

#include <glm/glm.hpp>

#include "chairfit/core/mesh.h"
#include "chairfit/body/skeleton.h"

namespace chairfit::testing {

enum class MannequinPose { T, A, ArmsDown };

struct MannequinOptions {
  float stature_m = 1.75f;
  MannequinPose pose = MannequinPose::A;
  int segments = 24;       // around each part; the triangle count grows with its square
  float elbowBendDeg = 0;  // forearm flexion forward (0 = straight arm)
  float armAbductionDeg = -1;  // upper arm from straight down; < 0: the pose's (T 90, A 45, arms down 12)
};

struct Mannequin {
  TriangleMesh mesh;
  JointPositions joints{};
};

namespace detail {

// Unit sphere (lat-long) mapped by centre + M * p, outward facing when det(M) > 0.
inline void addEllipsoid(TriangleMesh* m, glm::vec3 c, glm::mat3 M, int seg) {
  const uint32_t base = uint32_t(m->positions.size());
  const int rings = seg / 2 + 1;
  const float pi = 3.14159265f;
  for (int i = 0; i <= rings; ++i) {
    const float th = pi * float(i) / float(rings);
    for (int j = 0; j < seg; ++j) {
      const float ph = 2 * pi * float(j) / float(seg);
      const glm::vec3 p(std::sin(th) * std::cos(ph), std::cos(th), std::sin(th) * std::sin(ph));
      m->positions.push_back(c + M * p);
    }
  }
  auto id = [&](int i, int j) { return base + uint32_t(i * seg + (j % seg)); };
  for (int i = 0; i < rings; ++i)
    for (int j = 0; j < seg; ++j) {
      // (th, ph) -> outward normal = d/dph x d/dth for this parametrisation.
      const uint32_t a = id(i, j), b = id(i, j + 1), c2 = id(i + 1, j), d = id(i + 1, j + 1);
      if (i > 0) m->indices.insert(m->indices.end(), {a, b, c2});
      if (i + 1 < rings) m->indices.insert(m->indices.end(), {b, d, c2});
    }
}

inline void addSphere(TriangleMesh* m, glm::vec3 c, float r, int seg) { addEllipsoid(m, c, glm::mat3(r), seg); }

// Orthonormal frame with the second column along `axis` (unit).
inline glm::mat3 frameAlong(glm::vec3 axis) {
  const glm::vec3 y = glm::normalize(axis);
  const glm::vec3 helper = std::fabs(y.x) < 0.9f ? glm::vec3(1, 0, 0) : glm::vec3(0, 0, 1);
  const glm::vec3 z = glm::normalize(glm::cross(helper, y));
  const glm::vec3 x = glm::cross(y, z);
  return glm::mat3(x, y, z);
}

// A closed frustum from a (radius ra) to b (radius rb), with end caps, plus spheres at both ends so the
// union reads as a tapered capsule.
inline void addLimb(TriangleMesh* m, glm::vec3 a, float ra, glm::vec3 b, float rb, int seg) {
  const glm::mat3 F = frameAlong(b - a);
  const uint32_t base = uint32_t(m->positions.size());
  const float pi = 3.14159265f;
  for (int e = 0; e < 2; ++e)
    for (int j = 0; j < seg; ++j) {
      const float ph = 2 * pi * float(j) / float(seg);
      const float r = e == 0 ? ra : rb;
      m->positions.push_back((e == 0 ? a : b) + F * glm::vec3(r * std::cos(ph), 0, r * std::sin(ph)));
    }
  m->positions.push_back(a);
  m->positions.push_back(b);
  const uint32_t ca = base + 2 * uint32_t(seg), cb = ca + 1;
  for (int j = 0; j < seg; ++j) {
    const uint32_t a0 = base + uint32_t(j), a1 = base + uint32_t((j + 1) % seg);
    const uint32_t b0 = a0 + uint32_t(seg), b1 = a1 + uint32_t(seg);
    // Side: with F = (x, axis, z), (cos, sin) in x-z runs clockwise seen from +axis; outward winding:
    m->indices.insert(m->indices.end(), {a0, b0, a1, a1, b0, b1});
    m->indices.insert(m->indices.end(), {ca, a0, a1});  // cap at a faces -axis
    m->indices.insert(m->indices.end(), {cb, b1, b0});  // cap at b faces +axis
  }
  addSphere(m, a, ra, seg);
  addSphere(m, b, rb, seg);
}

}  // namespace detail

// Builds the mannequin. Joint heights (fractions of stature H): ankle 0.043, knee 0.27, hip 0.52, pelvis
// 0.535, chest 0.66, neck 0.855, head 0.91, shoulder 0.805 at x = 0.10 H; upper arm 0.146 H, forearm
// 0.137 H, hand 0.10 H; toe = ball of the foot, 0.072 H ahead of the ankle on the sole.
inline Mannequin buildMannequin(const MannequinOptions& o) {
  using namespace detail;
  const float H = o.stature_m;
  const int seg = o.segments;
  Mannequin out;
  JointPositions& J = out.joints;
  auto P = [&](float x, float y, float z) { return glm::vec3(x * H, y * H, z * H); };
  J[jointIndex(Joint::Pelvis)] = P(0, 0.535f, 0);
  J[jointIndex(Joint::Chest)] = P(0, 0.66f, -0.034f);  // the spine lies behind the trunk's centre
  J[jointIndex(Joint::Neck)] = P(0, 0.855f, -0.02f);
  J[jointIndex(Joint::Head)] = P(0, 0.91f, 0.0f);
  const float armAngle = o.armAbductionDeg >= 0                ? o.armAbductionDeg
                         : o.pose == MannequinPose::T ? 90.f
                         : o.pose == MannequinPose::A ? 45.f
                                                      : 12.f;
  const float th = armAngle * 3.14159265f / 180.f;
  const float bend = o.elbowBendDeg * 3.14159265f / 180.f;
  for (int side = -1; side <= 1; side += 2) {
    const float s = side < 0 ? 1.f : -1.f;  // left (side -1) is +X
    const bool left = side < 0;
    const glm::vec3 sh = P(s * 0.10f, 0.805f, -0.005f);
    const glm::vec3 upDir(s * std::sin(th), -std::cos(th), 0);
    const glm::vec3 el = sh + upDir * (0.146f * H);
    // Forearm: the upper-arm direction turned forward (about the lateral axis of the arm plane) by `bend`.
    const glm::vec3 fwd(0, 0, 1);
    const glm::vec3 foreDir = glm::normalize(upDir * std::cos(bend) + fwd * std::sin(bend));
    const glm::vec3 wr = el + foreDir * (0.137f * H);
    J[jointIndex(left ? Joint::LShoulder : Joint::RShoulder)] = sh;
    J[jointIndex(left ? Joint::LElbow : Joint::RElbow)] = el;
    J[jointIndex(left ? Joint::LWrist : Joint::RWrist)] = wr;
    const glm::vec3 hip = P(s * 0.062f, 0.52f, 0.0f);
    const glm::vec3 kn = P(s * 0.072f, 0.27f, 0.01f);
    const glm::vec3 an = P(s * 0.082f, 0.043f, -0.005f);
    const glm::vec3 toe = P(s * 0.086f, 0.008f, 0.067f);
    J[jointIndex(left ? Joint::LHip : Joint::RHip)] = hip;
    J[jointIndex(left ? Joint::LKnee : Joint::RKnee)] = kn;
    J[jointIndex(left ? Joint::LAnkle : Joint::RAnkle)] = an;
    J[jointIndex(left ? Joint::LToe : Joint::RToe)] = toe;

    // Leg: thigh, knee, calf bulge, shank, foot (heel to toe tip, sole near y = 0).
    // The leg is narrowest at the knee: the thigh tapers down to it, the calf swells below it.
    const glm::vec3 calf = kn + (an - kn) * 0.35f + P(0, 0, -0.008f);
    addLimb(&out.mesh, hip + P(0, 0.01f, 0), 0.056f * H, kn, 0.031f * H, seg);
    addLimb(&out.mesh, kn, 0.031f * H, calf, 0.037f * H, seg);
    addLimb(&out.mesh, calf, 0.037f * H, an + P(0, 0.01f, 0), 0.022f * H, seg);
    const glm::vec3 heel = an + P(0, -0.02f, -0.028f);
    const glm::vec3 tip = P(s * 0.088f, 0.012f, 0.105f);
    addLimb(&out.mesh, heel, 0.021f * H, tip, 0.011f * H, seg);
    addEllipsoid(&out.mesh, (heel + tip) * 0.5f + P(0, 0.004f, 0),
                 glm::mat3(glm::vec3(0.026f * H, 0, 0), glm::vec3(0, 0.018f * H, 0), glm::vec3(0, 0, 0.065f * H)),
                 seg);
    // Arm: shoulder cap, upper arm, forearm, hand (a flat ellipsoid along the forearm).
    addSphere(&out.mesh, sh, 0.034f * H, seg);
    // Shoulder girdle: from the base of the neck out to the shoulder cap.
    addLimb(&out.mesh, P(s * 0.02f, 0.79f, -0.01f), 0.04f * H, sh + P(-s * 0.01f, -0.004f, 0), 0.032f * H, seg);
    addLimb(&out.mesh, sh, 0.029f * H, el, 0.021f * H, seg);
    addLimb(&out.mesh, el, 0.021f * H, wr, 0.0145f * H, seg);
    // Hand: wide in the arm plane's normal direction (forward), thin across it: the palm faces the body.
    const glm::vec3 across = glm::normalize(glm::cross(foreDir, glm::vec3(0, 0, 1)) + glm::vec3(0, 0, 1e-4f));
    const glm::vec3 wide = glm::normalize(glm::cross(across, foreDir));
    glm::mat3 Mh(wide * (0.022f * H), foreDir * (0.055f * H), across * (0.011f * H));
    if (glm::determinant(Mh) < 0) Mh[0] = -Mh[0];
    addEllipsoid(&out.mesh, wr + foreDir * (0.045f * H), Mh, seg);
  }
  // Trunk: pelvis, abdomen, chest; neck; head.
  addEllipsoid(&out.mesh, P(0, 0.545f, -0.005f),
               glm::mat3(glm::vec3(0.108f * H, 0, 0), glm::vec3(0, 0.075f * H, 0), glm::vec3(0, 0, 0.068f * H)), seg);
  addEllipsoid(&out.mesh, P(0, 0.63f, 0.0f),
               glm::mat3(glm::vec3(0.094f * H, 0, 0), glm::vec3(0, 0.09f * H, 0), glm::vec3(0, 0, 0.062f * H)), seg);
  addEllipsoid(&out.mesh, P(0, 0.715f, 0.0f),
               glm::mat3(glm::vec3(0.086f * H, 0, 0), glm::vec3(0, 0.095f * H, 0), glm::vec3(0, 0, 0.068f * H)), seg);
  addLimb(&out.mesh, P(0, 0.79f, -0.008f), 0.035f * H, P(0, 0.9f, -0.004f), 0.03f * H, seg);
  addEllipsoid(&out.mesh, P(0, 0.935f, 0.01f),
               glm::mat3(glm::vec3(0.056f * H, 0, 0), glm::vec3(0, 0.065f * H, 0), glm::vec3(0, 0, 0.064f * H)), seg);
  return out;
}

// Maps a mesh and joints by x -> R x * scale (e.g. to cm, or to Z up).
inline void transformMannequin(Mannequin* m, const glm::mat3& R, float scale) {
  for (glm::vec3& p : m->mesh.positions) p = R * p * scale;
  for (glm::vec3& j : m->joints) j = R * j * scale;
}

}  // namespace chairfit::testing
