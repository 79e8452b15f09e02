// GLB writer (glb_writer.h): container layout, accessors, node structure and labels, root transforms
// that keep the world unchanged, crease normals; read back by hand, by tinygltf and by loadGltf.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <functional>
#include <limits>
#include <map>

#define TINYGLTF_NO_STB_IMAGE
#define TINYGLTF_NO_STB_IMAGE_WRITE
#define TINYGLTF_NO_EXTERNAL_IMAGE
#define TINYGLTF_NOEXCEPTION
#include <tiny_gltf.h>

#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtc/quaternion.hpp>
#include <nlohmann/json.hpp>

#include "chairfit/chair/chair_generator.h"
#include "chairfit/io/glb_writer.h"
#include "chairfit/io/gltf_loader.h"

using namespace chairfit;
using nlohmann::json;

namespace {

uint32_t u32(const std::vector<uint8_t>& b, size_t at) {
  uint32_t v;
  std::memcpy(&v, b.data() + at, 4);
  return v;
}

// A GLB split into its JSON document and binary chunk; the layout is checked on the way.
struct Glb {
  json doc;
  std::vector<uint8_t> bin;
};

Glb parseGlb(const std::vector<uint8_t>& b) {
  Glb g;
  EXPECT_GE(b.size(), 28u);
  if (b.size() < 28) return g;
  EXPECT_EQ(u32(b, 0), 0x46546C67u) << "magic";
  EXPECT_EQ(u32(b, 4), 2u) << "version";
  EXPECT_EQ(u32(b, 8), b.size()) << "total length";
  const uint32_t jsonLen = u32(b, 12);
  EXPECT_EQ(u32(b, 16), 0x4E4F534Au) << "JSON chunk type";
  EXPECT_EQ(jsonLen % 4, 0u);
  const size_t binAt = 20 + size_t(jsonLen);
  EXPECT_LE(binAt + 8, b.size());
  const uint32_t binLen = u32(b, binAt);
  EXPECT_EQ(u32(b, binAt + 4), 0x004E4942u) << "BIN chunk type";
  EXPECT_EQ(binLen % 4, 0u);
  EXPECT_EQ(binAt + 8 + binLen, b.size());
  g.doc = json::parse(b.begin() + 20, b.begin() + 20 + jsonLen, nullptr, false);
  EXPECT_FALSE(g.doc.is_discarded()) << "JSON chunk parses";
  g.bin.assign(b.begin() + binAt + 8, b.begin() + binAt + 8 + binLen);
  return g;
}

const json& accessor(const Glb& g, int i) { return g.doc["accessors"][i]; }

// The bytes of an accessor (tightly packed), after checking its view.
const uint8_t* accessorData(const Glb& g, int i, size_t elementBytes) {
  const json& a = accessor(g, i);
  const json& v = g.doc["bufferViews"][a["bufferView"].get<int>()];
  const size_t offset = v.value("byteOffset", size_t(0)), length = v["byteLength"];
  EXPECT_EQ(offset % 4, 0u) << "bufferView alignment";
  EXPECT_LE(offset + length, g.bin.size());
  EXPECT_EQ(a["count"].get<size_t>() * elementBytes, length);
  return g.bin.data() + offset;
}

std::vector<glm::vec3> readVec3(const Glb& g, int i) {
  EXPECT_EQ(accessor(g, i)["componentType"], 5126);
  EXPECT_EQ(accessor(g, i)["type"], "VEC3");
  std::vector<glm::vec3> out(accessor(g, i)["count"].get<size_t>());
  std::memcpy(out.data(), accessorData(g, i, 12), out.size() * 12);
  return out;
}

std::vector<uint32_t> readIndices(const Glb& g, int i) {
  const int type = accessor(g, i)["componentType"];
  EXPECT_TRUE(type == 5123 || type == 5125);
  std::vector<uint32_t> out(accessor(g, i)["count"].get<size_t>());
  const uint8_t* p = accessorData(g, i, type == 5123 ? 2 : 4);
  for (size_t k = 0; k < out.size(); ++k) {
    if (type == 5123) {
      uint16_t v;
      std::memcpy(&v, p + 2 * k, 2);
      out[k] = v;
    } else {
      std::memcpy(&out[k], p + 4 * k, 4);
    }
  }
  return out;
}

glm::mat4 nodeMatrix(const json& n) {
  if (n.contains("matrix")) {
    glm::mat4 m;
    for (int c = 0; c < 4; ++c)
      for (int r = 0; r < 4; ++r) m[c][r] = n["matrix"][c * 4 + r].get<float>();
    return m;
  }
  glm::mat4 m(1.0f);
  if (n.contains("rotation")) {
    const auto& q = n["rotation"];
    m = glm::mat4_cast(glm::quat(q[3].get<float>(), q[0].get<float>(), q[1].get<float>(), q[2].get<float>()));
  }
  if (n.contains("scale")) m = m * glm::scale(glm::mat4(1.0f), glm::vec3(n["scale"][0], n["scale"][1], n["scale"][2]));
  return m;
}

// World-space triangle corners of every mesh node in depth-first order, checking each primitive.
std::vector<glm::vec3> worldCorners(const Glb& g) {
  std::vector<glm::vec3> out;
  std::function<void(int, const glm::mat4&)> walk = [&](int i, const glm::mat4& parent) {
    const json& n = g.doc["nodes"][i];
    const glm::mat4 m = parent * nodeMatrix(n);
    if (n.contains("mesh")) {
      for (const json& prim : g.doc["meshes"][n["mesh"].get<int>()]["primitives"]) {
        EXPECT_EQ(prim.value("mode", 4), 4);
        const int pa = prim["attributes"]["POSITION"], na = prim["attributes"]["NORMAL"];
        const std::vector<glm::vec3> pos = readVec3(g, pa), nrm = readVec3(g, na);
        EXPECT_EQ(pos.size(), nrm.size());
        glm::vec3 lo(1e30f), hi(-1e30f);
        for (const auto& p : pos) { lo = glm::min(lo, p); hi = glm::max(hi, p); }
        for (int k = 0; k < 3; ++k) {
          EXPECT_FLOAT_EQ(accessor(g, pa)["min"][k].get<float>(), lo[k]);
          EXPECT_FLOAT_EQ(accessor(g, pa)["max"][k].get<float>(), hi[k]);
        }
        for (const auto& v : nrm) EXPECT_NEAR(glm::length(v), 1.0f, 1e-4f);
        const std::vector<uint32_t> idx = readIndices(g, prim["indices"]);
        EXPECT_EQ(idx.size() % 3, 0u);
        EXPECT_EQ(accessor(g, prim["indices"])["componentType"].get<int>(), pos.size() < 65536 ? 5123 : 5125);
        for (uint32_t k : idx) {
          EXPECT_LT(k, pos.size());
          if (k < pos.size()) out.push_back(glm::vec3(m * glm::vec4(pos[k], 1.0f)));
        }
      }
    }
    for (const auto& c : n.value("children", json::array())) walk(c.get<int>(), m);
  };
  for (const auto& r : g.doc["scenes"][g.doc["scene"].get<int>()]["nodes"]) walk(r.get<int>(), glm::mat4(1.0f));
  return out;
}

GeneratedChair makeChair(ChairKind kind, float detail = 1.0f) {
  ChairDesign d = defaultDesign(kind);
  d.detail = detail;
  GeneratedChair c;
  EXPECT_TRUE(generateChair(d, &c).ok());
  return c;
}

void expectSameWorld(const GeneratedChair& c, const std::vector<glm::vec3>& corners, float tol) {
  const TriangleMesh& m = c.mesh.mesh;
  ASSERT_EQ(corners.size(), m.indices.size());
  float worst = 0;
  for (size_t k = 0; k < corners.size(); ++k) worst = std::max(worst, glm::length(corners[k] - m.positions[m.indices[k]]));
  EXPECT_LT(worst, tol);
}

TriangleMesh unitCube() {
  TriangleMesh m;
  for (int i = 0; i < 8; ++i) m.positions.push_back({float(i & 1), float((i >> 1) & 1), float((i >> 2) & 1)});
  m.indices = {0, 2, 1, 1, 2, 3, 4, 5, 6, 5, 7, 6, 0, 1, 4, 1, 5, 4, 2, 6, 3, 3, 6, 7, 0, 4, 2, 2, 4, 6, 1, 3, 5, 3, 7, 5};
  return m;
}

}  // namespace

