// Shape builder (shape_builder.h): sweeps of closed cross-sections with flat caps, rounded-rectangle and
// superellipse rings, rounded slabs and tubes. Moved unchanged from chair_generator.cpp.
#include "chairfit/chair/shape_builder.h"

#include <algorithm>
#include <cmath>

namespace chairfit {
namespace {

constexpr float kPi = 3.14159265358979f;

Profile lerp(const Profile& p, const Profile& q, float s) {
  return {p.a + (q.a - p.a) * s, p.b + (q.b - p.b) * s, p.c + (q.c - p.c) * s};
}

}  // namespace

Tess makeTess(float detail) {
  Tess t;
  t.edge = 0.04f / detail;
  t.arc = std::max(2, int(std::lround(4.0f * detail)));
  t.circle = 4 * std::max(3, int(std::lround(4.0f * detail)));
  return t;
}

Profile roundProfile(float r) { return {r, r, r}; }

RingLayout layoutFor(const Profile& p, const Tess& tess) {
  RingLayout l;
  const bool round = p.a - p.c < 1e-5f && p.b - p.c < 1e-5f;
  l.arc = round ? tess.circle / 4 : tess.arcFor(p.c);
  l.nu = p.a - p.c > 1e-5f ? tess.spans(2 * (p.a - p.c)) : 0;
  l.nv = p.b - p.c > 1e-5f ? tess.spans(2 * (p.b - p.c)) : 0;
  return l;
}

Ring roundedRect(const Profile& p, float inset, const RingLayout& l) {
  const float c = p.c - inset, cu = p.a - p.c, cv = p.b - p.c;
  const glm::vec2 centres[4] = {{cu, cv}, {-cu, cv}, {-cu, -cv}, {cu, -cv}};
  const int edgeSpans[4] = {l.nu, l.nv, l.nu, l.nv};  // the edge after each corner: top, left, bottom, right
  Ring ring;
  for (int q = 0; q < 4; ++q) {
    const float start = q * 0.5f * kPi;
    for (int j = 0; j < l.arc; ++j) {
      const float ang = start + 0.5f * kPi * float(j) / float(l.arc);
      ring.push_back(centres[q] + c * glm::vec2(std::cos(ang), std::sin(ang)));
    }
    const int n = edgeSpans[q];
    if (n == 0) continue;  // the next corner's arc starts where this one ends
    const glm::vec2 dir(std::cos(start + 0.5f * kPi), std::sin(start + 0.5f * kPi));
    const glm::vec2 e0 = centres[q] + c * dir, e1 = centres[(q + 1) % 4] + c * dir;
    for (int k = 0; k < n; ++k) ring.push_back(e0 + (e1 - e0) * (float(k) / float(n)));
  }
  return ring;
}

Ring superellipse(float a, float b, float exponent, int n) {
  Ring ring;
  for (int i = 0; i < n; ++i) {
    const float th = 2 * kPi * float(i) / float(n);
    const float c = std::cos(th), s = std::sin(th);
    const float pw = 2.0f / exponent;
    ring.push_back({a * std::copysign(std::pow(std::fabs(c), pw), c), b * std::copysign(std::pow(std::fabs(s), pw), s)});
  }
  return ring;
}

namespace {

// Stations (t, inset) of a sweep: the rounded ends follow quarter circles; the last ring of each end
// keeps a tenth of the radius so that no ring collapses, and the end face closes it flat.
std::vector<glm::vec2> sweepStations(const SweepSpec& s, const Tess& tess) {
  const float thetaMax = std::acos(0.1f);
  std::vector<glm::vec2> st;
  const int n0 = tess.arcFor(s.round0), n1 = tess.arcFor(s.round1);
  if (s.round0 > 0)
    for (int k = n0; k >= 1; --k) {
      const float th = thetaMax * float(k) / float(n0);
      st.push_back({k == n0 ? s.t0 : s.t0 + s.round0 * (1 - std::sin(th)), s.round0 * (1 - std::cos(th))});
    }
  const float b0 = s.t0 + s.round0, b1 = s.t1 - s.round1;
  std::vector<float> body;
  const int n = std::max(1, int(std::ceil((b1 - b0) / s.maxStep - 1e-3f)));
  for (int i = 0; i <= n; ++i) body.push_back(b0 + (b1 - b0) * float(i) / float(n));
  for (float k : s.keys)
    if (k > b0 && k < b1) body.push_back(k);
  std::sort(body.begin(), body.end());
  for (float t : body)
    if (st.empty() || t - st.back().x > 1e-4f) st.push_back({t, 0.0f});
  if (s.round1 > 0)
    for (int k = 1; k <= n1; ++k) {
      const float th = thetaMax * float(k) / float(n1);
      st.push_back({k == n1 ? s.t1 : s.t1 - s.round1 * (1 - std::sin(th)), s.round1 * (1 - std::cos(th))});
    }
  return st;
}

}  // namespace

void orientOutward(TriangleMesh* m) {
  glm::dvec3 o(0);
  for (const auto& p : m->positions) o += glm::dvec3(p);
  o /= double(std::max<size_t>(1, m->positions.size()));
  double vol = 0;
  for (size_t t = 0; t < m->triangleCount(); ++t) {
    const glm::dvec3 a = glm::dvec3(m->vertex(t, 0)) - o, b = glm::dvec3(m->vertex(t, 1)) - o,
                     c = glm::dvec3(m->vertex(t, 2)) - o;
    vol += glm::dot(a, glm::cross(b, c));
  }
  if (vol < 0)
    for (size_t t = 0; t < m->triangleCount(); ++t) std::swap(m->indices[t * 3 + 1], m->indices[t * 3 + 2]);
}

namespace {

// Flat end face of a sweep: concentric shrunken copies of the ring, then a fan to its centroid.
void addCap(TriangleMesh* m, const Ring& ring, uint32_t first, float t, bool facesForward, const PlaceFn& place,
            const Tess& tess) {
  const size_t n = ring.size();
  glm::vec2 c(0);
  for (const auto& p : ring) c += p;
  c /= float(n);
  float inner = 1e30f;
  for (const auto& p : ring) inner = std::min(inner, glm::length(p - c));
  const int rings = std::clamp(int(inner / tess.edge), 0, 6);
  auto tri = [&](uint32_t a, uint32_t b, uint32_t d) {
    if (facesForward) m->indices.insert(m->indices.end(), {a, b, d});
    else m->indices.insert(m->indices.end(), {a, d, b});
  };
  uint32_t outer = first;
  for (int k = 1; k <= rings; ++k) {
    const float s = 1.0f - float(k) / float(rings + 1);
    const uint32_t in = uint32_t(m->positions.size());
    for (const auto& p : ring) {
      const glm::vec2 q = c + (p - c) * s;
      m->positions.push_back(place(q.x, q.y, t));
    }
    for (size_t j = 0; j < n; ++j) {
      const uint32_t j1 = uint32_t((j + 1) % n);
      tri(outer + uint32_t(j), outer + j1, in + j1);
      tri(outer + uint32_t(j), in + j1, in + uint32_t(j));
    }
    outer = in;
  }
  const uint32_t centre = uint32_t(m->positions.size());
  m->positions.push_back(place(c.x, c.y, t));
  for (size_t j = 0; j < n; ++j) tri(centre, outer + uint32_t(j), outer + uint32_t((j + 1) % n));
}

}  // namespace

TriangleMesh sweep(const SweepSpec& spec, const SectionFn& section, const PlaceFn& place, const Tess& tess) {
  const std::vector<glm::vec2> st = sweepStations(spec, tess);
  TriangleMesh m;
  std::vector<Ring> rings;
  for (const auto& s : st) {
    rings.push_back(section(s.x, s.y));
    for (const auto& p : rings.back()) m.positions.push_back(place(p.x, p.y, s.x));
  }
  const uint32_t n = uint32_t(rings.front().size());
  for (uint32_t i = 0; i + 1 < rings.size(); ++i) {
    for (uint32_t j = 0; j < n; ++j) {
      const uint32_t j1 = (j + 1) % n;
      const uint32_t a = i * n + j, b = i * n + j1, c = (i + 1) * n + j1, d = (i + 1) * n + j;
      m.indices.insert(m.indices.end(), {a, b, c, a, c, d});
    }
  }
  addCap(&m, rings.front(), 0, st.front().x, false, place, tess);
  addCap(&m, rings.back(), uint32_t((rings.size() - 1) * n), st.back().x, true, place, tess);
  orientOutward(&m);
  return m;
}

TriangleMesh sweepProfile(const SweepSpec& spec, const Profile& p0, const Profile& p1, const PlaceFn& place,
                          const Tess& tess) {
  const Profile big{std::max(p0.a, p1.a), std::max(p0.b, p1.b), std::max(p0.c, p1.c)};
  const RingLayout layout = layoutFor(big, tess);
  const float len = spec.t1 - spec.t0;
  return sweep(spec, [&](float t, float inset) { return roundedRect(lerp(p0, p1, (t - spec.t0) / len), inset, layout); },
               place, tess);
}

TriangleMesh tube(const Tube& tb, const Tess& tess) {
  const glm::vec3 axis = tb.b - tb.a;
  const float len = glm::length(axis);
  const glm::vec3 t = axis / len;
  glm::vec3 hint = tb.uHint;
  if (glm::length(glm::cross(hint, t)) < 1e-3f) hint = std::fabs(t.y) < 0.9f ? glm::vec3(0, 1, 0) : glm::vec3(1, 0, 0);
  const glm::vec3 e1 = glm::normalize(hint - glm::dot(hint, t) * t), e2 = glm::cross(t, e1);
  auto shift = [&](const glm::vec3& cut, const glm::vec3& o) {
    return glm::dot(cut, cut) > 0 ? -glm::dot(o, cut) / glm::dot(t, cut) : 0.0f;
  };
  SweepSpec spec;
  spec.t0 = 0;
  spec.t1 = len;
  spec.round0 = tb.roundA;
  spec.round1 = tb.roundB;
  return sweepProfile(spec, tb.pa, tb.pb,
                      [&](float u, float v, float s) {
                        const glm::vec3 o = u * e1 + v * e2;
                        const float k = s / len;
                        return tb.a + o + t * (s + (1 - k) * shift(tb.cutA, o) + k * shift(tb.cutB, o));
                      },
                      tess);
}

Tube roundTube(const glm::vec3& a, const glm::vec3& b, float ra, float rb) {
  Tube t;
  t.a = a;
  t.b = b;
  t.pa = roundProfile(ra);
  t.pb = roundProfile(rb);
  return t;
}

TriangleMesh slab(float x0, float x1, float zBack, float zFront, const std::function<float(float)>& top,
                  const std::function<float(float)>& bottom, float radius, const Tess& tess) {
  const float zm = 0.5f * (zBack + zFront), xc = 0.5f * (x0 + x1);
  const float b = 0.5f * (top(zm) - bottom(zm));
  const Profile p{0.5f * (x1 - x0), b, radius};
  SweepSpec spec;
  spec.t0 = zBack;
  spec.t1 = zFront;
  spec.round0 = spec.round1 = radius;
  spec.maxStep = tess.edge;
  return sweepProfile(spec, p, p,
                      [&](float u, float v, float z) {
                        const float up = top(z) - b;
                        const float y = v >= 0 ? up + v : up + v * (up - bottom(z)) / b;
                        return glm::vec3(xc + u, y, z);
                      },
                      tess);
}

glm::vec3 mitreNormal(const glm::vec3& a, const glm::vec3& b, const glm::vec3& c) {
  return glm::normalize(glm::normalize(b - a) + glm::normalize(c - b));
}

glm::vec3 atHeight(const glm::vec3& a, const glm::vec3& b, float y) { return a + (b - a) * ((y - a.y) / (b.y - a.y)); }

}  // namespace chairfit
