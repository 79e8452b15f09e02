// The chair as the sitting-pose fit sees it (Mao et al. 2021, Sec 5.2): one seat of an analysed chair
// (chair_analysis.h) moved into that seat's frame and split into the compartments the body contacts,
// each with its BVH (bvh.h) and surface map (surface_map.h).
//
// Seat frame: metres, Y up with the floor at y = 0, the sitter facing +Z, +X the sitter's left, the
// origin above the seat reference point (SRP: x = the seat's lateral centre, z = the SRP). The rest
// avatar (avatar.h) stands facing +Z, so posing it in this frame needs no yaw.
#pragma once
#include <array>
#include <cstdint>
#include <memory>
#include <optional>
#include <vector>

#include <glm/glm.hpp>
#include <glm/gtc/quaternion.hpp>

#include "chairfit/core/bvh.h"
#include "chairfit/chair/chair_analysis.h"
#include "chairfit/core/status.h"
#include "chairfit/fit/surface_map.h"

namespace chairfit {

// Chair world <-> seat frame (a yaw about Y and a translation).
struct SeatFrameTransform {
  glm::vec3 origin{0};         // the seat frame's origin in chair world coordinates (on the floor)
  glm::vec3 left{1, 0, 0};     // world direction of +X (horizontal unit)
  glm::vec3 forward{0, 0, 1};  // world direction of +Z (horizontal unit)
  glm::vec3 toSeat(const glm::vec3& w) const {
    const glm::vec3 d = w - origin;
    return {glm::dot(d, left), d.y, glm::dot(d, forward)};
  }
  glm::vec3 toWorld(const glm::vec3& s) const { return origin + left * s.x + glm::vec3(0, s.y, 0) + forward * s.z; }
  glm::vec3 directionToWorld(const glm::vec3& s) const { return left * s.x + glm::vec3(0, s.y, 0) + forward * s.z; }
  // The rotation taking seat-frame directions to world directions.
  glm::quat rotationToWorld() const;
};

// Compartments of the chair the body contacts (the part groups of mesh.h).
enum class Compartment : uint8_t { Seat = 0, Back, Arm, Footrest, Other };
constexpr int kCompartmentCount = 5;

struct FitScene {
  SeatFrameTransform frame;
  DesignParameters parameters;     // of the chosen seat
  size_t seatIndex = 0;
  float seatHalfWidth_m = 0;       // half the usable width (between the armrests when there are two)
  float seatFrontZ_m = 0;          // the seat's front edge, seat frame
  float srpHeight_m = 0;           // the SRP above the floor
  TriangleMesh mesh;               // the whole chair in the seat frame
  std::vector<Compartment> triangleCompartment;  // per mesh triangle
  // Per compartment: a BVH over its triangles (its triangle i is mesh triangle triangleIds[i]).
  struct Part {
    TriangleBvh bvh;
    std::vector<uint32_t> triangleIds;  // bvh triangle -> mesh triangle
    SurfaceMap map;                     // Up for seat, arm, footrest; Forward for back; none for other
  };
  std::array<Part, kCompartmentCount> parts;
  TriangleBvh all;                 // every triangle
  bool hasBack() const { return !parts[int(Compartment::Back)].map.empty(); }
  bool hasArms() const { return !parts[int(Compartment::Arm)].map.empty(); }
  bool hasFootrest() const { return !parts[int(Compartment::Footrest)].map.empty(); }
  // Rungs: the tops of the frame's bars (Compartment::Other) that could carry a foot, facing Up: up-facing
  // faces below the seat by at least a foot's height and above the floor by as much, within the seat's
  // width and no further back than its rear (a stool's foot ring, a chair's front stretcher). Empty
  // when there are none.
  SurfaceMap rungs;
  // Armrest tops beside this seat, seat frame (x of the armrest's centre line, its top height), when present.
  std::optional<float> leftArmX_m, rightArmX_m, armTop_m;
};

struct FitSceneOptions {
  // Map cell size: 1 cm resolves the seat's rounded front edge and a backrest's lumbar bulge (>= 6 mm
  // deep over ~10 cm) while keeping a seat map at ~2,500 cells.
  float mapCell_m = 0.01f;
};

// Builds the scene of seat `seatIndex`. Fails (InvalidInput) when the index is out of range.
Status buildFitScene(const ChairAnalysis& chair, size_t seatIndex, const FitSceneOptions& options, FitScene* out);

}  // namespace chairfit
