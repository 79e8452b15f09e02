// Seat deformation and contact pressure (Mao et al. 2021, Sec 5.3): the two solvers on a generated
// cushion, plausibility against measured seat pressures, bad input. (Materials: seat_materials_test.cpp;
// the springs and voxels on hand-solved cases: seat_springs_test.cpp, seat_voxels_test.cpp.)
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <map>
#include <optional>

#include "chairfit/body/body_calibration.h"
#include "chairfit/chair/chair_analysis.h"
#include "chairfit/chair/chair_generator.h"
#include "chairfit/fit/fit_scene.h"
#include "chairfit/io/glb_writer.h"
#include "chairfit/seat/seat_deformation.h"
#include "chairfit/fit/sitting_pose.h"
#include "support/files.h"
#include "support/generated.h"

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

#define REQUIRE_BODIES() REQUIRE_BODY_DATA()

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
    b.sex = avatar.sex;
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
  // The fit compresses the buttocks and thighs 2 cm as a rigid body; the deformation models that tissue
  // itself, so it starts from the uncompressed body (as tryChair does, chair_trial.cpp).
  for (auto& p : s->posed.positions) p = s->scene.frame.toSeat(p) + glm::vec3(0, 0.02f, 0);
  s->joints = s->fit.joints;
  for (auto& j : s->joints) j = s->scene.frame.toSeat(j);
  return s;
}

}  // namespace

// --- Solvers.

// The midpoint-method dynamic solve (the paper's) and the static Newton-CG solve reach the same steady
// state: max and mean displacement within 1%, for both load models.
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
    ASSERT_TRUE(deformSeat(scene, mats, body, o, &dy).ok());
    const Stats a = statsOf(st), b = statsOf(dy);
    std::printf("%s load, %zu nodes (%zu fixed), h %.0f mm: static %d Newton iterations; dynamic %d midpoint steps\n",
                load == LoadModel::Contact ? "contact" : "paper", st.nodes, st.fixedNodes, st.voxel_m * 1000, st.iterations,
                dy.iterations);
    std::printf("  max |u| %.4f / %.4f mm (%.3f%%), mean |u| %.4f / %.4f mm (%.3f%%), reaction %.3f / %.3f N (%.3f%%), peak %.2f / %.2f kPa\n",
                a.maxDisp * 1e3, b.maxDisp * 1e3, 100 * relDiff(b.maxDisp, a.maxDisp), a.meanDisp * 1e3, b.meanDisp * 1e3,
                100 * relDiff(b.meanDisp, a.meanDisp), a.force, b.force, 100 * relDiff(b.force, a.force), st.summary.seatPeak_kPa,
                dy.summary.seatPeak_kPa);
    EXPECT_TRUE(st.converged);
    EXPECT_TRUE(dy.converged);
    EXPECT_GT(a.maxDisp, 0.005f);
    EXPECT_LT(relDiff(b.maxDisp, a.maxDisp), 0.01f);
    EXPECT_LT(relDiff(b.meanDisp, a.meanDisp), 0.01f);
    // (The total reactions are printed, not compared: both load models set them, the contact model's sink
    // search and the paper's G / A_touch alike, so they agree by construction.)
  }
}


