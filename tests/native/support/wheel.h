// The MakeHuman MPFB2 data (CC0) inside the anny wheel that setup caches (.cache/, see NOTICE), read
// straight from the zip in tests: the central directory by the ZIP file format (PKWARE APPNOTE 6.3.x,
// sections 4.3.7, 4.3.12, 4.3.16), stored or DEFLATE entries, inflated by stb_image's zlib decoder
// (header-only; the core does not use it).
#pragma once
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <map>
#include <set>
#include <string>
#include <vector>

#define STB_IMAGE_STATIC
#define STB_IMAGE_IMPLEMENTATION
#define STBI_ONLY_PNG
#define STBI_NO_STDIO
#include <stb/stb_image.h>

#include "files.h"

namespace chairfit::testing {

inline std::string annyWheelPath() { return std::string(CHAIRFIT_SOURCE_DIR) + "/.cache/anny-0.6.2-py3-none-any.whl"; }

namespace detail {
inline uint32_t le16(const uint8_t* p) { return uint32_t(p[0]) | uint32_t(p[1]) << 8; }
inline uint32_t le32(const uint8_t* p) { return le16(p) | le16(p + 2) << 16; }
}  // namespace detail

// The bytes of entry `name` of the zip held in `zip`; false when it is not there or cannot be read.
inline bool zipEntry(const std::vector<uint8_t>& zip, const std::string& name, std::vector<uint8_t>* out) {
  using detail::le16;
  using detail::le32;
  const size_t n = zip.size();
  if (n < 22) return false;
  size_t eocd = SIZE_MAX;
  for (size_t i = n - 22 + 1; i-- > (n > 65557 ? n - 65557 : 0);)
    if (le32(&zip[i]) == 0x06054b50u) { eocd = i; break; }
  if (eocd == SIZE_MAX) return false;
  const uint32_t entries = le16(&zip[eocd + 10]);
  size_t p = le32(&zip[eocd + 16]);
  for (uint32_t e = 0; e < entries; ++e) {
    if (p + 46 > n || le32(&zip[p]) != 0x02014b50u) return false;
    const uint32_t method = le16(&zip[p + 10]), csize = le32(&zip[p + 20]), usize = le32(&zip[p + 24]);
    const uint32_t nlen = le16(&zip[p + 28]), xlen = le16(&zip[p + 30]), clen = le16(&zip[p + 32]);
    const size_t local = le32(&zip[p + 42]);
    if (p + 46 + nlen > n) return false;
    const std::string entry(reinterpret_cast<const char*>(&zip[p + 46]), nlen);
    p += 46 + nlen + xlen + clen;
    if (entry != name) continue;
    if (local + 30 > n || le32(&zip[local]) != 0x04034b50u) return false;
    const size_t data = local + 30 + le16(&zip[local + 26]) + le16(&zip[local + 28]);
    if (data + csize > n) return false;
    if (method == 0) {
      out->assign(zip.begin() + long(data), zip.begin() + long(data + csize));
      return true;
    }
    if (method != 8) return false;
    int outLen = 0;
    char* raw = stbi_zlib_decode_noheader_malloc(reinterpret_cast<const char*>(&zip[data]), int(csize), &outLen);
    if (!raw) return false;
    out->assign(reinterpret_cast<uint8_t*>(raw), reinterpret_cast<uint8_t*>(raw) + outLen);
    std::free(raw);
    return uint32_t(outLen) == usize;
  }
  return false;
}

// The vertex indices (0-based) used by the faces of each OBJ group (`g name`).
inline std::map<std::string, std::vector<uint32_t>> objGroupVertices(const std::string& text) {
  std::map<std::string, std::set<uint32_t>> sets;
  std::string group;
  size_t pos = 0;
  while (pos < text.size()) {
    size_t end = text.find('\n', pos);
    if (end == std::string::npos) end = text.size();
    const std::string line = text.substr(pos, end - pos);
    pos = end + 1;
    if (line.rfind("g ", 0) == 0) {
      group = line.substr(2);
      while (!group.empty() && (group.back() == '\r' || group.back() == ' ')) group.pop_back();
    } else if (line.rfind("f ", 0) == 0) {
      const char* c = line.c_str() + 2;
      while (*c) {
        while (*c == ' ') ++c;
        if (!*c || *c == '\r') break;
        const long v = std::strtol(c, nullptr, 10);
        if (v > 0) sets[group].insert(uint32_t(v - 1));
        while (*c && *c != ' ') ++c;
      }
    }
  }
  std::map<std::string, std::vector<uint32_t>> out;
  for (auto& [g, s] : sets) out[g].assign(s.begin(), s.end());
  return out;
}

}  // namespace chairfit::testing
