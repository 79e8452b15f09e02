// The user's units in the sentences chairfit says: metric (centimetres, kilograms) or imperial (inches,
// feet and inches, pounds). Every API and JSON number stays in metres, kilograms and kilopascals; only
// the words change. Pressure is said in kPa in both systems.
#pragma once
#include <string>

namespace chairfit {

enum class UnitSystem { Metric, Imperial };

const char* unitSystemName(UnitSystem u);                       // "metric", "imperial"
bool parseUnitSystem(const std::string& name, UnitSystem* out);  // false for anything else

// A length for a sentence, e.g. a miss or a height: metric "8 cm" (whole centimetres; below 1 cm one
// decimal, "0.3 cm", so a small miss never reads "0 cm"; "under 1 mm"); imperial "3.1 in" (one decimal below 10 in),
// "17 in", and from 3 ft "3 ft 2 in".
std::string lengthText(float m, UnitSystem u);
// A range of lengths: "33-39 cm", "13.0-15.4 in".
std::string lengthRangeText(float lo_m, float hi_m, UnitSystem u);
// An angle (either system): "12°", below 1 degree "0.4°".
std::string angleText(float deg);
// An area: "80 cm²" or "12.4 in²".
std::string areaText(float m2, UnitSystem u);
// A mass: "85 kg" or "188 lb".
std::string massText(float kg, UnitSystem u);

}  // namespace chairfit
