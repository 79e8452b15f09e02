// Seat deformation and contact pressure (Mao et al. 2021, Sec 5.3): see seat_deformation.h.
//
// The pipeline: per-triangle materials -> voxels in the seat frame near the body (seat_voxels.h) ->
// mass-spring system (seat_springs.h) -> loads (LoadModel) -> steady state (DeformationSolver) ->
// pressure per node, chair vertex and body vertex -> summary and the rating inputs of Sec 5.4.
//
// Readings and choices (the paper leaves these open):
// - Springs: 6 axial (face) and 12 face-diagonal (edge) neighbours. A cubic lattice of axial springs k1
//   and diagonal springs k2 = kappa k1 has C11 = (k1 + 2 k2) / h, C12 = C44 = k2 / h, so a block under
//   uniaxial stress has E_lattice = (C11 - C12)(C11 + 2 C12) / (C11 + C12) = s k1 / h with
//   s = (1 + kappa)(1 + 4 kappa) / (1 + 3 kappa). For an axial cubic element alone (kappa = 0) this is
//   k = E L (stress F / L^2 over strain dL / L). We take kappa = 0.25 (Poisson's ratio 0.14: flexible
//   PU foam is ~0-0.3, nearly 0 in the plateau; and enough shear stiffness that the cushion spreads an
//   indentation to its neighbours) and k1 = E h / s, so a block of voxels has the material's compressive
//   modulus E exactly; the strain-dependent stiffness of the foam curve follows from the spring law in
//   seat_springs.h.
// - Fixed nodes: rigid materials; arms, footrests and frames; the underside of each seat-voxel column
//   (the seat shell or frame a cushion rests on) and the rear of each back column; foam deeper than
//   options.maxCushionDepth_m below the surface; domain faces cutting through the seat or back.
// - LoadModel::Contact: the body's skinned mesh is its rigid core, moved into the seat by delta_s along
//   -Y (and pitched by phi about a lateral axis, below) and into the back by delta_b along -Z. Every
//   chair column (seat: over x, z; back: over x, y) has one contact node, its top (front) voxel, and the
//   body's surface over it: the lowest body point in the column at most 3 cm inside the chair in the
//   fitted pose (the back: the rearmost). Default: between the core and the node lies the body's soft
//   tissue, a one-sided strain-stiffening spring (below), and delta_s, delta_b and phi are unknowns of
//   the same convex energy as the node displacements, loaded by the target forces: one Newton solve
//   gives the deformation and the body's equilibrium together. Targets: the seat pan carries
//   seatLoadShare x G; the back k_e |cos theta_b| x the seat load (the paper's backrest rule applied to
//   the totals) when the fitted body's back is within 2 cm of the backrest, else nothing; the pitch
//   moment is zero about the estimated centre of mass of what the seat carries (the seat's centre of
//   pressure lies under it; segment masses from de Leva 1996's male or female table, see
//   carriedMassCentreZ). options.rigidBody: the literal model instead: the body is rigid,
//   a node under the skin is moved onto it (prescribed displacement along -Y / -Z, no slip), nodes the
//   cushion pulls away from the skin (negative reaction) are released, the reaction of the prescribed
//   nodes is the contact force, and delta is searched (secant on sqrt(force), safeguarded by
//   bisection) for the target; no pitch. Rigid voxels under a rigid body have no defined pressure, so
//   they keep the tissue spring in both modes.
// - LoadModel::Paper: nodes within receptorDistance of the skin (measured from the voxel's face, i.e.
//   the node centre within receptorDistance + h / 2) are receptors; the seat pan's share G / A_touch each
//   (A_touch = their number; G the whole body weight, as the paper writes it), along -Y; back receptors
//   k_e F |cos theta_b| along -Z (theta_b the seat-to-back angle: the load grows with the recline and is
//   0 for an upright back; the paper's cos is negative past 90 degrees, so its magnitude is used).
// - Pressure of a node: its contact force over its voxel face h^2, kPa. "In contact": above
//   options.contactThreshold_kPa (0.5 kPa, about the lowest reading of seat pressure mats).
#include "chairfit/seat/seat_deformation.h"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <initializer_list>
#include <limits>
#include <optional>
#include <unordered_map>

#include "chairfit/core/bvh.h"
#include "seat/seat_springs.h"
#include "seat/seat_voxels.h"

