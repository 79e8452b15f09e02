// The checklist of E_position as a table (Mao et al. 2021, Sec 5.4, Table A1): see checklist.h. Each row
// names the sources of its range and of its tolerance. Where a tolerance is "one SD" it is the standard
// deviation of the body dimension the range is built on, in ANSUR II 2012 (women / men): a miss smaller
// than the spread between ordinary people of one size is a small miss, said softly and scored fair.
#include "chairfit/rating/checklist.h"

#include <cmath>
#include <cstdio>

namespace chairfit {
namespace {

constexpr float kDeg = 3.14159265f / 180.0f;

// Where a value lies against its target range and tolerance, or why it has none.
enum class Band { InRange, NearLow, Low, NearHigh, High, Absent, NoBackrest };

// What a row measures for this body, chair and pose.
struct Measure {
  bool applies = true;                 // false: the criterion does not apply to this pose
  bool present = true;                 // false: the chair lacks the part measured (Band::Absent)
  std::optional<float> body, chair;    // the body's and the chair's value
  std::optional<float> lo, hi;         // the target range; an open side has none
  float tolLow = 0, tolHigh = 0;       // the fair band below lo and above hi
  std::optional<float> reference;      // the body's own value a sentence measures from ({r})
};

// A row's sentences. Placeholders: {d} the miss beyond the range, {r} the distance from the reference,
// {v} the chair's value, {b} the body's value, each in the user's units.
struct Sentences {
  const char *inRange, *nearLow, *low, *nearHigh, *high, *absent, *noBackrest;
};

struct Row {
  const char* id;
  const char* unit;               // "m", "deg", "m2"
  const char* cite;               // the range's source, short, shown with the target
  const char* rangeSource;        // the range with its source, in full
  const char* toleranceSource;
  bool needsBackrest;             // without a backrest: Band::NoBackrest, scored -10
  int absentScore;                // when the chair lacks the part measured
  Measure (*measure)(const ChecklistInputs&);
  Sentences says;
  const char* targetWords;        // the target in words instead of the range, or null
  Band (*judge)(const ChecklistInputs&, const Measure&);  // the band from the pose, or null: from the range
  std::string (*refine)(const ChecklistInputs&, Band, std::string);  // wording from the pose, or null
};

// --- Measures -------------------------------------------------------------------------------------------

Measure seatHeight(const ChecklistInputs& in) {
  Measure m;
  m.applies = !in.seated->legsAlongSeat;
  const float ph = in.body->poplitealHeight_m + kShoeAllowance_m;
  m.body = in.body->poplitealHeight_m;
  m.chair = in.chair->seatHeight_m;
  m.lo = ph * std::cos(30 * kDeg);
  m.hi = ph * std::cos(5 * kDeg);
  m.tolLow = m.tolHigh = 0.025f;
  return m;
}

Measure seatDepth(const ChecklistInputs& in) {
  Measure m;
  m.applies = !in.seated->legsAlongSeat;
  m.body = in.body->buttockPoplitealLength_m;
  m.chair = in.chair->seatDepth_m;
  m.lo = 0.80f * *m.body;
  m.hi = 0.95f * *m.body;
  m.tolLow = m.tolHigh = 0.03f;
  return m;
}

Measure seatWidth(const ChecklistInputs& in) {
  Measure m;
  m.body = m.reference = in.body->hipBreadthSitting_m;
  m.chair = in.chair->seatWidth_m;
  m.lo = 1.10f * *m.body;
  m.tolLow = 0.10f * *m.body;  // fair down to the hip breadth itself
  return m;
}

Measure backrestHeight(const ChecklistInputs& in) {
  Measure m;
  m.body = in.sittingShoulderHeight_m;
  m.chair = in.chair->backrestTop_m;
  m.lo = 0.6f * in.sittingShoulderHeight_m;
  m.tolLow = 0.035f;
  return m;
}

Measure lumbarSupport(const ChecklistInputs& in) {
  Measure m;
  m.body = m.reference = in.body->lumbarHeight_m;
  m.present = in.chair->lumbarHeight_m.has_value();
  m.chair = in.chair->lumbarHeight_m;
  m.lo = *m.body - 0.03f;
  m.hi = *m.body + 0.03f;
  m.tolLow = m.tolHigh = 0.03f;
  return m;
}

Measure armrestHeight(const ChecklistInputs& in) {
  Measure m;
  const float seh = in.body->sittingElbowHeight_m;
  m.body = m.reference = seh;
  m.present = in.chair->armrestHeight_m.has_value();
  m.chair = in.chair->armrestHeight_m;
  m.lo = seh - 0.01f;
  m.hi = seh + 0.04f;
  m.tolLow = m.tolHigh = 0.03f;
  return m;
}

Measure seatAngle(const ChecklistInputs& in) {
  Measure m;
  m.chair = in.chair->seatAngle_deg;
  m.lo = 0.0f;
  m.hi = 7.0f;
  m.tolLow = m.tolHigh = 4.0f;
  return m;
}

Measure seatToBackAngle(const ChecklistInputs& in) {
  Measure m;
  m.chair = in.chair->seatToBackAngle_deg;
  m.lo = 100.0f;
  m.hi = 120.0f;
  m.tolLow = 5.0f;
  m.tolHigh = 10.0f;
  return m;
}

Measure feetOnFloor(const ChecklistInputs& in) {
  Measure m;
  m.body = in.seated->feetAboveFloor_m;
  m.hi = 0.0f;
  m.tolHigh = kShoeAllowance_m;
  return m;
}

Measure backSupport(const ChecklistInputs& in) {
  Measure m;
  m.body = in.seated->backContact_m2;
  m.lo = 0.008f;
  return m;
}

// --- Bands and wording from the pose ----------------------------------------------------------------------

Band feetBand(const ChecklistInputs& in, const Measure&) {
  if (in.seated->feet != FeetSupport::Hanging) return Band::InRange;
  return in.seated->feetReachInShoes ? Band::NearHigh : Band::High;
}

std::string feetWords(const ChecklistInputs& in, Band band, std::string sentence) {
  if (band != Band::InRange) return sentence;
  switch (in.seated->feet) {
    case FeetSupport::Footrest: return "Your feet rest on the footrest.";
    case FeetSupport::Seat: return "Your legs lie along the seat.";
    default: return "Your feet rest on the floor.";
  }
}

Band backBand(const ChecklistInputs& in, const Measure& m) {
  if (!in.seated->backOnBackrest) return Band::Low;
  return in.seated->backContact_m2 >= *m.lo ? Band::InRange : Band::NearLow;
}

// A back that does not reach the backrest: the reason only when the seat-depth item says it is too deep.
std::string backWords(const ChecklistInputs& in, Band band, std::string sentence) {
  const bool tooDeep = !in.seated->legsAlongSeat && in.chair->seatDepth_m > 0.95f * in.body->buttockPoplitealLength_m;
  if (band == Band::Low && tooDeep) return sentence.substr(0, sentence.size() - 1) + ": the seat is deeper than your thighs.";
  return sentence;
}

std::string armWords(const ChecklistInputs& in, Band band, std::string sentence) {
  if (band == Band::Absent && in.seated->handsOnThighs) return "The chair has no armrests: your hands rest on your thighs.";
  return sentence;
}

// --- The table --------------------------------------------------------------------------------------------

const Row kRows[] = {
    {"seatHeight", "m", "Parcells et al. 1999", "Parcells et al. 1999: (popliteal height + 2.5 cm shoe) x cos 30 to x cos 5",
     "fair within 2.5 cm: one SD of popliteal height, 24 / 25 mm (ANSUR II)", false, kItemBad, seatHeight,
     {"The seat height suits your legs.",
      "The seat is {d} lower than the range for your legs, a small miss: your knees sit a little high.",
      "The seat is {d} too low for your legs: your knees rise above your hips.",
      "The seat is {d} higher than the range for your legs, a small miss: its front edge may press lightly under your thighs.",
      "The seat is {d} higher than your legs allow: its front edge presses under your thighs.", "", ""},
     nullptr, nullptr, nullptr},
    {"seatDepth", "m", "Parcells et al. 1999", "Parcells et al. 1999: 0.80-0.95 x buttock-popliteal length",
     "fair within 3 cm: one SD of buttock-popliteal length, 29 / 27 mm (ANSUR II)", false, kItemBad, seatDepth,
     {"The seat depth suits your thighs.", "The seat is {d} shallower than your thighs suit, a small miss.",
      "The seat is {d} too shallow for your thighs: their front lacks support.",
      "The seat is {d} deeper than your thighs suit, a small miss.",
      "The seat is {d} too deep for your thighs: sitting back, its front edge presses behind your knees.", "", ""},
     nullptr, nullptr, nullptr},
    {"seatWidth", "m", "Parcells et al. 1999", "Parcells et al. 1999: at least 1.10 x hip breadth",
     "fair down to the hip breadth itself, without Pheasant's (Bodyspace) clothing allowance", false, kItemBad, seatWidth,
     {"The seat is wide enough for your hips.", "The seat is just wide enough: {d} more would leave room to move.",
      "The seat is {r} narrower than your hips.", "", "", "", ""},
     nullptr, nullptr, nullptr},
    {"backrestHeight", "m", "Parcells et al. 1999", "Parcells et al. 1999: at least 0.6 x sitting shoulder height; higher is no fault",
     "fair within 3.5 cm: one SD of sitting height, 33 / 36 mm (ANSUR II)", true, kItemBad, backrestHeight,
     {"The backrest reaches high enough to support your upper back.",
      "The backrest is {d} short of the height that supports your upper back.",
      "The backrest is {d} too low to support your upper back.", "", "", "", "No backrest: your upper back has no support."},
     nullptr, nullptr, nullptr},
    {"lumbarSupport", "m", "your lumbar curve; BIFMA G1-2013", "your lumbar curve +- 3 cm; BIFMA G1-2013 puts lumbar support 15-25 cm above the seat",
     "fair within 3 cm more (ours); a flat backrest is fair", true, kItemFair, lumbarSupport,
     {"The lumbar support meets the curve of your lower back.", "The lumbar support sits {r} below the curve of your lower back.",
      "The lumbar support sits {r} below the curve of your lower back.", "The lumbar support sits {r} above the curve of your lower back.",
      "The lumbar support sits {r} above the curve of your lower back.",
      "The backrest is flat: it has no lumbar bulge for the curve of your lower back.", "No backrest: your lower back has no support."},
     nullptr, nullptr, nullptr},
    {"armrestHeight", "m", "your elbow rest height; wheelchair fitting rule", "elbow rest height -1 to +4 cm, around the wheelchair fitting rule's +2.5 cm",
     "fair within 3 cm: one SD of elbow rest height, 26 / 29 mm (ANSUR II); no armrests is fair", false, kItemFair, armrestHeight,
     {"The armrests are at the height of your elbows.", "The armrests are {r} below your elbows: you lean to reach them.",
      "The armrests are {r} below your elbows: you lean to reach them.", "The armrests are {r} above your elbows: they push your shoulders up.",
      "The armrests are {r} above your elbows: they push your shoulders up.", "The chair has no armrests.", ""},
     nullptr, nullptr, armWords},
    {"seatAngle", "deg", "ANSI/HFES 100-2007", "ANSI/HFES 100-2007: a pan level or reclined a few degrees",
     "fair within 4 degrees: ANSI/HFES 100-2007's smallest adjustment range of the pan", false, kItemBad, seatAngle,
     {"The seat is level or tilts back slightly ({v}): you do not slide forward.",
      "The seat tips {d} forward: you tend to slide off it.", "The seat tips {d} forward: you tend to slide off it.",
      "The seat tilts back {v}, a little steep: getting up takes some effort.",
      "The seat tilts back {v}, steeply: getting up takes effort.", "", ""},
     nullptr, nullptr, nullptr},
    {"seatToBackAngle", "deg", "SS 514", "SS 514: 100-120 degrees; ANSI/HFES 100-2007: at least 90 with a recline",
     "fair from 95 to 130 degrees (ours: between ANSI/HFES's 90-degree minimum and a lounging recline)", true, kItemBad,
     seatToBackAngle,
     {"The backrest opens at a relaxed angle to the seat ({v}).", "The backrest is nearly upright ({v}): you cannot lean back much.",
      "The backrest is nearly upright ({v}): you cannot lean back much.",
      "The backrest is reclined far ({v}): reading or working at a table is tiring.",
      "The backrest is reclined far ({v}): reading or working at a table is tiring.", "", "No backrest: you cannot lean back."},
     nullptr, nullptr, nullptr},
    {"feetOnFloor", "m", "Pheasant, Bodyspace", "Pheasant, Bodyspace: the popliteal height is the highest seat the feet reach from",
     "fair when bare feet hang within 2.5 cm: a shoe's sole and heel (Parcells et al. 1999)", false, kItemBad, feetOnFloor,
     {"", "", "", "Your bare feet hang {b} above the floor: in shoes they would just reach it.", "Your feet hang {b} above the floor.", "", ""},
     "feet on the floor, a footrest or a rung, or the legs along the seat", feetBand, feetWords},
    {"backSupport", "m2", "office chairs, PMC7334977", "office chairs' mean backrest contact, 81 +- 45 cm2 (PMC7334977)",
     "fair when the back touches the backrest over less", true, kItemBad, backSupport,
     {"Your back rests on the backrest.", "Your back touches the backrest only lightly ({b}).",
      "Your back does not reach the backrest from where you sit.", "", "", "",
      "You sit with nothing behind you: your trunk holds itself upright."},
     nullptr, backBand, backWords},
};

// --- Evaluating a row ---------------------------------------------------------------------------------------

std::string valueText(float v, const char* unit, UnitSystem u) {
  if (std::string(unit) == "m") return lengthText(v, u);
  if (std::string(unit) == "m2") return areaText(v, u);
  return angleText(v);
}

std::string rangeText(const Measure& m, const char* unit, UnitSystem u) {
  const bool length = std::string(unit) == "m";
  if (m.lo && m.hi && length) return lengthRangeText(*m.lo, *m.hi, u);
  if (m.lo && m.hi) {
    char b[40];
    std::snprintf(b, sizeof b, "%.0f-%.0f°", *m.lo, *m.hi);
    return b;
  }
  if (m.lo) return "at least " + valueText(*m.lo, unit, u);
  return m.hi ? "at most " + valueText(*m.hi, unit, u) : "";
}

// The finest step a sentence says a value in: 1 mm, 0.1 degree, 1 cm2. A miss smaller than half of it
// would read "0.0" and is no miss: a level seat measured at -0.02 degrees is level.
float resolution(const char* unit) {
  if (std::string(unit) == "deg") return 0.1f;
  return std::string(unit) == "m2" ? 1e-4f : 0.001f;
}

Band rangeBand(const Measure& m, const char* unit) {
  const float v = *m.chair, half = 0.5f * resolution(unit);
  if (m.lo && v < *m.lo - half) return v >= *m.lo - m.tolLow ? Band::NearLow : Band::Low;
  if (m.hi && v > *m.hi + half) return v <= *m.hi + m.tolHigh ? Band::NearHigh : Band::High;
  return Band::InRange;
}

Band bandOf(const Row& row, const ChecklistInputs& in, const Measure& m) {
  if (row.needsBackrest && !in.chair->backrestTop_m) return Band::NoBackrest;
  if (!m.present) return Band::Absent;
  if (row.judge) return row.judge(in, m);
  return m.chair ? rangeBand(m, row.unit) : Band::Absent;
}

int scoreOf(const Row& row, Band b) {
  switch (b) {
    case Band::InRange: return kItemGood;
    case Band::NearLow: case Band::NearHigh: return kItemFair;
    case Band::Absent: return row.absentScore;
    default: return kItemBad;
  }
}

const char* templateOf(const Sentences& s, Band b) {
  switch (b) {
    case Band::InRange: return s.inRange;
    case Band::NearLow: return s.nearLow;
    case Band::Low: return s.low;
    case Band::NearHigh: return s.nearHigh;
    case Band::High: return s.high;
    case Band::Absent: return s.absent;
    case Band::NoBackrest: break;
  }
  return s.noBackrest;
}

void replaceAll(std::string* s, const std::string& key, const std::string& value) {
  for (size_t at = s->find(key); at != std::string::npos; at = s->find(key, at + value.size())) s->replace(at, key.size(), value);
}

std::string sentenceOf(const Row& row, const ChecklistInputs& in, const Measure& m, Band b) {
  std::string s = templateOf(row.says, b);
  auto text = [&](float v) { return valueText(v, row.unit, in.units); };
  if (m.chair && m.lo && *m.chair < *m.lo) replaceAll(&s, "{d}", text(*m.lo - *m.chair));
  if (m.chair && m.hi && *m.chair > *m.hi) replaceAll(&s, "{d}", text(*m.chair - *m.hi));
  if (m.chair && m.reference) replaceAll(&s, "{r}", text(*m.chair - *m.reference));
  if (m.chair) replaceAll(&s, "{v}", text(*m.chair));
  if (m.body) replaceAll(&s, "{b}", text(*m.body));
  return row.refine ? row.refine(in, b, s) : s;
}

ChecklistItem itemOf(const Row& row, const ChecklistInputs& in, const Measure& m) {
  ChecklistItem it;
  it.id = row.id;
  it.unit = row.unit;
  it.body = m.body;
  it.chair = m.chair;
  it.targetMin = m.lo;
  it.targetMax = m.hi;
  it.toleranceBelow = m.lo ? m.tolLow : 0.0f;
  it.toleranceAbove = m.hi ? m.tolHigh : 0.0f;
  it.source = std::string(row.rangeSource) + "; " + row.toleranceSource;
  it.target = (row.targetWords ? std::string(row.targetWords) : rangeText(m, row.unit, in.units)) + " (" + row.cite + ")";
  const Band b = bandOf(row, in, m);
  it.score = scoreOf(row, b);
  it.message = sentenceOf(row, in, m, b);
  return it;
}

}  // namespace

std::vector<ChecklistItem> evaluateChecklist(const ChecklistInputs& in) {
  std::vector<ChecklistItem> items;
  for (const Row& row : kRows) {
    const Measure m = row.measure(in);
    if (m.applies) items.push_back(itemOf(row, in, m));
  }
  return items;
}

std::vector<std::string> checklistIds() {
  std::vector<std::string> ids;
  for (const Row& row : kRows) ids.push_back(row.id);
  return ids;
}

}  // namespace chairfit
