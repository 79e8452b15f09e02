// The checklist of E_position (Mao et al. 2021, Sec 5.4 and its Table A1): ergonomic issues of a chair for
// one body, each "mapped to one of the three scores (20, 10, and -10)". The checklist is a table, one row
// per item (checklist.cpp): its id, what it measures on the body, the chair and the pose, its target range
// with the source, the tolerance (the fair band around the range) with its source, and its sentences.
// An item scores 20 inside its range, 10 within the tolerance, -10 beyond; an item that does not apply to
// this pose (seat height and depth against the thighs when the legs lie along a chaise longue) is left out.
// Sentences follow from the measured numbers and the pose's facts (seated_facts.h) only, in the user's
// units, one fact per sentence, never two that contradict.
#pragma once
#include <optional>
#include <string>
#include <vector>

#include "chairfit/body/avatar.h"
#include "chairfit/chair/chair_analysis.h"
#include "chairfit/rating/seated_facts.h"
#include "chairfit/rating/user_units.h"

namespace chairfit {

// The paper's three item scores.
inline constexpr int kItemGood = 20, kItemFair = 10, kItemBad = -10;

struct ChecklistItem {
  std::string id;          // "seatHeight", "seatDepth", "seatWidth", "backrestHeight", "lumbarSupport", "armrestHeight",
                           // "seatAngle", "seatToBackAngle", "feetOnFloor", "backSupport"
  int score = 0;           // 20, 10 or -10
  std::optional<float> body, chair;  // the body's and the chair's value (metres, degrees or m2); none when absent
  std::string unit;        // "m", "deg", "m2"
  std::string target;      // the target in words, in the user's units, with its source ("33-39 cm (Parcells et al. 1999: ...)")
  std::optional<float> targetMin, targetMax;  // the range in numbers (unit above), where it has that side
  float toleranceBelow = 0, toleranceAbove = 0;  // the fair band beyond each side of the range (unit above)
  std::string source;      // the sources of the range and of the tolerance
  std::string message;     // one plain sentence for a shopper, in the user's units
};

// What the checklist reads.
struct ChecklistInputs {
  const DesignParameters* chair = nullptr;  // the seat's design parameters (Sec 5.1)
  const Anthropometry* body = nullptr;
  const SeatedFacts* seated = nullptr;      // the fitted pose
  float sittingShoulderHeight_m = 0;        // of the fitted body above the seat reference point
  UnitSystem units = UnitSystem::Metric;
};

// The items that apply, in the table's order.
std::vector<ChecklistItem> evaluateChecklist(const ChecklistInputs& in);

// The ids of every row of the table, applicable or not.
std::vector<std::string> checklistIds();

}  // namespace chairfit
