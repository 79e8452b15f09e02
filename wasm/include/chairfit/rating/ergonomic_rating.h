// The ergonomic rating of a chair for a body (Mao et al. 2021, Sec 5.4, eq. 7):
//   E = 0.5 E_position + 0.25 E_pressure + 0.25 E_support, each term and E in 0-100.
// - E_position: the paper's sum of the checklist's item scores (20 / 10 / -10; checklist.h), normalised
//   from [-10 m, 20 m] over the m items that apply to the pose.
// - E_support: the paper's contact area n L_v^2 over the body's own support surfaces. The paper divides by
//   the whole of S_back + S_buttock + S_thigh (kept raw in `paperSupport`); the score divides by the part of
//   those surfaces a chair can reach, the backward-facing half of the standing body (ours; see the .cpp),
//   so that 100 would be a chair touching all of it: ordinary cushions do not saturate it, a higher,
//   better-shaped back and a seat under the whole thigh score higher, a stool without a back low.
// - E_pressure: NOT the paper's 100 (P_c + dP), which has no fixed range (P_c is in metres over a
//   gradient, dP grows with the number of voxels); those raw terms are kept in `paperPc`, `paperDeltaP` and
//   `paperPressure`. The score maps the seat's peak pressure on a just-noticeable-difference scale: 50 at
//   the typical office seat peak (38.5 kPa, BMC Biomed Eng 2018), 5 points per JND (Goossens et al. 2005:
//   2.7 kPa at 26.5 kPa, a Weber fraction of 0.10), lower peaks higher. See the .cpp for each constant.
// The verdict uses the paper's five levels (Sec 6.2): excellent 80-100, good 60-80, fair 40-60, poor
// 20-40, bad 0-20, and is never above "fair" when the feet cannot reach the floor (nor rest on a footrest,
// a rung or the seat) or the body is not seated on the pan (seated_facts.h): E is then held below 60.
// Also Kendall's tau, the paper's measure for comparing two rankings.
#pragma once
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "chairfit/body/avatar.h"
#include "chairfit/chair/chair_analysis.h"
#include "chairfit/fit/sitting_pose.h"
#include "chairfit/rating/checklist.h"
#include "chairfit/rating/seated_facts.h"
#include "chairfit/rating/user_units.h"

namespace chairfit {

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

struct RatingOptions {
  UnitSystem units = UnitSystem::Metric;  // of the checklist's and the limits' sentences
};

// Why the verdict is held at "fair" at most.
struct VerdictLimit {
  std::string id;       // "feetDoNotReach", "notOnSeatPan"
  std::string message;  // one sentence for a shopper
};

struct RatingScores {
  float position = 0, pressure = 0, support = 0, total = 0;  // 0-100; total after the limits
  float totalBeforeLimits = 0;                                // eq. (7) itself
  std::string verdict;                                        // "excellent", "good", "fair", "poor", "bad"
  std::vector<VerdictLimit> limits;                           // empty: the verdict is eq. (7)'s
  bool pressureRated = false;                                 // false: no deformation, E_pressure is 0
  // The paper's raw terms: E_position = sum of the item scores; E_pressure = 100 (P_c + dP) with
  // P_c = sum v_i / max g_i, dP = sum g_i; E_support = 100 n L_v^2 / (S_back + S_buttock + S_thigh).
  float paperPosition = 0, paperPressure = 0, paperSupport = 0, paperPc = 0, paperDeltaP = 0;
  float bodySupportArea_m2 = 0;       // S_back + S_buttock + S_thigh of the body (the paper's denominator)
  float reachableSupportArea_m2 = 0;  // the backward-facing part of the back, waist, buttocks and thighs
  float supportContact_m2 = 0;        // n L_v^2, or the fit's contact areas without the deformation
  SeatedFacts seated;
  UnitSystem units = UnitSystem::Metric;
  std::vector<ChecklistItem> checklist;
};

// Rates seat `seatIndex` of `chair` for `avatar` seated as `fit`. `pressure` may be null before the
// deformation has run: the pressure term is then 0 (pressureRated false).
RatingScores rateChair(const ChairAnalysis& chair, size_t seatIndex, const Avatar& avatar, const FitResult& fit,
                       const PressureInputs* pressure, const RatingOptions& options = {});

// How far the chair's values lie outside their target ranges, summed over the checklist, in units of
// 2 cm (lengths) and 5 degrees (angles): 0 when every value is in range. A smooth companion of
// E_position's 20 / 10 / -10 steps, for searching designs (design_search.h).
float checklistDeviation(const RatingScores& scores);

// The verdict of a 0-100 score.
const char* verdictOf(float score);

// {"position", "pressure", "support", "total", "totalBeforeLimits", "verdict", "limits": [{"id", "message"}],
//  "units", "seated": seatedFactsJson, "paper": {...raw terms}, "checklist": [{"id", "score", "body", "chair",
//  "unit", "target", "targetMin", "targetMax", "toleranceBelow", "toleranceAbove", "source", "message"}]}
nlohmann::json scoresJson(const RatingScores& scores);

// Kendall's tau-b between two rankings of the same items, given as scores (higher = better); ties
// handled as in tau-b. 0 for fewer than two items.
double kendallTau(const std::vector<double>& a, const std::vector<double>& b);

}  // namespace chairfit