namespace chairfit {
namespace {

using namespace detail;

constexpr float kGravity = 9.81f;
constexpr double kKappa = 0.25;
// The body's soft tissue between its rigid core (the skinned mesh moved as a whole) and the seat: a
// layer with a Fung-type exponential stress-strain law (soft tissue stiffens exponentially in
// compression; Fung, Biomechanics: Mechanical Properties of Living Tissues, 1993),
// sigma = A (exp(B eps) - 1) with an initial modulus A B = 10 kPa and B = 5: 5 kPa at 25%, 22 kPa at
// 50%, 64 kPa at 70% compression, over a thickness by body part: 35 mm under the buttocks (the gluteal
// tissue under the ischial tuberosities), 55 mm under the thighs (hamstrings and fat around the femur),
// 25 mm at the back (over the spine and shoulder blades), 30 mm elsewhere. Estimates, not fitted to one
// source: seated MRI studies show the tissue under the tuberosities compressed by about half on a
// cushion (e.g. Linder-Ganz et al. 2007, from memory) and the buttock's initial indentation modulus is
// of the order of 10 kPa. The law makes a hard seat concentrate the load where the body reaches deepest
// and a cushion spread it, as measured.
constexpr double kTissueInitialModulus_kPa = 10.0;
constexpr double kTissueExponent = 5.0;
double tissueThicknessOf(BodyPart part) {
  switch (part) {
    case BodyPart::Buttocks: return 0.035;
    case BodyPart::Thighs: return 0.055;
    case BodyPart::Back:
    case BodyPart::Waist:
    case BodyPart::Chest: return 0.025;
    default: return 0.030;
  }
}

// Share of the body weight on the seat pan: ~0.75 with the feet on the floor (the rest on the feet and
// the backrest) and ~0.95 with the feet hanging. An estimate in line with the commonly cited
// distribution of Drummond et al. 1982 (buttocks and thighs ~ 80% of the weight in upright sitting),
// which we have not re-read.
constexpr float kSeatShareFeetOnFloor = 0.75f;
constexpr float kSeatShareFeetFree = 0.95f;
constexpr float kBackReach_m = 0.02f;     // the back is loaded when the fitted body is this close to it
constexpr float kNotSeated_m = 0.05f;     // the body's lowest point this far above the seat: not sitting
constexpr float kMaxIndentStrain = 0.9f;
// The body surface over a chair column is its lowest point at most this far inside the chair in the
// fitted pose: the fit leaves the resting skin within ~2 cm of the surface, and deeper body points are
// passing beside the seat (the calves under its front edge), not resting on it.
constexpr float kSkinWindow_m = 0.03f;  // prescribed indentation at most 90% of the slab (full densification)
constexpr float kIschialRadius_m = 0.05f;
constexpr float kIschialHalfSpacing_m = 0.06f;  // tuberosities ~12 cm apart (estimate; bi-ischial ~10-13 cm)

bool finite(const glm::vec3& v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); }

double nowMs() {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

struct Column {
  int node = -1;
  int side = 0;          // 0 seat pan (normal +Y), 1 backrest (normal +Z)
  glm::vec2 uv{0};       // seat: (x, z); back: (x, y)
  float surface = 0;     // chair surface along the normal
  float maxDepth = 0;    // how far the node may be pushed in
  float thickness = 0;   // the slab under the node (capped at maxCushionDepth)
  float skin = std::numeric_limits<float>::infinity();  // body surface along the normal (fitted pose)
  int bodyTriangle = -1;
  bool released = false;  // rigid-body contact: pulled off the skin
  bool rigidNode = false;
  double force = 0;       // contact force, N (>= 0)
  bool hasSkin() const { return std::isfinite(skin); }
  float gap() const { return skin - surface; }
  glm::vec3 normal() const { return side == 0 ? glm::vec3(0, 1, 0) : glm::vec3(0, 0, 1); }
  glm::vec3 skinPoint() const { return side == 0 ? glm::vec3(uv.x, skin, uv.y) : glm::vec3(uv.x, uv.y, skin); }
};

// Body parts that do not rest on the seat pan (the shanks and feet hang in front of it or stand on the
// floor; where the fitted pose has the calf against the seat's front face it would move with the knee,
// not sink with the body) or press the backrest (the arms beside a wrap-around back).
bool restsOn(BodyPart part, int side) {
  if (side == 0) return part != BodyPart::Legs && part != BodyPart::Feet;
  return part != BodyPart::UpperArms && part != BodyPart::Forearms && part != BodyPart::Hands;
}

// The body's surface over each column: the lowest body point above `low` along the column's axis.
void rasteriseBody(const TriangleMesh& body, const std::vector<BodyPart>* parts, int side, const VoxelModel& vm,
                   std::vector<Column>* columns, const std::vector<int>& columnOfCell, int nu, int nv) {
  const float h = vm.h;
  const float u0 = vm.origin.x, v0 = side == 0 ? vm.origin.z : vm.origin.y;
  auto uvOf = [&](const glm::vec3& p) { return side == 0 ? glm::vec2(p.x, p.z) : glm::vec2(p.x, p.y); };
  auto hOf = [&](const glm::vec3& p) { return side == 0 ? p.y : p.z; };
  for (size_t t = 0; t < body.triangleCount(); ++t) {
    if (parts && !restsOn((*parts)[body.indices[3 * t]], side)) continue;
    const glm::vec3 A = body.vertex(t, 0), B = body.vertex(t, 1), C = body.vertex(t, 2);
    const glm::vec2 a = uvOf(A), b = uvOf(B), c = uvOf(C);
    const float area = (b.x - a.x) * (c.y - a.y) - (c.x - a.x) * (b.y - a.y);
    if (std::fabs(area) < 1e-12f) continue;
    const glm::vec2 lo = glm::min(a, glm::min(b, c)), hi = glm::max(a, glm::max(b, c));
    const int i0 = std::max(0, int(std::ceil((lo.x - u0) / h - 0.5f)));
    const int i1 = std::min(nu - 1, int(std::floor((hi.x - u0) / h - 0.5f)));
    const int j0 = std::max(0, int(std::ceil((lo.y - v0) / h - 0.5f)));
    const int j1 = std::min(nv - 1, int(std::floor((hi.y - v0) / h - 0.5f)));
    for (int j = j0; j <= j1; ++j)
      for (int i = i0; i <= i1; ++i) {
        const int ci = columnOfCell[size_t(j) * nu + i];
        if (ci < 0) continue;
        Column& col = (*columns)[ci];
        const glm::vec2 p(u0 + (i + 0.5f) * h, v0 + (j + 0.5f) * h);
        const float w1 = ((p.x - a.x) * (c.y - a.y) - (c.x - a.x) * (p.y - a.y)) / area;
        const float w2 = ((b.x - a.x) * (p.y - a.y) - (p.x - a.x) * (b.y - a.y)) / area;
        const float w0 = 1 - w1 - w2;
        if (w0 < -1e-5f || w1 < -1e-5f || w2 < -1e-5f) continue;
        const float z = w0 * hOf(A) + w1 * hOf(B) + w2 * hOf(C);
        const float low = col.surface - kSkinWindow_m;
        if (z >= low && z < col.skin) {
          col.skin = z;
          col.bodyTriangle = int(t);
        }
      }
  }
}

// The state deformSeat's stages pass on: the voxels and springs, the contact columns, the solution,
// and per node the contact force and the body point it carries.
struct Problem {
  const FitScene* scene = nullptr;
  const SeatedBody* body = nullptr;
  DeformationOptions options;
  std::vector<int> triangleMaterial;  // per scene triangle, the override applied
  VoxelModel vm;
  SpringSystem sys;
  std::vector<Column> columns;
  std::vector<int> nodeColumn;       // per node: column index or -1
  std::vector<int> columnOfCell[2];  // per cell of the seat's (x, z) and the back's (x, y) grid: column or -1
  bool rigidBody = false;            // prescribed displacement at deformable contact nodes
  SystemState x;
  int iterations = 0;
  bool converged = true;
  // Set by the load stage, per node.
  std::vector<double> nodeForce;        // contact force (N), 0 where unloaded
  std::vector<glm::vec3> contactPoint;  // the body point a loaded node carries
  std::vector<int> contactTriangle;     // its body triangle, or -1
};

Status solveSystem(Problem& p) {
  SolveSettings st;
  // Newton converges in ~5-15 iterations on the convex energy; 100 bounds a pathological case.
  st.maxIterations = p.options.solver == DeformationSolver::MidpointDynamic ? p.options.maxIterations
                                                                            : std::min(p.options.maxIterations, 100);
  st.tolerance = p.options.tolerance;
  const SolveResult r = p.options.solver == DeformationSolver::MidpointDynamic ? solveDynamic(p.sys, st, &p.x)
                                                                              : solveStatic(p.sys, st, &p.x);
  p.iterations += r.iterations;
  if (!r.converged) p.converged = false;
  for (const auto& v : p.x.u)
    if (!std::isfinite(v.x) || !std::isfinite(v.y) || !std::isfinite(v.z))
      return Status::error(StatusCode::InvalidInput, "the seat deformation diverged (non-finite displacements)");
  return Status::success();
}

// Contact force per column for the current solution: the reaction at prescribed nodes (rigid body),
// else the contact spring's force. Returns the totals per side.
void columnForces(Problem& p, double force[2]) {
  std::vector<glm::dvec3> total, spring;
  nodeForces(p.sys, p.x, &total, &spring);
  force[0] = force[1] = 0;
  for (Column& c : p.columns) {
    c.force = 0;
    if (p.sys.state[c.node] == kPrescribed) c.force = glm::dot(spring[c.node], glm::dvec3(c.normal()));
    else if (p.sys.contactArea[c.node] > 0) c.force = contactForce(p.sys, p.x, c.node);
    if (c.force > 0) force[c.side] += c.force;
  }
}

// Rigid-body contact for given offsets (seat, back): nodes under the skin are prescribed onto it,
// nodes with a pulling reaction released, and the system solved. Rigid nodes keep their tissue springs
// (on bodies whose delta is given).
Status evaluateRigidBody(Problem& p, const double delta[2], double force[2]) {
  p.x.delta.assign(2, 0.0);
  p.x.delta[0] = delta[0];
  p.x.delta[1] = delta[1];
  for (Column& c : p.columns) {
    if (c.rigidNode || !c.hasSkin()) continue;
    const double pen = delta[c.side] - c.gap();
    const glm::dvec3 n(c.normal());
    const double in = p.x.u.empty() ? 0.0 : -glm::dot(p.x.u[c.node], n);  // how far the node is in now
    if (c.released && in < pen) c.released = false;  // it would be inside the body again
    if (pen > 0 && !c.released) {
      p.sys.state[c.node] = kPrescribed;
      p.sys.target[c.node] = -n * std::min(pen, double(c.maxDepth));
    } else {
      p.sys.state[c.node] = kFree;
    }
  }
  for (int pass = 0; pass < 3; ++pass) {
    Status s = solveSystem(p);
    if (!s.ok()) return s;
    columnForces(p, force);
    bool changed = false;
    for (Column& c : p.columns)
      if (!c.rigidNode && c.hasSkin() && p.sys.state[c.node] == kPrescribed && c.force < 0) {
        c.released = true;
        p.sys.state[c.node] = kFree;
        changed = true;
      }
    if (!changed) break;
  }
  return Status::success();
}

// The rigid body's offsets that give the target loads: per side a secant on sqrt(force) (a paraboloid
// pressed into a Winkler foundation gives force ~ (delta - delta0)^2, so sqrt is nearly linear), kept
// inside the bracket found so far and within 1 cm of the last offset, else bisection.
Status searchRigidBody(Problem& p, const double target[2], const double start[2], double delta[2], double force[2]) {
  struct Side {
    bool active = false, done = false;
    double lo = 0, hi = std::numeric_limits<double>::infinity();
    double start = 0, d0 = 0, r0 = 0, d1 = 0, r1 = 0;
  } side[2];
  for (int k = 0; k < 2; ++k) {
    double gmin = std::numeric_limits<double>::infinity();
    for (const Column& c : p.columns)
      if (c.side == k && c.hasSkin()) gmin = std::min(gmin, double(c.gap()));
    side[k].active = target[k] > 0 && std::isfinite(gmin);
    if (!side[k].active) {
      delta[k] = std::isfinite(gmin) ? gmin - 0.01 : 0;  // out of contact
      continue;
    }
    side[k].lo = side[k].start = side[k].d1 = gmin;
    delta[k] = std::max(start[k], gmin + 1e-3);
  }
  const double tol = 0.005;
  for (int it = 0; it < 40; ++it) {
    Status s = evaluateRigidBody(p, delta, force);
    if (!s.ok()) return s;
    bool allDone = true;
    double next[2] = {delta[0], delta[1]};
    for (int k = 0; k < 2; ++k) {
      Side& sd = side[k];
      if (!sd.active) continue;
      const double T = target[k], R = force[k];
      sd.done = std::fabs(R - T) <= tol * T;
      if (R < T) sd.lo = std::max(sd.lo, delta[k]);
      else sd.hi = std::min(sd.hi, delta[k]);
      if (sd.hi - sd.lo < 1e-6) sd.done = true;
      if (sd.done) continue;
      allDone = false;
      sd.d0 = sd.d1;
      sd.r0 = sd.r1;
      sd.d1 = delta[k];
      sd.r1 = R;
      double d = std::numeric_limits<double>::quiet_NaN();
      const double q0 = std::sqrt(sd.r0), q1 = std::sqrt(sd.r1);
      if (std::fabs(q1 - q0) > 1e-12) d = sd.d1 + (std::sqrt(T) - q1) * (sd.d1 - sd.d0) / (q1 - q0);
      const bool inside = std::isfinite(d) && d > sd.lo && d < sd.hi;
      if (!inside) d = std::isfinite(sd.hi) ? 0.5 * (sd.lo + sd.hi) : sd.lo + std::max(sd.lo - sd.start, 0.005);
      next[k] = std::clamp(d, delta[k] - 0.01, delta[k] + 0.01);
    }
    if (allDone) return Status::success();
    delta[0] = next[0];
    delta[1] = next[1];
  }
  p.converged = false;
  return evaluateRigidBody(p, delta, force);
}

// Fixes the free seat and back nodes away from where the body may touch: columns whose gap is within
// `reach` of the guessed offset, grown by `grow` columns (the foam's shear spreads an indentation over
// a few voxels; beyond, the cushion barely moves). Returns the nodes it fixed.
std::vector<int> restrictToContact(Problem& p, const double guess[2], const bool loaded[2], float reach, int grow) {
  const VoxelModel& V = p.vm;
  const int dims[2][2] = {{V.nx, V.nz}, {V.nx, V.ny}};
  std::vector<uint8_t> mask[2];
  for (int k = 0; k < 2; ++k) {
    const int nu = dims[k][0], nv = dims[k][1];
    std::vector<uint8_t> seed(size_t(nu) * nv, 0);
    for (const Column& c : p.columns) {
      if (c.side != k || !loaded[k] || !c.hasSkin() || c.gap() > guess[k] + reach) continue;
      const glm::ivec3 cell = V.cell[c.node];
      seed[size_t(k == 0 ? cell.z : cell.y) * nu + cell.x] = 1;
    }
    mask[k].assign(seed.size(), 0);
    for (int j = 0; j < nv; ++j)
      for (int i = 0; i < nu; ++i) {
        if (!seed[size_t(j) * nu + i]) continue;
        for (int dj = -grow; dj <= grow; ++dj)
          for (int di = -grow; di <= grow; ++di) {
            const int a = i + di, b = j + dj;
            if (a >= 0 && b >= 0 && a < nu && b < nv) mask[k][size_t(b) * nu + a] = 1;
          }
      }
  }
  std::vector<int> fixedNow;
  for (size_t a = 0; a < V.nodeCount(); ++a) {
    if (p.sys.state[a] != kFree) continue;
    const int k = V.compartment[a] == uint8_t(Compartment::Seat) ? 0 : V.compartment[a] == uint8_t(Compartment::Back) ? 1 : -1;
    if (k < 0) continue;
    const glm::ivec3 c = V.cell[a];
    if (mask[k][size_t(k == 0 ? c.z : c.y) * dims[k][0] + c.x]) continue;
    p.sys.state[a] = kFixed;
    fixedNow.push_back(int(a));
  }
  return fixedNow;
}

// The tissue spring's secant stiffness at 40% compression for a node face of area `area` (N/m).
double tissueSecant(const SpringSystem& s, double area, int node) {
  double slope;
  return area * s.tissue.eval(0.4, &slope) / 0.4 / s.contactThickness[node];
}

// A first guess of the displacements for offsets `delta`: each column's foam takes its series share of
// the indentation (as in winklerGuess), falling linearly to the column's fixed underside.
void winklerStart(Problem& p, const double delta[2]) {
  const auto& mats = seatMaterials();
  const VoxelModel& V = p.vm;
  const double h2 = double(V.h) * V.h;
  for (const Column& c : p.columns) {
    if (!c.hasSkin() || c.rigidNode || p.sys.contactArea[c.node] <= 0) continue;
    const double pen = delta[c.side] - c.gap();
    if (pen <= 0) continue;
    const SeatMaterial& m = mats[V.material[c.node]];
    const double kFoam = seatMaterialStress_kPa(m, 0.4f) / 0.4 * 1000.0 * h2 / std::max(1e-3, double(c.thickness));
    const double kt = tissueSecant(p.sys, h2, c.node);
    const double xf = std::min(pen * kt / (kt + kFoam), double(c.maxDepth));
    const glm::ivec3 top = V.cell[c.node];
    const int run = std::max(1, int(std::lround(c.thickness / V.h)));
    for (int r = 0; r < run; ++r) {
      const int a = c.side == 0 ? V.node(top.x, top.y - r, top.z) : V.node(top.x, top.y, top.z - r);
      if (a < 0 || p.sys.state[a] != kFree) continue;
      p.x.u[a] = -glm::dvec3(c.normal()) * (xf * double(run - 1 - r) / std::max(1, run - 1));
    }
  }
}

// A first guess of the offsets: every column a spring (the tissue in series with the column of foam
// under it, secant stiffness at 40% strain) pressed by delta - gap, solved for the target load.
void winklerGuess(const Problem& p, const double target[2], double delta[2]) {
  const auto& mats = seatMaterials();
  for (int k = 0; k < 2; ++k) {
    std::vector<std::pair<double, double>> cols;  // gap, stiffness
    double gmin = std::numeric_limits<double>::infinity();
    for (const Column& c : p.columns) {
      if (c.side != k || !c.hasSkin()) continue;
      const SeatMaterial& m = mats[p.vm.material[c.node]];
      const double h2 = double(p.vm.h) * p.vm.h;
      double kFoam = std::numeric_limits<double>::infinity();
      if (!m.rigid && !c.rigidNode) kFoam = seatMaterialStress_kPa(m, 0.4f) / 0.4 * 1000.0 * h2 / std::max(1e-3, double(c.thickness));
      const double kt = p.rigidBody && !c.rigidNode ? std::numeric_limits<double>::infinity() : tissueSecant(p.sys, h2, c.node);
      const double kk = std::isfinite(kt) ? 1.0 / (1.0 / kt + 1.0 / kFoam) : kFoam;
      if (!std::isfinite(kk)) continue;
      cols.push_back({c.gap(), kk});
      gmin = std::min(gmin, double(c.gap()));
    }
    if (cols.empty() || !(target[k] > 0)) {
      delta[k] = std::isfinite(gmin) ? gmin : 0;
      continue;
    }
    auto load = [&](double d) {
      double f = 0;
      for (const auto& c : cols) f += c.second * std::max(0.0, d - c.first);
      return f;
    };
    double lo = gmin, hi = gmin + 0.02;
    while (load(hi) < target[k] && hi < gmin + 1.0) hi += 0.02;
    for (int it = 0; it < 50; ++it) {
      const double mid = 0.5 * (lo + hi);
      (load(mid) < target[k] ? lo : hi) = mid;
    }
    delta[k] = 0.5 * (lo + hi);
  }
}

// ---- The stages of deformSeat, in order.

// 1. The inputs: a body with a finite mesh and a mass, a built scene with a seat, options in range.
Status checkInputs(const FitScene& scene, const SeatedBody& body, const DeformationOptions& options) {
  if (!body.mesh || body.mesh->positions.empty() || body.mesh->triangleCount() == 0)
    return Status::error(StatusCode::InvalidInput, "no body: the seated body has no mesh");
  if (!(body.mass_kg > 0) || !std::isfinite(body.mass_kg) || body.mass_kg > 1000)
    return Status::error(StatusCode::InvalidInput, "the body mass must be a positive number of kilograms");
  for (const auto& v : body.mesh->positions)
    if (!finite(v)) return Status::error(StatusCode::InvalidInput, "the body mesh has non-finite vertex positions");
  for (uint32_t i : body.mesh->indices)
    if (i >= body.mesh->positions.size()) return Status::error(StatusCode::InvalidInput, "the body mesh has an index out of range");
  if (body.parts && body.parts->size() != body.mesh->positions.size())
    return Status::error(StatusCode::InvalidInput, "the body's part labels do not match its vertices");
  const size_t nt = scene.mesh.triangleCount();
  if (nt == 0 || scene.triangleCompartment.size() != nt)
    return Status::error(StatusCode::InvalidInput, "the chair scene is empty (build it with buildFitScene)");
  for (const auto& v : scene.mesh.positions)
    if (!finite(v)) return Status::error(StatusCode::InvalidInput, "the chair mesh has non-finite vertex positions");
  if (scene.parts[int(Compartment::Seat)].map.empty())
    return Status::error(StatusCode::NoSeat, "the seat pan has no top surface to deform");
  if (!(options.voxel_m >= 0) || (options.voxel_m > 0 && (options.voxel_m < 0.002f || options.voxel_m > 0.1f)))
    return Status::error(StatusCode::InvalidInput, "voxel_m must be 0 (automatic) or 2-100 mm");
  if (options.maxIterations <= 0 || !(options.tolerance > 0) || !(options.tolerance < 1))
    return Status::error(StatusCode::InvalidInput, "maxIterations must be positive and tolerance in (0, 1)");
  if (!(options.seatLoadShare >= 0 && options.seatLoadShare <= 1))
    return Status::error(StatusCode::InvalidInput, "seatLoadShare must be in [0, 1] (0: from the pose)");
  if (!(options.receptorDistance_m >= 0 && options.receptorDistance_m < 0.1f) || !(options.backrestFactor >= 0) ||
      !std::isfinite(options.backrestFactor) || !(options.contactThreshold_kPa >= 0) || !(options.maxCushionDepth_m > 0) ||
      options.maxNodes < 8)
    return Status::error(StatusCode::InvalidInput, "a deformation option is out of range");
  return Status::success();
}

bool seatOrBack(Compartment c) { return c == Compartment::Seat || c == Compartment::Back; }

// 2. Per scene triangle its material: as given (or medium foam on the seat and back and wood elsewhere
// when none is given), the override on every seat and back triangle.
Status resolveMaterials(const FitScene& scene, const std::vector<int>& given, const std::string& override, std::vector<int>* out) {
  const auto& mats = seatMaterials();
  const size_t nt = scene.mesh.triangleCount();
  std::vector<int>& triMat = *out;
  triMat = given;
  if (triMat.empty()) {  // no names known: medium foam for the seat and back, wood elsewhere
    const int foam = int(findSeatMaterial("medium-foam") - mats.data()), wood = int(findSeatMaterial("wood") - mats.data());
    triMat.resize(nt);
    for (size_t t = 0; t < nt; ++t) triMat[t] = seatOrBack(scene.triangleCompartment[t]) ? foam : wood;
  }
  if (triMat.size() != nt)
    return Status::error(StatusCode::InvalidInput, "triangleMaterial has " + std::to_string(triMat.size()) +
                                                       " entries for " + std::to_string(nt) + " chair triangles");
  for (int m : triMat)
    if (m < 0 || size_t(m) >= mats.size()) return Status::error(StatusCode::InvalidInput, "triangleMaterial holds an unknown material index");
  if (!override.empty()) {
    const SeatMaterial* m = findSeatMaterial(override);
    if (!m) m = seatMaterialFromName(override);
    if (!m) return Status::error(StatusCode::InvalidInput, "unknown seat material '" + override + "'");
    for (size_t t = 0; t < nt; ++t)
      if (seatOrBack(scene.triangleCompartment[t])) triMat[t] = int(m - mats.data());
  }
  return Status::success();
}

// 3. The voxels: the seat and back within reach of the body (its box grown by a margin and, below and
// behind, by the cushion depth), about the seat width / 40 (8-20 mm) unless given, coarsened by 1.25
// until within the node limit.
Status voxeliseNearBody(Problem& p) {
  const FitScene& scene = *p.scene;
  const DeformationOptions& options = p.options;
  Aabb chairBox;
  for (size_t t = 0; t < scene.mesh.triangleCount(); ++t)
    if (seatOrBack(scene.triangleCompartment[t]))
      for (int k = 0; k < 3; ++k) chairBox.expand(scene.mesh.vertex(t, k));
  const Aabb bodyBox = boundsOf(p.body->mesh->positions);
  float h = options.voxel_m;
  if (h <= 0) {
    const float width = scene.parameters.seatWidth_m > 0 ? scene.parameters.seatWidth_m : 2 * scene.seatHalfWidth_m;
    h = std::clamp(width / 40.0f, 0.008f, 0.020f);
  }
  for (int attempt = 0;; ++attempt) {
    const float margin = 0.03f + 2 * h;
    Aabb reach = bodyBox;
    reach.min -= glm::vec3(margin, margin + options.maxCushionDepth_m, margin + options.maxCushionDepth_m);
    reach.max += glm::vec3(margin);
    Aabb dom;
    dom.min = glm::max(chairBox.min, reach.min);
    dom.max = glm::min(chairBox.max, reach.max);
    if (dom.empty() || dom.max.y <= dom.min.y || dom.max.z <= dom.min.z)
      return Status::error(StatusCode::InvalidInput, "the body is nowhere near the seat (fit the sitting pose first)");
    dom.min -= glm::vec3(0.5f * h);
    dom.max += glm::vec3(0.5f * h);
    VoxeliseOptions vo;
    vo.h = h;
    vo.domain = dom;
    vo.maxCushionDepth_m = options.maxCushionDepth_m;
    vo.maxNodes = options.maxNodes;
    vo.clampMinX = reach.min.x > chairBox.min.x;
    vo.clampMaxX = reach.max.x < chairBox.max.x;
    vo.clampMinY = reach.min.y > chairBox.min.y;
    vo.clampMaxY = reach.max.y < chairBox.max.y;
    vo.clampMinZ = reach.min.z > chairBox.min.z;
    vo.clampMaxZ = reach.max.z < chairBox.max.z;
    if (voxelise(scene, p.triangleMaterial, vo, &p.vm)) {
      if (p.vm.nodeCount() == 0) return Status::error(StatusCode::InvalidInput, "no part of the seat lies under the body");
      return Status::success();
    }
    if (attempt > 12) return Status::error(StatusCode::TooLarge, "the seat cannot be voxelised within the node limit");
    h *= 1.25f;  // over the node or cell limit: coarser voxels
  }
}

// 4a. The nodes: rest positions, masses, fixed or free; the materials' curves (Pa); the weak anchor
// (1e-6 of the softest free material's stiffness). Returns the number of fixed nodes.
size_t prepareNodes(Problem& p) {
  const auto& mats = seatMaterials();
  const VoxelModel& V = p.vm;
  const float h = V.h;
  SpringSystem& sys = p.sys;
  sys.resize(V.nodeCount());
  sys.curves.resize(mats.size());
  for (size_t m = 0; m < mats.size(); ++m) {
    StressCurve& c = sys.curves[m];
    c.tensionModulus = mats[m].youngsModulus_kPa * 1000.0;
    for (const auto& pt : mats[m].stressStrain) {
      c.strain.push_back(pt.x);
      c.stress.push_back(pt.y * 1000.0);
    }
    c.prepare();
  }
  float minE = 1e30f;
  size_t fixed = 0;
  for (size_t a = 0; a < V.nodeCount(); ++a) {
    sys.rest[a] = glm::dvec3(V.centre(V.cell[a]));
    sys.state[a] = V.fixed[a] ? kFixed : kFree;
    const SeatMaterial& mat = mats[V.material[a]];
    sys.mass[a] = double(mat.density_kg_m3) * h * h * h;
    if (!V.fixed[a]) minE = std::min(minE, mat.youngsModulus_kPa);
    if (V.fixed[a]) ++fixed;
  }
  if (minE < 1e29f) sys.anchor = 1e-6 * minE * 1000.0 * h;
  return fixed;
}

// 4b. The springs (see the file's head): to the 3 axial and 6 face-diagonal neighbours ahead of each
// node, of the softer deformable end's material; none between two fixed or two rigid nodes. A free node
// left without springs (a lone speck) is fixed.
void connectSprings(Problem& p) {
  const auto& mats = seatMaterials();
  const VoxelModel& V = p.vm;
  const float h = V.h;
  SpringSystem& sys = p.sys;
  const double sLattice = (1 + kKappa) * (1 + 4 * kKappa) / (1 + 3 * kKappa);
  const glm::ivec3 offsets[9] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}, {1, 1, 0}, {1, -1, 0}, {1, 0, 1}, {1, 0, -1}, {0, 1, 1}, {0, 1, -1}};
  std::vector<int> springCount(V.nodeCount(), 0);
  for (size_t a = 0; a < V.nodeCount(); ++a) {
    const glm::ivec3 c = V.cell[a];
    for (int o = 0; o < 9; ++o) {
      const glm::ivec3 q = c + offsets[o];
      const int b = V.node(q.x, q.y, q.z);
      if (b < 0 || (V.fixed[a] && V.fixed[b])) continue;
      const SeatMaterial& ma = mats[V.material[a]];
      const SeatMaterial& mb = mats[V.material[b]];
      int mi = V.material[a];
      if (ma.rigid || (!mb.rigid && mb.youngsModulus_kPa < ma.youngsModulus_kPa)) mi = V.material[b];
      if (mats[mi].rigid) continue;  // both rigid: nothing deforms
      Spring sp;
      sp.i = int32_t(a);
      sp.j = b;
      const bool axial = o < 3;
      sp.restLength = axial ? h : h * std::sqrt(2.0f);
      sp.q = axial ? 1.0f : 2.0f;
      sp.c = float((axial ? 1.0 : kKappa) * h / sLattice);
      sp.curve = mi;
      sys.springs.push_back(sp);
      ++springCount[a];
      ++springCount[b];
    }
  }
  for (size_t a = 0; a < V.nodeCount(); ++a)
    if (sys.state[a] == kFree && springCount[a] == 0) sys.state[a] = kFixed;
}

