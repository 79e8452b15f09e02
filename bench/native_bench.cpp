// Native driver for benchmarks and debugging (the wasm module is the product; this measures the same
// core natively).
//   chairfit_native chair <file> [--json]        analyse and print the report
//   chairfit_native bench-chair <file> <runs>    JSON line: median ms of load + segment + measure
//   chairfit_native body <pack> <female|male> <stature_m> <mass_kg>   build, pose seated, measure
//   chairfit_native fit <chair> <pack> <calibration.json> <female|male> <stature_m> <mass_kg> [posed.glb] [runs]
//                                                fit a calibrated body on the chair; print the fit JSON
//   chairfit_native bvh <input.bin> [runs]       JSON lines: median ms of the BVH build over the mesh of
//                                                input.bin and of its closest-point queries (bvhCommand)
//   chairfit_native body-bench <pack> <calibration.json> <female|male> <stature_m> <mass_kg> [runs]
//                                                JSON lines: the body pack's parse, the body from numbers (blend and
//                                                calibrated), the skinner's build and a seated deform (bodyBenchCommand)
//   chairfit_native import-avatar <file> <row name> [runs]   JSON line: median ms of importAvatar on the file
//   chairfit_native deform <chair.glb|gen:KIND> <pack> <calibration.json> <female|male> <stature_m> <mass_kg> [runs]
//                  [--material NAME] [--solver static|dynamic] [--load contact|paper] [--voxel M] [--rigid-body]
//                  [--share SEAT_LOAD_SHARE] [--feet-on-floor | --feet-free] (else the fit's)     (gen:KIND@H: that kind with seat height H metres)
//                                                fit, then deformSeat `runs` times; JSON line: median ms and summary
//                                                (gen:KIND = the generator's default design of that kind)
//   chairfit_native try-on <chair.glb|gen:KIND|gen:KIND:MIN_TRIANGLES> <pack> <calibration.json> <female|male> <stature_m> <mass_kg>
//                  [runs] [--material NAME]
//                                                the whole try-on (tryChair: fit, deformation rounds, rating) `runs`
//                                                times after one warm-up, on a chair analysed once and a body built
//                                                once; JSON lines: try-on (median wall and thread-CPU ms, the parts
//                                                of the median run) and deform (median ms of the last round's
//                                                deformSeat as the core timed it)
//                                                (gen:KIND:N: the design's detail raised until it has N triangles,
//                                                as bench/run.mjs makes its office chair)
#include <algorithm>
#include <chrono>
#include <ctime>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <iostream>
#include <iterator>
#include <string>
#include <vector>

#include "chairfit/avatar/avatar_import.h"
#include "chairfit/body/anthropometry.h"
#include "chairfit/body/body_model.h"
#include "chairfit/body/body_calibration.h"
#include "chairfit/chair/chair_analysis.h"
#include "chairfit/chair/chair_generator.h"
#include "chairfit/fit/fit_report.h"
#include "chairfit/io/glb_writer.h"
#include "chairfit/seat/seat_deformation.h"
#include "chairfit/fit/sitting_pose.h"
#include "chairfit/core/bvh.h"
#include "chairfit/rating/chair_trial.h"

using namespace chairfit;

static bool readFile(const std::string& path, std::vector<uint8_t>* out) {
  std::ifstream f(path, std::ios::binary);
  if (!f) return false;
  out->assign(std::istreambuf_iterator<char>(f), std::istreambuf_iterator<char>());
  return true;
}

static ExternalFiles externalsFor(const std::string& path, const std::vector<uint8_t>& data) {
  ExternalFiles ext;
  const std::string dir = path.find('/') == std::string::npos ? "" : path.substr(0, path.find_last_of('/') + 1);
  for (const auto& uri : externalBufferUris(data.data(), data.size())) {
    // Only files beside the model: a URL, an absolute path or '..' is never read (the loader refuses it).
    if (!uriProblem(uri).empty()) continue;
    std::vector<uint8_t> bytes;
    if (readFile(dir + uri, &bytes)) ext[uri] = std::move(bytes);
  }
  return ext;
}

