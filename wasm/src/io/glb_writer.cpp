// GLB writer (glTF 2.0 binary container, Khronos glTF 2.0 spec sec 4.4): JSON and BIN chunks built by
// hand with nlohmann::json, per-component crease-aware normals. See glb_writer.h.
#include "chairfit/io/glb_writer.h"

#include <cmath>
#include <cstring>

#include <glm/gtc/matrix_transform.hpp>
#include <nlohmann/json.hpp>

namespace chairfit {
namespace {

using nlohmann::json;

constexpr uint32_t kGlbMagic = 0x46546C67;  // "glTF"
constexpr uint32_t kChunkJson = 0x4E4F534A;  // "JSON"
constexpr uint32_t kChunkBin = 0x004E4942;   // "BIN\0"
constexpr int kArrayBuffer = 34962, kElementArrayBuffer = 34963;
constexpr int kFloat = 5126, kUnsignedShort = 5123, kUnsignedInt = 5125, kUnsignedByte = 5121;

// Vertices of one primitive, duplicated where a vertex lies on a crease.
struct Primitive {
  std::vector<glm::vec3> positions, normals;
  std::vector<uint32_t> indices;
};

// Area-weighted normals averaged over the faces around each vertex that bend less than the crease
// angle from the face being shaded; a vertex gets one copy per distinct normal.
Primitive withCreaseNormals(const TriangleMesh& m, float creaseDeg) {
  const size_t nt = m.triangleCount(), nv = m.vertexCount();
  std::vector<glm::vec3> faceN(nt), unit(nt);
  for (size_t t = 0; t < nt; ++t) {
    faceN[t] = m.faceNormalScaled(t);
    const float len = glm::length(faceN[t]);
    unit[t] = len > 0 ? faceN[t] / len : glm::vec3(0);
  }
  std::vector<uint32_t> start(nv + 1, 0), faces(nt * 3);
  for (uint32_t i : m.indices) start[i + 1]++;
  for (size_t v = 0; v < nv; ++v) start[v + 1] += start[v];
  std::vector<uint32_t> fill(start.begin(), start.end() - 1);
  for (size_t k = 0; k < m.indices.size(); ++k) faces[fill[m.indices[k]]++] = uint32_t(k / 3);

  const float cosCrease = std::cos(creaseDeg * 3.14159265f / 180.0f);
  Primitive p;
  std::vector<std::vector<std::pair<glm::vec3, uint32_t>>> copies(nv);
  p.indices.reserve(m.indices.size());
  for (size_t t = 0; t < nt; ++t) {
    for (int c = 0; c < 3; ++c) {
      const uint32_t v = m.indices[t * 3 + c];
      glm::vec3 n(0);
      for (uint32_t k = start[v]; k < start[v + 1]; ++k)
        if (glm::dot(unit[faces[k]], unit[t]) >= cosCrease) n += faceN[faces[k]];
      const float len = glm::length(n);
      n = len > 0 ? n / len : unit[t];
      uint32_t index = UINT32_MAX;
      for (const auto& [cn, ci] : copies[v])
        if (glm::dot(cn, n) > 0.9999f) index = ci;
      if (index == UINT32_MAX) {
        index = uint32_t(p.positions.size());
        p.positions.push_back(m.positions[v]);
        p.normals.push_back(n);
        copies[v].push_back({n, index});
      }
      p.indices.push_back(index);
    }
  }
  return p;
}

Status checkMesh(const TriangleMesh& m, const std::string& what) {
  if (m.indices.empty() || m.indices.size() % 3 != 0)
    return Status::error(StatusCode::InvalidInput, "glb writer: " + what + " has no triangles or a partial triangle");
  for (uint32_t i : m.indices)
    if (i >= m.positions.size())
      return Status::error(StatusCode::InvalidInput, "glb writer: " + what + " has an index out of range");
  for (const auto& p : m.positions)
    if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z))
      return Status::error(StatusCode::InvalidInput, "glb writer: " + what + " has a non-finite position");
  return Status::success();
}

