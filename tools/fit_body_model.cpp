// Fits the "model" half of data/body-calibration.json (see wasm/include/chairfit/body/body_calibration.h):
// how the unmodified parametric body measures as a function of stature and mass (least squares over a
// grid of generated bodies spanning the ANSUR II range), and how each local modifier changes each
// dimension (central differences of +-0.5 on the survey's mean body). The survey half must be there
// already (tools/calibrate_body.mjs). Built natively as `chairfit_fit_body_model`:
//   build/native/chairfit_fit_body_model public/data/body-pack.bin data/body-calibration.json
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "chairfit/body/anthropometry.h"
#include "chairfit/body/body_calibration.h"
#include "chairfit/body/body_model.h"
#include "chairfit/body/body_pack.h"

using namespace chairfit;

namespace {

// The local targets the calibration may use (body_model.h lists what each moves).
const char* kModifiers[] = {"legs/lowerlegs-height", "legs/upperlegs-height", "hip/hip-scale-horiz",
                            "hip/hip-trans-vert",    "torso/torso-scale-vert", "arms/measure-upperarm-length",
                            "legs/measure-thigh-circ", "hip/hip-scale-depth"};

// ANSUR II means and SDs (ERGONOMICS.md): stature m, mass kg.
struct Population { float stature, statureSd, mass, massSd; };
const Population kFemale{1.629f, 0.064f, 67.8f, 11.0f};
const Population kMale{1.756f, 0.069f, 85.5f, 14.2f};

bool measure(const BodyPack& pack, Sex sex, float stature, float mass, const std::vector<BodyModifier>& mods,
             std::array<float, kCalibratedDimensions>* dims) {
  BodyParams p;
  p.sex = sex;
  p.stature_m = stature;
  p.mass_kg = mass;
  BodyBuildOptions o;
  o.modifiers = mods;
  Avatar a;
  Status s = buildParametricBody(pack, p, &a, o);
  if (s.ok()) s = measureAvatar(&a);
  if (!s.ok()) {
    std::fprintf(stderr, "fit_body_model: %s %.3f m %.1f kg: %s\n", sexName(sex), stature, mass, s.message.c_str());
    return false;
  }
  for (int d = 0; d < kCalibratedDimensions; ++d) (*dims)[d] = calibratedDimensionOf(a.anthropometry, CalibratedDimension(d));
  return true;
}

// Least squares y = a + b s + c m over the samples.
LinearInStatureMass fitLinear(const std::vector<std::array<float, 3>>& x, const std::vector<float>& y) {
  double S[3][3] = {{0}}, r[3] = {0};
  for (size_t i = 0; i < x.size(); ++i) {
    const double v[3] = {1.0, x[i][0], x[i][1]};
    for (int p = 0; p < 3; ++p) {
      for (int q = 0; q < 3; ++q) S[p][q] += v[p] * v[q];
      r[p] += v[p] * y[i];
    }
  }
  auto det = [](double m[3][3]) {
    return m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1]) - m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0]) +
           m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0]);
  };
  const double d = det(S);
  double sol[3];
  for (int k = 0; k < 3; ++k) {
    double m[3][3];
    for (int p = 0; p < 3; ++p)
      for (int q = 0; q < 3; ++q) m[p][q] = q == k ? r[p] : S[p][q];
    sol[k] = det(m) / d;
  }
  return {float(sol[0]), float(sol[1]), float(sol[2])};
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 3) {
    std::fprintf(stderr, "usage: chairfit_fit_body_model <body-pack.bin> <body-calibration.json>\n");
    return 2;
  }
  std::ifstream pf(argv[1], std::ios::binary);
  std::vector<uint8_t> bytes((std::istreambuf_iterator<char>(pf)), {});
  BodyPack pack;
  Status s = parseBodyPack(bytes.data(), bytes.size(), &pack);
  if (!s.ok()) { std::fprintf(stderr, "fit_body_model: %s\n", s.message.c_str()); return 2; }
  std::ifstream jf(argv[2]);
  nlohmann::json cal = nlohmann::json::parse(jf, nullptr, false);
  if (cal.is_discarded()) { std::fprintf(stderr, "fit_body_model: %s is not JSON\n", argv[2]); return 2; }

  for (Sex sex : {Sex::Female, Sex::Male}) {
    const Population& pop = sex == Sex::Male ? kMale : kFemale;
    std::vector<std::array<float, 3>> x;
    std::vector<std::vector<float>> y(kCalibratedDimensions);
    for (float zs : {-2.0f, -1.0f, 0.0f, 1.0f, 2.0f})
      for (float zm : {-1.5f, 0.0f, 1.5f}) {
        const float st = pop.stature + zs * pop.statureSd;
        // Mass follows stature (r ~ 0.5 in ANSUR): centre the mass grid on the stature's mean BMI.
        const float bmi = pop.mass / (pop.stature * pop.stature);
        const float m = bmi * st * st + zm * pop.massSd;
        std::array<float, kCalibratedDimensions> dims;
        if (!measure(pack, sex, st, m, {}, &dims)) continue;
        x.push_back({st, m, 0});
        for (int d = 0; d < kCalibratedDimensions; ++d) y[d].push_back(dims[d]);
      }
    nlohmann::json model;
    for (int d = 0; d < kCalibratedDimensions; ++d) {
      const LinearInStatureMass l = fitLinear(x, y[d]);
      double sse = 0;
      for (size_t i = 0; i < x.size(); ++i) sse += std::pow(y[d][i] - l.at(x[i][0], x[i][1]), 2);
      model["dimensions"][calibratedDimensionName(CalibratedDimension(d))] = {
          {"a", l.a}, {"b", l.b}, {"c", l.c}, {"rmse_m", std::sqrt(sse / std::max<size_t>(1, x.size()))}};
    }
    // Jacobian on the mean body.
    for (const char* name : kModifiers) {
      std::array<float, kCalibratedDimensions> up, down;
      if (!measure(pack, sex, pop.stature, pop.mass, {{name, 0.5f}}, &up) || !measure(pack, sex, pop.stature, pop.mass, {{name, -0.5f}}, &down))
        return 1;
      for (int d = 0; d < kCalibratedDimensions; ++d)
        model["jacobian"][name][calibratedDimensionName(CalibratedDimension(d))] = up[d] - down[d];
    }
    model["grid"] = {{"bodies", x.size()}, {"statureSd", {-2, -1, 0, 1, 2}}, {"massSd", {-1.5, 0, 1.5}}};
    cal["sexes"][sexName(sex)]["model"] = model;
  }
  std::ofstream out(argv[2]);
  out << cal.dump(1) << "\n";
  std::printf("%s\n", cal.dump(1).c_str());
  return 0;
}
