// What the fitted pose says about how the body sits (paper Sec 5.2's result, read for Sec 5.4): where the
// feet rest, whether the buttocks are on the seat pan, what the back and forearms touch. Every sentence
// of the checklist and every limit on the verdict (ergonomic_rating.h) follows from these facts, so that
// what a shopper reads agrees with the picture of the seated body.
#pragma once
#include <nlohmann/json.hpp>

#include "chairfit/body/avatar.h"
#include "chairfit/chair/chair_analysis.h"
#include "chairfit/fit/sitting_pose.h"

namespace chairfit {

// A shoe's sole and heel, 2.5 cm: the allowance of the seat-height equation (Parcells et al. 1999; 2-3 cm
// in Gouvali & Boudolos 2006). The fitted body is barefoot: bare feet hanging no more than this reach the
// floor in shoes.
inline constexpr float kShoeAllowance_m = 0.025f;

// The buttocks rest on the seat pan when they touch it over at least 50 cm2: a tenth of the rear-seat
// contact measured under office-chair sitters (496-527 cm2, BMC Biomed Eng 2018, s12938-018-0621-2).
// Less is a body perched on the front edge, its weight on the thighs.
inline constexpr float kSeatedButtockContact_m2 = 0.005f;

enum class FeetSupport {
  Floor,     // on the floor
  Footrest,  // on a footrest or a stool's rung
  Seat,      // the legs lie along a long seat (a chaise longue)
  Hanging,   // above the floor, on nothing
};
const char* feetSupportName(FeetSupport f);  // "floor", "footrest", "seat", "hanging"

struct SeatedFacts {
  FeetSupport feet = FeetSupport::Hanging;
  float feetAboveFloor_m = 0;     // the lowest point of the feet above the floor; 0 unless hanging
  bool feetReachInShoes = false;  // supported, or hanging no more than kShoeAllowance_m
  bool legsAlongSeat = false;     // both knees over the seat pan, both ankles within 15 cm of its front height
  bool onSeatPan = false;         // buttock contact >= kSeatedButtockContact_m2
  float buttockContact_m2 = 0, thighContact_m2 = 0;
  bool backOnBackrest = false;
  float backContact_m2 = 0;
  bool forearmsOnArmrests = false, handsOnThighs = false;
  float trunkRecline_deg = 0;     // from upright, + leaning back
};

// The facts of `fit` (avatar seated on seat `seatIndex` of `chair`).
SeatedFacts seatedFacts(const ChairAnalysis& chair, size_t seatIndex, const Avatar& avatar, const FitResult& fit);

// {"feet": "floor" | "footrest" | "seat" | "hanging", "feetAboveFloor_m", "feetReachInShoes", "legsAlongSeat",
//  "onSeatPan", "buttockContact_m2", "backOnBackrest", "backContact_m2", "forearmsOnArmrests", "handsOnThighs"}
nlohmann::json seatedFactsJson(const SeatedFacts& facts);

}  // namespace chairfit
