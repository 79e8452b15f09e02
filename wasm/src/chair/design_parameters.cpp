// Design parameters of a seat (paper Sec 5.1, Fig 5): see design_parameters.h for the definitions.
#include "chairfit/chair/design_parameters.h"

#include <algorithm>
#include <cmath>
#include <map>

namespace chairfit {
namespace {

constexpr float kRadToDeg = 57.29577951f;

struct Plane {  // y = a + b w + c u
  double a = 0, b = 0, c = 0;
  float at(float u, float w) const { return float(a + b * w + c * u); }
};

// Least-squares plane through (u, y, w) points with two rounds of trimming at 1.5 cm.
Plane fitPlane(const std::vector<glm::vec3>& pts) {
  Plane pl;
  std::vector<char> use(pts.size(), 1);
  for (int round = 0; round < 3; ++round) {
    double s[3][3] = {{0}}, r[3] = {0};
    size_t n = 0;
    for (size_t i = 0; i < pts.size(); ++i) {
      if (!use[i]) continue;
      const double x[3] = {1.0, pts[i].z, pts[i].x};
      for (int p = 0; p < 3; ++p) {
        for (int q = 0; q < 3; ++q) s[p][q] += x[p] * x[q];
        r[p] += x[p] * pts[i].y;
      }
      ++n;
    }
    if (n < 3) break;
    // Solve the 3x3 normal equations by Cramer's rule.
    auto det3 = [](double m[3][3]) {
      return m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1]) - m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0]) +
             m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0]);
    };
    const double d = det3(s);
    if (std::fabs(d) < 1e-18) {
      pl.a = r[0] / double(n); pl.b = pl.c = 0;
    } else {
      double sol[3];
      for (int k = 0; k < 3; ++k) {
        double m[3][3];
        for (int p = 0; p < 3; ++p)
          for (int q = 0; q < 3; ++q) m[p][q] = q == k ? r[p] : s[p][q];
        sol[k] = det3(m) / d;
      }
      pl.a = sol[0]; pl.b = sol[1]; pl.c = sol[2];
    }
    for (size_t i = 0; i < pts.size(); ++i) use[i] = std::fabs(pts[i].y - pl.at(pts[i].x, pts[i].z)) < 0.015f;
  }
  return pl;
}

// Coverage-robust extreme of the rows: the first row (from the `front` end) that holds at least
// `minFraction` of the fullest row's cells.
float robustEdge(const std::vector<glm::vec3>& cells, float cell, bool alongW, bool maxEnd, float minFraction) {
  std::map<int, int> rows;
  for (const auto& p : cells) rows[int(std::floor((alongW ? p.z : p.x) / cell))]++;
  int fullest = 0;
  for (const auto& [k, n] : rows) fullest = std::max(fullest, n);
  if (maxEnd) {
    for (auto it = rows.rbegin(); it != rows.rend(); ++it)
      if (it->second >= minFraction * fullest) return (it->first + 1) * cell;
  } else {
    for (auto it = rows.begin(); it != rows.end(); ++it)
      if (it->second >= minFraction * fullest) return it->first * cell;
  }
  return 0;
}

// The backrest's front-face line in the sagittal plane: w = w0 + slope * (height above the SRP).
struct BackLine {
  float w0 = 0;
  float slope = 0;
};

// Least squares through the profile; when the face bulges (a lumbar support, >= 6 mm in front of that
// fit), the line is instead the rear supporting line of the profile: the edge of its rear convex hull
// spanning the most height, which touches the face below and above the bulge.
BackLine leastSquaresLine(const std::vector<glm::vec2>& pts) {
  BackLine ls;
  double sy = 0, sw = 0, syy = 0, syw = 0;
  const double n = double(pts.size());
  for (const auto& p : pts) { sy += p.x; sw += p.y; syy += double(p.x) * p.x; syw += double(p.x) * p.y; }
  const double den = n * syy - sy * sy;
  ls.slope = den > 1e-12 ? float((n * syw - sy * sw) / den) : 0.0f;
  ls.w0 = float((sw - ls.slope * sy) / std::max(1.0, n));
  return ls;
}

