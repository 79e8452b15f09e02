// Rigged glTF avatars (rigged_avatar.h). Skinning: glTF 2.0 specification sec. 3.7.3 (skins) and 3.7.3.3
// (joint matrices: jointWorld * inverseBindMatrix; the skinned mesh node's transform is ignored). Bone
// names -> 18 joints: rig_mapping.cpp. Body-part labels: the dominant joint plus the trunk rules of
// Mao et al. 2021, Sec 4.1 (chest / waist / hip junctions; back vs front of the trunk).
//
// Pipeline: validate with loadGltf (every generic check of the chair loader) -> parse again with tinygltf
// for skins -> skin every skinned mesh in the default pose -> group skeletons (two people?) -> map the
// bones -> fold weights -> orient (up, facing) -> units -> floor and centre -> check that the skin fits the
// skeleton (each joint near the vertices it moves) -> labels.
#include "io/gltf_model.h"

#include "chairfit/avatar/rigged_avatar.h"

#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>
#include <cstring>
#include <map>
#include <numeric>
#include <set>
#include <unordered_map>

#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtc/quaternion.hpp>
#include <glm/gtx/quaternion.hpp>

#include "chairfit/avatar/rig_mapping.h"

namespace chairfit {
namespace {

constexpr float kPi = 3.14159265358979f;
constexpr float kDeg = 180.0f / kPi;

Status invalid(const std::string& m) { return Status::error(StatusCode::InvalidInput, m); }

std::string fmt(const char* f, double v) {
  char buf[64];
  snprintf(buf, sizeof buf, f, v);
  return buf;
}

// ---- nodes ----


bool finite(const glm::mat4& m) {
  for (int c = 0; c < 4; ++c)
    for (int r = 0; r < 4; ++r)
      if (!std::isfinite(m[c][r])) return false;
  return true;
}
bool finite(const glm::vec3& v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); }

struct NodeGraph {
  std::vector<int> parent;
  std::vector<glm::mat4> world;
  std::vector<int> sceneOrder;  // nodes of the default scene, depth first
};

Status buildGraph(const tinygltf::Model& model, int maxDepth, NodeGraph* g) {
  const int n = static_cast<int>(model.nodes.size());
  g->parent.assign(n, -1);
  for (int i = 0; i < n; ++i)
    for (int c : model.nodes[i].children) {
      if (c < 0 || c >= n) return invalid("node " + std::to_string(i) + " has child " + std::to_string(c) + ", which does not exist");
      if (g->parent[c] >= 0 && g->parent[c] != i) return invalid("node " + std::to_string(c) + " has two parents");
      g->parent[c] = i;
    }
  // World matrices, parents first; a chain longer than the node count is a cycle.
  g->world.assign(n, glm::mat4(1.0f));
  std::vector<uint8_t> done(n, 0);
  std::vector<int> chain;
  for (int i = 0; i < n; ++i) {
    chain.clear();
    for (int b = i; b >= 0 && !done[b]; b = g->parent[b]) {
      chain.push_back(b);
      if (static_cast<int>(chain.size()) > n) return invalid("node cycle through node " + std::to_string(i));
      if (static_cast<int>(chain.size()) > maxDepth + 1) return invalid("node hierarchy deeper than " + std::to_string(maxDepth));
    }
    for (auto it = chain.rbegin(); it != chain.rend(); ++it) {
      const int b = *it;
      const glm::mat4 local = nodeLocalMatrix(model.nodes[b]);
      g->world[b] = g->parent[b] >= 0 ? g->world[g->parent[b]] * local : local;
      if (!finite(g->world[b])) return invalid("node " + std::to_string(b) + " has a NaN or infinite transform");
      done[b] = 1;
    }
  }
  std::vector<int> roots;
  if (!model.scenes.empty()) {
    const int s = model.defaultScene >= 0 && model.defaultScene < static_cast<int>(model.scenes.size()) ? model.defaultScene : 0;
    roots = model.scenes[s].nodes;
  } else {
    for (int i = 0; i < n; ++i)
      if (g->parent[i] < 0) roots.push_back(i);
  }
  std::vector<uint8_t> seen(n, 0);
  std::vector<int> stack;
  for (auto it = roots.rbegin(); it != roots.rend(); ++it) {
    if (*it < 0 || *it >= n) return invalid("the scene names node " + std::to_string(*it) + ", which does not exist");
    stack.push_back(*it);
  }
  while (!stack.empty()) {
    const int b = stack.back();
    stack.pop_back();
    if (seen[b]) continue;
    seen[b] = 1;
    g->sceneOrder.push_back(b);
    const auto& ch = model.nodes[b].children;
    for (auto it = ch.rbegin(); it != ch.rend(); ++it) stack.push_back(*it);
  }
  return Status::success();
}

// ---- skins and skinned vertices ----

struct SkinData {
  std::vector<int> joints;       // node indices
  std::vector<glm::mat4> ibm;    // one per joint
  int matrixBase = 0;            // offset of this skin's joints in the joint-matrix table
};

Status readSkin(const tinygltf::Model& model, int index, SkinData* out) {
  const auto& skin = model.skins[index];
  const std::string label = "skin " + std::to_string(index) + (skin.name.empty() ? "" : " '" + skin.name + "'");
  if (skin.joints.empty()) return invalid(label + " has no joints");
  for (int j : skin.joints)
    if (j < 0 || j >= static_cast<int>(model.nodes.size()))
      return invalid(label + " names joint node " + std::to_string(j) + ", which does not exist");
  out->joints = skin.joints;
  out->ibm.assign(skin.joints.size(), glm::mat4(1.0f));
  if (skin.inverseBindMatrices >= 0) {
    AccessorView v;
    Status s = viewAccessor(model, skin.inverseBindMatrices, "inverseBindMatrices of " + label, &v);
    if (!s.ok()) return s;
    if (v.components != 16 || v.componentType != TINYGLTF_COMPONENT_TYPE_FLOAT)
      return invalid("inverseBindMatrices of " + label + " are not float MAT4");
    if (v.count < skin.joints.size())
      return invalid(label + " has " + std::to_string(skin.joints.size()) + " joints but only " + std::to_string(v.count) +
                     " inverse bind matrices");
    for (size_t j = 0; j < skin.joints.size(); ++j) {
      for (int c = 0; c < 16; ++c) out->ibm[j][c / 4][c % 4] = static_cast<float>(v.get(j, c));
      if (!finite(out->ibm[j])) return invalid("inverseBindMatrices of " + label + " contain NaN or infinity");
    }
  }
  return Status::success();
}

struct SkinnedMesh {
  std::vector<glm::vec3> raw;            // POSITION as stored
  std::vector<int> vertexMeshNode;       // the skinned mesh node of each vertex
  std::vector<uint32_t> infStart{0};     // influences of vertex v: [infStart[v], infStart[v+1])
  std::vector<int> infMatrix;            // index into the joint-matrix table
  std::vector<int> infNode;              // joint node
  std::vector<float> infWeight;          // normalised
  std::vector<uint32_t> indices;
  size_t zeroWeightVertices = 0;
  bool morphTargets = false;
};

// The influence sets JOINTS_n / WEIGHTS_n of a primitive: unsigned integer joints, float or normalised
// integer weights (spec 3.7.3.1), one entry per vertex.
Status influenceViews(const tinygltf::Model& model, const tinygltf::Primitive& prim, const std::string& label, size_t count,
                      std::vector<AccessorView>* jv, std::vector<AccessorView>* wv) {
  for (int set = 0;; ++set) {
    auto ji = prim.attributes.find("JOINTS_" + std::to_string(set));
    auto wi = prim.attributes.find("WEIGHTS_" + std::to_string(set));
    if (ji == prim.attributes.end() && wi == prim.attributes.end()) break;
    if (ji == prim.attributes.end() || wi == prim.attributes.end())
      return invalid(label + " has JOINTS_" + std::to_string(set) + " without WEIGHTS_" + std::to_string(set) + " or the reverse");
    AccessorView a, b;
    Status s = viewAccessor(model, ji->second, "JOINTS_" + std::to_string(set) + " of " + label, &a);
    if (!s.ok()) return s;
    s = viewAccessor(model, wi->second, "WEIGHTS_" + std::to_string(set) + " of " + label, &b);
    if (!s.ok()) return s;
    if (a.components != 4 || b.components != 4) return invalid("JOINTS/WEIGHTS of " + label + " are not VEC4");
    if (a.componentType != TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE && a.componentType != TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT &&
        a.componentType != TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT)
      return invalid("JOINTS_" + std::to_string(set) + " of " + label + " are not unsigned integers");
    if (b.componentType != TINYGLTF_COMPONENT_TYPE_FLOAT && b.componentType != TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE &&
        b.componentType != TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT)
      return invalid("WEIGHTS_" + std::to_string(set) + " of " + label + " are not float, unsigned byte or unsigned short");
    if (b.componentType != TINYGLTF_COMPONENT_TYPE_FLOAT) b.normalized = true;  // integer weights are normalised (spec 3.7.3.1)
    if (a.count != count || b.count != count) return invalid("JOINTS/WEIGHTS of " + label + " do not have one entry per vertex");
    jv->push_back(a);
    wv->push_back(b);
  }
  if (jv->empty()) return invalid(label + " is skinned but a primitive has no JOINTS_0/WEIGHTS_0");
  return Status::success();
}

// Vertex i's influences appended to `out` (normalised; none: bound to the skin's first joint, as what a
// renderer would do is undefined).
Status appendInfluences(const std::vector<AccessorView>& jv, const std::vector<AccessorView>& wv, size_t i, const SkinData& skin,
                        const std::string& label, SkinnedMesh* out) {
  const size_t first = out->infWeight.size();
  float sum = 0;
  for (size_t set = 0; set < jv.size(); ++set)
    for (int k = 0; k < 4; ++k) {
      const double w = wv[set].get(i, k);
      if (!std::isfinite(w) || w < 0) return invalid("WEIGHTS of " + label + " hold a negative or NaN weight (vertex " + std::to_string(i) + ")");
      if (w <= 0) continue;
      const double j = jv[set].get(i, k);
      if (j >= static_cast<double>(skin.joints.size()))
        return invalid("JOINTS of " + label + " name joint " + std::to_string(static_cast<uint64_t>(j)) + " but the skin has " +
                       std::to_string(skin.joints.size()));
      out->infMatrix.push_back(skin.matrixBase + static_cast<int>(j));
      out->infNode.push_back(skin.joints[static_cast<size_t>(j)]);
      out->infWeight.push_back(static_cast<float>(w));
      sum += static_cast<float>(w);
    }
  if (!(sum > 1e-6f)) {
    out->infMatrix.resize(first);
    out->infNode.resize(first);
    out->infWeight.resize(first);
    out->infMatrix.push_back(skin.matrixBase);
    out->infNode.push_back(skin.joints[0]);
    out->infWeight.push_back(1.0f);
    ++out->zeroWeightVertices;
  } else {
    for (size_t k = first; k < out->infWeight.size(); ++k) out->infWeight[k] /= sum;
  }
  out->infStart.push_back(static_cast<uint32_t>(out->infWeight.size()));
  return Status::success();
}

Status readSkinnedPrimitives(const tinygltf::Model& model, int nodeIndex, const SkinData& skin, uint64_t maxTriangles,
                             SkinnedMesh* out) {
  const auto& node = model.nodes[nodeIndex];
  const auto& mesh = model.meshes[node.mesh];
  const std::string label = "mesh '" + mesh.name + "'";
  for (const auto& prim : mesh.primitives) {
    const int mode = prim.mode < 0 ? TINYGLTF_MODE_TRIANGLES : prim.mode;
    if (mode != TINYGLTF_MODE_TRIANGLES && mode != TINYGLTF_MODE_TRIANGLE_STRIP && mode != TINYGLTF_MODE_TRIANGLE_FAN) continue;
    if (!prim.targets.empty()) out->morphTargets = true;
    auto posIt = prim.attributes.find("POSITION");
    if (posIt == prim.attributes.end()) return invalid(label + " has a primitive without POSITION");
    AccessorView pos;
    Status s = viewAccessor(model, posIt->second, "POSITION of " + label, &pos);
    if (!s.ok()) return s;
    if (pos.components != 3) return invalid("POSITION of " + label + " is not a VEC3");
    std::vector<AccessorView> jv, wv;
    s = influenceViews(model, prim, label, pos.count, &jv, &wv);
    if (!s.ok()) return s;
    const uint32_t base = static_cast<uint32_t>(out->raw.size());
    if (out->raw.size() + pos.count > maxTriangles * 3)
      return Status::error(StatusCode::TooLarge, "more than " + std::to_string(maxTriangles * 3) + " vertices");
    for (size_t i = 0; i < pos.count; ++i) {
      const glm::vec3 p(pos.get(i, 0), pos.get(i, 1), pos.get(i, 2));
      if (!finite(p)) return invalid(label + " has a NaN or infinite vertex position (vertex " + std::to_string(i) + ")");
      out->raw.push_back(p);
      out->vertexMeshNode.push_back(nodeIndex);
      s = appendInfluences(jv, wv, i, skin, label, out);
      if (!s.ok()) return s;
    }
    std::vector<uint32_t> tris;
    s = primitiveTriangles(model, prim, pos.count, label, &tris);
    if (!s.ok()) return s;
    if ((out->indices.size() + tris.size()) / 3 > maxTriangles)
      return Status::error(StatusCode::TooLarge, "more than " + std::to_string(maxTriangles) + " triangles");
    for (uint32_t t : tris) out->indices.push_back(base + t);
  }
  return Status::success();
}

// Skinned positions. meshTransform: also apply the skinned mesh node's world matrix before skinning
// (three.js's reading); the glTF specification ignores it.
std::vector<glm::vec3> skinPositions(const SkinnedMesh& m, const std::vector<glm::mat4>& jointMatrices, const NodeGraph& g,
                                     bool meshTransform) {
  std::vector<glm::vec3> out(m.raw.size());
  for (size_t v = 0; v < m.raw.size(); ++v) {
    glm::vec4 p(m.raw[v], 1.0f);
    if (meshTransform) p = g.world[m.vertexMeshNode[v]] * p;
    glm::vec4 acc(0.0f);
    for (uint32_t k = m.infStart[v]; k < m.infStart[v + 1]; ++k) acc += m.infWeight[k] * (jointMatrices[m.infMatrix[k]] * p);
    out[v] = glm::vec3(acc);
  }
  return out;
}

// Bounds of the vertices the triangles use (stray vertices do not count for the floor or the stature).
Aabb usedBounds(const std::vector<glm::vec3>& pos, const std::vector<uint32_t>& indices) {
  Aabb b;
  for (uint32_t i : indices) b.expand(pos[i]);
  return b;
}

float maxSide(const Aabb& b) {
  const glm::vec3 s = b.size();
  return std::max(s.x, std::max(s.y, s.z));
}

// ---- union-find ----

struct DisjointSets {
  std::vector<int> p;
  explicit DisjointSets(size_t n) : p(n) { std::iota(p.begin(), p.end(), 0); }
  int find(int x) {
    while (p[x] != x) { p[x] = p[p[x]]; x = p[x]; }
    return x;
  }
  void unite(int a, int b) { p[find(a)] = find(b); }
};

// Disconnected pieces of the mesh (welded at equal positions), then pieces whose boxes overlap merged:
// the bodies. Returns the boxes of the bodies; empty when there are too many pieces to compare.
std::vector<Aabb> bodyClusters(const std::vector<glm::vec3>& pos, const std::vector<uint32_t>& indices) {
  const Aabb all = boundsOf(pos);
  const float q = std::max(maxSide(all), 1e-12f) * 1e-6f;
  std::unordered_map<uint64_t, int> weld;
  std::vector<int> id(pos.size());
  for (size_t v = 0; v < pos.size(); ++v) {
    const glm::vec3 r = (pos[v] - all.min) / q;
    const uint64_t key = (uint64_t(uint32_t(r.x) & 0x1FFFFF) << 42) | (uint64_t(uint32_t(r.y) & 0x1FFFFF) << 21) |
                         uint64_t(uint32_t(r.z) & 0x1FFFFF);
    auto it = weld.emplace(key, static_cast<int>(weld.size())).first;
    id[v] = it->second;
  }
  DisjointSets ds(weld.size());
  for (size_t t = 0; t + 2 < indices.size(); t += 3) {
    ds.unite(id[indices[t]], id[indices[t + 1]]);
    ds.unite(id[indices[t]], id[indices[t + 2]]);
  }
  std::map<int, Aabb> pieces;
  for (size_t t = 0; t < indices.size(); ++t) pieces[ds.find(id[indices[t]])].expand(pos[indices[t]]);
  std::vector<Aabb> boxes;
  for (auto& [k, b] : pieces) boxes.push_back(b);
  if (boxes.size() > 3000) return {};
  const float pad = maxSide(all) * 0.01f;
  DisjointSets merge(boxes.size());
  for (size_t i = 0; i < boxes.size(); ++i)
    for (size_t j = i + 1; j < boxes.size(); ++j) {
      const Aabb& a = boxes[i];
      const Aabb& b = boxes[j];
      if (a.min.x - pad <= b.max.x && b.min.x - pad <= a.max.x && a.min.y - pad <= b.max.y && b.min.y - pad <= a.max.y &&
          a.min.z - pad <= b.max.z && b.min.z - pad <= a.max.z)
        merge.unite(static_cast<int>(i), static_cast<int>(j));
    }
  std::map<int, Aabb> merged;
  for (size_t i = 0; i < boxes.size(); ++i) {
    Aabb& m = merged[merge.find(static_cast<int>(i))];
    m.expand(boxes[i].min);
    m.expand(boxes[i].max);
  }
  std::vector<Aabb> out;
  for (auto& [k, b] : merged) out.push_back(b);
  return out;
}

// ---- orientation helpers ----

glm::mat3 rotationBetween(const glm::vec3& from, const glm::vec3& to) {
  const glm::vec3 a = glm::normalize(from), b = glm::normalize(to);
  const float c = glm::dot(a, b);
  if (c > 0.999999f) return glm::mat3(1.0f);
  if (c < -0.999999f) {
    glm::vec3 axis = glm::cross(a, glm::vec3(1, 0, 0));
    if (glm::length(axis) < 1e-3f) axis = glm::cross(a, glm::vec3(0, 0, 1));
    return glm::mat3(glm::rotate(glm::mat4(1.0f), kPi, glm::normalize(axis)));
  }
  return glm::mat3_cast(glm::rotation(a, b));
}

// The rotation part of an affine matrix (columns normalised, then made orthonormal).
glm::mat3 rotationPart(const glm::mat4& m) {
  glm::vec3 x = glm::vec3(m[0]), y = glm::vec3(m[1]);
  if (glm::length(x) < 1e-12f || glm::length(y) < 1e-12f) return glm::mat3(1.0f);
  x = glm::normalize(x);
  y = glm::normalize(y - glm::dot(y, x) * x);
  return glm::mat3(x, y, glm::cross(x, y));  // a mirrored matrix keeps its rotation only
}

bool namesZUp(const std::string& name) {
  std::string l;
  for (char c : name)
    if (std::isalnum(static_cast<unsigned char>(c))) l.push_back(static_cast<char>(std::tolower(static_cast<unsigned char>(c))));
  return l == "zup" || l.rfind("zup", 0) == 0 || (l.size() > 3 && l.compare(l.size() - 3, 3, "zup") == 0);
}

glm::vec3 horizontal(const glm::vec3& v) { return {v.x, 0.0f, v.z}; }

// ---- labels ----

BodyPart limbPart(Joint j) {
  switch (j) {
    case Joint::Head: return BodyPart::Head;
    case Joint::Neck: return BodyPart::Neck;
    case Joint::LShoulder: case Joint::RShoulder: return BodyPart::UpperArms;
    case Joint::LElbow: case Joint::RElbow: return BodyPart::Forearms;
    case Joint::LWrist: case Joint::RWrist: return BodyPart::Hands;
    case Joint::LHip: case Joint::RHip: return BodyPart::Thighs;
    case Joint::LKnee: case Joint::RKnee: return BodyPart::Legs;
    case Joint::LAnkle: case Joint::RAnkle: case Joint::LToe: case Joint::RToe: return BodyPart::Feet;
    default: return BodyPart::Waist;
  }
}

void labelVertices(Avatar* a) {
  const auto& J = a->joints;
  const auto& P = a->mesh.positions;
  const float yP = J[jointIndex(Joint::Pelvis)].y, yC = J[jointIndex(Joint::Chest)].y;
  const float hipY = 0.5f * (J[jointIndex(Joint::LHip)].y + J[jointIndex(Joint::RHip)].y);
  const float hipZ = 0.5f * (J[jointIndex(Joint::LHip)].z + J[jointIndex(Joint::RHip)].z);
  const float kneeY = 0.5f * (J[jointIndex(Joint::LKnee)].y + J[jointIndex(Joint::RKnee)].y);
  const float buttockLow = hipY - 0.25f * std::max(0.0f, hipY - kneeY);
  const float yTop = J[jointIndex(Joint::Neck)].y;
  auto trunk = [](Joint j) { return j == Joint::Pelvis || j == Joint::Chest; };

  // Mid-depth of the trunk in height bands above the chest joint: front of it is chest, behind it back.
  constexpr int kBands = 32;
  std::array<float, kBands> zLo, zHi;
  zLo.fill(1e30f);
  zHi.fill(-1e30f);
  const float bandH = std::max(1e-6f, (yTop - yC) / kBands);
  auto band = [&](float y) { return std::clamp(static_cast<int>((y - yC) / bandH), 0, kBands - 1); };
  for (size_t v = 0; v < P.size(); ++v) {
    const Joint d = jointAt(a->skin.joints[v][0]);
    if (!trunk(d) || P[v].y < yC) continue;
    const int b = band(P[v].y);
    zLo[b] = std::min(zLo[b], P[v].z);
    zHi[b] = std::max(zHi[b], P[v].z);
  }
  std::array<float, kBands> mid;
  float last = 0.5f * (J[jointIndex(Joint::Chest)].z + J[jointIndex(Joint::Neck)].z);
  for (int b = 0; b < kBands; ++b) {
    if (zLo[b] <= zHi[b]) last = 0.5f * (zLo[b] + zHi[b]);
    mid[b] = last;
  }

  a->vertexParts.resize(P.size());
  for (size_t v = 0; v < P.size(); ++v) {
    const Joint d = jointAt(a->skin.joints[v][0]);
    const glm::vec3& p = P[v];
    BodyPart part = limbPart(d);
    if (trunk(d)) {
      if (p.y >= yC) part = p.z >= mid[band(p.y)] ? BodyPart::Chest : BodyPart::Back;
      else if (p.y >= yP) part = BodyPart::Waist;
      else part = p.z < hipZ ? BodyPart::Buttocks : BodyPart::Waist;
    } else if ((d == Joint::LHip || d == Joint::RHip) && p.y < yP && p.y > buttockLow && p.z < hipZ) {
      part = BodyPart::Buttocks;
    }
    a->vertexParts[v] = part;
  }
}

// ---- the importer ----

struct Component {
  std::vector<int> jointNodes;  // in first-seen order
  std::vector<int> meshNodes;   // skinned mesh nodes on this skeleton
};

class Importer {
 public:
  Importer(const RiggedAvatarOptions& opt, Avatar* out) : opt_(opt), out_(out) {}

