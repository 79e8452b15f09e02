// Seat materials (Mao et al. 2021, Sec 5.3 gives the chair one Young's modulus; real seats are foam,
// upholstery, mesh or rigid): presets with their stress-strain curves and sources, the preset a glTF
// material or node name suggests, and the per-triangle material of an analysed chair.
#pragma once
#include <string>
#include <vector>

#include <glm/glm.hpp>
#include <nlohmann/json.hpp>

#include "chairfit/chair/chair_analysis.h"

namespace chairfit {

// A seat material: compressive stress (kPa) as a piecewise-linear function of engineering strain
// (foam: linear, plateau, densification), or rigid. Values and sources in seat_materials.cpp
// (seat foam ILD 30-40 lbf by ASTM D3574 = 4.1-5.5 kPa at 25% strain, secant ~16-22 kPa).
struct SeatMaterial {
  std::string name;                       // "soft-foam", "medium-foam", "firm-foam", "upholstery", "wood", "plastic", "mesh", "metal"
  std::vector<glm::vec2> stressStrain;    // (strain, stress_kPa), strain increasing from (0, 0); empty when rigid
  float youngsModulus_kPa = 0;            // small-strain modulus (the first segment's slope)
  bool rigid = false;                     // wood, plastic, metal: GPa-stiff, treated as not deforming
  float density_kg_m3 = 0;                // for the masses of the dynamic solver
  std::string source;                     // where the numbers come from (one line)
};

const std::vector<SeatMaterial>& seatMaterials();           // all presets
const SeatMaterial* findSeatMaterial(const std::string& name);  // exact preset name; null if unknown
// The preset a glTF material or node name suggests ("Fabric", "cushion_foam", "Oak", "leather", ...), or
// null when the name says nothing.
const SeatMaterial* seatMaterialFromName(const std::string& name);
// The preset's compressive stress (kPa, positive in compression) at an engineering strain (positive in
// compression): the piecewise-linear curve, its last slope beyond the last point, linear with the
// small-strain modulus in tension. Rigid materials: the Young's modulus times the strain.
float seatMaterialStress_kPa(const SeatMaterial& material, float strain);

// Per-triangle material of a chair (scene triangles, i.e. FitScene::mesh triangles), as indices into
// seatMaterials(): materialOverride (a preset or a name seatMaterialFromName knows; ignored when unknown)
// on seat and back triangles; else the first of the triangle's material name, node name, mesh name and
// the node's ancestors' names that names a material; else medium foam on seat and back triangles of an
// upholstered chair (ChairAnalysis::upholstered), wood for everything else.
std::vector<int> chairTriangleMaterials(const ChairAnalysis& chair, const std::string& materialOverride);

// The preset chairTriangleMaterials gives the chair's seat (the material and node of most seat
// triangles), and why. With KHR_materials_variants the material names are those of the chosen variant
// (selectMaterialVariant), so a variant whose seat material says "leather", "fabric", "foam", "mesh",
// "wood", "plastic" or "metal" (the words seatMaterialFromName knows) chooses that preset.
struct SeatMaterialChoice {
  std::string preset;  // a seatMaterials() name; "" when the chair has no seat triangles
  std::string from;    // "override" (the caller named it), "material" (a glTF material name), "node" (a node or
                       // mesh name), "upholstered" (no name says; an upholstered chair: medium foam), "default" (wood)
  std::string name;    // the override, or the glTF name the preset was read from; "" otherwise
};
SeatMaterialChoice seatMaterialChoice(const ChairAnalysis& chair, const std::string& materialOverride);
// {"preset", "from", "name", "variant" (the chosen KHR_materials_variants variant or null), "why"}; null
// when there is no seat.
nlohmann::json seatMaterialJson(const SeatMaterialChoice& choice, const LoadedScene& scene);

}  // namespace chairfit
