// Calibration of the parametric body against ANSUR II: see body_calibration.h.
#include "chairfit/body/body_calibration.h"

#include <algorithm>
#include <cmath>

#include "chairfit/body/anthropometry.h"

namespace chairfit {
namespace {

constexpr const char* kNames[kCalibratedDimensions] = {"poplitealHeight_m", "buttockPoplitealLength_m", "hipBreadthSitting_m",
                                                       "sittingHeight_m",   "kneeHeight_m",             "sittingElbowHeight_m"};

Status readLinear(const nlohmann::json& j, const std::string& what, LinearInStatureMass* out) {
  if (!j.is_object() || !j.contains("a") || !j.contains("b") || !j.contains("c") || !j["a"].is_number() ||
      !j["b"].is_number() || !j["c"].is_number())
    return Status::error(StatusCode::InvalidInput, "body calibration: " + what + " needs numbers a, b, c");
  out->a = j["a"].get<float>();
  out->b = j["b"].get<float>();
  out->c = j["c"].get<float>();
  return Status::success();
}

Status readSex(const nlohmann::json& j, const std::string& sex, SexCalibration* out) {
  if (!j.contains("sexes") || !j["sexes"].contains(sex)) return Status::error(StatusCode::InvalidInput, "body calibration: no " + sex + " entry");
  const auto& s = j["sexes"][sex];
  for (int d = 0; d < kCalibratedDimensions; ++d) {
    if (!s.contains("dimensions") || !s["dimensions"].contains(kNames[d]))
      return Status::error(StatusCode::InvalidInput, std::string("body calibration: ") + sex + " lacks " + kNames[d]);
    Status st = readLinear(s["dimensions"][kNames[d]], sex + " " + kNames[d], &out->survey[d]);
    if (!st.ok()) return st;
  }
  if (!s.contains("model")) return Status::success();
  const auto& m = s["model"];
  for (int d = 0; d < kCalibratedDimensions; ++d) {
    if (!m.contains("dimensions") || !m["dimensions"].contains(kNames[d]))
      return Status::error(StatusCode::InvalidInput, std::string("body calibration: ") + sex + " model lacks " + kNames[d]);
    Status st = readLinear(m["dimensions"][kNames[d]], sex + " model " + kNames[d], &out->model[d]);
    if (!st.ok()) return st;
  }
  if (!m.contains("jacobian") || !m["jacobian"].is_object()) return Status::error(StatusCode::InvalidInput, "body calibration: model lacks a jacobian");
  for (const auto& [name, row] : m["jacobian"].items()) {
    std::array<float, kCalibratedDimensions> r{};
    for (int d = 0; d < kCalibratedDimensions; ++d) {
      if (!row.contains(kNames[d]) || !row[kNames[d]].is_number())
        return Status::error(StatusCode::InvalidInput, "body calibration: jacobian row " + name + " lacks " + kNames[d]);
      r[d] = row[kNames[d]].get<float>();
    }
    out->modifiers.push_back(name);
    out->jacobian.push_back(r);
  }
  out->hasModel = true;
  return Status::success();
}

using Jacobian = std::vector<std::array<double, kCalibratedDimensions>>;  // per modifier: d(dimension)/d(value)

// Tikhonov weight: a modifier value of 1 costs as much as a 1 cm residual, so the solution prefers small,
// plausible shape changes over large opposing ones.
constexpr double kLambda = 0.01 * 0.01;
constexpr float kMaxModifier = 2.0f;  // body_model.h allows |value| <= 2

// The modifier values m minimising sum_d w_d (sum_k J[k][d] m_k - b_d)^2 + kLambda |m|^2 within
// +-kMaxModifier: the normal equations (J^T W J + kLambda I) m = J^T W b by Gaussian elimination with
// partial pivoting (n <= ~16), then an active set (a value past a bound is fixed there and the rest
// solved again) so that a clamped modifier does not leave the others solved for the unclamped value.
std::vector<double> solveBounded(const Jacobian& J, const std::array<double, kCalibratedDimensions>& b,
                                 const std::array<float, kCalibratedDimensions>& w) {
  const size_t n = J.size();
  std::vector<double> m(n, 0.0);
  std::vector<bool> fixedAt(n, false);
  for (size_t pass = 0; pass <= n; ++pass) {
    std::vector<size_t> freeIdx;
    for (size_t k = 0; k < n; ++k)
      if (!fixedAt[k]) freeIdx.push_back(k);
    const size_t f = freeIdx.size();
    // Right-hand side less the fixed modifiers' contribution.
    std::array<double, kCalibratedDimensions> rb = b;
    for (size_t k = 0; k < n; ++k)
      if (fixedAt[k])
        for (int d = 0; d < kCalibratedDimensions; ++d) rb[d] -= J[k][d] * m[k];
    std::vector<std::vector<double>> A(f, std::vector<double>(f + 1, 0.0));
    for (size_t i = 0; i < f; ++i) {
      for (size_t k = 0; k < f; ++k) {
        double sum = 0;
        for (int d = 0; d < kCalibratedDimensions; ++d) sum += J[freeIdx[i]][d] * w[d] * J[freeIdx[k]][d];
        A[i][k] = sum + (i == k ? kLambda : 0.0);
      }
      double sum = 0;
      for (int d = 0; d < kCalibratedDimensions; ++d) sum += J[freeIdx[i]][d] * w[d] * rb[d];
      A[i][f] = sum;
    }
    for (size_t c = 0; c < f; ++c) {
      size_t piv = c;
      for (size_t i = c + 1; i < f; ++i)
        if (std::fabs(A[i][c]) > std::fabs(A[piv][c])) piv = i;
      std::swap(A[c], A[piv]);
      if (std::fabs(A[c][c]) < 1e-15) continue;
      for (size_t i = 0; i < f; ++i) {
        if (i == c) continue;
        const double q = A[i][c] / A[c][c];
        for (size_t k = c; k <= f; ++k) A[i][k] -= q * A[c][k];
      }
    }
    bool clamped = false;
    for (size_t i = 0; i < f; ++i) {
      double v = std::fabs(A[i][i]) > 1e-15 ? A[i][f] / A[i][i] : 0.0;
      if (std::fabs(v) > kMaxModifier) {
        v = v > 0 ? kMaxModifier : -kMaxModifier;
        fixedAt[freeIdx[i]] = true;
        clamped = true;
      }
      m[freeIdx[i]] = v;
    }
    if (!clamped) break;
  }
  return m;
}

// Weight of a dimension the user gave, against 1 for a predicted one (0.3 once any is given).
constexpr float kGivenWeight = 10.0f;

std::array<float, kCalibratedDimensions> weightsFor(const BodyParams& p) {
  std::array<float, kCalibratedDimensions> w;
  w.fill(1.0f);
  // Elbow rest height is barely predictable from stature and mass (R^2 0.02-0.12, ERGONOMICS.md), but
  // the survey mean is still the best guess for an armrest check.
  // With the user's own measurements, the predictions of the others are weaker guesses (knee height
  // follows a measured popliteal height, not the population line).
  if (p.poplitealHeight_m || p.buttockPoplitealLength_m || p.hipBreadthSitting_m || p.elbowRestHeight_m) w.fill(0.3f);
  if (p.poplitealHeight_m) w[int(CalibratedDimension::PoplitealHeight)] = kGivenWeight;
  if (p.buttockPoplitealLength_m) w[int(CalibratedDimension::ButtockPoplitealLength)] = kGivenWeight;
  if (p.hipBreadthSitting_m) w[int(CalibratedDimension::HipBreadthSitting)] = kGivenWeight;
  if (p.elbowRestHeight_m) w[int(CalibratedDimension::ElbowRestHeight)] = kGivenWeight;
  return w;
}

}  // namespace

const char* calibratedDimensionName(CalibratedDimension d) { return kNames[int(d)]; }

float calibratedDimensionOf(const Anthropometry& a, CalibratedDimension d) {
  switch (d) {
    case CalibratedDimension::PoplitealHeight: return a.poplitealHeight_m;
    case CalibratedDimension::ButtockPoplitealLength: return a.buttockPoplitealLength_m;
    case CalibratedDimension::HipBreadthSitting: return a.hipBreadthSitting_m;
    case CalibratedDimension::SittingHeight: return a.sittingHeight_m;
    case CalibratedDimension::KneeHeight: return a.kneeHeight_m;
    case CalibratedDimension::ElbowRestHeight: return a.sittingElbowHeight_m;
  }
  return 0;
}

Status parseBodyCalibration(const nlohmann::json& json, BodyCalibration* out) {
  *out = BodyCalibration{};
  Status s = readSex(json, "female", &out->female);
  if (!s.ok()) return s;
  return readSex(json, "male", &out->male);
}

std::array<float, kCalibratedDimensions> calibrationTargets(const BodyCalibration& cal, const BodyParams& p) {
  const SexCalibration& c = cal.forSex(p.sex);
  std::array<float, kCalibratedDimensions> t;
  for (int d = 0; d < kCalibratedDimensions; ++d) t[d] = c.survey[d].at(p.stature_m, p.mass_kg);
  if (p.poplitealHeight_m) t[int(CalibratedDimension::PoplitealHeight)] = *p.poplitealHeight_m;
  if (p.buttockPoplitealLength_m) t[int(CalibratedDimension::ButtockPoplitealLength)] = *p.buttockPoplitealLength_m;
  if (p.hipBreadthSitting_m) t[int(CalibratedDimension::HipBreadthSitting)] = *p.hipBreadthSitting_m;
  if (p.elbowRestHeight_m) t[int(CalibratedDimension::ElbowRestHeight)] = *p.elbowRestHeight_m;
  return t;
}

std::vector<BodyModifier> calibratedModifiers(const BodyCalibration& cal, const BodyParams& p) {
  const SexCalibration& c = cal.forSex(p.sex);
  std::vector<BodyModifier> out;
  if (!c.hasModel || c.modifiers.empty()) return out;
  const auto target = calibrationTargets(cal, p);
  std::array<float, kCalibratedDimensions> r;
  for (int d = 0; d < kCalibratedDimensions; ++d) r[d] = target[d] - c.model[d].at(p.stature_m, p.mass_kg);
  Jacobian J(c.jacobian.size());
  for (size_t k = 0; k < J.size(); ++k)
    for (int d = 0; d < kCalibratedDimensions; ++d) J[k][d] = c.jacobian[k][d];
  std::array<double, kCalibratedDimensions> b;
  for (int d = 0; d < kCalibratedDimensions; ++d) b[d] = r[d];
  const std::vector<double> m = solveBounded(J, b, weightsFor(p));
  for (size_t i = 0; i < m.size(); ++i) out.push_back({c.modifiers[i], float(m[i])});
  return out;
}

namespace {

using Dimensions = std::array<double, kCalibratedDimensions>;

Dimensions dimensionsOf(const Avatar& a) {
  Dimensions d;
  for (int i = 0; i < kCalibratedDimensions; ++i) d[i] = calibratedDimensionOf(a.anthropometry, CalibratedDimension(i));
  return d;
}

// One calibration of one body: what it aims at and with what weights, the modifiers' response (Jacobian),
// and the body built from the pack at a set of modifier values and measured.
struct Calibration {
  const BodyPack& pack;
  const BodyParams& params;
  BodyBuildOptions options;  // its modifiers: the current values
  std::array<float, kCalibratedDimensions> target_f{};  // calibrationTargets
  std::array<float, kCalibratedDimensions> w{};         // weightsFor
  Jacobian J;

