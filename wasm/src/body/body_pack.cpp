// Reader of the body data pack (body_pack.h). The layout is documented in tools/build_body_pack.py,
// which writes it. Every read is bounds-checked; the pack is rejected at the first inconsistency.
#include "chairfit/body/body_pack.h"

#include <cmath>
#include <cstring>
#include <utility>

namespace chairfit {
namespace {

constexpr char kMagic[8] = {'C', 'F', 'B', 'O', 'D', 'Y', 'P', 'K'};
constexpr size_t kHeaderSize = 64;

// CRC-32 (IEEE 802.3, reflected 0xEDB88320), as zlib.crc32.
uint32_t crc32(const uint8_t* data, size_t size) {
  static const std::array<uint32_t, 256> table = [] {
    std::array<uint32_t, 256> t{};
    for (uint32_t i = 0; i < 256; ++i) {
      uint32_t c = i;
      for (int k = 0; k < 8; ++k) c = (c & 1) ? 0xEDB88320u ^ (c >> 1) : c >> 1;
      t[i] = c;
    }
    return t;
  }();
  uint32_t c = 0xFFFFFFFFu;
  for (size_t i = 0; i < size; ++i) c = table[(c ^ data[i]) & 0xFF] ^ (c >> 8);
  return c ^ 0xFFFFFFFFu;
}

Status bad(const std::string& m) { return Status::error(StatusCode::InvalidInput, "body pack: " + m); }

// Little-endian cursor over one section; a failed read latches `ok = false` and returns zeros.
struct Reader {
  const uint8_t* p;
  size_t size, pos = 0;
  bool ok = true;
  Reader(const uint8_t* data, size_t n) : p(data), size(n) {}
  bool take(size_t n) {
    if (!ok || n > size - pos) { ok = false; return false; }
    return true;
  }
  template <typename T> T get() {
    T v{};
    if (!take(sizeof(T))) return v;
    std::memcpy(&v, p + pos, sizeof(T));  // the pack is little-endian, as are x86, ARM and wasm
    pos += sizeof(T);
    return v;
  }
  const uint8_t* bytes(size_t n) {
    if (!take(n)) return nullptr;
    const uint8_t* b = p + pos;
    pos += n;
    return b;
  }
  std::string name() {
    const uint16_t n = get<uint16_t>();
    const uint8_t* b = bytes(n);
    return b ? std::string(reinterpret_cast<const char*>(b), n) : std::string();
  }
  void align4() { pos += (4 - pos % 4) % 4; if (pos > size) ok = false; }
  bool done() const { return ok && pos == size; }
};

struct Section { const uint8_t* data = nullptr; size_t size = 0; };

Status parseVert(Section s, BodyPack* pk) {
  Reader r(s.data, s.size);
  pk->meshVertexCount = r.get<uint32_t>();
  pk->rigVertexCount = r.get<uint32_t>();
  const uint32_t half = r.get<uint32_t>();
  pk->quantStep_m = r.get<float>();
  if (!r.ok) return bad("VERT section truncated");
  const uint64_t total = uint64_t(pk->meshVertexCount) + pk->rigVertexCount;
  if (pk->meshVertexCount < 4 || total > 32768 || half == 0 || half > total)
    return bad("bad vertex counts");
  if (!(pk->quantStep_m > 0 && pk->quantStep_m < 0.01f)) return bad("bad quantisation step");
  pk->halfRef.resize(total);
  pk->mirrored.resize(total);
  for (size_t i = 0; i < total; ++i) {
    const uint16_t v = r.get<uint16_t>();
    pk->halfRef[i] = v & 0x7FFF;
    pk->mirrored[i] = v >> 15;
    if (r.ok && pk->halfRef[i] >= half) return bad("half-vertex reference out of range");
  }
  r.align4();
  pk->halfBase.resize(half);
  for (auto& p : pk->halfBase) {
    p.x = r.get<float>();
    p.y = r.get<float>();
    p.z = r.get<float>();
    if (r.ok && !(std::abs(p.x) < 10 && std::abs(p.y) < 10 && std::abs(p.z) < 10))
      return bad("base vertex not finite or out of range");
  }
  if (!r.done()) return bad(r.ok ? "VERT section has trailing bytes" : "VERT section truncated");
  return Status::success();
}

Status parseTris(Section s, BodyPack* pk) {
  Reader r(s.data, s.size);
  const uint32_t n = r.get<uint32_t>();
  if (!r.ok || n == 0 || uint64_t(n) * 6 != s.size - 4) return bad("TRIS section size does not match its count");
  pk->indices.resize(size_t(n) * 3);
  for (auto& i : pk->indices) {
    i = r.get<uint16_t>();
    if (i >= pk->meshVertexCount) return bad("triangle index out of range");
  }
  return Status::success();
}

Status parseTargets(Section s, BodyPack* pk) {
  Reader r(s.data, s.size);
  const uint32_t n = r.get<uint32_t>();
  const size_t half = pk->halfCount();
  if (!r.ok || n > 65535) return bad("bad target count");
  pk->targets.resize(n);
  for (auto& t : pk->targets) {
    t.name = r.name();
    const uint8_t enc = r.get<uint8_t>();
    const uint32_t count = r.get<uint32_t>();
    if (!r.ok) return bad("TGTS section truncated");
    if (count > half) return bad("target " + t.name + " has more entries than vertices");
    t.vertex.resize(count);
    t.delta.resize(size_t(count) * 3);
    if (enc == 0) {
      const uint8_t* mask = r.bytes((half + 7) / 8);
      if (!mask) return bad("TGTS section truncated");
      size_t k = 0;
      for (size_t v = 0; v < half; ++v)
        if (mask[v >> 3] & (1u << (v & 7))) {
          if (k == count) return bad("target " + t.name + " mask does not match its count");
          t.vertex[k++] = uint16_t(v);
        }
      if (k != count) return bad("target " + t.name + " mask does not match its count");
      for (auto& d : t.delta) d = r.get<int16_t>();
    } else if (enc == 1) {
      for (uint32_t k = 0; k < count; ++k) {
        t.vertex[k] = r.get<uint16_t>();
        for (int c = 0; c < 3; ++c) t.delta[k * 3 + c] = r.get<int16_t>();
        if (r.ok && (t.vertex[k] >= half || (k > 0 && t.vertex[k] <= t.vertex[k - 1])))
          return bad("target " + t.name + " vertex index out of range or out of order");
      }
    } else {
      return bad("target " + t.name + " has unknown encoding");
    }
    if (!r.ok) return bad("TGTS section truncated");
  }
  if (!r.done()) return bad("TGTS section has trailing bytes");
  return Status::success();
}

Status parseMacro(Section s, BodyPack* pk) {
  Reader r(s.data, s.size);
  std::vector<float>* lists[4] = {&pk->genderAnchors, &pk->ageAnchors, &pk->muscleAnchors, &pk->weightAnchors};
  for (auto* l : lists) {
    const uint8_t n = r.get<uint8_t>();
    if (!r.ok || n == 0) return bad("MACR section: bad anchor count");
    l->resize(n);
    for (auto& a : *l) a = r.get<float>();
    for (size_t i = 0; r.ok && i < l->size(); ++i)
      if (!((*l)[i] >= -1 && (*l)[i] <= 2) || (i > 0 && (*l)[i] <= (*l)[i - 1]))
        return bad("MACR section: anchors not increasing");
  }
  const uint32_t n = r.get<uint32_t>();
  if (!r.ok || uint64_t(n) * 8 != s.size - r.pos) return bad("MACR section size does not match its count");
  pk->macro.resize(n);
  for (auto& e : pk->macro) {
    const uint8_t kind = r.get<uint8_t>();
    e.gender = r.get<uint8_t>();
    e.age = r.get<uint8_t>();
    e.muscle = r.get<uint8_t>();
    e.weight = r.get<uint8_t>();
    e.variant = r.get<uint8_t>();
    e.target = r.get<uint16_t>();
    if (kind > 3) return bad("MACR section: unknown kind");
    e.kind = static_cast<BodyMacroKind>(kind);
    if (e.gender >= pk->genderAnchors.size() || e.age >= pk->ageAnchors.size() ||
        e.muscle >= pk->muscleAnchors.size() || e.weight >= pk->weightAnchors.size() || e.variant > 1 ||
        e.target >= pk->targets.size())
      return bad("MACR section: entry out of range");
  }
  return Status::success();
}

Status parseModifiers(Section s, BodyPack* pk) {
  Reader r(s.data, s.size);
  const uint32_t n = r.get<uint32_t>();
  if (!r.ok || n > 4096) return bad("bad modifier count");
  pk->modifiers.resize(n);
  for (auto& m : pk->modifiers) {
    m.name = r.name();
    m.decr = r.get<int32_t>();
    m.incr = r.get<int32_t>();
    if (!r.ok) return bad("MODS section truncated");
    const int nt = int(pk->targets.size());
    if (m.name.empty() || m.decr < -1 || m.decr >= nt || m.incr < -1 || m.incr >= nt)
      return bad("modifier " + m.name + " refers to a missing target");
  }
  if (!r.done()) return bad("MODS section has trailing bytes");
  return Status::success();
}

Status parseRig(Section s, BodyPack* pk) {
  Reader r(s.data, s.size);
  const uint32_t n = r.get<uint32_t>();
  if (!r.ok || n == 0 || n > 255) return bad("bad bone count");
  pk->bones.resize(n);
  for (auto& b : pk->bones) {
    b.name = r.name();
    for (auto* end : {&b.head, &b.tail}) {
      const uint16_t k = r.get<uint16_t>();
      if (!r.ok || k == 0) return bad("bone " + b.name + " has an empty vertex list");
      end->resize(k);
      for (auto& v : *end) {
        v = r.get<uint16_t>();
        if (r.ok && v >= pk->packVertexCount()) return bad("bone " + b.name + " vertex out of range");
      }
    }
    if (!r.ok) return bad("RIG section truncated");
  }
  for (auto& j : pk->jointSources) {
    j.bone = r.get<uint8_t>();
    j.end = r.get<uint8_t>();
    if (r.ok && (j.bone >= n || j.end > 1)) return bad("joint source out of range");
  }
  if (!r.done()) return bad(r.ok ? "RIG section has trailing bytes" : "RIG section truncated");
  return Status::success();
}

Status parseSkin(Section s, BodyPack* pk) {
  const size_t nv = pk->meshVertexCount;
  if (s.size != nv * 12) return bad("SKIN section size does not match the vertex count");
  Reader r(s.data, s.size);
  pk->skin.joints.resize(nv);
  pk->skin.weights.resize(nv);
  for (auto& j : pk->skin.joints)
    for (auto& x : j) {
      x = r.get<uint8_t>();
      if (x >= kJointCount) return bad("skin joint out of range");
    }
  for (auto& w : pk->skin.weights) {
    uint16_t q[4];
    uint32_t sum = 0;
    for (int k = 0; k < 4; ++k) sum += q[k] = r.get<uint16_t>();
    if (sum == 0) return bad("a vertex has no skin weight");
    for (int k = 0; k < 4; ++k) w[k] = float(q[k]) / float(sum);
  }
  return Status::success();
}

Status parseParts(Section s, BodyPack* pk) {
  if (s.size != pk->meshVertexCount) return bad("PART section size does not match the vertex count");
  pk->parts.resize(s.size);
  for (size_t i = 0; i < s.size; ++i) {
    if (s.data[i] >= kBodyPartCount) return bad("body-part label out of range");
    pk->parts[i] = static_cast<BodyPart>(s.data[i]);
  }
  return Status::success();
}

}  // namespace

int BodyPack::findModifier(const std::string& name) const {
  for (size_t i = 0; i < modifiers.size(); ++i)
    if (modifiers[i].name == name) return int(i);
  return -1;
}

Status parseBodyPack(const uint8_t* data, size_t size, BodyPack* out) {
  if (!data || size < kHeaderSize) return bad("file too short (" + std::to_string(size) + " bytes)");
  if (std::memcmp(data, kMagic, 8) != 0) return bad("bad magic (not a chairfit body pack)");
  Reader h(data, kHeaderSize);
  h.pos = 8;
  BodyPack pk;
  pk.formatVersion = h.get<uint32_t>();
  if (pk.formatVersion != kBodyPackFormatVersion)
    return bad("format version " + std::to_string(pk.formatVersion) + ", this build reads version " +
               std::to_string(kBodyPackFormatVersion) + " (rebuild it: npm run setup)");
  const uint32_t headerSize = h.get<uint32_t>();
  std::memcpy(pk.wheelSha256.data(), h.bytes(32), 32);
  const uint32_t crc = h.get<uint32_t>();
  const uint32_t fileSize = h.get<uint32_t>();
  const uint32_t sectionCount = h.get<uint32_t>();
  if (headerSize != kHeaderSize) return bad("bad header size");
  if (fileSize != size)
    return bad("size mismatch: the header says " + std::to_string(fileSize) + " bytes, got " +
               std::to_string(size) + " (truncated?)");
  if (crc32(data + kHeaderSize, size - kHeaderSize) != crc) return bad("checksum mismatch (corrupted)");
  if (sectionCount == 0 || sectionCount > 64 || kHeaderSize + size_t(sectionCount) * 12 > size)
    return bad("bad section count");

  struct Want { const char* tag; Status (*parse)(Section, BodyPack*); Section s; };
  Want wants[] = {{"VERT", parseVert, {}}, {"TRIS", parseTris, {}}, {"TGTS", parseTargets, {}},
                  {"MACR", parseMacro, {}}, {"MODS", parseModifiers, {}}, {"RIG ", parseRig, {}},
                  {"SKIN", parseSkin, {}}, {"PART", parseParts, {}}};
  Reader t(data + kHeaderSize, size_t(sectionCount) * 12);
  for (uint32_t i = 0; i < sectionCount; ++i) {
    const uint8_t* tag = t.bytes(4);
    const uint32_t off = t.get<uint32_t>();
    const uint32_t len = t.get<uint32_t>();
    if (off < kHeaderSize + sectionCount * 12 || off > size || len > size - off)
      return bad("section " + std::string(reinterpret_cast<const char*>(tag), 4) + " out of bounds");
    if (std::memcmp(tag, "INFO", 4) == 0) pk.info.assign(reinterpret_cast<const char*>(data + off), len);
    for (auto& w : wants)
      if (std::memcmp(tag, w.tag, 4) == 0) {
        if (w.s.data) return bad(std::string("duplicate section ") + w.tag);
        w.s = {data + off, len};
      }
  }
  for (auto& w : wants) {  // in dependency order: VERT before the rest
    if (!w.s.data) return bad(std::string("missing section ") + w.tag);
    Status st = w.parse(w.s, &pk);
    if (!st.ok()) return st;
  }
  if (pk.parts.size() != pk.meshVertexCount || pk.skin.joints.size() != pk.meshVertexCount)
    return bad("per-vertex sections do not match the mesh");
  *out = std::move(pk);
  return Status::success();
}

}  // namespace chairfit
