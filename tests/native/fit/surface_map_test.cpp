// Surface maps (fit/surface_map.h) of a slab and a single sheet whose front, back, edge distance and
// penetration depth follow by hand at every cell.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "chairfit/fit/surface_map.h"
#include "support/gltf_builder.h"

using namespace chairfit;

namespace {

// Cell 1/16 m and slab corners on multiples of it: the cell centres and the slab's faces are exact in
// float; only the ray casts (from 10 m away) round, to a few float ulps of 10 m.
constexpr float kCell = 0.0625f;
constexpr float kRay = 2e-6f;

// A seat slab x, z in [-0.25, 0.25], y in [0.375, 0.5], mapped facing Up over [-0.5, 0.5]^2: 16 x 16
// cells, cell i centred at u = (i - 7.5) / 16. The slab covers cells 4..11 on both axes; from above:
//
//   j 12 . . . . . . . . .        edge distance of cell (i, j): to the nearest cell without surface
//     11 . # # # # # # # #        (chamfer 3-4), less half a cell (the surface ends half a cell before
//      : . # # # # # # # #        that cell's centre): with a = min(i - 3, 12 - i), b = min(j - 3, 12 - j),
//      4 . # # # # # # # #        edge = (min(a, b) - 1/2) / 16, i.e. exactly the distance from the cell's
//      3 . . . . . . . . .        centre to the slab's nearest side.
//        3 4 5 ...      11 12  i
struct Slab {
  TriangleBvh bvh;
  SurfaceMap map;
};

Slab slab() {
  Slab s;
  TriangleMesh m;
  chairfit::testing::addBox({-0.25f, 0.375f, -0.25f}, {0.25f, 0.5f, 0.25f}, &m.positions, &m.indices);
  s.bvh = TriangleBvh(m);
  EXPECT_TRUE(s.map.build(s.bvh, MapFacing::Up, {-0.5f, -0.5f}, {0.5f, 0.5f}, kCell));
  return s;
}

float centre(int i) { return (i - 7.5f) * kCell; }
float edgeByHand(int i, int j) {
  const int a = std::min(i - 3, 12 - i), b = std::min(j - 3, 12 - j);
  return (std::min(a, b) - 0.5f) * kCell;
}

}  // namespace

TEST(SurfaceMap, SlabCellByCell) {
  const Slab s = slab();
  EXPECT_EQ(s.map.columns(), 16);
  EXPECT_EQ(s.map.rows(), 16);
  EXPECT_EQ(s.map.surfaceCells(), 64u);
  EXPECT_NEAR(s.map.maxFront(), 0.5f, kRay);
  for (int j = 0; j < 16; ++j)
    for (int i = 0; i < 16; ++i) {
      const SurfaceSample x = s.map.at(centre(i), centre(j));
      const bool inside = i >= 4 && i <= 11 && j >= 4 && j <= 11;
      ASSERT_EQ(x.valid, inside) << i << ", " << j;
      if (!inside) continue;
      EXPECT_NEAR(x.front, 0.5f, kRay);
      EXPECT_NEAR(x.back, 0.375f, kRay);
      EXPECT_NEAR(x.edge, edgeByHand(i, j), 1e-6f) << i << ", " << j;
    }
  // Between two cell centres the values are bilinear: halfway from cell 4 to cell 5 (row 7) the edge
  // distance is the mean of 1/32 and 3/32.
  EXPECT_NEAR(s.map.at(0.5f * (centre(4) + centre(5)), centre(7)).edge, 0.0625f, 1e-6f);
  // Off the grid: nothing.
  EXPECT_FALSE(s.map.at(0.6f, 0).valid);
}

