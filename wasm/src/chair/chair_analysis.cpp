// Chair understanding pipeline: load -> labels (extras > OMI_seat > names > auto) ->
// segmentation -> design parameters per seat (paper Sec 5.1) -> plausibility warnings -> JSON report.
#include "chairfit/chair/chair_analysis.h"

#include <algorithm>
#include <cctype>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <map>

#include "chairfit/chair/chair_segmentation.h"
#include "chairfit/chair/design_parameters.h"
#include "chairfit/chair/part_names.h"

namespace chairfit {
namespace {

double nowMs() {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

float round2(float v) { return std::round(v * 100.0f) / 100.0f; }

// A label and the node it belongs to: the node whose extras or name gave it (a labelled seat's
// child meshes are the same seat), or the triangle's own node for a mesh or material name.
struct NodeLabel {
  Part part = Part::Unknown;
  int node = -1;
};

// Name labels: node name, then its mesh's name, then the triangle's material name; walking up to the
// parents' names when a node has none of its own ("chair/seat/mesh_0").
NodeLabel nameLabel(const LoadedScene& scene, uint32_t node, int material) {
  for (int n = int(node); n >= 0; n = scene.nodes[n].parent) {
    const auto& sn = scene.nodes[n];
    Part p = partFromName(sn.name);
    if (p == Part::Unknown && n == int(node)) p = partFromName(sn.meshName);
    if (p != Part::Unknown) return {p, n};
  }
  if (material >= 0 && material < int(scene.materialNames.size())) return {partFromName(scene.materialNames[material]), int(node)};
  return {};
}

NodeLabel extrasLabel(const LoadedScene& scene, uint32_t node) {
  for (int n = int(node); n >= 0; n = scene.nodes[n].parent)
    if (scene.nodes[n].extrasPart != Part::Unknown) return {scene.nodes[n].extrasPart, n};
  return {};
}

// Size plausibility (never rescales; reports a factor). Real seats: 0.25-0.85 m high (bar stools up to
// ~0.85, ANSI/HFES 100-2007 office range 0.38-0.56); full-size backs on a seat above 0.6 m mean game scale.
void checkScale(ChairAnalysis* a) {
  const glm::vec3 size = a->bounds.size();
  const float maxDim = std::max({size.x, size.y, size.z});
  auto warn = [&](const std::string& msg, float factor) {
    a->warnings.push_back({"suspectScale", msg, round2(factor) > 0 ? std::optional<float>(round2(factor)) : std::nullopt});
  };
  if (maxDim > 10.0f) {
    warn("The model is " + std::to_string(int(std::round(maxDim))) + " m across: it is probably in centimetres.", 0.01f);
    return;
  }
  if (maxDim < 0.2f) {
    warn("The model is only " + std::to_string(int(std::round(maxDim * 100))) + " cm across: it is probably scaled down.", 10.0f);
    return;
  }
  if (a->seats.empty()) return;
  const DesignParameters& p = a->seats[0].parameters;
  const float h = p.seatHeight_m;
  char buf[256];
  // A chaise longue or daybed seat is up to ~2 m deep (a lying surface) but not wider than ~1 m.
  const float maxDepth = p.seatWidth_m < 1.0f ? 2.1f : 1.2f;
  if (h > 0.95f) {
    snprintf(buf, sizeof buf, "The seat is %.2f m above the floor, higher than any real chair or bar stool.", h);
    warn(buf, (p.backrestTop_m ? 0.45f : 0.75f) / h);
  } else if (h > 0.6f && p.backrestTop_m && *p.backrestTop_m > 0.5f && p.seatWidth_m > 0.5f) {
    snprintf(buf, sizeof buf, "A %.2f m tall chair with a %.2f m seat and a full-size back: probably game scale.", size.y, h);
    warn(buf, 0.45f / h);
  } else if (h < 0.12f && size.y < 0.35f) {
    snprintf(buf, sizeof buf, "The seat is only %.2f m above the floor.", h);
    warn(buf, 0.45f / std::max(h, 0.01f));
  } else if (p.seatDepth_m > maxDepth || p.seatWidth_m > 1.2f) {
    snprintf(buf, sizeof buf, "A single seat %.2f m wide and %.2f m deep is larger than any real seat.", p.seatWidth_m, p.seatDepth_m);
    warn(buf, 0.5f / std::max(p.seatWidth_m, 0.01f));
  }
}

nlohmann::json vec3Json(const glm::vec3& v) {
  auto r = [](float x) { return std::round(double(x) * 1e4) / 1e4; };
  return nlohmann::json::array({r(v.x), r(v.y), r(v.z)});
}

nlohmann::json optJson(const std::optional<float>& v, double scale = 1e4) {
  if (!v) return nullptr;
  return std::round(double(*v) * scale) / scale;
}

}  // namespace

const char* labelSourceName(LabelSource s) {
  switch (s) {
    case LabelSource::Extras: return "extras";
    case LabelSource::OmiSeat: return "OMI_seat";
    case LabelSource::Names: return "names";
    case LabelSource::Auto: return "auto";
  }
  return "auto";
}

namespace {

// Prior labels: extras first; names where no extras; OMI_seat only supplies the seat frame. Labels are
// per node (and material): computed once each, not per triangle. Each seat-labelled node is one of the
// file's own seats (PriorLabels::seatOf). Sets the label source.
PriorLabels priorLabelsOf(const LoadedScene& scene, LabelSource* labelsFrom) {
  const size_t nt = scene.mesh.triangleCount();
  PriorLabels prior;
  prior.parts.assign(nt, Part::Unknown);
  prior.seatOf.assign(nt, -1);
  auto take = [&](size_t t, const NodeLabel& l) {
    prior.parts[t] = l.part;
    prior.seatOf[t] = l.part == Part::Seat ? l.node : -1;
  };
  size_t fromExtras = 0, fromNames = 0;
  std::vector<NodeLabel> nodeExtras(scene.nodes.size());
  for (size_t n = 0; n < scene.nodes.size(); ++n) nodeExtras[n] = extrasLabel(scene, uint32_t(n));
  for (size_t t = 0; t < nt; ++t) {
    take(t, nodeExtras[scene.triangleNode[t]]);
    if (prior.parts[t] != Part::Unknown) ++fromExtras;
  }
  if (fromExtras == 0) {
    size_t perPart[8] = {0};
    std::map<std::pair<uint32_t, int32_t>, NodeLabel> byNodeMaterial;
    for (size_t t = 0; t < nt; ++t) {
      const auto key = std::make_pair(scene.triangleNode[t], scene.triangleMaterial[t]);
      auto it = byNodeMaterial.find(key);
      if (it == byNodeMaterial.end()) it = byNodeMaterial.emplace(key, nameLabel(scene, key.first, key.second)).first;
      take(t, it->second);
      if (prior.parts[t] != Part::Unknown) ++fromNames;
      perPart[size_t(prior.parts[t])]++;
    }
    // A name that labels (nearly) the whole model names the object, not a part ("desk_chairArms",
    // "seat_01" for a one-mesh stool): segment it from geometry instead.
    for (size_t p = 1; p < 8; ++p)
      if (perPart[p] >= 0.85 * double(nt)) {
        std::fill(prior.parts.begin(), prior.parts.end(), Part::Unknown);
        std::fill(prior.seatOf.begin(), prior.seatOf.end(), -1);
        fromNames = 0;
      }
  }
  const bool seatNamed = std::find(prior.parts.begin(), prior.parts.end(), Part::Seat) != prior.parts.end();
  if (fromExtras > 0) *labelsFrom = LabelSource::Extras;
  else if (!scene.omiSeats.empty()) *labelsFrom = LabelSource::OmiSeat;
  else if (fromNames > 0 && seatNamed) *labelsFrom = LabelSource::Names;
  else *labelsFrom = LabelSource::Auto;
  return prior;
}

// Upholstery: material and node names first, then a thick seat slab (>= 6 cm: foam cushions are 5-15 cm;
// wooden and plastic seats 1-4 cm).
void findUpholstery(const LoadedScene& scene, float seatThickness_m, ChairAnalysis* out) {
  for (const auto& m : scene.materialNames)
    if (nameSuggestsUpholstery(m)) { out->upholstered = true; out->upholsteredFrom = "names"; }
  for (const auto& n : scene.nodes)
    if (nameSuggestsUpholstery(n.name) || nameSuggestsUpholstery(n.meshName)) { out->upholstered = true; out->upholsteredFrom = "names"; }
  if (!out->upholstered && seatThickness_m >= 0.06f) { out->upholstered = true; out->upholsteredFrom = "geometry"; }
}

// Segments and measures the loaded scene (as it stands: scaled or not), then checks its size and adds
// the loader's warnings. Replaces any earlier results in *out.
Status segmentAndMeasure(const PriorLabels& prior, const ChairAnalysisOptions& options, ChairAnalysis* out) {
  const LoadedScene& scene = out->scene;
  out->bounds = boundsOf(scene.mesh.positions);
  out->floorY = out->bounds.min.y;
  out->seats.clear();
  out->warnings.clear();
  out->upholstered = false;
  out->upholsteredFrom.clear();
  const double t1 = nowMs();
  SegmentationResult seg;
  SegmentationOptions so;
  so.personWidth_m = options.personWidth_m;
  Status s = segmentChair(scene.mesh, prior, scene.omiSeats, so, &seg);
  if (!s.ok()) return s;
  out->triangleParts = seg.labels;
  out->forward = seg.frame.forward;
  const double t2 = nowMs();
  out->segmentMs += t2 - t1;

  for (size_t i = 0; i < seg.seats.size(); ++i) out->seats.push_back(measureSeat(scene.mesh, seg, i));
  // An OMI_seat's knee point is the seat's foremost top point (OMI_seat README: "base position of the knees").
  if (!scene.omiSeats.empty() && !out->seats.empty()) {
    const OmiSeat& omi = scene.omiSeats[0];
    auto& p = out->seats[0].parameters;
    p.seatHeight_m = omi.knee.y - out->floorY;
    const glm::vec3 d = omi.knee - omi.back;
    p.seatDepth_m = glm::length(glm::vec2(d.x, d.z));
    p.seatAngle_deg = std::atan2(d.y, std::max(1e-6f, p.seatDepth_m)) * 57.2957795f;
  }
  findUpholstery(scene, seg.seatThickness_m, out);
  checkScale(out);
  for (const auto& w : scene.warnings) {
    std::string m = w;
    if (!m.empty()) m[0] = char(std::toupper(static_cast<unsigned char>(m[0])));
    out->warnings.push_back({"load", m + ".", std::nullopt});
  }
  out->measureMs += nowMs() - t2;
  return Status::success();
}

// Every position of the scene multiplied by `factor` (about the glTF origin), OMI_seat points included.
void scaleScene(LoadedScene* scene, float factor) {
  for (auto& p : scene->mesh.positions) p *= factor;
  for (auto& seat : scene->omiSeats) {
    seat.back *= factor;
    seat.knee *= factor;
    seat.foot *= factor;
  }
}

const ChairWarning* suspectScaleWarning(const ChairAnalysis& a) {
  for (const auto& w : a.warnings)
    if (w.code == "suspectScale") return &w;
  return nullptr;
}

Status checkScaleOptions(const ScaleOptions& o) {
  if (o.choice == ScaleChoice::Factor && !(o.factor >= 0.001f && o.factor <= 1000.0f))
    return Status::error(StatusCode::InvalidInput, "the scale factor must be a number from 0.001 to 1000");
  if (o.choice == ScaleChoice::RealSeatHeight && !(o.realSeatHeight_m >= 0.1f && o.realSeatHeight_m <= 1.5f))
    return Status::error(StatusCode::InvalidInput, "the real seat height must be from 10 to 150 cm");
  return Status::success();
}

// The factor a choice asks for, from the analysis as drawn: the suggested factor, or the stated seat
// height over the measured one.
float factorFor(const ScaleOptions& o, const ChairAnalysis& asDrawn) {
  switch (o.choice) {
    case ScaleChoice::AsDrawn: return 1.0f;
    case ScaleChoice::Factor: return o.factor;
    case ScaleChoice::Suggested: {
      const ChairWarning* w = suspectScaleWarning(asDrawn);
      return w && w->suggestedFactor ? *w->suggestedFactor : 1.0f;
    }
    case ScaleChoice::RealSeatHeight: {
      const float h = asDrawn.seats.empty() ? 0.0f : asDrawn.seats[0].parameters.seatHeight_m;
      return h > 1e-4f ? o.realSeatHeight_m / h : 1.0f;
    }
  }
  return 1.0f;
}

}  // namespace

const char* scaleChoiceName(ScaleChoice choice) {
  switch (choice) {
    case ScaleChoice::AsDrawn: return "as-drawn";
    case ScaleChoice::Factor: return "factor";
    case ScaleChoice::Suggested: return "auto";
    case ScaleChoice::RealSeatHeight: return "real-seat-height";
  }
  return "as-drawn";
}

Status scaleOptionsFromJson(const nlohmann::json& j, ScaleOptions* out) {
  *out = ScaleOptions{};
  if (!j.is_object()) return Status::success();
  const bool hasScale = j.contains("scale") && !j["scale"].is_null();
  const bool hasHeight = j.contains("realSeatHeight_m") && !j["realSeatHeight_m"].is_null();
  if (hasScale && hasHeight) return Status::error(StatusCode::InvalidInput, "give a scale or a real seat height, not both");
  if (hasScale) {
    const auto& v = j["scale"];
    if (v.is_string() && v.get<std::string>() == "auto") {
      out->choice = ScaleChoice::Suggested;
    } else if (v.is_number()) {
      out->choice = ScaleChoice::Factor;
      out->factor = v.get<float>();
    } else {
      return Status::error(StatusCode::InvalidInput, "the scale must be \"auto\" or a number");
    }
  }
  if (hasHeight) {
    if (!j["realSeatHeight_m"].is_number()) return Status::error(StatusCode::InvalidInput, "the real seat height must be a number of metres");
    out->choice = ScaleChoice::RealSeatHeight;
    out->realSeatHeight_m = j["realSeatHeight_m"].get<float>();
  }
  if (j.contains("requireScale")) {
    if (!j["requireScale"].is_boolean()) return Status::error(StatusCode::InvalidInput, "requireScale must be true or false");
    out->refuseSuspect = j["requireScale"].get<bool>();
  }
  return checkScaleOptions(*out);
}

Status analyseChair(const uint8_t* data, size_t size, const ExternalFiles& externals, const ChairAnalysisOptions& options,
                    ChairAnalysis* out) {
  *out = ChairAnalysis{};
  Status s = checkScaleOptions(options.scale);
  if (!s.ok()) return s;
  const double t0 = nowMs();
  s = loadGltf(data, size, externals, options.limits, &out->scene);
  if (!s.ok()) return s;
  out->loadMs = nowMs() - t0;
  const PriorLabels prior = priorLabelsOf(out->scene, &out->labelsFrom);
  // A stated factor scales before the analysis; the suggested factor and a stated seat height need the
  // analysis as drawn first.
  const ScaleOptions& so = options.scale;
  out->scale.from = so.choice;
  if (so.choice == ScaleChoice::Factor) scaleScene(&out->scene, so.factor);
  s = segmentAndMeasure(prior, options, out);
  if (!s.ok()) return s;
  const float seatHeight = out->seats.empty() ? 0.0f : out->seats[0].parameters.seatHeight_m;
  out->scale.factor = so.choice == ScaleChoice::Factor ? so.factor : factorFor(so, *out);
  out->scale.seatHeightAsDrawn_m = so.choice == ScaleChoice::Factor ? seatHeight / so.factor : seatHeight;
  if (so.choice == ScaleChoice::Suggested || so.choice == ScaleChoice::RealSeatHeight) {
    if (out->scale.factor != 1.0f) {
      scaleScene(&out->scene, out->scale.factor);
      s = segmentAndMeasure(prior, options, out);
      if (!s.ok()) return s;
    }
  }
  const ChairWarning* suspect = suspectScaleWarning(*out);
  if (so.choice == ScaleChoice::AsDrawn && so.refuseSuspect && suspect) {
    char factor[32] = "";
    if (suspect->suggestedFactor) snprintf(factor, sizeof factor, " (suggested scale factor %.2f)", *suspect->suggestedFactor);
    std::string m = suspect->message;
    if (!m.empty() && m.back() == '.') m.pop_back();
    return Status::error(StatusCode::SuspectScale, m + factor + "; choose a scale to fit it");
  }
  return Status::success();
}

nlohmann::json chairReportJson(const ChairAnalysis& a, const std::string& fileName) {
  using nlohmann::json;
  json j;
  j["file"] = fileName;
  j["labelsFrom"] = labelSourceName(a.labelsFrom);
  j["forward"] = vec3Json(a.forward);
  json seats = json::array();
  for (const auto& s : a.seats) {
    const auto& p = s.parameters;
    json dp;
    dp["seatHeight_m"] = std::round(double(p.seatHeight_m) * 1e4) / 1e4;
    dp["seatWidth_m"] = std::round(double(p.seatWidth_m) * 1e4) / 1e4;
    dp["seatDepth_m"] = std::round(double(p.seatDepth_m) * 1e4) / 1e4;
    dp["seatAngle_deg"] = std::round(double(p.seatAngle_deg) * 100) / 100;
    dp["seatToBackAngle_deg"] = optJson(p.seatToBackAngle_deg, 100);
    dp["backrestTop_m"] = optJson(p.backrestTop_m);
    dp["lumbarHeight_m"] = optJson(p.lumbarHeight_m);
    dp["armrestHeight_m"] = optJson(p.armrestHeight_m);
    seats.push_back({{"centre", vec3Json(s.centre)},
                     {"frontPoint", vec3Json(s.frontPoint)},
                     {"referencePoint", vec3Json(s.referencePoint)},
                     {"designParameters", dp}});
  }
  j["seats"] = seats;
  j["seatCount"] = a.seats.size();
  size_t counts[4] = {0, 0, 0, 0};
  for (Part p : a.triangleParts) {
    const std::string g = partGroupName(p);
    counts[g == "seat" ? 0 : g == "back" ? 1 : g == "arm" ? 2 : 3]++;
  }
  j["parts"] = {{"seat", counts[0]}, {"back", counts[1]}, {"arm", counts[2]}, {"other", counts[3]}};
  j["size_m"] = vec3Json(a.bounds.size());
  j["triangles"] = a.scene.mesh.triangleCount();
  j["upholstered"] = a.upholstered;
  j["upholsteredFrom"] = a.upholsteredFrom.empty() ? json(nullptr) : json(a.upholsteredFrom);
  json warnings = json::array();
  for (const auto& w : a.warnings) {
    json wj = {{"code", w.code}, {"message", w.message}};
    if (w.suggestedFactor) wj["suggestedFactor"] = std::round(double(*w.suggestedFactor) * 100) / 100;
    warnings.push_back(wj);
  }
  j["warnings"] = warnings;
  j["scale"] = {{"factor", std::round(double(a.scale.factor) * 1e4) / 1e4},
                {"from", scaleChoiceName(a.scale.from)},
                {"seatHeightAsDrawn_m", std::round(double(a.scale.seatHeightAsDrawn_m) * 1e4) / 1e4}};
  auto ms = [](double v) { return std::round(v * 100) / 100; };
  j["timings_ms"] = {{"load", ms(a.loadMs)}, {"segment", ms(a.segmentMs)}, {"measure", ms(a.measureMs)},
                     {"total", ms(a.loadMs + a.segmentMs + a.measureMs)}};
  return j;
}

}  // namespace chairfit
