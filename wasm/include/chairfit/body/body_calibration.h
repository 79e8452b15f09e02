// Calibration of the parametric body against ANSUR II: from sex, stature and mass the
// body's measured seated dimensions (anthropometry.h) must match the survey.
//
// Two linear models per sex, both in data/body-calibration.json:
//  - survey:  dimension = a + b * stature + c * mass, least squares on the ANSUR calibration rows
//             (tools/calibrate_body.mjs); the held-out rows are never used to fit anything.
//  - model:   how the unmodified body measures (same form, fitted on a grid of generated bodies by
//             tools/fit_body_model.cpp) and how each local MakeHuman modifier changes each dimension
//             (a Jacobian measured by finite differences on the mean body).
// At run time the modifiers are the regularised least-squares solution of
//             J m = target - model(stature, mass),
// where target is the survey prediction, or the user's own measurement where one is given (overrides).
#pragma once
#include <array>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "chairfit/body/body_model.h"
#include "chairfit/core/status.h"

namespace chairfit {

// The calibrated dimensions, in this order everywhere.
enum class CalibratedDimension { PoplitealHeight = 0, ButtockPoplitealLength, HipBreadthSitting, SittingHeight, KneeHeight, ElbowRestHeight };
constexpr int kCalibratedDimensions = 6;
// "poplitealHeight_m", "buttockPoplitealLength_m", "hipBreadthSitting_m", "sittingHeight_m", "kneeHeight_m",
// "sittingElbowHeight_m" (the Anthropometry / ANSUR names used in the JSON).
const char* calibratedDimensionName(CalibratedDimension d);
float calibratedDimensionOf(const Anthropometry& a, CalibratedDimension d);

struct LinearInStatureMass {
  float a = 0, b = 0, c = 0;  // value = a + b * stature_m + c * mass_kg
  float at(float stature, float mass) const { return a + b * stature + c * mass; }
};

struct SexCalibration {
  std::array<LinearInStatureMass, kCalibratedDimensions> survey{};
  std::array<LinearInStatureMass, kCalibratedDimensions> model{};
  std::vector<std::string> modifiers;                              // BodyPack modifier names
  std::vector<std::array<float, kCalibratedDimensions>> jacobian;  // per modifier: d(dimension)/d(value), metres
  bool hasModel = false;
};

struct BodyCalibration {
  SexCalibration female, male;
  const SexCalibration& forSex(Sex s) const { return s == Sex::Male ? male : female; }
};

// Reads data/body-calibration.json (the survey part is required; the model part may be absent while it
// is being fitted, and then no modifiers are applied).
Status parseBodyCalibration(const nlohmann::json& json, BodyCalibration* out);

// Survey predictions for these params, with the user's overrides in place of the predictions.
std::array<float, kCalibratedDimensions> calibrationTargets(const BodyCalibration& cal, const BodyParams& params);

// The modifiers that make the body's dimensions match calibrationTargets (see the header comment).
// Dimensions the user gave weigh 10, the predicted ones then 0.3 (1 without overrides), so an override is
// honoured first. Values are kept small by a Tikhonov term and within +-2 (an active set: a modifier at a
// bound is fixed there and the others solved again).
std::vector<BodyModifier> calibratedModifiers(const BodyCalibration& cal, const BodyParams& params);

// The body from four numbers: buildParametricBody with calibratedModifiers, measureAvatar, then
// corrections on the measured dimensions (a build and a measurement each). From sex, stature and mass
// alone: up to six damped Newton steps until every dimension is within 1.5 mm. With overrides: a
// regularised, bounded Gauss-Newton on the modifier values with Broyden updates of the Jacobian, at most
// 12 builds, until the given dimensions are within 0.5 mm (they end within ~2 mm 3 cm either side of the
// prediction; the issue asks for 5).
Status buildCalibratedBody(const BodyPack& pack, const BodyCalibration& cal, const BodyParams& params, Avatar* out);

}  // namespace chairfit
