// Rigging a raw 3D body scan: units, axes and facing normalised, the paper's 18 joints found from the
// shape alone, per-vertex body-part labels and smooth skin weights (Mao et al. 2021, Sec 4.1 "pose-free
// segmentation": cross-section slices and segmentation lines; method, sources and limits in
// scan_rigging.cpp). Input: one person standing in a T, A or relaxed arms-down pose, legs apart or pressed
// together, arms free or lying against the trunk (hands on the thighs too), any units (or normalised to
// height 1 with the stature given), Y or Z up, facing any horizontal direction; a hat or cap above the
// head, open clothing or helper layers beside a closed body (a MakeHuman export) and stray pieces are
// allowed. Output: an Avatar in the rest-pose convention of avatar.h (metres, Y up, facing +Z, feet on
// y = 0, x = z = 0 at the ankles' mid-point). Native time ~0.1-0.4 s for a 50k-triangle scan.
#pragma once
#include <string>

#include <glm/glm.hpp>

#include "chairfit/body/avatar.h"
#include "chairfit/core/mesh.h"
#include "chairfit/core/status.h"

namespace chairfit {

enum class ScanUnit { Auto, Metre, Decimetre, Centimetre, Millimetre, Inch };
const char* scanUnitName(ScanUnit u);  // "auto", "m", "dm", "cm", "mm", "inch"

enum class ScanUpAxis { Auto, Y, Z };

enum class ScanPose { T, A, ArmsDown };
const char* scanPoseName(ScanPose p);  // "T", "A", "arms-down"

struct ScanRigOptions {
  // The person's stature in metres, 0 = unknown. When given, the scan is scaled to it (whatever its units);
  // a scan normalised to height 1 needs it.
  float stature_m = 0;
  ScanUnit unit = ScanUnit::Auto;    // Auto: the unit that puts the stature in 1.2-2.2 m
  ScanUpAxis up = ScanUpAxis::Auto;  // Auto: the axis along which the shape has legs below and a head above
  // Voxel edge for the shape analysis, as a fraction of stature (1/200: 8.8 mm for 1.75 m). Smaller is
  // slower (cubic) and finer.
  float voxelFraction = 1.0f / 200.0f;
  // Skin weights at the joints the seated pose leaves as they are (ankles, wrists, the spine): the blend
  // spans +-this fraction of the shorter adjacent bone. Hips, knees, shoulders and elbows follow blends
  // fitted on the body model's skin weights (scan_rigging.cpp).
  float weightBlend = 0.25f;
};

// What rigScan worked out, for the caller's report and for mapping results back to the file's frame.
struct ScanRigInfo {
  ScanUnit unit = ScanUnit::Auto;  // the unit detected or given (Auto when scaled to stature_m)
  bool normalisedHeight = false;   // the file's height was ~1 and stature_m set the scale
  char upAxis = 'y';               // the file axis that was up: 'y' or 'z' ...
  int upSign = 1;                  // ... and its sign (-1: the scan was upside down)
  ScanPose pose = ScanPose::A;
  float armAbductionDeg[2] = {0, 0};  // left, right upper arm from straight down (T ~90, A ~45)
  float fileStature = 0;              // stature in file units
  glm::mat3 rotation{1.0f};           // avatar point = (rotation * (file point - fileOrigin)) * scale
  glm::vec3 fileOrigin{0.0f};
  float scale = 1;
};

// Rigs `scan` (one closed or nearly closed surface; holes such as missing soles are tolerated, parts may
// overlap). Errors (InvalidInput, one line): no triangles; NaN coordinates; not a standing person ("this
// does not look like a standing person ...", a sitting one included); "two people in one file"; "the
// person is lying down"; "the scan is normalised to height 1: give your stature" (height 0.9-1.1 and no
// stature_m); units that give no plausible stature; legs or arms that cannot be separated ("the arms are
// folded across the trunk and cannot be told apart ..."). The Avatar gets source = Scan, mesh
// (transformed; the file's vertex order and triangles, less any open layers and stray pieces left out,
// which a warning names), joints, skin (4 slots), vertexParts, anthropometry.stature_m (the floor to the
// skull's top, under any headwear) and warnings; other measurements stay 0 for the anthropometry module.
// `info` (optional) gets the units, axes, pose and the file-to-avatar transform.
Status rigScan(const TriangleMesh& scan, const ScanRigOptions& options, Avatar* out, ScanRigInfo* info = nullptr);

}  // namespace chairfit
