// A bounding volume hierarchy over a triangle mesh, for the fit's closest-point, contact and collision
// queries (Mao et al. 2021, Sec 5.2, eqs. 3-4: distances from body vertices to the chair surface).
// Structure after three-mesh-bvh and embree: a flat node array built once by
// binned surface-area-heuristic splits, leaves of at most `maxLeafTriangles` triangles stored as a
// contiguous range of a reordered triangle index list; queries are iterative with an explicit stack and
// visit the nearer child first. Every query is checked against brute force in tests/native/core/bvh_test.cpp.
// Sources: surface-area heuristic (MacDonald & Booth 1990), binned SAH build (Wald 2007), closest point
// on a triangle (Ericson 2005, 5.1.5), ray-triangle test (Moeller & Trumbore 1997), watertight crossing
// counts (Woop, Benthin & Wald 2013); see bvh.cpp.
#pragma once
#include <cstdint>
#include <functional>
#include <vector>

#include <glm/glm.hpp>

#include "chairfit/core/mesh.h"

namespace chairfit {

struct BvhBuildOptions {
  int maxLeafTriangles = 4;  // every leaf holds 1..maxLeafTriangles triangles (clamped to 1..255)
  int sahBins = 12;          // SAH candidate bins per axis and node (clamped to 2..64)
};

// The closest point of the mesh to a query point.
struct ClosestPointHit {
  bool found = false;        // false when no triangle lies within maxDistance (or the mesh is empty)
  uint32_t triangle = 0;     // index into the mesh's triangles (not the BVH's reordered list)
  glm::vec3 point{0};        // closest point on that triangle
  float distance = 0;        // |query - point|
  glm::vec3 barycentric{0};  // of `point` in the triangle (u, v, w for corners 0, 1, 2)
  glm::vec3 faceNormal{0, 1, 0};  // unit geometric normal of the triangle (corner order, right hand)
};

// The first hit of a ray.
struct RayHit {
  bool found = false;
  uint32_t triangle = 0;
  float t = 0;               // hit = origin + t * direction (direction need not be unit; t is in its units)
  glm::vec3 point{0};
  glm::vec3 faceNormal{0, 1, 0};
};

class TriangleBvh {
 public:
  TriangleBvh() = default;
  // Builds over `mesh` (copied). Degenerate (zero-area) triangles are kept out of the tree, so no
  // query returns them; non-finite vertices make their triangles degenerate too.
  explicit TriangleBvh(const TriangleMesh& mesh, const BvhBuildOptions& options = {});
  // Builds over the triangles t with triangleMask[t] != 0 only (t past the mask's end: left out);
  // answers still name the mesh's triangle indices. For a subset queried many times (the seat, back
  // and arms during a fit) this is much faster than the masked closestPoint below.
  TriangleBvh(const TriangleMesh& mesh, const std::vector<uint8_t>& triangleMask,
              const BvhBuildOptions& options = {});

  const TriangleMesh& mesh() const { return mesh_; }
  bool empty() const { return nodes_.empty(); }
  size_t nodeCount() const { return nodes_.size(); }
  Aabb bounds() const;

  // Nearest point of the surface within maxDistance of p (ties: any of the nearest). Not found for a
  // non-finite p or a negative maxDistance.
  ClosestPointHit closestPoint(const glm::vec3& p, float maxDistance = 1e30f) const;
  // The same over a subset of the triangles: triangle t is skipped when triangleMask[t] == 0 or t is
  // past the mask's end (e.g. a mask of seat/back/arm labels). A null mask skips nothing. The tree
  // knows nothing of the mask, so far from every unmasked triangle the search visits many boxes: give
  // a maxDistance, or build a TriangleBvh over the subset when one mask serves many queries.
  ClosestPointHit closestPoint(const glm::vec3& p, float maxDistance,
                               const std::vector<uint8_t>* triangleMask) const;

  // First intersection along the ray within [tMin, tMax] (two-sided triangles, Moeller-Trumbore).
  RayHit raycast(const glm::vec3& origin, const glm::vec3& direction, float tMin = 0,
                 float tMax = 1e30f) const;

