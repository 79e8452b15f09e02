// Furniture generator: desks, tables, beds and cabinets built from boxes with known parameters, for the
// tests (measured against what they were built with) and for the demo catalogue. Each piece is a
// GeneratedChair (the chair generator's output type: named components, written by writeChairGlb with one
// node per component), its front (the side a person uses) towards design.front.
#pragma once
#include <string>
#include <vector>

#include <glm/glm.hpp>

#include "chairfit/chair/chair_generator.h"
#include "chairfit/core/status.h"

namespace chairfit {

enum class FurnitureDesignKind { Desk, Table, Bed, Cabinet, Shelf };

struct FurnitureDesign {
  FurnitureDesignKind kind = FurnitureDesignKind::Desk;
  // Desk and table: the top (EN 527-1 fixed desks 0.74 m high).
  float topHeight_m = 0.74f, topThickness_m = 0.03f, width_m = 1.4f, depth_m = 0.7f;
  float legSize_m = 0.05f;           // square legs
  bool pedestal = true;              // desk: a drawer pedestal at the right end (seen from the front)
  float pedestalWidth_m = 0.4f;
  bool modestyPanel = true;          // desk: a panel at the back under the top
  float modestyPanelDepth_m = 0.6f;  // its front face, behind the top's front edge
  float modestyPanelBottom_m = 0.3f;
  // Bed: a frame box and a mattress on it, a headboard at the head end.
  float mattressTop_m = 0.5f, mattressThickness_m = 0.2f, length_m = 2.0f, bedWidth_m = 0.9f;
  float headboardHeight_m = 0.9f;    // above the floor
  // Cabinet: a box with drawers stacked on the front, one handle on each.
  float cabinetHeight_m = 1.0f, cabinetWidth_m = 0.8f, cabinetDepth_m = 0.45f;
  int drawers = 3;
  // Shelf: the cabinet's box open at the front, with `boards` boards evenly between the bottom and the top.
  int boards = 3;
  // Which way the front faces: one of +-X, +-Z (the piece is built facing +Z and turned).
  glm::vec3 front{0, 0, 1};
};

// What a perfect measurement returns (the design's values, in the generated piece's frame).
struct FurnitureExpected {
  std::string kind;                        // "desk", "table", "bed", "cabinet", "shelf"
  float topHeight_m = 0, topThickness_m = 0;
  float kneeClearanceHeight_m = 0, kneeClearanceDepth_m = 0;  // desk/table
  float mattressTopHeight_m = 0, length_m = 0, width_m = 0;   // bed
  std::vector<float> handleHeights_m;      // cabinet, top down
  std::vector<float> shelfHeights_m;       // shelf: upper faces of the boards below the top, floor up
  glm::vec3 forward{0, 0, 1};
};

// Fails (InvalidInput) for sizes no real piece has.
Status generateFurniture(const FurnitureDesign& design, GeneratedChair* out, FurnitureExpected* expected);

}  // namespace chairfit
