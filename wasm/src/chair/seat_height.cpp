// An adjustable seat height (seat_height.h): the lifted parts translated, the measurements kept consistent.
#include "chairfit/chair/seat_height.h"

#include <cmath>
#include <string>
#include <vector>

namespace chairfit {

namespace {
bool liftedPart(Part p) { return p == Part::Seat || p == Part::Back || p == Part::Arm || p == Part::Headrest; }
}  // namespace

Status setSeatHeight(ChairAnalysis* chair, size_t seatIndex, float seatHeight_m) {
  if (seatIndex >= chair->seats.size())
    return Status::error(StatusCode::InvalidInput, "seat " + std::to_string(seatIndex) + " does not exist");
  if (!std::isfinite(seatHeight_m) || seatHeight_m <= 0)
    return Status::error(StatusCode::InvalidInput, "a seat height setting must be a positive number of metres");
  const float dy = seatHeight_m - chair->seats[seatIndex].parameters.seatHeight_m;
  if (dy == 0) return Status::success();
  TriangleMesh& mesh = chair->scene.mesh;
  // A vertex moves when any lifted triangle uses it (a shared vertex belongs to the lifted assembly).
  std::vector<uint8_t> moves(mesh.positions.size(), 0);
  for (size_t t = 0; t < mesh.triangleCount() && t < chair->triangleParts.size(); ++t)
    if (liftedPart(chair->triangleParts[t]))
      for (int c = 0; c < 3; ++c) moves[mesh.indices[3 * t + c]] = 1;
  for (size_t v = 0; v < mesh.positions.size(); ++v)
    if (moves[v]) mesh.positions[v].y += dy;
  chair->bounds = boundsOf(mesh.positions);
  for (auto& s : chair->seats) {
    s.centre.y += dy;
    s.frontPoint.y += dy;
    s.referencePoint.y += dy;
    s.parameters.seatHeight_m += dy;
  }
  for (auto& omi : chair->scene.omiSeats) {  // the feet's limit stays on the floor
    omi.back.y += dy;
    omi.knee.y += dy;
  }
  return Status::success();
}

}  // namespace chairfit