// 5. The contact columns of one side (0: the seat pan, columns over (x, z), the top voxel; 1: the back,
// columns over (x, y), the front voxel), with the chair surface, the slab under the node and how deep it
// may be pushed; then the body's surface over each.
void findColumns(Problem& p, int side) {
  const VoxelModel& V = p.vm;
  const float h = V.h;
  const Compartment comp = side == 0 ? Compartment::Seat : Compartment::Back;
  const SurfaceMap& map = p.scene->parts[int(comp)].map;
  const int nu = V.nx, nv = side == 0 ? V.nz : V.ny, nd = side == 0 ? V.ny : V.nz;
  // The node at (u, v) and depth d along the side's normal (d = nd - 1 outermost).
  auto nodeAt = [&](int u, int v, int d) { return side == 0 ? V.node(u, d, v) : V.node(u, v, d); };
  auto inSide = [&](int a) { return a >= 0 && V.compartment[a] == uint8_t(comp); };
  p.columnOfCell[side].assign(size_t(nu) * nv, -1);
  for (int v = 0; v < nv; ++v)
    for (int u = 0; u < nu; ++u)
      for (int d = nd - 1; d >= 0; --d) {
        const int a = nodeAt(u, v, d);
        if (!inSide(a)) continue;
        Column c;
        c.node = a;
        c.side = side;
        const glm::vec3 q = V.centre(V.cell[a]);
        c.uv = side == 0 ? glm::vec2(q.x, q.z) : glm::vec2(q.x, q.y);
        const float outer = (side == 0 ? q.y : q.z) + 0.5f * h;
        const SurfaceSample s = map.empty() ? SurfaceSample() : map.at(c.uv.x, c.uv.y);
        c.surface = s.valid ? std::min(s.front, outer) : outer;
        int run = 0;
        while (d - run >= 0 && inSide(nodeAt(u, v, d - run))) ++run;
        c.thickness = std::min(float(run) * h, p.options.maxCushionDepth_m);
        c.maxDepth = kMaxIndentStrain * std::max(c.thickness - h, 0.5f * h);
        c.rigidNode = V.fixed[a] != 0;
        p.nodeColumn[a] = int(p.columns.size());
        p.columnOfCell[side][size_t(v) * nu + u] = int(p.columns.size());
        p.columns.push_back(c);
        break;
      }
}