// Triangles [first, first + count) of m with their vertices renumbered compactly.
TriangleMesh subMesh(const TriangleMesh& m, size_t first, size_t count) {
  TriangleMesh out;
  std::vector<uint32_t> remap(m.positions.size(), UINT32_MAX);
  for (size_t k = first * 3; k < (first + count) * 3; ++k) {
    const uint32_t v = m.indices[k];
    if (remap[v] == UINT32_MAX) {
      remap[v] = uint32_t(out.positions.size());
      out.positions.push_back(m.positions[v]);
    }
    out.indices.push_back(remap[v]);
  }
  return out;
}

// Base colour and finish for the material names the generator uses.
json materialJson(const std::string& name) {
  struct Look {
    const char* key;  // matched as a substring of the name
    float r, g, b, metallic, roughness;
  };
  static const Look looks[] = {
      {"foam", 0.22f, 0.22f, 0.25f, 0, 0.9f},    {"fabric", 0.32f, 0.38f, 0.48f, 0, 0.9f},
      {"leather", 0.36f, 0.2f, 0.11f, 0, 0.5f},  {"mesh", 0.12f, 0.12f, 0.13f, 0, 0.8f},
      {"wood", 0.5f, 0.33f, 0.18f, 0, 0.6f},     {"plastic", 0.08f, 0.08f, 0.09f, 0, 0.4f},
      {"metal", 0.75f, 0.75f, 0.78f, 1, 0.3f},   {"alumin", 0.75f, 0.75f, 0.78f, 1, 0.3f},
      {"steel", 0.75f, 0.75f, 0.78f, 1, 0.3f},
  };
  Look look{"", 0.6f, 0.6f, 0.6f, 0, 0.7f};
  for (const auto& l : looks)
    if (name.find(l.key) != std::string::npos) {
      look = l;
      break;
    }
  return {{"name", name},
          {"pbrMetallicRoughness",
           {{"baseColorFactor", {look.r, look.g, look.b, 1.0f}}, {"metallicFactor", look.metallic},
            {"roughnessFactor", look.roughness}}}};
}

// Accumulates meshes, accessors and the binary buffer of one GLB.
class GlbBuilder {
 public:
  explicit GlbBuilder(const GlbWriteOptions& o) : opt_(o) {}

  int material(const std::string& name) {
    for (size_t i = 0; i < materials_.size(); ++i)
      if (materials_[i]["name"] == name) return int(i);
    materials_.push_back(materialJson(name));
    return int(materials_.size() - 1);
  }

  // Adds a mesh with one primitive; positions and normals go to the stored (file) frame.
  int mesh(const std::string& name, const TriangleMesh& m, int materialIndex) {
    Primitive p = withCreaseNormals(m, opt_.creaseAngle_deg);
    glm::vec3 lo(1e30f), hi(-1e30f);
    for (auto& q : p.positions) {
      q = storedPosition(q);
      lo = glm::min(lo, q);
      hi = glm::max(hi, q);
    }
    for (auto& n : p.normals) n = storedDirection(n);
    const int count = int(p.positions.size());
    json attrs;
    attrs["POSITION"] = accessor(view(p.positions.data(), p.positions.size() * 12, kArrayBuffer), kFloat, count, "VEC3",
                                 json::array({lo.x, lo.y, lo.z}), json::array({hi.x, hi.y, hi.z}));
    attrs["NORMAL"] = accessor(view(p.normals.data(), p.normals.size() * 12, kArrayBuffer), kFloat, count, "VEC3");
    int indices;
    if (p.positions.size() < 65536) {
      std::vector<uint16_t> small(p.indices.begin(), p.indices.end());
      indices = accessor(view(small.data(), small.size() * 2, kElementArrayBuffer), kUnsignedShort, int(small.size()),
                         "SCALAR");
    } else {
      indices = accessor(view(p.indices.data(), p.indices.size() * 4, kElementArrayBuffer), kUnsignedInt,
                         int(p.indices.size()), "SCALAR");
    }
    json prim = {{"attributes", attrs}, {"indices", indices}, {"material", materialIndex}, {"mode", 4}};
    meshes_.push_back({{"name", name}, {"primitives", json::array({prim})}});
    return int(meshes_.size() - 1);
  }

