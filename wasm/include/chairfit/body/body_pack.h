// The body data pack (public/data/body-pack.bin, written by tools/build_body_pack.py from the CC0
// MakeHuman / MPFB2 data in the anny 0.6.2 wheel; see NOTICE): the base mesh, its morph targets, the
// rig's joint vertex groups, skin weights over the 18 joints and body-part labels. The byte layout is
// documented at the top of tools/build_body_pack.py; body_model.h turns a pack into bodies.
//
// Storage is a symmetric half mesh: the base mesh and every target are left/right symmetric, so they
// are stored for the right-side and midline vertices only ("half vertices"), and each pack vertex
// refers to a half vertex, mirrored (x negated) for the left side.
#pragma once
#include <array>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include <glm/glm.hpp>

#include "chairfit/body/avatar.h"
#include "chairfit/body/skeleton.h"
#include "chairfit/core/status.h"

namespace chairfit {

constexpr uint32_t kBodyPackFormatVersion = 1;

// One morph target over the half vertices: sparse int16 deltas in BodyPack::quantStep_m steps.
struct BodyPackTarget {
  std::string name;               // e.g. "macrodetails/universal-female-young-minmuscle-maxweight"
  std::vector<uint16_t> vertex;   // half-vertex indices, increasing
  std::vector<int16_t> delta;     // 3 per entry (x, y, z)
};

// Which macro target family a combination belongs to; its weight is the product of the coefficients
// of the sliders it depends on (BODY-MODEL.md).
enum class BodyMacroKind : uint8_t {
  RaceMix = 0,      // gender x age: the three race targets at 1/3 each
  Universal = 1,    // gender x age x muscle x weight
  Height = 2,       // gender x age x muscle x weight x height (variant 0: minheight, 1: maxheight)
  Proportions = 3,  // gender x age x muscle x weight: 0.5 ideal + 0.5 uncommon proportions
};

struct BodyMacroEntry {
  BodyMacroKind kind = BodyMacroKind::Universal;
  uint8_t gender = 0, age = 0, muscle = 0, weight = 0;  // anchor indices (BodyPack::*Anchors)
  uint8_t variant = 0;
  uint16_t target = 0;                                  // index into BodyPack::targets
};

// A bidirectional local modifier (MakeHuman style): value -1 applies the decr target fully, +1 the incr one.
struct BodyPackModifier {
  std::string name;   // e.g. "legs/lowerlegs-height"
  int decr = -1;      // target index or -1
  int incr = -1;
};

// A rig bone's ends: each end's position is the mean of the listed pack vertices (MakeHuman's CUBE
// strategy lists the 8 corners of a joint cube).
struct BodyPackBone {
  std::string name;   // game_engine bone name, e.g. "calf_l"
  std::vector<uint32_t> head, tail;
};

struct BodyPack {
  uint32_t formatVersion = 0;
  std::array<uint8_t, 32> wheelSha256{};  // the wheel the data came from
  std::string info;                       // provenance JSON (informative)

  uint32_t meshVertexCount = 0;  // vertices of the body mesh (pack vertices 0 .. meshVertexCount-1)
  uint32_t rigVertexCount = 0;   // joint-cube vertices after them, used only for the joints
  float quantStep_m = 0;         // metres per target delta step
  std::vector<uint32_t> halfRef;     // per pack vertex: its half vertex
  std::vector<uint8_t> mirrored;     // per pack vertex: 1 when x is negated (left side)
  std::vector<glm::vec3> halfBase;   // base mesh at the half vertices, metres
  std::vector<uint32_t> indices;     // body triangles, 3 per triangle, counter-clockwise from outside

  std::vector<BodyPackTarget> targets;
  std::vector<float> genderAnchors, ageAnchors, muscleAnchors, weightAnchors;  // slider value per anchor
  std::vector<BodyMacroEntry> macro;
  std::vector<BodyPackModifier> modifiers;

  std::vector<BodyPackBone> bones;
  struct JointSource { uint8_t bone = 0; uint8_t end = 0; };  // end: 0 head, 1 tail
  std::array<JointSource, kJointCount> jointSources{};

  SkinWeights skin;                  // per mesh vertex, over the 18 joints
  std::vector<BodyPart> parts;       // per mesh vertex

  size_t halfCount() const { return halfBase.size(); }
  size_t packVertexCount() const { return halfRef.size(); }
  // Index of the modifier with that name, or -1.
  int findModifier(const std::string& name) const;
};

// Parses and fully validates a pack: magic, format version, checksum, section bounds, every count and
// index. Anything wrong gives InvalidInput naming the problem ("body pack: ..."); *out is then unchanged.
Status parseBodyPack(const uint8_t* data, size_t size, BodyPack* out);

}  // namespace chairfit
