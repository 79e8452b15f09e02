// Seat materials (seat/seat_materials.h): the presets' numbers against their sources, names to
// presets, and the per-triangle material of generated chairs from their glTF names and the upholstery flag.
#include <gtest/gtest.h>

#include <cstdio>
#include <map>

#include "chairfit/chair/chair_analysis.h"
#include "chairfit/chair/chair_generator.h"
#include "chairfit/io/glb_writer.h"
#include "chairfit/seat/seat_materials.h"

using namespace chairfit;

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

int materialIndex(const char* name) { return int(findSeatMaterial(name) - seatMaterials().data()); }

}  // namespace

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
