// The chair voxelised for the seat deformation (seat/seat_voxels.h) on one column of voxels, where every
// node, its material, its surface flag and what is fixed can be said by hand; and the triangle-box test
// on cases with known answers.
#include <gtest/gtest.h>

#include "chairfit/seat/seat_materials.h"
#include "seat/seat_voxels.h"
#include "support/gltf_builder.h"

using namespace chairfit;
using namespace chairfit::detail;

namespace {

constexpr float kH = 0.25f;  // a power of two: every grid coordinate below is exact in float

// A seat cushion that is one voxel column: a box inside the cells x = 1, z = 1 of a 3 x 5 x 3 grid
// (cell size h), from y = 0.5 h to 3.5 h. Seen from the front (the grid's z = 1 slice), y up:
//
//   y = 5h +-----+-----+-----+
//          |     |     |     |      row 4: empty (above the top at 3.5 h)
//     4h   +-----+-----+-----+
//          |     | ### |     |      row 3: the top face passes through it
//     3h   +-----+-----+-----+
//          |     | ### |     |      row 2
//     2h   +-----+-----+-----+
//          |     | ### |     |      row 1
//     h    +-----+-----+-----+
//          |     | ### |     |      row 0: the underside passes through it (the support: fixed)
//     0    +-----+-----+-----+
//          0     h    2h    3h  x
//
// The box spans x, z in [1.25 h, 1.75 h], inside the column, so no face touches a neighbouring cell.
FitScene columnScene() {
  FitScene s;
  chairfit::testing::addBox({1.25f * kH, 0.5f * kH, 1.25f * kH}, {1.75f * kH, 3.5f * kH, 1.75f * kH}, &s.mesh.positions, &s.mesh.indices);
  s.triangleCompartment.assign(s.mesh.triangleCount(), Compartment::Seat);
  FitScene::Part& seat = s.parts[int(Compartment::Seat)];
  seat.bvh = TriangleBvh(s.mesh);
  for (uint32_t t = 0; t < s.mesh.triangleCount(); ++t) seat.triangleIds.push_back(t);
  EXPECT_TRUE(seat.map.build(seat.bvh, MapFacing::Up, {1.25f * kH, 1.25f * kH}, {1.75f * kH, 1.75f * kH}, 0.125f * kH));
  return s;
}

VoxeliseOptions gridOptions() {
  VoxeliseOptions o;
  o.h = kH;
  o.domain.min = glm::vec3(0);
  o.domain.max = glm::vec3(3 * kH, 5 * kH, 3 * kH);
  o.maxCushionDepth_m = 100;  // no depth cap
  return o;
}

int presetIndex(const char* name) { return int(findSeatMaterial(name) - seatMaterials().data()); }

}  // namespace

TEST(SeatVoxels, OneColumnByHand) {
  const int foam = presetIndex("medium-foam");
  const FitScene scene = columnScene();
  const std::vector<int> materials(scene.mesh.triangleCount(), foam);
  VoxelModel m;
  ASSERT_TRUE(voxelise(scene, materials, gridOptions(), &m));
  EXPECT_EQ(m.nx, 3);
  EXPECT_EQ(m.ny, 5);
  EXPECT_EQ(m.nz, 3);
  ASSERT_EQ(m.nodeCount(), 4u);  // rows 0-3 of the middle column, nothing else
  for (int j = 0; j < 4; ++j) {
    const int a = m.node(1, j, 1);
    ASSERT_GE(a, 0) << "row " << j;
    EXPECT_EQ(m.cell[a], glm::ivec3(1, j, 1));
    EXPECT_EQ(m.material[a], foam);
    EXPECT_EQ(m.compartment[a], uint8_t(Compartment::Seat));
    EXPECT_EQ(m.surface[a], 1) << "every voxel of a lone column has empty neighbours beside it";
    EXPECT_EQ(m.fixed[a], j == 0 ? 1 : 0) << "only the underside rests on the frame; row " << j;
    EXPECT_EQ(m.centre(m.cell[a]), glm::vec3(1.5f * kH, (j + 0.5f) * kH, 1.5f * kH));
  }
  EXPECT_EQ(m.node(1, 4, 1), -1);
  EXPECT_EQ(m.node(0, 1, 1), -1);
  EXPECT_EQ(m.node(1, 1, 0), -1);
}

