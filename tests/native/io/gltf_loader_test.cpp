// glTF loading (gltf_loader.h): valid variants, and every malformed input gets a status with
// a one-line reason, never a crash or a hang.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "chairfit/chair/chair_analysis.h"
#include "chairfit/io/gltf_loader.h"
#include "support/gltf_builder.h"

using namespace chairfit;
using chairfit::testing::GltfBuilder;

namespace {

std::vector<uint8_t> chairGlb(GltfBuilder* b = nullptr) {
  GltfBuilder local;
  GltfBuilder& g = b ? *b : local;
  std::vector<glm::vec3> p;
  std::vector<uint32_t> i;
  chairfit::testing::simpleChair(&p, &i);
  g.addMesh(p, i, "chair");
  return g.glb();
}

Status load(const std::vector<uint8_t>& bytes, const ExternalFiles& ext = {}, LoadedScene* out = nullptr) {
  LoadedScene scene;
  return loadGltf(bytes.data(), bytes.size(), ext, LoadLimits{}, out ? out : &scene);
}

std::vector<uint8_t> bytesOf(const std::string& s) { return {s.begin(), s.end()}; }

void expectOneLine(const Status& s) {
  EXPECT_FALSE(s.ok());
  EXPECT_FALSE(s.message.empty());
  EXPECT_EQ(s.message.find('\n'), std::string::npos) << s.message;
}

}  // namespace

TEST(GltfLoader, LoadsGlb) {
  LoadedScene scene;
  ASSERT_TRUE(load(chairGlb(), {}, &scene).ok());
  EXPECT_EQ(scene.mesh.triangleCount(), 6u * 12u);
  EXPECT_EQ(scene.triangleNode.size(), scene.mesh.triangleCount());
}

TEST(GltfLoader, LoadsGltfWithExternalBuffer) {
  GltfBuilder b;
  chairGlb(&b);
  LoadedScene scene;
  ASSERT_TRUE(load(bytesOf(b.gltf("chair%20data.bin")), {{"chair data.bin", b.bin()}}, &scene).ok());
  EXPECT_EQ(scene.mesh.triangleCount(), 72u);
  EXPECT_EQ(externalBufferUris(bytesOf(b.gltf("x.bin")).data(), b.gltf("x.bin").size()), std::vector<std::string>{"x.bin"});
}

TEST(GltfLoader, AppliesTrsAndMatrixTransforms) {
  GltfBuilder b;
  std::vector<glm::vec3> p = {{0, 0, 0}, {1, 0, 0}, {0, 0, 1}};
  b.addMesh(p, {0, 1, 2});
  b.doc()["nodes"][0]["translation"] = {0, 2, 0};
  b.doc()["nodes"][0]["scale"] = {0.5, 0.5, 0.5};
  LoadedScene s1;
  ASSERT_TRUE(load(b.glb(), {}, &s1).ok());
  EXPECT_FLOAT_EQ(s1.mesh.positions[1].x, 0.5f);
  EXPECT_FLOAT_EQ(s1.mesh.positions[1].y, 2.0f);
  // The same as a parent matrix: child of a node whose column-major matrix translates by (1, 0, 0).
  b.doc()["nodes"].push_back({{"matrix", {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 1, 0, 0, 1}}, {"children", {0}}});
  b.doc()["scenes"][0]["nodes"] = {1};
  LoadedScene s2;
  ASSERT_TRUE(load(b.glb(), {}, &s2).ok());
  EXPECT_FLOAT_EQ(s2.mesh.positions[1].x, 1.5f);
}

TEST(GltfLoader, StripsFansAndNonIndexed) {
  for (int mode : {5, 6}) {
    GltfBuilder b;
    std::vector<glm::vec3> p = {{0, 0, 0}, {1, 0, 0}, {0, 0, 1}, {1, 0, 1}};
    b.addMesh(p, {0, 1, 2, 3});
    b.doc()["meshes"][0]["primitives"][0]["mode"] = mode;
    LoadedScene s;
    ASSERT_TRUE(load(b.glb(), {}, &s).ok());
    EXPECT_EQ(s.mesh.triangleCount(), 2u) << "mode " << mode;
  }
  GltfBuilder b;
  b.addMesh({{0, 0, 0}, {1, 0, 0}, {0, 0, 1}, {1, 0, 1}, {2, 0, 1}, {1, 0, 2}}, {});
  LoadedScene s;
  ASSERT_TRUE(load(b.glb(), {}, &s).ok());
  EXPECT_EQ(s.mesh.triangleCount(), 2u);
}

