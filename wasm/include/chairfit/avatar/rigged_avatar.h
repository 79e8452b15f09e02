// Rigged glTF avatars: a skinned glTF/GLB body -> Avatar (avatar.h) with our 18 joints,
// skin weights folded onto them, body-part labels and the stature, standing in metres, Y up, facing +Z,
// feet on y = 0 and the pelvis over the origin.
//
// Skinning follows the glTF 2.0 specification, section 3.7.3: the skinned mesh node's own transform is
// ignored and a vertex's position is sum_k w_k * jointWorld_k * inverseBind_k * v, with the joints' node
// transforms as the file has them (its default pose, which is the rest pose here). Files whose skinned mesh
// is only consistent with its joints when the mesh node transform is applied as well (three.js's reading,
// seen in some centimetre exports) are read that way, with a warning.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include "chairfit/body/avatar.h"
#include "chairfit/io/gltf_loader.h"
#include "chairfit/core/status.h"

namespace chairfit {

struct RiggedAvatarOptions {
  float stature_m = 0;           // the user's stature, metres (0.5-2.6); 0 = not given: the file's units decide
  float minStature_m = 1.2f;     // without a given stature, a body this tall or taller (and at most
  float maxStature_m = 2.2f;     //   maxStature_m) is taken as metres; otherwise the unit factor that puts it in range
  float defaultStature_m = 1.70f;  // used (with a warning) when no unit factor (10^k, inch) puts the body in range
  LoadLimits limits;             // file size, triangle count and node depth limits of the glTF loader
};

// Loads a rigged avatar from a .glb or .gltf held in memory (externals: the buffers a .gltf names).
// Ok: `out` is filled (source Rigged, mappedFrom, unmapped, warnings such as "rest pose: T-pose").
// Unsupported "no skin: not a rigged avatar" when the file has no skinned mesh (use scan rigging instead);
// Unsupported for compressed meshes; InvalidInput for broken data, a skeleton that is
// not humanoid, "two people in one file" and "the person is lying down; stand the avatar up"; TooLarge over
// the limits.
//
// Orientation rule (glTF is Y-up by specification): the feet-to-head axis (head joint minus the mid-ankles)
// after skinning must be within 45 degrees of +Y. A rotated root above the joints, as CesiumMan's Z_UP node,
// is already applied by skinning, so such files are upright here with no special case. Upside down is turned
// over (an axis flip, never a pose). A horizontal body is turned upright only when the file explains it:
// the skinned mesh node's ancestors carry the rotation that stands it up (a rotated root that glTF skinning
// ignores for the mesh), or a node above the mesh or the skeleton is named as a Z-up root ("Z_UP", "ZUp")
// and the head points along +Z. Otherwise the person is lying down and is refused. An axis within 8 degrees
// of +Y is kept as it is; a larger lean is straightened with a warning. The facing (+Z) comes from the hip
// line (left hip minus right hip, crossed with up) plus the feet (toe joints and the foot vertices ahead
// of the ankles); the feet alone when the sides are not known from names. Within 8 degrees of a file axis
// it snaps to that axis.
Status loadRiggedAvatar(const uint8_t* data, size_t size, const ExternalFiles& externals, const RiggedAvatarOptions& options,
                        Avatar* out);

// Arm pose of a standing skeleton (Y up): the upper arms' mean angle below horizontal decides.
enum class ArmPose { TPose, APose, ArmsDown, ArmsRaised };
// "T-pose" (< 20 degrees below horizontal), "A-pose" (20-65), "arms down" (> 65), "arms raised" (> 20 above)
const char* armPoseName(ArmPose pose);
ArmPose classifyArmPose(const JointPositions& joints, float* angleBelowHorizontal_deg = nullptr);

}  // namespace chairfit