static int bodyCommand(const std::string& packPath, const std::string& sex, float stature, float mass) {
  std::vector<uint8_t> bytes;
  if (!readFile(packPath, &bytes)) { std::fprintf(stderr, "%s: cannot read\n", packPath.c_str()); return 2; }
  BodyPack pack;
  Status s = parseBodyPack(bytes.data(), bytes.size(), &pack);
  if (!s.ok()) { std::fprintf(stderr, "%s\n", s.message.c_str()); return 2; }
  BodyParams params;
  params.sex = sex == "male" ? Sex::Male : Sex::Female;
  params.stature_m = stature;
  params.mass_kg = mass;
  Avatar avatar;
  const auto t0 = std::chrono::steady_clock::now();
  s = buildParametricBody(pack, params, &avatar);
  const auto t1 = std::chrono::steady_clock::now();
  if (!s.ok()) { std::fprintf(stderr, "%s\n", s.message.c_str()); return 2; }
  s = measureAvatar(&avatar);
  const auto t2 = std::chrono::steady_clock::now();
  if (!s.ok()) { std::fprintf(stderr, "%s\n", s.message.c_str()); return 2; }
  const Anthropometry& a = avatar.anthropometry;
  if (std::getenv("CF_JOINTS"))
    for (int j = 0; j < kJointCount; ++j)
      std::fprintf(stderr, "%-10s %.3f %.3f %.3f\n", jointName(jointAt(j)), avatar.joints[j].x, avatar.joints[j].y, avatar.joints[j].z);
  std::printf("{\"stature\":%.4f,\"mass\":%.2f,\"SH\":%.4f,\"PH\":%.4f,\"BPL\":%.4f,\"HB\":%.4f,\"ERH\":%.4f,\"shoulder\":%.4f,\"KH\":%.4f,\"thigh\":%.4f,\"lumbar\":%.4f,\"build_ms\":%.1f,\"measure_ms\":%.1f}\n",
              a.stature_m, a.mass_kg, a.sittingHeight_m, a.poplitealHeight_m, a.buttockPoplitealLength_m, a.hipBreadthSitting_m,
              a.sittingElbowHeight_m, a.shoulderBreadth_m, a.kneeHeight_m, a.thighThickness_m, a.lumbarHeight_m,
              std::chrono::duration<double, std::milli>(t1 - t0).count(), std::chrono::duration<double, std::milli>(t2 - t1).count());
  return 0;
}

// The chair (already read into chairBytes) analysed and the calibrated body of argv[5..7] (sex, stature
// in metres, mass in kg) built from the body pack argv[3] and calibration argv[4]; false (with the
// reason printed) when any of them fails.
static bool loadChairAndBody(const std::string& chairPath, const std::vector<uint8_t>& chairBytes, char** argv, ChairAnalysis* chair,
                             Avatar* avatar, Skinner* skinner) {
  std::vector<uint8_t> packBytes, calBytes;
  if (!readFile(argv[3], &packBytes) || !readFile(argv[4], &calBytes)) {
    std::fprintf(stderr, "cannot read the body data (%s, %s)\n", argv[3], argv[4]);
    return false;
  }
  Status s = analyseChair(chairBytes.data(), chairBytes.size(), externalsFor(chairPath, chairBytes), ChairAnalysisOptions{}, chair);
  if (!s.ok()) { std::fprintf(stderr, "%s: %s\n", chairPath.c_str(), s.message.c_str()); return false; }
  BodyPack pack;
  BodyCalibration cal;
  s = parseBodyPack(packBytes.data(), packBytes.size(), &pack);
  if (s.ok()) s = parseBodyCalibration(nlohmann::json::parse(calBytes.begin(), calBytes.end(), nullptr, false), &cal);
  if (!s.ok()) { std::fprintf(stderr, "%s\n", s.message.c_str()); return false; }
  BodyParams params;
  params.sex = std::string(argv[5]) == "male" ? Sex::Male : Sex::Female;
  params.stature_m = float(std::atof(argv[6]));
  params.mass_kg = float(std::atof(argv[7]));
  s = buildCalibratedBody(pack, cal, params, avatar);
  if (!s.ok()) { std::fprintf(stderr, "%s\n", s.message.c_str()); return false; }
  skinner->build(avatar->mesh, avatar->joints, avatar->skin);
  return true;
}

