// Test helpers shared by the fit, deformation and rating tests: the body data (pack + calibration) loaded
// once, calibrated bodies from sex, stature and mass, and generated chairs analysed as the app would.
#pragma once
#include <fstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "chairfit/body_calibration.h"
#include "chairfit/chair_analysis.h"
#include "chairfit/chair_generator.h"
#include "chairfit/glb_writer.h"
#include "files.h"

namespace chairfit::testing {

struct BodyData {
  BodyPack pack;
  BodyCalibration cal;
  bool ok = false;
};

// public/data/body-pack.bin and data/body-calibration.json, read once; ok is false when the pack is absent.
inline BodyData& bodyData() {
  static BodyData d = [] {
    BodyData x;
    std::vector<uint8_t> bytes;
    if (!readFileBytes(std::string(CHAIRFIT_DATA_DIR) + "/body-pack.bin", &bytes)) return x;
    if (!parseBodyPack(bytes.data(), bytes.size(), &x.pack).ok()) return x;
    std::ifstream jf(std::string(CHAIRFIT_SOURCE_DIR) + "/data/body-calibration.json");
    const auto j = nlohmann::json::parse(jf, nullptr, false);
    x.ok = !j.is_discarded() && parseBodyCalibration(j, &x.cal).ok();
    return x;
  }();
  return d;
}

inline Avatar calibratedBody(Sex sex, float stature_m, float mass_kg) {
  BodyParams p;
  p.sex = sex;
  p.stature_m = stature_m;
  p.mass_kg = mass_kg;
  Avatar a;
  EXPECT_TRUE(buildCalibratedBody(bodyData().pack, bodyData().cal, p, &a).ok());
  return a;
}

// A generated chair written as a labelled GLB and analysed.
inline ChairAnalysis generatedChair(const ChairDesign& design) {
  GeneratedChair chair;
  const Status g = generateChair(design, &chair);
  EXPECT_TRUE(g.ok()) << g.message;
  std::vector<uint8_t> glb;
  EXPECT_TRUE(writeChairGlb(chair, GlbWriteOptions{}, &glb).ok());
  ChairAnalysis a;
  EXPECT_TRUE(analyseChair(glb.data(), glb.size(), {}, ChairAnalysisOptions{}, &a).ok());
  return a;
}

}  // namespace chairfit::testing

#define REQUIRE_BODY_DATA() \
  if (!::chairfit::testing::bodyData().ok) GTEST_SKIP() << "public/data/body-pack.bin is absent: run npm run setup"
