// The glTF features product files use, read by the core (gltf_loader.h): EXT_mesh_gpu_instancing, sparse
// accessors, KHR_texture_transform and KHR_materials_variants (with the seat material a variant names,
// seat_materials.h). Each feature on a file built here with known geometry, written once with the feature
// and once plainly, and on corpus chairs rewritten to use it.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <set>

#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtc/quaternion.hpp>

#include "chairfit/avatar/rigged_avatar.h"
#include "chairfit/chair/chair_analysis.h"
#include "chairfit/io/gltf_loader.h"
#include "chairfit/seat/seat_materials.h"
#include "support/files.h"
#include "support/gltf_builder.h"

using namespace chairfit;
using chairfit::testing::addBox;
using chairfit::testing::GltfBuilder;
using nlohmann::json;

namespace {

constexpr int kFloat = 5126, kUByte = 5121, kUShort = 5123, kUInt = 5125;

// A GLB's JSON and BIN chunk, to rewrite a file and append data to its one buffer.
struct Glb {
  json doc;
  std::vector<uint8_t> bin;
};

Glb splitGlb(const std::vector<uint8_t>& g) {
  auto u32 = [&](size_t o) { return uint32_t(g[o]) | uint32_t(g[o + 1]) << 8 | uint32_t(g[o + 2]) << 16 | uint32_t(g[o + 3]) << 24; };
  Glb out;
  const uint32_t jsonLength = u32(12);
  out.doc = json::parse(g.begin() + 20, g.begin() + 20 + jsonLength);
  const size_t binAt = 20 + jsonLength;
  if (binAt + 8 <= g.size()) out.bin.assign(g.begin() + binAt + 8, g.begin() + binAt + 8 + u32(binAt));
  return out;
}

std::vector<uint8_t> joinGlb(Glb glb) {
  while (glb.bin.size() % 4) glb.bin.push_back(0);
  glb.doc["buffers"] = {{{"byteLength", glb.bin.size()}}};
  std::string text = glb.doc.dump();
  while (text.size() % 4) text.push_back(' ');
  std::vector<uint8_t> out;
  auto put = [&](uint32_t v) { for (int i = 0; i < 4; ++i) out.push_back(uint8_t(v >> (8 * i))); };
  put(0x46546C67); put(2); put(uint32_t(12 + 8 + text.size() + 8 + glb.bin.size()));
  put(uint32_t(text.size())); put(0x4E4F534A);
  out.insert(out.end(), text.begin(), text.end());
  put(uint32_t(glb.bin.size())); put(0x004E4942);
  out.insert(out.end(), glb.bin.begin(), glb.bin.end());
  return out;
}

// Appends `bytes` to the buffer as a new bufferView; returns its index.
int appendView(json& doc, std::vector<uint8_t>& bin, const void* data, size_t bytes) {
  while (bin.size() % 4) bin.push_back(0);
  const size_t offset = bin.size();
  bin.resize(offset + bytes);
  std::memcpy(bin.data() + offset, data, bytes);
  if (!doc.contains("bufferViews")) doc["bufferViews"] = json::array();
  doc["bufferViews"].push_back({{"buffer", 0}, {"byteOffset", offset}, {"byteLength", bytes}});
  return int(doc["bufferViews"].size()) - 1;
}

// Appends a packed accessor over new data; returns its index.
int appendAccessor(json& doc, std::vector<uint8_t>& bin, const void* data, size_t bytes, int componentType, size_t count,
                   const char* type) {
  const int view = appendView(doc, bin, data, bytes);
  doc["accessors"].push_back({{"bufferView", view}, {"componentType", componentType}, {"count", count}, {"type", type}});
  return int(doc["accessors"].size()) - 1;
}

Status load(const std::vector<uint8_t>& bytes, LoadedScene* out, const ExternalFiles& ext = {}) {
  return loadGltf(bytes.data(), bytes.size(), ext, LoadLimits{}, out);
}

void expectOneLineNaming(const Status& s, const std::vector<std::string>& words) {
  EXPECT_FALSE(s.ok());
  EXPECT_EQ(s.message.find('\n'), std::string::npos) << s.message;
  for (const auto& w : words) EXPECT_NE(s.message.find(w), std::string::npos) << "'" << w << "' not in: " << s.message;
}

// The scene's vertices on a 0.1 mm grid, sorted: two scenes hold the same geometry when these are equal,
// whatever order their nodes were written in.
std::vector<std::array<long, 3>> vertexSet(const LoadedScene& s) {
  std::vector<std::array<long, 3>> v;
  for (const auto& p : s.mesh.positions) v.push_back({std::lround(p.x * 1e4), std::lround(p.y * 1e4), std::lround(p.z * 1e4)});
  std::sort(v.begin(), v.end());
  return v;
}

// ---- an office-like chair whose five legs and five casters are one mesh each ----
//
//        back                  seat 0.45-0.52 m, column 0.10-0.45 m,
//      |======|                legs 0.06-0.10 m reaching 0.30 m out at 72-degree steps,
//      |______|  seat          casters 0-0.06 m at the legs' ends: the floor is the casters' bottom, y = 0.
//         ||     column
//   o----+----o  legs, casters

constexpr int kSpokes = 5;
constexpr float kSpokeReach = 0.30f;

glm::quat spokeRotation(int i) { return glm::angleAxis(glm::radians(72.0f * i), glm::vec3(0, 1, 0)); }
glm::vec3 casterPosition(int i) { return spokeRotation(i) * glm::vec3(kSpokeReach, 0, 0); }

void officeTop(GltfBuilder* b) {
  std::vector<glm::vec3> p;
  std::vector<uint32_t> idx;
  addBox({-0.25f, 0.45f, -0.23f}, {0.25f, 0.52f, 0.23f}, &p, &idx);
  b->addMesh(p, idx, "seat");
  p.clear(), idx.clear();
  addBox({-0.22f, 0.52f, -0.23f}, {0.22f, 0.98f, -0.19f}, &p, &idx);
  b->addMesh(p, idx, "back");
  p.clear(), idx.clear();
  addBox({-0.025f, 0.10f, -0.025f}, {0.025f, 0.45f, 0.025f}, &p, &idx);
  b->addMesh(p, idx, "column");
}

int addSpokeMesh(GltfBuilder* b, bool leg) {
  std::vector<glm::vec3> p;
  std::vector<uint32_t> idx;
  if (leg) addBox({0.0f, 0.06f, -0.02f}, {kSpokeReach, 0.10f, 0.02f}, &p, &idx);
  else addBox({-0.025f, 0.0f, -0.025f}, {0.025f, 0.06f, 0.025f}, &p, &idx);
  return b->addMesh(p, idx, leg ? "leg" : "caster");
}

json quatJson(const glm::quat& q) { return {q.x, q.y, q.z, q.w}; }

// Legs and casters as five plain nodes each.
std::vector<uint8_t> officeChairPlain() {
  GltfBuilder b;
  officeTop(&b);
  for (bool leg : {true, false}) {
    const int first = addSpokeMesh(&b, leg);
    const int mesh = b.doc()["nodes"][first]["mesh"];
    for (int i = 0; i < kSpokes; ++i) {
      json node = {{"name", leg ? "leg" : "caster"}, {"mesh", mesh}, {"rotation", quatJson(spokeRotation(i))}};
      if (!leg) node["translation"] = {casterPosition(i).x, casterPosition(i).y, casterPosition(i).z};
      if (i == 0) {
        b.doc()["nodes"][first] = node;
      } else {
        b.doc()["nodes"].push_back(node);
        b.doc()["scenes"][0]["nodes"].push_back(int(b.doc()["nodes"].size()) - 1);
      }
    }
  }
  return b.glb();
}

// The same chair with each spoke mesh drawn once by EXT_mesh_gpu_instancing: the legs by ROTATION alone;
// the casters under a node scaled by 0.5 with instances translated by twice and scaled by 2, which gives
// the plain chair only in the extension's order (node world matrix, then the instance's T * R * S).
std::vector<uint8_t> officeChairInstanced() {
  GltfBuilder b;
  officeTop(&b);
  std::vector<float> rotations, translations, scales;
  for (int i = 0; i < kSpokes; ++i) {
    const glm::quat q = spokeRotation(i);
    rotations.insert(rotations.end(), {q.x, q.y, q.z, q.w});
    const glm::vec3 t = 2.0f * casterPosition(i);
    translations.insert(translations.end(), {t.x, t.y, t.z});
    scales.insert(scales.end(), {2.0f, 2.0f, 2.0f});
  }
  const int legNode = addSpokeMesh(&b, true);
  const int rot = appendAccessor(b.doc(), b.bin(), rotations.data(), rotations.size() * 4, kFloat, kSpokes, "VEC4");
  b.doc()["nodes"][legNode]["extensions"] = {{"EXT_mesh_gpu_instancing", {{"attributes", {{"ROTATION", rot}}}}}};
  const int casterNode = addSpokeMesh(&b, false);
  const int tr = appendAccessor(b.doc(), b.bin(), translations.data(), translations.size() * 4, kFloat, kSpokes, "VEC3");
  const int sc = appendAccessor(b.doc(), b.bin(), scales.data(), scales.size() * 4, kFloat, kSpokes, "VEC3");
  b.doc()["nodes"][casterNode]["scale"] = {0.5, 0.5, 0.5};
  b.doc()["nodes"][casterNode]["extensions"] = {
      {"EXT_mesh_gpu_instancing", {{"attributes", {{"TRANSLATION", tr}, {"ROTATION", rot}, {"SCALE", sc}}}}}};
  b.doc()["extensionsUsed"] = {"EXT_mesh_gpu_instancing"};
  b.doc()["extensionsRequired"] = {"EXT_mesh_gpu_instancing"};
  return b.glb();
}

Status analyse(const std::vector<uint8_t>& bytes, ChairAnalysis* out, const std::string& variant = "",
               const ExternalFiles& ext = {}) {
  ChairAnalysisOptions o;
  o.variant = variant;
  return analyseChair(bytes.data(), bytes.size(), ext, o, out);
}

bool readCorpus(const std::string& name, std::vector<uint8_t>* out) {
  return chairfit::testing::readFileBytes(chairfit::testing::corpusDir() + "/" + name, out);
}

}  // namespace

