// OBJ and PLY readers and an OBJ writer (mesh_io.h).
// Formats: Wavefront OBJ as in the "Advanced Visualizer" appendix B1 (vertex data and `f` elements only);
// PLY as in Greg Turk's "The PLY Polygon File Format" (1994), including the binary byte orders.
// Everything read from the file is treated as hostile: numbers are parsed from bounded tokens, counts are
// checked against the limits and against the bytes left before anything is allocated, and indices are
// range-checked after the last vertex is known.
#include "chairfit/io/mesh_io.h"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string_view>
#include <vector>

namespace chairfit {
namespace {

Status invalid(std::string m) { return Status::error(StatusCode::InvalidInput, std::move(m)); }
Status tooLarge(std::string m) { return Status::error(StatusCode::TooLarge, std::move(m)); }

bool isSpace(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\f' || c == '\v'; }

// Next whitespace-separated token of `line` from `*pos`; empty at the end.
std::string_view nextToken(std::string_view line, size_t* pos) {
  size_t i = *pos;
  while (i < line.size() && isSpace(line[i])) ++i;
  size_t j = i;
  while (j < line.size() && !isSpace(line[j])) ++j;
  *pos = j;
  return line.substr(i, j - i);
}

// A whole token as a finite double (strtod in the "C" locale; the core never calls setlocale).
bool parseDouble(std::string_view tok, double* out) {
  char buf[96];
  if (tok.empty() || tok.size() >= sizeof(buf)) return false;
  std::memcpy(buf, tok.data(), tok.size());
  buf[tok.size()] = 0;
  char* end = nullptr;
  const double v = std::strtod(buf, &end);
  if (end != buf + tok.size() || !std::isfinite(v)) return false;
  *out = v;
  return true;
}

// A whole token (or its prefix up to `stop`) as a signed 64-bit integer without overflow.
bool parseInt(std::string_view tok, int64_t* out, size_t* used = nullptr) {
  size_t i = 0;
  bool neg = false;
  if (i < tok.size() && (tok[i] == '-' || tok[i] == '+')) neg = tok[i++] == '-';
  const size_t digits0 = i;
  int64_t v = 0;
  while (i < tok.size() && tok[i] >= '0' && tok[i] <= '9') {
    if (v > (INT64_MAX - 9) / 10) return false;
    v = v * 10 + (tok[i] - '0');
    ++i;
  }
  if (i == digits0) return false;
  if (used) *used = i;
  else if (i != tok.size()) return false;
  *out = neg ? -v : v;
  return true;
}

std::string lineRef(size_t line) { return " (line " + std::to_string(line) + ")"; }

// Shortens a token for a message.
std::string quoted(std::string_view tok) {
  std::string s(tok.substr(0, 24));
  for (char& c : s)
    if (static_cast<unsigned char>(c) < 32 || static_cast<unsigned char>(c) > 126) c = '?';
  return "'" + s + (tok.size() > 24 ? "...'" : "'");
}

// Appends a fan triangulation of `poly` (indices already 0-based and validated later).
void fan(const std::vector<uint32_t>& poly, std::vector<uint32_t>* indices) {
  for (size_t k = 1; k + 1 < poly.size(); ++k) {
    indices->push_back(poly[0]);
    indices->push_back(poly[k]);
    indices->push_back(poly[k + 1]);
  }
}

Status checkIndices(const TriangleMesh& mesh, const char* what) {
  const size_t n = mesh.positions.size();
  for (size_t i = 0; i < mesh.indices.size(); ++i)
    if (mesh.indices[i] >= n)
      return invalid(std::string(what) + ": face " + std::to_string(i / 3) + " uses vertex " +
                     std::to_string(mesh.indices[i] + 1ull) + " but there are only " + std::to_string(n));
  return Status::success();
}

// ---------------------------------------------------------------------------------------------- OBJ

Status parseObjLine(std::string_view line, size_t lineNo, const MeshReadLimits& limits, TriangleMesh* mesh,
                    std::vector<uint32_t>* poly) {
  size_t pos = 0;
  const std::string_view key = nextToken(line, &pos);
  if (key.empty() || key[0] == '#') return Status::success();
  if (key == "v") {
    double xyz[3];
    for (double& c : xyz) {
      const std::string_view tok = nextToken(line, &pos);
      if (tok.empty()) return invalid("OBJ: vertex with fewer than 3 coordinates" + lineRef(lineNo));
      if (!parseDouble(tok, &c)) return invalid("OBJ: bad coordinate " + quoted(tok) + lineRef(lineNo));
      if (std::fabs(c) > 3e38) return invalid("OBJ: coordinate out of float range" + lineRef(lineNo));
    }
    if (mesh->positions.size() >= limits.maxVertices)
      return tooLarge("OBJ: more than " + std::to_string(limits.maxVertices) + " vertices");
    mesh->positions.emplace_back(float(xyz[0]), float(xyz[1]), float(xyz[2]));
    return Status::success();
  }
  if (key == "f") {
    poly->clear();
    const int64_t nv = int64_t(mesh->positions.size());
    for (std::string_view tok = nextToken(line, &pos); !tok.empty(); tok = nextToken(line, &pos)) {
      int64_t idx = 0;
      size_t used = 0;
      if (!parseInt(tok, &idx, &used) || (used < tok.size() && tok[used] != '/'))
        return invalid("OBJ: bad face index " + quoted(tok) + lineRef(lineNo));
      if (idx == 0) return invalid("OBJ: face index 0 (indices start at 1)" + lineRef(lineNo));
      if (idx < 0) {
        idx += nv;  // relative to the vertices read so far
        if (idx < 0) return invalid("OBJ: relative face index before the first vertex" + lineRef(lineNo));
      } else {
        idx -= 1;  // forward references are checked once all vertices are known
        if (idx >= int64_t(limits.maxVertices))
          return invalid("OBJ: face index " + quoted(tok) + " out of range" + lineRef(lineNo));
      }
      if (poly->size() >= limits.maxPolygonVertices)
        return invalid("OBJ: face with more than " + std::to_string(limits.maxPolygonVertices) + " corners" +
                       lineRef(lineNo));
      poly->push_back(uint32_t(idx));
    }
    if (poly->size() < 3) return invalid("OBJ: face with fewer than 3 corners" + lineRef(lineNo));
    if (mesh->triangleCount() + poly->size() - 2 > limits.maxTriangles)
      return tooLarge("OBJ: more than " + std::to_string(limits.maxTriangles) + " triangles");
    fan(*poly, &mesh->indices);
    return Status::success();
  }
  // vt, vn, vp, o, g, s, usemtl, mtllib, l, p, curves ...: not geometry we use.
  return Status::success();
}

// ---------------------------------------------------------------------------------------------- PLY

enum class PlyType { Invalid, I8, U8, I16, U16, I32, U32, F32, F64 };

PlyType plyType(std::string_view s) {
  if (s == "char" || s == "int8") return PlyType::I8;
  if (s == "uchar" || s == "uint8") return PlyType::U8;
  if (s == "short" || s == "int16") return PlyType::I16;
  if (s == "ushort" || s == "uint16") return PlyType::U16;
  if (s == "int" || s == "int32") return PlyType::I32;
  if (s == "uint" || s == "uint32") return PlyType::U32;
  if (s == "float" || s == "float32") return PlyType::F32;
  if (s == "double" || s == "float64") return PlyType::F64;
  return PlyType::Invalid;
}

size_t plySize(PlyType t) {
  switch (t) {
    case PlyType::I8: case PlyType::U8: return 1;
    case PlyType::I16: case PlyType::U16: return 2;
    case PlyType::I32: case PlyType::U32: case PlyType::F32: return 4;
    case PlyType::F64: return 8;
    default: return 0;
  }
}

bool plyIsInteger(PlyType t) { return t != PlyType::F32 && t != PlyType::F64; }

struct PlyProperty {
  std::string name;
  bool isList = false;
  PlyType countType = PlyType::Invalid;
  PlyType type = PlyType::Invalid;
};

struct PlyElement {
  std::string name;
  uint64_t count = 0;
  std::vector<PlyProperty> props;
};

enum class PlyFormat { Ascii, LittleEndian, BigEndian };

// Reads binary values with bounds checks.
struct BinaryCursor {
  const uint8_t* p;
  const uint8_t* end;
  bool bigEndian;

  bool read(PlyType t, double* out) {
    const size_t n = plySize(t);
    if (size_t(end - p) < n) return false;
    uint8_t b[8];
    for (size_t i = 0; i < n; ++i) b[i] = bigEndian ? p[n - 1 - i] : p[i];
    p += n;
    switch (t) {
      case PlyType::I8: *out = double(int8_t(b[0])); break;
      case PlyType::U8: *out = double(b[0]); break;
      case PlyType::I16: { int16_t v; std::memcpy(&v, b, 2); *out = v; break; }
      case PlyType::U16: { uint16_t v; std::memcpy(&v, b, 2); *out = v; break; }
      case PlyType::I32: { int32_t v; std::memcpy(&v, b, 4); *out = v; break; }
      case PlyType::U32: { uint32_t v; std::memcpy(&v, b, 4); *out = v; break; }
      case PlyType::F32: { float v; std::memcpy(&v, b, 4); *out = v; break; }
      case PlyType::F64: { double v; std::memcpy(&v, b, 8); *out = v; break; }
      default: return false;
    }
    return true;
  }
};

// Reads ASCII values token by token.
struct AsciiCursor {
  const char* p;
  const char* end;

  bool read(PlyType t, double* out) {
    while (p < end && (isSpace(*p) || *p == '\n')) ++p;
    const char* s = p;
    while (p < end && !isSpace(*p) && *p != '\n') ++p;
    const std::string_view tok(s, size_t(p - s));
    if (tok.empty()) return false;
    if (plyIsInteger(t)) {
      int64_t v;
      if (!parseInt(tok, &v)) return false;
      *out = double(v);
      return true;
    }
    return parseDouble(tok, out);
  }
};

template <typename Cursor>
Status readPlyBody(Cursor cur, const std::vector<PlyElement>& elements, const MeshReadLimits& limits,
                   TriangleMesh* mesh) {
  std::vector<uint32_t> poly;
  for (const PlyElement& el : elements) {
    const bool isVertex = el.name == "vertex";
    const bool isFace = el.name == "face";
    int ix = -1, iy = -1, iz = -1, iface = -1;
    for (size_t k = 0; k < el.props.size(); ++k) {
      const PlyProperty& pr = el.props[k];
      if (isVertex && !pr.isList) {
        if (pr.name == "x") ix = int(k);
        if (pr.name == "y") iy = int(k);
        if (pr.name == "z") iz = int(k);
      }
      if (isFace && pr.isList && (pr.name == "vertex_indices" || pr.name == "vertex_index")) iface = int(k);
    }
    if (isVertex && (ix < 0 || iy < 0 || iz < 0)) return invalid("PLY: vertex element without x, y and z");
    if (isFace && iface >= 0 && !plyIsInteger(el.props[size_t(iface)].type))
      return invalid("PLY: face vertex indices are not integers");
    if (isVertex) mesh->positions.reserve(size_t(el.count));
    for (uint64_t item = 0; item < el.count; ++item) {
      double xyz[3] = {0, 0, 0};
      for (size_t k = 0; k < el.props.size(); ++k) {
        const PlyProperty& pr = el.props[k];
        if (!pr.isList) {
          double v;
          if (!cur.read(pr.type, &v))
            return invalid("PLY: data ends or is malformed in " + el.name + " " + std::to_string(item) + " of " +
                           std::to_string(el.count));
          if (int(k) == ix) xyz[0] = v;
          if (int(k) == iy) xyz[1] = v;
          if (int(k) == iz) xyz[2] = v;
          continue;
        }
        double countD;
        if (!cur.read(pr.countType, &countD))
          return invalid("PLY: data ends or is malformed in " + el.name + " " + std::to_string(item) + " of " +
                         std::to_string(el.count));
        if (countD < 0 || countD > 1e9) return invalid("PLY: negative or huge list length in " + el.name);
        const uint64_t count = uint64_t(countD);
        const bool wanted = int(k) == iface;
        if (wanted && count > limits.maxPolygonVertices)
          return invalid("PLY: face " + std::to_string(item) + " with " + std::to_string(count) + " corners");
        if (wanted) poly.clear();
        for (uint64_t c = 0; c < count; ++c) {
          double v;
          if (!cur.read(pr.type, &v))
            return invalid("PLY: data ends or is malformed in " + el.name + " " + std::to_string(item) + " of " +
                           std::to_string(el.count));
          if (wanted) {
            if (v < 0 || v >= double(limits.maxVertices))
              return invalid("PLY: face " + std::to_string(item) + " has vertex index " + std::to_string(int64_t(v)) +
                             " out of range");
            poly.push_back(uint32_t(v));
          }
        }
        if (wanted) {
          if (poly.size() < 3) return invalid("PLY: face " + std::to_string(item) + " with fewer than 3 corners");
          if (mesh->triangleCount() + poly.size() - 2 > limits.maxTriangles)
            return tooLarge("PLY: more than " + std::to_string(limits.maxTriangles) + " triangles");
          fan(poly, &mesh->indices);
        }
      }
      if (isVertex) {
        for (double c : xyz)
          if (!std::isfinite(c) || std::fabs(c) > 3e38)
            return invalid("PLY: vertex " + std::to_string(item) + " has a NaN, infinite or huge coordinate");
        mesh->positions.emplace_back(float(xyz[0]), float(xyz[1]), float(xyz[2]));
      }
    }
  }
  return Status::success();
}

}  // namespace

Status readObj(const uint8_t* data, size_t size, TriangleMesh* out, const MeshReadLimits& limits) {
  if (!out) return invalid("OBJ: no output mesh");
  *out = TriangleMesh{};
  if (size > limits.maxFileBytes)
    return tooLarge("OBJ: file of " + std::to_string(size) + " bytes is over the limit of " +
                    std::to_string(limits.maxFileBytes));
  if (!data || size == 0) return invalid("OBJ: empty file");
  for (size_t i = 0; i < size && i < 4096; ++i)
    if (data[i] == 0) return invalid("OBJ: binary data, not an OBJ text file");
  const char* text = reinterpret_cast<const char*>(data);
  TriangleMesh mesh;
  std::vector<uint32_t> poly;
  std::string joined;  // a line continued with a trailing backslash
  size_t lineNo = 0, start = 0;
  while (start < size) {
    size_t end = start;
    while (end < size && text[end] != '\n') ++end;
    ++lineNo;
    std::string_view line(text + start, end - start);
    start = end + 1;
    while (!line.empty() && (line.back() == '\r' || line.back() == ' ' || line.back() == '\t')) line.remove_suffix(1);
    if (!line.empty() && line.back() == '\\') {
      joined.append(line.data(), line.size() - 1);
      joined.push_back(' ');
      if (joined.size() > (1u << 20)) return invalid("OBJ: continued line longer than 1 MB" + lineRef(lineNo));
      continue;
    }
    Status s;
    if (!joined.empty()) {
      joined.append(line.data(), line.size());
      s = parseObjLine(joined, lineNo, limits, &mesh, &poly);
      joined.clear();
    } else {
      s = parseObjLine(line, lineNo, limits, &mesh, &poly);
    }
    if (!s.ok()) return s;
  }
  if (!joined.empty()) {
    Status s = parseObjLine(joined, lineNo, limits, &mesh, &poly);
    if (!s.ok()) return s;
  }
  if (mesh.positions.empty()) return invalid("OBJ: no vertices");
  Status s = checkIndices(mesh, "OBJ");
  if (!s.ok()) return s;
  *out = std::move(mesh);
  return Status::success();
}

Status readPly(const uint8_t* data, size_t size, TriangleMesh* out, const MeshReadLimits& limits) {
  if (!out) return invalid("PLY: no output mesh");
  *out = TriangleMesh{};
  if (size > limits.maxFileBytes)
    return tooLarge("PLY: file of " + std::to_string(size) + " bytes is over the limit of " +
                    std::to_string(limits.maxFileBytes));
  if (!data || size < 4 || std::memcmp(data, "ply", 3) != 0 || (data[3] != '\n' && data[3] != '\r'))
    return invalid("PLY: missing 'ply' magic line");
  const char* text = reinterpret_cast<const char*>(data);
  const size_t maxHeader = size < (1u << 20) ? size : (1u << 20);
  std::vector<PlyElement> elements;
  PlyFormat format = PlyFormat::Ascii;
  bool haveFormat = false, ended = false;
  size_t start = 0, lineNo = 0;
  while (start < maxHeader) {
    size_t end = start;
    while (end < size && text[end] != '\n') ++end;
    if (end >= size) break;
    ++lineNo;
    std::string_view line(text + start, end - start);
    start = end + 1;
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    size_t pos = 0;
    const std::string_view key = nextToken(line, &pos);
    if (lineNo == 1) continue;  // "ply"
    if (key == "end_header") { ended = true; break; }
    if (key.empty() || key == "comment" || key == "obj_info") continue;
    if (key == "format") {
      const std::string_view f = nextToken(line, &pos);
      if (f == "ascii") format = PlyFormat::Ascii;
      else if (f == "binary_little_endian") format = PlyFormat::LittleEndian;
      else if (f == "binary_big_endian") format = PlyFormat::BigEndian;
      else return invalid("PLY: unknown format " + quoted(f));
      haveFormat = true;
    } else if (key == "element") {
      PlyElement el;
      el.name = std::string(nextToken(line, &pos));
      int64_t n = -1;
      if (el.name.empty() || !parseInt(nextToken(line, &pos), &n) || n < 0)
        return invalid("PLY: bad element line" + lineRef(lineNo));
      el.count = uint64_t(n);
      if (el.name == "vertex" && el.count > limits.maxVertices)
        return tooLarge("PLY: header declares " + std::to_string(el.count) + " vertices, over the limit of " +
                        std::to_string(limits.maxVertices));
      if (el.name == "face" && el.count > limits.maxTriangles)
        return tooLarge("PLY: header declares " + std::to_string(el.count) + " faces, over the limit of " +
                        std::to_string(limits.maxTriangles));
      elements.push_back(std::move(el));
    } else if (key == "property") {
      if (elements.empty()) return invalid("PLY: property before any element" + lineRef(lineNo));
      PlyProperty pr;
      const std::string_view t = nextToken(line, &pos);
      if (t == "list") {
        pr.isList = true;
        pr.countType = plyType(nextToken(line, &pos));
        pr.type = plyType(nextToken(line, &pos));
        if (pr.countType == PlyType::Invalid || pr.type == PlyType::Invalid || !plyIsInteger(pr.countType))
          return invalid("PLY: bad list property" + lineRef(lineNo));
      } else {
        pr.type = plyType(t);
        if (pr.type == PlyType::Invalid) return invalid("PLY: unknown property type " + quoted(t) + lineRef(lineNo));
      }
      pr.name = std::string(nextToken(line, &pos));
      if (pr.name.empty()) return invalid("PLY: property without a name" + lineRef(lineNo));
      elements.back().props.push_back(std::move(pr));
    } else {
      return invalid("PLY: unknown header line " + quoted(key) + lineRef(lineNo));
    }
  }
  if (!ended) return invalid("PLY: no end_header within the first MB");
  if (!haveFormat) return invalid("PLY: no format line");
  bool haveVertex = false;
  for (const PlyElement& el : elements) {
    if (el.name == "vertex") haveVertex = true;
    // A header that promises more fixed-size data than the file holds is caught before allocating.
    if (format != PlyFormat::Ascii) {
      uint64_t minBytes = 0;
      for (const PlyProperty& pr : el.props) minBytes += plySize(pr.isList ? pr.countType : pr.type);
      if (minBytes > 0 && el.count > (uint64_t(size) - start) / minBytes)
        return invalid("PLY: header declares " + std::to_string(el.count) + " " + el.name +
                       " items but the file is too short for them");
    } else if (!el.props.empty() && el.count > uint64_t(size - start) / 2) {
      return invalid("PLY: header declares " + std::to_string(el.count) + " " + el.name +
                     " items but the file is too short for them");
    }
  }
  if (!haveVertex) return invalid("PLY: no vertex element");
  TriangleMesh mesh;
  Status s;
  if (format == PlyFormat::Ascii)
    s = readPlyBody(AsciiCursor{text + start, text + size}, elements, limits, &mesh);
  else
    s = readPlyBody(BinaryCursor{data + start, data + size, format == PlyFormat::BigEndian}, elements, limits,
                    &mesh);
  if (!s.ok()) return s;
  if (mesh.positions.empty()) return invalid("PLY: no vertices");
  s = checkIndices(mesh, "PLY");
  if (!s.ok()) return s;
  *out = std::move(mesh);
  return Status::success();
}

Status readMeshFile(const uint8_t* data, size_t size, TriangleMesh* out, const MeshReadLimits& limits) {
  if (data && size >= 4 && std::memcmp(data, "ply", 3) == 0 && (data[3] == '\n' || data[3] == '\r'))
    return readPly(data, size, out, limits);
  return readObj(data, size, out, limits);
}

std::string writeObj(const TriangleMesh& mesh) {
  std::string s = "# chairfit OBJ: " + std::to_string(mesh.positions.size()) + " vertices, " +
                  std::to_string(mesh.triangleCount()) + " triangles\n";
  s.reserve(s.size() + mesh.positions.size() * 40 + mesh.indices.size() * 8);
  char buf[128];
  for (const glm::vec3& p : mesh.positions) {
    const int n = std::snprintf(buf, sizeof(buf), "v %.9g %.9g %.9g\n", double(p.x), double(p.y), double(p.z));
    s.append(buf, size_t(n));
  }
  for (size_t t = 0; t + 2 < mesh.indices.size(); t += 3) {
    const int n = std::snprintf(buf, sizeof(buf), "f %u %u %u\n", mesh.indices[t] + 1, mesh.indices[t + 1] + 1,
                                mesh.indices[t + 2] + 1);
    s.append(buf, size_t(n));
  }
  return s;
}

}  // namespace chairfit
