// Bounding volume hierarchy over a triangle mesh (bvh.h).
// Sources:
//  - Surface-area heuristic: J. D. MacDonald, K. S. Booth, "Heuristics for ray tracing using space
//    subdivision", The Visual Computer 6(3), 1990: the cost of a split is A_left * N_left + A_right *
//    N_right (surface areas of the children's boxes times their triangle counts).
//  - Binned SAH build: I. Wald, "On fast construction of SAH-based bounding volume hierarchies", IEEE
//    Symposium on Interactive Ray Tracing 2007: triangle centroids are binned into K equal bins
//    per axis and only the K - 1 bin boundaries are evaluated, in one prefix sweep from each side.
//    Nodes split while they hold more than maxLeafTriangles (no SAH leaf-cost termination).
//  - Closest point on a triangle: C. Ericson, "Real-Time Collision Detection", 2005, Sec 5.1.5
//    (Voronoi regions of the vertices, edges and face, tested in that order).
//  - Ray-triangle: T. Moeller, B. Trumbore, "Fast, minimum storage ray-triangle intersection", Journal
//    of Graphics Tools 2(1), 1997 (two-sided: no culling on the sign of the determinant).
//  - Crossing counts: watertight ray-triangle test (Woop, Benthin, Wald 2013) with exact edge signs and
//    a symbolic-perturbation tie-break (Edelsbrunner & Muecke 1990), see WatertightRay.
//  - Ray-box: the slab test (Kay & Kajiya 1986) with the exit distance widened by a few ulps so that
//    rounding never culls a box the ray touches (Pharr, Jakob, Humphreys, PBRT 3rd ed., 3.9.2).
// Layout: nodes in depth-first order, the left child right after its parent, the right child's index in
// `first`; leaf triangles contiguous in order_ / packed_. Queries walk the tree with a fixed-size stack
// (the build bounds the depth), nearer child first.
#include "chairfit/core/bvh.h"

#include <algorithm>
#include <cfloat>
#include <cmath>