  Status buildAndMeasure(const std::vector<BodyModifier>& mods, Avatar* a) const {
    BodyBuildOptions o = options;
    o.modifiers = mods;
    Status st = buildParametricBody(pack, params, a, o);
    if (!st.ok()) return st;
    a->massGiven = true;
    a->anthropometry.mass_kg = params.mass_kg;
    return measureAvatar(a);
  }
};

// From sex, stature and mass alone the six targets are the survey's own predictions: Newton steps on the
// measured dimensions with the fixed Jacobian, damped (0.7 of each step: the response is not linear), until
// every dimension is within 1.5 mm or after 6 steps (the held-out accuracy of
// BodyCalibration.HeldOutErrorAgainstTheRegressionFloor is measured with exactly this).
Status refineTowardPredictions(Calibration* c, Avatar* best) {
  const size_t n = c->J.size();
  for (int step = 0; step < 6; ++step) {
    const Dimensions d = dimensionsOf(*best);
    std::array<double, kCalibratedDimensions> r;
    double worst = 0;
    for (int i = 0; i < kCalibratedDimensions; ++i) {
      r[i] = c->target_f[i] - d[i];
      worst = std::max(worst, std::fabs(r[i]));
    }
    if (worst < 0.0015) break;
    const std::vector<double> dm = solveBounded(c->J, r, c->w);
    for (size_t k = 0; k < n; ++k)
      c->options.modifiers[k].value =
          std::max(-kMaxModifier, std::min(kMaxModifier, c->options.modifiers[k].value + 0.7f * float(dm[k])));
    Avatar refined;
    Status s = c->buildAndMeasure(c->options.modifiers, &refined);
    if (!s.ok()) return s;
    *best = std::move(refined);
  }
  return Status::success();
}

// Broyden's rank-one update (Broyden 1965, Math. Comp. 19: 577-593) of the Jacobian after a step from m to
// trial moved the dimensions from `before` to `after`: J += (observed change - predicted change) dm^T / |dm|^2.
void broydenUpdate(const std::vector<double>& m, const std::vector<double>& trial, const Dimensions& before,
                   const Dimensions& after, Jacobian* J) {
  const size_t n = J->size();
  double dm2 = 0;
  for (size_t k = 0; k < n; ++k) dm2 += (trial[k] - m[k]) * (trial[k] - m[k]);
  if (!(dm2 > 1e-12)) return;
  for (int i = 0; i < kCalibratedDimensions; ++i) {
    double predicted = 0;
    for (size_t k = 0; k < n; ++k) predicted += (*J)[k][i] * (trial[k] - m[k]);
    const double miss = (after[i] - before[i]) - predicted;
    for (size_t k = 0; k < n; ++k) (*J)[k][i] += miss * (trial[k] - m[k]) / dm2;
  }
}

// With the user's own measurements (weighted kGivenWeight against the predictions' 0.3) the targets conflict
// with how the body's dimensions move together (knee height follows the popliteal height), and the damped
// steps of refineTowardPredictions drift along directions the dimensions barely see (measured: the upper-arm
// length and the trunk height walking to their bounds while a given hip breadth slipped from 1.5 to 10 mm
// off). So: Gauss-Newton on the measured dimensions that solves for the modifier values themselves,
// regularised toward zero and bounded as the first solution is (the same objective, with the body's own
// response), the Jacobian corrected after every build by Broyden's update to what the body actually did: the
// stored one is measured at the unmodified mean body, and a modifier's effect changes with the others (hip
// depth narrows the hips nearly twice as much once the hips are widened). A step that does not lower the
// objective is halved, at most twice. Stops when the given dimensions are within 0.5 mm and the objective
// gains less than 1%, or after kMaxBuilds bodies.
Status refineTowardMeasurements(Calibration* c, Avatar* best) {
  constexpr int kMaxBuilds = 12;
  const size_t n = c->J.size();
  const auto& target = c->target_f;
  const auto& w = c->w;
  std::vector<double> m(n);
  for (size_t k = 0; k < n; ++k) m[k] = c->options.modifiers[k].value;
  auto objective = [&](const Dimensions& d, const std::vector<double>& mv) {
    double sum = 0;
    for (int i = 0; i < kCalibratedDimensions; ++i) sum += w[i] * (target[i] - d[i]) * (target[i] - d[i]);
    for (double v : mv) sum += kLambda * v * v;
    return sum;
  };
  Dimensions dims = dimensionsOf(*best);
  double score = objective(dims, m);
  auto worstMiss = [&]() {  // the largest miss over the given dimensions
    double worst = 0;
    for (int i = 0; i < kCalibratedDimensions; ++i)
      if (w[i] >= kGivenWeight) worst = std::max(worst, std::fabs(target[i] - dims[i]));
    return worst;
  };
  int builds = 1;
  bool done = false;
  while (!done && builds < kMaxBuilds) {
    std::array<double, kCalibratedDimensions> b;
    for (int i = 0; i < kCalibratedDimensions; ++i) {
      double jm = 0;
      for (size_t k = 0; k < n; ++k) jm += c->J[k][i] * m[k];
      b[i] = (target[i] - dims[i]) + jm;
    }
    const std::vector<double> next = solveBounded(c->J, b, w);
    bool improved = false;
    double t = 1.0;
    for (int halving = 0; halving < 3 && builds < kMaxBuilds; ++halving, t *= 0.5) {
      std::vector<double> trial(n);
      std::vector<BodyModifier> mods = c->options.modifiers;
      for (size_t k = 0; k < n; ++k) {
        trial[k] = m[k] + t * (next[k] - m[k]);
        mods[k].value = float(trial[k]);
      }
      Avatar a;
      Status s = c->buildAndMeasure(mods, &a);
      if (!s.ok()) return s;
      ++builds;
      const Dimensions d = dimensionsOf(a);
      broydenUpdate(m, trial, dims, d, &c->J);
      const double sc = objective(d, trial);
      if (sc < score) {
        const double gain = score - sc;
        m = trial;
        dims = d;
        score = sc;
        c->options.modifiers = mods;
        *best = std::move(a);
        improved = true;
        done = worstMiss() < 0.0005 && gain < 0.01 * score;
        break;
      }
    }
    if (!improved) break;
  }
  return Status::success();
}

}  // namespace

// The body at the first solution's modifiers (calibratedModifiers), then refined on the built body's own
// measured dimensions: toward the survey's predictions, or toward the user's measurements when given.
Status buildCalibratedBody(const BodyPack& pack, const BodyCalibration& cal, const BodyParams& params, Avatar* out) {
  Calibration c{pack, params, BodyBuildOptions{}, {}, weightsFor(params), {}};
  c.options.modifiers = calibratedModifiers(cal, params);
  Avatar best;
  Status s = c.buildAndMeasure(c.options.modifiers, &best);
  if (!s.ok()) return s;
  const SexCalibration& sc = cal.forSex(params.sex);
  if (!sc.hasModel || sc.modifiers.empty()) {
    *out = std::move(best);
    return Status::success();
  }
  c.target_f = calibrationTargets(cal, params);
  c.J.assign(sc.jacobian.size(), {});
  for (size_t k = 0; k < c.J.size(); ++k)
    for (int d = 0; d < kCalibratedDimensions; ++d) c.J[k][d] = sc.jacobian[k][d];
  const bool overrides = params.poplitealHeight_m || params.buttockPoplitealLength_m || params.hipBreadthSitting_m ||
                         params.elbowRestHeight_m;
  s = overrides ? refineTowardMeasurements(&c, &best) : refineTowardPredictions(&c, &best);
  if (!s.ok()) return s;
  *out = std::move(best);
  return Status::success();
}

}  // namespace chairfit
