// Parametric bodies from the MakeHuman body pack (body_model.h). Slider interpolation follows
// BODY-MODEL.md (MakeHuman's macro modifiers, anny's anchor convention): every macro slider gets linear
// interpolation coefficients over its anchors, and a combined target's weight is the product of the
// coefficients of the sliders it depends on. Blending happens on the symmetric half mesh (body_pack.h)
// and is mirrored out at the end.
#include "chairfit/body/body_model.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace chairfit {
namespace {

Status invalid(const std::string& m) { return Status::error(StatusCode::InvalidInput, m); }

std::string fmt(const char* f, double a) {
  char buf[256];
  std::snprintf(buf, sizeof buf, f, a);
  return buf;
}

// Linear interpolation coefficients of x over increasing anchors (c has anchors.size() entries).
// Outside the anchors: clamped, or the end segment extended when `extrapolate`.
void coefficients(float x, const std::vector<float>& a, bool extrapolate, float* c) {
  const size_t n = a.size();
  std::fill(c, c + n, 0.0f);
  if (n == 1) { c[0] = 1; return; }
  size_t seg = 0;  // segment [a[seg], a[seg+1]]
  if (x <= a[0]) {
    if (!extrapolate) { c[0] = 1; return; }
    seg = 0;
  } else if (x >= a[n - 1]) {
    if (!extrapolate) { c[n - 1] = 1; return; }
    seg = n - 2;
  } else {
    while (seg + 2 < n && x > a[seg + 1]) ++seg;
  }
  const float t = (x - a[seg]) / (a[seg + 1] - a[seg]);
  c[seg] = 1 - t;
  c[seg + 1] = t;
}

bool finite(float v) { return std::isfinite(v); }

Status checkSliders(const BodyPack& pack, const BodySliders& s) {
  if (!finite(s.gender) || !finite(s.age) || !finite(s.muscle) || !finite(s.weight) || !finite(s.height))
    return invalid("body sliders must be finite numbers");
  if (!(s.inflate_m >= 0 && s.inflate_m <= 0.3f)) return invalid("inflate_m must be within 0-0.3 m");
  for (const auto& m : s.modifiers) {
    if (pack.findModifier(m.name) < 0) return invalid("unknown body modifier '" + m.name + "'");
    if (!finite(m.value) || std::abs(m.value) > 2)
      return invalid("body modifier '" + m.name + "' value must be within -2..2");
  }
  return Status::success();
}

// Per-target weights for the sliders. The height slider's coefficients are (1 - h, h) for min / max
// height, without clamping (vertices are linear in it).
std::vector<float> targetWeights(const BodyPack& pack, const BodySliders& s) {
  std::vector<float> w(pack.targets.size(), 0.0f);
  std::vector<float> cg(pack.genderAnchors.size()), ca(pack.ageAnchors.size()), cm(pack.muscleAnchors.size()),
      cw(pack.weightAnchors.size());
  coefficients(s.gender, pack.genderAnchors, false, cg.data());
  coefficients(s.age, pack.ageAnchors, false, ca.data());
  coefficients(s.muscle, pack.muscleAnchors, false, cm.data());
  coefficients(s.weight, pack.weightAnchors, true, cw.data());
  const float ch[2] = {1 - s.height, s.height};
  for (const auto& e : pack.macro) {
    float c = cg[e.gender] * ca[e.age];
    if (e.kind != BodyMacroKind::RaceMix) c *= cm[e.muscle] * cw[e.weight];
    if (e.kind == BodyMacroKind::Height) c *= ch[e.variant];
    w[e.target] += c;
  }
  for (const auto& m : s.modifiers) {
    const auto& mod = pack.modifiers[pack.findModifier(m.name)];
    const int t = m.value < 0 ? mod.decr : mod.incr;
    if (t >= 0) w[t] += std::abs(m.value);
  }
  return w;
}

// Base + weighted targets on the half vertices, as x, y, z floats.
void blendHalf(const BodyPack& pack, const std::vector<float>& w, std::vector<float>* out) {
  const size_t n = pack.halfCount();
  out->resize(n * 3);
  float* p = out->data();
  for (size_t i = 0; i < n; ++i) {
    p[i * 3] = pack.halfBase[i].x;
    p[i * 3 + 1] = pack.halfBase[i].y;
    p[i * 3 + 2] = pack.halfBase[i].z;
  }
  for (size_t t = 0; t < w.size(); ++t) {
    if (w[t] == 0) continue;
    const float s = w[t] * pack.quantStep_m;
    const BodyPackTarget& tg = pack.targets[t];
    const uint16_t* idx = tg.vertex.data();
    const int16_t* d = tg.delta.data();
    const size_t count = tg.vertex.size();
    for (size_t k = 0; k < count; ++k) {
      float* q = p + size_t(idx[k]) * 3;
      q[0] += s * float(d[k * 3]);
      q[1] += s * float(d[k * 3 + 1]);
      q[2] += s * float(d[k * 3 + 2]);
    }
  }
}

// Position of pack vertex v from half positions.
inline glm::vec3 packVertex(const BodyPack& pack, const float* half, size_t v) {
  const float* q = half + size_t(pack.halfRef[v]) * 3;
  return {pack.mirrored[v] ? -q[0] : q[0], q[1], q[2]};
}

double volumeOf(const BodyPack& pack, const float* half) {
  double vol = 0;
  const size_t nt = pack.indices.size() / 3;
  for (size_t t = 0; t < nt; ++t) {
    const glm::vec3 a = packVertex(pack, half, pack.indices[t * 3]);
    const glm::vec3 b = packVertex(pack, half, pack.indices[t * 3 + 1]);
    const glm::vec3 c = packVertex(pack, half, pack.indices[t * 3 + 2]);
    vol += double(glm::dot(a, glm::cross(b, c)));
  }
  return vol / 6.0;
}

// Half vertices that belong to the mesh (not only to the rig cubes): they decide the stature.
std::vector<uint32_t> meshHalfVertices(const BodyPack& pack) {
  std::vector<uint8_t> used(pack.halfCount(), 0);
  for (size_t v = 0; v < pack.meshVertexCount; ++v) used[pack.halfRef[v]] = 1;
  std::vector<uint32_t> out;
  for (size_t i = 0; i < used.size(); ++i)
    if (used[i]) out.push_back(uint32_t(i));
  return out;
}

// Area-weighted unit vertex normals of the mesh vertices (the first pack.meshVertexCount of `pos`).
std::vector<glm::vec3> vertexNormals(const BodyPack& pack, const std::vector<glm::vec3>& pos) {
  std::vector<glm::vec3> n(pack.meshVertexCount, glm::vec3(0));
  for (size_t t = 0; t + 2 < pack.indices.size(); t += 3) {
    const uint32_t a = pack.indices[t], b = pack.indices[t + 1], c = pack.indices[t + 2];
    const glm::vec3 f = glm::cross(pos[b] - pos[a], pos[c] - pos[a]);
    n[a] += f;
    n[b] += f;
    n[c] += f;
  }
  for (auto& v : n) {
    const float l = glm::length(v);
    v = l > 0 ? v / l : glm::vec3(0);
  }
  return n;
}

// Per mesh vertex: normal x skin-weighted inflation factor (the direction and rate of BodySliders::inflate_m).
std::vector<glm::vec3> inflationField(const BodyPack& pack, const std::vector<glm::vec3>& pos) {
  std::vector<glm::vec3> n = vertexNormals(pack, pos);
  for (size_t v = 0; v < n.size(); ++v) {
    float f = 0;
    for (int k = 0; k < 4; ++k) f += pack.skin.weights[v][k] * inflationFactor(jointAt(pack.skin.joints[v][k]));
    n[v] *= f;
  }
  return n;
}

// Illinois-modified regula falsi for f(x) = 0 on [lo, hi] with f(lo) and f(hi) of opposite signs.
template <typename F>
float solveBracketed(F f, float lo, float hi, float flo, float fhi, float tolF, int maxIter, int* iters) {
  int side = 0;
  float x = lo;
  for (int i = 0; i < maxIter; ++i) {
    x = (flo * hi - fhi * lo) / (flo - fhi);
    if (!(x > std::min(lo, hi) && x < std::max(lo, hi))) x = 0.5f * (lo + hi);
    const float fx = f(x);
    if (iters) ++*iters;
    if (std::abs(fx) <= tolF || std::abs(hi - lo) < 1e-7f) return x;
    if ((fx > 0) == (fhi > 0)) {
      hi = x;
      fhi = fx;
      if (side == -1) flo *= 0.5f;
      side = -1;
    } else {
      lo = x;
      flo = fx;
      if (side == 1) fhi *= 0.5f;
      side = 1;
    }
  }
  return x;
}

}  // namespace