TEST(GltfLoader, SkipsZeroAreaTriangles) {
  GltfBuilder b;
  b.addMesh({{0, 0, 0}, {1, 0, 0}, {0, 0, 1}, {2, 0, 0}}, {0, 1, 2, 0, 1, 3});
  LoadedScene s;
  ASSERT_TRUE(load(b.glb(), {}, &s).ok());
  EXPECT_EQ(s.mesh.triangleCount(), 1u);
  ASSERT_FALSE(s.warnings.empty());
}

TEST(GltfLoader, ReadsExtrasAndOmiSeat) {
  GltfBuilder b;
  chairGlb(&b);
  b.doc()["nodes"][0]["extras"] = {{"chairfit", {{"part", "seat"}}}};
  b.doc()["nodes"][0]["extensions"] = {{"OMI_seat", {{"back", {0, 0.45, -0.2}}, {"knee", {0, 0.45, 0.2}}, {"foot", {0, 0, 0.3}}}}};
  b.doc()["extensionsUsed"] = {"OMI_seat"};
  LoadedScene s;
  ASSERT_TRUE(load(b.glb(), {}, &s).ok());
  EXPECT_EQ(s.nodes[0].extrasPart, Part::Seat);
  ASSERT_EQ(s.omiSeats.size(), 1u);
  EXPECT_FLOAT_EQ(s.omiSeats[0].knee.z, 0.2f);
}

// ---- malformed inputs: each a clear one-line reason ----

TEST(GltfLoaderBadInput, EmptyFile) {
  const Status s = load({});
  expectOneLine(s);
  EXPECT_NE(s.message.find("empty"), std::string::npos);
}

TEST(GltfLoaderBadInput, TruncatedGlb) {
  auto glb = chairGlb();
  glb.resize(glb.size() / 2);
  const Status s = load(glb);
  expectOneLine(s);
  EXPECT_NE(s.message.find("truncated"), std::string::npos) << s.message;
}

TEST(GltfLoaderBadInput, HeaderClaimingTwoGigabytes) {
  auto glb = chairGlb();
  const uint32_t big = 2u << 30;
  for (int i = 0; i < 4; ++i) glb[8 + i] = uint8_t(big >> (8 * i));
  const Status s = load(glb);
  expectOneLine(s);
  EXPECT_EQ(s.code, StatusCode::TooLarge);
  EXPECT_NE(s.message.find("2.0 GB"), std::string::npos) << s.message;
}

TEST(GltfLoaderBadInput, BadJson) {
  const Status s = load(bytesOf("{\"asset\": {\"version\": \"2.0\"}, \"nodes\": [ {\"mesh\": 0,, }"));
  expectOneLine(s);
  EXPECT_NE(s.message.find("JSON"), std::string::npos) << s.message;
}

TEST(GltfLoaderBadInput, Zip) {
  std::vector<uint8_t> zip = {'P', 'K', 3, 4, 20, 0, 0, 0, 8, 0};
  zip.resize(200, 0);
  const Status s = load(zip);
  expectOneLine(s);
  EXPECT_NE(s.message.find("zip"), std::string::npos);
}

TEST(GltfLoaderBadInput, NotGltfAtAll) {
  const Status s = load(bytesOf("solid cube\nfacet normal 0 0 1\n"));
  expectOneLine(s);
}

TEST(GltfLoaderBadInput, MissingBuffer) {
  GltfBuilder b;
  chairGlb(&b);
  const Status s = load(bytesOf(b.gltf("chair.bin")));
  expectOneLine(s);
  EXPECT_NE(s.message.find("missing buffer file 'chair.bin'"), std::string::npos) << s.message;
}

TEST(GltfLoaderBadInput, AccessorLargerThanBuffer) {
  GltfBuilder b;
  chairGlb(&b);
  b.doc()["accessors"][0]["count"] = 100000;
  const Status s = load(b.glb());
  expectOneLine(s);
  EXPECT_NE(s.message.find("larger than its bufferView"), std::string::npos) << s.message;
}

TEST(GltfLoaderBadInput, BufferViewPastBuffer) {
  GltfBuilder b;
  chairGlb(&b);
  b.doc()["bufferViews"][0]["byteLength"] = 1 << 24;
  const Status s = load(b.glb());
  expectOneLine(s);
}

