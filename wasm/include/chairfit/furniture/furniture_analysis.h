// Furniture understanding beyond chairs (Mao et al. 2021, Sec 6.4: "we determine constraints for each
// furniture model via the furniture model's geometric features and functionality"): load one glTF piece,
// name its kind from the geometry (chair, stool, bench, sofa, chaise, desk, table, bed, cabinet, shelf or
// unknown, with the evidence), find the side a person uses, and measure what each kind needs: a desk's or
// table's top and the free space under it, a bed's mattress, a cabinet's handles and shelves. Seating is
// handed to the chair analysis (analyseChair).
#pragma once
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <glm/glm.hpp>
#include <nlohmann/json.hpp>

#include "chairfit/chair/chair_analysis.h"
#include "chairfit/core/status.h"
#include "chairfit/io/gltf_loader.h"

namespace chairfit {

enum class FurnitureKind : uint8_t { Unknown, Chair, Stool, Bench, Sofa, Chaise, Desk, Table, Bed, Cabinet, Shelf };
// "unknown", "chair", "stool", "bench", "sofa", "chaise", "desk", "table", "bed", "cabinet", "shelf".
const char* furnitureKindName(FurnitureKind kind);
bool isSeating(FurnitureKind kind);

struct FurnitureOptions {
  LoadLimits limits;
  // As for chairs: as drawn (a suspect model is measured as drawn, with a suspectScale warning naming the
  // suggested factor, and classified at that factor), a factor, or the suggested factor ("auto").
  // RealSeatHeight is refused (a piece of furniture has no seat height to state).
  ScaleOptions scale;
};

// Reads {"scale": number | "auto"} (absent: as drawn). InvalidInput names a bad value.
Status furnitureOptionsFromJson(const nlohmann::json& json, FurnitureOptions* out);

// A handle (a small separate part standing out of the front), in metres in the model's frame.
struct FurnitureHandle {
  glm::vec3 position{0};   // centre of the handle
  float height_m = 0;      // centre above the floor
  std::string opens;       // the node (door or drawer) it sits on, when separate nodes tell; "" otherwise
};

// What is measured, by kind (absent values stay empty and print as null).
struct FurnitureParameters {
  // The main flat top (desk, table, cabinet top, bed's mattress top), above the floor.
  std::optional<float> topHeight_m, topThickness_m, topWidth_m, topDepth_m;  // width across the front, depth front to back
  // Desk and table: the free space under the top where thighs, knees and feet go.
  std::optional<float> kneeClearanceHeight_m;   // floor to the lowest thing under the top in the knee space
  std::optional<float> kneeClearanceDepth_m;    // from the front edge back to what closes the knee space
  std::optional<float> kneeClearanceWidth_m;    // the free width between pedestals or legs
  std::vector<std::string> kneeBlockedBy;       // what bounds it: "drawer pedestal ...", "panel at the back", "rail ..."
  std::optional<glm::vec3> frontEdgeA, frontEdgeB;  // the top's front edge (its two ends)
  // Bed.
  std::optional<float> mattressTopHeight_m, length_m, width_m, mattressThickness_m;
  std::optional<glm::vec3> headEnd;             // horizontal unit vector from the centre towards the head end
  // Cabinet and shelf.
  std::vector<FurnitureHandle> handles;
  std::vector<float> shelfHeights_m;            // upper faces of the horizontal boards inside, floor up
  int drawerFronts = 0;                         // separate nodes named as drawers or doors
};

struct FurnitureAnalysis {
  FurnitureKind kind = FurnitureKind::Unknown;
  std::vector<std::string> evidence;   // short reasons from the geometry (and names when present)
  glm::vec3 forward{0, 0, 1};          // horizontal unit vector: the side a person uses
  glm::vec3 size{0};                   // bounding box as measured (after any scale asked for)
  std::vector<ChairWarning> warnings;  // suspectScale (with the suggested factor), load warnings
  float scaleFactor = 1;               // the factor applied to the positions
  ScaleChoice scaleFrom = ScaleChoice::AsDrawn;
  float classifiedAtFactor = 1;        // the factor the kind was judged at (the suggested one when suspect)
  FurnitureParameters parameters;
  std::optional<ChairAnalysis> chair;  // seating: the chair analysis of the same file at the same scale
  bool maybeSeat = false;              // no other kind fitted: seating only because the chair analysis found a seat
};

// Loads and analyses one piece. Fails (InvalidInput, one line) for what is not furniture at all: an empty
// scene, a flat sheet with no height, a shape with no flat horizontal surface; a bed whose top is not
// flat. Anything else that fits no kind is FurnitureKind::Unknown with the evidence.
Status analyseFurniture(const uint8_t* data, size_t size, const ExternalFiles& externals, const FurnitureOptions& options,
                        FurnitureAnalysis* out);

// The report printed by `chairfit furniture --json` (names as documented in the README).
nlohmann::json furnitureReportJson(const FurnitureAnalysis& analysis, const std::string& fileName);

}  // namespace chairfit
