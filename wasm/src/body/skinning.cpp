// Linear blend skinning and skinning with optimized centres of rotation.
//   B. H. Le, J. K. Hodgins, "Real-time Skeletal Skinning with Optimized Centers of Rotation",
//   ACM Trans. Graph. 35(4), 2016: Sec 4.1 (eq. 3, the weight similarity with sigma = 0.1), Sec 4.2
//   (eq. 4, the CoR as the similarity-weighted integral over the surface, discretised over triangles
//   with their averaged weights), Sec 3 (deformation: blended quaternion rotation, translation from
//   the LBS-transformed CoR).
//   Mao et al. 2021, Sec 4.2 eq. 1: the bone transforms are rotations q_j about the joints p_j.
// Complexity and the pair-list acceleration: skinning.h.
#include "chairfit/body/skinning.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <string>
#include <unordered_map>

#include <glm/gtc/quaternion.hpp>

namespace chairfit {
namespace {

// exp(x) for x in [-80, 0], relative error about 2e-7: 2^(x log2 e) split into a rounded
// integer exponent and a fraction in [-0.5, 0.5] with a degree-6 Taylor polynomial. Inline and
// branch-free so the similarity loop stays cheap (native and wasm).
inline float expNonPositive(float x) {  // x in [-80, 0]
  const float t = x * 1.44269504088896341f;
  const float r = (t + 12582912.0f) - 12582912.0f;  // round to nearest (|t| < 2^22)
  const float f = t - r;
  const float p = 1.0f + f * (0.693147181f + f * (0.240226507f + f * (0.0555041087f +
                  f * (0.00961812911f + f * (0.00133335581f + f * 0.000154035304f)))));
  const int32_t bits = (static_cast<int32_t>(r) + 127) << 23;
  float scale;
  std::memcpy(&scale, &bits, sizeof scale);
  return p * scale;
}

bool finite3(const glm::vec3& v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); }

int pairSlot(int j, int k) { return j * kJointCount + k; }  // j < k
constexpr int kPairSlots = kJointCount * kJointCount;

// Triangle entries of all joint pairs, structure of arrays, pair p at [offset[p], offset[p+1]).
struct PairLists {
  std::vector<uint32_t> offset;       // kPairSlots + 1
  std::vector<float> a, b;            // the triangle's weights of the pair's lower and higher joint
  std::vector<float> m;               // area * a * b
  std::vector<float> mx, my, mz;      // m * centroid
};

// Over the entries [b0, b1) of a pair whose lower joint the vertex weighs wj and higher joint wk:
// sum of k * m * centroid (x, y, z) and of k * m, k = exp(-(a wk - b wj)^2 / sigma^2): the hot loop of
// the precomputation. Four entries at a time with the GCC/Clang vector extension (SSE2 natively, wasm
// SIMD under emscripten with -msimd128, plain scalar code otherwise); a scalar loop for the rest.
#if defined(__GNUC__) || defined(__clang__)
typedef float v4f __attribute__((vector_size(16)));
typedef int32_t v4i __attribute__((vector_size(16)));

inline v4f load4(const float* p) {
  v4f v;
  std::memcpy(&v, p, sizeof v);
  return v;
}

// expNonPositive on four lanes, the argument clamped at -80.
inline v4f expNonPositive4(v4f x) {
  const v4f lo = {-80.0f, -80.0f, -80.0f, -80.0f};
  const v4i below = x < lo;
  x = (v4f)(((v4i)x & ~below) | ((v4i)lo & below));
  const v4f t = x * 1.44269504088896341f;
  const v4f r = (t + 12582912.0f) - 12582912.0f;
  const v4f f = t - r;
  const v4f p = 1.0f + f * (0.693147181f + f * (0.240226507f + f * (0.0555041087f +
                f * (0.00961812911f + f * (0.00133335581f + f * 0.000154035304f)))));
  const v4i bits = (__builtin_convertvector(r, v4i) + 127) << 23;
  return p * (v4f)bits;
}
#endif

void pairSums(const PairLists& l, uint32_t b0, uint32_t b1, float wj, float wk, float invSigma2, double out[4]) {
  const float* a = l.a.data();
  const float* b = l.b.data();
  const float* m = l.m.data();
  const float* x = l.mx.data();
  const float* y = l.my.data();
  const float* z = l.mz.data();
  double t[4] = {0, 0, 0, 0};
  uint32_t e = b0;
#if defined(__GNUC__) || defined(__clang__)
  v4f sx = {0, 0, 0, 0}, sy = sx, sz = sx, sm = sx;
  for (; e + 4 <= b1; e += 4) {
    const v4f d = load4(a + e) * wk - load4(b + e) * wj;
    const v4f k = expNonPositive4(-(d * d) * invSigma2);
    sx += k * load4(x + e);
    sy += k * load4(y + e);
    sz += k * load4(z + e);
    sm += k * load4(m + e);
  }
  for (int q = 0; q < 4; ++q) { t[0] += sx[q]; t[1] += sy[q]; t[2] += sz[q]; t[3] += sm[q]; }
#endif
  for (; e < b1; ++e) {
    const float d = a[e] * wk - b[e] * wj;
    const float k = expNonPositive(std::max(-80.0f, -(d * d) * invSigma2));
    t[0] += k * x[e]; t[1] += k * y[e]; t[2] += k * z[e]; t[3] += k * m[e];
  }
  for (int i = 0; i < 4; ++i) out[i] = t[i];
}

// A vertex's distinct weight vector, the key to share CoRs.
struct WeightKey {
  uint8_t count;
  uint8_t joint[4];
  uint32_t bits[4];
  bool operator==(const WeightKey& o) const {
    return count == o.count && std::memcmp(joint, o.joint, 4) == 0 && std::memcmp(bits, o.bits, 16) == 0;
  }
};
struct WeightKeyHash {
  size_t operator()(const WeightKey& k) const {
    uint64_t h = 1469598103934665603ull;
    auto mix = [&h](uint64_t v) { h = (h ^ v) * 1099511628211ull; };
    mix(k.count);
    for (int i = 0; i < 4; ++i) { mix(k.joint[i]); mix(k.bits[i]); }
    return static_cast<size_t>(h);
  }
};

std::string vertexMessage(const char* what, size_t i) {
  return std::string("skinning: ") + what + " at vertex " + std::to_string(i);
}

// ---- Skinner::build, stage by stage ----

// The inputs a build refuses: weights not one per vertex, a bad index, non-finite positions or joints, sigma.
Status checkSkinInputs(const TriangleMesh& restMesh, const JointPositions& restJoints, const SkinWeights& skin,
                       const SkinnerOptions& options) {
  const size_t nv = restMesh.positions.size();
  if (skin.joints.size() != nv || skin.weights.size() != nv)
    return Status::error(StatusCode::InvalidInput, "skinning: skin weights must have one entry per vertex (" +
                                                       std::to_string(nv) + " vertices)");
  if (restMesh.indices.size() % 3 != 0)
    return Status::error(StatusCode::InvalidInput, "skinning: index count is not a multiple of 3");
  for (uint32_t idx : restMesh.indices)
    if (idx >= nv) return Status::error(StatusCode::InvalidInput, "skinning: triangle index out of range");
  for (size_t i = 0; i < nv; ++i)
    if (!finite3(restMesh.positions[i])) return Status::error(StatusCode::InvalidInput, vertexMessage("non-finite position", i));
  for (int j = 0; j < kJointCount; ++j)
    if (!finite3(restJoints[j]))
      return Status::error(StatusCode::InvalidInput, std::string("skinning: non-finite rest joint ") + jointName(jointAt(j)));
  if (!(options.sigma > 0) || !std::isfinite(options.sigma))
    return Status::error(StatusCode::InvalidInput, "skinning: sigma must be positive");
  return Status::success();
}

// Each vertex's influences normalised, merged and in descending order of weight.
Status normaliseInfluences(const SkinWeights& skin, std::vector<VertexInfluences>* out) {
  const size_t nv = skin.weights.size();
  std::vector<VertexInfluences>& inf = *out;
  inf.assign(nv, VertexInfluences{});
  for (size_t i = 0; i < nv; ++i) {
    float acc[kJointCount] = {};
    for (int s = 0; s < 4; ++s) {
      const float w = skin.weights[i][s];
      if (!std::isfinite(w) || w < 0) return Status::error(StatusCode::InvalidInput, vertexMessage("negative or non-finite weight", i));
      if (w == 0) continue;
      if (skin.joints[i][s] >= kJointCount) return Status::error(StatusCode::InvalidInput, vertexMessage("joint index out of range", i));
      acc[skin.joints[i][s]] += w;
    }
    VertexInfluences& v = inf[i];
    double sum = 0;
    for (int j = 0; j < kJointCount; ++j)
      if (acc[j] > 0) {
        v.joint[v.count] = static_cast<uint8_t>(j);
        v.weight[v.count] = acc[j];
        ++v.count;
        sum += acc[j];
      }
    if (v.count == 0 || !(sum > 0)) return Status::error(StatusCode::InvalidInput, vertexMessage("no positive skin weight", i));
    if (!std::isfinite(sum)) return Status::error(StatusCode::InvalidInput, vertexMessage("skin weights overflow", i));
    for (int a = 0; a < v.count; ++a) v.weight[a] = static_cast<float>(v.weight[a] / sum);
    // Descending by weight (stable on the joint order): insertion sort of at most 4.
    for (int a = 1; a < v.count; ++a)
      for (int b = a; b > 0 && v.weight[b] > v.weight[b - 1]; --b) {
        std::swap(v.weight[b], v.weight[b - 1]);
        std::swap(v.joint[b], v.joint[b - 1]);
      }
  }
  return Status::success();
}

// A surface element's influences (a sub-triangle's interpolated weights over up to 12 joints).
struct Element {
  uint8_t count;
  uint8_t joint[12];
  float weight[12];
};

// The surface elements of triangle t, each passed to fn(area, centroid, element): the triangle, or where its
// corners' weights differ by more than maxWeightStep (Euclidean), its n x n sub-triangles with linearly
// interpolated weights (Le & Hodgins subdivide the mesh likewise so that the discrete integral sees the
// weights change gradually). Elements with fewer than two influences are in no pair list and are skipped.
template <class Fn>
void forEachElement(const TriangleMesh& restMesh, const std::vector<VertexInfluences>& inf, float step, size_t t, Fn&& fn) {
  constexpr int kMaxSubdivision = 8;
  const float area = restMesh.triangleArea(t);
  if (!(area > 0)) return;
  float w[3][kJointCount] = {};
  uint8_t used[kJointCount] = {};
  for (int c = 0; c < 3; ++c) {
    const VertexInfluences& v = inf[restMesh.indices[t * 3 + c]];
    for (int k = 0; k < v.count; ++k) { w[c][v.joint[k]] = v.weight[k]; used[v.joint[k]] = 1; }
  }
  Element e{};
  uint8_t joints[12];
  int nj = 0;
  for (int j = 0; j < kJointCount; ++j)
    if (used[j]) joints[nj++] = static_cast<uint8_t>(j);
  if (nj < 2) return;  // one influence: in no pair list
  int n = 1;
  if (step > 0) {
    float d2max = 0;
    for (int c = 0; c < 3; ++c) {
      float d2 = 0;
      for (int k = 0; k < nj; ++k) {
        const float d = w[c][joints[k]] - w[(c + 1) % 3][joints[k]];
        d2 += d * d;
      }
      d2max = std::max(d2max, d2);
    }
    n = std::min(kMaxSubdivision, std::max(1, static_cast<int>(std::ceil(std::sqrt(d2max) / step - 1e-4f))));
  }
  const glm::vec3 p0 = restMesh.vertex(t, 0), p1 = restMesh.vertex(t, 1), p2 = restMesh.vertex(t, 2);
  const float subArea = area / float(n * n);
  auto emit = [&](float b0, float b1) {  // an element by its centroid's barycentric coordinates
    const float b2 = 1.0f - b0 - b1;
    e.count = 0;
    for (int k = 0; k < nj; ++k) {
      const int j = joints[k];
      const float wj = b0 * w[0][j] + b1 * w[1][j] + b2 * w[2][j];
      if (wj > 0) { e.joint[e.count] = static_cast<uint8_t>(j); e.weight[e.count] = wj; ++e.count; }
    }
    if (e.count >= 2) fn(subArea, b0 * p0 + b1 * p1 + b2 * p2, e);
  };
  if (n == 1) { emit(1.0f / 3, 1.0f / 3); return; }
  const float inv = 1.0f / (3.0f * n);
  for (int i = 0; i < n; ++i)
    for (int j = 0; i + j < n; ++j) {
      emit((3 * i + 1) * inv, (3 * j + 1) * inv);                      // upward sub-triangle
      if (i + j + 2 <= n) emit((3 * i + 2) * inv, (3 * j + 2) * inv);  // downward
    }
}

// The pair lists as they are gathered: the exact entries of unbinned pairs (pair-major, pair p at
// [fillAt[p], fillAt[p] + exactCount[p])) and the grid cells of binned ones (double sums per cell).
struct PairGathering {
  struct Cell { double m = 0, ma = 0, mb = 0, mx = 0, my = 0, mz = 0; };
  int grid = 0;
  std::vector<uint8_t> binned;                // per pair slot
  std::vector<uint32_t> exactCount, fillAt;   // per pair slot (fillAt has one more)
  PairLists exact;                            // offset unused
  std::vector<std::vector<Cell>> cells;       // per binned pair, grid x grid
};

// How many elements each joint pair's list gets (the first of two passes over the elements).
std::vector<uint32_t> countPairElements(const TriangleMesh& restMesh, const std::vector<VertexInfluences>& inf, float step,
                                        size_t* elementCount) {
  std::vector<uint32_t> counts(kPairSlots, 0);
  for (size_t t = 0; t < restMesh.triangleCount(); ++t)
    forEachElement(restMesh, inf, step, t, [&](float, const glm::vec3&, const Element& el) {
      ++*elementCount;
      for (int x = 0; x < el.count; ++x)
        for (int y = x + 1; y < el.count; ++y) ++counts[pairSlot(el.joint[x], el.joint[y])];
    });
  return counts;
}

// Which pairs to bin (more than binMinElements elements: a grid over their weights replaces them), and room for
// the exact entries of the others.
PairGathering planPairLists(const std::vector<uint32_t>& counts, const SkinnerOptions& options, size_t* binnedPairs) {
  PairGathering g;
  g.grid = std::max(0, options.binResolution);
  g.binned.assign(kPairSlots, 0);
  for (int p = 0; p < kPairSlots; ++p)
    if (g.grid > 0 && counts[p] > static_cast<uint32_t>(std::max(0, options.binMinElements))) {
      g.binned[p] = 1;
      ++*binnedPairs;
    }
  g.exactCount.assign(kPairSlots, 0);
  for (int p = 0; p < kPairSlots; ++p) g.exactCount[p] = g.binned[p] ? 0 : counts[p];
  g.fillAt.assign(kPairSlots + 1, 0);
  for (int p = 0; p < kPairSlots; ++p) g.fillAt[p + 1] = g.fillAt[p] + g.exactCount[p];
  const size_t exactTotal = g.fillAt[kPairSlots];
  for (std::vector<float>* v : {&g.exact.a, &g.exact.b, &g.exact.m, &g.exact.mx, &g.exact.my, &g.exact.mz}) v->resize(exactTotal);
  g.cells.resize(kPairSlots);
  for (int p = 0; p < kPairSlots; ++p)
    if (g.binned[p]) g.cells[p].resize(static_cast<size_t>(g.grid) * g.grid);
  return g;
}

// The second pass: each element's pairs written as exact entries or added into their pair's grid cell.
void gatherPairEntries(const TriangleMesh& restMesh, const std::vector<VertexInfluences>& inf, float step, PairGathering* g) {
  std::vector<uint32_t> cursor(g->fillAt.begin(), g->fillAt.end() - 1);
  const int grid = g->grid;
  PairLists& ex = g->exact;
  for (size_t t = 0; t < restMesh.triangleCount(); ++t)
    forEachElement(restMesh, inf, step, t, [&](float area, const glm::vec3& centroid, const Element& el) {
      for (int x = 0; x < el.count; ++x)
        for (int y = x + 1; y < el.count; ++y) {
          const int p = pairSlot(el.joint[x], el.joint[y]);
          const float a = el.weight[x], b = el.weight[y];
          const float m = area * a * b;
          if (!g->binned[p]) {
            const uint32_t e = cursor[p]++;
            ex.a[e] = a; ex.b[e] = b; ex.m[e] = m;
            ex.mx[e] = m * centroid.x; ex.my[e] = m * centroid.y; ex.mz[e] = m * centroid.z;
          } else {
            const int ia = std::min(grid - 1, static_cast<int>(a * grid));
            const int ib = std::min(grid - 1, static_cast<int>(b * grid));
            PairGathering::Cell& c = g->cells[p][static_cast<size_t>(ia) * grid + ib];
            c.m += m; c.ma += double(m) * a; c.mb += double(m) * b;
            c.mx += double(m) * centroid.x; c.my += double(m) * centroid.y; c.mz += double(m) * centroid.z;
          }
        }
    });
}

// The final layout: per pair, its exact entries or its non-empty cells (each cell one entry at its
// mass-weighted mean weights).
PairLists layOutPairLists(const PairGathering& g) {
  PairLists lists;
  lists.offset.assign(kPairSlots + 1, 0);
  for (int p = 0; p < kPairSlots; ++p) {
    size_t n = g.exactCount[p];
    if (g.binned[p]) {
      n = 0;
      for (const PairGathering::Cell& c : g.cells[p]) n += c.m > 0;
    }
    lists.offset[p + 1] = lists.offset[p] + static_cast<uint32_t>(n);
  }
  const size_t total = lists.offset[kPairSlots];
  lists.a.resize(total); lists.b.resize(total); lists.m.resize(total);
  lists.mx.resize(total); lists.my.resize(total); lists.mz.resize(total);
  for (int p = 0; p < kPairSlots; ++p) {
    uint32_t o = lists.offset[p];
    if (!g.binned[p]) {
      const uint32_t s = g.fillAt[p], n = g.exactCount[p];
      const PairLists& ex = g.exact;
      std::copy(ex.a.begin() + s, ex.a.begin() + s + n, lists.a.begin() + o);
      std::copy(ex.b.begin() + s, ex.b.begin() + s + n, lists.b.begin() + o);
      std::copy(ex.m.begin() + s, ex.m.begin() + s + n, lists.m.begin() + o);
      std::copy(ex.mx.begin() + s, ex.mx.begin() + s + n, lists.mx.begin() + o);
      std::copy(ex.my.begin() + s, ex.my.begin() + s + n, lists.my.begin() + o);
      std::copy(ex.mz.begin() + s, ex.mz.begin() + s + n, lists.mz.begin() + o);
    } else {
      for (const PairGathering::Cell& c : g.cells[p]) {
        if (!(c.m > 0)) continue;
        lists.a[o] = float(c.ma / c.m); lists.b[o] = float(c.mb / c.m); lists.m[o] = float(c.m);
        lists.mx[o] = float(c.mx); lists.my[o] = float(c.my); lists.mz[o] = float(c.mz);
        ++o;
      }
    }
  }
  return lists;
}

// The distinct multi-influence weight vectors (one CoR each), with a representative vertex each, the set of
// every vertex (UINT32_MAX: one influence), and the order to compute them in: by joint set, so that
// consecutive queries read the same pair lists from cache.
struct WeightSets {
  std::vector<uint32_t> representative;
  std::vector<uint32_t> ofVertex;
  std::vector<uint32_t> order;
};

WeightSets groupWeightSets(const std::vector<VertexInfluences>& inf) {
  WeightSets ws;
  std::unordered_map<WeightKey, uint32_t, WeightKeyHash> setOf;
  ws.ofVertex.assign(inf.size(), UINT32_MAX);
  for (size_t i = 0; i < inf.size(); ++i) {
    const VertexInfluences& v = inf[i];
    if (v.count < 2) continue;
    WeightKey key{};
    key.count = v.count;
    for (int s = 0; s < v.count; ++s) { key.joint[s] = v.joint[s]; std::memcpy(&key.bits[s], &v.weight[s], 4); }
    auto found = setOf.emplace(key, static_cast<uint32_t>(ws.representative.size()));
    if (found.second) ws.representative.push_back(static_cast<uint32_t>(i));
    ws.ofVertex[i] = found.first->second;
  }
  const size_t n = ws.representative.size();
  ws.order.resize(n);
  std::vector<uint32_t> jointSetKey(n);
  for (size_t s = 0; s < n; ++s) {
    ws.order[s] = static_cast<uint32_t>(s);
    const VertexInfluences& v = inf[ws.representative[s]];
    uint8_t js[4] = {255, 255, 255, 255};
    std::copy(v.joint, v.joint + v.count, js);
    std::sort(js, js + 4);
    jointSetKey[s] = (uint32_t(js[0]) << 24) | (uint32_t(js[1]) << 16) | (uint32_t(js[2]) << 8) | js[3];
  }
  std::sort(ws.order.begin(), ws.order.end(), [&](uint32_t x, uint32_t y) {
    return jointSetKey[x] != jointSetKey[y] ? jointSetKey[x] < jointSetKey[y] : x < y;
  });
  return ws;
}

// Le & Hodgins eq. 4 for one weight vector: the CoR as the similarity-weighted mean of the elements' centroids
// over every pair of its joints. False when the similarity mass is below `threshold` (LBS for that vertex).
bool centreOfRotation(const VertexInfluences& v, const PairLists& lists, float invSigma2, double threshold, glm::vec3* cor,
                      size_t* kernels) {
  double num[3] = {0, 0, 0}, den = 0;
  for (int x = 0; x < v.count; ++x)
    for (int y = x + 1; y < v.count; ++y) {
      // The pair's lower joint carries list weight `a`.
      int j = v.joint[x], k = v.joint[y];
      float wj = v.weight[x], wk = v.weight[y];
      if (j > k) { std::swap(j, k); std::swap(wj, wk); }
      const int p = pairSlot(j, k);
      const uint32_t b0 = lists.offset[p], b1 = lists.offset[p + 1];
      double sums[4];
      pairSums(lists, b0, b1, wj, wk, invSigma2, sums);
      *kernels += b1 - b0;
      const double f = double(wj) * wk;
      num[0] += f * sums[0];
      num[1] += f * sums[1];
      num[2] += f * sums[2];
      den += f * sums[3];
    }
  if (!(den > threshold && den > 0)) return false;
  *cor = glm::vec3(float(num[0] / den), float(num[1] / den), float(num[2] / den));
  return true;
}

}  // namespace

