// The automatic segmentation (chair/chair_segmentation.h) of a box chair whose every triangle's label,
// the facing direction, the seat's width and the seat's thickness can be said by hand.
#include <gtest/gtest.h>

#include "chairfit/chair/chair_segmentation.h"
#include "support/gltf_builder.h"

using namespace chairfit;
using chairfit::testing::addBox;

namespace {

// Seen from the side (the sitter faces +Z, to the right), metres:
//
//   y 0.85        +--+
//                 |  |  back: x -0.22..0.22, z -0.25..-0.22, y 0.48..0.85
//                 |  |  (behind the seat and 3 cm above it, so no face of it touches the seat)
//     0.48        +--+
//     0.45           +--------------+  seat board: x -0.22..0.22, z -0.21..0.21, y 0.42..0.45
//     0.42           +--------------+
//     0.40             ||        ||    four legs 3 x 3 cm, y 0..0.40 (2 cm below the board)
//                      ||        ||
//     0       ---------++--------++------- floor
//             z: -0.25 -0.21        0.21
//
// Triangles 0-11 are the seat board, 12-23 the back, 24-71 the legs (addBox: 12 per box).
TriangleMesh boxChair() {
  TriangleMesh m;
  addBox({-0.22f, 0.42f, -0.21f}, {0.22f, 0.45f, 0.21f}, &m.positions, &m.indices);
  addBox({-0.22f, 0.48f, -0.25f}, {0.22f, 0.85f, -0.22f}, &m.positions, &m.indices);
  for (float x : {-0.20f, 0.17f})
    for (float z : {-0.19f, 0.16f}) addBox({x, 0.0f, z}, {x + 0.03f, 0.40f, z + 0.03f}, &m.positions, &m.indices);
  return m;
}

}  // namespace

TEST(ChairSegmentation, BoxChairByHand) {
  const TriangleMesh mesh = boxChair();
  ASSERT_EQ(mesh.triangleCount(), 72u);
  SegmentationResult r;
  ASSERT_TRUE(segmentChair(mesh, PriorLabels{std::vector<Part>(72, Part::Unknown), {}}, {}, SegmentationOptions{}, &r).ok());
  // The back's front face looks at the seat from behind it: the sitter faces +Z, their right is -X.
  EXPECT_EQ(r.frame.forward, glm::vec3(0, 0, 1));
  EXPECT_EQ(r.frame.right, glm::vec3(-1, 0, 0));
  EXPECT_EQ(r.frame.floorY, 0.0f);
  EXPECT_TRUE(r.hasBack);
  EXPECT_TRUE(r.arms.empty());
  ASSERT_EQ(r.seats.size(), 1u);
  const SeatPiece& seat = r.seats[0];
  EXPECT_EQ(seat.leftArm, -1);
  EXPECT_EQ(seat.rightArm, -1);
  // The seat spans the board's width, u = -x from -0.22 to 0.22, to within a height-map cell.
  EXPECT_NEAR(seat.uMin, -0.22f, r.cellSize_m);
  EXPECT_NEAR(seat.uMax, 0.22f, r.cellSize_m);
  for (const glm::vec3& cell : seat.cells) ASSERT_NEAR(cell.y, 0.45f, 1e-6f);
  // Its cells cover the board's top, 0.44 x 0.42 m, to within a cell's width along the rim.
  const float area = float(seat.cells.size()) * r.cellSize_m * r.cellSize_m;
  EXPECT_NEAR(area, 0.44f * 0.42f, 2 * (0.44f + 0.42f) * r.cellSize_m);
  EXPECT_NEAR(r.seatThickness_m, 0.03f, 1e-4f);
  for (size_t t = 0; t < 72; ++t) {
    const Part expected = t < 12 ? Part::Seat : t < 24 ? Part::Back : Part::Other;
    EXPECT_EQ(r.labels[t], expected) << "triangle " << t;
  }
}

// A label already known is kept, and the rest is found around it.
TEST(ChairSegmentation, KeepsKnownLabels) {
  const TriangleMesh mesh = boxChair();
  std::vector<Part> prior(72, Part::Unknown);
  for (size_t t = 24; t < 36; ++t) prior[t] = Part::Footrest;  // one leg, labelled (wrongly, but known)
  SegmentationResult r;
  ASSERT_TRUE(segmentChair(mesh, PriorLabels{prior, {}}, {}, SegmentationOptions{}, &r).ok());
  for (size_t t = 24; t < 36; ++t) EXPECT_EQ(r.labels[t], Part::Footrest) << t;
  for (size_t t = 0; t < 12; ++t) EXPECT_EQ(r.labels[t], Part::Seat) << t;
}

// A post with a 5 x 5 cm top has nowhere to sit: NoSeat, with a message saying why.
TEST(ChairSegmentation, APostIsNoSeat) {
  TriangleMesh m;
  addBox({0, 0, 0}, {0.05f, 0.45f, 0.05f}, &m.positions, &m.indices);
  SegmentationResult r;
  const Status s = segmentChair(m, PriorLabels{std::vector<Part>(m.triangleCount(), Part::Unknown), {}}, {}, SegmentationOptions{}, &r);
  EXPECT_EQ(s.code, StatusCode::NoSeat);
  EXPECT_NE(s.message.find("12 x 12 cm"), std::string::npos) << s.message;
}
