// Automatic chair segmentation (our method, see chair_segmentation.h). Steps:
//  1. top-surface height map of upward-facing triangles (height_map.cpp) and its smooth regions;
//  2. the seat: the largest region a person fits on (>= 12 x 12 cm, above the floor), plus regions at
//     the same height beside it (separate sofa cushions);
//  3. the facing direction: of the seat's principal axes, the side where a wall of geometry faces the
//     seat from above it is the back (an opposite pair of equal walls is a pair of armrests);
//  4. seats: separate regions, creases between cushions, or the width one person needs (bench, sofa);
//  5. armrests: upward-facing regions beside the seat, 8-55 cm above it;
//  6. labels: the seat slab, then the back (above the seat, from its rear), arms, and the rest.
#include "chairfit/chair/chair_segmentation.h"

#include <algorithm>
#include <cmath>
#include <numeric>

#include "chairfit/chair/height_map.h"

namespace chairfit {
namespace {

constexpr float kPi = 3.14159265358979f;
constexpr float kMinSeatSide = 0.12f;   // a seat must be at least 12 cm in both directions
constexpr float kMinSeatArea = 0.015f;  // m^2 (a 14 cm disc stool top is 0.015 m^2)

struct Region {
  std::vector<int> cells;  // height-map cell indices
  float area = 0;
  float medianY = 0;
  glm::vec2 centroid{0};
  glm::vec2 axis0{1, 0}, axis1{0, 1};  // principal axes in XZ
  float extent0 = 0, extent1 = 0;       // extents along the axes
};

float median(std::vector<float> v) {
  if (v.empty()) return 0;
  const size_t m = v.size() / 2;
  std::nth_element(v.begin(), v.begin() + m, v.end());
  return v[m];
}

Region describeRegion(const HeightMap& map, std::vector<int> cells) {
  Region r;
  r.cells = std::move(cells);
  const float c2 = map.cellSize() * map.cellSize();
  r.area = float(r.cells.size()) * c2;
  std::vector<float> ys;
  ys.reserve(r.cells.size());
  glm::dvec2 sum(0);
  for (int id : r.cells) {
    const glm::vec2 p = map.cellCentre(id % map.width(), id / map.width());
    sum += glm::dvec2(p);
    ys.push_back(map.height(id % map.width(), id / map.width()));
  }
  r.medianY = median(ys);
  r.centroid = glm::vec2(sum / double(std::max<size_t>(1, r.cells.size())));
  double sxx = 0, szz = 0, sxz = 0;
  for (int id : r.cells) {
    const glm::vec2 d = map.cellCentre(id % map.width(), id / map.width()) - r.centroid;
    sxx += d.x * d.x; szz += d.y * d.y; sxz += d.x * d.y;
  }
  const double ang = 0.5 * std::atan2(2 * sxz, sxx - szz);
  r.axis0 = glm::vec2(float(std::cos(ang)), float(std::sin(ang)));
  r.axis1 = glm::vec2(-r.axis0.y, r.axis0.x);
  float a0 = 1e30f, b0 = -1e30f, a1 = 1e30f, b1 = -1e30f;
  for (int id : r.cells) {
    const glm::vec2 d = map.cellCentre(id % map.width(), id / map.width()) - r.centroid;
    const float p0 = glm::dot(d, r.axis0), p1 = glm::dot(d, r.axis1);
    a0 = std::min(a0, p0); b0 = std::max(b0, p0); a1 = std::min(a1, p1); b1 = std::max(b1, p1);
  }
  r.extent0 = b0 - a0 + map.cellSize();
  r.extent1 = b1 - a1 + map.cellSize();
  return r;
}

struct TriangleInfo {
  glm::vec3 centroid;
  glm::vec3 normal;  // unit
  float area;
};

}  // namespace

void sampleTriangle(const glm::vec3& a, const glm::vec3& b, const glm::vec3& c, float spacing, std::vector<glm::vec3>* out) {
  const float longest = std::max({glm::length(b - a), glm::length(c - b), glm::length(a - c)});
  const int n = std::clamp(int(std::ceil(longest / spacing)), 1, 40);
  for (int i = 0; i <= n; ++i)
    for (int j = 0; j <= n - i; ++j) {
      const float s = float(i) / n, t = float(j) / n;
      out->push_back(a + (b - a) * s + (c - a) * t);
    }
}

Status segmentChair(const TriangleMesh& mesh, const std::vector<Part>& prior, const std::vector<OmiSeat>& omiSeats,
                    const SegmentationOptions& options, SegmentationResult* out) {
  *out = SegmentationResult{};
  const size_t nt = mesh.triangleCount();
  out->labels = prior;
  out->labels.resize(nt, Part::Unknown);
  const Aabb bounds = boundsOf(mesh.positions);
  const float floorY = bounds.min.y;
  const glm::vec3 size = bounds.size();
  out->frame.floorY = floorY;

  std::vector<TriangleInfo> info(nt);
  for (size_t t = 0; t < nt; ++t) {
    const glm::vec3 n = mesh.faceNormalScaled(t);
    const float len = glm::length(n);
    info[t] = {(mesh.vertex(t, 0) + mesh.vertex(t, 1) + mesh.vertex(t, 2)) / 3.0f, len > 0 ? n / len : glm::vec3(0), 0.5f * len};
  }

  // 1. Height map of the seat candidates: seat-labelled triangles when some are labelled, otherwise
  //    every triangle not already known to be something else.
  const bool seatKnown = std::find(prior.begin(), prior.end(), Part::Seat) != prior.end();
  std::vector<uint32_t> seatSource, openSource;
  for (uint32_t t = 0; t < nt; ++t) {
    if (out->labels[t] == Part::Unknown || out->labels[t] == Part::Seat) openSource.push_back(t);
    if (seatKnown ? out->labels[t] == Part::Seat : out->labels[t] == Part::Unknown) seatSource.push_back(t);
  }
  const float extentXZ = std::max(size.x, size.z);
  HeightMapOptions hmo;
  hmo.cellSize = std::max({0.003f, extentXZ / 300.0f, std::sqrt(size.x * size.z / 360000.0f)});
  hmo.cellSize = std::min(hmo.cellSize, std::max(0.02f, extentXZ / 600.0f));
  out->cellSize_m = hmo.cellSize;
  const HeightMap seatMap(mesh, seatSource, bounds, hmo);
  const float c = seatMap.cellSize();

  // 2. The seat region.
  const float minSeatHeight = floorY + std::max(0.05f, 0.08f * size.y);
  std::vector<int> labels;
  const int regionCount = seatMap.regions(0.035f, minSeatHeight, &labels);
  std::vector<std::vector<int>> cellsOf(regionCount);
  for (size_t id = 0; id < labels.size(); ++id)
    if (labels[id] >= 0) cellsOf[labels[id]].push_back(int(id));
  std::vector<Region> regions;
  for (auto& cells : cellsOf) {
    if (float(cells.size()) * c * c < kMinSeatArea * 0.25f) continue;
    regions.push_back(describeRegion(seatMap, std::move(cells)));
  }
  auto fitsPerson = [](const Region& r) {
    return r.area >= kMinSeatArea && r.extent0 >= kMinSeatSide && r.extent1 >= kMinSeatSide;
  };
  int best = -1;
  if (!omiSeats.empty()) {
    const glm::vec3 mid = 0.5f * (omiSeats[0].back + omiSeats[0].knee);
    float bestD = 1e30f;
    for (size_t i = 0; i < regions.size(); ++i) {
      if (!fitsPerson(regions[i])) continue;
      const float d = glm::length(regions[i].centroid - glm::vec2(mid.x, mid.z)) + std::fabs(regions[i].medianY - mid.y);
      if (d < bestD) { bestD = d; best = int(i); }
    }
  } else {
    for (size_t i = 0; i < regions.size(); ++i)
      if (fitsPerson(regions[i]) && (best < 0 || regions[i].area > regions[best].area)) best = int(i);
  }
  if (best < 0)
    return Status::error(StatusCode::NoSeat, "no surface a person could sit on: no upward-facing area of at least 12 x 12 cm above the floor");
  // Regions at a seat's height beside it (not under or inside it): more cushions of the same sofa.
  auto bboxOf = [&](const Region& r) {
    glm::vec4 b(1e30f, 1e30f, -1e30f, -1e30f);
    for (int id : r.cells) {
      const glm::vec2 p = seatMap.cellCentre(id % seatMap.width(), id / seatMap.width());
      b = glm::vec4(std::min(b.x, p.x), std::min(b.y, p.y), std::max(b.z, p.x), std::max(b.w, p.y));
    }
    return b;
  };
  std::vector<glm::vec4> boxes;
  for (const auto& r : regions) boxes.push_back(bboxOf(r));
  auto groupFor = [&](int seed) {
    std::vector<int> g{seed};
    for (bool grew = true; grew;) {
      grew = false;
      for (size_t i = 0; i < regions.size(); ++i) {
        if (std::find(g.begin(), g.end(), int(i)) != g.end() || !fitsPerson(regions[i])) continue;
        if (regions[i].area < 0.3f * regions[seed].area || std::fabs(regions[i].medianY - regions[seed].medianY) > 0.04f) continue;
        // Beside (and near) at least one member, overlapping none.
        bool overlaps = false, besideOne = false;
        const glm::vec4 bi = boxes[i];
        for (int m : g) {
          const glm::vec4 bg = boxes[m];
          const float ox = std::min(bi.z, bg.z) - std::max(bi.x, bg.x), oz = std::min(bi.w, bg.w) - std::max(bi.y, bg.y);
          if (ox >= 0.05f && oz >= 0.05f) overlaps = true;
          const bool sideBySide = (ox < 0.05f && oz > 0.5f * std::min(bi.w - bi.y, bg.w - bg.y)) ||
                                  (oz < 0.05f && ox > 0.5f * std::min(bi.z - bi.x, bg.z - bg.x));
          if (sideBySide && std::max(-ox, -oz) < 0.25f) besideOne = true;
        }
        if (!overlaps && besideOne) { g.push_back(int(i)); grew = true; }
      }
    }
    return g;
  };
  auto groupArea = [&](const std::vector<int>& g) {
    float a = 0;
    for (int m : g) a += regions[m].area;
    return a;
  };
  // Without OMI_seat, the seat is the group with the most sitting area (three sofa cushions outweigh the
  // deck visible around them).
  std::vector<int> group = groupFor(best);
  if (omiSeats.empty()) {
    for (size_t i = 0; i < regions.size(); ++i) {
      if (int(i) == best || !fitsPerson(regions[i])) continue;
      auto g = groupFor(int(i));
      if (groupArea(g) > groupArea(group)) { group = std::move(g); best = int(i); }
    }
  }
  std::vector<int> groupCells;
  for (int g : group) groupCells.insert(groupCells.end(), regions[g].cells.begin(), regions[g].cells.end());
  const Region seatAll = describeRegion(seatMap, groupCells);
  const float seatY = seatAll.medianY;

  // 3. Facing direction.
  glm::vec2 forward2(0, 1);
  const std::vector<uint32_t>& wallSource = openSource;
  const bool backKnown = std::find(prior.begin(), prior.end(), Part::Back) != prior.end();
  if (!omiSeats.empty()) {
    const glm::vec3 d = omiSeats[0].knee - omiSeats[0].back;
    if (glm::length(glm::vec2(d.x, d.z)) > 1e-4f) forward2 = glm::normalize(glm::vec2(d.x, d.z));
    out->hasBack = true;  // refined below from geometry
  }
  {
    // Walls above the seat that face its centre: their area-weighted horizontal normals add up to the
    // sitter's forward direction (a pair of armrests cancels out). Then snap to the nearest world or
    // seat axis when within 30 degrees.
    glm::dvec2 sum(0);
    double total = 0;
    std::vector<glm::vec2> wallNormals;
    std::vector<float> wallAreas;
    const glm::vec2 half(0.5f * std::max(seatAll.extent0, seatAll.extent1) + 0.45f);
    for (uint32_t t = 0; t < nt; ++t) {
      const Part p = out->labels[t];
      if (backKnown ? p != Part::Back && p != Part::Headrest : p != Part::Unknown && !(p == Part::Seat && seatKnown)) continue;
      const auto& ti = info[t];
      if (ti.centroid.y < seatY + 0.05f || ti.centroid.y > seatY + 1.2f || std::fabs(ti.normal.y) > 0.8f) continue;  // backs up to 53 deg reclined
      const glm::vec2 d = glm::vec2(ti.centroid.x, ti.centroid.z) - seatAll.centroid;
      if (std::fabs(d.x) > half.x || std::fabs(d.y) > half.y) continue;
      const glm::vec2 n2(ti.normal.x, ti.normal.z);
      if (glm::dot(n2, -d) <= 0.25f * glm::length(d)) continue;  // must face the seat centre
      sum += glm::dvec2(n2) * double(ti.area);
      total += ti.area;
      wallNormals.push_back(glm::normalize(n2));
      wallAreas.push_back(ti.area);
    }
    const float net = float(glm::length(sum));
    const float minWall = std::max(0.01f, 0.05f * seatAll.area);
    glm::vec2 cand[8] = {{1, 0}, {-1, 0}, {0, 1}, {0, -1}, seatAll.axis0, -seatAll.axis0, seatAll.axis1, -seatAll.axis1};
    if (net >= minWall && net > 0.2f * float(total)) {
      out->hasBack = true;
      const glm::vec2 coarse = glm::normalize(glm::vec2(sum));
      glm::vec2 bestDir = coarse;
      float bestDot = std::cos(30.0f * kPi / 180.0f);
      bool snapped = false;
      for (const auto& cd : cand)
        if (glm::dot(cd, coarse) > bestDot) { bestDot = glm::dot(cd, coarse); bestDir = cd; snapped = true; }
      if (!snapped) {
        // A back plus one armrest (a chaise longue) pulls the sum sideways: take the candidate direction
        // that the most wall area faces, unless it and its opposite are an equal pair (two armrests).
        float score[8] = {0};
        for (int k = 0; k < 8; ++k)
          for (size_t w = 0; w < wallNormals.size(); ++w) {
            const float d = glm::dot(wallNormals[w], cand[k]);
            if (d > 0.866f) score[k] += wallAreas[w];
          }
        int k = int(std::max_element(score, score + 8) - score);
        const int opposite = k ^ 1;  // cand[] holds opposite pairs side by side
        if (score[opposite] > 0.6f * score[k]) {
          const int p0 = (k & ~1) == 0 ? 2 : (k & ~1) == 2 ? 0 : (k & ~1) == 4 ? 6 : 4;
          k = score[p0] >= score[p0 + 1] ? p0 : p0 + 1;
        }
        bestDir = cand[k];
      }
      if (omiSeats.empty()) forward2 = bestDir;
    } else if (omiSeats.empty()) {
      out->hasBack = false;  // no back: +Z, glTF's forward for a sitter
    }
  }
  SeatFrame& frame = out->frame;
  frame.forward = glm::vec3(forward2.x, 0, forward2.y);
  frame.right = glm::normalize(glm::cross(frame.forward, glm::vec3(0, 1, 0)));

  // Local coordinates of the seat's cells.
  auto cellLocal = [&](int id) {
    const glm::vec2 p = seatMap.cellCentre(id % seatMap.width(), id / seatMap.width());
    return frame.toLocal(glm::vec3(p.x, seatMap.height(id % seatMap.width(), id / seatMap.width()), p.y));
  };

  // 4. Seats: separate regions, or creases / the per-person width within one region.
  std::vector<std::vector<glm::vec3>> pieces;
  for (int g : group) {
    std::vector<glm::vec3> cells;
    for (int id : regions[g].cells) cells.push_back(cellLocal(id));
    pieces.push_back(std::move(cells));
  }
  auto uRange = [](const std::vector<glm::vec3>& cells) {
    float a = 1e30f, b = -1e30f;
    for (const auto& p : cells) { a = std::min(a, p.x); b = std::max(b, p.x); }
    return std::pair<float, float>(a, b);
  };
  std::sort(pieces.begin(), pieces.end(), [&](const auto& x, const auto& y) { return uRange(x).first > uRange(y).first; });
  // (Sorted from the sitter's left, i.e. larger u is right: we order left to right = ascending u.)
  std::reverse(pieces.begin(), pieces.end());

  std::vector<std::vector<glm::vec3>> seats;
  std::vector<std::pair<bool, bool>> seatCuts;  // per seat: its (uMin, uMax) edge is a split, not a real edge
  for (auto& piece : pieces) {
    const auto [u0, u1] = uRange(piece);
    const float width = u1 - u0 + c;
    if (width < 1.5f * options.personWidth_m) {
      seats.push_back(std::move(piece));
      seatCuts.push_back({false, false});
      continue;
    }
    // Lateral height profile across the middle of the depth: creases between cushions dip or gap.
    float w0 = 1e30f, w1 = -1e30f;
    for (const auto& p : piece) { w0 = std::min(w0, p.z); w1 = std::max(w1, p.z); }
    // Bins of two cells (at least 1 cm), so that a contiguous region fills every bin.
    const float bw = std::max(2.0f * c, 0.01f);
    const int bins = std::max(1, int(std::ceil(width / bw)));
    std::vector<float> prof(bins, -1e30f);
    for (const auto& p : piece) {
      if (p.z < w0 + 0.3f * (w1 - w0) || p.z > w1 - 0.3f * (w1 - w0)) continue;
      const int b = std::clamp(int((p.x - u0) / bw), 0, bins - 1);
      prof[b] = std::max(prof[b], p.y);
    }
    std::vector<float> filled;
    for (float v : prof) if (v > -1e29f) filled.push_back(v);
    const float typical = median(filled);
    std::vector<int> cuts;  // bin indices where the profile dips >= 1 cm below typical or is empty
    bool inDip = false;
    int dipStart = 0;
    for (int b = 0; b < bins; ++b) {
      const bool dip = prof[b] < typical - 0.01f;
      if (dip && !inDip) { inDip = true; dipStart = b; }
      if (!dip && inDip) {
        inDip = false;
        const float dipWidth = (b - dipStart) * bw;
        if (dipWidth < 0.10f) cuts.push_back((dipStart + b) / 2);
      }
    }
    std::vector<float> cutU;
    float last = u0;
    for (int b : cuts) {
      const float u = u0 + (b + 0.5f) * bw;
      if (u - last >= 0.3f && u1 - u >= 0.3f) { cutU.push_back(u); last = u; }
    }
    // No cushion seams: a plain bench or sofa seats one person per personWidth, but only when the seat is
    // clearly wider than deep (an oversized armchair is still one seat). Width/depth >= 1.6: a real
    // two-seat sofa is ~1.3 x 0.55 m (2.4), an armchair ~0.6 x 0.55 (1.1).
    const bool hadCreases = !cutU.empty();
    if (cutU.empty() && width >= 1.6f * (w1 - w0 + c)) {
      // Benches and sofas are never bar height: a seat above 0.5 m is taken as drawn at game scale
      // (real sofa seats are 0.38-0.48 m high) when counting people.
      const float seatH = seatY - floorY;
      const float realWidth = width * (seatH > 0.5f ? 0.5f / seatH : 1.0f);
      const int n = std::max(1, int(std::floor(realWidth / options.personWidth_m + 1e-3f)));
      for (int i = 1; i < n; ++i) cutU.push_back(u0 - 0.5f * c + width * float(i) / float(n));
    }
    std::vector<std::vector<glm::vec3>> split(cutU.size() + 1);
    for (const auto& p : piece) {
      const size_t s = size_t(std::upper_bound(cutU.begin(), cutU.end(), p.x) - cutU.begin());
      split[s].push_back(p);
    }
    for (size_t k = 0; k < split.size(); ++k) {
      if (split[k].empty()) continue;
      seats.push_back(std::move(split[k]));
      // Seats split at a crease keep real edges; seats split by the per-person width do not.
      const bool byWidth = !hadCreases;
      seatCuts.push_back({byWidth && k > 0, byWidth && k + 1 < split.size()});
    }
  }

  // 5. Armrests: upward-facing regions beside the seat, 8-55 cm above it, spanning part of its depth.
  float seatU0 = 1e30f, seatU1 = -1e30f, seatW0 = 1e30f, seatW1 = -1e30f;
  for (const auto& s : seats)
    for (const auto& p : s) {
      seatU0 = std::min(seatU0, p.x); seatU1 = std::max(seatU1, p.x);
      seatW0 = std::min(seatW0, p.z); seatW1 = std::max(seatW1, p.z);
    }
  const float seatDepthGuess = seatW1 - seatW0 + c;
  {
    // Per side, the top-surface cells beside the seat: an armrest when they cover at least 35% of the
    // seat's depth (a U-shaped frame whose arms and back top are one surface still counts per side).
    // Labelled armrests when the file has them; otherwise every triangle not known to be something else.
    std::vector<uint32_t> armSource;
    for (uint32_t t = 0; t < nt; ++t)
      if (prior[t] == Part::Arm) armSource.push_back(t);
    const HeightMap openMap(mesh, armSource.empty() ? openSource : armSource, bounds, hmo);
    const float rowSize = std::max(c, 0.01f);
    const int depthRows = std::max(1, int(std::ceil(seatDepthGuess / rowSize)));
    for (int side = -1; side <= 1; side += 2) {
      std::vector<float> ys;
      std::vector<char> rows(depthRows, 0);
      for (int k = 0; k < openMap.depth(); ++k)
        for (int i = 0; i < openMap.width(); ++i) {
          if (!openMap.valid(i, k)) continue;
          const float y = openMap.height(i, k);
          if (y < seatY + 0.08f || y > seatY + 0.55f) continue;
          const glm::vec2 p = openMap.cellCentre(i, k);
          const glm::vec3 l = frame.toLocal(glm::vec3(p.x, y, p.y));
          const bool beside = side > 0 ? l.x > seatU1 - 0.04f && l.x < seatU1 + 0.4f : l.x < seatU0 + 0.04f && l.x > seatU0 - 0.4f;
          if (!beside || l.z < seatW0 || l.z > seatW1) continue;
          ys.push_back(y);
          rows[std::clamp(int((l.z - seatW0) / rowSize), 0, depthRows - 1)] = 1;
        }
      const int covered = int(std::count(rows.begin(), rows.end(), 1));
      if (covered >= 0.35f * depthRows && ys.size() >= 4) {
        ArmInfo arm;
        arm.topY = median(ys);
        arm.side = float(side);
        out->arms.push_back(arm);
      }
    }
  }

  // 6. Labels. Seat slab: top-surface cells of the seats, down to the slab's underside.
  std::vector<float> topAt(seatMap.width() * seatMap.depth(), HeightMap::kEmpty);
  for (int id : groupCells) topAt[id] = seatMap.height(id % seatMap.width(), id / seatMap.width());
  {
    // Thickness: the highest downward-facing surface under each seat cell.
    std::vector<float> bottomAt(topAt.size(), HeightMap::kEmpty);
    for (uint32_t t : seatSource) {
      if (info[t].normal.y > -0.5f) continue;
      std::vector<glm::vec3> pts;
      sampleTriangle(mesh.vertex(t, 0), mesh.vertex(t, 1), mesh.vertex(t, 2), c, &pts);
      for (const auto& p : pts) {
        int i, k;
        if (!seatMap.cellOf(p.x, p.z, &i, &k)) continue;
        const size_t id = seatMap.index(i, k);
        if (topAt[id] <= HeightMap::kEmpty || p.y > topAt[id] - 0.003f) continue;
        bottomAt[id] = std::max(bottomAt[id], p.y);
      }
    }
    std::vector<float> th;
    for (int id : groupCells)
      if (bottomAt[id] > HeightMap::kEmpty) th.push_back(topAt[id] - bottomAt[id]);
    out->seatThickness_m = th.size() > groupCells.size() / 4 ? std::clamp(median(th), 0.005f, 0.3f) : 0.03f;
  }
  const int dil = std::max(1, int(std::ceil(0.015f / c)));
  auto seatTopNear = [&](const glm::vec3& p) {
    int i, k;
    if (!seatMap.cellOf(p.x, p.z, &i, &k)) return HeightMap::kEmpty;
    float best = HeightMap::kEmpty;
    for (int dk = -dil; dk <= dil; ++dk)
      for (int di = -dil; di <= dil; ++di) {
        const int ii = i + di, kk = k + dk;
        if (ii < 0 || kk < 0 || ii >= seatMap.width() || kk >= seatMap.depth()) continue;
        best = std::max(best, topAt[seatMap.index(ii, kk)]);
      }
    return best;
  };
  const float seatRearY = [&] {
    std::vector<float> ys;
    for (const auto& s : seats)
      for (const auto& p : s)
        if (p.z < seatW0 + 0.15f * seatDepthGuess) ys.push_back(p.y);
    return ys.empty() ? seatY : median(ys);
  }();
  const float halfBand = 0.05f;
  for (uint32_t t = 0; t < nt; ++t) {
    Part& label = out->labels[t];
    const bool open = label == Part::Unknown || (label == Part::Seat && !seatKnown);
    // A name-labelled "seat" mesh that also holds the back and arms (one mesh for the whole upper chair)
    // is re-segmented above the seat surface.
    const bool demotedSeat = label == Part::Seat && seatKnown;
    if (!open && !demotedSeat) continue;
    const glm::vec3 g = info[t].centroid;
    const glm::vec3 l = frame.toLocal(g);
    const float top = seatTopNear(g);
    if (top > HeightMap::kEmpty && g.y <= top + 0.012f && g.y >= top - out->seatThickness_m - 0.012f) {
      label = Part::Seat;
      continue;
    }
    if (demotedSeat && g.y < seatY + 0.03f) continue;  // keep the named seat below its surface
    const float above = g.y - seatRearY;
    const bool withinSeatWidth = l.x > seatU0 - halfBand && l.x < seatU1 + halfBand;
    const ArmInfo* arm = nullptr;
    for (const auto& a : out->arms)
      if ((a.side > 0 && l.x > seatU1 - 0.03f) || (a.side < 0 && l.x < seatU0 + 0.03f)) arm = &a;
    if (arm && above > 0.03f && g.y < arm->topY + 0.05f && l.z > seatW0 - 0.12f) { label = Part::Arm; continue; }
    // Above the seat surface, over its footprint or behind it: the backrest (and back cushions or pillows
    // that lean on the seat). Nothing else stands over a seat.
    if (out->hasBack && above > 0.02f && l.z < seatW0 + 0.5f * seatDepthGuess && (withinSeatWidth || !arm)) { label = Part::Back; continue; }
    if (arm && above > 0.03f && g.y < arm->topY + 0.05f) { label = Part::Arm; continue; }
    label = demotedSeat ? Part::Back : Part::Other;
    if (demotedSeat && !(out->hasBack && l.z < seatW1)) label = Part::Other;
  }

  // Arm inner faces, from the arm triangles' samples between the seat and the arm top.
  for (auto& arm : out->arms) {
    std::vector<float> us;
    for (uint32_t t = 0; t < nt; ++t) {
      if (out->labels[t] != Part::Arm) continue;
      std::vector<glm::vec3> pts;
      sampleTriangle(mesh.vertex(t, 0), mesh.vertex(t, 1), mesh.vertex(t, 2), 0.01f, &pts);
      for (const auto& p : pts) {
        const glm::vec3 l = frame.toLocal(p);
        if ((l.x > 0.5f * (seatU0 + seatU1)) != (arm.side > 0)) continue;
        if (p.y < seatRearY + 0.03f || p.y > arm.topY - 0.005f) continue;
        if (l.z < seatW0 || l.z > seatW1) continue;
        us.push_back(l.x);
      }
    }
    if (us.empty()) {
      arm.innerU = arm.side > 0 ? seatU1 + 0.5f * c : seatU0 - 0.5f * c;
    } else {
      // The innermost 2% of samples (robust against a stray vertex).
      std::sort(us.begin(), us.end());
      const size_t q = us.size() / 50;
      arm.innerU = arm.side > 0 ? us[q] : us[us.size() - 1 - q];
    }
  }

  for (size_t si = 0; si < seats.size(); ++si) {
    auto& cells = seats[si];
    SeatPiece piece;
    piece.splitBelow = seatCuts[si].first;
    piece.splitAbove = seatCuts[si].second;
    const auto [u0, u1] = uRange(cells);
    piece.uMin = u0 - 0.5f * c;
    piece.uMax = u1 + 0.5f * c;
    piece.cells = std::move(cells);
    for (size_t a = 0; a < out->arms.size(); ++a) {
      const auto& arm = out->arms[a];
      if (arm.side > 0 && arm.innerU - piece.uMax < 0.06f) piece.rightArm = int(a);
      if (arm.side < 0 && piece.uMin - arm.innerU < 0.06f) piece.leftArm = int(a);
    }
    out->seats.push_back(std::move(piece));
  }
  return Status::success();
}

}  // namespace chairfit
