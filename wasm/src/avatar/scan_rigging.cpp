// Rigging a raw body scan (scan_rigging.h).
//
// Method. Mao et al. 2021, "Ergonomic Evaluation of Chairs ...", Sec 4.1: the body is cut into cross-section
// slices along its curve skeleton and segmentation lines are put where slice properties change (centre,
// radius, curvature). We do the same on a solid voxel model of the scan, with two kinds of slices:
//   * horizontal slices (the body stands, so the legs, trunk, neck and head have a vertical skeleton): 2D
//     connected components of each voxel layer, tracked layer to layer. Legs apart are two components;
//     legs pressed together one component of two lobes, split at the thinnest column between them; the
//     crotch is where the lobes end (their ratio rises into the pelvis); the neck is the smallest
//     trunk-top slice.
//   * limb-axis slices for the arms, pose-free: level sets of the geodesic (chamfer) distance from the
//     fingertip inside the voxel body are cross-sections perpendicular to the arm, whatever the arm's angle
//     or elbow bend; their centroids are the arm's curve skeleton (the centre line a thinning algorithm
//     would give, Mao et al. ref [43], without its spurs) and their voxel counts the cross-section areas.
//     The armpit is where the level set stops being a ring around the arm and spills into the trunk
//     (Xiao, Siebert & Werghi 2003, "A discrete Reeb graph approach for the segmentation of human body
//     scans", 3DIM). Arms lying on the trunk are first freed by a morphological opening of the body (the
//     trunk's own solid, Serra 1982, "Image Analysis and Mathematical Morphology"; by Euclidean distance
//     transforms, Felzenszwalb & Huttenlocher 2012); arms folded across it are traced from below the
//     armpit instead of from a fingertip.
// The stages (rigScan): 0 the body's surface: open layers beside a closed body (a MakeHuman export's
// tights, skirt and hair helpers; clothes, hair cards) left out; 1 the up axis and facing on a coarse
// voxel model, refusals (not a person, two people, lying), pieces apart from the body left out; 2 units
// and scale; 3 the fine voxel body (three-axis winding vote) and its slices; 4 legs, crotch, trunk; 5 the
// neck, and headwear (the stature then runs to the skull's top: stages 2-5 again); 6 leg joints, pelvis,
// chest, neck and head; 7 the arms; 8 skin weights and labels.
// Joints then come from slice properties, segmentation lines and the centre lines, combined with
// anthropometric priors (fractions of stature H) by least squares or weighted means. Priors and weights
// are fitted on a training set of 24 bodies of the project's body model (buildCalibratedBody: 12 women
// 1.51-1.77 m and 12 men 1.63-1.95 m, BMI 19.5-32.7; none of them the test bodies of
// tests/native/avatar/scan_rigging_test.cpp) against the MakeHuman MPFB2 (CC0) game_engine rig joints they carry
// (tools/build_body_pack.py), so that a scan gets the same anatomical joint centres as the body model;
// the sd / leave-one-out RMS on those bodies is quoted with each rule below, and the procedural mannequin
// (tests/native/support/mannequin.h) checks them on other shapes and poses. The rules for scans as they
// come (legs together, arms on the trunk, larger heads, hats) are fitted on 9 more bodies of the model
// (women 1.56-1.74 m, men 1.68-1.92 m, BMI 19-31, none of them test bodies) posed so (placeHangingShoulders).
// Drillis & Contini 1966 ("Body segment parameters", NYU report 1166-03; in Winter, "Biomechanics and
// Motor Control of Human Movement", 4th ed., Fig 4.1) for comparison:
//   crotch: where the lobes' ratio last rises through 0.6 (trackLegs);
//   hips: above the crotch by 0.316 x the hips' width less 0.139 x the waist's (a wide pelvis over a narrow
//         waist has a deep crotch; arms lying on the trunk left out of both); 0.0655 H either side of the
//         trunk's centre; in depth 0.564 of the way from the back of the hips to the front of the knee;
//         pelvis 0.0088 H above, 0.0049 H in front;
//   knees: 0.340 x the crotch height + 0.111 H, on the leg slice's centroid (+0.0024 H lateral);
//   ankles: from the narrowest slice of the lower shank, on the shank's centre line carried down (a shank
//         slanting with the feet together); toe (ball of the foot): on the sole, 0.72 of the foot from
//         the heel;
//   neck (C7): 0.0177 H above the front-view silhouette top 0.09 H either side of the midline (the top of
//         the shoulders), in depth in the neck's narrowest slice; head (skull base): the mean of 0.936
//         head breadths below the vertex and 0.059 H above the neck; chest (the body model's chest joint:
//         game_engine spine_03's head, ~T12): 1.548 x the pelvis height - 0.167 H, 0.36-0.45 of the way
//         from the pelvis to the neck;
//   arms (centre line from the fingertip): wrist at the mean of 0.1055 H and the narrowest slice; elbow
//         0.139 H further, averaged, when bent, with where the forearm and upper-arm axes meet, then off
//         the centre line toward the outside of the bend; shoulder on the upper-arm axis by least squares on
//         the upper-arm length prior, the arm's length to the armpit junction and the silhouette top; in
//         the A pose refined on the trunk (height, depth, spacing), hanging from the body's outline.
// Arms: the fingertip is the body voxel farthest from the shoulder region on each side (off the legs).
// A trace whose shoulder lands more than 0.09 H from the shoulder region, or that sees less than 0.07 H
// of the upper arm, is retried: as a folded arm, with hands resting on the thighs given back to the arm,
// in the body eroded by 1 and 2 voxels (breaks thin arm-trunk contacts), with the trunk's skin under the
// arms taken away, then with each slice cut at its front-view concavity between arm and trunk (warned);
// the trace that saw most of the upper arm is kept.
// Up axis: the signed axis (of X, Y, Z) along which the shape shows two similar legs (or two lobes) in the
// bottom 10-30% and one head in the top 3-10%, and is slender (thickness < 0.45 of the height); X up means
// the person is lying down (no file convention has X up). Four legs and two heads: two people.
// Facing: the feet point forward: the foot slices (bottom 3.5%) reach further forward than back from the
// shank slices (8-16%); with feet too small to tell, the file's +Z (Y up) or -Y (Z up) is kept. The lateral
// axis is the major horizontal principal axis of the body (snapped to a file axis within 10 degrees).
// Units: the first of m, dm, cm, mm, inch that puts the stature in 1.2-2.2 m (their ranges do not overlap);
// a height of 0.9-1.1 in the file is taken as normalised to 1 and needs stature_m.
// Skin weights: along each chain (pelvis - hip - knee - ankle - toe, chest - shoulder - elbow - wrist,
// pelvis - chest - neck - head) the child bone's share across each joint is a smoothstep whose centre and
// width vary around the bone, fitted on the same 24 bodies' MakeHuman skin weights (blendAcross below),
// so a scan bends in the seated pose (hips, knees, shoulders, elbows) as the body model does; the trunk
// near the shoulder has its own fit. The voxel parts (arm rings before the armpit, leg components below
// the crotch, the trunk) choose the chain; a short surface diffusion (0.006 H) hides the seams between
// chains; the 4 largest are kept and normalised.
// Labels: the dominant weight, with the body model's own rules (tools/build_body_pack.py) for the
// buttocks (behind the hip joints above the gluteal fold, and the trunk behind the spine below the top of
// the buttocks), chest / back (in front of / behind the spine) and waist. On the training bodies 95% of
// the vertices get the body model's label (the rest along the part borders); the seated measurements of
// a body model's bare mesh rigged as a scan are within 1 cm of the body model's own on the test bodies.
// Not handled: arms folded across the trunk are rigged only when the two arms' traces agree with the
// body's symmetry, and then with wrists and elbows up to ~5 cm off (the arm under the other is spoiled by
// the hand resting on it; refused otherwise); sitting or crouching scans (refused); a person lying along Z
// in a Y-up file (it looks like a standing person in a Z-up file), cartoon proportions (CesiumMan: a head
// 0.2 H wide), headwear that follows the skull (a beanie: the stature includes it). Bodies heavier than the
// training sets (BMI above ~33) lose accuracy; with the arms against wide hips (a 1.74 m, 88 kg woman)
// shoulders and elbows are off by up to ~4 cm.
#include "chairfit/avatar/scan_rigging.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <functional>
#include <limits>
#include <queue>
#include <utility>
#include <vector>

namespace chairfit {
namespace {

Status invalid(std::string m) { return Status::error(StatusCode::InvalidInput, std::move(m)); }

// Joint depth within a horizontal slice, 0 = back surface, 1 = front surface (MakeHuman joint cubes; the
// spine lies behind the trunk's centre): the neck (C7) in the neck's narrowest slice (below the chin:
// 0.194, sd 0.039 on the training bodies of placeHangingShoulders, standing as the model does, with the
// legs together and with a 1.35 x larger head; at the joint's own height, where a chin or a short neck
// reaches in, the old rule was off by up to 3 cm), the skull base in the head's slice on the midline.
constexpr float kNeckZ = 0.194f, kHeadZ = 0.36f;

// Where the legs' lobes end (trackLegs): the thinnest column between the two lobes against the thinner
// lobe rises through this at the crotch (lobesBetween). On the 9 training bodies of
// placeHangingShoulders thighs pressed together give 0.2-0.57 below the crotch and the pelvis 0.64-1.0
// above it; legs apart bridge thinly (0.1-0.4) where they meet. The height of the last rise through 0.6
// matches the trained crotch of legs apart to 0.002 H.
constexpr float kLegLobeRatio = 0.6f;
// A coarse slice (1/90 of the extent) of two lobes counts as two legs when the thinnest part between them
// is under 0.75 of the thinner lobe (legs pressed together along their length; twoLobes).
constexpr float kCoarseLobeRatio = 0.75f;
// The skull's top under headwear: this x the head's breadth above the top of the shoulders (1.63-1.81 on
// the 9 training bodies, mean 1.72; ANSUR II 2012 stature less cervicale height over head breadth, 1.48
// for men and 1.56 for women, measures from the higher C7).
constexpr float kHeadRuler = 1.72f;

// ------------------------------------------------------------------------------------------ voxels

struct Grid {
  glm::vec3 origin{0};
  float h = 1;
  int nx = 0, ny = 0, nz = 0;
  std::vector<uint8_t> v;
  size_t idx(int x, int y, int z) const { return (size_t(z) * size_t(ny) + size_t(y)) * size_t(nx) + size_t(x); }
  bool in(int x, int y, int z) const { return x >= 0 && y >= 0 && z >= 0 && x < nx && y < ny && z < nz; }
  bool at(int x, int y, int z) const { return in(x, y, z) && v[idx(x, y, z)]; }
  glm::vec3 centre(int x, int y, int z) const { return origin + h * (glm::vec3(float(x), float(y), float(z)) + 0.5f); }
  glm::ivec3 cell(const glm::vec3& p) const {
    const glm::vec3 q = (p - origin) / h;
    return glm::ivec3(int(std::floor(q.x)), int(std::floor(q.y)), int(std::floor(q.z)));
  }
};

// Solid voxels by the nonzero winding rule along rays through voxel centres parallel to `axis` (0 = x,
// 1 = y, 2 = z). A ray whose winding does not return to 0 (it crossed a hole's edge or an open sheet) is
// marked unknown in `known`.
void castRays(const std::vector<glm::vec3>& P, const std::vector<uint32_t>& I, const Grid& g, int axis,
              std::vector<uint8_t>* inside, std::vector<uint8_t>* known) {
  // Ray-plane coordinates (u, v, axis) right-handed, so the projected area's sign is the normal's along axis.
  const int ua = (axis + 1) % 3, va = (axis + 2) % 3;
  const int dims[3] = {g.nx, g.ny, g.nz};
  const int nu = dims[ua], nv = dims[va], nw = dims[axis];
  struct Hit { uint32_t ray; float w; int8_t d; };
  std::vector<Hit> hits;
  hits.reserve(I.size());
  const float ju = 0.0123f, jv = 0.0371f;  // jitter off exact vertex/edge hits
  for (size_t t = 0; t + 2 < I.size(); t += 3) {
    const glm::vec3 a = P[I[t]], b = P[I[t + 1]], c = P[I[t + 2]];
    const float au = (a[ua] - g.origin[ua]) / g.h - 0.5f - ju, av = (a[va] - g.origin[va]) / g.h - 0.5f - jv;
    const float bu = (b[ua] - g.origin[ua]) / g.h - 0.5f - ju, bv = (b[va] - g.origin[va]) / g.h - 0.5f - jv;
    const float cu = (c[ua] - g.origin[ua]) / g.h - 0.5f - ju, cv = (c[va] - g.origin[va]) / g.h - 0.5f - jv;
    const float area = (bu - au) * (cv - av) - (bv - av) * (cu - au);
    if (area == 0 || !std::isfinite(area)) continue;
    const int i0 = std::max(0, int(std::ceil(std::min({au, bu, cu}))));
    const int i1 = std::min(nu - 1, int(std::floor(std::max({au, bu, cu}))));
    const int j0 = std::max(0, int(std::ceil(std::min({av, bv, cv}))));
    const int j1 = std::min(nv - 1, int(std::floor(std::max({av, bv, cv}))));
    const int8_t d = area < 0 ? 1 : -1;  // ray runs +w: entering through a face whose normal faces -w
    for (int j = j0; j <= j1; ++j)
      for (int i = i0; i <= i1; ++i) {
        const float pu = float(i), pv = float(j);
        float w0 = (bu - pu) * (cv - pv) - (bv - pv) * (cu - pu);
        float w1 = (cu - pu) * (av - pv) - (cv - pv) * (au - pu);
        float w2 = (au - pu) * (bv - pv) - (av - pv) * (bu - pu);
        if (area < 0) { w0 = -w0; w1 = -w1; w2 = -w2; }
        if (w0 < 0 || w1 < 0 || w2 < 0) continue;
        const float s = std::fabs(area);
        const float w = (w0 * a[axis] + w1 * b[axis] + w2 * c[axis]) / s;
        hits.push_back({uint32_t(j * nu + i), (w - g.origin[axis]) / g.h - 0.5f, d});
      }
  }
  std::sort(hits.begin(), hits.end(), [](const Hit& x, const Hit& y) { return x.ray != y.ray ? x.ray < y.ray : x.w < y.w; });
  inside->assign(g.v.size(), 0);
  known->assign(size_t(nu) * size_t(nv), 1);
  size_t k = 0;
  while (k < hits.size()) {
    size_t e = k;
    int wind = 0;
    while (e < hits.size() && hits[e].ray == hits[k].ray) wind += hits[e++].d;
    const uint32_t ray = hits[k].ray;
    if (wind != 0) { (*known)[ray] = 0; k = e; continue; }
    const int i = int(ray % uint32_t(nu)), j = int(ray / uint32_t(nu));
    wind = 0;
    for (size_t m = k; m + 1 < e; ++m) {
      wind += hits[m].d;
      if (wind <= 0) continue;
      const int w0 = std::max(0, int(std::ceil(hits[m].w))), w1 = std::min(nw - 1, int(std::floor(hits[m + 1].w)));
      for (int w = w0; w <= w1; ++w) {
        int c[3];
        c[ua] = i; c[va] = j; c[axis] = w;
        (*inside)[g.idx(c[0], c[1], c[2])] = 1;
      }
    }
    k = e;
  }
}

// The solid of a surface that may hold holes, overlapping parts and stray open sheets (clothing and
// helper layers, hair cards): a voxel is inside when the rays along every axis that closes there (the
// winding returns to 0) say so. For a closed surface the three agree (the winding number is a property
// of the point); a sheet such as an open skirt around the legs encloses the space within it for the
// horizontal rays only, and the vertical ray through that space, which meets no sheet, takes it out;
// a ray crossing a hole or a single sheet does not vote.
Grid voxelise(const std::vector<glm::vec3>& P, const std::vector<uint32_t>& I, const Aabb& box, float h) {
  Grid g;
  g.h = h;
  g.origin = box.min - glm::vec3(2 * h);
  const glm::vec3 n = (box.max - g.origin) / h + 3.0f;
  g.nx = int(n.x); g.ny = int(n.y); g.nz = int(n.z);
  g.v.assign(size_t(g.nx) * size_t(g.ny) * size_t(g.nz), 0);
  std::vector<uint8_t> in[3], known[3];
  for (int axis = 0; axis < 3; ++axis) castRays(P, I, g, axis, &in[axis], &known[axis]);
  for (int z = 0; z < g.nz; ++z)
    for (int y = 0; y < g.ny; ++y)
      for (int x = 0; x < g.nx; ++x) {
        const size_t id = g.idx(x, y, z);
        // Ray index of each axis: (u, v) = (y, z) for x rays, (z, x) for y rays, (x, y) for z rays.
        const bool k[3] = {known[0][size_t(z) * size_t(g.ny) + size_t(y)] != 0,
                           known[1][size_t(x) * size_t(g.nz) + size_t(z)] != 0,
                           known[2][size_t(y) * size_t(g.nx) + size_t(x)] != 0};
        bool any = false, solid = true;
        for (int a = 0; a < 3; ++a)
          if (k[a]) { any = true; solid = solid && in[a][id]; }
        g.v[id] = any && solid;
      }
  return g;
}

// 6-connected components; returns labels (0 = empty, 1..n) and sizes (index = label).
std::vector<int32_t> components3d(const Grid& g, std::vector<size_t>* sizes) {
  std::vector<int32_t> lab(g.v.size(), 0);
  sizes->assign(1, 0);
  std::vector<size_t> stack;
  const int64_t sx = 1, sy = g.nx, sz = int64_t(g.nx) * g.ny;
  for (size_t s = 0; s < g.v.size(); ++s) {
    if (!g.v[s] || lab[s]) continue;
    const int32_t L = int32_t(sizes->size());
    sizes->push_back(0);
    stack.assign(1, s);
    lab[s] = L;
    while (!stack.empty()) {
      const size_t c = stack.back();
      stack.pop_back();
      ++(*sizes)[size_t(L)];
      const int x = int(c % size_t(g.nx)), y = int((c / size_t(g.nx)) % size_t(g.ny)), z = int(c / size_t(sz));
      const int64_t nb[6] = {x > 0 ? -sx : 0, x + 1 < g.nx ? sx : 0, y > 0 ? -sy : 0, y + 1 < g.ny ? sy : 0,
                             z > 0 ? -sz : 0, z + 1 < g.nz ? sz : 0};
      for (int64_t o : nb) {
        if (!o) continue;
        const size_t q = size_t(int64_t(c) + o);
        if (g.v[q] && !lab[q]) { lab[q] = L; stack.push_back(q); }
      }
    }
  }
  return lab;
}

// 2D components of a slice (8-connected) given as a w x h mask; returns per-pixel labels (0 = empty).
struct Comp2 { int area = 0; double su = 0, sv = 0; int umin = 1 << 30, umax = -1, vmin = 1 << 30, vmax = -1; };
std::vector<int32_t> components2d(const std::vector<uint8_t>& mask, int w, int hgt, std::vector<Comp2>* comps) {
  std::vector<int32_t> lab(mask.size(), 0);
  comps->assign(1, Comp2{});
  std::vector<int> stack;
  for (int s = 0; s < w * hgt; ++s) {
    if (!mask[size_t(s)] || lab[size_t(s)]) continue;
    const int32_t L = int32_t(comps->size());
    comps->push_back(Comp2{});
    stack.assign(1, s);
    lab[size_t(s)] = L;
    while (!stack.empty()) {
      const int c = stack.back();
      stack.pop_back();
      const int u = c % w, v = c / w;
      Comp2& k = (*comps)[size_t(L)];
      ++k.area; k.su += u; k.sv += v;
      k.umin = std::min(k.umin, u); k.umax = std::max(k.umax, u);
      k.vmin = std::min(k.vmin, v); k.vmax = std::max(k.vmax, v);
      for (int dv = -1; dv <= 1; ++dv)
        for (int du = -1; du <= 1; ++du) {
          const int uu = u + du, vv = v + dv;
          if ((du || dv) && uu >= 0 && vv >= 0 && uu < w && vv < hgt) {
            const int q = vv * w + uu;
            if (mask[size_t(q)] && !lab[size_t(q)]) { lab[size_t(q)] = L; stack.push_back(q); }
          }
        }
    }
  }
  return lab;
}

// ------------------------------------------------------------------------------ orientation (coarse)

// Slice of `g` restricted to component `L`, perpendicular to `axis` at index `k`, as a mask over the
// other two axes (in increasing axis order).
std::vector<uint8_t> sliceMask(const Grid& g, const std::vector<int32_t>& lab, int32_t L, int axis, int k, int* w,
                               int* hgt) {
  const int dims[3] = {g.nx, g.ny, g.nz};
  const int a0 = axis == 0 ? 1 : 0, a1 = axis == 2 ? 1 : 2;
  *w = dims[a0];
  *hgt = dims[a1];
  std::vector<uint8_t> m(size_t(*w) * size_t(*hgt), 0);
  for (int j = 0; j < *hgt; ++j)
    for (int i = 0; i < *w; ++i) {
      int c[3];
      c[axis] = k; c[a0] = i; c[a1] = j;
      const size_t id = g.idx(c[0], c[1], c[2]);
      m[size_t(j) * size_t(*w) + size_t(i)] = lab[id] == L;
    }
  return m;
}

struct AxisScore {
  double legs = 0, head = 0, twoHeads = 0;
  bool fourLegs = false;
  double score() const { return legs + head; }
};

// Whether component `label` of a 2D slice (labels `lab`, w x h) is two lobes side by side along its major
// axis (legs pressed together): the thinnest part of its middle half, against the thinner lobe's
// maximum (within a quarter of its length from either end), below kLegLobeRatio, the halves of similar
// size (0.4).
bool twoLobes(const std::vector<int32_t>& lab, int w, int label, const Comp2& c) {
  double mu = c.su / c.area, mv = c.sv / c.area, suu = 0, svv = 0, suv = 0;
  for (int v = c.vmin; v <= c.vmax; ++v)
    for (int u = c.umin; u <= c.umax; ++u)
      if (lab[size_t(v) * size_t(w) + size_t(u)] == label) {
        suu += (u - mu) * (u - mu); svv += (v - mv) * (v - mv); suv += (u - mu) * (v - mv);
      }
  const double ang = 0.5 * std::atan2(2 * suv, suu - svv), cu = std::cos(ang), cv = std::sin(ang);
  const int span = c.umax - c.umin + c.vmax - c.vmin + 3;
  std::vector<int> thick(size_t(2 * span + 1), 0);
  int tmin = 1 << 30, tmax = -(1 << 30);
  for (int v = c.vmin; v <= c.vmax; ++v)
    for (int u = c.umin; u <= c.umax; ++u)
      if (lab[size_t(v) * size_t(w) + size_t(u)] == label) {
        const int t = int(std::lround((u - mu) * cu + (v - mv) * cv));
        ++thick[size_t(t + span)];
        tmin = std::min(tmin, t); tmax = std::max(tmax, t);
      }
  const int len = tmax - tmin + 1;
  if (len < 6) return false;
  const int iR = tmin + len / 4, iL = tmax - len / 4;
  int maxL = 0, maxR = 0, minMid = 1 << 30, areaR = 0, areaL = 0;
  for (int t = tmin; t <= tmax; ++t) {
    const int n = thick[size_t(t + span)];
    if (t <= iR) maxR = std::max(maxR, n);
    if (t >= iL) maxL = std::max(maxL, n);
    if (t > iR && t < iL) minMid = std::min(minMid, n);
    (t < (tmin + tmax) / 2 ? areaR : areaL) += n;
  }
  return minMid < kCoarseLobeRatio * float(std::min(maxL, maxR)) && std::min(areaL, areaR) >= 0.4 * std::max(areaL, areaR);
}

// How humanoid component `L` looks with signed `axis` up: two similar legs low (two slice components, or
// one of two lobes), one small head on top.
AxisScore humanoidScore(const Grid& g, const std::vector<int32_t>& lab, int32_t L, int axis, int sign, int kmin,
                        int kmax) {
  AxisScore s;
  const int n = kmax - kmin + 1;
  if (n < 10) return s;
  std::vector<int32_t> lab2;
  int w = 0;
  auto sliceAt = [&](double f, std::vector<Comp2>* comps) {
    int k = int(std::lround(f * (n - 1)));
    k = sign > 0 ? kmin + k : kmax - k;
    int hh;
    const std::vector<uint8_t> m = sliceMask(g, lab, L, axis, k, &w, &hh);
    lab2 = components2d(m, w, hh, comps);
  };
  std::vector<Comp2> comps;
  int legHits = 0, legN = 0, four = 0;
  double legArea = 0;
  for (double f = 0.10; f <= 0.301; f += 0.025) {
    sliceAt(f, &comps);
    std::vector<int> areas;
    for (size_t c = 1; c < comps.size(); ++c) areas.push_back(comps[c].area);
    std::sort(areas.rbegin(), areas.rend());
    int big = 0;
    for (int a : areas) big += areas.empty() ? 0 : (a >= 0.25 * areas[0]);
    ++legN;
    if (big == 2 && areas[1] >= 0.4 * areas[0]) { ++legHits; legArea += areas[0] + areas[1]; }
    if (big == 1) {
      size_t c1 = 1;
      for (size_t c = 1; c < comps.size(); ++c) if (comps[c].area == areas[0]) c1 = c;
      if (twoLobes(lab2, w, int(c1), comps[c1])) { ++legHits; legArea += areas[0]; }
    }
    if (big == 4) ++four;
  }
  s.legs = double(legHits) / legN;
  s.fourLegs = four * 2 > legN;
  double trunkArea = 0;
  for (double f = 0.45; f <= 0.701; f += 0.05) {
    sliceAt(f, &comps);
    int best = 0;
    for (size_t c = 1; c < comps.size(); ++c) best = std::max(best, comps[c].area);
    trunkArea = std::max(trunkArea, double(best));
  }
  int headHits = 0, headN = 0, twoHits = 0;
  for (double f = 0.90; f <= 0.971; f += 0.01) {
    sliceAt(f, &comps);
    ++headN;
    std::vector<int> areas;
    for (size_t c = 1; c < comps.size(); ++c)
      if (comps[c].area >= 2) areas.push_back(comps[c].area);
    std::sort(areas.rbegin(), areas.rend());
    if (areas.size() == 1 && areas[0] < 0.8 * trunkArea) ++headHits;
    if (areas.size() == 2 && areas[1] >= 0.3 * areas[0]) ++twoHits;
  }
  s.head = double(headHits) / headN;
  s.twoHeads = double(twoHits) / headN;
  // Legs thinner than the trunk.
  if (legHits > 0 && legArea / legHits > 0.9 * trunkArea) s.legs = 0;
  return s;
}

glm::vec3 axisVec(int a, int sign) {
  glm::vec3 v(0);
  v[a] = float(sign);
  return v;
}

// ------------------------------------------------------------------------------- helpers

float smoothstep01(float t) {
  t = std::clamp(t, 0.0f, 1.0f);
  return t * t * (3 - 2 * t);
}

// Least-squares line through points (centroid + principal direction).
void fitLine(const std::vector<glm::vec3>& pts, glm::vec3* c, glm::vec3* dir) {
  glm::vec3 m(0);
  for (const auto& p : pts) m += p;
  m /= float(std::max<size_t>(1, pts.size()));
  glm::mat3 C(0);
  for (const auto& p : pts) {
    const glm::vec3 d = p - m;
    C += glm::outerProduct(d, d);
  }
  glm::vec3 v(0, 1, 0);
  for (int it = 0; it < 50; ++it) {
    glm::vec3 w = C * v;
    const float L = glm::length(w);
    if (L < 1e-12f) break;
    v = w / L;
  }
  *c = m;
  *dir = v;
}

// How the skin's weight passes from a parent bone to the child bone across a joint: the child's share
// is smoothstep(0.5 + 0.5 (d - centre) / halfWidth), d the distance past the joint along the child bone
// (fraction of stature H). The centre and half-width vary around the bone with c (cosine of the angle from
// the forward direction, perpendicular to the bone) and s (sine, toward the body's midline for the legs
// and the armpit for the arms): centre = c0 + cc c + cs s + cc2 (c^2 - s^2) + cs2 2cs, halfWidth = h0 +
// hc c + hs s. Least-squares fits to the MakeHuman MPFB2 (CC0) game_engine rig's skin weights (folded
// onto the 18 joints as tools/build_body_pack.py does) of 24 bodies of the project's calibrated body
// model (1.51-1.95 m, BMI 19-33, both sexes), with that rig's joints; residual RMS 0.06-0.08 (hip, knee,
// elbow) and 0.15 (shoulder, whose armpit side the trunk shares). A scan then bends at the hips, knees,
// shoulders and elbows (the joints the seated pose moves) as the body model does.
struct BlendModel { float c0, cc, cs, cc2, cs2, h0, hc, hs; };
constexpr BlendModel kHipBlend{0.0206f, -0.0024f, 0.0329f, -0.0082f, 0.0030f, 0.0754f, -0.0184f, -0.0263f};
constexpr BlendModel kKneeBlend{0.0173f, 0.0080f, 0.0050f, -0.0026f, 0.0021f, 0.0529f, 0.0045f, -0.0033f};
constexpr BlendModel kShoulderBlend{-0.0088f, -0.0120f, 0.0516f, -0.0017f, 0.0112f, 0.0846f, 0.0265f, -0.0354f};
constexpr BlendModel kElbowBlend{-0.0096f, 0.0109f, 0.0007f, 0.0022f, 0.0017f, 0.0273f, -0.0043f, 0.0013f};
// Diffusion length of the final weight smoothing (fraction of H): wide enough to hide the seams between
// the chains, short against the joint blends above.
constexpr float kSeamDiffusion = 0.006f;

float blendAcross(const BlendModel& m, const glm::vec3& p, const glm::vec3& joint, const glm::vec3& childEnd, bool left,
                  float H, float* radOut) {
  glm::vec3 u = childEnd - joint;
  const float L = glm::length(u);
  u = L > 1e-6f ? u / L : glm::vec3(0, -1, 0);
  glm::vec3 f = glm::vec3(0, 0, 1) - u * u.z;
  f = glm::length(f) > 1e-4f ? glm::normalize(f) : glm::vec3(0, 1, 0);
  const glm::vec3 sideAxis = glm::cross(u, f) * (left ? 1.0f : -1.0f);
  const glm::vec3 r = p - joint;
  const float along = glm::dot(r, u);
  const glm::vec3 rr = r - u * along;
  const float rad = glm::length(rr);
  if (radOut) *radOut = rad;
  const float c = rad > 1e-6f ? glm::dot(rr, f) / rad : 0.0f, s = rad > 1e-6f ? glm::dot(rr, sideAxis) / rad : 0.0f;
  const float centre = m.c0 + m.cc * c + m.cs * s + m.cc2 * (c * c - s * s) + m.cs2 * 2 * c * s;
  const float hw = std::max(m.h0 + m.hc * c + m.hs * s, 0.005f);
  return smoothstep01(0.5f + 0.5f * (along / H - centre) / hw);
}

// One arm's analysis.
struct ArmResult {
  bool ok = false;
  float upperArmSeen = 0;  // centre line past the elbow, fraction of H (0.07 H and more: clearly traced)
  glm::vec3 tip{0}, shoulder{0}, elbow{0}, wrist{0};
  glm::vec3 junction{0};  // centre of the last ring before the armpit
  float abductionDeg = 0;
  std::vector<size_t> voxels;  // arm voxels (rings before the armpit)
};

}  // namespace

const char* scanUnitName(ScanUnit u) {
  switch (u) {
    case ScanUnit::Auto: return "auto";
    case ScanUnit::Metre: return "m";
    case ScanUnit::Decimetre: return "dm";
    case ScanUnit::Centimetre: return "cm";
    case ScanUnit::Millimetre: return "mm";
    case ScanUnit::Inch: return "inch";
  }
  return "auto";
}

const char* scanPoseName(ScanPose p) {
  switch (p) {
    case ScanPose::T: return "T";
    case ScanPose::A: return "A";
    case ScanPose::ArmsDown: return "arms-down";
  }
  return "A";
}

namespace {

float unitMetres(ScanUnit u) {
  switch (u) {
    case ScanUnit::Metre: return 1.0f;
    case ScanUnit::Decimetre: return 0.1f;
    case ScanUnit::Centimetre: return 0.01f;
    case ScanUnit::Millimetre: return 0.001f;
    case ScanUnit::Inch: return 0.0254f;
    default: return 1.0f;
  }
}

Status checkScanInput(const TriangleMesh& scan, const ScanRigOptions& options) {
  const size_t nt = scan.triangleCount();
  if (nt == 0) return invalid("the mesh has no triangles");
  if (scan.positions.empty()) return invalid("the mesh has no vertices");
  for (uint32_t i : scan.indices)
    if (i >= scan.positions.size()) return invalid("a triangle index is out of range");
  for (const glm::vec3& p : scan.positions)
    if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z))
      return invalid("a vertex coordinate is NaN or infinite");
  if (nt < 200) return invalid("too few triangles (" + std::to_string(nt) + ") for a body scan");
  if (!(options.voxelFraction >= 1.0f / 400 && options.voxelFraction <= 1.0f / 50))
    return invalid("voxelFraction must be within 1/400-1/50");
  if (options.stature_m != 0 && !(options.stature_m >= 0.5f && options.stature_m <= 2.6f))
    return invalid("stature_m must be within 0.5-2.6 m");
  return Status::success();
}