  Status run(const uint8_t* data, size_t size, const ExternalFiles& externals) {
    if (opt_.stature_m != 0 && !(opt_.stature_m >= 0.5f && opt_.stature_m <= 2.6f))
      return invalid("stature " + fmt("%g", opt_.stature_m) + " m is not a human stature (give it in metres, 0.5-2.6)");
    {
      LoadedScene scene;  // every generic check of the chair loader: GLB structure, JSON, buffers, compression, accessors ...
      Status s = loadGltf(data, size, externals, opt_.limits, &scene);
      if (!s.ok()) return s;
    }
    Status s = parseGltfModel(data, size, externals, opt_.limits, &model_);
    if (!s.ok()) return s;
    s = buildGraph(model_, opt_.limits.maxNodeDepth, &graph_);
    if (!s.ok()) return s;

    std::vector<int> skinnedNodes;
    for (int n : graph_.sceneOrder) {
      const auto& node = model_.nodes[n];
      if (node.mesh < 0 || node.skin < 0) continue;
      if (node.skin >= static_cast<int>(model_.skins.size()))
        return invalid("node " + std::to_string(n) + " refers to skin " + std::to_string(node.skin) + ", which does not exist");
      if (node.mesh >= static_cast<int>(model_.meshes.size()))
        return invalid("node " + std::to_string(n) + " refers to mesh " + std::to_string(node.mesh) + ", which does not exist");
      skinnedNodes.push_back(n);
    }
    if (skinnedNodes.empty()) return Status::error(StatusCode::Unsupported, "no skin: not a rigged avatar");
    int unskinned = 0;
    for (int n : graph_.sceneOrder) unskinned += model_.nodes[n].mesh >= 0 && model_.nodes[n].skin < 0;
    if (unskinned)
      out_->warnings.push_back("ignored " + std::to_string(unskinned) + " mesh node(s) without a skin (props or rigid accessories)");

    // Skins and the joint-matrix table.
    skins_.resize(model_.skins.size());
    std::vector<bool> skinUsed(model_.skins.size(), false);
    for (int n : skinnedNodes) skinUsed[model_.nodes[n].skin] = true;
    for (size_t k = 0; k < skins_.size(); ++k) {
      if (!skinUsed[k]) continue;
      s = readSkin(model_, static_cast<int>(k), &skins_[k]);
      if (!s.ok()) return s;
      skins_[k].matrixBase = static_cast<int>(jointMatrices_.size());
      for (size_t j = 0; j < skins_[k].joints.size(); ++j)
        jointMatrices_.push_back(graph_.world[skins_[k].joints[j]] * skins_[k].ibm[j]);
    }

    // Skeletons: joint nodes joined to their nearest joint ancestor; one tree per person.
    groupSkeletons(skinnedNodes);
    s = chooseBody();
    if (!s.ok()) return s;
    return buildAvatar();
  }