// Checks the input, normalises the influences, gathers the surface elements into one list per joint pair
// (binned where long), then computes one CoR per distinct weight vector (Le & Hodgins Sec 4.2).
Status Skinner::build(const TriangleMesh& restMesh, const JointPositions& restJoints, const SkinWeights& skin,
                      const SkinnerOptions& options) {
  *this = Skinner();
  Status s = checkSkinInputs(restMesh, restJoints, skin, options);
  std::vector<VertexInfluences> inf;
  if (s.ok()) s = normaliseInfluences(skin, &inf);
  if (!s.ok()) return s;
  const size_t nv = restMesh.positions.size(), nt = restMesh.triangleCount();
  const float step = options.maxWeightStep;

  double totalArea = 0;
  for (size_t t = 0; t < nt; ++t) totalArea += restMesh.triangleArea(t);
  const std::vector<uint32_t> counts = countPairElements(restMesh, inf, step, &stats_.elements);
  PairGathering gathering = planPairLists(counts, options, &stats_.binnedPairs);
  gatherPairEntries(restMesh, inf, step, &gathering);
  const PairLists lists = layOutPairLists(gathering);
  gathering = PairGathering();
  stats_.pairEntries = lists.offset[kPairSlots];

  const WeightSets sets = groupWeightSets(inf);
  const float invSigma2 = 1.0f / (options.sigma * options.sigma);
  const double threshold = options.minSimilarity * totalArea;
  std::vector<glm::vec3> setCor(sets.representative.size(), glm::vec3(0));
  std::vector<uint8_t> setOk(sets.representative.size(), 0);
  size_t kernels = 0;
  for (uint32_t k : sets.order)
    setOk[k] = centreOfRotation(inf[sets.representative[k]], lists, invSigma2, threshold, &setCor[k], &kernels);
  cor_.assign(nv, glm::vec3(0));
  hasCor_.assign(nv, 0);
  for (size_t i = 0; i < nv; ++i) {
    const uint32_t k = sets.ofVertex[i];
    if (k == UINT32_MAX || !setOk[k]) continue;
    cor_[i] = setCor[k];
    hasCor_[i] = 1;
    ++stats_.centers;
  }

  rest_ = restMesh.positions;
  influences_ = std::move(inf);
  restJoints_ = restJoints;
  stats_.vertices = nv;
  stats_.triangles = nt;
  stats_.weightSets = sets.representative.size();
  stats_.kernelEvaluations = kernels;
  return Status::success();
}

