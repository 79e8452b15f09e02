// Bounding volume hierarchy (bvh.h): every query against brute force over all triangles, with seeded
// random queries (std::mt19937, the seed in the test's name or trace) on several meshes: a random
// triangle soup, a closed convex "sphere" (an icosphere: crossings odd inside, even outside, checked
// against its half-spaces), the same soup with degenerate, non-finite and out-of-range triangles mixed
// in (never returned), a generated office chair, an empty mesh and a single triangle; queries far away,
// exactly on the surface, with a maxDistance cut-off, with a triangle mask and over a masked subset. Hand-built cases give
// exact expectations for Ericson's regions and for rays through shared edges and vertices.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <random>
#include <set>
#include <string>
#include <tuple>
#include <vector>

#include "chairfit/core/bvh.h"
#include "chairfit/chair/chair_generator.h"

using namespace chairfit;

namespace {

using Rng = std::mt19937;

float uniform(Rng& rng, float lo, float hi) { return std::uniform_real_distribution<float>(lo, hi)(rng); }
glm::vec3 uniformInBox(Rng& rng, const glm::vec3& lo, const glm::vec3& hi) {
  return {uniform(rng, lo.x, hi.x), uniform(rng, lo.y, hi.y), uniform(rng, lo.z, hi.z)};
}
glm::vec3 unitVector(Rng& rng) {
  std::normal_distribution<float> n(0, 1);
  glm::vec3 v;
  do v = glm::vec3(n(rng), n(rng), n(rng)); while (glm::dot(v, v) < 1e-6f);
  return glm::normalize(v);
}

void addTriangle(TriangleMesh* m, const glm::vec3& a, const glm::vec3& b, const glm::vec3& c) {
  const uint32_t base = static_cast<uint32_t>(m->positions.size());
  m->positions.insert(m->positions.end(), {a, b, c});
  m->indices.insert(m->indices.end(), {base, base + 1, base + 2});
}

// `count` triangles with random corners around random centres in [-1, 1]^3, 1-20 cm across.
TriangleMesh randomSoup(uint32_t seed, int count) {
  Rng rng(seed);
  TriangleMesh m;
  for (int i = 0; i < count; ++i) {
    const glm::vec3 centre = uniformInBox(rng, glm::vec3(-1), glm::vec3(1));
    const float size = uniform(rng, 0.01f, 0.2f);
    addTriangle(&m, centre + size * unitVector(rng), centre + size * unitVector(rng), centre + size * unitVector(rng));
  }
  return m;
}

// An icosphere (closed, convex, wound counter-clockwise seen from outside), `levels` subdivisions.
TriangleMesh icosphere(int levels, float radius, const glm::vec3& centre) {
  const float t = (1.0f + std::sqrt(5.0f)) / 2.0f;
  std::vector<glm::vec3> v = {{-1, t, 0}, {1, t, 0}, {-1, -t, 0}, {1, -t, 0}, {0, -1, t}, {0, 1, t},
                              {0, -1, -t}, {0, 1, -t}, {t, 0, -1}, {t, 0, 1}, {-t, 0, -1}, {-t, 0, 1}};
  std::vector<uint32_t> f = {0, 11, 5, 0, 5, 1, 0, 1, 7, 0, 7, 10, 0, 10, 11, 1, 5, 9, 5, 11, 4, 11, 10, 2,
                             10, 7, 6, 7, 1, 8, 3, 9, 4, 3, 4, 2, 3, 2, 6, 3, 6, 8, 3, 8, 9, 4, 9, 5,
                             2, 4, 11, 6, 2, 10, 8, 6, 7, 9, 8, 1};
  for (auto& p : v) p = glm::normalize(p);
  for (int level = 0; level < levels; ++level) {
    std::map<std::pair<uint32_t, uint32_t>, uint32_t> midpoints;
    auto midpoint = [&](uint32_t a, uint32_t b) {
      const auto key = std::make_pair(std::min(a, b), std::max(a, b));
      auto it = midpoints.find(key);
      if (it != midpoints.end()) return it->second;
      v.push_back(glm::normalize(v[a] + v[b]));
      return midpoints[key] = static_cast<uint32_t>(v.size() - 1);
    };
    std::vector<uint32_t> next;
    for (size_t i = 0; i < f.size(); i += 3) {
      const uint32_t a = f[i], b = f[i + 1], c = f[i + 2];
      const uint32_t ab = midpoint(a, b), bc = midpoint(b, c), ca = midpoint(c, a);
      next.insert(next.end(), {a, ab, ca, b, bc, ab, c, ca, bc, ab, bc, ca});
    }
    f.swap(next);
  }
  TriangleMesh m;
  for (const auto& p : v) m.positions.push_back(centre + radius * p);
  m.indices = f;
  return m;
}

// The triangles the BVH keeps (the brute force's candidate set).
bool usable(const TriangleMesh& m, size_t t) {
  for (int k = 0; k < 3; ++k)
    if (m.indices[t * 3 + k] >= m.positions.size()) return false;
  return !isDegenerateTriangle(m.vertex(t, 0), m.vertex(t, 1), m.vertex(t, 2));
}

float meshScale(const TriangleMesh& m) {
  Aabb box;
  for (size_t t = 0; t < m.triangleCount(); ++t)
    if (usable(m, t))
      for (int k = 0; k < 3; ++k) box.expand(m.vertex(t, k));
  return box.empty() ? 1.0f : std::max(1e-3f, glm::length(box.max - box.min));
}

// Brute force closest point: the smallest distance, its triangle and the second smallest distance.
struct BruteClosest {
  bool found = false;
  uint32_t triangle = 0;
  float distance = 0;
  float secondDistance = INFINITY;
};
BruteClosest bruteClosest(const TriangleMesh& m, const glm::vec3& p, float maxDistance,
                          const std::vector<uint8_t>* mask = nullptr) {
  BruteClosest r;
  float best = INFINITY;
  for (size_t t = 0; t < m.triangleCount(); ++t) {
    if (!usable(m, t) || (mask && (t >= mask->size() || (*mask)[t] == 0))) continue;
    const float d = glm::length(p - closestPointOnTriangle(p, m.vertex(t, 0), m.vertex(t, 1), m.vertex(t, 2)));
    if (d < best) {
      r.secondDistance = best;
      best = d;
      r.triangle = static_cast<uint32_t>(t);
    } else if (d < r.secondDistance) {
      r.secondDistance = d;
    }
  }
  if (best <= maxDistance) {
    r.found = true;
    r.distance = best;
  }
  return r;
}

struct BruteRay {
  bool found = false;
  uint32_t triangle = 0;
  float t = 0;
  float secondT = INFINITY;
};
BruteRay bruteRaycast(const TriangleMesh& m, const glm::vec3& o, const glm::vec3& d, float tMin, float tMax) {
  BruteRay r;
  r.t = INFINITY;
  for (size_t i = 0; i < m.triangleCount(); ++i) {
    float t;
    if (!usable(m, i) || !intersectRayTriangle(o, d, m.vertex(i, 0), m.vertex(i, 1), m.vertex(i, 2), tMin, tMax, &t))
      continue;
    if (t < r.t) {
      r.secondT = r.t;
      r.t = t;
      r.triangle = static_cast<uint32_t>(i);
      r.found = true;
    } else if (t < r.secondT) {
      r.secondT = t;
    }
  }
  return r;
}

// Hits at t > 0 over all triangles (Moeller-Trumbore): countCrossings' answer for rays that pass no
// closer to an edge than rounding (random rays).
int bruteCrossings(const TriangleMesh& m, const glm::vec3& o, const glm::vec3& d) {
  int count = 0;
  for (size_t i = 0; i < m.triangleCount(); ++i) {
    float t;
    if (usable(m, i) && intersectRayTriangle(o, d, m.vertex(i, 0), m.vertex(i, 1), m.vertex(i, 2), 0, INFINITY, &t) &&
        t > 0)
      ++count;
  }
  return count;
}

// The unit normal, computed in double (float normalisation loses digits on tiny triangles).
glm::vec3 unitNormal(const TriangleMesh& m, size_t t) {
  const glm::dvec3 a(m.vertex(t, 0)), b(m.vertex(t, 1)), c(m.vertex(t, 2));
  return glm::vec3(glm::normalize(glm::cross(b - a, c - a)));
}

// |a - b| within 1e-5 relative, with an absolute floor of 1e-6 of the mesh size for near-zero values.
void expectClose(float a, float b, float scale, const std::string& what) {
  EXPECT_LE(std::fabs(a - b), 1e-5f * std::fabs(b) + 1e-6f * scale) << what << ": " << a << " vs " << b;
}

// The checks common to every closest-point answer: against brute force, and self-consistent.
void checkClosest(const TriangleBvh& bvh, const glm::vec3& p, float maxDistance, const std::string& what,
                  const std::vector<uint8_t>* mask = nullptr) {
  const TriangleMesh& m = bvh.mesh();
  const float scale = meshScale(m);
  const ClosestPointHit hit = mask ? bvh.closestPoint(p, maxDistance, mask) : bvh.closestPoint(p, maxDistance);
  const BruteClosest ref = bruteClosest(m, p, maxDistance, mask);
  ASSERT_EQ(hit.found, ref.found) << what;
  if (!hit.found) return;
  ASSERT_LT(hit.triangle, m.triangleCount()) << what;
  ASSERT_TRUE(usable(m, hit.triangle)) << what;
  if (mask) { ASSERT_NE((*mask)[hit.triangle], 0) << what; }
  expectClose(hit.distance, ref.distance, scale, what + " distance");
  if (ref.secondDistance > ref.distance * (1 + 1e-4f) + 1e-5f * scale) {
    EXPECT_EQ(hit.triangle, ref.triangle) << what;
  }
  // The point, its barycentric coordinates, the distance and the normal agree with the triangle.
  const glm::vec3 a = m.vertex(hit.triangle, 0), b = m.vertex(hit.triangle, 1), c = m.vertex(hit.triangle, 2);
  const glm::vec3 fromBary = hit.barycentric.x * a + hit.barycentric.y * b + hit.barycentric.z * c;
  EXPECT_LE(glm::length(fromBary - hit.point), 1e-5f * scale) << what;
  EXPECT_NEAR(hit.barycentric.x + hit.barycentric.y + hit.barycentric.z, 1.0f, 1e-5f) << what;
  for (int k = 0; k < 3; ++k) EXPECT_GE(hit.barycentric[k], -1e-4f) << what;
  expectClose(glm::length(p - hit.point), hit.distance, scale, what + " |p - point|");
  EXPECT_NEAR(glm::dot(unitNormal(m, hit.triangle), hit.faceNormal), 1.0f, 1e-5f) << what;
}

void checkRay(const TriangleBvh& bvh, const glm::vec3& o, const glm::vec3& d, float tMin, float tMax,
              const std::string& what) {
  const TriangleMesh& m = bvh.mesh();
  const RayHit hit = bvh.raycast(o, d, tMin, tMax);
  const BruteRay ref = bruteRaycast(m, o, d, tMin, tMax);
  ASSERT_EQ(hit.found, ref.found) << what;
  if (!hit.found) return;
  ASSERT_TRUE(usable(m, hit.triangle)) << what;
  const float scale = meshScale(m) / glm::length(d);  // in t units
  expectClose(hit.t, ref.t, scale, what + " t");
  if (ref.secondT > ref.t * (1 + 1e-4f) + 1e-5f * scale) { EXPECT_EQ(hit.triangle, ref.triangle) << what; }
  EXPECT_LE(glm::length(hit.point - (o + hit.t * d)), 1e-5f * meshScale(m)) << what;
  EXPECT_GE(hit.t, tMin) << what;
  EXPECT_LE(hit.t, tMax) << what;
  EXPECT_NEAR(glm::dot(unitNormal(m, hit.triangle), hit.faceNormal), 1.0f, 1e-5f) << what;
}

void checkSphere(const TriangleBvh& bvh, const glm::vec3& c, float r, const std::string& what) {
  const TriangleMesh& m = bvh.mesh();
  std::vector<uint32_t> got;
  bvh.trianglesInSphere(c, r, &got);
  std::vector<uint32_t> want;
  for (size_t t = 0; t < m.triangleCount(); ++t) {
    if (!usable(m, t)) continue;
    const glm::vec3 q = closestPointOnTriangle(c, m.vertex(t, 0), m.vertex(t, 1), m.vertex(t, 2));
    const glm::vec3 d = c - q;
    if (glm::dot(d, d) <= r * r) want.push_back(static_cast<uint32_t>(t));
  }
  std::sort(got.begin(), got.end());
  EXPECT_EQ(got, want) << what;
}

void checkBox(const TriangleBvh& bvh, const Aabb& box, const std::string& what) {
  const TriangleMesh& m = bvh.mesh();
  std::vector<uint32_t> got;
  bvh.trianglesInBox(box, &got);
  std::vector<uint32_t> want;
  for (size_t t = 0; t < m.triangleCount(); ++t) {
    if (!usable(m, t)) continue;
    Aabb tb;
    for (int k = 0; k < 3; ++k) tb.expand(m.vertex(t, k));
    if (tb.min.x <= box.max.x && tb.max.x >= box.min.x && tb.min.y <= box.max.y && tb.max.y >= box.min.y &&
        tb.min.z <= box.max.z && tb.max.z >= box.min.z)
      want.push_back(static_cast<uint32_t>(t));
  }
  std::sort(got.begin(), got.end());
  EXPECT_EQ(got, want) << what;
}

// A point exactly on the surface: a random point of a random usable triangle.
glm::vec3 pointOnSurface(const TriangleMesh& m, Rng& rng) {
  size_t t;
  do t = std::uniform_int_distribution<size_t>(0, m.triangleCount() - 1)(rng); while (!usable(m, t));
  float u = uniform(rng, 0, 1), v = uniform(rng, 0, 1);
  if (u + v > 1) {
    u = 1 - u;
    v = 1 - v;
  }
  return m.vertex(t, 0) + u * (m.vertex(t, 1) - m.vertex(t, 0)) + v * (m.vertex(t, 2) - m.vertex(t, 0));
}

// All the brute-force checks on one mesh, `queries` of each kind, seeded.
void checkAllQueries(const TriangleMesh& mesh, uint32_t seed, int queries, const BvhBuildOptions& options = {}) {
  const TriangleBvh bvh(mesh, options);
  Rng rng(seed);
  const float scale = meshScale(mesh);
  Aabb box;
  for (size_t t = 0; t < mesh.triangleCount(); ++t)
    if (usable(mesh, t))
      for (int k = 0; k < 3; ++k) box.expand(mesh.vertex(t, k));
  ASSERT_FALSE(box.empty());
  const glm::vec3 lo = box.min - 0.25f * scale, hi = box.max + 0.25f * scale;
  const std::string tag = "seed " + std::to_string(seed) + " query ";

  // Every usable triangle in exactly one leaf: the box query over the whole tree returns each once.
  std::vector<uint32_t> all;
  bvh.trianglesInBox(bvh.bounds(), &all);
  std::vector<uint32_t> usableTriangles;
  for (size_t t = 0; t < mesh.triangleCount(); ++t)
    if (usable(mesh, t)) usableTriangles.push_back(static_cast<uint32_t>(t));
  std::sort(all.begin(), all.end());
  EXPECT_EQ(all, usableTriangles);
  EXPECT_LE(bvh.depth(), TriangleBvh::kMaxTreeDepth);

  for (int i = 0; i < queries; ++i) {
    const std::string q = tag + std::to_string(i);
    checkClosest(bvh, uniformInBox(rng, lo, hi), 1e30f, q + " near");
    checkClosest(bvh, box.centre() + uniform(rng, 100, 1e4f) * scale * unitVector(rng), 1e30f, q + " far");
    checkClosest(bvh, pointOnSurface(mesh, rng), 1e30f, q + " on surface");
    const glm::vec3 p = uniformInBox(rng, lo, hi);
    const float cut = bruteClosest(mesh, p, 1e30f).distance * uniform(rng, 0.5f, 1.5f);
    checkClosest(bvh, p, cut, q + " maxDistance");
    checkClosest(bvh, pointOnSurface(mesh, rng) + uniform(rng, 0, 0.05f) * unitVector(rng), 0.05f, q + " within 5 cm");

    const glm::vec3 o = uniformInBox(rng, lo, hi);
    const glm::vec3 d = uniform(rng, 0.1f, 10.0f) * unitVector(rng);  // not unit
    checkRay(bvh, o, d, 0, 1e30f, q + " ray");
    checkRay(bvh, o, glm::normalize(pointOnSurface(mesh, rng) - o), 0, 1e30f, q + " ray at surface");
    const float t0 = uniform(rng, 0, 0.5f) * scale, t1 = t0 + uniform(rng, 0, 1.0f) * scale;
    checkRay(bvh, o, unitVector(rng), t0, t1, q + " ray window");
    EXPECT_EQ(bvh.countCrossings(o, d), bruteCrossings(mesh, o, d)) << q;

    checkSphere(bvh, uniformInBox(rng, lo, hi), uniform(rng, 0, 0.3f) * scale, q + " sphere");
    Aabb query;
    query.expand(uniformInBox(rng, lo, hi));
    query.expand(query.min + uniformInBox(rng, glm::vec3(0), glm::vec3(0.3f * scale)));
    checkBox(bvh, query, q + " box");
  }
}

TEST(BvhClosestPointOnTriangle, EricsonRegionsExactly) {
  //  c (0,1)
  //  |`.
  //  |  `.
  //  a----b (1,0)      in the z = 0 plane
  const glm::vec3 a(0, 0, 0), b(1, 0, 0), c(0, 1, 0);
  struct Case {
    glm::vec3 p, point, bary;
  } cases[] = {
      {{-1, -1, 5}, {0, 0, 0}, {1, 0, 0}},             // vertex a
      {{2, -1, 0}, {1, 0, 0}, {0, 1, 0}},              // vertex b
      {{-1, 3, -2}, {0, 1, 0}, {0, 0, 1}},             // vertex c
      {{0.5f, -1, 0}, {0.5f, 0, 0}, {0.5f, 0.5f, 0}},  // edge ab
      {{-2, 0.25f, 1}, {0, 0.25f, 0}, {0.75f, 0, 0.25f}},  // edge ac
      {{1, 1, 3}, {0.5f, 0.5f, 0}, {0, 0.5f, 0.5f}},   // edge bc
      {{0.25f, 0.25f, 2}, {0.25f, 0.25f, 0}, {0.5f, 0.25f, 0.25f}},  // face
      {{0.25f, 0.5f, 0}, {0.25f, 0.5f, 0}, {0.25f, 0.25f, 0.5f}},    // on the face
  };
  for (const auto& k : cases) {
    glm::vec3 bary;
    const glm::vec3 q = closestPointOnTriangle(k.p, a, b, c, &bary);
    for (int i = 0; i < 3; ++i) {
      EXPECT_NEAR(q[i], k.point[i], 1e-6f) << k.p.x << "," << k.p.y << "," << k.p.z;
      EXPECT_NEAR(bary[i], k.bary[i], 1e-6f) << k.p.x << "," << k.p.y << "," << k.p.z;
    }
  }
  // Degenerate triangles still give the nearest point of their points / segment.
  glm::vec3 q = closestPointOnTriangle({0.5f, 1, 0}, a, b, glm::vec3(2, 0, 0));
  EXPECT_NEAR(glm::length(q - glm::vec3(0.5f, 0, 0)), 0, 1e-6f);
  q = closestPointOnTriangle({3, 1, 0}, a, glm::vec3(2, 0, 0), b);
  EXPECT_NEAR(glm::length(q - glm::vec3(2, 0, 0)), 0, 1e-6f);
  q = closestPointOnTriangle({3, 1, 0}, b, b, b);
  EXPECT_EQ(q, b);
}

// Against an independent reference in double: the plane projection when it falls inside, else the
// nearest of the three segments.
TEST(BvhClosestPointOnTriangle, MatchesADoubleReferenceSeed7) {
  Rng rng(7);
  for (int i = 0; i < 20000; ++i) {
    const glm::vec3 a = uniformInBox(rng, glm::vec3(-1), glm::vec3(1));
    const glm::vec3 b = a + uniform(rng, 0.01f, 1) * unitVector(rng), c = a + uniform(rng, 0.01f, 1) * unitVector(rng);
    if (isDegenerateTriangle(a, b, c)) continue;
    const glm::vec3 p = uniformInBox(rng, glm::vec3(-2), glm::vec3(2));
    const glm::dvec3 A(a), B(b), C(c), P(p);
    auto segment = [&](const glm::dvec3& s, const glm::dvec3& e) {
      const double t = std::clamp(glm::dot(P - s, e - s) / glm::dot(e - s, e - s), 0.0, 1.0);
      return glm::length(P - (s + t * (e - s)));
    };
    double reference = std::min({segment(A, B), segment(B, C), segment(C, A)});
    const glm::dvec3 n = glm::normalize(glm::cross(B - A, C - A));
    const glm::dvec3 projected = P - glm::dot(P - A, n) * n;
    const double s0 = glm::dot(glm::cross(B - A, projected - A), n), s1 = glm::dot(glm::cross(C - B, projected - B), n),
                 s2 = glm::dot(glm::cross(A - C, projected - C), n);
    if (s0 >= 0 && s1 >= 0 && s2 >= 0) reference = std::fabs(glm::dot(P - A, n));
    const float d = glm::length(p - closestPointOnTriangle(p, a, b, c));
    EXPECT_NEAR(d, reference, 1e-5 * reference + 1e-6) << i;
  }
}

TEST(BvhRandomSoup, EveryQueryMatchesBruteForceSeed1) { checkAllQueries(randomSoup(1, 2000), 1, 300); }

TEST(BvhRandomSoup, BuildOptionsSeed2) {
  const TriangleMesh soup = randomSoup(2, 700);
  for (int leaf : {1, 2, 8, 32})
    for (int bins : {2, 5, 64}) {
      SCOPED_TRACE("maxLeafTriangles " + std::to_string(leaf) + " sahBins " + std::to_string(bins));
      checkAllQueries(soup, 2, 25, BvhBuildOptions{leaf, bins});
    }
}

TEST(BvhSphere, CrossingsOddInsideEvenOutsideSeed3) {
  const glm::vec3 centre(0.1f, 0.2f, -0.3f);
  const TriangleMesh sphere = icosphere(3, 0.5f, centre);
  const TriangleBvh bvh(sphere);
  ASSERT_EQ(bvh.mesh().triangleCount(), 1280u);
  // Convex: inside = behind every face's plane (outward normals).
  auto signedDistance = [&](const glm::vec3& p) {
    float s = -INFINITY;
    for (size_t t = 0; t < sphere.triangleCount(); ++t)
      s = std::max(s, glm::dot(glm::normalize(sphere.faceNormalScaled(t)), p - sphere.vertex(t, 0)));
    return s;
  };
  Rng rng(3);
  int inside = 0, outside = 0;
  for (int i = 0; i < 2000; ++i) {
    const glm::vec3 p = centre + uniformInBox(rng, glm::vec3(-0.8f), glm::vec3(0.8f));
    const float s = signedDistance(p);
    if (std::fabs(s) < 1e-4f) continue;
    const int crossings = bvh.countCrossings(p, uniform(rng, 0.1f, 5) * unitVector(rng));
    EXPECT_EQ(crossings % 2, s < 0 ? 1 : 0) << "point " << i << " signed distance " << s;
    EXPECT_EQ(crossings, s < 0 ? 1 : (crossings == 0 ? 0 : 2)) << i;
    (s < 0 ? inside : outside)++;
  }
  EXPECT_GT(inside, 200);
  EXPECT_GT(outside, 1000);
  // Rays aimed exactly at vertices and edge midpoints (shared by 5-6 and 2 triangles): still one
  // crossing from inside, an even number from outside.
  for (int i = 0; i < 500; ++i) {
    const uint32_t t = std::uniform_int_distribution<uint32_t>(0, 1279)(rng);
    const int corner = i % 3;
    glm::vec3 target = sphere.vertex(t, corner);
    if (i % 2) target = 0.5f * (target + sphere.vertex(t, (corner + 1) % 3));
    const glm::vec3 in = centre + 0.3f * unitVector(rng);
    EXPECT_EQ(bvh.countCrossings(in, target - in), 1) << "from inside, ray " << i;
    const glm::vec3 out = centre + 2.0f * unitVector(rng);
    const int fromOutside = bvh.countCrossings(out, target - out);
    EXPECT_TRUE(fromOutside == 0 || fromOutside == 2) << "from outside, ray " << i << ": " << fromOutside;
  }
  checkAllQueries(sphere, 3, 200);
}

TEST(BvhSphere, RaysThroughSharedEdgesAndVerticesOfAnOctahedron) {
  // The octahedron |x| + |y| + |z| = 1: vertices on the axes, each shared by 4 faces.
  TriangleMesh m;
  m.positions = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};
  for (int sx : {0, 1})
    for (int sy : {2, 3})
      for (int sz : {4, 5}) {
        // Counter-clockwise seen from outside: flip when an odd number of axes are negative.
        const bool flip = (sx == 1) ^ (sy == 3) ^ (sz == 5);
        m.indices.insert(m.indices.end(), {uint32_t(sx), uint32_t(flip ? sz : sy), uint32_t(flip ? sy : sz)});
      }
  const TriangleBvh bvh(m);
  for (size_t t = 0; t < 8; ++t) EXPECT_GT(glm::dot(m.faceNormalScaled(t), m.vertex(t, 0)), 0) << "outward " << t;
  EXPECT_EQ(bvh.countCrossings({0, 0, 0}, {1, 0, 0}), 1);             // through a vertex (4 faces)
  EXPECT_EQ(bvh.countCrossings({0, 0, 0}, {1, 1, 0}), 1);             // through an edge (2 faces)
  EXPECT_EQ(bvh.countCrossings({0.1f, 0.1f, 0.1f}, {0, 0, 1}), 1);    // through a face
  EXPECT_EQ(bvh.countCrossings({-3, 0, 0}, {1, 0, 0}), 2);            // in at a vertex, out at a vertex
  EXPECT_EQ(bvh.countCrossings({-2, -2, 0}, {1, 1, 0}), 2);           // in at an edge, out at an edge
  EXPECT_EQ(bvh.countCrossings({-2, -1, 0}, {1, 1, 0}) % 2, 0);       // along the edge (-1,0,0)-(0,1,0)
  EXPECT_EQ(bvh.countCrossings({1, -2, 0}, {0, 1, 0}) % 2, 0);        // grazes the vertex (1, 0, 0)
  EXPECT_EQ(bvh.countCrossings({0.5f, -2, 0.5f}, {0, 1, 0}) % 2, 0);  // grazes the silhouette edge x + z = 1
  // The same solid with every triangle's corners copied (no shared indices) and the winding of half
  // the faces reversed: equal corner coordinates and closedness are all the parity needs.
  TriangleMesh soup;
  for (size_t t = 0; t < 8; ++t)
    if (t % 2) addTriangle(&soup, m.vertex(t, 0), m.vertex(t, 1), m.vertex(t, 2));
    else addTriangle(&soup, m.vertex(t, 0), m.vertex(t, 2), m.vertex(t, 1));
  const TriangleBvh soupBvh(soup);
  EXPECT_EQ(soupBvh.countCrossings({0, 0, 0}, {1, 0, 0}), 1);
  EXPECT_EQ(soupBvh.countCrossings({0, 0, 0}, {1, 1, 0}), 1);
  EXPECT_EQ(soupBvh.countCrossings({0, 0, 0}, {-1, 1, 1}), 1);        // through a face centre
  EXPECT_EQ(soupBvh.countCrossings({-2, -2, 0}, {1, 1, 0}), 2);
  EXPECT_EQ(bvh.countCrossings({2, 0, 0}, {1, 0, 0}), 0);             // points away
  EXPECT_EQ(bvh.countCrossings({2, 0, 0}, {0, 0, 0}), 0);             // no direction