 private:
  void groupSkeletons(const std::vector<int>& skinnedNodes) {
    const int n = static_cast<int>(model_.nodes.size());
    std::vector<bool> isJoint(n, false);
    std::vector<int> order;
    for (int m : skinnedNodes)
      for (int j : skins_[model_.nodes[m].skin].joints)
        if (!isJoint[j]) { isJoint[j] = true; order.push_back(j); }
    std::vector<int> root(n, -1);
    for (int j : order) {
      int r = j;
      for (int p = graph_.parent[j]; p >= 0; p = graph_.parent[p])
        if (isJoint[p]) r = p;
      root[j] = r;
    }
    std::map<int, int> compOfRoot;
    for (int j : order) {
      auto it = compOfRoot.find(root[j]);
      if (it == compOfRoot.end()) {
        it = compOfRoot.emplace(root[j], static_cast<int>(components_.size())).first;
        components_.emplace_back();
      }
      components_[it->second].jointNodes.push_back(j);
    }
    for (int m : skinnedNodes) {
      std::map<int, int> votes;
      for (int j : skins_[model_.nodes[m].skin].joints) ++votes[compOfRoot[root[j]]];
      int best = votes.begin()->first;
      for (auto& [c, v] : votes)
        if (v > votes[best]) best = c;
      components_[best].meshNodes.push_back(m);
    }
  }