namespace chairfit {
namespace {

// Above this depth the build stops evaluating the SAH and splits at the centroid median, which halves
// the triangle count per level: the depth stays below kSahDepthLimit + 33 < kMaxTreeDepth for any
// 32-bit triangle count, so the queries' fixed stacks cannot overflow.
constexpr int kSahDepthLimit = 48;
constexpr int kMaxBins = 64;

bool finite3(const glm::vec3& v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); }

float surfaceArea(const Aabb& box) {
  if (box.empty()) return 0;
  const glm::vec3 d = box.max - box.min;
  return 2.0f * (d.x * d.y + d.y * d.z + d.z * d.x);
}

inline void expandBox(Aabb* box, const Aabb& other) {
  box->min.x = std::min(box->min.x, other.min.x);
  box->min.y = std::min(box->min.y, other.min.y);
  box->min.z = std::min(box->min.z, other.min.z);
  box->max.x = std::max(box->max.x, other.max.x);
  box->max.y = std::max(box->max.y, other.max.y);
  box->max.z = std::max(box->max.z, other.max.z);
}

// Squared distance from p to the box (0 inside).
inline float boxDistanceSquared(const Aabb& box, const glm::vec3& p) {
  const glm::vec3 d = glm::max(glm::max(box.min - p, p - box.max), glm::vec3(0.0f));
  return glm::dot(d, d);
}

inline bool boxesOverlap(const Aabb& a, const Aabb& b) {
  return a.min.x <= b.max.x && a.max.x >= b.min.x && a.min.y <= b.max.y && a.max.y >= b.min.y &&
         a.min.z <= b.max.z && a.max.z >= b.min.z;
}

// Slab test: the parameter interval [*tEnter, *tExit] of the ray inside the box, clipped to
// [tMin, tMax], the box grown by `pad` on every side; false when empty. Axes with a zero direction
// component only check the origin.
inline bool rayBox(const Aabb& box, const glm::vec3& origin, const glm::vec3& direction,
                   const glm::vec3& inverse, float tMin, float tMax, float pad, float* tEnter) {
  float t0 = tMin, t1 = tMax;
  for (int k = 0; k < 3; ++k) {
    const float lo = box.min[k] - pad, hi = box.max[k] + pad;
    if (direction[k] == 0.0f) {
      if (origin[k] < lo || origin[k] > hi) return false;
      continue;
    }
    float near = (lo - origin[k]) * inverse[k];
    float far = (hi - origin[k]) * inverse[k];
    if (near > far) std::swap(near, far);
    far += std::fabs(far) * (4.0f * FLT_EPSILON);  // PBRT's 1 + 2 gamma(3) widening
    t0 = std::max(t0, near);
    t1 = std::min(t1, far);
    if (t0 > t1) return false;
  }
  *tEnter = t0;
  return true;
}

// Ericson 5.1.5 on (a, ab = b - a, ac = c - a) with ab.ab, ab.ac, ac.ac given. Writes the closest
// point and its barycentric coordinates; returns the squared distance.
inline float closestOnTriangle(const glm::vec3& p, const glm::vec3& a, const glm::vec3& ab,
                               const glm::vec3& ac, float abab, float abac, float acac, glm::vec3* point,
                               glm::vec3* bary) {
  const glm::vec3 ap = p - a;
  const float d1 = glm::dot(ab, ap);
  const float d2 = glm::dot(ac, ap);
  glm::vec3 q;
  if (d1 <= 0 && d2 <= 0) {  // vertex region A
    q = a;
    *bary = glm::vec3(1, 0, 0);
  } else {
    // bp = ap - ab, cp = ap - ac, so ab.bp = d1 - ab.ab and so on.
    const float d3 = d1 - abab, d4 = d2 - abac;
    const float d5 = d1 - abac, d6 = d2 - acac;
    const float vc = d1 * d4 - d3 * d2;
    const float vb = d5 * d2 - d1 * d6;
    const float va = d3 * d6 - d5 * d4;
    if (d3 >= 0 && d4 <= d3) {  // vertex region B
      q = a + ab;
      *bary = glm::vec3(0, 1, 0);
    } else if (vc <= 0 && d1 >= 0 && d3 <= 0) {  // edge region AB
      const float v = d1 / (d1 - d3);
      q = a + v * ab;
      *bary = glm::vec3(1 - v, v, 0);
    } else if (d6 >= 0 && d5 <= d6) {  // vertex region C
      q = a + ac;
      *bary = glm::vec3(0, 0, 1);
    } else if (vb <= 0 && d2 >= 0 && d6 <= 0) {  // edge region AC
      const float w = d2 / (d2 - d6);
      q = a + w * ac;
      *bary = glm::vec3(1 - w, 0, w);
    } else if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0) {  // edge region BC
      const float w = (d4 - d3) / ((d4 - d3) + (d5 - d6));
      q = a + ab + w * (ac - ab);
      *bary = glm::vec3(0, 1 - w, w);
    } else {
      const float sum = va + vb + vc;  // |ab x ac|^2 in exact arithmetic
      if (sum > 0 && sum <= FLT_MAX) {  // face region
        const float denom = 1.0f / sum;
        const float v = vb * denom, w = vc * denom;
        q = a + v * ab + w * ac;
        *bary = glm::vec3(1 - v - w, v, w);
      } else {
        // Only for (nearly) degenerate triangles, where rounding leaves no region: the nearest of the
        // three edges, each clamped to its segment.
        auto onSegment = [&](const glm::vec3& s, const glm::vec3& e, float* t) {
          const float ee = glm::dot(e, e);
          *t = ee > 0 ? std::clamp(glm::dot(p - s, e) / ee, 0.0f, 1.0f) : 0.0f;
          return s + *t * e;
        };
        float tAb, tAc, tBc;
        const glm::vec3 qAb = onSegment(a, ab, &tAb), qAc = onSegment(a, ac, &tAc);
        const glm::vec3 qBc = onSegment(a + ab, ac - ab, &tBc);
        const float dAb = glm::dot(p - qAb, p - qAb), dAc = glm::dot(p - qAc, p - qAc);
        const float dBc = glm::dot(p - qBc, p - qBc);
        if (dAb <= dAc && dAb <= dBc) {
          q = qAb;
          *bary = glm::vec3(1 - tAb, tAb, 0);
        } else if (dAc <= dBc) {
          q = qAc;
          *bary = glm::vec3(1 - tAc, 0, tAc);
        } else {
          q = qBc;
          *bary = glm::vec3(0, 1 - tBc, tBc);
        }
      }
    }
  }
  *point = q;
  const glm::vec3 diff = p - q;
  return glm::dot(diff, diff);
}

