// Seat materials and the per-triangle material of a chair: see seat_materials.h.
//
// Foam (flexible polyurethane): stress-strain in compression has three regions (Gibson & Ashby,
// Cellular Solids, 2nd ed. 1997, ch. 5): linear elastic to ~5% strain, a long low-slope plateau (cell
// walls buckling) and densification, where the stress rises steeply. The presets are tied to the
// indentation force deflection (IFD / ILD) of ASTM D3574 test B1: the force to indent 25% with a
// 323 cm2 (50 in2) plate. Seat cushions are ILD 30-40 lbf, i.e. 4.1-5.5 kPa at 25%
// strain (secant modulus 16-22 kPa); backs 15-22 lbf. Soft ~ILD 20, medium ILD 35, firm ~ILD 45.
// The curve through those values (our reading, an estimate where noted):
//   ( 0%,  0    )
//   ( 5%,  0.6 s)   end of the linear part: E = 12 s (estimate from the shape of typical flexible PU
//                   foam curves, where the plateau starts at ~half to two thirds of the 25% stress)
//   (25%,  s    )   s = ILD x 4.448 N / 0.0323 m2, the defining point
//   (60%,  1.7 s)   the plateau's slope continued (2 s per unit strain)
//   (65%,  2.0 s)   support factor IFD65 / IFD25 = 2.0 (ASTM D3574 "support factor"; conventional foams
//                   are quoted at ~1.8-2.4, high-resilience foams higher: trade literature, unverified)
//   (80%,  6 s), (90%, 20 s), (95%, 60 s)   densification (estimate: the stress rises by an order of
//                   magnitude between the onset at ~60-65% and 90%, Gibson & Ashby Fig. 5.1 shape, and
//                   keeps rising towards the solid: the cushion bottoms out instead of being crossed)
// beyond 95% the last slope (800 s) continues; in tension the foam is taken as linear with modulus E.
// Rigid materials keep their real small-strain Young's moduli for reference (the paper's K range of
// 0.1-10 GPa belongs to these, not to foam) and are treated as not deforming.
#include <algorithm>
#include <cctype>
#include <map>
#include <set>

#include "chairfit/chair/part_names.h"
#include "chairfit/seat/seat_materials.h"

