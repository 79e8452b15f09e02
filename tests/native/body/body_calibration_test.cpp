// Calibration of the parametric body on ANSUR II: on the held-out rows
// (every fifth even subject, never used by tools/calibrate_body.mjs or tools/fit_body_model.cpp) the body
// built from sex, stature and mass alone matches each seated dimension with a mean absolute error within
// 1.3x the "floor" (the survey regression's own held-out error), popliteal height within 15 mm and
// buttock-popliteal length within 20 mm. And the user's own measurements are met within 5 mm (alone or
// together, 3 cm either side of the prediction).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <tuple>
#include <vector>

#include "chairfit/body/anthropometry.h"
#include "chairfit/body/body_calibration.h"
#include "support/files.h"
#include "support/generated.h"

using namespace chairfit;
using namespace chairfit::testing;

namespace {

struct AnsurRow {
  int id = 0;
  float stature = 0, mass = 0;
  std::array<float, kCalibratedDimensions> dims{};
};

// ANSUR II column (mm) of each calibrated dimension.
const char* kColumns[kCalibratedDimensions] = {"poplitealheight", "buttockpopliteallength", "hipbreadthsitting",
                                               "sittingheight",   "kneeheightsitting",      "elbowrestheight"};

std::vector<AnsurRow> readAnsur(const std::string& path) {
  std::ifstream f(path);
  std::vector<AnsurRow> rows;
  std::string line;
  if (!std::getline(f, line)) return rows;
  std::map<std::string, int> col;
  {
    std::stringstream ss(line);
    std::string c;
    for (int i = 0; std::getline(ss, c, ','); ++i) {
      for (auto& ch : c) ch = char(std::tolower(static_cast<unsigned char>(ch)));
      while (!c.empty() && (c.back() == '\r' || c.back() == ' ')) c.pop_back();
      col[c] = i;
    }
  }
  while (std::getline(f, line)) {
    std::vector<std::string> v;
    std::stringstream ss(line);
    std::string c;
    while (std::getline(ss, c, ',')) v.push_back(c);
    AnsurRow r;
    r.id = std::atoi(v[col["subjectid"]].c_str());
    r.stature = std::atof(v[col["stature"]].c_str()) / 1000.0f;
    r.mass = std::atof(v[col["weightkg"]].c_str()) / 10.0f;
    for (int d = 0; d < kCalibratedDimensions; ++d) r.dims[d] = std::atof(v[col[kColumns[d]]].c_str()) / 1000.0f;
    rows.push_back(r);
  }
  return rows;
}

bool isHeldOut(const AnsurRow& r) { return (r.id / 2) % 5 == 0; }


}  // namespace

TEST(BodyCalibration, HeldOutErrorAgainstTheRegressionFloor) {
  BodyData& fx = bodyData();
  ASSERT_TRUE(fx.ok) << "the body pack (npm run setup) and data/body-calibration.json are needed";
  const std::string dir = CHAIRFIT_ANSUR_DIR;
  std::vector<AnsurRow> probe = readAnsur(dir + "/ansur2_female_even.csv");
  if (probe.empty()) GTEST_SKIP() << "../shared/data/ansur is absent (" << dir << "): the calibration test needs it";
  std::printf("held-out mean absolute error, mm (model = body from sex, stature, mass; floor = the survey regression)\n");
  std::printf("%-7s %-26s %6s %8s %8s %6s\n", "sex", "dimension", "rows", "model", "floor", "ratio");
  for (const auto& [sex, file] : {std::pair<Sex, const char*>{Sex::Female, "ansur2_female_even.csv"}, {Sex::Male, "ansur2_male_even.csv"}}) {
    std::vector<AnsurRow> rows;
    for (const auto& r : readAnsur(dir + "/" + file))
      if (isHeldOut(r)) rows.push_back(r);
    // Every third held-out subject keeps the test quick (66 women, 136 men).
    std::vector<AnsurRow> sample;
    for (size_t i = 0; i < rows.size(); i += 3) sample.push_back(rows[i]);
    std::array<double, kCalibratedDimensions> errModel{}, errFloor{};
    int n = 0;
    for (const auto& r : sample) {
      BodyParams p;
      p.sex = sex;
      p.stature_m = r.stature;
      p.mass_kg = r.mass;
      Avatar a;
      const Status s = buildCalibratedBody(fx.pack, fx.cal, p, &a);
      ASSERT_TRUE(s.ok()) << "subject " << r.id << ": " << s.message;
      const auto pred = calibrationTargets(fx.cal, p);
      for (int d = 0; d < kCalibratedDimensions; ++d) {
        errModel[d] += std::fabs(calibratedDimensionOf(a.anthropometry, CalibratedDimension(d)) - r.dims[d]);
        errFloor[d] += std::fabs(pred[d] - r.dims[d]);
      }
      ++n;
    }
    for (int d = 0; d < kCalibratedDimensions; ++d) {
      const double m = errModel[d] / n * 1000, f = errFloor[d] / n * 1000;
      std::printf("%-7s %-26s %6d %8.1f %8.1f %6.2f\n", sexName(sex), calibratedDimensionName(CalibratedDimension(d)), n, m, f, m / f);
      if (CalibratedDimension(d) == CalibratedDimension::ElbowRestHeight) continue;  // not in the five
      EXPECT_LE(m, 1.3 * f) << sexName(sex) << " " << calibratedDimensionName(CalibratedDimension(d));
      if (CalibratedDimension(d) == CalibratedDimension::PoplitealHeight) EXPECT_LE(m, 15.0);
      if (CalibratedDimension(d) == CalibratedDimension::ButtockPoplitealLength) EXPECT_LE(m, 20.0);
    }
  }
}