// 6. The body's soft tissue between its rigid core and the seat (Fung's exponential law, see kTissue*),
// sampled every 5% strain to 90%.
void prepareTissue(SpringSystem& sys) {
  StressCurve& t = sys.tissue;
  const double A = kTissueInitialModulus_kPa * 1000.0 / kTissueExponent;
  for (int k = 0; k <= 18; ++k) {
    const double e = 0.05 * k;
    t.strain.push_back(e);
    t.stress.push_back(A * (std::exp(kTissueExponent * e) - 1.0));
  }
  t.tensionModulus = kTissueInitialModulus_kPa * 1000.0;
  t.prepare();
}

// Segment masses as fractions of the body mass (de Leva, "Adjustments to Zatsiorsky-Seluyanov's segment
// inertia parameters", J Biomech 29(9), 1996, Table 4): head and neck, trunk, and per side upper arm,
// forearm, hand, thigh, shank and foot. A body of unknown sex (a scan, a rigged avatar) takes the mean
// of the two tables.
struct SegmentMasses {
  double headNeck, trunk, upperArm, forearm, hand, thigh, shank, foot;
};
constexpr SegmentMasses kDeLevaMale{0.0694, 0.4346, 0.0271, 0.0162, 0.0061, 0.1416, 0.0433, 0.0137};
constexpr SegmentMasses kDeLevaFemale{0.0668, 0.4257, 0.0255, 0.0138, 0.0056, 0.1478, 0.0481, 0.0129};

