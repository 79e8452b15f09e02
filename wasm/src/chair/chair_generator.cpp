// Parametric chair generator: labelled chair meshes from the seven design parameters of the paper
// (Sec 5.1, Fig 5). The furniture geometry is our own, built with the shape builder (shape_builder.h):
// rounded slabs and swept rounded-rectangle or superellipse cross-sections (seats, cushions, backs with
// a lumbar bump, arms) and tubes with mitred ends (legs, posts, base). This file holds the chair kinds:
// the chair frame derived from a design, the shared part builders, the kinds, names, validation and
// JSON. Conventions: chair_generator.h.
#include "chairfit/chair/chair_generator.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>

#include "chairfit/chair/shape_builder.h"

namespace chairfit {
namespace {

constexpr float kPi = 3.14159265358979f;
constexpr float kDegToRad = kPi / 180.0f;

bool isHardMaterial(const std::string& m) { return m == "wood" || m == "plastic" || m == "metal"; }

// ---------------------------------------------------------------------------------------------
// Chair frame: the seat plane, the seats, the SRP and the back line, derived from the design.

struct ChairFrame {
  ChairDesign d;
  Tess tess;                // seat, back and arm surfaces
  Tess coarse;              // hidden or plain frame parts (plinths, frames, aprons)
  float tanA = 0;          // seat slope
  float cosR = 1, sinR = 0;  // back recline from vertical
  glm::vec3 up{0, 1, 0};   // back line direction (up and back)
  glm::vec3 fwd{0, 0, 1};  // forward normal of the back line
  float zFront = 0, zRear = 0;
  float innerWidth = 0;     // clear width between the arms (all seats and creases)
  std::vector<float> seatX;  // lateral centre of each seat
  bool hasBack = false, hasLumbar = false, armLeft = false, armRight = false;
  float sTop = 0;           // back line length from the SRP to the top of the front face
  float srpY = 0;
  float sa = 0, sL = 0, sb = 0;  // lumbar bump: start, peak and end along the back line

  explicit ChairFrame(const ChairDesign& design) : d(design), tess(makeTess(design.detail)), coarse(tess) {
    coarse.edge *= 3;
    tanA = std::tan(d.seatAngle_deg * kDegToRad);
    const float r = backReclineDeg() * kDegToRad;
    cosR = std::cos(r);
    sinR = std::sin(r);
    up = {0, cosR, -sinR};
    fwd = {0, sinR, cosR};
    zFront = 0.5f * d.seatDepth_m;
    zRear = -0.5f * d.seatDepth_m;
    const int n = d.seatCount;
    const bool cushions = d.kind == ChairKind::Sofa2 || d.kind == ChairKind::Sofa3;
    const float gap = cushions ? d.cushionGap_m : 0.0f;
    innerWidth = n * d.seatWidth_m + (n - 1) * gap;
    for (int i = 0; i < n; ++i) seatX.push_back(-0.5f * innerWidth + (i + 0.5f) * d.seatWidth_m + i * gap);
    hasBack = d.backrestTop_m > 0;
    hasLumbar = hasBack && d.lumbarHeight_m > 0;
    armLeft = d.armrestHeight_m > 0;
    armRight = armLeft && d.armSides == 2;
    srpY = seatTop(zRear);
    // The highest point of a back piece whose top end is rounded with radius re is
    // sTop cos r + re (1 - cos r - sin r) above the SRP (see backPiece).
    const float re = topRadius();
    sTop = (d.backrestTop_m - re * (1 - cosR - sinR)) / cosR;
    if (hasLumbar) {
      const float a = d.lumbarDepth_m;
      const float L = d.lumbarHeight_m;
      const float half = std::min({0.07f, L - 0.02f, d.backrestTop_m - 0.04f - L}) / cosR;
      sL = (L - a * sinR) / cosR;
      sa = sL - half;
      sb = sL + half;
    }
  }

  float backReclineDeg() const { return d.seatToBackAngle_deg - 90.0f + d.seatAngle_deg; }
  // Rounding of the top edge of every back piece that reaches the top (sTop depends on it).
  float topRadius() const { return isHardMaterial(d.backMaterial) ? 0.008f : 0.02f; }
  float seatTop(float z) const { return d.seatHeight_m - (zFront - z) * tanA; }
  float seatBottom(float z) const { return seatTop(z) - d.cushionThickness_m; }
  glm::vec3 seatNormal() const { return glm::normalize(glm::vec3(0, 1, -tanA)); }
  float armTop() const { return srpY + d.armrestHeight_m; }
  // Horizontal forward offset of the back's front face at x (plan curvature): none in the middle
  // 60% of the width, rising quadratically to backWrap_m at the sides.
  float wrap(float x) const {
    const float q = std::max(0.0f, std::fabs(2 * x / innerWidth) - 0.6f) / 0.4f;
    return d.backWrap_m * q * q;
  }
  // Lumbar bump along the forward normal at arc length s on the back line: a raised cosine.
  float bump(float s) const {
    if (!hasLumbar || s <= sa || s >= sb) return 0;
    return d.lumbarDepth_m * 0.5f * (1 + std::cos(kPi * (s - sL) / (sb - sL)));
  }
  // A point of the back: lateral x, `depth` along the forward normal (<= 0 behind the front face),
  // arc length s along the back line.
  glm::vec3 backPoint(float x, float depth, float s) const {
    return glm::vec3(x, srpY, zRear + wrap(x)) + s * up + (bump(s) + depth) * fwd;
  }
  // Arc length along the back line where the line (at `depth`) reaches height y.
  float sAtHeight(float y, float depth) const { return (y - srpY - depth * sinR) / cosR; }
};

// Collects components into the GeneratedChair.
class Assembler {
 public:
  explicit Assembler(GeneratedChair* out) : out_(out) {}
  void add(const std::string& name, Part part, const std::string& material, const TriangleMesh& m) {
    GeneratedComponent c;
    c.name = name;
    c.part = part;
    c.firstTriangle = uint32_t(out_->mesh.mesh.triangleCount());
    c.triangleCount = uint32_t(m.triangleCount());
    c.material = material;
    out_->mesh.mesh.append(m);
    out_->mesh.triangleParts.insert(out_->mesh.triangleParts.end(), m.triangleCount(), part);
    out_->components.push_back(c);
  }