// Moeller-Trumbore on (a, e1 = b - a, e2 = c - a), two-sided.
inline bool rayTriangle(const glm::vec3& origin, const glm::vec3& direction, const glm::vec3& a,
                        const glm::vec3& e1, const glm::vec3& e2, float tMin, float tMax, float* tOut,
                        float* uOut, float* vOut) {
  const glm::vec3 pvec = glm::cross(direction, e2);
  const float det = glm::dot(e1, pvec);
  if (det == 0.0f || !std::isfinite(det)) return false;  // parallel to the plane
  const float inverse = 1.0f / det;
  const glm::vec3 s = origin - a;
  const float u = glm::dot(s, pvec) * inverse;
  if (!(u >= 0.0f && u <= 1.0f)) return false;
  const glm::vec3 qvec = glm::cross(s, e1);
  const float v = glm::dot(direction, qvec) * inverse;
  if (!(v >= 0.0f && u + v <= 1.0f)) return false;
  const float t = glm::dot(e2, qvec) * inverse;
  if (!(t >= tMin && t <= tMax)) return false;
  *tOut = t;
  *uOut = u;
  *vOut = v;
  return true;
}

// Ray-triangle test for counting crossings: Woop, Benthin, Wald, "Watertight ray/triangle intersection",
// JCGT 2(1), 2013. The corners are moved to ray space (origin at 0, direction along +z after a
// permutation and shear), the same way for every triangle, so triangles sharing a corner see the
// same 2D point. The sign of each edge function is exact (float products are exact in double), and an
// edge function that is exactly zero is decided by symbolic perturbation of the origin to (eps, eps^2)
// (Edelsbrunner & Muecke 1990, "Simulation of simplicity"): antisymmetric per edge, never zero for a
// non-degenerate projected edge. The ray then lies inside exactly one of two triangles meeting at an
// edge or inside all or none of a fold, so for a closed mesh the parity of the count is exact.
class WatertightRay {
 public:
  WatertightRay(const glm::vec3& origin, const glm::vec3& direction) : origin_(origin) {
    const glm::vec3 ad = glm::abs(direction);
    kz_ = ad.x >= ad.y && ad.x >= ad.z ? 0 : (ad.y >= ad.z ? 1 : 2);
    kx_ = (kz_ + 1) % 3;
    ky_ = (kx_ + 1) % 3;
    if (direction[kz_] < 0) std::swap(kx_, ky_);  // keeps the winding
    sx_ = direction[kx_] / direction[kz_];
    sy_ = direction[ky_] / direction[kz_];
    sz_ = 1.0f / direction[kz_];
  }
  // Whether the (perturbed) ray meets triangle (a, b, c) at t > 0.
  bool crossesForward(const glm::vec3& a, const glm::vec3& b, const glm::vec3& c) const {
    const glm::vec3 A = shear(a), B = shear(b), C = shear(c);
    double u, v, w;
    const int su = edgeSign(B, C, &u);
    if (su == 0 || edgeSign(C, A, &v) != su || edgeSign(A, B, &w) != su) return false;
    const double det = u + v + w;
    const double t = u * A.z + v * B.z + w * C.z;  // the hit's t times det
    return det != 0 && (det > 0 ? t > 0 : t < 0);
  }

 private:
  glm::vec3 shear(const glm::vec3& p) const {
    const glm::vec3 q = p - origin_;
    return {q[kx_] - sx_ * q[kz_], q[ky_] - sy_ * q[kz_], sz_ * q[kz_]};
  }
  // Sign of the 2D cross product p x q (which side of the edge pq the origin lies on), perturbed.
  static int edgeSign(const glm::vec3& p, const glm::vec3& q, double* value) {
    const double e = double(p.x) * double(q.y) - double(p.y) * double(q.x);
    *value = e;
    if (e != 0) return e > 0 ? 1 : -1;
    // e(origin + (eps, eps^2)) = e - eps (q.y - p.y) + eps^2 (q.x - p.x); float differences have exact signs.
    const float dy = q.y - p.y, dx = q.x - p.x;
    if (dy != 0) return dy < 0 ? 1 : -1;
    if (dx != 0) return dx > 0 ? 1 : -1;
    return 0;  // the edge projects to a point
  }
  glm::vec3 origin_;
  int kx_, ky_, kz_;
  float sx_, sy_, sz_;
};

struct BuildTask {
  uint32_t begin, end;
  uint32_t parent;  // the inner node whose right child this is, or kNoParent for the root and left children
  int depth;
};
constexpr uint32_t kNoParent = 0xffffffffu;

