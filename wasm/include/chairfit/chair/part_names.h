// Part labels from node, mesh and material names ("Seat_Cushion", "backRest", "wheel_03", ...).
#pragma once
#include <string>
#include <vector>

#include "chairfit/core/mesh.h"

namespace chairfit {

// Lower-case word tokens of a name: splits on non-letters and camelCase ("BackRest01" -> back, rest).
std::vector<std::string> nameTokens(const std::string& name);

// The part a name denotes, or Part::Unknown. Precedence when several words match:
// headrest > footrest > legs/base/casters (other) > arm > back > seat > frame-like words (other);
// so "back_leg" is other, "seat_back" is back, "armchair" (one word) matches nothing.
Part partFromName(const std::string& name);

// True when a name suggests a padded, upholstered surface (fabric, leather, cushion, foam ...).
bool nameSuggestsUpholstery(const std::string& name);

}  // namespace chairfit
