// Hostile glTF files (gltf_loader.h): buffer and image URIs confined to the model's folder, a JSON of
// millions of values refused before it is parsed, an oversized triangle count refused before the
// vertices are read. Each refusal is one line naming the problem.
#include <gtest/gtest.h>

#include "chairfit/io/gltf_loader.h"
#include "support/gltf_builder.h"

using namespace chairfit;
using chairfit::testing::GltfBuilder;

namespace {

std::vector<uint8_t> bytesOf(const std::string& s) { return {s.begin(), s.end()}; }

GltfBuilder oneTriangle() {
  GltfBuilder g;
  g.addMesh({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}}, {0, 1, 2}, "tri");
  return g;
}

Status load(const std::vector<uint8_t>& bytes, const ExternalFiles& ext = {}, const LoadLimits& limits = {}) {
  LoadedScene scene;
  return loadGltf(bytes.data(), bytes.size(), ext, limits, &scene);
}

}  // namespace

TEST(GltfUri, FilesBesideTheModelAndDataUrisAreAllowed) {
  for (const char* uri : {"chair.bin", "sub/chair.bin", "chair%20one.bin", "./chair.bin", "a..b.bin", "data:application/octet-stream;base64,AAAA"})
    EXPECT_EQ(uriProblem(uri), "") << uri;
}

TEST(GltfUri, UrlsAbsolutePathsAndClimbingOutAreRefused) {
  EXPECT_NE(uriProblem("../../../etc/passwd").find(".."), std::string::npos);
  EXPECT_NE(uriProblem("sub/../../x.bin").find(".."), std::string::npos);
  EXPECT_NE(uriProblem("%2e%2e/x.bin").find(".."), std::string::npos);   // percent-encoded '..'
  EXPECT_NE(uriProblem("..\\x.bin").find(".."), std::string::npos);     // Windows separator
  EXPECT_NE(uriProblem("/etc/passwd").find("absolute"), std::string::npos);
  EXPECT_NE(uriProblem("%2fetc/passwd").find("absolute"), std::string::npos);
  EXPECT_NE(uriProblem("C:\\models\\x.bin").find("absolute"), std::string::npos);
  EXPECT_NE(uriProblem("\\\\server\\share\\x.bin").find("absolute"), std::string::npos);
  EXPECT_NE(uriProblem("http://example.com/x.bin").find("URL"), std::string::npos);
  EXPECT_NE(uriProblem("file:///etc/passwd").find("URL"), std::string::npos);
  EXPECT_NE(uriProblem("x.bin%00.png").find("NUL"), std::string::npos);
  EXPECT_NE(uriProblem(""), "");
}

TEST(GltfUri, LoaderRefusesABufferThatClimbsOutEvenWhenTheBytesAreSupplied) {
  GltfBuilder g = oneTriangle();
  const std::string uri = "../../../etc/passwd";
  const Status s = load(bytesOf(g.gltf(uri)), {{uri, g.bin()}});
  EXPECT_EQ(s.code, StatusCode::InvalidInput);
  EXPECT_NE(s.message.find("buffer 0 URI '../../../etc/passwd'"), std::string::npos) << s.message;
  EXPECT_NE(s.message.find("refused"), std::string::npos) << s.message;
  EXPECT_EQ(s.message.find('\n'), std::string::npos);
}

TEST(GltfUri, LoaderRefusesAnImageUrl) {
  GltfBuilder g = oneTriangle();
  g.doc()["images"] = {{{"uri", "https://example.com/wood.png"}}};
  const Status s = load(g.glb());
  EXPECT_EQ(s.code, StatusCode::InvalidInput);
  EXPECT_NE(s.message.find("image 0 URI"), std::string::npos) << s.message;
  EXPECT_NE(s.message.find("URL"), std::string::npos) << s.message;
}

TEST(GltfUri, AnImageBesideTheModelIsFine) {
  GltfBuilder g = oneTriangle();
  g.doc()["images"] = {{{"uri", "textures/wood.png"}}};
  EXPECT_TRUE(load(g.glb()).ok());
}

TEST(GltfLimits, JsonWithTooManyValuesIsRefusedBeforeParsing) {
  GltfBuilder g = oneTriangle();
  g.doc()["extras"] = {{"junk", std::vector<int>(1000, 7)}};
  LoadLimits limits;
  limits.maxJsonValues = 500;
  const Status s = load(g.glb(), {}, limits);
  EXPECT_EQ(s.code, StatusCode::TooLarge);
  EXPECT_NE(s.message.find("more than 500 values"), std::string::npos) << s.message;
  // Commas and brackets inside strings are not values.
  GltfBuilder h = oneTriangle();
  h.doc()["extras"] = {{"text", std::string(5000, ',')}};
  EXPECT_TRUE(load(h.glb(), {}, limits).ok());
}

TEST(GltfLimits, TooManyTrianglesAreRefusedWithTheLimitNamed) {
  GltfBuilder g = oneTriangle();
  g.addMesh({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {1, 1, 0}}, {0, 1, 2, 1, 3, 2}, "quad");
  LoadLimits limits;
  limits.maxTriangles = 2;
  const Status s = load(g.glb(), {}, limits);
  EXPECT_EQ(s.code, StatusCode::TooLarge);
  EXPECT_NE(s.message.find("more than 2 triangles"), std::string::npos) << s.message;
  limits.maxTriangles = 3;
  EXPECT_TRUE(load(g.glb(), {}, limits).ok());
}