// ---- TriangleBvh::build, stage by stage ----

// A usable triangle as the build sorts it: its box, centroid and index. Kept contiguous so that each node's
// pass over its range is sequential; partitioned in place as the tree grows.
struct BuildRecord {
  Aabb box;
  glm::vec3 centroid;
  uint32_t triangle;
};

// The triangles the tree holds: those the mask keeps, with indices in range and not degenerate.
std::vector<BuildRecord> buildRecords(const TriangleMesh& mesh, const std::vector<uint8_t>* triangleMask) {
  const size_t triangleCount = mesh.triangleCount();
  const size_t vertexCount = mesh.vertexCount();
  std::vector<BuildRecord> records;
  records.reserve(triangleCount);
  for (size_t t = 0; t < triangleCount; ++t) {
    if (triangleMask && (t >= triangleMask->size() || (*triangleMask)[t] == 0)) continue;
    const uint32_t* idx = &mesh.indices[t * 3];
    if (idx[0] >= vertexCount || idx[1] >= vertexCount || idx[2] >= vertexCount) continue;
    const glm::vec3 a = mesh.positions[idx[0]], b = mesh.positions[idx[1]], c = mesh.positions[idx[2]];
    if (isDegenerateTriangle(a, b, c)) continue;
    BuildRecord r;
    r.box.min = glm::min(a, glm::min(b, c));
    r.box.max = glm::max(a, glm::max(b, c));
    r.centroid = (a + b + c) * (1.0f / 3.0f);
    r.triangle = static_cast<uint32_t>(t);
    records.push_back(r);
  }
  return records;
}

// The binned SAH's working arrays, made once per build and reused at every node.
struct SahScratch {
  struct Bin {
    Aabb box;
    uint32_t count = 0;
  };
  Bin binned[3][kMaxBins];
  float rightArea[kMaxBins];
  uint32_t rightCount[kMaxBins];
};

// A node's split plane: between bins `bin` and bin + 1 of `axis` (axis -1: none found), with the binning's
// origin and scale so that the partition puts each triangle in the bin the cost was counted for.
struct SahSplit {
  int axis = -1, bin = -1;
  glm::vec3 origin{0}, scale{0};
  int bins = 0;
  int binOf(const BuildRecord& r, int a) const {
    return std::min(bins - 1, static_cast<int>((r.centroid[a] - origin[a]) * scale[a]));
  }
};

// Binned SAH (Wald 2007): centroids into `bins` equal bins per axis, in one pass for the three axes; then the
// bins - 1 planes per axis from prefix sweeps. An axis on which the centroids are flat (or too close for the
// bin scale to be finite) has no candidate; so has every axis when the SAH is not `allowed` (too deep).
SahSplit findSahSplit(const BuildRecord* first, const BuildRecord* last, const Aabb& centroidBox, int bins, bool allowed,
                      SahScratch* scratch) {
  SahSplit split;
  split.bins = bins;
  split.origin = centroidBox.min;
  const glm::vec3 extent = centroidBox.max - centroidBox.min;
  bool active[3] = {false, false, false};
  if (allowed) {
    for (int axis = 0; axis < 3; ++axis) {
      split.scale[axis] = static_cast<float>(bins) / extent[axis];
      active[axis] = extent[axis] > 0 && split.scale[axis] <= FLT_MAX;
      for (int b = 0; b < bins; ++b) scratch->binned[axis][b] = SahScratch::Bin{};
    }
  }
  for (int axis = 0; axis < 3; ++axis) {
    if (!active[axis]) continue;
    SahScratch::Bin* axisBins = scratch->binned[axis];
    const float lo = centroidBox.min[axis], sc = split.scale[axis];
    for (const BuildRecord* r = first; r != last; ++r) {
      SahScratch::Bin& bin = axisBins[std::min(bins - 1, static_cast<int>((r->centroid[axis] - lo) * sc))];
      expandBox(&bin.box, r->box);
      ++bin.count;
    }
  }
  float bestCost = INFINITY;
  for (int axis = 0; axis < 3; ++axis) {
    if (!active[axis]) continue;
    const SahScratch::Bin* axisBins = scratch->binned[axis];
    Aabb sweep;
    uint32_t n = 0;
    for (int b = bins - 1; b > 0; --b) {
      expandBox(&sweep, axisBins[b].box);
      n += axisBins[b].count;
      scratch->rightArea[b] = surfaceArea(sweep);
      scratch->rightCount[b] = n;
    }
    sweep = Aabb{};
    n = 0;
    for (int b = 0; b < bins - 1; ++b) {  // the plane between bins b and b + 1
      expandBox(&sweep, axisBins[b].box);
      n += axisBins[b].count;
      if (n == 0 || scratch->rightCount[b + 1] == 0) continue;
      const float cost = surfaceArea(sweep) * n + scratch->rightArea[b + 1] * scratch->rightCount[b + 1];
      if (cost < bestCost) {
        bestCost = cost;
        split.axis = axis;
        split.bin = b;
      }
    }
  }
  return split;
}

