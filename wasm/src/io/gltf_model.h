// Reading a glTF 2.0 model safely, shared by the chair loader (gltf_loader) and the rigged-avatar
// importer: structural checks before tinygltf 2.7.0 sees the bytes, external buffers supplied in memory,
// node transforms, and bounds-checked accessor views (glTF 2.0 spec 3.6.2; tinygltf trusts offsets).
// Internal to the core: it exposes tinygltf types.
#pragma once
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#define TINYGLTF_NO_STB_IMAGE
#define TINYGLTF_NO_STB_IMAGE_WRITE
#define TINYGLTF_NO_EXTERNAL_IMAGE
#define TINYGLTF_NOEXCEPTION
#include <tiny_gltf.h>

#include <glm/glm.hpp>

#include "chairfit/io/gltf_loader.h"
#include "chairfit/core/status.h"

namespace chairfit {

// Parses a .glb or .gltf held in memory. Refuses, with one-line messages: empty or oversized input, a
// zip, text that is not glTF JSON, a truncated GLB or one whose header claims more than the limit, bad
// JSON, KHR_draco_mesh_compression / EXT_meshopt_compression (named), and a .gltf naming a buffer that
// `externals` lacks. Images are not loaded.
Status parseGltfModel(const uint8_t* data, size_t size, const ExternalFiles& externals, const LoadLimits& limits,
                      tinygltf::Model* model);

// True for the mesh-compression extensions that the core refuses.
bool isGeometryCompressionExtension(const std::string& ext);

// The triangles of one primitive as vertex-index triples (0-based within the primitive): its indices
// (unsigned integer scalars, each checked against `vertexCount`) or 0..vertexCount-1, turned from
// TRIANGLES, TRIANGLE_STRIP or TRIANGLE_FAN (glTF 2.0 spec 3.7.2.1) into a triangle list. `label` names
// the mesh in messages.
Status primitiveTriangles(const tinygltf::Model& model, const tinygltf::Primitive& prim, size_t vertexCount,
                          const std::string& label, std::vector<uint32_t>* triangles);

// A node's local transform: its matrix, or T * R * S (a zero quaternion counts as identity).
glm::mat4 nodeLocalMatrix(const tinygltf::Node& node);

// Bytes per component of a glTF component type; 0 for an unknown type.
int gltfComponentSize(int componentType);

// A bounds-checked view of an accessor's elements (normalised integers read as [0,1] or [-1,1]). A sparse
// accessor (glTF 2.0 spec 3.6.2.3) is expanded into `owned` (its base, or zeros, with the sparse values
// written over it) and the view points there.
struct AccessorView {
  const uint8_t* base = nullptr;
  size_t count = 0;
  size_t stride = 0;
  int components = 0;
  int componentType = 0;
  bool normalized = false;
  std::shared_ptr<const std::vector<uint8_t>> owned;  // the expanded elements of a sparse accessor

  double get(size_t i, int c) const;
};

// The most bytes a sparse accessor may expand to (its count times its element size): a sparse accessor
// without a bufferView holds no data of its own, so its count is not bounded by the file's size. The
// vertices of LoadLimits::maxTriangles (4 million) triangles as float VEC3 take 144 MB.
constexpr uint64_t kMaxSparseExpandedBytes = 256ull << 20;

// Checks accessor `index` against its bufferView and buffer and fills *out. `what` names it in messages
// ("POSITION of mesh 'seat'"). A sparse accessor's indices and values are checked the same way (their
// bufferViews and byte ranges, the sparse count at most the accessor's count, every index below it); an
// accessor without a bufferView reads as zeros (spec 3.6.2.3), with its sparse values if it has them.
// InvalidInput for anything out of bounds, naming the accessor; TooLarge for an accessor expanding past
// kMaxSparseExpandedBytes.
Status viewAccessor(const tinygltf::Model& model, int index, const std::string& what, AccessorView* out);

}  // namespace chairfit
