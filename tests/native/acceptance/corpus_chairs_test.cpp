// Real chairs made by others (../shared/corpus/chairs): a seat found at the height read off a rendered
// side view, the back found where there is one, armrests where there are some, seats counted on the sofa
// and the bench. The expected values and how they were read are in tests/fixtures/corpus_chairs_expected.json
// (orthographic side/front/top renders and centre-line sections with a 1-5 cm grid from
// tools/render_views.py, read by eye; not computed from the vertices).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>

#include "chairfit/chair/chair_analysis.h"
#include "support/files.h"

using namespace chairfit;
using namespace chairfit::testing;

namespace {

// Reading tolerance for the seat's front height: +-2 cm (the table's stated accuracy for soft or curved
// seats), +-4 cm for the deck chair's sling, whose front height moves 2-5 cm with where the seat is
// taken to end (see its notes).
double heightTolerance(const std::string& file) { return file == "deck_chair.glb" ? 0.04 : 0.02; }

// Acceptable seat counts: the table's count, or its stated range for the game-scale sofa ("3 (2-3)").
bool seatCountOk(const std::string& file, int expected, size_t got) {
  if (file == "kenney_loungeSofa.glb") return got == 2 || got == 3;
  return int(got) == expected;
}

// The seat depth as read (front edge to the back's face, or to the rear edge), in the file's units, as
// [lowest, highest]: +-3 cm about the reading, and for the bar stool, whose hexagonal top bevels out from
// its flat top (z +-0.30) to its widest point (z +-0.332, the table's notes) with no back to end it, up to
// the bevel's widest point: its edges lie somewhere on the bevel.
std::pair<double, double> depthRange(const std::string& file, const nlohmann::json& e) {
  const double read = e["seatFrontZ_m"].get<double>() - e["seatRearZ_m"].get<double>();
  if (file == "kenney_stoolBar.glb") return {read - 0.03, 2 * 0.332 + 0.03};
  return {read - 0.03, read + 0.03};
}

}  // namespace

TEST(CorpusChairs, SeatsBacksArmsAndCounts) {
  std::vector<uint8_t> table;
  ASSERT_TRUE(readFileBytes(fixturesDir() + "/corpus_chairs_expected.json", &table));
  const auto expected = nlohmann::json::parse(table.begin(), table.end(), nullptr, false);
  ASSERT_FALSE(expected.is_discarded());
  std::vector<uint8_t> probe;
  if (!readFileBytes(corpusDir() + "/chairs/office_chair.glb", &probe))
    GTEST_SKIP() << "../shared/corpus is absent (" << corpusDir() << "): the corpus tests need it beside the checkout";

  std::printf("%-28s %8s %8s %6s %6s %6s %9s %9s\n", "file", "seat_h", "read_h", "seats", "back", "arms", "arm_top", "read_arm");
  int checked = 0;
  for (const auto& [file, e] : expected["chairs"].items()) {
    SCOPED_TRACE(file);
    const std::string path = corpusDir() + "/chairs/" + file;
    std::vector<uint8_t> data;
    ASSERT_TRUE(readFileBytes(path, &data)) << path;
    ChairAnalysis a;
    const Status s = analyseChair(data.data(), data.size(), externalsBeside(path, data), ChairAnalysisOptions{}, &a);
    ASSERT_TRUE(s.ok()) << s.message;
    ASSERT_FALSE(a.seats.empty());
    const auto& p = a.seats[0].parameters;
    const double readH = e["seatFrontHeight_m"].get<double>();
    const bool hasBack = e["hasBack"].get<bool>();
    const bool hasArms = e["hasArms"].get<bool>();
    size_t backTris = 0;
    for (Part part : a.triangleParts) backTris += (part == Part::Back || part == Part::Headrest);
    // Arm top above the floor, from the first seat that has an armrest beside it.
    double armTop = NAN;
    for (const auto& seat : a.seats)
      if (seat.parameters.armrestHeight_m && std::isnan(armTop)) armTop = *seat.parameters.armrestHeight_m + seat.referencePoint.y - a.floorY;
    std::printf("%-28s %8.3f %8.3f %6zu %6s %6s %9.3f %9.3f\n", file.c_str(), p.seatHeight_m, readH, a.seats.size(),
                p.backrestTop_m ? "yes" : "no", std::isnan(armTop) ? "no" : "yes", armTop,
                hasArms ? e["armTop_m"].get<double>() : NAN);

    EXPECT_NEAR(p.seatHeight_m, readH, heightTolerance(file));
    EXPECT_TRUE(seatCountOk(file, e["seatCount"].get<int>(), a.seats.size())) << "seats " << a.seats.size();
    EXPECT_EQ(p.backrestTop_m.has_value(), hasBack);
    EXPECT_EQ(backTris > 0, hasBack);
    if (hasBack) {
      // The back is towards -Z in every corpus file: the sitter faces +Z.
      EXPECT_GT(a.forward.z, 0.99f);
      EXPECT_NEAR(*p.backrestTop_m + a.seats[0].referencePoint.y - a.floorY, e["backTop_m"].get<double>(), 0.05);
    }
    EXPECT_EQ(!std::isnan(armTop), hasArms);
    if (hasArms && !std::isnan(armTop)) EXPECT_NEAR(armTop, e["armTop_m"].get<double>(), 0.03);
    ++checked;
  }
  EXPECT_EQ(checked, 15);
}

