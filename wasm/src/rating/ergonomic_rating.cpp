// The ergonomic rating (Mao et al. 2021, Sec 5.4): see ergonomic_rating.h. Every threshold below names its
// source.
#include "chairfit/rating/ergonomic_rating.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace chairfit {
namespace {

// The paper's three item scores (Sec 5.4: "mapped to one of the three scores (20, 10, and -10)").
constexpr int kGood = 20, kFair = 10, kBad = -10;

// A length in whole centimetres; below a centimetre with one decimal, so a small miss never reads "0 cm".
std::string cm(float m) {
  char b[32];
  const float c = std::fabs(m) * 100.0f;
  std::snprintf(b, sizeof b, c < 0.95f ? "%.1f cm" : "%.0f cm", c);
  return b;
}
std::string range(float lo, float hi, const char* unit, const char* source) {
  char b[160];
  if (std::string(unit) == "m") std::snprintf(b, sizeof b, "%.2f-%.2f m (%s)", lo, hi, source);
  else std::snprintf(b, sizeof b, "%.0f-%.0f %s (%s)", lo, hi, unit, source);
  return b;
}

// The item's target range [lo, hi] in its unit, in words (with its source) and in numbers.
void setTarget(ChecklistItem* it, float lo, float hi, const char* source) {
  it->target = range(lo, hi, it->unit.c_str(), source);
  it->targetMin = lo;
  it->targetMax = hi;
}

// Score of a value against a target range and a tolerance band around it.
int bandScore(float v, float lo, float hi, float tolerance) {
  if (v >= lo && v <= hi) return kGood;
  if (v >= lo - tolerance && v <= hi + tolerance) return kFair;
  return kBad;
}

float partArea(const Avatar& a, std::initializer_list<BodyPart> parts) {
  double s = 0;
  const TriangleMesh& m = a.mesh;
  for (size_t t = 0; t < m.triangleCount(); ++t) {
    const BodyPart p = a.vertexParts[m.indices[3 * t]];
    for (BodyPart q : parts)
      if (p == q) {
        s += m.triangleArea(t);
        break;
      }
  }
  return float(s);
}

}  // namespace

float checklistDeviation(const RatingScores& scores) {
  float sum = 0;
  for (const auto& i : scores.checklist) {
    if (!i.chair || (!i.targetMin && !i.targetMax)) continue;
    const float v = *i.chair;
    float out = 0;
    if (i.targetMin && v < *i.targetMin) out = *i.targetMin - v;
    if (i.targetMax && v > *i.targetMax) out = v - *i.targetMax;
    sum += out / (i.unit == "deg" ? 5.0f : 0.02f);
  }
  return sum;
}

const char* verdictOf(float s) {
  // The paper's five-level scale (Sec 6.2).
  if (s >= 80) return "excellent";
  if (s >= 60) return "good";
  if (s >= 40) return "fair";
  if (s >= 20) return "poor";
  return "bad";
}