void Skinner::deform(const Pose& pose, SkinningMethod method, std::vector<glm::vec3>* out) const {
  JointPositions posed;
  JointRotations global;
  forwardKinematics(restJoints_, pose, &posed, &global);
  deform(posed, global, method, out);
}

void Skinner::deform(const JointPositions& posed, const JointRotations& global, SkinningMethod method,
                     std::vector<glm::vec3>* out) const {
  const size_t nv = rest_.size();
  out->resize(nv);
  // Per joint, in displacement form: v' - v = A_j v + b_j with A_j = R_j - I, b_j = (p'_j - p_j) - A_j p_j
  // (= R_j (v - p_j) + p'_j - v). At rest A_j and b_j are exactly 0.
  glm::mat3 A[kJointCount];
  glm::vec3 b[kJointCount];
  glm::quat q[kJointCount];
  for (int j = 0; j < kJointCount; ++j) {
    q[j] = glm::normalize(global[j]);
    A[j] = glm::mat3_cast(q[j]) - glm::mat3(1.0f);
    b[j] = (posed[j] - restJoints_[j]) - A[j] * restJoints_[j];
  }
  const bool cor = method == SkinningMethod::OptimizedCentersOfRotation;
  for (size_t i = 0; i < nv; ++i) {
    const VertexInfluences& inf = influences_[i];
    const glm::vec3& v = rest_[i];
    if (!cor || !hasCor_[i]) {
      glm::vec3 d(0);
      for (int s = 0; s < inf.count; ++s) d += inf.weight[s] * (A[inf.joint[s]] * v + b[inf.joint[s]]);
      (*out)[i] = v + d;
      continue;
    }
    // Blend the rotations in the hemisphere of the dominant influence's.
    const glm::vec3& c = cor_[i];
    const glm::quat& q0 = q[inf.joint[0]];
    glm::quat qb(0, 0, 0, 0);
    glm::vec3 dc(0);
    for (int s = 0; s < inf.count; ++s) {
      const int j = inf.joint[s];
      const float w = glm::dot(q[j], q0) < 0 ? -inf.weight[s] : inf.weight[s];
      qb.w += w * q[j].w; qb.x += w * q[j].x; qb.y += w * q[j].y; qb.z += w * q[j].z;
      dc += inf.weight[s] * (A[j] * c + b[j]);  // LBS(c) - c
    }
    qb = glm::normalize(qb);
    const glm::mat3 Ai = glm::mat3_cast(qb) - glm::mat3(1.0f);
    (*out)[i] = v + (Ai * (v - c) + dc);  // q (v - c) + LBS(c), in displacement form
  }
}

bool Skinner::centerOfRotation(size_t vertex, glm::vec3* out) const {
  if (vertex >= hasCor_.size() || !hasCor_[vertex]) return false;
  *out = cor_[vertex];
  return true;
}

float signedVolume(const std::vector<glm::vec3>& positions, const std::vector<uint32_t>& indices) {
  double v = 0;
  for (size_t t = 0; t + 2 < indices.size(); t += 3) {
    const glm::dvec3 a(positions[indices[t]]), b(positions[indices[t + 1]]), c(positions[indices[t + 2]]);
    v += glm::dot(a, glm::cross(b, c));
  }
  return static_cast<float>(v / 6.0);
}

float signedVolume(const TriangleMesh& mesh) { return signedVolume(mesh.positions, mesh.indices); }

}  // namespace chairfit