TEST(GltfLoaderBadInput, IndexOutOfRange) {
  GltfBuilder b;
  b.addMesh({{0, 0, 0}, {1, 0, 0}, {0, 0, 1}}, {0, 1, 7});
  const Status s = load(b.glb());
  expectOneLine(s);
  EXPECT_NE(s.message.find("index out of range"), std::string::npos) << s.message;
}

TEST(GltfLoaderBadInput, NanPositions) {
  GltfBuilder b;
  const float nan = std::numeric_limits<float>::quiet_NaN();
  b.addMesh({{0, 0, 0}, {nan, 0, 0}, {0, 0, 1}}, {0, 1, 2});
  const Status s = load(b.glb());
  expectOneLine(s);
  EXPECT_NE(s.message.find("NaN"), std::string::npos) << s.message;
}

TEST(GltfLoaderBadInput, NodeCycle) {
  GltfBuilder b;
  chairGlb(&b);
  b.doc()["nodes"].push_back({{"children", {2}}});
  b.doc()["nodes"].push_back({{"children", {1}}});
  b.doc()["scenes"][0]["nodes"] = {0, 1};
  const Status s = load(b.glb());
  expectOneLine(s);
  EXPECT_NE(s.message.find("cycle"), std::string::npos) << s.message;
}

TEST(GltfLoaderBadInput, SelfParentNode) {
  GltfBuilder b;
  chairGlb(&b);
  b.doc()["nodes"][0]["children"] = {0};
  const Status s = load(b.glb());
  expectOneLine(s);
}

TEST(GltfLoaderBadInput, NoTriangles) {
  GltfBuilder b;
  b.addMesh({{0, 0, 0}, {1, 0, 0}}, {0, 1});
  b.doc()["meshes"][0]["primitives"][0]["mode"] = 1;  // LINES
  const Status s = load(b.glb());
  expectOneLine(s);
  EXPECT_NE(s.message.find("no triangles"), std::string::npos) << s.message;
}

TEST(GltfLoaderBadInput, CompressedMeshNamesTheExtension) {
  for (const char* ext : {"KHR_draco_mesh_compression", "EXT_meshopt_compression"}) {
    GltfBuilder b;
    chairGlb(&b);
    b.doc()["extensionsUsed"] = {ext};
    b.doc()["extensionsRequired"] = {ext};
    const Status s = load(b.glb());
    expectOneLine(s);
    EXPECT_EQ(s.code, StatusCode::Unsupported);
    EXPECT_NE(s.message.find(ext), std::string::npos) << s.message;
  }
}

TEST(GltfLoaderBadInput, NothingToSitOn) {
  // A vertical wall and a thin pole: triangles, but no upward-facing surface a person fits on.
  GltfBuilder b;
  std::vector<glm::vec3> p;
  std::vector<uint32_t> i;
  chairfit::testing::addBox({-0.5f, 0.0f, 0.0f}, {0.5f, 1.0f, 0.02f}, &p, &i);
  chairfit::testing::addBox({1.0f, 0.0f, 0.0f}, {1.05f, 1.0f, 0.05f}, &p, &i);
  b.addMesh(p, i, "wall");
  const auto glb = b.glb();
  ChairAnalysis a;
  const Status s = analyseChair(glb.data(), glb.size(), {}, ChairAnalysisOptions{}, &a);
  expectOneLine(s);
  EXPECT_EQ(s.code, StatusCode::NoSeat);
  EXPECT_NE(s.message.find("sit"), std::string::npos);
}

TEST(GltfLoaderBadInput, RandomBytesNeverCrash) {
  // Seeded fuzz: random corruptions of a valid GLB must all return (ok or a one-line error).
  const auto good = chairGlb();
  uint32_t seed = 12345;
  auto rnd = [&] { seed = seed * 1664525u + 1013904223u; return seed >> 8; };
  for (int iter = 0; iter < 300; ++iter) {
    auto bad = good;
    const int flips = 1 + int(rnd() % 8);
    for (int f = 0; f < flips; ++f) bad[rnd() % bad.size()] = uint8_t(rnd());
    if (rnd() % 4 == 0) bad.resize(rnd() % bad.size());
    ChairAnalysis a;
    const Status s = analyseChair(bad.data(), bad.size(), {}, ChairAnalysisOptions{}, &a);
    if (!s.ok()) EXPECT_EQ(s.message.find('\n'), std::string::npos) << "seed iteration " << iter << ": " << s.message;
  }
}