TEST(GlbWriter, ContainerLayout) {
  const GeneratedChair c = makeChair(ChairKind::Office);
  std::vector<uint8_t> bytes;
  ASSERT_TRUE(writeChairGlb(c, {}, &bytes).ok());
  const Glb g = parseGlb(bytes);
  EXPECT_EQ(g.doc["asset"]["version"], "2.0");
  EXPECT_EQ(g.doc["asset"]["generator"], "chairfit generator");
  const size_t byteLength = g.doc["buffers"][0]["byteLength"];
  EXPECT_LE(byteLength, g.bin.size());
  EXPECT_LT(g.bin.size(), byteLength + 4);
  EXPECT_FALSE(g.doc["buffers"][0].contains("uri"));
}

TEST(GlbWriter, LabelledNodesAndAccessors) {
  const GeneratedChair c = makeChair(ChairKind::Office);
  std::vector<uint8_t> bytes;
  ASSERT_TRUE(writeChairGlb(c, {}, &bytes).ok());
  const Glb g = parseGlb(bytes);
  ASSERT_EQ(g.doc["nodes"].size(), c.components.size() + 1);
  const json& root = g.doc["nodes"][g.doc["scenes"][0]["nodes"][0].get<int>()];
  EXPECT_EQ(root["name"], "Chair");
  ASSERT_EQ(root["children"].size(), c.components.size());
  std::vector<std::string> materials;
  for (const auto& mat : g.doc["materials"]) materials.push_back(mat["name"]);
  for (size_t i = 0; i < c.components.size(); ++i) {
    const json& n = g.doc["nodes"][root["children"][i].get<int>()];
    EXPECT_EQ(n["name"], c.components[i].name);
    EXPECT_EQ(n["extras"]["chairfit"]["part"], partName(c.components[i].part));
    const json& prim = g.doc["meshes"][n["mesh"].get<int>()]["primitives"][0];
    EXPECT_EQ(materials[prim["material"].get<int>()], c.components[i].material);
  }
  EXPECT_NE(std::find(materials.begin(), materials.end(), "medium-foam"), materials.end());
  expectSameWorld(c, worldCorners(g), 1e-6f);
}

