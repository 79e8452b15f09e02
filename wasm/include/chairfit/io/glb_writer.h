// Binary glTF 2.0 (GLB) writer for generated chairs and single meshes: a JSON chunk and a BIN chunk
// built directly (no tinygltf needed), positions FLOAT VEC3 with min/max, per-vertex normals smoothed
// within each component and split where the surface creases, indices UNSIGNED_SHORT when the mesh has
// fewer than 65536 vertices, else UNSIGNED_INT. asset.generator is "chairfit generator".
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include <array>

#include <glm/gtc/quaternion.hpp>

#include "chairfit/body/avatar.h"
#include "chairfit/chair/chair_generator.h"
#include "chairfit/core/mesh.h"
#include "chairfit/core/status.h"

namespace chairfit {

struct GlbWriteOptions {
  // true: a root node "Chair" with one child node (and mesh) per component, named after the component,
  // node extras {"chairfit": {"part": "seat"}}, materials named after the component materials.
  // false: all triangles merged into one mesh in one node "Chair" with one material "Material", no extras.
  bool labelled = true;
  // Store positions Z-up as (x, -z, y) and give the root node a -90 degree rotation about X, so the
  // world result is unchanged (a loader must apply node transforms).
  bool zUpRoot = false;
  // Store positions in centimetres (x100) and give the root node scale 0.01.
  bool centimetres = false;
  // Write the root transform as a 4x4 column-major "matrix" instead of rotation/scale.
  bool useMatrix = false;
  // Normals are smoothed across edges whose faces differ by less than this angle.
  float creaseAngle_deg = 40.0f;
};

// Writes a generated chair. The root node (the single node when not labelled) carries the transform.
Status writeChairGlb(const GeneratedChair& chair, const GlbWriteOptions& options, std::vector<uint8_t>* out);

// Writes one mesh as one node `nodeName` with one material `materialName` (e.g. a posed body).
// options.labelled is ignored; the transform options apply to that node.
Status writeMeshGlb(const TriangleMesh& mesh, const std::string& nodeName, const std::string& materialName,
                    const GlbWriteOptions& options, std::vector<uint8_t>* out);

// Writes an avatar as a skinned glTF: a mesh node "Body" with a skin over 18 joint nodes named as in
// skeleton.h (pelvis root), inverse bind matrices from the rest joints. With `localRotations` the joint
// nodes carry that pose (rotations relative to the rest pose, about each joint) and the pelvis is moved
// by `rootTranslation`: a viewer shows the posed body. Loads in three.js as a SkinnedMesh.
Status writeAvatarGlb(const Avatar& avatar, const std::array<glm::quat, kJointCount>* localRotations,
                      const glm::vec3& rootTranslation, std::vector<uint8_t>* out);

}  // namespace chairfit