const char* sexName(Sex sex) { return sex == Sex::Male ? "male" : "female"; }

float inflationFactor(Joint joint) {
  switch (joint) {
    case Joint::Pelvis:
    case Joint::Chest: return 1.0f;
    case Joint::LHip:
    case Joint::RHip: return 0.9f;
    case Joint::LShoulder:
    case Joint::RShoulder: return 0.8f;
    case Joint::Neck: return 0.5f;
    case Joint::LKnee:
    case Joint::RKnee: return 0.5f;
    case Joint::LElbow:
    case Joint::RElbow: return 0.4f;
    default: return 0.0f;  // head, wrists (hands), ankles and toes (feet)
  }
}

float ageSliderFromYears(float years) {
  static const float yrs[] = {0, 1, 4, 11, 16, 18, 64, 110};
  static const float val[] = {0, .05f, .215f, .415f, .67f, .77f, .83f, 1};
  if (!(years > 0)) return 0;
  for (int i = 1; i < 8; ++i)
    if (years <= yrs[i]) return val[i - 1] + (years - yrs[i - 1]) / (yrs[i] - yrs[i - 1]) * (val[i] - val[i - 1]);
  return 1;
}

float defaultMuscleForBmi(float bmi) {
  return 0.5f * std::max(0.0f, 1.0f - std::abs(bmi - 21.0f) / 8.0f);
}