  const RayHit hit = bvh.raycast({-3, 0.2f, 0.1f}, {1, 0, 0});
  ASSERT_TRUE(hit.found);
  EXPECT_NEAR(hit.t, 3 - 0.7f, 1e-6f);
  EXPECT_NEAR(hit.faceNormal.x, -1 / std::sqrt(3.0f), 1e-6f);  // the face x < 0, y > 0, z > 0
  EXPECT_EQ(hit.triangle, 4u + 0u + 0u);
  EXPECT_FALSE(bvh.raycast({-3, 0.2f, 0.1f}, {1, 0, 0}, 0, 2.0f).found);         // beyond tMax
  EXPECT_NEAR(bvh.raycast({-3, 0.2f, 0.1f}, {1, 0, 0}, 2.5f).t, 3 + 0.7f, 1e-6f);  // the far face
}

// A cube [-1, 1]^3 with each face a 8 x 8 grid of quads (two triangles each, shared vertices), and rays
// from lattice points along lattice directions: they pass exactly through grid vertices and edges, and
// run inside face planes, with every coordinate exact in float. Crossings from inside are exactly 1,
// from outside 0 or 2.
TEST(BvhCube, LatticeRaysThroughVerticesAndEdgesCountExactly) {
  constexpr int n = 8;
  TriangleMesh cube;
  std::map<std::tuple<int, int, int>, uint32_t> ids;  // vertices on the lattice of step 2 / n
  auto vertex = [&](int i, int j, int k) {
    const auto key = std::make_tuple(i, j, k);
    auto it = ids.find(key);
    if (it != ids.end()) return it->second;
    cube.positions.push_back(glm::vec3(i, j, k) * (2.0f / n) - 1.0f);
    return ids[key] = static_cast<uint32_t>(cube.positions.size() - 1);
  };
  for (int axis = 0; axis < 3; ++axis)
    for (int side : {0, n}) {
      for (int a = 0; a < n; ++a)
        for (int b = 0; b < n; ++b) {
          auto at = [&](int da, int db) {
            int c[3];
            c[axis] = side;
            c[(axis + 1) % 3] = a + da;
            c[(axis + 2) % 3] = b + db;
            return vertex(c[0], c[1], c[2]);
          };
          const uint32_t p00 = at(0, 0), p10 = at(1, 0), p11 = at(1, 1), p01 = at(0, 1);
          if (side == n) cube.indices.insert(cube.indices.end(), {p00, p10, p11, p00, p11, p01});
          else cube.indices.insert(cube.indices.end(), {p00, p11, p10, p00, p01, p11});
        }
    }
  const TriangleBvh bvh(cube);
  const std::vector<glm::vec3> directions = {{1, 0, 0}, {0, -1, 0}, {0, 0, 1}, {1, 1, 0}, {-1, 0, 1}, {1, 1, 1},
                                             {-1, 1, -1}, {1, 2, 0}, {2, -1, 1}, {0.5f, 0.25f, -1}};
  int inside = 0, outside = 0, wrong = 0;
  for (int i = -6; i <= 6; ++i)
    for (int j = -6; j <= 6; ++j)
      for (int k = -6; k <= 6; ++k) {
        const glm::vec3 p = glm::vec3(i, j, k) * 0.25f;  // on the grid lattice (step 0.25) or between
        const float m = std::max({std::fabs(p.x), std::fabs(p.y), std::fabs(p.z)});
        if (m == 1.0f) continue;  // on the surface
        for (const glm::vec3& d : directions) {
          const int c = bvh.countCrossings(p, d);
          if (m < 1) {
            ++inside;
            if (c != 1) ++wrong;
            EXPECT_EQ(c, 1) << "from inside (" << p.x << ", " << p.y << ", " << p.z << ") along (" << d.x << ", "
                            << d.y << ", " << d.z << ")";
          } else {
            ++outside;
            if (c != 0 && c != 2) ++wrong;
            EXPECT_TRUE(c == 0 || c == 2) << "from outside (" << p.x << ", " << p.y << ", " << p.z << ") along ("
                                          << d.x << ", " << d.y << ", " << d.z << "): " << c;
          }
          if (wrong > 20) return;
        }
      }
  EXPECT_GT(inside, 3000);
  EXPECT_GT(outside, 10000);
}