SegmentMasses segmentMassesOf(const std::optional<Sex>& sex) {
  if (sex) return *sex == Sex::Female ? kDeLevaFemale : kDeLevaMale;
  const SegmentMasses& m = kDeLevaMale;
  const SegmentMasses& f = kDeLevaFemale;
  return {0.5 * (m.headNeck + f.headNeck), 0.5 * (m.trunk + f.trunk), 0.5 * (m.upperArm + f.upperArm), 0.5 * (m.forearm + f.forearm),
          0.5 * (m.hand + f.hand),         0.5 * (m.thigh + f.thigh), 0.5 * (m.shank + f.shank),       0.5 * (m.foot + f.foot)};
}

// The share of the body mass a body part label carries (both sides; the trunk's and the head's shares
// are split over their labels by the caller).
double massFraction(const SegmentMasses& m, BodyPart part) {
  switch (part) {
    case BodyPart::Head: case BodyPart::Neck: return m.headNeck;
    case BodyPart::Chest: case BodyPart::Back: case BodyPart::Waist: case BodyPart::Buttocks: return m.trunk;
    case BodyPart::UpperArms: return 2 * m.upperArm;
    case BodyPart::Forearms: return 2 * m.forearm;
    case BodyPart::Hands: return 2 * m.hand;
    case BodyPart::Thighs: return 2 * m.thigh;
    case BodyPart::Legs: return 2 * m.shank;
    case BodyPart::Feet: return 2 * m.foot;
  }
  return 0.0;
}

// The z of the centre of mass of what the seat carries: each body part's skin centroid weighted by its
// segment mass (the trunk's share split over chest, back, waist and buttocks by skin area, the head's
// over head and neck); the shanks and feet left out when the feet are on the floor. Without part labels,
// the mean of the skin. *weight: the summed weights (0: none).
double carriedMassCentreZ(const SeatedBody& body, double* weight) {
  const TriangleMesh& mesh = *body.mesh;
  std::array<double, kBodyPartCount> area{}, areaZ{};
  for (size_t t = 0; t < mesh.triangleCount(); ++t) {
    const int part = body.parts ? int((*body.parts)[mesh.indices[3 * t]]) : int(BodyPart::Buttocks);
    const double a = mesh.triangleArea(t);
    area[part] += a;
    areaZ[part] += a * (mesh.vertex(t, 0).z + mesh.vertex(t, 1).z + mesh.vertex(t, 2).z) / 3.0;
  }
  const SegmentMasses masses = segmentMassesOf(body.sex);
  auto areaOf = [&](std::initializer_list<BodyPart> parts) {
    double s = 0;
    for (BodyPart q : parts) s += area[int(q)];
    return s;
  };
  const double trunkArea = areaOf({BodyPart::Chest, BodyPart::Back, BodyPart::Waist, BodyPart::Buttocks});
  const double headArea = areaOf({BodyPart::Head, BodyPart::Neck});
  double wz = 0, w = 0;
  for (int k = 0; k < kBodyPartCount; ++k) {
    const BodyPart part = BodyPart(k);
    if (area[k] <= 0) continue;
    if (body.feetOnFloor && (part == BodyPart::Legs || part == BodyPart::Feet)) continue;
    const bool trunk = part == BodyPart::Chest || part == BodyPart::Back || part == BodyPart::Waist || part == BodyPart::Buttocks;
    const bool head = part == BodyPart::Head || part == BodyPart::Neck;
    const double m = !body.parts ? 1.0 : massFraction(masses, part) * (trunk ? area[k] / trunkArea : head ? area[k] / headArea : 1.0);
    wz += m * areaZ[k] / area[k];
    w += m;
  }
  *weight = w;
  return w > 0 ? wz / w : 0.0;
}