static int fitCommand(int argc, char** argv) {
  std::vector<uint8_t> chairBytes;
  if (!readFile(argv[2], &chairBytes)) {
    std::fprintf(stderr, "fit: cannot read %s\n", argv[2]);
    return 2;
  }
  ChairAnalysis chair;
  Avatar avatar;
  Skinner skinner;
  if (!loadChairAndBody(argv[2], chairBytes, argv, &chair, &avatar, &skinner)) return 2;
  Status s;
  FitOptions options;
  if (const char* seat = std::getenv("CF_SEAT")) options.seatIndex = size_t(std::atoi(seat));
  if (const char* o = std::getenv("CF_OPTIMIZER"); o && !parseFitOptimizer(o, &options.optimizer)) { std::fprintf(stderr, "fit: CF_OPTIMIZER must be hill-climbing or pattern-search\n"); return 2; }
  const int runs = argc > 9 ? std::max(1, std::atoi(argv[9])) : 1;
  FitResult fit;
  std::vector<double> ms;
  for (int i = 0; i < runs; ++i) {
    const auto t0 = std::chrono::steady_clock::now();
    s = fitSittingPose(chair, avatar, &skinner, options, &fit);
    ms.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
    if (!s.ok()) { std::fprintf(stderr, "fit: %s\n", s.message.c_str()); return 2; }
  }
  std::sort(ms.begin(), ms.end());
  if (runs > 1) {
    std::printf("{\"name\":\"fit\",\"runtime\":\"native\",\"vertices\":%zu,\"triangles\":%zu,\"median_ms\":%.3f,\"runs\":%d}\n",
                avatar.mesh.vertexCount(), chair.scene.mesh.triangleCount(), ms[ms.size() / 2], runs);
    return 0;
  }
  if (argc > 8 && std::string(argv[8]) != "-") {
    std::vector<uint8_t> glb;
    writeAvatarGlb(avatar, &fit.pose.local, fit.pose.rootTranslation, &glb);
    std::ofstream(argv[8], std::ios::binary).write(reinterpret_cast<const char*>(glb.data()), std::streamsize(glb.size()));
  }
  if (const char* scenePath = std::getenv("CF_SCENE")) {  // chair + posed body, one static mesh, for pictures
    TriangleMesh both = chair.scene.mesh;
    both.append(fit.posedMesh);
    std::vector<uint8_t> glb;
    writeMeshGlb(both, "scene", "scene", GlbWriteOptions{}, &glb);
    std::ofstream(scenePath, std::ios::binary).write(reinterpret_cast<const char*>(glb.data()), std::streamsize(glb.size()));
  }
  nlohmann::json j = fitReportJson(chair, argv[2], avatar, fit, options);
  j.erase("avatar");
  j["chair"] = j["chair"]["seats"];
  std::cout << j.dump(1) << "\n";
  return 0;
}

static double medianOf(std::vector<double> xs) {
  std::sort(xs.begin(), xs.end());
  return xs[xs.size() / 2];
}

// CPU time of the calling thread (ms): what a run costs on a machine other processes load.
static double threadCpuMs() {
  timespec ts;
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return ts.tv_sec * 1e3 + ts.tv_nsec / 1e6;
}

// Median ms of `runs` calls of fn after two warm-up calls.
template <typename Fn>
static double medianMs(int runs, Fn&& fn) {
  std::vector<double> ms;
  for (int i = 0; i < runs + 2; ++i) {
    const auto t0 = std::chrono::steady_clock::now();
    fn();
    const auto t1 = std::chrono::steady_clock::now();
    if (i >= 2) ms.push_back(std::chrono::duration<double, std::milli>(t1 - t0).count());
  }
  return medianOf(ms);
}

// The BVH under the fit's contact queries, on a mesh and query points bench/run.mjs writes (the try-on's
// office chair and 13,000 points within 5 cm of its surface, the same ones it gives the wasm core and
// three-mesh-bvh): little-endian uint32 vertex, triangle and query counts, then float32 xyz positions,
// uint32 triangle corners, uint8 part labels per triangle (mesh.h Part), float32 xyz queries. Also the
// seat/back/arm subset the sitting-pose fit queries, as its own BVH and as a masked query with a 5 cm
// cut-off.
struct BvhBenchInput {
  TriangleMesh mesh;
  std::vector<uint8_t> parts;
  std::vector<glm::vec3> queries;
};

static bool readBvhBenchInput(const std::string& path, BvhBenchInput* in) {
  std::vector<uint8_t> bytes;
  if (!readFile(path, &bytes) || bytes.size() < 12) return false;
  uint32_t counts[3];
  std::memcpy(counts, bytes.data(), sizeof counts);
  const size_t nv = counts[0], nt = counts[1], nq = counts[2];
  if (bytes.size() != 12 + nv * 12 + nt * 12 + nt + nq * 12) return false;
  const uint8_t* positions = bytes.data() + 12;
  const uint8_t* indices = positions + nv * 12;
  const uint8_t* parts = indices + nt * 12;
  const uint8_t* queries = parts + nt;
  in->mesh.positions.resize(nv);
  std::memcpy(in->mesh.positions.data(), positions, nv * 12);
  in->mesh.indices.resize(nt * 3);
  std::memcpy(in->mesh.indices.data(), indices, nt * 12);
  in->parts.assign(parts, parts + nt);
  in->queries.resize(nq);
  std::memcpy(in->queries.data(), queries, nq * 12);
  return true;
}

