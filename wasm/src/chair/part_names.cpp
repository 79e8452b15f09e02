// Name-based part labelling: the third label source (after extras and OMI_seat).
#include "chairfit/chair/part_names.h"

#include <algorithm>
#include <cctype>
#include <set>

namespace chairfit {

std::vector<std::string> nameTokens(const std::string& name) {
  std::vector<std::string> tokens;
  std::string cur;
  auto flush = [&] {
    if (!cur.empty()) tokens.push_back(cur);
    cur.clear();
  };
  for (size_t i = 0; i < name.size(); ++i) {
    const unsigned char ch = static_cast<unsigned char>(name[i]);
    if (!std::isalpha(ch)) { flush(); continue; }
    const bool upper = std::isupper(ch);
    // camelCase boundary: lower->Upper, or the last Upper of an ALLCAPS run followed by lower.
    if (upper && !cur.empty()) {
      const unsigned char prev = static_cast<unsigned char>(name[i - 1]);
      const bool nextLower = i + 1 < name.size() && std::islower(static_cast<unsigned char>(name[i + 1]));
      if (std::islower(prev) || (std::isupper(prev) && nextLower)) flush();
    }
    cur.push_back(static_cast<char>(std::tolower(ch)));
  }
  flush();
  return tokens;
}

namespace {

bool hasAny(const std::vector<std::string>& tokens, const std::set<std::string>& words) {  // words: static sets below
  return std::any_of(tokens.begin(), tokens.end(), [&](const std::string& t) { return words.count(t) > 0; });
}
bool hasPair(const std::vector<std::string>& t, const char* a, const char* b) {
  for (size_t i = 0; i + 1 < t.size(); ++i)
    if (t[i] == a && t[i + 1] == b) return true;
  return false;
}

}  // namespace

Part partFromName(const std::string& name) {
  const auto t = nameTokens(name);
  if (t.empty()) return Part::Unknown;
  if (hasAny(t, {"headrest", "headrests", "neckrest", "headcushion"}) || hasPair(t, "head", "rest") || hasPair(t, "neck", "rest"))
    return Part::Headrest;
  if (hasAny(t, {"footrest", "footrests", "footstool", "ottoman", "legrest"}) || hasPair(t, "foot", "rest") || hasPair(t, "leg", "rest"))
    return Part::Footrest;
  if (hasAny(t, {"leg", "legs", "base", "wheel", "wheels", "caster", "casters", "castor", "castors", "foot", "feet",
                 "star", "glide", "glides", "column", "cylinder", "piston", "gaslift", "spoke", "spokes", "skid", "runner", "runners"}))
    return Part::Other;
  if (hasAny(t, {"arm", "arms", "armrest", "armrests", "armpad", "armpads", "handrest"}) || hasPair(t, "arm", "rest"))
    return Part::Arm;
  if (hasAny(t, {"back", "backrest", "backrests", "seatback", "backcushion", "lumbar", "backside"}) || hasPair(t, "back", "rest"))
    return Part::Back;
  if (hasAny(t, {"seat", "seats", "cushion", "cushions", "seatpan", "sitting", "saddle", "pan", "squab"}))
    return Part::Seat;
  if (hasAny(t, {"frame", "stand", "stretcher", "stretchers", "rail", "rails", "mechanism", "bolt", "bolts", "screw", "screws",
                 "support", "structure", "bracket", "lever", "tilt", "plate"}))
    return Part::Other;
  return Part::Unknown;
}

bool nameSuggestsUpholstery(const std::string& name) {
  return hasAny(nameTokens(name), {"fabric", "leather", "cushion", "cushions", "foam", "upholstery", "upholstered", "velvet",
                                   "textile", "cloth", "padding", "padded", "pad", "suede", "linen", "wool", "felt", "microfiber",
                                   "boucle", "tweed", "chenille", "vinyl"});
}

}  // namespace chairfit