  Status readComponentMesh(const Component& c, SkinnedMesh* mesh) const {
    for (int m : c.meshNodes) {
      Status s = readSkinnedPrimitives(model_, m, skins_[model_.nodes[m].skin], opt_.limits.maxTriangles, mesh);
      if (!s.ok()) return s;
    }
    return Status::success();
  }

  // Bones of a component: joint nodes, their nearest joint ancestors, default-pose positions, weights.
  std::vector<RigBone> bonesOf(const std::vector<int>& jointNodes, const SkinnedMesh* mesh, std::map<int, int>* boneOfNode) const {
    std::vector<RigBone> bones(jointNodes.size());
    boneOfNode->clear();
    for (size_t i = 0; i < jointNodes.size(); ++i) (*boneOfNode)[jointNodes[i]] = static_cast<int>(i);
    for (size_t i = 0; i < jointNodes.size(); ++i) {
      const int node = jointNodes[i];
      bones[i].name = model_.nodes[node].name.empty() ? "node " + std::to_string(node) : model_.nodes[node].name;
      bones[i].position = glm::vec3(graph_.world[node][3]);
      for (int p = graph_.parent[node]; p >= 0; p = graph_.parent[p]) {
        auto it = boneOfNode->find(p);
        if (it != boneOfNode->end()) { bones[i].parent = it->second; break; }
      }
    }
    if (mesh)
      for (size_t k = 0; k < mesh->infNode.size(); ++k) {
        auto it = boneOfNode->find(mesh->infNode[k]);
        if (it != boneOfNode->end()) bones[it->second].weight += mesh->infWeight[k];
      }
    return bones;
  }