// One layer's leg slices: each leg's component, and when both legs are one component (pressed together)
// the column that splits it: the left leg (+X) holds x > split, the right x <= split.
struct LegLayer {
  int label[2] = {0, 0};
  int split = -1;  // -1: two components
};

// The body in the canonical frame: voxels, slice labels and the tracked legs and trunk.
struct Body {
  Grid g;
  float H = 0;
  std::vector<int32_t> layerLab;  // per voxel: 2D component label within its y layer (0 = empty)
  std::vector<std::vector<Comp2>> layers;  // per y layer: components (index = label)
  std::vector<LegLayer> legs;  // per y layer: the legs' slices
  std::vector<int> trunk;      // per y layer: the trunk's component (0 = none)
  int crotchLayer = -1;  // the trunk's first layer (above the legs, and above touching thighs)
  int topLayer = -1;     // the trunk's (the head's) top layer
  float crotchY = 0;     // the crotch, above touching thighs
  float midlineX = 0;    // the trunk's centre at the crotch
  std::vector<uint8_t> part;  // per voxel: 0 none, 1 trunk/head, 2 left leg, 3 right leg, 4 left arm, 5 right arm

  int trunkArea(int y) const { return trunk[size_t(y)] ? layers[size_t(y)][size_t(trunk[size_t(y)])].area : 0; }
  std::vector<uint8_t> armsOnTrunk;  // per y layer: arm voxels in the trunk's slice (set after the arms)
  float trunkWidth(int y) const;
  Comp2 trunkSlice(int y) const;
  float trunkZ(float y, float frac) const;
  float midlineZ(float y, float frac) const;
  float midlineZAll(float y, float frac) const;
};

glm::vec2 compCentroid(const Body& b, int layer, int label) {
  const Comp2& c = b.layers[size_t(layer)][size_t(label)];
  return glm::vec2(b.g.origin.x + b.g.h * (float(c.su / c.area) + 0.5f), b.g.origin.z + b.g.h * (float(c.sv / c.area) + 0.5f));
}

int layerOf(const Body& b, float y) {
  return std::clamp(int(std::floor((y - b.g.origin.y) / b.g.h)), 0, b.g.ny - 1);
}
float layerY(const Body& b, int layer) { return b.g.origin.y + b.g.h * (float(layer) + 0.5f); }

// The trunk slice's width (x) at layer y, 0 where there is none.
float Body::trunkWidth(int y) const {
  const Comp2 c = trunkSlice(y);
  return c.area ? g.h * float(c.umax - c.umin + 1) : 0.0f;
}

// The trunk's slice at layer y without the arm voxels lying against it (armsOnTrunk).
Comp2 Body::trunkSlice(int y) const {
  const int t = trunk[size_t(y)];
  if (!t) return Comp2{};
  const Comp2& c = layers[size_t(y)][size_t(t)];
  if (armsOnTrunk.empty() || !armsOnTrunk[size_t(y)]) return c;
  Comp2 s;
  for (int z = c.vmin; z <= c.vmax; ++z)
    for (int x = c.umin; x <= c.umax; ++x) {
      const size_t id = g.idx(x, y, z);
      if (layerLab[id] != t || part[id] >= 4) continue;
      ++s.area; s.su += x; s.sv += z;
      s.umin = std::min(s.umin, x); s.umax = std::max(s.umax, x);
      s.vmin = std::min(s.vmin, z); s.vmax = std::max(s.vmax, z);
    }
  return s;
}

// After the arms are traced: marks the layers where arm voxels share the trunk's slice component (arms
// against the trunk); true when there are any.
bool markArmsOnTrunk(Body* b) {
  const Grid& g = b->g;
  b->armsOnTrunk.assign(size_t(g.ny), 0);
  bool any = false;
  for (int z = 0; z < g.nz; ++z)
    for (int y = b->crotchLayer; y <= b->topLayer; ++y)
      for (int x = 0; x < g.nx; ++x) {
        const size_t id = g.idx(x, y, z);
        if (b->part[id] >= 4 && b->layerLab[id] == b->trunk[size_t(y)]) { b->armsOnTrunk[size_t(y)] = 1; any = true; }
      }
  return any;
}

// Depth at fraction `frac` from the back (0) to the front (1) of the trunk slice at height y.
float Body::trunkZ(float y, float frac) const {
  const int l = layerOf(*this, y);
  if (!trunk[size_t(l)]) return 0.0f;
  const Comp2& c = layers[size_t(l)][size_t(trunk[size_t(l)])];
  const float z0 = g.origin.z + g.h * float(c.vmin), z1 = g.origin.z + g.h * float(c.vmax + 1);
  return z0 + frac * (z1 - z0);
}

// The same on the midline only (the chest's front there is the sternum, not the breasts).
float Body::midlineZ(float y, float frac) const {
  const int l = layerOf(*this, y);
  const int t = trunk[size_t(l)];
  if (!t) return 0.0f;
  const int xi = std::clamp(int(std::floor((midlineX - g.origin.x) / g.h)), 0, g.nx - 1);
  int z0 = 1 << 30, z1 = -1;
  for (int x = std::max(0, xi - 1); x <= std::min(g.nx - 1, xi + 1); ++x)
    for (int z = 0; z < g.nz; ++z)
      if (layerLab[g.idx(x, l, z)] == t) { z0 = std::min(z0, z); z1 = std::max(z1, z); }
  if (z1 < 0) return trunkZ(y, frac);
  return g.origin.z + g.h * (float(z0) + frac * float(z1 + 1 - z0));
}

// The same over every voxel of the layer on the midline (at the skull base the chin may be a separate
// slice component in front of the neck's).
float Body::midlineZAll(float y, float frac) const {
  const int l = layerOf(*this, y);
  const int xi = std::clamp(int(std::floor((midlineX - g.origin.x) / g.h)), 0, g.nx - 1);
  int z0 = 1 << 30, z1 = -1;
  for (int x = std::max(0, xi - 1); x <= std::min(g.nx - 1, xi + 1); ++x)
    for (int z = 0; z < g.nz; ++z)
      if (g.v[g.idx(x, l, z)]) { z0 = std::min(z0, z); z1 = std::max(z1, z); }
  if (z1 < 0) return midlineZ(y, frac);
  return g.origin.z + g.h * (float(z0) + frac * float(z1 + 1 - z0));
}

// Overlap counts between component `label` in layer `from` and components in layer `to`; returns the
// label with the largest overlap (0 if none).
int bestOverlap(const Body& b, int from, int label, int to) {
  const Grid& g = b.g;
  std::vector<int> count(b.layers[size_t(to)].size(), 0);
  const Comp2& c = b.layers[size_t(from)][size_t(label)];
  for (int z = c.vmin; z <= c.vmax; ++z)
    for (int x = c.umin; x <= c.umax; ++x) {
      if (b.layerLab[g.idx(x, from, z)] != label) continue;
      for (int dz = -1; dz <= 1; ++dz)
        for (int dx = -1; dx <= 1; ++dx) {
          if (!g.in(x + dx, to, z + dz)) continue;
          const int32_t l = b.layerLab[g.idx(x + dx, to, z + dz)];
          if (l > 0) count[size_t(l)] += (dx == 0 && dz == 0) ? 3 : 1;
        }
    }
  int best = 0;
  for (size_t l = 1; l < count.size(); ++l)
    if (count[l] > 0 && (best == 0 || count[l] > count[size_t(best)])) best = int(l);
  return best;
}

// Geodesic (26-neighbour chamfer) distances inside the body voxels from `src`, up to `maxD`.
std::vector<float> geodesic(const Grid& g, const std::vector<uint8_t>& mask, const std::vector<size_t>& sources, float maxD) {
  std::vector<float> d(g.v.size(), std::numeric_limits<float>::infinity());
  using Item = std::pair<float, size_t>;
  std::priority_queue<Item, std::vector<Item>, std::greater<Item>> q;
  for (size_t src : sources) {
    d[src] = 0;
    q.push({0.0f, src});
  }
  const size_t sz = size_t(g.nx) * size_t(g.ny);
  while (!q.empty()) {
    const auto [dc, c] = q.top();
    q.pop();
    if (dc > d[c] || dc > maxD) continue;
    const int x = int(c % size_t(g.nx)), y = int((c / size_t(g.nx)) % size_t(g.ny)), z = int(c / sz);
    for (int dz = -1; dz <= 1; ++dz)
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx) {
          if (!(dx | dy | dz) || !g.in(x + dx, y + dy, z + dz)) continue;
          const size_t nb = g.idx(x + dx, y + dy, z + dz);
          if (!mask[nb]) continue;
          const int n2 = dx * dx + dy * dy + dz * dz;
          const float w = n2 == 1 ? 1.0f : n2 == 2 ? 1.41421356f : 1.7320508f;
          const float nd = dc + w * g.h;
          if (nd < d[nb]) { d[nb] = nd; q.push({nd, nb}); }
        }
  }
  return d;
}

std::vector<float> geodesic(const Grid& g, const std::vector<uint8_t>& mask, size_t src, float maxD) {
  return geodesic(g, mask, std::vector<size_t>{src}, maxD);
}

// ------------------------------------------------------------------------------------ one arm's trace

// The fingertip: the body voxel on this side farthest from the shoulder region `anchor` (the arm is the
// longest limb from there in any of the poses), above 0.3 H, off the legs and outside the head's width.
// Euclidean, so that an arm touching the trunk does not shorten the way to it. SIZE_MAX when none.
size_t findFingertip(const Body& b, const std::vector<uint8_t>& mask, int side, glm::vec3 chestCentre,
                     glm::vec3 anchor) {
  const Grid& g = b.g;
  const float H = b.H;
  size_t tip = SIZE_MAX;
  float best = -1;
  for (size_t i = 0; i < g.v.size(); ++i) {
    if (!mask[i]) continue;
    const int x = int(i % size_t(g.nx)), y = int((i / size_t(g.nx)) % size_t(g.ny)), z = int(i / (size_t(g.nx) * g.ny));
    const glm::vec3 p = g.centre(x, y, z);
    if (p.y < 0.3f * H || float(side) * (p.x - chestCentre.x) < 0.06f * H) continue;
    if (b.part[i] == 2 || b.part[i] == 3) continue;
    const float d = glm::length(p - anchor);
    if (d > best) { best = d; tip = i; }
  }
  return tip;
}

