// Avatar JSON report and body parameters from JSON (avatar_report.h).
#include "chairfit/avatar/avatar_report.h"

#include <cmath>

namespace chairfit {
namespace {

double r4(float v) { return std::round(double(v) * 1e4) / 1e4; }

}  // namespace

nlohmann::json avatarReportJson(const Avatar& a) {
  nlohmann::json j;
  j["source"] = avatarSourceName(a.source);
  nlohmann::json joints = nlohmann::json::object();
  for (int i = 0; i < kJointCount; ++i) joints[jointName(jointAt(i))] = {r4(a.joints[i].x), r4(a.joints[i].y), r4(a.joints[i].z)};
  j["joints"] = joints;
  const Anthropometry& m = a.anthropometry;
  j["anthropometry"] = {{"stature_m", r4(m.stature_m)},
                        {"mass_kg", std::round(double(m.mass_kg) * 100) / 100},
                        {"sittingHeight_m", r4(m.sittingHeight_m)},
                        {"poplitealHeight_m", r4(m.poplitealHeight_m)},
                        {"buttockPoplitealLength_m", r4(m.buttockPoplitealLength_m)},
                        {"hipBreadthSitting_m", r4(m.hipBreadthSitting_m)},
                        {"sittingElbowHeight_m", r4(m.sittingElbowHeight_m)},
                        {"shoulderBreadth_m", r4(m.shoulderBreadth_m)},
                        {"kneeHeight_m", r4(m.kneeHeight_m)},
                        {"thighThickness_m", r4(m.thighThickness_m)},
                        {"lumbarHeight_m", r4(m.lumbarHeight_m)},
                        {"massFrom", a.massGiven ? "given" : "volume"}};
  j["rig"] = {{"mappedFrom", a.mappedFrom.empty() ? nlohmann::json(nullptr) : nlohmann::json(a.mappedFrom)}, {"unmapped", a.unmapped}};
  nlohmann::json parts = nlohmann::json::object();
  std::array<size_t, kBodyPartCount> counts{};
  for (BodyPart p : a.vertexParts) counts[size_t(p)]++;
  for (int p = 0; p < kBodyPartCount; ++p) parts[bodyPartName(BodyPart(p))] = counts[p];
  j["parts"] = parts;
  j["vertices"] = a.mesh.vertexCount();
  j["triangles"] = a.mesh.triangleCount();
  j["warnings"] = a.warnings;
  return j;
}

Status bodyParamsFromJson(const nlohmann::json& j, BodyParams* out) {
  auto bad = [](const std::string& m) { return Status::error(StatusCode::InvalidInput, "body: " + m); };
  if (!j.is_object()) return bad("parameters must be a JSON object");
  BodyParams p;
  if (!j.contains("sex") || !j["sex"].is_string()) return bad("give the sex: \"female\" or \"male\"");
  const std::string sex = j["sex"].get<std::string>();
  if (sex == "female" || sex == "f") p.sex = Sex::Female;
  else if (sex == "male" || sex == "m") p.sex = Sex::Male;
  else return bad("sex must be \"female\" or \"male\", not \"" + sex + "\"");
  auto num = [&](const char* key, float* v, bool required) -> Status {
    if (!j.contains(key) || j[key].is_null()) return required ? bad(std::string("give ") + key) : Status::success();
    if (!j[key].is_number()) return bad(std::string(key) + " must be a number");
    *v = j[key].get<float>();
    return Status::success();
  };
  Status s = num("stature_m", &p.stature_m, true);
  if (s.ok()) s = num("mass_kg", &p.mass_kg, true);
  if (s.ok()) s = num("age_years", &p.age_years, false);
  if (!s.ok()) return s;
  for (const auto& [key, field] : {std::pair<const char*, std::optional<float>*>{"poplitealHeight_m", &p.poplitealHeight_m},
                                   {"buttockPoplitealLength_m", &p.buttockPoplitealLength_m},
                                   {"hipBreadthSitting_m", &p.hipBreadthSitting_m},
                                   {"elbowRestHeight_m", &p.elbowRestHeight_m}}) {
    float v = 0;
    if (!j.contains(key) || j[key].is_null()) continue;
    s = num(key, &v, false);
    if (!s.ok()) return s;
    *field = v;
  }
  s = validateBodyParams(p);
  if (!s.ok()) return s;
  *out = p;
  return Status::success();
}

}  // namespace chairfit
