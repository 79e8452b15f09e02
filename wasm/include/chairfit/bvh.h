// A bounding volume hierarchy over a triangle mesh, for the fit's closest-point, contact and collision
// queries (Mao et al. 2021, Sec 5.2, eqs. 3-4: distances from body vertices to the chair surface).
// Structure after three-mesh-bvh and embree (../shared/STYLE.md): a flat node array built once by
// binned surface-area-heuristic splits, leaves of at most `maxLeafTriangles` triangles stored as a
// contiguous range of a reordered triangle index list; queries are iterative with an explicit stack and
// visit the nearer child first. Every query is checked against brute force in tests/native/bvh_test.cpp.
#pragma once
#include <cstdint>
#include <functional>
#include <vector>

#include <glm/glm.hpp>

#include "chairfit/mesh.h"

namespace chairfit {

struct BvhBuildOptions {
  int maxLeafTriangles = 4;
  int sahBins = 12;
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

  const TriangleMesh& mesh() const { return mesh_; }
  bool empty() const { return nodes_.empty(); }
  size_t nodeCount() const { return nodes_.size(); }
  Aabb bounds() const;

  // Nearest point of the surface within maxDistance of p (ties: any of the nearest).
  ClosestPointHit closestPoint(const glm::vec3& p, float maxDistance = 1e30f) const;

  // First intersection along the ray within [tMin, tMax] (two-sided triangles, Moeller-Trumbore).
  RayHit raycast(const glm::vec3& origin, const glm::vec3& direction, float tMin = 0,
                 float tMax = 1e30f) const;

  // Every triangle with a point within `radius` of `centre`, in no particular order (exact
  // triangle-sphere test, not just box overlap).
  void trianglesInSphere(const glm::vec3& centre, float radius, std::vector<uint32_t>* out) const;

  // Every triangle whose bounding box overlaps `box` (a broad phase).
  void trianglesInBox(const Aabb& box, std::vector<uint32_t>* out) const;

  // Number of crossings of the ray (origin, direction) with the surface; odd = inside for a closed
  // mesh. Use for inside tests of watertight parts only.
  int countCrossings(const glm::vec3& origin, const glm::vec3& direction) const;

 private:
  struct Node {
    Aabb box;
    uint32_t first = 0;  // leaf: first index into order_; inner: index of the right child (left = this + 1)
    uint32_t count = 0;  // leaf: number of triangles; inner: 0
  };
  TriangleMesh mesh_;
  std::vector<Node> nodes_;
  std::vector<uint32_t> order_;  // triangle indices, leaf ranges contiguous
};

// Closest point on triangle (a, b, c) to p (Ericson, Real-Time Collision Detection, 5.1.5); writes the
// barycentric coordinates when bary is not null.
glm::vec3 closestPointOnTriangle(const glm::vec3& p, const glm::vec3& a, const glm::vec3& b,
                                 const glm::vec3& c, glm::vec3* bary = nullptr);

}  // namespace chairfit
