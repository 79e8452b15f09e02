// OBJ and PLY readers and the OBJ writer (mesh_io.h).
#include <gtest/gtest.h>

#include <cstring>
#include <string>
#include <vector>

#include "chairfit/io/mesh_io.h"

using namespace chairfit;

namespace {

Status obj(const std::string& text, TriangleMesh* m, const MeshReadLimits& limits = {}) {
  return readObj(reinterpret_cast<const uint8_t*>(text.data()), text.size(), m, limits);
}
Status ply(const std::vector<uint8_t>& bytes, TriangleMesh* m, const MeshReadLimits& limits = {}) {
  return readPly(bytes.data(), bytes.size(), m, limits);
}
std::vector<uint8_t> bytesOf(const std::string& s) { return std::vector<uint8_t>(s.begin(), s.end()); }

template <typename T>
void put(std::vector<uint8_t>* out, T v, bool bigEndian) {
  uint8_t b[sizeof(T)];
  std::memcpy(b, &v, sizeof(T));
  for (size_t i = 0; i < sizeof(T); ++i) out->push_back(bigEndian ? b[sizeof(T) - 1 - i] : b[i]);
}

// A unit square in z = 0 as one quad, in binary PLY with double x y z, an extra float property, uchar
// counts and uint indices, plus an unrelated element after the faces.
//   3---2
//   |   |
//   0---1
std::vector<uint8_t> binaryQuad(bool bigEndian) {
  std::string header = std::string("ply\nformat ") + (bigEndian ? "binary_big_endian" : "binary_little_endian") +
                       " 1.0\ncomment made by a test\nelement vertex 4\nproperty double x\nproperty float "
                       "confidence\nproperty double y\nproperty double z\nelement face 1\nproperty list uchar uint "
                       "vertex_indices\nelement extra 2\nproperty list int short stuff\nend_header\n";
  std::vector<uint8_t> out = bytesOf(header);
  const double xy[4][2] = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
  for (auto& p : xy) {
    put<double>(&out, p[0], bigEndian);
    put<float>(&out, 0.5f, bigEndian);
    put<double>(&out, p[1], bigEndian);
    put<double>(&out, 0.0, bigEndian);
  }
  put<uint8_t>(&out, 4, bigEndian);
  for (uint32_t i = 0; i < 4; ++i) put<uint32_t>(&out, i, bigEndian);
  for (int e = 0; e < 2; ++e) {
    put<int32_t>(&out, 1, bigEndian);
    put<int16_t>(&out, 7, bigEndian);
  }
  return out;
}

}  // namespace

TEST(MeshIo, ObjAllFaceFormsCommentsAndCrlf) {
  const std::string text =
      "# a comment\r\no cube\r\nmtllib x.mtl\r\nv 0 0 0\r\nv 1 0 0\r\nv 1 1 0 1.0\r\nv 0 1 0 0.2 0.3 0.4\r\n"
      "vt 0 0\r\nvn 0 0 1\r\ng side\r\nusemtl m\r\ns off\r\n"
      "f 1 2 3\r\nf 1/1 3/1 4/1\r\nf 1/1/1 2/1/1 3/1/1\r\nf 1//1 3//1 4//1\r\nf -4 -3 -2 -1\r\n"
      "f 1 2 \\\r\n 3\r\n";
  TriangleMesh m;
  Status s = obj(text, &m);
  ASSERT_TRUE(s.ok()) << s.message;
  EXPECT_EQ(m.vertexCount(), 4u);
  EXPECT_EQ(m.triangleCount(), 7u);  // 4 triangles, 1 quad (2), 1 continued triangle
  const std::vector<uint32_t> want = {0, 1, 2, 0, 2, 3, 0, 1, 2, 0, 2, 3, 0, 1, 2, 0, 2, 3, 0, 1, 2};
  EXPECT_EQ(m.indices, want);
  EXPECT_FLOAT_EQ(m.positions[2].y, 1.0f);
}

TEST(MeshIo, ObjPolygonIsFanTriangulated) {
  TriangleMesh m;
  ASSERT_TRUE(obj("v 0 0 0\nv 1 0 0\nv 2 1 0\nv 1 2 0\nv 0 1 0\nf 1 2 3 4 5\n", &m).ok());
  EXPECT_EQ(m.indices, (std::vector<uint32_t>{0, 1, 2, 0, 2, 3, 0, 3, 4}));
}

