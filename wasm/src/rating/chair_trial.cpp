// Trying a chair on: see chair_trial.h.
#include "chairfit/rating/chair_trial.h"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "chairfit/fit/fit_report.h"

namespace chairfit {
namespace {
double nowMs() {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

// The buttocks' and thighs' compression the fit assumes (sitting_pose.cpp kButtockCompression_m).
constexpr float kFitTissueCompression_m = 0.02f;

float maxDisplacement(const SeatDeformation& d) {
  float m = 0;
  for (const auto& v : d.nodeDisplacements) m = std::max(m, glm::length(v));
  return m;
}

PressureInputs pressureInputs(const SeatDeformation& d) {
  PressureInputs p;
  p.contactDisplacement_m = d.contactDisplacement_m;
  p.contactGradient = d.contactGradient;
  p.contactVoxels = d.contactVoxels;
  p.voxel_m = d.voxel_m;
  p.seatPeak_kPa = d.summary.seatPeak_kPa;
  p.seatMean_kPa = d.summary.seatMean_kPa;
  p.seatContact_m2 = d.summary.seatContact_m2;
  p.backContact_m2 = d.summary.backContact_m2;
  return p;
}
}  // namespace

namespace {

// The posed body in the seat frame of the rest chair. The fit compresses the sitter's tissue by 2 cm as a
// rigid body (sitting_pose.cpp); the deformation models that tissue itself (its soft layer) and finds the
// body's sink, so it starts from the uncompressed body resting on the seat.
TriangleMesh uncompressedBody(const FitResult& fit, const FitScene& scene) {
  TriangleMesh body;
  body.indices = fit.posedMesh.indices;
  body.positions.reserve(fit.posedMesh.positions.size());
  for (const auto& p : fit.posedMesh.positions) body.positions.push_back(scene.frame.toSeat(p) + glm::vec3(0, kFitTissueCompression_m, 0));
  return body;
}

// The state the paper's alternation carries from round to round.
struct Alternation {
  std::vector<int> materials;  // per chair triangle
  ChairAnalysis deformedChair;  // the same analysis, its surface moved by the seat's deformation
  float lastPeak = -1;          // the seat's peak displacement after the round before
};

// One round: the seat deformed under the current pose, then the fine-level pose again on the deformed
// surface. Sets *settled when neither changes any more, or when the seat could not be deformed (the fit
// left the body off the seat, a known fit gap on some chairs: the rigid fit is rated, and the note says why).
Status alternate(const Avatar& avatar, const Skinner* skinner, const TrialOptions& options, int round, Alternation* a,
                 ChairTrial* out, bool* settled) {
  const TriangleMesh body = uncompressedBody(out->fit, out->scene);
  SeatedBody seated;
  seated.mesh = &body;
  seated.parts = &avatar.vertexParts;
  seated.mass_kg = avatar.anthropometry.mass_kg;
  seated.feetOnFloor = out->fit.feetOnFloor;
  seated.sex = avatar.sex;
  SeatDeformation deformation;
  Status s = deformSeat(out->scene, a->materials, seated, options.deformation, &deformation);
  if (!s.ok()) {
    out->deformationNote = "the seat was not deformed: " + s.message;
    *settled = true;
    return Status::success();
  }
  out->deformation = std::move(deformation);
  out->deformed = true;
  out->alternations = round + 1;
  const TriangleMesh& d = out->deformation.deformedChair;
  for (size_t i = 0; i < d.positions.size() && i < a->deformedChair.scene.mesh.positions.size(); ++i)
    a->deformedChair.scene.mesh.positions[i] = out->scene.frame.toWorld(d.positions[i]);
  FitResult refit;
  FitOptions fine = options.fit;
  fine.warmStart = out->fit.dofs;
  s = fitSittingPose(a->deformedChair, avatar, skinner, fine, &refit);
  if (!s.ok()) return s;
  const float change = meanPerJointPositionError(refit.joints, out->fit.joints);
  out->poseChange_m.push_back(change);
  out->fit = std::move(refit);
  const float peak = maxDisplacement(out->deformation);
  *settled = change < options.poseTolerance_m && a->lastPeak >= 0 && std::fabs(peak - a->lastPeak) < 0.001f;
  a->lastPeak = peak;
  return Status::success();
}

}  // namespace

Status tryChair(const ChairAnalysis& chair, const Avatar& avatar, const Skinner* prebuilt, const TrialOptions& options,
                ChairTrial* out) {
  *out = ChairTrial();
  const double t0 = nowMs();
  Skinner own;
  const Skinner* skinner = prebuilt;
  if (!skinner) {
    Status s = own.build(avatar.mesh, avatar.joints, avatar.skin);
    if (!s.ok()) return s;
    skinner = &own;
  }
  Status s = buildFitScene(chair, options.fit.seatIndex, FitSceneOptions{}, &out->scene);
  if (!s.ok()) return s;
  s = fitSittingPose(chair, avatar, skinner, options.fit, &out->fit);
  if (!s.ok()) return s;
  if (options.deform) {
    Alternation a{chairTriangleMaterials(chair, options.deformation.material), chair};
    bool settled = false;
    for (int round = 0; round < std::max(1, options.maxAlternations) && !settled; ++round) {
      s = alternate(avatar, skinner, options, round, &a, out, &settled);
      if (!s.ok()) return s;
    }
  }
  const PressureInputs pressure = pressureInputs(out->deformation);
  out->scores = rateChair(chair, options.fit.seatIndex, avatar, out->fit, out->deformed ? &pressure : nullptr, options.rating);
  out->ms = nowMs() - t0;
  return Status::success();
}

nlohmann::json trialReportJson(const ChairAnalysis& chair, const std::string& chairFile, const Avatar& avatar,
                               const ChairTrial& trial, const TrialOptions& options) {
  nlohmann::json j = fitReportJson(chair, chairFile, avatar, trial.fit, options.fit);
  auto r = [](double v, double unit) { return std::round(v / unit) * unit; };
  if (trial.deformed) {
    const PressureSummary& p = trial.deformation.summary;
    std::string material;
    for (int m : trial.deformation.triangleMaterial)
      if (m >= 0 && size_t(m) < seatMaterials().size() && !seatMaterials()[m].rigid) {
        material = seatMaterials()[m].name;
        break;
      }
    j["pressure"] = {{"seatPeak_kPa", r(p.seatPeak_kPa, 0.01)},   {"seatMean_kPa", r(p.seatMean_kPa, 0.01)},
                     {"backPeak_kPa", r(p.backPeak_kPa, 0.01)},   {"backMean_kPa", r(p.backMean_kPa, 0.01)},
                     {"seatContact_m2", r(p.seatContact_m2, 1e-5)}, {"backContact_m2", r(p.backContact_m2, 1e-5)},
                     {"ischialShare", r(p.ischialShare, 1e-3)},   {"buttocksShare", r(p.buttocksShare, 1e-3)},
                     {"thighsShare", r(p.thighsShare, 1e-3)},     {"backShare", r(p.backShare, 1e-3)},
                     {"seatForce_N", r(p.seatForce_N, 0.1)},      {"backForce_N", r(p.backForce_N, 0.1)},
                     {"material", material.empty() ? "rigid" : material},
                     {"voxel_m", r(trial.deformation.voxel_m, 1e-4)},
                     {"solver", options.deformation.solver == DeformationSolver::Static ? "static" : "midpoint"},
                     {"load", options.deformation.load == LoadModel::Contact ? "contact" : "paper"},
                     {"converged", trial.deformation.converged},
                     {"iterations", trial.deformation.iterations},
                     {"alternations", trial.alternations},
                     {"poseChange_m", trial.poseChange_m}};
    j["timings_ms"]["deformation"] = r(trial.deformation.ms, 0.01);
  }
  if (!trial.deformationNote.empty()) j["pressure"] = {{"note", trial.deformationNote}};
  j["scores"] = scoresJson(trial.scores);
  j["timings_ms"]["trial"] = r(trial.ms, 0.01);
  return j;
}

nlohmann::json pressureMapJson(const ChairTrial& trial) {
  nlohmann::json positions = nlohmann::json::array();
  for (const auto& p : trial.deformation.deformedChair.positions) {
    const glm::vec3 w = trial.scene.frame.toWorld(p);
    positions.push_back(std::round(w.x * 1e4) / 1e4);
    positions.push_back(std::round(w.y * 1e4) / 1e4);
    positions.push_back(std::round(w.z * 1e4) / 1e4);
  }
  auto rounded = [](const std::vector<float>& v) {
    nlohmann::json a = nlohmann::json::array();
    for (float x : v) a.push_back(std::round(x * 100) / 100);
    return a;
  };
  return {{"units", "kPa"},
          {"chair", {{"positions", positions}, {"vertexPressure_kPa", rounded(trial.deformation.chairVertexPressure_kPa)}}},
          {"body", {{"vertexPressure_kPa", rounded(trial.deformation.bodyVertexPressure_kPa)}}}};
}

}  // namespace chairfit