TEST(BvhDegenerate, NeverReturnsDegenerateOrNonFiniteTrianglesSeed4) {
  TriangleMesh m = randomSoup(4, 1500);
  const float nan = std::nanf(""), inf = INFINITY;
  Rng rng(4);
  std::set<uint32_t> bad;
  auto addBad = [&](const glm::vec3& a, const glm::vec3& b, const glm::vec3& c) {
    bad.insert(static_cast<uint32_t>(m.triangleCount()));
    addTriangle(&m, a, b, c);
  };
  for (int i = 0; i < 300; ++i) {
    const glm::vec3 p = uniformInBox(rng, glm::vec3(-1), glm::vec3(1)), q = p + 0.1f * unitVector(rng);
    switch (i % 6) {
      case 0: addBad(p, p, p); break;                                           // a point
      case 1: addBad(p, q, p); break;                                           // repeated corner
      case 2: addBad(glm::vec3(0.5f), glm::vec3(1.0f), glm::vec3(0.75f)); break;  // collinear, exact
      case 3: addBad(p, q, glm::vec3(nan, p.y, p.z)); break;                    // NaN corner
      case 4: addBad(p, glm::vec3(inf, 0, 0), q); break;                        // infinite corner
      case 5: addBad(glm::vec3(nan), glm::vec3(nan), glm::vec3(nan)); break;
    }
  }
  bad.insert(static_cast<uint32_t>(m.triangleCount()));  // an index past the vertices
  m.indices.insert(m.indices.end(), {0, 1, static_cast<uint32_t>(m.positions.size() + 5)});
  for (uint32_t t : bad) EXPECT_FALSE(usable(m, t)) << t;

  const TriangleBvh bvh(m);
  for (int i = 0; i < 500; ++i) {
    const glm::vec3 p = i % 3 == 0 ? pointOnSurface(m, rng) : uniformInBox(rng, glm::vec3(-1.2f), glm::vec3(1.2f));
    const ClosestPointHit c = bvh.closestPoint(p);
    ASSERT_TRUE(c.found);
    EXPECT_EQ(bad.count(c.triangle), 0u) << i;
    EXPECT_TRUE(std::isfinite(c.distance)) << i;
    const RayHit r = bvh.raycast(p, unitVector(rng));
    if (r.found) { EXPECT_EQ(bad.count(r.triangle), 0u) << i; }
    std::vector<uint32_t> found;
    bvh.trianglesInSphere(p, 0.3f, &found);
    for (uint32_t t : found) EXPECT_EQ(bad.count(t), 0u) << i;
    Aabb box;
    box.expand(p - 0.3f);
    box.expand(p + 0.3f);
    bvh.trianglesInBox(box, &found);
    for (uint32_t t : found) EXPECT_EQ(bad.count(t), 0u) << i;
  }
  // Rays straight at the exactly collinear "triangle" and through the degenerate points find nothing
  // that is degenerate either.
  const RayHit r = bvh.raycast(glm::vec3(0.75f, 0.75f, 5), glm::vec3(0, 0, -1));
  if (r.found) { EXPECT_EQ(bad.count(r.triangle), 0u); }
  checkAllQueries(m, 4, 150);
  // Non-finite queries find nothing.
  EXPECT_FALSE(bvh.closestPoint(glm::vec3(nan, 0, 0)).found);
  EXPECT_FALSE(bvh.closestPoint(glm::vec3(0), -1.0f).found);
  EXPECT_FALSE(bvh.raycast(glm::vec3(0, 0, nan), glm::vec3(1, 0, 0)).found);
  EXPECT_FALSE(bvh.raycast(glm::vec3(0), glm::vec3(inf, 0, 0)).found);
  EXPECT_EQ(bvh.countCrossings(glm::vec3(0), glm::vec3(nan)), 0);
}