namespace chairfit {
namespace {

constexpr float kLbfToN = 4.44822f;
constexpr float kIldPlate_m2 = 0.0323f;  // ASTM D3574 B1 indentor foot, 323 cm2

SeatMaterial foam(const char* name, float ild_lbf, float density, const char* source) {
  const float s = ild_lbf * kLbfToN / kIldPlate_m2 / 1000.0f;  // kPa at 25% strain
  SeatMaterial m;
  m.name = name;
  m.stressStrain = {{0.0f, 0.0f}, {0.05f, 0.6f * s}, {0.25f, s}, {0.60f, 1.7f * s},
                    {0.65f, 2.0f * s}, {0.80f, 6.0f * s}, {0.90f, 20.0f * s}, {0.95f, 60.0f * s}};
  m.youngsModulus_kPa = 0.6f * s / 0.05f;
  m.density_kg_m3 = density;
  m.source = source;
  return m;
}

SeatMaterial rigid(const char* name, float gpa, float density, const char* source) {
  SeatMaterial m;
  m.name = name;
  m.rigid = true;
  m.youngsModulus_kPa = gpa * 1e6f;
  m.density_kg_m3 = density;
  m.source = source;
  return m;
}

std::vector<SeatMaterial> makePresets() {
  std::vector<SeatMaterial> v;
  v.push_back(foam("soft-foam", 20, 30,
                   "PU foam ILD 20 lbf (soft; ERGONOMICS.md: backs 15-22 lbf), 2.75 kPa at 25% (ASTM D3574 B1), 30 kg/m3"));
  v.push_back(foam("medium-foam", 35, 40,
                   "PU foam ILD 35 lbf (ERGONOMICS.md: seat cushions 30-40 lbf = 4.1-5.5 kPa at 25%), 4.82 kPa, 40 kg/m3"));
  v.push_back(foam("firm-foam", 45, 50, "PU foam ILD 45 lbf (firm), 6.20 kPa at 25% strain, 50 kg/m3"));
  // Upholstery: a cover fabric or leather over medium foam. The cover adds next to nothing in
  // compression; its in-plane tension (which spreads load) is not modelled: the medium-foam curve.
  SeatMaterial uph = foam("upholstery", 35, 45,
                          "fabric/leather cover over medium foam (ILD 35 lbf); the cover's tension is not modelled");
  v.push_back(uph);
  // Mesh (suspension fabric, tensioned): modelled as a very thin soft layer of the panel's thickness
  // whose compliance matches the sag of a tensioned membrane, w = p L^2 / (8 T): with T ~ 2.5 kN/m over
  // a 0.45 m span a backrest pressure of 1.8 kPa sags ~18 mm, i.e. ~30% of a 55 mm panel. It stiffens
  // as the membrane stretches (tension rising with the sag) and bottoms out on the frame. An estimate:
  // no measured curve is at hand.
  {
    SeatMaterial m;
    m.name = "mesh";
    m.stressStrain = {{0.0f, 0.0f}, {0.05f, 0.4f}, {0.30f, 1.8f}, {0.50f, 5.0f}, {0.70f, 25.0f}, {0.85f, 100.0f}, {0.95f, 300.0f}};
    m.youngsModulus_kPa = 0.4f / 0.05f;
    m.density_kg_m3 = 60;
    m.source = "tensioned suspension mesh as a thin soft layer: membrane sag w = pL^2/8T, T ~ 2.5 kN/m, L 0.45 m (estimate)";
    v.push_back(m);
  }
  v.push_back(rigid("wood", 11.0f, 700,
                    "wood along the grain ~9-16 GPa (USDA Wood Handbook FPL-GTR-190, ch. 5; beech, oak ~11-14)"));
  v.push_back(rigid("plastic", 2.0f, 1000,
                    "polypropylene ~1.5 GPa, ABS ~2.3, nylon 2-3 (typical datasheet values)"));
  v.push_back(rigid("metal", 200.0f, 7850, "steel ~200 GPa (aluminium ~70 GPa)"));
  return v;
}

bool hasAny(const std::vector<std::string>& tokens, const std::set<std::string>& words) {
  return std::any_of(tokens.begin(), tokens.end(), [&](const std::string& t) { return words.count(t) > 0; });
}

std::string lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

// allowMesh: a material name may say "mesh" (the fabric); node and mesh names often say "Mesh" for the
// glTF object (Mesh_01, Cube.001Mesh), so there the word says nothing.
const SeatMaterial* fromName(const std::string& name, bool allowMesh) {
  if (const SeatMaterial* m = findSeatMaterial(lower(name))) {
    if (m->name != "mesh" || allowMesh) return m;
    return nullptr;
  }
  const auto t = nameTokens(name);
  if (t.empty()) return nullptr;
  if (allowMesh && hasAny(t, {"mesh", "netting", "net", "suspension", "elastomer", "elastomeric", "sling", "webbing"}))
    return findSeatMaterial("mesh");
  const bool foamy = hasAny(t, {"foam", "cushion", "cushions", "padding", "padded", "pad", "sponge", "filling", "memory"});
  if (foamy || hasAny(t, {"upholstery", "upholstered"})) {
    if (hasAny(t, {"soft", "memory", "visco", "viscoelastic", "plush"})) return findSeatMaterial("soft-foam");
    if (hasAny(t, {"firm", "hard", "dense", "hr"})) return findSeatMaterial("firm-foam");
    return findSeatMaterial(foamy ? "medium-foam" : "upholstery");
  }
  if (hasAny(t, {"fabric", "leather", "velvet", "textile", "cloth", "suede", "linen", "wool", "felt", "microfiber", "microfibre",
                 "boucle", "tweed", "chenille", "vinyl", "faux", "leatherette", "cotton", "polyester", "upholstery"}))
    return findSeatMaterial("upholstery");
  if (hasAny(t, {"wood", "wooden", "oak", "walnut", "beech", "birch", "pine", "maple", "ash", "teak", "cherry", "plywood", "ply",
                 "mdf", "bamboo", "timber", "veneer", "mahogany", "elm", "hardwood", "rattan", "wicker", "cane"}))
    return findSeatMaterial("wood");
  if (hasAny(t, {"plastic", "plastics", "polypropylene", "pp", "abs", "nylon", "polymer", "acrylic", "polycarbonate", "resin",
                 "pvc", "polyamide", "polyethylene", "fiberglass", "fibreglass"}))
    return findSeatMaterial("plastic");
  if (hasAny(t, {"metal", "metallic", "steel", "chrome", "chromed", "aluminium", "aluminum", "alu", "iron", "brass", "stainless",
                 "copper", "bronze", "titanium", "zinc"}))
    return findSeatMaterial("metal");
  return nullptr;
}

int indexOf(const SeatMaterial* m) { return m ? int(m - seatMaterials().data()) : -1; }

}  // namespace

const std::vector<SeatMaterial>& seatMaterials() {
  static const std::vector<SeatMaterial> presets = makePresets();
  return presets;
}

const SeatMaterial* findSeatMaterial(const std::string& name) {
  for (const auto& m : seatMaterials())
    if (m.name == name) return &m;
  return nullptr;
}

const SeatMaterial* seatMaterialFromName(const std::string& name) { return fromName(name, true); }

float seatMaterialStress_kPa(const SeatMaterial& m, float strain) {
  if (m.rigid) return m.youngsModulus_kPa * strain;
  const auto& c = m.stressStrain;
  if (c.size() < 2 || strain <= 0) return m.youngsModulus_kPa * strain;
  for (size_t i = 1; i < c.size(); ++i)
    if (strain <= c[i].x || i + 1 == c.size()) {
      const float slope = (c[i].y - c[i - 1].y) / (c[i].x - c[i - 1].x);
      return c[i - 1].y + slope * (strain - c[i - 1].x);
    }
  return c.back().y;
}

namespace {

// Where a triangle's preset comes from: the first name that says something, material before node before
// mesh, then the node's ancestors (cached per (material, node) pair: computed once each, not per triangle).
struct NamedPreset {
  int preset = -1;    // index into seatMaterials(), -1 = no name says
  const char* from = "";  // "material" or "node"
  std::string name;   // the name it was read from
};

class PresetNames {
 public:
  explicit PresetNames(const LoadedScene& scene) : scene_(scene) {}
  const NamedPreset& of(int material, int node) {
    const auto key = std::make_pair(material, node);
    auto it = cache_.find(key);
    if (it != cache_.end()) return it->second;
    NamedPreset r;
    if (material >= 0 && size_t(material) < scene_.materialNames.size()) {
      r.preset = indexOf(fromName(scene_.materialNames[material], true));
      if (r.preset >= 0) r = {r.preset, "material", scene_.materialNames[material]};
    }
    for (int n = node, depth = 0; r.preset < 0 && n >= 0 && size_t(n) < scene_.nodes.size() && depth < 64; n = scene_.nodes[n].parent, ++depth) {
      for (const std::string* name : {&scene_.nodes[n].name, &scene_.nodes[n].meshName}) {
        const int p = indexOf(fromName(*name, false));
        if (p >= 0) { r = {p, "node", *name}; break; }
      }
    }
    return cache_.emplace(key, r).first->second;
  }