// ---- EXT_mesh_gpu_instancing ----

TEST(GltfInstancing, InstancedCastersGiveThePlainChair) {
  LoadedScene plain, instanced;
  ASSERT_TRUE(load(officeChairPlain(), &plain).ok());
  const Status s = load(officeChairInstanced(), &instanced);
  ASSERT_TRUE(s.ok()) << s.message;
  // 3 boxes + 5 legs + 5 casters, 12 triangles a box.
  EXPECT_EQ(plain.mesh.triangleCount(), 13u * 12u);
  EXPECT_EQ(instanced.mesh.triangleCount(), plain.mesh.triangleCount());
  EXPECT_EQ(instanced.triangleNode.size(), instanced.mesh.triangleCount());
  EXPECT_EQ(vertexSet(instanced), vertexSet(plain));

  ChairAnalysis a, b;
  ASSERT_TRUE(analyse(officeChairPlain(), &a).ok());
  ASSERT_TRUE(analyse(officeChairInstanced(), &b).ok());
  EXPECT_NEAR(a.floorY, 0.0f, 1e-5f);
  EXPECT_NEAR(b.floorY, 0.0f, 1e-5f);
  ASSERT_FALSE(a.seats.empty());
  ASSERT_FALSE(b.seats.empty());
  EXPECT_NEAR(b.seats[0].parameters.seatHeight_m, a.seats[0].parameters.seatHeight_m, 1e-4f);
  EXPECT_NEAR(a.seats[0].parameters.seatHeight_m, 0.52f, 0.03f);  // the seat's top at 0.52 m above the casters
  EXPECT_EQ(b.scene.mesh.triangleCount(), a.scene.mesh.triangleCount());
}

