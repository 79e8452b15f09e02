// Voxelisation of the chair for the seat deformation: see seat_voxels.h.
#include "seat/seat_voxels.h"

#include <algorithm>
#include <cmath>

#include "chairfit/seat/seat_materials.h"

namespace chairfit::detail {
namespace {

// Projection radius of the box on axis `a` against the triangle's projections (one SAT axis).
bool separated(const glm::vec3& axis, const glm::vec3& v0, const glm::vec3& v1, const glm::vec3& v2, const glm::vec3& half) {
  const float p0 = glm::dot(axis, v0), p1 = glm::dot(axis, v1), p2 = glm::dot(axis, v2);
  const float r = half.x * std::fabs(axis.x) + half.y * std::fabs(axis.y) + half.z * std::fabs(axis.z);
  return std::min({p0, p1, p2}) > r || std::max({p0, p1, p2}) < -r;
}

}  // namespace

bool triangleBoxOverlap(const glm::vec3& centre, const glm::vec3& half, const glm::vec3& a, const glm::vec3& b,
                        const glm::vec3& c) {
  const glm::vec3 v0 = a - centre, v1 = b - centre, v2 = c - centre;
  // The box's faces.
  for (int k = 0; k < 3; ++k) {
    const float lo = std::min({v0[k], v1[k], v2[k]}), hi = std::max({v0[k], v1[k], v2[k]});
    if (lo > half[k] || hi < -half[k]) return false;
  }
  const glm::vec3 e0 = v1 - v0, e1 = v2 - v1, e2 = v0 - v2;
  // The triangle's plane.
  const glm::vec3 n = glm::cross(e0, e1);
  if (separated(n, v0, v1, v2, half)) return false;
  // Edge x box-axis cross products.
  const glm::vec3 axes[3] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  for (const glm::vec3& e : {e0, e1, e2})
    for (const glm::vec3& u : axes) {
      const glm::vec3 ax = glm::cross(u, e);
      if (glm::dot(ax, ax) < 1e-30f) continue;
      if (separated(ax, v0, v1, v2, half)) return false;
    }
  return true;
}

// ---- voxelise, stage by stage ----

namespace {

constexpr uint8_t kNoCompartment = 255;

// The grid as it is filled, per cell: its material (-1 none), whether rigid, and its compartment.
struct CellState {
  std::vector<int16_t> material;
  std::vector<uint8_t> rigid, compartment;
  explicit CellState(size_t cells) : material(cells, -1), rigid(cells, 0), compartment(cells, kNoCompartment) {}
  bool solid(size_t c) const { return compartment[c] != kNoCompartment && material[c] >= 0; }
};

size_t cellIndex(const VoxelModel& m, int i, int j, int k) { return (size_t(k) * m.ny + j) * m.nx + i; }

// 1 Surface voxels: every cell a triangle touches, with the triangle's material (a rigid one wins) and the
// lowest compartment number among the triangles touching it.
void markSurfaceCells(const FitScene& scene, const std::vector<int>& triangleMaterial, const VoxelModel& m, CellState* cs) {
  const auto& mats = seatMaterials();
  const TriangleMesh& mesh = scene.mesh;
  for (size_t t = 0; t < mesh.triangleCount(); ++t) {
    const int mi = t < triangleMaterial.size() ? triangleMaterial[t] : -1;
    if (mi < 0 || size_t(mi) >= mats.size()) continue;
    const bool rigid = mats[mi].rigid;
    const uint8_t comp = uint8_t(t < scene.triangleCompartment.size() ? scene.triangleCompartment[t] : Compartment::Other);
    forEachCellOfTriangle(m, mesh.vertex(t, 0), mesh.vertex(t, 1), mesh.vertex(t, 2), [&](int i, int j, int k) {
      const size_t c = cellIndex(m, i, j, k);
      if (rigid) {
        if (!cs->rigid[c]) cs->material[c] = int16_t(mi);
        cs->rigid[c] = 1;
      } else if (!cs->rigid[c] && cs->material[c] < 0) {
        cs->material[c] = int16_t(mi);
      }
      cs->compartment[c] = std::min(cs->compartment[c], comp);
    });
  }
}

// 2 Slab fill from the surface maps. Seat: columns over (x, z), solid between the underside and the top;
// back: columns over (x, y), between the rear and the front face. A column takes the material of its
// front-most surface voxel of the compartment; cells already given to another compartment are kept.
void fillSlab(const FitScene& scene, Compartment comp, const VoxelModel& m, CellState* cs) {
  const SurfaceMap& map = scene.parts[int(comp)].map;
  if (map.empty()) return;
  const bool up = map.facing() == MapFacing::Up;
  const int nu = m.nx, nv = up ? m.nz : m.ny, nh = up ? m.ny : m.nz;
  const float h0 = up ? m.origin.y : m.origin.z;
  for (int jv = 0; jv < nv; ++jv)
    for (int iu = 0; iu < nu; ++iu) {
      const float u = m.origin.x + (iu + 0.5f) * m.h;
      const float v = up ? m.origin.z + (jv + 0.5f) * m.h : m.origin.y + (jv + 0.5f) * m.h;
      const SurfaceSample s = map.at(u, v);
      if (!s.valid || !(s.front > s.back)) continue;
      auto at = [&](int ih) { return up ? cellIndex(m, iu, ih, jv) : cellIndex(m, iu, jv, ih); };
      int16_t mat = -1;
      bool rigid = false;
      for (int ih = nh - 1; ih >= 0; --ih) {
        const size_t c = at(ih);
        if (cs->compartment[c] == uint8_t(comp) && cs->material[c] >= 0) {
          mat = cs->material[c];
          rigid = cs->rigid[c];
          break;
        }
      }
      if (mat < 0) continue;
      for (int ih = 0; ih < nh; ++ih) {
        const float hc = h0 + (ih + 0.5f) * m.h;
        if (hc < s.back || hc > s.front) continue;
        const size_t c = at(ih);
        if (cs->compartment[c] == kNoCompartment) {
          cs->compartment[c] = uint8_t(comp);
          cs->material[c] = mat;
          cs->rigid[c] = rigid;
        }
      }
    }
}

// 3 One node per solid cell, in (k, j, i) order. Arms, footrests and frames are not loaded by the model (the
// paper loads the seat pan and the back): their voxels are fixed, like every rigid voxel.
void makeNodes(const CellState& cs, VoxelModel* m) {
  const auto& mats = seatMaterials();
  const size_t cells = cs.material.size();
  m->cellNode.assign(cells, -1);
  for (int k = 0; k < m->nz; ++k)
    for (int j = 0; j < m->ny; ++j)
      for (int i = 0; i < m->nx; ++i) {
        const size_t c = cellIndex(*m, i, j, k);
        if (!cs.solid(c)) continue;
        m->cellNode[c] = int32_t(m->cell.size());
        m->cell.push_back({i, j, k});
        m->material.push_back(cs.material[c]);
        m->compartment.push_back(cs.compartment[c]);
        const bool deformablePart = cs.compartment[c] == uint8_t(Compartment::Seat) || cs.compartment[c] == uint8_t(Compartment::Back);
        m->fixed.push_back(cs.rigid[c] || !deformablePart || mats[cs.material[c]].rigid ? 1 : 0);
      }
}

// A node is on the surface when a face neighbour inside the domain is empty (a domain cut is not a surface).
void markSurfaceNodes(VoxelModel* m) {
  const size_t n = m->cell.size();
  m->surface.assign(n, 0);
  const glm::ivec3 faces[6] = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};
  for (size_t a = 0; a < n; ++a) {
    const glm::ivec3 c = m->cell[a];
    for (const auto& f : faces) {
      const glm::ivec3 q = c + f;
      if (q.x < 0 || q.y < 0 || q.z < 0 || q.x >= m->nx || q.y >= m->ny || q.z >= m->nz) continue;
      if (m->node(q.x, q.y, q.z) < 0) { m->surface[a] = 1; break; }
    }
  }
}

// 4 Support: the underside of every run of seat voxels in a column (the seat shell or frame it rests on) and
// the rear of every run of back voxels are fixed.
void fixSupports(VoxelModel* m) {
  for (int k = 0; k < m->nz; ++k)
    for (int i = 0; i < m->nx; ++i) {
      bool prev = false;
      for (int j = 0; j < m->ny; ++j) {
        const int a = m->node(i, j, k);
        const bool seat = a >= 0 && m->compartment[a] == uint8_t(Compartment::Seat);
        if (seat && !prev) m->fixed[a] = 1;
        prev = seat;
      }
    }
  for (int j = 0; j < m->ny; ++j)
    for (int i = 0; i < m->nx; ++i) {
      bool prev = false;
      for (int k = 0; k < m->nz; ++k) {
        const int a = m->node(i, j, k);
        const bool back = a >= 0 && m->compartment[a] == uint8_t(Compartment::Back);
        if (back && !prev) m->fixed[a] = 1;
        prev = back;
      }
    }
}

// 5 The deformable layer below the depth cap (maxCushionDepth_m under the seat's top or the back's front)
// and the solid on the domain faces the options clamp (where the domain cuts through the chair) are fixed.
void fixBelowDepthCapAndCuts(const FitScene& scene, const VoxeliseOptions& o, VoxelModel* m) {
  const SurfaceMap& seatMap = scene.parts[int(Compartment::Seat)].map;
  const SurfaceMap& backMap = scene.parts[int(Compartment::Back)].map;
  for (size_t a = 0; a < m->cell.size(); ++a) {
    if (m->fixed[a]) continue;
    const glm::ivec3 c = m->cell[a];
    const glm::vec3 p = m->centre(c);
    if (m->compartment[a] == uint8_t(Compartment::Seat) && !seatMap.empty()) {
      const SurfaceSample s = seatMap.at(p.x, p.z);
      if (s.valid && p.y < s.front - o.maxCushionDepth_m) m->fixed[a] = 1;
    } else if (m->compartment[a] == uint8_t(Compartment::Back) && !backMap.empty()) {
      const SurfaceSample s = backMap.at(p.x, p.y);
      if (s.valid && p.z < s.front - o.maxCushionDepth_m) m->fixed[a] = 1;
    }
    if ((o.clampMinX && c.x == 0) || (o.clampMaxX && c.x == m->nx - 1) || (o.clampMinY && c.y == 0) ||
        (o.clampMaxY && c.y == m->ny - 1) || (o.clampMinZ && c.z == 0) || (o.clampMaxZ && c.z == m->nz - 1))
      m->fixed[a] = 1;
  }
}

}  // namespace

