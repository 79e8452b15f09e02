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

}  // namespace

SeatMeasurement measureSeat(const TriangleMesh& mesh, const SegmentationResult& seg, size_t index) {
  const SeatPiece& seat = seg.seats[index];
  const SeatFrame& frame = seg.frame;
  const float c = seg.cellSize_m;
  SeatMeasurement m;
  DesignParameters& dp = m.parameters;

  const float uMid = 0.5f * (seat.uMin + seat.uMax);
  const float width = seat.uMax - seat.uMin;
  // Front and rear edges from the central 60% of the seat's width.
  std::vector<glm::vec3> central;
  for (const auto& p : seat.cells)
    if (std::fabs(p.x - uMid) < 0.3f * width) central.push_back(p);
  if (central.size() < 4) central = seat.cells;
  float wFront = robustEdge(central, c, true, true, 0.3f);
  float wRear = robustEdge(central, c, true, false, 0.3f);
  const float depthRegion = wFront - wRear;
  float topMax = -1e30f;
  for (const auto& p : central) topMax = std::max(topMax, p.y);

  // Samples of the seat's own surface near its top, for the true edges (see extendEdge).
  std::vector<glm::vec3> edgeSamples;
  {
    std::vector<glm::vec3> pts;
    for (size_t t = 0; t < mesh.triangleCount(); ++t) {
      if (seg.labels[t] != Part::Seat) continue;
      const glm::vec3 g = frame.toLocal((mesh.vertex(t, 0) + mesh.vertex(t, 1) + mesh.vertex(t, 2)) / 3.0f);
      if (g.x < seat.uMin - 0.08f || g.x > seat.uMax + 0.08f || g.z < wRear - 0.08f || g.z > wFront + 0.08f) continue;
      pts.clear();
      sampleTriangle(mesh.vertex(t, 0), mesh.vertex(t, 1), mesh.vertex(t, 2), 0.004f, &pts);
      for (const auto& q : pts) {
        const glm::vec3 l = frame.toLocal(q);
        if (l.y > topMax - 0.04f && l.y < topMax + 0.02f) edgeSamples.push_back(l);
      }
    }
  }
  auto coordsIn = [&](bool alongW, float lo, float hi) {
    std::vector<float> v;
    for (const auto& p : edgeSamples) {
      const float across = alongW ? p.x : p.z;
      if (across > lo && across < hi) v.push_back(alongW ? p.z : p.x);
    }
    return v;
  };
  wFront = extendEdge(coordsIn(true, uMid - 0.3f * width, uMid + 0.3f * width), wFront, +1);
  const float wRearExtended = extendEdge(coordsIn(true, uMid - 0.3f * width, uMid + 0.3f * width), wRear, -1);

  // Seat plane through the inner part of the top (edges are rounded).
  std::vector<glm::vec3> inner;
  for (const auto& p : seat.cells)
    if (std::fabs(p.x - uMid) < 0.35f * width && p.z > wRear + 0.15f * depthRegion && p.z < wFront - 0.1f * depthRegion)
      inner.push_back(p);
  if (inner.size() < 6) inner = seat.cells;
  const Plane plane = fitPlane(inner);
  dp.seatAngle_deg = float(std::atan(plane.b)) * kRadToDeg;

  // Foremost top point: the plane at the front edge, not above the highest cell in the front 3 cm.
  float frontMax = -1e30f;
  for (const auto& p : central)
    if (p.z > wFront - 0.03f) frontMax = std::max(frontMax, p.y);
  const float frontY = std::min(plane.at(uMid, wFront), frontMax > -1e29f ? frontMax : plane.at(uMid, wFront));
  dp.seatHeight_m = frontY - frame.floorY;
  m.frontPoint = frame.toWorld(glm::vec3(uMid, frontY, wFront));

  // Width: widest row in the middle of the depth; between the armrests when both are beside this seat.
  {
    std::map<int, std::pair<float, float>> rows;
    for (const auto& p : seat.cells) {
      if (p.z < wRear + 0.2f * depthRegion || p.z > wFront - 0.2f * depthRegion) continue;
      auto& r = rows.try_emplace(int(std::floor(p.z / c)), 1e30f, -1e30f).first->second;
      r.first = std::min(r.first, p.x);
      r.second = std::max(r.second, p.x);
    }
    float w = 0;
    for (const auto& [k, r] : rows) w = std::max(w, r.second - r.first + c);
    if (w <= 0) w = width;
    // Out to the real side edges.
    const auto sides = coordsIn(false, wRear + 0.2f * depthRegion, wFront - 0.2f * depthRegion);
    if (!seat.splitAbove) w += extendEdge(sides, seat.uMax, +1) - seat.uMax;
    if (!seat.splitBelow) w += seat.uMin - extendEdge(sides, seat.uMin, -1);
    dp.seatWidth_m = w;
    m.lateralMin_m = seat.uMin;
    m.lateralMax_m = seat.uMax;
    if (seat.leftArm >= 0 && seat.rightArm >= 0) {
      dp.seatWidth_m = seg.arms[seat.rightArm].innerU - seg.arms[seat.leftArm].innerU;
      m.lateralMin_m = seg.arms[seat.leftArm].innerU;
      m.lateralMax_m = seg.arms[seat.rightArm].innerU;
    }
  }

  // Backrest front-face profile in the seat's sagittal band: for each 1 cm of height, the foremost
  // point of a forward-facing back triangle.
  // The seat's rear end (the SRP's w): its real rear edge, or the back's front face where that is in
  // front of it.
  float wBackLine = wRearExtended;
  float srpY = plane.at(uMid, wBackLine);
  if (seg.hasBack) {
    // Front-face profiles: for each 1 cm of height, the foremost point of a forward-facing back triangle,
    // in the mid-sagittal band (the central 20% of the seat's width; a back that wraps forward at its
    // sides must not count) and in the central 80% (open frames touch the sitter at their posts).
    std::map<int, float> midProfile, wideProfile;  // height bin (cm above floor) -> foremost w
    float topY = -1e30f;
    std::vector<glm::vec3> pts;
    for (size_t t = 0; t < mesh.triangleCount(); ++t) {
      const Part p = seg.labels[t];
      if (p != Part::Back && p != Part::Headrest) continue;
      const glm::vec3 n = mesh.faceNormalScaled(t);
      const float len = glm::length(n);
      if (!(len > 0)) continue;
      const bool facesSeat = glm::dot(n / len, frame.forward) > 0.2f;
      pts.clear();
      sampleTriangle(mesh.vertex(t, 0), mesh.vertex(t, 1), mesh.vertex(t, 2), 0.01f, &pts);
      for (const auto& q : pts) {
        const glm::vec3 l = frame.toLocal(q);
        const float across = std::fabs(l.x - uMid);
        if (across > 0.4f * width || l.z > wFront) continue;
        topY = std::max(topY, q.y);
        if (!facesSeat) continue;
        const int bin = int(std::floor(q.y / 0.01f));
        for (auto* prof : {&wideProfile, &midProfile}) {
          if (prof == &midProfile && across > 0.1f * width) continue;
          auto it = prof->find(bin);
          if (it == prof->end() || l.z > it->second) (*prof)[bin] = l.z;
        }
      }
    }
    const std::map<int, float>& profile = midProfile.size() >= 0.7 * wideProfile.size() ? midProfile : wideProfile;
    if (topY > -1e29f && !profile.empty()) {
      // Two passes: the SRP height depends on where the back line meets the seat.
      BackLine line;
      for (int pass = 0; pass < 2; ++pass) {
        // The face between its rounded lower and upper edges (2-2.5 cm each).
        std::vector<glm::vec2> pts2;  // (height above SRP, w)
        const float bottomY = (profile.begin()->first + 0.5f) * 0.01f;
        for (const auto& [bin, w] : profile) {
          const float y = (bin + 0.5f) * 0.01f;
          if (y > std::max(srpY, bottomY) + 0.02f && y < topY - 0.025f) pts2.push_back({y - srpY, w});
        }
        if (pts2.size() < 3)
          for (const auto& [bin, w] : profile) pts2.push_back({(bin + 0.5f) * 0.01f - srpY, w});
        line = fitBackLine(pts2);
        // The back line at seat level ends the depth (through rounded lower edges of back cushions and
        // the gap under an office-chair back); a back whose face starts more than 12 cm above the seat
        // (a floating folding-chair panel) lets the buttocks pass under it: the seat's own rear edge then.
        bool reachesSeat = false;
        for (const auto& [bin, w] : profile) {
          const float y = (bin + 0.5f) * 0.01f;
          if (y > srpY - 0.02f && y < srpY + 0.12f) reachesSeat = true;
        }
        // The line may pass up to 3 cm behind the visible rear of the seat top (a back cushion's foot
        // hides the seat's last centimetres).
        wBackLine = reachesSeat ? std::clamp(line.w0, wRearExtended - 0.03f, wFront) : wRearExtended;
        srpY = plane.at(uMid, wBackLine);
      }
      const float k = line.slope, w0 = line.w0;
      const float reclineDeg = float(std::atan(-k)) * kRadToDeg;
      dp.seatToBackAngle_deg = 90.0f + reclineDeg - dp.seatAngle_deg;
      dp.backrestTop_m = topY - srpY;
      // Lumbar point: the largest forward bulge over the line in the lower back.
      float bestBulge = 0, bestY = 0;
      for (const auto& [bin, w] : profile) {
        const float y = (bin + 0.5f) * 0.01f - srpY;
        if (y < 0.10f || y > std::min(0.45f, 0.7f * (topY - srpY))) continue;  // BIFMA G1: lumbar 15-25 cm
        const float bulge = w - (w0 + k * y);
        if (bulge > bestBulge) { bestBulge = bulge; bestY = y; }
      }
      if (bestBulge >= 0.006f) dp.lumbarHeight_m = bestY;
    }
  }
  dp.seatDepth_m = wFront - wBackLine;
  m.referencePoint = frame.toWorld(glm::vec3(uMid, srpY, wBackLine));
  const float wMid = 0.5f * (wFront + wBackLine);
  m.centre = frame.toWorld(glm::vec3(uMid, plane.at(uMid, wMid), wMid));

  const ArmInfo* arm = nullptr;
  if (seat.leftArm >= 0) arm = &seg.arms[seat.leftArm];
  if (seat.rightArm >= 0 && (!arm || seg.arms[seat.rightArm].topY > arm->topY)) arm = &seg.arms[seat.rightArm];
  if (arm) dp.armrestHeight_m = arm->topY - srpY;
  return m;
}

}  // namespace chairfit
