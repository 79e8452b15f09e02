// Automatic chair segmentation from geometry alone (our method; it removes the first limitation the
// paper states in Sec 7, that chairs must come segmented): seat surface(s), backrest, armrests, the rest,
// and the sitter's facing direction. Labels already known (extras, names) are kept and guide the search.
#pragma once
#include <cstdint>
#include <vector>

#include <glm/glm.hpp>

#include "chairfit/io/gltf_loader.h"
#include "chairfit/core/mesh.h"
#include "chairfit/core/status.h"

namespace chairfit {

// Seat coordinates: u along the sitter's right, y up (world height), w forward (towards the knees).
struct SeatFrame {
  glm::vec3 forward{0, 0, 1};
  glm::vec3 right{-1, 0, 0};
  float floorY = 0;
  glm::vec3 toLocal(const glm::vec3& p) const { return {glm::dot(p, right), p.y, glm::dot(p, forward)}; }
  glm::vec3 toWorld(const glm::vec3& l) const { return right * l.x + glm::vec3(0, l.y, 0) + forward * l.z; }
};

// One place to sit: the top-surface cells of its seat pan in seat coordinates (u, y, w).
struct SeatPiece {
  std::vector<glm::vec3> cells;
  float uMin = 0, uMax = 0;
  int leftArm = -1, rightArm = -1;  // indices into SegmentationResult::arms, -1 when none beside this seat
  bool splitBelow = false, splitAbove = false;  // the uMin / uMax edge divides one surface between people
  int32_t labelledSeat = -1;  // the file's own seat this piece is (PriorLabels::seatOf), -1 when found from geometry
};

struct ArmInfo {
  float topY = 0;     // armrest top surface height (world y)
  float innerU = 0;   // inner face position along u
  float side = 0;     // +1: on the sitter's right (larger u), -1: left
};

// What the file already says about its triangles (from extras or names; see chair_analysis.h).
struct PriorLabels {
  std::vector<Part> parts;      // one per triangle; Part::Unknown where the file says nothing
  // One per triangle, or empty: which of the file's own seats (a node labelled or named as a seat:
  // seat_1, seat_2, ...) the triangle belongs to, -1 for none. Separate labelled seats are separate
  // places to sit even where their cushions touch.
  std::vector<int32_t> seatOf;
};

struct SegmentationOptions {
  float personWidth_m = 0.55f;  // per-person width on a plain bench or sofa without separate cushions
};

struct SegmentationResult {
  SeatFrame frame;
  std::vector<SeatPiece> seats;     // ordered from the sitter's left to right
  std::vector<ArmInfo> arms;
  std::vector<Part> labels;         // one per triangle (prior labels kept)
  std::vector<int32_t> seatOf;      // PriorLabels::seatOf, one per triangle (-1 everywhere when the file has none)
  bool hasBack = false;
  float seatThickness_m = 0;        // median thickness of the seat slab
  float cellSize_m = 0;
};

// Finds seats, facing direction and part labels. `prior` holds what the file already says (Unknown
// elsewhere). Returns NoSeat when no upward-facing area big enough for a person exists above the floor.
Status segmentChair(const TriangleMesh& mesh, const PriorLabels& prior, const std::vector<OmiSeat>& omiSeats,
                    const SegmentationOptions& options, SegmentationResult* out);

// Evenly spaced sample points on a triangle, at most about `spacing` apart (vertices included).
void sampleTriangle(const glm::vec3& a, const glm::vec3& b, const glm::vec3& c, float spacing, std::vector<glm::vec3>* out);

}  // namespace chairfit