BackLine fitBackLine(std::vector<glm::vec2> pts) {
  BackLine ls = leastSquaresLine(pts);
  // Heights where the back's own face is missing show whatever stands behind it (a support spine, a
  // frame): points 1.5 cm or more behind the line are dropped, then the line is fitted again.
  for (int round = 0; round < 2 && pts.size() > 4; ++round) {
    std::vector<glm::vec2> kept;
    for (const auto& p : pts)
      if (p.y - (ls.w0 + ls.slope * p.x) > -0.015f) kept.push_back(p);
    if (kept.size() == pts.size() || kept.size() < 4) break;
    pts = std::move(kept);
    ls = leastSquaresLine(pts);
  }
  float maxAhead = 0;
  for (const auto& p : pts) maxAhead = std::max(maxAhead, p.y - (ls.w0 + ls.slope * p.x));
  if (pts.size() < 4 || maxAhead < 0.006f) return ls;
  // Lower hull (smallest w) of the points sorted by height (Andrew's monotone chain).
  std::vector<glm::vec2> sorted = pts, hull;
  std::sort(sorted.begin(), sorted.end(), [](const glm::vec2& a, const glm::vec2& b) { return a.x < b.x; });
  for (const auto& p : sorted) {
    while (hull.size() >= 2) {
      const glm::vec2 a = hull[hull.size() - 2], b = hull.back();
      if ((b.x - a.x) * (p.y - a.y) - (b.y - a.y) * (p.x - a.x) <= 0) hull.pop_back();  // keep a convex lower chain
      else break;
    }
    hull.push_back(p);
  }
  size_t best = 0;
  float bestSpan = 0;
  for (size_t i = 0; i + 1 < hull.size(); ++i)
    if (hull[i + 1].x - hull[i].x > bestSpan) { bestSpan = hull[i + 1].x - hull[i].x; best = i; }
  const float range = sorted.back().x - sorted.front().x;
  if (bestSpan < 0.4f * range) return ls;
  BackLine hl;
  hl.slope = (hull[best + 1].y - hull[best].y) / (hull[best + 1].x - hull[best].x);
  hl.w0 = hull[best].y - hl.slope * hull[best].x;
  return hl;
}

// Moves an edge found on the height map (which stops where a rounded edge gets steeper than 35 deg)
// out to the real edge: along `coords` (positions of seat-surface samples near the top), step outwards
// from `start` in direction `dir` while consecutive samples are within 6 mm (a seam between cushions is wider).
float extendEdge(std::vector<float> coords, float start, float dir) {
  std::vector<float> out;
  for (float v : coords)
    if ((v - start) * dir > -0.002f) out.push_back((v - start) * dir);
  std::sort(out.begin(), out.end());
  float reach = 0;
  for (float d : out) {
    if (d > reach + 0.006f) break;
    reach = std::max(reach, d);
  }
  return start + dir * reach;
}

// What the measuring stages of one seat pass on (seat coordinates: u right, y up, w forward).
struct SeatGeometry {
  const TriangleMesh& mesh;
  const SegmentationResult& seg;
  const SeatPiece& seat;
  float cell = 0;
  float uMid = 0, width = 0;         // lateral centre and extent of the seat's cells
  std::vector<glm::vec3> central;    // the cells of the central 60% of the width
  float wFront = 0, wRear = 0;       // front and rear edges (the rear before extendEdge)
  float wRearExtended = 0;           // the rear edge out to the real edge
  float depthRegion = 0;             // wFront - wRear on the height map
  float topMax = 0;                  // highest central cell
  std::vector<glm::vec3> edgeSamples;  // the seat's own surface near its top
  Plane plane;                       // the seat plane

  SeatGeometry(const TriangleMesh& m, const SegmentationResult& s, size_t index) : mesh(m), seg(s), seat(s.seats[index]) {}

  // Edge samples whose other coordinate lies in (lo, hi): their w (alongW) or their u.
  std::vector<float> coordsIn(bool alongW, float lo, float hi) const {
    std::vector<float> v;
    for (const auto& p : edgeSamples) {
      const float across = alongW ? p.x : p.z;
      if (across > lo && across < hi) v.push_back(alongW ? p.z : p.x);
    }
    return v;
  }
};