// The arm's cross-section rings: level sets of the geodesic distance `dt` from the fingertip, one per
// band of width h, each the band's voxels 26-connected (through the band) to the previous ring (fingers
// join the ring as they merge at the palm); up to the junction where a ring spills into the trunk.
struct ArmRings {
  std::vector<glm::vec3> cen;   // ring centres from the fingertip
  std::vector<float> area;      // ring voxel counts
  std::vector<size_t> all;      // every ring voxel (and the tip)
  std::vector<uint8_t> inRing;  // per voxel
  int junction = -1;            // the band where the ring spilled into the trunk (-1: never)
};

// Grows ring k from the previous ring (voxels of band k reached through band k).
void growRing(const Grid& g, const std::vector<uint8_t>& amask, const std::vector<float>& dt, float maxD, int k,
              const std::vector<size_t>& prev, std::vector<uint8_t>* mark, std::vector<size_t>* ring) {
  ring->clear();
  const size_t sz = size_t(g.nx) * size_t(g.ny);
  std::vector<size_t> stack(prev.begin(), prev.end());
  while (!stack.empty()) {
    const size_t c = stack.back();
    stack.pop_back();
    const int x = int(c % size_t(g.nx)), y = int((c / size_t(g.nx)) % size_t(g.ny)), z = int(c / sz);
    for (int dz = -1; dz <= 1; ++dz)
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx) {
          if (!g.in(x + dx, y + dy, z + dz)) continue;
          const size_t q = g.idx(x + dx, y + dy, z + dz);
          if (!amask[q] || (*mark)[q] || !(dt[q] < maxD) || int(dt[q] / g.h) != k) continue;
          (*mark)[q] = 1;
          ring->push_back(q);
          stack.push_back(q);
        }
  }
}

// Junction: the ring spills into the trunk: much larger than the arm's rings so far, or its centre
// comes close to the trunk axis.
bool spillsIntoTrunk(const ArmRings& r, int k, float a, glm::vec3 c, const Grid& g, float H, int side,
                     glm::vec3 chestCentre) {
  if (!(k * g.h > 0.2f * H) || r.area.empty()) return false;
  std::vector<float> recent(r.area.end() - std::min<size_t>(r.area.size(), size_t(0.08f * H / g.h)), r.area.end());
  std::sort(recent.begin(), recent.end());
  const float med = recent[recent.size() / 2];
  const float lateral = float(side) * (c.x - chestCentre.x);
  return a > 2.2f * med || lateral < 0.07f * H;
}

ArmRings traceRings(const Grid& g, const std::vector<uint8_t>& amask, const std::vector<float>& dt, size_t tip,
                    float H, int side, glm::vec3 chestCentre) {
  ArmRings r;
  const int nb = int(0.75f * H / g.h);
  r.inRing.assign(g.v.size(), 0);
  const size_t sz = size_t(g.nx) * size_t(g.ny);
  std::vector<size_t> prev{tip}, ring;
  r.inRing[tip] = 1;
  r.all.push_back(tip);
  for (int k = 1; k < nb; ++k) {
    growRing(g, amask, dt, 0.75f * H, k, prev, &r.inRing, &ring);
    if (ring.empty()) break;
    glm::vec3 c(0);
    for (size_t q : ring) {
      const int x = int(q % size_t(g.nx)), y = int((q / size_t(g.nx)) % size_t(g.ny)), z = int(q / sz);
      c += g.centre(x, y, z);
    }
    c /= float(ring.size());
    const float a = float(ring.size());
    if (spillsIntoTrunk(r, k, a, c, g, H, side, chestCentre)) { r.junction = k; break; }
    r.cen.push_back(c);
    r.area.push_back(a);
    for (size_t q : ring) r.all.push_back(q);
    prev = ring;
  }
  return r;
}

// The arm's centre line: the ring centres smoothed over +-0.012 H, their arc length from the fingertip,
// and the smoothed ring areas.
struct CentreLine {
  std::vector<glm::vec3> sm;
  std::vector<float> arc, as;
  size_t n() const { return sm.size(); }
  glm::vec3 atArc(float s) const {
    if (s <= 0) return sm[0];
    for (size_t i = 1; i < sm.size(); ++i)
      if (arc[i] >= s) {
        const float t = (s - arc[i - 1]) / std::max(1e-6f, arc[i] - arc[i - 1]);
        return sm[i - 1] + (sm[i] - sm[i - 1]) * t;
      }
    return sm[sm.size() - 1];
  }
  size_t indexAtArc(float s) const {
    size_t i = 0;
    while (i + 1 < sm.size() && arc[i] < s) ++i;
    return i;
  }
  // The least-squares line through the centre line between arc lengths s0 and s1, directed toward the
  // shoulder; false with fewer than 3 points.
  bool lineThrough(float s0, float s1, glm::vec3* c, glm::vec3* d) const {
    std::vector<glm::vec3> pts;
    for (size_t i = 0; i < sm.size(); ++i)
      if (arc[i] > s0 && arc[i] < s1) pts.push_back(sm[i]);
    if (pts.size() < 3) return false;
    fitLine(pts, c, d);
    if (glm::dot(*d, pts.back() - pts.front()) < 0) *d = -*d;
    return true;
  }
};

template <typename T>
std::vector<T> movingAverage(const std::vector<T>& v, int win) {
  const size_t n = v.size();
  std::vector<T> out(n);
  for (size_t i = 0; i < n; ++i) {
    T s(0);
    int cnt = 0;
    for (int o = -win; o <= win; ++o) {
      const long j = long(i) + o;
      if (j < 0 || j >= long(n)) continue;
      s += v[size_t(j)];
      ++cnt;
    }
    out[i] = s / float(cnt);
  }
  return out;
}

CentreLine centreLineOf(const ArmRings& r, const Grid& g, float H) {
  CentreLine L;
  const int win = std::max(1, int(0.012f * H / g.h));
  L.sm = movingAverage(r.cen, win);
  L.arc.assign(L.sm.size(), 0);
  for (size_t i = 1; i < L.sm.size(); ++i) L.arc[i] = L.arc[i - 1] + glm::length(L.sm[i] - L.sm[i - 1]);
  L.as = movingAverage(r.area, win);
  return L;
}

// Wrist and elbow along the centre line (arc length s from the fingertip).
struct ArmAxes {
  float sW = 0, sElbow = 0;  // wrist and elbow arc lengths
  float bentW = 0;           // 0 straight .. 1 bent elbow (the axes' meeting point is used)
  glm::vec3 bendN{0};        // the bend's normal: from the upper-arm axis toward the forearm
  glm::vec3 foreDir{0};      // forearm direction toward the wrist
};

// Priors (MakeHuman game_engine rig on the 24 training bodies, see the header): wrist 0.1055 H from the
// fingertip (sd 0.004 H; Drillis hand 0.108 H), forearm 0.139 H along the line (sd 0.005 H; Drillis
// 0.146 H). Cues: the narrowest slice 0.08-0.15 H from the tip (the wrist), and, for an elbow bent by
// more than ~15 degrees (MakeHuman's rest pose: ~44), where the lines fitted to the forearm and the upper
// arm meet. Wrist: the mean of the prior and the narrowest slice less 0.0044 H (sd 0.0029 H). Elbow: the
// forearm prior past the wrist, averaged, when the elbow is bent, with the meeting point of the two axes
// less 0.0106 H (sd 0.0040 H against 0.0057 H for either alone).
ArmAxes wristAndElbow(const CentreLine& L, float H) {
  const size_t n = L.n();
  float sWmin = 0.105f * H;
  {
    const size_t i0 = L.indexAtArc(0.08f * H), i1 = L.indexAtArc(0.15f * H);
    float bestA = 1e30f;
    for (size_t i = i0; i <= i1 && i < n; ++i)
      if (L.as[i] < bestA) { bestA = L.as[i]; sWmin = L.arc[i]; }
  }
  const float sW0 = 0.1055f * H, sE0 = sW0 + 0.139f * H;
  ArmAxes ax;
  ax.sW = 0.5f * sW0 + 0.5f * (sWmin - 0.0044f * H);
  ax.sElbow = ax.sW + 0.139f * H;
  glm::vec3 c1, d1, c2, d2;
  if (L.lineThrough(sW0 + 0.02f * H, sE0 - 0.04f * H, &c1, &d1) &&
      L.lineThrough(sE0 + 0.04f * H, L.arc[n - 1] - 0.02f * H, &c2, &d2)) {
    ax.foreDir = -d1;  // toward the wrist
    const float bendDeg = std::acos(std::clamp(glm::dot(d1, d2), -1.0f, 1.0f)) * 57.2957795f;
    const glm::vec3 w = c1 - c2;
    const float aa = glm::dot(d1, d1), bb = glm::dot(d1, d2), cc = glm::dot(d2, d2), dd = glm::dot(d1, w), ee = glm::dot(d2, w);
    const float den = aa * cc - bb * bb;
    if (den > 1e-4f) {
      const float t1 = (bb * ee - cc * dd) / den, t2 = (aa * ee - bb * dd) / den;
      const glm::vec3 X = 0.5f * ((c1 + d1 * t1) + (c2 + d2 * t2));
      // Arc position of the nearest centre-line point to X.
      float bestD = 1e30f, sX = sE0;
      for (size_t i = 0; i < n; ++i) {
        const float dd2 = glm::dot(L.sm[i] - X, L.sm[i] - X);
        if (dd2 < bestD) { bestD = dd2; sX = L.arc[i]; }
      }
      ax.bentW = smoothstep01((bendDeg - 12.0f) / 13.0f) * (std::fabs(sX - sE0) < 0.06f * H ? 1.0f : 0.0f);
      ax.sElbow += ax.bentW * 0.5f * (sX - 0.0106f * H - ax.sElbow);
      ax.bendN = -d1 - d2 * glm::dot(-d1, d2);
      if (glm::length(ax.bendN) > 1e-3f) ax.bendN = glm::normalize(ax.bendN);
      else ax.bentW = 0;
    }
  }
  ax.sW = std::clamp(ax.sW, 0.08f * H, 0.15f * H);
  return ax;
}

// The joint centres lie off the centre line (it cuts the inside of a bent elbow): offsets in the frame of
// the upper arm (t = `dir`, toward the shoulder), the bend (n, toward the forearm) and b = t x n, sign by
// side (training bodies: elbow -0.0064 H n - 0.0028 H t, wrist 0.0009 H along the forearm, -0.0019 H
// toward the upper arm's side and -0.0026 H b; sd 0.001-0.0035 H).
void offsetBentJoints(const ArmAxes& ax, glm::vec3 dir, float H, int side, ArmResult* r) {
  if (!(ax.bentW > 0)) return;
  const glm::vec3 bAxis = glm::cross(dir, ax.bendN) * float(side);
  r->elbow += ax.bentW * H * (-0.0064f * ax.bendN - 0.0028f * dir + 0.0004f * bAxis);
  glm::vec3 n2 = dir - ax.foreDir * glm::dot(dir, ax.foreDir);
  if (glm::length(n2) > 1e-3f) {
    n2 = glm::normalize(n2);
    r->wrist += H * (0.0009f * ax.foreDir + ax.bentW * (-0.0019f * n2 - 0.0026f * glm::cross(ax.foreDir, n2) * float(side)));
  }
}

// Shoulder: on the upper-arm axis, at the distance t from the elbow that best fits (least squares) the
// upper-arm length 0.157 H (sd 0.0119 H), the arm's length past the elbow to the armpit junction (where
// its rings reach the trunk) plus a pose-dependent offset (below), and the shoulder's height 0.040 H
// below the front-view silhouette top 0.09 H either side of the midline (the top of the shoulders; sd
// 0.0034 H; in a T pose the axis is level and this term drops out); then 0.001 H up and 0.0025 H forward
// (training bodies).
glm::vec3 shoulderOnAxis(const Body& b, const CentreLine& L, const std::vector<float>& topAt, glm::vec3 chestCentre,
                         glm::vec3 elbow, glm::vec3 dir, float sElbow, int side) {
  const Grid& g = b.g;
  const float H = b.H;
  auto topAtX = [&](float x) {
    const float q = (x - g.origin.x) / g.h - 0.5f;
    const int i0 = std::clamp(int(std::floor(q)), 0, g.nx - 1), i1 = std::min(i0 + 1, g.nx - 1);
    const float t = std::clamp(q - float(i0), 0.0f, 1.0f);
    return topAt[size_t(i0)] * (1 - t) + topAt[size_t(i1)] * t;
  };
  const float shoulderTop = 0.5f * (topAtX(chestCentre.x + 0.09f * H) + topAtX(chestCentre.x - 0.09f * H));
  // The upper arm past the last ring: 0.06 H with the arm down, 0 at 60 degrees, -0.03 H in a T
  // (mannequin and MakeHuman bodies; 0.0185 H at MakeHuman's 43 degrees, sd 0.0056 H).
  const size_t n = L.n();
  const float abdDeg0 = std::acos(std::clamp(dir.y, -1.0f, 1.0f)) * 57.2957795f;
  const float tArc = (L.arc[n - 1] - sElbow) + (0.06f - 0.09f * std::min(abdDeg0, 100.0f) / 90.0f) * H;
  const float sp = 0.0119f * H, sy = 0.0034f * H, sa = 0.0056f * H;
  const float num = 0.157f * H / (sp * sp) + dir.y * (shoulderTop - 0.040f * H - elbow.y) / (sy * sy) + tArc / (sa * sa);
  const float den = 1 / (sp * sp) + dir.y * dir.y / (sy * sy) + 1 / (sa * sa);
  const float t = std::clamp(num / den, 0.11f * H, 0.20f * H);
  return elbow + dir * t + H * glm::vec3(0.0007f * float(side), 0.001f, 0.0025f);
}

// Traces one arm from its fingertip by geodesic level sets; `side` +1 = left (+X), -1 = right. With
// `eroded`, the arm is traced in that mask (thin arm-trunk contacts broken), the hand kept whole.
ArmResult traceArm(const Body& b, const std::vector<uint8_t>& fullMask, const std::vector<uint8_t>* eroded,
                   bool keepHand, int side, glm::vec3 chestCentre, const std::vector<float>& topAt) {
  ArmResult r;
  const Grid& g = b.g;
  const float H = b.H;
  const glm::vec3 anchor(chestCentre.x + float(side) * 0.10f * H, 0.80f * H, chestCentre.z);
  const size_t tip = findFingertip(b, fullMask, side, chestCentre, anchor);
  if (tip == SIZE_MAX) return r;
  // Where the arm touches the trunk, trace it in the eroded body, keeping the hand whole (its fingers
  // would erode away and move the fingertip).
  std::vector<uint8_t> armMask;
  if (eroded && !keepHand && !(*eroded)[tip]) return r;
  if (eroded) {
    armMask = *eroded;
    const std::vector<float> hand = geodesic(g, keepHand ? fullMask : *eroded, tip, 0.10f * H);
    for (size_t i = 0; i < hand.size(); ++i)
      if (std::isfinite(hand[i])) armMask[i] = 1;
  }
  const std::vector<uint8_t>& amask = eroded ? armMask : fullMask;
  const std::vector<float> dt = geodesic(g, amask, tip, 0.75f * H);
  ArmRings rings = traceRings(g, amask, dt, tip, H, side, chestCentre);
  if (rings.junction < 0 || rings.cen.size() < size_t(0.3f * H / g.h)) return r;
  const CentreLine L = centreLineOf(rings, g, H);
  const size_t n = L.n();
  const ArmAxes ax = wristAndElbow(L, H);
  const size_t iw = L.indexAtArc(ax.sW);
  r.wrist = L.atArc(ax.sW);
  r.elbow = L.atArc(ax.sElbow);
  // Upper-arm axis: centre line from just above the elbow to before the armpit.
  // (Where less than 0.09 H of it shows, as with an arm hanging against the trunk, from nearer both ends.)
  glm::vec3 dir, c;
  const bool shortArm = L.arc[n - 1] - ax.sElbow < 0.09f * H;
  if (!L.lineThrough(ax.sElbow + (shortArm ? 0.02f : 0.04f) * H, L.arc[n - 1] - (shortArm ? 0.01f : 0.02f) * H, &c, &dir))
    dir = glm::normalize(L.atArc(L.arc[n - 1]) - r.elbow);
  offsetBentJoints(ax, dir, H, side, &r);
  r.junction = L.sm[n - 1];
  r.shoulder = shoulderOnAxis(b, L, topAt, chestCentre, r.elbow, dir, ax.sElbow, side);
  // Plausible only if the upper arm was seen 0.05 H past the elbow (it shows ~0.10 H below the armpit with
  // the arm down, more when raised; the caller prefers traces that saw 0.07 H) and the shoulder is where
  // shoulders are (otherwise the arm touched the trunk lower down and the caller retries with the contact
  // cut).
  if (L.arc[n - 1] < ax.sElbow + 0.05f * H || glm::length(r.shoulder - anchor) > 0.09f * H) return r;
  r.upperArmSeen = (L.arc[n - 1] - ax.sElbow) / H;
  r.abductionDeg = std::acos(std::clamp(glm::dot(-dir, glm::vec3(0, -1, 0)), -1.0f, 1.0f)) * 57.2957795f;
  const size_t sz = size_t(g.nx) * size_t(g.ny);
  r.tip = g.centre(int(tip % size_t(g.nx)), int((tip / size_t(g.nx)) % size_t(g.ny)), int(tip / sz));
  // The whole hand belongs to the arm, including fingers whose level sets never touched the ring (they
  // join it only at the palm): everything closer to the fingertip than the wrist's ring.
  const float handReach = float(iw + 3) * g.h;
  for (size_t i = 0; i < dt.size(); ++i)
    if (dt[i] < handReach && !rings.inRing[i]) rings.all.push_back(i);
  r.voxels = std::move(rings.all);
  r.ok = true;
  return r;
}

// ============================================================ stage 0: the body's shells and its layers

// Connected shells of the triangles (vertices joined by exact position, as a glTF's seams split them)
// and whether each is closed: every directed edge matched by its reverse, so that the winding number is
// defined inside it (a hole's rim or an open sheet's border leaves edges unmatched).
struct Shells {
  std::vector<uint32_t> ofTriangle;  // shell per triangle
  std::vector<size_t> triangles;     // triangles per shell
  std::vector<uint8_t> closed;       // per shell
};

uint32_t findRoot(std::vector<uint32_t>* parent, uint32_t a) {
  while ((*parent)[a] != a) a = (*parent)[a] = (*parent)[(*parent)[a]];
  return a;
}

Shells findShells(const TriangleMesh& m) {
  const size_t nv = m.positions.size(), nt = m.triangleCount();
  std::vector<uint32_t> order(nv), canon(nv);
  for (size_t i = 0; i < nv; ++i) order[i] = uint32_t(i);
  auto less = [&](uint32_t a, uint32_t b) {
    const glm::vec3 &p = m.positions[a], &q = m.positions[b];
    return p.x != q.x ? p.x < q.x : p.y != q.y ? p.y < q.y : p.z < q.z;
  };
  std::sort(order.begin(), order.end(), less);
  for (size_t i = 0; i < nv; ++i)
    canon[order[i]] = (i > 0 && m.positions[order[i]] == m.positions[order[i - 1]]) ? canon[order[i - 1]] : order[i];
  std::vector<uint32_t> parent(nv);
  for (size_t i = 0; i < nv; ++i) parent[i] = uint32_t(i);
  for (size_t t = 0; t < nt; ++t)
    for (int c = 1; c < 3; ++c) {
      const uint32_t a = findRoot(&parent, canon[m.indices[3 * t]]), b = findRoot(&parent, canon[m.indices[3 * t + size_t(c)]]);
      if (a != b) parent[b] = a;
    }
  Shells s;
  s.ofTriangle.resize(nt);
  std::vector<int64_t> shellOfRoot(nv, -1);
  for (size_t t = 0; t < nt; ++t) {
    const uint32_t r = findRoot(&parent, canon[m.indices[3 * t]]);
    if (shellOfRoot[r] < 0) { shellOfRoot[r] = int64_t(s.triangles.size()); s.triangles.push_back(0); }
    s.ofTriangle[t] = uint32_t(shellOfRoot[r]);
    ++s.triangles[size_t(shellOfRoot[r])];
  }
  // Directed edges as (undirected key, +-1): a closed shell sums every key to 0.
  std::vector<std::pair<uint64_t, int>> edges;
  edges.reserve(3 * nt);
  for (size_t t = 0; t < nt; ++t)
    for (int c = 0; c < 3; ++c) {
      const uint32_t a = canon[m.indices[3 * t + size_t(c)]], b = canon[m.indices[3 * t + size_t((c + 1) % 3)]];
      if (a == b) continue;
      edges.emplace_back(uint64_t(std::min(a, b)) << 32 | std::max(a, b), a < b ? 1 : -1);
    }
  std::sort(edges.begin(), edges.end());
  s.closed.assign(s.triangles.size(), 1);
  for (size_t k = 0; k < edges.size();) {
    size_t e = k;
    int sum = 0;
    while (e < edges.size() && edges[e].first == edges[k].first) sum += edges[e++].second;
    if (sum != 0) s.closed[size_t(shellOfRoot[findRoot(&parent, uint32_t(edges[k].first >> 32))])] = 0;
    k = e;
  }
  return s;
}