TEST(SurfaceMap, PenetrationAndFrontDistanceByHand) {
  const Slab s = slab();
  // A point 5 cm under the top in the middle: 5 cm to leave through the top, 7.5 cm through the
  // underside, 21.875 cm sideways: 5 cm.
  EXPECT_NEAR(s.map.penetration({centre(7), 0.45f, centre(7)}), 0.05f, kRay);
  // The same depth over the rim cell (i = 4): leaving sideways, 1/32 m, is the shortest way out.
  EXPECT_NEAR(s.map.penetration({centre(4), 0.45f, centre(7)}), 0.03125f, 1e-6f);
  // Above the top, below the underside, beside the slab: not inside.
  EXPECT_EQ(s.map.penetration({0, 0.55f, 0}), 0.0f);
  EXPECT_EQ(s.map.penetration({0, 0.30f, 0}), 0.0f);
  EXPECT_EQ(s.map.penetration({0.4f, 0.45f, 0}), 0.0f);
  float d = 0;
  ASSERT_TRUE(s.map.frontDistance({0, 0.55f, 0}, &d));
  EXPECT_NEAR(d, 0.05f, kRay);
  ASSERT_TRUE(s.map.frontDistance({0, 0.45f, 0}, &d));
  EXPECT_NEAR(d, -0.05f, kRay);
  EXPECT_FALSE(s.map.frontDistance({0.4f, 0.45f, 0}, &d));
}

// A single sheet (one quad at y = 0.5, no thickness) counts 2 cm behind it as solid: a point 1 cm under
// it is 1 cm inside (either way out is 1 cm), a point 3 cm under it is not inside.
TEST(SurfaceMap, SingleSheetHasTwoCentimetresBehindIt) {
  TriangleMesh m;
  m.positions = {{-0.25f, 0.5f, -0.25f}, {0.25f, 0.5f, -0.25f}, {0.25f, 0.5f, 0.25f}, {-0.25f, 0.5f, 0.25f}};
  m.indices = {0, 2, 1, 0, 3, 2};
  const TriangleBvh bvh(m);
  SurfaceMap map;
  ASSERT_TRUE(map.build(bvh, MapFacing::Up, {-0.5f, -0.5f}, {0.5f, 0.5f}, kCell));
  const SurfaceSample x = map.at(0, 0);
  ASSERT_TRUE(x.valid);
  EXPECT_NEAR(x.front, 0.5f, kRay);
  EXPECT_NEAR(x.back, 0.5f, kRay);
  EXPECT_NEAR(map.penetration({0, 0.49f, 0}), 0.01f, kRay);
  EXPECT_EQ(map.penetration({0, 0.47f, 0}), 0.0f);
}

// A backrest maps facing Forward: u = x, v = y, h = z, the front face the one the sitter meets (+Z).
TEST(SurfaceMap, BackrestFacesForward) {
  TriangleMesh m;
  chairfit::testing::addBox({-0.25f, 0.5f, -0.25f}, {0.25f, 1.0f, -0.1875f}, &m.positions, &m.indices);
  const TriangleBvh bvh(m);
  SurfaceMap map;
  ASSERT_TRUE(map.build(bvh, MapFacing::Forward, {-0.5f, 0.25f}, {0.5f, 1.25f}, kCell));
  EXPECT_EQ(map.facing(), MapFacing::Forward);
  EXPECT_EQ(map.toMap({1, 2, 3}), glm::vec3(1, 2, 3));
  const SurfaceSample x = map.at(0, 0.75f);
  ASSERT_TRUE(x.valid);
  EXPECT_NEAR(x.front, -0.1875f, kRay);
  EXPECT_NEAR(x.back, -0.25f, kRay);
  EXPECT_FALSE(map.at(0, 0.4f).valid);  // below the back
  float d = 0;
  ASSERT_TRUE(map.frontDistance({0, 0.75f, 0}, &d));
  EXPECT_NEAR(d, 0.1875f, kRay);
}

// Nothing to map: build says so and leaves an empty map.
TEST(SurfaceMap, EmptyBvhGivesAnEmptyMap) {
  SurfaceMap map;
  EXPECT_FALSE(map.build(TriangleBvh(), MapFacing::Up, {0, 0}, {1, 1}, kCell));
  EXPECT_TRUE(map.empty());
  EXPECT_FALSE(map.at(0.5f, 0.5f).valid);
  EXPECT_EQ(map.penetration({0.5f, 0, 0.5f}), 0.0f);
}
