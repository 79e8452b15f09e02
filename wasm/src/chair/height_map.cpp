// Top-surface height map: scan conversion of upward-facing triangles onto an XZ grid (max-height
// z-buffer), then a flood fill with gap bridging into smooth regions. Our own method for the automatic
// segmentation that removes the paper's first limitation (Sec 7: chairs must be pre-segmented).
#include "chairfit/chair/height_map.h"

#include <algorithm>
#include <cmath>

namespace chairfit {

HeightMap::HeightMap(const TriangleMesh& mesh, const std::vector<uint32_t>& triangles, const Aabb& bounds,
                     const HeightMapOptions& options) {
  cell_ = options.cellSize;
  x0_ = bounds.min.x - cell_;
  z0_ = bounds.min.z - cell_;
  nx_ = std::max(1, int(std::ceil((bounds.max.x - x0_) / cell_)) + 2);
  nz_ = std::max(1, int(std::ceil((bounds.max.z - z0_) / cell_)) + 2);
  height_.assign(size_t(nx_) * nz_, kEmpty);
  tri_.assign(size_t(nx_) * nz_, UINT32_MAX);

  for (uint32_t t : triangles) {
    const glm::vec3 a = mesh.vertex(t, 0), b = mesh.vertex(t, 1), c = mesh.vertex(t, 2);
    const glm::vec3 n = glm::cross(b - a, c - a);
    const float len = glm::length(n);
    if (!(len > 0) || n.y / len < options.minUpNormalY) continue;
    // Barycentric rasterisation over the cells whose centres fall inside the projected triangle;
    // a triangle smaller than a cell writes its centroid's cell.
    const float minX = std::min({a.x, b.x, c.x}), maxX = std::max({a.x, b.x, c.x});
    const float minZ = std::min({a.z, b.z, c.z}), maxZ = std::max({a.z, b.z, c.z});
    int i0 = std::max(0, int(std::floor((minX - x0_) / cell_ - 0.5f)));
    int i1 = std::min(nx_ - 1, int(std::ceil((maxX - x0_) / cell_ - 0.5f)));
    int k0 = std::max(0, int(std::floor((minZ - z0_) / cell_ - 0.5f)));
    int k1 = std::min(nz_ - 1, int(std::ceil((maxZ - z0_) / cell_ - 0.5f)));
    const float det = (b.x - a.x) * (c.z - a.z) - (c.x - a.x) * (b.z - a.z);
    bool wrote = false;
    if (std::fabs(det) > 1e-12f) {
      for (int k = k0; k <= k1; ++k) {
        for (int i = i0; i <= i1; ++i) {
          const glm::vec2 p = cellCentre(i, k);
          const float l1 = ((p.x - a.x) * (c.z - a.z) - (c.x - a.x) * (p.y - a.z)) / det;
          const float l2 = ((b.x - a.x) * (p.y - a.z) - (p.x - a.x) * (b.z - a.z)) / det;
          const float l0 = 1.0f - l1 - l2;
          const float eps = -1e-4f;
          if (l0 < eps || l1 < eps || l2 < eps) continue;
          const float y = l0 * a.y + l1 * b.y + l2 * c.y;
          const size_t id = index(i, k);
          if (y > height_[id]) { height_[id] = y; tri_[id] = t; }
          wrote = true;
        }
      }
    }
    if (!wrote) {
      const glm::vec3 g = (a + b + c) / 3.0f;
      int i, k;
      if (cellOf(g.x, g.z, &i, &k)) {
        const size_t id = index(i, k);
        if (g.y > height_[id]) { height_[id] = g.y; tri_[id] = t; }
      }
    }
  }
}

bool HeightMap::cellOf(float x, float z, int* i, int* k) const {
  *i = int(std::floor((x - x0_) / cell_));
  *k = int(std::floor((z - z0_) / cell_));
  return *i >= 0 && *k >= 0 && *i < nx_ && *k < nz_;
}

int HeightMap::regions(float bridge_m, float minHeight, std::vector<int>* labels) const {
  labels->assign(height_.size(), -1);
  const int gap = std::max(0, int(std::ceil(bridge_m / cell_)));
  // Allowed height step between neighbouring cells: a 35-degree slope plus 4 mm of noise, scaled with
  // the distance when a gap is bridged.
  const float stepPerCell = cell_ * std::tan(35.0f * 3.14159265f / 180.0f);
  int count = 0;
  std::vector<int> stack;
  const int dirs[4][2] = {{1, 0}, {-1, 0}, {0, 1}, {0, -1}};
  for (int k0 = 0; k0 < nz_; ++k0) {
    for (int i0 = 0; i0 < nx_; ++i0) {
      const size_t s = index(i0, k0);
      if ((*labels)[s] >= 0 || height_[s] <= kEmpty || height_[s] < minHeight) continue;
      (*labels)[s] = count;
      stack.assign(1, int(s));
      while (!stack.empty()) {
        const int cur = stack.back();
        stack.pop_back();
        const int ci = cur % nx_, ck = cur / nx_;
        const float h = height_[cur];
        for (const auto& d : dirs) {
          for (int step = 1; step <= gap + 1; ++step) {
            const int ni = ci + d[0] * step, nk = ck + d[1] * step;
            if (ni < 0 || nk < 0 || ni >= nx_ || nk >= nz_) break;
            const size_t n = index(ni, nk);
            if (height_[n] <= kEmpty) continue;  // empty: keep looking across the gap
            if ((*labels)[n] < 0 && height_[n] >= minHeight && std::fabs(height_[n] - h) <= stepPerCell * step + 0.004f) {
              (*labels)[n] = count;
              stack.push_back(int(n));
            }
            break;  // the first non-empty cell in this direction ends the search
          }
        }
      }
      ++count;
    }
  }
  return count;
}

}  // namespace chairfit
