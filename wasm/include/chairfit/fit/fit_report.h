// The JSON of `chairfit fit --json` (names as documented in the README): the chair's report (chair_analysis.h), the
// avatar's (avatar_report.h) and the fitted pose (sitting_pose.h).
#pragma once
#include <string>

#include <nlohmann/json.hpp>

#include "chairfit/body/avatar.h"
#include "chairfit/chair/chair_analysis.h"
#include "chairfit/fit/sitting_pose.h"

namespace chairfit {

// {"joints": {"pelvis": [x,y,z], ...} (chair world, metres), "angles_deg": {"l_knee", "r_knee",
//  "l_hipFlexion", "r_hipFlexion", "l_elbow", "r_elbow", "trunkRecline", "thighSpread"},
//  "contacts_m2": {"buttocks-seat", "thighs-seat", "back-backrest", "feet-floor", "forearms-armrest"},
//  "maxPenetration_m", "energy": {"contact", "collision", "joint", "total"}, "iterations",
//  "resolvedIterations", "converged", "seat", "support": {"feetOnFloor", "feetOnFootrest", "backOnBackrest",
//  "forearmsOnArmrests", "handsOnThighs"}, "rules": {"feetReachFloor", "feetOnRung", "trunkLeansToBackrest",
//  "legsOnSeat"}, "scale": {"suspect", "suggestedFactor" (or null)}, "steps": [{"name", "iterations",
//  "resolvedIterations", "converged", "ms"}], "optimizer"}
nlohmann::json poseReportJson(const FitResult& fit, const FitOptions& options);

// {"chair": chairReportJson, "avatar": avatarReportJson, "pose": poseReportJson,
//  "timings_ms": {"scene", "fit", "skinning", "total"}}
nlohmann::json fitReportJson(const ChairAnalysis& chair, const std::string& chairFile, const Avatar& avatar,
                             const FitResult& fit, const FitOptions& options);

}  // namespace chairfit