TEST(GltfInstancing, NoAttributesDrawsTheMeshOnce) {
  GltfBuilder b;
  const int leg = addSpokeMesh(&b, true);
  b.doc()["nodes"][leg]["extensions"] = {{"EXT_mesh_gpu_instancing", {{"attributes", json::object()}}}};
  LoadedScene s;
  ASSERT_TRUE(load(b.glb(), &s).ok());
  EXPECT_EQ(s.mesh.triangleCount(), 12u);
}

TEST(GltfInstancing, BadInstanceAttributesAreRefusedNamingThem) {
  {
    GltfBuilder b;
    const int node = addSpokeMesh(&b, false);
    const std::vector<float> t = {0, 0, 0, 1, 0, 0, 2, 0, 0};
    const std::vector<float> r = {0, 0, 0, 1, 0, 0, 0, 1};
    const int ta = appendAccessor(b.doc(), b.bin(), t.data(), t.size() * 4, kFloat, 3, "VEC3");
    const int ra = appendAccessor(b.doc(), b.bin(), r.data(), r.size() * 4, kFloat, 2, "VEC4");
    b.doc()["nodes"][node]["extensions"] = {{"EXT_mesh_gpu_instancing", {{"attributes", {{"TRANSLATION", ta}, {"ROTATION", ra}}}}}};
    LoadedScene s;
    expectOneLineNaming(load(b.glb(), &s), {"EXT_mesh_gpu_instancing of node " + std::to_string(node), "different counts"});
  }
  {
    GltfBuilder b;
    const int node = addSpokeMesh(&b, false);
    b.doc()["nodes"][node]["extensions"] = {{"EXT_mesh_gpu_instancing", {{"attributes", {{"TRANSLATION", 99}}}}}};
    LoadedScene s;
    expectOneLineNaming(load(b.glb(), &s), {"TRANSLATION of EXT_mesh_gpu_instancing", "accessor 99", "does not exist"});
  }
  {
    GltfBuilder b;
    const int node = addSpokeMesh(&b, false);
    const std::vector<float> t = {0, 0, 0, 1, 0};  // 5 floats: not a VEC3 list that fits its count of 2
    const int ta = appendAccessor(b.doc(), b.bin(), t.data(), t.size() * 4, kFloat, 2, "VEC3");
    b.doc()["nodes"][node]["extensions"] = {{"EXT_mesh_gpu_instancing", {{"attributes", {{"TRANSLATION", ta}}}}}};
    LoadedScene s;
    expectOneLineNaming(load(b.glb(), &s), {"accessor " + std::to_string(ta), "larger than its bufferView"});
  }
}

// A corpus chair with every mesh node's own transform moved into a one-instance EXT_mesh_gpu_instancing:
// the same triangles, floor and seat.
TEST(GltfInstancing, CorpusChairRewrittenWithInstancesIsTheSame) {
  std::vector<uint8_t> original;
  if (!readCorpus("chairs/office_chair.glb", &original)) GTEST_SKIP() << "corpus not present: " << chairfit::testing::corpusDir();
  Glb g = splitGlb(original);
  int moved = 0;
  for (auto& node : g.doc["nodes"]) {
    if (!node.contains("mesh") || node.contains("children") || node.contains("matrix")) continue;
    const json t = node.value("translation", json{0, 0, 0}), r = node.value("rotation", json{0, 0, 0, 1}), s = node.value("scale", json{1, 1, 1});
    auto f = [](const json& a, int i) { return a[i].get<float>(); };
    const std::vector<float> tv = {f(t, 0), f(t, 1), f(t, 2)}, rv = {f(r, 0), f(r, 1), f(r, 2), f(r, 3)}, sv = {f(s, 0), f(s, 1), f(s, 2)};
    const int ta = appendAccessor(g.doc, g.bin, tv.data(), 12, kFloat, 1, "VEC3");
    const int ra = appendAccessor(g.doc, g.bin, rv.data(), 16, kFloat, 1, "VEC4");
    const int sa = appendAccessor(g.doc, g.bin, sv.data(), 12, kFloat, 1, "VEC3");
    node.erase("translation"), node.erase("rotation"), node.erase("scale");
    node["extensions"]["EXT_mesh_gpu_instancing"] = {{"attributes", {{"TRANSLATION", ta}, {"ROTATION", ra}, {"SCALE", sa}}}};
    ++moved;
  }
  ASSERT_GT(moved, 0);
  g.doc["extensionsUsed"].push_back("EXT_mesh_gpu_instancing");
  const std::vector<uint8_t> rewritten = joinGlb(g);
  ChairAnalysis a, b;
  ASSERT_TRUE(analyse(original, &a).ok());
  const Status s = analyse(rewritten, &b);
  ASSERT_TRUE(s.ok()) << s.message;
  EXPECT_EQ(b.scene.mesh.triangleCount(), a.scene.mesh.triangleCount());
  EXPECT_EQ(vertexSet(b.scene), vertexSet(a.scene));
  EXPECT_NEAR(b.floorY, a.floorY, 1e-5f);
  ASSERT_EQ(b.seats.size(), a.seats.size());
  ASSERT_FALSE(a.seats.empty());
  EXPECT_NEAR(b.seats[0].parameters.seatHeight_m, a.seats[0].parameters.seatHeight_m, 1e-4f);
}