// Front and rear edges of the height-map cells, from the central 60% of the seat's width.
void findSeatEdges(SeatGeometry& g) {
  g.cell = g.seg.cellSize_m;
  g.uMid = 0.5f * (g.seat.uMin + g.seat.uMax);
  g.width = g.seat.uMax - g.seat.uMin;
  for (const auto& p : g.seat.cells)
    if (std::fabs(p.x - g.uMid) < 0.3f * g.width) g.central.push_back(p);
  if (g.central.size() < 4) g.central = g.seat.cells;
  g.wFront = robustEdge(g.central, g.cell, true, true, 0.3f);
  g.wRear = robustEdge(g.central, g.cell, true, false, 0.3f);
  g.depthRegion = g.wFront - g.wRear;
  g.topMax = -1e30f;
  for (const auto& p : g.central) g.topMax = std::max(g.topMax, p.y);
}

// Samples of the seat's own surface near its top (for extendEdge); a seat the file labels on its own
// (one of several cushions that touch) keeps to its own triangles.
void sampleSeatTop(SeatGeometry& g) {
  const SeatFrame& frame = g.seg.frame;
  const auto& mesh = g.mesh;
  std::vector<glm::vec3> pts;
  for (size_t t = 0; t < mesh.triangleCount(); ++t) {
    if (g.seg.labels[t] != Part::Seat) continue;
    if (g.seat.labelledSeat >= 0 && g.seg.seatOf[t] != g.seat.labelledSeat) continue;
    const glm::vec3 c = frame.toLocal((mesh.vertex(t, 0) + mesh.vertex(t, 1) + mesh.vertex(t, 2)) / 3.0f);
    if (c.x < g.seat.uMin - 0.08f || c.x > g.seat.uMax + 0.08f || c.z < g.wRear - 0.08f || c.z > g.wFront + 0.08f) continue;
    pts.clear();
    sampleTriangle(mesh.vertex(t, 0), mesh.vertex(t, 1), mesh.vertex(t, 2), 0.004f, &pts);
    for (const auto& q : pts) {
      const glm::vec3 l = frame.toLocal(q);
      if (l.y > g.topMax - 0.04f && l.y < g.topMax + 0.02f) g.edgeSamples.push_back(l);
    }
  }
  const auto along = g.coordsIn(true, g.uMid - 0.3f * g.width, g.uMid + 0.3f * g.width);
  g.wFront = extendEdge(along, g.wFront, +1);
  g.wRearExtended = extendEdge(along, g.wRear, -1);
}

// The seat plane through the inner part of the top (edges are rounded), and the seat angle.
void fitSeatPlane(SeatGeometry& g, DesignParameters* dp) {
  std::vector<glm::vec3> inner;
  for (const auto& p : g.seat.cells)
    if (std::fabs(p.x - g.uMid) < 0.35f * g.width && p.z > g.wRear + 0.15f * g.depthRegion && p.z < g.wFront - 0.1f * g.depthRegion)
      inner.push_back(p);
  if (inner.size() < 6) inner = g.seat.cells;
  g.plane = fitPlane(inner);
  dp->seatAngle_deg = float(std::atan(g.plane.b)) * kRadToDeg;
}

// Foremost top point: the plane at the front edge, not above the highest cell in the front 3 cm.
void measureSeatFront(const SeatGeometry& g, SeatMeasurement* m) {
  float frontMax = -1e30f;
  for (const auto& p : g.central)
    if (p.z > g.wFront - 0.03f) frontMax = std::max(frontMax, p.y);
  const float atFront = g.plane.at(g.uMid, g.wFront);
  const float frontY = std::min(atFront, frontMax > -1e29f ? frontMax : atFront);
  m->parameters.seatHeight_m = frontY - g.seg.frame.floorY;
  m->frontPoint = g.seg.frame.toWorld(glm::vec3(g.uMid, frontY, g.wFront));
}

