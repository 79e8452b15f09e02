// Furniture analysis: generated pieces measured against the sizes they were built with, the corpus
// furniture classified as its README names it, the corpus chairs still seating, and bad input refused.
// Tolerances, set before any result was seen: heights read from the 1 cm up-face histogram within 1 cm
// (top, mattress top, thickness); sizes from face extents within 2 cm; the knee space, read on surface
// voxels of up to 2 cm, within 3 cm; handle heights (part centres) within 2 cm.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "chairfit/furniture/furniture_analysis.h"
#include "chairfit/furniture/furniture_generator.h"
#include "chairfit/io/glb_writer.h"
#include "support/files.h"
#include "support/gltf_builder.h"

namespace chairfit {
namespace {

using testing::corpusDir;
using testing::readFileBytes;

std::vector<uint8_t> generatedGlb(const FurnitureDesign& d, FurnitureExpected* e, bool labelled = true) {
  GeneratedChair piece;
  EXPECT_TRUE(generateFurniture(d, &piece, e).ok());
  std::vector<uint8_t> glb;
  GlbWriteOptions o;
  o.labelled = labelled;
  EXPECT_TRUE(writeChairGlb(piece, o, &glb).ok());
  return glb;
}

FurnitureAnalysis analyse(const std::vector<uint8_t>& bytes, const FurnitureOptions& o = {}) {
  FurnitureAnalysis a;
  const Status s = analyseFurniture(bytes.data(), bytes.size(), {}, o, &a);
  EXPECT_TRUE(s.ok()) << s.message;
  return a;
}

const glm::vec3 kFronts[4] = {{0, 0, 1}, {0, 0, -1}, {1, 0, 0}, {-1, 0, 0}};

TEST(FurnitureGenerated, DeskMeasuredAsBuiltFacingEachWay) {
  for (const glm::vec3& front : kFronts) {
    FurnitureDesign d;
    d.front = front;
    FurnitureExpected e;
    const FurnitureAnalysis a = analyse(generatedGlb(d, &e));
    SCOPED_TRACE(furnitureReportJson(a, "desk").dump());
    EXPECT_EQ(std::string(furnitureKindName(a.kind)), "desk");
    EXPECT_NEAR(glm::dot(a.forward, front), 1.0f, 1e-4f);
    const auto& p = a.parameters;
    ASSERT_TRUE(p.topHeight_m && p.topThickness_m && p.kneeClearanceHeight_m && p.kneeClearanceDepth_m);
    EXPECT_NEAR(*p.topHeight_m, e.topHeight_m, 0.01f);
    EXPECT_NEAR(*p.topThickness_m, e.topThickness_m, 0.01f);
    EXPECT_NEAR(*p.topWidth_m, d.width_m, 0.02f);
    EXPECT_NEAR(*p.topDepth_m, d.depth_m, 0.02f);
    EXPECT_NEAR(*p.kneeClearanceHeight_m, e.kneeClearanceHeight_m, 0.03f);
    EXPECT_NEAR(*p.kneeClearanceDepth_m, e.kneeClearanceDepth_m, 0.03f);
    // the free width: between the left legs and the pedestal
    EXPECT_NEAR(*p.kneeClearanceWidth_m, d.width_m - d.pedestalWidth_m - d.legSize_m, 0.03f);
    bool pedestal = false;
    for (const auto& s : p.kneeBlockedBy) pedestal |= s.find("pedestal") != std::string::npos;
    EXPECT_TRUE(pedestal);
  }
}

TEST(FurnitureGenerated, TableOpenAllRound) {
  FurnitureDesign d;
  d.kind = FurnitureDesignKind::Table;
  d.width_m = 1.6f, d.depth_m = 0.9f, d.topHeight_m = 0.75f;
  FurnitureExpected e;
  const FurnitureAnalysis a = analyse(generatedGlb(d, &e, false));
  SCOPED_TRACE(furnitureReportJson(a, "table").dump());
  EXPECT_EQ(std::string(furnitureKindName(a.kind)), "table");
  ASSERT_TRUE(a.parameters.topHeight_m && a.parameters.kneeClearanceHeight_m && a.parameters.kneeClearanceDepth_m);
  EXPECT_NEAR(*a.parameters.topHeight_m, 0.75f, 0.01f);
  EXPECT_NEAR(*a.parameters.kneeClearanceHeight_m, e.kneeClearanceHeight_m, 0.03f);
  EXPECT_NEAR(*a.parameters.kneeClearanceDepth_m, d.depth_m, 0.03f);
}

TEST(FurnitureGenerated, BedWithItsHeadEnd) {
  for (const glm::vec3& front : kFronts) {
    FurnitureDesign d;
    d.kind = FurnitureDesignKind::Bed;
    d.front = front;
    FurnitureExpected e;
    const FurnitureAnalysis a = analyse(generatedGlb(d, &e));
    SCOPED_TRACE(furnitureReportJson(a, "bed").dump());
    EXPECT_EQ(std::string(furnitureKindName(a.kind)), "bed");
    const auto& p = a.parameters;
    ASSERT_TRUE(p.mattressTopHeight_m && p.length_m && p.width_m && p.headEnd);
    EXPECT_NEAR(*p.mattressTopHeight_m, e.mattressTopHeight_m, 0.01f);
    EXPECT_NEAR(*p.length_m, e.length_m, 0.02f);
    EXPECT_NEAR(*p.width_m, e.width_m, 0.02f);
    EXPECT_NEAR(glm::dot(*p.headEnd, -front), 1.0f, 1e-4f);  // built with the head away from the front
    EXPECT_NEAR(glm::dot(a.forward, front), 1.0f, 1e-4f);
  }
}

TEST(FurnitureGenerated, CabinetHandlesAndDrawers) {
  for (const glm::vec3& front : kFronts) {
    FurnitureDesign d;
    d.kind = FurnitureDesignKind::Cabinet;
    d.drawers = 4;
    d.cabinetHeight_m = 1.3f;
    d.front = front;
    FurnitureExpected e;
    const FurnitureAnalysis a = analyse(generatedGlb(d, &e));
    SCOPED_TRACE(furnitureReportJson(a, "cabinet").dump());
    EXPECT_EQ(std::string(furnitureKindName(a.kind)), "cabinet");
    EXPECT_NEAR(glm::dot(a.forward, front), 1.0f, 1e-4f);
    const auto& p = a.parameters;
    ASSERT_EQ(p.handles.size(), e.handleHeights_m.size());
    for (size_t i = 0; i < p.handles.size(); ++i) {
      EXPECT_NEAR(p.handles[i].height_m, e.handleHeights_m[i], 0.02f);
      EXPECT_EQ(p.handles[i].opens, "drawer_" + std::to_string(i + 1));
    }
    ASSERT_TRUE(p.topHeight_m);
    EXPECT_NEAR(*p.topHeight_m, d.cabinetHeight_m, 0.01f);
  }
}

TEST(FurnitureGenerated, ShelfBoardsAndItsOpenFront) {
  for (const glm::vec3& front : kFronts) {
    FurnitureDesign d;
    d.kind = FurnitureDesignKind::Shelf;
    d.cabinetHeight_m = 1.8f, d.cabinetWidth_m = 0.8f, d.cabinetDepth_m = 0.3f, d.boards = 4;
    d.front = front;
    FurnitureExpected e;
    const FurnitureAnalysis a = analyse(generatedGlb(d, &e, false));
    SCOPED_TRACE(furnitureReportJson(a, "shelf").dump());
    EXPECT_EQ(std::string(furnitureKindName(a.kind)), "shelf");
    EXPECT_NEAR(glm::dot(a.forward, front), 1.0f, 1e-4f);
    ASSERT_EQ(a.parameters.shelfHeights_m.size(), e.shelfHeights_m.size());
    for (size_t i = 0; i < e.shelfHeights_m.size(); ++i) EXPECT_NEAR(a.parameters.shelfHeights_m[i], e.shelfHeights_m[i], 0.01f);
    EXPECT_TRUE(a.parameters.handles.empty());
  }
}

TEST(FurnitureGenerated, CabinetDrawerBottomsAreNotShelves) {
  FurnitureDesign d;
  d.kind = FurnitureDesignKind::Cabinet;
  FurnitureExpected e;
  const FurnitureAnalysis a = analyse(generatedGlb(d, &e));
  // the generated drawers are fronts only: no board inside but the body's own faces
  for (float y : a.parameters.shelfHeights_m) EXPECT_LT(y, d.cabinetHeight_m - 0.03f);
  EXPECT_EQ(a.parameters.drawerFronts, d.drawers);
}

TEST(FurnitureGenerated, ScaleAutoRestoresAGameScaleDesk) {
  FurnitureDesign d;
  FurnitureExpected e;
  GeneratedChair piece;
  ASSERT_TRUE(generateFurniture(d, &piece, &e).ok());
  for (auto& p : piece.mesh.mesh.positions) p *= 1.5f;  // game packs draw about 1.5x real
  std::vector<uint8_t> glb;
  ASSERT_TRUE(writeChairGlb(piece, GlbWriteOptions{}, &glb).ok());
  const FurnitureAnalysis asDrawn = analyse(glb);
  SCOPED_TRACE(furnitureReportJson(asDrawn, "big desk").dump());
  ASSERT_FALSE(asDrawn.warnings.empty());
  EXPECT_EQ(asDrawn.warnings[0].code, "suspectScale");
  ASSERT_TRUE(asDrawn.warnings[0].suggestedFactor);
  EXPECT_EQ(std::string(furnitureKindName(asDrawn.kind)), "desk");
  EXPECT_NEAR(*asDrawn.parameters.topHeight_m, 1.5f * 0.74f, 0.015f);  // measured as drawn
  FurnitureOptions o;
  o.scale.choice = ScaleChoice::Suggested;
  const FurnitureAnalysis scaled = analyse(glb, o);
  EXPECT_NEAR(*scaled.parameters.topHeight_m, 0.74f, 0.02f);
  EXPECT_NEAR(scaled.scaleFactor, *asDrawn.warnings[0].suggestedFactor, 1e-4f);
}

TEST(FurnitureBadInput, NotFurnitureIsRefusedWithOneLine) {
  auto refused = [](const std::vector<uint8_t>& bytes) {
    FurnitureAnalysis a;
    const Status s = analyseFurniture(bytes.data(), bytes.size(), {}, FurnitureOptions{}, &a);
    EXPECT_FALSE(s.ok());
    EXPECT_EQ(s.message.find('\n'), std::string::npos);
    return s.message;
  };
  // a flat plane 1 x 1 m
  testing::GltfBuilder plane;
  plane.addMesh({{0, 0, 0}, {1, 0, 0}, {1, 0, 1}, {0, 0, 1}}, {0, 2, 1, 0, 3, 2}, "plane");
  EXPECT_NE(refused(plane.glb()).find("flat"), std::string::npos);
  // a lone sphere of radius 0.4 m: no flat surface
  std::vector<glm::vec3> pos;
  std::vector<uint32_t> idx;
  const int nu = 24, nv = 12;
  for (int i = 0; i <= nv; ++i)
    for (int j = 0; j < nu; ++j) {
      const float th = 3.14159265f * i / nv, ph = 6.2831853f * j / nu;
      pos.push_back(glm::vec3(std::sin(th) * std::cos(ph), 1 + std::cos(th), std::sin(th) * std::sin(ph)) * 0.4f);
    }
  for (int i = 0; i < nv; ++i)
    for (int j = 0; j < nu; ++j) {
      const uint32_t a = i * nu + j, b = i * nu + (j + 1) % nu, c = a + nu, dd = b + nu;
      idx.insert(idx.end(), {a, c, b, b, c, dd});
    }
  testing::GltfBuilder sphere;
  sphere.addMesh(pos, idx, "ball");
  EXPECT_NE(refused(sphere.glb()).find("no flat"), std::string::npos);
  // a bed-sized piece whose top slopes like a roof: no flat top to lie on
  testing::GltfBuilder roof;
  roof.addMesh({{-0.45f, 0.3f, -1}, {0.45f, 0.3f, -1}, {0, 0.7f, -1}, {-0.45f, 0.3f, 1}, {0.45f, 0.3f, 1}, {0, 0.7f, 1}},
               {0, 2, 1, 3, 4, 5, 0, 3, 5, 0, 5, 2, 1, 2, 5, 1, 5, 4, 0, 1, 4, 0, 4, 3}, "bed");
  EXPECT_NE(refused(roof.glb()).find("no flat"), std::string::npos);
  // an empty file, and NaN vertices
  refused({});
  testing::GltfBuilder nan;
  nan.addMesh({{0, 0, 0}, {std::nanf(""), 1, 0}, {0, 1, 1}}, {0, 1, 2}, "nan");
  refused(nan.glb());
}

TEST(FurnitureUnknown, APlatformFitsNoKindAndSaysWhy) {
  // a closed slab 2 x 2 m, 0.1 m high: no table, bed, cabinet or seat height
  testing::GltfBuilder slab;
  slab.addMesh({{-1, 0, -1}, {1, 0, -1}, {1, 0.1f, -1}, {-1, 0.1f, -1}, {-1, 0, 1}, {1, 0, 1}, {1, 0.1f, 1}, {-1, 0.1f, 1}},
               {4, 5, 6, 4, 6, 7, 1, 0, 3, 1, 3, 2, 5, 1, 2, 5, 2, 6, 0, 4, 7, 0, 7, 3, 7, 6, 2, 7, 2, 3, 0, 1, 5, 0, 5, 4}, "slab");
  const auto bytes = slab.glb();
  const FurnitureAnalysis a = analyse(bytes);
  SCOPED_TRACE(furnitureReportJson(a, "slab").dump());
  EXPECT_EQ(std::string(furnitureKindName(a.kind)), "unknown");
  EXPECT_GE(a.evidence.size(), 2u);
}

// ---- the corpus ------------------------------------------------------------------------------------
struct CorpusPiece {
  const char* file;
  const char* kind;  // as the corpus README names it
};

class FurnitureCorpus : public ::testing::TestWithParam<CorpusPiece> {};

TEST_P(FurnitureCorpus, ClassifiedAsTheReadmeSays) {
  const std::string path = corpusDir() + "/" + GetParam().file;
  std::vector<uint8_t> bytes;
  if (!readFileBytes(path, &bytes)) GTEST_SKIP() << "corpus absent: " << path;
  FurnitureAnalysis a;
  const Status s = analyseFurniture(bytes.data(), bytes.size(), testing::externalsBeside(path, bytes), FurnitureOptions{}, &a);
  ASSERT_TRUE(s.ok()) << s.message;
  const std::string report = furnitureReportJson(a, GetParam().file).dump();
  std::printf("%s\n", report.c_str());
  EXPECT_EQ(std::string(furnitureKindName(a.kind)), GetParam().kind) << report;
}

INSTANTIATE_TEST_SUITE_P(Furniture, FurnitureCorpus,
                         ::testing::Values(CorpusPiece{"furniture/office_desk.glb", "desk"},
                                           CorpusPiece{"furniture/square_table.glb", "table"},
                                           CorpusPiece{"furniture/filing_cabinet.glb", "cabinet"},
                                           CorpusPiece{"furniture/chest_of_drawers_01.glb", "cabinet"},
                                           CorpusPiece{"furniture/kenney_bedSingle.glb", "bed"},
                                           CorpusPiece{"furniture/kenney_desk.glb", "desk"},
                                           CorpusPiece{"furniture/kenney_kitchenCabinet.glb", "cabinet"},
                                           CorpusPiece{"furniture/kaykit/bed_single_A.gltf", "bed"}));

class FurnitureCorpusChairs : public ::testing::TestWithParam<const char*> {};

TEST_P(FurnitureCorpusChairs, StillSeating) {
  const std::string path = corpusDir() + "/chairs/" + GetParam();
  std::vector<uint8_t> bytes;
  if (!readFileBytes(path, &bytes)) GTEST_SKIP() << "corpus absent: " << path;
  FurnitureAnalysis a;
  const Status s = analyseFurniture(bytes.data(), bytes.size(), testing::externalsBeside(path, bytes), FurnitureOptions{}, &a);
  ASSERT_TRUE(s.ok()) << s.message;
  const std::string report = furnitureReportJson(a, GetParam()).dump();
  std::printf("%s\n", report.c_str());
  EXPECT_TRUE(isSeating(a.kind)) << report;
}

INSTANTIATE_TEST_SUITE_P(FurnitureCorpus, FurnitureCorpusChairs,
                         ::testing::Values("dining_chair_01.glb", "office_chair.glb", "lounge_chair_01.glb", "park_bench.glb",
                                           "pub_stool.glb", "folding_chair_01.glb", "deck_chair.glb", "wooden_chair_01.glb",
                                           "kenney_chair.glb", "kenney_chairDesk.glb", "kenney_loungeSofa.glb", "kenney_stoolBar.glb",
                                           "kenney_desk_chairArms.glb", "kaykit/armchair.gltf", "kaykit/chair_A.gltf"));

}  // namespace
}  // namespace chairfit