// Partitions a node's records at the split, or, with none (too deep for the SAH, or every centroid in one
// point), at the median of the centroids' widest axis (equal centroids ordered by triangle index). Returns
// the first record of the right half.
BuildRecord* partitionRecords(BuildRecord* first, BuildRecord* last, const SahSplit& split, const Aabb& centroidBox) {
  if (split.axis >= 0)
    return std::partition(first, last, [&](const BuildRecord& r) { return split.binOf(r, split.axis) <= split.bin; });
  const glm::vec3 extent = centroidBox.max - centroidBox.min;
  const int axis = extent.x >= extent.y && extent.x >= extent.z ? 0 : (extent.y >= extent.z ? 1 : 2);
  BuildRecord* middle = first + (last - first) / 2;
  std::nth_element(first, middle, last, [axis](const BuildRecord& l, const BuildRecord& r) {
    return l.centroid[axis] < r.centroid[axis] || (l.centroid[axis] == r.centroid[axis] && l.triangle < r.triangle);
  });
  return middle;
}

}  // namespace


bool isDegenerateTriangle(const glm::vec3& a, const glm::vec3& b, const glm::vec3& c) {
  if (!finite3(a) || !finite3(b) || !finite3(c)) return true;
  const glm::vec3 n = glm::cross(b - a, c - a);
  const float n2 = glm::dot(n, n);
  return !(n2 > 0.0f && n2 <= FLT_MAX);
}

glm::vec3 closestPointOnTriangle(const glm::vec3& p, const glm::vec3& a, const glm::vec3& b,
                                 const glm::vec3& c, glm::vec3* bary) {
  const glm::vec3 ab = b - a, ac = c - a;
  glm::vec3 point, uvw;
  closestOnTriangle(p, a, ab, ac, glm::dot(ab, ab), glm::dot(ab, ac), glm::dot(ac, ac), &point, &uvw);
  if (bary) *bary = uvw;
  return point;
}

bool intersectRayTriangle(const glm::vec3& origin, const glm::vec3& direction, const glm::vec3& a,
                          const glm::vec3& b, const glm::vec3& c, float tMin, float tMax, float* t,
                          float* u, float* v) {
  float tt, uu, vv;
  if (!rayTriangle(origin, direction, a, b - a, c - a, tMin, tMax, &tt, &uu, &vv)) return false;
  *t = tt;
  if (u) *u = uu;
  if (v) *v = vv;
  return true;
}

TriangleBvh::TriangleBvh(const TriangleMesh& mesh, const BvhBuildOptions& options) : mesh_(mesh) {
  build(options, nullptr);
}

TriangleBvh::TriangleBvh(const TriangleMesh& mesh, const std::vector<uint8_t>& triangleMask,
                         const BvhBuildOptions& options)
    : mesh_(mesh) {
  build(options, &triangleMask);
}

