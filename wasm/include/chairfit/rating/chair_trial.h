// Trying a chair on: the sitting-pose fit (sitting_pose.h, paper Sec 5.2) alternated with the
// seat's deformation under the body (seat_deformation.h, Sec 5.3) until both stop changing, then the
// ergonomic rating (ergonomic_rating.h, Sec 5.4). The paper: "We iteratively alternate the computation of
// chair contact surface deformation and fine-level sitting pose generation ... two iterations are
// usually enough."
#pragma once
#include <string>

#include <nlohmann/json.hpp>

#include "chairfit/body/avatar.h"
#include "chairfit/chair/chair_analysis.h"
#include "chairfit/rating/ergonomic_rating.h"
#include "chairfit/seat/seat_deformation.h"
#include "chairfit/fit/sitting_pose.h"
#include "chairfit/body/skinning.h"
#include "chairfit/core/status.h"

namespace chairfit {

struct TrialOptions {
  FitOptions fit;
  DeformationOptions deformation;
  RatingOptions rating;     // the units of the rating's sentences
  bool deform = true;       // false: the rigid fit alone (no pressure term)
  int maxAlternations = 3;  // fit + deformation rounds after the first fit
  // Both are taken to have stopped changing when the pose moves less than this (MPJPE, eq. 8) and the
  // seat's peak displacement changes by less than 1 mm.
  float poseTolerance_m = 0.002f;
};

struct ChairTrial {
  FitResult fit;                  // on the deformed chair (world coordinates)
  SeatDeformation deformation;    // seat frame
  FitScene scene;                 // the rest chair's seat frame
  bool deformed = false;
  std::string deformationNote;    // why the seat was not deformed, when it was not (the rating then has no pressure term)
  int alternations = 0;
  std::vector<float> poseChange_m;  // MPJPE between successive fits
  RatingScores scores;
  double ms = 0;
};

Status tryChair(const ChairAnalysis& chair, const Avatar& avatar, const Skinner* skinner, const TrialOptions& options,
                ChairTrial* out);

// `chairfit fit --json`: fitReportJson plus "pressure" {seatPeak_kPa, seatMean_kPa, backPeak_kPa,
// backMean_kPa, seatContact_m2, backContact_m2, ischialShare, buttocksShare, thighsShare, backShare,
// material, voxel_m, solver, load, converged, iterations, alternations} and "scores" (scoresJson).
nlohmann::json trialReportJson(const ChairAnalysis& chair, const std::string& chairFile, const Avatar& avatar,
                               const ChairTrial& trial, const TrialOptions& options);

// `--pressure-map out.json`: {"chair": {"positions" (deformed, world), "vertexPressure_kPa"}, "body":
// {"vertexPressure_kPa"}, "units": "kPa"}.
nlohmann::json pressureMapJson(const ChairTrial& trial);

}  // namespace chairfit