// The game-scale corpus chairs (those the analysis flags suspectScale) at real scale: at the suggested
// factor, and at the seat height the corpus README's "roughly 1.5x real" gives. Each measure of the
// scaled chair must be the side-view reading times the factor applied (the readings are of the file as
// drawn), within the reading accuracy scaled likewise, and no suspectScale warning may remain.
TEST(CorpusChairs, GameScaleChairsAtRealScale) {
  std::vector<uint8_t> table;
  ASSERT_TRUE(readFileBytes(fixturesDir() + "/corpus_chairs_expected.json", &table));
  const auto expected = nlohmann::json::parse(table.begin(), table.end(), nullptr, false);
  std::vector<uint8_t> probe;
  if (!readFileBytes(corpusDir() + "/chairs/office_chair.glb", &probe))
    GTEST_SKIP() << "../shared/corpus is absent (" << corpusDir() << "): the corpus tests need it beside the checkout";
  std::printf("%-26s %-16s %6s %8s %8s %8s %8s %6s\n", "file", "scale", "factor", "seat_h", "depth", "width", "back_top", "seats");
  int scaled = 0;
  for (const auto& [file, e] : expected["chairs"].items()) {
    SCOPED_TRACE(file);
    const std::string path = corpusDir() + "/chairs/" + file;
    std::vector<uint8_t> data;
    ASSERT_TRUE(readFileBytes(path, &data)) << path;
    const ExternalFiles ext = externalsBeside(path, data);
    ChairAnalysis drawn;
    ASSERT_TRUE(analyseChair(data.data(), data.size(), ext, ChairAnalysisOptions{}, &drawn).ok());
    const bool suspect = std::any_of(drawn.warnings.begin(), drawn.warnings.end(), [](const ChairWarning& w) { return w.code == "suspectScale"; });
    if (!suspect) continue;
    ++scaled;
    ScaleOptions autoScale, byHeight;
    autoScale.choice = ScaleChoice::Suggested;
    byHeight.choice = ScaleChoice::RealSeatHeight;
    byHeight.realSeatHeight_m = e["seatFrontHeight_m"].get<float>() / 1.5f;
    for (const ScaleOptions& so : {autoScale, byHeight}) {
      SCOPED_TRACE(scaleChoiceName(so.choice));
      ChairAnalysisOptions o;
      o.scale = so;
      ChairAnalysis a;
      const Status s = analyseChair(data.data(), data.size(), ext, o, &a);
      ASSERT_TRUE(s.ok()) << s.message;
      const float f = a.scale.factor;
      EXPECT_LT(f, 0.9f);
      for (const auto& w : a.warnings) EXPECT_NE(w.code, "suspectScale") << w.message;
      const auto& p = a.seats[0].parameters;
      const double readH = e["seatFrontHeight_m"].get<double>();
      const auto [depthLo, depthHi] = depthRange(file, e);
      std::printf("%-26s %-16s %6.3f %8.3f %8.3f %8.3f %8.3f %6zu\n", file.c_str(), scaleChoiceName(so.choice), f, p.seatHeight_m,
                  p.seatDepth_m, p.seatWidth_m, p.backrestTop_m ? *p.backrestTop_m + a.seats[0].referencePoint.y - a.floorY : NAN,
                  a.seats.size());
      EXPECT_NEAR(p.seatHeight_m, readH * f, heightTolerance(file) * f);
      if (so.choice == ScaleChoice::RealSeatHeight) EXPECT_NEAR(p.seatHeight_m, byHeight.realSeatHeight_m, 0.005);
      EXPECT_GE(p.seatDepth_m, depthLo * f);
      EXPECT_LE(p.seatDepth_m, depthHi * f);
      if (e["hasBack"].get<bool>()) {
        ASSERT_TRUE(p.backrestTop_m.has_value());
        EXPECT_NEAR(*p.backrestTop_m + a.seats[0].referencePoint.y - a.floorY, e["backTop_m"].get<double>() * f, 0.05 * f);
      }
      if (e["hasArms"].get<bool>()) {
        ASSERT_TRUE(p.armrestHeight_m.has_value());
        EXPECT_NEAR(*p.armrestHeight_m + a.seats[0].referencePoint.y - a.floorY, e["armTop_m"].get<double>() * f, 0.03 * f);
      }
      EXPECT_TRUE(seatCountOk(file, e["seatCount"].get<int>(), a.seats.size())) << "seats " << a.seats.size();
    }
  }
  EXPECT_EQ(scaled, 4);  // the four Kenney chairs the table calls game scale; the rest are drawn near real size
}
