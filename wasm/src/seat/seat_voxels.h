// Internal to seat_deformation.cpp: the chair voxelised in the seat frame (Mao et al. 2021, Sec 5.3:
// "we voxelize the chair model"). Not a public header.
//
// Solid voxels:
//  1 every voxel a triangle passes through (exact triangle-box overlap, Akenine-Moeller 2001), so thin
//    sheets, rods and shells are never lost between samples;
//  2 the inside of the seat and back slabs, per column, between the surface maps' front and back values
//    (FitScene: the seat's top and underside along Y, the back's front and rear face along Z), which
//    fills closed cushions and boards without relying on the parity of rays through interpenetrating
//    components;
// restricted to a domain box (the seat and back near the body). A voxel crossed by a rigid triangle is
// rigid; the others take the material of the first deformable triangle through them, filled voxels the
// material of their column's top (front) surface voxel.
#pragma once
#include <cstdint>
#include <vector>

#include <glm/glm.hpp>

#include "chairfit/fit/fit_scene.h"
#include "chairfit/core/mesh.h"

namespace chairfit::detail {

// Whether a triangle touches an axis-aligned box (separating axis test: the box's 3 axes, the triangle's
// normal and the 9 edge cross products; Akenine-Moeller, "Fast 3D triangle-box overlap testing", 2001).
bool triangleBoxOverlap(const glm::vec3& boxCentre, const glm::vec3& boxHalf, const glm::vec3& a, const glm::vec3& b,
                        const glm::vec3& c);

struct VoxelModel {
  float h = 0;
  glm::vec3 origin{0};  // min corner of cell (0, 0, 0)
  int nx = 0, ny = 0, nz = 0;
  std::vector<int32_t> cellNode;  // per cell: node index or -1
  // Per node:
  std::vector<glm::ivec3> cell;
  std::vector<int16_t> material;     // index into seatMaterials()
  std::vector<uint8_t> compartment;  // Compartment
  std::vector<uint8_t> fixed;        // 1: does not move (rigid, frame support, depth cap, domain cut)
  std::vector<uint8_t> surface;      // 1: a face neighbour is empty

  size_t nodeCount() const { return cell.size(); }
  glm::vec3 centre(const glm::ivec3& c) const { return origin + (glm::vec3(c) + 0.5f) * h; }
  int node(int i, int j, int k) const {
    if (i < 0 || j < 0 || k < 0 || i >= nx || j >= ny || k >= nz) return -1;
    return cellNode[(size_t(k) * ny + j) * nx + i];
  }
};

struct VoxeliseOptions {
  float h = 0.012f;
  Aabb domain;                   // seat frame
  float maxCushionDepth_m = 0.15f;
  size_t maxNodes = 40000;
  size_t maxCells = 6'000'000;
  // Domain faces that cut through the chair (set by the caller where the body's box, not the chair's,
  // bounds the domain): solid voxels on them are fixed, as the material beyond them is at rest.
  bool clampMinX = false, clampMaxX = false, clampMinY = false, clampMaxY = false, clampMinZ = false, clampMaxZ = false;
};

// False when the domain is empty or the grid or the node count is over the limits (the caller coarsens).
bool voxelise(const FitScene& scene, const std::vector<int>& triangleMaterial, const VoxeliseOptions& options,
              VoxelModel* out);

// Calls visit(cell index (i, j, k)) for every cell of `model`'s grid that triangle (a, b, c) touches.
template <typename Visit>
void forEachCellOfTriangle(const VoxelModel& m, const glm::vec3& a, const glm::vec3& b, const glm::vec3& c, Visit&& visit) {
  const glm::vec3 lo = glm::min(a, glm::min(b, c)), hi = glm::max(a, glm::max(b, c));
  const glm::vec3 n(float(m.nx), float(m.ny), float(m.nz));
  const glm::ivec3 i0 = glm::max(glm::ivec3(glm::floor(glm::clamp((lo - m.origin) / m.h, glm::vec3(-1), n))), glm::ivec3(0));
  const glm::ivec3 i1 = glm::min(glm::ivec3(glm::floor(glm::clamp((hi - m.origin) / m.h, glm::vec3(-1), n))),
                                 glm::ivec3(m.nx - 1, m.ny - 1, m.nz - 1));
  if (i0.x > i1.x || i0.y > i1.y || i0.z > i1.z) return;
  const glm::vec3 half(0.5f * m.h * 1.0001f);
  for (int k = i0.z; k <= i1.z; ++k)
    for (int j = i0.y; j <= i1.y; ++j)
      for (int i = i0.x; i <= i1.x; ++i)
        if (triangleBoxOverlap(m.centre({i, j, k}), half, a, b, c)) visit(i, j, k);
}

}  // namespace chairfit::detail
