// The seat's mass-spring system and its solvers: see seat_springs.h.
#include "seat/seat_springs.h"

#include <algorithm>
#include <cmath>

namespace chairfit::detail {

void StressCurve::prepare() {
  int1_.assign(strain.size(), 0.0);
  int2_.assign(strain.size(), 0.0);
  for (size_t i = 1; i < strain.size(); ++i) {
    const double d = strain[i] - strain[i - 1], s0 = stress[i - 1], k = (stress[i] - s0) / d;
    int1_[i] = int1_[i - 1] + s0 * d + 0.5 * k * d * d;
    int2_[i] = int2_[i - 1] + int1_[i - 1] * d + 0.5 * s0 * d * d + k * d * d * d / 6.0;
  }
}

namespace {
// The segment of x (the last one extended beyond the end), or -1 in tension.
inline int segmentOf(const std::vector<double>& strain, double x) {
  if (x <= 0 || strain.size() < 2) return -1;
  size_t i = 1;
  while (i + 1 < strain.size() && x > strain[i]) ++i;
  return int(i);
}
}  // namespace

double StressCurve::raw(double x) const {
  const int i = segmentOf(strain, x);
  if (i < 0) return tensionModulus * x;
  const double k = (stress[i] - stress[i - 1]) / (strain[i] - strain[i - 1]);
  return stress[i - 1] + k * (x - strain[i - 1]);
}

double StressCurve::rawInt1(double x) const {
  const int i = segmentOf(strain, x);
  if (i < 0) return 0.5 * tensionModulus * x * x;
  const double k = (stress[i] - stress[i - 1]) / (strain[i] - strain[i - 1]), t = x - strain[i - 1];
  return int1_[i - 1] + stress[i - 1] * t + 0.5 * k * t * t;
}

double StressCurve::rawInt2(double x) const {
  const int i = segmentOf(strain, x);
  if (i < 0) return tensionModulus * x * x * x / 6.0;
  const double k = (stress[i] - stress[i - 1]) / (strain[i] - strain[i - 1]), t = x - strain[i - 1];
  return int2_[i - 1] + int1_[i - 1] * t + 0.5 * stress[i - 1] * t * t + k * t * t * t / 6.0;
}

double StressCurve::eval(double eps, double* slope) const {
  const double w = halfWidth;
  *slope = (raw(eps + w) - raw(eps - w)) / (2 * w);
  return (rawInt1(eps + w) - rawInt1(eps - w)) / (2 * w);
}

double StressCurve::energy(double eps) const {
  const double w = halfWidth;
  return (rawInt2(eps + w) - rawInt2(eps - w) - rawInt2(w) + rawInt2(-w)) / (2 * w);
}

void SpringSystem::resize(size_t n) {
  rest.assign(n, glm::dvec3(0));
  state.assign(n, kFree);
  target.assign(n, glm::dvec3(0));
  mass.assign(n, 0.0);
  external.assign(n, glm::dvec3(0));
  contactArea.assign(n, 0.0);
  contactThickness.assign(n, 0.04);
  contactDepth.assign(n, 0.0);
  contactNormal.assign(n, glm::dvec3(0, 1, 0));
  contactBody.assign(n, int8_t(-1));
  contactBody2.assign(n, int8_t(-1));
  contactLever.assign(n, 0.0);
}

double contactEngagement(const SpringSystem& s, const SystemState& x, size_t i) {
  double g = s.contactDepth[i] + glm::dot(x.u[i], s.contactNormal[i]);
  const int b = s.contactBody[i], b2 = s.contactBody2[i];
  if (b >= 0 && size_t(b) < x.delta.size()) g += x.delta[b];
  if (b2 >= 0 && size_t(b2) < x.delta.size()) g += s.contactLever[i] * x.delta[b2];
  return g;
}

double contactForce(const SpringSystem& s, const SystemState& x, size_t i) {
  const double g = contactEngagement(s, x, i);
  if (g <= 0 || s.contactArea[i] <= 0) return 0;
  double slope;
  return s.contactArea[i] * s.tissue.eval(g / s.contactThickness[i], &slope);
}

namespace {

// Force and tangent stiffness (N/m) of an engaged contact spring.
inline double contactLaw(const SpringSystem& s, size_t i, double g, double* k) {
  double slope;
  const double t = s.contactThickness[i];
  const double f = s.contactArea[i] * s.tissue.eval(g / t, &slope);
  *k = s.contactArea[i] * slope / t;
  return f;
}

struct LiveSpring {
  int32_t i, j;
  glm::vec3 n;  // rest direction i -> j (one of the 9 lattice directions: exact enough in float)
  float L0, c, q;
  const StressCurve* curve;
};

// What one solve needs, gathered once: free nodes and bodies, the springs with a moving end (`live`:
// a free or prescribed end; `active`: a free end, for the tangent), the nodes with contact springs.
struct Context {
  const SpringSystem& s;
  std::vector<int32_t> freeNodes, contacts, freeBodies;
  std::vector<LiveSpring> live;
  std::vector<uint32_t> active;  // indices into live
  explicit Context(const SpringSystem& sys) : s(sys) {
    for (size_t i = 0; i < s.size(); ++i) {
      if (s.state[i] == kFree) freeNodes.push_back(int32_t(i));
      if (s.contactArea[i] > 0) contacts.push_back(int32_t(i));
    }
    for (size_t b = 0; b < s.bodies.size(); ++b)
      if (s.bodies[b].free) freeBodies.push_back(int32_t(b));
    for (const Spring& sp : s.springs) {
      if (s.state[sp.i] == kFixed && s.state[sp.j] == kFixed) continue;
      LiveSpring l;
      l.i = sp.i;
      l.j = sp.j;
      l.L0 = sp.restLength;
      l.n = glm::vec3(glm::normalize(s.rest[sp.j] - s.rest[sp.i]));
      l.c = sp.c;
      l.q = sp.q;
      l.curve = &s.curves[sp.curve];
      if (s.state[sp.i] == kFree || s.state[sp.j] == kFree) active.push_back(uint32_t(live.size()));
      live.push_back(l);
    }
  }
  bool bodyFree(int b) const { return b >= 0 && s.bodies[b].free; }
};

inline double strainOf(const LiveSpring& l, const std::vector<glm::dvec3>& u) {
  return -glm::dot(u[l.j] - u[l.i], glm::dvec3(l.n)) / double(l.L0);
}

// Forces: total at every node (fixed nodes: meaningless), springOnly, body forces; and the norms.
struct Forces {
  std::vector<glm::dvec3> total, spring;
  std::vector<double> body;
  double residual = 0, scale = 0;
};

void evalForces(const Context& ctx, const SystemState& x, Forces* f) {
  const SpringSystem& s = ctx.s;
  const size_t n = s.size();
  f->total.assign(n, glm::dvec3(0));
  for (const LiveSpring& l : ctx.live) {
    double slope;
    const double P = double(l.c) * l.L0 * l.curve->eval(l.q * strainOf(l, x.u), &slope) / l.q;
    const glm::dvec3 fn = P * glm::dvec3(l.n);
    f->total[l.i] -= fn;
    f->total[l.j] += fn;
  }
  f->spring = f->total;
  f->body.assign(s.bodies.size(), 0.0);
  for (int b : ctx.freeBodies) f->body[b] = s.bodies[b].load;
  double s2 = 0, r2 = 0;
  for (size_t i = 0; i < n; ++i) {
    f->total[i] += s.external[i];
    s2 += glm::dot(s.external[i], s.external[i]);
    if (s.state[i] == kPrescribed) s2 += glm::dot(f->spring[i], f->spring[i]);
    else if (s.state[i] == kFree) f->total[i] -= s.anchor * x.u[i];
  }
  for (int32_t i : ctx.contacts) {
    const double g = contactEngagement(s, x, i);
    if (g <= 0) continue;
    double kc;
    const double fc = contactLaw(s, i, g, &kc);
    s2 += fc * fc;
    if (s.state[i] == kFree) f->total[i] -= fc * s.contactNormal[i];
    const int b = s.contactBody[i], b2 = s.contactBody2[i];
    if (b >= 0) f->body[b] -= fc;
    if (b2 >= 0) f->body[b2] -= fc * s.contactLever[i];
  }
  for (int32_t i : ctx.freeNodes) r2 += glm::dot(f->total[i], f->total[i]);
  for (int b : ctx.freeBodies) {
    r2 += f->body[b] * f->body[b];
    s2 += s.bodies[b].load * s.bodies[b].load;
  }
  f->residual = std::sqrt(r2);
  f->scale = std::sqrt(s2);
}

double energyOf(const Context& ctx, const SystemState& x) {
  const SpringSystem& s = ctx.s;
  double e = 0;
  for (const LiveSpring& l : ctx.live)
    e += double(l.c) * l.L0 * l.L0 / (double(l.q) * l.q) * l.curve->energy(l.q * strainOf(l, x.u));
  for (size_t i = 0; i < s.size(); ++i) {
    e -= glm::dot(s.external[i], x.u[i]);
    if (s.state[i] == kFree) e += 0.5 * s.anchor * glm::dot(x.u[i], x.u[i]);
  }
  for (int32_t i : ctx.contacts) {
    const double g = contactEngagement(s, x, i);
    if (g > 0) e += s.contactArea[i] * s.contactThickness[i] * s.tissue.energy(g / s.contactThickness[i]);
  }
  for (int b : ctx.freeBodies) e -= s.bodies[b].load * x.delta[b];
  return e;
}

void applyBoundary(const SpringSystem& s, SystemState* x) {
  x->u.resize(s.size(), glm::dvec3(0));
  x->delta.resize(s.bodies.size(), 0.0);
  for (size_t i = 0; i < s.size(); ++i) {
    if (s.state[i] == kFixed) x->u[i] = glm::dvec3(0);
    else if (s.state[i] == kPrescribed) x->u[i] = s.target[i];
  }
}

// A free body touching nothing has no stiffness: move it in until its most engaged contact presses 1 mm.
void engageBodies(const Context& ctx, SystemState* x) {
  for (int b : ctx.freeBodies) {
    double best = -1e30;
    bool any = false;
    for (int32_t i : ctx.contacts)
      if (ctx.s.contactBody[i] == b) {
        any = true;
        best = std::max(best, contactEngagement(ctx.s, *x, i));
      }
    if (any && best <= 0) x->delta[b] += 1e-3 - best;
  }
}

// The tangent stiffness: per active spring the coefficient a of a n n^T; diagonal blocks; the engaged
// contacts; per body its stiffness.
struct Tangent {
  // Per active spring, packed for the product: ends, direction, a.
  struct Mv {
    int32_t i, j;
    float nx, ny, nz, a;
    glm::vec3 n() const { return {nx, ny, nz}; }
  };
  std::vector<Mv> mv;
  std::vector<double> a;
  std::vector<glm::dmat3> diagInv;
  std::vector<int32_t> engaged;
  std::vector<double> engagedK;
  std::vector<double> bodyK;
};

void buildTangent(const Context& ctx, const SystemState& x, Tangent* t) {
  const SpringSystem& s = ctx.s;
  t->a.resize(ctx.active.size());
  t->mv.resize(ctx.active.size());
  std::vector<glm::dmat3> diag(s.size(), glm::dmat3(0.0));
  for (size_t k = 0; k < ctx.active.size(); ++k) {
    const LiveSpring& l = ctx.live[ctx.active[k]];
    double slope;
    l.curve->eval(l.q * strainOf(l, x.u), &slope);
    t->a[k] = l.c * slope;
    const glm::dvec3 n(l.n);
    t->mv[k] = {l.i, l.j, l.n.x, l.n.y, l.n.z, float(t->a[k])};
    const glm::dmat3 block = t->a[k] * glm::outerProduct(n, n);
    diag[l.i] += block;
    diag[l.j] += block;
  }
  t->engaged.clear();
  t->engagedK.clear();
  t->bodyK.assign(s.bodies.size(), 0.0);
  for (int32_t i : ctx.contacts) {
    const double g = contactEngagement(s, x, i);
    if (g <= 0) continue;
    double k;
    contactLaw(s, i, g, &k);
    t->engaged.push_back(i);
    t->engagedK.push_back(k);
    diag[i] += k * glm::outerProduct(s.contactNormal[i], s.contactNormal[i]);
    if (ctx.bodyFree(s.contactBody[i])) t->bodyK[s.contactBody[i]] += k;
    if (ctx.bodyFree(s.contactBody2[i])) t->bodyK[s.contactBody2[i]] += k * s.contactLever[i] * s.contactLever[i];
  }
  t->diagInv.assign(s.size(), glm::dmat3(0.0));
  for (int32_t i : ctx.freeNodes) {
    const glm::dmat3 d = diag[i] + glm::dmat3(s.anchor);
    const double det = glm::determinant(d);
    t->diagInv[i] = std::fabs(det) > 1e-300 ? glm::inverse(d) : glm::dmat3(1.0 / std::max(1e-12, d[0][0] + d[1][1] + d[2][2]));
  }
}

// y = K p over free nodes and free bodies (p is zero elsewhere).
// (float vectors for the conjugate gradients: half the memory traffic; double for the dynamic solver's
// Rayleigh quotients.)
template <typename Vec, typename Real>
void multiply(const Context& ctx, const Tangent& t, const std::vector<Vec>& p, const std::vector<double>& pb, std::vector<Vec>* y,
              std::vector<double>* yb) {
  const SpringSystem& s = ctx.s;
  std::fill(y->begin(), y->end(), Vec(0));
  std::fill(yb->begin(), yb->end(), 0.0);
  for (int32_t i : ctx.freeNodes) (*y)[i] = Real(s.anchor) * p[i];
  Vec* out = y->data();
  const Vec* in = p.data();
  const size_t na = t.mv.size();
  for (size_t k = 0; k < na; ++k) {
    const Tangent::Mv& m = t.mv[k];
    const Vec d = in[m.j] - in[m.i];
    const Real v = Real(m.a) * (Real(m.nx) * d.x + Real(m.ny) * d.y + Real(m.nz) * d.z);
    const Vec f(v * Real(m.nx), v * Real(m.ny), v * Real(m.nz));
    out[m.i] -= f;
    out[m.j] += f;
  }
  for (size_t e = 0; e < t.engaged.size(); ++e) {
    const int32_t i = t.engaged[e];
    const glm::dvec3& n = s.contactNormal[i];
    const int b = s.contactBody[i], b2 = s.contactBody2[i];
    const bool nodeFree = s.state[i] == kFree, bodyFree = ctx.bodyFree(b), body2Free = ctx.bodyFree(b2);
    const double lever = s.contactLever[i];
    const double v = t.engagedK[e] * ((nodeFree ? glm::dot(n, glm::dvec3(p[i])) : 0.0) + (bodyFree ? pb[b] : 0.0) +
                                      (body2Free ? lever * pb[b2] : 0.0));
    if (nodeFree) (*y)[i] += Vec(v * n);
    if (bodyFree) (*yb)[b] += v;
    if (body2Free) (*yb)[b2] += v * lever;
  }
}

void maxFreeVelocity(const Context& ctx, const std::vector<glm::dvec3>& v, const std::vector<double>& vb, double* vmax) {
  *vmax = 0;
  for (int32_t i : ctx.freeNodes) *vmax = std::max(*vmax, glm::length(v[i]));
  for (int b : ctx.freeBodies) *vmax = std::max(*vmax, std::fabs(vb[b]));
}

// ---- the static solve: Newton's method, each step by preconditioned CG, then a line search ----

// The CG's vectors, kept over the Newton iterations (nodes: dx the step, r the residual, z the
// preconditioned residual, p the search direction in float (the tangent product's input), ap = K p; the
// same per body).
struct CgWork {
  std::vector<glm::dvec3> dx, r, z;
  std::vector<glm::vec3> p, ap;
  std::vector<double> dxb, rb, zb, pb, apb;
  CgWork(size_t n, size_t nb) {
    for (auto* v : {&dx, &r, &z}) v->assign(n, glm::dvec3(0));
    for (auto* v : {&p, &ap}) v->assign(n, glm::vec3(0));
    for (auto* v : {&dxb, &rb, &zb, &pb, &apb}) v->assign(nb, 0.0);
  }
};

// Preconditioned CG (Jacobi: the tangent's diagonal) on K dx = f, to the relative tolerance eta (an inexact
// Newton step: Eisenstat & Walker's forcing term, clamped); at most 4 sqrt(free nodes) + 200 products.
void conjugateGradient(const Context& ctx, const Tangent& t, const Forces& f, double eta, CgWork* w, int* innerIterations) {
  double rz = 0, b2 = 0;
  for (int32_t i : ctx.freeNodes) {
    w->dx[i] = glm::dvec3(0);
    w->r[i] = f.total[i];
    w->z[i] = t.diagInv[i] * w->r[i];
    w->p[i] = glm::vec3(w->z[i]);
    rz += glm::dot(w->r[i], w->z[i]);
    b2 += glm::dot(w->r[i], w->r[i]);
  }
  for (int b : ctx.freeBodies) {
    w->dxb[b] = 0;
    w->rb[b] = f.body[b];
    w->zb[b] = t.bodyK[b] > 0 ? w->rb[b] / t.bodyK[b] : 0.0;
    w->pb[b] = w->zb[b];
    rz += w->rb[b] * w->zb[b];
    b2 += w->rb[b] * w->rb[b];
  }
  const double stop2 = eta * eta * b2;
  const int maxCg = 4 * int(std::sqrt(double(ctx.freeNodes.size()))) + 200;
  for (int k = 0; k < maxCg && rz > 0; ++k) {
    multiply<glm::vec3, float>(ctx, t, w->p, w->pb, &w->ap, &w->apb);
    double pap = 0;
    for (int32_t i : ctx.freeNodes) pap += glm::dot(glm::dvec3(w->p[i]), glm::dvec3(w->ap[i]));
    for (int b : ctx.freeBodies) pap += w->pb[b] * w->apb[b];
    if (!(pap > 0)) break;
    const double alpha = rz / pap;
    double r2 = 0, rzNew = 0;
    for (int32_t i : ctx.freeNodes) {
      w->dx[i] += alpha * glm::dvec3(w->p[i]);
      w->r[i] -= alpha * glm::dvec3(w->ap[i]);
      r2 += glm::dot(w->r[i], w->r[i]);
      w->z[i] = t.diagInv[i] * w->r[i];
      rzNew += glm::dot(w->r[i], w->z[i]);
    }
    for (int b : ctx.freeBodies) {
      w->dxb[b] += alpha * w->pb[b];
      w->rb[b] -= alpha * w->apb[b];
      r2 += w->rb[b] * w->rb[b];
      w->zb[b] = t.bodyK[b] > 0 ? w->rb[b] / t.bodyK[b] : 0.0;
      rzNew += w->rb[b] * w->zb[b];
    }
    ++*innerIterations;
    if (r2 <= stop2) break;
    const double beta = rzNew / rz;
    rz = rzNew;
    for (int32_t i : ctx.freeNodes) w->p[i] = glm::vec3(w->z[i] + beta * glm::dvec3(w->p[i]));
    for (int b : ctx.freeBodies) w->pb[b] = w->zb[b] + beta * w->pb[b];
  }
}

// Line search on the energy's slope along dx: phi(a) = E(x + a dx) is convex, so its derivative
// phi'(a) = -f(x + a dx) . dx increases with a. Take a = 1 (Newton's step) when phi'(1) <= slope / 4
// (past the minimum by little or not at all: the energy fell), else regula falsi on phi' between the
// last a with phi' < 0 and the first with phi' > 0. *trial and *ft are the last point tried and its forces
// (the next iteration's). Returns false when dx is no descent direction (slope <= 0); *accepted says whether
// a point met the slope conditions.
bool lineSearch(const Context& ctx, const SystemState& x, const Forces& f, const CgWork& w, SystemState* trial, Forces* ft,
                bool* accepted) {
  double slope = 0;
  for (int32_t i : ctx.freeNodes) slope += glm::dot(f.total[i], w.dx[i]);
  for (int b : ctx.freeBodies) slope += f.body[b] * w.dxb[b];
  if (!(slope > 0)) return false;
  auto derivativeAt = [&](double a) {
    *trial = x;
    for (int32_t i : ctx.freeNodes) trial->u[i] += a * w.dx[i];
    for (int b : ctx.freeBodies) trial->delta[b] += a * w.dxb[b];
    evalForces(ctx, *trial, ft);
    double d = 0;
    for (int32_t i : ctx.freeNodes) d -= glm::dot(ft->total[i], w.dx[i]);
    for (int b : ctx.freeBodies) d -= ft->body[b] * w.dxb[b];
    return d;
  };
  double aLo = 0, dLo = -slope, aHi = 1;
  double dHi = derivativeAt(1.0);
  *accepted = dHi <= 0.25 * slope;
  for (int ls = 0; ls < 12 && !*accepted; ++ls) {
    const double a = aLo - dLo * (aHi - aLo) / (dHi - dLo);
    const double d = derivativeAt(a);
    if (d <= 0.25 * slope && d >= -0.25 * slope) *accepted = true;
    else if (d < 0) aLo = a, dLo = d;
    else aHi = a, dHi = d;
  }
  return true;
}

// ---- the dynamic solve: the paper's midpoint integration with damping ----

// The integrator's state: velocities and the work vectors (nodes and bodies), the time step and damping rate.
struct MidpointWork {
  std::vector<glm::dvec3> v, a0, ah, d, kd, vh;
  std::vector<double> vb, ab0, abh, db, kdb, vbh;
  double dt = 0, gamma = 0;
  MidpointWork(size_t n, size_t nb) {
    for (auto* w : {&v, &a0, &ah, &d, &kd, &vh}) w->assign(n, glm::dvec3(0));
    for (auto* w : {&vb, &ab0, &abh, &db, &kdb, &vbh}) w->assign(nb, 0.0);
  }
};

// The highest frequency (Gershgorin bound on M^-1 K) gives the time step; the Rayleigh quotients of the
// displacement so far and of the velocities give the slowest settling mode, critically damped.
void estimateStepAndDamping(const Context& ctx, const SystemState& x, const SystemState& start, Tangent* t, MidpointWork* w) {
  const SpringSystem& s = ctx.s;
  const size_t n = s.size(), nb = s.bodies.size();
  buildTangent(ctx, x, t);
  std::vector<double> row(n, 0.0), rowb(nb, 0.0);
  for (size_t k = 0; k < ctx.active.size(); ++k) {
    const LiveSpring& l = ctx.live[ctx.active[k]];
    row[l.i] += 2 * std::fabs(t->a[k]);
    row[l.j] += 2 * std::fabs(t->a[k]);
  }
  for (size_t e = 0; e < t->engaged.size(); ++e) {
    const int32_t i = t->engaged[e];
    row[i] += 2 * t->engagedK[e];
    if (s.contactBody[i] >= 0) rowb[s.contactBody[i]] += 2 * t->engagedK[e];
    if (s.contactBody2[i] >= 0) rowb[s.contactBody2[i]] += 2 * t->engagedK[e] * s.contactLever[i] * s.contactLever[i];
  }
  double w2 = 0;
  for (int32_t i : ctx.freeNodes) w2 = std::max(w2, (row[i] + s.anchor) / s.mass[i]);
  for (int b : ctx.freeBodies) w2 = std::max(w2, rowb[b] / s.bodies[b].mass);
  const double wmax = std::sqrt(std::max(w2, 1e-12));
  w->dt = 0.3 / wmax;
  // Rayleigh quotient of the displacement so far (the slow modes still settling dominate it).
  double m2 = 0;
  for (int32_t i : ctx.freeNodes) {
    w->d[i] = x.u[i] - start.u[i];
    m2 += s.mass[i] * glm::dot(w->d[i], w->d[i]);
  }
  for (int b : ctx.freeBodies) {
    w->db[b] = x.delta[b] - start.delta[b];
    m2 += s.bodies[b].mass * w->db[b] * w->db[b];
  }
  double wr = wmax / 30;
  if (m2 > 0) {
    multiply<glm::dvec3, double>(ctx, *t, w->d, w->db, &w->kd, &w->kdb);
    double k2 = 0;
    for (int32_t i : ctx.freeNodes) k2 += glm::dot(w->d[i], w->kd[i]);
    for (int b : ctx.freeBodies) k2 += w->db[b] * w->kdb[b];
    if (k2 > 0) wr = std::sqrt(k2 / m2);
  }
  // ... and of the velocities: once the fast modes have died out they are the slowest mode's shape,
  // whose frequency sets the best (critical) damping.
  double mv = 0;
  for (int32_t i : ctx.freeNodes) mv += s.mass[i] * glm::dot(w->v[i], w->v[i]);
  for (int b : ctx.freeBodies) mv += s.bodies[b].mass * w->vb[b] * w->vb[b];
  if (mv > 0) {
    multiply<glm::dvec3, double>(ctx, *t, w->v, w->vb, &w->kd, &w->kdb);
    double kv = 0;
    for (int32_t i : ctx.freeNodes) kv += glm::dot(w->v[i], w->kd[i]);
    for (int b : ctx.freeBodies) kv += w->vb[b] * w->kdb[b];
    if (kv > 0) wr = std::min(wr, std::sqrt(kv / mv));
  }
  // Critical for wr, and at least what keeps the midpoint method stable for the barely damped high
  // modes at dt * wmax = 0.3 (|1 + z + z^2 / 2| <= 1 needs a decay rate >= ~0.0034 wmax).
  w->gamma = std::max(2 * wr, 0.02 * wmax);
}

// The damped accelerations at state xs with velocities (vv, vvb); *f holds the forces at xs.
void accelerations(const Context& ctx, const SystemState& xs, const std::vector<glm::dvec3>& vv, const std::vector<double>& vvb,
                   double gamma, Forces* f, std::vector<glm::dvec3>* a, std::vector<double>* ab) {
  evalForces(ctx, xs, f);
  for (int32_t i : ctx.freeNodes) (*a)[i] = f->total[i] / ctx.s.mass[i] - gamma * vv[i];
  for (int b : ctx.freeBodies) (*ab)[b] = f->body[b] / ctx.s.bodies[b].mass - gamma * vvb[b];
}

// At rest: the residual is tiny and so is the distance the nodes would still coast under the damping
// (|v| / gamma) against the displacements.
bool atRest(const Context& ctx, const SystemState& x, const Forces& f, const MidpointWork& w, double tolerance) {
  double vmax, umax = 0;
  maxFreeVelocity(ctx, w.v, w.vb, &vmax);
  for (size_t i = 0; i < x.u.size(); ++i) umax = std::max(umax, glm::length(x.u[i]));
  return (f.residual <= tolerance * f.scale || f.residual == 0) && vmax <= tolerance * w.gamma * std::max(umax, 1e-9);
}

}  // namespace

void nodeForces(const SpringSystem& s, const SystemState& x, std::vector<glm::dvec3>* total, std::vector<glm::dvec3>* springOnly,
                std::vector<double>* bodyForce) {
  Context ctx(s);
  Forces f;
  evalForces(ctx, x, &f);
  *total = std::move(f.total);
  if (springOnly) *springOnly = std::move(f.spring);
  if (bodyForce) *bodyForce = std::move(f.body);
}

double potentialEnergy(const SpringSystem& s, const SystemState& x) { return energyOf(Context(s), x); }

// Newton iterations until the residual is within tolerance of the load scale: the tangent, an inexact CG
// step, a line search, and the rigid bodies' contacts engaged again after each step.
SolveResult solveStatic(const SpringSystem& s, const SolveSettings& settings, SystemState* xPtr) {
  SolveResult res;
  SystemState& x = *xPtr;
  applyBoundary(s, &x);
  const Context ctx(s);
  engageBodies(ctx, &x);
  Forces f;
  evalForces(ctx, x, &f);
  Tangent t;
  CgWork w(s.size(), s.bodies.size());
  SystemState trial;
  Forces ft;
  for (int it = 0; it < settings.maxIterations; ++it) {
    res.relativeResidual = f.scale > 0 ? f.residual / f.scale : 0;
    if ((ctx.freeNodes.empty() && ctx.freeBodies.empty()) || f.residual <= settings.tolerance * f.scale || f.residual == 0) {
      res.converged = true;
      break;
    }
    ++res.iterations;
    buildTangent(ctx, x, &t);
    const double eta = std::clamp(0.5 * f.residual / std::max(f.scale, 1e-300), 1e-4, 0.1);
    conjugateGradient(ctx, t, f, eta, &w, &res.innerIterations);
    bool accepted = false;
    if (!lineSearch(ctx, x, f, w, &trial, &ft, &accepted)) break;
    if (!accepted && !(ft.residual < f.residual)) break;  // no progress at rounding level: see the residual
    std::swap(x, trial);
    std::swap(f, ft);
    if (!ctx.freeBodies.empty()) {
      const std::vector<double> before = x.delta;
      engageBodies(ctx, &x);
      if (x.delta != before) evalForces(ctx, x, &f);
    }
  }
  res.relativeResidual = f.scale > 0 ? f.residual / f.scale : 0;
  if (f.residual <= settings.tolerance * f.scale) res.converged = true;
  return res;
}

// Midpoint (RK2) steps of the damped system until at rest: the time step and damping estimated every 100
// steps, rest checked every 10.
SolveResult solveDynamic(const SpringSystem& s, const SolveSettings& settings, SystemState* xPtr) {
  SolveResult res;
  SystemState& x = *xPtr;
  applyBoundary(s, &x);
  const Context ctx(s);
  if (ctx.freeNodes.empty() && ctx.freeBodies.empty()) {
    res.converged = true;
    return res;
  }
  engageBodies(ctx, &x);
  const SystemState start = x;
  MidpointWork w(s.size(), s.bodies.size());
  SystemState half = x;
  Forces f;
  Tangent t;
  for (int step = 0; step < settings.maxIterations; ++step) {
    if (step % 100 == 0) estimateStepAndDamping(ctx, x, start, &t, &w);
    accelerations(ctx, x, w.v, w.vb, w.gamma, &f, &w.a0, &w.ab0);
    if (step % 10 == 0) {
      res.relativeResidual = f.scale > 0 ? f.residual / f.scale : 0;
      if (atRest(ctx, x, f, w, settings.tolerance)) {
        res.converged = true;
        res.iterations = step;
        return res;
      }
    }
    const double dt = w.dt;
    for (int32_t i : ctx.freeNodes) half.u[i] = x.u[i] + 0.5 * dt * w.v[i];
    for (int b : ctx.freeBodies) half.delta[b] = x.delta[b] + 0.5 * dt * w.vb[b];
    for (int32_t i : ctx.freeNodes) w.vh[i] = w.v[i] + 0.5 * dt * w.a0[i];
    for (int b : ctx.freeBodies) w.vbh[b] = w.vb[b] + 0.5 * dt * w.ab0[b];
    accelerations(ctx, half, w.vh, w.vbh, w.gamma, &f, &w.ah, &w.abh);
    for (int32_t i : ctx.freeNodes) {
      x.u[i] += dt * w.vh[i];
      w.v[i] += dt * w.ah[i];
    }
    for (int b : ctx.freeBodies) {
      x.delta[b] += dt * w.vbh[b];
      w.vb[b] += dt * w.abh[b];
    }
    res.iterations = step + 1;
  }
  evalForces(ctx, x, &f);
  res.relativeResidual = f.scale > 0 ? f.residual / f.scale : 0;
  return res;
}

}  // namespace chairfit::detail