// Top down, depth first with an explicit stack (left child right after its parent): each node's box, then a
// leaf or a split (findSahSplit, partitionRecords); finally the triangles packed in the leaves' order.
void TriangleBvh::build(const BvhBuildOptions& options, const std::vector<uint8_t>* triangleMask) {
  const uint32_t maxLeaf = static_cast<uint32_t>(std::clamp(options.maxLeafTriangles, 1, 255));
  const int bins = std::clamp(options.sahBins, 2, kMaxBins);
  std::vector<BuildRecord> records = buildRecords(mesh_, triangleMask);
  nodes_.clear();
  order_.clear();
  packed_.clear();
  depth_ = 0;
  if (records.empty()) return;
  nodes_.reserve(2 * (records.size() / maxLeaf + 1));

  SahScratch scratch;
  std::vector<BuildTask> tasks;
  tasks.push_back({0, static_cast<uint32_t>(records.size()), kNoParent, 1});
  while (!tasks.empty()) {
    const BuildTask task = tasks.back();
    tasks.pop_back();
    const uint32_t nodeIndex = static_cast<uint32_t>(nodes_.size());
    nodes_.emplace_back();
    if (task.parent != kNoParent) nodes_[task.parent].first = nodeIndex;
    depth_ = std::max(depth_, task.depth);

    BuildRecord* first = records.data() + task.begin;
    BuildRecord* last = records.data() + task.end;
    Aabb box, centroidBox;
    for (const BuildRecord* r = first; r != last; ++r) {
      expandBox(&box, r->box);
      centroidBox.expand(r->centroid);
    }
    nodes_[nodeIndex].box = box;
    const uint32_t count = task.end - task.begin;
    if (count <= maxLeaf) {
      nodes_[nodeIndex].first = task.begin;
      nodes_[nodeIndex].count = count;
      continue;
    }
    const SahSplit split = findSahSplit(first, last, centroidBox, bins, task.depth <= kSahDepthLimit, &scratch);
    const uint32_t mid = static_cast<uint32_t>(partitionRecords(first, last, split, centroidBox) - records.data());
    nodes_[nodeIndex].count = 0;
    tasks.push_back({mid, task.end, nodeIndex, task.depth + 1});  // right, built after the left subtree
    tasks.push_back({task.begin, mid, kNoParent, task.depth + 1});  // left: the next node, nodeIndex + 1
  }

  order_.resize(records.size());
  for (size_t i = 0; i < records.size(); ++i) order_[i] = records[i].triangle;
  packTriangles();
}

// Each triangle's query data (packed_) in order_'s order.
void TriangleBvh::packTriangles() {
  packed_.resize(order_.size());
  for (size_t i = 0; i < order_.size(); ++i) {
    const uint32_t t = order_[i];
    const glm::vec3 a = mesh_.vertex(t, 0), b = mesh_.vertex(t, 1), c = mesh_.vertex(t, 2);
    PackedTriangle& p = packed_[i];
    p.a = a;
    p.ab = b - a;
    p.ac = c - a;
    p.abab = glm::dot(p.ab, p.ab);
    p.abac = glm::dot(p.ab, p.ac);
    p.acac = glm::dot(p.ac, p.ac);
    const glm::vec3 n = glm::cross(p.ab, p.ac);  // scaled first: |n|^2 of a tiny triangle may underflow
    p.normal = glm::normalize(n / std::max(std::fabs(n.x), std::max(std::fabs(n.y), std::fabs(n.z))));
    p.triangle = t;
  }
}

Aabb TriangleBvh::bounds() const { return nodes_.empty() ? Aabb{} : nodes_[0].box; }

ClosestPointHit TriangleBvh::closestPoint(const glm::vec3& p, float maxDistance) const {
  return closestPoint(p, maxDistance, nullptr);
}

