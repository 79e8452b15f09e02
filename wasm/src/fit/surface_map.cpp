// Surface maps: see surface_map.h.
#include "chairfit/fit/surface_map.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace chairfit {
namespace {
constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();
// Rays start this far outside the map's compartment (seat-frame chairs are under 3 m in every direction).
constexpr float kRayStart_m = 10.0f;
// Grids larger than this many cells are coarsened (a 4 m sofa at 1 cm is 400 x 100 cells).
constexpr long kMaxCells = 1'000'000;
// Thickness given to single-sheet compartments (thin plywood shells are ~1-2 cm).
constexpr float kMinThickness_m = 0.02f;
}  // namespace

bool SurfaceMap::cellValid(int i, int j) const {
  if (i < 0 || j < 0 || i >= nu_ || j >= nv_) return false;
  return !std::isnan(front_[size_t(j) * nu_ + i]);
}

bool SurfaceMap::build(const TriangleBvh& bvh, MapFacing facing, glm::vec2 uvMin, glm::vec2 uvMax, float cell) {
  *this = SurfaceMap();
  facing_ = facing;
  if (bvh.empty() || !(cell > 0) || !(uvMax.x > uvMin.x) || !(uvMax.y > uvMin.y)) return false;
  while (long(std::ceil((uvMax.x - uvMin.x) / cell)) * long(std::ceil((uvMax.y - uvMin.y) / cell)) > kMaxCells) cell *= 1.5f;
  cell_ = cell;
  uvMin_ = uvMin;
  nu_ = std::max(1, int(std::ceil((uvMax.x - uvMin.x) / cell)));
  nv_ = std::max(1, int(std::ceil((uvMax.y - uvMin.y) / cell)));
  const size_t n = size_t(nu_) * nv_;
  front_.assign(n, kNaN);
  back_.assign(n, kNaN);
  edge_.assign(n, 0.0f);
  auto world = [&](float u, float v, float h) {
    return facing == MapFacing::Up ? glm::vec3(u, h, v) : glm::vec3(u, v, h);
  };
  const glm::vec3 axis = facing == MapFacing::Up ? glm::vec3(0, 1, 0) : glm::vec3(0, 0, 1);
  for (int j = 0; j < nv_; ++j)
    for (int i = 0; i < nu_; ++i) {
      const float u = uvMin.x + (i + 0.5f) * cell, v = uvMin.y + (j + 0.5f) * cell;
      const RayHit down = bvh.raycast(world(u, v, kRayStart_m), -axis, 0, 2 * kRayStart_m);
      if (!down.found) continue;
      const RayHit up = bvh.raycast(world(u, v, -kRayStart_m), axis, 0, 2 * kRayStart_m);
      const size_t k = size_t(j) * nu_ + i;
      front_[k] = kRayStart_m - down.t;
      back_[k] = up.found ? -kRayStart_m + up.t : front_[k];
      ++cells_;
      maxFront_ = std::max(maxFront_, front_[k]);
    }
  if (cells_ == 0) {
    *this = SurfaceMap();
    return false;
  }
  // Chamfer 3-4 distance transform to the nearest cell without surface (outside the grid counts as
  // without), two passes (Borgefors 1986), in units of cell/3.
  const float big = 1e9f;
  std::vector<float> d(n);
  for (size_t k = 0; k < n; ++k) d[k] = std::isnan(front_[k]) ? 0.0f : big;
  auto get = [&](int i, int j) { return (i < 0 || j < 0 || i >= nu_ || j >= nv_) ? 0.0f : d[size_t(j) * nu_ + i]; };
  for (int j = 0; j < nv_; ++j)
    for (int i = 0; i < nu_; ++i) {
      float& c = d[size_t(j) * nu_ + i];
      if (c == 0) continue;
      c = std::min({c, get(i - 1, j) + 3, get(i, j - 1) + 3, get(i - 1, j - 1) + 4, get(i + 1, j - 1) + 4});
    }
  for (int j = nv_ - 1; j >= 0; --j)
    for (int i = nu_ - 1; i >= 0; --i) {
      float& c = d[size_t(j) * nu_ + i];
      if (c == 0) continue;
      c = std::min({c, get(i + 1, j) + 3, get(i, j + 1) + 3, get(i + 1, j + 1) + 4, get(i - 1, j + 1) + 4});
    }
  // A cell's distance is to the nearest empty cell's centre; the surface ends half a cell before it.
  for (size_t k = 0; k < n; ++k) edge_[k] = std::max(0.0f, (d[k] / 3.0f - 0.5f) * cell);
  return true;
}

SurfaceSample SurfaceMap::at(float u, float v) const {
  SurfaceSample s;
  if (cells_ == 0) return s;
  const float fu = (u - uvMin_.x) / cell_ - 0.5f, fv = (v - uvMin_.y) / cell_ - 0.5f;
  const int ni = int(std::floor(fu + 0.5f)), nj = int(std::floor(fv + 0.5f));
  if (!cellValid(ni, nj)) return s;
  s.valid = true;
  const int i0 = int(std::floor(fu)), j0 = int(std::floor(fv));
  if (cellValid(i0, j0) && cellValid(i0 + 1, j0) && cellValid(i0, j0 + 1) && cellValid(i0 + 1, j0 + 1)) {
    const float a = fu - i0, b = fv - j0;
    auto lerp2 = [&](const std::vector<float>& f) {
      const size_t k = size_t(j0) * nu_ + i0;
      return (1 - b) * ((1 - a) * f[k] + a * f[k + 1]) + b * ((1 - a) * f[k + nu_] + a * f[k + nu_ + 1]);
    };
    s.front = lerp2(front_);
    s.back = lerp2(back_);
    s.edge = lerp2(edge_);
  } else {
    const size_t k = size_t(nj) * nu_ + ni;
    s.front = front_[k];
    s.back = back_[k];
    s.edge = edge_[k];
  }
  return s;
}

float SurfaceMap::penetration(const glm::vec3& p) const {
  const glm::vec3 m = toMap(p);
  const SurfaceSample s = at(m.x, m.y);
  // A single sheet (a shell seat, a sling) has no thickness of its own: count kMinThickness_m behind it
  // as solid, so a body point that went through it is still seen as inside.
  const float back = std::min(s.back, s.front - kMinThickness_m);
  if (!s.valid || m.z >= s.front || m.z <= back) return 0.0f;
  return std::min({s.front - m.z, m.z - back, s.edge});
}

bool SurfaceMap::frontDistance(const glm::vec3& p, float* out) const {
  const glm::vec3 m = toMap(p);
  const SurfaceSample s = at(m.x, m.y);
  if (!s.valid) return false;
  *out = m.z - s.front;
  return true;
}

}  // namespace chairfit