  int node(json n) {
    nodes_.push_back(std::move(n));
    return int(nodes_.size() - 1);
  }

  // A skinned mesh: smooth area-weighted normals (no crease splits, so skin attributes stay per vertex),
  // JOINTS_0 as UNSIGNED_BYTE VEC4 and WEIGHTS_0 as FLOAT VEC4 (glTF 2.0 spec 3.7.3, skins).
  int skinnedMesh(const std::string& name, const TriangleMesh& m, const SkinWeights& skin, int materialIndex) {
    std::vector<glm::vec3> pos(m.positions), nor(m.vertexCount(), glm::vec3(0));
    for (size_t t = 0; t < m.triangleCount(); ++t) {
      const glm::vec3 n = m.faceNormalScaled(t);
      for (int k = 0; k < 3; ++k) nor[m.indices[t * 3 + k]] += n;
    }
    for (auto& n : nor) {
      const float len = glm::length(n);
      n = len > 0 ? n / len : glm::vec3(0, 1, 0);
    }
    glm::vec3 lo(1e30f), hi(-1e30f);
    for (auto& q : pos) {
      q = storedPosition(q);
      lo = glm::min(lo, q);
      hi = glm::max(hi, q);
    }
    for (auto& n : nor) n = storedDirection(n);
    const int count = int(pos.size());
    json attrs;
    attrs["POSITION"] = accessor(view(pos.data(), pos.size() * 12, kArrayBuffer), kFloat, count, "VEC3",
                                 json::array({lo.x, lo.y, lo.z}), json::array({hi.x, hi.y, hi.z}));
    attrs["NORMAL"] = accessor(view(nor.data(), nor.size() * 12, kArrayBuffer), kFloat, count, "VEC3");
    attrs["JOINTS_0"] = accessor(view(skin.joints.data(), skin.joints.size() * 4, kArrayBuffer), kUnsignedByte, count, "VEC4");
    attrs["WEIGHTS_0"] = accessor(view(skin.weights.data(), skin.weights.size() * 16, kArrayBuffer), kFloat, count, "VEC4");
    const int indices = accessor(view(m.indices.data(), m.indices.size() * 4, kElementArrayBuffer), kUnsignedInt,
                                 int(m.indices.size()), "SCALAR");
    json prim = {{"attributes", attrs}, {"indices", indices}, {"material", materialIndex}, {"mode", 4}};
    meshes_.push_back({{"name", name}, {"primitives", json::array({prim})}});
    return int(meshes_.size() - 1);
  }

  // Stores column-major 4x4 float matrices (inverse bind matrices) and returns their accessor.
  int matrices(const std::vector<glm::mat4>& mats) {
    return accessor(view(mats.data(), mats.size() * 64, 0), kFloat, int(mats.size()), "MAT4");
  }

  int skin(json s) {
    skins_.push_back(std::move(s));
    return int(skins_.size() - 1);
  }

  // The root transform that undoes the stored frame (nothing when positions are stored as world).
  void setRootTransform(json* n) const {
    if (!opt_.zUpRoot && !opt_.centimetres) return;
    const double s = opt_.centimetres ? 0.01 : 1.0;
    if (opt_.useMatrix) {
      // Column-major R * S; R = rotation of -90 degrees about X maps stored (x, -z, y) back to (x, y, z).
      if (opt_.zUpRoot)
        (*n)["matrix"] = {s, 0, 0, 0, 0, 0, -s, 0, 0, s, 0, 0, 0, 0, 0, 1};
      else
        (*n)["matrix"] = {s, 0, 0, 0, 0, s, 0, 0, 0, 0, s, 0, 0, 0, 0, 1};
      return;
    }
    if (opt_.zUpRoot) (*n)["rotation"] = {-std::sqrt(0.5), 0.0, 0.0, std::sqrt(0.5)};
    if (opt_.centimetres) (*n)["scale"] = {s, s, s};
  }