RatingScores rateChair(const ChairAnalysis& chair, size_t seatIndex, const Avatar& avatar, const FitResult& fit,
                       const PressureInputs* pressure) {
  RatingScores r;
  const DesignParameters& dp = chair.seats.at(seatIndex).parameters;
  const SeatMeasurement& seat = chair.seats.at(seatIndex);
  const Anthropometry& a = avatar.anthropometry;
  auto add = [&](ChecklistItem item) { r.checklist.push_back(std::move(item)); };

  // 1 Seat height vs popliteal height: (PH + shoe) cos 30 <= SH <= (PH + shoe) cos 5, shoe 2.5 cm
  // (Parcells et al. 1999; Gouvali & Boudolos 2006). Tolerance 2 cm: a cushion compresses ~2 cm.
  {
    const float ph = a.poplitealHeight_m + 0.025f;
    const float lo = ph * std::cos(30.0f * 3.14159265f / 180), hi = ph * std::cos(5.0f * 3.14159265f / 180);
    ChecklistItem it;
    it.id = "seatHeight";
    it.body = a.poplitealHeight_m;
    it.chair = dp.seatHeight_m;
    it.unit = "m";
    setTarget(&it, lo, hi, "Parcells et al. 1999: (popliteal height + 2.5 cm shoe) x cos 30..cos 5");
    it.score = bandScore(dp.seatHeight_m, lo, hi, 0.02f);
    if (dp.seatHeight_m > hi)
      it.message = "The seat is " + cm(dp.seatHeight_m - hi) + " higher than your knees allow: your feet will not rest flat on the floor.";
    else if (dp.seatHeight_m < lo)
      it.message = "The seat is " + cm(lo - dp.seatHeight_m) + " too low for your legs: your knees will rise above your hips.";
    else
      it.message = "The seat height suits your legs: feet flat, thighs level.";
    add(it);
  }
  // 2 Seat depth vs buttock-popliteal length: 0.80 BPL <= SD <= 0.95 BPL (Parcells et al. 1999).
  {
    const float lo = 0.80f * a.buttockPoplitealLength_m, hi = 0.95f * a.buttockPoplitealLength_m;
    ChecklistItem it;
    it.id = "seatDepth";
    it.body = a.buttockPoplitealLength_m;
    it.chair = dp.seatDepth_m;
    it.unit = "m";
    setTarget(&it, lo, hi, "Parcells et al. 1999: 0.80-0.95 x buttock-popliteal length");
    it.score = bandScore(dp.seatDepth_m, lo, hi, 0.03f);
    if (dp.seatDepth_m > hi)
      it.message = "The seat is " + cm(dp.seatDepth_m - hi) + " too deep for your thighs: the front edge will press behind your knees, or you cannot lean back.";
    else if (dp.seatDepth_m < lo)
      it.message = "The seat is " + cm(lo - dp.seatDepth_m) + " too shallow: your thighs will lack support.";
    else
      it.message = "The seat depth suits your thighs.";
    add(it);
  }
  // 3 Seat width vs hip breadth: SW >= 1.10 HB (Parcells et al. 1999; the upper 1.30 HB of school
  // furniture does not apply to a chair of one's own, where more room is no fault).
  {
    const float lo = 1.10f * a.hipBreadthSitting_m;
    ChecklistItem it;
    it.id = "seatWidth";
    it.body = a.hipBreadthSitting_m;
    it.chair = dp.seatWidth_m;
    it.unit = "m";
    it.target = range(lo, std::max(lo, dp.seatWidth_m), "m", "Parcells et al. 1999: at least 1.10 x hip breadth");
    it.targetMin = lo;
    it.score = dp.seatWidth_m >= lo ? kGood : dp.seatWidth_m >= a.hipBreadthSitting_m ? kFair : kBad;
    if (it.score == kGood) it.message = "The seat is wide enough for your hips.";
    else if (it.score == kFair) it.message = "The seat is just wide enough: " + cm(lo - dp.seatWidth_m) + " more would leave room to move.";
    else it.message = "The seat is " + cm(a.hipBreadthSitting_m - dp.seatWidth_m) + " narrower than your hips.";
    add(it);
  }
  // 4 Backrest height vs sitting shoulder height: 0.6 SSH <= BH <= 0.8 SSH (Parcells et al. 1999). SSH
  // from the fitted body: its shoulder joints above the seat reference point, plus 3 cm to the acromion.
  {
    const float srpY = seat.referencePoint.y;
    const float ssh = 0.5f * (fit.joints[jointIndex(Joint::LShoulder)].y + fit.joints[jointIndex(Joint::RShoulder)].y) + 0.03f - srpY;
    const float lo = 0.6f * ssh, hi = 0.8f * ssh;
    ChecklistItem it;
    it.id = "backrestHeight";
    it.body = ssh;
    it.unit = "m";
    it.target = range(lo, hi, "m", "Parcells et al. 1999: 0.6-0.8 x sitting shoulder height");
    it.targetMin = lo;
    if (!dp.backrestTop_m) {
      it.score = kBad;
      it.message = "There is no backrest to lean on.";
    } else {
      it.chair = *dp.backrestTop_m;
      it.score = *dp.backrestTop_m >= lo ? kGood : *dp.backrestTop_m >= lo - 0.05f ? kFair : kBad;  // higher is no fault
      if (it.score == kGood) it.message = "The backrest reaches high enough to support your upper back.";
      else it.message = "The backrest ends " + cm(lo - *dp.backrestTop_m) + " below your shoulder blades.";
    }
    add(it);
  }
  // 5 Lumbar support: BIFMA G1-2013 puts it 15-25 cm above the seat; for this body, within 3 cm of its own
  // lumbar apex (anthropometry.h lumbarHeight) is good, 6 cm fair.
  {
    ChecklistItem it;
    it.id = "lumbarSupport";
    it.body = a.lumbarHeight_m;
    it.unit = "m";
    setTarget(&it, a.lumbarHeight_m - 0.03f, a.lumbarHeight_m + 0.03f, "your lumbar curve; BIFMA G1-2013: 15-25 cm above the seat");
    if (!dp.backrestTop_m) {
      it.score = kBad;
      it.message = "Without a backrest nothing supports your lower back.";
    } else if (!dp.lumbarHeight_m) {
      it.score = kFair;
      it.message = "The backrest is flat: it has no lumbar support for the curve of your lower back.";
    } else {
      it.chair = *dp.lumbarHeight_m;
      const float d = *dp.lumbarHeight_m - a.lumbarHeight_m;
      it.score = std::fabs(d) <= 0.03f ? kGood : std::fabs(d) <= 0.06f ? kFair : kBad;
      it.message = it.score == kGood ? "The lumbar support meets the curve of your lower back."
                                     : std::string("The lumbar support sits ") + cm(d) + (d > 0 ? " above" : " below") + " the curve of your lower back.";
    }
    add(it);
  }
  // 6 Armrest height vs sitting elbow height: armrest = elbow rest height + 2.5 cm (wheelchair fitting
  // rule, ERGONOMICS.md); good from 1 cm below to 4 cm above the elbow, fair 3 cm beyond.
  {
    const float seh = a.sittingElbowHeight_m;
    ChecklistItem it;
    it.id = "armrestHeight";
    it.body = seh;
    it.unit = "m";
    setTarget(&it, seh - 0.01f, seh + 0.04f, "elbow rest height + 2.5 cm, wheelchair fitting rule");
    if (!dp.armrestHeight_m) {
      it.score = kFair;
      it.message = "There are no armrests: your forearms rest on your thighs.";
    } else {
      it.chair = *dp.armrestHeight_m;
      it.score = bandScore(*dp.armrestHeight_m, seh - 0.01f, seh + 0.04f, 0.03f);
      const float d = *dp.armrestHeight_m - (seh + 0.015f);
      it.message = it.score == kGood ? "The armrests are at your elbow height."
                   : d > 0 ? "The armrests are " + cm(d) + " above your elbows: your shoulders will be pushed up."
                           : "The armrests are " + cm(d) + " below your elbows: you will lean to reach them.";
    }
    add(it);
  }
  // 7 Seat-pan angle: 0-7 degrees front-up is good (ANSI/HFES 100-2007 asks for a pan adjustable over >= 4
  // degrees including a 3-degree recline), forward tilts up to 3 and backward up to 12 fair.
  {
    ChecklistItem it;
    it.id = "seatAngle";
    it.chair = dp.seatAngle_deg;
    it.unit = "deg";
    setTarget(&it, 0, 7, "ANSI/HFES 100-2007: a pan reclined a few degrees");
    it.score = bandScore(dp.seatAngle_deg, 0, 7, 4);
    it.message = it.score == kGood ? "The seat tilts back slightly, which keeps you from sliding forward."
                 : dp.seatAngle_deg < 0 ? "The seat tips forward: you will tend to slide off it."
                                        : "The seat tilts back steeply: getting up will take effort.";
    add(it);
  }
  // 8 Seat-to-back angle: 100-120 degrees (SS 514; ANSI/HFES 100-2007 asks for >= 90 with a recline);
  // fair 95-100 and 120-130.
  {
    ChecklistItem it;
    it.id = "seatToBackAngle";
    it.unit = "deg";
    setTarget(&it, 100, 120, "SS 514; ANSI/HFES 100-2007");
    if (!dp.seatToBackAngle_deg) {
      it.score = kBad;
      it.message = "There is no backrest.";
    } else {
      const float v = *dp.seatToBackAngle_deg;
      it.chair = v;
      it.score = v >= 100 && v <= 120 ? kGood : v >= 95 && v <= 130 ? kFair : kBad;
      it.message = it.score == kGood ? "The backrest opens at a relaxed angle to the seat."
                   : v < 100 ? "The backrest is nearly upright: you cannot lean back much."
                             : "The backrest is reclined far: reading or working at a table will be tiring.";
    }
    add(it);
  }
  // 9 Feet on the floor (the fit): flat on the floor or a footrest is good; hanging within 3 cm fair
  // (a shoe sole and a compressed cushion close that), higher bad (Pheasant: popliteal height is the
  // maximum seat height).
  {
    float lowest = 1e30f;
    for (size_t i = 0; i < fit.posedMesh.positions.size() && i < avatar.vertexParts.size(); ++i)
      if (avatar.vertexParts[i] == BodyPart::Feet) lowest = std::min(lowest, fit.posedMesh.positions[i].y - chair.floorY);
    ChecklistItem it;
    it.id = "feetOnFloor";
    it.unit = "m";
    it.body = lowest < 1e29f ? lowest : 0.0f;
    it.target = "feet flat on the floor or a footrest (Pheasant, Bodyspace)";
    it.score = fit.feetOnFloor ? kGood : lowest < 0.03f ? kFair : kBad;
    it.message = fit.feetOnFloor ? (fit.feetOnFootrest ? "Your feet rest on the footrest." : "Your feet rest flat on the floor.")
                                 : "Your feet hang " + cm(lowest) + " above the floor.";
    add(it);
  }
  // 10 Back support (the fit): the back touches the backrest over at least 80 cm2, the published office
  // chair mean of 81 +- 45 cm2 (PMC7334977), is good; less contact fair; none bad.
  {
    ChecklistItem it;
    it.id = "backSupport";
    it.unit = "m2";
    it.body = fit.contacts.backBackrest;
    it.target = "back on the backrest over >= 80 cm2 (office chairs: 81 +- 45 cm2, PMC7334977)";
    if (!fit.backOnBackrest || fit.contacts.backBackrest <= 0) {
      it.score = kBad;
      it.message = dp.backrestTop_m ? "You cannot lean on the backrest from where you sit: the seat is too deep for you."
                                    : "Nothing supports your back.";
    } else {
      it.score = fit.contacts.backBackrest >= 0.008f ? kGood : kFair;
      it.message = it.score == kGood ? "Your back rests on the backrest." : "Your back touches the backrest only lightly.";
    }
    add(it);
  }

  // E_position: the paper's sum, normalised from [-10 m, 20 m] to [0, 100].
  float sum = 0;
  for (const auto& i : r.checklist) sum += float(i.score);
  const float m = float(r.checklist.size());
  r.paperPosition = sum;
  r.position = 100.0f * (sum + 10 * m) / (30 * m);

  // E_support (paper): 100 n L_v^2 / (S_back + S_buttock + S_thigh); normalised against a well-fitting
  // office chair: seat 394 + 99 and back 81 + 45 cm2 (mean + 1 SD, PMC7334977) = 619 cm2 scores 100.
  r.bodySupportArea_m2 = partArea(avatar, {BodyPart::Back, BodyPart::Buttocks, BodyPart::Thighs});
  float contact_m2 = fit.contacts.buttocksSeat + fit.contacts.thighsSeat + fit.contacts.backBackrest;
  if (pressure && pressure->voxel_m > 0) contact_m2 = float(pressure->contactVoxels) * pressure->voxel_m * pressure->voxel_m;
  r.paperSupport = r.bodySupportArea_m2 > 0 ? 100.0f * contact_m2 / r.bodySupportArea_m2 : 0.0f;
  r.support = std::clamp(100.0f * contact_m2 / 0.0619f, 0.0f, 100.0f);

  // E_pressure (paper): 100 (P_c + dP), P_c = sum v_i / max g_i, dP = sum g_i, kept raw. Normalised from
  // the seat's peak pressure: typical rear-seat peaks are 36-41 kPa (BMC Biomed Eng 2018,
  // s12938-018-0621-2); ours: 15 kPa or less scores 100, 60 kPa or more 0, linear between.
  if (pressure) {
    double sv = 0, sg = 0, gmax = 0;
    for (float v : pressure->contactDisplacement_m) sv += v;
    for (float g : pressure->contactGradient) {
      sg += g;
      gmax = std::max<double>(gmax, g);
    }
    r.paperPc = gmax > 0 ? float(sv / gmax) : 0.0f;
    r.paperDeltaP = float(sg);
    r.paperPressure = 100.0f * (r.paperPc + r.paperDeltaP);
    r.pressure = pressure->seatPeak_kPa > 0 ? std::clamp(100.0f * (60.0f - pressure->seatPeak_kPa) / 45.0f, 0.0f, 100.0f) : 0.0f;
  }

  // Eq. (7) with the paper's weights.
  r.total = 0.5f * r.position + 0.25f * r.pressure + 0.25f * r.support;
  r.verdict = verdictOf(r.total);
  return r;
}

