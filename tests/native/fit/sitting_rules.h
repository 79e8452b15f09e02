// The rules every sitting pose must meet (Mao et al. 2021 Sec 5.2 and the behaviours of its Fig 13, Sec
// 6.3), checked on a fit's result against the body's own measurements and the chair's design parameters
// only: none of the bounds below is read from the fit's code. Shared by the fit's tests and the fit
// acceptance (catalogue x bodies, corpus chairs).
#pragma once
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "chairfit/body/avatar.h"
#include "chairfit/body/pose.h"
#include "chairfit/chair/chair_analysis.h"
#include "chairfit/fit/sitting_pose.h"

namespace chairfit::testing {

// Buttocks on the seat: at least 100 cm2 of buttock contact, a fifth of the rear seat-pan contact
// measured under seated adults (496-527 cm2, BMC Biomed Eng 2018, s12938-018-0621-2). A body perched on
// the front lip touches with a few cm2.
constexpr float kMinButtockContact_m2 = 0.010f;
// The feet reach the floor when the popliteal height plus the thighs' tissue compression under the front
// edge (2 cm under the thighs and 5 mm of skin: Linder-Ganz et al., J Biomech 40 (2007) 1443) plus a
// shoe's 25 mm heel (ANSI/HFES 100-2007's allowance over ANSUR's barefoot popliteal height) is at least
// the seat's front height. Within 2 cm of that either outcome is accepted: the front height read off a
// rounded or crowned front edge moves by that much (the corpus table's reading accuracy for soft or
// curved seats).
constexpr float kThighCompression_m = 0.025f;
constexpr float kShoeHeel_m = 0.025f;
constexpr float kFeetBand_m = 0.02f;
// Trunk recline: at most the backrest's own recline (theta_b - 90 + theta_s) plus 25 degrees, the lean
// the paper's deep-seat rule asks at its boundary (buttock-popliteal length 0.75 x depth) on a 0.60 m
// deep seat, the deepest of ordinary sofas and lounge chairs, for the 5th-percentile woman: a 0.25 x 0.60
// = 0.15 m gap bridged 0.35 m up her back, asin(0.15 / 0.35) = 25. A chaise's lying sitter: 20 degrees
// more (its hips open).
constexpr float kReclineBeyondBackrest_deg = 25.0f;

inline float lowestFootY(const FitResult& r, const Avatar& a) {
  float y = 1e30f;
  for (size_t i = 0; i < r.posedMesh.positions.size(); ++i)
    if (a.vertexParts[i] == BodyPart::Feet) y = std::min(y, r.posedMesh.positions[i].y);
  return y;
}

// Every rule the fit `r` of `avatar` on seat `seat` of `chair` breaks, as short sentences (none: passes).
// `chaise`: the seat is a chaise longue's (the legs lie along it). Positions are in chair world with the
// floor at chair.floorY.
inline std::vector<std::string> sittingRuleFailures(const FitResult& r, const ChairAnalysis& chair, size_t seat, const Avatar& avatar,
                                                    bool chaise, float maxPenetration_m) {
  std::vector<std::string> fail;
  const DesignParameters& dp = chair.seats[seat].parameters;
  auto say = [&](const std::string& s) { fail.push_back(s); };
  if (!r.converged) say("not converged");
  if (r.maxPenetration_m >= maxPenetration_m) say("penetration " + std::to_string(r.maxPenetration_m));
  if (r.contacts.buttocksSeat < kMinButtockContact_m2) say("buttocks not on the seat (" + std::to_string(r.contacts.buttocksSeat * 1e4) + " cm2)");
  const float ph = avatar.anthropometry.poplitealHeight_m;
  const float hs = dp.seatHeight_m;
  const float foot = lowestFootY(r, avatar) - chair.floorY;
  if (chaise) {
    if (!r.legsOnSeat) say("legs not along the chaise");
    if (!(r.angles.lKnee < 30 && r.angles.rKnee < 30)) say("knees bent on the chaise");
  } else {
    if (r.legsOnSeat) say("legs along a seat that is not a chaise");
    // Legs along a seat put the ankles up at the seat's height; sitting, they are near the floor.
    for (Joint ankle : {Joint::LAnkle, Joint::RAnkle})
      if (r.joints[jointIndex(ankle)].y - chair.floorY > hs - 0.10f) say("an ankle is up at the seat's height");
    const float reach = ph + kThighCompression_m + kShoeHeel_m;
    if (reach >= hs + kFeetBand_m && !r.feetOnFloor) say("feet off the floor though they reach it (foot " + std::to_string(foot) + " m up)");
    if (reach < hs - kFeetBand_m && r.feetOnFloor && !r.feetOnFootrest) say("feet on the floor though they cannot reach it");
    if (reach < hs - kFeetBand_m && !r.feetOnFootrest && foot < 0.01f) say("hanging feet touch the floor");
  }
  if (dp.seatToBackAngle_deg && dp.backrestTop_m) {
    // Recline is measured from the body's own upright trunk (its rest pose's pelvis-neck line, which
    // leans a degree or so), as the backrest's is from the vertical.
    const float upright = jointAngleDeg(avatar.joints, restPose(), JointAngle::TrunkRecline);
    const float backrest = *dp.seatToBackAngle_deg - 90 + dp.seatAngle_deg;
    // (+0.1 degree: the float resolution of the angle measured on the posed joints.)
    const float bound = upright + backrest + kReclineBeyondBackrest_deg + (chaise ? 20.0f : 0.0f) + 0.1f;
    if (r.angles.trunkRecline > bound) say("trunk reclined " + std::to_string(r.angles.trunkRecline) + " beyond the backrest's " + std::to_string(backrest));
  }
  return fail;
}

inline std::string joined(const std::vector<std::string>& v) {
  std::string s;
  for (const auto& x : v) s += (s.empty() ? "" : "; ") + x;
  return s;
}

// A glTF (GLB or JSON text) with every scene's roots put under one node scaled by `factor` about the
// origin: the model at another scale, bytes and buffers otherwise untouched.
inline std::vector<uint8_t> scaledGltf(const std::vector<uint8_t>& bytes, float factor) {
  const bool glb = bytes.size() >= 20 && bytes[0] == 'g' && bytes[1] == 'l' && bytes[2] == 'T' && bytes[3] == 'F';
  auto u32 = [&](size_t o) { return uint32_t(bytes[o]) | uint32_t(bytes[o + 1]) << 8 | uint32_t(bytes[o + 2]) << 16 | uint32_t(bytes[o + 3]) << 24; };
  std::string text;
  size_t rest = 0;
  if (glb) {
    const uint32_t len = u32(12);
    text.assign(bytes.begin() + 20, bytes.begin() + 20 + len);
    rest = 20 + len;
  } else {
    text.assign(bytes.begin(), bytes.end());
  }
  nlohmann::json j = nlohmann::json::parse(text);
  auto& nodes = j["nodes"];
  for (auto& scene : j["scenes"]) {
    nlohmann::json root = {{"name", "scaled"}, {"scale", {factor, factor, factor}}, {"children", scene["nodes"]}};
    nodes.push_back(root);
    scene["nodes"] = nlohmann::json::array({nodes.size() - 1});
  }
  std::string out = j.dump();
  if (!glb) return std::vector<uint8_t>(out.begin(), out.end());
  while (out.size() % 4) out += ' ';
  std::vector<uint8_t> b(12);
  auto put = [](std::vector<uint8_t>& v, size_t o, uint32_t x) {
    for (int k = 0; k < 4; ++k) v[o + k] = uint8_t(x >> (8 * k));
  };
  b.insert(b.end(), 8, 0);
  put(b, 12, uint32_t(out.size()));
  put(b, 16, 0x4E4F534A);  // "JSON"
  b.insert(b.end(), out.begin(), out.end());
  b.insert(b.end(), bytes.begin() + rest, bytes.end());
  b[0] = 'g'; b[1] = 'l'; b[2] = 'T'; b[3] = 'F';
  put(b, 4, 2);
  put(b, 8, uint32_t(b.size()));
  return b;
}

}  // namespace chairfit::testing
