// Avatar: what the fit and the rating need from every body source (parametric, rigged glTF, scan):
// a rest-pose mesh with the 18-joint skeleton (skeleton.h), skin weights over the joints, per-vertex
// body-part labels and anthropometric measurements (paper Sec 4, Fig 8).
#pragma once
#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <glm/glm.hpp>

#include "chairfit/core/mesh.h"
#include "chairfit/body/skeleton.h"

namespace chairfit {

// Body-part labels of skin vertices. Left and right share a label; use the joint
// sides or the vertex x for the side.
enum class BodyPart : uint8_t {
  Head = 0, Neck, Chest, Back, Waist, Buttocks, Thighs, Legs, Feet, UpperArms, Forearms, Hands,
};
constexpr int kBodyPartCount = 12;
// "head", "neck", "chest", "back", "waist", "buttocks", "thighs", "legs", "feet", "upperArms", "forearms", "hands"
const char* bodyPartName(BodyPart part);

// Skin weights: up to four influences per vertex, as joint indices (Joint) with weights summing to 1.
// A joint's influence moves the vertex with the bone that starts at that joint (l_knee: the shank).
struct SkinWeights {
  std::vector<std::array<uint8_t, 4>> joints;
  std::vector<std::array<float, 4>> weights;
};

// Measurements (ANSUR II definitions as in ERGONOMICS.md), metres and kilograms,
// measured on the geometry in the standard seated pose (anthropometry.h).
struct Anthropometry {
  float stature_m = 0;
  float mass_kg = 0;
  float sittingHeight_m = 0;
  float poplitealHeight_m = 0;
  float buttockPoplitealLength_m = 0;
  float hipBreadthSitting_m = 0;
  float sittingElbowHeight_m = 0;   // elbow rest height above the seat
  float shoulderBreadth_m = 0;      // biacromial
  float kneeHeight_m = 0;           // knee height sitting
  float thighThickness_m = 0;       // thigh clearance
  float lumbarHeight_m = 0;         // lumbar lordosis apex above the seat
};

enum class AvatarSource { Parametric, Rigged, Scan };
enum class Sex : uint8_t;  // body_model.h
const char* avatarSourceName(AvatarSource s);  // "parametric", "rigged", "scan"

struct Avatar {
  AvatarSource source = AvatarSource::Parametric;
  TriangleMesh mesh;                 // rest pose: standing, metres, Y up, facing +Z, feet on y = 0
  JointPositions joints{};           // rest-pose joint positions
  SkinWeights skin;                  // one entry per mesh vertex
  std::vector<BodyPart> vertexParts; // one per mesh vertex
  Anthropometry anthropometry;
  bool massGiven = false;            // mass from the user, not from the volume
  std::optional<Sex> sex;            // parametric: from its params; files: unknown
  std::string mappedFrom;            // rigged: the rig convention recognised ("mixamo", "vrm1", ...)
  std::vector<std::string> unmapped; // rigged: source bones folded into a parent joint
  std::vector<std::string> warnings;
};

}  // namespace chairfit