TEST(BvhEmpty, EmptyAndAllDegenerateMeshesAnswerNothing) {
  TriangleMesh onlyDegenerate;
  addTriangle(&onlyDegenerate, glm::vec3(0), glm::vec3(1), glm::vec3(2));
  addTriangle(&onlyDegenerate, glm::vec3(std::nanf("")), glm::vec3(1, 0, 0), glm::vec3(0, 1, 0));
  for (const TriangleMesh& m : {TriangleMesh{}, onlyDegenerate}) {
    const TriangleBvh bvh(m);
    EXPECT_TRUE(bvh.empty());
    EXPECT_EQ(bvh.nodeCount(), 0u);
    EXPECT_EQ(bvh.depth(), 0);
    EXPECT_TRUE(bvh.bounds().empty());
    EXPECT_FALSE(bvh.closestPoint(glm::vec3(0)).found);
    EXPECT_FALSE(bvh.raycast(glm::vec3(0), glm::vec3(1, 0, 0)).found);
    EXPECT_EQ(bvh.countCrossings(glm::vec3(0), glm::vec3(1, 0, 0)), 0);
    std::vector<uint32_t> out = {7};
    bvh.trianglesInSphere(glm::vec3(0), 10, &out);
    EXPECT_TRUE(out.empty());
    out = {7};
    Aabb all;
    all.expand(glm::vec3(-10));
    all.expand(glm::vec3(10));
    bvh.trianglesInBox(all, &out);
    EXPECT_TRUE(out.empty());
  }
  const TriangleBvh defaultBuilt;
  EXPECT_TRUE(defaultBuilt.empty());
  EXPECT_FALSE(defaultBuilt.closestPoint(glm::vec3(0)).found);
}

