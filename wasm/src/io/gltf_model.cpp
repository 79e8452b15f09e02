// Reading a glTF model safely (gltf_model.h): structural checks before tinygltf (GLB header, zip, JSON,
// compressed meshes, missing buffers), external buffers from memory, node matrices, bounds-checked
// accessor views.
#include "io/gltf_model.h"

#include <algorithm>
#include <cctype>
#include <cstring>

#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtc/quaternion.hpp>
#include <nlohmann/json.hpp>

namespace chairfit {
namespace {

constexpr uint32_t kGlbMagic = 0x46546C67;  // "glTF"
constexpr uint32_t kChunkJson = 0x4E4F534A;

uint32_t readU32(const uint8_t* p) {
  return uint32_t(p[0]) | (uint32_t(p[1]) << 8) | (uint32_t(p[2]) << 16) | (uint32_t(p[3]) << 24);
}

std::string humanBytes(uint64_t n) {
  char buf[64];
  if (n >= (1ull << 30)) snprintf(buf, sizeof buf, "%.1f GB", double(n) / double(1ull << 30));
  else if (n >= (1ull << 20)) snprintf(buf, sizeof buf, "%.1f MB", double(n) / double(1ull << 20));
  else snprintf(buf, sizeof buf, "%llu bytes", static_cast<unsigned long long>(n));
  return buf;
}

Status invalid(const std::string& m) { return Status::error(StatusCode::InvalidInput, m); }

// Structural checks of the 12-byte GLB header and the JSON chunk header before tinygltf sees the bytes.
Status checkGlbHeader(const uint8_t* data, size_t size, const LoadLimits& limits) {
  if (size < 20) return invalid("truncated GLB: " + std::to_string(size) + " bytes, less than a GLB header");
  const uint32_t version = readU32(data + 4);
  const uint32_t length = readU32(data + 8);
  if (version != 2) return Status::error(StatusCode::Unsupported, "GLB version " + std::to_string(version) + " (only glTF 2.0 is supported)");
  if (length > limits.maxFileBytes)
    return Status::error(StatusCode::TooLarge, "GLB header claims " + humanBytes(length) + ", over the " +
                                                   humanBytes(limits.maxFileBytes) + " limit");
  if (length > size)
    return invalid("truncated GLB: header says " + humanBytes(length) + " but the file has " + humanBytes(size));
  const uint32_t jsonLength = readU32(data + 12);
  const uint32_t jsonType = readU32(data + 16);
  if (jsonType != kChunkJson) return invalid("GLB's first chunk is not JSON");
  if (uint64_t(jsonLength) + 20 > length) return invalid("truncated GLB: JSON chunk runs past the end of the file");
  return Status::success();
}

bool isZip(const uint8_t* data, size_t size) {
  return size >= 4 && data[0] == 'P' && data[1] == 'K' && (data[2] == 3 || data[2] == 5) && (data[3] == 4 || data[3] == 6);
}

// Counts the values of a JSON text without parsing it (one pass, strings skipped): every element and member
// after the first of its container follows a comma, and each container adds one. Stops counting at `cap`.
uint64_t countJsonValues(const char* text, size_t length, uint64_t cap) {
  uint64_t n = 1;
  bool inString = false;
  for (size_t i = 0; i < length && n <= cap; ++i) {
    const char c = text[i];
    if (inString) {
      if (c == '\\') ++i;
      else if (c == '"') inString = false;
    } else if (c == '"') {
      inString = true;
    } else if (c == ',' || c == '[' || c == '{') {
      ++n;
    }
  }
  return n;
}

// Checks JSON syntax with nlohmann (no-throw) so that the message can say where it broke; *out keeps the
// parsed document for the checks that follow.
Status checkJson(const char* text, size_t length, const LoadLimits& limits, nlohmann::json* out) {
  if (countJsonValues(text, length, limits.maxJsonValues) > limits.maxJsonValues)
    return Status::error(StatusCode::TooLarge, "the glTF JSON (" + humanBytes(length) + ") has more than " +
                                                   std::to_string(limits.maxJsonValues) + " values: refused before parsing");
  *out = nlohmann::json::parse(text, text + length, nullptr, false);
  if (out->is_discarded()) return invalid("bad JSON: the glTF text does not parse");
  if (!out->is_object()) return invalid("bad JSON: the glTF top level is not an object");
  if (!out->contains("asset")) return invalid("not glTF: the JSON has no \"asset\" object");
  return Status::success();
}

struct FsContext {
  const ExternalFiles* files;
};

std::string decodeUri(const std::string& s) {
  std::string out;
  for (size_t i = 0; i < s.size(); ++i) {
    if (s[i] == '%' && i + 2 < s.size() && std::isxdigit(static_cast<unsigned char>(s[i + 1])) &&
        std::isxdigit(static_cast<unsigned char>(s[i + 2]))) {
      out.push_back(static_cast<char>(std::stoi(s.substr(i + 1, 2), nullptr, 16)));
      i += 2;
    } else {
      out.push_back(s[i]);
    }
  }
  return out;
}

const std::vector<uint8_t>* findExternal(const ExternalFiles& files, const std::string& uri) {
  auto it = files.find(uri);
  if (it == files.end()) it = files.find(decodeUri(uri));
  if (it == files.end()) {
    // Also accept the bare file name (a browser drop has no folders).
    const std::string name = uri.substr(uri.find_last_of("/\\") + 1);
    it = files.find(name);
    if (it == files.end()) it = files.find(decodeUri(name));
  }
  return it == files.end() ? nullptr : &it->second;
}

bool fsFileExists(const std::string& path, void* user) {
  return findExternal(*static_cast<FsContext*>(user)->files, path) != nullptr;
}
std::string fsExpand(const std::string& path, void*) { return path; }
bool fsRead(std::vector<unsigned char>* out, std::string* err, const std::string& path, void* user) {
  const auto* file = findExternal(*static_cast<FsContext*>(user)->files, path);
  if (!file) {
    if (err) *err += "missing external file '" + path + "'";
    return false;
  }
  out->assign(file->begin(), file->end());
  return true;
}
bool fsWrite(std::string*, const std::string&, const std::vector<unsigned char>&, void*) { return false; }

// Images are irrelevant to geometry: accept them unread.
bool ignoreImage(tinygltf::Image*, const int, std::string*, std::string*, int, int, const unsigned char*, int, void*) {
  return true;
}

std::string firstLine(const std::string& s) {
  std::string t = s.substr(0, s.find('\n'));
  while (!t.empty() && (t.back() == '\r' || t.back() == ' ')) t.pop_back();
  return t;
}



double readComponent(const uint8_t* p, int type, bool normalized) {
  switch (type) {
    case TINYGLTF_COMPONENT_TYPE_BYTE: { int8_t v; std::memcpy(&v, p, 1); return normalized ? std::max(v / 127.0, -1.0) : v; }
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE: { uint8_t v = *p; return normalized ? v / 255.0 : v; }
    case TINYGLTF_COMPONENT_TYPE_SHORT: { int16_t v; std::memcpy(&v, p, 2); return normalized ? std::max(v / 32767.0, -1.0) : v; }
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: { uint16_t v; std::memcpy(&v, p, 2); return normalized ? v / 65535.0 : v; }
    case TINYGLTF_COMPONENT_TYPE_INT: { int32_t v; std::memcpy(&v, p, 4); return v; }
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT: { uint32_t v; std::memcpy(&v, p, 4); return v; }
    case TINYGLTF_COMPONENT_TYPE_FLOAT: { float v; std::memcpy(&v, p, 4); return v; }
    case TINYGLTF_COMPONENT_TYPE_DOUBLE: { double v; std::memcpy(&v, p, 8); return v; }
  }
  return 0;
}

}  // namespace

int gltfComponentSize(int componentType) {
  switch (componentType) {
    case TINYGLTF_COMPONENT_TYPE_BYTE:
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE: return 1;
    case TINYGLTF_COMPONENT_TYPE_SHORT:
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: return 2;
    case TINYGLTF_COMPONENT_TYPE_INT:
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT:
    case TINYGLTF_COMPONENT_TYPE_FLOAT: return 4;
    case TINYGLTF_COMPONENT_TYPE_DOUBLE: return 8;
  }
  return 0;
}

double AccessorView::get(size_t i, int c) const {
  return readComponent(base + i * stride + size_t(c) * gltfComponentSize(componentType), componentType, normalized);
}

Status viewAccessor(const tinygltf::Model& model, int index, const std::string& what, AccessorView* out) {
  if (index < 0 || index >= static_cast<int>(model.accessors.size()))
    return invalid(what + " refers to accessor " + std::to_string(index) + ", which does not exist");
  const auto& acc = model.accessors[index];
  const std::string name = "accessor " + std::to_string(index) + " (" + what + ")";
  if (acc.sparse.isSparse) return Status::error(StatusCode::Unsupported, name + " is sparse, which is not supported");
  const int compSize = gltfComponentSize(acc.componentType);
  const int comps = tinygltf::GetNumComponentsInType(static_cast<uint32_t>(acc.type));
  if (compSize == 0 || comps <= 0) return invalid(name + " has an unknown component type");
  out->count = acc.count;
  out->components = comps;
  out->componentType = acc.componentType;
  out->normalized = acc.normalized;
  if (acc.count == 0) { out->base = nullptr; out->stride = 0; return Status::success(); }
  if (acc.bufferView < 0) return Status::error(StatusCode::Unsupported, name + " has no bufferView (all zeros), which is not supported");
  if (acc.bufferView >= static_cast<int>(model.bufferViews.size()))
    return invalid(name + " refers to bufferView " + std::to_string(acc.bufferView) + ", which does not exist");
  const auto& bv = model.bufferViews[acc.bufferView];
  if (bv.buffer < 0 || bv.buffer >= static_cast<int>(model.buffers.size()))
    return invalid("bufferView " + std::to_string(acc.bufferView) + " refers to a buffer that does not exist");
  const auto& buffer = model.buffers[bv.buffer].data;
  const uint64_t elemSize = uint64_t(compSize) * comps;
  const uint64_t stride = bv.byteStride ? bv.byteStride : elemSize;
  if (stride < elemSize) return invalid(name + ": byteStride " + std::to_string(stride) + " is smaller than an element");
  if (uint64_t(bv.byteOffset) + bv.byteLength > buffer.size())
    return invalid("bufferView " + std::to_string(acc.bufferView) + " runs past the end of its buffer (" +
                   std::to_string(uint64_t(bv.byteOffset) + bv.byteLength) + " > " + std::to_string(buffer.size()) + " bytes)");
  const uint64_t need = uint64_t(acc.byteOffset) + stride * (uint64_t(acc.count) - 1) + elemSize;
  if (need > bv.byteLength)
    return invalid(name + " is larger than its bufferView: needs " + std::to_string(need) + " bytes, has " +
                   std::to_string(bv.byteLength));
  out->base = buffer.data() + bv.byteOffset + acc.byteOffset;
  out->stride = static_cast<size_t>(stride);
  return Status::success();
}

bool isGeometryCompressionExtension(const std::string& ext) {
  return ext == "KHR_draco_mesh_compression" || ext == "EXT_meshopt_compression" || ext == "KHR_meshopt_compression";
}

glm::mat4 nodeLocalMatrix(const tinygltf::Node& node) {
  if (node.matrix.size() == 16) {
    glm::mat4 m(1.0f);
    for (int c = 0; c < 4; ++c)
      for (int r = 0; r < 4; ++r) m[c][r] = static_cast<float>(node.matrix[c * 4 + r]);
    return m;
  }
  glm::mat4 t(1.0f), r(1.0f), s(1.0f);
  if (node.translation.size() == 3)
    t = glm::translate(glm::mat4(1.0f), glm::vec3(node.translation[0], node.translation[1], node.translation[2]));
  if (node.rotation.size() == 4) {
    glm::quat q(static_cast<float>(node.rotation[3]), static_cast<float>(node.rotation[0]),
                static_cast<float>(node.rotation[1]), static_cast<float>(node.rotation[2]));
    const float len = glm::length(q);
    if (len > 1e-8f) r = glm::mat4_cast(q / len);
  }
  if (node.scale.size() == 3)
    s = glm::scale(glm::mat4(1.0f), glm::vec3(node.scale[0], node.scale[1], node.scale[2]));
  return t * r * s;
}


std::string uriProblem(const std::string& uri) {
  if (uri.empty()) return "is empty";
  auto lower = [](std::string t) { for (auto& c : t) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c))); return t; };
  if (lower(uri.substr(0, 5)) == "data:") return "";
  auto absolute = [](const std::string& t) {
    return (!t.empty() && (t[0] == '/' || t[0] == '\\')) ||
           (t.size() >= 3 && std::isalpha(static_cast<unsigned char>(t[0])) && t[1] == ':' && (t[2] == '/' || t[2] == '\\'));
  };
  if (absolute(uri)) return "is an absolute path";
  // RFC 3986 scheme: a letter, then letters, digits, '+', '-' or '.', then ':'.
  size_t i = 0;
  if (std::isalpha(static_cast<unsigned char>(uri[0]))) {
    while (i < uri.size() && (std::isalnum(static_cast<unsigned char>(uri[i])) || uri[i] == '+' || uri[i] == '-' || uri[i] == '.')) ++i;
    if (i < uri.size() && uri[i] == ':') return "is a URL (chairfit never fetches)";
  }
  const std::string decoded = decodeUri(uri);
  if (decoded.find('\0') != std::string::npos) return "contains a NUL byte";
  if (absolute(decoded)) return "is an absolute path";
  size_t start = 0;
  while (start <= decoded.size()) {
    size_t end = decoded.find_first_of("/\\", start);
    if (end == std::string::npos) end = decoded.size();
    if (decoded.compare(start, end - start, "..") == 0 && end - start == 2) return "climbs out of the model's folder ('..')";
    start = end + 1;
  }
  return "";
}

