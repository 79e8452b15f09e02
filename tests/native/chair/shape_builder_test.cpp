// Shape builder (shape_builder.h): tiny hand-built shapes with exact expectations: ring point counts,
// a tube's triangle count and radius, a slab closed, wound outward and of the rounded box's volume.
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <utility>

#include "chairfit/chair/shape_builder.h"

using namespace chairfit;

namespace {

constexpr double kPi = 3.14159265358979323846;

// Signed volume (divergence theorem); positive when the triangles are wound outward.
double signedVolume(const TriangleMesh& m) {
  double v = 0;
  for (size_t t = 0; t < m.triangleCount(); ++t) {
    const glm::dvec3 a(m.vertex(t, 0)), b(m.vertex(t, 1)), c(m.vertex(t, 2));
    v += glm::dot(a, glm::cross(b, c));
  }
  return v / 6.0;
}

// Closed and consistently wound: every directed edge occurs once and its reverse once.
bool closedAndConsistent(const TriangleMesh& m) {
  std::map<std::pair<uint32_t, uint32_t>, int> edges;
  for (size_t t = 0; t < m.triangleCount(); ++t)
    for (int k = 0; k < 3; ++k) ++edges[{m.indices[t * 3 + k], m.indices[t * 3 + (k + 1) % 3]}];
  for (const auto& [e, n] : edges) {
    if (n != 1) return false;
    const auto r = edges.find({e.second, e.first});
    if (r == edges.end() || r->second != 1) return false;
  }
  return !edges.empty();
}

// Twice the signed area of a ring (shoelace); positive when counter-clockwise.
double twiceArea(const Ring& r) {
  double s = 0;
  for (size_t i = 0; i < r.size(); ++i) {
    const glm::vec2 p = r[i], q = r[(i + 1) % r.size()];
    s += double(p.x) * q.y - double(q.x) * p.y;
  }
  return s;
}

TEST(ShapeBuilder, MakeTessScalesWithDetail) {
  const Tess t1 = makeTess(1), t2 = makeTess(2);
  EXPECT_FLOAT_EQ(t1.edge, 0.04f);
  EXPECT_EQ(t1.arc, 4);
  EXPECT_EQ(t1.circle, 16);
  EXPECT_FLOAT_EQ(t2.edge, 0.02f);
  EXPECT_EQ(t2.arc, 8);
  EXPECT_EQ(t2.circle, 32);
  EXPECT_EQ(t1.arcFor(0.005f), 2);  // radii under 1 cm get half the segments
  EXPECT_EQ(t1.spans(0.18f), 5);
}

// Rounded rectangle a = 0.1, b = 0.05, c = 0.01 at detail 1:
//
//    .-----------.     4 corners x 4 segments           = 16
//   (             )    2 edges along u: 0.18 m / 0.04 -> 5 spans each = 10
//    '-----------'     2 edges along v: 0.08 m / 0.04 -> 2 spans each =  4   => 30 points
TEST(ShapeBuilder, RoundedRectRingHasTheLayoutsPointCount) {
  const Profile p{0.1f, 0.05f, 0.01f};
  const RingLayout l = layoutFor(p, makeTess(1));
  EXPECT_EQ(l.arc, 4);
  EXPECT_EQ(l.nu, 5);
  EXPECT_EQ(l.nv, 2);
  const Ring r = roundedRect(p, 0, l);
  ASSERT_EQ(r.size(), 30u);
  EXPECT_FLOAT_EQ(r[0].x, 0.1f);
  EXPECT_FLOAT_EQ(r[0].y, 0.04f);
  EXPECT_GT(twiceArea(r), 0);  // counter-clockwise
  for (const auto& q : r) {
    EXPECT_LE(std::fabs(q.x), 0.1f + 1e-6f);
    EXPECT_LE(std::fabs(q.y), 0.05f + 1e-6f);
  }
  // An inset keeps the point count and shrinks every side.
  const Ring in = roundedRect(p, 0.004f, l);
  ASSERT_EQ(in.size(), 30u);
  EXPECT_NEAR(in[0].x, 0.096f, 1e-6f);
}

TEST(ShapeBuilder, CircleAndSuperellipseRings) {
  const Ring c = roundedRect(roundProfile(0.02f), 0, layoutFor(roundProfile(0.02f), makeTess(1)));
  ASSERT_EQ(c.size(), 16u);  // tess.circle
  for (const auto& q : c) EXPECT_NEAR(glm::length(q), 0.02f, 1e-7f);
  EXPECT_GT(twiceArea(c), 0);

  const Ring e = superellipse(0.1f, 0.05f, 2.0f, 16);  // exponent 2: an ellipse
  ASSERT_EQ(e.size(), 16u);
  EXPECT_FLOAT_EQ(e[0].x, 0.1f);
  EXPECT_FLOAT_EQ(e[0].y, 0.0f);
  EXPECT_NEAR(e[4].x, 0.0f, 1e-7f);
  EXPECT_FLOAT_EQ(e[4].y, 0.05f);
  for (const auto& q : e) EXPECT_NEAR((q.x / 0.1f) * (q.x / 0.1f) + (q.y / 0.05f) * (q.y / 0.05f), 1.0f, 1e-5f);
  EXPECT_GT(twiceArea(e), 0);
}

// A round tube of radius 2 cm, 0.5 m long, along +Y, square ends, detail 1:
//
//    ( 16 )   cap: a fan of 16 triangles to the centre (radius < tess.edge: no inner rings)
//    |    |   side: 2 rings of 16 points, 32 triangles
//    ( 16 )   cap
//
// 2 x 16 + 2 = 34 vertices, 32 + 2 x 16 = 64 triangles; the volume is the 16-gon prism's.
TEST(ShapeBuilder, RoundTubeCountsRadiusAndVolume) {
  const float r = 0.02f, len = 0.5f;
  const TriangleMesh m = tube(roundTube({0, 0, 0}, {0, len, 0}, r, r), makeTess(1));
  EXPECT_EQ(m.vertexCount(), 34u);
  EXPECT_EQ(m.triangleCount(), 64u);
  int onAxis = 0;
  for (const auto& p : m.positions) {
    const float d = std::hypot(p.x, p.z);
    if (d < 1e-6f) {
      ++onAxis;
      EXPECT_TRUE(std::fabs(p.y) < 1e-6f || std::fabs(p.y - len) < 1e-6f);
    } else {
      EXPECT_NEAR(d, r, 1e-6f);
    }
    EXPECT_GE(p.y, -1e-6f);
    EXPECT_LE(p.y, len + 1e-6f);
  }
  EXPECT_EQ(onAxis, 2);  // the two cap centres
  EXPECT_TRUE(closedAndConsistent(m));
  const double prism = 8.0 * std::sin(kPi / 8.0) * r * r * len;  // 16-gon area (n/2) sin(2 pi / n) r^2
  EXPECT_NEAR(signedVolume(m), prism, 1e-4 * prism);
}

// A slab 0.4 (x) by 0.1 (y) by 0.3 (z) m with every edge rounded 2 cm: the box shrunk by 2 cm and
// grown by a 2 cm ball (Minkowski sum), 2.2% less than the sharp box; the tessellation is within 1%.
//
//        .----------.   y = 0.5
//       (   0.4 x    )
//        '----------'   y = 0.4        z from -0.15 to 0.15
TEST(ShapeBuilder, SlabIsClosedOutwardWithTheRoundedBoxVolume) {
  const float r = 0.02f;
  const TriangleMesh m = slab(-0.2f, 0.2f, -0.15f, 0.15f, [](float) { return 0.5f; }, [](float) { return 0.4f; }, r,
                              makeTess(1));
  EXPECT_TRUE(closedAndConsistent(m));
  const Aabb b = boundsOf(m.positions);
  EXPECT_NEAR(b.min.x, -0.2f, 1e-6f);
  EXPECT_NEAR(b.max.x, 0.2f, 1e-6f);
  EXPECT_NEAR(b.min.y, 0.4f, 1e-6f);
  EXPECT_NEAR(b.max.y, 0.5f, 1e-6f);
  EXPECT_NEAR(b.min.z, -0.15f, 1e-6f);
  EXPECT_NEAR(b.max.z, 0.15f, 1e-6f);
  const double a = 0.4 - 2 * r, h = 0.1 - 2 * r, d = 0.3 - 2 * r;
  const double rounded = a * h * d + 2 * r * (a * h + h * d + a * d) + kPi * r * r * (a + h + d) +
                         4.0 / 3.0 * kPi * r * r * r;
  const double v = signedVolume(m);
  EXPECT_GT(v, 0);  // wound outward
  EXPECT_NEAR(v, rounded, 0.01 * rounded);
}

// A placement that mirrors x still gives an outward-wound solid (orientOutward), of the same volume.
TEST(ShapeBuilder, MirroredSweepIsStillWoundOutward) {
  const Profile p{0.05f, 0.03f, 0.01f};
  SweepSpec spec;
  spec.t0 = 0;
  spec.t1 = 0.2f;
  auto place = [](float sx) {
    return [sx](float u, float v, float t) { return glm::vec3(sx * u, v, t); };
  };
  const TriangleMesh plain = sweepProfile(spec, p, p, place(1), makeTess(1));
  const TriangleMesh mirrored = sweepProfile(spec, p, p, place(-1), makeTess(1));
  EXPECT_TRUE(closedAndConsistent(plain));
  EXPECT_TRUE(closedAndConsistent(mirrored));
  EXPECT_GT(signedVolume(plain), 0);
  EXPECT_NEAR(signedVolume(mirrored), signedVolume(plain), 1e-9);
}

TEST(ShapeBuilder, MitreNormalAndAtHeight) {
  // Up the y axis, then along +x: the mitre plane's normal is halfway between.
  const glm::vec3 n = mitreNormal({0, 0, 0}, {0, 1, 0}, {1, 1, 0});
  EXPECT_NEAR(n.x, std::sqrt(0.5f), 1e-6f);
  EXPECT_NEAR(n.y, std::sqrt(0.5f), 1e-6f);
  EXPECT_NEAR(n.z, 0.0f, 1e-6f);
  const glm::vec3 p = atHeight({0, 0, 0}, {2, 4, -1}, 1.0f);
  EXPECT_FLOAT_EQ(p.x, 0.5f);
  EXPECT_FLOAT_EQ(p.y, 1.0f);
  EXPECT_FLOAT_EQ(p.z, -0.25f);
}

}  // namespace