// k = E L: a rigid plate pressed flat into the cushion (rigid-body contact, every top node moved by the
// same amount) gives, away from the free edges, the material's stress at the column's strain (the
// lattice's confined modulus is (1 + 2 kappa) / s = 1.05 times E, see seat_deformation.cpp).
TEST(SeatDeformation, APlatePressedFlatFollowsTheFoamCurve) {
  const ChairAnalysis& chair = cushionChair();
  const FitScene scene = sceneOf(chair);
  const float top = scene.parts[int(Compartment::Seat)].map.maxFront();
  Blob plate;
  const glm::vec3 lo(-0.4f, top + 0.001f, -0.4f), hi(0.4f, top + 0.05f, 0.4f);
  for (int k = 0; k < 8; ++k) plate.mesh.positions.push_back({k & 1 ? hi.x : lo.x, k & 2 ? hi.y : lo.y, k & 4 ? hi.z : lo.z});
  plate.mesh.indices = {0, 1, 5, 0, 5, 4, 2, 6, 7, 2, 7, 3, 0, 2, 3, 0, 3, 1, 4, 5, 7, 4, 7, 6, 0, 4, 6, 0, 6, 2, 1, 3, 7, 1, 7, 5};
  plate.parts.assign(8, BodyPart::Buttocks);
  SeatedBody body;
  body.mesh = &plate.mesh;
  body.parts = &plate.parts;
  body.mass_kg = 60;
  DeformationOptions o;
  o.rigidBody = true;
  o.seatLoadShare = 1.0f;
  o.voxel_m = 0.01f;
  SeatDeformation d;
  const Status s = deformSeat(scene, chairTriangleMaterials(chair, ""), body, o, &d);
  ASSERT_TRUE(s.ok()) << s.message;
  // The rigid plate covers the whole 0.32 x 0.32 m seat top: every top column is loaded, so the loaded
  // area is the seat's, less at most half a voxel along its 1.28 m edge (0.0064 m2).
  size_t loadedNodes = 0;
  for (float p : d.nodePressure_kPa) loadedNodes += p > 0;
  const float loadedArea = float(loadedNodes) * d.voxel_m * d.voxel_m;
  EXPECT_NEAR(loadedArea, 0.32f * 0.32f, 1.28f * 0.5f * d.voxel_m) << loadedNodes << " loaded nodes";
  // The centre column (the middle of the loaded nodes; the seat frame's origin is at the seat's rear):
  // its top node's displacement over the distance to the fixed underside node.
  glm::vec2 mid(0);
  int loaded = 0;
  for (size_t a = 0; a < d.nodes; ++a)
    if (d.nodePressure_kPa[a] > 0) {
      mid += glm::vec2(d.nodePositions[a].x, d.nodePositions[a].z);
      ++loaded;
    }
  mid /= float(std::max(1, loaded));
  size_t centre = 0;
  float best = 1e30f;
  for (size_t a = 0; a < d.nodes; ++a) {
    if (d.nodePressure_kPa[a] <= 0) continue;
    const float r = glm::length(glm::vec2(d.nodePositions[a].x, d.nodePositions[a].z) - mid);
    if (r < best) {
      best = r;
      centre = a;
    }
  }
  float bottom = d.nodePositions[centre].y;
  for (size_t a = 0; a < d.nodes; ++a)
    if (glm::length(glm::vec2(d.nodePositions[a].x - d.nodePositions[centre].x, d.nodePositions[a].z - d.nodePositions[centre].z)) < 1e-4f)
      bottom = std::min(bottom, d.nodePositions[a].y);
  const float strain = -d.nodeDisplacements[centre].y / (d.nodePositions[centre].y - bottom);
  const float expected = seatMaterialStress_kPa(*findSeatMaterial("medium-foam"), strain);
  std::printf("plate: strain %.3f at the centre, pressure %.2f kPa, medium-foam curve %.2f kPa (x %.3f)\n", strain,
              d.nodePressure_kPa[centre], expected, d.nodePressure_kPa[centre] / expected);
  EXPECT_GT(strain, 0.1f);
  EXPECT_NEAR(d.nodePressure_kPa[centre] / expected, 1.05f, 0.1f);
}