// ---- sparse accessors (glTF 2.0 spec 3.6.2.3) ----

namespace {

// The simple chair as one mesh, plainly, and the accessor indices of its POSITION and indices.
GltfBuilder simpleChairBuilder(std::vector<glm::vec3>* positions = nullptr, std::vector<uint32_t>* indices = nullptr) {
  GltfBuilder b;
  std::vector<glm::vec3> p;
  std::vector<uint32_t> i;
  chairfit::testing::simpleChair(&p, &i);
  b.addMesh(p, i, "chair");
  if (positions) *positions = p;
  if (indices) *indices = i;
  return b;
}

// Makes accessor `acc` sparse: `base` (packed elements of elemSize bytes) as its bufferView, or none
// (zeros) when empty, with `values` written at `at` (indices of componentType indexType).
template <typename Index>
void makeSparse(GltfBuilder* b, int acc, const std::vector<uint8_t>& base, const std::vector<Index>& at,
                const std::vector<uint8_t>& values, int indexType) {
  json& a = b->doc()["accessors"][acc];
  if (base.empty()) a.erase("bufferView");
  else a["bufferView"] = appendView(b->doc(), b->bin(), base.data(), base.size());
  const int iv = appendView(b->doc(), b->bin(), at.data(), at.size() * sizeof(Index));
  const int vv = appendView(b->doc(), b->bin(), values.data(), values.size());
  a["sparse"] = {{"count", at.size()}, {"indices", {{"bufferView", iv}, {"componentType", indexType}}}, {"values", {{"bufferView", vv}}}};
}

std::vector<uint8_t> bytesOf(const void* p, size_t n) {
  const auto* c = static_cast<const uint8_t*>(p);
  return {c, c + n};
}

}  // namespace

TEST(GltfSparse, PositionsOverABaseEqualThePlainMesh) {
  std::vector<glm::vec3> p;
  GltfBuilder plainB = simpleChairBuilder(&p);
  LoadedScene plain;
  ASSERT_TRUE(load(plainB.glb(), &plain).ok());

  // The base moves every odd vertex by (0.5, 1, -0.3) m; the sparse values put them back.
  std::vector<glm::vec3> base = p, fixes;
  std::vector<uint16_t> at;
  for (size_t i = 1; i < p.size(); i += 2) {
    base[i] += glm::vec3(0.5f, 1.0f, -0.3f);
    at.push_back(uint16_t(i));
    fixes.push_back(p[i]);
  }
  GltfBuilder b = simpleChairBuilder();
  makeSparse(&b, 0, bytesOf(base.data(), base.size() * 12), at, bytesOf(fixes.data(), fixes.size() * 12), kUShort);
  LoadedScene sparse;
  const Status s = load(b.glb(), &sparse);
  ASSERT_TRUE(s.ok()) << s.message;
  EXPECT_EQ(sparse.mesh.triangleCount(), plain.mesh.triangleCount());
  ASSERT_EQ(sparse.mesh.positions.size(), plain.mesh.positions.size());
  for (size_t i = 0; i < p.size(); ++i) EXPECT_EQ(sparse.mesh.positions[i], plain.mesh.positions[i]) << "vertex " << i;
  EXPECT_EQ(sparse.mesh.indices, plain.mesh.indices);

  // Without the override the base is what loads: the comparison above can fail.
  GltfBuilder moved = simpleChairBuilder();
  moved.doc()["accessors"][0]["bufferView"] = appendView(moved.doc(), moved.bin(), base.data(), base.size() * 12);
  LoadedScene m;
  ASSERT_TRUE(load(moved.glb(), &m).ok());
  EXPECT_NE(m.mesh.positions[1], plain.mesh.positions[1]);
}

TEST(GltfSparse, PositionsOverZerosAndSparseIndicesEqualThePlainMesh) {
  std::vector<glm::vec3> p;
  std::vector<uint32_t> idx;
  GltfBuilder plainB = simpleChairBuilder(&p, &idx);
  LoadedScene plain;
  ASSERT_TRUE(load(plainB.glb(), &plain).ok());

  GltfBuilder b = simpleChairBuilder();
  // Every vertex a sparse value over zeros (no bufferView), indices as unsigned bytes.
  std::vector<uint8_t> all;
  for (size_t i = 0; i < p.size(); ++i) all.push_back(uint8_t(i));
  makeSparse(&b, 0, {}, all, bytesOf(p.data(), p.size() * 12), kUByte);
  // The index list's base has the first three triangles collapsed to vertex 0; the sparse values restore them.
  std::vector<uint32_t> baseIdx = idx, at, fixes;
  for (uint32_t k = 0; k < 9; ++k) baseIdx[k] = 0, at.push_back(k), fixes.push_back(idx[k]);
  makeSparse(&b, 1, bytesOf(baseIdx.data(), baseIdx.size() * 4), at, bytesOf(fixes.data(), fixes.size() * 4), kUInt);
  LoadedScene sparse;
  const Status s = load(b.glb(), &sparse);
  ASSERT_TRUE(s.ok()) << s.message;
  EXPECT_EQ(sparse.mesh.positions, plain.mesh.positions);
  EXPECT_EQ(sparse.mesh.indices, plain.mesh.indices);
  EXPECT_TRUE(sparse.warnings.empty()) << sparse.warnings[0];
}