static int bvhCommand(const std::string& path, int runs) {
  BvhBenchInput in;
  if (!readBvhBenchInput(path, &in)) { std::fprintf(stderr, "bvh: %s is not a bench input file\n", path.c_str()); return 2; }
  const TriangleMesh& mesh = in.mesh;
  size_t nodes = 0;
  int depth = 0;
  const double buildMs = medianMs(runs, [&] {
    const TriangleBvh bvh(mesh);
    nodes = bvh.nodeCount();
    depth = bvh.depth();
  });
  std::vector<uint8_t> contact(mesh.triangleCount());
  for (size_t t = 0; t < contact.size(); ++t) {
    const Part part = Part(in.parts[t]);
    contact[t] = part == Part::Seat || part == Part::Back || part == Part::Arm;
  }
  const TriangleBvh bvh(mesh), contactBvh(mesh, contact);
  volatile double checksum = 0;  // keeps the queries from being optimised away
  const double queryMs = medianMs(runs, [&] {
    for (const glm::vec3& q : in.queries) checksum += bvh.closestPoint(q).distance;
  });
  const double subsetMs = medianMs(runs, [&] {
    for (const glm::vec3& q : in.queries) checksum += contactBvh.closestPoint(q).distance;
  });
  const double maskedMs = medianMs(runs, [&] {
    for (const glm::vec3& q : in.queries) checksum += bvh.closestPoint(q, 0.05f, &contact).distance;
  });
  std::printf("{\"name\":\"bvh-build\",\"runtime\":\"native\",\"triangles\":%zu,\"nodes\":%zu,\"depth\":%d,"
              "\"median_ms\":%.3f,\"runs\":%d}\n",
              mesh.triangleCount(), nodes, depth, buildMs, runs);
  const double us = 1000.0 / double(in.queries.size());
  std::printf("{\"name\":\"bvh-closest-point\",\"runtime\":\"native\",\"triangles\":%zu,\"queries\":%zu,"
              "\"within_m\":0.05,\"median_ms\":%.3f,\"per_query_us\":%.3f,\"contact_subset_per_query_us\":%.3f,"
              "\"contact_masked_5cm_per_query_us\":%.3f,\"runs\":%d}\n",
              mesh.triangleCount(), in.queries.size(), queryMs, queryMs * us, subsetMs * us, maskedMs * us, runs);
  return 0;
}

