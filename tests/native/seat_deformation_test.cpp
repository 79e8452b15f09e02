// Seat deformation and contact pressure (Mao et al. 2021, Sec 5.3): materials, the two solvers on a
// generated cushion, plausibility against measured seat pressures, bad input.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <map>

#include "chairfit/body_calibration.h"
#include "chairfit/chair_analysis.h"
#include "chairfit/chair_generator.h"
#include "chairfit/fit_scene.h"
#include "chairfit/glb_writer.h"
#include "chairfit/seat_deformation.h"
#include "chairfit/sitting_pose.h"
#include "support/files.h"

using namespace chairfit;
using namespace chairfit::testing;

namespace {

ChairAnalysis chairOf(const ChairDesign& design, bool labelled = true) {
  GeneratedChair chair;
  EXPECT_TRUE(generateChair(design, &chair).ok());
  std::vector<uint8_t> glb;
  GlbWriteOptions o;
  o.labelled = labelled;
  EXPECT_TRUE(writeChairGlb(chair, o, &glb).ok());
  ChairAnalysis a;
  EXPECT_TRUE(analyseChair(glb.data(), glb.size(), {}, ChairAnalysisOptions{}, &a).ok());
  return a;
}

FitScene sceneOf(const ChairAnalysis& chair) {
  FitScene s;
  EXPECT_TRUE(buildFitScene(chair, 0, FitSceneOptions{}, &s).ok());
  return s;
}

int materialIndex(const char* name) { return int(findSeatMaterial(name) - seatMaterials().data()); }

// An ellipsoid "buttock" (semi-axes r) with its lowest point `sink` below y = bottom, all Buttocks.
struct Blob {
  TriangleMesh mesh;
  std::vector<BodyPart> parts;
};
Blob ellipsoid(const glm::vec3& centreXZ, float bottom, const glm::vec3& r, float sink, int rings = 24, int segs = 48) {
  Blob b;
  const float pi = 3.14159265f;
  const glm::vec3 c(centreXZ.x, bottom + r.y - sink, centreXZ.z);
  for (int i = 0; i <= rings; ++i) {
    const float th = pi * float(i) / rings;
    for (int j = 0; j < segs; ++j) {
      const float ph = 2 * pi * float(j) / segs;
      b.mesh.positions.push_back(c + glm::vec3(r.x * std::sin(th) * std::cos(ph), -r.y * std::cos(th), r.z * std::sin(th) * std::sin(ph)));
    }
  }
  for (int i = 0; i < rings; ++i)
    for (int j = 0; j < segs; ++j) {
      const uint32_t a = uint32_t(i * segs + j), bq = uint32_t(i * segs + (j + 1) % segs);
      const uint32_t c0 = a + segs, d = bq + segs;
      b.mesh.indices.insert(b.mesh.indices.end(), {a, c0, bq, bq, c0, d});
    }
  b.parts.assign(b.mesh.positions.size(), BodyPart::Buttocks);
  return b;
}

// The generated cushion of the solver tests: a square stool seat of medium foam, 5 cm thick.
const ChairAnalysis& cushionChair() {
  static const ChairAnalysis chair = [] {
    ChairDesign d = defaultDesign(ChairKind::Stool);
    d.roundSeat = false;
    d.seatWidth_m = 0.32f;
    d.seatDepth_m = 0.32f;
    d.cushionThickness_m = 0.05f;
    d.material = "medium-foam";
    return chairOf(d);
  }();
  return chair;
}

struct Stats {
  float maxDisp = 0, meanDisp = 0, force = 0;
};
Stats statsOf(const SeatDeformation& d) {
  Stats s;
  double sum = 0;
  size_t n = 0;
  for (const auto& u : d.nodeDisplacements) {
    const float m = glm::length(u);
    s.maxDisp = std::max(s.maxDisp, m);
    if (m > 1e-5f) {
      sum += m;
      ++n;
    }
  }
  s.meanDisp = n ? float(sum / n) : 0.0f;
  s.force = d.summary.seatForce_N + d.summary.backForce_N;
  return s;
}

float relDiff(float a, float b) { return std::fabs(a - b) / std::max(std::fabs(b), 1e-12f); }

// --- Calibrated bodies, as in sitting_pose_test.
struct BodyData {
  BodyPack pack;
  BodyCalibration cal;
  bool ok = false;
};
BodyData& bodyData() {
  static BodyData d = [] {
    BodyData x;
    std::vector<uint8_t> bytes;
    if (!readFileBytes(std::string(CHAIRFIT_DATA_DIR) + "/body-pack.bin", &bytes)) return x;
    if (!parseBodyPack(bytes.data(), bytes.size(), &x.pack).ok()) return x;
    std::ifstream jf(std::string(CHAIRFIT_SOURCE_DIR) + "/data/body-calibration.json");
    const auto j = nlohmann::json::parse(jf, nullptr, false);
    x.ok = !j.is_discarded() && parseBodyCalibration(j, &x.cal).ok();
    return x;
  }();
  return d;
}
#define REQUIRE_BODIES() \
  if (!bodyData().ok) GTEST_SKIP() << "public/data/body-pack.bin is absent: run npm run setup"

struct Seated {
  Avatar avatar;
  FitResult fit;
  FitScene scene;
  TriangleMesh posed;  // seat frame
  JointPositions joints{};
  SeatedBody body() const {
    SeatedBody b;
    b.mesh = &posed;
    b.parts = &avatar.vertexParts;
    b.mass_kg = avatar.anthropometry.mass_kg;
    b.feetOnFloor = fit.feetOnFloor;
    b.joints = &joints;
    return b;
  }
};

// The ANSUR II mean man (1.756 m, 85.5 kg) fitted onto seat 0 of `chair`, in the seat frame.
std::unique_ptr<Seated> seatMeanMan(const ChairAnalysis& chair) {
  auto s = std::make_unique<Seated>();
  BodyParams params;
  params.sex = Sex::Male;
  params.stature_m = 1.756f;
  params.mass_kg = 85.5f;
  EXPECT_TRUE(buildCalibratedBody(bodyData().pack, bodyData().cal, params, &s->avatar).ok());
  Skinner skinner;
  EXPECT_TRUE(skinner.build(s->avatar.mesh, s->avatar.joints, s->avatar.skin).ok());
  EXPECT_TRUE(fitSittingPose(chair, s->avatar, &skinner, FitOptions{}, &s->fit).ok());
  s->scene = sceneOf(chair);
  s->posed = s->fit.posedMesh;
  for (auto& p : s->posed.positions) p = s->scene.frame.toSeat(p);
  s->joints = s->fit.joints;
  for (auto& j : s->joints) j = s->scene.frame.toSeat(j);
  return s;
}

}  // namespace

