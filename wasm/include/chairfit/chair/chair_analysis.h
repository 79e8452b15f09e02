// Chair understanding: load a glTF chair, label its parts (extras > OMI_seat > names > automatic
// segmentation) and measure the paper's seven design parameters per seat (Mao et al. 2021, Sec 5.1, Fig 5).
#pragma once
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <glm/glm.hpp>
#include <nlohmann/json.hpp>

#include "chairfit/chair/design_parameters.h"
#include "chairfit/io/gltf_loader.h"
#include "chairfit/core/mesh.h"
#include "chairfit/core/status.h"

namespace chairfit {

enum class LabelSource { Extras, OmiSeat, Names, Auto };
const char* labelSourceName(LabelSource s);  // "extras", "OMI_seat", "names", "auto"

struct ChairWarning {
  std::string code;     // e.g. "suspectScale"
  std::string message;  // plain sentence
  std::optional<float> suggestedFactor;  // for suspectScale
};

struct ChairAnalysisOptions {
  LoadLimits limits;        // file and triangle limits
  // Width one person needs on a bench or sofa without separate cushions: 95th-percentile male sitting
  // hip breadth 0.43 m (ANSUR II, ERGONOMICS.md) plus elbow room, ~0.55 m.
  float personWidth_m = 0.55f;
};

struct ChairAnalysis {
  LoadedScene scene;
  std::vector<Part> triangleParts;   // one per scene triangle
  LabelSource labelsFrom = LabelSource::Auto;
  glm::vec3 forward{0, 0, 1};        // the sitter's facing direction (horizontal unit vector)
  float floorY = 0;
  Aabb bounds;
  std::vector<SeatMeasurement> seats;
  bool upholstered = false;
  std::string upholsteredFrom;       // "names", "geometry" or ""
  std::vector<ChairWarning> warnings;
  double loadMs = 0, segmentMs = 0, measureMs = 0;
};

// Loads, labels and measures a chair. Fails with NoSeat when no surface a person could sit on exists.
Status analyseChair(const uint8_t* data, size_t size, const ExternalFiles& externals,
                    const ChairAnalysisOptions& options, ChairAnalysis* out);

// The report printed by `chairfit chair --json` (names as documented in the README).
nlohmann::json chairReportJson(const ChairAnalysis& analysis, const std::string& fileName);

}  // namespace chairfit
