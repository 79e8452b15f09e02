// glTF 2.0 loading (Khronos glTF 2.0 specification, sections 3.5-3.7: scenes, nodes, meshes, accessors).
// gltf_model.* parses and validates the file; this file walks the scene into world-space triangles.
#define TINYGLTF_IMPLEMENTATION
#include "io/gltf_model.h"

#include "chairfit/io/gltf_loader.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <functional>
#include <set>

#include <glm/gtc/quaternion.hpp>
#include <glm/gtc/type_ptr.hpp>

namespace chairfit {
namespace {

Status invalid(const std::string& m) { return Status::error(StatusCode::InvalidInput, m); }

bool finiteMatrix(const glm::mat4& m) {
  for (int c = 0; c < 4; ++c)
    for (int r = 0; r < 4; ++r)
      if (!std::isfinite(m[c][r])) return false;
  return true;
}

Part partFromExtras(const tinygltf::Value& extras) {
  if (!extras.IsObject() || !extras.Has("chairfit")) return Part::Unknown;
  const auto& cf = extras.Get("chairfit");
  if (!cf.IsObject() || !cf.Has("part") || !cf.Get("part").IsString()) return Part::Unknown;
  Part p = Part::Unknown;
  parsePartName(cf.Get("part").Get<std::string>(), &p);
  return p;
}

bool readVec3(const tinygltf::Value& obj, const char* key, glm::vec3* out) {
  if (!obj.Has(key)) return false;
  const auto& a = obj.Get(key);
  if (!a.IsArray() || a.ArrayLen() != 3) return false;
  for (int i = 0; i < 3; ++i) {
    const auto& v = a.Get(i);
    if (!v.IsNumber()) return false;
    (*out)[i] = static_cast<float>(v.GetNumberAsDouble());
    if (!std::isfinite((*out)[i])) return false;
  }
  return true;
}

class SceneBuilder {
 public:
  SceneBuilder(const tinygltf::Model& model, const LoadLimits& limits, LoadedScene* out)
      : model_(model), limits_(limits), out_(out) {}

  Status build() {
    out_->nodes.resize(model_.nodes.size());
    for (size_t i = 0; i < model_.nodes.size(); ++i) {
      const auto& n = model_.nodes[i];
      auto& sn = out_->nodes[i];
      sn.name = n.name;
      sn.extrasPart = partFromExtras(n.extras);
      if (n.mesh >= 0 && n.mesh < static_cast<int>(model_.meshes.size())) {
        sn.meshName = model_.meshes[n.mesh].name;
        if (sn.extrasPart == Part::Unknown) sn.extrasPart = partFromExtras(model_.meshes[n.mesh].extras);
      }
      for (int c : n.children) {
        if (c < 0 || c >= static_cast<int>(model_.nodes.size()))
          return invalid("node " + std::to_string(i) + " has child " + std::to_string(c) + ", which does not exist");
        if (out_->nodes[c].parent >= 0 && out_->nodes[c].parent != static_cast<int>(i))
          return invalid("node " + std::to_string(c) + " has two parents (a node cycle or a shared node)");
        out_->nodes[c].parent = static_cast<int>(i);
      }
    }
    for (const auto& m : model_.materials) out_->materialNames.push_back(m.name);

    std::vector<int> roots;
    if (!model_.scenes.empty()) {
      int scene = model_.defaultScene >= 0 && model_.defaultScene < static_cast<int>(model_.scenes.size()) ? model_.defaultScene : 0;
      roots = model_.scenes[scene].nodes;
    } else {
      for (size_t i = 0; i < out_->nodes.size(); ++i)
        if (out_->nodes[i].parent < 0) roots.push_back(static_cast<int>(i));
    }
    if (roots.empty() && !model_.nodes.empty()) return invalid("node cycle: every node has a parent, so there is no root");
    std::vector<uint8_t> state(model_.nodes.size(), 0);  // 0 unvisited, 1 on the stack, 2 done
    for (int r : roots) {
      if (r < 0 || r >= static_cast<int>(model_.nodes.size()))
        return invalid("the scene names node " + std::to_string(r) + ", which does not exist");
      Status s = visit(r, glm::mat4(1.0f), 0, state);
      if (!s.ok()) return s;
    }
    if (skippedDegenerate_ > 0)
      out_->warnings.push_back("skipped " + std::to_string(skippedDegenerate_) + " zero-area triangles");
    if (skippedPrimitives_ > 0)
      out_->warnings.push_back("skipped " + std::to_string(skippedPrimitives_) + " point/line primitives");
    return Status::success();
  }