// --- Materials.

TEST(SeatMaterials, PresetsCarryRealNumbers) {
  std::printf("%-12s %9s %9s %9s %9s %9s %7s  %s\n", "material", "E_kPa", "s5_kPa", "s25_kPa", "sec25", "s65_kPa", "rho", "source");
  for (const SeatMaterial& m : seatMaterials()) {
    EXPECT_FALSE(m.source.empty()) << m.name;
    EXPECT_GT(m.density_kg_m3, 0) << m.name;
    const float s25 = seatMaterialStress_kPa(m, 0.25f);
    std::printf("%-12s %9.4g %9.3g %9.3g %9.3g %9.3g %7.0f  %s\n", m.name.c_str(), m.youngsModulus_kPa, seatMaterialStress_kPa(m, 0.05f),
                s25, s25 / 0.25f, seatMaterialStress_kPa(m, 0.65f), m.density_kg_m3, m.source.c_str());
    if (m.rigid) {
      EXPECT_TRUE(m.stressStrain.empty());
      EXPECT_GE(m.youngsModulus_kPa, 1e6f) << m.name << ": rigid materials are GPa-stiff";
      continue;
    }
    // Monotone, from (0, 0), small-strain modulus = first slope.
    ASSERT_GE(m.stressStrain.size(), 3u);
    EXPECT_EQ(m.stressStrain[0], glm::vec2(0, 0));
    for (size_t i = 1; i < m.stressStrain.size(); ++i) {
      EXPECT_GT(m.stressStrain[i].x, m.stressStrain[i - 1].x);
      EXPECT_GT(m.stressStrain[i].y, m.stressStrain[i - 1].y);
    }
    EXPECT_NEAR(m.youngsModulus_kPa, m.stressStrain[1].y / m.stressStrain[1].x, 1e-3f);
    EXPECT_LT(m.youngsModulus_kPa, 200.0f) << "foam is kPa-soft";
  }
  // ERGONOMICS.md: seat foam ILD 30-40 lbf = 4.1-5.5 kPa at 25% strain, secant 16-22 kPa.
  const float s25 = seatMaterialStress_kPa(*findSeatMaterial("medium-foam"), 0.25f);
  EXPECT_GE(s25, 4.1f);
  EXPECT_LE(s25, 5.5f);
  EXPECT_GE(s25 / 0.25f, 16.0f);
  EXPECT_LE(s25 / 0.25f, 22.0f);
  EXPECT_LT(seatMaterialStress_kPa(*findSeatMaterial("soft-foam"), 0.25f), s25);
  EXPECT_GT(seatMaterialStress_kPa(*findSeatMaterial("firm-foam"), 0.25f), s25);
  // Plateau then densification: the slope falls after 5% and rises steeply past 65%.
  const SeatMaterial& m = *findSeatMaterial("medium-foam");
  const float slopeLinear = seatMaterialStress_kPa(m, 0.04f) / 0.04f;
  const float slopePlateau = (seatMaterialStress_kPa(m, 0.5f) - seatMaterialStress_kPa(m, 0.2f)) / 0.3f;
  const float slopeDense = (seatMaterialStress_kPa(m, 0.85f) - seatMaterialStress_kPa(m, 0.75f)) / 0.1f;
  EXPECT_LT(slopePlateau, 0.3f * slopeLinear);
  EXPECT_GT(slopeDense, 10 * slopePlateau);
  EXPECT_EQ(findSeatMaterial("nonsense"), nullptr);
}