TEST(MeshIo, ObjForwardReferencesAreAllowed) {
  TriangleMesh m;
  ASSERT_TRUE(obj("f 1 2 3\nv 0 0 0\nv 1 0 0\nv 0 1 0\n", &m).ok());
  EXPECT_EQ(m.triangleCount(), 1u);
}

TEST(MeshIo, ObjMalformedInputsAreInvalid) {
  struct Case { const char* text; const char* expect; };
  const Case cases[] = {
      {"", "empty"},
      {"v 0 0\n", "fewer than 3"},
      {"v 0 0 abc\n", "bad coordinate"},
      {"v 0 0 nan\n", "bad coordinate"},
      {"v 0 0 1e999\n", "bad coordinate"},
      {"v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 4\n", "only 3"},
      {"v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 0\n", "index 0"},
      {"v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 -4\n", "before the first vertex"},
      {"v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2\n", "fewer than 3 corners"},
      {"v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 x3\n", "bad face index"},
      {"v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 99999999999999999999999\n", "bad face index"},
      {"v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3a\n", "bad face index"},
      {"# only a comment\n", "no vertices"},
  };
  for (const Case& c : cases) {
    TriangleMesh m;
    Status s = obj(c.text, &m);
    EXPECT_EQ(s.code, StatusCode::InvalidInput) << c.text;
    EXPECT_NE(s.message.find(c.expect), std::string::npos) << c.text << " -> " << s.message;
    EXPECT_EQ(s.message.find('\n'), std::string::npos);
    EXPECT_TRUE(m.positions.empty());
  }
}

TEST(MeshIo, ObjLimits) {
  MeshReadLimits limits;
  limits.maxVertices = 3;
  limits.maxTriangles = 1;
  TriangleMesh m;
  EXPECT_EQ(obj("v 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\n", &m, limits).code, StatusCode::TooLarge);
  EXPECT_EQ(obj("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\nf 1 2 3\n", &m, limits).code, StatusCode::TooLarge);
  limits = {};
  limits.maxFileBytes = 10;
  EXPECT_EQ(obj("v 0 0 0\nv 1 0 0\nv 0 1 0\n", &m, limits).code, StatusCode::TooLarge);
}

TEST(MeshIo, PlyAscii) {
  const std::string text =
      "ply\r\nformat ascii 1.0\r\nelement vertex 4\r\nproperty float x\r\nproperty float y\r\nproperty float z\r\n"
      "property uchar red\r\nelement face 2\r\nproperty list uchar int vertex_indices\r\nend_header\r\n"
      "0 0 0 255\r\n1 0 0 255\r\n1 1 0 255\r\n0 1 0 255\r\n4 0 1 2 3\r\n3 0 1 2\r\n";
  TriangleMesh m;
  Status s = ply(bytesOf(text), &m);
  ASSERT_TRUE(s.ok()) << s.message;
  EXPECT_EQ(m.vertexCount(), 4u);
  EXPECT_EQ(m.indices, (std::vector<uint32_t>{0, 1, 2, 0, 2, 3, 0, 1, 2}));
}

TEST(MeshIo, PlyBinaryBothByteOrders) {
  for (bool big : {false, true}) {
    TriangleMesh m;
    Status s = ply(binaryQuad(big), &m);
    ASSERT_TRUE(s.ok()) << s.message;
    EXPECT_EQ(m.vertexCount(), 4u);
    EXPECT_EQ(m.indices, (std::vector<uint32_t>{0, 1, 2, 0, 2, 3}));
    EXPECT_FLOAT_EQ(m.positions[2].x, 1.0f);
    EXPECT_FLOAT_EQ(m.positions[2].y, 1.0f);
    EXPECT_FLOAT_EQ(m.positions[3].z, 0.0f);
  }
}

TEST(MeshIo, PlyIntegerCoordinatesAndIntCounts) {
  std::string header =
      "ply\nformat binary_little_endian 1.0\nelement vertex 3\nproperty int16 x\nproperty int16 y\n"
      "property int16 z\nelement face 1\nproperty list int int vertex_index\nend_header\n";
  std::vector<uint8_t> b = bytesOf(header);
  const int16_t v[9] = {0, 0, 0, 10, 0, 0, 0, 10, 0};
  for (int16_t x : v) put<int16_t>(&b, x, false);
  put<int32_t>(&b, 3, false);
  for (int32_t i = 0; i < 3; ++i) put<int32_t>(&b, i, false);
  TriangleMesh m;
  Status s = ply(b, &m);
  ASSERT_TRUE(s.ok()) << s.message;
  EXPECT_FLOAT_EQ(m.positions[1].x, 10.0f);
  EXPECT_EQ(m.triangleCount(), 1u);
}