 private:
  const LoadedScene& scene_;
  std::map<std::pair<int, int>, NamedPreset> cache_;
};

}  // namespace

std::vector<int> chairTriangleMaterials(const ChairAnalysis& chair, const std::string& materialOverride) {
  const LoadedScene& scene = chair.scene;
  const size_t nt = scene.mesh.triangleCount();
  std::vector<int> out(nt, indexOf(findSeatMaterial("wood")));
  const int overrideIndex = materialOverride.empty() ? -1 : indexOf(seatMaterialFromName(materialOverride));
  const int defaultSoft = indexOf(findSeatMaterial("medium-foam"));
  PresetNames names(scene);
  for (size_t t = 0; t < nt; ++t) {
    const Part p = t < chair.triangleParts.size() ? chair.triangleParts[t] : Part::Unknown;
    const bool seatOrBack = p == Part::Seat || p == Part::Back || p == Part::Headrest;
    if (seatOrBack && overrideIndex >= 0) {
      out[t] = overrideIndex;
      continue;
    }
    const int mat = t < scene.triangleMaterial.size() ? scene.triangleMaterial[t] : -1;
    const int node = t < scene.triangleNode.size() ? int(scene.triangleNode[t]) : -1;
    const int named = names.of(mat, node).preset;
    if (named >= 0) out[t] = named;
    else if (seatOrBack && chair.upholstered) out[t] = defaultSoft;
  }
  return out;
}

SeatMaterialChoice seatMaterialChoice(const ChairAnalysis& chair, const std::string& materialOverride) {
  const LoadedScene& scene = chair.scene;
  SeatMaterialChoice c;
  if (!materialOverride.empty() && seatMaterialFromName(materialOverride)) {
    c.preset = seatMaterialFromName(materialOverride)->name;
    c.from = "override";
    c.name = materialOverride;
    return c;
  }
  // The (material, node) pair with the most seat triangles decides.
  std::map<std::pair<int, int>, size_t> seatTriangles;
  for (size_t t = 0; t < chair.triangleParts.size() && t < scene.triangleMaterial.size(); ++t)
    if (chair.triangleParts[t] == Part::Seat) ++seatTriangles[{scene.triangleMaterial[t], int(scene.triangleNode[t])}];
  if (seatTriangles.empty()) return c;
  const auto most = std::max_element(seatTriangles.begin(), seatTriangles.end(),
                                     [](const auto& a, const auto& b) { return a.second < b.second; });
  PresetNames names(scene);
  const NamedPreset& n = names.of(most->first.first, most->first.second);
  if (n.preset >= 0) {
    c.preset = seatMaterials()[n.preset].name;
    c.from = n.from;
    c.name = n.name;
  } else {
    c.preset = chair.upholstered ? "medium-foam" : "wood";
    c.from = chair.upholstered ? "upholstered" : "default";
  }
  return c;
}

nlohmann::json seatMaterialJson(const SeatMaterialChoice& c, const LoadedScene& scene) {
  using nlohmann::json;
  if (c.preset.empty()) return nullptr;
  const json variant = scene.variant >= 0 && size_t(scene.variant) < scene.variantNames.size() ? json(scene.variantNames[scene.variant]) : json(nullptr);
  std::string why;
  if (c.from == "override") why = "named by the caller";
  else if (c.from == "material") why = "the seat's material '" + c.name + "'" + (variant.is_null() ? "" : " in variant '" + variant.get<std::string>() + "'") + " names it";
  else if (c.from == "node") why = "the seat's node or mesh name '" + c.name + "' names it";
  else if (c.from == "upholstered") why = "the chair looks upholstered and no name says which foam: medium foam";
  else why = "no name says what the seat is made of and it does not look upholstered: a rigid seat";
  return {{"preset", c.preset}, {"from", c.from}, {"name", c.name.empty() ? json(nullptr) : json(c.name)}, {"variant", variant}, {"why", why}};
}

}  // namespace chairfit