// 7a. Contact model: the contact springs from each column's node to its side's body (the back's only
// when the back is loaded), with the tissue's thickness by the body part over it.
void attachContactSprings(Problem& p, bool backLoaded) {
  SpringSystem& sys = p.sys;
  const SeatedBody& body = *p.body;
  const float h = p.vm.h;
  for (int k = 0; k < 2; ++k) sys.bodies[k].mass = 0;
  for (const Column& c : p.columns) {
    if (!c.hasSkin()) continue;
    if (body.parts && c.bodyTriangle >= 0)
      sys.contactThickness[c.node] = tissueThicknessOf((*body.parts)[body.mesh->indices[3 * size_t(c.bodyTriangle)]]);
    if (c.side == 1 && !backLoaded) continue;
    const bool spring = c.rigidNode || !p.rigidBody;
    if (!spring) continue;
    sys.contactArea[c.node] = double(h) * h;
    sys.contactDepth[c.node] = -c.gap();
    sys.contactNormal[c.node] = glm::dvec3(c.normal());
    sys.contactBody[c.node] = int8_t(c.side);
    sys.bodies[c.side].mass += sys.mass[c.node];
  }
  for (int k = 0; k < 2; ++k) sys.bodies[k].mass = std::max(sys.bodies[k].mass, 1e-6);
}

// 7b. Contact model: the body's pitch about a lateral axis through the centre of mass of what the seat
// carries (moment balance: the seat's centre of pressure comes to lie under it), a free degree of
// freedom only when that point lies inside the seat's contact (3 cm in from its ends). Returns the
// pivot's z.
double setUpPitch(Problem& p, double seatDelta) {
  SpringSystem& sys = p.sys;
  double w = 0;
  const double pivot = carriedMassCentreZ(*p.body, &w);
  float zMin = 1e30f, zMax = -1e30f;
  for (const Column& c : p.columns)
    if (c.side == 0 && c.hasSkin() && c.gap() <= seatDelta) {
      zMin = std::min(zMin, c.uv.y);
      zMax = std::max(zMax, c.uv.y);
    }
  if (p.rigidBody || !(w > 0) || !(pivot > zMin + 0.03 && pivot < zMax - 0.03)) return pivot;
  sys.bodies[2].free = true;
  sys.bodies[2].load = 0;
  sys.bodies[2].mass = 0;
  for (const Column& c : p.columns) {
    if (c.side != 0 || sys.contactArea[c.node] <= 0) continue;
    sys.contactBody2[c.node] = 2;
    sys.contactLever[c.node] = double(c.uv.y) - pivot;
    sys.bodies[2].mass += sys.mass[c.node] * sys.contactLever[c.node] * sys.contactLever[c.node];
  }
  sys.bodies[2].mass = std::max(sys.bodies[2].mass, 1e-9);
  return pivot;
}

// 7c. Contact model, soft body: the offsets are unknowns loaded by the targets, so one solve gives the
// deformation and the body's equilibrium together (the energy is convex in both). Only the neighbourhood
// of the contact moves; when the contact grows past it, the solve runs again over everything.
Status solveSoftBody(Problem& p, const double target[2], const double gapMin[2], double delta[2], double force[2]) {
  SpringSystem& sys = p.sys;
  for (int k = 0; k < 2; ++k) {
    sys.bodies[k].free = target[k] > 0;
    p.x.delta[k] = target[k] > 0 ? delta[k] : gapMin[k] - 0.01;
  }
  p.x.delta[2] = 0;
  const bool loaded[2] = {target[0] > 0, target[1] > 0};
  const std::vector<int> restricted = restrictToContact(p, delta, loaded, 0.005f, 3);
  winklerStart(p, delta);
  Status s = solveSystem(p);
  if (!s.ok()) return s;
  bool outside = false;
  for (int a : restricted) outside = outside || (sys.contactArea[a] > 0 && contactEngagement(sys, p.x, a) > 0);
  if (outside) {
    for (int a : restricted) sys.state[a] = kFree;
    s = solveSystem(p);
    if (!s.ok()) return s;
  }
  delta[0] = p.x.delta[0];
  delta[1] = p.x.delta[1];
  columnForces(p, force);
  return Status::success();
}

// 7. Contact model (LoadModel::Contact, see the file's head): the targets (the seat's share of the
// weight, the back's k_e |cos theta_b| of it when the back is within reach), the contact springs, the
// first guess, the pitch, the solve; then each loaded column's force at its node.
Status applyContactLoads(Problem& p, PressureSummary* sum) {
  const SeatedBody& body = *p.body;
  const double G = double(body.mass_kg) * kGravity;
  const std::optional<float>& backAngle = p.scene->parameters.seatToBackAngle_deg;
  const float cosBack = backAngle ? std::fabs(std::cos(*backAngle * 3.14159265f / 180.0f)) : 0.0f;
  const float share = p.options.seatLoadShare > 0 ? p.options.seatLoadShare : body.feetOnFloor ? kSeatShareFeetOnFloor : kSeatShareFeetFree;
  double gapMin[2] = {std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity()};
  for (const Column& c : p.columns)
    if (c.hasSkin()) gapMin[c.side] = std::min(gapMin[c.side], double(c.gap()));
  if (!std::isfinite(gapMin[0])) return Status::error(StatusCode::InvalidInput, "the body is not over the seat pan");
  if (gapMin[0] > kNotSeated_m)
    return Status::error(StatusCode::InvalidInput, "the body does not rest on the seat: its lowest point is " +
                                                       std::to_string(int(std::lround(gapMin[0] * 100))) + " cm above it");
  double target[2] = {share * G, 0};
  const bool backLoaded = gapMin[1] <= kBackReach_m && p.options.backrestFactor * cosBack > 0;
  if (backLoaded) target[1] = p.options.backrestFactor * cosBack * target[0];
  for (int k = 0; k < 2; ++k) p.sys.bodies[k].load = target[k];
  attachContactSprings(p, backLoaded);
  double delta[2] = {0, 0}, force[2] = {0, 0};
  winklerGuess(p, target, delta);
  const double pivot = setUpPitch(p, delta[0]);
  Status s = !p.rigidBody ? solveSoftBody(p, target, gapMin, delta, force) : searchRigidBody(p, target, delta, delta, force);
  if (!s.ok()) return s;
  sum->seatTarget_N = float(target[0]);
  sum->backTarget_N = float(target[1]);
  sum->seatIndentation_m = float(delta[0] - gapMin[0]);
  sum->bodyPitch_deg = float(p.x.delta[2] * 180.0 / 3.14159265358979);
  sum->pitchPivotZ_m = float(pivot);
  sum->backIndentation_m = target[1] > 0 ? float(delta[1] - gapMin[1]) : 0.0f;
  for (const Column& c : p.columns) {
    if (c.force <= 0) continue;
    p.nodeForce[c.node] = c.force;
    p.contactPoint[c.node] = c.skinPoint();
    p.contactTriangle[c.node] = c.bodyTriangle;
  }
  return Status::success();
}

