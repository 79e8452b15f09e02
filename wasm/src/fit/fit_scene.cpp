// The fit's view of a chair: see fit_scene.h.
#include "chairfit/fit/fit_scene.h"

#include <algorithm>
#include <cmath>
#include <string>

namespace chairfit {

glm::quat SeatFrameTransform::rotationToWorld() const {
  // Columns: seat X -> left, Y -> up, Z -> forward.
  const glm::mat3 m(left, glm::vec3(0, 1, 0), forward);
  return glm::normalize(glm::quat_cast(m));
}

namespace {

Compartment compartmentOf(Part p) {
  switch (p) {
    case Part::Seat: return Compartment::Seat;
    case Part::Back:
    case Part::Headrest: return Compartment::Back;
    case Part::Arm: return Compartment::Arm;
    case Part::Footrest: return Compartment::Footrest;
    default: return Compartment::Other;
  }
}

// Bars of the frame a foot could rest on (fit_scene.h FitScene::rungs): the up-facing triangles (normal
// within 60 degrees of vertical) of the other parts, 8 cm or more above the floor and 15 cm or more below
// the seat's front height (a foot's height at the ankle, 6-9 cm, ANSUR II lateral malleolus height, with
// room for the forefoot under the knee), across the seat's width plus 10 cm, from the seat's rear to
// 25 cm ahead of its front edge.
void buildRungs(const FitScene::Part& other, float halfWidth, float frontZ, float seatHeight, float cell, SurfaceMap* out) {
  if (other.bvh.empty()) return;
  const TriangleMesh& m = other.bvh.mesh();
  TriangleMesh bars;
  bars.positions = m.positions;
  for (size_t t = 0; t < m.triangleCount(); ++t) {
    const glm::vec3 n = m.faceNormalScaled(t);
    const float len = glm::length(n);
    if (len <= 0 || n.y < 0.5f * len) continue;
    const glm::vec3 c = (m.vertex(t, 0) + m.vertex(t, 1) + m.vertex(t, 2)) / 3.0f;
    if (c.y < 0.08f || c.y > seatHeight - 0.15f || std::fabs(c.x) > halfWidth + 0.1f || c.z < 0 || c.z > frontZ + 0.25f) continue;
    bars.indices.insert(bars.indices.end(), m.indices.begin() + 3 * t, m.indices.begin() + 3 * t + 3);
  }
  if (bars.indices.empty()) return;
  const TriangleBvh bvh(bars);
  const Aabb b = bvh.bounds();
  out->build(bvh, MapFacing::Up, {b.min.x, b.min.z}, {b.max.x, b.max.z}, cell);
}

// The compartments' surface maps (seat pan, backrest, armrests, footrest) and the armrests' centre lines
// and top beside this seat.
void buildMaps(const SeatMeasurement& seat, float cell, FitScene* out) {
  FitScene& s = *out;
  const float hw = s.seatHalfWidth_m;
  auto boxOf = [&](Compartment c) { return s.parts[int(c)].bvh.bounds(); };
  // Seat pan: its own width (plus the rounded side edge), the whole depth of the seat triangles.
  if (!s.parts[0].bvh.empty()) {
    const Aabb b = boxOf(Compartment::Seat);
    s.parts[0].map.build(s.parts[0].bvh, MapFacing::Up, {std::max(b.min.x, -hw - 0.03f), b.min.z},
                         {std::min(b.max.x, hw + 0.03f), b.max.z}, cell);
  }
  // Backrest front face: a little wider than the seat (wrap-around backs), its whole height.
  if (!s.parts[1].bvh.empty()) {
    const Aabb b = boxOf(Compartment::Back);
    s.parts[1].map.build(s.parts[1].bvh, MapFacing::Forward, {std::max(b.min.x, -hw - 0.15f), b.min.y},
                         {std::min(b.max.x, hw + 0.15f), b.max.y}, cell);
  }
  // Armrests beside this seat (a sofa's far armrest belongs to another seat).
  if (!s.parts[2].bvh.empty()) {
    const Aabb b = boxOf(Compartment::Arm);
    s.parts[2].map.build(s.parts[2].bvh, MapFacing::Up, {std::max(b.min.x, -hw - 0.35f), b.min.z},
                         {std::min(b.max.x, hw + 0.35f), b.max.z}, cell);
    // Centre lines and top: area-weighted over the up-facing arm triangles on each side.
    double sx[2] = {0, 0}, sa[2] = {0, 0}, top = -1e30;
    const TriangleMesh& am = s.parts[2].bvh.mesh();
    for (size_t t = 0; t < am.triangleCount(); ++t) {
      const glm::vec3 n = am.faceNormalScaled(t);
      const float a = 0.5f * glm::length(n);
      if (a <= 0 || n.y < 0.7f * 2 * a) continue;
      const glm::vec3 c = (am.vertex(t, 0) + am.vertex(t, 1) + am.vertex(t, 2)) / 3.0f;
      if (std::fabs(c.x) > hw + 0.35f) continue;
      const int side = c.x > 0 ? 0 : 1;
      sx[side] += a * c.x;
      sa[side] += a;
      top = std::max(top, double(c.y));
    }
    if (sa[0] > 0) s.leftArmX_m = float(sx[0] / sa[0]);
    if (sa[1] > 0) s.rightArmX_m = float(sx[1] / sa[1]);
    if (seat.parameters.armrestHeight_m) s.armTop_m = s.srpHeight_m + *seat.parameters.armrestHeight_m;
    else if (top > -1e29) s.armTop_m = float(top);
  }
  if (!s.parts[3].bvh.empty()) {
    const Aabb b = boxOf(Compartment::Footrest);
    s.parts[3].map.build(s.parts[3].bvh, MapFacing::Up, {b.min.x, b.min.z}, {b.max.x, b.max.z}, cell);
  }
}

}  // namespace

Status buildFitScene(const ChairAnalysis& chair, size_t seatIndex, const FitSceneOptions& options, FitScene* out) {
  *out = FitScene();
  if (chair.seats.empty()) return Status::error(StatusCode::NoSeat, "the chair has no seat to sit on");
  if (seatIndex >= chair.seats.size())
    return Status::error(StatusCode::InvalidInput, "seat " + std::to_string(seatIndex) + " does not exist: the chair has " +
                                                       std::to_string(chair.seats.size()) + " seat(s), numbered from 0");
  const SeatMeasurement& seat = chair.seats[seatIndex];
  FitScene& s = *out;
  s.seatIndex = seatIndex;
  s.parameters = seat.parameters;

  // Seat frame: forward = the chair's facing, left = up x forward; origin on the floor below the SRP,
  // laterally at the middle of the seat's usable width (lateral coordinates u run along the sitter's
  // right, chair_segmentation.h).
  const glm::vec3 up(0, 1, 0);
  const glm::vec3 forward = glm::normalize(glm::vec3(chair.forward.x, 0, chair.forward.z));
  const glm::vec3 left = glm::normalize(glm::cross(up, forward));
  const glm::vec3 right = -left;
  const float uMid = 0.5f * (seat.lateralMin_m + seat.lateralMax_m);
  const float uSrp = glm::dot(seat.referencePoint, right);
  s.frame.left = left;
  s.frame.forward = forward;
  s.frame.origin = seat.referencePoint + right * (uMid - uSrp);
  s.frame.origin.y = chair.floorY;
  s.seatHalfWidth_m = 0.5f * std::max(0.0f, seat.lateralMax_m - seat.lateralMin_m);
  s.seatFrontZ_m = s.frame.toSeat(seat.frontPoint).z;
  s.srpHeight_m = seat.referencePoint.y - chair.floorY;

  const TriangleMesh& world = chair.scene.mesh;
  s.mesh.indices = world.indices;
  s.mesh.positions.resize(world.positions.size());
  for (size_t i = 0; i < world.positions.size(); ++i) s.mesh.positions[i] = s.frame.toSeat(world.positions[i]);
  const size_t nt = s.mesh.triangleCount();
  s.triangleCompartment.resize(nt);
  std::array<TriangleMesh, kCompartmentCount> partMeshes;
  for (auto& m : partMeshes) m.positions = s.mesh.positions;
  for (size_t t = 0; t < nt; ++t) {
    const Compartment c = compartmentOf(t < chair.triangleParts.size() ? chair.triangleParts[t] : Part::Unknown);
    s.triangleCompartment[t] = c;
    auto& pm = partMeshes[int(c)];
    pm.indices.insert(pm.indices.end(), s.mesh.indices.begin() + 3 * t, s.mesh.indices.begin() + 3 * t + 3);
    s.parts[int(c)].triangleIds.push_back(uint32_t(t));
  }
  s.all = TriangleBvh(s.mesh);
  for (int c = 0; c < kCompartmentCount; ++c) {
    if (partMeshes[c].indices.empty()) continue;
    s.parts[c].bvh = TriangleBvh(partMeshes[c]);
  }

  buildMaps(seat, options.mapCell_m, &s);
  buildRungs(s.parts[int(Compartment::Other)], s.seatHalfWidth_m, s.seatFrontZ_m, seat.parameters.seatHeight_m, options.mapCell_m, &s.rungs);
  if (s.parts[0].map.empty())
    return Status::error(StatusCode::NoSeat, "the seat pan has no top surface the body could rest on");
  return Status::success();
}

}  // namespace chairfit