  void finish(int rootNode, std::vector<uint8_t>* out) {
    json doc;
    doc["asset"] = {{"version", "2.0"}, {"generator", "chairfit generator"}};
    doc["scene"] = 0;
    doc["scenes"] = json::array({{{"nodes", json::array({rootNode})}}});
    doc["nodes"] = nodes_;
    doc["meshes"] = meshes_;
    doc["materials"] = materials_;
    doc["accessors"] = accessors_;
    doc["bufferViews"] = views_;
    doc["buffers"] = json::array({{{"byteLength", bin_.size()}}});
    if (!skins_.empty()) doc["skins"] = skins_;
    std::string text = doc.dump(-1, ' ', false, json::error_handler_t::replace);
    while (text.size() % 4) text.push_back(' ');
    while (bin_.size() % 4) bin_.push_back(0);
    const uint32_t total = uint32_t(12 + 8 + text.size() + 8 + bin_.size());
    out->clear();
    out->reserve(total);
    auto u32 = [out](uint32_t v) {
      for (int i = 0; i < 4; ++i) out->push_back(uint8_t(v >> (8 * i)));
    };
    u32(kGlbMagic);
    u32(2);
    u32(total);
    u32(uint32_t(text.size()));
    u32(kChunkJson);
    out->insert(out->end(), text.begin(), text.end());
    u32(uint32_t(bin_.size()));
    u32(kChunkBin);
    out->insert(out->end(), bin_.begin(), bin_.end());
  }

 private:
  glm::vec3 storedDirection(const glm::vec3& v) const { return opt_.zUpRoot ? glm::vec3(v.x, -v.z, v.y) : v; }
  glm::vec3 storedPosition(const glm::vec3& p) const { return storedDirection(p) * (opt_.centimetres ? 100.0f : 1.0f); }

  int view(const void* data, size_t bytes, int target) {
    while (bin_.size() % 4) bin_.push_back(0);
    const size_t offset = bin_.size();
    bin_.resize(offset + bytes);
    std::memcpy(bin_.data() + offset, data, bytes);
    json v = {{"buffer", 0}, {"byteOffset", offset}, {"byteLength", bytes}};
    if (target) v["target"] = target;
    views_.push_back(std::move(v));
    return int(views_.size() - 1);
  }

  int accessor(int viewIndex, int componentType, int count, const char* type, json min = nullptr, json max = nullptr) {
    json a = {{"bufferView", viewIndex}, {"componentType", componentType}, {"count", count}, {"type", type}};
    if (!min.is_null()) a["min"] = std::move(min);
    if (!max.is_null()) a["max"] = std::move(max);
    accessors_.push_back(std::move(a));
    return int(accessors_.size() - 1);
  }

  GlbWriteOptions opt_;
  json nodes_ = json::array(), meshes_ = json::array(), materials_ = json::array();
  json accessors_ = json::array(), views_ = json::array(), skins_ = json::array();
  std::vector<uint8_t> bin_;
};

}  // namespace

Status writeChairGlb(const GeneratedChair& chair, const GlbWriteOptions& options, std::vector<uint8_t>* out) {
  const TriangleMesh& all = chair.mesh.mesh;
  Status st = checkMesh(all, "chair");
  if (!st.ok()) return st;
  size_t next = 0;
  for (const auto& c : chair.components) {
    if (c.firstTriangle != next || c.triangleCount == 0 || c.firstTriangle + size_t(c.triangleCount) > all.triangleCount())
      return Status::error(StatusCode::InvalidInput, "glb writer: component " + c.name + " has a bad triangle range");
    next = c.firstTriangle + size_t(c.triangleCount);
  }
  if (next != all.triangleCount())
    return Status::error(StatusCode::InvalidInput, "glb writer: the components do not cover every triangle");

  GlbBuilder glb(options);
  if (!options.labelled) {
    json n = {{"name", "Chair"}, {"mesh", glb.mesh("Chair", all, glb.material("Material"))}};
    glb.setRootTransform(&n);
    glb.finish(glb.node(std::move(n)), out);
    return Status::success();
  }
  json children = json::array();
  for (const auto& c : chair.components) {
    const TriangleMesh part = subMesh(all, c.firstTriangle, c.triangleCount);
    json n = {{"name", c.name},
              {"mesh", glb.mesh(c.name, part, glb.material(c.material))},
              {"extras", {{"chairfit", {{"part", partName(c.part)}}}}}};
    children.push_back(glb.node(std::move(n)));
  }
  json root = {{"name", "Chair"}, {"children", children}};
  glb.setRootTransform(&root);
  glb.finish(glb.node(std::move(root)), out);
  return Status::success();
}