// Width: the widest row in the middle of the depth, out to the real side edges; between the armrests
// when both are beside this seat.
void measureSeatWidth(const SeatGeometry& g, SeatMeasurement* m) {
  const SeatPiece& seat = g.seat;
  std::map<int, std::pair<float, float>> rows;
  for (const auto& p : seat.cells) {
    if (p.z < g.wRear + 0.2f * g.depthRegion || p.z > g.wFront - 0.2f * g.depthRegion) continue;
    auto& r = rows.try_emplace(int(std::floor(p.z / g.cell)), 1e30f, -1e30f).first->second;
    r.first = std::min(r.first, p.x);
    r.second = std::max(r.second, p.x);
  }
  float w = 0;
  for (const auto& [k, r] : rows) w = std::max(w, r.second - r.first + g.cell);
  if (w <= 0) w = g.width;
  const auto sides = g.coordsIn(false, g.wRear + 0.2f * g.depthRegion, g.wFront - 0.2f * g.depthRegion);
  if (!seat.splitAbove) w += extendEdge(sides, seat.uMax, +1) - seat.uMax;
  if (!seat.splitBelow) w += seat.uMin - extendEdge(sides, seat.uMin, -1);
  m->parameters.seatWidth_m = w;
  m->lateralMin_m = seat.uMin;
  m->lateralMax_m = seat.uMax;
  if (seat.leftArm >= 0 && seat.rightArm >= 0) {
    m->parameters.seatWidth_m = g.seg.arms[seat.rightArm].innerU - g.seg.arms[seat.leftArm].innerU;
    m->lateralMin_m = g.seg.arms[seat.leftArm].innerU;
    m->lateralMax_m = g.seg.arms[seat.rightArm].innerU;
  }
}

// The backrest's front-face profiles: for each 1 cm of height (bin = cm above the floor), the foremost
// point of a forward-facing back triangle, in the mid-sagittal band (the central 20% of the seat's
// width; a back that wraps forward at its sides must not count) and in the central 80% (open frames
// touch the sitter at their posts). Returns the one to use, and the back's top in *topY.
std::map<int, float> backProfile(const SeatGeometry& g, float* topY) {
  const SeatFrame& frame = g.seg.frame;
  const auto& mesh = g.mesh;
  std::map<int, float> midProfile, wideProfile;
  *topY = -1e30f;
  std::vector<glm::vec3> pts;
  for (size_t t = 0; t < mesh.triangleCount(); ++t) {
    const Part p = g.seg.labels[t];
    if (p != Part::Back && p != Part::Headrest) continue;
    const glm::vec3 n = mesh.faceNormalScaled(t);
    const float len = glm::length(n);
    if (!(len > 0)) continue;
    const bool facesSeat = glm::dot(n / len, frame.forward) > 0.2f;
    pts.clear();
    sampleTriangle(mesh.vertex(t, 0), mesh.vertex(t, 1), mesh.vertex(t, 2), 0.01f, &pts);
    for (const auto& q : pts) {
      const glm::vec3 l = frame.toLocal(q);
      const float across = std::fabs(l.x - g.uMid);
      if (across > 0.4f * g.width || l.z > g.wFront) continue;
      *topY = std::max(*topY, q.y);
      if (!facesSeat) continue;
      const int bin = int(std::floor(q.y / 0.01f));
      for (auto* prof : {&wideProfile, &midProfile}) {
        if (prof == &midProfile && across > 0.1f * g.width) continue;
        auto it = prof->find(bin);
        if (it == prof->end() || l.z > it->second) (*prof)[bin] = l.z;
      }
    }
  }
  return midProfile.size() >= 0.7 * wideProfile.size() ? midProfile : wideProfile;
}