  // Every triangle with a point within `radius` of `centre`, in no particular order (exact
  // triangle-sphere test, not just box overlap). `out` is cleared first.
  void trianglesInSphere(const glm::vec3& centre, float radius, std::vector<uint32_t>* out) const;

  // Every triangle whose bounding box overlaps `box`, touching included (a broad phase). `out` is
  // cleared first.
  void trianglesInBox(const Aabb& box, std::vector<uint32_t>* out) const;

  // Number of triangles the ray (origin, direction) crosses at t > 0; odd = inside for a closed mesh
  // (every edge shared by an even number of triangles with bitwise equal corners; any winding). Every
  // hit counts, but a ray through a shared edge or vertex is given to exactly one triangle of each pair
  // meeting there (a watertight test with a symbolic tie-break), so it counts one crossing where it
  // passes through the surface and zero or two where it grazes a fold (silhouette edge or vertex):
  // the parity is exact, not subject to rounding, unless the origin lies on the surface. Coincident
  // duplicate faces each count. Use for inside tests of watertight parts only.
  int countCrossings(const glm::vec3& origin, const glm::vec3& direction) const;

  // Depth of the tree (1 for a single leaf, 0 when empty). At most kMaxTreeDepth by construction.
  int depth() const { return depth_; }
  static constexpr int kMaxTreeDepth = 96;

 private:
  struct alignas(32) Node {  // 32 bytes: never straddles a cache line
    Aabb box;
    uint32_t first = 0;  // leaf: first index into order_; inner: index of the right child (left = this + 1)
    uint32_t count = 0;  // leaf: number of triangles; inner: 0
  };
  // One triangle's data for the queries, stored in order_'s order so that a leaf's triangles are
  // contiguous (one 64-byte line each): corner a, edges ab and ac with their dot products (Ericson's
  // d3..d6 follow from d1, d2 without touching b and c), the unit normal and the mesh's index.
  struct alignas(64) PackedTriangle {  // one cache line
    glm::vec3 a;
    float abab;
    glm::vec3 ab;
    float abac;
    glm::vec3 ac;
    float acac;
    glm::vec3 normal;
    uint32_t triangle;
  };
  void build(const BvhBuildOptions& options, const std::vector<uint8_t>* triangleMask);
  void packTriangles();
  template <typename Visit> void forEachRayCandidate(const glm::vec3& origin, const glm::vec3& direction,
                                                     float tMin, float tMax, float pad, Visit&& visit) const;

  TriangleMesh mesh_;
  std::vector<Node> nodes_;
  std::vector<uint32_t> order_;  // triangle indices, leaf ranges contiguous
  std::vector<PackedTriangle> packed_;  // packed_[i] describes triangle order_[i]
  int depth_ = 0;
};

// Whether the BVH leaves a triangle out: a non-finite corner, or an area that is zero (or overflows)
// in float arithmetic.
bool isDegenerateTriangle(const glm::vec3& a, const glm::vec3& b, const glm::vec3& c);

// Moeller-Trumbore ray-triangle intersection, two-sided: true when origin + t * direction hits the
// triangle (barycentric u, v of corners 1, 2 both >= 0 with u + v <= 1) for t in [tMin, tMax].
bool intersectRayTriangle(const glm::vec3& origin, const glm::vec3& direction, const glm::vec3& a,
                          const glm::vec3& b, const glm::vec3& c, float tMin, float tMax, float* t,
                          float* u = nullptr, float* v = nullptr);

// Closest point on triangle (a, b, c) to p (Ericson, Real-Time Collision Detection, 5.1.5); writes the
// barycentric coordinates when bary is not null. Also safe for degenerate triangles (falls back to the
// nearest edge).
glm::vec3 closestPointOnTriangle(const glm::vec3& p, const glm::vec3& a, const glm::vec3& b,
                                 const glm::vec3& c, glm::vec3* bary = nullptr);

}  // namespace chairfit