std::vector<std::string> externalBufferUris(const uint8_t* data, size_t size) {
  std::vector<std::string> uris;
  if (size >= 4 && readU32(data) == kGlbMagic) return uris;
  auto j = nlohmann::json::parse(reinterpret_cast<const char*>(data), reinterpret_cast<const char*>(data) + size, nullptr, false);
  if (j.is_discarded() || !j.is_object() || !j.contains("buffers") || !j["buffers"].is_array()) return uris;
  for (const auto& b : j["buffers"]) {
    if (b.is_object() && b.contains("uri") && b["uri"].is_string()) {
      const std::string uri = b["uri"].get<std::string>();
      if (uri.rfind("data:", 0) != 0) uris.push_back(uri);
    }
  }
  return uris;
}

Status parseGltfModel(const uint8_t* data, size_t size, const ExternalFiles& externals, const LoadLimits& limits,
                      tinygltf::Model* model) {
  if (size == 0) return invalid("empty file");
  if (size > limits.maxFileBytes)
    return Status::error(StatusCode::TooLarge, "file is " + humanBytes(size) + ", over the " + humanBytes(limits.maxFileBytes) + " limit");
  if (isZip(data, size)) return invalid("a zip archive, not glTF: unzip it and give the .glb or .gltf inside");

  const bool glb = size >= 4 && readU32(data) == kGlbMagic;
  // The JSON is read where it lies (no copy: a large file costs its own size once).
  const char* jsonText = reinterpret_cast<const char*>(data);
  size_t jsonLength = size;
  if (glb) {
    Status s = checkGlbHeader(data, size, limits);
    if (!s.ok()) return s;
    jsonText = reinterpret_cast<const char*>(data + 20);
    jsonLength = readU32(data + 12);
  } else {
    size_t i = 0;
    if (size >= 3 && data[0] == 0xEF && data[1] == 0xBB && data[2] == 0xBF) i = 3;  // UTF-8 BOM
    while (i < size && std::isspace(data[i])) ++i;
    if (i == size || data[i] != '{') return invalid("not a glTF file: neither GLB (no 'glTF' magic) nor JSON");
  }
  nlohmann::json j;
  Status s = checkJson(jsonText, jsonLength, limits, &j);
  if (!s.ok()) return s;

  // Refuse compressed geometry up front, naming the extension; then URIs that leave the model's folder.
  {
    for (const char* key : {"extensionsRequired", "extensionsUsed"}) {
      if (j.contains(key) && j[key].is_array()) {
        for (const auto& e : j[key]) {
          if (!e.is_string()) continue;
          const std::string ext = e.get<std::string>();
          if (isGeometryCompressionExtension(ext))
            return Status::error(StatusCode::Unsupported, "needs " + ext + ", which is not supported: export the model without mesh compression");
        }
      }
    }
    for (const char* list : {"buffers", "images"}) {
      if (!j.contains(list) || !j[list].is_array()) continue;
      for (size_t i = 0; i < j[list].size(); ++i) {
        const auto& b = j[list][i];
        if (!b.is_object() || !b.contains("uri") || !b["uri"].is_string()) continue;
        const std::string uri = b["uri"].get<std::string>();
        const std::string problem = uriProblem(uri);
        if (!problem.empty())
          return invalid(std::string(list[0] == 'b' ? "buffer " : "image ") + std::to_string(i) + " URI '" + uri.substr(0, 80) + "' " +
                         problem + ": refused (only files beside the model, or data: URIs)");
      }
    }
    if (j.contains("buffers") && j["buffers"].is_array()) {
      for (const auto& b : j["buffers"]) {
        if (!b.is_object() || !b.contains("uri") || !b["uri"].is_string()) continue;
        const std::string uri = b["uri"].get<std::string>();
        if (uri.rfind("data:", 0) != 0 && !findExternal(externals, uri))
          return invalid("missing buffer file '" + uri + "' named by the .gltf");
      }
    }
    j = nlohmann::json();  // free the document before tinygltf parses its own
  }

  tinygltf::TinyGLTF loader;
  FsContext ctx{&externals};
  loader.SetFsCallbacks(tinygltf::FsCallbacks{&fsFileExists, &fsExpand, &fsRead, &fsWrite, &ctx});
  loader.SetImageLoader(&ignoreImage, nullptr);
  std::string err, warn;
  bool ok = glb ? loader.LoadBinaryFromMemory(model, &err, &warn, data, static_cast<unsigned int>(size), "")
                : loader.LoadASCIIFromString(model, &err, &warn, jsonText, static_cast<unsigned int>(jsonLength), "");
  if (!ok) return invalid("glTF parse error: " + (err.empty() ? std::string("unknown") : firstLine(err)));

  return Status::success();
}