// 7'. The paper's model (LoadModel::Paper): surface nodes within the receptor distance of the skin
// share G on the seat pan, k_e F |cos theta_b| each on the back.
Status applyPaperLoads(Problem& p, PressureSummary* sum) {
  const VoxelModel& V = p.vm;
  SpringSystem& sys = p.sys;
  const double G = double(p.body->mass_kg) * kGravity;
  const std::optional<float>& backAngle = p.scene->parameters.seatToBackAngle_deg;
  const float cosBack = backAngle ? std::fabs(std::cos(*backAngle * 3.14159265f / 180.0f)) : 0.0f;
  const TriangleBvh bodyBvh(*p.body->mesh);
  std::vector<int> seatRec, backRec;
  for (size_t a = 0; a < V.nodeCount(); ++a) {
    if (!V.surface[a]) continue;
    const uint8_t comp = V.compartment[a];
    if (comp != uint8_t(Compartment::Seat) && comp != uint8_t(Compartment::Back)) continue;
    const ClosestPointHit hit = bodyBvh.closestPoint(glm::vec3(sys.rest[a]), p.options.receptorDistance_m + 0.5f * V.h);
    if (!hit.found) continue;
    p.contactPoint[a] = hit.point;
    p.contactTriangle[a] = int(hit.triangle);
    (comp == uint8_t(Compartment::Seat) ? seatRec : backRec).push_back(int(a));
  }
  if (seatRec.empty()) return Status::error(StatusCode::InvalidInput, "no seat voxel lies within the receptor distance of the body");
  const double F = G / double(seatRec.size());
  const double Fb = p.options.backrestFactor * F * cosBack;
  for (int a : seatRec) {
    sys.external[a] = glm::dvec3(0, -F, 0);
    p.nodeForce[a] = F;
  }
  for (int a : backRec) {
    sys.external[a] = glm::dvec3(0, 0, -Fb);
    p.nodeForce[a] = Fb;
  }
  Status s = solveSystem(p);
  if (!s.ok()) return s;
  sum->seatTarget_N = float(G);
  sum->backTarget_N = float(Fb * backRec.size());
  return Status::success();
}

// ---- Readout.

// 8. Per node: rest position, displacement, pressure (contact force over the voxel face, kPa).
void readNodes(const Problem& p, SeatDeformation* out) {
  const VoxelModel& V = p.vm;
  const size_t n = V.nodeCount();
  const float area = V.h * V.h;
  out->nodePositions.resize(n);
  out->nodeDisplacements.resize(n);
  out->nodePressure_kPa.assign(n, 0.0f);
  out->nodeSurface = V.surface;
  out->nodeCompartment = V.compartment;
  for (size_t a = 0; a < n; ++a) {
    out->nodePositions[a] = glm::vec3(p.sys.rest[a]);
    out->nodeDisplacements[a] = glm::vec3(p.x.u[a]);
    out->nodePressure_kPa[a] = float(p.nodeForce[a] / area / 1000.0);
  }
}

// 9. The summary: force, peak and mean pressure and contact area on the seat pan and the back (mean and
// area over the nodes above the contact threshold).
void summarisePressure(const Problem& p, SeatDeformation* out) {
  const VoxelModel& V = p.vm;
  PressureSummary& sum = out->summary;
  const float thr = p.options.contactThreshold_kPa, area = V.h * V.h;
  double seatSum = 0, backSum = 0, seatF = 0, backF = 0;
  size_t seatN = 0, backN = 0;
  for (size_t a = 0; a < V.nodeCount(); ++a) {
    const float pk = out->nodePressure_kPa[a];
    if (pk <= 0) continue;
    const bool back = V.compartment[a] == uint8_t(Compartment::Back);
    (back ? backF : seatF) += p.nodeForce[a];
    if (pk <= thr) continue;
    if (back) {
      sum.backPeak_kPa = std::max(sum.backPeak_kPa, pk);
      backSum += pk;
      ++backN;
    } else {
      sum.seatPeak_kPa = std::max(sum.seatPeak_kPa, pk);
      seatSum += pk;
      ++seatN;
    }
  }
  sum.seatForce_N = float(seatF);
  sum.backForce_N = float(backF);
  sum.seatMean_kPa = seatN ? float(seatSum / seatN) : 0.0f;
  sum.backMean_kPa = backN ? float(backSum / backN) : 0.0f;
  sum.seatContact_m2 = float(seatN) * area;
  sum.backContact_m2 = float(backN) * area;
}

// 10. The contact force by the body part at each loaded node: buttocks, thighs, back (back, waist, chest).
void bodyPartShares(const Problem& p, PressureSummary* sum) {
  if (!p.body->parts) return;
  const auto& parts = *p.body->parts;
  const auto& indices = p.body->mesh->indices;
  double butt = 0, thigh = 0, back = 0, total = 0;
  for (size_t a = 0; a < p.vm.nodeCount(); ++a) {
    if (p.nodeForce[a] <= 0 || p.contactTriangle[a] < 0) continue;
    total += p.nodeForce[a];
    const BodyPart part = parts[indices[3 * size_t(p.contactTriangle[a])]];
    if (part == BodyPart::Buttocks) butt += p.nodeForce[a];
    else if (part == BodyPart::Thighs) thigh += p.nodeForce[a];
    else if (part == BodyPart::Back || part == BodyPart::Waist || part == BodyPart::Chest) back += p.nodeForce[a];
  }
  if (total > 0) {
    sum->buttocksShare = float(butt / total);
    sum->thighsShare = float(thigh / total);
    sum->backShare = float(back / total);
  }
}

// 11a. The ischial tuberosities (estimate): 6 cm either side of the pelvis midline (bi-ischial breadth
// ~12 cm) below the hip joints (their mean x and z; without joints the buttocks' centroid x and the z of
// their lowest point), on the lowest buttock skin within 2 cm. False when the body has no buttocks.
bool findIschialTuberosities(const SeatedBody& body, std::array<glm::vec3, 2>* out) {
  const TriangleMesh& mesh = *body.mesh;
  auto buttock = [&](size_t v) { return !body.parts || (*body.parts)[v] == BodyPart::Buttocks; };
  glm::vec2 mid(0), lowest(0);
  float lowY = 1e30f;
  size_t nb = 0;
  for (size_t v = 0; v < mesh.positions.size(); ++v) {
    if (!buttock(v)) continue;
    const glm::vec3& q = mesh.positions[v];
    mid += glm::vec2(q.x, q.z);
    ++nb;
    if (q.y < lowY) {
      lowY = q.y;
      lowest = {q.x, q.z};
    }
  }
  if (nb == 0) return false;
  mid /= float(nb);
  glm::vec2 centre(mid.x, lowest.y);
  if (body.joints) {
    const glm::vec3 l = (*body.joints)[jointIndex(Joint::LHip)], r = (*body.joints)[jointIndex(Joint::RHip)];
    if (finite(l) && finite(r)) centre = {0.5f * (l.x + r.x), 0.5f * (l.z + r.z)};
  }
  for (int side = 0; side < 2; ++side) {  // 0: the sitter's left (+X)
    const glm::vec2 c(centre.x + (side == 0 ? kIschialHalfSpacing_m : -kIschialHalfSpacing_m), centre.y);
    float by = lowY;
    bool found = false;
    for (size_t v = 0; v < mesh.positions.size(); ++v) {
      if (!buttock(v)) continue;
      const glm::vec3& q = mesh.positions[v];
      if (glm::length(glm::vec2(q.x, q.z) - c) > 0.02f || (found && q.y >= by)) continue;
      by = q.y;
      found = true;
    }
    (*out)[side] = glm::vec3(c.x, by, c.y);
  }
  return true;
}

// 11. The share of the seat pan's load within 5 cm (horizontally) of the ischial tuberosities.
void ischialShare(const Problem& p, PressureSummary* sum) {
  if (!findIschialTuberosities(*p.body, &sum->ischialTuberosities)) return;
  double near = 0, all = 0;
  for (size_t a = 0; a < p.vm.nodeCount(); ++a) {
    if (p.nodeForce[a] <= 0 || p.vm.compartment[a] == uint8_t(Compartment::Back)) continue;
    const glm::vec2 q(float(p.sys.rest[a].x), float(p.sys.rest[a].z));
    all += p.nodeForce[a];
    for (const auto& it : sum->ischialTuberosities)
      if (glm::length(q - glm::vec2(it.x, it.z)) <= kIschialRadius_m) {
        near += p.nodeForce[a];
        break;
      }
  }
  if (all > 0) sum->ischialShare = float(near / all);
}

