// The ergonomic rating of a chair for a body (Mao et al. 2021, Sec 5.4, eq. 7):
//   E = 0.5 E_position + 0.25 E_pressure + 0.25 E_support,
// E_position the checklist of ergonomic issues each scored 20 / 10 / -10 (the paper's Table A1, with
// thresholds from the literature, each source named in the .cpp), E_pressure and
// E_support by the paper's formulas (kept raw) and normalised so every term and E lie in 0-100. The
// verdict uses the paper's five levels: excellent 80-100, good 60-80, fair 40-60, poor 20-40, bad 0-20.
// Also Kendall's tau, the paper's measure for comparing two rankings.
#pragma once
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "chairfit/body/avatar.h"
#include "chairfit/chair/chair_analysis.h"
#include "chairfit/chair/chair_generator.h"
#include "chairfit/fit/sitting_pose.h"

namespace chairfit {

struct ChecklistItem {
  std::string id;          // "seatHeight", "seatDepth", "seatWidth", "backrestHeight", "lumbarSupport", "armrestHeight",
                           // "seatAngle", "seatToBackAngle", "feetOnFloor", "backSupport"
  int score = 0;           // 20, 10 or -10
  std::optional<float> body, chair;  // the body's and the chair's value (metres, degrees or a count); none when absent
  std::string unit;        // "m", "deg", "m2" or ""
  std::string target;      // the target range in words ("0.33-0.39 m (Parcells et al. 1999)")
  std::optional<float> targetMin, targetMax;  // the range in numbers, where the item has one for the chair's value
  std::string message;     // one plain sentence for a shopper
};

// What the pressure term needs (Sec 5.3-5.4): the seat's surface voxels in contact with the body, their
// displacement v_i and displacement gradient g_i, the voxel length, and the published-range summary.
struct PressureInputs {
  std::vector<float> contactDisplacement_m;   // v_i
  std::vector<float> contactGradient;         // g_i (dimensionless)
  size_t contactVoxels = 0;                   // n
  float voxel_m = 0;                          // L_v
  float seatPeak_kPa = 0, seatMean_kPa = 0;
  float seatContact_m2 = 0, backContact_m2 = 0;
};

struct RatingScores {
  float position = 0, pressure = 0, support = 0, total = 0;  // 0-100
  std::string verdict;                                        // "excellent", "good", "fair", "poor", "bad"
  // The paper's raw terms: E_position = sum of the item scores; E_pressure = 100 (P_c + dP) with
  // P_c = sum v_i / max g_i, dP = sum g_i; E_support = 100 n L_v^2 / (S_back + S_buttock + S_thigh).
  float paperPosition = 0, paperPressure = 0, paperSupport = 0, paperPc = 0, paperDeltaP = 0;
  float bodySupportArea_m2 = 0;  // S_back + S_buttock + S_thigh of the body
  std::vector<ChecklistItem> checklist;
};

// Rates seat options.seatIndex of `chair` for `avatar` seated as `fit`. `pressure` may be null before the
// deformation has run: the pressure term is then 0 and says so.
RatingScores rateChair(const ChairAnalysis& chair, size_t seatIndex, const Avatar& avatar, const FitResult& fit,
                       const PressureInputs* pressure);

// How far the chair's values lie outside their target ranges, summed over the checklist, in units of
// 2 cm (lengths) and 5 degrees (angles): 0 when every value is in range. A smooth companion of
// E_position's 20 / 10 / -10 steps, for searching designs (design_search.h).
float checklistDeviation(const RatingScores& scores);

// The verdict of a 0-100 score.
const char* verdictOf(float score);

// {"position", "pressure", "support", "total", "verdict", "paper": {...}, "checklist": [{"id", "score", "body",
//  "chair", "target", "message", "unit"}]}
nlohmann::json scoresJson(const RatingScores& scores);

// A design of `kind` sized for this body: every checklist parameter in the middle of its target range
// (seat height, depth, width, backrest top, lumbar point, armrest height, seat angle, seat-to-back angle).
ChairDesign designFittingBody(const Avatar& avatar, ChairKind kind);

// Kendall's tau-b between two rankings of the same items, given as scores (higher = better), in [-1, 1];
// ties handled as in tau-b. 0 for fewer than two items.
double kendallTau(const std::vector<double>& a, const std::vector<double>& b);

}  // namespace chairfit