Status primitiveTriangles(const tinygltf::Model& model, const tinygltf::Primitive& prim, size_t vertexCount,
                          const std::string& label, std::vector<uint32_t>* triangles) {
  std::vector<uint32_t> idx;
  if (prim.indices >= 0) {
    AccessorView iv;
    Status s = viewAccessor(model, prim.indices, "indices of " + label, &iv);
    if (!s.ok()) return s;
    if (iv.components != 1 || (iv.componentType != TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE &&
                               iv.componentType != TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT &&
                               iv.componentType != TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT))
      return invalid("indices of " + label + " are not unsigned integer scalars");
    idx.resize(iv.count);
    for (size_t i = 0; i < iv.count; ++i) {
      const double v = iv.get(i, 0);
      if (v >= static_cast<double>(vertexCount))
        return invalid("index out of range in " + label + ": index " + std::to_string(static_cast<uint64_t>(v)) + " but only " +
                       std::to_string(vertexCount) + " vertices");
      idx[i] = static_cast<uint32_t>(v);
    }
  } else {
    idx.resize(vertexCount);
    for (size_t i = 0; i < vertexCount; ++i) idx[i] = static_cast<uint32_t>(i);
  }
  const int mode = prim.mode < 0 ? TINYGLTF_MODE_TRIANGLES : prim.mode;
  std::vector<uint32_t>& tris = *triangles;
  tris.clear();
  if (mode == TINYGLTF_MODE_TRIANGLES) {
    idx.resize((idx.size() / 3) * 3);
    tris = std::move(idx);  // no second copy of a large index list
  } else if (mode == TINYGLTF_MODE_TRIANGLE_STRIP) {
    for (size_t i = 2; i < idx.size(); ++i) {
      if (i % 2 == 0) tris.insert(tris.end(), {idx[i - 2], idx[i - 1], idx[i]});
      else tris.insert(tris.end(), {idx[i - 1], idx[i - 2], idx[i]});
    }
  } else if (mode == TINYGLTF_MODE_TRIANGLE_FAN) {
    for (size_t i = 2; i < idx.size(); ++i) tris.insert(tris.end(), {idx[0], idx[i - 1], idx[i]});
  } else {
    return Status::error(StatusCode::Unsupported, label + ": primitive mode " + std::to_string(mode) + " has no triangles");
  }
  return Status::success();
}

}  // namespace chairfit