static int deformCommand(int argc, char** argv) {
  std::vector<uint8_t> chairBytes;
  const std::string chairPath = argv[2];
  if (chairPath.rfind("gen:", 0) == 0) {
    // gen:KIND or gen:KIND@SEAT_HEIGHT_M
    const std::string spec = chairPath.substr(4);
    const size_t at = spec.find('@');
    ChairKind kind;
    if (!parseChairKind(spec.substr(0, at), &kind)) { std::fprintf(stderr, "deform: unknown chair kind\n"); return 2; }
    ChairDesign design = defaultDesign(kind);
    if (at != std::string::npos) design.seatHeight_m = float(std::atof(spec.c_str() + at + 1));
    GeneratedChair g;
    if (!generateChair(design, &g).ok() || !writeChairGlb(g, GlbWriteOptions{}, &chairBytes).ok()) {
      std::fprintf(stderr, "deform: cannot generate the chair\n");
      return 2;
    }
  } else if (!readFile(chairPath, &chairBytes)) {
    std::fprintf(stderr, "deform: cannot read %s\n", chairPath.c_str());
    return 2;
  }
  int runs = 1, feetOverride = -1;
  DeformationOptions dopt;
  for (int i = 8; i < argc; ++i) {
    const std::string a = argv[i];
    const bool more = i + 1 < argc;
    if (a == "--material" && more) dopt.material = argv[++i];
    else if (a == "--solver" && more) dopt.solver = std::string(argv[++i]) == "dynamic" ? DeformationSolver::MidpointDynamic : DeformationSolver::Static;
    else if (a == "--load" && more) dopt.load = std::string(argv[++i]) == "paper" ? LoadModel::Paper : LoadModel::Contact;
    else if (a == "--voxel" && more) dopt.voxel_m = float(std::atof(argv[++i]));
    else if (a == "--rigid-body") dopt.rigidBody = true;
    else if (a == "--feet-on-floor") feetOverride = 1;
    else if (a == "--feet-free") feetOverride = 0;
    else if (a == "--share" && more) dopt.seatLoadShare = float(std::atof(argv[++i]));
    else if (a[0] != '-') runs = std::max(1, std::atoi(a.c_str()));
    else { std::fprintf(stderr, "deform: unknown option %s\n", a.c_str()); return 2; }
  }
  ChairAnalysis chair;
  Avatar avatar;
  Skinner skinner;
  if (!loadChairAndBody(chairPath, chairBytes, argv, &chair, &avatar, &skinner)) return 2;
  Status s;
  FitResult fit;
  s = fitSittingPose(chair, avatar, &skinner, FitOptions{}, &fit);
  if (!s.ok()) { std::fprintf(stderr, "fit: %s\n", s.message.c_str()); return 2; }
  FitScene scene;
  s = buildFitScene(chair, 0, FitSceneOptions{}, &scene);
  if (!s.ok()) { std::fprintf(stderr, "scene: %s\n", s.message.c_str()); return 2; }
  TriangleMesh posed = fit.posedMesh;
  for (auto& p : posed.positions) p = scene.frame.toSeat(p);
  JointPositions joints = fit.joints;
  for (auto& j : joints) j = scene.frame.toSeat(j);
  SeatedBody sb;
  sb.mesh = &posed;
  sb.parts = &avatar.vertexParts;
  sb.mass_kg = float(std::atof(argv[7]));
  sb.feetOnFloor = feetOverride >= 0 ? feetOverride == 1 : fit.feetOnFloor || fit.feetOnFootrest;
  sb.joints = &joints;
  sb.sex = avatar.sex;
  const std::vector<int> materials = chairTriangleMaterials(chair, "");
  std::vector<double> ms, cpu;
  SeatDeformation d;
  for (int i = 0; i < runs; ++i) {
    const auto t0 = std::chrono::steady_clock::now();
    const std::clock_t c0 = std::clock();
    s = deformSeat(scene, materials, sb, dopt, &d);
    cpu.push_back(1000.0 * double(std::clock() - c0) / CLOCKS_PER_SEC);
    ms.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
    if (!s.ok()) { std::fprintf(stderr, "deform: %s\n", s.message.c_str()); return 2; }
  }
  if (std::getenv("CF_PEAKS"))
    for (size_t a = 0; a < d.nodes; ++a)
      if (d.nodePressure_kPa[a] > float(std::atof(std::getenv("CF_PEAKS"))))
        std::fprintf(stderr, "peak %.1f kPa at (%.3f %.3f %.3f) comp %d u %.1f mm\n", d.nodePressure_kPa[a], d.nodePositions[a].x,
                     d.nodePositions[a].y, d.nodePositions[a].z, int(d.nodeCompartment[a]), glm::length(d.nodeDisplacements[a]) * 1000);
  std::sort(ms.begin(), ms.end());
  std::sort(cpu.begin(), cpu.end());
  const PressureSummary& p = d.summary;
  nlohmann::json j = {{"name", "deform"}, {"runtime", "native"}, {"chair", chairPath}, {"seatHeight_m", scene.parameters.seatHeight_m}, {"triangles", chair.scene.mesh.triangleCount()},
                      {"bodyVertices", posed.vertexCount()}, {"feetOnFloor", sb.feetOnFloor}, {"voxel_mm", d.voxel_m * 1000}, {"nodes", d.nodes}, {"springs", d.springs},
                      {"fixedNodes", d.fixedNodes}, {"iterations", d.iterations}, {"converged", d.converged},
                      {"median_ms", ms[ms.size() / 2]}, {"cpu_median_ms", cpu[cpu.size() / 2]}, {"runs", runs},
                      {"summary", {{"seatContact_cm2", p.seatContact_m2 * 1e4}, {"seatMean_kPa", p.seatMean_kPa}, {"seatPeak_kPa", p.seatPeak_kPa},
                                   {"backContact_cm2", p.backContact_m2 * 1e4}, {"backMean_kPa", p.backMean_kPa}, {"backPeak_kPa", p.backPeak_kPa},
                                   {"seatForce_N", p.seatForce_N}, {"backForce_N", p.backForce_N}, {"seatTarget_N", p.seatTarget_N},
                                   {"backTarget_N", p.backTarget_N}, {"seatIndentation_mm", p.seatIndentation_m * 1000},
                                   {"backIndentation_mm", p.backIndentation_m * 1000}, {"pitch_deg", p.bodyPitch_deg}, {"pivotZ", p.pitchPivotZ_m}, {"ischialShare", p.ischialShare},
                                   {"buttocksShare", p.buttocksShare}, {"thighsShare", p.thighsShare}, {"backShare", p.backShare},
                                   {"contactVoxels", d.contactVoxels}}}};
  std::printf("%s\n", j.dump().c_str());
  return 0;
}

