// Avatar files of every kind a user brings: a rigged glTF/GLB (rigged_avatar.h),
// or an unrigged mesh (OBJ, PLY, or a glTF without a skin) rigged from its shape (scan_rigging.h); then
// the seated anthropometry (anthropometry.h).
#pragma once
#include <cstdint>
#include <string>

#include "chairfit/body/avatar.h"
#include "chairfit/io/gltf_loader.h"
#include "chairfit/core/status.h"

namespace chairfit {

struct AvatarImportOptions {
  float stature_m = 0;  // the user's stature, metres; 0 = unknown (the file's units decide)
};

// Reads, rigs and measures an avatar file held in memory. `fileName` only picks nothing: the format is
// recognised from the content (GLB magic, JSON, "ply", OBJ text).
Status importAvatar(const uint8_t* data, size_t size, const ExternalFiles& externals, const AvatarImportOptions& options,
                    Avatar* out);

}  // namespace chairfit
