// Surface maps of chair compartments for the fit (Mao et al. 2021, Sec 5.2): a regular grid over two
// axes of the seat frame holding, per cell, where the compartment's surface lies along the third axis,
// found once by BVH ray casts (bvh.h). The fit then reads the contact distance of a body point to the
// seat pan, the backrest, an armrest or a footrest along the compartment's normal direction (vertical for
// pans and armrests, horizontal for backrests) in O(1), instead of a closest-point query per point and
// energy evaluation.
//
// A map over (u, v) with the surface "facing" +h:
//   facing Up       u = x, v = z, h = y   (seat pan, armrests, footrest: their tops)
//   facing Forward  u = x, v = y, h = z   (backrest: its front face, the sitter facing +Z)
// `front` is the first surface met coming from +h (the top, the front face), `back` the first met coming
// from -h (the underside, the rear face): the compartment's solid is taken to lie between them, which
// holds for the slabs, shells and cushions chairs are made of. `edge` is the distance from the cell to
// the nearest cell without surface (chamfer 3-4 distance transform; Borgefors 1986), i.e. how far a body
// point inside the slab is from leaving it sideways (over the seat's front edge, off an armrest's side).
#pragma once
#include <vector>

#include <glm/glm.hpp>

#include "chairfit/core/bvh.h"
#include "chairfit/core/mesh.h"

namespace chairfit {

enum class MapFacing { Up, Forward };

struct SurfaceSample {
  bool valid = false;
  float front = 0;  // surface coordinate along h seen from +h (top / front face)
  float back = 0;   // seen from -h (underside / rear face); equal to front for a single sheet
  float edge = 0;   // distance to the nearest cell without surface, metres
};

class SurfaceMap {
 public:
  // Casts one ray per cell through `bvh` (a BVH of the compartment's triangles only, in the seat frame)
  // over the (u, v) rectangle [uMin, uMax] x [vMin, vMax] with the given cell size. Cells whose ray meets
  // nothing hold no surface. Returns false (and an empty map) when no cell holds surface.
  bool build(const TriangleBvh& bvh, MapFacing facing, glm::vec2 uvMin, glm::vec2 uvMax, float cell_m);

  bool empty() const { return cells_ == 0; }
  MapFacing facing() const { return facing_; }
  // The sample at (u, v): bilinear between the cell centres when the four neighbours all hold surface,
  // otherwise the nearest cell's values; invalid outside the grid or over a cell without surface.
  SurfaceSample at(float u, float v) const;
  // The map's coordinates of a seat-frame point: (u, v, h).
  glm::vec3 toMap(const glm::vec3& p) const {
    return facing_ == MapFacing::Up ? glm::vec3(p.x, p.z, p.y) : glm::vec3(p.x, p.y, p.z);
  }
  // How deep a point is inside the compartment's solid (0 outside): the least of the distances to leave
  // it through the front, through the back and sideways.
  float penetration(const glm::vec3& seatFramePoint) const;
  // Signed distance of a point in front of the surface (along +h): h - front; invalid where no surface.
  bool frontDistance(const glm::vec3& seatFramePoint, float* out) const;

  // Grid extent and resolution (for tests and pictures).
  glm::vec2 uvMin() const { return uvMin_; }
  float cellSize() const { return cell_; }
  int columns() const { return nu_; }
  int rows() const { return nv_; }
  size_t surfaceCells() const { return cells_; }
  // The highest front value over all cells (the top of a seat, the foremost point of a backrest).
  float maxFront() const { return maxFront_; }

 private:
  MapFacing facing_ = MapFacing::Up;
  glm::vec2 uvMin_{0};
  float cell_ = 0.01f;
  int nu_ = 0, nv_ = 0;
  size_t cells_ = 0;
  float maxFront_ = -1e30f;
  std::vector<float> front_, back_, edge_;  // NaN front = no surface
  bool cellValid(int i, int j) const;
};

}  // namespace chairfit