// The pitch's pivot is the centre of mass of what the seat carries, from de Leva's (1996, Table 4)
// segment masses: a "buttocks" blob centred 5 cm behind the seat's middle and a "thighs" blob 8 cm in
// front of it (each symmetric, so its skin centroid is its centre) give, with the trunk's share on the
// buttocks (they are all of the trunk's skin here) and both thighs' on the thighs,
//   z = (m_trunk z_b + 2 m_thigh z_t) / (m_trunk + 2 m_thigh)
// male: trunk 43.46%, thigh 14.16%; female: 42.57%, 14.78%; unknown sex: the tables' mean.
TEST(SeatDeformation, PitchPivotFromDeLevasSegmentMassesBySex) {
  const ChairAnalysis& chair = cushionChair();
  const FitScene scene = sceneOf(chair);
  const SurfaceMap& map = scene.parts[int(Compartment::Seat)].map;
  const float top = map.maxFront();
  const float zMid = map.uvMin().y + 0.5f * map.rows() * map.cellSize();
  const float zb = zMid - 0.05f, zt = zMid + 0.08f;
  Blob body = ellipsoid({0, 0, zb}, top, {0.12f, 0.06f, 0.06f}, 0.004f);
  const Blob thighs = ellipsoid({0, 0, zt}, top, {0.12f, 0.05f, 0.06f}, 0.004f);
  body.mesh.append(thighs.mesh);
  body.parts.resize(body.mesh.positions.size(), BodyPart::Thighs);
  SeatedBody seated;
  seated.mesh = &body.mesh;
  seated.parts = &body.parts;
  seated.mass_kg = 40;
  auto pivot = [&](double trunk, double thigh) { return (trunk * zb + 2 * thigh * zt) / (trunk + 2 * thigh); };
  struct Case {
    std::optional<Sex> sex;
    double expected;
  } cases[3] = {{Sex::Male, pivot(0.4346, 0.1416)},
                {Sex::Female, pivot(0.4257, 0.1478)},
                {std::nullopt, pivot(0.5 * (0.4346 + 0.4257), 0.5 * (0.1416 + 0.1478))}};
  for (const Case& c : cases) {
    seated.sex = c.sex;
    SeatDeformation d;
    ASSERT_TRUE(deformSeat(scene, chairTriangleMaterials(chair, ""), seated, DeformationOptions{}, &d).ok());
    EXPECT_NEAR(d.summary.pitchPivotZ_m, c.expected, 1e-5) << (c.sex ? sexName(*c.sex) : "unknown");
  }
  // The female table puts more of the mass in the thighs: her pivot lies further forward.
  EXPECT_GT(cases[1].expected, cases[0].expected + 1e-3);
}

// The paper's load model: the body weight shared by the receptor nodes within 10 mm of the skin.
TEST(SeatDeformation, PaperLoadModelSharesTheWeightOverTheReceptors) {
  const ChairAnalysis& chair = cushionChair();
  const FitScene scene = sceneOf(chair);
  const float top = scene.parts[int(Compartment::Seat)].map.maxFront();
  const Blob blob = ellipsoid({0, 0, 0}, top, {0.13f, 0.09f, 0.11f}, 0.002f);
  SeatedBody body;
  body.mesh = &blob.mesh;
  body.parts = &blob.parts;
  body.mass_kg = 20;
  DeformationOptions o;
  o.load = LoadModel::Paper;
  SeatDeformation d;
  ASSERT_TRUE(deformSeat(scene, chairTriangleMaterials(chair, ""), body, o, &d).ok());
  float lo = 1e30f, hi = 0;
  for (float p : d.nodePressure_kPa)
    if (p > 0) {
      lo = std::min(lo, p);
      hi = std::max(hi, p);
    }
  EXPECT_NEAR(lo, hi, 1e-3f * hi) << "every receptor carries G / A_touch";
  EXPECT_NEAR(hi * d.voxel_m * d.voxel_m * 1000 * float(d.contactVoxels), 20 * 9.81f, 0.01f * 20 * 9.81f);
}