TEST(GlbWriter, UnlabelledIsOneNeutralMesh) {
  const GeneratedChair c = makeChair(ChairKind::Sofa3);
  GlbWriteOptions o;
  o.labelled = false;
  std::vector<uint8_t> bytes;
  ASSERT_TRUE(writeChairGlb(c, o, &bytes).ok());
  const Glb g = parseGlb(bytes);
  ASSERT_EQ(g.doc["nodes"].size(), 1u);
  EXPECT_EQ(g.doc["nodes"][0]["name"], "Chair");
  ASSERT_EQ(g.doc["meshes"].size(), 1u);
  EXPECT_EQ(g.doc["meshes"][0]["primitives"].size(), 1u);
  ASSERT_EQ(g.doc["materials"].size(), 1u);
  EXPECT_EQ(g.doc["materials"][0]["name"], "Material");
  EXPECT_EQ(g.doc.dump().find("extras"), std::string::npos);
  expectSameWorld(c, worldCorners(g), 1e-6f);
}

TEST(GlbWriter, RootTransformsKeepTheWorld) {
  const GeneratedChair c = makeChair(ChairKind::Armchair);
  const Aabb box = boundsOf(c.mesh.mesh.positions);
  for (int mask = 0; mask < 16; ++mask) {
    GlbWriteOptions o;
    o.labelled = mask & 1;
    o.zUpRoot = mask & 2;
    o.centimetres = mask & 4;
    o.useMatrix = mask & 8;
    SCOPED_TRACE("labelled " + std::to_string(o.labelled) + " zUp " + std::to_string(o.zUpRoot) + " cm " +
                 std::to_string(o.centimetres) + " matrix " + std::to_string(o.useMatrix));
    std::vector<uint8_t> bytes;
    ASSERT_TRUE(writeChairGlb(c, o, &bytes).ok());
    const Glb g = parseGlb(bytes);
    const json& root = g.doc["nodes"][g.doc["scenes"][0]["nodes"][0].get<int>()];
    const bool transformed = o.zUpRoot || o.centimetres;
    EXPECT_EQ(root.contains("matrix"), transformed && o.useMatrix);
    EXPECT_EQ(root.contains("rotation"), o.zUpRoot && !o.useMatrix);
    EXPECT_EQ(root.contains("scale"), o.centimetres && !o.useMatrix);
    // The stored positions really are in the other frame.
    const json& firstMesh = g.doc["meshes"][0]["primitives"][0]["attributes"]["POSITION"];
    const float storedMaxY = accessor(g, firstMesh)["max"][1];
    if (!o.labelled) {
      const float expectMaxY = (o.zUpRoot ? -box.min.z : box.max.y) * (o.centimetres ? 100.0f : 1.0f);
      EXPECT_NEAR(storedMaxY, expectMaxY, 1e-3f);
    }
    expectSameWorld(c, worldCorners(g), 2e-6f);
  }
}