// The grid over the domain (false when it would exceed maxCells), the cells the chair's surface touches, the
// seat and back filled as slabs, one node per solid cell (false past maxNodes), then which nodes are fixed.
bool voxelise(const FitScene& scene, const std::vector<int>& triangleMaterial, const VoxeliseOptions& o, VoxelModel* out) {
  *out = VoxelModel();
  VoxelModel& m = *out;
  const Aabb& d = o.domain;
  if (d.empty() || !(o.h > 0)) return false;
  m.h = o.h;
  m.origin = d.min;
  const glm::vec3 size = d.max - d.min;
  m.nx = std::max(1, int(std::ceil(size.x / o.h)));
  m.ny = std::max(1, int(std::ceil(size.y / o.h)));
  m.nz = std::max(1, int(std::ceil(size.z / o.h)));
  const size_t cells = size_t(m.nx) * m.ny * m.nz;
  if (cells > o.maxCells) return false;

  CellState cs(cells);
  markSurfaceCells(scene, triangleMaterial, m, &cs);
  fillSlab(scene, Compartment::Seat, m, &cs);
  fillSlab(scene, Compartment::Back, m, &cs);
  size_t count = 0;
  for (size_t c = 0; c < cells; ++c) count += cs.solid(c);
  if (count > o.maxNodes) return false;
  m.cell.reserve(count);
  makeNodes(cs, &m);
  markSurfaceNodes(&m);
  fixSupports(&m);
  fixBelowDepthCapAndCuts(scene, o, &m);
  return true;
}

}  // namespace chairfit::detail