// Plausibility against measured seat pressures. A mean man (ANSUR II: 1.756 m, 85.5 kg) fitted onto the
// generator's office chair (7 cm medium-foam seat) and onto its wooden dining chair. The measurements are
// of sitters with their feet on the floor, so the fit must have put them there (his popliteal height
// reaches these 46 cm seats); the seat then carries 75% of the weight. Ranges used:
//   contact area (pressure > 0.5 kPa): 630-1100 cm2 = the rear + front seat halves of BMC Biomed Eng
//     2018 (s12938-018-0621-2, ERGONOMICS.md), 838-877 cm2, +-25% (the relative spread of PMC7334977's
//     office-chair figure). PMC7334977's 394 +- 99 cm2 itself is not used: at the measured mean
//     pressures of 4-8 kPa it carries 160-315 N, under half of the 629 N the seat pan must carry here
//     (force = mean pressure x area), so that figure cannot describe this sitter's whole contact;
//   mean pressure over the contact: 4-8 kPa (BMC 2018: rear 7.1-8.1, front 3.5-4.9 kPa);
//   peak pressure: 20-45 kPa (BMC 2018: rear 36-41 kPa; the brief's range);
//   and a hard seat concentrates the load: smaller area and a higher peak than the cushion.
TEST(SeatDeformation, MeanManOnAnOfficeCushionAndAWoodenSeatMatchMeasurements) {
  REQUIRE_BODIES();
  const ChairAnalysis office = chairOf(defaultDesign(ChairKind::Office));
  const ChairAnalysis dining = chairOf(defaultDesign(ChairKind::Dining));
  struct Row {
    const char* name;
    const ChairAnalysis* chair;
    SeatDeformation d;
    bool fitFeet = false;
  } rows[2] = {{"office, medium foam", &office, {}}, {"dining, wood", &dining, {}}};
  for (Row& r : rows) {
    const auto seated = seatMeanMan(*r.chair);
    SeatedBody b = seated->body();
    r.fitFeet = b.feetOnFloor;
    ASSERT_TRUE(b.feetOnFloor) << r.name << ": the fit left the feet off the floor, unlike the measured sitters";
    const std::vector<int> mats = chairTriangleMaterials(*r.chair, "");
    const Status s = deformSeat(seated->scene, mats, b, DeformationOptions{}, &r.d);
    ASSERT_TRUE(s.ok()) << s.message;
    const SeatDeformation& d = r.d;
    EXPECT_TRUE(d.converged) << r.name;
    // Upright sitting loads the seat's rear half more than its front half (BMC 2018: rear 496-527 cm2 at
    // a mean 7.1-8.1 kPa against front 342-350 cm2 at 3.5-4.9 kPa, 2.1-2.8 times the front's load). The
    // halves split the pan's depth from the seat reference point (z = 0 in the seat frame).
    double rear = 0, front = 0;
    const float halfDepth = 0.5f * r.chair->seats[0].parameters.seatDepth_m;
    for (size_t a = 0; a < d.nodes; ++a)
      if (d.nodePressure_kPa[a] > 0 && d.nodeCompartment[a] == uint8_t(Compartment::Seat))
        (d.nodePositions[a].z < halfDepth ? rear : front) += d.nodePressure_kPa[a];
    std::printf("%s: rear half %.0f%% of the seat load\n", r.name, 100 * rear / std::max(1e-9, rear + front));
    EXPECT_GT(rear, front) << r.name;
    // Outputs line up with their inputs.
    EXPECT_EQ(d.chairVertexPressure_kPa.size(), seated->scene.mesh.vertexCount());
    EXPECT_EQ(d.deformedChair.vertexCount(), seated->scene.mesh.vertexCount());
    EXPECT_EQ(d.bodyVertexPressure_kPa.size(), seated->posed.vertexCount());
    EXPECT_EQ(d.triangleMaterial, mats);
    EXPECT_EQ(d.contactDisplacement_m.size(), d.contactVoxels);
    EXPECT_EQ(d.contactGradient.size(), d.contactVoxels);
    EXPECT_GT(d.contactVoxels, 100u);
    for (float g : d.contactGradient) EXPECT_TRUE(std::isfinite(g) && g >= 0);
    float bodyMax = 0, chairMax = 0;
    size_t bodyLoaded = 0, bodyLoadedButtocksThighs = 0;
    for (size_t v = 0; v < d.bodyVertexPressure_kPa.size(); ++v) {
      const float p = d.bodyVertexPressure_kPa[v];
      bodyMax = std::max(bodyMax, p);
      if (p > 0.5f) {
        ++bodyLoaded;
        const BodyPart part = seated->avatar.vertexParts[v];
        if (part == BodyPart::Buttocks || part == BodyPart::Thighs) ++bodyLoadedButtocksThighs;
      }
    }
    for (float p : d.chairVertexPressure_kPa) chairMax = std::max(chairMax, p);
    EXPECT_GT(bodyLoaded, 100u) << r.name;
    EXPECT_GT(bodyLoadedButtocksThighs, bodyLoaded / 2) << r.name;
    EXPECT_GT(bodyMax, 0.5f * d.summary.seatPeak_kPa) << r.name;
    EXPECT_GT(chairMax, 1.0f) << r.name;
    const PressureSummary& p = d.summary;
    EXPECT_NEAR(p.buttocksShare + p.thighsShare + p.backShare, 1.0f, 0.15f) << r.name;
    EXPECT_GT(p.buttocksShare, p.thighsShare) << r.name << ": upright sitting loads the buttocks most";
    // The seat's peak pressure lies under the ischial tuberosities when upright (Tang et al. 2010's finite
    // element model; ERGONOMICS facts): within the summary's own 5 cm (horizontal) of an IT estimate.
    size_t peakNode = 0;
    float peak = -1;
    for (size_t a = 0; a < d.nodes; ++a)
      if (d.nodeCompartment[a] == uint8_t(Compartment::Seat) && d.nodePressure_kPa[a] > peak) {
        peak = d.nodePressure_kPa[a];
        peakNode = a;
      }
    float toIT = 1e30f;
    for (const auto& it : p.ischialTuberosities)
      toIT = std::min(toIT, glm::length(glm::vec2(d.nodePositions[peakNode].x - it.x, d.nodePositions[peakNode].z - it.z)));
    std::printf("%s: seat peak %.1f kPa, %.1f cm from the nearer tuberosity\n", r.name, d.nodePressure_kPa[peakNode], 100 * toIT);
    EXPECT_LT(toIT, 0.05f) << r.name;
    EXPECT_NEAR(p.ischialTuberosities[0].y, seated->scene.srpHeight_m, 0.05f) << r.name;
  }
  const PressureSummary& foam = rows[0].d.summary;
  const PressureSummary& wood = rows[1].d.summary;
  std::printf("\nmean man (1.756 m, 85.5 kg), feet on the floor (the fit: office %s, dining %s), seat load 75%% of weight\n",
              rows[0].fitFeet ? "on" : "off", rows[1].fitFeet ? "on" : "off");
  std::printf("%-22s %10s %10s %10s %8s %8s %8s %8s %10s %10s %8s\n", "seat", "area_cm2", "mean_kPa", "peak_kPa", "IT<5cm",
              "buttock", "thigh", "back", "back_cm2", "back_kPa", "nodes");
  for (const Row& r : rows) {
    const PressureSummary& p = r.d.summary;
    std::printf("%-22s %10.0f %10.2f %10.1f %8.2f %8.2f %8.2f %8.2f %10.0f %10.2f %8zu\n", r.name, p.seatContact_m2 * 1e4,
                p.seatMean_kPa, p.seatPeak_kPa, p.ischialShare, p.buttocksShare, p.thighsShare, p.backShare, p.backContact_m2 * 1e4,
                p.backMean_kPa, r.d.nodes);
  }
  std::printf("%-22s %10s %10s %10s\n", "literature (office)", "630-1100", "4-8", "20-45");
  std::printf("(BMC Biomed Eng 2018: rear 496-527 + front 342-350 cm2, mean 7.1-8.1 / 3.5-4.9 kPa, peak 36-41 / 6.5-10.7 kPa;\n"
              " PMC7334977: seat pan 394 +- 99 cm2, backrest 81 +- 45 cm2)\n");
  EXPECT_GE(foam.seatContact_m2 * 1e4f, 630.0f);
  EXPECT_LE(foam.seatContact_m2 * 1e4f, 1100.0f);
  EXPECT_GE(foam.seatMean_kPa, 4.0f);
  EXPECT_LE(foam.seatMean_kPa, 8.0f);
  EXPECT_GE(foam.seatPeak_kPa, 20.0f);
  EXPECT_LE(foam.seatPeak_kPa, 45.0f);
  EXPECT_LT(wood.seatContact_m2, foam.seatContact_m2);
  EXPECT_GT(wood.seatPeak_kPa, foam.seatPeak_kPa);
  EXPECT_GT(wood.ischialShare, foam.ischialShare) << "a hard seat puts more of the load under the tuberosities";
  // The office chair's cushion is pressed in under the body; the wooden seat does not move.
  float officeMin = 0, diningMin = 0;
  for (const auto& u : rows[0].d.nodeDisplacements) officeMin = std::min(officeMin, u.y);
  for (const auto& u : rows[1].d.nodeDisplacements) diningMin = std::min(diningMin, u.y);
  EXPECT_LT(officeMin, -0.02f);
  EXPECT_EQ(diningMin, 0.0f);
  // ... and so is the office chair's mesh (a vertex by the mean of its triangles, a triangle by the
  // mean of its voxels: the seat top under the buttocks sinks by more than a centimetre).
  float meshMin = 0;
  for (size_t v = 0; v < rows[0].d.deformedChair.vertexCount(); ++v)
    meshMin = std::min(meshMin, rows[0].d.deformedChair.positions[v].y - office.scene.mesh.positions[v].y);
  EXPECT_LT(meshMin, -0.01f);
}