 private:
  Status visit(int index, const glm::mat4& parentWorld, int depth, std::vector<uint8_t>& state) {
    if (state[index] == 1) return invalid("node cycle: node " + std::to_string(index) + " is its own ancestor");
    if (state[index] == 2) return invalid("node " + std::to_string(index) + " appears twice in the scene graph");
    if (depth > limits_.maxNodeDepth) return invalid("node hierarchy deeper than " + std::to_string(limits_.maxNodeDepth));
    state[index] = 1;
    const auto& node = model_.nodes[index];
    const glm::mat4 world = parentWorld * nodeLocalMatrix(node);
    if (!finiteMatrix(world)) return invalid("node " + std::to_string(index) + " has a NaN or infinite transform");

    auto omi = node.extensions.find("OMI_seat");
    if (omi != node.extensions.end() && omi->second.IsObject()) {
      OmiSeat seat;
      if (readVec3(omi->second, "back", &seat.back) && readVec3(omi->second, "knee", &seat.knee) &&
          readVec3(omi->second, "foot", &seat.foot)) {
        if (omi->second.Has("angle") && omi->second.Get("angle").IsNumber())
          seat.angle_rad = static_cast<float>(omi->second.Get("angle").GetNumberAsDouble());
        seat.back = glm::vec3(world * glm::vec4(seat.back, 1.0f));
        seat.knee = glm::vec3(world * glm::vec4(seat.knee, 1.0f));
        seat.foot = glm::vec3(world * glm::vec4(seat.foot, 1.0f));
        seat.node = index;
        out_->omiSeats.push_back(seat);
      } else {
        out_->warnings.push_back("node " + std::to_string(index) + ": OMI_seat lacks back/knee/foot; ignored");
      }
    }

    if (node.mesh >= 0) {
      if (node.mesh >= static_cast<int>(model_.meshes.size()))
        return invalid("node " + std::to_string(index) + " refers to mesh " + std::to_string(node.mesh) + ", which does not exist");
      Status s = addMesh(model_.meshes[node.mesh], world, static_cast<uint32_t>(index));
      if (!s.ok()) return s;
    }
    for (int c : node.children) {
      Status s = visit(c, world, depth + 1, state);
      if (!s.ok()) return s;
    }
    state[index] = 2;
    return Status::success();
  }