  Status chooseBody() {
    // Each skeleton with geometry: its extent, and whether it maps as a humanoid.
    float maxExtent = 0;
    std::vector<float> extent(components_.size(), 0.0f);
    std::vector<bool> humanoid(components_.size(), false);
    for (size_t c = 0; c < components_.size(); ++c) {
      if (components_[c].meshNodes.empty()) continue;
      SkinnedMesh mesh;
      Status s = readComponentMesh(components_[c], &mesh);
      if (!s.ok()) return s;
      if (mesh.indices.empty()) continue;
      extent[c] = maxSide(boundsOf(skinPositions(mesh, jointMatrices_, graph_, false)));
      maxExtent = std::max(maxExtent, extent[c]);
      std::map<int, int> boneOfNode;
      const auto bones = bonesOf(components_[c].jointNodes, &mesh, &boneOfNode);
      RigMapping m;
      humanoid[c] = components_[c].jointNodes.size() >= 8 && mapRig(bones, nullptr, &m).ok();
    }
    if (!(maxExtent > 0)) return invalid("the skinned meshes have no triangles");
    int people = 0;
    body_ = -1;
    for (size_t c = 0; c < components_.size(); ++c) {
      if (extent[c] < 0.25f * maxExtent) continue;
      if (humanoid[c]) ++people;
      if (body_ < 0 || (humanoid[c] && !humanoid[body_]) || (humanoid[c] == humanoid[body_] && extent[c] > extent[body_]))
        body_ = static_cast<int>(c);
    }
    if (people >= 2) return invalid("two people in one file");
    if (body_ < 0) body_ = 0;
    for (size_t c = 0; c < components_.size(); ++c)
      if (static_cast<int>(c) != body_)
        for (int m : components_[c].meshNodes)
          out_->warnings.push_back("ignored the skinned mesh '" + model_.meshes[model_.nodes[m].mesh].name +
                                   "': it is not on the body's skeleton");
    return Status::success();
  }

  HumanoidMap vrmHumanoid(std::map<int, int>* boneOfNode, std::vector<int>* jointNodes) const {
    HumanoidMap hm;
    auto addBone = [&](const std::string& name, int node) {
      if (node < 0 || node >= static_cast<int>(model_.nodes.size())) return;
      hm.bones.emplace_back(name, node);  // node index for now
    };
    auto vrm1 = model_.extensions.find("VRMC_vrm");
    auto vrm0 = model_.extensions.find("VRM");
    if (vrm1 != model_.extensions.end() && vrm1->second.IsObject() && vrm1->second.Has("humanoid")) {
      const auto& h = vrm1->second.Get("humanoid");
      if (h.IsObject() && h.Has("humanBones") && h.Get("humanBones").IsObject()) {
        hm.convention = "vrm1";
        const auto& hb = h.Get("humanBones");
        for (const auto& key : hb.Keys()) {
          const auto& b = hb.Get(key);
          if (b.IsObject() && b.Has("node") && b.Get("node").IsNumber()) addBone(key, b.Get("node").GetNumberAsInt());
        }
      }
    } else if (vrm0 != model_.extensions.end() && vrm0->second.IsObject() && vrm0->second.Has("humanoid")) {
      const auto& h = vrm0->second.Get("humanoid");
      if (h.IsObject() && h.Has("humanBones") && h.Get("humanBones").IsArray()) {
        hm.convention = "vrm0";
        const auto& hb = h.Get("humanBones");
        for (size_t i = 0; i < hb.ArrayLen(); ++i) {
          const auto& b = hb.Get(static_cast<int>(i));
          if (b.IsObject() && b.Has("bone") && b.Get("bone").IsString() && b.Has("node") && b.Get("node").IsNumber())
            addBone(b.Get("bone").Get<std::string>(), b.Get("node").GetNumberAsInt());
        }
      }
    }
    // Humanoid nodes that are not skin joints become bones too (without weight).
    for (auto& [name, node] : hm.bones)
      if (!boneOfNode->count(node)) {
        (*boneOfNode)[node] = static_cast<int>(jointNodes->size());
        jointNodes->push_back(node);
      }
    return hm;
  }

  // ---- building the avatar: one stage per function, the state in RigState ----

  // What the stages of buildAvatar pass along.
  struct RigState {
    SkinnedMesh mesh;
    std::vector<glm::vec3> pos;            // skinned default-pose positions, file frame
    std::map<int, int> boneOfNode;
    std::vector<int> jointNodes;
    HumanoidMap humanoid;
    std::vector<RigBone> bones;
    RigMapping map;
    std::vector<int> infBone;              // per influence: its bone (-1: none)
    std::vector<std::array<float, kJointCount>> folded;  // per vertex: weights folded onto the 18 joints
    glm::mat3 Rup{1.0f};                   // file -> upright (R_ adds the facing)
    Aabb box;                              // of the used vertices, upright and facing +Z, file units
    float scale = 1.0f;
    glm::vec3 shift{0.0f};
    glm::vec3 jp(Joint j) const { return bones[map.bone[jointIndex(j)]].position; }
    bool has(Joint j) const { return map.bone[jointIndex(j)] >= 0; }
    Joint dominant(size_t v) const {
      return jointAt(static_cast<int>(std::max_element(folded[v].begin(), folded[v].end()) - folded[v].begin()));
    }
  };

  Status buildAvatar() {
    RigState st;
    Status s = readBodyMesh(&st);
    if (!s.ok()) return s;
    collectBones(&st);
    chooseMeshReading(&st);
    s = checkOnePerson(st);
    if (!s.ok()) return s;
    s = mapRig(st.bones, st.humanoid.bones.empty() ? nullptr : &st.humanoid, &st.map);
    if (!s.ok()) return s;
    foldWeights(&st);
    s = orientUpright(&st);
    if (!s.ok()) return s;
    orientFacing(&st);
    s = chooseScale(&st);
    if (!s.ok()) return s;
    writeMeshAndJoints(st);
    writeSkin(st);
    s = checkStandingAndFit(st);
    if (!s.ok()) return s;
    Avatar& a = *out_;
    labelVertices(&a);
    a.anthropometry.stature_m = st.box.size().y * st.scale;  // top of the head to the floor (y = 0)
    float armAngle = 0;
    a.warnings.push_back(std::string("rest pose: ") + armPoseName(classifyArmPose(a.joints, &armAngle)));
    for (size_t b = 0; b < st.bones.size(); ++b)
      if (!st.map.mapped[b]) a.unmapped.push_back(st.bones[b].name);
    return Status::success();
  }