TEST(GlbWriter, IndexTypeFollowsTheVertexCount) {
  const GeneratedChair c = makeChair(ChairKind::Office, 5.0f);
  GlbWriteOptions o;
  o.labelled = false;
  std::vector<uint8_t> bytes;
  ASSERT_TRUE(writeChairGlb(c, o, &bytes).ok());
  const Glb g = parseGlb(bytes);
  const json& prim = g.doc["meshes"][0]["primitives"][0];
  EXPECT_GE(accessor(g, prim["attributes"]["POSITION"])["count"].get<size_t>(), 65536u);
  EXPECT_EQ(accessor(g, prim["indices"])["componentType"], 5125);
  expectSameWorld(c, worldCorners(g), 1e-6f);  // also checks UNSIGNED_SHORT vs INT per primitive
}

TEST(GlbWriter, CreaseNormalsSplitSharpEdgesOnly) {
  std::vector<uint8_t> bytes;
  ASSERT_TRUE(writeMeshGlb(unitCube(), "Cube", "Skin", {}, &bytes).ok());
  Glb g = parseGlb(bytes);
  ASSERT_EQ(g.doc["nodes"].size(), 1u);
  EXPECT_EQ(g.doc["nodes"][0]["name"], "Cube");
  EXPECT_EQ(g.doc["materials"][0]["name"], "Skin");
  const json& prim = g.doc["meshes"][0]["primitives"][0];
  const std::vector<glm::vec3> nrm = readVec3(g, prim["attributes"]["NORMAL"]);
  EXPECT_EQ(nrm.size(), 24u) << "each cube corner gets one copy per face";
  for (const auto& n : nrm) EXPECT_NEAR(std::fabs(n.x) + std::fabs(n.y) + std::fabs(n.z), 1.0f, 1e-5f);
  // Outward: each normal points away from the cube's centre.
  const std::vector<glm::vec3> pos = readVec3(g, prim["attributes"]["POSITION"]);
  for (size_t i = 0; i < pos.size(); ++i) EXPECT_GT(glm::dot(nrm[i], pos[i] - glm::vec3(0.5f)), 0.0f);

  // A gently folded strip (10 degrees) stays smooth: shared vertices are not split.
  TriangleMesh strip;
  strip.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {1, 1, 0}, {0, 2, 0.17f}, {1, 2, 0.17f}};
  strip.indices = {0, 1, 2, 1, 3, 2, 2, 3, 4, 3, 5, 4};
  ASSERT_TRUE(writeMeshGlb(strip, "Strip", "Skin", {}, &bytes).ok());
  g = parseGlb(bytes);
  EXPECT_EQ(accessor(g, g.doc["meshes"][0]["primitives"][0]["attributes"]["NORMAL"])["count"], 6);
}