Status validateBodyParams(const BodyParams& p) {
  if (!finite(p.stature_m)) return invalid("stature must be a number");
  if (!finite(p.mass_kg)) return invalid("mass must be a number");
  if (!finite(p.age_years)) return invalid("age must be a number");
  if (p.stature_m < 1.0f || p.stature_m > 2.3f)
    return invalid(fmt("stature %.2f m is outside the supported 1.0-2.3 m", p.stature_m));
  if (p.mass_kg < 25 || p.mass_kg > 250) return invalid(fmt("mass %.1f kg is outside the supported 25-250 kg", p.mass_kg));
  const float bmi = p.mass_kg / (p.stature_m * p.stature_m);
  if (bmi < 12 || bmi > 70)
    return invalid(fmt("a BMI of %.1f (mass / stature squared) is outside the supported 12-70", bmi));
  if (p.age_years < 16 || p.age_years > 110)
    return invalid(fmt("age %.0f years is outside the supported 16-110 (the body model is adult)", p.age_years));
  const std::pair<const char*, const std::optional<float>*> opts[] = {
      {"popliteal height", &p.poplitealHeight_m}, {"buttock-popliteal length", &p.buttockPoplitealLength_m},
      {"hip breadth", &p.hipBreadthSitting_m}, {"elbow rest height", &p.elbowRestHeight_m}};
  for (const auto& [name, v] : opts)
    if (v->has_value() && !(finite(**v) && **v > 0 && **v < p.stature_m))
      return invalid(std::string(name) + " must be a positive length below the stature");
  return Status::success();
}

BodySliders initialBodySliders(const BodyParams& p) {
  BodySliders s;
  s.gender = p.sex == Sex::Female ? 1.0f : 0.0f;
  s.age = ageSliderFromYears(p.age_years);
  s.muscle = defaultMuscleForBmi(p.mass_kg / (p.stature_m * p.stature_m));
  return s;
}

float meshVolume(const TriangleMesh& mesh) {
  double vol = 0;
  for (size_t t = 0; t < mesh.triangleCount(); ++t)
    vol += double(glm::dot(mesh.vertex(t, 0), glm::cross(mesh.vertex(t, 1), mesh.vertex(t, 2))));
  return float(vol / 6.0);
}