ClosestPointHit TriangleBvh::closestPoint(const glm::vec3& p, float maxDistance,
                                          const std::vector<uint8_t>* triangleMask) const {
  ClosestPointHit hit;
  if (nodes_.empty() || !finite3(p) || !(maxDistance >= 0)) return hit;
  const uint8_t* mask = triangleMask ? triangleMask->data() : nullptr;
  const size_t maskSize = triangleMask ? triangleMask->size() : 0;

  // best2 is the squared search radius: maxDistance until a triangle is found, then the best distance.
  // Triangles exactly at maxDistance count; afterwards only strictly nearer ones replace the best.
  float best2 = maxDistance * maxDistance;
  bool found = false;
  uint32_t bestSlot = 0;
  glm::vec3 bestPoint(0), bestBary(0);

  struct Entry {
    uint32_t node;
    float distance2;
  };
  Entry stack[kMaxTreeDepth];
  int size = 0;
  const float rootDistance2 = boxDistanceSquared(nodes_[0].box, p);
  if (rootDistance2 > best2) return hit;
  stack[size++] = {0, rootDistance2};
  while (size > 0) {
    const Entry entry = stack[--size];
    if (entry.distance2 > best2) continue;
    uint32_t nodeIndex = entry.node;
    bool pruned = false;
    while (nodes_[nodeIndex].count == 0) {
      uint32_t nearIndex = nodeIndex + 1, farIndex = nodes_[nodeIndex].first;
      float nearDistance2 = boxDistanceSquared(nodes_[nearIndex].box, p);
      float farDistance2 = boxDistanceSquared(nodes_[farIndex].box, p);
      if (farDistance2 < nearDistance2) {
        std::swap(nearIndex, farIndex);
        std::swap(nearDistance2, farDistance2);
      }
      if (nearDistance2 > best2) {
        pruned = true;
        break;
      }
      if (farDistance2 <= best2) stack[size++] = {farIndex, farDistance2};
      nodeIndex = nearIndex;
    }
    if (pruned) continue;
    const Node& leaf = nodes_[nodeIndex];
    for (uint32_t i = leaf.first, end = leaf.first + leaf.count; i < end; ++i) {
      if (mask && (order_[i] >= maskSize || mask[order_[i]] == 0)) continue;
      const PackedTriangle& tri = packed_[i];
      // The distance to the triangle's plane bounds the distance to the triangle from below.
      const float planeDistance = glm::dot(tri.normal, p - tri.a);
      if (planeDistance * planeDistance > best2) continue;
      glm::vec3 point, bary;
      const float d2 = closestOnTriangle(p, tri.a, tri.ab, tri.ac, tri.abab, tri.abac, tri.acac, &point, &bary);
      if (d2 < best2 || (!found && d2 <= best2)) {
        best2 = d2;
        found = true;
        bestSlot = i;
        bestPoint = point;
        bestBary = bary;
      }
    }
  }
  if (!found) return hit;
  hit.found = true;
  hit.triangle = packed_[bestSlot].triangle;
  hit.point = bestPoint;
  hit.distance = std::sqrt(best2);
  hit.barycentric = bestBary;
  hit.faceNormal = packed_[bestSlot].normal;
  return hit;
}

// Calls visit(slot, tMax) for the triangles of every leaf whose box (grown by pad) the ray meets within
// [tMin, tMax], nearer boxes first; visit returns the new tMax (tMax unchanged to see every candidate).
template <typename Visit>
void TriangleBvh::forEachRayCandidate(const glm::vec3& origin, const glm::vec3& direction, float tMin,
                                      float tMax, float pad, Visit&& visit) const {
  if (nodes_.empty() || !finite3(origin) || !finite3(direction) || direction == glm::vec3(0)) return;
  if (!(tMin <= tMax)) return;
  const glm::vec3 inverse(1.0f / direction.x, 1.0f / direction.y, 1.0f / direction.z);
  struct Entry {
    uint32_t node;
    float tEnter;
  };
  Entry stack[kMaxTreeDepth];
  int size = 0;
  float tEnter;
  if (!rayBox(nodes_[0].box, origin, direction, inverse, tMin, tMax, pad, &tEnter)) return;
  stack[size++] = {0, tEnter};
  while (size > 0) {
    const Entry entry = stack[--size];
    if (entry.tEnter > tMax) continue;
    uint32_t nodeIndex = entry.node;
    bool missed = false;
    while (nodes_[nodeIndex].count == 0) {
      uint32_t nearIndex = nodeIndex + 1, farIndex = nodes_[nodeIndex].first;
      float nearT, farT;
      const bool nearHit = rayBox(nodes_[nearIndex].box, origin, direction, inverse, tMin, tMax, pad, &nearT);
      const bool farHit = rayBox(nodes_[farIndex].box, origin, direction, inverse, tMin, tMax, pad, &farT);
      if (nearHit && farHit) {
        if (farT < nearT) {
          std::swap(nearIndex, farIndex);
          std::swap(nearT, farT);
        }
        stack[size++] = {farIndex, farT};
      } else if (farHit) {
        nearIndex = farIndex;
      } else if (!nearHit) {
        missed = true;
        break;
      }
      nodeIndex = nearIndex;
    }
    if (missed) continue;
    const Node& leaf = nodes_[nodeIndex];
    for (uint32_t i = leaf.first, end = leaf.first + leaf.count; i < end; ++i) tMax = visit(i, tMax);
  }
}