// A chair file from a path or a generator spec (gen:KIND, gen:KIND@SEAT_HEIGHT_M, gen:KIND:MIN_TRIANGLES).
static bool chairBytesOf(const std::string& spec, std::vector<uint8_t>* out) {
  if (spec.rfind("gen:", 0) != 0) return readFile(spec, out);
  std::string kindName = spec.substr(4);
  float seatHeight = 0;
  size_t minTriangles = 0;
  if (const size_t at = kindName.find('@'); at != std::string::npos) {
    seatHeight = float(std::atof(kindName.c_str() + at + 1));
    kindName = kindName.substr(0, at);
  }
  if (const size_t colon = kindName.find(':'); colon != std::string::npos) {
    minTriangles = size_t(std::atol(kindName.c_str() + colon + 1));
    kindName = kindName.substr(0, colon);
  }
  ChairKind kind;
  if (!parseChairKind(kindName, &kind)) return false;
  ChairDesign design = defaultDesign(kind);
  if (seatHeight > 0) design.seatHeight_m = seatHeight;
  GeneratedChair g;
  for (int tenths = 10; tenths <= 80; ++tenths) {  // bench/run.mjs's detail search
    if (minTriangles > 0) design.detail = tenths / 10.0f;
    if (!generateChair(design, &g).ok()) return false;
    if (minTriangles == 0 || g.mesh.mesh.triangleCount() >= minTriangles) break;
  }
  return writeChairGlb(g, GlbWriteOptions{}, out).ok();
}

