// Skeletal skinning of an avatar's rest mesh by a Pose (pose.h): linear blend skinning and skinning with
// optimized centres of rotation, the method Mao et al. 2021 use (Sec 4.2, eq. 1) to avoid the collapsing
// elbows and knees and the candy-wrapper twists of linear blending:
//   B. H. Le, J. K. Hodgins, "Real-time Skeletal Skinning with Optimized Centers of Rotation",
//   ACM Trans. Graph. 35(4) (SIGGRAPH 2016), Sec 4 (eqs. 1-4).
// Also the mesh volume helper used to measure what skinning loses (signedVolume, below).
#pragma once
#include <cstddef>
#include <cstdint>
#include <vector>

#include <glm/glm.hpp>

#include "chairfit/body/avatar.h"
#include "chairfit/core/mesh.h"
#include "chairfit/body/pose.h"
#include "chairfit/body/skeleton.h"
#include "chairfit/core/status.h"

namespace chairfit {

enum class SkinningMethod {
  LinearBlend,                 // v' = sum_j w_ij (q_j (v_i - p_j) + p'_j): eq. 1 as written
  OptimizedCentersOfRotation,  // v' = q_i (v_i - c_i) + LBS(c_i), q_i the normalised, sign-aligned
                               //   blend of the q_j: eq. 1 with p_j replaced by the CoR c_i
};

struct SkinnerOptions {
  // Kernel width of the weight similarity (Le & Hodgins 2016, eq. 3; they use 0.1).
  float sigma = 0.1f;
  // Integration accuracy (Le & Hodgins subdivide the mesh until neighbouring weights differ by at most
  // 0.1): a triangle whose corners' weight vectors differ by more than this (Euclidean) is integrated
  // as n x n sub-triangles with interpolated weights, n = ceil(difference / maxWeightStep) up to 8.
  // 0 = one element per triangle.
  float maxWeightStep = 0.1f;
  // Acceleration: an influence pair whose list holds more than binMinElements elements is summed over
  // a binResolution x binResolution grid of the elements' two weights instead (each cell at its
  // similarity-weighted mean weights). The kernel's argument varies by under 0.16 sigma across a 1/64
  // cell: CoRs moved by at most 0.2 mm on the test bodies. 0 = always exact.
  int binResolution = 64;
  int binMinElements = 2048;
  // A vertex whose similarity sum, divided by the mesh area, is below this has no CoR and is skinned by
  // LBS in both methods. Single-influence vertices always have a sum of 0 (and LBS is then rigid).
  double minSimilarity = 1e-12;
};

// Figures of the precomputation (for benchmarks and tests).
struct SkinnerStats {
  size_t vertices = 0, triangles = 0;
  size_t weightSets = 0;         // distinct multi-influence weight vectors (one CoR each)
  size_t centers = 0;            // vertices with a CoR
  size_t elements = 0;           // surface elements with two or more influences (triangles or parts)
  size_t pairEntries = 0;        // element (or grid cell) entries over all influence pairs
  size_t binnedPairs = 0;        // pairs summed over the grid
  size_t kernelEvaluations = 0;  // similarity kernel evaluations
};

// A skinning solver built once per avatar: it keeps the rest mesh, rest joints and normalised weights and
// precomputes the optimized centres of rotation, then deforms for any number of poses.
//
// Precomputation (Le & Hodgins Sec 4): the CoR of vertex i is
//   c_i = sum_t s(w_i, w_t) a_t x_t / sum_t s(w_i, w_t) a_t
// over surface elements t with area a_t, centroid x_t and weights w_t = the mean of their corners'
// weights (the triangles, or sub-triangles where a triangle's corner weights differ by more than
// maxWeightStep), and
//   s(w_p, w_v) = sum_{j != k} w_pj w_pk w_vj w_vk exp(-(w_pj w_vk - w_pk w_vj)^2 / sigma^2).
// A term is non-zero only when both weight vectors have joints j and k, so elements are listed per
// unordered joint pair (j, k) and a vertex visits only the lists of its own pairs (at most 6 for 4
// influences); a vertex with one influence visits none and keeps LBS (which is then rigid). Vertices
// with identical weights share one CoR, and the distinct weight vectors are processed grouped by joint
// set so the lists they read stay in cache. Cost:
//   O(V + E m^2 + sum over distinct weight sets u of sum over the pairs p of u of E_p),
// E = elements (1 to 64 per multi-influence triangle; the body below has 59.6k for its 9.8k such
// triangles), m = influences of an element (<= 12), E_p = the entries of pair p: its elements, or at
// most G(G+1)/2 grid cells (G = binResolution) once binned. With binning off the worst case is
// O(V E); with it a weight set costs at most 6 * max(binMinElements, G(G+1)/2) kernels, so the whole
// is linear: O(V + E m^2), about 12k kernels per distinct weight set at worst. Memory O(V + sum_p E_p).
// Measured with the defaults on 2 shared cores (load 3-5): the MakeHuman body of body_model.h (13,380
// vertices, 26,756 triangles) 12-16 ms native, ~32 ms under node (wasm SIMD); a pessimistic 13k-vertex
// body with 4 diffuse influences everywhere 70-200 ms native, 180-250 ms under node.
//
// Deformation: O(V * influences) per pose, single-threaded, no allocation once `out` has its size.
// Both methods are computed in displacement form, so the rest pose returns the rest mesh bit for bit.
// A vertex's influences as the skinner keeps them: duplicate joints merged, weights normalised to sum 1,
// at most four, in descending order of weight.
struct VertexInfluences {
  uint8_t count = 0;
  uint8_t joint[4] = {0, 0, 0, 0};
  float weight[4] = {0, 0, 0, 0};  // normalised, descending
};

class Skinner {
 public:
  // Validates and precomputes. Errors (InvalidInput): weights not one entry per vertex, an index out of
  // range, a non-finite position, a negative or non-finite weight, a positive weight on a joint index
  // >= kJointCount, a vertex with no positive weight. Weights are normalised to sum 1; duplicate joints
  // in a vertex's four slots are merged. On error the skinner is left empty.
  Status build(const TriangleMesh& restMesh, const JointPositions& restJoints, const SkinWeights& skin,
               const SkinnerOptions& options = {});