TEST(BvhSingleTriangle, ExactAnswersSeed5) {
  //  c (0,1,0)
  //  |`.
  //  a--b (1,0,0)
  TriangleMesh m;
  addTriangle(&m, {0, 0, 0}, {1, 0, 0}, {0, 1, 0});
  const TriangleBvh bvh(m);
  EXPECT_EQ(bvh.nodeCount(), 1u);
  EXPECT_EQ(bvh.depth(), 1);
  ClosestPointHit c = bvh.closestPoint({0.25f, 0.25f, 2});
  ASSERT_TRUE(c.found);
  EXPECT_EQ(c.triangle, 0u);
  EXPECT_FLOAT_EQ(c.distance, 2);
  EXPECT_EQ(c.point, glm::vec3(0.25f, 0.25f, 0));
  EXPECT_FLOAT_EQ(c.barycentric.x, 0.5f);
  EXPECT_EQ(c.faceNormal, glm::vec3(0, 0, 1));
  EXPECT_FALSE(bvh.closestPoint({0.25f, 0.25f, 2}, 1.999f).found);  // maxDistance cut-off
  EXPECT_TRUE(bvh.closestPoint({0.25f, 0.25f, 2}, 2.0f).found);      // exactly at maxDistance counts
  c = bvh.closestPoint({2, 2, 0});                                   // edge bc, in the plane
  EXPECT_NEAR(c.distance, std::sqrt(2.0f) * 1.5f, 1e-6f);
  EXPECT_NEAR(c.barycentric.y, 0.5f, 1e-6f);

  const RayHit r = bvh.raycast({0.25f, 0.25f, -1}, {0, 0, 2});  // from behind: two-sided
  ASSERT_TRUE(r.found);
  EXPECT_FLOAT_EQ(r.t, 0.5f);
  EXPECT_EQ(r.point, glm::vec3(0.25f, 0.25f, 0));
  EXPECT_EQ(r.faceNormal, glm::vec3(0, 0, 1));
  EXPECT_FALSE(bvh.raycast({0.25f, 0.25f, -1}, {0, 0, 2}, 0.6f).found);
  EXPECT_FALSE(bvh.raycast({0.25f, 0.25f, -1}, {1, 0, 0}).found);  // parallel
  EXPECT_FALSE(bvh.raycast({0.8f, 0.8f, -1}, {0, 0, 1}).found);    // beside it
  EXPECT_EQ(bvh.countCrossings({0.25f, 0.25f, -1}, {0, 0, 1}), 1);
  EXPECT_EQ(bvh.countCrossings({0.25f, 0.25f, 1}, {0, 0, 1}), 0);

  std::vector<uint32_t> out;
  bvh.trianglesInSphere({0.25f, 0.25f, 1}, 0.999f, &out);
  EXPECT_TRUE(out.empty());
  bvh.trianglesInSphere({0.25f, 0.25f, 1}, 1.0f, &out);  // touching counts
  EXPECT_EQ(out, std::vector<uint32_t>{0});
  // The sphere is inside the triangle's box but away from the triangle: box overlap is not enough.
  bvh.trianglesInSphere({0.8f, 0.8f, 0}, 0.2f, &out);
  EXPECT_TRUE(out.empty());
  Aabb box;
  box.expand({0.8f, 0.8f, -0.1f});
  box.expand({0.9f, 0.9f, 0.1f});
  bvh.trianglesInBox(box, &out);  // ... but it is for the box query (a broad phase)
  EXPECT_EQ(out, std::vector<uint32_t>{0});
  checkAllQueries(m, 5, 200);
}

