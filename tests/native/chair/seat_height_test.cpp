// An adjustable seat height (seat_height.h): the lifted parts move, the base and the floor stay, and the moved
// chair measures as a chair built at that height would.
#include <gtest/gtest.h>

#include "chairfit/chair/chair_generator.h"
#include "chairfit/chair/seat_height.h"
#include "chairfit/io/glb_writer.h"
#include "support/generated.h"

using namespace chairfit;
using namespace chairfit::testing;

TEST(SeatHeight, LiftsSeatBackAndArmsAndKeepsTheBase) {
  ChairAnalysis chair = generatedChair(defaultDesign(ChairKind::Office));
  const ChairAnalysis before = chair;
  const float h0 = before.seats[0].parameters.seatHeight_m;
  ASSERT_TRUE(setSeatHeight(&chair, 0, h0 + 0.05f).ok());
  EXPECT_NEAR(chair.seats[0].parameters.seatHeight_m, h0 + 0.05f, 1e-6f);
  EXPECT_NEAR(chair.seats[0].referencePoint.y, before.seats[0].referencePoint.y + 0.05f, 1e-6f);
  EXPECT_EQ(chair.floorY, before.floorY);
  const auto& p = chair.seats[0].parameters;
  const auto& q = before.seats[0].parameters;
  EXPECT_EQ(p.seatDepth_m, q.seatDepth_m);
  EXPECT_EQ(p.armrestHeight_m, q.armrestHeight_m);
  EXPECT_EQ(p.backrestTop_m, q.backrestTop_m);
  size_t lifted = 0, kept = 0;
  for (size_t t = 0; t < chair.scene.mesh.triangleCount(); ++t) {
    const float dy = chair.scene.mesh.vertex(t, 0).y - before.scene.mesh.vertex(t, 0).y;
    const Part part = chair.triangleParts[t];
    if (part == Part::Seat || part == Part::Back || part == Part::Arm) { EXPECT_NEAR(dy, 0.05f, 1e-5f); ++lifted; }
    else if (dy == 0) ++kept;
  }
  EXPECT_GT(lifted, 0u);
  EXPECT_GT(kept, 0u);  // the star base and the column stay on the floor
}

TEST(SeatHeight, TheMovedChairMeasuresAtItsNewHeight) {
  // The moved mesh written out without labels and analysed from scratch (automatic segmentation) measures
  // the new seat height, as the unmoved mesh measures the old one.
  auto measure = [](const ChairAnalysis& a) {
    std::vector<uint8_t> glb;
    EXPECT_TRUE(writeMeshGlb(a.scene.mesh, "chair", "", GlbWriteOptions{}, &glb).ok());
    ChairAnalysis b;
    EXPECT_TRUE(analyseChair(glb.data(), glb.size(), {}, ChairAnalysisOptions{}, &b).ok());
    return b.seats.at(0).parameters.seatHeight_m;
  };
  ChairAnalysis chair = generatedChair(defaultDesign(ChairKind::Office));
  const float plain = measure(chair);
  for (float dy : {-0.06f, 0.04f}) {
    ChairAnalysis moved = chair;
    ASSERT_TRUE(setSeatHeight(&moved, 0, chair.seats[0].parameters.seatHeight_m + dy).ok());
    EXPECT_NEAR(measure(moved) - plain, dy, 0.003f) << dy;
  }
}

TEST(SeatHeight, RefusesAMissingSeatAndABadHeight) {
  ChairAnalysis chair = generatedChair(defaultDesign(ChairKind::Dining));
  EXPECT_EQ(setSeatHeight(&chair, 3, 0.45f).code, StatusCode::InvalidInput);
  EXPECT_EQ(setSeatHeight(&chair, 0, -0.1f).code, StatusCode::InvalidInput);
  EXPECT_EQ(setSeatHeight(&chair, 0, std::nanf("")).code, StatusCode::InvalidInput);
}
