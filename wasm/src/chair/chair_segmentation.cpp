// Automatic chair segmentation (our method, see chair_segmentation.h). segmentChair runs one function
// per stage over a SegmentationState:
//  1. buildSeatMap: top-surface height map of upward-facing triangles (height_map.cpp);
//  2. findSurfaceRegions + chooseSeatGroup: its smooth regions, and the seat: the largest region a person
//     fits on (>= 12 x 12 cm, above the floor) plus regions at the same height beside it (separate sofa
//     cushions);
//  3. findFacing: of the seat's principal axes, the side where a wall of geometry faces the seat from
//     above it is the back (an opposite pair of equal walls is a pair of armrests);
//  4. splitIntoSeats: separate regions, creases between cushions, or the width one person needs (bench, sofa);
//  5. findArmrests: upward-facing regions beside the seat, 8-55 cm above it;
//  6. measureSeatThickness + labelTriangles: the seat slab, then the back (above the seat, from its rear),
//     arms, and the rest; then findArmInnerFaces and makeSeatPieces for the result.
#include "chairfit/chair/chair_segmentation.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <memory>
#include <numeric>

#include "chairfit/chair/height_map.h"

namespace chairfit {
namespace {

constexpr float kPi = 3.14159265358979f;
constexpr float kMinSeatSide = 0.12f;   // a seat must be at least 12 cm in both directions
constexpr float kMinSeatArea = 0.015f;  // m^2 (a 14 cm disc stool top is 0.015 m^2)
// A seat the file labels on its own (seat_1, seat_2, ...) is a place for one person when it is at least
// 0.30 m each way: a little under the sitting hip breadth of 5th-percentile men and women (0.333 and
// 0.348 m, ANSUR II 2012), and far more than a seat slat (5-12 cm deep), which is labelled on its own too.
constexpr float kLabelledSeatSide = 0.30f;

struct Region {
  std::vector<int> cells;  // height-map cell indices
  float area = 0;
  float medianY = 0;
  glm::vec2 centroid{0};
  glm::vec2 axis0{1, 0}, axis1{0, 1};  // principal axes in XZ
  float extent0 = 0, extent1 = 0;       // extents along the axes
  int32_t labelledSeat = -1;            // the file's own seat the region lies on (PriorLabels::seatOf)
};

struct TriangleInfo {
  glm::vec3 centroid;
  glm::vec3 normal;  // unit
  float area;
};

// One seat of step 4: its top-surface cells (seat coordinates) and which of its lateral edges are cuts
// through one surface rather than real edges.
struct SeatCells {
  std::vector<glm::vec3> cells;
  bool cutBelow = false, cutAbove = false;
  int32_t labelledSeat = -1;
};

// What the stages pass on, filled in order.
struct SegmentationState {
  const TriangleMesh& mesh;
  const std::vector<Part> prior;              // the file's labels, one per triangle (out.labels changes in step 6)
  const std::vector<OmiSeat>& omiSeats;
  const SegmentationOptions& options;
  SegmentationResult& out;
  size_t nt = 0;
  Aabb bounds;
  glm::vec3 size{0};
  float floorY = 0;
  std::vector<TriangleInfo> info;
  bool seatKnown = false;                     // the file labels seat triangles
  std::vector<uint32_t> seatSource, openSource;  // step 1: seat candidates; triangles not known to be something else
  HeightMapOptions mapOptions;
  std::unique_ptr<HeightMap> seatMap;
  float cell = 0;
  std::vector<Region> regions;                // step 2
  std::vector<int> group;                     // the seat: indices into regions
  std::vector<int> groupCells;
  Region seatAll;
  float seatY = 0;
  std::vector<SeatCells> seats;               // step 4, from the sitter's left to right
  float seatU0 = 0, seatU1 = 0, seatW0 = 0, seatW1 = 0, seatDepthGuess = 0;  // step 5: the seats' extent
  std::vector<float> topAt;                   // step 6: seat top height per seat-map cell
  float seatRearY = 0;

