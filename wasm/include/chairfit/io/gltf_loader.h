// glTF 2.0 / GLB loading into world-space triangles (tinygltf 2.7.0).
// Walks the whole scene graph (TRS and matrix transforms), reads every triangle primitive (TRIANGLES,
// TRIANGLE_STRIP, TRIANGLE_FAN; indexed or not; float, normalised-integer and quantised positions), keeps
// which node, mesh and material each triangle came from, and validates everything a hostile or broken
// file can get wrong (truncated or oversized GLB, bad JSON, out-of-range accessors and indices, NaN,
// node cycles) so that callers always get either a usable scene or one clear message.
#pragma once
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include <glm/glm.hpp>

#include "chairfit/core/mesh.h"
#include "chairfit/core/status.h"

namespace chairfit {

// Files a .gltf refers to (buffers), keyed by the URI exactly as written in the file.
using ExternalFiles = std::map<std::string, std::vector<uint8_t>>;

struct LoadLimits {
  uint64_t maxFileBytes = 512ull << 20;   // refuse inputs (and GLB headers claiming) more than this
  uint64_t maxTriangles = 4'000'000;      // refuse scenes with more triangles than this
  int maxNodeDepth = 256;                 // deeper hierarchies are treated as malformed
  // Refuse a glTF JSON with more values (numbers, strings, arrays, objects) than this before parsing it:
  // a parsed value costs about 40-80 bytes, so a 150 MB JSON of small values would need several GB. Real
  // models keep their bulk in buffers: a chair's JSON holds thousands of values, a 50,000-node scene about
  // a million.
  uint64_t maxJsonValues = 2'000'000;
};

// The OMI_seat node extension (omigroup/gltf-extensions, extensions/2.0/OMI_seat), in world space.
struct OmiSeat {
  glm::vec3 back{0};   // position limit of the sitter's back/hips
  glm::vec3 knee{0};   // base position of the knees (front of the seat)
  glm::vec3 foot{0};   // position limit of the feet
  float angle_rad = 1.5707963f;  // spine to back-knee line
  int node = -1;
};

struct SceneNode {
  std::string name;
  std::string meshName;
  int parent = -1;
  Part extrasPart = Part::Unknown;  // from node or mesh extras {"chairfit": {"part": ...}}
};

struct LoadedScene {
  TriangleMesh mesh;                      // world space, metres, Y up, zero-area triangles removed
  std::vector<uint32_t> triangleNode;     // per triangle: index into nodes
  std::vector<int32_t> triangleMaterial;  // per triangle: index into materialNames, -1 = none
  std::vector<SceneNode> nodes;
  std::vector<std::string> materialNames;
  std::vector<OmiSeat> omiSeats;
  std::vector<std::string> extensionsUsed;
  std::vector<std::string> warnings;      // non-fatal oddities, machine-readable-ish ("skipped 3 zero-area triangles")
  std::string generator;                  // asset.generator
};

// Loads a .glb or .gltf held in memory. `fileName` is used in messages only.
Status loadGltf(const uint8_t* data, size_t size, const ExternalFiles& externals, const LoadLimits& limits,
                LoadedScene* out);

// Why a buffer or image URI may not be followed, or "" when it names a file inside the model's own folder
// (or is a data: URI): a URL (any other scheme: chairfit never fetches), an absolute path, or a '..'
// segment, also percent-encoded. The loader refuses such files; callers reading external files use this
// to decide what to read.
std::string uriProblem(const std::string& uri);

// URIs of the external (non data:) buffers a .gltf JSON names, so a caller can supply them.
// Returns an empty list for GLB or unparsable input.
std::vector<std::string> externalBufferUris(const uint8_t* data, size_t size);

}  // namespace chairfit
