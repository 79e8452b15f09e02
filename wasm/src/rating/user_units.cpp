// The user's units in sentences: see user_units.h.
#include "chairfit/rating/user_units.h"

#include <cmath>
#include <cstdio>

namespace chairfit {
namespace {

constexpr float kMetresPerInch = 0.0254f;        // exact, by definition (1959 international yard)
constexpr float kKilogramsPerPound = 0.45359237f;  // exact, by definition

std::string printed(const char* format, double v) {
  char b[48];
  std::snprintf(b, sizeof b, format, v);
  return b;
}

// Inches for a sentence: one decimal below 10 in, whole inches to 3 ft, then feet and inches.
std::string inchesText(float inches) {
  if (inches < 0.05f) return "under 0.1 in";
  if (inches < 9.95f) return printed("%.1f in", inches);
  const long whole = std::lround(inches);
  if (whole < 36) return printed("%.0f in", double(whole));
  return std::to_string(whole / 12) + " ft " + std::to_string(whole % 12) + " in";
}

}  // namespace

const char* unitSystemName(UnitSystem u) { return u == UnitSystem::Imperial ? "imperial" : "metric"; }

bool parseUnitSystem(const std::string& name, UnitSystem* out) {
  if (name == "metric") *out = UnitSystem::Metric;
  else if (name == "imperial") *out = UnitSystem::Imperial;
  else return false;
  return true;
}

std::string lengthText(float m, UnitSystem u) {
  const float a = std::fabs(m);
  if (u == UnitSystem::Imperial) return inchesText(a / kMetresPerInch);
  const float cm = a * 100.0f;
  if (cm < 0.05f) return "under 1 mm";
  return printed(cm < 0.95f ? "%.1f cm" : "%.0f cm", cm);
}

std::string lengthRangeText(float lo, float hi, UnitSystem u) {
  if (u == UnitSystem::Imperial) return printed("%.1f", lo / kMetresPerInch) + printed("-%.1f in", hi / kMetresPerInch);
  return printed("%.0f", lo * 100.0f) + printed("-%.0f cm", hi * 100.0f);
}

std::string angleText(float deg) {
  const float a = std::fabs(deg);
  if (a < 0.05f) return "under 0.1°";
  return printed(a < 0.95f ? "%.1f°" : "%.0f°", a);
}

std::string areaText(float m2, UnitSystem u) {
  if (u == UnitSystem::Imperial) return printed("%.1f in²", m2 / (kMetresPerInch * kMetresPerInch));
  return printed("%.0f cm²", m2 * 1e4f);
}

std::string massText(float kg, UnitSystem u) {
  if (u == UnitSystem::Imperial) return printed("%.0f lb", kg / kKilogramsPerPound);
  return printed("%.0f kg", kg);
}

}  // namespace chairfit
