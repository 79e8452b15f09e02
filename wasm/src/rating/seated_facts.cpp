// What the fitted pose says: see seated_facts.h.
#include "chairfit/rating/seated_facts.h"

#include <algorithm>
#include <cmath>

namespace chairfit {
namespace {

// The lowest point of the feet above the floor (metres); 0 for a body without foot vertices.
float lowestFoot(const Avatar& avatar, const FitResult& fit, float floorY) {
  float lowest = 1e30f;
  const auto& p = fit.posedMesh.positions;
  for (size_t i = 0; i < p.size() && i < avatar.vertexParts.size(); ++i)
    if (avatar.vertexParts[i] == BodyPart::Feet) lowest = std::min(lowest, p[i].y - floorY);
  return lowest < 1e29f ? std::max(0.0f, lowest) : 0.0f;
}

// The legs lie along the seat when both knees are behind its front edge (over the pan) and both ankles no
// more than 15 cm below its front height. A sitter's knees are at or ahead of the front edge (a seat is
// 0.80-0.95 of the thigh, Parcells et al. 1999); on a deep sofa seat they may be behind it, but the shanks
// then hang and put the ankle about its popliteal height less the ankle's height above the sole below
// the edge, 28-36 cm (ANSUR II popliteal height 35-43 cm, 5th-percentile woman to mean man). Legs along
// a chaise longue keep the ankles near the seat's surface, or past its end at about its height.
bool legsAlongSeat(const ChairAnalysis& chair, const SeatMeasurement& seat, const FitResult& fit) {
  for (Joint knee : {Joint::LKnee, Joint::RKnee})
    if (glm::dot(fit.joints[jointIndex(knee)] - seat.frontPoint, chair.forward) > 0) return false;
  for (Joint ankle : {Joint::LAnkle, Joint::RAnkle})
    if (fit.joints[jointIndex(ankle)].y < seat.frontPoint.y - 0.15f) return false;
  return true;
}

}  // namespace

const char* feetSupportName(FeetSupport f) {
  switch (f) {
    case FeetSupport::Floor: return "floor";
    case FeetSupport::Footrest: return "footrest";
    case FeetSupport::Seat: return "seat";
    case FeetSupport::Hanging: break;
  }
  return "hanging";
}

SeatedFacts seatedFacts(const ChairAnalysis& chair, size_t seatIndex, const Avatar& avatar, const FitResult& fit) {
  SeatedFacts f;
  const SeatMeasurement& seat = chair.seats.at(seatIndex);
  f.legsAlongSeat = legsAlongSeat(chair, seat, fit);
  if (fit.feetOnFootrest) f.feet = FeetSupport::Footrest;
  else if (fit.feetOnFloor) f.feet = FeetSupport::Floor;
  else if (f.legsAlongSeat) f.feet = FeetSupport::Seat;
  else f.feetAboveFloor_m = lowestFoot(avatar, fit, chair.floorY);
  f.feetReachInShoes = f.feet != FeetSupport::Hanging || f.feetAboveFloor_m <= kShoeAllowance_m;
  f.buttockContact_m2 = fit.contacts.buttocksSeat;
  f.thighContact_m2 = fit.contacts.thighsSeat;
  f.onSeatPan = f.buttockContact_m2 >= kSeatedButtockContact_m2;
  f.backOnBackrest = fit.backOnBackrest && fit.contacts.backBackrest > 0;
  f.backContact_m2 = f.backOnBackrest ? fit.contacts.backBackrest : 0.0f;
  f.forearmsOnArmrests = fit.forearmsOnArmrests;
  f.handsOnThighs = fit.handsOnThighs;
  f.trunkRecline_deg = fit.angles.trunkRecline;
  return f;
}

nlohmann::json seatedFactsJson(const SeatedFacts& f) {
  auto r = [](float v, float unit) { return std::round(v / unit) * unit; };
  return {{"feet", feetSupportName(f.feet)},
          {"feetAboveFloor_m", r(f.feetAboveFloor_m, 1e-4f)},
          {"feetReachInShoes", f.feetReachInShoes},
          {"legsAlongSeat", f.legsAlongSeat},
          {"onSeatPan", f.onSeatPan},
          {"buttockContact_m2", r(f.buttockContact_m2, 1e-5f)},
          {"backOnBackrest", f.backOnBackrest},
          {"backContact_m2", r(f.backContact_m2, 1e-5f)},
          {"forearmsOnArmrests", f.forearmsOnArmrests},
          {"handsOnThighs", f.handsOnThighs}};
}

}  // namespace chairfit
