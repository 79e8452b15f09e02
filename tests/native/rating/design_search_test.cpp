// Design optimisation (the designer mode; paper Sec 6.3): the search improves a poorly sized chair for
// a body, changes the parameters that were out of range, and never returns a worse design.
#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>

#include "chairfit/body/body_calibration.h"
#include "chairfit/rating/design_search.h"
#include "support/files.h"
#include "support/generated.h"

using namespace chairfit;
using namespace chairfit::testing;

TEST(DesignSearch, ImprovesAPoorlySizedChairForABody) {
  REQUIRE_BODY_DATA();
  BodyPack& pack = bodyData().pack;
  BodyCalibration& cal = bodyData().cal;
  BodyParams p;
  p.sex = Sex::Female;
  p.stature_m = 1.55f;
  p.mass_kg = 55.0f;
  Avatar woman;
  ASSERT_TRUE(buildCalibratedBody(pack, cal, p, &woman).ok());
  ChairDesign start = defaultDesign(ChairKind::Dining);
  start.seatHeight_m = 0.52f;  // far above her popliteal height
  start.seatDepth_m = 0.50f;   // deeper than her thighs
  DesignSearchOptions o;
  o.maxEvaluations = 24;
  DesignSearchResult r;
  const Status s = suggestDesign(start, {&woman}, o, &r);
  ASSERT_TRUE(s.ok()) << s.message;
  std::printf("design search: %.1f -> %.1f in %d evaluations:", r.start.meanScore, r.best.meanScore, r.evaluations);
  for (const auto& c : r.changed) std::printf(" [%s]", c.c_str());
  std::printf("\n");
  EXPECT_GT(r.best.meanScore, r.start.meanScore + 5.0f);
  EXPECT_LT(r.best.design.seatHeight_m, start.seatHeight_m);
  EXPECT_LE(r.evaluations, o.maxEvaluations);
  for (size_t i = 1; i < r.history.size(); ++i) EXPECT_GE(r.history[i], r.history[i - 1]);
}