RayHit TriangleBvh::raycast(const glm::vec3& origin, const glm::vec3& direction, float tMin, float tMax) const {
  RayHit hit;
  uint32_t bestSlot = 0;
  forEachRayCandidate(origin, direction, tMin, tMax, 0.0f, [&](uint32_t slot, float currentMax) {
    const PackedTriangle& tri = packed_[slot];
    float t, u, v;
    if (!rayTriangle(origin, direction, tri.a, tri.ab, tri.ac, tMin, currentMax, &t, &u, &v))
      return currentMax;
    // Equal t (a shared edge): keep the first one found.
    if (hit.found && t >= hit.t) return currentMax;
    hit.found = true;
    hit.t = t;
    bestSlot = slot;
    return t;
  });
  if (!hit.found) return hit;
  hit.triangle = packed_[bestSlot].triangle;
  hit.point = origin + hit.t * direction;
  hit.faceNormal = packed_[bestSlot].normal;
  return hit;
}

int TriangleBvh::countCrossings(const glm::vec3& origin, const glm::vec3& direction) const {
  if (nodes_.empty() || !finite3(origin) || !finite3(direction) || direction == glm::vec3(0)) return 0;
  const WatertightRay ray(origin, direction);
  // Boxes padded by far more than the shear's rounding (a few ulps of the distance from the origin), so
  // the slab test never drops a triangle the exact 2D test accepts.
  const glm::vec3 reach = glm::max(glm::abs(nodes_[0].box.max - origin), glm::abs(nodes_[0].box.min - origin));
  const float pad = 1e-5f * std::max(reach.x, std::max(reach.y, reach.z));
  int count = 0;
  forEachRayCandidate(origin, direction, 0.0f, INFINITY, pad, [&](uint32_t slot, float tMax) {
    // The mesh's own corners (not packed_'s a + ab), so that triangles sharing a corner see the same
    // sheared point.
    const uint32_t* idx = &mesh_.indices[size_t(order_[slot]) * 3];
    if (ray.crossesForward(mesh_.positions[idx[0]], mesh_.positions[idx[1]], mesh_.positions[idx[2]])) ++count;
    return tMax;
  });
  return count;
}

void TriangleBvh::trianglesInSphere(const glm::vec3& centre, float radius, std::vector<uint32_t>* out) const {
  out->clear();
  if (nodes_.empty() || !finite3(centre) || !(radius >= 0)) return;
  const float radius2 = radius * radius;
  // Boxes are pruned with a relative margin so that rounding in the box distance never drops a
  // triangle the exact test would accept.
  const float boxRadius2 = radius2 * (1.0f + 1e-5f) + FLT_MIN;
  uint32_t stack[kMaxTreeDepth];
  int size = 0;
  if (boxDistanceSquared(nodes_[0].box, centre) > boxRadius2) return;
  stack[size++] = 0;
  while (size > 0) {
    const Node& node = nodes_[stack[--size]];
    if (node.count == 0) {
      const uint32_t index = static_cast<uint32_t>(&node - nodes_.data());
      if (boxDistanceSquared(nodes_[node.first].box, centre) <= boxRadius2) stack[size++] = node.first;
      if (boxDistanceSquared(nodes_[index + 1].box, centre) <= boxRadius2) stack[size++] = index + 1;
      continue;
    }
    for (uint32_t i = node.first, end = node.first + node.count; i < end; ++i) {
      const PackedTriangle& tri = packed_[i];
      glm::vec3 point, bary;
      if (closestOnTriangle(centre, tri.a, tri.ab, tri.ac, tri.abab, tri.abac, tri.acac, &point, &bary) <= radius2)
        out->push_back(tri.triangle);
    }
  }
}

void TriangleBvh::trianglesInBox(const Aabb& box, std::vector<uint32_t>* out) const {
  out->clear();
  if (nodes_.empty() || box.empty()) return;
  uint32_t stack[kMaxTreeDepth];
  int size = 0;
  if (!boxesOverlap(nodes_[0].box, box)) return;
  stack[size++] = 0;
  while (size > 0) {
    const uint32_t index = stack[--size];
    const Node& node = nodes_[index];
    if (node.count == 0) {
      if (boxesOverlap(nodes_[node.first].box, box)) stack[size++] = node.first;
      if (boxesOverlap(nodes_[index + 1].box, box)) stack[size++] = index + 1;
      continue;
    }
    for (uint32_t i = node.first, end = node.first + node.count; i < end; ++i) {
      const uint32_t t = order_[i];
      Aabb triangleBox;
      triangleBox.expand(mesh_.vertex(t, 0));
      triangleBox.expand(mesh_.vertex(t, 1));
      triangleBox.expand(mesh_.vertex(t, 2));
      if (boxesOverlap(triangleBox, box)) out->push_back(t);
    }
  }
}

}  // namespace chairfit