TEST(GltfSparse, MalformedSparseIsRefusedNamingTheAccessor) {
  std::vector<glm::vec3> p;
  GltfBuilder ref = simpleChairBuilder(&p);
  const std::vector<glm::vec3> one = {p[0]};
  const std::string name = "accessor 0 (POSITION of mesh 'chair')";
  {  // an index past the accessor's count
    GltfBuilder b = simpleChairBuilder();
    makeSparse(&b, 0, {}, std::vector<uint16_t>{uint16_t(p.size())}, bytesOf(one.data(), 12), kUShort);
    LoadedScene s;
    expectOneLineNaming(load(b.glb(), &s), {name, "sparse index " + std::to_string(p.size()), "out of range"});
  }
  {  // a sparse count larger than the accessor's
    GltfBuilder b = simpleChairBuilder();
    std::vector<uint16_t> at;
    for (size_t i = 0; i <= p.size(); ++i) at.push_back(uint16_t(i % p.size()));
    std::vector<glm::vec3> vals(at.size(), p[0]);
    makeSparse(&b, 0, {}, at, bytesOf(vals.data(), vals.size() * 12), kUShort);
    LoadedScene s;
    expectOneLineNaming(load(b.glb(), &s), {name, "sparse count of " + std::to_string(p.size() + 1), "more than its count"});
  }
  {  // values that run past their bufferView
    GltfBuilder b = simpleChairBuilder();
    makeSparse(&b, 0, {}, std::vector<uint16_t>{0, 1}, bytesOf(one.data(), 12), kUShort);
    LoadedScene s;
    expectOneLineNaming(load(b.glb(), &s), {name + "'s sparse values", "larger than its bufferView"});
  }
  {  // indices that are not unsigned integers
    GltfBuilder b = simpleChairBuilder();
    makeSparse(&b, 0, {}, std::vector<uint16_t>{0}, bytesOf(one.data(), 12), 5122);
    LoadedScene s;
    expectOneLineNaming(load(b.glb(), &s), {name, "not unsigned integers"});
  }
  {  // an indices bufferView that does not exist
    GltfBuilder b = simpleChairBuilder();
    makeSparse(&b, 0, {}, std::vector<uint16_t>{0}, bytesOf(one.data(), 12), kUShort);
    b.doc()["accessors"][0]["sparse"]["indices"]["bufferView"] = 77;
    LoadedScene s;
    expectOneLineNaming(load(b.glb(), &s), {name + "'s sparse indices", "bufferView 77", "does not exist"});
  }
  {  // a count with no data behind it, expanding past the limit
    GltfBuilder b = simpleChairBuilder();
    makeSparse(&b, 0, {}, std::vector<uint16_t>{0}, bytesOf(one.data(), 12), kUShort);
    b.doc()["accessors"][0]["count"] = 100'000'000;  // 1.2 GB of VEC3 (and within a 32-bit size_t)
    LoadedScene s;
    const Status st = load(b.glb(), &s);
    expectOneLineNaming(st, {name, "MB limit"});
    EXPECT_EQ(st.code, StatusCode::TooLarge);
  }
}

// A corpus chair with every POSITION accessor rewritten as sparse: its base the positions with every
// third vertex moved 1 m up, the sparse values the true ones. The same triangles as the original.
TEST(GltfSparse, CorpusChairWithSparsePositionsIsTheSame) {
  std::vector<uint8_t> original;
  if (!readCorpus("chairs/office_chair.glb", &original)) GTEST_SKIP() << "corpus not present: " << chairfit::testing::corpusDir();
  Glb g = splitGlb(original);
  std::set<int> done;
  for (auto& mesh : g.doc["meshes"])
    for (auto& prim : mesh["primitives"]) {
      const int acc = prim["attributes"]["POSITION"];
      if (!done.insert(acc).second) continue;
      json& a = g.doc["accessors"][acc];
      ASSERT_EQ(a["componentType"], kFloat);
      const json& bv = g.doc["bufferViews"][a["bufferView"].get<int>()];
      const size_t count = a["count"], stride = bv.value("byteStride", 12);
      const size_t at0 = bv.value("byteOffset", 0) + a.value("byteOffset", 0);
      std::vector<glm::vec3> truth(count), base(count), fixes;
      std::vector<uint32_t> at;
      for (size_t i = 0; i < count; ++i) {
        std::memcpy(&truth[i], g.bin.data() + at0 + i * stride, 12);
        base[i] = truth[i];
        if (i % 3 == 0) base[i].y += 1.0f, at.push_back(uint32_t(i)), fixes.push_back(truth[i]);
      }
      a["bufferView"] = appendView(g.doc, g.bin, base.data(), count * 12);
      a["byteOffset"] = 0;
      const int iv = appendView(g.doc, g.bin, at.data(), at.size() * 4);
      const int vv = appendView(g.doc, g.bin, fixes.data(), fixes.size() * 12);
      a["sparse"] = {{"count", at.size()}, {"indices", {{"bufferView", iv}, {"componentType", kUInt}}}, {"values", {{"bufferView", vv}}}};
    }
  ASSERT_FALSE(done.empty());
  LoadedScene a, b;
  ASSERT_TRUE(load(original, &a).ok());
  const Status s = load(joinGlb(g), &b);
  ASSERT_TRUE(s.ok()) << s.message;
  EXPECT_EQ(b.mesh.positions, a.mesh.positions);
  EXPECT_EQ(b.mesh.indices, a.mesh.indices);
}