Status blendBody(const BodyPack& pack, const BodySliders& sliders, TriangleMesh* out, JointPositions* joints) {
  if (!out) return invalid("blendBody: no output mesh");
  Status st = checkSliders(pack, sliders);
  if (!st.ok()) return st;
  std::vector<float> half;
  blendHalf(pack, targetWeights(pack, sliders), &half);
  const size_t nv = pack.packVertexCount();
  std::vector<glm::vec3> all(nv);
  for (size_t v = 0; v < nv; ++v) all[v] = packVertex(pack, half.data(), v);
  if (sliders.inflate_m > 0) {
    const std::vector<glm::vec3> field = inflationField(pack, all);
    for (size_t v = 0; v < field.size(); ++v) all[v] += sliders.inflate_m * field[v];
  }
  float minY = 1e30f;
  for (size_t v = 0; v < pack.meshVertexCount; ++v) minY = std::min(minY, all[v].y);
  for (auto& p : all) p.y -= minY;
  if (joints) {
    for (int j = 0; j < kJointCount; ++j) {
      const auto& src = pack.jointSources[j];
      const auto& list = src.end == 0 ? pack.bones[src.bone].head : pack.bones[src.bone].tail;
      glm::vec3 sum(0);
      for (uint32_t v : list) sum += all[v];
      (*joints)[j] = sum / float(list.size());
    }
  }
  all.resize(pack.meshVertexCount);
  out->positions = std::move(all);
  out->indices = pack.indices;
  return Status::success();
}

Status solveBodySliders(const BodyPack& pack, const BodyParams& params, BodySliders* sliders,
                        const BodySolveOptions& o, BodySolveReport* report) {
  Status st = validateBodyParams(params);
  if (!st.ok()) return st;
  if (!sliders) return invalid("solveBodySliders: no sliders");
  st = checkSliders(pack, *sliders);
  if (!st.ok()) return st;
  const auto& wa = pack.weightAnchors;
  if (wa.size() < 2) return invalid("body pack: the weight slider needs two anchors");

  // Corner bodies: every weight anchor at height 0 and 1. Within a weight segment the vertices are
  // bilinear in (segment coefficient, height), so these reproduce blendBody exactly.
  const size_t na = wa.size();
  std::vector<std::vector<float>> corner(na * 2);
  for (size_t a = 0; a < na; ++a)
    for (int h = 0; h < 2; ++h) {
      BodySliders s = *sliders;
      s.weight = wa[a];
      s.height = float(h);
      blendHalf(pack, targetWeights(pack, s), &corner[a * 2 + h]);
    }
  const std::vector<uint32_t> meshHalf = meshHalfVertices(pack);
  const size_t n3 = pack.halfCount() * 3;
  std::vector<float> h0(n3), h1(n3), pos(n3);  // the body at height 0 and 1 for the current weight

  auto setWeight = [&](float w) {
    size_t seg = 0;
    if (w >= wa[na - 1]) seg = na - 2;
    else while (seg + 2 < na && w > wa[seg + 1]) ++seg;
    const float t = (w - wa[seg]) / (wa[seg + 1] - wa[seg]);
    const float* a0 = corner[seg * 2].data();
    const float* a1 = corner[seg * 2 + 1].data();
    const float* b0 = corner[(seg + 1) * 2].data();
    const float* b1 = corner[(seg + 1) * 2 + 1].data();
    for (size_t i = 0; i < n3; ++i) {
      h0[i] = a0[i] + t * (b0[i] - a0[i]);
      h1[i] = a1[i] + t * (b1[i] - a1[i]);
    }
  };
  auto statureAt = [&](float h) {
    float lo = 1e30f, hi = -1e30f;
    for (uint32_t i : meshHalf) {
      const float y = h0[i * 3 + 1] + h * (h1[i * 3 + 1] - h0[i * 3 + 1]);
      lo = std::min(lo, y);
      hi = std::max(hi, y);
    }
    return hi - lo;
  };
  const float S = params.stature_m;
  // Height for the stature at the current weight (stature is increasing in the height slider).
  auto solveHeight = [&](float* h) -> bool {
    const float flo = statureAt(o.heightMin) - S, fhi = statureAt(o.heightMax) - S;
    if (flo > 0 || fhi < 0) return false;
    *h = solveBracketed([&](float x) { return statureAt(x) - S; }, o.heightMin, o.heightMax, flo, fhi,
                        o.statureTolerance_m * 0.25f, 80, nullptr);
    return true;
  };
  float height = 0.5f;
  bool reached = true;
  auto massAt = [&](float w) {
    setWeight(w);
    if (!solveHeight(&height)) { reached = false; return 0.0f; }
    for (size_t i = 0; i < n3; ++i) pos[i] = h0[i] + height * (h1[i] - h0[i]);
    return float(volumeOf(pack, pos.data()) * kBodyDensity_kg_m3);
  };
  const float M = params.mass_kg;
  const float mlo = massAt(o.weightMin) - M;
  const float mhi = massAt(o.weightMax) - M;
  if (!reached)
    return invalid(fmt("stature %.3f m is out of the body model's reach", S));
  if (mlo > 0) return invalid(fmt("mass %.1f kg is too low for the body model at this stature", M));
  int iters = 0;
  float weight = o.weightMax, inflate = 0, mass = 0;
  if (mhi < 0) {
    // Heavier than the weight slider can go: keep weightMax, add soft tissue along the normals.
    massAt(weight);
    std::vector<glm::vec3> base(pack.meshVertexCount), cur(pack.meshVertexCount);
    for (size_t v = 0; v < base.size(); ++v) base[v] = packVertex(pack, pos.data(), v);
    const std::vector<glm::vec3> field = inflationField(pack, base);
    auto massInflated = [&](float s) {
      for (size_t v = 0; v < base.size(); ++v) cur[v] = base[v] + s * field[v];
      double vol = 0;
      for (size_t t = 0; t + 2 < pack.indices.size(); t += 3)
        vol += double(glm::dot(cur[pack.indices[t]], glm::cross(cur[pack.indices[t + 1]], cur[pack.indices[t + 2]])));
      return float(vol / 6.0 * kBodyDensity_kg_m3);
    };
    const float top = massInflated(o.inflateMax_m) - M;
    if (top < 0) return invalid(fmt("mass %.1f kg is too high for the body model at this stature", M));
    inflate = solveBracketed([&](float x) { return massInflated(x) - M; }, 0.0f, o.inflateMax_m, mhi, top,
                             M * o.massTolerance * 0.25f, 80, &iters);
    mass = massInflated(inflate);
  } else {
    weight = solveBracketed([&](float w) { return massAt(w) - M; }, o.weightMin, o.weightMax, mlo, mhi,
                            M * o.massTolerance * 0.25f, 80, &iters);
    mass = massAt(weight);
  }
  sliders->weight = weight;
  sliders->height = height;
  sliders->inflate_m = inflate;
  if (report) {
    report->stature_m = statureAt(height);
    report->mass_kg = mass;
    report->iterations = iters;
  }
  return Status::success();
}

