// The top-surface height map (chair/height_map.h) on a two-step surface small enough to check cell by
// cell, and its smooth regions: split at a step, joined over a gentle one, bridged over a narrow gap.
#include <gtest/gtest.h>

#include "chairfit/chair/height_map.h"

using namespace chairfit;

namespace {

// Cell 1/8 m and corners on multiples of it, so every cell centre and boundary below is exact in float.
constexpr float kCell = 0.125f;

// A horizontal quad [x0, x1] x [z0, z1] at height y as two triangles (normal +Y).
void addQuad(TriangleMesh* m, float x0, float x1, float z0, float z1, float y) {
  const uint32_t b = uint32_t(m->positions.size());
  m->positions.insert(m->positions.end(), {{x0, y, z0}, {x1, y, z0}, {x1, y, z1}, {x0, y, z1}});
  m->indices.insert(m->indices.end(), {b, b + 2, b + 1, b, b + 3, b + 2});
}

std::vector<uint32_t> allTriangles(const TriangleMesh& m) {
  std::vector<uint32_t> t(m.triangleCount());
  for (uint32_t i = 0; i < t.size(); ++i) t[i] = i;
  return t;
}

HeightMap mapOf(const TriangleMesh& m) {
  HeightMapOptions o;
  o.cellSize = kCell;
  return HeightMap(m, allTriangles(m), boundsOf(m.positions), o);
}

}  // namespace

// The two-step surface, seen from the front (z towards the viewer) and from above:
//
//   y                                    z
//   1.0        +----------+              1 +--------+----------+
//              |          |                |  0.5   |   1.0    |
//   0.5 +------+ riser    |                |        |          |
//       | low    (vertical, not a top)     0 +--------+----------+
//       0      1          2  x               0        1          2  x
//
// The grid starts one cell before the surface (x0 = z0 = -1/8), so cell i has its centre at
// x = (i - 1/2) / 8: the low step covers cells i = 1..8, the high step i = 9..16, and z cells k = 1..8.
TEST(HeightMap, TwoStepsByHand) {
  TriangleMesh m;
  addQuad(&m, 0, 1, 0, 1, 0.5f);  // triangles 0, 1
  addQuad(&m, 1, 2, 0, 1, 1.0f);  // triangles 2, 3
  const uint32_t b = uint32_t(m.positions.size());  // the riser at x = 1 (normal -X): triangles 4, 5
  m.positions.insert(m.positions.end(), {{1, 0.5f, 0}, {1, 1.0f, 0}, {1, 1.0f, 1}, {1, 0.5f, 1}});
  m.indices.insert(m.indices.end(), {b, b + 1, b + 2, b, b + 2, b + 3});
  const HeightMap map = mapOf(m);
  EXPECT_EQ(map.width(), 19);   // ceil((2 + 1/8) / (1/8)) + 2
  EXPECT_EQ(map.depth(), 11);   // ceil((1 + 1/8) / (1/8)) + 2
  EXPECT_EQ(map.cellCentre(1, 1), glm::vec2(0.0625f, 0.0625f));
  int valid = 0;
  for (int k = 0; k < map.depth(); ++k)
    for (int i = 0; i < map.width(); ++i) {
      const bool inside = i >= 1 && i <= 16 && k >= 1 && k <= 8;
      ASSERT_EQ(map.valid(i, k), inside) << i << ", " << k;
      if (!inside) continue;
      ++valid;
      EXPECT_EQ(map.height(i, k), i <= 8 ? 0.5f : 1.0f) << i << ", " << k;
      const uint32_t t = map.triangle(i, k);
      EXPECT_TRUE(i <= 8 ? t <= 1 : (t == 2 || t == 3)) << "the riser (4, 5) is never a top: " << t;
    }
  EXPECT_EQ(valid, 128);
  int i, k;
  ASSERT_TRUE(map.cellOf(0.5f, 0.5f, &i, &k));
  EXPECT_EQ(i, 5);  // floor((0.5 + 1/8) / (1/8))
  EXPECT_EQ(k, 5);
  EXPECT_FALSE(map.cellOf(-1.0f, 0.5f, &i, &k));

  // Regions: a 0.5 m step is far above the allowed one (a 35 degree slope over a cell plus 4 mm:
  // 0.125 tan 35 + 0.004 = 0.0915 m), so the two steps are two regions; above minHeight 0.75 only one.
  std::vector<int> labels;
  EXPECT_EQ(map.regions(0, 0, &labels), 2);
  EXPECT_EQ(labels[map.index(4, 4)], 0);
  EXPECT_EQ(labels[map.index(12, 4)], 1);
  EXPECT_EQ(labels[map.index(0, 0)], -1);
  EXPECT_EQ(map.regions(0, 0.75f, &labels), 1);
  EXPECT_EQ(labels[map.index(4, 4)], -1);
  EXPECT_EQ(labels[map.index(12, 4)], 0);
}

// A gentle step (5 cm < 9.15 cm) joins the two halves into one region; the higher surface wins where
// two overlap.
TEST(HeightMap, GentleStepIsOneRegionAndTheTopWins) {
  TriangleMesh m;
  addQuad(&m, 0, 1, 0, 1, 0.50f);
  addQuad(&m, 1, 2, 0, 1, 0.55f);
  addQuad(&m, 0, 1, 0, 1, 0.25f);  // under the low step: hidden
  const HeightMap map = mapOf(m);
  // (0.55 is not a binary fraction: the barycentric interpolation may round it by an ulp or two.)
  for (int i = 1; i <= 16; ++i) EXPECT_FLOAT_EQ(map.height(i, 4), i <= 8 ? 0.50f : 0.55f) << i;
  std::vector<int> labels;
  EXPECT_EQ(map.regions(0, 0, &labels), 1);
}

// Two pads at one height with a gap of two empty cells between them (x in [1, 1.25]): bridged by a
// bridge of two cells (0.25 m), not by one (0.125 m).
TEST(HeightMap, GapIsBridgedOnlyWhenItIsNarrowEnough) {
  TriangleMesh m;
  addQuad(&m, 0, 1, 0, 1, 0.5f);
  addQuad(&m, 1.25f, 2.25f, 0, 1, 0.5f);
  const HeightMap map = mapOf(m);
  EXPECT_FALSE(map.valid(9, 4));
  EXPECT_FALSE(map.valid(10, 4));
  EXPECT_TRUE(map.valid(11, 4));
  std::vector<int> labels;
  EXPECT_EQ(map.regions(0.125f, 0, &labels), 2);
  EXPECT_EQ(map.regions(0.25f, 0, &labels), 1);
}

// Triangles steeper than minUpNormalY (35 degrees from horizontal) are not surfaces one sits on.
TEST(HeightMap, SteepTrianglesAreLeftOut) {
  TriangleMesh m;
  // A ramp rising 1 m over 1 m (45 degrees): normal y = cos 45 = 0.707 < 0.82.
  m.positions = {{0, 0, 0}, {1, 1, 0}, {1, 1, 1}, {0, 0, 1}};
  m.indices = {0, 2, 1, 0, 3, 2};
  const HeightMap map = mapOf(m);
  for (int k = 0; k < map.depth(); ++k)
    for (int i = 0; i < map.width(); ++i) EXPECT_FALSE(map.valid(i, k));
}