namespace {

// Accessor `acc` of a GLB rewritten as sparse over zeros: no bufferView, every element a sparse value.
void rewriteAsSparseOverZeros(Glb* g, int acc) {
  json& a = g->doc["accessors"][acc];
  const int type = a["componentType"];
  const size_t compBytes = type == 5120 || type == 5121 ? 1 : type == 5122 || type == 5123 ? 2 : 4;
  const std::string t = a["type"];
  const size_t comps = t == "SCALAR" ? 1 : t == "VEC2" ? 2 : t == "VEC3" ? 3 : t == "VEC4" ? 4 : t == "MAT4" ? 16 : 0;
  ASSERT_GT(comps, 0u) << t;
  const size_t elem = compBytes * comps, count = a["count"];
  const json& bv = g->doc["bufferViews"][a["bufferView"].get<int>()];
  const size_t stride = bv.value("byteStride", elem), at0 = size_t(bv.value("byteOffset", 0)) + size_t(a.value("byteOffset", 0));
  std::vector<uint8_t> values(count * elem);
  std::vector<uint32_t> at(count);
  for (size_t i = 0; i < count; ++i) {
    std::memcpy(values.data() + i * elem, g->bin.data() + at0 + i * stride, elem);
    at[i] = uint32_t(i);
  }
  const int iv = appendView(g->doc, g->bin, at.data(), at.size() * 4);
  const int vv = appendView(g->doc, g->bin, values.data(), values.size());
  json& same = g->doc["accessors"][acc];  // appendView does not touch the accessors: `a` is still valid
  same.erase("bufferView");
  same.erase("byteOffset");
  same["sparse"] = {{"count", count}, {"indices", {{"bufferView", iv}, {"componentType", kUInt}}}, {"values", {{"bufferView", vv}}}};
}

}  // namespace

// The rigged-avatar importer reads its accessors through the same views: CesiumMan with POSITION, JOINTS_0
// and WEIGHTS_0 sparse over zeros imports to the same body.
TEST(GltfSparse, CorpusAvatarWithSparseSkinIsTheSame) {
  std::vector<uint8_t> original;
  if (!readCorpus("avatars/CesiumMan.glb", &original)) GTEST_SKIP() << "corpus not present: " << chairfit::testing::corpusDir();
  Glb g = splitGlb(original);
  std::set<int> done;
  for (auto& mesh : g.doc["meshes"])
    for (auto& prim : mesh["primitives"])
      for (const char* attr : {"POSITION", "JOINTS_0", "WEIGHTS_0"})
        if (prim["attributes"].contains(attr) && done.insert(prim["attributes"][attr].get<int>()).second)
          rewriteAsSparseOverZeros(&g, prim["attributes"][attr]);
  ASSERT_EQ(done.size(), 3u);
  const std::vector<uint8_t> rewritten = joinGlb(g);
  Avatar a, b;
  ASSERT_TRUE(loadRiggedAvatar(original.data(), original.size(), {}, RiggedAvatarOptions{}, &a).ok());
  const Status s = loadRiggedAvatar(rewritten.data(), rewritten.size(), {}, RiggedAvatarOptions{}, &b);
  ASSERT_TRUE(s.ok()) << s.message;
  EXPECT_EQ(b.mesh.positions, a.mesh.positions);
  EXPECT_EQ(b.mesh.indices, a.mesh.indices);
  for (int j = 0; j < kJointCount; ++j) EXPECT_EQ(b.joints[j], a.joints[j]) << j;
  EXPECT_EQ(b.vertexParts, a.vertexParts);
}

// ---- KHR_texture_transform: geometry is read as it is; the file loads ----

TEST(GltfTextureTransform, FileUsingItLoads) {
  std::vector<glm::vec3> p;
  GltfBuilder b = simpleChairBuilder(&p);
  std::vector<float> uv;
  for (size_t i = 0; i < p.size(); ++i) uv.insert(uv.end(), {p[i].x, p[i].z});
  const int uvAcc = appendAccessor(b.doc(), b.bin(), uv.data(), uv.size() * 4, kFloat, p.size(), "VEC2");
  b.doc()["meshes"][0]["primitives"][0]["attributes"]["TEXCOORD_0"] = uvAcc;
  b.doc()["meshes"][0]["primitives"][0]["material"] = 0;
  json transform = {{"offset", {0.5, 0}}, {"rotation", 1.57}, {"scale", {2, 2}}, {"texCoord", 0}};
  json texture = {{"index", 0}, {"extensions", {{"KHR_texture_transform", transform}}}};
  json material = {{"name", "oak"}, {"pbrMetallicRoughness", {{"baseColorTexture", texture}}}};
  b.doc()["materials"] = json::array({material});
  b.doc()["textures"] = {{{"source", 0}}};
  b.doc()["images"] = {{{"uri", "oak.png"}}};
  b.doc()["extensionsUsed"] = {"KHR_texture_transform"};
  b.doc()["extensionsRequired"] = {"KHR_texture_transform"};
  LoadedScene s;
  const Status st = load(b.glb(), &s);
  ASSERT_TRUE(st.ok()) << st.message;
  EXPECT_EQ(s.mesh.triangleCount(), 72u);
  EXPECT_TRUE(s.warnings.empty());
  ChairAnalysis a;
  EXPECT_TRUE(analyse(b.glb(), &a).ok());
}