  bool empty() const { return rest_.empty(); }
  size_t vertexCount() const { return rest_.size(); }
  const SkinnerStats& stats() const { return stats_; }
  const JointPositions& restJoints() const { return restJoints_; }

  // Deformed positions of every rest vertex (same order); `out` is resized. Runs forwardKinematics.
  void deform(const Pose& pose, SkinningMethod method, std::vector<glm::vec3>* out) const;
  // The same from an already computed forward kinematics (posed joints and global rotations).
  void deform(const JointPositions& posed, const JointRotations& global, SkinningMethod method,
              std::vector<glm::vec3>* out) const;

  // The optimized centre of rotation of `vertex` in the rest pose; false (and `out` untouched) for a
  // vertex skinned by LBS in both methods.
  bool centerOfRotation(size_t vertex, glm::vec3* out) const;

 private:
  std::vector<glm::vec3> rest_;
  std::vector<VertexInfluences> influences_;
  std::vector<glm::vec3> cor_;       // per vertex
  std::vector<uint8_t> hasCor_;      // per vertex
  JointPositions restJoints_{};
  SkinnerStats stats_;
};

// Signed volume enclosed by a triangle mesh (divergence theorem: sum over triangles of
// a . (b x c) / 6, accumulated in double). Positive for a closed mesh wound counter-clockwise seen from
// outside; meaningful only for closed meshes (an open one depends on the origin). Lives here rather
// than in mesh.h (another owner's file) because measuring skinning's volume loss is its first use.
float signedVolume(const TriangleMesh& mesh);
float signedVolume(const std::vector<glm::vec3>& positions, const std::vector<uint32_t>& indices);

}  // namespace chairfit