TEST(GlbWriter, RejectsBadInput) {
  std::vector<uint8_t> bytes;
  TriangleMesh empty;
  EXPECT_EQ(writeMeshGlb(empty, "x", "y", {}, &bytes).code, StatusCode::InvalidInput);
  TriangleMesh bad = unitCube();
  bad.indices[5] = 99;
  EXPECT_EQ(writeMeshGlb(bad, "x", "y", {}, &bytes).code, StatusCode::InvalidInput);
  TriangleMesh nan = unitCube();
  nan.positions[3].y = std::numeric_limits<float>::quiet_NaN();
  EXPECT_EQ(writeMeshGlb(nan, "x", "y", {}, &bytes).code, StatusCode::InvalidInput);
  GeneratedChair c = makeChair(ChairKind::Stool);
  c.components.pop_back();
  EXPECT_EQ(writeChairGlb(c, {}, &bytes).code, StatusCode::InvalidInput);
}

TEST(GlbWriter, TinyGltfLoadsIt) {
  const GeneratedChair c = makeChair(ChairKind::Dining);
  for (bool matrix : {false, true}) {
    GlbWriteOptions o;
    o.zUpRoot = o.centimetres = true;
    o.useMatrix = matrix;
    std::vector<uint8_t> bytes;
    ASSERT_TRUE(writeChairGlb(c, o, &bytes).ok());
    tinygltf::TinyGLTF loader;
    tinygltf::Model model;
    std::string err, warn;
    ASSERT_TRUE(loader.LoadBinaryFromMemory(&model, &err, &warn, bytes.data(), unsigned(bytes.size()))) << err;
    EXPECT_TRUE(err.empty()) << err;
    EXPECT_TRUE(warn.empty()) << warn;
    EXPECT_EQ(model.asset.generator, "chairfit generator");
    ASSERT_EQ(model.nodes.size(), c.components.size() + 1);
    EXPECT_EQ(model.meshes.size(), c.components.size());
    const tinygltf::Node& root = model.nodes[size_t(model.scenes[0].nodes[0])];
    EXPECT_EQ(root.matrix.size(), matrix ? 16u : 0u);
    EXPECT_EQ(root.rotation.size(), matrix ? 0u : 4u);
    for (size_t i = 0; i < c.components.size(); ++i) {
      const tinygltf::Node& n = model.nodes[size_t(root.children[i])];
      EXPECT_EQ(n.name, c.components[i].name);
      ASSERT_TRUE(n.extras.Has("chairfit"));
      EXPECT_EQ(n.extras.Get("chairfit").Get("part").Get<std::string>(), partName(c.components[i].part));
      const tinygltf::Primitive& p = model.meshes[size_t(n.mesh)].primitives[0];
      EXPECT_EQ(size_t(model.accessors[size_t(p.indices)].count), size_t(c.components[i].triangleCount) * 3);
    }
  }
}

TEST(GlbWriter, ChairfitLoaderReadsLabelsAndWorldPositions) {
  const GeneratedChair c = makeChair(ChairKind::Sofa2);
  GlbWriteOptions o;
  o.zUpRoot = o.centimetres = true;
  std::vector<uint8_t> bytes;
  ASSERT_TRUE(writeChairGlb(c, o, &bytes).ok());
  LoadedScene scene;
  const Status st = loadGltf(bytes.data(), bytes.size(), {}, {}, &scene);
  ASSERT_TRUE(st.ok()) << st.message;
  EXPECT_EQ(scene.generator, "chairfit generator");
  ASSERT_EQ(scene.mesh.triangleCount(), c.mesh.mesh.triangleCount());
  const Aabb want = boundsOf(c.mesh.mesh.positions), got = boundsOf(scene.mesh.positions);
  EXPECT_LT(glm::length(want.min - got.min), 1e-5f);
  EXPECT_LT(glm::length(want.max - got.max), 1e-5f);
  std::map<Part, size_t> wantParts, gotParts;
  for (Part p : c.mesh.triangleParts) wantParts[p]++;
  for (uint32_t node : scene.triangleNode) gotParts[scene.nodes[node].extrasPart]++;
  EXPECT_EQ(gotParts, wantParts);
}