  // The body's skinned mesh, with warnings for unweighted vertices and morph targets.
  Status readBodyMesh(RigState* st) {
    Status s = readComponentMesh(components_[body_], &st->mesh);
    if (!s.ok()) return s;
    if (st->mesh.indices.empty()) return invalid("the skinned mesh has no triangles");
    if (st->mesh.zeroWeightVertices)
      out_->warnings.push_back(std::to_string(st->mesh.zeroWeightVertices) + " vertices had no skin weight; bound to the skin's first joint");
    if (st->mesh.morphTargets) out_->warnings.push_back("morph targets ignored: the mesh is read without them");
    return Status::success();
  }

  // The skinned positions (spec reading) and the bones: the skeleton's joints, the VRM humanoid's.
  void collectBones(RigState* st) {
    st->pos = skinPositions(st->mesh, jointMatrices_, graph_, false);
    st->jointNodes = components_[body_].jointNodes;
    for (size_t i = 0; i < st->jointNodes.size(); ++i) st->boneOfNode[st->jointNodes[i]] = static_cast<int>(i);
    st->humanoid = vrmHumanoid(&st->boneOfNode, &st->jointNodes);
    st->bones = bonesOf(st->jointNodes, &st->mesh, &st->boneOfNode);
    for (auto& [name, node] : st->humanoid.bones) node = st->boneOfNode[node];
  }

  // Spec reading, or three.js's (mesh node transform applied) when only that one fits the skeleton.
  void chooseMeshReading(RigState* st) {
    Aabb jointBox;
    for (const auto& b : st->bones) jointBox.expand(b.position);
    bool meshTransformDiffers = false;
    for (int m : components_[body_].meshNodes) meshTransformDiffers |= graph_.world[m] != glm::mat4(1.0f);
    if (!meshTransformDiffers) return;
    auto misfit = [&](const std::vector<glm::vec3>& p) {
      const float r = maxSide(jointBox) / std::max(1e-20f, maxSide(boundsOf(p)));
      return std::fabs(std::log(std::max(r, 1e-20f) / 0.85f));
    };
    std::vector<glm::vec3> alt = skinPositions(st->mesh, jointMatrices_, graph_, true);
    if (misfit(alt) + std::log(2.0f) < misfit(st->pos)) {
      st->pos.swap(alt);
      out_->warnings.push_back("the skinned mesh fits its skeleton only with its node transform applied (as three.js reads it, "
                               "not as glTF skinning specifies): read that way");
    }
  }

  // Two bodies on one skeleton, or two skeletons under one root joint (two bones named as a pelvis,
  // neither above the other, each with a body below).
  Status checkOnePerson(const RigState& st) const {
    const auto clusters = bodyClusters(st.pos, st.mesh.indices);
    float tallest = 0;
    for (const auto& c : clusters) tallest = std::max(tallest, maxSide(c));
    int big = 0;
    for (const auto& c : clusters) big += maxSide(c) >= 0.6f * tallest;
    if (big >= 2) return invalid("two people in one file");
    const auto& bones = st.bones;
    std::vector<int> below(bones.size(), 0);
    for (size_t b = 0; b < bones.size(); ++b)
      for (int p = bones[b].parent, guard = 0; p >= 0 && guard <= int(bones.size()); p = bones[p].parent, ++guard) ++below[p];
    std::vector<int> pelvises;
    for (size_t b = 0; b < bones.size(); ++b)
      if (below[b] >= 10 && parseBoneName(bones[b].name, RigConvention::Generic).role == BoneRole::Pelvis) pelvises.push_back(int(b));
    auto above = [&](int a, int b) {
      for (int p = bones[b].parent, guard = 0; p >= 0 && guard <= int(bones.size()); p = bones[p].parent, ++guard)
        if (p == a) return true;
      return false;
    };
    for (size_t i = 0; i < pelvises.size(); ++i)
      for (size_t j = i + 1; j < pelvises.size(); ++j)
        if (!above(pelvises[i], pelvises[j]) && !above(pelvises[j], pelvises[i])) return invalid("two people in one file");
    return Status::success();
  }

  // Weights per vertex folded onto the 18 joints (before orientation: the feet are needed for the facing).
  void foldWeights(RigState* st) {
    const auto& mesh = st->mesh;
    if (st->infBone.empty()) {
      st->infBone.assign(mesh.infNode.size(), -1);
      for (size_t k = 0; k < st->infBone.size(); ++k) {
        auto it = st->boneOfNode.find(mesh.infNode[k]);
        if (it != st->boneOfNode.end()) st->infBone[k] = it->second;
      }
      st->folded.resize(st->pos.size());
    }
    for (size_t v = 0; v < st->pos.size(); ++v) {
      st->folded[v].fill(0.0f);
      for (uint32_t k = mesh.infStart[v]; k < mesh.infStart[v + 1]; ++k)
        st->folded[v][st->infBone[k] >= 0 ? jointIndex(st->map.foldedInto[st->infBone[k]]) : 0] += mesh.infWeight[k];
    }
  }

  // Upright: the head above the ankles, turned from upside down, from a Z-up export (a mesh node's
  // rotation or a node named as Z-up), and straightened when it leans over 8 degrees.
  Status orientUpright(RigState* st) {
    const glm::vec3 ankles = 0.5f * (st->jp(Joint::LAnkle) + st->jp(Joint::RAnkle));
    glm::vec3 up = st->jp(Joint::Head) - ankles;
    if (!(glm::length(up) > 1e-9f)) return invalid("the skeleton is degenerate: the head and the ankles coincide");
    up = glm::normalize(up);
    glm::mat3 R0(1.0f);
    const float cos45 = 0.7071f;
    if (up.y < -cos45) {
      R0 = glm::mat3(glm::rotate(glm::mat4(1.0f), kPi, glm::vec3(0, 0, 1)));
      out_->warnings.push_back("the body was upside down in the file; turned upright");
    } else if (up.y < cos45 && !uprightFromExport(*st, up, &R0)) {
      return invalid("the person is lying down; stand the avatar up");
    }
    const glm::vec3 u1 = R0 * up;
    const float lean = std::acos(std::clamp(u1.y, -1.0f, 1.0f)) * kDeg;
    st->Rup = R0;
    if (lean > 8.0f) {
      st->Rup = rotationBetween(u1, glm::vec3(0, 1, 0)) * R0;
      out_->warnings.push_back("the body leaned " + fmt("%.0f", lean) + " degrees in the file; straightened");
    }
    return Status::success();
  }

  // A horizontal body explained by the export: a mesh node's ancestors rotate it upright, or a node named
  // as Z-up (with the body along +Z). Sets *R0 and warns; false when nothing explains it.
  bool uprightFromExport(const RigState& st, glm::vec3 up, glm::mat3* R0) {
    for (int m : components_[body_].meshNodes) {
      const glm::mat3 r = rotationPart(graph_.world[m]);
      if ((r * up).y > 0.866f) {
        *R0 = r;
        out_->warnings.push_back("the body is horizontal under glTF skinning, but its mesh node's ancestors rotate it upright "
                                 "(a Z-up export): turned upright");
        return true;
      }
    }
    if (!(up.z > 0.866f)) return false;
    std::string zupName;
    auto scanUp = [&](int node) {
      for (int p = node; p >= 0 && zupName.empty(); p = graph_.parent[p])
        if (namesZUp(model_.nodes[p].name)) zupName = model_.nodes[p].name;
    };
    for (int m : components_[body_].meshNodes) scanUp(m);
    scanUp(st.jointNodes[st.map.bone[jointIndex(Joint::Pelvis)]]);
    if (zupName.empty()) return false;
    *R0 = glm::mat3(glm::rotate(glm::mat4(1.0f), -kPi / 2, glm::vec3(1, 0, 0)));
    out_->warnings.push_back("Z-up export (node '" + zupName + "'): turned upright");
    return true;
  }