Status writeMeshGlb(const TriangleMesh& mesh, const std::string& nodeName, const std::string& materialName,
                    const GlbWriteOptions& options, std::vector<uint8_t>* out) {
  const Status st = checkMesh(mesh, "mesh");
  if (!st.ok()) return st;
  GlbBuilder glb(options);
  json n = {{"name", nodeName}, {"mesh", glb.mesh(nodeName, mesh, glb.material(materialName))}};
  glb.setRootTransform(&n);
  glb.finish(glb.node(std::move(n)), out);
  return Status::success();
}

Status writeAvatarGlb(const Avatar& avatar, const std::array<glm::quat, kJointCount>* localRotations,
                      const glm::vec3& rootTranslation, std::vector<uint8_t>* out) {
  const TriangleMesh& mesh = avatar.mesh;
  Status st = checkMesh(mesh, "avatar");
  if (!st.ok()) return st;
  if (avatar.skin.joints.size() != mesh.vertexCount() || avatar.skin.weights.size() != mesh.vertexCount())
    return Status::error(StatusCode::InvalidInput, "glb writer: the avatar's skin weights do not match its vertices");
  GlbBuilder glb(GlbWriteOptions{});
  // Joint nodes: translation from the parent's rest position, rotation from the pose (if any).
  std::vector<json> jointNodes(kJointCount);
  for (int j = 0; j < kJointCount; ++j) {
    const Joint joint = jointAt(j);
    const Joint parent = jointParent(joint);
    const glm::vec3 t = joint == Joint::Pelvis ? avatar.joints[j] + rootTranslation : avatar.joints[j] - avatar.joints[jointIndex(parent)];
    json n = {{"name", jointName(joint)}, {"translation", {t.x, t.y, t.z}}};
    if (localRotations) {
      const glm::quat& q = (*localRotations)[j];
      n["rotation"] = {q.x, q.y, q.z, q.w};
    }
    jointNodes[j] = std::move(n);
  }
  // Joint node indices follow the Joint order, starting after the body node (index 0).
  for (int j = 0; j < kJointCount; ++j) {
    json children = json::array();
    for (int c = 0; c < kJointCount; ++c)
      if (c != j && jointIndex(jointParent(jointAt(c))) == j) children.push_back(1 + c);
    if (!children.empty()) jointNodes[j]["children"] = children;
  }
  std::vector<glm::mat4> inverseBind(kJointCount);
  for (int j = 0; j < kJointCount; ++j) inverseBind[j] = glm::translate(glm::mat4(1.0f), -avatar.joints[j]);
  json jointList = json::array();
  for (int j = 0; j < kJointCount; ++j) jointList.push_back(1 + j);
  const int skinIndex = glb.skin({{"name", "chairfit18"}, {"joints", jointList}, {"skeleton", 1}, {"inverseBindMatrices", glb.matrices(inverseBind)}});
  const int body = glb.node({{"name", "Body"}, {"mesh", glb.skinnedMesh("Body", mesh, avatar.skin, glb.material("skin"))}, {"skin", skinIndex}});
  for (int j = 0; j < kJointCount; ++j) glb.node(std::move(jointNodes[j]));
  // Scene: the body node and the skeleton's root (the pelvis), under one "Avatar" node.
  const int root = glb.node({{"name", "Avatar"}, {"children", {body, 1}}});
  glb.finish(root, out);
  return Status::success();
}

}  // namespace chairfit