// Layers over the body: a file may hold open surfaces beside a closed body (MakeHuman exports its tights,
// skirt and hair helpers; game avatars carry clothes and hair cards). When the closed shells include the
// largest shell of the file and span its whole extent (to 1%), the open shells are such layers and are
// left out of the body (its shape and its mesh); otherwise the open shells are the scan itself with its
// holes (a missing sole or crown), and every triangle counts. Returns the body's triangles (indices)
// and sets *leftOutShells / *leftOutTriangles.
std::vector<uint32_t> bodyTriangles(const TriangleMesh& scan, size_t* leftOutShells, size_t* leftOutTriangles) {
  *leftOutShells = *leftOutTriangles = 0;
  const Shells s = findShells(scan);
  size_t largest = 0, open = 0;
  for (size_t k = 0; k < s.triangles.size(); ++k) {
    if (s.triangles[k] > s.triangles[largest]) largest = k;
    open += !s.closed[k];
  }
  if (open == 0 || !s.closed[largest]) return scan.indices;
  std::vector<uint32_t> kept;
  Aabb all, closed;
  for (size_t t = 0; t < scan.triangleCount(); ++t)
    for (int c = 0; c < 3; ++c) {
      const glm::vec3& p = scan.positions[scan.indices[3 * t + size_t(c)]];
      all.expand(p);
      if (s.closed[s.ofTriangle[t]]) { closed.expand(p); kept.push_back(scan.indices[3 * t + size_t(c)]); }
    }
  const glm::vec3 ea = all.size(), ec = closed.size();
  if (std::max({ec.x, ec.y, ec.z}) < 0.99f * std::max({ea.x, ea.y, ea.z})) return scan.indices;
  *leftOutShells = open;
  *leftOutTriangles = scan.triangleCount() - kept.size() / 3;
  return kept;
}

// The mesh of the given triangles, with only the vertices they use (in file order).
TriangleMesh compacted(const TriangleMesh& scan, const std::vector<uint32_t>& indices) {
  std::vector<uint32_t> newIndex(scan.positions.size(), UINT32_MAX);
  for (uint32_t i : indices) newIndex[i] = 0;
  TriangleMesh m;
  for (size_t i = 0; i < scan.positions.size(); ++i)
    if (newIndex[i] == 0) { newIndex[i] = uint32_t(m.positions.size()); m.positions.push_back(scan.positions[i]); }
  m.indices.reserve(indices.size());
  for (uint32_t i : indices) m.indices.push_back(newIndex[i]);
  return m;
}

// ============================================================== stage 1: up axis and facing (coarse)

// The scan on a coarse voxel grid (1/90 of its largest extent) in the file's frame, relative to the box
// centre c0 so that large file offsets do not eat float precision.
struct CoarseModel {
  glm::vec3 c0{0};
  std::vector<glm::vec3> P0;     // file positions - c0
  std::vector<uint8_t> used;     // per vertex: referenced by a triangle
  Grid g;
  std::vector<int32_t> lab;      // 3D component per voxel
  std::vector<size_t> sizes;     // voxels per component
  std::vector<int32_t> order;    // components by size, largest first
};

Status buildCoarseModel(const TriangleMesh& scan, CoarseModel* cm) {
  cm->used.assign(scan.positions.size(), 0);
  for (uint32_t i : scan.indices) cm->used[i] = 1;
  Aabb box0;
  for (size_t i = 0; i < cm->used.size(); ++i)
    if (cm->used[i]) box0.expand(scan.positions[i]);
  const glm::vec3 ext0 = box0.size();
  const float maxExt = std::max({ext0.x, ext0.y, ext0.z});
  if (!(maxExt > 0) || !std::isfinite(maxExt)) return invalid("the mesh is flat or a point");
  cm->c0 = box0.centre();
  cm->P0.resize(scan.positions.size());
  for (size_t i = 0; i < cm->P0.size(); ++i) cm->P0[i] = scan.positions[i] - cm->c0;
  const Aabb boxC{box0.min - cm->c0, box0.max - cm->c0};
  cm->g = voxelise(cm->P0, scan.indices, boxC, maxExt / 90.0f);
  cm->lab = components3d(cm->g, &cm->sizes);
  for (size_t l = 1; l < cm->sizes.size(); ++l) cm->order.push_back(int32_t(l));
  std::sort(cm->order.begin(), cm->order.end(),
            [&](int32_t a, int32_t b) { return cm->sizes[size_t(a)] > cm->sizes[size_t(b)]; });
  if (cm->order.empty()) return invalid("the mesh encloses no volume (not a closed surface)");
  return Status::success();
}

// The voxel index range of component L along `axis`.
void componentRange(const CoarseModel& cm, int32_t L, int axis, int* kmin, int* kmax) {
  const Grid& cg = cm.g;
  *kmin = 1 << 30; *kmax = -1;
  for (int z = 0; z < cg.nz; ++z)
    for (int y = 0; y < cg.ny; ++y)
      for (int x = 0; x < cg.nx; ++x)
        if (cm.lab[cg.idx(x, y, z)] == L) {
          const int c = axis == 0 ? x : axis == 1 ? y : z;
          *kmin = std::min(*kmin, c); *kmax = std::max(*kmax, c);
        }
}

// Component L's extent (voxels) along its minor principal axis in the plane perpendicular to axis a.
double minorExtent(const CoarseModel& cm, int32_t L, int a) {
  const Grid& cg = cm.g;
  const int a1 = (a + 1) % 3, a2 = (a + 2) % 3;
  double m1 = 0, m2 = 0, n = 0;
  std::vector<glm::vec2> pts;
  for (int z = 0; z < cg.nz; ++z)
    for (int y = 0; y < cg.ny; ++y)
      for (int x = 0; x < cg.nx; ++x)
        if (cm.lab[cg.idx(x, y, z)] == L) {
          const int c[3] = {x, y, z};
          pts.emplace_back(float(c[a1]), float(c[a2]));
          m1 += c[a1]; m2 += c[a2]; ++n;
        }
  m1 /= n; m2 /= n;
  double s11 = 0, s22 = 0, s12 = 0;
  for (const auto& p : pts) {
    s11 += (p.x - m1) * (p.x - m1); s22 += (p.y - m2) * (p.y - m2); s12 += (p.x - m1) * (p.y - m2);
  }
  const double ang = 0.5 * std::atan2(2 * s12, s11 - s22) + 1.5707963;  // minor axis
  const double cx = std::cos(ang), cy = std::sin(ang);
  double lo = 1e30, hi = -1e30;
  for (const auto& p : pts) {
    const double t = p.x * cx + p.y * cy;
    lo = std::min(lo, t); hi = std::max(hi, t);
  }
  return hi - lo + 1;
}

struct UpAxisChoice { int axis = -1, sign = 0; AxisScore s; };

// The signed file axis along which component L looks most like a standing person (humanoidScore).
UpAxisChoice bestUpAxis(const CoarseModel& cm, int32_t L, ScanUpAxis up) {
  UpAxisChoice best;
  int e[3];
  int rng[3][2];
  for (int a = 0; a < 3; ++a) { componentRange(cm, L, a, &rng[a][0], &rng[a][1]); e[a] = rng[a][1] - rng[a][0] + 1; }
  for (int a = 0; a < 3; ++a) {
    if (up == ScanUpAxis::Y && a != 1) continue;
    if (up == ScanUpAxis::Z && a != 2) continue;
    // The body is slender: its thickness (extent along the minor horizontal principal axis) is at most
    // 0.45 of its height (chairs and boxes are not).
    if (minorExtent(cm, L, a) > 0.45 * e[a]) continue;
    for (int sign = -1; sign <= 1; sign += 2) {
      const AxisScore s = humanoidScore(cm.g, cm.lab, L, a, sign, rng[a][0], rng[a][1]);
      auto key = [](const AxisScore& x) { return x.score() + (x.fourLegs ? 0.5 : 0) + x.twoHeads * 0.5; };
      if (best.axis < 0 || key(s) > key(best.s)) { best.axis = a; best.sign = sign; best.s = s; }
    }
  }
  return best;
}

// The up axis of the largest component, or the reason the scan is no standing person.
Status chooseUpAxis(const CoarseModel& cm, ScanUpAxis up, UpAxisChoice* out) {
  const UpAxisChoice best = bestUpAxis(cm, cm.order[0], up);
  const bool humanoid = best.axis >= 0 && best.s.legs >= 0.6 && best.s.head >= 0.5;
  if (cm.order.size() >= 2 && cm.sizes[size_t(cm.order[1])] >= 0.3 * cm.sizes[size_t(cm.order[0])]) {
    const UpAxisChoice b2 = bestUpAxis(cm, cm.order[1], up);
    if ((humanoid || (best.axis >= 0 && best.s.head >= 0.5)) && b2.axis >= 0 && b2.s.legs >= 0.6 && b2.s.head >= 0.5)
      return invalid("two people in one file: rig one person per scan");
  }
  if (!humanoid) {
    if (best.axis >= 0 && best.s.fourLegs && (best.s.head >= 0.5 || best.s.twoHeads >= 0.5))
      return invalid("two people in one file: rig one person per scan");
    return invalid("this does not look like a standing person (no two legs below and one head above)");
  }
  if (best.axis == 0) return invalid("the person is lying down: rig a standing scan (T, A or arms-down pose)");
  *out = best;
  return Status::success();
}

// Feet point forward: +1 when the foot slices (bottom 3.5%) reach further along `ap` than back from the
// shank slices (8-16%), -1 the other way, 0 when the feet are too small to tell.
float feetForwardSign(const std::vector<glm::vec3>& pts, glm::vec3 up, glm::vec3 ap) {
  float hmin = 1e30f, hmax = -1e30f;
  for (const auto& p : pts) { hmin = std::min(hmin, glm::dot(p, up)); hmax = std::max(hmax, glm::dot(p, up)); }
  const float Hc = hmax - hmin;
  double footN = 0, shank = 0, shankN = 0, fmin = 1e30, fmax = -1e30;
  for (const auto& p : pts) {
    const float f = (glm::dot(p, up) - hmin) / Hc;
    const float a = glm::dot(p, ap);
    if (f < 0.035f) { ++footN; fmin = std::min<double>(fmin, a); fmax = std::max<double>(fmax, a); }
    if (f > 0.08f && f < 0.16f) { shank += a; ++shankN; }
  }
  if (footN > 0 && shankN > 0) {
    const double sc = shank / shankN;
    const double front = fmax - sc, back = sc - fmin;
    if (std::fabs(front - back) > 0.02 * Hc) return front > back ? 1.0f : -1.0f;
  }
  return 0.0f;
}

// The file-to-canonical rotation (rows: the person's left -> X, up -> Y, forward -> Z). Lateral axis: the
// major horizontal principal axis of the body voxels, snapped to a file axis within 10 degrees; forward
// from the feet, else the file's convention (+Z forward when Y is up, -Y when Z is up).
glm::mat3 canonicalRotation(const CoarseModel& cm, const UpAxisChoice& best) {
  const Grid& cg = cm.g;
  const int32_t L0 = cm.order[0];
  const glm::vec3 up = axisVec(best.axis, best.sign);
  glm::vec3 m(0);
  size_t cnt = 0;
  std::vector<glm::vec3> pts;
  for (int z = 0; z < cg.nz; ++z)
    for (int y = 0; y < cg.ny; ++y)
      for (int x = 0; x < cg.nx; ++x)
        if (cm.lab[cg.idx(x, y, z)] == L0) { pts.push_back(cg.centre(x, y, z)); m += pts.back(); ++cnt; }
  m /= float(cnt);
  glm::mat3 C(0);
  for (const auto& p : pts) {
    glm::vec3 d = p - m;
    d -= up * glm::dot(d, up);
    C += glm::outerProduct(d, d);
  }
  const glm::vec3 h1 = axisVec((best.axis + 1) % 3, 1), h2 = axisVec((best.axis + 2) % 3, 1);
  const float a11 = glm::dot(h1, C * h1), a22 = glm::dot(h2, C * h2), a12 = glm::dot(h1, C * h2);
  const float ang = 0.5f * std::atan2(2 * a12, a11 - a22);  // major axis angle from h1
  glm::vec3 lateral = glm::normalize(h1 * std::cos(ang) + h2 * std::sin(ang));
  for (const glm::vec3& ax : {h1, h2})
    if (std::fabs(glm::dot(lateral, ax)) > std::cos(10.0f * 3.14159265f / 180.0f))
      lateral = ax * (glm::dot(lateral, ax) > 0 ? 1.0f : -1.0f);
  const glm::vec3 ap = glm::cross(up, lateral);  // a horizontal axis across the body
  float sgn = feetForwardSign(pts, up, ap);
  if (sgn == 0) {
    const glm::vec3 conv = best.axis == 1 ? glm::vec3(0, 0, 1) : glm::vec3(0, -1, 0);
    sgn = glm::dot(ap, conv) >= 0 ? 1.0f : -1.0f;
  }
  const glm::vec3 forward = ap * sgn;
  lateral = glm::cross(up, forward);  // the person's left when facing forward (+X for +Z)
  return glm::transpose(glm::mat3(lateral, up, forward));
}

// The body's vertices: those next to a voxel of the main component (debris and unused vertices do not
// count for the stature or the fine grid).
std::vector<uint8_t> verticesOnBody(const CoarseModel& cm) {
  const Grid& cg = cm.g;
  const int32_t L0 = cm.order[0];
  std::vector<uint8_t> onBody(cm.P0.size(), 0);
  for (size_t i = 0; i < cm.P0.size(); ++i) {
    if (!cm.used[i]) continue;
    const glm::ivec3 c = cg.cell(cm.P0[i]);
    for (int dz = -1; dz <= 1 && !onBody[i]; ++dz)
      for (int dy = -1; dy <= 1 && !onBody[i]; ++dy)
        for (int dx = -1; dx <= 1 && !onBody[i]; ++dx)
          if (cg.in(c.x + dx, c.y + dy, c.z + dz) && cm.lab[cg.idx(c.x + dx, c.y + dy, c.z + dz)] == L0) onBody[i] = 1;
  }
  return onBody;
}

// Debris: shells apart from the body (a scanner's stray blobs, MakeHuman's ground marker cube between the
// feet), fewer than half of whose vertices lie next to the body's coarse voxels. Returns the triangles of
// the other shells and sets *dropped.
std::vector<uint32_t> bodyShellTriangles(const TriangleMesh& m, const CoarseModel& cm, size_t* dropped) {
  const Shells sh = findShells(m);
  const std::vector<uint8_t> onBody = verticesOnBody(cm);
  std::vector<size_t> near(sh.triangles.size(), 0), all(sh.triangles.size(), 0);
  for (size_t t = 0; t < m.triangleCount(); ++t)
    for (int c = 0; c < 3; ++c) {
      ++all[sh.ofTriangle[t]];
      near[sh.ofTriangle[t]] += onBody[m.indices[3 * t + size_t(c)]];
    }
  std::vector<uint32_t> kept;
  *dropped = 0;
  for (size_t k = 0; k < all.size(); ++k) *dropped += 2 * near[k] < all[k];
  if (!*dropped) return kept;
  for (size_t t = 0; t < m.triangleCount(); ++t)
    if (2 * near[sh.ofTriangle[t]] >= all[sh.ofTriangle[t]])
      for (int c = 0; c < 3; ++c) kept.push_back(m.indices[3 * t + size_t(c)]);
  return kept;
}


// ====================================================================== stage 2: units and scale

// The scan in the avatar frame (before centring on the feet): metres, Y up, facing +Z, feet on y = 0.
struct ScanFrame {
  glm::vec3 c0{0};                // file box centre
  glm::mat3 R{1.0f};              // file -> canonical rotation
  float scale = 1, H = 0;         // file units -> metres; stature
  glm::vec3 floorShift{0};        // applied after R and scale
  std::vector<glm::vec3> P;       // every vertex, transformed
  std::vector<uint8_t> onBody;
  Aabb box;                       // of the body's vertices in P
};

Aabb bodyBounds(const std::vector<glm::vec3>& pts, const std::vector<uint8_t>& onBody) {
  Aabb bb;
  for (size_t i = 0; i < pts.size(); ++i)
    if (onBody[i]) bb.expand(pts[i]);
  return bb;
}

// File units -> metres: stature_m when given, else the given unit, else the first of m, dm, cm, mm,
// inch that puts the stature in 1.2-2.2 m (a height of 0.9-1.1 is taken as normalised to 1).
Status unitScale(const ScanRigOptions& options, float fileH, ScanRigInfo* info, float* scale) {
  *scale = 1;
  if (options.stature_m > 0) {
    *scale = options.stature_m / fileH;
    info->unit = options.unit;
    info->normalisedHeight = fileH >= 0.9f && fileH <= 1.1f && options.unit == ScanUnit::Auto;
    return Status::success();
  }
  if (options.unit != ScanUnit::Auto) {
    *scale = unitMetres(options.unit);
    info->unit = options.unit;
    const float s = fileH * *scale;
    if (s < 0.5f || s > 2.6f)
      return invalid("in " + std::string(scanUnitName(options.unit)) + " the stature would be " + std::to_string(s) + " m");
    return Status::success();
  }
  if (fileH >= 0.9f && fileH <= 1.1f) return invalid("the scan is normalised to height 1: give your stature");
  const ScanUnit units[5] = {ScanUnit::Metre, ScanUnit::Decimetre, ScanUnit::Centimetre, ScanUnit::Millimetre,
                             ScanUnit::Inch};
  for (ScanUnit u : units) {
    const float s = fileH * unitMetres(u);
    if (s >= 1.2f && s <= 2.2f) { *scale = unitMetres(u); info->unit = u; return Status::success(); }
  }
  return invalid("cannot tell the units (height " + std::to_string(fileH) +
                 " in file units is no plausible stature in m, dm, cm, mm or inches): give stature_m");
}

Status placeInFrame(const TriangleMesh& scan, const ScanRigOptions& options, const CoarseModel& cm, const glm::mat3& R,
                    float fileHeight, ScanFrame* f, ScanRigInfo* info) {
  f->c0 = cm.c0;
  f->R = R;
  f->onBody = verticesOnBody(cm);
  f->P.resize(scan.positions.size());
  for (size_t i = 0; i < f->P.size(); ++i) f->P[i] = R * cm.P0[i];
  Aabb box = bodyBounds(f->P, f->onBody);
  if (box.empty()) return invalid("no body surface found");
  const float fileH = fileHeight > 0 ? fileHeight : box.size().y;
  info->fileStature = fileH;
  Status s = unitScale(options, fileH, info, &f->scale);
  if (!s.ok()) return s;
  f->H = fileH * f->scale;
  for (glm::vec3& p : f->P) p *= f->scale;
  box = bodyBounds(f->P, f->onBody);
  f->floorShift = glm::vec3(-box.centre().x, -box.min.y, -box.centre().z);  // feet on y = 0, body on x = z = 0
  for (glm::vec3& p : f->P) p += f->floorShift;
  f->box = bodyBounds(f->P, f->onBody);
  const glm::vec3 n = f->box.size() / (f->H * options.voxelFraction);
  if (double(n.x + 5) * double(n.y + 5) * double(n.z + 5) > 64e6)
    return invalid("the body's bounding box is too large for its height (crop the scan)");
  return Status::success();
}

// ============================================================ stage 3: the fine voxel body and its slices

// Fine voxels in the canonical frame (largest component only) and each horizontal layer's 2D components.
void buildBody(const TriangleMesh& scan, const ScanFrame& f, float voxelFraction, Body* b) {
  b->H = f.H;
  b->g = voxelise(f.P, scan.indices, f.box, f.H * voxelFraction);
  Grid& g = b->g;
  {
    std::vector<size_t> sizes;
    const std::vector<int32_t> lab = components3d(g, &sizes);
    size_t bestL = 1;
    for (size_t l = 1; l < sizes.size(); ++l)
      if (sizes[l] > sizes[bestL]) bestL = l;
    for (size_t i = 0; i < g.v.size(); ++i) g.v[i] = lab[i] == int32_t(bestL);
  }
  b->layerLab.assign(g.v.size(), 0);
  b->layers.resize(size_t(g.ny));
  std::vector<uint8_t> m(size_t(g.nx) * size_t(g.nz));
  for (int y = 0; y < g.ny; ++y) {
    for (int z = 0; z < g.nz; ++z)
      for (int x = 0; x < g.nx; ++x) m[size_t(z) * size_t(g.nx) + size_t(x)] = g.v[g.idx(x, y, z)];
    const std::vector<int32_t> l2 = components2d(m, g.nx, g.nz, &b->layers[size_t(y)]);
    for (int z = 0; z < g.nz; ++z)
      for (int x = 0; x < g.nx; ++x) b->layerLab[g.idx(x, y, z)] = l2[size_t(z) * size_t(g.nx) + size_t(x)];
  }
}

// ===================================================================== stage 4: legs, crotch and trunk

// Two lobes in the slice of component t at layer y, between the leg centres' columns iR < iL: the
// thinnest column (front to back) in the middle half between them, and its thickness against the
// thinner of the two lobes' maxima (within 4 columns past each centre). Legs pressed together along
// their length, and thighs that touch, are one slice component with two lobes; a pelvis is one
// convex slice (ratio near 1).
struct Lobes { int split = -1; float ratio = 1; };

Lobes lobesBetween(const Body& b, int y, int t, int iR, int iL) {
  const Grid& g = b.g;
  Lobes lb;
  if (iL - iR < 4) return lb;
  const Comp2& c = b.layers[size_t(y)][size_t(t)];
  int maxL = 0, maxR = 0, minMid = 1 << 30;
  for (int x = std::max(c.umin, iR - 4); x <= std::min(c.umax, iL + 4); ++x) {
    int n = 0;
    for (int z = c.vmin; z <= c.vmax; ++z) n += b.layerLab[g.idx(x, y, z)] == t;
    if (x <= iR) maxR = std::max(maxR, n);
    if (x >= iL) maxL = std::max(maxL, n);
    if (x > iR + (iL - iR) / 4 && x < iL - (iL - iR) / 4 && n < minMid) { minMid = n; lb.split = x; }
  }
  if (lb.split < 0 || std::min(maxL, maxR) == 0) { lb.split = -1; return lb; }
  lb.ratio = float(minMid) / float(std::min(maxL, maxR));
  return lb;
}