// The user's own measurements ("a user who knows their popliteal height, buttock-popliteal
// length, hip breadth or elbow rest height can give them, and the body then matches each within 5 mm"):
// for a woman and a man, each measurement alone and all four together, 3 cm above and below the survey's
// prediction for their stature and mass (1.6-2.3 residual SDs: PH 13, BPL 19, HB 18, ERH 25 mm), and
// four together with alternating signs; plus three sets a user might bring (within about two residual SDs).
TEST(BodyCalibration, OverridesAreMetWithin5mm) {
  BodyData& fx = bodyData();
  ASSERT_TRUE(fx.ok);
  constexpr float kOverrideTolerance_m = 0.005f;  // (above)
  const CalibratedDimension dims[4] = {CalibratedDimension::PoplitealHeight, CalibratedDimension::ButtockPoplitealLength,
                                       CalibratedDimension::HipBreadthSitting, CalibratedDimension::ElbowRestHeight};
  auto setOverride = [](BodyParams* p, int k, float v) {
    if (k == 0) p->poplitealHeight_m = v;
    if (k == 1) p->buttockPoplitealLength_m = v;
    if (k == 2) p->hipBreadthSitting_m = v;
    if (k == 3) p->elbowRestHeight_m = v;
  };
  struct Case { std::string what; BodyParams params; };
  std::vector<Case> cases;
  for (const auto& [sex, st, mass] : {std::tuple<Sex, float, float>{Sex::Female, 1.60f, 60.0f}, {Sex::Male, 1.80f, 80.0f}}) {
    BodyParams plain;
    plain.sex = sex;
    plain.stature_m = st;
    plain.mass_kg = mass;
    const auto pred = calibrationTargets(fx.cal, plain);
    char buf[64];
    for (float sgn : {-1.0f, 1.0f}) {
      for (int k = 0; k < 4; ++k) {
        BodyParams p = plain;
        setOverride(&p, k, pred[int(dims[k])] + sgn * 0.03f);
        std::snprintf(buf, sizeof(buf), "%s %.2f m %.0f kg, %s %+.0f cm", sexName(sex), st, mass,
                      calibratedDimensionName(dims[k]), sgn * 3);
        cases.push_back({buf, p});
      }
      BodyParams all = plain, mixed = plain;
      for (int k = 0; k < 4; ++k) {
        setOverride(&all, k, pred[int(dims[k])] + sgn * 0.03f);
        setOverride(&mixed, k, pred[int(dims[k])] + (k % 2 ? -sgn : sgn) * 0.03f);
      }
      std::snprintf(buf, sizeof(buf), "%s %.2f m %.0f kg, all four %+.0f cm", sexName(sex), st, mass, sgn * 3);
      cases.push_back({buf, all});
      std::snprintf(buf, sizeof(buf), "%s %.2f m %.0f kg, all four %+.0f/%+.0f cm", sexName(sex), st, mass, sgn * 3, -sgn * 3);
      cases.push_back({buf, mixed});
    }
  }
  struct Given { Sex sex; float st, mass, ph, bpl, hb, erh; };
  for (const Given& g : {Given{Sex::Female, 1.60f, 60.0f, 0.410f, 0.460f, 0.420f, 0.250f},
                         Given{Sex::Male, 1.80f, 80.0f, 0.420f, 0.540f, 0.360f, 0.220f},
                         Given{Sex::Male, 1.70f, 95.0f, 0.425f, 0.500f, 0.400f, 0.270f}}) {
    BodyParams p;
    p.sex = g.sex;
    p.stature_m = g.st;
    p.mass_kg = g.mass;
    setOverride(&p, 0, g.ph);
    setOverride(&p, 1, g.bpl);
    setOverride(&p, 2, g.hb);
    setOverride(&p, 3, g.erh);
    cases.push_back({std::string(sexName(g.sex)) + " " + std::to_string(g.st).substr(0, 4) + " m " +
                         std::to_string(int(g.mass)) + " kg, a user's four",
                     p});
  }
  std::printf("%-58s %8s %8s %8s %8s   (built - given, mm)\n", "override case", "PH", "BPL", "HB", "ERH");
  float worst = 0;
  for (const Case& c : cases) {
    Avatar a;
    ASSERT_TRUE(buildCalibratedBody(fx.pack, fx.cal, c.params, &a).ok()) << c.what;
    const auto want = calibrationTargets(fx.cal, c.params);
    std::printf("%-58s", c.what.c_str());
    const bool given[4] = {bool(c.params.poplitealHeight_m), bool(c.params.buttockPoplitealLength_m),
                           bool(c.params.hipBreadthSitting_m), bool(c.params.elbowRestHeight_m)};
    for (int k = 0; k < 4; ++k) {
      if (!given[k]) { std::printf(" %8s", "-"); continue; }
      const float e = calibratedDimensionOf(a.anthropometry, dims[k]) - want[int(dims[k])];
      std::printf(" %+8.1f", e * 1000);
      worst = std::max(worst, std::fabs(e));
      EXPECT_LE(std::fabs(e), kOverrideTolerance_m) << c.what << ": " << calibratedDimensionName(dims[k]);
    }
    std::printf("\n");
    // The stature stays as requested (the solve's tolerance is 0.2 mm, body_model.h; 1 mm here for the
    // measured mesh).
    EXPECT_NEAR(a.anthropometry.stature_m, c.params.stature_m, 0.001f) << c.what;
  }
  std::printf("worst override miss: %.1f mm over %zu cases\n", worst * 1000, cases.size());
}
