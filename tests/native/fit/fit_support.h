// Helpers of the fit's tests: calibrated bodies with their skinners (cached by size), generated chairs
// analysed as the app would, and one fit.
#pragma once
#include <map>
#include <memory>
#include <string>

#include <gtest/gtest.h>

#include "chairfit/body/body_calibration.h"
#include "chairfit/body/skinning.h"
#include "chairfit/fit/sitting_pose.h"
#include "support/generated.h"

namespace chairfit::testing {

struct FitBody {
  Avatar avatar;
  Skinner skinner;
};

// A calibrated reference body, optionally with its buttock-popliteal length overridden (metres).
inline const FitBody& fitBody(const ReferenceBody& p, float bplOverride = 0) {
  static std::map<std::string, std::unique_ptr<FitBody>> cache;
  const std::string key = std::string(p.name) + std::to_string(p.stature_m) + "/" + std::to_string(bplOverride);
  auto it = cache.find(key);
  if (it != cache.end()) return *it->second;
  auto b = std::make_unique<FitBody>();
  BodyParams params = paramsOf(p);
  if (bplOverride > 0) params.buttockPoplitealLength_m = bplOverride;
  const Status s = buildCalibratedBody(bodyData().pack, bodyData().cal, params, &b->avatar);
  EXPECT_TRUE(s.ok()) << s.message;
  EXPECT_TRUE(b->skinner.build(b->avatar.mesh, b->avatar.joints, b->avatar.skin).ok());
  return *cache.emplace(key, std::move(b)).first->second;
}

inline FitResult fitOn(const ChairAnalysis& chair, const FitBody& b, size_t seat = 0, FitOptimizer optimizer = FitOptimizer::HillClimbing) {
  FitOptions o;
  o.seatIndex = seat;
  o.optimizer = optimizer;
  FitResult r;
  const Status s = fitSittingPose(chair, b.avatar, &b.skinner, o, &r);
  EXPECT_TRUE(s.ok()) << s.message;
  return r;
}

}  // namespace chairfit::testing