// True for a voxel of the leg `side` (0 left, 1 right) in its layer.
bool inLeg(const Body& b, const LegLayer& L, int side, int x, size_t id) {
  if (b.layerLab[id] != L.label[side] || !L.label[side]) return false;
  return L.split < 0 || (side == 0 ? x > L.split : x <= L.split);
}

// One leg's slice at layer y (the component, or its side of the split).
Comp2 legSlice(const Body& b, int y, int side) {
  const LegLayer& L = b.legs[size_t(y)];
  if (!L.label[side]) return Comp2{};
  const Comp2& c = b.layers[size_t(y)][size_t(L.label[side])];
  if (L.split < 0) return c;
  Comp2 s;
  for (int z = c.vmin; z <= c.vmax; ++z)
    for (int x = c.umin; x <= c.umax; ++x) {
      if (!inLeg(b, L, side, x, b.g.idx(x, y, z))) continue;
      ++s.area; s.su += x; s.sv += z;
      s.umin = std::min(s.umin, x); s.umax = std::max(s.umax, x);
      s.vmin = std::min(s.vmin, z); s.vmax = std::max(s.vmax, z);
    }
  return s;
}

glm::vec2 sliceCentroid(const Body& b, const Comp2& c) {
  return glm::vec2(b.g.origin.x + b.g.h * (float(c.su / c.area) + 0.5f), b.g.origin.z + b.g.h * (float(c.sv / c.area) + 0.5f));
}

int columnOf(const Body& b, float x) { return int(std::floor((x - b.g.origin.x) / b.g.h)); }

// The component in layer `to` that the leg `side` of layer `from` overlaps most (0 if none).
int legOverlap(const Body& b, int from, int side, int to) {
  const LegLayer& L = b.legs[size_t(from)];
  if (L.split < 0) return bestOverlap(b, from, L.label[side], to);
  const Grid& g = b.g;
  std::vector<int> count(b.layers[size_t(to)].size(), 0);
  const Comp2& c = b.layers[size_t(from)][size_t(L.label[side])];
  for (int z = c.vmin; z <= c.vmax; ++z)
    for (int x = c.umin; x <= c.umax; ++x) {
      if (!inLeg(b, L, side, x, g.idx(x, from, z))) continue;
      for (int dz = -1; dz <= 1; ++dz)
        for (int dx = -1; dx <= 1; ++dx) {
          if (!g.in(x + dx, to, z + dz)) continue;
          const int32_t l = b.layerLab[g.idx(x + dx, to, z + dz)];
          if (l > 0) count[size_t(l)] += (dx == 0 && dz == 0) ? 3 : 1;
        }
    }
  int best = 0;
  for (size_t l = 1; l < count.size(); ++l)
    if (count[l] > 0 && (best == 0 || count[l] > count[size_t(best)])) best = int(l);
  return best;
}

// The thickest column (front to back) of a leg's slice: its centre, whatever rests against its side (a
// hand on the thigh).
int legCentreColumn(const Body& b, int y, int side) {
  const LegLayer& L = b.legs[size_t(y)];
  const Comp2& c = b.layers[size_t(y)][size_t(L.label[side])];
  int best = -1, bestN = 0;
  for (int x = c.umin; x <= c.umax; ++x) {
    int n = 0;
    for (int z = c.vmin; z <= c.vmax; ++z) n += inLeg(b, L, side, x, b.g.idx(x, y, z));
    if (n > bestN) { bestN = n; best = x; }
  }
  return best;
}

// Both legs of layer y on one component t: the lobes between the previous layer's legs (their centre
// columns at layer `prev`).
Lobes mergedLegLobes(const Body& b, int y, int t, int prev) {
  return lobesBetween(b, y, t, legCentreColumn(b, prev, 1), legCentreColumn(b, prev, 0));
}

// The same below 0.15 H (the feet): between the previous layer's leg centroids.
Lobes mergedFeetLobes(const Body& b, int y, int t, int prev) {
  const int iL = columnOf(b, sliceCentroid(b, legSlice(b, prev, 0)).x);
  const int iR = columnOf(b, sliceCentroid(b, legSlice(b, prev, 1)).x);
  return lobesBetween(b, y, t, iR, iL);
}

// Legs at 0.15 H: the two largest slice components, left (+X) and right; or one component with two
// lobes (legs pressed together), split between them.
Status findLegs(Body* b, int kLeg) {
  const auto& cs = b->layers[size_t(kLeg)];
  int a1 = 0, a2 = 0;
  for (size_t l = 1; l < cs.size(); ++l) {
    if (a1 == 0 || cs[l].area > cs[size_t(a1)].area) { a2 = a1; a1 = int(l); }
    else if (a2 == 0 || cs[l].area > cs[size_t(a2)].area) a2 = int(l);
  }
  if (a1 != 0 && a2 != 0 && cs[size_t(a2)].area >= 0.4 * cs[size_t(a1)].area) {
    const bool firstLeft = compCentroid(*b, kLeg, a1).x > compCentroid(*b, kLeg, a2).x;
    b->legs[size_t(kLeg)] = LegLayer{{firstLeft ? a1 : a2, firstLeft ? a2 : a1}, -1};
    return Status::success();
  }
  if (a1 != 0) {
    // The lobes' centres: a quarter of the slice's width in from either side.
    const Comp2& c = cs[size_t(a1)];
    const int w = c.umax - c.umin + 1;
    const Lobes lb = lobesBetween(*b, kLeg, a1, c.umin + w / 4, c.umax - w / 4);
    if (lb.split >= 0 && lb.ratio < kLegLobeRatio) {
      b->legs[size_t(kLeg)] = LegLayer{{a1, a1}, lb.split};
      return Status::success();
    }
  }
  return invalid("cannot find two legs (no two separate or lobed leg slices at the calves: not a standing person)");
}

// Each leg followed up, layer to layer, to the crotch, and down to the floor. Where both legs reach one
// component they are split at its two lobes (lobesBetween). Going up, the lobes' ratio (the thinnest
// column between them against a lobe) is 0 while the legs are apart, small where they meet (a thin
// bridge) or press together (thighs touching: 0.2-0.57 on the training bodies below), and near 1 in the
// pelvis. The crotch is where it last rises through kLegLobeRatio below 0.56 H (interpolated between
// layers; at the first merged layer when that is already above it). Below 0.38 H (a standing person's
// crotch is at 0.40-0.52 H) a lobed slice is always two legs.
Status trackLegs(Body* b, int kLeg) {
  const Grid& g = b->g;
  const int lowLegs = layerOf(*b, 0.38f * b->H), top = std::min(g.ny - 1, layerOf(*b, 0.56f * b->H));
  float crotchY = -1, prevRatio = 0;
  int y = kLeg + 1;
  bool merged = false;
  for (; y <= top; ++y) {
    const int l = legOverlap(*b, y - 1, 0, y), r = legOverlap(*b, y - 1, 1, y);
    if (l == 0 || r == 0) {
      if (crotchY < 0 && !merged) return invalid("a leg ends in mid-air (not a standing person)");
      break;
    }
    float ratio = 0;
    if (l != r) {
      b->legs[size_t(y)] = LegLayer{{l, r}, -1};
    } else {
      const Lobes lb = mergedLegLobes(*b, y, l, y - 1);
      if (lb.split < 0) break;
      b->legs[size_t(y)] = LegLayer{{l, l}, lb.split};
      ratio = y < lowLegs ? 0.0f : lb.ratio;
      if (!merged && ratio >= kLegLobeRatio) crotchY = layerY(*b, y);
      merged = true;
    }
    if (prevRatio < kLegLobeRatio && ratio >= kLegLobeRatio)
      crotchY = layerY(*b, y - 1) + g.h * (kLegLobeRatio - prevRatio) / (ratio - prevRatio);
    prevRatio = ratio;
  }
  if (!merged) return invalid("the legs never join a trunk below 56% of the height");
  if (crotchY < 0) return invalid("the legs never join a trunk");
  int crotch = layerOf(*b, crotchY);
  if (layerY(*b, crotch) < crotchY) ++crotch;
  for (int k = crotch; k < y && k < g.ny; ++k) b->legs[size_t(k)] = LegLayer{};
  const int t = legOverlap(*b, crotch - 1, 0, crotch);
  if (!t) return invalid("the legs never join a trunk");
  b->crotchLayer = crotch;
  b->crotchY = crotchY;
  b->trunk[size_t(crotch)] = t;
  for (y = kLeg - 1; y >= 0; --y) {
    const int l = legOverlap(*b, y + 1, 0, y), r = legOverlap(*b, y + 1, 1, y);
    if (!l || !r) break;
    if (l != r) { b->legs[size_t(y)] = LegLayer{{l, r}, -1}; continue; }
    const Lobes lb = mergedFeetLobes(*b, y, l, y + 1);
    if (lb.split < 0) break;
    b->legs[size_t(y)] = LegLayer{{l, l}, lb.split};
  }
  return Status::success();
}

// The trunk followed up from the crotch to the top; where it splits (T-pose arms above the shoulders'
// top), the part on the midline is kept.
void trackTrunk(Body* b) {
  const Grid& g = b->g;
  const float H = b->H;
  b->topLayer = b->crotchLayer;
  const float midX = compCentroid(*b, b->crotchLayer, b->trunk[size_t(b->crotchLayer)]).x;
  for (int y = b->crotchLayer + 1; y < g.ny; ++y) {
    int t = bestOverlap(*b, y - 1, b->trunk[size_t(y - 1)], y);
    if (!t) break;
    if (std::fabs(compCentroid(*b, y, t).x - midX) > 0.06f * H) {
      float bestD = std::fabs(compCentroid(*b, y, t).x - midX);
      const auto& cs = b->layers[size_t(y)];
      for (size_t l = 1; l < cs.size(); ++l) {
        const float d = std::fabs(compCentroid(*b, y, int(l)).x - midX);
        if (d < bestD && bestOverlap(*b, y, int(l), y - 1) == b->trunk[size_t(y - 1)]) { bestD = d; t = int(l); }
      }
    }
    b->trunk[size_t(y)] = t;
    b->topLayer = y;
  }
}

// Voxel parts of the legs and the trunk (the arms come later).
void labelLegAndTrunkVoxels(Body* b) {
  const Grid& g = b->g;
  b->part.assign(g.v.size(), 0);
  for (int y = 0; y < g.ny; ++y)
    for (int z = 0; z < g.nz; ++z)
      for (int x = 0; x < g.nx; ++x) {
        const size_t id = g.idx(x, y, z);
        if (!b->layerLab[id]) continue;
        const LegLayer& L = b->legs[size_t(y)];
        b->part[id] = inLeg(*b, L, 0, x, id) ? 2 : inLeg(*b, L, 1, x, id) ? 3 : 1;
      }
}

Status segmentLegsAndTrunk(Body* b) {
  const Grid& g = b->g;
  const float H = b->H;
  b->legs.assign(size_t(g.ny), LegLayer{});
  b->trunk.assign(size_t(g.ny), 0);
  const int kLeg = layerOf(*b, 0.15f * H);
  Status s = findLegs(b, kLeg);
  if (!s.ok()) return s;
  s = trackLegs(b, kLeg);
  if (!s.ok()) return s;
  trackTrunk(b);
  if (b->crotchY < 0.35f * H || b->crotchY > 0.56f * H)
    return invalid("the legs join at " + std::to_string(int(100 * b->crotchY / H)) +
                   "% of the height (a standing person's crotch is at 40-52%)");
  b->midlineX = compCentroid(*b, b->crotchLayer, b->trunk[size_t(b->crotchLayer)]).x;
  labelLegAndTrunkVoxels(b);
  return Status::success();
}

// ======================================================================= stage 5: neck and head

// The neck's smallest slice (0.80-0.93 H); the neck joint (C7) is where, going down, the slices start
// widening into the shoulders (area 1.6 x the smallest); the skull base 0.09 H below the vertex
// (MakeHuman 0.081-0.105 H; Drillis & Contini's head height 0.130 H less the chin below the skull base),
// both refined once the shoulders' silhouette is known (refineNeckAndHead).
struct NeckInfo {
  int layer = -1;
  float area = 0;          // voxels of the smallest slice
  glm::vec2 centre{0};     // its centroid (x, z)
  float neckY0 = 0, headY0 = 0, topY = 0;
};

// Going from layer `from` in steps of `step`, the height where the trunk's slice area reaches `ratio` x
// the neck's (interpolated), or the layer `limit`.
float areaCrossing(const Body& b, float neckArea, int from, int step, float ratio, int limit) {
  for (int y = from; y != limit; y += step) {
    const float a0 = float(b.trunkArea(y)), a1 = float(b.trunkArea(y + step));
    if (a1 >= ratio * neckArea || a1 == 0) {
      const float t = a1 > a0 ? (ratio * neckArea - a0) / (a1 - a0) : 0.5f;
      return layerY(b, y) + float(step) * b.g.h * std::clamp(t, 0.0f, 1.0f);
    }
  }
  return layerY(b, limit);
}

Status findNeck(const Body& b, NeckInfo* nk) {
  const float H = b.H;
  const int y0 = layerOf(b, 0.75f * H), y1 = std::min(b.topLayer, layerOf(b, 0.93f * H));
  int bestA = 1 << 30;
  for (int y = y0; y <= y1; ++y) {
    const int a = b.trunkArea(y);
    if (a > 0 && a < bestA) { bestA = a; nk->layer = y; }
  }
  if (nk->layer < 0) return invalid("no neck found above the shoulders");
  nk->area = float(b.trunkArea(nk->layer));
  nk->centre = compCentroid(b, nk->layer, b.trunk[size_t(nk->layer)]);
  nk->neckY0 = areaCrossing(b, nk->area, nk->layer, -1, 1.6f, std::max(1, layerOf(b, 0.78f * H)));
  nk->topY = std::min(layerY(b, b.topLayer) + 0.5f * b.g.h, H);  // the vertex, under any headwear
  nk->headY0 = std::max(nk->neckY0 + 0.03f * H, nk->topY - 0.09f * H);
  return Status::success();
}

// Front-view silhouette top per x column, below the head's top region: the top of the column's run of
// body voxels that reaches down to 0.80 H or below (a hat's brim above the shoulders is another run).
std::vector<float> silhouetteTop(const Body& b) {
  const Grid& g = b.g;
  std::vector<uint8_t> filled(size_t(g.nx) * size_t(g.ny), 0);  // front view: any voxel in the row
  for (int z = 0; z < g.nz; ++z)
    for (int y = 0; y < g.ny; ++y)
      for (int x = 0; x < g.nx; ++x)
        if (g.v[g.idx(x, y, z)]) filled[size_t(y) * size_t(g.nx) + size_t(x)] = 1;
  std::vector<float> topAt(size_t(g.nx), 0.0f);
  const int yTop = std::min(g.ny, layerOf(b, 0.92f * b.H)), yLow = layerOf(b, 0.80f * b.H);
  for (int x = 0; x < g.nx; ++x) {
    int y = -1;
    for (int k = std::min(yLow, yTop - 1); k >= 0 && y < 0; --k)
      if (filled[size_t(k) * size_t(g.nx) + size_t(x)]) y = k;
    if (y < 0) continue;
    while (y + 1 < yTop && filled[size_t(y + 1) * size_t(g.nx) + size_t(x)]) ++y;
    topAt[size_t(x)] = layerY(b, y) + 0.5f * g.h;
  }
  return topAt;
}

// The top of the shoulders: the silhouette top 0.09 H either side of `mid`.
float shoulderTopAt(const Body& b, const std::vector<float>& topAt, float mid) {
  const Grid& g = b.g;
  const int i0 = std::clamp(int(std::floor((mid + 0.09f * b.H - g.origin.x) / g.h)), 0, g.nx - 1);
  const int i1 = std::clamp(int(std::floor((mid - 0.09f * b.H - g.origin.x) / g.h)), 0, g.nx - 1);
  return 0.5f * (topAt[size_t(i0)] + topAt[size_t(i1)]);
}

// The head from the top of the shoulders up (the front-view silhouette 0.09 H either side of the midline):
// past the neck its slices widen through the jaw and narrow to the crown; a hat's brim or a cap's visor
// makes a slice 1.3 x wider or deeper than every head slice below it (0.08 H or more above the
// shoulders). The head's breadth is its widest slice below any such headwear.
struct HeadShape {
  float shoulders = 0;   // the top of the shoulders
  float breadth = 0;     // the head's widest slice (x)
  int headwear = -1;     // the first layer of headwear, -1: none
};

HeadShape headShape(const Body& b) {
  HeadShape hs;
  hs.shoulders = shoulderTopAt(b, silhouetteTop(b), b.midlineX);
  float maxD = 0;
  for (int y = layerOf(b, hs.shoulders + 0.04f * b.H); y <= b.topLayer; ++y) {
    const Comp2 c = b.trunkSlice(y);
    if (!c.area) break;
    const float w = b.g.h * float(c.umax - c.umin + 1), d = b.g.h * float(c.vmax - c.vmin + 1);
    if (layerY(b, y) > hs.shoulders + 0.08f * b.H && (w > 1.3f * hs.breadth || d > 1.3f * maxD)) { hs.headwear = y; break; }
    hs.breadth = std::max(hs.breadth, w);
    maxD = std::max(maxD, d);
  }
  return hs;
}

// Under headwear the skull's top is not the file's top: it lies kHeadRuler x the head's breadth above the
// shoulders. Returns its height, or a negative number when there is no headwear.
float skullTopUnderHeadwear(const Body& b) {
  const HeadShape hs = headShape(b);
  if (hs.headwear < 0) return -1.0f;
  const float top = hs.shoulders + kHeadRuler * hs.breadth;
  return top < layerY(b, b.topLayer) - 0.01f * b.H ? top : -1.0f;
}

// Chest: the body model's chest joint is the game_engine rig's spine_03 head (~T12, tools/
// build_body_pack.py), on average kChestFraction (0.42, rig_mapping.h: the rigged importer's definition
// too) of the way from the pelvis to the neck (0.36-0.45); its height follows the pelvis: 1.548 pelvis
// height - 0.167 H (4.6 mm); its depth the mean of two cues: 0.25 of the trunk's depth on the midline
// (the spine behind the trunk's centre: right for an even trunk, 2.0 cm RMS and up to 3.7 cm on the 9
// training bodies of placeHangingShoulders in 4 poses, where breasts and belly move the front) and
// 0.016 H behind the pelvis joint (the lumbar curve: 1.1 cm RMS there, up to 1.8 cm); the mean 1.5 cm.
void placeChest(const Body& b, JointPositions* J) {
  const float H = b.H;
  const glm::vec3 nk = (*J)[jointIndex(Joint::Neck)], pv = (*J)[jointIndex(Joint::Pelvis)];
  const float cy = std::clamp(1.548f * pv.y - 0.167f * H, pv.y + 0.3f * (nk.y - pv.y), pv.y + 0.55f * (nk.y - pv.y));
  const float z = 0.5f * (b.midlineZ(cy, 0.25f) + pv.z - 0.016f * H);
  (*J)[jointIndex(Joint::Chest)] = glm::vec3(0.5f * (pv.x + nk.x), cy, z);
}

// The neck joint's depth: kNeckZ of the way from the back to the front of the neck's narrowest slice.
float neckDepth(const Body& b, const NeckInfo& nk) {
  const Comp2 c = b.trunkSlice(nk.layer);
  return b.g.origin.z + b.g.h * (float(c.vmin) + kNeckZ * float(c.vmax + 1 - c.vmin));
}

// Neck (C7) 0.0177 H above the top of the shoulders (5.7 mm on the training bodies; the slices alone,
// neckY0, give 11 mm), its depth neckDepth; the skull base the mean of 0.936 head breadths below the
// vertex (0.091 H for the body model's heads, sd 0.031 breadths on the 9 training bodies of
// placeHangingShoulders: a larger head has a lower skull base from its top) and 0.059 H above the neck
// (MakeHuman sd 0.0059 H), at kHeadZ of the head's depth on the midline. The chest follows the pelvis.
void refineNeckAndHead(const Body& b, const NeckInfo& nk, const std::vector<float>& topAt, JointPositions* J) {
  const float H = b.H;
  const float shoulderTop = shoulderTopAt(b, topAt, (*J)[jointIndex(Joint::Chest)].x);
  const float neckY = std::clamp(shoulderTop + 0.0177f * H, nk.neckY0 - 0.04f * H, nk.neckY0 + 0.04f * H);
  const float headY = std::max(neckY + 0.03f * H, 0.5f * (nk.topY - 0.936f * headShape(b).breadth + neckY + 0.059f * H));
  (*J)[jointIndex(Joint::Neck)] = glm::vec3(nk.centre.x, neckY, neckDepth(b, nk));
  (*J)[jointIndex(Joint::Head)] = glm::vec3(nk.centre.x, headY, b.midlineZAll(headY, kHeadZ));
  placeChest(b, J);
}

// ========================================================================== stage 6: leg joints

// The constants are least-squares fits on the training bodies (header; leave-one-out RMS in brackets).
struct LegHeights { float hip = 0, knee = 0, ankle = 0; };