// 12. The rating inputs (Sec 5.4): per surface voxel in contact its displacement and the gradient of the
// displacement over its neighbouring surface voxels (the contact columns beside it, central or
// one-sided differences along the two in-plane axes; dimensionless). The paper's receptors off the
// columns count with no gradient.
void ratingInputs(const Problem& p, SeatDeformation* out) {
  const VoxelModel& V = p.vm;
  const float h = V.h, thr = p.options.contactThreshold_kPa;
  for (const Column& c : p.columns) {
    if (out->nodePressure_kPa[c.node] <= thr) continue;
    const glm::ivec3 cell = V.cell[c.node];
    const int nu = V.nx, nv = c.side == 0 ? V.nz : V.ny;
    auto neighbour = [&](int du, int dv) -> int {
      const int i = cell.x + du, j = (c.side == 0 ? cell.z : cell.y) + dv;
      if (i < 0 || j < 0 || i >= nu || j >= nv) return -1;
      const int ci = p.columnOfCell[c.side][size_t(j) * nu + i];
      return ci < 0 ? -1 : p.columns[ci].node;
    };
    const glm::vec3 u0 = out->nodeDisplacements[c.node];
    float g2 = 0;
    for (int axis = 0; axis < 2; ++axis) {
      const int plus = axis == 0 ? neighbour(1, 0) : neighbour(0, 1);
      const int minus = axis == 0 ? neighbour(-1, 0) : neighbour(0, -1);
      glm::vec3 d(0);
      if (plus >= 0 && minus >= 0) d = (out->nodeDisplacements[plus] - out->nodeDisplacements[minus]) / (2 * h);
      else if (plus >= 0) d = (out->nodeDisplacements[plus] - u0) / h;
      else if (minus >= 0) d = (u0 - out->nodeDisplacements[minus]) / h;
      g2 += glm::dot(d, d);
    }
    out->contactDisplacement_m.push_back(glm::length(u0));
    out->contactGradient.push_back(std::sqrt(g2));
  }
  if (p.options.load == LoadModel::Paper)
    for (size_t a = 0; a < V.nodeCount(); ++a) {
      if (out->nodePressure_kPa[a] <= thr || p.nodeColumn[a] >= 0) continue;
      out->contactDisplacement_m.push_back(glm::length(out->nodeDisplacements[a]));
      out->contactGradient.push_back(0.0f);
    }
  out->contactVoxels = out->contactDisplacement_m.size();
}

// 13. The chair moved by the voxels (the paper: a triangle by the mean of the voxels it meets, a vertex
// by the mean of its triangles) and its pressure per vertex likewise.
void deformChairMesh(const Problem& p, SeatDeformation* out) {
  const VoxelModel& V = p.vm;
  const TriangleMesh& mesh = p.scene->mesh;
  out->deformedChair = mesh;
  const size_t nv = mesh.positions.size();
  std::vector<glm::vec3> vSum(nv, glm::vec3(0));
  std::vector<float> pSum(nv, 0.0f);
  std::vector<int> vCount(nv, 0);
  for (size_t t = 0; t < mesh.triangleCount(); ++t) {
    glm::vec3 d(0);
    float pr = 0;
    int cnt = 0;
    forEachCellOfTriangle(V, mesh.vertex(t, 0), mesh.vertex(t, 1), mesh.vertex(t, 2), [&](int i, int j, int k) {
      const int a = V.node(i, j, k);
      if (a < 0) return;
      d += out->nodeDisplacements[a];
      pr += out->nodePressure_kPa[a];
      ++cnt;
    });
    if (cnt > 0) {
      d /= float(cnt);
      pr /= float(cnt);
    }
    for (int k = 0; k < 3; ++k) {
      const uint32_t vi = mesh.indices[3 * t + k];
      vSum[vi] += d;
      pSum[vi] += pr;
      ++vCount[vi];
    }
  }
  out->chairVertexPressure_kPa.assign(nv, 0.0f);
  for (size_t v = 0; v < nv; ++v) {
    if (vCount[v] == 0) continue;
    out->deformedChair.positions[v] += vSum[v] / float(vCount[v]);
    out->chairVertexPressure_kPa[v] = pSum[v] / float(vCount[v]);
  }
}

// 14. Per body vertex: the pressure of the nearest loaded node's body point within one voxel (a hash
// grid of the loaded nodes' body points, cell h).
void bodyVertexPressure(const Problem& p, SeatDeformation* out) {
  const VoxelModel& V = p.vm;
  const float h = V.h;
  const TriangleMesh& bodyMesh = *p.body->mesh;
  out->bodyVertexPressure_kPa.assign(bodyMesh.positions.size(), 0.0f);
  std::unordered_map<int64_t, std::vector<int>> hash;
  auto key = [&](const glm::vec3& q) {
    const glm::ivec3 c = glm::ivec3(glm::floor((q - V.origin) / h)) + glm::ivec3(1 << 14);
    return (int64_t(c.x) << 40) ^ (int64_t(c.y) << 20) ^ int64_t(c.z);
  };
  for (size_t a = 0; a < V.nodeCount(); ++a)
    if (p.nodeForce[a] > 0 && p.contactTriangle[a] >= 0) hash[key(p.contactPoint[a])].push_back(int(a));
  const glm::vec3 lo = V.origin - h, hi = V.origin + glm::vec3(V.nx + 1, V.ny + 1, V.nz + 1) * h;
  for (size_t v = 0; v < bodyMesh.positions.size(); ++v) {
    const glm::vec3 q = bodyMesh.positions[v];
    if (!(q.x >= lo.x && q.y >= lo.y && q.z >= lo.z && q.x <= hi.x && q.y <= hi.y && q.z <= hi.z)) continue;
    float best = h;
    int bestNode = -1;
    for (int dz = -1; dz <= 1; ++dz)
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx) {
          auto it = hash.find(key(q + glm::vec3(dx, dy, dz) * h));
          if (it == hash.end()) continue;
          for (int a : it->second) {
            const float dd = glm::length(p.contactPoint[a] - q);
            if (dd <= best) {
              best = dd;
              bestNode = a;
            }
          }
        }
    if (bestNode >= 0) out->bodyVertexPressure_kPa[v] = out->nodePressure_kPa[bestNode];
  }
}

}  // namespace

// The driver: inputs -> materials -> voxels -> nodes and springs -> contact columns -> loads and the
// steady state -> per node, summary, rating inputs, deformed chair and body pressure.
Status deformSeat(const FitScene& scene, const std::vector<int>& triangleMaterial, const SeatedBody& body,
                  const DeformationOptions& options, SeatDeformation* out) {
  const double t0 = nowMs();
  *out = SeatDeformation();
  Status s = checkInputs(scene, body, options);
  if (!s.ok()) return s;
  Problem p;
  p.scene = &scene;
  p.body = &body;
  p.options = options;
  p.rigidBody = options.rigidBody;
  if (!(s = resolveMaterials(scene, triangleMaterial, options.material, &p.triangleMaterial)).ok()) return s;
  out->triangleMaterial = p.triangleMaterial;
  if (!(s = voxeliseNearBody(p)).ok()) return s;
  const size_t n = p.vm.nodeCount();
  out->voxel_m = p.vm.h;
  out->nodes = n;
  out->fixedNodes = prepareNodes(p);
  connectSprings(p);
  out->springs = p.sys.springs.size();
  p.nodeColumn.assign(n, -1);
  findColumns(p, 0);
  findColumns(p, 1);
  rasteriseBody(*body.mesh, body.parts, 0, p.vm, &p.columns, p.columnOfCell[0], p.vm.nx, p.vm.nz);
  rasteriseBody(*body.mesh, body.parts, 1, p.vm, &p.columns, p.columnOfCell[1], p.vm.nx, p.vm.ny);
  prepareTissue(p.sys);
  p.x.u.assign(n, glm::dvec3(0));
  p.x.delta.assign(3, 0.0);
  p.sys.bodies.resize(3);  // seat offset, back offset, the body's pitch on the seat
  p.nodeForce.assign(n, 0.0);
  p.contactPoint.assign(n, glm::vec3(0));
  p.contactTriangle.assign(n, -1);
  s = options.load == LoadModel::Contact ? applyContactLoads(p, &out->summary) : applyPaperLoads(p, &out->summary);
  if (!s.ok()) return s;
  out->iterations = p.iterations;
  out->converged = p.converged;
  readNodes(p, out);
  summarisePressure(p, out);
  bodyPartShares(p, &out->summary);
  ischialShare(p, &out->summary);
  ratingInputs(p, out);
  deformChairMesh(p, out);
  bodyVertexPressure(p, out);
  out->ms = nowMs() - t0;
  return Status::success();
}

}  // namespace chairfit