TEST(SeatMaterials, FromNames) {
  const std::map<std::string, std::string> expected = {
      {"Fabric", "upholstery"},       {"cushion_foam", "medium-foam"}, {"Oak", "wood"},         {"leather", "upholstery"},
      {"BlackLeather", "upholstery"}, {"memory foam", "soft-foam"},    {"FirmFoam", "firm-foam"}, {"chrome_steel", "metal"},
      {"Aluminium", "metal"},         {"Plastic_PP", "plastic"},       {"walnut.001", "wood"},  {"mesh", "mesh"},
      {"seat_mesh_fabric", "mesh"},   {"medium-foam", "medium-foam"},  {"wood", "wood"}};
  for (const auto& [name, preset] : expected) {
    const SeatMaterial* m = seatMaterialFromName(name);
    ASSERT_NE(m, nullptr) << name;
    EXPECT_EQ(m->name, preset) << name;
  }
  for (const char* nothing : {"Material", "Material.001", "Chair", "Default", "", "lambert2SG"})
    EXPECT_EQ(seatMaterialFromName(nothing), nullptr) << nothing;
}

TEST(SeatMaterials, ChairTrianglesFromGltfNamesAndTheUpholsteryFlag) {
  // Labelled office chair: material names medium-foam (seat), mesh (back), plastic (frame).
  const ChairAnalysis office = chairOf(defaultDesign(ChairKind::Office));
  const std::vector<int> m = chairTriangleMaterials(office, "");
  ASSERT_EQ(m.size(), office.scene.mesh.triangleCount());
  std::map<Part, std::map<int, int>> counts;
  for (size_t t = 0; t < m.size(); ++t) ++counts[office.triangleParts[t]][m[t]];
  auto only = [&](Part p, const char* name) {
    ASSERT_EQ(counts[p].size(), 1u) << partName(p);
    EXPECT_EQ(counts[p].begin()->first, materialIndex(name)) << partName(p);
  };
  only(Part::Seat, "medium-foam");
  only(Part::Back, "mesh");
  only(Part::Arm, "plastic");
  only(Part::Other, "plastic");
  // An override names every seat and back triangle.
  const std::vector<int> firm = chairTriangleMaterials(office, "firm-foam");
  for (size_t t = 0; t < firm.size(); ++t) {
    const Part p = office.triangleParts[t];
    if (p == Part::Seat || p == Part::Back) EXPECT_EQ(firm[t], materialIndex("firm-foam"));
    else EXPECT_EQ(firm[t], materialIndex("plastic"));
  }
  // Unlabelled (one node "Chair", one material "Material"): names say nothing; the upholstered flag
  // decides: a wooden dining chair is wood throughout, an armchair (thick seat) foam on seat and back.
  const ChairAnalysis dining = chairOf(defaultDesign(ChairKind::Dining), false);
  EXPECT_FALSE(dining.upholstered);
  for (int v : chairTriangleMaterials(dining, "")) EXPECT_EQ(v, materialIndex("wood"));
  const ChairAnalysis armchair = chairOf(defaultDesign(ChairKind::Armchair), false);
  ASSERT_TRUE(armchair.upholstered);
  const std::vector<int> am = chairTriangleMaterials(armchair, "");
  for (size_t t = 0; t < am.size(); ++t) {
    const Part p = armchair.triangleParts[t];
    EXPECT_EQ(am[t], materialIndex(p == Part::Seat || p == Part::Back || p == Part::Headrest ? "medium-foam" : "wood")) << t;
  }
}