TEST(GltfTextureTransform, CorpusTexturedChairWithATransformLoads) {
  const std::string path = chairfit::testing::corpusDir() + "/chairs/kaykit/chair_A.gltf";
  std::vector<uint8_t> text;
  if (!chairfit::testing::readFileBytes(path, &text)) GTEST_SKIP() << "corpus not present: " << path;
  const ExternalFiles ext = chairfit::testing::externalsBeside(path, text);
  json doc = json::parse(text.begin(), text.end());
  for (auto& m : doc["materials"])
    m["pbrMetallicRoughness"]["baseColorTexture"]["extensions"]["KHR_texture_transform"] = {{"offset", {0.25, 0.1}}, {"scale", {0.5, 0.5}}};
  doc["extensionsUsed"].push_back("KHR_texture_transform");
  doc["extensionsRequired"].push_back("KHR_texture_transform");
  const std::string rewritten = doc.dump();
  LoadedScene a, b;
  ASSERT_TRUE(load(text, &a, ext).ok());
  const Status s = load(std::vector<uint8_t>(rewritten.begin(), rewritten.end()), &b, ext);
  ASSERT_TRUE(s.ok()) << s.message;
  EXPECT_EQ(b.mesh.triangleCount(), a.mesh.triangleCount());
  EXPECT_EQ(b.mesh.positions, a.mesh.positions);
}

// ---- KHR_materials_variants ----

namespace {

// The simple chair (one primitive) in the material "Oak" by default, with variants Wood (no mapping: the
// default), Leather ("Leather brown") and Mesh ("Mesh black", mapped by index).
std::vector<uint8_t> variantChair() {
  GltfBuilder b = simpleChairBuilder();
  b.doc()["materials"] = {{{"name", "Oak"}}, {{"name", "Leather brown"}}, {{"name", "Mesh black"}}};
  auto& prim = b.doc()["meshes"][0]["primitives"][0];
  prim["material"] = 0;
  prim["extensions"]["KHR_materials_variants"] = {
      {"mappings", {{{"material", 1}, {"variants", {1}}}, {{"material", 2}, {"variants", {2}}}}}};
  b.doc()["extensions"]["KHR_materials_variants"] = {{"variants", {{{"name", "Wood"}}, {{"name", "Leather"}}, {{"name", "Mesh"}}}}};
  b.doc()["extensionsUsed"] = {"KHR_materials_variants"};
  return b.glb();
}

}  // namespace

TEST(GltfVariants, SelectingAVariantShowsItsMaterials) {
  LoadedScene s;
  ASSERT_TRUE(load(variantChair(), &s).ok());
  EXPECT_EQ(s.variantNames, (std::vector<std::string>{"Wood", "Leather", "Mesh"}));
  ASSERT_EQ(s.variantMappings.size(), 1u);
  auto all = [&](int m) { return std::all_of(s.triangleMaterial.begin(), s.triangleMaterial.end(), [m](int32_t x) { return x == m; }); };
  EXPECT_TRUE(all(0));
  ASSERT_TRUE(selectMaterialVariant(&s, "Leather").ok());
  EXPECT_TRUE(all(1));
  EXPECT_EQ(s.variant, 1);
  ASSERT_TRUE(selectMaterialVariant(&s, "2").ok());  // by index
  EXPECT_TRUE(all(2));
  ASSERT_TRUE(selectMaterialVariant(&s, "wood").ok());  // case folded; no mapping for it: the default
  EXPECT_TRUE(all(0));
  EXPECT_EQ(s.variant, 0);
  ASSERT_TRUE(selectMaterialVariant(&s, "").ok());
  EXPECT_EQ(s.variant, -1);
}

TEST(GltfVariants, UnknownVariantIsRefusedListingThem) {
  LoadedScene s;
  ASSERT_TRUE(load(variantChair(), &s).ok());
  expectOneLineNaming(selectMaterialVariant(&s, "Velvet"), {"'Velvet'", "0 'Wood'", "1 'Leather'", "2 'Mesh'"});
  expectOneLineNaming(selectMaterialVariant(&s, "3"), {"'3'", "2 'Mesh'"});
  ChairAnalysis a;
  const Status st = analyse(variantChair(), &a, "Velvet");
  expectOneLineNaming(st, {"'Velvet'", "1 'Leather'"});
  EXPECT_EQ(st.code, StatusCode::InvalidInput);
  // A file without variants says so.
  LoadedScene plain;
  ASSERT_TRUE(load(simpleChairBuilder().glb(), &plain).ok());
  expectOneLineNaming(selectMaterialVariant(&plain, "Leather"), {"'Leather'", "no KHR_materials_variants"});
}

