// Parametric chair generator: realistic, labelled chair meshes built from the seven chair design
// parameters of the paper (Sec 5.1, Fig 5: seat height, width, depth and angle, seat-to-back angle,
// backrest and lumbar heights, armrest height). The furniture geometry (rounded slabs, swept back
// profiles with a lumbar bulge, tubes) is our own. Used to make test chairs with known parameters.
//
// CONVENTIONS (the measurement code relies on these exact definitions):
//  - Metres, Y up, floor at y = 0, the chair centred at x = 0, the sitter faces +Z: the seat front edge
//    is at larger z, the back at negative z. The seat's depth is centred on z = 0. "Left" in component
//    names is +X (the sitter's left), "right" is -X.
//  - seatHeight_m: height of the seat's top plane at its front edge (the foremost top point), ignoring
//    the rounding of the edge (edge radius <= 2 cm). Seat pans have vertical front and rear faces and a
//    planar top, so the front edge is also the seat's foremost point.
//  - seatAngle_deg: tilt of the seat top plane, positive when the front is higher than the rear.
//  - seatDepth_m: horizontal distance from the seat front edge to the backrest's front face where it
//    meets the seat surface (the rear edge of the seat top when there is no back). The seat top ends
//    exactly there.
//  - seatWidth_m: lateral extent of the seat top (per seat on multi-seat furniture: each sofa cushion's
//    full width). With armrests the clear distance between the armrests' inner faces is
//    seatCount * seatWidth_m + (seatCount - 1) * cushionGap_m, which the seat fills.
//  - SRP (seat reference point): the seat top plane at its rear edge, laterally centred on each seat.
//    backrestTop_m, lumbarHeight_m and armrestHeight_m are vertical distances above the SRP.
//  - Backrest: profile quantities are taken in each seat's mid-sagittal plane. The "back line" passes
//    through the SRP, tilted backRecline = seatToBackAngle_deg - 90 + seatAngle_deg from vertical, and
//    the front face lies on it except for the lumbar bulge. The bulge is a raised-cosine bump normal
//    to the line, lumbarDepth_m high, zero outside lumbarHeight_m +- min(7 cm, lumbarHeight_m - 2 cm,
//    backrestTop_m - 4 cm - lumbarHeight_m). The lumbar point is the point of the front-face profile
//    farthest in front of the back line (the bump's peak); its height is lumbarHeight_m.
//    backrestTop_m is the highest point of the backrest (its rounded front-top edge; the front face
//    leaves the line only in the top 2 cm). Backs may start a few cm above the seat (office chairs,
//    slatted backs); the back line extended down still passes through the SRP. Upholstered backs
//    (armchair, sofa, chaise) stand on the plinth: below the SRP they go straight down behind the
//    seat cushion (front face at the SRP's z), so Back triangles reach below the SRP there.
//    Plan curvature (backWrap_m) moves the outer 40% of the back's width forward horizontally (up to
//    backWrap_m at the sides); the middle 60% is flat, so the profile is the same anywhere in that band.
//  - Armrests: horizontal tops armrestHeight_m above the SRP beside the seat, their inner faces at the
//    clear width above, flat over 5-10 cm of width (upholstered arm blocks are wider overall, with
//    rounded edges), spanning at least 60% of the seat depth. One arm (armSides = 1) is on +X.
//  - Multi-seat furniture: seatCount seats side by side along X. Sofa seat cushions are separate rounded
//    slabs with a cushionGap_m crease between them; a plain bench is one board seatCount * seatWidth_m
//    wide (seatWidth_m = 0.6 m per person by default), a slatted bench has full-width slats.
//  - Part labels: Part::Seat for seat pans, cushions, boards and slats (all their faces); Part::Back for
//    back panels, blocks, cushions, slats, rails, a sofa's back frame and the posts above the seat;
//    Part::Arm for armrest pads and rails, their posts above the seat, and upholstered arm blocks (from
//    the plinth up); Part::Other for legs, bases, casters, columns, the office back spine and
//    mechanism, aprons, stretchers, plinths and feet. No Headrest or Footrest labels are produced.
//  - Every component is a closed surface wound counter-clockwise seen from outside (glTF), with no
//    degenerate or non-finite triangles. Components may interpenetrate where they join.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include <glm/glm.hpp>
#include <nlohmann/json.hpp>

#include "chairfit/core/mesh.h"
#include "chairfit/core/status.h"