 private:
  GeneratedChair* out_;
};

const char* sideName(float x) { return x > 0 ? "left" : "right"; }

// ---------------------------------------------------------------------------------------------
// Part builders shared by the kinds.

// One piece of the backrest between arc lengths s0 and s1 on the back line: its front face on the
// back line (plus the lumbar bump), `frontOffset` ahead of it (negative: behind).
struct BackPiece {
  float xc = 0;
  float width0 = 0.4f, width1 = 0.4f;  // width at s0 and s1
  float widthBulge = 0;                // extra width at mid-height
  float s0 = 0, s1 = 0.4f;
  float thick = 0.02f;
  float corner = 0.006f;               // corner radius of the cross-section
  float round0 = 0.006f, round1 = 0.006f;
  float frontOffset = 0;
  float pillow = 0;                    // > 0: superellipse cross-section with this exponent
  bool coarse = false;                 // tessellate like a plain frame part
  bool flatBottom = false;             // cut the bottom end by the horizontal plane through the front face at s0
};

TriangleMesh backPiece(const ChairFrame& f, const BackPiece& p) {
  const Tess& tess = p.coarse ? f.coarse : f.tess;
  SweepSpec spec;
  spec.t0 = p.s0;
  spec.t1 = p.s1;
  spec.round0 = p.round0;
  spec.round1 = p.round1;
  spec.maxStep = tess.edge;
  if (f.hasLumbar) spec.keys = {f.sa, f.sL, f.sb};
  const float half = 0.5f * p.thick;
  auto width = [&](float s) {
    const float q = (s - p.s0) / (p.s1 - p.s0);
    return p.width0 + (p.width1 - p.width0) * q + p.widthBulge * std::sin(kPi * q);
  };
  const float wMax = std::max(p.width0, p.width1) + p.widthBulge;
  const RingLayout layout = layoutFor({0.5f * wMax, half, p.corner}, tess);
  const int n = 4 * std::max(2 * tess.arc, tess.spans(0.5f * wMax + half));
  SectionFn section = [&](float s, float inset) {
    const float a = 0.5f * width(s);
    if (p.pillow > 0) return superellipse(a - inset, half - inset, p.pillow, n);
    return roundedRect({a, half, p.corner}, inset, layout);
  };
  // A flat bottom shifts points behind the front face up the line, fading out towards the top.
  // Below the SRP (s < 0) the piece goes straight down instead of following the line forward.
  const float lean = p.flatBottom ? f.sinR / f.cosR : 0.0f;
  if (p.s0 < 0) spec.keys.push_back(0.0f);
  return sweep(spec, section,
               [&](float u, float v, float s) {
                 const float depth = v - half + p.frontOffset;
                 const float sl = s - depth * lean * (p.s1 - s) / (p.s1 - p.s0);
                 glm::vec3 q = f.backPoint(p.xc + u, depth, sl);
                 if (sl < 0) q.z += sl * f.sinR;
                 return q;
               },
               tess);
}

// A seat pan piece following the seat plane: laterally [x0, x1], from zBack to zFront.
TriangleMesh seatSlab(const ChairFrame& f, float x0, float x1, float zBack, float zFront, float radius) {
  return slab(x0, x1, zBack, zFront, [&](float z) { return f.seatTop(z); }, [&](float z) { return f.seatBottom(z); },
              radius, f.tess);
}

// Edge radius of the seat pan: soft cushions get up to 2 cm, hard boards a few mm.
float seatRadius(const ChairFrame& f) {
  const float t = f.d.cushionThickness_m;
  return isHardMaterial(f.d.material) ? std::min(0.008f, 0.3f * t) : std::min(0.02f, 0.3f * t);
}

// The seat of a single-pan chair: a board or cushion, or seatSlats slats, spanning x0..x1.
void addSeatPan(Assembler& out, const ChairFrame& f, float x0, float x1) {
  const float r = seatRadius(f);
  const int n = f.d.seatSlats;
  if (n < 2) {
    out.add(isHardMaterial(f.d.material) ? "seat_board" : "seat_cushion_1", Part::Seat, f.d.material,
            seatSlab(f, x0, x1, f.zRear, f.zFront, r));
    return;
  }
  const float gap = 0.012f;
  const float depth = (f.d.seatDepth_m - (n - 1) * gap) / n;
  for (int i = 0; i < n; ++i) {
    const float zf = f.zFront - i * (depth + gap);
    out.add("seat_slat_" + std::to_string(i + 1), Part::Seat, f.d.material, seatSlab(f, x0, x1, zf - depth, zf, r));
  }
}

// Centre line of a framed back's post at lateral x, `depth` behind the back line (along its forward
// normal): from the height of the SRP (where the rear leg joins it) to arc length topS.
struct PostLine {
  glm::vec3 bottom{0}, top{0};
};

PostLine postLine(const ChairFrame& f, float x, float depth, float topS) {
  const glm::vec3 base(x, f.srpY, f.zRear + f.wrap(x));
  return {base + f.sAtHeight(f.srpY, depth) * f.up + depth * f.fwd, base + topS * f.up + depth * f.fwd};
}

// The filling of a framed back between its outermost posts (style, slats, panel), front face on the back line.
void addFramedBackFill(Assembler& out, const ChairFrame& f, float halfSpan, bool upholstered) {
  const std::string& mat = f.d.backMaterial;
  const float sTop = f.sTop;
  BackPiece p;  // pieces reaching the top are rounded with f.topRadius() (<= their corner radius)
  p.width0 = p.width1 = 2 * halfSpan;
  p.round1 = f.topRadius();
  if (upholstered || f.d.backStyle == BackStyle::Solid) {
    p.s0 = 0.04f / f.cosR;
    p.s1 = sTop;
    p.thick = upholstered ? 0.07f : 0.018f;
    p.corner = upholstered ? 0.025f : 0.008f;
    p.round0 = upholstered ? 0.02f : 0.006f;
    out.add("back_panel", Part::Back, mat, backPiece(f, p));
    return;
  }
  // Top rail, then slats.
  p.s0 = sTop - 0.08f;
  p.s1 = sTop;
  p.thick = 0.022f;
  p.corner = 0.008f;
  p.round0 = 0.006f;
  out.add("back_top_rail", Part::Back, mat, backPiece(f, p));
  const int n = f.d.backSlats;
  if (f.d.backStyle == BackStyle::HorizontalSlats) {
    const float lo = 0.06f, hi = sTop - 0.08f - 0.03f, h = std::min(0.05f, 0.6f * (hi - lo) / n);
    for (int k = 0; k < n; ++k) {
      BackPiece s = p;
      const float c = lo + (k + 0.5f) * (hi - lo) / n;
      s.s0 = c - 0.5f * h;
      s.s1 = c + 0.5f * h;
      s.thick = 0.016f;
      s.corner = s.round0 = s.round1 = 0.006f;
      out.add("back_slat_" + std::to_string(k + 1), Part::Back, mat, backPiece(f, s));
    }
    return;
  }
  BackPiece rail = p;
  rail.s0 = 0.04f;
  rail.s1 = 0.10f;
  out.add("back_bottom_rail", Part::Back, mat, backPiece(f, rail));
  const float spacing = 2 * halfSpan / float(n + 1);
  for (int k = 0; k < n; ++k) {
    BackPiece s;
    s.xc = -halfSpan + (k + 1) * spacing;
    s.width0 = s.width1 = std::min(0.05f, 0.7f * spacing);
    s.s0 = 0.09f;
    s.s1 = sTop - 0.07f;
    s.thick = 0.014f;
    s.corner = s.round0 = s.round1 = 0.005f;
    out.add("back_slat_" + std::to_string(k + 1), Part::Back, mat, backPiece(f, s));
  }
}

// ---------------------------------------------------------------------------------------------
// Legged chairs: dining, child, lounge and bench share one frame of legs, aprons, posts and rails.

struct LeggedStyle {
  Profile legTop, legFoot;      // leg cross-sections at the top and at the floor
  float inset = 0.03f;          // leg centres inside the seat edges
  float sideSplay = 0, frontSplay = 0, rearSplay = 0.03f;  // foot offsets outward
  float apronHeight = 0.06f;    // 0: no aprons
  float stretcherY = 0;         // > 0: side stretchers at this height
  bool longStretcher = false;   // a stretcher along X between the end frames (benches)
  float postRadius = 0.016f;
  float armWidth = 0.07f;
  bool upholsteredBack = false;
};

// A leg from the floor (foot) to `top`, the top cut by the plane with normal `topCut`.
TriangleMesh leg(const ChairFrame& f, const LeggedStyle& s, const glm::vec3& foot, const glm::vec3& top,
                 const glm::vec3& topCut) {
  Tube t;
  t.a = foot;
  t.b = top;
  t.pa = s.legFoot;
  t.pb = s.legTop;
  t.uHint = {1, 0, 0};
  t.cutA = {0, 1, 0};
  t.cutB = topCut;
  return tube(t, f.tess);
}

// The legs of a legged chair, front and rear per column along X (a rear leg runs into its back post),
// and where each meets the seat and the floor.
struct LegColumns {
  std::vector<float> xs;
  float zF = 0, zR = 0, armX = 0, postDepth = 0;
  std::vector<glm::vec3> frontTops, rearTops, frontFeet, rearFeet;
};

LegColumns addLegs(Assembler& out, const ChairFrame& f, const LeggedStyle& s) {
  const ChairDesign& d = f.d;
  const std::string& frame = d.frameMaterial;
  const float W = f.innerWidth;
  LegColumns c;
  // Leg columns along X: the outer ones move out beside the seat on a side with an arm.
  std::vector<float>& xs = c.xs;
  xs = {-(0.5f * W - s.inset), 0.5f * W - s.inset};
  if (W > 1.5f) xs.insert(xs.begin() + 1, 0.0f);
  const float armX = c.armX = 0.5f * W + 0.5f * s.armWidth;
  if (f.armRight) xs.front() = -armX;
  if (f.armLeft) xs.back() = armX;
  const float zF = c.zF = f.zFront - s.inset;
  const float zR = c.zR = f.zRear + s.inset;
  const float postDepth = c.postDepth = s.upholsteredBack ? -0.035f : -(s.postRadius + 0.002f);
  const float postTopS = f.sTop - (s.upholsteredBack ? 0.03f : 0.01f);

  auto& frontTops = c.frontTops;
  auto& rearTops = c.rearTops;
  auto& frontFeet = c.frontFeet;
  auto& rearFeet = c.rearFeet;
  for (size_t i = 0; i < xs.size(); ++i) {
    const float x = xs[i];
    const float sx = x > 0 ? 1.0f : (x < 0 ? -1.0f : 0.0f);
    const bool besideArm = std::fabs(x) > 0.5f * W;
    const std::string col = xs.size() == 3 && i == 1 ? "middle" : sideName(x);
    // Front leg: up to the seat bottom, or to the seat top where an arm post continues it.
    const glm::vec3 fTop(x, besideArm ? f.seatTop(zF) : f.seatBottom(zF), zF);
    const glm::vec3 fFoot(x + sx * s.sideSplay, 0, zF + s.frontSplay);
    const glm::vec3 topCut = besideArm ? glm::vec3(0, 1, 0) : f.seatNormal();
    out.add("leg_front_" + col, Part::Other, frame, leg(f, s, fFoot, fTop, topCut));
    frontTops.push_back(fTop);
    frontFeet.push_back(fFoot);
    // Rear leg: into the back post when there is a back, else up to the seat like the front legs.
    if (f.hasBack) {
      const PostLine p = postLine(f, x, postDepth, postTopS);
      const glm::vec3 rFoot(x + sx * s.sideSplay, 0, p.bottom.z - s.rearSplay);
      const glm::vec3 mitre = mitreNormal(rFoot, p.bottom, p.top);
      out.add("leg_rear_" + col, Part::Other, frame, leg(f, s, rFoot, p.bottom, mitre));
      Tube pt = roundTube(p.bottom, p.top, s.postRadius, s.postRadius * 0.9f);
      pt.cutA = mitre;
      pt.roundB = 0.005f;
      out.add("back_post_" + col, Part::Back, d.backMaterial, tube(pt, f.tess));
      rearTops.push_back(p.bottom);
      rearFeet.push_back(rFoot);
    } else {
      const glm::vec3 rTop(x, besideArm ? f.seatTop(zR) : f.seatBottom(zR), zR);
      const glm::vec3 rFoot(x + sx * s.sideSplay, 0, zR - s.rearSplay);
      out.add("leg_rear_" + col, Part::Other, frame, leg(f, s, rFoot, rTop, topCut));
      rearTops.push_back(rTop);
      rearFeet.push_back(rFoot);
    }
  }
  return c;
}

// Aprons under the seat (front and back along X, sides along the seat slope) and stretchers between the legs.
void addApronsAndStretchers(Assembler& out, const ChairFrame& f, const LeggedStyle& s, const LegColumns& c) {
  const std::string& frame = f.d.frameMaterial;
  const std::vector<float>& xs = c.xs;
  const float zF = c.zF;
  const auto& frontTops = c.frontTops;
  const auto& rearTops = c.rearTops;
  const auto& frontFeet = c.frontFeet;
  const auto& rearFeet = c.rearFeet;
  if (s.apronHeight > 0) {
    const float h = s.apronHeight;
    auto apron = [&](const std::string& name, glm::vec3 a, glm::vec3 b) {
      Tube tb;
      tb.a = a;
      tb.b = b;
      tb.pa = tb.pb = {0.5f * h, 0.01f, 0.004f};
      tb.uHint = {0, 1, 0};
      out.add(name, Part::Other, frame, tube(tb, f.coarse));
    };
    const float xa = std::fabs(xs.back()), zRa = rearTops.back().z;
    const float yF = f.seatBottom(zF) - 0.5f * h, yR = f.seatBottom(zRa) - 0.5f * h;
    apron("apron_front", {-xa, yF, zF}, {xa, yF, zF});
    apron("apron_back", {-xa, yR, zRa}, {xa, yR, zRa});
    for (float x : {xs.front(), xs.back()})
      apron(std::string("apron_") + sideName(x), {x, yF, zF}, {x, yR, zRa});
  }
  // Stretchers between the legs.
  auto stretcher = [&](const std::string& name, const glm::vec3& a, const glm::vec3& b) {
    out.add(name, Part::Other, frame, tube(roundTube(a, b, 0.009f, 0.009f), f.tess));
  };
  if (s.stretcherY > 0) {
    for (size_t i = 0; i < xs.size(); ++i) {
      const glm::vec3 a = atHeight(frontFeet[i], frontTops[i], s.stretcherY);
      const glm::vec3 b = atHeight(rearFeet[i], rearTops[i], s.stretcherY);
      stretcher("stretcher_" + std::string(xs.size() == 3 && i == 1 ? "middle" : sideName(xs[i])), a, b);
    }
  }
  if (s.longStretcher) {
    const float y = 0.12f;
    auto mid = [&](size_t i) { return 0.5f * (atHeight(frontFeet[i], frontTops[i], y) + atHeight(rearFeet[i], rearTops[i], y)); };
    stretcher("stretcher_long", mid(0), mid(xs.size() - 1));
  }
}

// Arms: a rail on a front post above the front leg, its rear end in the back post (or on a rear post).
void addLeggedArms(Assembler& out, const ChairFrame& f, const LeggedStyle& s, const LegColumns& c) {
  const std::string& frame = f.d.frameMaterial;
  const float armX = c.armX, zF = c.zF, zR = c.zR, postDepth = c.postDepth;
  for (float sx : {1.0f, -1.0f}) {
    if (!(sx > 0 ? f.armLeft : f.armRight)) continue;
    const float x = sx * armX, y = f.armTop();
    const float zBackEnd = f.hasBack ? f.backPoint(x, postDepth, f.sAtHeight(y, postDepth)).z : f.zRear + s.inset - 0.03f;
    out.add(std::string("armrest_") + sideName(sx), Part::Arm, frame,
            slab(x - 0.5f * s.armWidth, x + 0.5f * s.armWidth, zBackEnd, f.zFront + 0.02f, [y](float) { return y; },
                 [y](float) { return y - 0.025f; }, 0.008f, f.tess));
    out.add(std::string("arm_post_front_") + sideName(sx), Part::Arm, frame,
            tube(roundTube({x, f.seatTop(zF), zF}, {x, y - 0.01f, zF}, 0.015f, 0.013f), f.tess));
    if (!f.hasBack)
      out.add(std::string("arm_post_rear_") + sideName(sx), Part::Arm, frame,
              tube(roundTube({x, f.seatTop(zR), zR}, {x, y - 0.01f, zR}, 0.015f, 0.013f), f.tess));
  }}

void buildLegged(Assembler& out, const ChairFrame& f, const LeggedStyle& s) {
  const float W = f.innerWidth;
  addSeatPan(out, f, -0.5f * W, 0.5f * W);
  const LegColumns c = addLegs(out, f, s);
  addApronsAndStretchers(out, f, s, c);
  const std::vector<float>& xs = c.xs;
  if (f.hasBack) addFramedBackFill(out, f, std::max(std::fabs(xs.front()), std::fabs(xs.back())), s.upholsteredBack);

  addLeggedArms(out, f, s, c);
}

// ---------------------------------------------------------------------------------------------
// The kinds.

// The office chair's tilt mechanism under the seat, gas column and five-star base with twin-wheel
// casters; returns the mechanism's top (the arms and the back spine hang from it).
float addOfficeBase(Assembler& out, const ChairFrame& f) {
  const std::string& frame = f.d.frameMaterial;
  const float mechTop = f.seatBottom(0) + 0.005f, mechH = 0.05f;
  out.add("mechanism", Part::Other, frame,
          slab(-0.1f, 0.1f, -0.11f, 0.11f, [&](float z) { return f.seatBottom(z) + 0.005f; },
               [&](float z) { return f.seatBottom(z) + 0.005f - mechH; }, 0.01f, f.coarse));
  const float mechBottom = mechTop - mechH, hubTop = 0.135f;
  const float sleeveTop = hubTop + 0.6f * (mechBottom - hubTop);
  out.add("gas_column_sleeve", Part::Other, frame,
          tube(roundTube({0, hubTop - 0.01f, 0}, {0, sleeveTop, 0}, 0.028f, 0.028f), f.tess));
  out.add("gas_column_piston", Part::Other, frame,
          tube(roundTube({0, sleeveTop - 0.02f, 0}, {0, mechBottom + 0.01f, 0}, 0.014f, 0.014f), f.tess));
  Tube hub = roundTube({0, 0.075f, 0}, {0, hubTop, 0}, 0.042f, 0.036f);
  hub.roundB = 0.008f;
  out.add("base_hub", Part::Other, frame, tube(hub, f.tess));
  const float reach = 0.31f, wheelR = 0.025f;
  for (int i = 0; i < 5; ++i) {
    const float phi = 0.5f * kPi + 2 * kPi * float(i) / 5.0f;
    const glm::vec3 dir(std::cos(phi), 0, std::sin(phi)), side(-dir.z, 0, dir.x);
    const std::string k = std::to_string(i + 1);
    Tube spoke;
    spoke.a = glm::vec3(0, 0.105f, 0) + 0.02f * dir;
    spoke.b = glm::vec3(0, 0.085f, 0) + reach * dir;
    spoke.pa = {0.018f, 0.024f, 0.008f};
    spoke.pb = {0.012f, 0.016f, 0.006f};
    spoke.roundB = 0.006f;
    out.add("base_spoke_" + k, Part::Other, frame, tube(spoke, f.tess));
    const glm::vec3 tip = reach * dir;
    out.add("caster_stem_" + k, Part::Other, frame,
            tube(roundTube(tip + glm::vec3(0, 0.08f, 0), tip + glm::vec3(0, 0.058f, 0), 0.007f, 0.007f), f.tess));
    const glm::vec3 c = tip + 0.018f * dir + glm::vec3(0, wheelR, 0);
    Tube cover;
    cover.a = c + glm::vec3(0, 0.03f, 0) - 0.021f * side;
    cover.b = c + glm::vec3(0, 0.03f, 0) + 0.021f * side;
    cover.pa = cover.pb = {0.01f, 0.022f, 0.006f};
    out.add("caster_cover_" + k, Part::Other, frame, tube(cover, f.tess));
    for (float sgn : {-1.0f, 1.0f}) {
      Tube wheel = roundTube(c + sgn * 0.004f * side, c + sgn * 0.02f * side, wheelR, wheelR);
      wheel.roundA = wheel.roundB = 0.005f;
      out.add("caster_wheel_" + k + (sgn > 0 ? "a" : "b"), Part::Other, frame, tube(wheel, f.tess));
    }
  }

  return mechTop;
}

// The office chair's upholstered back (wider at mid-height, plan-curved, lumbar bump; a few cm above the
// seat) on a spine from the mechanism.
void addOfficeBack(Assembler& out, const ChairFrame& f, float mechTop) {
  const ChairDesign& d = f.d;
  const float w = d.seatWidth_m;
  const std::string& frame = d.frameMaterial;
  {
    BackPiece p;
    p.width0 = 0.86f * w;
    p.width1 = 0.82f * w;
    p.widthBulge = 0.08f * w;
    p.s0 = 0.05f / f.cosR;
    p.s1 = f.sTop;
    p.thick = 0.055f;
    p.corner = 0.02f;
    p.round0 = 0.02f;
    p.round1 = f.topRadius();
    out.add("back_panel", Part::Back, d.backMaterial, backPiece(f, p));
    // Spine from the mechanism to behind the back.
    const float depth = -(p.thick + 0.012f);
    const float yJ = mechTop - 0.02f;
    const float sJ = f.sAtHeight(yJ, depth);
    const glm::vec3 joint = f.backPoint(0, depth, sJ);
    const glm::vec3 upper = glm::vec3(0, f.srpY, f.zRear) + 0.6f * f.sTop * f.up + depth * f.fwd;
    const glm::vec3 start(0, yJ, -0.06f);
    const glm::vec3 mitre = mitreNormal(start, joint, upper);
    Tube low;
    low.a = start;
    low.b = joint;
    low.pa = low.pb = {0.03f, 0.01f, 0.006f};
    low.uHint = {1, 0, 0};
    low.cutB = mitre;
    out.add("back_spine_lower", Part::Other, frame, tube(low, f.tess));
    Tube high = low;
    high.a = joint;
    high.b = upper;
    high.cutA = mitre;
    high.cutB = glm::vec3(0);
    out.add("back_spine_upper", Part::Other, frame, tube(high, f.tess));
  }

}

// The office chair's T-arms: a pad on a post, a bracket under the seat.
void addOfficeArms(Assembler& out, const ChairFrame& f, float mechTop) {
  const float w = f.d.seatWidth_m;
  const std::string& frame = f.d.frameMaterial;
  const float padW = 0.075f, y = f.armTop();
  for (float sx : {1.0f, -1.0f}) {
    if (!(sx > 0 ? f.armLeft : f.armRight)) continue;
    const std::string side = sideName(sx);
    const float x0 = sx * 0.5f * w, x1 = sx * (0.5f * w + padW);
    const float zb = f.zRear + 0.07f, zf = f.zFront - 0.06f;
    out.add("armrest_" + side, Part::Arm, frame,
            slab(std::min(x0, x1), std::max(x0, x1), zb, zf, [y](float) { return y; }, [y](float) { return y - 0.028f; },
                 0.01f, f.tess));
    const float xp = 0.5f * (x0 + x1), zp = 0.5f * (zb + zf) - 0.03f, yb = mechTop - 0.03f;
    Tube post;
    post.a = {xp, yb, zp};
    post.b = {xp, y - 0.02f, zp};
    post.pa = post.pb = {0.012f, 0.025f, 0.008f};
    post.uHint = {1, 0, 0};
    out.add("arm_post_" + side, Part::Arm, frame, tube(post, f.tess));
    Tube bracket;
    bracket.a = {sx * 0.08f, yb, zp};
    bracket.b = {xp + sx * 0.012f, yb, zp};
    bracket.pa = bracket.pb = {0.008f, 0.025f, 0.006f};
    out.add("arm_bracket_" + side, Part::Other, frame, tube(bracket, f.tess));
  }}

void buildOffice(Assembler& out, const ChairFrame& f) {
  const float w = f.d.seatWidth_m;
  addSeatPan(out, f, -0.5f * w, 0.5f * w);
  const float mechTop = addOfficeBase(out, f);
  if (f.hasBack) addOfficeBack(out, f, mechTop);
  addOfficeArms(out, f, mechTop);
}

void buildStool(Assembler& out, const ChairFrame& f) {
  const ChairDesign& d = f.d;
  const std::string& frame = d.frameMaterial;
  const float a = 0.5f * d.seatWidth_m, b = 0.5f * d.seatDepth_m, t = d.cushionThickness_m;
  const float r = seatRadius(f);
  if (d.roundSeat) {
    // Round seat (a stadium when width != depth) swept along its thickness, both edges rounded.
    const Profile p{a, b, std::min(a, b)};
    const RingLayout layout = layoutFor(p, f.tess);
    SweepSpec spec;
    spec.t0 = -t;
    spec.t1 = 0;
    spec.round0 = spec.round1 = r;
    out.add(isHardMaterial(d.material) ? "seat_board" : "seat_cushion_1", Part::Seat, d.material,
            sweep(spec, [&](float, float inset) { return roundedRect(p, inset, layout); },
                  [&](float u, float v, float h) { return glm::vec3(u, f.seatTop(v) + h, v); }, f.tess));
  } else {
    addSeatPan(out, f, -a, a);
  }
  // Four splayed legs on the diagonals, a foot ring; the rear legs run into back posts when there is a back.
  const LeggedStyle ls{{0.015f, 0.015f, 0.015f}, {0.012f, 0.012f, 0.012f}};
  const float rt = 0.62f * std::min(a, b), splay = 0.12f * d.seatHeight_m;
  const float postDepth = -0.018f;
  std::vector<glm::vec3> tops, feet;
  const char* names[4] = {"front_left", "rear_left", "rear_right", "front_right"};
  for (int i = 0; i < 4; ++i) {
    const float sx = (i == 0 || i == 1) ? 1.0f : -1.0f, sz = (i == 0 || i == 3) ? 1.0f : -1.0f;
    const glm::vec3 radial = glm::normalize(glm::vec3(sx, 0, sz));
    glm::vec3 top(rt * radial.x, 0, rt * radial.z);
    top.y = f.seatBottom(top.z);
    const bool intoPost = f.hasBack && sz < 0;
    const PostLine p = postLine(f, top.x, postDepth, f.sTop - 0.01f);
    if (intoPost) top = p.bottom;
    const glm::vec3 foot = glm::vec3(top.x, 0, top.z) + splay * radial;
    const glm::vec3 cut = intoPost ? mitreNormal(foot, p.bottom, p.top) : f.seatNormal();
    out.add(std::string("leg_") + names[i], Part::Other, frame, leg(f, ls, foot, top, cut));
    if (intoPost) {
      Tube pt = roundTube(p.bottom, p.top, 0.014f, 0.013f);
      pt.cutA = cut;
      pt.roundB = 0.005f;
      out.add(std::string("back_post_") + sideName(sx), Part::Back, d.backMaterial, tube(pt, f.tess));
    }
    tops.push_back(top);
    feet.push_back(foot);
  }
  const float ringY = 0.4f * d.seatHeight_m;
  for (int i = 0; i < 4; ++i) {
    const glm::vec3 p = atHeight(feet[i], tops[i], ringY), q = atHeight(feet[(i + 1) % 4], tops[(i + 1) % 4], ringY);
    out.add("foot_ring_" + std::to_string(i + 1), Part::Other, frame, tube(roundTube(p, q, 0.01f, 0.01f), f.tess));
  }
  if (f.hasBack) addFramedBackFill(out, f, std::fabs(tops[1].x), !isHardMaterial(d.backMaterial));
}

// Upholstered furniture: plinth on feet, seat cushions, arm blocks, back block or frame with cushions.
struct UpholsteredStyle {
  float armWidth = 0.13f, armRadius = 0.035f;
  float footHeight = 0.1f;
  float backThick = 0.16f;   // back block, or each back cushion on a sofa
  bool backCushions = false; // sofa: a back frame with one cushion per seat
};

void buildUpholstered(Assembler& out, const ChairFrame& f, const UpholsteredStyle& s) {
  const ChairDesign& d = f.d;
  const std::string& frame = d.frameMaterial;
  const float W = f.innerWidth;
  const float xMax = 0.5f * W + (f.armLeft ? s.armWidth : 0.03f);
  const float xMin = -0.5f * W - (f.armRight ? s.armWidth : 0.03f);
  const float frameThick = 0.18f, frameOverlap = 0.04f;
  const float backDepth = f.hasBack ? (s.backCushions ? s.backThick + frameThick - frameOverlap : s.backThick) : 0.0f;
  // The back stands on the plinth behind the seat cushion: below the seat top its pieces go straight
  // down to flat bottoms on the plinth top.
  const float zBack = f.zRear - backDepth / f.cosR - 0.01f;
  const float backBottomS = f.hasBack ? (f.seatBottom(zBack) - f.srpY) / f.cosR : 0.0f;
  const float zPlinthFront = f.zFront - 0.01f;

  auto cushionBottom = [&](float z) { return f.seatBottom(z); };
  out.add("plinth", Part::Other, frame,
          slab(xMin, xMax, zBack, zPlinthFront, cushionBottom, [&](float) { return s.footHeight; }, 0.02f, f.coarse));
  // Feet at the corners (and in the middle of long sofas).
  std::vector<float> fx = {xMin + 0.06f, xMax - 0.06f};
  if (xMax - xMin > 1.6f) fx.insert(fx.begin() + 1, 0.5f * (xMin + xMax));
  int footNo = 0;
  for (float x : fx)
    for (float z : {zPlinthFront - 0.06f, zBack + 0.06f})
      out.add("foot_" + std::to_string(++footNo), Part::Other, frame,
              tube(roundTube({x, 0, z}, {x, s.footHeight + 0.01f, z}, 0.016f, 0.02f), f.tess));

  const float r = seatRadius(f);
  for (size_t i = 0; i < f.seatX.size(); ++i)
    out.add("seat_cushion_" + std::to_string(i + 1), Part::Seat, d.material,
            seatSlab(f, f.seatX[i] - 0.5f * d.seatWidth_m, f.seatX[i] + 0.5f * d.seatWidth_m, f.zRear, f.zFront, r));

  const float y = f.armTop();
  for (float sx : {1.0f, -1.0f}) {
    if (!(sx > 0 ? f.armLeft : f.armRight)) continue;
    const float x0 = sx * 0.5f * W, x1 = sx * (0.5f * W + s.armWidth);
    out.add(std::string("arm_") + sideName(sx), Part::Arm, d.material,
            slab(std::min(x0, x1), std::max(x0, x1), zBack + 0.01f, f.zFront, [y](float) { return y; },
                 [&](float z) { return cushionBottom(z) - 0.01f; }, s.armRadius, f.tess));
  }

  if (!f.hasBack) return;
  BackPiece p;  // 1 cm inside the outer faces so that no face lies in an arm's outer face
  p.xc = 0.5f * (xMin + xMax);
  p.width0 = p.width1 = xMax - xMin - 0.02f;
  p.s0 = backBottomS;
  p.s1 = f.sTop;
  p.round0 = 0.02f;
  p.round1 = f.topRadius();
  p.flatBottom = true;
  if (!s.backCushions) {
    p.thick = s.backThick;
    p.corner = 0.06f;
    out.add("back_block", Part::Back, d.backMaterial, backPiece(f, p));
    return;
  }
  p.thick = frameThick;
  p.corner = 0.05f;
  p.coarse = true;
  p.s1 = 0.8f * f.sTop;
  p.frontOffset = -(s.backThick - frameOverlap);
  out.add("back_frame", Part::Back, frame, backPiece(f, p));
  for (size_t i = 0; i < f.seatX.size(); ++i) {
    BackPiece c;
    c.xc = f.seatX[i];
    c.width0 = c.width1 = d.seatWidth_m;
    c.s0 = backBottomS;
    c.s1 = f.sTop;
    c.thick = s.backThick;
    c.pillow = 3.0f;
    c.round0 = 0.02f;
    c.round1 = f.topRadius();
    c.flatBottom = true;
    out.add("back_cushion_" + std::to_string(i + 1), Part::Back, d.backMaterial, backPiece(f, c));
  }
}

void buildKind(Assembler& out, const ChairFrame& f) {
  const ChairDesign& d = f.d;
  LeggedStyle wood;
  wood.legTop = roundProfile(0.019f);
  wood.legFoot = roundProfile(0.015f);
  wood.upholsteredBack = !isHardMaterial(d.backMaterial);
  switch (d.kind) {
    case ChairKind::Office: buildOffice(out, f); return;
    case ChairKind::Stool: buildStool(out, f); return;
    case ChairKind::Dining:
      wood.stretcherY = 0.15f;
      buildLegged(out, f, wood);
      return;
    case ChairKind::Child:
      wood.legTop = roundProfile(0.015f);
      wood.legFoot = roundProfile(0.012f);
      wood.inset = 0.025f;
      wood.apronHeight = 0.045f;
      wood.stretcherY = 0.09f;
      wood.postRadius = 0.013f;
      wood.armWidth = 0.066f;
      buildLegged(out, f, wood);
      return;
    case ChairKind::Lounge:
      wood.legTop = roundProfile(0.022f);
      wood.legFoot = roundProfile(0.012f);
      wood.inset = 0.05f;
      wood.sideSplay = 0.035f;
      wood.frontSplay = 0.035f;
      wood.rearSplay = 0.06f;
      wood.apronHeight = 0.07f;
      wood.postRadius = 0.02f;
      wood.armWidth = 0.075f;
      buildLegged(out, f, wood);
      return;
    case ChairKind::Bench:
      wood.legTop = wood.legFoot = {0.024f, 0.024f, 0.006f};
      wood.inset = 0.06f;
      wood.rearSplay = 0;
      wood.apronHeight = 0.07f;
      wood.longStretcher = true;
      wood.postRadius = 0.02f;
      wood.armWidth = 0.075f;
      buildLegged(out, f, wood);
      return;
    case ChairKind::Armchair: {
      UpholsteredStyle s;
      s.backThick = 0.2f;
      buildUpholstered(out, f, s);
      return;
    }
    case ChairKind::Sofa2:
    case ChairKind::Sofa3: {
      UpholsteredStyle s;
      s.armWidth = 0.16f;
      s.armRadius = 0.05f;
      s.footHeight = 0.08f;
      s.backCushions = true;
      buildUpholstered(out, f, s);
      return;
    }
    case ChairKind::ChaiseLongue: {
      UpholsteredStyle s;
      s.armWidth = 0.15f;
      s.footHeight = 0.08f;
      s.backThick = 0.18f;
      buildUpholstered(out, f, s);
      return;
    }
  }
}

// ---------------------------------------------------------------------------------------------
// Names, validation and JSON.

struct KindName {
  ChairKind kind;
  const char* name;
};
constexpr KindName kKindNames[] = {
    {ChairKind::Office, "office"}, {ChairKind::Dining, "dining"},       {ChairKind::Armchair, "armchair"},
    {ChairKind::Lounge, "lounge"}, {ChairKind::Stool, "stool"},         {ChairKind::Bench, "bench"},
    {ChairKind::Sofa2, "sofa2"},   {ChairKind::Sofa3, "sofa3"},         {ChairKind::ChaiseLongue, "chaise"},
    {ChairKind::Child, "child"}};

struct BackStyleName {
  BackStyle style;
  const char* name;
};
constexpr BackStyleName kBackStyleNames[] = {
    {BackStyle::Solid, "solid"},
    {BackStyle::HorizontalSlats, "horizontal-slats"},
    {BackStyle::VerticalSlats, "vertical-slats"}};

std::string lower(const std::string& s) {
  std::string r;
  for (char c : s) r.push_back(char(std::tolower(static_cast<unsigned char>(c))));
  return r;
}

bool framedBack(ChairKind k) {
  return k == ChairKind::Dining || k == ChairKind::Child || k == ChairKind::Lounge || k == ChairKind::Stool ||
         k == ChairKind::Bench;
}

// Members of ChairDesign by JSON key.
struct FloatField {
  const char* key;
  float ChairDesign::*member;
};
constexpr FloatField kFloatFields[] = {
    {"seatHeight_m", &ChairDesign::seatHeight_m},
    {"seatWidth_m", &ChairDesign::seatWidth_m},
    {"seatDepth_m", &ChairDesign::seatDepth_m},
    {"seatAngle_deg", &ChairDesign::seatAngle_deg},
    {"seatToBackAngle_deg", &ChairDesign::seatToBackAngle_deg},
    {"backrestTop_m", &ChairDesign::backrestTop_m},
    {"lumbarHeight_m", &ChairDesign::lumbarHeight_m},
    {"lumbarDepth_m", &ChairDesign::lumbarDepth_m},
    {"armrestHeight_m", &ChairDesign::armrestHeight_m},
    {"cushionThickness_m", &ChairDesign::cushionThickness_m},
    {"cushionGap_m", &ChairDesign::cushionGap_m},
    {"backWrap_m", &ChairDesign::backWrap_m},
    {"detail", &ChairDesign::detail},
};
struct IntField {
  const char* key;
  int ChairDesign::*member;
};
constexpr IntField kIntFields[] = {
    {"armSides", &ChairDesign::armSides},
    {"seatCount", &ChairDesign::seatCount},
    {"backSlats", &ChairDesign::backSlats},
    {"seatSlats", &ChairDesign::seatSlats},
};
struct StringField {
  const char* key;
  std::string ChairDesign::*member;
};
constexpr StringField kStringFields[] = {
    {"material", &ChairDesign::material},
    {"backMaterial", &ChairDesign::backMaterial},
    {"frameMaterial", &ChairDesign::frameMaterial},
};

Status invalid(const std::string& m) { return Status::error(StatusCode::InvalidInput, "chair design: " + m); }

std::string fmt(float v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", double(v));
  return buf;
}

// Checks lo <= value <= hi (finite).
Status checkRange(const char* key, float v, float lo, float hi) {
  if (!std::isfinite(v)) return invalid(std::string(key) + " is not a finite number");
  if (v < lo || v > hi) return invalid(std::string(key) + " = " + fmt(v) + " is outside [" + fmt(lo) + ", " + fmt(hi) + "]");
  return Status::success();
}

bool validMaterialName(const std::string& m) {
  if (m.empty() || m.size() > 40) return false;
  for (char c : m) {
    const unsigned char u = static_cast<unsigned char>(c);
    if (!(std::islower(u) || std::isdigit(u) || c == '-' || c == '_')) return false;
  }
  return true;
}

}  // namespace

const std::vector<ChairKind>& allChairKinds() {
  static const std::vector<ChairKind> kinds = [] {
    std::vector<ChairKind> v;
    for (const auto& k : kKindNames) v.push_back(k.kind);
    return v;
  }();
  return kinds;
}

const char* chairKindName(ChairKind kind) {
  for (const auto& k : kKindNames)
    if (k.kind == kind) return k.name;
  return "unknown";
}

bool parseChairKind(const std::string& name, ChairKind* out) {
  const std::string s = lower(name);
  for (const auto& k : kKindNames)
    if (s == k.name) {
      *out = k.kind;
      return true;
    }
  return false;
}

const char* backStyleName(BackStyle style) {
  for (const auto& b : kBackStyleNames)
    if (b.style == style) return b.name;
  return "unknown";
}

bool parseBackStyle(const std::string& name, BackStyle* out) {
  const std::string s = lower(name);
  for (const auto& b : kBackStyleNames)
    if (s == b.name) {
      *out = b.style;
      return true;
    }
  return false;
}

ChairDesign defaultDesign(ChairKind kind) {
  ChairDesign d;
  d.kind = kind;
  switch (kind) {
    case ChairKind::Office:
      d.seatHeight_m = 0.46f; d.seatWidth_m = 0.48f; d.seatDepth_m = 0.45f;
      d.seatAngle_deg = 3; d.seatToBackAngle_deg = 102;
      d.backrestTop_m = 0.55f; d.lumbarHeight_m = 0.20f; d.armrestHeight_m = 0.22f;
      d.cushionThickness_m = 0.07f; d.backWrap_m = 0.03f; d.backStyle = BackStyle::Solid;
      d.material = "medium-foam"; d.backMaterial = "mesh"; d.frameMaterial = "plastic";
      break;
    case ChairKind::Dining:
      break;  // the member defaults
    case ChairKind::Armchair:
      d.seatHeight_m = 0.44f; d.seatWidth_m = 0.54f; d.seatDepth_m = 0.52f;
      d.seatAngle_deg = 4; d.seatToBackAngle_deg = 104;
      d.backrestTop_m = 0.50f; d.armrestHeight_m = 0.20f;
      d.cushionThickness_m = 0.12f; d.backWrap_m = 0; d.backStyle = BackStyle::Solid;
      d.material = "medium-foam"; d.backMaterial = "fabric"; d.frameMaterial = "fabric";
      break;
    case ChairKind::Lounge:
      d.seatHeight_m = 0.38f; d.seatWidth_m = 0.56f; d.seatDepth_m = 0.55f;
      d.seatAngle_deg = 7; d.seatToBackAngle_deg = 112;
      d.backrestTop_m = 0.56f; d.armrestHeight_m = 0.18f;
      d.cushionThickness_m = 0.10f; d.backWrap_m = 0.02f; d.backStyle = BackStyle::Solid;
      d.material = "medium-foam"; d.backMaterial = "fabric";
      break;
    case ChairKind::Stool:
      d.seatHeight_m = 0.65f; d.seatWidth_m = 0.36f; d.seatDepth_m = 0.36f;
      d.seatAngle_deg = 0; d.backrestTop_m = 0;
      d.cushionThickness_m = 0.035f; d.backWrap_m = 0.02f; d.backStyle = BackStyle::HorizontalSlats;
      d.roundSeat = true;
      break;
    case ChairKind::Bench:
      d.seatHeight_m = 0.45f; d.seatWidth_m = 0.60f; d.seatDepth_m = 0.38f;
      d.seatAngle_deg = 0; d.seatToBackAngle_deg = 100;
      d.backrestTop_m = 0; d.seatCount = 3;
      d.cushionThickness_m = 0.04f; d.backWrap_m = 0; d.backStyle = BackStyle::HorizontalSlats;
      break;
    case ChairKind::Sofa2:
    case ChairKind::Sofa3:
      d.seatHeight_m = 0.43f; d.seatWidth_m = 0.60f; d.seatDepth_m = 0.55f;
      d.seatAngle_deg = 4; d.seatToBackAngle_deg = 106;
      d.backrestTop_m = 0.45f; d.armrestHeight_m = 0.20f;
      d.seatCount = kind == ChairKind::Sofa2 ? 2 : 3;
      d.cushionThickness_m = 0.12f; d.backWrap_m = 0; d.backStyle = BackStyle::Solid;
      d.material = "medium-foam"; d.backMaterial = "fabric"; d.frameMaterial = "fabric";
      break;
    case ChairKind::ChaiseLongue:
      d.seatHeight_m = 0.40f; d.seatWidth_m = 0.62f; d.seatDepth_m = 1.25f;
      d.seatAngle_deg = 2; d.seatToBackAngle_deg = 125;
      d.backrestTop_m = 0.42f; d.armrestHeight_m = 0.20f; d.armSides = 1;
      d.cushionThickness_m = 0.12f; d.backWrap_m = 0; d.backStyle = BackStyle::Solid;
      d.material = "medium-foam"; d.backMaterial = "fabric"; d.frameMaterial = "fabric";
      break;
    case ChairKind::Child:
      d.seatHeight_m = 0.30f; d.seatWidth_m = 0.30f; d.seatDepth_m = 0.28f;
      d.seatAngle_deg = 2; d.seatToBackAngle_deg = 98;
      d.backrestTop_m = 0.28f; d.cushionThickness_m = 0.02f; d.backWrap_m = 0.01f;
      d.backStyle = BackStyle::Solid;
      break;
  }
  return d;
}

Status validateChairDesign(const ChairDesign& d) {
  const std::string kind = chairKindName(d.kind);
  if (kind == "unknown") return invalid("unknown kind");
  Status st;
  const struct { const char* key; float v, lo, hi; } ranges[] = {
      {"seatHeight_m", d.seatHeight_m, 0.15f, 1.0f},
      {"seatWidth_m", d.seatWidth_m, 0.2f, 1.0f},
      {"seatDepth_m", d.seatDepth_m, 0.2f, 2.0f},
      {"seatAngle_deg", d.seatAngle_deg, -10.0f, 20.0f},
      {"seatToBackAngle_deg", d.seatToBackAngle_deg, 80.0f, 150.0f},
      {"backrestTop_m", d.backrestTop_m, -1.0f, 1.2f},
      {"lumbarHeight_m", d.lumbarHeight_m, -1.0f, 1.2f},
      {"lumbarDepth_m", d.lumbarDepth_m, 0.005f, 0.05f},
      {"armrestHeight_m", d.armrestHeight_m, -1.0f, 0.5f},
      {"cushionThickness_m", d.cushionThickness_m, 0.01f, 0.3f},
      {"cushionGap_m", d.cushionGap_m, 0.0f, 0.04f},  // 0: cushions pressed together
      {"backWrap_m", d.backWrap_m, 0.0f, 0.06f},
      {"detail", d.detail, 0.25f, 8.0f},
  };
  for (const auto& r : ranges)
    if (!(st = checkRange(r.key, r.v, r.lo, r.hi)).ok()) return st;
  for (const auto& sf : kStringFields)
    if (!validMaterialName(d.*sf.member))
      return invalid(std::string(sf.key) + " must be 1-40 characters of a-z, 0-9, '-' or '_'");
  if (d.armSides != 1 && d.armSides != 2) return invalid("armSides must be 1 or 2");
  if (d.backSlats < 1 || d.backSlats > 12) return invalid("backSlats must be in [1, 12]");
  if (d.seatSlats != 0 && (d.seatSlats < 2 || d.seatSlats > 10)) return invalid("seatSlats must be 0 or in [2, 10]");

  const bool multi = d.kind == ChairKind::Bench || d.kind == ChairKind::Sofa2 || d.kind == ChairKind::Sofa3;
  const int wantSeats = d.kind == ChairKind::Sofa2 ? 2 : d.kind == ChairKind::Sofa3 ? 3 : 1;
  if (d.kind == ChairKind::Bench) {
    if (d.seatCount < 1 || d.seatCount > 8) return invalid("bench: seatCount must be in [1, 8]");
  } else if (d.seatCount != wantSeats) {
    return invalid(kind + ": seatCount must be " + std::to_string(wantSeats));
  }
  if (multi && d.seatCount > 1 && d.backWrap_m > 0) return invalid("backWrap_m must be 0 for more than one seat");
  if (d.roundSeat && d.kind != ChairKind::Stool) return invalid("roundSeat is only for stools");
  if (d.roundSeat && d.seatSlats != 0) return invalid("a round seat cannot be slatted");
  const bool slattable = d.kind == ChairKind::Bench || d.kind == ChairKind::Dining || d.kind == ChairKind::Stool ||
                         d.kind == ChairKind::Child;
  if (d.seatSlats != 0 && !slattable) return invalid(kind + ": seatSlats needs a bench, dining, child or stool seat");
  if (d.seatSlats != 0 && d.seatDepth_m < d.seatSlats * 0.04f) return invalid("seatSlats: slats would be under 3 cm deep");
  if (d.kind == ChairKind::Stool && d.armrestHeight_m > 0) return invalid("stool: armrests are not supported");

  const bool back = d.backrestTop_m > 0;
  if (back) {
    const float recline = d.seatToBackAngle_deg - 90.0f + d.seatAngle_deg;
    if (recline < 0 || recline > 50)
      return invalid("back recline (seatToBackAngle_deg - 90 + seatAngle_deg) = " + fmt(recline) + " is outside [0, 50]");
    const bool slats = framedBack(d.kind) && d.backStyle != BackStyle::Solid && isHardMaterial(d.backMaterial);
    const float minTop = (d.kind == ChairKind::Office || slats) ? 0.25f : 0.15f;
    if (d.backrestTop_m < minTop)
      return invalid(kind + ": backrestTop_m must be at least " + fmt(minTop) + " (or <= 0: no back)");
    if (!framedBack(d.kind) && d.backStyle != BackStyle::Solid)
      return invalid(kind + ": backStyle must be solid (slats need a dining, child, stool, bench or lounge frame)");
  } else if (d.lumbarHeight_m > 0) {
    return invalid("lumbarHeight_m needs a back (backrestTop_m > 0)");
  }
  if (d.lumbarHeight_m > 0 && (d.lumbarHeight_m < 0.06f || d.lumbarHeight_m > d.backrestTop_m - 0.10f))
    return invalid("lumbarHeight_m = " + fmt(d.lumbarHeight_m) + " must be in [0.06, backrestTop_m - 0.10]");
  if (d.armrestHeight_m > 0 && d.armrestHeight_m < 0.08f)
    return invalid("armrestHeight_m must be at least 0.08 (or <= 0: no arms)");

  // Room under the seat.
  const float rearBottom = d.seatHeight_m - d.seatDepth_m * std::tan(d.seatAngle_deg * kDegToRad) - d.cushionThickness_m;
  const bool upholstered = d.kind == ChairKind::Armchair || d.kind == ChairKind::Sofa2 || d.kind == ChairKind::Sofa3 ||
                           d.kind == ChairKind::ChaiseLongue;
  const float needed = d.kind == ChairKind::Office ? 0.25f : upholstered ? 0.14f : 0.08f;
  if (rearBottom < needed)
    return invalid(kind + ": the seat's rear underside is " + fmt(rearBottom) + " m above the floor, below the " +
                   fmt(needed) + " m its base needs (raise seatHeight_m or reduce seatAngle_deg / cushionThickness_m)");
  return Status::success();
}

nlohmann::json chairDesignToJson(const ChairDesign& d) {
  nlohmann::json j;
  j["kind"] = chairKindName(d.kind);
  for (const auto& f : kFloatFields) j[f.key] = d.*f.member;
  for (const auto& f : kIntFields) j[f.key] = d.*f.member;
  for (const auto& f : kStringFields) j[f.key] = d.*f.member;
  j["backStyle"] = backStyleName(d.backStyle);
  j["roundSeat"] = d.roundSeat;
  return j;
}

Status chairDesignFromJson(const nlohmann::json& j, ChairDesign* out) {
  if (!j.is_object()) return invalid("expected a JSON object");
  const auto kindIt = j.find("kind");
  if (kindIt == j.end() || !kindIt->is_string()) return invalid("\"kind\" (a string) is required");
  ChairKind kind;
  if (!parseChairKind(kindIt->get<std::string>(), &kind))
    return invalid("unknown kind \"" + kindIt->get<std::string>() + "\"");
  ChairDesign d = defaultDesign(kind);
  for (auto it = j.begin(); it != j.end(); ++it) {
    const std::string& key = it.key();
    const nlohmann::json& v = it.value();
    if (key == "kind") continue;
    bool known = false;
    for (const auto& f : kFloatFields) {
      if (key != f.key) continue;
      known = true;
      if (!v.is_number()) return invalid(key + " must be a number");
      const double x = v.get<double>();
      if (!std::isfinite(x)) return invalid(key + " is not a finite number");
      d.*f.member = float(x);
    }
    for (const auto& f : kIntFields) {
      if (key != f.key) continue;
      known = true;
      if (!v.is_number_integer()) return invalid(key + " must be an integer");
      const int64_t x = v.get<int64_t>();
      if (x < -1000 || x > 1000) return invalid(key + " is out of range");
      d.*f.member = int(x);
    }
    for (const auto& f : kStringFields) {
      if (key != f.key) continue;
      known = true;
      if (!v.is_string()) return invalid(key + " must be a string");
      d.*f.member = v.get<std::string>();
    }
    if (key == "backStyle") {
      known = true;
      if (!v.is_string() || !parseBackStyle(v.get<std::string>(), &d.backStyle))
        return invalid("backStyle must be \"solid\", \"horizontal-slats\" or \"vertical-slats\"");
    }
    if (key == "roundSeat") {
      known = true;
      if (!v.is_boolean()) return invalid("roundSeat must be true or false");
      d.roundSeat = v.get<bool>();
    }
    if (!known) return invalid("unknown field \"" + key + "\"");
  }
  const Status st = validateChairDesign(d);
  if (!st.ok()) return st;
  *out = d;
  return Status::success();
}

Status generateChair(const ChairDesign& design, GeneratedChair* out) {
  const Status st = validateChairDesign(design);
  if (!st.ok()) return st;
  *out = GeneratedChair();
  const ChairFrame f(design);
  Assembler assembler(out);
  buildKind(assembler, f);
  out->seatCentres = expectedParameters(design).seatCentres;
  return Status::success();
}

ExpectedParameters expectedParameters(const ChairDesign& design) {
  const ChairFrame f(design);
  ExpectedParameters e;
  e.seatHeight_m = design.seatHeight_m;
  e.seatWidth_m = design.seatWidth_m;
  e.seatDepth_m = design.seatDepth_m;
  e.seatAngle_deg = design.seatAngle_deg;
  e.hasBack = f.hasBack;
  if (f.hasBack) {
    e.seatToBackAngle_deg = design.seatToBackAngle_deg;
    e.backRecline_deg = f.backReclineDeg();
    e.backrestTop_m = design.backrestTop_m;
  }
  e.hasLumbar = f.hasLumbar;
  if (f.hasLumbar) e.lumbarHeight_m = design.lumbarHeight_m;
  e.hasArms = f.armLeft;
  if (f.armLeft) e.armrestHeight_m = design.armrestHeight_m;
  if (f.armRight) e.armClearWidth_m = f.innerWidth;
  e.seatCount = design.seatCount;
  const float zc = 0.5f * (f.zFront + f.zRear);
  for (float x : f.seatX) {
    e.seatCentres.push_back({x, f.seatTop(zc), zc});
    e.seatFrontPoints.push_back({x, design.seatHeight_m, f.zFront});
    e.seatReferencePoints.push_back({x, f.srpY, f.zRear});
  }
  return e;
}

}  // namespace chairfit
