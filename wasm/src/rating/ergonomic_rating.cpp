// The ergonomic rating (Mao et al. 2021, Sec 5.4, eq. 7): see ergonomic_rating.h. rateChair reads the
// pose's facts, evaluates the checklist (checklist.cpp), computes the three terms and the verdict's
// limits. Every constant names its source.
#include "chairfit/rating/ergonomic_rating.h"

#include <algorithm>
#include <cmath>

namespace chairfit {
namespace {

// The paper's weights (Sec 6: "w0 = 0.5, w1 = 0.25 and w2 = 0.25 in all our experiments").
constexpr float kWeightPosition = 0.5f, kWeightPressure = 0.25f, kWeightSupport = 0.25f;

// E_pressure's scale. The typical peak under an office-chair sitter: 38.5 kPa, the middle of the rear-seat
// peaks measured in BMC Biomed Eng 2018 (s12938-018-0621-2: 36-41 kPa), scores 50. The just-noticeable
// difference at the ischial tuberosity is 2.7 kPa at 26.5 kPa (Goossens, Teeuw & Snijders 2005,
// Ergonomics 48(7)): a Weber fraction of 0.102, so the scale is logarithmic in the peak. Each JND moves the
// score 5 points (ours: ten JNDs either side of the typical seat span the scale, 100 at 14.6 kPa and
// below, 0 at 102 kPa and above).
constexpr float kTypicalSeatPeak_kPa = 38.5f;
constexpr float kPressureWeberFraction = 2.7f / 26.5f;
constexpr float kPointsPerJnd = 5.0f;

// The verdict's limit: E above the middle of "fair" (50) is compressed into 50-59, 59 being the highest
// whole score of the paper's "fair" band (40-60, Sec 6.2). The order of the limited chairs is kept.
constexpr float kLimitKnee = 50.0f, kLimitTop = 59.0f;

float positionScore(const std::vector<ChecklistItem>& items, float* paperSum) {
  float sum = 0;
  for (const auto& i : items) sum += float(i.score);
  *paperSum = sum;
  const float m = float(items.size());
  return m > 0 ? 100.0f * (sum - kItemBad * m) / ((kItemGood - kItemBad) * m) : 0.0f;
}

bool isOneOf(BodyPart p, std::initializer_list<BodyPart> parts) {
  return std::find(parts.begin(), parts.end(), p) != parts.end();
}

// The point of the bone axis a support-surface point is read against: the thigh's hip-knee segment, or the
// trunk's pelvis-neck line, in the standing rest pose.
glm::vec3 axisPoint(const Avatar& a, BodyPart part, const glm::vec3& p) {
  auto closest = [&](Joint j0, Joint j1) {
    const glm::vec3 a0 = a.joints[jointIndex(j0)], a1 = a.joints[jointIndex(j1)];
    const glm::vec3 d = a1 - a0;
    const float t = glm::dot(d, d) > 0 ? std::clamp(glm::dot(p - a0, d) / glm::dot(d, d), 0.0f, 1.0f) : 0.0f;
    return a0 + t * d;
  };
  if (part != BodyPart::Thighs) return closest(Joint::Pelvis, Joint::Neck);
  const glm::vec3 l = closest(Joint::LHip, Joint::LKnee), r = closest(Joint::RHip, Joint::RKnee);
  return glm::distance(p, l) < glm::distance(p, r) ? l : r;
}

// The paper's S_back + S_buttock + S_thigh (the back, buttocks and thighs parts), and the part of the
// back, waist (the lower back), buttocks and thighs that lies behind its bone axis in the standing body
// (facing -Z: the surfaces that face a seat and a backrest once seated; the front halves of the thighs and
// of the waist face away from any chair).
void supportAreas(const Avatar& a, float* body_m2, float* reachable_m2) {
  double body = 0, reach = 0;
  const TriangleMesh& m = a.mesh;
  for (size_t t = 0; t < m.triangleCount(); ++t) {
    const BodyPart part = a.vertexParts[m.indices[3 * t]];
    if (!isOneOf(part, {BodyPart::Back, BodyPart::Waist, BodyPart::Buttocks, BodyPart::Thighs})) continue;
    const float area = m.triangleArea(t);
    if (part != BodyPart::Waist) body += area;
    const glm::vec3 c = (m.positions[m.indices[3 * t]] + m.positions[m.indices[3 * t + 1]] + m.positions[m.indices[3 * t + 2]]) / 3.0f;
    if (c.z < axisPoint(a, part, c).z) reach += area;
  }
  *body_m2 = float(body);
  *reachable_m2 = float(reach);
}

// E_support. The paper's raw term: n L_v^2, the seat's and back's voxels in contact, over S_back +
// S_buttock + S_thigh (the fit's contact areas stand in for n L_v^2 without the deformation). The score:
// the body's back, waist, buttock and thigh surface within 10 mm of the seat and the backrest (the paper's
// receptor distance, Sec 5.3; the fit's contact areas on the deformed seat) over the reachable surfaces.
// The voxels in contact count where the body's load presses the seat, which a fixed share of the weight on
// the back spreads over much the same area whatever the backrest's height; the surface within 10 mm counts
// where the chair's shape meets the body.
void supportTerms(const Avatar& avatar, const FitResult& fit, const PressureInputs* pressure, RatingScores* r) {
  supportAreas(avatar, &r->bodySupportArea_m2, &r->reachableSupportArea_m2);
  r->supportContact_m2 = fit.contacts.buttocksSeat + fit.contacts.thighsSeat + fit.contacts.backBackrest;
  float voxels_m2 = r->supportContact_m2;
  if (pressure && pressure->voxel_m > 0) voxels_m2 = float(pressure->contactVoxels) * pressure->voxel_m * pressure->voxel_m;
  r->paperSupport = r->bodySupportArea_m2 > 0 ? 100.0f * voxels_m2 / r->bodySupportArea_m2 : 0.0f;
  if (r->reachableSupportArea_m2 > 0)
    r->support = std::clamp(100.0f * r->supportContact_m2 / r->reachableSupportArea_m2, 0.0f, 100.0f);
}

// E_pressure: the paper's raw terms, and the score from the seat's peak pressure (see the constants).
void pressureTerms(const PressureInputs& p, RatingScores* r) {
  double sv = 0, sg = 0, gmax = 0;
  for (float v : p.contactDisplacement_m) sv += v;
  for (float g : p.contactGradient) {
    sg += g;
    gmax = std::max<double>(gmax, g);
  }
  r->paperPc = gmax > 0 ? float(sv / gmax) : 0.0f;
  r->paperDeltaP = float(sg);
  r->paperPressure = 100.0f * (r->paperPc + r->paperDeltaP);
  r->pressureRated = p.seatPeak_kPa > 0;
  if (!r->pressureRated) return;
  const float jnds = std::log(p.seatPeak_kPa / kTypicalSeatPeak_kPa) / std::log(1.0f + kPressureWeberFraction);
  r->pressure = std::clamp(50.0f - kPointsPerJnd * jnds, 0.0f, 100.0f);
}

// Why the verdict may not be above "fair": the feet cannot reach the floor, or the buttocks are not on the pan.
std::vector<VerdictLimit> verdictLimits(const SeatedFacts& f) {
  std::vector<VerdictLimit> out;
  if (!f.feetReachInShoes) out.push_back({"feetDoNotReach", "At most fair, because your feet cannot rest on the floor, even in shoes."});
  if (!f.onSeatPan)
    out.push_back({"notOnSeatPan", "At most fair, because your buttocks barely touch the seat: you sit perched on it, your weight on your thighs."});
  return out;
}

float limitedTotal(float total) {
  if (total <= kLimitKnee) return total;
  return kLimitKnee + (total - kLimitKnee) * (kLimitTop - kLimitKnee) / (100.0f - kLimitKnee);
}

// Sitting shoulder height of the fitted body: its shoulder joints above the seat reference point, plus 3 cm
// from the joint centre to the acromion.
float sittingShoulderHeight(const FitResult& fit, const SeatMeasurement& seat) {
  const float shoulders = 0.5f * (fit.joints[jointIndex(Joint::LShoulder)].y + fit.joints[jointIndex(Joint::RShoulder)].y);
  return shoulders + 0.03f - seat.referencePoint.y;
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
                       const PressureInputs* pressure, const RatingOptions& options) {
  RatingScores r;
  const SeatMeasurement& seat = chair.seats.at(seatIndex);
  r.units = options.units;
  r.seated = seatedFacts(chair, seatIndex, avatar, fit);
  ChecklistInputs in;
  in.chair = &seat.parameters;
  in.body = &avatar.anthropometry;
  in.seated = &r.seated;
  in.sittingShoulderHeight_m = sittingShoulderHeight(fit, seat);
  in.units = options.units;
  r.checklist = evaluateChecklist(in);
  r.position = positionScore(r.checklist, &r.paperPosition);
  supportTerms(avatar, fit, pressure, &r);
  if (pressure) pressureTerms(*pressure, &r);
  r.totalBeforeLimits = kWeightPosition * r.position + kWeightPressure * r.pressure + kWeightSupport * r.support;
  r.limits = verdictLimits(r.seated);
  r.total = r.limits.empty() ? r.totalBeforeLimits : limitedTotal(r.totalBeforeLimits);
  r.verdict = verdictOf(r.total);
  return r;
}

nlohmann::json scoresJson(const RatingScores& s) {
  auto r1 = [](float v) { return std::round(v * 10) / 10; };
  auto val = [](const std::optional<float>& v) { return v ? nlohmann::json(std::round(*v * 1e4) / 1e4) : nlohmann::json(nullptr); };
  nlohmann::json list = nlohmann::json::array();
  for (const auto& i : s.checklist)
    list.push_back({{"id", i.id}, {"score", i.score}, {"body", val(i.body)}, {"chair", val(i.chair)}, {"unit", i.unit},
                    {"target", i.target}, {"targetMin", val(i.targetMin)}, {"targetMax", val(i.targetMax)},
                    {"toleranceBelow", std::round(i.toleranceBelow * 1e4) / 1e4}, {"toleranceAbove", std::round(i.toleranceAbove * 1e4) / 1e4},
                    {"source", i.source}, {"message", i.message}});
  nlohmann::json limits = nlohmann::json::array();
  for (const auto& l : s.limits) limits.push_back({{"id", l.id}, {"message", l.message}});
  return {{"position", r1(s.position)},
          {"pressure", r1(s.pressure)},
          {"support", r1(s.support)},
          {"total", r1(s.total)},
          {"totalBeforeLimits", r1(s.totalBeforeLimits)},
          {"verdict", s.verdict},
          {"limits", limits},
          {"pressureRated", s.pressureRated},
          {"units", unitSystemName(s.units)},
          {"seated", seatedFactsJson(s.seated)},
          {"paper", {{"position", s.paperPosition}, {"pressure", s.paperPressure}, {"support", s.paperSupport},
                     {"Pc", s.paperPc}, {"deltaP", s.paperDeltaP}, {"bodySupportArea_m2", s.bodySupportArea_m2},
                     {"reachableSupportArea_m2", s.reachableSupportArea_m2}, {"supportContact_m2", s.supportContact_m2},
                     {"weights", {kWeightPosition, kWeightPressure, kWeightSupport}}}},
          {"checklist", list}};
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
