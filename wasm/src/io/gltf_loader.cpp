// glTF 2.0 loading (Khronos glTF 2.0 specification, sections 3.5-3.7: scenes, nodes, meshes, accessors).
// gltf_model.* parses and validates the file; this file walks the scene into world-space triangles.
#define TINYGLTF_IMPLEMENTATION
#include "io/gltf_model.h"

#include "chairfit/io/gltf_loader.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstring>
#include <functional>
#include <set>

#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtc/quaternion.hpp>
#include <glm/gtc/type_ptr.hpp>
#include <nlohmann/json.hpp>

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
    readVariantNames();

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
      std::vector<glm::mat4> instances;
      Status s = instanceMatrices(node, index, world, &instances);
      if (!s.ok()) return s;
      s = addMesh(model_.meshes[node.mesh], instances, static_cast<uint32_t>(index));
      if (!s.ok()) return s;
    }
    for (int c : node.children) {
      Status s = visit(c, world, depth + 1, state);
      if (!s.ok()) return s;
    }
    state[index] = 2;
    return Status::success();
  }

  // KHR_materials_variants' variant names (root extension "variants": [{"name"}]); an unnamed one is
  // "Variant N" (N from 1), as the web viewer names it. Read from the extension's own JSON: tinygltf's
  // values drop empty objects from arrays, which would shift the variants' indices.
  void readVariantNames() {
    if (model_.extensions.find("KHR_materials_variants") == model_.extensions.end()) return;
    const auto root = nlohmann::json::parse(model_.extensions_json_string, nullptr, false);
    if (root.is_discarded() || !root.is_object() || !root.contains("KHR_materials_variants")) return;
    const auto& ext = root["KHR_materials_variants"];
    if (!ext.is_object() || !ext.contains("variants") || !ext["variants"].is_array()) return;
    const auto& list = ext["variants"];
    for (size_t i = 0; i < list.size(); ++i) {
      const auto& v = list[i];
      std::string name = v.is_object() && v.contains("name") && v["name"].is_string() ? v["name"].get<std::string>() : "";
      out_->variantNames.push_back(name.empty() ? "Variant " + std::to_string(i + 1) : name);
    }
  }

  // EXT_mesh_gpu_instancing (Khronos glTF extension registry, Vendor/EXT_mesh_gpu_instancing): the node's
  // mesh is drawn once per instance, at the node's world matrix times the instance's T * R * S (from its
  // TRANSLATION, ROTATION and SCALE accessors, each optional, all of one count; ROTATION a unit quaternion,
  // float or normalised). Without the extension: the world matrix alone.
  Status instanceMatrices(const tinygltf::Node& node, int index, const glm::mat4& world, std::vector<glm::mat4>* out) {
    out->assign(1, world);
    auto it = node.extensions.find("EXT_mesh_gpu_instancing");
    if (it == node.extensions.end()) return Status::success();
    const std::string label = "EXT_mesh_gpu_instancing of node " + std::to_string(index);
    // No (or empty) attributes: no per-instance transform, the mesh once as without the extension.
    if (!it->second.IsObject() || !it->second.Has("attributes") || !it->second.Get("attributes").IsObject()) return Status::success();
    const auto& attrs = it->second.Get("attributes");
    const char* keys[3] = {"TRANSLATION", "ROTATION", "SCALE"};
    const int comps[3] = {3, 4, 3};
    AccessorView views[3];
    bool has[3] = {false, false, false};
    size_t count = 0;
    bool any = false;
    for (int k = 0; k < 3; ++k) {
      if (!attrs.Has(keys[k])) continue;
      const auto& v = attrs.Get(keys[k]);
      if (!v.IsInt()) return invalid(label + ": " + keys[k] + " is not an accessor index");
      Status s = viewAccessor(model_, v.Get<int>(), std::string(keys[k]) + " of " + label, &views[k]);
      if (!s.ok()) return s;
      if (views[k].components != comps[k])
        return invalid(std::string(keys[k]) + " of " + label + " is not a VEC" + std::to_string(comps[k]));
      if (any && views[k].count != count)
        return invalid(label + ": its attributes have different counts (" + std::to_string(count) + " and " +
                       std::to_string(views[k].count) + ")");
      count = views[k].count;
      has[k] = any = true;
    }
    if (!any) return Status::success();  // no per-instance attribute: the mesh once, as without the extension
    // Every instance adds at least one triangle: more instances than the triangle limit is an oversized scene.
    if (count > limits_.maxTriangles)
      return Status::error(StatusCode::TooLarge, label + " has " + std::to_string(count) + " instances, more than " +
                                                     std::to_string(limits_.maxTriangles) + " triangles' worth");
    out->clear();
    out->reserve(count);
    for (size_t i = 0; i < count; ++i) {
      glm::mat4 t(1.0f), r(1.0f), sc(1.0f);
      if (has[0]) t = glm::translate(glm::mat4(1.0f), glm::vec3(views[0].get(i, 0), views[0].get(i, 1), views[0].get(i, 2)));
      if (has[1]) {
        glm::quat q(float(views[1].get(i, 3)), float(views[1].get(i, 0)), float(views[1].get(i, 1)), float(views[1].get(i, 2)));
        const float len = glm::length(q);
        if (len > 1e-8f) r = glm::mat4_cast(q / len);
      }
      if (has[2]) sc = glm::scale(glm::mat4(1.0f), glm::vec3(views[2].get(i, 0), views[2].get(i, 1), views[2].get(i, 2)));
      const glm::mat4 m = world * t * r * sc;
      if (!finiteMatrix(m)) return invalid(label + ": instance " + std::to_string(i) + " has a NaN or infinite transform");
      out->push_back(m);
    }
    return Status::success();
  }

  // The primitive's KHR_materials_variants mappings ([{"material", "variants": [..]}]) over its triangles
  // [first, end); a mapping naming a material or a variant the file lacks is ignored with a warning.
  void addVariantMapping(const tinygltf::Primitive& prim, int material, size_t first, size_t end, const std::string& meshLabel) {
    auto it = prim.extensions.find("KHR_materials_variants");
    if (it == prim.extensions.end() || !it->second.IsObject() || !it->second.Has("mappings") || first == end) return;
    const auto& list = it->second.Get("mappings");
    if (!list.IsArray()) return;
    VariantMapping vm;
    vm.firstTriangle = uint32_t(first);
    vm.endTriangle = uint32_t(end);
    vm.defaultMaterial = material;
    vm.variantMaterial.assign(out_->variantNames.size(), -2);
    bool bad = false;
    for (size_t i = 0; i < list.ArrayLen(); ++i) {
      const auto& m = list.Get(int(i));
      if (!m.IsObject() || !m.Has("material") || !m.Get("material").IsInt() || !m.Has("variants") || !m.Get("variants").IsArray()) { bad = true; continue; }
      const int mat = m.Get("material").Get<int>();
      if (mat < 0 || mat >= int(model_.materials.size())) { bad = true; continue; }
      const auto& vs = m.Get("variants");
      for (size_t k = 0; k < vs.ArrayLen(); ++k) {
        const auto& v = vs.Get(int(k));
        if (!v.IsInt() || v.Get<int>() < 0 || v.Get<int>() >= int(vm.variantMaterial.size())) { bad = true; continue; }
        vm.variantMaterial[v.Get<int>()] = mat;
      }
    }
    if (bad) out_->warnings.push_back("a KHR_materials_variants mapping of " + meshLabel + " names a material or variant the file lacks; ignored");
    out_->variantMappings.push_back(std::move(vm));
  }

  // Appends a mesh's triangle primitives once per world matrix (one per instance), each primitive's
  // instances one after the other.
  Status addMesh(const tinygltf::Mesh& mesh, const std::vector<glm::mat4>& worlds, uint32_t nodeIndex) {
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
      if (worlds.empty()) continue;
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
      const uint64_t instances = worlds.size();
      if (primTriangles > 0 && (out_->mesh.indices.size() / 3 + primTriangles * instances > limits_.maxTriangles))
        return Status::error(StatusCode::TooLarge, "more than " + std::to_string(limits_.maxTriangles) + " triangles");
      if (out_->mesh.positions.size() + uint64_t(pos.count) * instances > limits_.maxTriangles * 3)
        return Status::error(StatusCode::TooLarge, "more than " + std::to_string(limits_.maxTriangles * 3) + " vertices");

      std::vector<glm::vec3> local(pos.count);
      for (size_t i = 0; i < pos.count; ++i) {
        local[i] = glm::vec3(pos.get(i, 0), pos.get(i, 1), pos.get(i, 2));
        if (!std::isfinite(local[i].x) || !std::isfinite(local[i].y) || !std::isfinite(local[i].z))
          return invalid(meshLabel + " has a NaN or infinite vertex position (vertex " + std::to_string(i) + ")");
      }
      std::vector<uint32_t> tris;
      s = primitiveTriangles(model_, prim, pos.count, meshLabel, &tris);
      if (!s.ok()) return s;
      if (out_->mesh.indices.size() / 3 + (tris.size() / 3) * instances > limits_.maxTriangles)
        return Status::error(StatusCode::TooLarge, "more than " + std::to_string(limits_.maxTriangles) + " triangles");

      const int material = prim.material >= 0 && prim.material < static_cast<int>(model_.materials.size()) ? prim.material : -1;
      const size_t firstTriangle = out_->mesh.indices.size() / 3;
      auto& positions = out_->mesh.positions;
      // Grow once per primitive, geometrically (a large primitive is not held twice while a vector doubles).
      const size_t need = positions.size() + pos.count * instances;
      if (need > positions.capacity()) positions.reserve(std::max(need, positions.capacity() + positions.capacity() / 2));
      for (const glm::mat4& world : worlds) {
        const uint32_t base = static_cast<uint32_t>(positions.size());
        for (const glm::vec3& p : local) {
          const glm::vec3 w = glm::vec3(world * glm::vec4(p, 1.0f));
          if (!std::isfinite(w.x) || !std::isfinite(w.y) || !std::isfinite(w.z))
            return invalid(meshLabel + " has a vertex that is infinite after its node transform");
          positions.push_back(w);
        }
        for (size_t t = 0; t + 2 < tris.size(); t += 3) {
          const glm::vec3& a = positions[base + tris[t]];
          const glm::vec3& b = positions[base + tris[t + 1]];
          const glm::vec3& c = positions[base + tris[t + 2]];
          const float area2 = glm::length(glm::cross(b - a, c - a));
          if (!(area2 > 1e-14f)) { ++skippedDegenerate_; continue; }
          out_->mesh.indices.insert(out_->mesh.indices.end(), {base + tris[t], base + tris[t + 1], base + tris[t + 2]});
          out_->triangleNode.push_back(nodeIndex);
          out_->triangleMaterial.push_back(material);
        }
      }
      addVariantMapping(prim, material, firstTriangle, out_->mesh.indices.size() / 3, meshLabel);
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

Status selectMaterialVariant(LoadedScene* scene, const std::string& wanted) {
  // Its name exactly, then ignoring case, then its 0-based index (the web viewer's order, so that both
  // show the same variant).
  auto fold = [](std::string t) { for (auto& c : t) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c))); return t; };
  std::string variant = wanted;
  while (!variant.empty() && std::isspace(static_cast<unsigned char>(variant.back()))) variant.pop_back();
  while (!variant.empty() && std::isspace(static_cast<unsigned char>(variant.front()))) variant.erase(variant.begin());
  if (variant.size() > 80) variant = variant.substr(0, 80) + "...";
  for (auto& c : variant) if (c == '\n' || c == '\r') c = ' ';
  int chosen = -1;
  if (!variant.empty()) {
    const auto& names = scene->variantNames;
    for (size_t i = 0; i < names.size() && chosen < 0; ++i)
      if (names[i] == variant) chosen = int(i);
    for (size_t i = 0; i < names.size() && chosen < 0; ++i)
      if (fold(names[i]) == fold(variant)) chosen = int(i);
    if (chosen < 0 && variant.size() <= 6 && std::all_of(variant.begin(), variant.end(), [](char c) { return c >= '0' && c <= '9'; })) {
      const int i = std::stoi(variant);
      if (i < int(names.size())) chosen = i;
    }
    if (chosen < 0) {
      if (scene->variantNames.empty())
        return invalid("no material variant '" + variant + "': the file has no KHR_materials_variants variants");
      std::string list;
      for (size_t i = 0; i < scene->variantNames.size(); ++i)
        list += (i ? ", " : "") + std::to_string(i) + " '" + scene->variantNames[i] + "'";
      return invalid("no material variant '" + variant + "': the file's variants are " + list);
    }
  }
  for (const VariantMapping& m : scene->variantMappings) {
    const int32_t mat = chosen >= 0 && size_t(chosen) < m.variantMaterial.size() && m.variantMaterial[chosen] != -2
                            ? m.variantMaterial[chosen] : m.defaultMaterial;
    for (uint32_t t = m.firstTriangle; t < m.endTriangle && t < scene->triangleMaterial.size(); ++t) scene->triangleMaterial[t] = mat;
  }
  scene->variant = chosen;
  return Status::success();
}

}  // namespace chairfit