static int tryOnCommand(int argc, char** argv) {
  std::vector<uint8_t> chairBytes;
  const std::string chairPath = argv[2];
  if (!chairBytesOf(chairPath, &chairBytes)) {
    std::fprintf(stderr, "try-on: cannot read or generate %s\n", chairPath.c_str());
    return 2;
  }
  int runs = 1;
  TrialOptions options;
  for (int i = 8; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--material" && i + 1 < argc) options.deformation.material = argv[++i];
    else if (a[0] != '-') runs = std::max(1, std::atoi(a.c_str()));
    else { std::fprintf(stderr, "try-on: unknown option %s\n", a.c_str()); return 2; }
  }
  ChairAnalysis chair;
  Avatar avatar;
  Skinner skinner;
  if (!loadChairAndBody(chairPath, chairBytes, argv, &chair, &avatar, &skinner)) return 2;
  std::vector<double> ms, cpu, deformMs;
  std::vector<ChairTrial> trials(static_cast<size_t>(runs));
  for (int i = 0; i < runs + 1; ++i) {  // the first run warms up
    ChairTrial& trial = trials[size_t(std::max(0, i - 1))];
    const double c0 = threadCpuMs();
    const auto t0 = std::chrono::steady_clock::now();
    Status s = tryChair(chair, avatar, &skinner, options, &trial);
    const double wall = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    if (!s.ok()) { std::fprintf(stderr, "try-on: %s\n", s.message.c_str()); return 2; }
    if (i == 0) continue;
    ms.push_back(wall);
    cpu.push_back(threadCpuMs() - c0);
    deformMs.push_back(trial.deformation.ms);
  }
  std::vector<size_t> order(ms.size());
  for (size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::sort(order.begin(), order.end(), [&](size_t a, size_t b) { return ms[a] < ms[b]; });
  const ChairTrial& t = trials[order[order.size() / 2]];
  const std::string material = options.deformation.material.empty() ? "from the chair" : options.deformation.material;
  nlohmann::json j = {{"name", "try-on"}, {"runtime", "native"}, {"chair", chairPath}, {"triangles", chair.scene.mesh.triangleCount()},
                      {"vertices", avatar.mesh.vertexCount()}, {"material", material},
                      {"median_ms", ms[order[order.size() / 2]]}, {"cpu_median_ms", medianOf(cpu)}, {"runs", runs},
                      {"alternations", t.alternations}, {"deform_ms", t.deformation.ms}, {"lastFit_ms", t.fit.totalMs},
                      {"voxel_mm", t.deformation.voxel_m * 1000}, {"nodes", t.deformation.nodes}, {"total", t.scores.total}};
  std::printf("%s\n", j.dump().c_str());
  // The deformation inside those try-ons: deformSeat of the last alternation round, as the core timed it.
  nlohmann::json d = {{"name", "deform"}, {"runtime", "native"}, {"chair", chairPath}, {"triangles", chair.scene.mesh.triangleCount()},
                      {"material", material}, {"median_ms", medianOf(deformMs)}, {"runs", runs}, {"nodes", t.deformation.nodes},
                      {"springs", t.deformation.springs}, {"iterations", t.deformation.iterations}};
  std::printf("%s\n", d.dump().c_str());
  return 0;
}

// The body pack and calibration of argv[at], argv[at + 1] parsed; false (with the reason printed) when not.
static bool loadBodyData(char** argv, int at, BodyPack* pack, BodyCalibration* cal, double* parseMs) {
  std::vector<uint8_t> packBytes, calBytes;
  if (!readFile(argv[at], &packBytes) || !readFile(argv[at + 1], &calBytes)) {
    std::fprintf(stderr, "cannot read the body data (%s, %s)\n", argv[at], argv[at + 1]);
    return false;
  }
  *parseMs = medianMs(5, [&] { *pack = BodyPack(); parseBodyPack(packBytes.data(), packBytes.size(), pack); });
  Status s = parseBodyPack(packBytes.data(), packBytes.size(), pack);
  if (s.ok()) s = parseBodyCalibration(nlohmann::json::parse(calBytes.begin(), calBytes.end(), nullptr, false), cal);
  if (!s.ok()) { std::fprintf(stderr, "%s\n", s.message.c_str()); return false; }
  return true;
}

// A body from four numbers, natively: the body pack's parse, the MakeHuman blend with the stature/mass
// solve (buildParametricBody, bench/run.mjs's wasm row body-from-numbers-blend-solve), the calibrated
// body; then the skinner's precomputation (optimised centres of rotation) on that body and one deform of
// a seated pose (hips and knees at 90 degrees, chest 15 degrees forward) by each method.
static int bodyBenchCommand(int argc, char** argv) {
  BodyPack pack;
  BodyCalibration cal;
  double parseMs = 0;
  if (!loadBodyData(argv, 2, &pack, &cal, &parseMs)) return 2;
  BodyParams params;
  params.sex = std::string(argv[4]) == "male" ? Sex::Male : Sex::Female;
  params.stature_m = float(std::atof(argv[5]));
  params.mass_kg = float(std::atof(argv[6]));
  const int runs = argc > 7 ? std::max(1, std::atoi(argv[7])) : 15;
  Avatar avatar;
  bool ok = true;
  const double blendMs = medianMs(runs, [&] { ok = ok && buildParametricBody(pack, params, &avatar).ok(); });
  const double calibratedMs = medianMs(std::min(runs, 7), [&] { ok = ok && buildCalibratedBody(pack, cal, params, &avatar).ok(); });
  if (!ok) { std::fprintf(stderr, "body: the body could not be built\n"); return 2; }
  Skinner skinner;
  const double skinnerMs = medianMs(std::min(runs, 5), [&] { ok = ok && skinner.build(avatar.mesh, avatar.joints, avatar.skin).ok(); });
  if (!ok) { std::fprintf(stderr, "body: the skinner could not be built\n"); return 2; }
  Pose seated;
  for (Joint hip : {Joint::LHip, Joint::RHip}) seated.local[jointIndex(hip)] = glm::angleAxis(glm::radians(-90.0f), glm::vec3(1, 0, 0));
  for (Joint knee : {Joint::LKnee, Joint::RKnee}) seated.local[jointIndex(knee)] = hingeLocalRotation(avatar.joints, knee, 90);
  seated.local[jointIndex(Joint::Chest)] = glm::angleAxis(glm::radians(-15.0f), glm::vec3(1, 0, 0));
  std::vector<glm::vec3> out;
  const double lbsMs = medianMs(runs, [&] { skinner.deform(seated, SkinningMethod::LinearBlend, &out); });
  const double corMs = medianMs(runs, [&] { skinner.deform(seated, SkinningMethod::OptimizedCentersOfRotation, &out); });
  const size_t n = avatar.mesh.vertexCount();
  std::printf("{\"name\":\"body-pack-parse\",\"runtime\":\"native\",\"median_ms\":%.3f,\"runs\":5}\n", parseMs);
  std::printf("{\"name\":\"body-from-numbers-blend-solve\",\"runtime\":\"native\",\"vertices\":%zu,\"median_ms\":%.3f,\"runs\":%d}\n", n, blendMs, runs);
  std::printf("{\"name\":\"body-from-numbers-calibrated\",\"runtime\":\"native\",\"vertices\":%zu,\"median_ms\":%.3f,\"runs\":%d}\n", n, calibratedMs, std::min(runs, 7));
  std::printf("{\"name\":\"skinner-build\",\"runtime\":\"native\",\"vertices\":%zu,\"centers\":%zu,\"median_ms\":%.3f,\"runs\":%d}\n", n,
              skinner.stats().centers, skinnerMs, std::min(runs, 5));
  std::printf("{\"name\":\"skinning-deform\",\"runtime\":\"native\",\"vertices\":%zu,\"lbs_median_ms\":%.3f,\"cor_median_ms\":%.3f,\"runs\":%d}\n", n,
              lbsMs, corMs, runs);
  return 0;
}

// An avatar file (rigged glTF/GLB or a scan) read, rigged and measured (importAvatar), natively: the
// median ms of `runs` imports, as bench/run.mjs's wasm avatar-import rows.
static int importAvatarCommand(const std::string& path, const std::string& name, int runs) {
  std::vector<uint8_t> bytes;
  if (!readFile(path, &bytes)) { std::fprintf(stderr, "import-avatar: cannot read %s\n", path.c_str()); return 2; }
  Avatar avatar;
  bool ok = true;
  const double ms = medianMs(runs, [&] { ok = ok && importAvatar(bytes.data(), bytes.size(), {}, AvatarImportOptions{}, &avatar).ok(); });
  if (!ok) { std::fprintf(stderr, "import-avatar: %s could not be imported\n", path.c_str()); return 2; }
  std::printf("{\"name\":\"%s\",\"runtime\":\"native\",\"vertices\":%zu,\"triangles\":%zu,\"median_ms\":%.3f,\"runs\":%d}\n", name.c_str(),
              avatar.mesh.vertexCount(), avatar.mesh.triangleCount(), ms, runs);
  return 0;
}

int main(int argc, char** argv) {
  if (argc >= 8 && std::string(argv[1]) == "fit") return fitCommand(argc, argv);
  if (argc >= 3 && std::string(argv[1]) == "bvh") return bvhCommand(argv[2], argc > 3 ? std::max(1, std::atoi(argv[3])) : 15);
  if (argc >= 8 && std::string(argv[1]) == "deform") return deformCommand(argc, argv);
  if (argc >= 8 && std::string(argv[1]) == "try-on") return tryOnCommand(argc, argv);
  if (argc >= 7 && std::string(argv[1]) == "body-bench") return bodyBenchCommand(argc, argv);
  if (argc >= 4 && std::string(argv[1]) == "import-avatar")
    return importAvatarCommand(argv[2], argv[3], argc > 4 ? std::max(1, std::atoi(argv[4])) : 5);
  if (argc < 3) {
    std::fprintf(stderr, "usage: chairfit_native chair <file> [--json] | bench-chair <file> <runs> | bvh <input.bin> [runs]\n");
    return 2;
  }
  const std::string cmd = argv[1], path = argv[2];
  if (cmd == "body" && argc >= 6) return bodyCommand(path, argv[3], float(std::atof(argv[4])), float(std::atof(argv[5])));
  std::vector<uint8_t> data;
  if (!readFile(path, &data)) {
    std::fprintf(stderr, "%s: cannot read the file\n", path.c_str());
    return 2;
  }
  const ExternalFiles ext = externalsFor(path, data);
  if (cmd == "chair") {
    ChairAnalysis a;
    Status s = analyseChair(data.data(), data.size(), ext, ChairAnalysisOptions{}, &a);
    if (!s.ok()) {
      std::fprintf(stderr, "%s: %s\n", path.c_str(), s.message.c_str());
      return 2;
    }
    std::cout << chairReportJson(a, path).dump(2) << "\n";
    return 0;
  }
  if (cmd == "bench-chair") {
    const int runs = argc > 3 ? std::max(1, std::atoi(argv[3])) : 10;
    std::vector<double> ms;
    size_t tris = 0;
    for (int i = 0; i < runs + 2; ++i) {  // two warm-up runs
      const auto t0 = std::chrono::steady_clock::now();
      ChairAnalysis a;
      Status s = analyseChair(data.data(), data.size(), ext, ChairAnalysisOptions{}, &a);
      const auto t1 = std::chrono::steady_clock::now();
      if (!s.ok()) { std::fprintf(stderr, "%s: %s\n", path.c_str(), s.message.c_str()); return 2; }
      tris = a.scene.mesh.triangleCount();
      if (i >= 2) ms.push_back(std::chrono::duration<double, std::milli>(t1 - t0).count());
    }
    std::sort(ms.begin(), ms.end());
    std::printf("{\"name\":\"chair-analysis\",\"runtime\":\"native\",\"triangles\":%zu,\"median_ms\":%.3f,\"runs\":%d}\n", tris,
                ms[ms.size() / 2], runs);
    return 0;
  }
  std::fprintf(stderr, "unknown command '%s'\n", cmd.c_str());
  return 2;
}
