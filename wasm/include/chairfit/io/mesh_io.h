// Plain triangle-mesh files: Wavefront OBJ and Stanford PLY readers, and an OBJ writer.
// Body scans arrive as OBJ or PLY far more often than as glTF. Only geometry is read: positions and faces
// (polygons fan-triangulated); normals, texture coordinates, colours, groups and materials are skipped.
// Every count, index and number is checked, so a broken or hostile file gives InvalidInput or TooLarge
// with one line naming the problem (and the line or element where it is), never a crash or a huge
// allocation. Units and axes are left as in the file (scan_rigging.h works them out).
//   OBJ: `v x y z [w]` (extra colour components ignored), `f` with v, v/vt, v/vt/vn, v//vn, negative
//        (relative) indices, polygons, `#` comments, CRLF or LF, `\` line continuations; o/g/s/usemtl/mtllib/
//        vt/vn/l/p ignored.
//   PLY: format ascii 1.0, binary_little_endian 1.0, binary_big_endian 1.0; element vertex with x y z of any
//        scalar type (char..double, int8..float64), other properties skipped; element face with a list property
//        vertex_indices (or vertex_index) of any integer count and index types; other elements skipped.
#pragma once
#include <cstddef>
#include <cstdint>
#include <string>

#include "chairfit/core/mesh.h"
#include "chairfit/core/status.h"

namespace chairfit {

struct MeshReadLimits {
  uint64_t maxFileBytes = 512ull << 20;  // refuse inputs larger than this (TooLarge)
  uint64_t maxVertices = 8'000'000;      // refuse files declaring or holding more vertices (TooLarge)
  uint64_t maxTriangles = 4'000'000;     // refuse files yielding more triangles, after triangulation (TooLarge)
  uint32_t maxPolygonVertices = 256;     // a face with more corners is malformed (InvalidInput)
};

// Reads a Wavefront OBJ held in memory into `out` (replaced). Degenerate faces (repeated corners) are
// kept as they are; a file with vertices but no faces is valid and gives a mesh with no triangles.
Status readObj(const uint8_t* data, size_t size, TriangleMesh* out, const MeshReadLimits& limits = {});

// Reads a PLY (ASCII or binary, either byte order) held in memory into `out` (replaced).
Status readPly(const uint8_t* data, size_t size, TriangleMesh* out, const MeshReadLimits& limits = {});

// Reads OBJ or PLY, telling them apart by the "ply" magic at the start.
Status readMeshFile(const uint8_t* data, size_t size, TriangleMesh* out, const MeshReadLimits& limits = {});

// Writes `mesh` as OBJ text: one `v` line per vertex (9 significant digits, round-trips floats) and one
// `f` line per triangle (1-based), after a one-line `#` header.
std::string writeObj(const TriangleMesh& mesh);

}  // namespace chairfit
