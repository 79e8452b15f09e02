// A top-surface height map over the floor plane (XZ), and its segmentation into smooth regions.
// Used by the automatic chair segmentation to find seat pans, armrest tops and cushions from geometry
// alone: for every cell, the highest upward-facing surface above it.
#pragma once
#include <cstdint>
#include <vector>

#include <glm/glm.hpp>

#include "chairfit/core/mesh.h"

namespace chairfit {

struct HeightMapOptions {
  float minUpNormalY = 0.82f;  // cos 35 deg: steeper triangles are not sit-on-able surfaces
  float cellSize = 0.005f;     // metres
};

class HeightMap {
 public:
  // Rasterises the upward-facing triangles in `triangles` (indices into mesh) over the XZ box.
  HeightMap(const TriangleMesh& mesh, const std::vector<uint32_t>& triangles, const Aabb& bounds,
            const HeightMapOptions& options);

  int width() const { return nx_; }
  int depth() const { return nz_; }
  float cellSize() const { return cell_; }
  bool valid(int i, int k) const { return height_[index(i, k)] > kEmpty; }
  float height(int i, int k) const { return height_[index(i, k)]; }
  uint32_t triangle(int i, int k) const { return tri_[index(i, k)]; }
  glm::vec2 cellCentre(int i, int k) const { return {x0_ + (i + 0.5f) * cell_, z0_ + (k + 0.5f) * cell_}; }
  bool cellOf(float x, float z, int* i, int* k) const;
  size_t index(int i, int k) const { return size_t(k) * size_t(nx_) + size_t(i); }

  // Connected regions of valid cells whose heights vary smoothly; gaps up to `bridge_m` wide (slats,
  // cushion seams) are bridged. Returns one region id per cell (-1 for none) and the region count.
  int regions(float bridge_m, float minHeight, std::vector<int>* labels) const;

  static constexpr float kEmpty = -1e30f;

 private:
  int nx_ = 0, nz_ = 0;
  float x0_ = 0, z0_ = 0, cell_ = 0;
  std::vector<float> height_;
  std::vector<uint32_t> tri_;
};

}  // namespace chairfit
