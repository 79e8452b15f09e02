// The avatar JSON of `chairfit avatar --json` (names as documented in the README), and body parameters
// from JSON.
#pragma once
#include <nlohmann/json.hpp>

#include "chairfit/body/avatar.h"
#include "chairfit/body/body_model.h"
#include "chairfit/core/status.h"

namespace chairfit {

// {"source", "joints": {"pelvis": [x,y,z], ...}, "anthropometry": {"stature_m", "mass_kg", ...},
//  "rig": {"mappedFrom", "unmapped": [...]}, "parts": {"head": n, ...} (vertex counts), "vertices",
//  "triangles", "warnings": [...]}
nlohmann::json avatarReportJson(const Avatar& avatar);

// {"sex": "female"|"male", "stature_m", "mass_kg", "age_years"?, "poplitealHeight_m"?,
//  "buttockPoplitealLength_m"?, "hipBreadthSitting_m"?, "elbowRestHeight_m"?}; validated.
Status bodyParamsFromJson(const nlohmann::json& json, BodyParams* out);

}  // namespace chairfit