TEST(BvhMask, SkipsMaskedTrianglesSeed6) {
  const TriangleMesh soup = randomSoup(6, 1500);
  const TriangleBvh bvh(soup);
  Rng rng(6);
  std::vector<uint8_t> mask(soup.triangleCount());
  for (auto& m : mask) m = rng() % 4 == 0;  // a quarter
  std::vector<uint8_t> shortMask(mask.begin(), mask.begin() + 700);  // past its end: skipped
  const std::vector<uint8_t> none(soup.triangleCount(), 0);
  const std::vector<uint8_t> every(soup.triangleCount(), 1);
  for (int i = 0; i < 400; ++i) {
    const glm::vec3 p = uniformInBox(rng, glm::vec3(-1.3f), glm::vec3(1.3f));
    const std::string q = "query " + std::to_string(i);
    checkClosest(bvh, p, 1e30f, q + " mask", &mask);
    checkClosest(bvh, p, 0.1f, q + " mask, maxDistance", &mask);
    checkClosest(bvh, p, 1e30f, q + " short mask", &shortMask);
    checkClosest(bvh, p, 1e30f, q + " full mask", &every);
    EXPECT_FALSE(bvh.closestPoint(p, 1e30f, &none).found);
    const ClosestPointHit a = bvh.closestPoint(p, 1e30f, nullptr), b = bvh.closestPoint(p);
    EXPECT_EQ(a.triangle, b.triangle);
    EXPECT_EQ(a.distance, b.distance);
  }
}