// The seat material the deformation uses follows the chosen variant's material name (seatMaterialFromName's
// words: "leather" -> upholstery, "mesh" -> mesh, "oak" -> wood), unless the caller names one.
TEST(GltfVariants, TheVariantsMaterialChoosesTheSeatMaterial) {
  struct Case {
    std::string variant, preset, from, name;
  };
  for (const Case& c : {Case{"", "wood", "material", "Oak"}, Case{"Leather", "upholstery", "material", "Leather brown"},
                        Case{"Mesh", "mesh", "material", "Mesh black"}, Case{"0", "wood", "material", "Oak"}}) {
    ChairAnalysis a;
    const Status s = analyse(variantChair(), &a, c.variant);
    ASSERT_TRUE(s.ok()) << s.message;
    const SeatMaterialChoice m = seatMaterialChoice(a, "");
    EXPECT_EQ(m.preset, c.preset) << c.variant;
    EXPECT_EQ(m.from, c.from) << c.variant;
    EXPECT_EQ(m.name, c.name) << c.variant;
    // The deformation's per-triangle materials: the preset on every seat triangle.
    const std::vector<int> tri = chairTriangleMaterials(a, "");
    size_t seat = 0;
    for (size_t t = 0; t < tri.size(); ++t)
      if (a.triangleParts[t] == Part::Seat) {
        ++seat;
        EXPECT_EQ(seatMaterials()[tri[t]].name, c.preset) << c.variant << " triangle " << t;
      }
    EXPECT_GT(seat, 0u);
    const json report = chairReportJson(a, "chair.glb");
    EXPECT_EQ(report["materialVariants"], json({"Wood", "Leather", "Mesh"}));
    EXPECT_EQ(report["materialVariant"], c.variant.empty() ? json(nullptr) : json(c.variant == "0" ? "Wood" : c.variant));
    EXPECT_EQ(report["seatMaterial"]["preset"], c.preset);
    EXPECT_EQ(report["seatMaterial"]["name"], c.name);
  }
  ChairAnalysis a;
  ASSERT_TRUE(analyse(variantChair(), &a, "Leather").ok());
  const SeatMaterialChoice m = seatMaterialChoice(a, "firm-foam");
  EXPECT_EQ(m.preset, "firm-foam");
  EXPECT_EQ(m.from, "override");
}

// Only the materials the triangles show make a chair upholstered: the leather of a variant not chosen
// does not.
TEST(GltfVariants, UpholsteryFollowsTheChosenVariant) {
  ChairAnalysis wood, leather;
  ASSERT_TRUE(analyse(variantChair(), &wood, "Wood").ok());
  ASSERT_TRUE(analyse(variantChair(), &leather, "Leather").ok());
  EXPECT_FALSE(wood.upholstered && wood.upholsteredFrom == "names");
  EXPECT_TRUE(leather.upholstered);
  EXPECT_EQ(leather.upholsteredFrom, "names");
}

TEST(GltfVariants, BadMappingsAreIgnoredWithAWarning) {
  GltfBuilder b = simpleChairBuilder();
  b.doc()["materials"] = {{{"name", "Oak"}}, {{"name", "Felt"}}};
  b.doc()["meshes"][0]["primitives"][0]["material"] = 0;
  b.doc()["meshes"][0]["primitives"][0]["extensions"]["KHR_materials_variants"]["mappings"] = json::array(
      {{{"material", 5}, {"variants", {0}}}, {{"material", 0}, {"variants", {9}}}, {{"material", 1}, {"variants", {1}}}});
  // The second variant has no name (an empty object): it is "Variant 2", and still variant 1.
  b.doc()["extensions"]["KHR_materials_variants"]["variants"] = json::array({json{{"name", "A"}}, json::object(), json{{"name", "C"}}});
  LoadedScene s;
  ASSERT_TRUE(load(b.glb(), &s).ok());
  EXPECT_EQ(s.variantNames, (std::vector<std::string>{"A", "Variant 2", "C"}));
  ASSERT_FALSE(s.warnings.empty());
  EXPECT_NE(s.warnings[0].find("KHR_materials_variants"), std::string::npos);
  ASSERT_TRUE(selectMaterialVariant(&s, "A").ok());  // its mapping names material 5: the default stays
  EXPECT_EQ(s.triangleMaterial[0], 0);
  ASSERT_TRUE(selectMaterialVariant(&s, "Variant 2").ok());
  EXPECT_EQ(s.triangleMaterial[0], 1);
  ASSERT_TRUE(selectMaterialVariant(&s, "C").ok());
  EXPECT_EQ(s.triangleMaterial[0], 0);
}

// The demo catalogue's product file (scripts/make-catalogue.mjs: the armchair in four colourways, each
// cushion material named "<fabric>-cushion"): every variant analyses, and its cushion material is the seat's.
TEST(GltfVariants, CatalogueArmchairColourways) {
  std::vector<uint8_t> bytes;
  const std::string path = std::string(CHAIRFIT_SOURCE_DIR) + "/public/catalogue/products/armchair-colours.glb";
  if (!chairfit::testing::readFileBytes(path, &bytes)) GTEST_SKIP() << "demo catalogue not built (npm run setup): " << path;
  LoadedScene s;
  ASSERT_TRUE(load(bytes, &s).ok());
  ASSERT_EQ(s.variantNames.size(), 4u);
  for (const std::string& v : s.variantNames) {
    ChairAnalysis a;
    const Status st = analyse(bytes, &a, v);
    ASSERT_TRUE(st.ok()) << v << ": " << st.message;
    const json r = chairReportJson(a, "armchair-colours.glb");
    EXPECT_EQ(r["materialVariant"], v);
    const std::string fabric = v.substr(v.find(' ') + 1);  // "Slate felt" -> "felt"
    EXPECT_EQ(r["seatMaterial"]["name"], fabric + "-cushion") << r["seatMaterial"].dump();
    EXPECT_EQ(r["seatMaterial"]["variant"], v);
    // "cushion" is a foam word and no word says soft or firm: medium foam.
    EXPECT_EQ(r["seatMaterial"]["preset"], "medium-foam") << r["seatMaterial"].dump();
  }
  ChairAnalysis a;
  expectOneLineNaming(analyse(bytes, &a, "Crimson silk"), {"'Crimson silk'", "'Slate felt'", "'Tan leather'"});
}