  // A foot's horizontal direction in the upright frame: ankle to toe bone, and ankle to the centroid of
  // the vertices the foot moves. side -1 left, +1 right.
  glm::vec3 footDirection(const RigState& st, int side) const {
    const Joint ankle = side < 0 ? Joint::LAnkle : Joint::RAnkle;
    const Joint toe = side < 0 ? Joint::LToe : Joint::RToe;
    glm::vec3 d(0);
    const glm::vec3 a = st.Rup * st.jp(ankle);
    const float tiny = 0.01f * glm::length(st.jp(Joint::LHip) - st.jp(Joint::LAnkle));
    if (st.has(toe)) {
      const glm::vec3 h = horizontal(st.Rup * st.jp(toe) - a);
      if (glm::length(h) > tiny) d += glm::normalize(h);
    }
    glm::vec3 c(0);
    int count = 0;
    for (size_t v = 0; v < st.pos.size(); ++v) {
      const Joint dj = st.dominant(v);
      if (dj == ankle || dj == toe) { c += st.pos[v]; ++count; }
    }
    if (count > 0) {
      const glm::vec3 h = horizontal(st.Rup * (c / float(count)) - a);
      if (glm::length(h) > tiny) d += glm::normalize(h);
    }
    return d;
  }

  // Facing +Z: from the feet and, with named sides, the hips (names mirrored relative to the body are
  // swapped); snapped to a file axis within 8 degrees; then left at +X when the sides come from geometry.
  void orientFacing(RigState* st) {
    glm::vec3 fFoot = footDirection(*st, -1) + footDirection(*st, 1);
    const bool footOk = glm::length(fFoot) > 0.5f;
    if (footOk) fFoot = glm::normalize(fFoot);
    glm::vec3 forward(0, 0, 1);
    if (st->map.sidesFromNames) {
      const glm::vec3 left = horizontal(st->Rup * (st->jp(Joint::LHip) - st->jp(Joint::RHip)));
      glm::vec3 fHip = glm::cross(left, glm::vec3(0, 1, 0));
      fHip = glm::length(fHip) > 1e-12f ? glm::normalize(fHip) : glm::vec3(0);
      if (footOk && glm::dot(fHip, fFoot) < -0.2f) {
        swapSides(st->bones, &st->map);
        foldWeights(st);
        fHip = -fHip;
        out_->warnings.push_back("left and right bone names are mirrored relative to the body (the toes point the other way): "
                                 "sides taken from the geometry");
      }
      const glm::vec3 f = fHip + (footOk ? fFoot : glm::vec3(0));
      if (glm::length(f) > 1e-6f) forward = glm::normalize(f);
      else if (footOk) forward = fFoot;
    } else if (footOk) {
      forward = fFoot;
    } else {
      out_->warnings.push_back("facing direction unknown (no feet found): kept the file's +Z");
    }
    const float ang = std::atan2(forward.x, forward.z);
    const float snapped = std::round(ang / (kPi / 2)) * (kPi / 2);
    const float use = std::fabs(ang - snapped) * kDeg <= 8.0f ? snapped : ang;
    R_ = glm::mat3(glm::rotate(glm::mat4(1.0f), -use, glm::vec3(0, 1, 0))) * st->Rup;
    const float turn = use * kDeg <= -179.5f ? 180.0f : use * kDeg;  // report (-180, 180]
    if (std::fabs(turn) > 1.0f) out_->warnings.push_back("turned " + fmt("%.0f", turn) + " degrees about the vertical to face +Z");
    if (!st->map.sidesFromNames) {
      const bool swapLegs = (R_ * (st->jp(Joint::LHip) - st->jp(Joint::RHip))).x < 0;
      const bool swapArms = (R_ * (st->jp(Joint::LShoulder) - st->jp(Joint::RShoulder))).x < 0;
      if (swapLegs || swapArms) {
        swapSides(st->bones, &st->map, swapArms, swapLegs);
        foldWeights(st);
      }
    }
  }

  // Units: the given stature, or the unit that makes the body's height a human stature (warned), or the
  // default stature; then the floor and the pelvis over the origin.
  Status chooseScale(RigState* st) {
    for (auto& p : st->pos) p = R_ * p;
    st->box = usedBounds(st->pos, st->mesh.indices);
    const float h = st->box.max.y - st->box.min.y;
    if (!(h > 1e-9f)) return invalid("the body has no height");
    if (opt_.stature_m > 0) {
      st->scale = opt_.stature_m / h;
      if (std::fabs(st->scale - 1.0f) > 0.01f)
        out_->warnings.push_back("scaled by " + fmt("%.4g", st->scale) + " to the given stature " + fmt("%.2f", opt_.stature_m) +
                                 " m (the body is " + fmt("%.4g", h) + " tall in the file)");
    } else if (h < opt_.minStature_m || h > opt_.maxStature_m) {
      st->scale = unitScale(h);
    }
    const glm::vec3 pelvis = R_ * st->jp(Joint::Pelvis);
    st->shift = glm::vec3(-pelvis.x * st->scale, -st->box.min.y * st->scale, -pelvis.z * st->scale);
    return Status::success();
  }

  // A body height out of the human range read in the unit that fits (warned), else scaled to the default.
  float unitScale(float h) {
    struct Unit { float factor; const char* name; };
    static const Unit kUnits[] = {{0.01f, "centimetres"}, {0.1f, "1:10 (decimetres)"}, {0.001f, "millimetres"},
                                  {10.0f, "10:1"},        {100.0f, "100:1"},           {0.0254f, "inches"}};
    for (const auto& u : kUnits)
      if (h * u.factor >= opt_.minStature_m && h * u.factor <= opt_.maxStature_m) {
        out_->warnings.push_back("units: the body is " + fmt("%.4g", h) + " tall in the file: read as " + u.name +
                                 " (scaled by " + fmt("%g", u.factor) + ")");
        return u.factor;
      }
    out_->warnings.push_back("units: the body is " + fmt("%.4g", h) + " tall in the file, which fits no unit: scaled to " +
                             fmt("%.2f", opt_.defaultStature_m) + " m; give the stature for a true size");
    return opt_.defaultStature_m / h;
  }