  Status addMesh(const tinygltf::Mesh& mesh, const glm::mat4& world, uint32_t nodeIndex) {
    const std::string meshLabel = "mesh '" + mesh.name + "'";
    for (const auto& prim : mesh.primitives) {
      for (const auto& ext : prim.extensions)
        if (isGeometryCompressionExtension(ext.first))
          return Status::error(StatusCode::Unsupported, meshLabel + " is compressed with " + ext.first + ", which is not supported; export it uncompressed");
      const int mode = prim.mode < 0 ? TINYGLTF_MODE_TRIANGLES : prim.mode;
      if (mode != TINYGLTF_MODE_TRIANGLES && mode != TINYGLTF_MODE_TRIANGLE_STRIP && mode != TINYGLTF_MODE_TRIANGLE_FAN) {
        ++skippedPrimitives_;
        continue;
      }
      auto posIt = prim.attributes.find("POSITION");
      if (posIt == prim.attributes.end()) return invalid(meshLabel + " has a primitive without POSITION");
      AccessorView pos;
      Status s = viewAccessor(model_, posIt->second, "POSITION of " + meshLabel, &pos);
      if (!s.ok()) return s;
      if (pos.components != 3) return invalid("POSITION of " + meshLabel + " is not a VEC3");
      // The triangle count follows from the accessors' counts: refuse an oversized scene before reading it.
      const uint64_t corners = prim.indices >= 0 && prim.indices < static_cast<int>(model_.accessors.size())
                                   ? model_.accessors[prim.indices].count : pos.count;
      const uint64_t primTriangles = mode == TINYGLTF_MODE_TRIANGLES ? corners / 3 : (corners >= 2 ? corners - 2 : 0);
      if (out_->mesh.indices.size() / 3 + primTriangles > limits_.maxTriangles)
        return Status::error(StatusCode::TooLarge, "more than " + std::to_string(limits_.maxTriangles) + " triangles");

      const uint32_t base = static_cast<uint32_t>(out_->mesh.positions.size());
      if (out_->mesh.positions.size() + pos.count > limits_.maxTriangles * 3)
        return Status::error(StatusCode::TooLarge, "more than " + std::to_string(limits_.maxTriangles * 3) + " vertices");
      // Grow once per primitive, geometrically (a large primitive is not held twice while a vector doubles).
      auto& positions = out_->mesh.positions;
      if (positions.size() + pos.count > positions.capacity())
        positions.reserve(std::max(positions.size() + pos.count, positions.capacity() + positions.capacity() / 2));
      for (size_t i = 0; i < pos.count; ++i) {
        const glm::vec3 local(pos.get(i, 0), pos.get(i, 1), pos.get(i, 2));
        if (!std::isfinite(local.x) || !std::isfinite(local.y) || !std::isfinite(local.z))
          return invalid(meshLabel + " has a NaN or infinite vertex position (vertex " + std::to_string(i) + ")");
        const glm::vec3 w = glm::vec3(world * glm::vec4(local, 1.0f));
        if (!std::isfinite(w.x) || !std::isfinite(w.y) || !std::isfinite(w.z))
          return invalid(meshLabel + " has a vertex that is infinite after its node transform");
        out_->mesh.positions.push_back(w);
      }

      std::vector<uint32_t> tris;
      s = primitiveTriangles(model_, prim, pos.count, meshLabel, &tris);
      if (!s.ok()) return s;
      if (out_->mesh.indices.size() / 3 + tris.size() / 3 > limits_.maxTriangles)
        return Status::error(StatusCode::TooLarge, "more than " + std::to_string(limits_.maxTriangles) + " triangles");

      const int material = prim.material >= 0 && prim.material < static_cast<int>(model_.materials.size()) ? prim.material : -1;
      for (size_t t = 0; t + 2 < tris.size(); t += 3) {
        const glm::vec3& a = out_->mesh.positions[base + tris[t]];
        const glm::vec3& b = out_->mesh.positions[base + tris[t + 1]];
        const glm::vec3& c = out_->mesh.positions[base + tris[t + 2]];
        const float area2 = glm::length(glm::cross(b - a, c - a));
        if (!(area2 > 1e-14f)) { ++skippedDegenerate_; continue; }
        out_->mesh.indices.insert(out_->mesh.indices.end(), {base + tris[t], base + tris[t + 1], base + tris[t + 2]});
        out_->triangleNode.push_back(nodeIndex);
        out_->triangleMaterial.push_back(material);
      }
    }
    return Status::success();
  }

  const tinygltf::Model& model_;
  const LoadLimits& limits_;
  LoadedScene* out_;
  size_t skippedDegenerate_ = 0;
  size_t skippedPrimitives_ = 0;
};

}  // namespace

Status loadGltf(const uint8_t* data, size_t size, const ExternalFiles& externals, const LoadLimits& limits,
                LoadedScene* out) {
  *out = LoadedScene{};
  tinygltf::Model model;
  Status s = parseGltfModel(data, size, externals, limits, &model);
  if (!s.ok()) return s;
  out->extensionsUsed = model.extensionsUsed;
  out->generator = model.asset.generator;

  SceneBuilder builder(model, limits, out);
  s = builder.build();
  if (!s.ok()) return s;
  if (out->mesh.triangleCount() == 0) return invalid("the file has no triangles");
  return Status::success();
}

}  // namespace chairfit