namespace chairfit {

enum class ChairKind : uint8_t {
  Office,        // five-star base with casters, gas column, cushion seat, curved back with lumbar, T-arms
  Dining,        // four legs, wooden seat, slatted or solid back on two posts
  Armchair,      // upholstered: plinth, cushion seat, thick arms, upholstered back
  Lounge,        // splayed wooden legs, deep low cushion seat, reclined upholstered back, wooden arms
  Stool,         // round or square seat, four splayed legs with a foot ring, no back by default
  Bench,         // board or slatted seat for several people, optional back and arms
  Sofa2,         // two seat cushions with a crease, thick arms, back cushions
  Sofa3,         // three seat cushions
  ChaiseLongue,  // long upholstered seat, strongly reclined back, one arm or none
  Child,         // small dining chair
};

// Every kind, in declaration order.
const std::vector<ChairKind>& allChairKinds();
// "office", "dining", "armchair", "lounge", "stool", "bench", "sofa2", "sofa3", "chaise", "child".
const char* chairKindName(ChairKind kind);
// Parses the names above (case-insensitive); false for anything else.
bool parseChairKind(const std::string& name, ChairKind* out);

// How a framed back (dining, child, stool, bench, lounge) is filled between its two posts.
enum class BackStyle : uint8_t {
  Solid,            // one panel (upholstered when backMaterial is not "wood", "plastic" or "metal")
  HorizontalSlats,  // a top rail and backSlats horizontal slats
  VerticalSlats,    // a bottom and a top rail with backSlats vertical slats (odd counts put one on x = 0)
};
// "solid", "horizontal-slats", "vertical-slats".
const char* backStyleName(BackStyle style);
bool parseBackStyle(const std::string& name, BackStyle* out);

// The design of one chair. Member defaults describe a dining chair; use defaultDesign(kind) for others.
struct ChairDesign {
  ChairKind kind = ChairKind::Dining;
  float seatHeight_m = 0.46f;          // seat top plane at the front edge, above the floor
  float seatWidth_m = 0.44f;           // lateral extent of the seat top (per seat)
  float seatDepth_m = 0.42f;           // front edge to the back's front face, horizontally
  float seatAngle_deg = 2.0f;          // seat top tilt, + when the front is higher
  float seatToBackAngle_deg = 97.0f;   // seat surface to back line, opening forward
  float backrestTop_m = 0.45f;         // top of the backrest above the SRP; <= 0: no back
  float lumbarHeight_m = 0.0f;         // lumbar point above the SRP; <= 0: flat back without a bulge
  float lumbarDepth_m = 0.025f;        // how far the lumbar bulge stands in front of the back line
  float armrestHeight_m = 0.0f;        // armrest top above the SRP; <= 0: no arms
  int armSides = 2;                    // with arms: 2 = both sides, 1 = only the +X side (the sitter's left)
  int seatCount = 1;                   // people side by side (bench 1-8, sofa2 2, sofa3 3, others 1)
  float cushionThickness_m = 0.03f;    // seat cushion thickness, or the board thickness of a hard seat
  float cushionGap_m = 0.015f;         // crease between sofa seat cushions (and back cushions); 0: they touch
  float backWrap_m = 0.015f;           // plan curvature: how far the back's sides are ahead of its middle
  BackStyle backStyle = BackStyle::VerticalSlats;  // framed backs only (see BackStyle)
  int backSlats = 3;                   // slat count for slatted backs
  int seatSlats = 0;                   // 0: one board or cushion; >= 2: a slatted seat (bench, dining, stool)
  bool roundSeat = false;              // stool only: round seat (a stadium when width != depth)
  std::string material = "wood";       // seat material: "medium-foam", "fabric", ... or hard "wood", "plastic", "metal"
  std::string backMaterial = "wood";   // material of the backrest's front face
  std::string frameMaterial = "wood";  // legs, base, frame
  float detail = 1.0f;                 // tessellation multiplier (0.25-8); about 2.5x gives 40k+ triangles
};

// A realistic default design for a kind (typical real-world sizes).
ChairDesign defaultDesign(ChairKind kind);

// Checks ranges and kind-specific feasibility; InvalidInput with a message naming the field otherwise.
Status validateChairDesign(const ChairDesign& design);

// JSON with one key per ChairDesign member, named as the member ("seatHeight_m", ...), kind and
// backStyle as names.
nlohmann::json chairDesignToJson(const ChairDesign& design);
// Reads JSON written by chairDesignToJson. "kind" is required; missing keys take defaultDesign(kind).
// Unknown keys, wrong types, NaN and out-of-range values give InvalidInput with a clear message.
Status chairDesignFromJson(const nlohmann::json& json, ChairDesign* out);

// One named piece of the generated chair: triangles [firstTriangle, firstTriangle + triangleCount).
struct GeneratedComponent {
  std::string name;       // e.g. "seat_cushion_1", "back_panel", "armrest_left", "leg_front_right"
  Part part = Part::Other;
  uint32_t firstTriangle = 0;
  uint32_t triangleCount = 0;
  std::string material;   // material name (design.material, backMaterial or frameMaterial)
};

struct GeneratedChair {
  LabelledMesh mesh;                           // every triangle labelled
  std::vector<GeneratedComponent> components;  // in triangle order, covering the whole mesh
  std::vector<glm::vec3> seatCentres;          // one per seat: centre of its top surface (on the top plane)
};

// Builds the chair. Validates the design first (validateChairDesign).
Status generateChair(const ChairDesign& design, GeneratedChair* out);

// What a perfect measurement of a generated chair returns (the design values, per the conventions above).
struct ExpectedParameters {
  float seatHeight_m = 0;          // the design's values, defined as in the conventions above
  float seatWidth_m = 0;
  float seatDepth_m = 0;
  float seatAngle_deg = 0;
  bool hasBack = false;
  float seatToBackAngle_deg = 90;  // meaningful only with a back
  float backRecline_deg = 0;       // back line tilt from vertical
  float backrestTop_m = 0;         // 0 without a back
  bool hasLumbar = false;
  float lumbarHeight_m = 0;        // 0 without a lumbar bulge
  bool hasArms = false;
  float armrestHeight_m = 0;       // 0 without arms
  float armClearWidth_m = 0;       // distance between the armrests' inner faces (0 without two arms)
  int seatCount = 1;
  std::vector<glm::vec3> seatCentres;          // centre of each seat's top surface
  std::vector<glm::vec3> seatFrontPoints;      // foremost top point of each seat (front edge, top plane)
  std::vector<glm::vec3> seatReferencePoints;  // SRP of each seat
};

// Expected measurement of a design (does not validate; call validateChairDesign first).
ExpectedParameters expectedParameters(const ChairDesign& design);

}  // namespace chairfit