  // The avatar's mesh (zero-area triangles skipped) and joints; a missing neck or chest estimated.
  void writeMeshAndJoints(const RigState& st) {
    Avatar& a = *out_;
    a.source = AvatarSource::Rigged;
    a.mappedFrom = st.map.convention;
    const size_t nv = st.pos.size();
    a.mesh.positions.resize(nv);
    for (size_t v = 0; v < nv; ++v) a.mesh.positions[v] = st.pos[v] * st.scale + st.shift;
    const auto& idx = st.mesh.indices;
    size_t degenerate = 0;
    for (size_t t = 0; t + 2 < idx.size(); t += 3) {
      const glm::vec3& p0 = a.mesh.positions[idx[t]];
      const glm::vec3 e = glm::cross(a.mesh.positions[idx[t + 1]] - p0, a.mesh.positions[idx[t + 2]] - p0);
      if (!(glm::length(e) > 1e-14f)) { ++degenerate; continue; }
      a.mesh.indices.insert(a.mesh.indices.end(), {idx[t], idx[t + 1], idx[t + 2]});
    }
    if (degenerate) a.warnings.push_back("skipped " + std::to_string(degenerate) + " zero-area triangles");
    for (int j = 0; j < kJointCount; ++j)
      if (st.map.bone[j] >= 0) a.joints[j] = R_ * st.bones[st.map.bone[j]].position * st.scale + st.shift;
    auto J = [&](Joint j) -> glm::vec3& { return a.joints[jointIndex(j)]; };
    if (!st.has(Joint::Neck)) {
      J(Joint::Neck) = J(Joint::Pelvis) + 0.83f * (J(Joint::Head) - J(Joint::Pelvis));
      a.warnings.push_back("no neck bone: neck joint estimated between the pelvis and the head");
    }
    if (!st.has(Joint::Chest)) {
      J(Joint::Chest) = J(Joint::Pelvis) + kChestFraction * (J(Joint::Neck) - J(Joint::Pelvis));
      a.warnings.push_back("no spine bone between the pelvis and the neck: chest joint estimated");
    }
  }

  // Folded skin: the top four, renormalised; a missing toe estimated from the foot mesh.
  void writeSkin(const RigState& st) {
    Avatar& a = *out_;
    const size_t nv = st.pos.size();
    a.skin.joints.resize(nv);
    a.skin.weights.resize(nv);
    for (size_t v = 0; v < nv; ++v) {
      const auto& f = st.folded[v];
      std::array<int, kJointCount> order;
      std::iota(order.begin(), order.end(), 0);
      std::partial_sort(order.begin(), order.begin() + 4, order.end(),
                        [&](int x, int y) { return f[x] > f[y] || (f[x] == f[y] && x < y); });
      float sum = 0;
      for (int k = 0; k < 4; ++k) sum += f[order[k]];
      for (int k = 0; k < 4; ++k) {
        a.skin.joints[v][k] = static_cast<uint8_t>(order[k]);
        a.skin.weights[v][k] = sum > 0 ? f[order[k]] / sum : (k == 0 ? 1.0f : 0.0f);
      }
    }
    for (int side : {-1, 1}) {
      const Joint toe = side < 0 ? Joint::LToe : Joint::RToe;
      const Joint ankle = side < 0 ? Joint::LAnkle : Joint::RAnkle;
      if (st.has(toe)) continue;
      estimateToe(ankle, toe);
      a.warnings.push_back(std::string("no toe bone: ") + jointName(toe) + " estimated from the foot mesh");
    }
  }

  // A standing rest pose (head above pelvis above ankles), and a skin that fits its skeleton: each joint
  // near the vertices it moves (inverse bind matrices that do not match the joints put the mesh far away).
  Status checkStandingAndFit(const RigState& st) const {
    const Avatar& a = *out_;
    auto J = [&](Joint j) { return a.joints[jointIndex(j)]; };
    if (!(J(Joint::Head).y > J(Joint::Pelvis).y && J(Joint::Pelvis).y > std::max(J(Joint::LAnkle).y, J(Joint::RAnkle).y)))
      return invalid("the rest pose is not standing (the pelvis is not between the head and the ankles)");
    std::array<glm::vec3, kJointCount> sum{};
    std::array<int, kJointCount> count{};
    for (size_t v = 0; v < a.mesh.positions.size(); ++v) {
      sum[a.skin.joints[v][0]] += a.mesh.positions[v];
      ++count[a.skin.joints[v][0]];
    }
    const float stature = st.box.size().y * st.scale;
    int used = 0, far = 0;
    for (int j = 0; j < kJointCount; ++j) {
      if (!count[j]) continue;
      ++used;
      far += glm::length(sum[j] / float(count[j]) - a.joints[j]) > 0.25f * stature;
    }
    if (used > 0 && 2 * far > used)
      return invalid("the skinned mesh does not fit its skeleton (" + std::to_string(far) + " of " + std::to_string(used) +
                     " joints are far from the vertices they move): inconsistent inverse bind matrices");
    return Status::success();
  }

  // The toe joint at the ball of the foot: 70% of the way from the ankle to the foot's front, near the sole.
  void estimateToe(Joint ankle, Joint toe) {
    Avatar& a = *out_;
    const glm::vec3 an = a.joints[jointIndex(ankle)];
    float front = an.z, sole = an.y;
    glm::vec3 sum(0);
    int n = 0;
    for (size_t v = 0; v < a.mesh.positions.size(); ++v) {
      if (jointAt(a.skin.joints[v][0]) != ankle) continue;
      const glm::vec3& p = a.mesh.positions[v];
      front = std::max(front, p.z);
      sole = std::min(sole, p.y);
      sum += p;
      ++n;
    }
    if (n == 0 || front - an.z < 1e-4f) {
      const float s = a.joints[jointIndex(Joint::Head)].y;
      a.joints[jointIndex(toe)] = an + glm::vec3(0, -0.6f * an.y, 0.08f * s);
      return;
    }
    a.joints[jointIndex(toe)] = glm::vec3(sum.x / n, sole + 0.3f * (an.y - sole), an.z + 0.7f * (front - an.z));
  }

  const RiggedAvatarOptions& opt_;
  Avatar* out_;
  tinygltf::Model model_;
  NodeGraph graph_;
  std::vector<SkinData> skins_;
  std::vector<glm::mat4> jointMatrices_;
  std::vector<Component> components_;
  int body_ = -1;
  glm::mat3 R_{1.0f};
};

}  // namespace

const char* armPoseName(ArmPose pose) {
  switch (pose) {
    case ArmPose::TPose: return "T-pose";
    case ArmPose::APose: return "A-pose";
    case ArmPose::ArmsDown: return "arms down";
    case ArmPose::ArmsRaised: return "arms raised";
  }
  return "T-pose";
}

ArmPose classifyArmPose(const JointPositions& j, float* angleBelowHorizontal_deg) {
  float sum = 0;
  for (Joint s : {Joint::LShoulder, Joint::RShoulder}) {
    const glm::vec3 d = j[jointIndex(s) + 1] - j[jointIndex(s)];
    const float len = glm::length(d);
    sum += len > 0 ? std::asin(std::clamp(-d.y / len, -1.0f, 1.0f)) * kDeg : 0.0f;
  }
  const float angle = sum / 2;
  if (angleBelowHorizontal_deg) *angleBelowHorizontal_deg = angle;
  if (angle < -20.0f) return ArmPose::ArmsRaised;
  if (angle < 20.0f) return ArmPose::TPose;
  if (angle <= 65.0f) return ArmPose::APose;
  return ArmPose::ArmsDown;
}

Status loadRiggedAvatar(const uint8_t* data, size_t size, const ExternalFiles& externals, const RiggedAvatarOptions& options,
                        Avatar* out) {
  *out = Avatar{};
  Importer importer(options, out);
  Status s = importer.run(data, size, externals);
  if (!s.ok()) {
    *out = Avatar{};
    out->source = AvatarSource::Rigged;
  }
  return s;
}

}  // namespace chairfit