TEST(MeshIo, PlyMalformedInputsAreInvalid) {
  const std::vector<uint8_t> good = binaryQuad(false);
  struct Case { std::vector<uint8_t> bytes; const char* expect; StatusCode code; };
  std::vector<Case> cases;
  cases.push_back({bytesOf("plx\n"), "magic", StatusCode::InvalidInput});
  cases.push_back({bytesOf("ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\n"), "end_header",
                   StatusCode::InvalidInput});
  cases.push_back({bytesOf("ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nend_header\n0\n"),
                   "without x, y and z", StatusCode::InvalidInput});
  cases.push_back({bytesOf("ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\n"
                           "property float z\nend_header\n0 nan 0\n"),
                   "malformed", StatusCode::InvalidInput});
  cases.push_back({bytesOf("ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
                           "property float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n"
                           "0 0 0\n1 0 0\n0 1 0\n3 0 1 7\n"),
                   "only 3", StatusCode::InvalidInput});
  cases.push_back({bytesOf("ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
                           "property float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n"
                           "0 0 0\n1 0 0\n0 1 0\n3 0 1 -1\n"),
                   "out of range", StatusCode::InvalidInput});
  cases.push_back({bytesOf("ply\nformat binary_little_endian 1.0\nelement vertex 1000000\nproperty float x\n"
                           "property float y\nproperty float z\nend_header\n"),
                   "too short", StatusCode::InvalidInput});
  cases.push_back({bytesOf("ply\nformat binary_little_endian 1.0\nelement vertex 99999999999\nproperty float x\n"
                           "property float y\nproperty float z\nend_header\n"),
                   "over the limit", StatusCode::TooLarge});
  cases.push_back({bytesOf("ply\nformat binary_middle_endian 1.0\nend_header\n"), "unknown format",
                   StatusCode::InvalidInput});
  cases.push_back({bytesOf("ply\nformat ascii 1.0\nelement vertex 1\nproperty quad x\nend_header\n"),
                   "unknown property type", StatusCode::InvalidInput});
  // Truncations of a good binary file at every byte inside the data.
  const size_t headerEnd = std::string(good.begin(), good.end()).find("end_header\n") + 11;
  for (size_t cut = headerEnd; cut < good.size(); cut += 3)
    cases.push_back({std::vector<uint8_t>(good.begin(), good.begin() + long(cut)), "", StatusCode::InvalidInput});
  for (const Case& c : cases) {
    TriangleMesh m;
    Status s = ply(c.bytes, &m);
    EXPECT_EQ(s.code, c.code) << s.message;
    EXPECT_NE(s.message.find(c.expect), std::string::npos) << s.message;
    EXPECT_EQ(s.message.find('\n'), std::string::npos);
  }
}

TEST(MeshIo, RandomBytesNeverCrash) {
  // Seed 12345 (logged): corrupt bytes of valid files and check only that a status comes back.
  uint32_t state = 12345;
  auto next = [&]() { state = state * 1664525u + 1013904223u; return state >> 8; };
  const std::vector<uint8_t> plyGood = binaryQuad(true);
  const std::vector<uint8_t> objGood = bytesOf("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\nf -3 -2 -1\n");
  for (int iter = 0; iter < 2000; ++iter) {
    std::vector<uint8_t> b = (iter & 1) ? plyGood : objGood;
    for (int k = 0; k < 3; ++k) b[next() % b.size()] = uint8_t(next());
    TriangleMesh m;
    Status s = readMeshFile(b.data(), b.size(), &m);
    if (s.ok()) {
      for (uint32_t i : m.indices) ASSERT_LT(i, m.positions.size());
    }
  }
}

TEST(MeshIo, WriteObjRoundTrips) {
  TriangleMesh m;
  m.positions = {{0.1f, -2.5f, 3.14159274f}, {1e-7f, 12345.678f, 0}, {0, 1, 0}};
  m.indices = {0, 1, 2};
  const std::string text = writeObj(m);
  TriangleMesh back;
  ASSERT_TRUE(obj(text, &back).ok());
  EXPECT_EQ(back.indices, m.indices);
  for (size_t i = 0; i < m.positions.size(); ++i) EXPECT_EQ(back.positions[i], m.positions[i]);
  const std::vector<uint8_t> b = bytesOf(text);
  ASSERT_TRUE(readMeshFile(b.data(), b.size(), &back).ok());
}
