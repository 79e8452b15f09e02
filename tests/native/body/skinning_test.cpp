// Skinning (skinning.h): a hand-built 2-bone strip with exact expectations for both methods, the rest
// pose reproducing the rest mesh bit for bit, a root rotation moving everything rigidly, both methods
// against eq. 1 written out per vertex (seeded random poses), the binned CoRs against the exact ones,
// the acceptance test (a procedural leg bent 120 degrees at the knee loses less volume with optimized
// centres of rotation than with linear blending), and timings on a 13k-vertex procedural body.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <map>
#include <random>
#include <utility>
#include <vector>

#include "chairfit/body/pose.h"
#include "chairfit/body/skinning.h"

using namespace chairfit;

namespace {

constexpr float kPi = 3.14159265358979323846f;
float rad(float deg) { return deg * kPi / 180.0f; }

struct SkinnedMesh {
  TriangleMesh mesh;
  SkinWeights skin;
};

void addVertex(SkinnedMesh* s, const glm::vec3& p, std::array<uint8_t, 4> joints, std::array<float, 4> weights) {
  s->mesh.positions.push_back(p);
  s->skin.joints.push_back(joints);
  s->skin.weights.push_back(weights);
}

// The standing skeleton of pose_test.cpp (left at +X, facing +Z): only the joint positions matter here.
JointPositions standingSkeleton() {
  JointPositions j{};
  auto set = [&j](Joint joint, float x, float y, float z) { j[jointIndex(joint)] = glm::vec3(x, y, z); };
  set(Joint::Pelvis, 0, 0.95f, 0);
  set(Joint::Chest, 0, 1.25f, 0);
  set(Joint::Neck, 0, 1.50f, 0);
  set(Joint::Head, 0, 1.65f, 0);
  for (int left = 0; left < 2; ++left) {
    const float x = left ? 1.0f : -1.0f;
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

float smoothstep(float lo, float hi, float x) {
  const float t = std::min(1.0f, std::max(0.0f, (x - lo) / (hi - lo)));
  return t * t * (3 - 2 * t);
}

// A closed tube (capped with a centre vertex at each end, wound outward) from `a` to `b`, `rings`
// rings of `segments` vertices; weightOf(t, vertex) gives the skin of a vertex at parameter t in [0, 1].
template <class WeightFn>
void addTube(SkinnedMesh* s, glm::vec3 a, glm::vec3 b, float radius, int rings, int segments, WeightFn weightOf) {
  const glm::vec3 axis = glm::normalize(b - a);
  const glm::vec3 ref = std::fabs(axis.y) < 0.9f ? glm::vec3(0, 1, 0) : glm::vec3(1, 0, 0);
  const glm::vec3 e1 = glm::normalize(glm::cross(ref, axis));
  const glm::vec3 e2 = glm::cross(axis, e1);
  const uint32_t base = static_cast<uint32_t>(s->mesh.positions.size());
  for (int r = 0; r < rings; ++r) {
    const float t = float(r) / float(rings - 1);
    for (int k = 0; k < segments; ++k) {
      const float th = 2 * kPi * k / segments;
      const glm::vec3 p = a + (b - a) * t + radius * (std::cos(th) * e1 + std::sin(th) * e2);
      std::array<uint8_t, 4> j;
      std::array<float, 4> w;
      weightOf(t, p, &j, &w);
      addVertex(s, p, j, w);
    }
  }
  const uint32_t capA = static_cast<uint32_t>(s->mesh.positions.size());
  {
    std::array<uint8_t, 4> j; std::array<float, 4> w;
    weightOf(0.0f, a, &j, &w); addVertex(s, a, j, w);
    weightOf(1.0f, b, &j, &w); addVertex(s, b, j, w);
  }
  const uint32_t capB = capA + 1;
  auto idx = [&](int r, int k) { return base + static_cast<uint32_t>(r * segments + (k % segments)); };
  auto tri = [s](uint32_t x, uint32_t y, uint32_t z) { s->mesh.indices.insert(s->mesh.indices.end(), {x, y, z}); };
  // (e1, e2, axis) is right-handed, so tangent x axis points outward.
  for (int r = 0; r + 1 < rings; ++r)
    for (int k = 0; k < segments; ++k) {
      tri(idx(r, k), idx(r, k + 1), idx(r + 1, k));
      tri(idx(r, k + 1), idx(r + 1, k + 1), idx(r + 1, k));
    }
  for (int k = 0; k < segments; ++k) {
    tri(capA, idx(0, k + 1), idx(0, k));
    tri(capB, idx(rings - 1, k), idx(rings - 1, k + 1));
  }
}

// Closed and consistently wound: every directed edge once, its reverse once.
bool watertight(const TriangleMesh& m) {
  std::map<std::pair<uint32_t, uint32_t>, int> edges;
  for (size_t t = 0; t < m.triangleCount(); ++t)
    for (int c = 0; c < 3; ++c) ++edges[{m.indices[t * 3 + c], m.indices[t * 3 + (c + 1) % 3]}];
  for (const auto& e : edges)
    if (e.second != 1 || edges.count({e.first.second, e.first.first}) != 1 ||
        edges.at({e.first.second, e.first.first}) != 1)
      return false;
  return true;
}

// The left leg: one tube from the hip to the ankle (radius 6 cm), the thigh (l_hip) blending smoothly
// into the shank (l_knee) over +-7 cm around the knee. Seen from the left:
//
//   hip  ===========  y 0.92   l_hip 1
//        |         |
//        |  thigh  |
//        |~~~~~~~~~|  y 0.57   blend starts
//   knee +  blend  +  y 0.50   0.5 / 0.5
//        |~~~~~~~~~|  y 0.43   l_knee 1 below
//        |  shank  |
//   ankle===========  y 0.08
SkinnedMesh proceduralLeg(int rings = 85, int segments = 32) {
  SkinnedMesh s;
  const JointPositions j = standingSkeleton();
  const glm::vec3 hip = j[jointIndex(Joint::LHip)], ankle = j[jointIndex(Joint::LAnkle)];
  const float knee = j[jointIndex(Joint::LKnee)].y, band = 0.07f;
  addTube(&s, hip, ankle, 0.06f, rings, segments,
          [&](float, const glm::vec3& p, std::array<uint8_t, 4>* jo, std::array<float, 4>* w) {
            const float shank = smoothstep(knee + band, knee - band, p.y);
            *jo = {uint8_t(jointIndex(Joint::LHip)), uint8_t(jointIndex(Joint::LKnee)), 0, 0};
            *w = {1 - shank, shank, 0, 0};
          });
  return s;
}

// A dense stick-figure body for timing: one capped tube per bone (17), 24 x 32 + 2 vertices each
// (13,090 vertices, 26,112 triangles). Banded weights (default): each bone's own joint, blended half
// way into the neighbouring bones' joints over the last quarter at each end (2-3 influences near the
// joints, like a rig's), rippled so that no two vertices share weights. Diffuse weights: the four nearest joints with Gaussian falloff (sigma 15 cm),
// a pessimistic case where most triangles share most pairs.
SkinnedMesh denseBody(bool diffuse) {
  SkinnedMesh s;
  const JointPositions j = standingSkeleton();
  for (int c = 1; c < kJointCount; ++c) {
    const Joint child = jointAt(c), bone = jointParent(child);
    const Joint prev = jointParent(bone);
    const bool hasPrev = bone != Joint::Pelvis;
    addTube(&s, j[jointIndex(bone)], j[c], 0.05f, 32, 24,
            [&](float t, const glm::vec3& p, std::array<uint8_t, 4>* jo, std::array<float, 4>* w) {
              if (diffuse) {
                std::pair<float, int> d[kJointCount];
                for (int k = 0; k < kJointCount; ++k) d[k] = {glm::length(p - j[k]), k};
                std::partial_sort(d, d + 4, d + kJointCount);
                float sum = 0;
                for (int k = 0; k < 4; ++k) {
                  (*jo)[k] = uint8_t(d[k].second);
                  (*w)[k] = std::exp(-d[k].first * d[k].first / (2 * 0.15f * 0.15f)) + 1e-6f;
                  sum += (*w)[k];
                }
                for (int k = 0; k < 4; ++k) (*w)[k] /= sum;
                return;
              }
              // A small ripple across the surface makes every vertex's weights distinct, as a rig's are.
              const float tr = t + 0.02f * std::sin(37 * p.x + 53 * p.z + 11 * p.y);
              const float wn = 0.5f * smoothstep(0.75f, 1.0f, tr);
              const float wp = hasPrev ? 0.5f * smoothstep(0.25f, 0.0f, tr) : 0.0f;
              *jo = {uint8_t(jointIndex(bone)), uint8_t(c), uint8_t(jointIndex(prev)), 0};
              *w = {1 - wn - wp, wn, wp, 0};
            });
  }
  return s;
}

double msSince(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

void expectVecNear(const glm::vec3& a, const glm::vec3& b, float tol) {
  EXPECT_NEAR(a.x, b.x, tol);
  EXPECT_NEAR(a.y, b.y, tol);
  EXPECT_NEAR(a.z, b.z, tol);
}

}  // namespace

// Two bones in the XY plane: the pelvis joint at the origin drives the lower bone, the chest joint at
// (0, 1) the upper one. A strip of two quads; the middle row is weighted half and half.
//
//   y 2   a2 ------- b2      chest 1
//          |      /  |
//   y 1   a1 ---(*)- b1      pelvis .5, chest .5   (* = chest joint (0, 1))
//          |      /  |
//   y 0   a0 --(o)-- b0      pelvis 1              (o = pelvis joint (0, 0))
//        x -.5      x .5
//
// Turning the chest 90 degrees about +Z: LBS pulls the middle row towards the joint (|a1' - *| = .354),
// optimized CoRs keep it at .5: by symmetry the CoR of the middle row is the chest joint itself and
// its rotation is the 45-degree blend.
TEST(Skinning, TwoBoneStripExact) {
  SkinnedMesh s;
  const uint8_t P = uint8_t(jointIndex(Joint::Pelvis)), C = uint8_t(jointIndex(Joint::Chest));
  addVertex(&s, {-0.5f, 0, 0}, {P, 0, 0, 0}, {1, 0, 0, 0});       // a0
  addVertex(&s, {0.5f, 0, 0}, {P, 0, 0, 0}, {1, 0, 0, 0});        // b0
  addVertex(&s, {-0.5f, 1, 0}, {P, C, 0, 0}, {0.5f, 0.5f, 0, 0}); // a1
  addVertex(&s, {0.5f, 1, 0}, {P, C, 0, 0}, {0.5f, 0.5f, 0, 0});  // b1
  addVertex(&s, {-0.5f, 2, 0}, {C, 0, 0, 0}, {1, 0, 0, 0});       // a2
  addVertex(&s, {0.5f, 2, 0}, {C, 0, 0, 0}, {1, 0, 0, 0});        // b2
  s.mesh.indices = {0, 1, 2, 1, 3, 2, 2, 3, 4, 3, 5, 4};
  JointPositions joints{};
  joints[jointIndex(Joint::Chest)] = glm::vec3(0, 1, 0);
  Skinner skinner;
  ASSERT_TRUE(skinner.build(s.mesh, joints, s.skin).ok());

  glm::vec3 c;
  EXPECT_FALSE(skinner.centerOfRotation(0, &c));  // single influence: LBS
  EXPECT_FALSE(skinner.centerOfRotation(5, &c));
  ASSERT_TRUE(skinner.centerOfRotation(2, &c));
  expectVecNear(c, {0, 1, 0}, 1e-6f);
  ASSERT_TRUE(skinner.centerOfRotation(3, &c));
  expectVecNear(c, {0, 1, 0}, 1e-6f);
  EXPECT_EQ(skinner.stats().weightSets, 1u);
  EXPECT_EQ(skinner.stats().centers, 2u);

  Pose pose;
  pose.local[jointIndex(Joint::Chest)] = glm::angleAxis(rad(90), glm::vec3(0, 0, 1));
  std::vector<glm::vec3> lbs, cor;
  skinner.deform(pose, SkinningMethod::LinearBlend, &lbs);
  skinner.deform(pose, SkinningMethod::OptimizedCentersOfRotation, &cor);
  const float h = 0.5f * std::sqrt(0.5f);  // .5 cos 45
  const glm::vec3 expectLbs[6] = {{-0.5f, 0, 0}, {0.5f, 0, 0}, {-0.25f, 0.75f, 0}, {0.25f, 1.25f, 0}, {-1, 0.5f, 0}, {-1, 1.5f, 0}};
  const glm::vec3 expectCor[6] = {{-0.5f, 0, 0}, {0.5f, 0, 0}, {-h, 1 - h, 0}, {h, 1 + h, 0}, {-1, 0.5f, 0}, {-1, 1.5f, 0}};
  for (int i = 0; i < 6; ++i) {
    expectVecNear(lbs[i], expectLbs[i], 1e-6f);
    expectVecNear(cor[i], expectCor[i], 1e-6f);
  }
  EXPECT_NEAR(glm::length(lbs[2] - glm::vec3(0, 1, 0)), std::sqrt(0.125f), 1e-6f);
  EXPECT_NEAR(glm::length(cor[2] - glm::vec3(0, 1, 0)), 0.5f, 1e-6f);
}

TEST(Skinning, ProceduralLegIsClosed) {
  const SkinnedMesh leg = proceduralLeg();
  EXPECT_TRUE(watertight(leg.mesh));
  const float v = signedVolume(leg.mesh);
  // A 32-gon prism of circumradius 6 cm and length 84 cm.
  const float expected = 0.5f * 32 * 0.06f * 0.06f * std::sin(2 * kPi / 32) * 0.84f;
  EXPECT_NEAR(v, expected, 1e-6f);
}

TEST(Skinning, RestPoseReproducesRestMeshExactly) {
  for (int body = 0; body < 2; ++body) {
    const SkinnedMesh s = body ? denseBody(true) : proceduralLeg();
    Skinner skinner;
    ASSERT_TRUE(skinner.build(s.mesh, standingSkeleton(), s.skin).ok());
    for (SkinningMethod m : {SkinningMethod::LinearBlend, SkinningMethod::OptimizedCentersOfRotation}) {
      std::vector<glm::vec3> out;
      skinner.deform(restPose(), m, &out);
      ASSERT_EQ(out.size(), s.mesh.positions.size());
      size_t differing = 0;
      for (size_t i = 0; i < out.size(); ++i)
        differing += out[i].x != s.mesh.positions[i].x || out[i].y != s.mesh.positions[i].y ||
                     out[i].z != s.mesh.positions[i].z;
      EXPECT_EQ(differing, 0u) << "body " << body << " method " << int(m);
    }
  }
}

TEST(Skinning, RootRotationIsRigid) {
  const SkinnedMesh s = denseBody(true);
  const JointPositions rest = standingSkeleton();
  Skinner skinner;
  ASSERT_TRUE(skinner.build(s.mesh, rest, s.skin).ok());
  Pose pose;
  const glm::quat q = glm::angleAxis(rad(73), glm::normalize(glm::vec3(0.3f, 1.0f, -0.4f)));
  pose.local[jointIndex(Joint::Pelvis)] = q;
  pose.rootTranslation = glm::vec3(0.2f, -0.1f, 0.5f);
  const glm::vec3 pelvis = rest[jointIndex(Joint::Pelvis)];
  for (SkinningMethod m : {SkinningMethod::LinearBlend, SkinningMethod::OptimizedCentersOfRotation}) {
    std::vector<glm::vec3> out;
    skinner.deform(pose, m, &out);
    float worst = 0;
    for (size_t i = 0; i < out.size(); ++i) {
      const glm::vec3 expected = pelvis + pose.rootTranslation + q * (s.mesh.positions[i] - pelvis);
      worst = std::max(worst, glm::length(out[i] - expected));
    }
    EXPECT_LT(worst, 2e-6f) << "method " << int(m);
  }
}

// Both methods against eq. 1 written out per vertex, with the CoR method's p_j replaced by CoR_i.
TEST(Skinning, MatchesEquationOnePerVertexSeed7) {
  const SkinnedMesh s = denseBody(false);
  const JointPositions rest = standingSkeleton();
  Skinner skinner;
  ASSERT_TRUE(skinner.build(s.mesh, rest, s.skin).ok());
  std::mt19937 rng(7u);
  std::uniform_real_distribution<float> u(-1, 1);
  for (int trial = 0; trial < 5; ++trial) {
    Pose pose;
    for (int j = 0; j < kJointCount; ++j)
      pose.local[j] = glm::angleAxis(rad(60) * u(rng), glm::normalize(glm::vec3(u(rng), u(rng), u(rng)) + glm::vec3(1e-3f)));
    pose.rootTranslation = glm::vec3(u(rng), u(rng), u(rng));
    JointPositions posed;
    JointRotations global;
    forwardKinematics(rest, pose, &posed, &global);
    std::vector<glm::vec3> lbs, cor;
    skinner.deform(pose, SkinningMethod::LinearBlend, &lbs);
    skinner.deform(pose, SkinningMethod::OptimizedCentersOfRotation, &cor);
    float worstLbs = 0, worstCor = 0;
    for (size_t i = 0; i < lbs.size(); ++i) {
      const glm::vec3 v = s.mesh.positions[i];
      glm::vec3 e(0);
      for (int k = 0; k < 4; ++k) {
        const int j = s.skin.joints[i][k];
        const float w = s.skin.weights[i][k];
        if (w > 0) e += w * (global[j] * (v - rest[j]) + posed[j]);
      }
      worstLbs = std::max(worstLbs, glm::length(lbs[i] - e));
      glm::vec3 c;
      if (!skinner.centerOfRotation(i, &c)) {
        worstCor = std::max(worstCor, glm::length(cor[i] - e));
        continue;
      }
      int dom = 0;
      for (int k = 1; k < 4; ++k)
        if (s.skin.weights[i][k] > s.skin.weights[i][dom]) dom = k;
      glm::quat qb(0, 0, 0, 0);
      glm::vec3 ct(0);
      for (int k = 0; k < 4; ++k) {
        const int j = s.skin.joints[i][k];
        const float w = s.skin.weights[i][k];
        if (!(w > 0)) continue;
        const float sign = glm::dot(global[j], global[s.skin.joints[i][dom]]) < 0 ? -1.0f : 1.0f;
        qb = qb + global[j] * (sign * w);
        ct += w * (global[j] * (c - rest[j]) + posed[j]);
      }
      const glm::vec3 ec = glm::normalize(qb) * (v - c) + ct;
      worstCor = std::max(worstCor, glm::length(cor[i] - ec));
    }
    EXPECT_LT(worstLbs, 1e-5f) << "trial " << trial;
    EXPECT_LT(worstCor, 1e-5f) << "trial " << trial;
  }
}

TEST(Skinning, BinnedCentersMatchExact) {
  for (int body = 0; body < 2; ++body) {
    const SkinnedMesh s = body ? denseBody(true) : proceduralLeg();
    Skinner exact, binned;
    SkinnerOptions exactOpt, binOpt;
    exactOpt.binResolution = 0;
    binOpt.binMinElements = 0;  // bin every pair
    auto t0 = std::chrono::steady_clock::now();
    ASSERT_TRUE(exact.build(s.mesh, standingSkeleton(), s.skin, exactOpt).ok());
    const double exactMs = msSince(t0);
    t0 = std::chrono::steady_clock::now();
    ASSERT_TRUE(binned.build(s.mesh, standingSkeleton(), s.skin, binOpt).ok());
    const double binnedMs = msSince(t0);
    EXPECT_EQ(exact.stats().binnedPairs, 0u);
    EXPECT_GT(binned.stats().binnedPairs, 0u);
    EXPECT_EQ(exact.stats().centers, binned.stats().centers);
    float worst = 0;
    for (size_t i = 0; i < s.mesh.positions.size(); ++i) {
      glm::vec3 a, b;
      const bool ha = exact.centerOfRotation(i, &a), hb = binned.centerOfRotation(i, &b);
      ASSERT_EQ(ha, hb);
      if (ha) worst = std::max(worst, glm::length(a - b));
    }
    std::printf("[ skinning ] %s: binned (64x64, every pair) vs exact CoRs differ by at most %.3f mm; "
                "precompute exact %.1f ms (%.1fM kernels), binned %.1f ms (%.1fM kernels)\n",
                body ? "diffuse 13k body" : "leg", worst * 1000, exactMs, exact.stats().kernelEvaluations / 1e6,
                binnedMs, binned.stats().kernelEvaluations / 1e6);
    EXPECT_LT(worst, 1e-3f);
  }
}

// The acceptance test: a 120-degree knee bend. Linear blending collapses the knee; optimized centres of
// rotation keep its volume much better. Volumes by the divergence theorem on the closed tube.
TEST(Skinning, KneeBend120LosesLessVolumeWithOptimizedCenters) {
  const SkinnedMesh leg = proceduralLeg();
  ASSERT_TRUE(watertight(leg.mesh));
  const JointPositions rest = standingSkeleton();
  Skinner skinner;
  ASSERT_TRUE(skinner.build(leg.mesh, rest, leg.skin).ok());
  Pose pose;
  pose.local[jointIndex(Joint::LKnee)] = hingeLocalRotation(rest, Joint::LKnee, 120);
  ASSERT_NEAR(jointAngleDeg(rest, pose, JointAngle::LKneeFlexion), 120.0f, 1e-3f);
  std::vector<glm::vec3> lbs, cor;
  skinner.deform(pose, SkinningMethod::LinearBlend, &lbs);
  skinner.deform(pose, SkinningMethod::OptimizedCentersOfRotation, &cor);
  const double v0 = signedVolume(leg.mesh);
  const double vl = signedVolume(lbs, leg.mesh.indices);
  const double vc = signedVolume(cor, leg.mesh.indices);
  const double lossLbs = 100.0 * (v0 - vl) / v0, lossCor = 100.0 * (v0 - vc) / v0;
  std::printf("[ skinning ] leg bent 120 deg at the knee: volume loss LBS %.2f%%, optimized CoR %.2f%% "
              "(rest %.1f cm3)\n", lossLbs, lossCor, v0 * 1e6);
  EXPECT_GT(lossLbs, 1.0);               // the test means something: LBS does collapse
  EXPECT_LT(std::fabs(lossCor), lossLbs);  // and the CoR method loses (or gains) less
  // The shank beyond the blend band is rigid in both: the ankle cap centre sits where the hinge puts it.
  const glm::vec3 knee = rest[jointIndex(Joint::LKnee)];
  const glm::vec3 ankleCap = knee + glm::angleAxis(rad(120), glm::vec3(1, 0, 0)) * (glm::vec3(0.09f, 0.08f, 0) - knee);
  const size_t capIndex = leg.mesh.positions.size() - 1;
  expectVecNear(lbs[capIndex], ankleCap, 1e-5f);
  expectVecNear(cor[capIndex], ankleCap, 1e-5f);
}

TEST(Skinning, BuildRejectsBadInput) {
  SkinnedMesh s = proceduralLeg(6, 8);
  const JointPositions rest = standingSkeleton();
  Skinner skinner;
  ASSERT_TRUE(skinner.build(s.mesh, rest, s.skin).ok());
  EXPECT_FALSE(skinner.empty());
  {
    SkinnedMesh b = s;
    b.skin.weights.pop_back();
    const Status st = skinner.build(b.mesh, rest, b.skin);
    EXPECT_EQ(st.code, StatusCode::InvalidInput);
    EXPECT_NE(st.message.find("skinning"), std::string::npos);
    EXPECT_TRUE(skinner.empty());
  }
  {
    SkinnedMesh b = s;
    b.mesh.indices[4] = 100000;
    EXPECT_EQ(skinner.build(b.mesh, rest, b.skin).code, StatusCode::InvalidInput);
  }
  {
    SkinnedMesh b = s;
    b.skin.joints[3] = {40, 0, 0, 0};
    b.skin.weights[3] = {1, 0, 0, 0};
    EXPECT_EQ(skinner.build(b.mesh, rest, b.skin).code, StatusCode::InvalidInput);
  }
  {
    SkinnedMesh b = s;
    b.skin.weights[3] = {0, 0, 0, 0};
    EXPECT_EQ(skinner.build(b.mesh, rest, b.skin).code, StatusCode::InvalidInput);
  }
  {
    SkinnedMesh b = s;
    b.skin.weights[3] = {-0.5f, 1.5f, 0, 0};
    EXPECT_EQ(skinner.build(b.mesh, rest, b.skin).code, StatusCode::InvalidInput);
  }
  {
    SkinnedMesh b = s;
    b.mesh.positions[2].x = std::nanf("");
    EXPECT_EQ(skinner.build(b.mesh, rest, b.skin).code, StatusCode::InvalidInput);
  }
  {
    // Unnormalised weights, a zero-weight slot naming an out-of-range joint and a duplicated joint are
    // accepted and normalised: the same result as the clean weights.
    SkinnedMesh b = s, c = s;
    for (size_t i = 0; i < b.skin.weights.size(); ++i) {
      const auto j = b.skin.joints[i];
      const auto w = b.skin.weights[i];
      b.skin.joints[i] = {j[0], j[1], j[0], 200};
      b.skin.weights[i] = {w[0] * 1.5f, w[1] * 3.0f, w[0] * 1.5f, 0};
    }
    Skinner sb, sc;
    ASSERT_TRUE(sb.build(b.mesh, rest, b.skin).ok());
    ASSERT_TRUE(sc.build(c.mesh, rest, c.skin).ok());
    Pose pose;
    pose.local[jointIndex(Joint::LKnee)] = hingeLocalRotation(rest, Joint::LKnee, 60);
    std::vector<glm::vec3> ob, oc;
    sb.deform(pose, SkinningMethod::OptimizedCentersOfRotation, &ob);
    sc.deform(pose, SkinningMethod::OptimizedCentersOfRotation, &oc);
    for (size_t i = 0; i < ob.size(); ++i) expectVecNear(ob[i], oc[i], 1e-6f);
  }
}

TEST(Skinning, SignedVolumeOfCubeAndTetrahedron) {
  // Unit cube [0,1]^3, 12 triangles wound outward; then shifted (a closed mesh's volume is origin-free).
  TriangleMesh cube;
  cube.positions = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}, {0, 0, 1}, {1, 0, 1}, {1, 1, 1}, {0, 1, 1}};
  cube.indices = {0, 2, 1, 0, 3, 2, 4, 5, 6, 4, 6, 7, 0, 1, 5, 0, 5, 4,
                  1, 2, 6, 1, 6, 5, 2, 3, 7, 2, 7, 6, 3, 0, 4, 3, 4, 7};
  EXPECT_NEAR(signedVolume(cube), 1.0f, 1e-6f);
  for (auto& p : cube.positions) p += glm::vec3(10, -20, 30);
  EXPECT_NEAR(signedVolume(cube), 1.0f, 1e-4f);
  // Tetrahedron (0, e1, e2, e3): 1/6; reversed winding: -1/6.
  TriangleMesh tet;
  tet.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  tet.indices = {0, 2, 1, 0, 1, 3, 0, 3, 2, 1, 2, 3};
  EXPECT_NEAR(signedVolume(tet), 1.0f / 6, 1e-7f);
  std::reverse(tet.indices.begin(), tet.indices.end());
  EXPECT_NEAR(signedVolume(tet), -1.0f / 6, 1e-7f);
}

// A 13k-vertex, 26k-triangle procedural body with the default options builds and deforms to finite
// positions by both methods, for both weight styles (its timings: `npm run bench`, skinner-build and
// skinning-deform on the parametric body). Exact-vs-binned: BinnedCentersMatchExact.
TEST(Skinning, DenseBody13kBuildsAndDeforms) {
  const JointPositions rest = standingSkeleton();
  Pose pose;
  pose.local[jointIndex(Joint::LHip)] = glm::angleAxis(rad(-90), glm::vec3(1, 0, 0));
  pose.local[jointIndex(Joint::LKnee)] = hingeLocalRotation(rest, Joint::LKnee, 90);
  pose.local[jointIndex(Joint::Chest)] = glm::angleAxis(rad(-15), glm::vec3(1, 0, 0));
  for (int diffuse = 0; diffuse < 2; ++diffuse) {
    const SkinnedMesh s = denseBody(diffuse != 0);
    ASSERT_EQ(s.mesh.positions.size(), 13090u);
    ASSERT_EQ(s.mesh.triangleCount(), 26112u);
    Skinner skinner;
    ASSERT_TRUE(skinner.build(s.mesh, rest, s.skin, SkinnerOptions{}).ok());
    std::vector<glm::vec3> out;
    for (SkinningMethod method : {SkinningMethod::LinearBlend, SkinningMethod::OptimizedCentersOfRotation}) {
      skinner.deform(pose, method, &out);
      ASSERT_EQ(out.size(), s.mesh.positions.size());
      for (const glm::vec3& p : out) ASSERT_TRUE(std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z));
    }
  }
}