TEST(SeatDeformation, BadInputGivesAClearStatus) {
  const ChairAnalysis& chair = cushionChair();
  const FitScene scene = sceneOf(chair);
  const std::vector<int> mats = chairTriangleMaterials(chair, "");
  const float top = scene.parts[int(Compartment::Seat)].map.maxFront();
  Blob blob = ellipsoid({0, 0, 0}, top, {0.13f, 0.09f, 0.11f}, 0.003f, 12, 24);
  SeatedBody body;
  body.mesh = &blob.mesh;
  body.parts = &blob.parts;
  body.mass_kg = 30;
  SeatDeformation d;
  ASSERT_TRUE(deformSeat(scene, mats, body, DeformationOptions{}, &d).ok());
  auto expectError = [&](const FitScene& sc, const std::vector<int>& m, const SeatedBody& b, const DeformationOptions& o,
                         StatusCode code, const char* what) {
    SeatDeformation out;
    const Status s = deformSeat(sc, m, b, o, &out);
    EXPECT_EQ(s.code, code) << what << ": " << s.message;
    EXPECT_FALSE(s.message.empty()) << what;
    std::printf("%-26s -> %s: %s\n", what, statusCodeName(s.code), s.message.c_str());
  };
  const DeformationOptions o;
  SeatedBody none = body;
  none.mesh = nullptr;
  expectError(scene, mats, none, o, StatusCode::InvalidInput, "no body");
  TriangleMesh empty;
  none.mesh = &empty;
  expectError(scene, mats, none, o, StatusCode::InvalidInput, "empty body mesh");
  SeatedBody massless = body;
  massless.mass_kg = 0;
  expectError(scene, mats, massless, o, StatusCode::InvalidInput, "zero mass");
  massless.mass_kg = std::numeric_limits<float>::quiet_NaN();
  expectError(scene, mats, massless, o, StatusCode::InvalidInput, "NaN mass");
  Blob bad = blob;
  bad.mesh.positions[5].y = std::numeric_limits<float>::quiet_NaN();
  SeatedBody nan = body;
  nan.mesh = &bad.mesh;
  expectError(scene, mats, nan, o, StatusCode::InvalidInput, "NaN body vertex");
  std::vector<BodyPart> fewParts(3, BodyPart::Buttocks);
  SeatedBody parts = body;
  parts.parts = &fewParts;
  expectError(scene, mats, parts, o, StatusCode::InvalidInput, "part labels mismatch");
  expectError(FitScene(), {}, body, o, StatusCode::InvalidInput, "empty scene");
  expectError(scene, std::vector<int>(3, 0), body, o, StatusCode::InvalidInput, "material count mismatch");
  expectError(scene, std::vector<int>(mats.size(), 99), body, o, StatusCode::InvalidInput, "material index unknown");
  DeformationOptions unknown;
  unknown.material = "unobtainium";
  expectError(scene, mats, body, unknown, StatusCode::InvalidInput, "unknown material name");
  DeformationOptions badVoxel;
  badVoxel.voxel_m = std::numeric_limits<float>::quiet_NaN();
  expectError(scene, mats, body, badVoxel, StatusCode::InvalidInput, "NaN voxel size");
  DeformationOptions badShare;
  badShare.seatLoadShare = 1.5f;
  expectError(scene, mats, body, badShare, StatusCode::InvalidInput, "seat share > 1");
  Blob high = ellipsoid({0, 0, 0}, top + 0.2f, {0.13f, 0.09f, 0.11f}, 0, 12, 24);
  SeatedBody floating = body;
  floating.mesh = &high.mesh;
  floating.parts = &high.parts;
  expectError(scene, mats, floating, o, StatusCode::InvalidInput, "body 20 cm above the seat");
  Blob away = ellipsoid({2.0f, 0, 0}, top, {0.13f, 0.09f, 0.11f}, 0, 12, 24);
  SeatedBody beside = body;
  beside.mesh = &away.mesh;
  beside.parts = &away.parts;
  expectError(scene, mats, beside, o, StatusCode::InvalidInput, "body beside the chair");
  // A wooden seat deforms nothing but still gets pressures (from the body's tissue).
  DeformationOptions wood;
  wood.material = "wood";
  SeatDeformation w;
  ASSERT_TRUE(deformSeat(scene, mats, body, wood, &w).ok());
  EXPECT_GT(w.summary.seatPeak_kPa, 1.0f);
  for (const auto& u : w.nodeDisplacements) EXPECT_EQ(glm::length(u), 0.0f);
}
