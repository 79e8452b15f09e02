// The only file that knows about emscripten: embind wrappers around the core's free functions.
// Inputs arrive as Uint8Array (copied once into the wasm heap); outputs leave as plain JS objects holding
// typed-array copies, so no heap view outlives a call (memory growth may detach them).
#include <emscripten/bind.h>
#include <emscripten/heap.h>
#include <emscripten/val.h>
#include <malloc.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include "chairfit/avatar/avatar_import.h"
#include "chairfit/avatar/avatar_report.h"
#include "chairfit/body/body_calibration.h"
#include "chairfit/chair/chair_analysis.h"
#include "chairfit/chair/chair_generator.h"
#include "chairfit/chair/seat_height.h"
#include "chairfit/core/bvh.h"
#include "chairfit/furniture/furniture_analysis.h"
#include "chairfit/rating/adjustable_seat.h"
#include "chairfit/rating/chair_trial.h"
#include "chairfit/rating/design_search.h"
#include "chairfit/rating/ergonomic_rating.h"
#include "chairfit/fit/fit_report.h"
#include "chairfit/io/glb_writer.h"
#include "chairfit/fit/sitting_pose.h"

using emscripten::val;
using namespace chairfit;

namespace {

std::vector<uint8_t> bytesFrom(const val& array) { return emscripten::convertJSArrayToNumberVector<uint8_t>(array); }

template <typename T>
val typedCopy(const char* ctor, const T* data, size_t n) {
  return val::global(ctor).new_(emscripten::typed_memory_view(n, data));
}

val errorResult(const Status& s) {
  val r = val::object();
  r.set("ok", false);
  r.set("code", std::string(statusCodeName(s.code)));
  r.set("error", s.message);
  return r;
}

nlohmann::json vec3Json(const glm::vec3& v) { return {v.x, v.y, v.z}; }

nlohmann::json expectedParametersToJson(const ExpectedParameters& e) {
  auto orNull = [](bool has, float v) { return has ? nlohmann::json(v) : nlohmann::json(nullptr); };
  nlohmann::json seats = nlohmann::json::array();
  for (size_t i = 0; i < e.seatCentres.size(); ++i) {
    nlohmann::json s = {{"centre", vec3Json(e.seatCentres[i])}};
    if (i < e.seatFrontPoints.size()) s["frontPoint"] = vec3Json(e.seatFrontPoints[i]);
    if (i < e.seatReferencePoints.size()) s["referencePoint"] = vec3Json(e.seatReferencePoints[i]);
    seats.push_back(s);
  }
  return {{"seatHeight_m", e.seatHeight_m}, {"seatWidth_m", e.seatWidth_m}, {"seatDepth_m", e.seatDepth_m},
          {"seatAngle_deg", e.seatAngle_deg}, {"seatToBackAngle_deg", orNull(e.hasBack, e.seatToBackAngle_deg)},
          {"backrestTop_m", orNull(e.hasBack, e.backrestTop_m)}, {"lumbarHeight_m", orNull(e.hasLumbar, e.lumbarHeight_m)},
          {"armrestHeight_m", orNull(e.hasArms, e.armrestHeight_m)}, {"seatCount", e.seatCount}, {"seats", seats}};
}

ExternalFiles externalsFrom(const val& externals) {
  ExternalFiles files;
  if (externals.isUndefined() || externals.isNull()) return files;
  val keys = val::global("Object").call<val>("keys", externals);
  const int n = keys["length"].as<int>();
  for (int i = 0; i < n; ++i) {
    const std::string key = keys[i].as<std::string>();
    files[key] = bytesFrom(externals[key]);
  }
  return files;
}

// A call's options: the JSON object `text` (empty: {}), or InvalidInput "<what> options: bad JSON".
Status optionsFromJson(const std::string& text, const char* what, nlohmann::json* out) {
  *out = nlohmann::json::parse(text.empty() ? "{}" : text, nullptr, false);
  return out->is_object() ? Status::success() : Status::error(StatusCode::InvalidInput, std::string(what) + " options: bad JSON");
}

// The chair analysis options a call's JSON options name: {scale?: number | "auto", realSeatHeight_m?,
// requireScale?} (see scaleOptionsFromJson) and variant?: string | number (KHR_materials_variants).
Status chairOptionsFrom(const nlohmann::json& oj, ChairAnalysisOptions* out) {
  *out = ChairAnalysisOptions{};
  Status s = scaleOptionsFromJson(oj, &out->scale);
  return s.ok() ? variantOptionFromJson(oj, out) : s;
}

// analyseChair(bytes: Uint8Array, fileName: string, externals: {uri: Uint8Array}, optionsJson: string)
//   options: {scale?: number | "auto", realSeatHeight_m?, requireScale?, variant?: name | index}
//   -> {ok, report: string(JSON), positions: Float32Array, indices: Uint32Array, parts: Uint8Array}
//    | {ok: false, code, error}
val analyseChairJs(val bytes, std::string fileName, val externals, std::string optionsJson) {
  nlohmann::json oj;
  ChairAnalysisOptions options;
  Status s = optionsFromJson(optionsJson, "chair", &oj);
  if (s.ok()) s = chairOptionsFrom(oj, &options);
  if (!s.ok()) return errorResult(s);
  const std::vector<uint8_t> data = bytesFrom(bytes);
  ChairAnalysis analysis;
  s = analyseChair(data.data(), data.size(), externalsFrom(externals), options, &analysis);
  if (!s.ok()) return errorResult(s);
  val r = val::object();
  r.set("ok", true);
  r.set("report", chairReportJson(analysis, fileName).dump());
  const auto& mesh = analysis.scene.mesh;
  r.set("positions", typedCopy("Float32Array", reinterpret_cast<const float*>(mesh.positions.data()), mesh.positions.size() * 3));
  r.set("indices", typedCopy("Uint32Array", mesh.indices.data(), mesh.indices.size()));
  r.set("parts", typedCopy("Uint8Array", reinterpret_cast<const uint8_t*>(analysis.triangleParts.data()), analysis.triangleParts.size()));
  return r;
}

// analyseFurniture(bytes: Uint8Array, fileName: string, externals: {uri: Uint8Array}, optionsJson: string)
//   options: {scale?: number | "auto"} -> {ok, report: string(JSON)} | {ok: false, code, error}
val analyseFurnitureJs(val bytes, std::string fileName, val externals, std::string optionsJson) {
  nlohmann::json oj;
  FurnitureOptions options;
  Status s = optionsFromJson(optionsJson, "furniture", &oj);
  if (s.ok()) s = furnitureOptionsFromJson(oj, &options);
  if (!s.ok()) return errorResult(s);
  const std::vector<uint8_t> data = bytesFrom(bytes);
  FurnitureAnalysis analysis;
  s = analyseFurniture(data.data(), data.size(), externalsFrom(externals), options, &analysis);
  if (!s.ok()) return errorResult(s);
  val r = val::object();
  r.set("ok", true);
  r.set("report", furnitureReportJson(analysis, fileName).dump());
  return r;
}

// externalBufferUris(bytes) -> string[] of the non-data: buffer URIs a .gltf names.
val externalBufferUrisJs(val bytes) {
  const std::vector<uint8_t> data = bytesFrom(bytes);
  val out = val::array();
  for (const auto& u : externalBufferUris(data.data(), data.size())) out.call<void>("push", u);
  return out;
}

// generateChair(designJson: string, writeOptionsJson: string)
//   -> {ok, glb: Uint8Array, design: string(JSON), expected: string(JSON)} | {ok: false, code, error}
val generateChairJs(std::string designJson, std::string optionsJson) {
  auto dj = nlohmann::json::parse(designJson, nullptr, false);
  auto oj = nlohmann::json::parse(optionsJson.empty() ? "{}" : optionsJson, nullptr, false);
  if (dj.is_discarded() || oj.is_discarded() || !oj.is_object())
    return errorResult(Status::error(StatusCode::InvalidInput, "chair design: bad JSON"));
  ChairDesign design;
  Status s = chairDesignFromJson(dj, &design);
  if (!s.ok()) return errorResult(s);
  GeneratedChair chair;
  s = generateChair(design, &chair);
  if (!s.ok()) return errorResult(s);
  GlbWriteOptions wo;
  wo.labelled = oj.value("labelled", true);
  wo.zUpRoot = oj.value("zUpRoot", false);
  wo.centimetres = oj.value("centimetres", false);
  wo.useMatrix = oj.value("useMatrix", false);
  std::vector<uint8_t> glb;
  s = writeChairGlb(chair, wo, &glb);
  if (!s.ok()) return errorResult(s);
  val r = val::object();
  r.set("ok", true);
  r.set("glb", typedCopy("Uint8Array", glb.data(), glb.size()));
  r.set("design", chairDesignToJson(design).dump());
  r.set("expected", expectedParametersToJson(expectedParameters(design)).dump());
  r.set("triangles", static_cast<double>(chair.mesh.mesh.triangleCount()));
  return r;
}

// defaultChairDesign(kind: string) -> string(JSON) | "" for an unknown kind
std::string defaultChairDesignJs(std::string kind) {
  ChairKind k;
  if (!parseChairKind(kind, &k)) return "";
  return chairDesignToJson(defaultDesign(k)).dump();
}

// {ok, report: string(JSON), glb: Uint8Array} for an avatar: the skinned GLB in its rest pose.
val avatarResult(const Avatar& avatar, const nlohmann::json& report) {
  std::vector<uint8_t> glb;
  Status s = writeAvatarGlb(avatar, nullptr, glm::vec3(0), &glb);
  if (!s.ok()) return errorResult(s);
  val r = val::object();
  r.set("ok", true);
  r.set("report", report.dump());
  r.set("glb", typedCopy("Uint8Array", glb.data(), glb.size()));
  return r;
}

// Body data (the pack and the calibration) stay loaded between calls: parsing the pack takes ~15 ms.
struct BodyData {
  BodyPack pack;
  BodyCalibration calibration;
  bool loaded = false;
};
BodyData& bodyData() {
  static BodyData data;
  return data;
}

// loadBodyData(pack: Uint8Array, calibrationJson: string) -> {ok} | {ok: false, code, error}
val loadBodyDataJs(val packBytes, std::string calibrationJson) {
  const std::vector<uint8_t> bytes = bytesFrom(packBytes);
  BodyData& d = bodyData();
  d.loaded = false;
  Status s = parseBodyPack(bytes.data(), bytes.size(), &d.pack);
  if (!s.ok()) return errorResult(s);
  const auto j = nlohmann::json::parse(calibrationJson, nullptr, false);
  if (j.is_discarded()) return errorResult(Status::error(StatusCode::InvalidInput, "body calibration: bad JSON"));
  s = parseBodyCalibration(j, &d.calibration);
  if (!s.ok()) return errorResult(s);
  d.loaded = true;
  val r = val::object();
  r.set("ok", true);
  return r;
}

// buildBody(paramsJson: string) -> {ok, report: string(JSON), glb: Uint8Array} | {ok: false, code, error}
// params: {sex, stature_m, mass_kg, age_years?, poplitealHeight_m?, buttockPoplitealLength_m?,
//          hipBreadthSitting_m?, elbowRestHeight_m?}
val buildBodyJs(std::string paramsJson) {
  BodyData& d = bodyData();
  if (!d.loaded) return errorResult(Status::error(StatusCode::InvalidInput, "body: the body data is not loaded"));
  BodyParams params;
  Status s = bodyParamsFromJson(nlohmann::json::parse(paramsJson, nullptr, false), &params);
  if (!s.ok()) return errorResult(s);
  const auto t0 = std::chrono::steady_clock::now();
  Avatar avatar;
  s = buildCalibratedBody(d.pack, d.calibration, params, &avatar);
  if (!s.ok()) return errorResult(s);
  const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  nlohmann::json report = avatarReportJson(avatar);
  report["timings_ms"] = {{"build", std::round(ms * 100) / 100}};
  return avatarResult(avatar, report);
}

// importAvatar(bytes, fileName, externals, stature_m) -> {ok, report, glb} | {ok: false, code, error}
// (stature_m 0 = unknown)
val importAvatarJs(val bytes, std::string fileName, val externals, double stature) {
  const std::vector<uint8_t> data = bytesFrom(bytes);
  AvatarImportOptions options;
  options.stature_m = float(stature);
  const auto t0 = std::chrono::steady_clock::now();
  Avatar avatar;
  Status s = importAvatar(data.data(), data.size(), externalsFrom(externals), options, &avatar);
  if (!s.ok()) return errorResult(s);
  const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  nlohmann::json report = avatarReportJson(avatar);
  report["file"] = fileName;
  report["timings_ms"] = {{"import", std::round(ms * 100) / 100}};
  return avatarResult(avatar, report);
}

// blendBodyOnly(paramsJson) -> milliseconds: the blend and the stature/mass solve alone (no calibration,
// no measurement, no GLB), for `npm run bench`; -1 on failure.
double blendBodyOnlyJs(std::string paramsJson) {
  BodyData& d = bodyData();
  BodyParams params;
  if (!d.loaded || !bodyParamsFromJson(nlohmann::json::parse(paramsJson, nullptr, false), &params).ok()) return -1;
  const auto t0 = std::chrono::steady_clock::now();
  Avatar avatar;
  if (!buildParametricBody(d.pack, params, &avatar).ok()) return -1;
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

// The try-on options shared by fitChair and tryOn: {seat?, material?, deform? (default true), solver?
// "static" | "midpoint", load? "contact" | "paper", optimizer? "hill-climbing" (default) | "pattern-search",
// units? "metric" (default) | "imperial": the rating's sentences}.
Status trialOptionsFromJson(const nlohmann::json& oj, TrialOptions* options) {
  if (oj.contains("seat")) {
    if (!oj["seat"].is_number_integer() || oj["seat"].get<long long>() < 0)
      return Status::error(StatusCode::InvalidInput, "--seat must be a seat number from 0");
    options->fit.seatIndex = size_t(oj["seat"].get<long long>());
  }
  if (oj.contains("material")) {
    if (!oj["material"].is_string() || !findSeatMaterial(oj["material"].get<std::string>())) {
      std::string names;
      for (const auto& m : seatMaterials()) names += (names.empty() ? "" : ", ") + m.name;
      return Status::error(StatusCode::InvalidInput, "--material must be one of " + names);
    }
    options->deformation.material = oj["material"].get<std::string>();
  }
  if (oj.contains("optimizer") &&
      (!oj["optimizer"].is_string() || !parseFitOptimizer(oj["optimizer"].get<std::string>(), &options->fit.optimizer)))
    return Status::error(StatusCode::InvalidInput, "--optimizer must be hill-climbing or pattern-search");
  if (oj.contains("units") && (!oj["units"].is_string() || !parseUnitSystem(oj["units"].get<std::string>(), &options->rating.units)))
    return Status::error(StatusCode::InvalidInput, "--units must be metric or imperial");
  options->deform = oj.value("deform", true);
  if (oj.value("solver", std::string("static")) == "midpoint") options->deformation.solver = DeformationSolver::MidpointDynamic;
  if (oj.value("load", std::string("contact")) == "paper") options->deformation.load = LoadModel::Paper;
  return Status::success();
}

// An adjustable seat: a given setting ("seatHeight_m"), or the setting best for this body within the product's
// range ("seatHeightRange_m": [lo, hi], rated as bestSeatHeight chooses), applied to *chair; *setting says which
// ({seatHeight_m, range_m, chosen}) and stays null when the options ask for neither.
Status seatSettingFromJson(const nlohmann::json& oj, const Avatar& avatar, size_t seatIndex, const std::string& chairFile,
                           ChairAnalysis* chair, nlohmann::json* setting) {
  if (!oj.contains("seatHeight_m") && !oj.contains("seatHeightRange_m")) return Status::success();
  float height = 0;
  if (oj.contains("seatHeightRange_m")) {
    const auto& r = oj["seatHeightRange_m"];
    if (!r.is_array() || r.size() != 2 || !r[0].is_number() || !r[1].is_number() || !(r[0].get<double>() > 0) ||
        !(r[1].get<double>() >= r[0].get<double>()))
      return Status::error(StatusCode::InvalidInput, "seatHeightRange_m must be two heights in metres, low to high");
    height = bestSeatHeight(avatar, r[0].get<float>(), r[1].get<float>());
    *setting = {{"seatHeight_m", std::round(double(height) * 1e4) / 1e4}, {"range_m", {r[0].get<double>(), r[1].get<double>()}},
                {"chosen", "best for the body: (popliteal height + 2.5 cm) x (cos 30 + cos 5) / 2, within the range (Parcells et al. 1999)"}};
  } else {
    if (!oj["seatHeight_m"].is_number()) return Status::error(StatusCode::InvalidInput, "seatHeight_m must be a number");
    height = oj["seatHeight_m"].get<float>();
    *setting = {{"seatHeight_m", oj["seatHeight_m"].get<double>()}, {"range_m", nullptr}, {"chosen", "given"}};
  }
  Status s = setSeatHeight(chair, seatIndex, height);
  return s.ok() ? s : Status::error(s.code, chairFile + ": " + s.message);
}

// What a try-on hands back besides its report; each costs a copy (or a GLB write), so only on request.
struct TrialOutputs {
  bool posedGlb = false;       // the seated, skinned body as GLB
  bool chairMesh = false;      // the (deformed) chair's positions, indices, parts and kPa per vertex
  bool bodyPressure = false;   // kPa per body vertex
  bool pressureMap = false;    // the --pressure-map JSON
};

double msBetween(std::chrono::steady_clock::time_point a, std::chrono::steady_clock::time_point b) {
  return std::round(std::chrono::duration<double, std::milli>(b - a).count() * 100) / 100;
}

// {ok, report, glb?, positions?/indices?/parts?/chairPressure?, bodyPressure?, pressureMap?} for a trial.
val trialResult(const ChairAnalysis& chair, const std::string& chairFile, const Avatar& avatar, const ChairTrial& trial,
                const TrialOptions& options, const TrialOutputs& outputs, nlohmann::json timings,
                const nlohmann::json& setting = nullptr) {
  const auto t0 = std::chrono::steady_clock::now();
  val r = val::object();
  r.set("ok", true);
  if (outputs.posedGlb) {
    std::vector<uint8_t> glb;
    Status s = writeAvatarGlb(avatar, &trial.fit.pose.local, trial.fit.pose.rootTranslation, &glb);
    if (!s.ok()) return errorResult(s);
    r.set("glb", typedCopy("Uint8Array", glb.data(), glb.size()));
  }
  if (outputs.chairMesh) {
    std::vector<glm::vec3> positions = chair.scene.mesh.positions;
    if (trial.deformed)
      for (size_t i = 0; i < positions.size() && i < trial.deformation.deformedChair.positions.size(); ++i)
        positions[i] = trial.scene.frame.toWorld(trial.deformation.deformedChair.positions[i]);
    r.set("positions", typedCopy("Float32Array", reinterpret_cast<const float*>(positions.data()), positions.size() * 3));
    r.set("indices", typedCopy("Uint32Array", chair.scene.mesh.indices.data(), chair.scene.mesh.indices.size()));
    r.set("parts", typedCopy("Uint8Array", reinterpret_cast<const uint8_t*>(chair.triangleParts.data()), chair.triangleParts.size()));
    if (trial.deformed) {
      const auto& cp = trial.deformation.chairVertexPressure_kPa;
      r.set("chairPressure", typedCopy("Float32Array", cp.data(), cp.size()));
    }
  }
  if (outputs.bodyPressure && trial.deformed) {
    const auto& bp = trial.deformation.bodyVertexPressure_kPa;
    r.set("bodyPressure", typedCopy("Float32Array", bp.data(), bp.size()));
  }
  if (outputs.pressureMap && trial.deformed) r.set("pressureMap", pressureMapJson(trial).dump());
  nlohmann::json report = trialReportJson(chair, chairFile, avatar, trial, options);
  if (!setting.is_null()) report["setting"] = setting;
  for (const auto& [k, v] : timings.items()) report["timings_ms"][k] = v;
  report["timings_ms"]["all"] = timings.value("all", 0.0) + msBetween(t0, std::chrono::steady_clock::now());
  r.set("report", report.dump());
  return r;
}

// fitChair(chairBytes, chairFile, chairExternals, body, optionsJson)
//   body: {params: string(JSON)} for a body from measurements, or {bytes, fileName, externals, stature_m}
//   for the user's avatar file; options: trialOptionsFromJson's, seatSettingFromJson's, pressureMap?
//   (default false) and the chair's scale: scale? number | "auto", realSeatHeight_m?, requireScale? (as for
//   analyseChair)
//   -> {ok, report: string(JSON: chair, avatar, pose, pressure, scores, timings_ms), glb: Uint8Array (posed,
//       skinned), positions/indices/parts of the (deformed) chair, chairPressure: Float32Array (kPa per
//       chair vertex), bodyPressure: Float32Array (kPa per body vertex), pressureMap?: string(JSON)}
//    | {ok: false, code, error}
val fitChairJs(val chairBytes, std::string chairFile, val chairExternals, val body, std::string optionsJson) {
  const auto t0 = std::chrono::steady_clock::now();
  nlohmann::json oj;
  if (Status so = optionsFromJson(optionsJson, "fit", &oj); !so.ok()) return errorResult(so);
  TrialOptions options;
  Status s = trialOptionsFromJson(oj, &options);
  if (!s.ok()) return errorResult(s);
  ChairAnalysisOptions chairOptions;
  s = chairOptionsFrom(oj, &chairOptions);
  if (!s.ok()) return errorResult(s);
  const std::vector<uint8_t> data = bytesFrom(chairBytes);
  ChairAnalysis chair;
  s = analyseChair(data.data(), data.size(), externalsFrom(chairExternals), chairOptions, &chair);
  if (!s.ok()) return errorResult(Status::error(s.code, chairFile + ": " + s.message));
  Avatar avatar;
  if (body["params"].isString()) {
    BodyData& d = bodyData();
    if (!d.loaded) return errorResult(Status::error(StatusCode::InvalidInput, "body: the body data is not loaded"));
    BodyParams params;
    s = bodyParamsFromJson(nlohmann::json::parse(body["params"].as<std::string>(), nullptr, false), &params);
    if (s.ok()) s = buildCalibratedBody(d.pack, d.calibration, params, &avatar);
    if (!s.ok()) return errorResult(s);
  } else {
    const std::vector<uint8_t> bytes = bytesFrom(body["bytes"]);
    AvatarImportOptions ao;
    ao.stature_m = body["stature_m"].isNumber() ? float(body["stature_m"].as<double>()) : 0.0f;
    const std::string name = body["fileName"].isString() ? body["fileName"].as<std::string>() : "avatar";
    s = importAvatar(bytes.data(), bytes.size(), externalsFrom(body["externals"]), ao, &avatar);
    if (!s.ok()) return errorResult(Status::error(s.code, name + ": " + s.message));
  }
  nlohmann::json setting;
  s = seatSettingFromJson(oj, avatar, options.fit.seatIndex, chairFile, &chair, &setting);
  if (!s.ok()) return errorResult(s);
  const auto t1 = std::chrono::steady_clock::now();
  ChairTrial trial;
  s = tryChair(chair, avatar, nullptr, options, &trial);
  if (!s.ok()) return errorResult(s);
  TrialOutputs outputs;
  outputs.posedGlb = outputs.chairMesh = outputs.bodyPressure = true;
  outputs.pressureMap = oj.value("pressureMap", false);
  return trialResult(chair, chairFile, avatar, trial, options, outputs,
                     {{"chairAndBody", msBetween(t0, t1)}, {"all", msBetween(t0, std::chrono::steady_clock::now())}}, setting);
}

// ---- Handles: an analysed chair and a built body kept in the wasm heap (analyse once, fit many). JS owns
// each handle and frees it with delete() (wasm/js/chairfit.js wraps that as dispose()).

// An analysed chair (chair_analysis.h): what fitChair would analyse again on every call.
class ChairHandle {
 public:
  ChairHandle(ChairAnalysis analysis, std::string fileName) : analysis_(std::move(analysis)), fileName_(std::move(fileName)) {}
  const ChairAnalysis& analysis() const { return analysis_; }
  const std::string& fileName() const { return fileName_; }
  // The `chairfit chair --json` report.
  std::string report() const { return chairReportJson(analysis_, fileName_).dump(); }
  int seatCount() const { return int(analysis_.seats.size()); }
  int triangleCount() const { return int(analysis_.scene.mesh.triangleCount()); }
  // Copies of the chair's mesh: {positions: Float32Array, indices: Uint32Array, parts: Uint8Array}.
  val mesh() const {
    const auto& m = analysis_.scene.mesh;
    val r = val::object();
    r.set("positions", typedCopy("Float32Array", reinterpret_cast<const float*>(m.positions.data()), m.positions.size() * 3));
    r.set("indices", typedCopy("Uint32Array", m.indices.data(), m.indices.size()));
    r.set("parts", typedCopy("Uint8Array", reinterpret_cast<const uint8_t*>(analysis_.triangleParts.data()), analysis_.triangleParts.size()));
    return r;
  }

 private:
  ChairAnalysis analysis_;
  std::string fileName_;
};

// A built body (parametric, rigged or scan; avatar.h) and, once it has been fitted, its skinner (the
// optimised centres of rotation, built on the first try-on and kept).
class BodyHandle {
 public:
  BodyHandle(Avatar avatar, nlohmann::json reportExtra) : avatar_(std::move(avatar)), reportExtra_(std::move(reportExtra)) {}
  const Avatar& avatar() const { return avatar_; }
  // The `chairfit avatar --json` report.
  std::string report() const {
    nlohmann::json r = avatarReportJson(avatar_);
    for (const auto& [k, v] : reportExtra_.items()) r[k] = v;
    return r.dump();
  }
  int vertexCount() const { return int(avatar_.mesh.vertexCount()); }
  // The skinned GLB in its rest pose: {ok, glb} | {ok: false, code, error}.
  val restGlb() const {
    std::vector<uint8_t> glb;
    Status s = writeAvatarGlb(avatar_, nullptr, glm::vec3(0), &glb);
    if (!s.ok()) return errorResult(s);
    val r = val::object();
    r.set("ok", true);
    r.set("glb", typedCopy("Uint8Array", glb.data(), glb.size()));
    return r;
  }
  Status skinner(const Skinner** out) {
    if (!skinner_) {
      auto built = std::make_unique<Skinner>();
      Status s = built->build(avatar_.mesh, avatar_.joints, avatar_.skin);
      if (!s.ok()) return s;
      skinner_ = std::move(built);
    }
    *out = skinner_.get();
    return Status::success();
  }

 private:
  Avatar avatar_;
  nlohmann::json reportExtra_;
  std::unique_ptr<Skinner> skinner_;
};

val handleResult(val handle) {
  val r = val::object();
  r.set("ok", true);
  r.set("handle", handle);
  return r;
}

// analyseChairHandle(bytes, fileName, externals, optionsJson) -> {ok, handle: ChairHandle} | {ok: false, code,
// error}; options as analyseChair's (the chair's scale).
val analyseChairHandleJs(val bytes, std::string fileName, val externals, std::string optionsJson) {
  nlohmann::json oj;
  ChairAnalysisOptions options;
  Status s = optionsFromJson(optionsJson, "chair", &oj);
  if (s.ok()) s = chairOptionsFrom(oj, &options);
  if (!s.ok()) return errorResult(s);
  const std::vector<uint8_t> data = bytesFrom(bytes);
  ChairAnalysis analysis;
  s = analyseChair(data.data(), data.size(), externalsFrom(externals), options, &analysis);
  if (!s.ok()) return errorResult(Status::error(s.code, fileName + ": " + s.message));
  return handleResult(val(std::make_unique<ChairHandle>(std::move(analysis), std::move(fileName))));
}

// buildBodyHandle(paramsJson) -> {ok, handle: BodyHandle} | {ok: false, code, error}; params as buildBody's.
val buildBodyHandleJs(std::string paramsJson) {
  BodyData& d = bodyData();
  if (!d.loaded) return errorResult(Status::error(StatusCode::InvalidInput, "body: the body data is not loaded"));
  BodyParams params;
  Status s = bodyParamsFromJson(nlohmann::json::parse(paramsJson, nullptr, false), &params);
  if (!s.ok()) return errorResult(s);
  const auto t0 = std::chrono::steady_clock::now();
  Avatar avatar;
  s = buildCalibratedBody(d.pack, d.calibration, params, &avatar);
  if (!s.ok()) return errorResult(s);
  nlohmann::json extra = {{"timings_ms", {{"build", msBetween(t0, std::chrono::steady_clock::now())}}}};
  return handleResult(val(std::make_unique<BodyHandle>(std::move(avatar), std::move(extra))));
}

// importAvatarHandle(bytes, fileName, externals, stature_m) -> {ok, handle: BodyHandle} | {ok: false, code, error}
val importAvatarHandleJs(val bytes, std::string fileName, val externals, double stature) {
  const std::vector<uint8_t> data = bytesFrom(bytes);
  AvatarImportOptions options;
  options.stature_m = float(stature);
  const auto t0 = std::chrono::steady_clock::now();
  Avatar avatar;
  Status s = importAvatar(data.data(), data.size(), externalsFrom(externals), options, &avatar);
  if (!s.ok()) return errorResult(Status::error(s.code, fileName + ": " + s.message));
  nlohmann::json extra = {{"file", fileName}, {"timings_ms", {{"import", msBetween(t0, std::chrono::steady_clock::now())}}}};
  return handleResult(val(std::make_unique<BodyHandle>(std::move(avatar), std::move(extra))));
}

// tryOn(chair: ChairHandle, body: BodyHandle, optionsJson): the try-on of fitChair on handles. options:
// trialOptionsFromJson's, seatSettingFromJson's and the outputs wanted, each default false: posedGlb, chairMesh,
// bodyPressure, pressureMap -> {ok, report, ...the outputs asked for} | {ok: false, code, error}
val tryOnJs(const ChairHandle& chair, BodyHandle& body, std::string optionsJson) {
  const auto t0 = std::chrono::steady_clock::now();
  nlohmann::json oj;
  if (Status so = optionsFromJson(optionsJson, "try-on", &oj); !so.ok()) return errorResult(so);
  TrialOptions options;
  Status s = trialOptionsFromJson(oj, &options);
  if (!s.ok()) return errorResult(s);
  TrialOutputs outputs;
  outputs.posedGlb = oj.value("posedGlb", false);
  outputs.chairMesh = oj.value("chairMesh", false);
  outputs.bodyPressure = oj.value("bodyPressure", false);
  outputs.pressureMap = oj.value("pressureMap", false);
  const Skinner* skinner = nullptr;
  s = body.skinner(&skinner);
  if (!s.ok()) return errorResult(s);
  // An adjustable seat moves the chair's parts: that try-on works on a copy (the handle stays as analysed).
  std::unique_ptr<ChairAnalysis> adjusted;
  nlohmann::json setting;
  if (oj.contains("seatHeight_m") || oj.contains("seatHeightRange_m")) {
    adjusted = std::make_unique<ChairAnalysis>(chair.analysis());
    s = seatSettingFromJson(oj, body.avatar(), options.fit.seatIndex, chair.fileName(), adjusted.get(), &setting);
    if (!s.ok()) return errorResult(s);
  }
  const ChairAnalysis& analysis = adjusted ? *adjusted : chair.analysis();
  ChairTrial trial;
  s = tryChair(analysis, body.avatar(), skinner, options, &trial);
  if (!s.ok()) return errorResult(s);
  return trialResult(analysis, chair.fileName(), body.avatar(), trial, options, outputs,
                     {{"all", msBetween(t0, std::chrono::steady_clock::now())}}, setting);
}

// heapStats() -> {usedBytes: bytes malloc holds now, heapBytes: the wasm memory's size}: for the tests that
// check a loop of create / dispose frees what it allocates.
val heapStatsJs() {
  const struct mallinfo mi = mallinfo();
  val r = val::object();
  r.set("usedBytes", double(mi.uordblks));
  r.set("heapBytes", double(emscripten_get_heap_size()));
  return r;
}

// suggestDesign(designJson, bodiesJson, optionsJson): bodies = [{sex, stature_m, mass_kg, ...}, ...];
// options {maxEvaluations?} -> {ok, result: string(JSON: designSearchJson)} | {ok: false, code, error}
val suggestDesignJs(std::string designJson, std::string bodiesJson, std::string optionsJson) {
  BodyData& d = bodyData();
  if (!d.loaded) return errorResult(Status::error(StatusCode::InvalidInput, "body: the body data is not loaded"));
  ChairDesign design;
  Status s = chairDesignFromJson(nlohmann::json::parse(designJson, nullptr, false), &design);
  if (!s.ok()) return errorResult(s);
  const auto bj = nlohmann::json::parse(bodiesJson, nullptr, false);
  if (!bj.is_array() || bj.empty() || bj.size() > 8)
    return errorResult(Status::error(StatusCode::InvalidInput, "design search: give 1 to 8 bodies"));
  std::vector<Avatar> avatars(bj.size());
  std::vector<const Avatar*> bodies;
  for (size_t i = 0; i < bj.size(); ++i) {
    BodyParams params;
    s = bodyParamsFromJson(bj[i], &params);
    if (s.ok()) s = buildCalibratedBody(d.pack, d.calibration, params, &avatars[i]);
    if (!s.ok()) return errorResult(s);
    bodies.push_back(&avatars[i]);
  }
  const auto oj = nlohmann::json::parse(optionsJson.empty() ? "{}" : optionsJson, nullptr, false);
  DesignSearchOptions o;
  if (oj.is_object() && oj.contains("maxEvaluations") && oj["maxEvaluations"].is_number_integer())
    o.maxEvaluations = std::max(1, std::min(200, oj["maxEvaluations"].get<int>()));
  DesignSearchResult result;
  s = suggestDesign(design, bodies, o, &result);
  if (!s.ok()) return errorResult(s);
  val r = val::object();
  r.set("ok", true);
  r.set("result", designSearchJson(result).dump());
  return r;
}

// kendallTau(aJson, bJson): two JSON arrays of numbers -> tau-b.
double kendallTauJs(std::string a, std::string b) {
  const auto ja = nlohmann::json::parse(a, nullptr, false), jb = nlohmann::json::parse(b, nullptr, false);
  std::vector<double> va, vb;
  if (ja.is_array())
    for (const auto& v : ja) va.push_back(v.is_number() ? v.get<double>() : 0.0);
  if (jb.is_array())
    for (const auto& v : jb) vb.push_back(v.is_number() ? v.get<double>() : 0.0);
  return kendallTau(va, vb);
}

// fitTimed(chairBytes, paramsJson, runs, optimizer) -> median milliseconds of fitSittingPose alone (chair
// analysed and body built once; optimizer "hill-climbing" or "pattern-search"), for `npm run bench`; -1 on
// failure.
double fitTimedJs(val chairBytes, std::string paramsJson, int runs, std::string optimizerName) {
  FitOptions options;
  if (!parseFitOptimizer(optimizerName, &options.optimizer)) return -1;
  const std::vector<uint8_t> data = bytesFrom(chairBytes);
  ChairAnalysis chair;
  BodyData& d = bodyData();
  BodyParams params;
  Avatar avatar;
  if (!d.loaded || !analyseChair(data.data(), data.size(), {}, ChairAnalysisOptions{}, &chair).ok() ||
      !bodyParamsFromJson(nlohmann::json::parse(paramsJson, nullptr, false), &params).ok() ||
      !buildCalibratedBody(d.pack, d.calibration, params, &avatar).ok())
    return -1;
  Skinner skinner;
  if (!skinner.build(avatar.mesh, avatar.joints, avatar.skin).ok()) return -1;
  std::vector<double> ms;
  for (int i = 0; i < std::max(1, runs) + 1; ++i) {
    const auto t0 = std::chrono::steady_clock::now();
    FitResult fit;
    if (!fitSittingPose(chair, avatar, &skinner, options, &fit).ok()) return -1;
    if (i > 0) ms.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
  }
  std::sort(ms.begin(), ms.end());
  return ms[ms.size() / 2];
}

// mpjpe(jointsA, jointsB): JSON objects {joint: [x,y,z]} with the 18 joints -> metres, or -1 when a joint is missing.
double mpjpeJs(std::string a, std::string b) {
  const auto ja = nlohmann::json::parse(a, nullptr, false), jb = nlohmann::json::parse(b, nullptr, false);
  JointPositions pa{}, pb{};
  for (int j = 0; j < kJointCount; ++j) {
    const char* n = jointName(jointAt(j));
    for (auto [js, out] : {std::pair{&ja, &pa}, std::pair{&jb, &pb}}) {
      if (!js->is_object() || !js->contains(n) || !(*js)[n].is_array() || (*js)[n].size() != 3) return -1;
      for (int k = 0; k < 3; ++k) {
        if (!(*js)[n][k].is_number()) return -1;
        (*out)[j][k] = (*js)[n][k].get<float>();
      }
    }
  }
  return meanPerJointPositionError(pa, pb);
}

std::string versionJs() { return "chairfit-core 0.1.0"; }

// For `npm run bench` only: the core's BVH (bvh.h) over a mesh given as positions (Float32Array, xyz) and
// indices (Uint32Array), built by build() and queried by closestDistances(queries: Float32Array, xyz) ->
// Float32Array of distances (-1 where none), so its queries can be timed beside another library's on the
// same points.
class BvhBench {
 public:
  BvhBench(val positions, val indices) {
    const std::vector<float> xyz = emscripten::convertJSArrayToNumberVector<float>(positions);
    mesh_.positions.resize(xyz.size() / 3);
    for (size_t i = 0; i < mesh_.positions.size(); ++i) mesh_.positions[i] = {xyz[3 * i], xyz[3 * i + 1], xyz[3 * i + 2]};
    mesh_.indices = emscripten::convertJSArrayToNumberVector<uint32_t>(indices);
    build();
  }
  int build() {
    bvh_ = TriangleBvh(mesh_);
    return int(bvh_.nodeCount());
  }
  int depth() const { return bvh_.depth(); }
  val closestDistances(val queries) const {
    const std::vector<float> q = emscripten::convertJSArrayToNumberVector<float>(queries);
    std::vector<float> d(q.size() / 3);
    for (size_t i = 0; i < d.size(); ++i) {
      const ClosestPointHit hit = bvh_.closestPoint({q[3 * i], q[3 * i + 1], q[3 * i + 2]});
      d[i] = hit.found ? hit.distance : -1.0f;
    }
    return typedCopy("Float32Array", d.data(), d.size());
  }

 private:
  TriangleMesh mesh_;
  TriangleBvh bvh_;
};

}  // namespace

EMSCRIPTEN_BINDINGS(chairfit) {
  emscripten::function("analyseChair", &analyseChairJs);
  emscripten::function("externalBufferUris", &externalBufferUrisJs);
  emscripten::function("analyseFurniture", &analyseFurnitureJs);
  emscripten::function("generateChair", &generateChairJs);
  emscripten::function("defaultChairDesign", &defaultChairDesignJs);
  emscripten::function("loadBodyData", &loadBodyDataJs);
  emscripten::function("buildBody", &buildBodyJs);
  emscripten::function("blendBodyOnly", &blendBodyOnlyJs);
  emscripten::function("importAvatar", &importAvatarJs);
  emscripten::function("fitChair", &fitChairJs);
  emscripten::function("fitTimed", &fitTimedJs);
  emscripten::function("mpjpe", &mpjpeJs);
  emscripten::function("kendallTau", &kendallTauJs);
  emscripten::function("suggestDesign", &suggestDesignJs);
  emscripten::function("version", &versionJs);
  emscripten::class_<ChairHandle>("ChairHandle")
      .function("report", &ChairHandle::report)
      .function("seatCount", &ChairHandle::seatCount)
      .function("triangleCount", &ChairHandle::triangleCount)
      .function("mesh", &ChairHandle::mesh);
  emscripten::class_<BodyHandle>("BodyHandle")
      .function("report", &BodyHandle::report)
      .function("vertexCount", &BodyHandle::vertexCount)
      .function("restGlb", &BodyHandle::restGlb);
  emscripten::function("analyseChairHandle", &analyseChairHandleJs);
  emscripten::function("buildBodyHandle", &buildBodyHandleJs);
  emscripten::function("importAvatarHandle", &importAvatarHandleJs);
  emscripten::function("tryOn", &tryOnJs);
  emscripten::function("heapStats", &heapStatsJs);
  emscripten::class_<BvhBench>("BvhBench")
      .constructor<val, val>()
      .function("build", &BvhBench::build)
      .function("depth", &BvhBench::depth)
      .function("closestDistances", &BvhBench::closestDistances);
}