TEST(BvhMask, TreeOverASubsetSeed10) {
  TriangleMesh soup = randomSoup(10, 1500);
  addTriangle(&soup, glm::vec3(0), glm::vec3(1), glm::vec3(2));  // degenerate, and in the mask
  Rng rng(10);
  std::vector<uint8_t> mask(soup.triangleCount() - 300);  // the last 300 are past its end: left out
  for (auto& m : mask) m = rng() % 3 == 0;
  mask.back() = 1;
  const TriangleBvh full(soup), subset(soup, mask);
  std::vector<uint32_t> inTree, wanted;
  subset.trianglesInBox(subset.bounds(), &inTree);
  std::sort(inTree.begin(), inTree.end());
  for (size_t t = 0; t < mask.size(); ++t)
    if (mask[t] && usable(soup, t)) wanted.push_back(static_cast<uint32_t>(t));
  EXPECT_EQ(inTree, wanted);
  for (int i = 0; i < 400; ++i) {
    const glm::vec3 p = uniformInBox(rng, glm::vec3(-1.3f), glm::vec3(1.3f));
    const float maxDistance = i % 2 ? 1e30f : 0.1f;
    const ClosestPointHit s = subset.closestPoint(p, maxDistance), m = full.closestPoint(p, maxDistance, &mask);
    const BruteClosest ref = bruteClosest(soup, p, maxDistance, &mask);
    ASSERT_EQ(s.found, ref.found) << i;
    ASSERT_EQ(m.found, ref.found) << i;
    if (!ref.found) continue;
    EXPECT_EQ(s.distance, m.distance) << i;  // the same arithmetic on the same triangle
    expectClose(s.distance, ref.distance, 2.0f, "subset query " + std::to_string(i));
    if (ref.secondDistance > ref.distance * 1.0001f) { EXPECT_EQ(s.triangle, ref.triangle) << i; }
    const RayHit r = subset.raycast(p, unitVector(rng));
    if (r.found) { EXPECT_TRUE(r.triangle < mask.size() && mask[r.triangle]) << i; }
  }
  const std::vector<uint8_t> none(soup.triangleCount(), 0);
  EXPECT_TRUE(TriangleBvh(soup, none).empty());
}