// --- Solvers.

// The midpoint-method dynamic solve (the paper's) and the static Newton-CG solve reach the same steady
// state: max and mean displacement and the total reaction within 1%, for both load models.
TEST(SeatDeformation, StaticAndDynamicReachTheSameSteadyState) {
  const ChairAnalysis& chair = cushionChair();
  const FitScene scene = sceneOf(chair);
  const std::vector<int> mats = chairTriangleMaterials(chair, "");
  const float top = scene.parts[int(Compartment::Seat)].map.maxFront();
  const Blob blob = ellipsoid({0, 0, -0.02f}, top, {0.13f, 0.09f, 0.11f}, 0.003f);
  SeatedBody body;
  body.mesh = &blob.mesh;
  body.parts = &blob.parts;
  body.mass_kg = 30;
  for (LoadModel load : {LoadModel::Contact, LoadModel::Paper}) {
    DeformationOptions o;
    o.load = load;
    o.voxel_m = 0.012f;
    o.tolerance = 1e-5f;
    o.maxIterations = 200000;
    SeatDeformation st, dy;
    ASSERT_TRUE(deformSeat(scene, mats, body, o, &st).ok());
    o.solver = DeformationSolver::MidpointDynamic;
    const auto t0 = std::chrono::steady_clock::now();
    ASSERT_TRUE(deformSeat(scene, mats, body, o, &dy).ok());
    const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    const Stats a = statsOf(st), b = statsOf(dy);
    std::printf("%s load, %zu nodes (%zu fixed), h %.0f mm: static %d Newton iterations, %.1f ms; dynamic %d midpoint steps, %.0f ms\n",
                load == LoadModel::Contact ? "contact" : "paper", st.nodes, st.fixedNodes, st.voxel_m * 1000, st.iterations, st.ms,
                dy.iterations, ms);
    std::printf("  max |u| %.4f / %.4f mm (%.3f%%), mean |u| %.4f / %.4f mm (%.3f%%), reaction %.3f / %.3f N (%.3f%%), peak %.2f / %.2f kPa\n",
                a.maxDisp * 1e3, b.maxDisp * 1e3, 100 * relDiff(b.maxDisp, a.maxDisp), a.meanDisp * 1e3, b.meanDisp * 1e3,
                100 * relDiff(b.meanDisp, a.meanDisp), a.force, b.force, 100 * relDiff(b.force, a.force), st.summary.seatPeak_kPa,
                dy.summary.seatPeak_kPa);
    EXPECT_TRUE(st.converged);
    EXPECT_TRUE(dy.converged);
    EXPECT_GT(a.maxDisp, 0.005f);
    EXPECT_LT(relDiff(b.maxDisp, a.maxDisp), 0.01f);
    EXPECT_LT(relDiff(b.meanDisp, a.meanDisp), 0.01f);
    EXPECT_LT(relDiff(b.force, a.force), 0.01f);
  }
}

