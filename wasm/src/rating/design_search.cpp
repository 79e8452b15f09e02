// Design optimisation: see design_search.h.
#include "chairfit/rating/design_search.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "chairfit/chair/chair_analysis.h"
#include "chairfit/rating/ergonomic_rating.h"
#include "chairfit/io/glb_writer.h"
#include "chairfit/fit/sitting_pose.h"

namespace chairfit {
namespace {

struct Knob {
  const char* name;
  float ChairDesign::*field;
  float step, lo, hi;
  bool needsBack = false, needsArms = false;
};

// Searched parameters with their first step and bounds (the generator's valid ranges or narrower).
const Knob kKnobs[] = {
    {"seatHeight_m", &ChairDesign::seatHeight_m, 0.03f, 0.30f, 0.75f},
    {"seatDepth_m", &ChairDesign::seatDepth_m, 0.03f, 0.32f, 0.70f},
    {"seatWidth_m", &ChairDesign::seatWidth_m, 0.04f, 0.36f, 0.80f},
    {"seatToBackAngle_deg", &ChairDesign::seatToBackAngle_deg, 4.0f, 92.0f, 130.0f, true},
    {"backrestTop_m", &ChairDesign::backrestTop_m, 0.05f, 0.30f, 0.80f, true},
    {"lumbarHeight_m", &ChairDesign::lumbarHeight_m, 0.02f, 0.10f, 0.32f, true},
    {"armrestHeight_m", &ChairDesign::armrestHeight_m, 0.02f, 0.14f, 0.34f, false, true},
    {"seatAngle_deg", &ChairDesign::seatAngle_deg, 2.0f, -2.0f, 10.0f},
};

}  // namespace

Status evaluateDesign(const ChairDesign& design, const std::vector<const Avatar*>& bodies, bool deform, DesignCandidate* out) {
  (void)deform;  // the rigid fit (see DesignSearchOptions)
  *out = DesignCandidate();
  out->design = design;
  if (bodies.empty()) return Status::error(StatusCode::InvalidInput, "design search: no bodies to fit");
  GeneratedChair chair;
  Status s = generateChair(design, &chair);
  if (!s.ok()) return s;
  std::vector<uint8_t> glb;
  s = writeChairGlb(chair, GlbWriteOptions{}, &glb);
  if (!s.ok()) return s;
  ChairAnalysis analysis;
  s = analyseChair(glb.data(), glb.size(), {}, ChairAnalysisOptions{}, &analysis);
  if (!s.ok()) return s;
  double sum = 0;
  for (const Avatar* body : bodies) {
    FitResult fit;
    s = fitSittingPose(analysis, *body, nullptr, FitOptions{}, &fit);
    if (!s.ok()) return s;
    const RatingScores r = rateChair(analysis, 0, *body, fit, nullptr);
    // Without the deformation the pressure term is absent: the objective is position and support,
    // weighted as in eq. (7) and rescaled to 0-100.
    const float score = (0.5f * r.position + 0.25f * r.support) / 0.75f;
    out->scores.push_back(score);
    // The search's objective: the score, with the distance of out-of-range values to their ranges
    // (1 point per 2 cm or 5 degrees) so that moves within a checklist step still count.
    sum += score - checklistDeviation(r);
  }
  out->meanScore = float(sum / bodies.size());
  return Status::success();
}

namespace {

// The search's state between sweeps.
struct PatternSearch {
  const std::vector<const Avatar*>* bodies;
  const DesignSearchOptions* options;
  bool hasBack = false, hasArms = false, hasLumbar = false;
  std::vector<float> steps;  // per knob
};

bool searched(const PatternSearch& p, const Knob& k) {
  if ((k.needsBack && !p.hasBack) || (k.needsArms && !p.hasArms)) return false;
  return k.field != &ChairDesign::lumbarHeight_m || p.hasLumbar;
}

// One sweep of coordinate moves (Hooke & Jeeves' exploratory moves): each knob up, then down, by its
// step, keeping the first move that improves the best design. True when a move improved it.
bool sweep(PatternSearch* p, DesignSearchResult* out) {
  bool improved = false;
  for (size_t i = 0; i < std::size(kKnobs) && out->evaluations < p->options->maxEvaluations; ++i) {
    const Knob& k = kKnobs[i];
    if (!searched(*p, k)) continue;
    for (float dir : {1.0f, -1.0f}) {
      ChairDesign d = out->best.design;
      const float v = std::fmin(k.hi, std::fmax(k.lo, d.*(k.field) + dir * p->steps[i]));
      if (v == d.*(k.field)) continue;
      d.*(k.field) = v;
      DesignCandidate c;
      if (!validateChairDesign(d).ok() || !evaluateDesign(d, *p->bodies, p->options->deform, &c).ok()) continue;
      ++out->evaluations;
      const bool better = c.meanScore > out->best.meanScore + 0.05f;
      if (better) out->best = c;
      improved |= better;
      out->history.push_back(out->best.meanScore);
      if (better || out->evaluations >= p->options->maxEvaluations) break;
    }
  }
  return improved;
}

// Halves every step; false once all are below an eighth of their first size.
bool refine(PatternSearch* p) {
  bool any = false;
  for (size_t i = 0; i < p->steps.size(); ++i) {
    p->steps[i] *= 0.5f;
    any |= p->steps[i] >= kKnobs[i].step / 8;
  }
  return any;
}

std::vector<std::string> changedParameters(const ChairDesign& a, const ChairDesign& b) {
  std::vector<std::string> changed;
  for (const Knob& k : kKnobs)
    if (std::fabs(a.*(k.field) - b.*(k.field)) > 1e-4f) {
      char line[96];
      std::snprintf(line, sizeof line, "%s %.3g -> %.3g", k.name, a.*(k.field), b.*(k.field));
      changed.push_back(line);
    }
  return changed;
}

}  // namespace

Status suggestDesign(const ChairDesign& start, const std::vector<const Avatar*>& bodies, const DesignSearchOptions& options,
                     DesignSearchResult* out) {
  *out = DesignSearchResult();
  Status s = evaluateDesign(start, bodies, options.deform, &out->start);
  if (!s.ok()) return s;
  out->best = out->start;
  out->evaluations = 1;
  out->history.push_back(out->best.meanScore);
  PatternSearch p{&bodies, &options, start.backrestTop_m > 0, start.armrestHeight_m > 0, start.lumbarHeight_m > 0, {}};
  for (const Knob& k : kKnobs) p.steps.push_back(k.step);
  while (out->evaluations < options.maxEvaluations)
    if (!sweep(&p, out) && !refine(&p)) break;
  out->changed = changedParameters(out->start.design, out->best.design);
  return Status::success();
}

ChairDesign designFittingBody(const Avatar& avatar, ChairKind kind) {
  const Anthropometry& a = avatar.anthropometry;
  constexpr float kDeg = 3.14159265f / 180;
  ChairDesign d = defaultDesign(kind);
  // The middle of the checklist's seat-height range, (popliteal height + shoe) x cos 30 .. cos 5.
  const float ph = a.poplitealHeight_m + kShoeAllowance_m;
  d.seatHeight_m = 0.5f * (ph * std::cos(30.0f * kDeg) + ph * std::cos(5.0f * kDeg));
  d.seatDepth_m = 0.875f * a.buttockPoplitealLength_m;
  d.seatWidth_m = std::max(d.seatWidth_m, 1.25f * a.hipBreadthSitting_m);
  d.seatAngle_deg = 3.5f;
  d.seatToBackAngle_deg = 105.0f;
  // Sitting shoulder height from the rest skeleton: shoulder joints above the hip joints, plus the
  // hips' height above a seat (~9 cm) and 3 cm to the acromion; the backrest at 0.7 of it.
  const float shoulder = 0.5f * (avatar.joints[jointIndex(Joint::LShoulder)].y + avatar.joints[jointIndex(Joint::RShoulder)].y);
  const float hips = 0.5f * (avatar.joints[jointIndex(Joint::LHip)].y + avatar.joints[jointIndex(Joint::RHip)].y);
  // The generator wants the backrest's top at least 10 cm above its lumbar point.
  d.lumbarHeight_m = a.lumbarHeight_m;
  d.backrestTop_m = std::max(0.7f * (shoulder - hips + 0.09f + 0.03f), d.lumbarHeight_m + 0.11f);
  d.armrestHeight_m = a.sittingElbowHeight_m + 0.015f;
  return d;
}

nlohmann::json designSearchJson(const DesignSearchResult& r) {
  auto cand = [](const DesignCandidate& c) {
    return nlohmann::json{{"design", chairDesignToJson(c.design)}, {"meanScore", std::round(c.meanScore * 10) / 10}, {"scores", c.scores}};
  };
  return {{"start", cand(r.start)}, {"best", cand(r.best)}, {"evaluations", r.evaluations}, {"changed", r.changed}, {"history", r.history}};
}

}  // namespace chairfit