TEST(BvhChair, GeneratedOfficeChairSeed8) {
  GeneratedChair chair;
  ASSERT_TRUE(generateChair(defaultDesign(ChairKind::Office), &chair).ok());
  checkAllQueries(chair.mesh.mesh, 8, 150);
  // The seat/back/arm mask the sitting-pose fit uses.
  const TriangleBvh bvh(chair.mesh.mesh);
  std::vector<uint8_t> mask(chair.mesh.triangleParts.size());
  for (size_t t = 0; t < mask.size(); ++t) {
    const Part part = chair.mesh.triangleParts[t];
    mask[t] = part == Part::Seat || part == Part::Back || part == Part::Arm;
  }
  Rng rng(8);
  const Aabb box = bvh.bounds();
  for (int i = 0; i < 300; ++i)
    checkClosest(bvh, uniformInBox(rng, box.min, box.max), 1e30f, "chair mask " + std::to_string(i), &mask);
}

// Adversarial builds: all centroids in one point (no SAH split possible) and a geometric series of
// sizes (SAH peels one triangle per level): the depth stays bounded, leaves small, queries right.
TEST(BvhPathological, CoincidentCentroidsAndGeometricSizesSeed9) {
  Rng rng(9);
  TriangleMesh star;
  std::uniform_int_distribution<int> coordinate(-100, 100);
  while (star.triangleCount() < 3000) {
    // Integer corners with a + b + c = 0 exactly: every centroid is exactly the origin.
    const glm::vec3 a(coordinate(rng), coordinate(rng), coordinate(rng)), b(coordinate(rng), coordinate(rng), coordinate(rng));
    if (!isDegenerateTriangle(a, b, -(a + b))) addTriangle(&star, a, b, -(a + b));
  }
  TriangleMesh series;  // sizes and positions 2^-30 .. 2^29: very unbalanced SAH splits
  for (int i = 0; i < 60; ++i) {
    const float s = std::ldexp(1.0f, i - 30);
    addTriangle(&series, {s, 0, 0}, {2 * s, 0, 0}, {s, s, s});
  }
  for (int i = 0; i < 60; ++i) {  // and a second copy so that leaves fill up
    const float s = std::ldexp(1.0f, i - 30);
    addTriangle(&series, {s, 0, s}, {2 * s, 0, s}, {s, s, 2 * s});
  }
  for (const TriangleMesh* m : {&star, &series}) {
    const TriangleBvh bvh(*m);
    EXPECT_LE(bvh.depth(), TriangleBvh::kMaxTreeDepth);
    checkAllQueries(*m, 9, 60);
  }
  std::printf("[ BVH      ] coincident centroids: depth %d, geometric sizes: depth %d\n", TriangleBvh(star).depth(),
              TriangleBvh(series).depth());
}

}  // namespace