// Hip joints above the crotch by 0.316 of the hips' width just above it (at the crotch + 0.03 H) less
// 0.139 of the waist's (the narrowest trunk slice 0.55-0.68 H): a wide pelvis over a narrow waist has a
// deep crotch (3.0 mm). Within 0.03-0.08 H of the crotch (MakeHuman 0.040-0.056 H). Knees at 0.340 of the
// crotch height + 0.111 H (3.0 mm; Drillis & Contini: knee 0.285 H, crotch 0.47 H). Ankles from the
// narrowest slice of the lower shank, 0.05-0.15 H (the ankle is 0.61 of its height above the floor):
// 0.313 of its height + 0.0229 H (5 mm; Drillis: malleolus 0.039 H).
LegHeights legHeights(const Body& b) {
  const float H = b.H, crotchY = b.crotchY;
  float waistW = 1e30f;
  for (int y = std::max(b.crotchLayer, layerOf(b, 0.55f * H)); y <= std::min(b.topLayer, layerOf(b, 0.68f * H)); ++y)
    if (b.trunkWidth(y) > 0) waistW = std::min(waistW, b.trunkWidth(y));
  const float hipsW = b.trunkWidth(std::min(b.topLayer, layerOf(b, crotchY + 0.03f * H)));
  if (!(waistW < 1e29f)) waistW = 0.8f * hipsW;
  LegHeights h;
  h.hip = std::clamp(crotchY + 0.316f * hipsW - 0.139f * waistW, crotchY + 0.03f * H, crotchY + 0.08f * H);
  h.knee = 0.340f * crotchY + 0.111f * H;
  float ankleMinY = 0;
  for (int side = 0; side < 2; ++side) {
    auto legArea = [&](int y) { return legSlice(b, y, side).area; };
    float bestA = 1e30f, by = 0.1f * H;
    for (int y = layerOf(b, 0.05f * H); y <= layerOf(b, 0.15f * H); ++y) {
      float s3 = 0;
      for (int o = -1; o <= 1; ++o) s3 += float(legArea(y + o));
      if (s3 < bestA) { bestA = s3; by = layerY(b, y); }
    }
    ankleMinY += 0.5f * by;
  }
  h.ankle = 0.313f * ankleMinY + 0.0229f * H;
  return h;
}

// The leg slice's centroid at layer y (or the first tracked layer above it).
glm::vec2 legCentroid(const Body& b, int side, int y) {
  int yy = y;
  while (yy < b.crotchLayer && !b.legs[size_t(yy)].label[side]) ++yy;
  return sliceCentroid(b, legSlice(b, yy, side));
}

// Toe (ball of the foot): the foot voxels below 0.035 H, 0.72 of the way from the heel to the tip.
glm::vec3 toeOf(const Body& b, int side, glm::vec3 ankle) {
  const Grid& g = b.g;
  const float H = b.H;
  float zmin = 1e30f, zmax = -1e30f, xs = 0;
  int fc = 0;
  for (int y = 0; y <= layerOf(b, 0.035f * H); ++y) {
    const Comp2 c = legSlice(b, y, side);
    if (!c.area) continue;
    zmin = std::min(zmin, g.origin.z + g.h * float(c.vmin));
    zmax = std::max(zmax, g.origin.z + g.h * float(c.vmax + 1));
    xs += float(c.su / c.area) * float(c.area);
    fc += c.area;
  }
  if (fc == 0) return ankle + glm::vec3(0, -ankle.y + 0.006f * H, 0.072f * H);
  const float fx = g.origin.x + g.h * (xs / float(fc) + 0.5f);
  return glm::vec3(fx, 0.006f * H, zmin + 0.72f * (zmax - zmin));
}

// Ankle: on the shank's centre line, in depth the mean of the centroids at 0.08-0.12 H (above the foot)
// 0.0016 H forward of it (sd 1.9 mm); laterally the line through the centroids at 0.08-0.16 H carried
// down to the ankle's height, 0.0014 H medial of it: a shank slanting in (feet together) or out (feet
// apart) carries the ankle with it (the mean alone was off by 1.7 cm with the feet together; the line
// gives 0.4 cm RMS on the 9 training bodies of placeHangingShoulders, legs apart and together).
glm::vec3 ankleOf(const Body& b, const LegHeights& lh, int side) {
  const float H = b.H;
  const float lat = side == 0 ? 1.0f : -1.0f;
  float shankZ = 0;
  int cnt = 0;
  for (int y = layerOf(b, 0.08f * H); y <= layerOf(b, 0.12f * H); ++y) { shankZ += legCentroid(b, side, y).y; ++cnt; }
  shankZ /= float(std::max(cnt, 1));
  double sy = 0, sx = 0, syy = 0, sxy = 0;
  int m = 0;
  for (int y = layerOf(b, 0.08f * H); y <= layerOf(b, 0.16f * H); ++y) {
    const double yy = layerY(b, y), xx = legCentroid(b, side, y).x;
    sy += yy; sx += xx; syy += yy * yy; sxy += xx * yy; ++m;
  }
  const double slope = m > 2 ? (m * sxy - sx * sy) / std::max(1e-12, m * syy - sy * sy) : 0.0;
  const float x = float(sx / std::max(m, 1) + slope * (lh.ankle - sy / std::max(m, 1)));
  return glm::vec3(x - lat * 0.0014f * H, lh.ankle, shankZ + 0.0016f * H);
}

// One leg's joints (side 0 left, 1 right). Knee: the leg slice's centroid, 0.0024 H lateral and 0.0007 H
// forward of it (sd 3.3 / 2.3 mm). Ankle: ankleOf. Hip: 0.0655 H either side of the
// trunk's centre at the crotch (3.1 mm; MakeHuman's tightest joint ratio, steadier than the thigh axes);
// in depth 0.564 of the way from the back of the hips (the trunk slice at the hip joints) to the front of
// the knee (3.3 mm).
void placeLeg(const Body& b, const LegHeights& lh, int side, JointPositions* J) {
  const Grid& g = b.g;
  const float H = b.H;
  const float lat = side == 0 ? 1.0f : -1.0f;  // +X is the left leg's lateral side
  const int yk = layerOf(b, lh.knee);
  const glm::vec2 kc = legCentroid(b, side, yk);
  const glm::vec3 knee(kc.x + lat * 0.0024f * H, lh.knee, kc.y + 0.0007f * H);
  const glm::vec3 ankle = ankleOf(b, lh, side);
  const glm::vec3 toe = toeOf(b, side, ankle);
  const glm::vec2 crotchC = compCentroid(b, b.crotchLayer, b.trunk[size_t(b.crotchLayer)]);
  glm::vec3 hip(crotchC.x + lat * 0.0655f * H, lh.hip, 0.0f);
  const Comp2 hipSlice = b.trunkSlice(layerOf(b, lh.hip));
  const float back = hipSlice.area ? g.origin.z + g.h * float(hipSlice.vmin) : b.trunkZ(lh.hip, 0.0f);
  float kneeFront = knee.z + 0.05f * H;
  const Comp2 kneeSlice = legSlice(b, yk, side);
  if (kneeSlice.area) kneeFront = g.origin.z + g.h * float(kneeSlice.vmax + 1);
  hip.z = back + 0.564f * (kneeFront - back);
  const bool left = side == 0;
  (*J)[jointIndex(left ? Joint::LKnee : Joint::RKnee)] = knee;
  (*J)[jointIndex(left ? Joint::LAnkle : Joint::RAnkle)] = ankle;
  (*J)[jointIndex(left ? Joint::LToe : Joint::RToe)] = toe;
  (*J)[jointIndex(left ? Joint::LHip : Joint::RHip)] = hip;
}

// Both legs, the hips at their common depth, and the pelvis (MakeHuman's joint-pelvis cube): 0.0088 H
// above and 0.0049 H in front of the hips' mid-point (sd 0.0007 / 0.0009 H).
void placeLegsAndPelvis(const Body& b, JointPositions* J) {
  const LegHeights lh = legHeights(b);
  for (int side = 0; side < 2; ++side) placeLeg(b, lh, side, J);
  glm::vec3& hl = (*J)[jointIndex(Joint::LHip)];
  glm::vec3& hr = (*J)[jointIndex(Joint::RHip)];
  hl.z = hr.z = 0.5f * (hl.z + hr.z);
  const glm::vec3 hipMid = 0.5f * (hl + hr);
  (*J)[jointIndex(Joint::Pelvis)] = hipMid + glm::vec3(0, 0.0088f * b.H, 0.0049f * b.H);
}

// ================================================================================ stage 7: arms

// Squared Euclidean distances (voxel units) from every voxel to the nearest voxel where `feature` is
// set (1e20 with none in the grid): the separable lower envelope of parabolas of Felzenszwalb &
// Huttenlocher, "Distance Transforms of Sampled Functions" (Theory of Computing 8, 2012), per axis.
std::vector<float> squaredDistanceTo(const Grid& g, const std::vector<uint8_t>& feature) {
  const float inf = 1e20f;
  std::vector<float> d(feature.size());
  for (size_t i = 0; i < d.size(); ++i) d[i] = feature[i] ? 0.0f : inf;
  const int n[3] = {g.nx, g.ny, g.nz};
  const size_t stride[3] = {1, size_t(g.nx), size_t(g.nx) * size_t(g.ny)};
  const size_t nmax = size_t(std::max({g.nx, g.ny, g.nz}));
  std::vector<float> f(nmax), z(nmax + 1);
  std::vector<int> v(nmax);
  for (int axis = 0; axis < 3; ++axis) {
    const int a1 = (axis + 1) % 3, a2 = (axis + 2) % 3, len = n[axis];
    for (int j = 0; j < n[a2]; ++j)
      for (int i = 0; i < n[a1]; ++i) {
        const size_t base = size_t(i) * stride[a1] + size_t(j) * stride[a2];
        for (int q = 0; q < len; ++q) f[size_t(q)] = d[base + size_t(q) * stride[axis]];
        int k = -1;
        for (int q = 0; q < len; ++q) {
          if (f[size_t(q)] >= inf) continue;
          if (k < 0) { k = 0; v[0] = q; z[0] = -inf; z[1] = inf; continue; }
          while (true) {
            const int p = v[size_t(k)];
            const float s = ((f[size_t(q)] + float(q) * float(q)) - (f[size_t(p)] + float(p) * float(p))) / (2.0f * float(q - p));
            if (s <= z[size_t(k)]) { --k; continue; }
            ++k;
            v[size_t(k)] = q;
            z[size_t(k)] = s;
            z[size_t(k) + 1] = inf;
            break;
          }
        }
        if (k < 0) continue;
        k = 0;
        for (int q = 0; q < len; ++q) {
          while (z[size_t(k) + 1] < float(q)) ++k;
          const float dq = float(q - v[size_t(k)]);
          d[base + size_t(q) * stride[axis]] = dq * dq + f[size_t(v[size_t(k)])];
        }
      }
  }
  return d;
}

// The trunk's own solid: the body opened by a ball of radius `r` voxels (eroded, then dilated back), so
// limbs thinner than the ball (arms, the neck) drop out wherever they lie against the trunk, concavities
// and all; the trunk keeps its shape.
std::vector<uint8_t> openedBody(const Grid& g, const std::vector<uint8_t>& body, float r) {
  std::vector<uint8_t> outside(body.size());
  for (size_t i = 0; i < body.size(); ++i) outside[i] = !body[i];
  const std::vector<float> toOutside = squaredDistanceTo(g, outside);
  std::vector<uint8_t> core(body.size());
  for (size_t i = 0; i < body.size(); ++i) core[i] = body[i] && toOutside[i] > r * r;
  const std::vector<float> toCore = squaredDistanceTo(g, core);
  std::vector<uint8_t> opened(body.size());
  for (size_t i = 0; i < body.size(); ++i) opened[i] = body[i] && toCore[i] <= r * r;
  return opened;
}

// Arms lying against the trunk: the body with the trunk's skin under them taken away (the voxels of the
// opened trunk, ball radius 0.045 H, that touch a voxel outside it, 26-neighbourhood) between 0.30 H and
// 0.72 H (the armpits are above, the hands and the crotch below), and without the legs, so that an arm
// touches the trunk only above the armpit. 0.045 H (7.9 cm for 1.75 m) is wider than an upper arm
// (ANSUR II 2012 biceps circumference 95th percentile, men 39.6 cm: radius 6.3 cm) and narrower than
// the waist (waist depth 5th percentile, women 18.6 cm: half 9.3 cm).
std::vector<uint8_t> armsFreedFromTrunk(const Body& b) {
  const Grid& g = b.g;
  const std::vector<uint8_t> opened = openedBody(g, g.v, 0.045f * b.H / g.h);
  std::vector<uint8_t> out(g.v.size(), 0);
  const int y0 = layerOf(b, 0.30f * b.H), y1 = layerOf(b, 0.72f * b.H);
  for (int z = 0; z < g.nz; ++z)
    for (int y = 0; y < g.ny; ++y)
      for (int x = 0; x < g.nx; ++x) {
        const size_t i = g.idx(x, y, z);
        if (!g.v[i] || b.part[i] == 2 || b.part[i] == 3) continue;
        bool under = false;
        if (opened[i] && y >= y0 && y <= y1)
          for (int dz = -1; dz <= 1 && !under; ++dz)
            for (int dy = -1; dy <= 1 && !under; ++dy)
              for (int dx = -1; dx <= 1 && !under; ++dx) {
                if (!g.in(x + dx, y + dy, z + dz)) continue;
                const size_t j = g.idx(x + dx, y + dy, z + dz);
                under = g.v[j] && !opened[j];
              }
        out[i] = !under;
      }
  return out;
}

// Hands resting against the thighs are one slice component with them, so labelled leg. The thighs
// opened by a ball of 0.02 H (3.5 cm for 1.75 m; a thigh above 0.30 H is wider, a hand 2-3 cm thick) keep
// their shape; what lies outside in blobs of at least 3e-5 H^3 (a third of a hand, 0.4 L for 1.75 m) and
// touches the rest of the body is given back to it (part 1). Returns whether anything was.
bool freeHandsFromThighs(Body* b) {
  const Grid& g = b->g;
  const int y0 = layerOf(*b, 0.30f * b->H), y1 = b->crotchLayer;
  std::vector<uint8_t> legs(g.v.size(), 0);
  for (int z = 0; z < g.nz; ++z)
    for (int y = y0; y < y1; ++y)
      for (int x = 0; x < g.nx; ++x) {
        const size_t i = g.idx(x, y, z);
        legs[i] = b->part[i] == 2 || b->part[i] == 3;
      }
  const std::vector<uint8_t> opened = openedBody(g, legs, 0.02f * b->H / g.h);
  Grid extra = g;
  for (size_t i = 0; i < legs.size(); ++i) extra.v[i] = legs[i] && !opened[i];
  std::vector<size_t> sizes;
  const std::vector<int32_t> lab = components3d(extra, &sizes);
  const double minVoxels = 3e-5 * double(b->H) * b->H * b->H / (double(g.h) * g.h * g.h);
  std::vector<uint8_t> touches(sizes.size(), 0);
  for (int z = 1; z + 1 < g.nz; ++z)
    for (int y = y0; y < y1; ++y)
      for (int x = 1; x + 1 < g.nx; ++x) {
        const int32_t l = lab[g.idx(x, y, z)];
        if (!l) continue;
        const size_t nb[6] = {g.idx(x - 1, y, z), g.idx(x + 1, y, z), g.idx(x, y - 1, z), g.idx(x, y + 1, z),
                              g.idx(x, y, z - 1), g.idx(x, y, z + 1)};
        for (size_t q : nb)
          if (g.v[q] && b->part[q] == 1) touches[size_t(l)] = 1;
      }
  bool any = false;
  for (size_t i = 0; i < lab.size(); ++i)
    if (lab[i] && touches[size_t(lab[i])] && double(sizes[size_t(lab[i])]) >= minVoxels) { b->part[i] = 1; any = true; }
  return any;
}

// ------------------------------------------------------------------------ arms folded across the trunk

// An arm whose hand lies on the trunk or the other arm (folded across the belly, hands clasped) has no
// free fingertip to trace from. Traced from above instead: the arm apart from the trunk (`armOnly`: the
// body outside the trunk's opening, below 0.72 H) is followed by geodesic level sets from its slice just
// below the armpit (0.70-0.72 H, lateral of 0.06 H) down the upper arm, round the elbow and along the
// forearm, until the rings reach the other arm or the hand (their area doubles) or 0.40 H of arm. The
// elbow is the sharpest turn of that centre line (over 45 degrees; straighter arms are traced from the
// hand), at the meeting point of the upper-arm and forearm axes moved 0.0064 H out of the bend as for a
// bent elbow (traceArm); the wrist lies 0.139 H along the forearm axis (the forearm prior of
// wristAndElbow); the shoulder on the upper-arm axis at the height 0.040 H below the top of the shoulders
// (shoulderOnAxis), within 0.11-0.20 H of the elbow; the hanging-arm rules refine it (placeHangingShoulders).
// The rings of a folded arm from its slice just below the armpit (see traceFoldedArm).
struct FoldedRings {
  ArmRings rings;                 // centres and areas
  std::vector<size_t> voxels;     // the seed's, then each ring's
  std::vector<size_t> ringStart;  // per ring: its first voxel in `voxels`
};

bool foldedRings(const Body& b, const std::vector<uint8_t>& armOnly, int side, glm::vec3 chestCentre, FoldedRings* fr) {
  const Grid& g = b.g;
  const float H = b.H;
  const size_t sz = size_t(g.nx) * size_t(g.ny);
  std::vector<size_t> seed;
  for (int y = layerOf(b, 0.70f * H); y <= layerOf(b, 0.72f * H); ++y)
    for (int z = 0; z < g.nz; ++z)
      for (int x = 0; x < g.nx; ++x) {
        const size_t q = g.idx(x, y, z);
        if (armOnly[q] && float(side) * (g.centre(x, y, z).x - chestCentre.x) > 0.06f * H) seed.push_back(q);
      }
  if (seed.size() < 4) return false;
  const std::vector<float> dt = geodesic(g, armOnly, seed, 0.45f * H);
  fr->voxels = seed;
  std::vector<uint8_t> mark(g.v.size(), 0);
  for (size_t q : seed) mark[q] = 1;
  std::vector<size_t> prev(seed), ring;
  std::vector<float>& area = fr->rings.area;
  for (int k = 1; float(k) * g.h < 0.40f * H; ++k) {
    growRing(g, armOnly, dt, 0.45f * H, k, prev, &mark, &ring);
    if (ring.empty()) break;
    glm::vec3 c(0);
    for (size_t q : ring) c += g.centre(int(q % size_t(g.nx)), int((q / size_t(g.nx)) % size_t(g.ny)), int(q / sz));
    c /= float(ring.size());
    if (area.size() > size_t(0.15f * H / g.h)) {
      std::vector<float> recent(area.end() - long(std::min<size_t>(area.size(), size_t(0.06f * H / g.h))), area.end());
      std::sort(recent.begin(), recent.end());
      if (float(ring.size()) > 2.0f * recent[recent.size() / 2]) break;
    }
    fr->rings.cen.push_back(c);
    area.push_back(float(ring.size()));
    fr->ringStart.push_back(fr->voxels.size());
    fr->voxels.insert(fr->voxels.end(), ring.begin(), ring.end());
    prev = ring;
  }
  return fr->rings.cen.size() >= size_t(0.15f * H / g.h);
}

// A folded arm's elbow corner on its centre line: where the line leaves the upper arm's (fitted 0.01-0.05
// H below the seed) by 0.025 H, then the point farthest from the chord from the seed to 0.08 H past that
// departure. The upper-arm axis (toward the shoulder) and forearm axis either side; false for a bend
// under 45 degrees or a forearm not crossing toward the other side.
struct FoldedAxes { float sCorner = 0; glm::vec3 cu{0}, du{0}, cf{0}, df{0}; };

bool foldedAxes(const CentreLine& L, float H, int side, FoldedAxes* ax) {
  const size_t n = L.n();
  glm::vec3 cu, du;
  if (!L.lineThrough(0.01f * H, 0.05f * H, &cu, &du)) return false;
  float sDepart = -1;
  for (size_t i = 0; i < n && sDepart < 0; ++i) {
    const glm::vec3 d = L.sm[i] - cu;
    if (L.arc[i] > 0.05f * H && glm::length(d - du * glm::dot(d, du)) > 0.025f * H) sDepart = L.arc[i];
  }
  if (sDepart < 0 || sDepart > 0.18f * H) return false;
  const float sEnd = std::min(L.arc[n - 1], sDepart + 0.08f * H);
  const glm::vec3 p0 = L.atArc(0), chord = glm::normalize(L.atArc(sEnd) - p0);
  float far = -1;
  ax->sCorner = sDepart;
  for (size_t i = 0; i < n && L.arc[i] <= sEnd; ++i) {
    const glm::vec3 d = L.sm[i] - p0;
    const float dist = glm::length(d - chord * glm::dot(d, chord));
    if (dist > far) { far = dist; ax->sCorner = L.arc[i]; }
  }
  if (!L.lineThrough(0.0f, ax->sCorner - 0.02f * H, &ax->cu, &ax->du) ||
      !L.lineThrough(ax->sCorner + 0.02f * H, std::min(L.arc[n - 1], ax->sCorner + 0.10f * H), &ax->cf, &ax->df))
    return false;
  const float bend = std::acos(std::clamp(glm::dot(ax->du, ax->df), -1.0f, 1.0f)) * 57.2957795f;
  ax->du = -ax->du;  // toward the shoulder (the centre line runs down the arm)
  return bend >= 45.0f && float(side) * ax->df.x <= -0.5f;
}