// The depth cap: foam deeper than maxCushionDepth below the top (3.5 h) is fixed. With a cap of 1.5 h the
// centres at 0.5 h (the support anyway) and 1.5 h lie deeper than 3.5 h - 1.5 h = 2 h; 2.5 h and 3.5 h move.
TEST(SeatVoxels, OneColumnDepthCapByHand) {
  const int foam = presetIndex("medium-foam");
  const FitScene scene = columnScene();
  VoxeliseOptions o = gridOptions();
  o.maxCushionDepth_m = 1.5f * kH;
  VoxelModel m;
  ASSERT_TRUE(voxelise(scene, std::vector<int>(scene.mesh.triangleCount(), foam), o, &m));
  ASSERT_EQ(m.nodeCount(), 4u);
  const int expectedFixed[4] = {1, 1, 0, 0};
  for (int j = 0; j < 4; ++j) EXPECT_EQ(m.fixed[m.node(1, j, 1)], expectedFixed[j]) << "row " << j;
}

// A rigid column (wood) gives the same voxels, all fixed; a domain face cutting through the column
// (clampMaxY with the domain ending inside it) fixes the voxels on that face.
TEST(SeatVoxels, OneColumnRigidAndClampedByHand) {
  const int wood = presetIndex("wood"), foam = presetIndex("medium-foam");
  const FitScene scene = columnScene();
  VoxelModel m;
  ASSERT_TRUE(voxelise(scene, std::vector<int>(scene.mesh.triangleCount(), wood), gridOptions(), &m));
  ASSERT_EQ(m.nodeCount(), 4u);
  for (int j = 0; j < 4; ++j) EXPECT_EQ(m.fixed[m.node(1, j, 1)], 1) << "row " << j;

  VoxeliseOptions o = gridOptions();
  o.domain.max.y = 3 * kH;  // rows 0-2 only: the domain's top cuts the cushion
  o.clampMaxY = true;
  ASSERT_TRUE(voxelise(scene, std::vector<int>(scene.mesh.triangleCount(), foam), o, &m));
  ASSERT_EQ(m.nodeCount(), 3u);
  const int expectedFixed[3] = {1, 0, 1};
  for (int j = 0; j < 3; ++j) EXPECT_EQ(m.fixed[m.node(1, j, 1)], expectedFixed[j]) << "row " << j;
}

// Over the node limit, voxelise says so (the caller coarsens).
TEST(SeatVoxels, OverTheNodeLimitFails) {
  const int foam = presetIndex("medium-foam");
  const FitScene scene = columnScene();
  VoxeliseOptions o = gridOptions();
  o.maxNodes = 3;
  VoxelModel m;
  EXPECT_FALSE(voxelise(scene, std::vector<int>(scene.mesh.triangleCount(), foam), o, &m));
}

// Triangle-box overlap (Akenine-Moeller 2001) on a unit box at the origin (half size 0.5).
TEST(SeatVoxels, TriangleBoxOverlapKnownCases) {
  const glm::vec3 c(0), half(0.5f);
  // Through the middle.
  EXPECT_TRUE(triangleBoxOverlap(c, half, {-2, 0, -2}, {2, 0, -2}, {0, 0, 2}));
  // Wholly inside.
  EXPECT_TRUE(triangleBoxOverlap(c, half, {-0.1f, 0, 0}, {0.1f, 0, 0}, {0, 0.1f, 0}));
  // Beside the box along x (a box face separates).
  EXPECT_FALSE(triangleBoxOverlap(c, half, {0.6f, -1, -1}, {0.6f, 1, -1}, {0.6f, 0, 1}));
  // A plane x + y + z = 1.6 misses the box (its nearest corner, (0.5, 0.5, 0.5), has x + y + z = 1.5),
  // although the triangle's bounding box overlaps the box: only the plane test separates them.
  EXPECT_FALSE(triangleBoxOverlap(c, half, {1.6f, 0, 0}, {0, 1.6f, 0}, {0, 0, 1.6f}));
  // x + y + z = 1.4 cuts the corner.
  EXPECT_TRUE(triangleBoxOverlap(c, half, {1.4f, 0, 0}, {0, 1.4f, 0}, {0, 0, 1.4f}));
  // In the plane z = 0 (which cuts the box) beside the box's edge x = y = 0.5, its bounding box
  // overlapping the box's: every point has x + y >= 1.1 > 1, so only the axis z x (0.2, -0.2, 0) (an
  // edge-cross axis) separates it.
  EXPECT_FALSE(triangleBoxOverlap(c, half, {0.45f, 0.65f, 0}, {0.65f, 0.45f, 0}, {1.5f, 1.5f, 0}));
  // Moved to x + y >= 0.9 it cuts the box's edge.
  EXPECT_TRUE(triangleBoxOverlap(c, half, {0.35f, 0.55f, 0}, {0.55f, 0.35f, 0}, {1.5f, 1.5f, 0}));
}
