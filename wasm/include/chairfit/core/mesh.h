// Triangle meshes with per-triangle part labels: the common currency of the core.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include <glm/glm.hpp>

namespace chairfit {

// Semantic part of a chair. The JSON report groups them as seat / back / arm / other
// (headrest counts as back; footrest, leg, base, frame and casters as other).
enum class Part : uint8_t {
  Unknown = 0,
  Seat = 1,
  Back = 2,
  Arm = 3,
  Headrest = 4,
  Footrest = 5,
  Other = 6,  // legs, base, frame, casters, anything else
};

const char* partName(Part part);         // "seat", "back", "arm", "headrest", "footrest", "other", "unknown"
const char* partGroupName(Part part);    // "seat", "back", "arm" or "other"
bool parsePartName(const std::string& name, Part* out);  // exact names above (case-insensitive)

// An indexed triangle mesh in metres, glTF axes (Y up).
struct TriangleMesh {
  std::vector<glm::vec3> positions;
  std::vector<uint32_t> indices;  // 3 per triangle

  size_t triangleCount() const { return indices.size() / 3; }
  size_t vertexCount() const { return positions.size(); }
  glm::vec3 vertex(size_t tri, int corner) const { return positions[indices[tri * 3 + corner]]; }
  // Unnormalised normal (cross product); length is twice the area.
  glm::vec3 faceNormalScaled(size_t tri) const;
  float triangleArea(size_t tri) const;
  void append(const TriangleMesh& other);
};

// Axis-aligned bounding box.
struct Aabb {
  glm::vec3 min{1e30f};
  glm::vec3 max{-1e30f};
  void expand(const glm::vec3& p) { min = glm::min(min, p); max = glm::max(max, p); }
  bool empty() const { return min.x > max.x; }
  glm::vec3 size() const { return empty() ? glm::vec3(0) : max - min; }
  glm::vec3 centre() const { return (min + max) * 0.5f; }
};
Aabb boundsOf(const std::vector<glm::vec3>& points);

// A mesh whose triangles each carry a part label (Unknown until labelled or segmented).
struct LabelledMesh {
  TriangleMesh mesh;
  std::vector<Part> triangleParts;  // one per triangle
};

}  // namespace chairfit