  SegmentationState(const TriangleMesh& m, const std::vector<Part>& p, const std::vector<OmiSeat>& omi,
                    const SegmentationOptions& o, SegmentationResult& r)
      : mesh(m), prior(p), omiSeats(omi), options(o), out(r) {}
};

float median(std::vector<float> v) {
  if (v.empty()) return 0;
  const size_t m = v.size() / 2;
  std::nth_element(v.begin(), v.begin() + m, v.end());
  return v[m];
}

glm::vec2 cellXZ(const HeightMap& map, int id) { return map.cellCentre(id % map.width(), id / map.width()); }
float cellY(const HeightMap& map, int id) { return map.height(id % map.width(), id / map.width()); }

Region describeRegion(const HeightMap& map, std::vector<int> cells) {
  Region r;
  r.cells = std::move(cells);
  const float c2 = map.cellSize() * map.cellSize();
  r.area = float(r.cells.size()) * c2;
  std::vector<float> ys;
  ys.reserve(r.cells.size());
  glm::dvec2 sum(0);
  for (int id : r.cells) {
    sum += glm::dvec2(cellXZ(map, id));
    ys.push_back(cellY(map, id));
  }
  r.medianY = median(ys);
  r.centroid = glm::vec2(sum / double(std::max<size_t>(1, r.cells.size())));
  double sxx = 0, szz = 0, sxz = 0;
  for (int id : r.cells) {
    const glm::vec2 d = cellXZ(map, id) - r.centroid;
    sxx += d.x * d.x; szz += d.y * d.y; sxz += d.x * d.y;
  }
  const double ang = 0.5 * std::atan2(2 * sxz, sxx - szz);
  r.axis0 = glm::vec2(float(std::cos(ang)), float(std::sin(ang)));
  r.axis1 = glm::vec2(-r.axis0.y, r.axis0.x);
  float a0 = 1e30f, b0 = -1e30f, a1 = 1e30f, b1 = -1e30f;
  for (int id : r.cells) {
    const glm::vec2 d = cellXZ(map, id) - r.centroid;
    const float p0 = glm::dot(d, r.axis0), p1 = glm::dot(d, r.axis1);
    a0 = std::min(a0, p0); b0 = std::max(b0, p0); a1 = std::min(a1, p1); b1 = std::max(b1, p1);
  }
  r.extent0 = b0 - a0 + map.cellSize();
  r.extent1 = b1 - a1 + map.cellSize();
  return r;
}

bool fitsPerson(const Region& r) { return r.area >= kMinSeatArea && r.extent0 >= kMinSeatSide && r.extent1 >= kMinSeatSide; }

// Axis-aligned box of a region's cell centres: (xMin, zMin, xMax, zMax).
glm::vec4 regionBox(const HeightMap& map, const Region& r) {
  glm::vec4 b(1e30f, 1e30f, -1e30f, -1e30f);
  for (int id : r.cells) {
    const glm::vec2 p = cellXZ(map, id);
    b = glm::vec4(std::min(b.x, p.x), std::min(b.y, p.y), std::max(b.z, p.x), std::max(b.w, p.y));
  }
  return b;
}

float uMinOf(const std::vector<glm::vec3>& cells) {
  float a = 1e30f;
  for (const auto& p : cells) a = std::min(a, p.x);
  return a;
}

std::pair<float, float> uRange(const std::vector<glm::vec3>& cells) {
  float a = 1e30f, b = -1e30f;
  for (const auto& p : cells) { a = std::min(a, p.x); b = std::max(b, p.x); }
  return {a, b};
}

std::vector<TriangleInfo> describeTriangles(const TriangleMesh& mesh) {
  std::vector<TriangleInfo> info(mesh.triangleCount());
  for (size_t t = 0; t < info.size(); ++t) {
    const glm::vec3 n = mesh.faceNormalScaled(t);
    const float len = glm::length(n);
    info[t] = {(mesh.vertex(t, 0) + mesh.vertex(t, 1) + mesh.vertex(t, 2)) / 3.0f, len > 0 ? n / len : glm::vec3(0), 0.5f * len};
  }
  return info;
}

// 1. Height map of the seat candidates: seat-labelled triangles when some are labelled, otherwise every
//    triangle not already known to be something else.
void buildSeatMap(SegmentationState& st) {
  st.seatKnown = std::find(st.prior.begin(), st.prior.end(), Part::Seat) != st.prior.end();
  for (uint32_t t = 0; t < st.nt; ++t) {
    const Part p = st.out.labels[t];
    if (p == Part::Unknown || p == Part::Seat) st.openSource.push_back(t);
    if (st.seatKnown ? p == Part::Seat : p == Part::Unknown) st.seatSource.push_back(t);
  }
  const float extentXZ = std::max(st.size.x, st.size.z);
  HeightMapOptions& hmo = st.mapOptions;
  hmo.cellSize = std::max({0.003f, extentXZ / 300.0f, std::sqrt(st.size.x * st.size.z / 360000.0f)});
  hmo.cellSize = std::min(hmo.cellSize, std::max(0.02f, extentXZ / 600.0f));
  st.out.cellSize_m = hmo.cellSize;
  st.seatMap = std::make_unique<HeightMap>(st.mesh, st.seatSource, st.bounds, hmo);
  st.cell = st.seatMap->cellSize();
}

// A region over several of the file's own seats (cushions that touch leave no crease) becomes one
// region per seat when at least two of them hold a person (kLabelledSeatSide); the rest of its cells
// (piping, a frame strip) stay together as a region of their own.
std::vector<Region> splitByLabelledSeat(const SegmentationState& st, Region region) {
  const HeightMap& map = *st.seatMap;
  std::map<int32_t, std::vector<int>> cellsOfSeat;
  for (int id : region.cells) {
    const uint32_t t = map.triangle(id % map.width(), id / map.width());
    cellsOfSeat[t < st.out.seatOf.size() ? st.out.seatOf[t] : -1].push_back(id);
  }
  std::vector<Region> seats;
  std::vector<int> rest;
  for (auto& [seat, cells] : cellsOfSeat) {
    Region r = describeRegion(map, cells);
    if (seat >= 0 && r.extent0 >= kLabelledSeatSide && r.extent1 >= kLabelledSeatSide) {
      r.labelledSeat = seat;
      seats.push_back(std::move(r));
    } else {
      rest.insert(rest.end(), cells.begin(), cells.end());
    }
  }
  if (seats.size() < 2) return {std::move(region)};
  if (float(rest.size()) * st.cell * st.cell >= kMinSeatArea * 0.25f) seats.push_back(describeRegion(map, std::move(rest)));
  return seats;
}

// 2a. The smooth regions of the seat map above the floor, big enough to matter.
void findSurfaceRegions(SegmentationState& st) {
  const HeightMap& map = *st.seatMap;
  const float minSeatHeight = st.floorY + std::max(0.05f, 0.08f * st.size.y);
  std::vector<int> labels;
  const int regionCount = map.regions(0.035f, minSeatHeight, &labels);
  std::vector<std::vector<int>> cellsOf(regionCount);
  for (size_t id = 0; id < labels.size(); ++id)
    if (labels[id] >= 0) cellsOf[labels[id]].push_back(int(id));
  for (auto& cells : cellsOf) {
    if (float(cells.size()) * st.cell * st.cell < kMinSeatArea * 0.25f) continue;
    for (auto& r : splitByLabelledSeat(st, describeRegion(map, std::move(cells)))) st.regions.push_back(std::move(r));
  }
}

// The region a person fits on nearest the OMI_seat's back-knee midpoint, or the largest; -1 for none.
int seedRegion(const SegmentationState& st) {
  int best = -1;
  const auto& regions = st.regions;
  if (!st.omiSeats.empty()) {
    const glm::vec3 mid = 0.5f * (st.omiSeats[0].back + st.omiSeats[0].knee);
    float bestD = 1e30f;
    for (size_t i = 0; i < regions.size(); ++i) {
      if (!fitsPerson(regions[i])) continue;
      const float d = glm::length(regions[i].centroid - glm::vec2(mid.x, mid.z)) + std::fabs(regions[i].medianY - mid.y);
      if (d < bestD) { bestD = d; best = int(i); }
    }
    return best;
  }
  for (size_t i = 0; i < regions.size(); ++i)
    if (fitsPerson(regions[i]) && (best < 0 || regions[i].area > regions[best].area)) best = int(i);
  return best;
}

// Regions at the seed's height beside it (not under or inside it): more cushions of the same sofa.
std::vector<int> cushionsBeside(const std::vector<Region>& regions, const std::vector<glm::vec4>& boxes, int seed) {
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
}

// 2b. The seat: the seed region with the cushions beside it; without OMI_seat, the group with the most
//     sitting area (three sofa cushions outweigh the deck visible around them).
Status chooseSeatGroup(SegmentationState& st) {
  int best = seedRegion(st);
  if (best < 0)
    return Status::error(StatusCode::NoSeat, "no surface a person could sit on: no upward-facing area of at least 12 x 12 cm above the floor");
  const auto& regions = st.regions;
  std::vector<glm::vec4> boxes;
  for (const auto& r : regions) boxes.push_back(regionBox(*st.seatMap, r));
  auto groupArea = [&](const std::vector<int>& g) {
    float a = 0;
    for (int m : g) a += regions[m].area;
    return a;
  };
  st.group = cushionsBeside(regions, boxes, best);
  if (st.omiSeats.empty()) {
    for (size_t i = 0; i < regions.size(); ++i) {
      if (int(i) == best || !fitsPerson(regions[i])) continue;
      auto g = cushionsBeside(regions, boxes, int(i));
      if (groupArea(g) > groupArea(st.group)) { st.group = std::move(g); best = int(i); }
    }
  }
  for (int g : st.group) st.groupCells.insert(st.groupCells.end(), regions[g].cells.begin(), regions[g].cells.end());
  st.seatAll = describeRegion(*st.seatMap, st.groupCells);
  st.seatY = st.seatAll.medianY;
  return Status::success();
}

// The facing direction from walls of geometry that face the seat from above it: their area-weighted
// horizontal normals add up to the sitter's forward direction (a pair of armrests cancels out), snapped
// to the nearest world or seat axis when within 30 degrees. Sets hasBack; false when there are no walls.
bool facingFromWalls(SegmentationState& st, glm::vec2* forward) {
  const bool backKnown = std::find(st.prior.begin(), st.prior.end(), Part::Back) != st.prior.end();
  const Region& seat = st.seatAll;
  glm::dvec2 sum(0);
  double total = 0;
  std::vector<glm::vec2> wallNormals;
  std::vector<float> wallAreas;
  const glm::vec2 half(0.5f * std::max(seat.extent0, seat.extent1) + 0.45f);
  for (uint32_t t = 0; t < st.nt; ++t) {
    const Part p = st.out.labels[t];
    if (backKnown ? p != Part::Back && p != Part::Headrest : p != Part::Unknown && !(p == Part::Seat && st.seatKnown)) continue;
    const auto& ti = st.info[t];
    if (ti.centroid.y < st.seatY + 0.05f || ti.centroid.y > st.seatY + 1.2f || std::fabs(ti.normal.y) > 0.8f) continue;  // backs up to 53 deg reclined
    const glm::vec2 d = glm::vec2(ti.centroid.x, ti.centroid.z) - seat.centroid;
    if (std::fabs(d.x) > half.x || std::fabs(d.y) > half.y) continue;
    const glm::vec2 n2(ti.normal.x, ti.normal.z);
    if (glm::dot(n2, -d) <= 0.25f * glm::length(d)) continue;  // must face the seat centre
    sum += glm::dvec2(n2) * double(ti.area);
    total += ti.area;
    wallNormals.push_back(glm::normalize(n2));
    wallAreas.push_back(ti.area);
  }
  const float net = float(glm::length(sum));
  const float minWall = std::max(0.01f, 0.05f * seat.area);
  if (!(net >= minWall && net > 0.2f * float(total))) return false;
  const glm::vec2 cand[8] = {{1, 0}, {-1, 0}, {0, 1}, {0, -1}, seat.axis0, -seat.axis0, seat.axis1, -seat.axis1};
  const glm::vec2 coarse = glm::normalize(glm::vec2(sum));
  float bestDot = std::cos(30.0f * kPi / 180.0f);
  bool snapped = false;
  *forward = coarse;
  for (const auto& cd : cand)
    if (glm::dot(cd, coarse) > bestDot) { bestDot = glm::dot(cd, coarse); *forward = cd; snapped = true; }
  if (snapped) return true;
  // A back plus one armrest (a chaise longue) pulls the sum sideways: take the candidate direction that
  // the most wall area faces, unless it and its opposite are an equal pair (two armrests).
  float score[8] = {0};
  for (int k = 0; k < 8; ++k)
    for (size_t w = 0; w < wallNormals.size(); ++w)
      if (glm::dot(wallNormals[w], cand[k]) > 0.866f) score[k] += wallAreas[w];
  int k = int(std::max_element(score, score + 8) - score);
  const int opposite = k ^ 1;  // cand[] holds opposite pairs side by side
  if (score[opposite] > 0.6f * score[k]) {
    const int p0 = (k & ~1) == 0 ? 2 : (k & ~1) == 2 ? 0 : (k & ~1) == 4 ? 6 : 4;
    k = score[p0] >= score[p0 + 1] ? p0 : p0 + 1;
  }
  *forward = cand[k];
  return true;
}

// 3. Facing direction: OMI_seat's back-to-knee direction when given, else from the walls; +Z (glTF's
//    forward for a sitter) when nothing faces the seat.
void findFacing(SegmentationState& st) {
  glm::vec2 forward2(0, 1);
  if (!st.omiSeats.empty()) {
    const glm::vec3 d = st.omiSeats[0].knee - st.omiSeats[0].back;
    if (glm::length(glm::vec2(d.x, d.z)) > 1e-4f) forward2 = glm::normalize(glm::vec2(d.x, d.z));
    st.out.hasBack = true;  // refined below from geometry
  }
  glm::vec2 fromWalls;
  if (facingFromWalls(st, &fromWalls)) {
    st.out.hasBack = true;
    if (st.omiSeats.empty()) forward2 = fromWalls;
  } else if (st.omiSeats.empty()) {
    st.out.hasBack = false;
  }
  SeatFrame& frame = st.out.frame;
  frame.forward = glm::vec3(forward2.x, 0, forward2.y);
  frame.right = glm::normalize(glm::cross(frame.forward, glm::vec3(0, 1, 0)));
}

// Where the lateral height profile across the middle of the piece's depth dips >= 1 cm below its
// typical height (or is empty) over less than 10 cm: the creases between cushions, at least 0.3 m apart.
std::vector<float> creaseCuts(const std::vector<glm::vec3>& piece, float u0, float u1, float w0, float w1, float c) {
  const float width = u1 - u0 + c;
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
  return cutU;
}

// Splits one seat surface (a piece wider than 1.5 people) at its creases, or, on a seat clearly wider
// than deep, into one seat per personWidth.
void splitWidePiece(SegmentationState& st, std::vector<glm::vec3>& piece, int32_t labelledSeat) {
  const float c = st.cell;
  const auto [u0, u1] = uRange(piece);
  const float width = u1 - u0 + c;
  float w0 = 1e30f, w1 = -1e30f;
  for (const auto& p : piece) { w0 = std::min(w0, p.z); w1 = std::max(w1, p.z); }
  std::vector<float> cutU = creaseCuts(piece, u0, u1, w0, w1, c);
  // No cushion seams: a plain bench or sofa seats one person per personWidth, but only when the seat is
  // clearly wider than deep (an oversized armchair is still one seat). Width/depth >= 1.6: a real
  // two-seat sofa is ~1.3 x 0.55 m (2.4), an armchair ~0.6 x 0.55 (1.1).
  const bool hadCreases = !cutU.empty();
  if (cutU.empty() && width >= 1.6f * (w1 - w0 + c)) {
    // Benches and sofas are never bar height: a seat above 0.5 m is taken as drawn at game scale
    // (real sofa seats are 0.38-0.48 m high) when counting people.
    const float seatH = st.seatY - st.floorY;
    const float realWidth = width * (seatH > 0.5f ? 0.5f / seatH : 1.0f);
    const int n = std::max(1, int(std::floor(realWidth / st.options.personWidth_m + 1e-3f)));
    for (int i = 1; i < n; ++i) cutU.push_back(u0 - 0.5f * c + width * float(i) / float(n));
  }
  std::vector<std::vector<glm::vec3>> split(cutU.size() + 1);
  for (const auto& p : piece) {
    const size_t s = size_t(std::upper_bound(cutU.begin(), cutU.end(), p.x) - cutU.begin());
    split[s].push_back(p);
  }
  for (size_t k = 0; k < split.size(); ++k) {
    if (split[k].empty()) continue;
    // Seats split at a crease keep real edges; seats split by the per-person width do not.
    const bool byWidth = !hadCreases;
    st.seats.push_back({std::move(split[k]), byWidth && k > 0, byWidth && k + 1 < split.size(), labelledSeat});
  }
}

// 4. Seats: separate regions, or creases / the per-person width within one region; ordered from the
//    sitter's left to right (ascending u).
void splitIntoSeats(SegmentationState& st) {
  const HeightMap& map = *st.seatMap;
  const SeatFrame& frame = st.out.frame;
  struct Piece {
    std::vector<glm::vec3> cells;
    int32_t labelledSeat;
  };
  std::vector<Piece> pieces;
  for (int g : st.group) {
    Piece piece{{}, st.regions[g].labelledSeat};
    for (int id : st.regions[g].cells) {
      const glm::vec2 p = cellXZ(map, id);
      piece.cells.push_back(frame.toLocal(glm::vec3(p.x, cellY(map, id), p.y)));
    }
    pieces.push_back(std::move(piece));
  }
  std::sort(pieces.begin(), pieces.end(), [](const Piece& x, const Piece& y) { return uMinOf(x.cells) > uMinOf(y.cells); });
  std::reverse(pieces.begin(), pieces.end());
  for (auto& piece : pieces) {
    const auto [u0, u1] = uRange(piece.cells);
    if (u1 - u0 + st.cell < 1.5f * st.options.personWidth_m) st.seats.push_back({std::move(piece.cells), false, false, piece.labelledSeat});
    else splitWidePiece(st, piece.cells, piece.labelledSeat);
  }
  st.seatU0 = st.seatW0 = 1e30f;
  st.seatU1 = st.seatW1 = -1e30f;
  for (const auto& s : st.seats)
    for (const auto& p : s.cells) {
      st.seatU0 = std::min(st.seatU0, p.x); st.seatU1 = std::max(st.seatU1, p.x);
      st.seatW0 = std::min(st.seatW0, p.z); st.seatW1 = std::max(st.seatW1, p.z);
    }
  st.seatDepthGuess = st.seatW1 - st.seatW0 + st.cell;
}

// 5. Armrests: per side, the top-surface cells beside the seat 8-55 cm above it; an armrest when they
//    cover at least 35% of the seat's depth (a U-shaped frame whose arms and back top are one surface
//    still counts per side). Labelled armrests when the file has them; otherwise every triangle not known
//    to be something else.
void findArmrests(SegmentationState& st) {
  std::vector<uint32_t> armSource;
  for (uint32_t t = 0; t < st.nt; ++t)
    if (st.prior[t] == Part::Arm) armSource.push_back(t);
  const HeightMap openMap(st.mesh, armSource.empty() ? st.openSource : armSource, st.bounds, st.mapOptions);
  const SeatFrame& frame = st.out.frame;
  const float rowSize = std::max(st.cell, 0.01f);
  const int depthRows = std::max(1, int(std::ceil(st.seatDepthGuess / rowSize)));
  for (int side = -1; side <= 1; side += 2) {
    std::vector<float> ys;
    std::vector<char> rows(depthRows, 0);
    for (int k = 0; k < openMap.depth(); ++k)
      for (int i = 0; i < openMap.width(); ++i) {
        if (!openMap.valid(i, k)) continue;
        const float y = openMap.height(i, k);
        if (y < st.seatY + 0.08f || y > st.seatY + 0.55f) continue;
        const glm::vec2 p = openMap.cellCentre(i, k);
        const glm::vec3 l = frame.toLocal(glm::vec3(p.x, y, p.y));
        const bool beside = side > 0 ? l.x > st.seatU1 - 0.04f && l.x < st.seatU1 + 0.4f : l.x < st.seatU0 + 0.04f && l.x > st.seatU0 - 0.4f;
        if (!beside || l.z < st.seatW0 || l.z > st.seatW1) continue;
        ys.push_back(y);
        rows[std::clamp(int((l.z - st.seatW0) / rowSize), 0, depthRows - 1)] = 1;
      }
    const int covered = int(std::count(rows.begin(), rows.end(), 1));
    if (covered >= 0.35f * depthRows && ys.size() >= 4) {
      ArmInfo arm;
      arm.topY = median(ys);
      arm.side = float(side);
      st.out.arms.push_back(arm);
    }
  }
}

// 6a. The seat slab: top heights of the seat cells, and the median thickness down to the highest
//     downward-facing surface under each.
void measureSeatThickness(SegmentationState& st) {
  const HeightMap& map = *st.seatMap;
  st.topAt.assign(size_t(map.width()) * map.depth(), HeightMap::kEmpty);
  for (int id : st.groupCells) st.topAt[id] = cellY(map, id);
  std::vector<float> bottomAt(st.topAt.size(), HeightMap::kEmpty);
  std::vector<glm::vec3> pts;
  for (uint32_t t : st.seatSource) {
    if (st.info[t].normal.y > -0.5f) continue;
    pts.clear();
    sampleTriangle(st.mesh.vertex(t, 0), st.mesh.vertex(t, 1), st.mesh.vertex(t, 2), st.cell, &pts);
    for (const auto& p : pts) {
      int i, k;
      if (!map.cellOf(p.x, p.z, &i, &k)) continue;
      const size_t id = map.index(i, k);
      if (st.topAt[id] <= HeightMap::kEmpty || p.y > st.topAt[id] - 0.003f) continue;
      bottomAt[id] = std::max(bottomAt[id], p.y);
    }
  }
  std::vector<float> th;
  for (int id : st.groupCells)
    if (bottomAt[id] > HeightMap::kEmpty) th.push_back(st.topAt[id] - bottomAt[id]);
  st.out.seatThickness_m = th.size() > st.groupCells.size() / 4 ? std::clamp(median(th), 0.005f, 0.3f) : 0.03f;
  std::vector<float> ys;
  for (const auto& s : st.seats)
    for (const auto& p : s.cells)
      if (p.z < st.seatW0 + 0.15f * st.seatDepthGuess) ys.push_back(p.y);
  st.seatRearY = ys.empty() ? st.seatY : median(ys);
}

// The highest seat top within 1.5 cm (in plan) of a point, or kEmpty.
float seatTopNear(const SegmentationState& st, const glm::vec3& p) {
  const HeightMap& map = *st.seatMap;
  const int dil = std::max(1, int(std::ceil(0.015f / st.cell)));
  int i, k;
  if (!map.cellOf(p.x, p.z, &i, &k)) return HeightMap::kEmpty;
  float best = HeightMap::kEmpty;
  for (int dk = -dil; dk <= dil; ++dk)
    for (int di = -dil; di <= dil; ++di) {
      const int ii = i + di, kk = k + dk;
      if (ii < 0 || kk < 0 || ii >= map.width() || kk >= map.depth()) continue;
      best = std::max(best, st.topAt[map.index(ii, kk)]);
    }
  return best;
}

// 6b. Labels of the triangles the file leaves open: the seat slab, then the back (above the seat, from
//     its rear), arms, and the rest.
void labelTriangles(SegmentationState& st) {
  const SeatFrame& frame = st.out.frame;
  const float halfBand = 0.05f;
  for (uint32_t t = 0; t < st.nt; ++t) {
    Part& label = st.out.labels[t];
    const bool open = label == Part::Unknown || (label == Part::Seat && !st.seatKnown);
    // A name-labelled "seat" mesh that also holds the back and arms (one mesh for the whole upper chair)
    // is re-segmented above the seat surface.
    const bool demotedSeat = label == Part::Seat && st.seatKnown;
    if (!open && !demotedSeat) continue;
    const glm::vec3 g = st.info[t].centroid;
    const glm::vec3 l = frame.toLocal(g);
    const float top = seatTopNear(st, g);
    if (top > HeightMap::kEmpty && g.y <= top + 0.012f && g.y >= top - st.out.seatThickness_m - 0.012f) {
      label = Part::Seat;
      continue;
    }
    if (demotedSeat && g.y < st.seatY + 0.03f) continue;  // keep the named seat below its surface
    const float above = g.y - st.seatRearY;
    const bool withinSeatWidth = l.x > st.seatU0 - halfBand && l.x < st.seatU1 + halfBand;
    const ArmInfo* arm = nullptr;
    for (const auto& a : st.out.arms)
      if ((a.side > 0 && l.x > st.seatU1 - 0.03f) || (a.side < 0 && l.x < st.seatU0 + 0.03f)) arm = &a;
    if (arm && above > 0.03f && g.y < arm->topY + 0.05f && l.z > st.seatW0 - 0.12f) { label = Part::Arm; continue; }
    // Above the seat surface, over its footprint or behind it: the backrest (and back cushions or pillows
    // that lean on the seat). Nothing else stands over a seat.
    if (st.out.hasBack && above > 0.02f && l.z < st.seatW0 + 0.5f * st.seatDepthGuess && (withinSeatWidth || !arm)) { label = Part::Back; continue; }
    if (arm && above > 0.03f && g.y < arm->topY + 0.05f) { label = Part::Arm; continue; }
    label = demotedSeat ? Part::Back : Part::Other;
    if (demotedSeat && !(st.out.hasBack && l.z < st.seatW1)) label = Part::Other;
  }
}

// Arm inner faces, from the arm triangles' samples between the seat and the arm top: the innermost 2%
// of samples (robust against a stray vertex), or the seat's edge when there are none.
void findArmInnerFaces(SegmentationState& st) {
  const SeatFrame& frame = st.out.frame;
  std::vector<glm::vec3> pts;
  for (auto& arm : st.out.arms) {
    std::vector<float> us;
    for (uint32_t t = 0; t < st.nt; ++t) {
      if (st.out.labels[t] != Part::Arm) continue;
      pts.clear();
      sampleTriangle(st.mesh.vertex(t, 0), st.mesh.vertex(t, 1), st.mesh.vertex(t, 2), 0.01f, &pts);
      for (const auto& p : pts) {
        const glm::vec3 l = frame.toLocal(p);
        if ((l.x > 0.5f * (st.seatU0 + st.seatU1)) != (arm.side > 0)) continue;
        if (p.y < st.seatRearY + 0.03f || p.y > arm.topY - 0.005f) continue;
        if (l.z < st.seatW0 || l.z > st.seatW1) continue;
        us.push_back(l.x);
      }
    }
    if (us.empty()) {
      arm.innerU = arm.side > 0 ? st.seatU1 + 0.5f * st.cell : st.seatU0 - 0.5f * st.cell;
    } else {
      std::sort(us.begin(), us.end());
      const size_t q = us.size() / 50;
      arm.innerU = arm.side > 0 ? us[q] : us[us.size() - 1 - q];
    }
  }
}

// The result's seat pieces, each with the armrests within 6 cm of its sides.
void makeSeatPieces(SegmentationState& st) {
  for (auto& s : st.seats) {
    SeatPiece piece;
    piece.splitBelow = s.cutBelow;
    piece.splitAbove = s.cutAbove;
    piece.labelledSeat = s.labelledSeat;
    const auto [u0, u1] = uRange(s.cells);
    piece.uMin = u0 - 0.5f * st.cell;
    piece.uMax = u1 + 0.5f * st.cell;
    piece.cells = std::move(s.cells);
    for (size_t a = 0; a < st.out.arms.size(); ++a) {
      const auto& arm = st.out.arms[a];
      if (arm.side > 0 && arm.innerU - piece.uMax < 0.06f) piece.rightArm = int(a);
      if (arm.side < 0 && piece.uMin - arm.innerU < 0.06f) piece.leftArm = int(a);
    }
    st.out.seats.push_back(std::move(piece));
  }
}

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

Status segmentChair(const TriangleMesh& mesh, const PriorLabels& prior, const std::vector<OmiSeat>& omiSeats,
                    const SegmentationOptions& options, SegmentationResult* out) {
  *out = SegmentationResult{};
  const size_t nt = mesh.triangleCount();
  out->labels = prior.parts;
  out->labels.resize(nt, Part::Unknown);
  out->seatOf = prior.seatOf;
  out->seatOf.resize(nt, -1);
  SegmentationState st(mesh, out->labels, omiSeats, options, *out);  // (a copy of the labels as the file gives them)
  st.nt = nt;
  st.bounds = boundsOf(mesh.positions);
  st.floorY = st.bounds.min.y;
  st.size = st.bounds.size();
  out->frame.floorY = st.floorY;
  st.info = describeTriangles(mesh);

  buildSeatMap(st);
  findSurfaceRegions(st);
  Status s = chooseSeatGroup(st);
  if (!s.ok()) return s;
  findFacing(st);
  splitIntoSeats(st);
  findArmrests(st);
  measureSeatThickness(st);
  labelTriangles(st);
  findArmInnerFaces(st);
  makeSeatPieces(st);
  return Status::success();
}

}  // namespace chairfit
