// Design optimisation (Mao et al. 2021, Sec 6.3: "the rating can guide chair design"): search a generated
// chair's parameters for a better ergonomic score for one body or for a set of bodies (a family, a
// population sample). Each candidate design is generated (chair_generator.h), analysed, every body is fitted
// on it (sitting_pose.h) and rated (ergonomic_rating.h); the objective is the mean E over the bodies.
// The search is coordinate pattern search (Hooke & Jeeves 1961) over the parameters below, each step halving
// when no move improves, within bounds that keep the design valid, and a budget of evaluations.
#pragma once
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "chairfit/body/avatar.h"
#include "chairfit/chair/chair_generator.h"
#include "chairfit/core/status.h"

namespace chairfit {

struct DesignSearchOptions {
  int maxEvaluations = 40;
  // The rigid fit only (no seat deformation): the pressure term does not change with these parameters
  // as much as position and support do, and it keeps one evaluation near 100-300 ms per body in wasm.
  bool deform = false;
};

struct DesignCandidate {
  ChairDesign design;
  float meanScore = 0;         // the objective: mean over the bodies of (score - checklistDeviation)
  std::vector<float> scores;  // per body: the score alone (E without the pressure term, 0-100)
};

struct DesignSearchResult {
  DesignCandidate start, best;
  int evaluations = 0;
  std::vector<std::string> changed;  // "seatHeight_m 0.46 -> 0.42", ...
  std::vector<float> history;        // best mean score after each evaluation
};

// Evaluates one design for the bodies (mean total score, 0-100). Fails when the design is invalid.
Status evaluateDesign(const ChairDesign& design, const std::vector<const Avatar*>& bodies, bool deform,
                      DesignCandidate* out);

Status suggestDesign(const ChairDesign& start, const std::vector<const Avatar*>& bodies,
                     const DesignSearchOptions& options, DesignSearchResult* out);

// A design of `kind` sized for this body: every checklist parameter in the middle of its target range
// (seat height, depth, width, backrest top, lumbar point, armrest height, seat angle, seat-to-back angle;
// checklist.h). The search's natural start for one body, and a chair "made for" a body in tests.
ChairDesign designFittingBody(const Avatar& avatar, ChairKind kind);

// {"start": {"design", "meanScore", "scores"}, "best": {...}, "evaluations", "changed", "history"}
nlohmann::json designSearchJson(const DesignSearchResult& result);

}  // namespace chairfit
