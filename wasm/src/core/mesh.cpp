#include "chairfit/core/mesh.h"
#include "chairfit/core/status.h"

#include <algorithm>
#include <cctype>

namespace chairfit {

const char* statusCodeName(StatusCode code) {
  switch (code) {
    case StatusCode::Ok: return "ok";
    case StatusCode::InvalidInput: return "invalid-input";
    case StatusCode::Unsupported: return "unsupported";
    case StatusCode::NoSeat: return "no-seat";
    case StatusCode::TooLarge: return "too-large";
    case StatusCode::SuspectScale: return "suspect-scale";
  }
  return "unknown";
}

const char* partName(Part part) {
  switch (part) {
    case Part::Seat: return "seat";
    case Part::Back: return "back";
    case Part::Arm: return "arm";
    case Part::Headrest: return "headrest";
    case Part::Footrest: return "footrest";
    case Part::Other: return "other";
    case Part::Unknown: break;
  }
  return "unknown";
}

const char* partGroupName(Part part) {
  switch (part) {
    case Part::Seat: return "seat";
    case Part::Back:
    case Part::Headrest: return "back";
    case Part::Arm: return "arm";
    default: return "other";
  }
}

bool parsePartName(const std::string& name, Part* out) {
  std::string s;
  for (char c : name) s.push_back(static_cast<char>(std::tolower(static_cast<unsigned char>(c))));
  static const std::pair<const char*, Part> table[] = {
      {"seat", Part::Seat}, {"back", Part::Back}, {"arm", Part::Arm}, {"headrest", Part::Headrest},
      {"footrest", Part::Footrest}, {"other", Part::Other}};
  for (const auto& [n, p] : table) {
    if (s == n) { *out = p; return true; }
  }
  return false;
}

glm::vec3 TriangleMesh::faceNormalScaled(size_t tri) const {
  const glm::vec3 a = vertex(tri, 0), b = vertex(tri, 1), c = vertex(tri, 2);
  return glm::cross(b - a, c - a);
}

float TriangleMesh::triangleArea(size_t tri) const { return 0.5f * glm::length(faceNormalScaled(tri)); }

void TriangleMesh::append(const TriangleMesh& other) {
  const uint32_t base = static_cast<uint32_t>(positions.size());
  positions.insert(positions.end(), other.positions.begin(), other.positions.end());
  indices.reserve(indices.size() + other.indices.size());
  for (uint32_t i : other.indices) indices.push_back(base + i);
}

Aabb boundsOf(const std::vector<glm::vec3>& points) {
  Aabb box;
  for (const auto& p : points) box.expand(p);
  return box;
}

}  // namespace chairfit
