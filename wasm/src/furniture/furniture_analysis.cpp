// Furniture understanding (Mao et al. 2021, Sec 6.4): a short driver over named stages.
//   loadAndScale -> buildGrid (surface voxels) -> findTop (the main flat surface) -> sideClosures (how
//   closed each side is under the top) -> findHandles (small separate parts on a side) -> classify (kind,
//   evidence, front) -> measure per kind (desk/table, bed, cabinet/shelf) -> seating to analyseChair.
// The kind is judged on shape and on real sizes; every size window names its source:
//   EN 527-1 (office desks, fixed top 0.74 +- 0.02 m), BIFMA G1-2013 (seated work surface 0.56-0.82 m),
//   ANSI/HFES 100-2007 (knee clearance depth >= 0.45 m at the knee), EN 1116 (kitchen worktop 0.90 m),
//   single-bed mattresses about 0.90 x 1.90-2.00 m with the top 0.45-0.60 m above the floor (furniture
//   trade sizes), ANSUR II 2012 (stature 95th percentile man 1.87 m: a bed shorter than ~1.7 m is a cot).
#include "chairfit/furniture/furniture_analysis.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <numeric>
#include <set>
#include <unordered_map>

#include "chairfit/chair/part_names.h"

namespace chairfit {
namespace {

constexpr float kUpCos = 0.9f;  // a face counts as horizontal when its normal is within ~25 degrees of vertical

std::string fmt(const char* f, double a, double b = 0, double c = 0) {
  char buf[200];
  snprintf(buf, sizeof buf, f, a, b, c);
  return buf;
}
float round4(float v) { return std::round(v * 1e4f) / 1e4f; }

// ---- surface voxels ---------------------------------------------------------------------------------
struct Grid {
  glm::vec3 origin{0};
  float cell = 0.02f;
  int nx = 0, ny = 0, nz = 0;
  std::vector<uint8_t> occ;
  bool at(int i, int j, int k) const {
    return i >= 0 && j >= 0 && k >= 0 && i < nx && j < ny && k < nz && occ[(size_t(j) * nz + k) * nx + i];
  }
  int iy(float y) const { return std::clamp(int((y - origin.y) / cell), 0, ny - 1); }
  float y(int j) const { return origin.y + (j + 0.5f) * cell; }
};

// Marks every cell a triangle passes through (points sampled at a third of a cell).
Grid buildGrid(const TriangleMesh& m, const Aabb& b) {
  Grid g;
  const glm::vec3 s = b.size();
  g.cell = std::clamp(std::max({s.x, s.y, s.z}) / 96.0f, 0.005f, 0.05f);
  g.origin = b.min - glm::vec3(g.cell * 0.5f);
  g.nx = int(s.x / g.cell) + 2, g.ny = int(s.y / g.cell) + 2, g.nz = int(s.z / g.cell) + 2;
  g.occ.assign(size_t(g.nx) * g.ny * g.nz, 0);
  for (size_t t = 0; t < m.triangleCount(); ++t) {
    const glm::vec3 a = m.vertex(t, 0), p = m.vertex(t, 1), c = m.vertex(t, 2);
    const float e = std::max({glm::length(p - a), glm::length(c - a), glm::length(c - p)});
    const int n = std::min(400, int(std::ceil(e / (g.cell / 3))) + 1);
    for (int i = 0; i <= n; ++i)
      for (int j = 0; j <= n - i; ++j) {
        const glm::vec3 q = a + (p - a) * (float(i) / n) + (c - a) * (float(j) / n);
        const glm::ivec3 v = glm::ivec3((q - g.origin) / g.cell);
        if (v.x >= 0 && v.y >= 0 && v.z >= 0 && v.x < g.nx && v.y < g.ny && v.z < g.nz) g.occ[(size_t(v.y) * g.nz + v.z) * g.nx + v.x] = 1;
      }
  }
  return g;
}

// ---- the main flat top ------------------------------------------------------------------------------
struct Top {
  float y = 0;        // above the floor
  float area = 0;     // up-facing area within 2 cm of y
  Aabb extent;        // of those faces
  std::vector<float> histogram;  // up-facing area per 1 cm above the floor
  std::vector<float> downHistogram;
  std::vector<float> boardHistogram;  // the up-facing area outside drawers and doors (a drawer's bottom is no shelf)
};

// The highest up-facing flat surface holding at least a quarter of the footprint's area and filling most
// of its own extent (a table top, a mattress, a seat, a cabinet's top: a backrest's or an armrest's top is
// far smaller, and two armrests are two strips).
std::optional<Top> findTop(const TriangleMesh& m, const Aabb& b, const std::vector<bool>& inDrawer) {
  Top top;
  const int bins = int(b.size().y * 100) + 2;
  top.histogram.assign(bins, 0);
  top.downHistogram.assign(bins, 0);
  top.boardHistogram.assign(bins, 0);
  for (size_t t = 0; t < m.triangleCount(); ++t) {
    const glm::vec3 n = m.faceNormalScaled(t);
    const float len = glm::length(n);
    if (len <= 0) continue;
    const float cy = n.y / len;
    const float yc = (m.vertex(t, 0).y + m.vertex(t, 1).y + m.vertex(t, 2).y) / 3 - b.min.y;
    const int bin = std::clamp(int(yc * 100), 0, bins - 1);
    if (cy > kUpCos) top.histogram[bin] += len * 0.5f;
    if (cy > kUpCos && !inDrawer[t]) top.boardHistogram[bin] += len * 0.5f;
    if (cy < -kUpCos) top.downHistogram[bin] += len * 0.5f;
  }
  const float footprint = std::max(1e-6f, b.size().x * b.size().z);
  for (int i = bins - 1; i >= 0; --i) {
    float a = 0;
    for (int d = -2; d <= 2; ++d)
      if (i + d >= 0 && i + d < bins) a += top.histogram[i + d];
    if (a >= 0.25f * footprint && top.histogram[i] > 0) {
      // the peak bin of this surface
      int best = i;
      for (int d = -2; d <= 2; ++d)
        if (i + d >= 0 && i + d < bins && top.histogram[i + d] > top.histogram[best]) best = i + d;
      top.y = (best + 0.5f) / 100.0f;
      top.area = a;
      for (size_t t = 0; t < m.triangleCount(); ++t) {
        const glm::vec3 n = m.faceNormalScaled(t);
        const float len = glm::length(n);
        if (len <= 0 || n.y / len <= kUpCos) continue;
        for (int c = 0; c < 3; ++c) {
          const glm::vec3 v = m.vertex(t, c);
          if (std::abs(v.y - b.min.y - top.y) <= 0.025f) top.extent.expand(v);
        }
      }
      // A top is one surface: it fills at least 60% of its own extent (two armrest tops do not).
      const glm::vec3 es = top.extent.size();
      if (top.extent.empty() || a < 0.6f * es.x * es.z) {
        top.extent = Aabb{};
        continue;
      }
      return top;
    }
  }
  return std::nullopt;
}

// ---- sides ------------------------------------------------------------------------------------------
// The four horizontal sides: +Z, -Z, +X, -X.
const glm::vec3 kSides[4] = {{0, 0, 1}, {0, 0, -1}, {1, 0, 0}, {-1, 0, 0}};
const char* kSideNames[4] = {"+Z", "-Z", "+X", "-X"};

// A side's frame on the grid: lateral cells along the side, depth cells from the side inwards.
struct SideFrame {
  const Grid* g = nullptr;
  int side = 0;
  int nLat() const { return side < 2 ? g->nx : g->nz; }
  int nDep() const { return side < 2 ? g->nz : g->nx; }
  bool at(int lat, int dep, int j) const {
    switch (side) {
      case 0: return g->at(lat, j, g->nz - 1 - dep);
      case 1: return g->at(lat, j, dep);
      case 2: return g->at(g->nx - 1 - dep, j, lat);
      default: return g->at(dep, j, lat);
    }
  }
};

// Fraction of the side's (lateral x height) band [y0, y1] closed by a surface within the outer 30% of the
// depth: about 1 for a cabinet's door or a modesty panel, a few legs' worth for a table.
float sideClosure(const Grid& g, int side, float y0, float y1, int lat0, int lat1) {
  SideFrame f{&g, side};
  const int maxDep = std::max(2, int(0.3f * f.nDep()));
  int covered = 0, total = 0;
  for (int j = g.iy(y0); j <= g.iy(y1); ++j)
    for (int lat = lat0; lat < lat1; ++lat) {
      ++total;
      for (int d = 0; d < maxDep; ++d)
        if (f.at(lat, d, j)) { ++covered; break; }
    }
  return total ? float(covered) / total : 0.0f;
}

// ---- connected parts and handles --------------------------------------------------------------------
// Triangles joined by shared positions (welded at 0.1 mm: exporters split vertices at creases).
// A part of another material is another part (a metal handle on a wooden drawer front).
std::vector<int> connectedParts(const TriangleMesh& m, const std::vector<int32_t>& material, int* count) {
  struct KeyHash {
    size_t operator()(const std::pair<uint64_t, int32_t>& k) const { return std::hash<uint64_t>()(k.first * 31 + uint64_t(uint32_t(k.second))); }
  };
  std::unordered_map<std::pair<uint64_t, int32_t>, uint32_t, KeyHash> weld;
  weld.reserve(m.indices.size());
  std::vector<uint32_t> id(m.indices.size());
  for (size_t i = 0; i < m.indices.size(); ++i) {
    const glm::ivec3 q = glm::ivec3(glm::round(m.positions[m.indices[i]] * 1e4f));
    const uint64_t key = (uint64_t(uint32_t(q.x) & 0x1fffff) << 42) | (uint64_t(uint32_t(q.y) & 0x1fffff) << 21) | (uint32_t(q.z) & 0x1fffff);
    id[i] = weld.emplace(std::make_pair(key, i / 3 < material.size() ? material[i / 3] : -1), uint32_t(weld.size())).first->second;
  }
  std::vector<uint32_t> parent(weld.size());
  std::iota(parent.begin(), parent.end(), 0u);
  auto find = [&](uint32_t x) { while (parent[x] != x) x = parent[x] = parent[parent[x]]; return x; };
  for (size_t t = 0; t < m.triangleCount(); ++t) {
    const uint32_t a = find(id[3 * t]);
    for (int c = 1; c < 3; ++c) parent[find(id[3 * t + c])] = a;
  }
  std::unordered_map<uint32_t, int> label;
  std::vector<int> out(m.triangleCount());
  for (size_t t = 0; t < m.triangleCount(); ++t) out[t] = label.emplace(find(id[3 * t]), int(label.size())).first->second;
  *count = int(label.size());
  return out;
}

bool nameHas(const std::string& name, std::initializer_list<const char*> words) {
  for (const auto& t : nameTokens(name))
    for (const char* w : words)
      if (t == w) return true;
  return false;
}
bool isDrawerOrDoorName(const std::string& n) { return nameHas(n, {"drawer", "drawers", "door", "doors"}); }
bool isHandleName(const std::string& n) { return nameHas(n, {"handle", "handles", "knob", "knobs", "pull", "pulls", "grip"}); }

struct SideHandles {
  std::vector<FurnitureHandle> handles[4];
};

// Handles: small separate parts (at most 0.35 m long, a hand's grip; not touching the floor, so not a foot)
// lying within 6 cm of a vertical side of the piece, below its top; or parts named as handles. Each is
// given the door or drawer node it sits on when the nodes are named so.
SideHandles findHandles(const LoadedScene& scene, const Aabb& b, float topY) {
  SideHandles out;
  int count = 0;
  const std::vector<int> part = connectedParts(scene.mesh, scene.triangleMaterial, &count);
  std::vector<Aabb> box(count);
  std::vector<uint32_t> node(count, 0);
  for (size_t t = 0; t < part.size(); ++t) {
    for (int c = 0; c < 3; ++c) box[part[t]].expand(scene.mesh.vertex(t, c));
    node[part[t]] = scene.triangleNode[t];
  }
  // door and drawer node boxes
  std::map<uint32_t, Aabb> fronts;
  for (size_t t = 0; t < part.size(); ++t) {
    const uint32_t n = scene.triangleNode[t];
    if (isDrawerOrDoorName(scene.nodes[n].name) || isDrawerOrDoorName(scene.nodes[n].meshName))
      for (int c = 0; c < 3; ++c) fronts[n].expand(scene.mesh.vertex(t, c));
  }
  for (int p = 0; p < count; ++p) {
    const glm::vec3 s = box[p].size(), c = box[p].centre();
    const bool named = isHandleName(scene.nodes[node[p]].name) || isHandleName(scene.nodes[node[p]].meshName);
    if (!named && (std::max({s.x, s.y, s.z}) > 0.35f || std::max({s.x, s.y, s.z}) < 0.01f)) continue;
    if (box[p].min.y < b.min.y + 0.03f || c.y > b.min.y + topY - 0.02f) continue;
    const float dist[4] = {b.max.z - box[p].max.z, box[p].min.z - b.min.z, b.max.x - box[p].max.x, box[p].min.x - b.min.x};
    const int side = int(std::min_element(dist, dist + 4) - dist);
    if (dist[side] > 0.06f) continue;
    FurnitureHandle h;
    h.position = c;
    h.height_m = c.y - b.min.y;
    const auto& sn = scene.nodes[node[p]];
    if (isDrawerOrDoorName(sn.name)) h.opens = sn.name;
    for (const auto& [n, fb] : fronts) {
      if (!h.opens.empty()) break;
      const bool inY = c.y >= fb.min.y && c.y <= fb.max.y;
      const bool inLat = side < 2 ? (c.x >= fb.min.x && c.x <= fb.max.x) : (c.z >= fb.min.z && c.z <= fb.max.z);
      if (inY && inLat) h.opens = scene.nodes[n].name;
    }
    out.handles[side].push_back(h);
  }
  for (auto& hs : out.handles)
    std::sort(hs.begin(), hs.end(), [](const FurnitureHandle& a, const FurnitureHandle& b2) { return a.height_m > b2.height_m; });
  return out;
}

// ---- features of a piece, as drawn ---------------------------------------------------------------------
struct Features {
  Aabb bounds;
  Top top;
  float closure[4] = {0, 0, 0, 0};  // under the top, between 10% and 60% of the top's height
  SideHandles handles;
  int drawerNodes = 0;
  // the part standing above the top (a back, a headboard, a hutch)
  float aboveHeight = 0;
  Aabb above;
  int aboveSide = -1;  // the top's side it stands along, when it hugs one
  std::vector<float> boards;  // heights of horizontal boards below the top (>= 30% of the top's area)
  Aabb bedExtent;             // up-facing faces from the top to 0.2 m above it (a mattress with its pillows)
  int headSide = -1;          // the short end of the footprint standing highest above the top (a headboard), -1 if neither
};

Features measureFeatures(const LoadedScene& scene, const Aabb& b, const Top& top, const Grid& g) {
  Features f;
  f.bounds = b;
  f.top = top;
  for (int s = 0; s < 4; ++s) {
    const SideFrame sf{&g, s};
    f.closure[s] = sideClosure(g, s, b.min.y + 0.1f * top.y, b.min.y + 0.6f * top.y, 0, sf.nLat());
  }
  f.handles = findHandles(scene, b, top.y);
  std::set<uint32_t> drawers;
  for (uint32_t n : scene.triangleNode)
    if (isDrawerOrDoorName(scene.nodes[n].name) || isDrawerOrDoorName(scene.nodes[n].meshName)) drawers.insert(n);
  f.drawerNodes = int(drawers.size());
  const TriangleMesh& m = scene.mesh;
  for (size_t t = 0; t < m.triangleCount(); ++t) {
    const glm::vec3 n = m.faceNormalScaled(t);
    const float len = glm::length(n);
    if (len <= 0 || n.y / len <= 0.5f) continue;
    for (int c = 0; c < 3; ++c) {
      const float y = m.vertex(t, c).y - b.min.y;
      if (y >= top.y - 0.03f && y <= top.y + 0.2f) f.bedExtent.expand(m.vertex(t, c));
    }
  }
  for (const glm::vec3& p : m.positions)
    if (p.y > b.min.y + top.y + 0.03f) f.above.expand(p);
  {
    // a headboard: within the end fifth of the footprint's length, at least 0.15 m above the top and 0.1 m
    // above the other end
    const glm::vec3 bs = b.size();
    const int s0 = bs.x >= bs.z ? 2 : 0;  // the short ends face along the long axis
    float endTop[2] = {0, 0};
    for (const glm::vec3& p : m.positions)
      for (int e = 0; e < 2; ++e) {
        const int side = s0 + e;
        const float outward = side == 0 ? b.max.z - p.z : side == 1 ? p.z - b.min.z : side == 2 ? b.max.x - p.x : p.x - b.min.x;
        if (outward <= 0.2f * std::max(bs.x, bs.z)) endTop[e] = std::max(endTop[e], p.y - b.min.y);
      }
    for (int e = 0; e < 2; ++e)
      if (endTop[e] >= top.y + 0.15f && endTop[e] >= endTop[1 - e] + 0.1f) f.headSide = s0 + e;
  }
  if (!f.above.empty()) {
    // The side a back (or headboard, or hutch) stands along: the side whose raised parts, lying beyond or
    // within the outer third of the top on that side, span half its length and rise the highest (a
    // back rises above an armchair's arms).
    const Aabb& e = f.top.extent;
    const glm::vec3 es = e.size();
    float bestTop = 0;
    for (int s = 0; s < 4; ++s) {
      const float depth = s < 2 ? es.z : es.x, length = s < 2 ? es.x : es.z;
      float lo = 1e30f, hi = -1e30f, maxY = 0;
      for (const glm::vec3& p : m.positions) {
        if (p.y <= b.min.y + top.y + 0.03f) continue;
        const float inward = s == 0 ? e.max.z - p.z : s == 1 ? p.z - e.min.z : s == 2 ? e.max.x - p.x : p.x - e.min.x;
        if (inward > 0.34f * depth) continue;
        const float lat = s < 2 ? p.x : p.z;
        lo = std::min(lo, lat), hi = std::max(hi, lat), maxY = std::max(maxY, p.y - b.min.y - top.y);
      }
      if (hi - lo >= 0.5f * length && maxY > bestTop) bestTop = maxY, f.aboveSide = s, f.aboveHeight = maxY;
    }
  }
  // boards: up-facing area peaks below the top
  const auto& h = top.boardHistogram;
  for (int i = int(top.y * 100) - 4; i >= 1; --i) {
    const float a = h[i] + (i + 1 < int(h.size()) ? h[i + 1] : 0) + h[i - 1];
    if (a >= 0.3f * top.area && h[i] >= h[i - 1] && (i + 1 >= int(h.size()) || h[i] >= h[i + 1])) {
      if (f.boards.empty() || f.boards.back() - (i + 0.5f) / 100 > 0.05f) f.boards.push_back((i + 0.5f) / 100);
    }
  }
  std::reverse(f.boards.begin(), f.boards.end());
  return f;
}

int handleSide(const Features& f) {
  int best = -1;
  size_t n = 0;
  for (int s = 0; s < 4; ++s)
    if (f.handles.handles[s].size() > n) n = f.handles.handles[s].size(), best = s;
  return best;
}
size_t handleCount(const Features& f) {
  size_t n = 0;
  for (const auto& hs : f.handles.handles) n += hs.size();
  return n;
}

// ---- classification -----------------------------------------------------------------------------------
struct Judgement {
  FurnitureKind kind = FurnitureKind::Unknown;
  std::vector<std::string> evidence;
  int front = 0;  // index into kSides
  std::optional<float> suggestedFactor;
  std::string scaleReason;
  bool maybeSeat = false;  // nothing else fits: seating only if the chair analysis finds a seat
};

// The side of the top's long axis whose space under the top is the most open (a desk's sitting side).
int openLongSide(const Features& f) {
  const glm::vec3 es = f.top.extent.size();
  const int a = es.x >= es.z ? 0 : 2;  // long along x: the long sides face +-Z
  return f.closure[a] <= f.closure[a + 1] + 1e-3f ? a : a + 1;
}

// The kind a name says (node or mesh names; "" when none): used only to choose between kinds the geometry
// allows (desk or table, cabinet or shelf), as the chair analysis uses names for parts.
std::string kindFromNames(const LoadedScene& scene) {
  for (const auto& n : scene.nodes)
    for (const std::string* name : {&n.name, &n.meshName}) {
      if (nameHas(*name, {"desk", "desks", "bureau", "workstation"})) return "desk";
      if (nameHas(*name, {"table", "tables"})) return "table";
      if (nameHas(*name, {"shelf", "shelves", "bookcase", "bookshelf", "rack"})) return "shelf";
    }
  return "";
}

// The kind at factor `k` (sizes as drawn times k). Shape first, then the real sizes of that kind.
Judgement judge(const Features& f, float k, const std::string& named) {
  Judgement j;
  const glm::vec3 es = f.top.extent.size() * k;
  const float T = f.top.y * k, H = f.bounds.size().y * k;
  const float L = std::max(es.x, es.z), W = std::min(es.x, es.z);
  const int longSide0 = es.x >= es.z ? 0 : 2, shortSide0 = es.x >= es.z ? 2 : 0;
  int closedSides = 0, openSides = 0;
  for (float c : f.closure) closedSides += c >= 0.6f, openSides += c < 0.35f;
  auto ev = [&](const std::string& s) { j.evidence.push_back(s); };
  ev(fmt("flat top %.2f x %.2f m at %.2f m", L, W, T));
  const size_t nh = handleCount(f);
  const bool back = f.aboveSide >= 0 && f.aboveHeight * k >= 0.15f;
  const bool backAtShortEnd = back && (f.aboveSide == shortSide0 || f.aboveSide == shortSide0 + 1);
  // Bed: long and low (what lies on the top, pillows included, over its height), nothing standing above
  // it but a headboard at a short end.
  // Judged on the footprint (frame included); the mattress is measured on its top.
  const glm::vec3 fs3 = f.bounds.size() * k;
  const float BL = std::max(fs3.x, fs3.z), BW = std::min(fs3.x, fs3.z);
  if (BL / std::max(T, 1e-3f) >= 2.6f && BL >= 1.25f * BW && (!back || backAtShortEnd)) {
    if (BL > 2.4f || T > 0.7f) {
      // a 2.0 m mattress in a frame: about 2.1 m
      j.suggestedFactor = 2.1f / BL;
      j.scaleReason = fmt("a bed %.2f m long with its top at %.2f m (single mattresses: 1.90-2.00 m long, top 0.45-0.60 m)", BL, T);
      return j;
    } else if (BL >= 1.7f && BW >= 0.8f && T >= 0.2f && T <= 0.8f && nh == 0) {
      // >= 1.7 m: a 95th-percentile man is 1.87 m tall (ANSUR II); >= 0.8 m: the narrowest adult mattresses
      j.kind = FurnitureKind::Bed;
      ev(fmt("%.2f x %.2f m to lie on, its top at %.2f m (mattresses 0.90 x 1.90-2.00 m, top 0.45-0.60 m)", BL, BW, T));
      if (f.headSide >= 0) ev(std::string("a headboard at the ") + kSideNames[f.headSide] + " end");
      else ev("no headboard: the head end is not told");
      j.front = f.headSide >= 0 ? (f.headSide ^ 1) : shortSide0;
      return j;
    }
  }
  // Seating with a back: a seat 0.2-0.65 m high (ANSI/HFES 100-2007 office seats 0.38-0.56 m; lounge and
  // low seats lower) with a back rising along one side.
  if (back && T >= 0.2f && T <= 0.65f && !f.handles.handles[f.aboveSide ^ 1].size()) {
    j.kind = FurnitureKind::Chair;  // refined by the chair analysis
    ev(fmt("a back %.2f m above the seat along one side", f.aboveHeight * k));
    j.front = f.aboveSide ^ 1;
    return j;
  }
  // Cabinet or shelf: closed under the top all round, or on three sides with handles or boards.
  const int openS = int(std::min_element(f.closure, f.closure + 4) - f.closure);
  // (at least 0.3 m high: a low closed slab is a platform, not a cabinet; low TV units are ~0.4 m)
  const bool boxed = H >= 0.3f && (closedSides == 4 || (closedSides >= 3 && (nh >= 1 || f.drawerNodes > 0 || f.boards.size() >= 1)));
  if (boxed && !(closedSides < 4 && openSides >= 1 && f.boards.empty() && nh == 0 && T >= 0.5f * H)) {
    const int hs = handleSide(f);
    if (closedSides < 4 && f.closure[openS] < 0.5f && !f.boards.empty() && ((nh == 0 && f.drawerNodes == 0) || named == "shelf")) {
      j.kind = FurnitureKind::Shelf;
      ev(fmt("open on one side (%.0f%% closed) with %.0f horizontal board(s)", f.closure[openS] * 100, double(f.boards.size())));
      j.front = openS;
    } else {
      j.kind = FurnitureKind::Cabinet;
      if (nh) ev(fmt("%.0f handle(s) on one side", double(hs >= 0 ? f.handles.handles[hs].size() : 0)));
      if (f.drawerNodes) ev(fmt("%.0f part(s) named as drawers or doors", f.drawerNodes));
      if (!nh && !f.drawerNodes) ev("a closed box: no handle found");
      j.front = hs >= 0 ? hs : longSide0;
    }
    ev(fmt("closed under the top on %.0f sides", closedSides));
    // Real cabinets: at most ~0.65 m deep (kitchen base units 0.60 m, EN 1116); deeper means another scale,
    // the factor that puts the top at the 0.90 m worktop height (EN 1116).
    if (W > 0.9f) {
      j.suggestedFactor = 0.9f / H;
      j.scaleReason = fmt("a cabinet %.2f m deep (real ones are at most ~0.65 m)", W);
    }
    return j;
  }
  // Desk or table: a top at table height, open beneath on at least one side.
  if (openSides >= 1 && !back && L / std::max(T, 1e-3f) < 4.0f && T >= 0.5f * H) {
    const int fs = openLongSide(f);
    if (T > 0.82f && (W > 0.95f || T > 1.2f)) {
      // BIFMA G1-2013: seated work surfaces 0.56-0.82 m; tops deeper than ~0.9 m are not desks.
      j.suggestedFactor = 0.74f / T;
      j.scaleReason = fmt("a top at %.2f m and %.2f m deep (desks: 0.74 m, EN 527-1; 0.6-0.9 m deep)", T, W);
      return j;
    } else if (T >= 0.56f && T <= 1.2f && W >= 0.4f) {
      const float maxClosure = *std::max_element(f.closure, f.closure + 4);
      const bool oneSideForSitting = maxClosure >= 0.35f;
      if (oneSideForSitting || named == "desk") {
        j.kind = FurnitureKind::Desk;
        if (oneSideForSitting) ev(std::string("open under the top at the ") + kSideNames[fs] + fmt(" side, closed up to %.0f%% elsewhere", maxClosure * 100));
        else ev("named a desk; open under the top all round");
      } else {
        j.kind = FurnitureKind::Table;
        ev(fmt("open under the top on all four sides (at most %.0f%% closed)", maxClosure * 100));
      }
      ev(fmt("top at %.2f m: table height (EN 527-1 0.74 m; BIFMA 0.56-0.82 m)", T));
      j.front = fs;
      return j;
    }
  }
  // Seating without a back: stools (to bar stools, seats up to ~0.85 m) and benches.
  if (!j.suggestedFactor && T >= 0.2f && T <= 0.95f && !back) {
    if (L <= 0.65f) {
      j.kind = FurnitureKind::Stool;
      ev("a small top and no back: a stool");
    } else if (T <= 0.6f && W <= 0.8f) {
      j.kind = FurnitureKind::Bench;
      ev("a long narrow seat and no back: a bench");
      j.front = longSide0;
    }
    if (j.kind != FurnitureKind::Unknown) return j;
  }
  if (!j.suggestedFactor) {
    j.kind = FurnitureKind::Chair;  // the last candidate: a seat, if the chair analysis finds one
    j.maybeSeat = true;
    ev("no desk, table, bed or cabinet fits these sizes");
  }
  return j;
}

// ---- measurement per kind ---------------------------------------------------------------------------
void measureDesk(const Grid& g, const Features& f, int side, FurnitureParameters* p) {
  const Aabb& b = f.bounds;
  const float T = f.top.y;
  SideFrame sf{&g, side};
  const int nLat = sf.nLat(), nDep = sf.nDep();
  // top thickness: the highest down-facing surface below the top holding a third of its area
  const auto& dh = f.top.downHistogram;
  for (int i = int(T * 100); i >= 0 && i > int(T * 100) - 15; --i)
    if (i < int(dh.size()) && dh[i] >= 0.3f * f.top.area) { p->topThickness_m = T - i / 100.0f; break; }
  const float under = T - p->topThickness_m.value_or(0.02f);
  // lateral columns blocked in the knee band (pedestals, legs, side panels)
  const float band0 = b.min.y + 0.3f * T, band1 = b.min.y + 0.6f * T;
  std::vector<bool> blocked(nLat, false);
  const int frontDep = std::max(2, int(0.3f * nDep));
  for (int lat = 0; lat < nLat; ++lat) {
    int cov = 0, tot = 0;
    for (int j = g.iy(band0); j <= g.iy(band1); ++j) {
      ++tot;
      for (int d = 0; d < frontDep; ++d)
        if (sf.at(lat, d, j)) { ++cov; break; }
    }
    blocked[lat] = cov > 0.5f * tot;
  }
  // widest free run
  int bestA = 0, bestLen = 0;
  for (int a = 0; a < nLat;) {
    if (blocked[a]) { ++a; continue; }
    int e = a;
    while (e < nLat && !blocked[e]) ++e;
    if (e - a > bestLen) bestLen = e - a, bestA = a;
    a = e;
  }
  if (bestLen == 0) return;
  p->kneeClearanceWidth_m = bestLen * g.cell;
  // blocked runs wider than 0.25 m: drawer pedestals or side cabinets
  for (int a = 0; a < nLat;) {
    if (!blocked[a]) { ++a; continue; }
    int e = a;
    while (e < nLat && blocked[e]) ++e;
    if ((e - a) * g.cell >= 0.25f) p->kneeBlockedBy.push_back(fmt("drawer pedestal or panel %.2f m wide", (e - a) * g.cell) +
                                                               (a < bestA ? " on the left" : " on the right"));
    a = e;
  }
  // clearance height: per free column, the lowest surface under the top within the knee depth (0.45 m,
  // ANSI/HFES 100), above any foot rail near the floor; what spans 30% of the free width counts (a leg
  // frame at the ends does not, a centre drawer does)
  const int depKnee = std::min(nDep, int(0.45f / g.cell) + 1);
  const int jUnder = g.iy(b.min.y + under);
  float rail = -1;
  std::vector<int> lowestPerColumn;
  for (int lat = bestA; lat < bestA + bestLen; ++lat) {
    int lowest = jUnder;
    for (int j = g.iy(b.min.y + 0.02f); j < jUnder; ++j) {
      bool hit = false;
      for (int d = 0; d < depKnee && !hit; ++d) hit = sf.at(lat, d, j);
      if (!hit) continue;
      if (g.y(j) - b.min.y < 0.3f * T) { rail = rail < 0 ? g.y(j) - b.min.y : std::min(rail, g.y(j) - b.min.y); continue; }
      lowest = j;
      break;
    }
    lowestPerColumn.push_back(lowest);
  }
  std::sort(lowestPerColumn.begin(), lowestPerColumn.end());
  const int lowest = lowestPerColumn[size_t(0.3f * (lowestPerColumn.size() - 1))];
  p->kneeClearanceHeight_m = std::min(under, g.y(lowest) - g.cell * 0.5f - b.min.y);
  if (rail >= 0) p->kneeBlockedBy.push_back(fmt("a rail near the floor at %.2f m", rail));
  if (*p->kneeClearanceHeight_m < under - 0.03f) p->kneeBlockedBy.push_back(fmt("a drawer or rail under the top at %.2f m", *p->kneeClearanceHeight_m));
  // clearance depth: from the front edge back to the first surface at knee level, median over the free run
  std::vector<int> depth;
  const int jk0 = g.iy(b.min.y + 0.3f * T), jk1 = g.iy(b.min.y + std::max(0.3f * T, *p->kneeClearanceHeight_m - g.cell));
  for (int lat = bestA; lat < bestA + bestLen; ++lat) {
    int d = 1;  // skip the front cell (a leg's or the top's edge)
    for (; d < nDep; ++d) {
      bool hit = false;
      for (int j = jk0; j <= jk1 && !hit; ++j) hit = sf.at(lat, d, j);
      if (hit) break;
    }
    depth.push_back(d);
  }
  std::nth_element(depth.begin(), depth.begin() + depth.size() / 2, depth.end());
  const int dMed = depth[depth.size() / 2];
  // the near face of depth cell d, along the side's outward normal, and the top's front edge likewise
  const Aabb& e = f.top.extent;
  auto nearFace = [&](int d) {
    switch (side) {
      case 0: return g.origin.z + (g.nz - d) * g.cell;
      case 1: return -(g.origin.z + d * g.cell);
      case 2: return g.origin.x + (g.nx - d) * g.cell;
      default: return -(g.origin.x + d * g.cell);
    }
  };
  const float edge = side == 0 ? e.max.z : side == 1 ? -e.min.z : side == 2 ? e.max.x : -e.min.x;
  const float topDepth = side < 2 ? e.size().z : e.size().x;
  p->kneeClearanceDepth_m = std::clamp(edge - nearFace(dMed), 0.0f, topDepth);
  if (dMed < nDep - 2) p->kneeBlockedBy.push_back(fmt("a panel or rail %.2f m behind the front edge", *p->kneeClearanceDepth_m));
}

void measureTop(const Features& f, int side, FurnitureParameters* p) {
  const Aabb& e = f.top.extent;
  const glm::vec3 es = e.size();
  p->topHeight_m = f.top.y;
  p->topWidth_m = side < 2 ? es.x : es.z;
  p->topDepth_m = side < 2 ? es.z : es.x;
  const float y = f.bounds.min.y + f.top.y;
  switch (side) {
    case 0: p->frontEdgeA = glm::vec3(e.min.x, y, e.max.z), p->frontEdgeB = glm::vec3(e.max.x, y, e.max.z); break;
    case 1: p->frontEdgeA = glm::vec3(e.max.x, y, e.min.z), p->frontEdgeB = glm::vec3(e.min.x, y, e.min.z); break;
    case 2: p->frontEdgeA = glm::vec3(e.max.x, y, e.max.z), p->frontEdgeB = glm::vec3(e.max.x, y, e.min.z); break;
    default: p->frontEdgeA = glm::vec3(e.min.x, y, e.min.z), p->frontEdgeB = glm::vec3(e.min.x, y, e.max.z); break;
  }
}

void measureBed(const Features& f, int footSide, FurnitureParameters* p) {
  // the lying surface: the mattress top with what lies on it (pillows, a duvet) up to 0.2 m above it
  const glm::vec3 es = (f.bedExtent.empty() ? f.top.extent : f.bedExtent).size();
  p->mattressTopHeight_m = f.top.y;
  p->length_m = std::max(es.x, es.z);
  p->width_m = std::min(es.x, es.z);
  if (f.headSide >= 0) p->headEnd = kSides[f.headSide];
  // mattress thickness: the underside of the mattress when it is drawn (a down-facing surface within 0.4 m)
  const auto& dh = f.top.downHistogram;
  for (int i = int(f.top.y * 100) - 3; i >= 0 && i > int(f.top.y * 100) - 40; --i)
    if (i < int(dh.size()) && dh[i] >= 0.3f * f.top.area) { p->mattressThickness_m = f.top.y - i / 100.0f; break; }
}

void measureCabinet(const Features& f, int side, FurnitureParameters* p) {
  p->topHeight_m = f.top.y;
  const glm::vec3 es = f.top.extent.size();
  p->topWidth_m = side < 2 ? es.x : es.z;
  p->topDepth_m = side < 2 ? es.z : es.x;
  p->handles = f.handles.handles[side];
  p->shelfHeights_m = f.boards;
  p->drawerFronts = f.drawerNodes;
}

void scalePositions(LoadedScene* s, float k) {
  for (auto& p : s->mesh.positions) p *= k;
}

// The seating kind from the chair analysis, its sizes judged at factor k: a chaise's seat is a lying
// surface (deeper than 1 m, narrower than 1 m); more than one seat, or one seat wider than 1.2 m (wider than
// any single seat, as the chair analysis's scale check has it: two 95th-percentile male sitting hip
// breadths of 0.43 m, ANSUR II, with room), is a sofa (upholstered) or a bench.
FurnitureKind seatingKind(const ChairAnalysis& c, float k) {
  const auto& p = c.seats[0].parameters;
  const float depth = p.seatDepth_m * k, width = p.seatWidth_m * k;
  if (depth > 1.0f && width < 1.0f) return FurnitureKind::Chaise;
  if (c.seats.size() > 1 || width > 1.2f) return c.upholstered ? FurnitureKind::Sofa : FurnitureKind::Bench;
  if (!p.backrestTop_m) return width > 0.7f ? FurnitureKind::Bench : FurnitureKind::Stool;
  return FurnitureKind::Chair;
}

}  // namespace

const char* furnitureKindName(FurnitureKind k) {
  static const char* names[] = {"unknown", "chair", "stool", "bench", "sofa", "chaise", "desk", "table", "bed", "cabinet", "shelf"};
  return names[size_t(k)];
}
bool isSeating(FurnitureKind k) { return k >= FurnitureKind::Chair && k <= FurnitureKind::Chaise; }

Status furnitureOptionsFromJson(const nlohmann::json& j, FurnitureOptions* out) {
  *out = FurnitureOptions{};
  if (!j.is_object()) return Status::success();
  if (j.contains("realSeatHeight_m") && !j["realSeatHeight_m"].is_null())
    return Status::error(StatusCode::InvalidInput, "a real seat height does not apply to furniture: give a scale");
  Status s = scaleOptionsFromJson(j, &out->scale);
  return s;
}

Status analyseFurniture(const uint8_t* data, size_t size, const ExternalFiles& externals, const FurnitureOptions& options,
                        FurnitureAnalysis* out) {
  *out = FurnitureAnalysis{};
  if (options.scale.choice == ScaleChoice::RealSeatHeight)
    return Status::error(StatusCode::InvalidInput, "a real seat height does not apply to furniture: give a scale");
  if (options.scale.choice == ScaleChoice::Factor && !(options.scale.factor >= 0.001f && options.scale.factor <= 1000.0f))
    return Status::error(StatusCode::InvalidInput, "the scale factor must be a number from 0.001 to 1000");
  LoadedScene scene;
  Status s = loadGltf(data, size, externals, options.limits, &scene);
  if (!s.ok()) return s;
  if (scene.mesh.triangleCount() == 0) return Status::error(StatusCode::InvalidInput, "no triangles: the file holds no furniture");
  out->scaleFrom = options.scale.choice;
  if (options.scale.choice == ScaleChoice::Factor) {
    scalePositions(&scene, options.scale.factor);
    out->scaleFactor = options.scale.factor;
  }
  for (int pass = 0; pass < 2; ++pass) {
    const Aabb b = boundsOf(scene.mesh.positions);
    const glm::vec3 sz = b.size();
    const float maxDim = std::max({sz.x, sz.y, sz.z});
    out->size = sz;
    out->warnings.clear();
    out->evidence.clear();
    if (sz.y < 0.02f * maxDim || sz.y < 0.005f)
      return Status::error(StatusCode::InvalidInput, fmt("flat: %.3f m high and %.2f m across, not a piece of furniture", sz.y, maxDim));
    // Size plausibility before any kind (as the chair analysis): centimetres or shrunk.
    float k = 1;
    if (maxDim > 10.0f) k = 0.01f, out->warnings.push_back({"suspectScale", fmt("The model is %.0f m across: it is probably in centimetres.", maxDim), 0.01f});
    else if (maxDim < 0.2f) k = 10.0f, out->warnings.push_back({"suspectScale", fmt("The model is only %.0f cm across: it is probably scaled down.", maxDim * 100), 10.0f});
    std::vector<bool> inDrawer(scene.mesh.triangleCount());
    for (size_t t = 0; t < inDrawer.size(); ++t) {
      const SceneNode& n = scene.nodes[scene.triangleNode[t]];
      inDrawer[t] = isDrawerOrDoorName(n.name) || isDrawerOrDoorName(n.meshName);
    }
    const std::optional<Top> top = findTop(scene.mesh, b, inDrawer);
    if (!top) return Status::error(StatusCode::InvalidInput, "no flat horizontal surface (a top, a seat or a mattress): not a piece of furniture");
    const Grid g = buildGrid(scene.mesh, b);
    const Features f = measureFeatures(scene, b, *top, g);
    const std::string named = kindFromNames(scene);
    Judgement j = judge(f, k, named);
    if (j.suggestedFactor && k == 1) {
      const float factor = std::round(*j.suggestedFactor * 100) / 100;
      out->warnings.push_back({"suspectScale", "Probably drawn at another scale: " + j.scaleReason + ".", factor});
      Judgement atScale = judge(f, factor, named);
      atScale.evidence.push_back(fmt("judged at the suggested scale factor %.2f", factor));
      j = atScale;
      k = factor;
    } else if (k != 1) {
      j.evidence.push_back(fmt("judged at the suggested scale factor %.2f", k));
    }
    if (options.scale.choice == ScaleChoice::Suggested && pass == 0 && k != 1) {
      scalePositions(&scene, k);
      out->scaleFactor = k;
      continue;  // measure again at the suggested scale
    }
    out->classifiedAtFactor = k;
    out->kind = j.kind;
    out->evidence = j.evidence;
    out->forward = kSides[j.front];
    const bool partsNamed = std::any_of(scene.nodes.begin(), scene.nodes.end(), [](const SceneNode& n) {
      return isDrawerOrDoorName(n.name) || isHandleName(n.name);
    });
    if (partsNamed && (j.kind == FurnitureKind::Cabinet || j.kind == FurnitureKind::Shelf)) out->evidence.push_back("node names: drawers, doors or handles");
    switch (j.kind) {
      case FurnitureKind::Desk:
      case FurnitureKind::Table:
        measureTop(f, j.front, &out->parameters);
        measureDesk(g, f, j.front, &out->parameters);
        break;
      case FurnitureKind::Bed: measureBed(f, j.front, &out->parameters); break;
      case FurnitureKind::Chair: out->maybeSeat = j.maybeSeat; break;
      case FurnitureKind::Cabinet:
      case FurnitureKind::Shelf: measureCabinet(f, j.front, &out->parameters); break;
      default: break;
    }
    for (const auto& w : scene.warnings) out->warnings.push_back({"load", w, std::nullopt});
    break;
  }
  if (isSeating(out->kind)) {
    ChairAnalysisOptions co;
    co.limits = options.limits;
    if (out->scaleFactor != 1) co.scale.choice = ScaleChoice::Factor, co.scale.factor = out->scaleFactor;
    ChairAnalysis chair;
    s = analyseChair(data, size, externals, co, &chair);
    // Seating only by the chair analysis (nothing else fitted): its seat must be at a seat's height, 0.2-0.95 m
    // (low lounge seats to bar stools), at the factor the piece was judged at.
    bool plausible = s.ok() && !chair.seats.empty();
    if (plausible && out->maybeSeat) {
      const float k = out->classifiedAtFactor / out->scaleFactor;
      const float h = chair.seats[0].parameters.seatHeight_m * k;
      plausible = h >= 0.2f && h <= 0.95f;
      if (!plausible) out->evidence.push_back(fmt("the chair analysis finds a seat only %.2f m high: no seat height", h));
    }
    if (plausible) {
      // judged at the factor the piece was judged at, or else at the chair analysis's own suggestion
      float k = out->classifiedAtFactor / out->scaleFactor;
      if (k == 1)
        for (const auto& w : chair.warnings)
          if (w.code == "suspectScale" && w.suggestedFactor && !out->maybeSeat) {
            k = *w.suggestedFactor;
            out->evidence.push_back(fmt("seating kind judged at the chair analysis's suggested scale factor %.2f", k));
          }
      out->kind = seatingKind(chair, k);
      out->forward = chair.forward;
      out->evidence.push_back(fmt("the chair analysis found %.0f seat(s), %.2f m high", double(chair.seats.size()),
                                  chair.seats[0].parameters.seatHeight_m));
      for (const auto& w : chair.warnings)
        if (w.code == "suspectScale" && out->warnings.empty()) out->warnings.push_back(w);
      out->chair = std::move(chair);
    } else {
      if (!s.ok() || chair.seats.empty())
        out->evidence.push_back(out->maybeSeat ? "and the chair analysis finds no seat" : "the chair analysis found no seat: " + s.message);
      out->kind = FurnitureKind::Unknown;
      out->forward = glm::vec3(0, 0, 1);
    }
  }
  return Status::success();
}

nlohmann::json furnitureReportJson(const FurnitureAnalysis& a, const std::string& fileName) {
  using nlohmann::json;
  auto v3 = [](const glm::vec3& v) { return json::array({round4(v.x), round4(v.y), round4(v.z)}); };
  auto opt = [](const std::optional<float>& v) { return v ? json(round4(*v)) : json(nullptr); };
  const FurnitureParameters& p = a.parameters;
  json j;
  j["file"] = fileName;
  j["kind"] = furnitureKindName(a.kind);
  j["evidence"] = a.evidence;
  j["forward"] = v3(a.forward);
  j["size_m"] = v3(a.size);
  json warnings = json::array();
  for (const auto& w : a.warnings) {
    json wj = {{"code", w.code}, {"message", w.message}};
    if (w.suggestedFactor) wj["suggestedFactor"] = std::round(double(*w.suggestedFactor) * 100) / 100;
    warnings.push_back(wj);
  }
  j["warnings"] = warnings;
  j["scale"] = {{"factor", round4(a.scaleFactor)}, {"from", scaleChoiceName(a.scaleFrom)}, {"classifiedAtFactor", round4(a.classifiedAtFactor)}};
  json pj = json::object();
  switch (a.kind) {
    case FurnitureKind::Desk:
    case FurnitureKind::Table:
      pj = {{"topHeight_m", opt(p.topHeight_m)}, {"topThickness_m", opt(p.topThickness_m)}, {"topWidth_m", opt(p.topWidth_m)},
            {"topDepth_m", opt(p.topDepth_m)}, {"kneeClearanceHeight_m", opt(p.kneeClearanceHeight_m)},
            {"kneeClearanceDepth_m", opt(p.kneeClearanceDepth_m)}, {"kneeClearanceWidth_m", opt(p.kneeClearanceWidth_m)},
            {"kneeBlockedBy", p.kneeBlockedBy},
            {"frontEdge", p.frontEdgeA ? json::array({v3(*p.frontEdgeA), v3(*p.frontEdgeB)}) : json(nullptr)}};
      break;
    case FurnitureKind::Bed:
      pj = {{"mattressTopHeight_m", opt(p.mattressTopHeight_m)}, {"length_m", opt(p.length_m)}, {"width_m", opt(p.width_m)},
            {"mattressThickness_m", opt(p.mattressThickness_m)}, {"headEnd", p.headEnd ? v3(*p.headEnd) : json(nullptr)}};
      break;
    case FurnitureKind::Cabinet:
    case FurnitureKind::Shelf: {
      json hs = json::array();
      for (const auto& h : p.handles)
        hs.push_back({{"position", v3(h.position)}, {"height_m", round4(h.height_m)}, {"opens", h.opens.empty() ? json(nullptr) : json(h.opens)}});
      json sh = json::array();
      for (float y : p.shelfHeights_m) sh.push_back(round4(y));
      pj = {{"topHeight_m", opt(p.topHeight_m)}, {"topWidth_m", opt(p.topWidth_m)}, {"topDepth_m", opt(p.topDepth_m)},
            {"handles", hs}, {"shelfHeights_m", sh}, {"drawerFronts", p.drawerFronts}};
      break;
    }
    default: break;
  }
  if (a.chair) pj["seats"] = chairReportJson(*a.chair, fileName)["seats"];
  j["parameters"] = pj;
  if (a.chair) j["seats"] = pj["seats"];
  return j;
}

}  // namespace chairfit
