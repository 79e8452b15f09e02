// JSON of the fit: see fit_report.h.
#include "chairfit/fit/fit_report.h"

#include <cmath>

#include "chairfit/avatar/avatar_report.h"

namespace chairfit {
namespace {
// Millimetre / 0.01-degree / 0.01 ms precision is what the numbers carry; shorter JSON.
double round(double v, double unit) { return std::round(v / unit) * unit; }
}  // namespace

nlohmann::json poseReportJson(const FitResult& fit, const FitOptions& options) {
  nlohmann::json joints = nlohmann::json::object();
  for (int j = 0; j < kJointCount; ++j) {
    const glm::vec3& p = fit.joints[j];
    joints[jointName(jointAt(j))] = {round(p.x, 1e-4), round(p.y, 1e-4), round(p.z, 1e-4)};
  }
  const FitAngles& a = fit.angles;
  auto deg = [](float v) { return round(v, 0.01); };
  nlohmann::json angles = {{"l_knee", deg(a.lKnee)},           {"r_knee", deg(a.rKnee)},
                           {"l_hipFlexion", deg(a.lHipFlexion)}, {"r_hipFlexion", deg(a.rHipFlexion)},
                           {"l_elbow", deg(a.lElbow)},         {"r_elbow", deg(a.rElbow)},
                           {"trunkRecline", deg(a.trunkRecline)}, {"thighSpread", deg(a.thighSpread)}};
  auto m2 = [](float v) { return round(v, 1e-5); };
  const FitContacts& c = fit.contacts;
  nlohmann::json contacts = {{"buttocks-seat", m2(c.buttocksSeat)}, {"thighs-seat", m2(c.thighsSeat)},
                             {"back-backrest", m2(c.backBackrest)}, {"feet-floor", m2(c.feetFloor)},
                             {"forearms-armrest", m2(c.forearmsArmrest)}};
  nlohmann::json steps = nlohmann::json::array();
  for (const auto& s : fit.steps)
    steps.push_back({{"name", s.name}, {"iterations", s.iterations}, {"resolvedIterations", s.resolvedIterations},
                     {"converged", s.converged}, {"ms", round(s.ms, 0.01)}});
  return {{"joints", joints},
          {"angles_deg", angles},
          {"contacts_m2", contacts},
          {"maxPenetration_m", round(fit.maxPenetration_m, 1e-4)},
          {"maxTissueCompression_m", round(fit.maxTissueCompression_m, 1e-4)},
          {"energy", {{"contact", fit.energy.contact}, {"collision", fit.energy.collision}, {"joint", fit.energy.joint},
                      {"total", fit.energy.total()}}},
          {"iterations", fit.iterations},
          {"resolvedIterations", fit.resolvedIterations},
          {"converged", fit.converged},
          {"seat", options.seatIndex},
          {"optimizer", fitOptimizerName(options.optimizer)},
          {"evaluations", fit.evaluations},
          {"support", {{"feetOnFloor", fit.feetOnFloor}, {"feetOnFootrest", fit.feetOnFootrest},
                       {"backOnBackrest", fit.backOnBackrest}, {"forearmsOnArmrests", fit.forearmsOnArmrests},
                       {"handsOnThighs", fit.handsOnThighs}}},
          {"rules", {{"feetReachFloor", fit.feetReachFloor}, {"feetOnRung", fit.feetOnRung},
                     {"trunkLeansToBackrest", fit.trunkLeansToBackrest}, {"legsOnSeat", fit.legsOnSeat}}},
          {"scale", {{"suspect", fit.suspectScale},
                     {"suggestedFactor", fit.suggestedScale ? nlohmann::json(*fit.suggestedScale) : nlohmann::json(nullptr)}}},
          {"steps", steps}};
}

nlohmann::json fitReportJson(const ChairAnalysis& chair, const std::string& chairFile, const Avatar& avatar,
                             const FitResult& fit, const FitOptions& options) {
  double fitMs = 0;
  for (const auto& s : fit.steps) fitMs += s.ms;
  return {{"chair", chairReportJson(chair, chairFile)},
          {"avatar", avatarReportJson(avatar)},
          {"pose", poseReportJson(fit, options)},
          {"timings_ms", {{"scene", round(fit.sceneMs, 0.01)}, {"fit", round(fitMs, 0.01)},
                          {"skinning", round(fit.skinningMs, 0.01)}, {"total", round(fit.totalMs, 0.01)}}}};
}

}  // namespace chairfit