// Where the seat ends at the back (the SRP's w) and the back line. Two passes: the SRP height depends
// on where the back line meets the seat.
BackLine fitBackToSeat(const SeatGeometry& g, const std::map<int, float>& profile, float topY, float* wBackLine, float* srpY) {
  BackLine line;
  for (int pass = 0; pass < 2; ++pass) {
    // The face between its rounded lower and upper edges (2-2.5 cm each).
    std::vector<glm::vec2> pts2;  // (height above SRP, w)
    const float bottomY = (profile.begin()->first + 0.5f) * 0.01f;
    for (const auto& [bin, w] : profile) {
      const float y = (bin + 0.5f) * 0.01f;
      if (y > std::max(*srpY, bottomY) + 0.02f && y < topY - 0.025f) pts2.push_back({y - *srpY, w});
    }
    if (pts2.size() < 3)
      for (const auto& [bin, w] : profile) pts2.push_back({(bin + 0.5f) * 0.01f - *srpY, w});
    line = fitBackLine(pts2);
    // The back line at seat level ends the depth (through rounded lower edges of back cushions and the
    // gap under an office-chair back); a back whose face starts more than 12 cm above the seat (a
    // floating folding-chair panel) lets the buttocks pass under it: the seat's own rear edge then.
    bool reachesSeat = false;
    for (const auto& [bin, w] : profile) {
      const float y = (bin + 0.5f) * 0.01f;
      if (y > *srpY - 0.02f && y < *srpY + 0.12f) reachesSeat = true;
    }
    // The line may pass up to 3 cm behind the visible rear of the seat top (a back cushion's foot hides
    // the seat's last centimetres).
    *wBackLine = reachesSeat ? std::clamp(line.w0, g.wRearExtended - 0.03f, g.wFront) : g.wRearExtended;
    *srpY = g.plane.at(g.uMid, *wBackLine);
  }
  return line;
}

// The back: the seat's rear end and the SRP, the seat-to-back angle, the backrest top and the lumbar
// point (the largest forward bulge over the back line in the lower back).
void measureBack(const SeatGeometry& g, SeatMeasurement* m, float* wBackLine, float* srpY) {
  DesignParameters& dp = m->parameters;
  *wBackLine = g.wRearExtended;
  *srpY = g.plane.at(g.uMid, *wBackLine);
  if (!g.seg.hasBack) return;
  float topY;
  const std::map<int, float> profile = backProfile(g, &topY);
  if (!(topY > -1e29f) || profile.empty()) return;
  const BackLine line = fitBackToSeat(g, profile, topY, wBackLine, srpY);
  const float k = line.slope, w0 = line.w0;
  const float reclineDeg = float(std::atan(-k)) * kRadToDeg;
  dp.seatToBackAngle_deg = 90.0f + reclineDeg - dp.seatAngle_deg;
  dp.backrestTop_m = topY - *srpY;
  float bestBulge = 0, bestY = 0;
  for (const auto& [bin, w] : profile) {
    const float y = (bin + 0.5f) * 0.01f - *srpY;
    if (y < 0.10f || y > std::min(0.45f, 0.7f * (topY - *srpY))) continue;  // BIFMA G1: lumbar 15-25 cm
    const float bulge = w - (w0 + k * y);
    if (bulge > bestBulge) { bestBulge = bulge; bestY = y; }
  }
  if (bestBulge >= 0.006f) dp.lumbarHeight_m = bestY;
}

}  // namespace

SeatMeasurement measureSeat(const TriangleMesh& mesh, const SegmentationResult& seg, size_t index) {
  SeatGeometry g(mesh, seg, index);
  SeatMeasurement m;
  DesignParameters& dp = m.parameters;
  findSeatEdges(g);
  sampleSeatTop(g);
  fitSeatPlane(g, &dp);
  measureSeatFront(g, &m);
  measureSeatWidth(g, &m);
  float wBackLine, srpY;
  measureBack(g, &m, &wBackLine, &srpY);
  dp.seatDepth_m = g.wFront - wBackLine;
  m.referencePoint = seg.frame.toWorld(glm::vec3(g.uMid, srpY, wBackLine));
  const float wMid = 0.5f * (g.wFront + wBackLine);
  m.centre = seg.frame.toWorld(glm::vec3(g.uMid, g.plane.at(g.uMid, wMid), wMid));
  const SeatPiece& seat = g.seat;
  const ArmInfo* arm = nullptr;
  if (seat.leftArm >= 0) arm = &seg.arms[seat.leftArm];
  if (seat.rightArm >= 0 && (!arm || seg.arms[seat.rightArm].topY > arm->topY)) arm = &seg.arms[seat.rightArm];
  if (arm) dp.armrestHeight_m = arm->topY - srpY;
  return m;
}

}  // namespace chairfit
