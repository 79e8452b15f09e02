// File helpers for tests: fixtures and the shared corpus (paths come from compile definitions).
#pragma once
#include <cstdint>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "chairfit/io/gltf_loader.h"

namespace chairfit::testing {

inline bool readFileBytes(const std::string& path, std::vector<uint8_t>* out) {
  std::ifstream f(path, std::ios::binary);
  if (!f) return false;
  out->assign(std::istreambuf_iterator<char>(f), std::istreambuf_iterator<char>());
  return true;
}

inline std::string corpusDir() { return CHAIRFIT_CORPUS_DIR; }
inline std::string fixturesDir() { return CHAIRFIT_FIXTURES_DIR; }

// The external buffers a .gltf at `path` names, read from beside it.
inline ExternalFiles externalsBeside(const std::string& path, const std::vector<uint8_t>& data) {
  ExternalFiles ext;
  const std::string dir = path.substr(0, path.find_last_of('/') + 1);
  for (const auto& uri : externalBufferUris(data.data(), data.size())) {
    std::vector<uint8_t> bytes;
    if (readFileBytes(dir + uri, &bytes)) ext[uri] = std::move(bytes);
  }
  return ext;
}

}  // namespace chairfit::testing
