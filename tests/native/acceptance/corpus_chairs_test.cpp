// Real chairs made by others (../shared/corpus/chairs): a seat found at the height read off a rendered
// side view, the back found where there is one, armrests where there are some, seats counted on the sofa
// and the bench. The expected values and how they were read are in tests/fixtures/corpus_chairs_expected.json
// (orthographic side/front/top renders and centre-line sections with a 1-5 cm grid from
// tools/render_views.py, read by eye; not computed from the vertices).
#include <gtest/gtest.h>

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