Status buildParametricBody(const BodyPack& pack, const BodyParams& params, Avatar* out,
                           const BodyBuildOptions& options) {
  if (!out) return invalid("buildParametricBody: no output avatar");
  Status st = validateBodyParams(params);
  if (!st.ok()) return st;
  BodySliders sliders = initialBodySliders(params);
  if (options.muscle) {
    if (!(finite(*options.muscle) && *options.muscle >= 0 && *options.muscle <= 1))
      return invalid("muscle slider must be within 0..1");
    sliders.muscle = *options.muscle;
  }
  sliders.modifiers = options.modifiers;
  BodySolveReport rep;
  st = solveBodySliders(pack, params, &sliders, options.solve, &rep);
  if (!st.ok()) return st;
  Avatar a;
  a.source = AvatarSource::Parametric;
  st = blendBody(pack, sliders, &a.mesh, &a.joints);
  if (!st.ok()) return st;
  a.skin = pack.skin;
  a.vertexParts = pack.parts;
  Aabb box = boundsOf(a.mesh.positions);
  a.anthropometry.stature_m = box.size().y;
  a.anthropometry.mass_kg = params.mass_kg;
  a.massGiven = true;
  a.sex = params.sex;
  if (sliders.weight < 0 || sliders.weight > 1)
    a.warnings.push_back(fmt("the weight slider is extrapolated to %.2f (outside MakeHuman's 0-1) to reach "
                             "this BMI; the shape is less reliable",
                             sliders.weight));
  if (sliders.inflate_m > 0)
    a.warnings.push_back(fmt("%.0f mm of soft tissue were added beyond MakeHuman's heaviest shape to reach "
                             "this BMI; the shape is approximate",
                             sliders.inflate_m * 1000));
  *out = std::move(a);
  return Status::success();
}

}  // namespace chairfit