nlohmann::json scoresJson(const RatingScores& s) {
  auto r1 = [](float v) { return std::round(v * 10) / 10; };
  nlohmann::json list = nlohmann::json::array();
  for (const auto& i : s.checklist) {
    auto val = [](const std::optional<float>& v) { return v ? nlohmann::json(std::round(*v * 1e4) / 1e4) : nlohmann::json(nullptr); };
    list.push_back({{"id", i.id}, {"score", i.score}, {"body", val(i.body)}, {"chair", val(i.chair)}, {"unit", i.unit},
                    {"target", i.target}, {"message", i.message}});
  }
  return {{"position", r1(s.position)},
          {"pressure", r1(s.pressure)},
          {"support", r1(s.support)},
          {"total", r1(s.total)},
          {"verdict", s.verdict},
          {"paper", {{"position", s.paperPosition}, {"pressure", s.paperPressure}, {"support", s.paperSupport},
                     {"Pc", s.paperPc}, {"deltaP", s.paperDeltaP}, {"bodySupportArea_m2", s.bodySupportArea_m2},
                     {"weights", {0.5, 0.25, 0.25}}}},
          {"checklist", list}};
}

ChairDesign designFittingBody(const Avatar& avatar, ChairKind kind) {
  const Anthropometry& a = avatar.anthropometry;
  ChairDesign d = defaultDesign(kind);
  const float ph = a.poplitealHeight_m + 0.025f;
  d.seatHeight_m = 0.5f * (ph * std::cos(30.0f * 3.14159265f / 180) + ph * std::cos(5.0f * 3.14159265f / 180));
  d.seatDepth_m = 0.875f * a.buttockPoplitealLength_m;
  d.seatWidth_m = std::max(d.seatWidth_m, 1.25f * a.hipBreadthSitting_m);
  d.seatAngle_deg = 3.5f;
  d.seatToBackAngle_deg = 105.0f;
  // Sitting shoulder height from the rest skeleton: shoulder joints above the hip joints, plus the
  // hips' height above a seat (~9 cm) and 3 cm to the acromion; the backrest at 0.7 of it.
  const float shoulder = 0.5f * (avatar.joints[jointIndex(Joint::LShoulder)].y + avatar.joints[jointIndex(Joint::RShoulder)].y);
  const float hips = 0.5f * (avatar.joints[jointIndex(Joint::LHip)].y + avatar.joints[jointIndex(Joint::RHip)].y);
  d.backrestTop_m = 0.7f * (shoulder - hips + 0.09f + 0.03f);
  d.lumbarHeight_m = a.lumbarHeight_m;
  d.armrestHeight_m = a.sittingElbowHeight_m + 0.015f;
  return d;
}

double kendallTau(const std::vector<double>& a, const std::vector<double>& b) {
  const size_t n = std::min(a.size(), b.size());
  if (n < 2) return 0;
  // tau-b = (C - D) / sqrt((C + D + Ta) (C + D + Tb)), Ta / Tb the pairs tied only in a / only in b.
  double c = 0, d = 0, ta = 0, tb = 0;
  for (size_t i = 0; i < n; ++i)
    for (size_t j = i + 1; j < n; ++j) {
      const double x = a[i] - a[j], y = b[i] - b[j];
      if (x == 0 && y == 0) continue;
      if (x == 0) ta += 1;
      else if (y == 0) tb += 1;
      else if ((x > 0) == (y > 0)) c += 1;
      else d += 1;
    }
  const double den = std::sqrt((c + d + ta) * (c + d + tb));
  return den > 0 ? (c - d) / den : 0.0;
}

}  // namespace chairfit