ArmResult traceFoldedArm(const Body& b, const std::vector<uint8_t>& armOnly, int side, glm::vec3 chestCentre,
                         const std::vector<float>& topAt) {
  ArmResult r;
  const float H = b.H;
  FoldedRings fr;
  if (!foldedRings(b, armOnly, side, chestCentre, &fr)) return r;
  const CentreLine L = centreLineOf(fr.rings, b.g, H);
  FoldedAxes ax;
  if (!foldedAxes(L, H, side, &ax)) return r;
  const glm::vec3 w = ax.cu - ax.cf;
  const float bb = glm::dot(ax.du, ax.df), dd = glm::dot(ax.du, w), ee = glm::dot(ax.df, w), den = 1 - bb * bb;
  if (den < 1e-4f) return r;
  const float t1 = (bb * ee - dd) / den, t2 = (ee - bb * dd) / den;
  const glm::vec3 meet = 0.5f * ((ax.cu + ax.du * t1) + (ax.cf + ax.df * t2));
  glm::vec3 bendN = ax.df - ax.du * glm::dot(ax.df, ax.du);
  bendN = glm::length(bendN) > 1e-3f ? glm::normalize(bendN) : glm::vec3(0);
  r.elbow = meet - 0.0064f * H * bendN;
  r.wrist = r.elbow + 0.139f * H * ax.df;
  r.tip = r.wrist + 0.10f * H * ax.df;
  const float shoulderTop = shoulderTopAt(b, topAt, chestCentre.x);
  const float t = ax.du.y > 0.3f ? (shoulderTop - 0.040f * H - r.elbow.y) / ax.du.y : 0.157f * H;
  r.shoulder = r.elbow + ax.du * std::clamp(t, 0.11f * H, 0.20f * H) + H * glm::vec3(0.0007f * float(side), 0.001f, 0.0025f);
  r.junction = L.sm[0];
  r.abductionDeg = std::acos(std::clamp(glm::dot(-ax.du, glm::vec3(0, -1, 0)), -1.0f, 1.0f)) * 57.2957795f;
  r.upperArmSeen = ax.sCorner / H;
  // The arm's voxels: the rings up to the hand (0.20 H past the elbow); beyond, they may be the other arm.
  size_t keep = fr.voxels.size();
  for (size_t i = 0; i < fr.ringStart.size() && i < L.n(); ++i)
    if (L.arc[i] > ax.sCorner + 0.20f * H) { keep = fr.ringStart[i]; break; }
  fr.voxels.resize(keep);
  r.voxels = std::move(fr.voxels);
  r.ok = true;
  return r;
}

// The body outside the trunk's opening (ball 0.045 H, as armsFreedFromTrunk), off the legs, between the
// crotch and 0.72 H: the arms (and slivers) wherever they lie on the trunk.
std::vector<uint8_t> armsApartFromTrunk(const Body& b) {
  const Grid& g = b.g;
  const std::vector<uint8_t> opened = openedBody(g, g.v, 0.045f * b.H / g.h);
  std::vector<uint8_t> out(g.v.size(), 0);
  const int y0 = b.crotchLayer, y1 = layerOf(b, 0.72f * b.H);
  for (int z = 0; z < g.nz; ++z)
    for (int y = y0; y <= y1; ++y)
      for (int x = 0; x < g.nx; ++x) {
        const size_t i = g.idx(x, y, z);
        out[i] = g.v[i] && !opened[i] && b.part[i] != 2 && b.part[i] != 3;
      }
  return out;
}

// The body eroded by one voxel (6-neighbourhood).
std::vector<uint8_t> erode(const Grid& g, const std::vector<uint8_t>& in) {
  std::vector<uint8_t> o(in.size(), 0);
  for (int z = 1; z + 1 < g.nz; ++z)
    for (int y = 1; y + 1 < g.ny; ++y)
      for (int x = 1; x + 1 < g.nx; ++x) {
        const size_t i = g.idx(x, y, z);
        o[i] = in[i] && in[i - 1] && in[i + 1] && in[g.idx(x, y - 1, z)] && in[g.idx(x, y + 1, z)] &&
               in[g.idx(x, y, z - 1)] && in[g.idx(x, y, z + 1)];
      }
  return o;
}

// Cuts one side (sgn) of slice component l at its front-view concavity: walking in from the lateral edge,
// up the arm's lobe, down to the contact, up into the trunk; the thinnest column (3 voxels wide, so that
// no diagonal step crosses) is cleared when the lobe is arm-sized.
void cutLobe(const Body& b, int y, int l, const std::vector<int>& thick, int sgn, std::vector<uint8_t>* cut) {
  const Grid& g = b.g;
  const float H = b.H;
  const Comp2& c = b.layers[size_t(y)][size_t(l)];
  const int w = c.umax - c.umin + 1;
  const int start = sgn > 0 ? w - 1 : 0;
  int lobeMax = 0, minT = 1 << 30, minAt = -1;
  for (int k = 0; k < w && float(k) * g.h <= 0.12f * H; ++k) {
    const int i = start - sgn * k;
    const int t = thick[size_t(i)];
    if (minAt < 0 && float(t) * 1.4f + 1 > float(lobeMax)) { lobeMax = std::max(lobeMax, t); continue; }
    if (minAt < 0 || t < minT) { minT = t; minAt = i; continue; }
    if (float(t) >= 1.4f * float(minT) + 1) {
      const float lobe = float(std::abs(minAt - start)) * g.h;
      if (lobe >= 0.015f * H && float(minT) * g.h < 0.06f * H)
        for (int dx = -1; dx <= 1; ++dx) {
          const int x = c.umin + minAt + dx;
          for (int z = c.vmin; z <= c.vmax; ++z)
            if (x >= 0 && x < g.nx && b.layerLab[g.idx(x, y, z)] == l) (*cut)[g.idx(x, y, z)] = 0;
        }
      return;
    }
  }
}

// Arms pressed to the trunk (arms-down): in the front view of each horizontal slice the contact is a
// concavity, the thinnest column between the arm's lobe and the trunk. Cutting the slice there separates
// the arm. Only the outermost lobe of each side of a slice component is cut. A last resort: the arm's
// rings near the contact are distorted, so the result carries a warning.
std::vector<uint8_t> cutArmContacts(const Body& b, const std::vector<uint8_t>& mask) {
  const Grid& g = b.g;
  std::vector<uint8_t> cut = mask;
  std::vector<int> thick;
  for (int y = layerOf(b, 0.30f * b.H); y <= layerOf(b, 0.80f * b.H); ++y) {
    const auto& cs = b.layers[size_t(y)];
    for (size_t l = 1; l < cs.size(); ++l) {
      const Comp2& c = cs[l];
      const int w = c.umax - c.umin + 1;
      if (w < 4) continue;
      thick.assign(size_t(w), 0);
      for (int z = c.vmin; z <= c.vmax; ++z)
        for (int x = c.umin; x <= c.umax; ++x)
          if (b.layerLab[g.idx(x, y, z)] == int(l)) ++thick[size_t(x - c.umin)];
      for (int sgn = -1; sgn <= 1; sgn += 2) cutLobe(b, y, int(l), thick, sgn, &cut);
    }
  }
  return cut;
}

// Traces both arms. Where an arm touches the trunk through a thin contact, eroding the body by 1 or 2
// voxels breaks it; failing that, the concavity cut, then the cut body eroded by 1. *armsCut: a cut was
// needed (the joints are less sure).
// The masks of the trace levels, made when first needed.
struct ArmMasks {
  std::vector<uint8_t> full, eroded[2], freed, cut, apart;
  bool handsFreed = false;
};

// One arm, level after level until one sees 0.07 H of the upper arm (else the trace that saw most):
// 0 the body; 6 the folded-arm trace; 1, 2 the body eroded by 1 and 2 voxels (thin contacts broken);
// 3 the arms freed from the trunk's skin under them; 4, 5 the concavity cut, then eroded by 1. Hands
// on the thighs are given back to the arms before level 1 (then level 0 again). *level: the one kept.
ArmResult traceOneArm(Body* b, ArmMasks* m, int side, glm::vec3 chestC, const std::vector<float>& topAt, int* level) {
  const int sgn = side == 0 ? 1 : -1;
  ArmResult best;
  static const int kOrder[] = {0, 6, 1, 2, 3, 4, 5};
  for (int lv : kOrder) {
    if (lv == 1 && !m->handsFreed) {
      m->handsFreed = true;
      if (freeHandsFromThighs(b)) {
        ArmResult a = traceArm(*b, m->full, nullptr, true, sgn, chestC, topAt);
        if (a.ok && (!best.ok || a.upperArmSeen > best.upperArmSeen)) { best = std::move(a); *level = 0; }
        if (best.ok && best.upperArmSeen >= 0.07f) break;
      }
    }
    const std::vector<uint8_t>* m2 = nullptr;
    if (lv == 1 || lv == 2) {
      if (m->eroded[lv - 1].empty()) m->eroded[lv - 1] = erode(b->g, lv == 1 ? m->full : m->eroded[0]);
      m2 = &m->eroded[lv - 1];
    } else if (lv == 3) {
      if (m->freed.empty()) m->freed = armsFreedFromTrunk(*b);
      m2 = &m->freed;
    } else if (lv == 4 || lv == 5) {
      if (m->cut.empty()) m->cut = cutArmContacts(*b, m->full);
      if (lv == 5) m->cut = erode(b->g, m->cut);
      m2 = &m->cut;
    } else if (lv == 6 && m->apart.empty()) {
      m->apart = armsApartFromTrunk(*b);
    }
    ArmResult a = lv == 6 ? traceFoldedArm(*b, m->apart, sgn, chestC, topAt) : traceArm(*b, m->full, m2, lv != 3, sgn, chestC, topAt);
    if (!a.ok || (best.ok && a.upperArmSeen <= best.upperArmSeen)) continue;
    best = std::move(a);
    *level = lv;
    if (best.upperArmSeen >= 0.07f || lv == 6) break;
  }
  return best;
}

// Arms folded across the trunk: each hand rests on the other arm, whose trace it spoils. Each arm is
// traced again without the voxels within 0.035 H (a hand's half-width) of the other's hand (its wrist to
// 0.10 H beyond); twice, so that the trace the other hand spoiled improves in turn.
void refineFoldedArms(const Body& b, const std::vector<uint8_t>& apart, glm::vec3 chestC, const std::vector<float>& topAt,
                      ArmResult arms[2]) {
  const Grid& g = b.g;
  const float r = 0.035f * b.H;
  for (int pass = 0; pass < 2; ++pass)
    for (int side = 0; side < 2; ++side) {
      const ArmResult& o = arms[1 - side];
      const glm::vec3 a = o.wrist, d = o.tip - o.wrist;
      const float len2 = std::max(glm::dot(d, d), 1e-12f);
      std::vector<uint8_t> mask = apart;
      for (size_t i = 0; i < mask.size(); ++i) {
        if (!mask[i]) continue;
        const glm::vec3 p = g.centre(int(i % size_t(g.nx)), int((i / size_t(g.nx)) % size_t(g.ny)), int(i / (size_t(g.nx) * g.ny)));
        const float t = std::clamp(glm::dot(p - a, d) / len2, 0.0f, 1.0f);
        if (glm::length(p - (a + d * t)) < r) mask[i] = 0;
      }
      ArmResult again = traceFoldedArm(b, mask, side == 0 ? 1 : -1, chestC, topAt);
      if (again.ok) arms[side] = std::move(again);
    }
}

// Traces both arms (traceOneArm); folded arms refined together. *armsCut: the concavity cut was needed,
// *folded: an arm was traced from above (the joints are less sure either way).
Status traceArms(Body* b, const std::vector<float>& topAt, glm::vec3 chestC, ArmResult arms[2], bool* armsCut,
                 bool* folded) {
  ArmMasks m;
  m.full.assign(b->g.v.begin(), b->g.v.end());
  int level[2] = {0, 0};
  for (int side = 0; side < 2; ++side) {
    arms[side] = traceOneArm(b, &m, side, chestC, topAt, &level[side]);
    if (!arms[side].ok)
      return invalid(std::string("cannot trace the ") + (side == 0 ? "left" : "right") +
                     " arm (arms pressed to the body, or not a standing person)");
  }
  if (level[0] == 6 && level[1] == 6) {
    refineFoldedArms(*b, m.apart, chestC, topAt, arms);
    // Folded arms give no second cue: traces that disagree with a body's symmetry are refused.
    const float H = b->H;
    const glm::vec3 sl = arms[0].shoulder, sr = arms[1].shoulder;
    const float ul = glm::length(sl - arms[0].elbow), ur = glm::length(sr - arms[1].elbow);
    if (std::fabs((sl.x - chestC.x) + (sr.x - chestC.x)) > 0.03f * H || std::fabs(sl.y - sr.y) > 0.03f * H ||
        std::min(ul, ur) < 0.12f * H || std::max(ul, ur) > 0.20f * H)
      return invalid("the arms are folded across the trunk and cannot be told apart: rig a scan with the arms free");
  }
  *armsCut = level[0] == 4 || level[0] == 5 || level[1] == 4 || level[1] == 5;
  *folded = level[0] == 6 || level[1] == 6;
  for (int side = 0; side < 2; ++side)
    for (size_t q : arms[side].voxels) b->part[q] = uint8_t(4 + side);
  return Status::success();
}

// How much the trunk cues below are trusted at an arm abduction: arms 30-60 degrees from the body, faded
// out by 20 and 75 degrees (the armpit moves with the pose).
float abductionFade(float abd) {
  return smoothstep01((abd - 20.0f) / 10.0f) * (1.0f - smoothstep01((abd - 60.0f) / 15.0f));
}

// Arms hanging by the trunk (under 15 degrees from it, faded out by 25): the upper arm's centre line is
// short and bent by the contact there, so the shoulder follows the trunk instead: its depth as in the A
// pose (below), and its lateral place 0.0288 H inside the body's outline at its height (the deltoid over
// the humeral head: sd 0.0037 H against 0.0100 H for the arm axis, on 9 bodies of the body model standing
// with the arms 3 and 10 degrees out; none of them test bodies). These 9 training bodies (the calibrated
// body model, sex / stature / mass): women 1.56 m 55 kg, 1.62 m 75 kg, 1.70 m 62 kg, 1.74 m 88 kg; men
// 1.68 m 65 kg, 1.72 m 95 kg, 1.80 m 75 kg, 1.84 m 100 kg, 1.92 m 90 kg.
float hangingWeight(float abductionDeg) { return 1.0f - smoothstep01((abductionDeg - 15.0f) / 10.0f); }

void placeHangingShoulders(const Body& b, float mid, ArmResult arms[2]) {
  const Grid& g = b.g;
  for (int side = 0; side < 2; ++side) {
    ArmResult& a = arms[side];
    const float w = hangingWeight(a.abductionDeg);
    if (!(w > 0)) continue;
    const float sgn = side == 0 ? 1.0f : -1.0f;
    const int y = layerOf(b, a.shoulder.y);
    float outline = -1e30f;
    for (int z = 0; z < g.nz; ++z)
      for (int x = 0; x < g.nx; ++x)
        if (g.v[g.idx(x, y, z)]) outline = std::max(outline, sgn * (g.origin.x + g.h * (float(x) + 0.5f)));
    const float x = sgn * (outline - 0.0288f * b.H);
    if (sgn * (x - mid) > 0.05f * b.H) a.shoulder.x += w * (x - a.shoulder.x);
  }
}

// Shoulder height and depth refined on the trunk (training bodies, A pose): height 0.3205 of the way from
// the shoulders' silhouette top (0.09 H either side of the midline) down to the armpit junction, less
// 0.0204 H (3.8 mm against 4.7 mm); depth 0.4478 of the way from the back of the trunk 0.03 H below the
// joint to its front 0.02 H above it, plus 0.018 H (4.5 mm against 7.1 mm).
void refineShoulderHeightAndDepth(const Body& b, const std::vector<float>& topAt, float mid, ArmResult arms[2]) {
  const Grid& g = b.g;
  const float H = b.H;
  const float shoulderTop = shoulderTopAt(b, topAt, mid);
  for (int side = 0; side < 2; ++side) {
    ArmResult& a = arms[side];
    const float wAbd = abductionFade(a.abductionDeg);
    const float y = shoulderTop + 0.3205f * (a.junction.y - shoulderTop) - 0.0204f * H;
    const int yb = layerOf(b, a.shoulder.y - 0.03f * H), yf = layerOf(b, a.shoulder.y + 0.02f * H);
    const int tb = b.trunk[size_t(yb)], tf = b.trunk[size_t(yf)];
    a.shoulder.y += wAbd * (y - a.shoulder.y);
    if (tb && tf) {
      const float back = g.origin.z + g.h * float(b.layers[size_t(yb)][size_t(tb)].vmin);
      const float front = g.origin.z + g.h * float(b.layers[size_t(yf)][size_t(tf)].vmax + 1);
      const float wDepth = std::max(wAbd, hangingWeight(a.abductionDeg));
      a.shoulder.z += wDepth * (back + 0.4478f * (front - back) + 0.018f * H - a.shoulder.z);
    }
  }
}

// Shoulder spacing: the mean of the arm-axis estimate and 1.1695 x the armpit junction's distance from
// the midline less 0.2683 x the chest's half-width 0.08 H below the shoulders (training bodies, A pose:
// 3.3 mm against 5.7 mm for the axes alone), faded with the abduction as above.
void refineShoulderSpacing(const Body& b, float mid, ArmResult arms[2]) {
  const float H = b.H;
  const float sy = 0.5f * (arms[0].shoulder.y + arms[1].shoulder.y);
  const int yc = layerOf(b, sy - 0.08f * H);
  const int tc = b.trunk[size_t(yc)];
  if (!tc) return;
  const Comp2& c = b.layers[size_t(yc)][size_t(tc)];
  const float halfChest = 0.5f * b.g.h * float(c.umax - c.umin + 1);
  for (int side = 0; side < 2; ++side) {
    ArmResult& a = arms[side];
    const float sgn = side == 0 ? 1.0f : -1.0f;
    const float wAbd = abductionFade(a.abductionDeg);
    const float halfJ = 1.1695f * sgn * (a.junction.x - mid) - 0.2683f * halfChest;
    const float halfA = sgn * (a.shoulder.x - mid);
    // The two cues scatter by ~0.006 H on MakeHuman bodies; a larger disagreement means the armpit is not
    // shaped like theirs, and the axis estimate stands.
    const float agree = 1.0f - smoothstep01((std::fabs(halfJ - halfA) - 0.008f * H) / (0.004f * H));
    a.shoulder.x = mid + sgn * (halfA + 0.5f * wAbd * agree * (halfJ - halfA));
  }
}

void placeArms(const ArmResult arms[2], JointPositions* J, ScanRigInfo* info) {
  (*J)[jointIndex(Joint::LShoulder)] = arms[0].shoulder;
  (*J)[jointIndex(Joint::LElbow)] = arms[0].elbow;
  (*J)[jointIndex(Joint::LWrist)] = arms[0].wrist;
  (*J)[jointIndex(Joint::RShoulder)] = arms[1].shoulder;
  (*J)[jointIndex(Joint::RElbow)] = arms[1].elbow;
  (*J)[jointIndex(Joint::RWrist)] = arms[1].wrist;
  for (int side = 0; side < 2; ++side) info->armAbductionDeg[side] = arms[side].abductionDeg;
  const float abd = 0.5f * (arms[0].abductionDeg + arms[1].abductionDeg);
  info->pose = abd > 67.5f ? ScanPose::T : abd > 25.0f ? ScanPose::A : ScanPose::ArmsDown;
}

// ===================================================================== stage 8: skin weights and labels

using DenseWeights = std::array<float, kJointCount>;

// What the per-vertex weight rules read: the joints (avatar frame), the voxel parts and a few heights.
struct WeightContext {
  const Body* b = nullptr;
  const JointPositions* J = nullptr;
  glm::vec3 tip[2]{};      // fingertips, avatar frame
  float H = 0, blend = 0;
  float neckY = 0, headY = 0, chestY = 0, pelvisY = 0, midPelvisX = 0, lTrunk = 0, neckRadius = 0;
  glm::vec2 neckAxis{0};
  glm::vec3 jp(Joint j) const { return (*J)[jointIndex(j)]; }
};

WeightContext weightContext(const Body& b, const NeckInfo& nk, const JointPositions& J, const ArmResult arms[2],
                            glm::vec3 shift, float blend) {
  WeightContext c;
  c.b = &b;
  c.J = &J;
  for (int s = 0; s < 2; ++s) c.tip[s] = arms[s].tip + shift;
  c.H = b.H;
  c.blend = blend;
  c.neckY = c.jp(Joint::Neck).y;
  c.headY = c.jp(Joint::Head).y;
  c.chestY = c.jp(Joint::Chest).y;
  c.pelvisY = c.jp(Joint::Pelvis).y;
  c.midPelvisX = c.jp(Joint::Pelvis).x;
  c.neckAxis = nk.centre + glm::vec2(shift.x, shift.z);
  c.neckRadius = std::sqrt(nk.area / 3.14159265f) * b.g.h;
  c.lTrunk = c.neckY - c.pelvisY;
  return c;
}

// Blend weight of the child bone at a point `d` past the joint (d < 0 before it), half-width `hw`.
float crossBlend(float d, float hw) { return smoothstep01(0.5f + 0.5f * d / std::max(hw, 1e-4f)); }

// The trunk's share `s` of a vertex spread over pelvis, chest, neck and head by height (the trunk is rigid
// in the seated pose, so these blends only need to be smooth).
void addTrunk(const WeightContext& c, const glm::vec3& p, float s, DenseWeights* wv) {
  auto put = [&](Joint j0, Joint j1, float t) {
    (*wv)[size_t(jointIndex(j0))] += s * (1 - t);
    (*wv)[size_t(jointIndex(j1))] += s * t;
  };
  const float H = c.H;
  const bool jaw = p.y >= c.neckY + 0.02f * H &&
                   glm::length(glm::vec2(p.x - c.neckAxis.x, p.z - c.neckAxis.y)) > 1.3f * c.neckRadius;
  if (jaw || p.y > 0.5f * (c.neckY + c.headY)) put(Joint::Neck, Joint::Head, jaw ? 1.0f : crossBlend(p.y - c.headY, 0.02f * H));
  else if (p.y > 0.5f * (c.chestY + c.neckY)) put(Joint::Chest, Joint::Neck, crossBlend(p.y - c.neckY, 0.02f * H));
  else put(Joint::Pelvis, Joint::Chest, crossBlend(p.y - c.chestY, c.blend * c.lTrunk * 0.5f));
}

