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
  auto cellIndex = [&](int i, int j, int k) { return (size_t(k) * m.ny + j) * m.nx + i; };

  const auto& mats = seatMaterials();
  constexpr uint8_t kNone = 255;
  std::vector<int16_t> cellMat(cells, -1);
  std::vector<uint8_t> cellRigid(cells, 0), cellComp(cells, kNone);

  // 1 Surface voxels: every cell a triangle touches.
  const TriangleMesh& mesh = scene.mesh;
  for (size_t t = 0; t < mesh.triangleCount(); ++t) {
    const int mi = t < triangleMaterial.size() ? triangleMaterial[t] : -1;
    if (mi < 0 || size_t(mi) >= mats.size()) continue;
    const bool rigid = mats[mi].rigid;
    const uint8_t comp = uint8_t(t < scene.triangleCompartment.size() ? scene.triangleCompartment[t] : Compartment::Other);
    forEachCellOfTriangle(m, mesh.vertex(t, 0), mesh.vertex(t, 1), mesh.vertex(t, 2), [&](int i, int j, int k) {
      const size_t c = cellIndex(i, j, k);
      if (rigid) {
        if (!cellRigid[c]) cellMat[c] = int16_t(mi);
        cellRigid[c] = 1;
      } else if (!cellRigid[c] && cellMat[c] < 0) {
        cellMat[c] = int16_t(mi);
      }
      cellComp[c] = std::min(cellComp[c], comp);
    });
  }

  // 2 Slab fill from the surface maps. Seat: columns over (x, z), solid between the underside and the
  // top; back: columns over (x, y), between the rear and the front face.
  auto fill = [&](Compartment comp) {
    const SurfaceMap& map = scene.parts[int(comp)].map;
    if (map.empty()) return;
    const bool up = map.facing() == MapFacing::Up;
    const int nu = m.nx, nv = up ? m.nz : m.ny, nh = up ? m.ny : m.nz;
    for (int jv = 0; jv < nv; ++jv)
      for (int iu = 0; iu < nu; ++iu) {
        const float u = m.origin.x + (iu + 0.5f) * m.h;
        const float v = up ? m.origin.z + (jv + 0.5f) * m.h : m.origin.y + (jv + 0.5f) * m.h;
        const SurfaceSample s = map.at(u, v);
        if (!s.valid || !(s.front > s.back)) continue;
        const float h0 = up ? m.origin.y : m.origin.z;
        auto at = [&](int ih) { return up ? cellIndex(iu, ih, jv) : cellIndex(iu, jv, ih); };
        // The column's material: its front-most surface voxel of this compartment.
        int16_t mat = -1;
        bool rigid = false;
        for (int ih = nh - 1; ih >= 0; --ih) {
          const size_t c = at(ih);
          if (cellComp[c] == uint8_t(comp) && cellMat[c] >= 0) {
            mat = cellMat[c];
            rigid = cellRigid[c];
            break;
          }
        }
        if (mat < 0) continue;
        for (int ih = 0; ih < nh; ++ih) {
          const float hc = h0 + (ih + 0.5f) * m.h;
          if (hc < s.back || hc > s.front) continue;
          const size_t c = at(ih);
          if (cellComp[c] == kNone) {
            cellComp[c] = uint8_t(comp);
            cellMat[c] = mat;
            cellRigid[c] = rigid;
          }
        }
      }
  };
  fill(Compartment::Seat);
  fill(Compartment::Back);

  // Nodes.
  m.cellNode.assign(cells, -1);
  size_t count = 0;
  for (size_t c = 0; c < cells; ++c)
    if (cellComp[c] != kNone && cellMat[c] >= 0) ++count;
  if (count > o.maxNodes) return false;
  m.cell.reserve(count);
  for (int k = 0; k < m.nz; ++k)
    for (int j = 0; j < m.ny; ++j)
      for (int i = 0; i < m.nx; ++i) {
        const size_t c = cellIndex(i, j, k);
        if (cellComp[c] == kNone || cellMat[c] < 0) continue;
        m.cellNode[c] = int32_t(m.cell.size());
        m.cell.push_back({i, j, k});
        m.material.push_back(cellMat[c]);
        m.compartment.push_back(cellComp[c]);
        const bool deformablePart = cellComp[c] == uint8_t(Compartment::Seat) || cellComp[c] == uint8_t(Compartment::Back);
        // Arms, footrests and frames are not loaded by the model (the paper loads the seat pan and the
        // back): their voxels are fixed, like every rigid voxel.
        m.fixed.push_back(cellRigid[c] || !deformablePart || mats[cellMat[c]].rigid ? 1 : 0);
      }
  const size_t n = m.cell.size();
  m.surface.assign(n, 0);
  const glm::ivec3 faces[6] = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};
  for (size_t a = 0; a < n; ++a) {
    const glm::ivec3 c = m.cell[a];
    for (const auto& f : faces) {
      const glm::ivec3 q = c + f;
      if (q.x < 0 || q.y < 0 || q.z < 0 || q.x >= m.nx || q.y >= m.ny || q.z >= m.nz) continue;  // domain cut: not a surface
      if (m.node(q.x, q.y, q.z) < 0) { m.surface[a] = 1; break; }
    }
  }

  // Support: the underside of every run of seat voxels in a column (the seat shell or frame it rests
  // on) and the rear of every run of back voxels are fixed; so is the deformable layer below the depth
  // cap and the solid on domain faces that cut through the chair.
  const SurfaceMap& seatMap = scene.parts[int(Compartment::Seat)].map;
  const SurfaceMap& backMap = scene.parts[int(Compartment::Back)].map;
  for (int k = 0; k < m.nz; ++k)
    for (int i = 0; i < m.nx; ++i) {
      bool prev = false;
      for (int j = 0; j < m.ny; ++j) {
        const int a = m.node(i, j, k);
        const bool seat = a >= 0 && m.compartment[a] == uint8_t(Compartment::Seat);
        if (seat && !prev) m.fixed[a] = 1;
        prev = seat;
      }
    }
  for (int j = 0; j < m.ny; ++j)
    for (int i = 0; i < m.nx; ++i) {
      bool prev = false;
      for (int k = 0; k < m.nz; ++k) {
        const int a = m.node(i, j, k);
        const bool back = a >= 0 && m.compartment[a] == uint8_t(Compartment::Back);
        if (back && !prev) m.fixed[a] = 1;
        prev = back;
      }
    }
  for (size_t a = 0; a < n; ++a) {
    if (m.fixed[a]) continue;
    const glm::ivec3 c = m.cell[a];
    const glm::vec3 p = m.centre(c);
    if (m.compartment[a] == uint8_t(Compartment::Seat) && !seatMap.empty()) {
      const SurfaceSample s = seatMap.at(p.x, p.z);
      if (s.valid && p.y < s.front - o.maxCushionDepth_m) m.fixed[a] = 1;
    } else if (m.compartment[a] == uint8_t(Compartment::Back) && !backMap.empty()) {
      const SurfaceSample s = backMap.at(p.x, p.y);
      if (s.valid && p.z < s.front - o.maxCushionDepth_m) m.fixed[a] = 1;
    }
    if ((o.clampMinX && c.x == 0) || (o.clampMaxX && c.x == m.nx - 1) || (o.clampMinY && c.y == 0) ||
        (o.clampMaxY && c.y == m.ny - 1) || (o.clampMinZ && c.z == 0) || (o.clampMaxZ && c.z == m.nz - 1))
      m.fixed[a] = 1;
  }
  return true;
}

}  // namespace chairfit::detail
