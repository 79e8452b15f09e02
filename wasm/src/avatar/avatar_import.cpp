// Avatar import: rigged glTF first, otherwise the geometry rigged as a scan; then measured seated.
#include "chairfit/avatar/avatar_import.h"

#include <cctype>

#include "chairfit/body/anthropometry.h"
#include "chairfit/io/mesh_io.h"
#include "chairfit/avatar/rigged_avatar.h"
#include "chairfit/avatar/scan_rigging.h"

namespace chairfit {
namespace {

bool looksLikeGltf(const uint8_t* data, size_t size) {
  if (size >= 4 && data[0] == 'g' && data[1] == 'l' && data[2] == 'T' && data[3] == 'F') return true;
  size_t i = (size >= 3 && data[0] == 0xEF && data[1] == 0xBB && data[2] == 0xBF) ? 3 : 0;
  while (i < size && std::isspace(data[i])) ++i;
  return i < size && data[i] == '{';
}

}  // namespace

Status importAvatar(const uint8_t* data, size_t size, const ExternalFiles& externals, const AvatarImportOptions& options,
                    Avatar* out) {
  if (size == 0) return Status::error(StatusCode::InvalidInput, "empty file");
  Avatar avatar;
  Status s;
  TriangleMesh scan;
  if (looksLikeGltf(data, size)) {
    RiggedAvatarOptions ro;
    ro.stature_m = options.stature_m;
    s = loadRiggedAvatar(data, size, externals, ro, &avatar);
    if (s.code == StatusCode::Unsupported && s.message.rfind("no skin", 0) == 0) {
      // An unskinned glTF: its triangles are a scan.
      LoadedScene scene;
      s = loadGltf(data, size, externals, LoadLimits{}, &scene);
      if (!s.ok()) return s;
      scan = std::move(scene.mesh);
    } else if (!s.ok()) {
      return s;
    }
  } else {
    s = readMeshFile(data, size, &scan);
    if (!s.ok()) return s;
  }
  if (!scan.positions.empty() || avatar.mesh.positions.empty()) {
    if (scan.triangleCount() == 0) return Status::error(StatusCode::InvalidInput, "the file has no triangles");
    ScanRigOptions so;
    so.stature_m = options.stature_m;
    s = rigScan(scan, so, &avatar);
    if (!s.ok()) return s;
  }
  s = measureAvatar(&avatar);
  if (!s.ok()) return s;
  *out = std::move(avatar);
  return Status::success();
}

}  // namespace chairfit