// The voxel part at or next to a surface vertex (the nearest labelled voxel within 2 voxels), with the
// fallbacks: below the crotch a leg by side, above it the trunk.
int vertexPart(const WeightContext& c, const glm::vec3& p) {
  const Body& b = *c.b;
  const Grid& g = b.g;
  const glm::ivec3 cell = g.cell(p);
  int part = 0;
  float bestD = 1e30f;
  for (int dz = -2; dz <= 2; ++dz)
    for (int dy = -2; dy <= 2; ++dy)
      for (int dx = -2; dx <= 2; ++dx) {
        if (!g.in(cell.x + dx, cell.y + dy, cell.z + dz)) continue;
        const size_t id = g.idx(cell.x + dx, cell.y + dy, cell.z + dz);
        if (!b.part[id]) continue;
        const glm::vec3 q = g.centre(cell.x + dx, cell.y + dy, cell.z + dz);
        const float d = glm::dot(q - p, q - p);
        if (d < bestD) { bestD = d; part = b.part[id]; }
      }
  if (part == 0 || (part == 1 && p.y < b.crotchY)) part = p.y < b.crotchY ? (p.x > c.midPelvisX ? 2 : 3) : 1;
  return part;
}

// The trunk around the shoulder (the deltoid cap, the top of the shoulder, the armpit's chest wall): the
// upper arm's share by the lateral offset dx from the joint, a boundary that leans medially with height dy
// and laterally with depth |dz| (fraction of H): smoothstep(0.5 + 0.5 (dx - c) / w), c = -0.0068 -
// 0.0345 dy + 0.0334 |dz|, w = 0.0511 + 0.507 dy (fitted like the blends above on the trunk within 0.18 m
// of the joint and above 0.06 H below it; RMS 0.09); fading out from 0.06 to 0.09 H below the joint
// (MakeHuman's chest wall under the armpit) and from 0.08 to 0.11 H away from it (the fitted region).
// Above the joint (the top of the shoulder, where the biacromial breadth is measured) a fit on that
// region alone (dy 0-0.05 H; RMS 0.07): c = -0.0348 + 0.4505 dy + 0.7853 |dz|, w = 0.0802 + 0.165 dy.
float shoulderShareOfTrunk(const glm::vec3& p, const glm::vec3& S, bool left, float H) {
  const glm::vec3 r = (p - S) / H;
  const float dx = r.x * (left ? 1.0f : -1.0f);
  const float below = smoothstep01(0.5f + 0.5f * (dx - (-0.0068f - 0.0345f * r.y + 0.0334f * std::fabs(r.z))) /
                                               std::max(0.0511f + 0.507f * r.y, 0.01f));
  const float above = smoothstep01(0.5f + 0.5f * (dx - (-0.0348f + 0.4505f * r.y + 0.7853f * std::fabs(r.z))) /
                                               std::max(0.0802f + 0.165f * r.y, 0.01f));
  const float t = std::clamp((r.y + 0.01f) / 0.01f, 0.0f, 1.0f);
  return (below + (above - below) * t) * (1.0f - smoothstep01((-r.y - 0.06f) / 0.03f)) *
         (1.0f - smoothstep01((glm::length(r) - 0.08f) / 0.03f));
}

// Arm chain: chest -> shoulder -> elbow -> wrist. Trunk vertices take the shoulder's share only near the
// upper-arm axis (the deltoid and the top of the shoulder).
void armWeights(const WeightContext& c, const glm::vec3& p, int part, DenseWeights* wv) {
  const bool left = part == 4 || (part == 1 && p.x > c.midPelvisX);
  const glm::vec3 S = c.jp(left ? Joint::LShoulder : Joint::RShoulder), E = c.jp(left ? Joint::LElbow : Joint::RElbow),
                  W = c.jp(left ? Joint::LWrist : Joint::RWrist), T = c.tip[left ? 0 : 1];
  float rad = 0;
  float wS = blendAcross(kShoulderBlend, p, S, E, left, c.H, &rad);
  float wE = 0, wW = 0;
  if (part >= 4) {
    wE = blendAcross(kElbowBlend, p, E, W, left, c.H, nullptr);
    wW = crossBlend(glm::dot(p - W, glm::normalize(T - W)), c.blend * std::min(glm::length(W - E), glm::length(T - W)));
  } else {
    wS = shoulderShareOfTrunk(p, S, left, c.H);
  }
  addTrunk(c, p, 1 - wS, wv);
  (*wv)[size_t(jointIndex(left ? Joint::LShoulder : Joint::RShoulder))] += wS * (1 - wE);
  (*wv)[size_t(jointIndex(left ? Joint::LElbow : Joint::RElbow))] += wS * wE * (1 - wW);
  (*wv)[size_t(jointIndex(left ? Joint::LWrist : Joint::RWrist))] += wS * wE * wW;
}

// Leg chain: pelvis -> hip -> knee -> ankle -> toe; trunk vertices below the chest joint take the hip's
// share (the buttocks, the groin).
void legWeights(const WeightContext& c, const glm::vec3& p, int part, DenseWeights* wv) {
  const bool left = part == 2 || (part == 1 && p.x > c.midPelvisX);
  const Joint jh = left ? Joint::LHip : Joint::RHip, jk = left ? Joint::LKnee : Joint::RKnee,
              ja = left ? Joint::LAnkle : Joint::RAnkle, jt = left ? Joint::LToe : Joint::RToe;
  const glm::vec3 Hh = c.jp(jh), K = c.jp(jk), A = c.jp(ja), T = c.jp(jt);
  const float H = c.H;
  const float wH = blendAcross(kHipBlend, p, Hh, K, left, H, nullptr);
  float wK = 0, wA = 0, wT = 0;
  if (part == 2 || part == 3) {
    wK = blendAcross(kKneeBlend, p, K, A, left, H, nullptr);
    const float ls = glm::length(A - K);
    if (p.y < A.y || (p.y < A.y + 0.015f * H && p.z > A.z + 0.02f * H)) {
      wA = 1;
      wT = crossBlend(p.z - T.z, 0.02f * H);
    } else if (p.y < 0.5f * (A.y + K.y)) {
      wA = crossBlend(A.y - p.y, c.blend * 0.5f * ls);
    }
  }
  addTrunk(c, p, 1 - wH, wv);
  (*wv)[size_t(jointIndex(jh))] += wH * (1 - wK);
  (*wv)[size_t(jointIndex(jk))] += wH * wK * (1 - wA);
  (*wv)[size_t(jointIndex(ja))] += wH * wK * wA * (1 - wT);
  (*wv)[size_t(jointIndex(jt))] += wH * wK * wA * wT;
}

std::vector<DenseWeights> chainWeights(const WeightContext& c, const std::vector<glm::vec3>& P) {
  std::vector<DenseWeights> w(P.size());
  for (size_t v = 0; v < P.size(); ++v) {
    const glm::vec3 p = P[v];
    w[v].fill(0);
    const int part = vertexPart(c, p);
    if (part >= 4 || (part == 1 && p.y > c.chestY)) armWeights(c, p, part, &w[v]);
    else legWeights(c, p, part, &w[v]);
  }
  return w;
}

// Smooths the weights over the surface (Jacobi averaging with the edge neighbours) so the seams between
// the chains (trunk / thigh at the groin and the midline, trunk / arm at the armpit) blend too. The
// iteration count makes the diffusion length ~kSeamDiffusion H whatever the mesh resolution.
void smoothWeights(const std::vector<glm::vec3>& P, const std::vector<uint32_t>& indices, float H,
                   std::vector<DenseWeights>* w) {
  const size_t nv = P.size();
  std::vector<std::vector<uint32_t>> nbr(nv);
  double edgeSum = 0;
  size_t edgeN = 0;
  for (size_t t = 0; t + 2 < indices.size(); t += 3)
    for (int c = 0; c < 3; ++c) {
      const uint32_t i = indices[t + size_t(c)], j = indices[t + size_t((c + 1) % 3)];
      if (i == j) continue;
      nbr[i].push_back(j);
      nbr[j].push_back(i);
      edgeSum += glm::length(P[i] - P[j]);
      ++edgeN;
    }
  for (auto& n : nbr) {
    std::sort(n.begin(), n.end());
    n.erase(std::unique(n.begin(), n.end()), n.end());
  }
  const float e = edgeN ? float(edgeSum / double(edgeN)) : 0.01f * H;
  const float ratio = kSeamDiffusion * H / std::max(e, 1e-6f);
  const int iters = std::clamp(int(2 * ratio * ratio), 0, 40);
  std::vector<DenseWeights> w2(nv);
  for (int it = 0; it < iters; ++it) {
    for (size_t v = 0; v < nv; ++v) {
      DenseWeights acc = (*w)[v];
      for (uint32_t q : nbr[v])
        for (int j = 0; j < kJointCount; ++j) acc[size_t(j)] += (*w)[q][size_t(j)];
      const float inv = 1.0f / float(1 + nbr[v].size());
      for (int j = 0; j < kJointCount; ++j) w2[v][size_t(j)] = acc[size_t(j)] * inv;
    }
    std::swap(*w, w2);
  }
}

// The label from the dominant joint (as the body model labels its vertices, tools/build_body_pack.py):
// limbs, neck and head by that joint; thigh-dominated vertices behind the hip joint and above the gluteal
// fold (0.2 of the thigh below the hip) are buttocks; the rigid trunk is chest (in front of the spine) or
// back above the chest joint, buttocks behind the spine below the top of the buttocks (0.042 H above the
// hip joints, MakeHuman's lowest lumbar joint), waist otherwise.
struct LabelRules {
  const JointPositions* J = nullptr;
  float chestY = 0, glutealFold = 0, buttockTop = 0;
  glm::vec3 jp(Joint j) const { return (*J)[jointIndex(j)]; }
  float spineZ(float y) const {
    const glm::vec3 pv = jp(Joint::Pelvis), ch = jp(Joint::Chest), nk = jp(Joint::Neck);
    if (y <= pv.y) return pv.z;
    if (y <= ch.y) return pv.z + (ch.z - pv.z) * (y - pv.y) / std::max(ch.y - pv.y, 1e-6f);
    if (y <= nk.y) return ch.z + (nk.z - ch.z) * (y - ch.y) / std::max(nk.y - ch.y, 1e-6f);
    return nk.z;
  }
  BodyPart label(Joint dom, const glm::vec3& p) const {
    switch (dom) {
      case Joint::Head: return BodyPart::Head;
      case Joint::Neck: return BodyPart::Neck;
      case Joint::LShoulder: case Joint::RShoulder: return BodyPart::UpperArms;
      case Joint::LElbow: case Joint::RElbow: return BodyPart::Forearms;
      case Joint::LWrist: case Joint::RWrist: return BodyPart::Hands;
      case Joint::LKnee: case Joint::RKnee: return BodyPart::Legs;
      case Joint::LAnkle: case Joint::RAnkle: case Joint::LToe: case Joint::RToe: return BodyPart::Feet;
      case Joint::LHip: case Joint::RHip: {
        const glm::vec3 hp = jp(dom);
        const bool behind = p.z < hp.z - 0.15f * std::fabs(p.x - hp.x);
        return behind && p.y > glutealFold ? BodyPart::Buttocks : BodyPart::Thighs;
      }
      default:
        if (p.y >= chestY) return p.z >= spineZ(p.y) ? BodyPart::Chest : BodyPart::Back;
        if (p.y >= buttockTop || p.z >= spineZ(p.y)) return BodyPart::Waist;
        return BodyPart::Buttocks;
    }
  }
};

LabelRules labelRules(const JointPositions& J, float H) {
  LabelRules r;
  r.J = &J;
  const float hipYm = 0.5f * (r.jp(Joint::LHip).y + r.jp(Joint::RHip).y);
  const float thighLen = hipYm - 0.5f * (r.jp(Joint::LKnee).y + r.jp(Joint::RKnee).y);
  r.chestY = r.jp(Joint::Chest).y;
  r.glutealFold = hipYm - 0.2f * thighLen;
  r.buttockTop = hipYm + 0.042f * H;
  return r;
}

// The 4 largest weights, normalised, and the label of each vertex.
void writeSkinAndLabels(const std::vector<DenseWeights>& w, const std::vector<glm::vec3>& P, float H, Avatar* a) {
  const size_t nv = P.size();
  a->skin.joints.assign(nv, {0, 0, 0, 0});
  a->skin.weights.assign(nv, {1, 0, 0, 0});
  a->vertexParts.assign(nv, BodyPart::Chest);
  const LabelRules rules = labelRules(a->joints, H);
  for (size_t v = 0; v < nv; ++v) {
    std::array<int, kJointCount> ord;
    for (int j = 0; j < kJointCount; ++j) ord[size_t(j)] = j;
    std::partial_sort(ord.begin(), ord.begin() + 4, ord.end(),
                      [&](int x, int y) { return w[v][size_t(x)] > w[v][size_t(y)]; });
    float sum = 0;
    for (int k = 0; k < 4; ++k) sum += w[v][size_t(ord[size_t(k)])];
    for (int k = 0; k < 4; ++k) {
      const float wk = sum > 0 ? w[v][size_t(ord[size_t(k)])] / sum : (k == 0 ? 1.0f : 0.0f);
      a->skin.joints[v][size_t(k)] = wk > 0 ? uint8_t(ord[size_t(k)]) : 0;
      a->skin.weights[v][size_t(k)] = wk;
    }
    a->vertexParts[v] = rules.label(jointAt(ord[0]), P[v]);
  }
}

// Stages 2-5 with the body's height in the file (`fileHeight`, 0: the body's bounding box).
Status analyseBody(const TriangleMesh& scan, const ScanRigOptions& options, const CoarseModel& cm, const UpAxisChoice& up,
                   float fileHeight, ScanFrame* f, Body* b, NeckInfo* nk, ScanRigInfo* info) {
  *f = ScanFrame{};
  *b = Body{};
  *nk = NeckInfo{};
  Status s = placeInFrame(scan, options, cm, canonicalRotation(cm, up), fileHeight, f, info);
  if (!s.ok()) return s;
  buildBody(scan, *f, options.voxelFraction, b);
  s = segmentLegsAndTrunk(b);
  if (!s.ok()) return s;
  return findNeck(*b, nk);
}

// Stages 0-5 of a scan: its body's surface (open layers left out), the avatar frame, the voxel body, the
// legs, crotch, trunk and neck; again at the skull's height when a hat stands above it (the stature is
// the floor to the crown).
struct ScanBody {
  TriangleMesh withoutLayers;         // the file less its open layers, when it has some
  const TriangleMesh* mesh = nullptr;  // the body's surface: the file or withoutLayers
  size_t layers = 0, layerTriangles = 0, debrisShells = 0;
  ScanFrame f;
  Body b;
  NeckInfo nk;
  float skullTop = -1;                // under headwear: the skull's top (avatar frame), else < 0
};

Status analyseScan(const TriangleMesh& file, const ScanRigOptions& options, ScanBody* sb, ScanRigInfo* info) {
  const std::vector<uint32_t> kept = bodyTriangles(file, &sb->layers, &sb->layerTriangles);
  if (sb->layers) sb->withoutLayers = compacted(file, kept);
  sb->mesh = sb->layers ? &sb->withoutLayers : &file;
  CoarseModel cm;
  Status s = buildCoarseModel(*sb->mesh, &cm);
  if (!s.ok()) return s;
  UpAxisChoice up;
  s = chooseUpAxis(cm, options.up, &up);
  if (!s.ok()) return s;
  if (cm.order.size() > 1) {  // (after the two-people check)
    std::vector<uint32_t> body = bodyShellTriangles(*sb->mesh, cm, &sb->debrisShells);
    if (sb->debrisShells) {
      sb->withoutLayers = compacted(*sb->mesh, body);
      sb->mesh = &sb->withoutLayers;
      cm = CoarseModel{};
      s = buildCoarseModel(*sb->mesh, &cm);
      if (!s.ok()) return s;
    }
  }
  info->upAxis = char('x' + up.axis);
  info->upSign = up.sign;
  s = analyseBody(*sb->mesh, options, cm, up, 0, &sb->f, &sb->b, &sb->nk, info);
  if (!s.ok()) return s;
  sb->skullTop = skullTopUnderHeadwear(sb->b);
  if (sb->skullTop > 0) return analyseBody(*sb->mesh, options, cm, up, sb->skullTop / sb->f.scale, &sb->f, &sb->b, &sb->nk, info);
  return Status::success();
}

// Stages 6-7: legs, pelvis and chest, the neck and head on the shoulders' silhouette, then the arms, traced
// from the fingertips (or from above when folded); shoulders refined on the trunk unless the arms had to
// be cut free; hips and chest again where the arms lie against the trunk.
struct ScanJoints {
  JointPositions J{};
  ArmResult arms[2];
  bool armsCut = false, folded = false;
};

Status placeJoints(ScanBody* sb, ScanJoints* sj, ScanRigInfo* info) {
  Body& b = sb->b;
  const NeckInfo& nk = sb->nk;
  JointPositions& J = sj->J;
  J[jointIndex(Joint::Neck)] = glm::vec3(nk.centre.x, nk.neckY0, neckDepth(b, nk));
  J[jointIndex(Joint::Head)] = glm::vec3(nk.centre.x, nk.headY0, b.trunkZ(nk.headY0 - 0.01f * b.H, kHeadZ));
  placeLegsAndPelvis(b, &J);
  placeChest(b, &J);
  const glm::vec3 chestC = J[jointIndex(Joint::Chest)];
  const std::vector<float> topAt = silhouetteTop(b);
  refineNeckAndHead(b, nk, topAt, &J);
  Status s = traceArms(&b, topAt, chestC, sj->arms, &sj->armsCut, &sj->folded);
  if (!s.ok()) return s;
  if (!sj->armsCut) {
    refineShoulderHeightAndDepth(b, topAt, chestC.x, sj->arms);
    refineShoulderSpacing(b, chestC.x, sj->arms);
    placeHangingShoulders(b, chestC.x, sj->arms);
  }
  if (markArmsOnTrunk(&b)) {
    placeLegsAndPelvis(b, &J);
    placeChest(b, &J);
  }
  placeArms(sj->arms, &J, info);
  return Status::success();
}

// The warnings of a rigged scan.
std::vector<std::string> scanWarnings(const ScanBody& sb, const ScanJoints& sj) {
  std::vector<std::string> w;
  if (sj.armsCut) w.push_back("the arms touch the trunk: the shoulder and elbow joints may be several cm off");
  if (sj.folded) w.push_back("the arms are folded across the trunk: the arm joints may be several cm off");
  if (sb.skullTop > 0)
    w.push_back("headwear above the head: the stature is taken to the skull's top, estimated from the head's breadth");
  if (sb.layers)
    w.push_back("left out " + std::to_string(sb.layers) + " open surface(s) beside the closed body (clothing or helper " +
                "layers, " + std::to_string(sb.layerTriangles) + " triangles)");
  if (sb.debrisShells) w.push_back("left out " + std::to_string(sb.debrisShells) + " piece(s) apart from the body");
  return w;
}

// Stage 8 and the avatar: centred on the feet (x = z = 0 at the ankles' mid-point), skin weights along
// the chains smoothed over the surface, labels from the dominant joint, and the file-to-avatar transform.
void writeAvatar(ScanBody* sb, ScanJoints* sj, const ScanRigOptions& options, Avatar* out, ScanRigInfo* info) {
  JointPositions& J = sj->J;
  const glm::vec3 feet = 0.5f * (J[jointIndex(Joint::LAnkle)] + J[jointIndex(Joint::RAnkle)]);
  const glm::vec3 shift(-feet.x, 0, -feet.z);
  for (glm::vec3& p : sb->f.P) p += shift;
  for (glm::vec3& j : J) j += shift;
  sb->b.g.origin += shift;
  Avatar a;
  a.source = AvatarSource::Scan;
  a.mesh.positions = sb->f.P;
  a.mesh.indices = sb->mesh->indices;
  a.joints = J;
  a.anthropometry.stature_m = sb->b.H;
  a.warnings = scanWarnings(*sb, *sj);
  std::vector<DenseWeights> w = chainWeights(weightContext(sb->b, sb->nk, J, sj->arms, shift, options.weightBlend), sb->f.P);
  smoothWeights(sb->f.P, sb->mesh->indices, sb->b.H, &w);
  writeSkinAndLabels(w, sb->f.P, sb->b.H, &a);
  // avatar = R (file - c0) scale + t  =>  fileOrigin = c0 - R^T t / scale.
  info->rotation = sb->f.R;
  info->scale = sb->f.scale;
  info->fileOrigin = sb->f.c0 - glm::transpose(sb->f.R) * (sb->f.floorShift + shift) / sb->f.scale;
  *out = std::move(a);
}

}  // namespace

// ===================================================================================== the driver

Status rigScan(const TriangleMesh& file, const ScanRigOptions& options, Avatar* out, ScanRigInfo* infoOut) {
  if (!out) return invalid("no output avatar");
  Status s = checkScanInput(file, options);
  if (!s.ok()) return s;
  ScanRigInfo info;
  ScanBody sb;
  s = analyseScan(file, options, &sb, &info);  // 0-5
  if (!s.ok()) return s;
  ScanJoints sj;
  s = placeJoints(&sb, &sj, &info);  // 6-7
  if (!s.ok()) return s;
  writeAvatar(&sb, &sj, options, out, &info);  // 8
  if (infoOut) *infoOut = info;
  return Status::success();
}

}  // namespace chairfit
