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

// How the model's size is taken. Models from game and web asset packs are often drawn at another
// scale (the Kenney and KayKit chairs about 1.5x real): the analysis never rescales unless asked, warns
// (suspectScale, with a suggested factor) and reports the factor it applied.
enum class ScaleChoice : uint8_t {
  AsDrawn,         // the file's metres as they are
  Factor,          // ScaleOptions::factor
  Suggested,       // the suspectScale warning's suggested factor (1 when there is no such warning)
  RealSeatHeight,  // the factor that gives the first seat ScaleOptions::realSeatHeight_m
};
// "as-drawn", "factor", "auto", "real-seat-height" (the JSON report's scale.from).
const char* scaleChoiceName(ScaleChoice choice);

struct ScaleOptions {
  ScaleChoice choice = ScaleChoice::AsDrawn;
  float factor = 1;             // Factor: multiplies every position (about the glTF origin), 0.001-1000
  float realSeatHeight_m = 0;   // RealSeatHeight: the seat height a product page states (0.1-1.5 m),
                                // as the design parameter seatHeight_m (the seat's front edge above the floor)
  bool refuseSuspect = false;   // AsDrawn: fail with SuspectScale instead of returning a suspect-scale analysis
};

// Reads {"scale": number | "auto", "realSeatHeight_m": number, "requireScale": bool} (every key
// optional; "requireScale" sets refuseSuspect). InvalidInput names a bad value.
Status scaleOptionsFromJson(const nlohmann::json& json, ScaleOptions* out);

struct ChairAnalysisOptions {
  LoadLimits limits;        // file and triangle limits
  // Width one person needs on a bench or sofa without separate cushions: 95th-percentile male sitting
  // hip breadth 0.43 m (ANSUR II, ERGONOMICS.md) plus elbow room, ~0.55 m.
  float personWidth_m = 0.55f;
  ScaleOptions scale;       // the model's scale (as drawn unless asked)
};

// The scale an analysis applied: every position of the loaded scene multiplied by `factor`.
struct AppliedScale {
  float factor = 1;
  ScaleChoice from = ScaleChoice::AsDrawn;
  float seatHeightAsDrawn_m = 0;  // the first seat's height before scaling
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
  std::vector<ChairWarning> warnings;   // of the model as analysed (after scaling)
  AppliedScale scale;
  double loadMs = 0, segmentMs = 0, measureMs = 0;
};

// Loads, labels and measures a chair, at the scale options.scale chooses. Fails with NoSeat when no
// surface a person could sit on exists, and with SuspectScale (its message naming the suggested factor;
// `out` filled as drawn) when options.scale.refuseSuspect is set and the model looks drawn at another scale.
Status analyseChair(const uint8_t* data, size_t size, const ExternalFiles& externals,
                    const ChairAnalysisOptions& options, ChairAnalysis* out);

// The report printed by `chairfit chair --json` (names as documented in the README).
nlohmann::json chairReportJson(const ChairAnalysis& analysis, const std::string& fileName);

}  // namespace chairfit
