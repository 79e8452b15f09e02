// Shape builder: closed triangle meshes from cross-sections swept along an axis. A sweep takes a
// closed ring in a local (u, v) plane at each station t along the axis, maps (u, v, t) into the world
// with a placement function, joins consecutive rings with quads and closes both ends with flat caps.
// On top of it: rounded-rectangle and superellipse cross-sections, rounded slabs and straight tubes
// with tapering profiles and mitred or rounded ends. Every mesh it returns is closed and wound
// counter-clockwise seen from outside (glTF). Used by the chair generator (chair_generator.cpp).
#pragma once
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <functional>
#include <vector>

#include <glm/glm.hpp>

#include "chairfit/core/mesh.h"

namespace chairfit {

// Tessellation density (makeTess scales it by a detail factor).
struct Tess {
  float edge = 0.04f;  // target edge length on flat faces (m)
  int arc = 4;         // segments per quarter round of a radius >= 1 cm
  int circle = 16;     // segments around a round tube (a multiple of 4)

  // Segments per quarter round of `radius`: `arc`, halved (at least 2) below 1 cm.
  int arcFor(float radius) const { return radius >= 0.01f ? arc : std::max(2, arc / 2); }
  // Spans of at most about `edge` covering `length` (at least 1).
  int spans(float length) const { return std::max(1, int(std::ceil(length / edge - 1e-3f))); }
};

// The default density scaled by `detail` (1: the defaults above; 2: edges half as long, twice the segments).
Tess makeTess(float detail);

// A rounded-rectangle cross-section: half sizes a (along u) and b (along v), corner radius c <= min(a, b).
// a == b == c is a circle.
struct Profile {
  float a = 0, b = 0, c = 0;
};

// A circle of radius r as a Profile.
Profile roundProfile(float r);

// A closed cross-section, counter-clockwise in (u, v).
using Ring = std::vector<glm::vec2>;

// Point counts of a rounded-rectangle ring; fixed for a whole sweep so consecutive rings match.
// A ring has 4 * arc + 2 * nu + 2 * nv points.
struct RingLayout {
  int arc = 4;  // segments per corner
  int nu = 0;   // segments along each straight edge parallel to u (0: the corners meet)
  int nv = 0;   // segments along each straight edge parallel to v
};

// The layout for profile p at density `tess` (a circle gets tess.circle points).
RingLayout layoutFor(const Profile& p, const Tess& tess);

// The ring of profile p shrunk by `inset` on every side (the corner radius shrinks with it), with the
// point counts of `l`. It starts at (a, b - c) and runs counter-clockwise.
Ring roundedRect(const Profile& p, float inset, const RingLayout& l);

// Superellipse |u/a|^e + |v/b|^e = 1 with n points (n a multiple of 4: points on both axes), starting
// at (a, 0), counter-clockwise. exponent 2 is an ellipse; larger exponents are squarer.
Ring superellipse(float a, float b, float exponent, int n);

using SectionFn = std::function<Ring(float t, float inset)>;         // cross-section at t, shrunk by inset
using PlaceFn = std::function<glm::vec3(float u, float v, float t)>;  // local (u, v, t) to world

// Where a sweep places its rings along the axis.
struct SweepSpec {
  float t0 = 0, t1 = 1;          // extent along the sweep axis
  float round0 = 0, round1 = 0;  // rounding radius of each end (<= the section's corner radius)
  float maxStep = 1e9f;          // largest spacing of the stations between the rounded ends
  std::vector<float> keys;       // extra stations (e.g. where a bump peaks)
};

// Turns the whole mesh inside out when its signed volume is negative (e.g. a placement mirrored it).
void orientOutward(TriangleMesh* m);

// A closed solid swept along t: rings from `section` (all with the same point count), mapped by
// `place`, both ends capped flat. A rounded end follows a quarter circle of its radius, its last ring
// inset by 0.9 of the radius. Wound outward whatever the handedness of `place`.
TriangleMesh sweep(const SweepSpec& spec, const SectionFn& section, const PlaceFn& place, const Tess& tess);

// A sweep of one rounded-rectangle profile, p0 at spec.t0 blending linearly to p1 at spec.t1.
TriangleMesh sweepProfile(const SweepSpec& spec, const Profile& p0, const Profile& p1, const PlaceFn& place,
                          const Tess& tess);

// A straight tube from a to b with profile pa at a and pb at b; the profile's u axis points along
// uHint (made perpendicular to the tube). An end is cut by the plane through it with normal `cut`
// (zero: square to the tube) or rounded by `round` (round tubes only).
struct Tube {
  glm::vec3 a{0}, b{0};           // centres of the two ends
  Profile pa, pb;                 // cross-sections at a and b
  glm::vec3 uHint{0, 1, 0};       // direction of the profiles' u axis (half size a)
  glm::vec3 cutA{0}, cutB{0};     // normals of the end cuts (zero: square ends)
  float roundA = 0, roundB = 0;   // rounding radius of each end
};

// The closed mesh of a tube (one sweep, stations only at the ends and in their roundings).
TriangleMesh tube(const Tube& tb, const Tess& tess);

// A tube from a to b with a round profile tapering from radius ra to rb, square unrounded ends.
Tube roundTube(const glm::vec3& a, const glm::vec3& b, float ra, float rb);

// A rounded box swept along world z over [zBack, zFront], laterally [x0, x1]. Its top follows top(z)
// and its bottom bottom(z): the upper half keeps its shape, the lower half stretches to the bottom.
// Vertical front, rear and side faces; all edges rounded with `radius`.
TriangleMesh slab(float x0, float x1, float zBack, float zFront, const std::function<float(float)>& top,
                  const std::function<float(float)>& bottom, float radius, const Tess& tess);

// Normal of the mitre plane where a path a -> b turns towards c (the mean of the two directions).
glm::vec3 mitreNormal(const glm::vec3& a, const glm::vec3& b, const glm::vec3& c);

// Point at height y on the line through a and b (a.y != b.y).
glm::vec3 atHeight(const glm::vec3& a, const glm::vec3& b, float y);

}  // namespace chairfit
