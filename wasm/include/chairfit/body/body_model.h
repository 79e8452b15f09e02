// A parametric body from four numbers: sex, stature, mass and age give a MakeHuman body
// (CC0 data, body_pack.h) whose stature and mass match the request. The blend follows MakeHuman's macro
// sliders as BODY-MODEL.md describes them (the anny convention): each macro slider is linearly
// interpolated between fixed anchors, and a combined target's weight is the product of its components'
// coefficients; race is fixed at 1/3 each and proportions at 0.5 (both baked into the pack).
//
// Pipeline: buildParametricBody = validate -> initialBodySliders (gender, age, muscle) -> modifiers from
// BodyBuildOptions (the calibration hook: another module chooses them from stature, mass and the
// optional overrides) -> solveBodySliders (height and weight sliders for the stature and mass) ->
// blendBody -> Avatar.
#pragma once
#include <optional>
#include <string>
#include <vector>

#include "chairfit/body/avatar.h"
#include "chairfit/body/body_pack.h"
#include "chairfit/core/mesh.h"
#include "chairfit/body/skeleton.h"
#include "chairfit/core/status.h"

namespace chairfit {

enum class Sex : uint8_t { Female, Male };
const char* sexName(Sex sex);  // "female", "male"

// What a shopper tells us. Validated by validateBodyParams.
struct BodyParams {
  Sex sex = Sex::Female;
  float stature_m = 0;     // standing height, floor to the top of the head: 1.0 - 2.3 m
  float mass_kg = 0;       // 25 - 250 kg, and a BMI (mass / stature^2) of 12 - 70
  float age_years = 30;    // 16 - 110: the pack holds the adult anchors only
  // Optional measurements the calibration honours (ANSUR II definitions, ERGONOMICS.md); all must be
  // finite, positive and below the stature. buildParametricBody itself does not use them.
  std::optional<float> poplitealHeight_m, buttockPoplitealLength_m, hipBreadthSitting_m, elbowRestHeight_m;
};

// A local modifier (MakeHuman style) and its value: -1 applies the pack's "decr" target fully, +1 the
// "incr" one, 0 nothing; |value| up to 2 extrapolates. The pack's modifiers and their effects per unit
// value (decr / incr side), measured seated (anthropometry.h measureAvatar) on the ANSUR mean man
// (1.756 m, 85.5 kg; macro sliders held, so stature and mass move too), mm: PH popliteal height, KH knee
// height, BPL buttock-popliteal length, HB hip breadth, SH sitting height, ERH elbow rest height, TT thigh
// thickness, SB shoulder breadth, ST stature; mass in kg. The mean woman gives the same within ~10 mm.
//   legs/lowerlegs-height         PH, KH -64 / +81; ST -59 / +81                        mass -1.1 / +1.5
//   legs/upperlegs-height         BPL -76 / +101; ST -75 / +104; TT -5 / +10             mass -3.8 / +5.2
//   hip/hip-scale-horiz           HB -77 / +86; PH, KH -3 / -43; BPL 0 / -17             mass -5.0 / +5.0
//   hip/hip-scale-depth           BPL -28 / +32; TT -30 / +51; SH, ERH -22 / +27         mass -6.9 / +7.6
//   hip/hip-trans-vert            (decr: hips down) SH, ERH +40 / -39; BPL -41 / +36; ST 0
//   buttocks/buttocks-volume      BPL -7 / +14; SH, ERH, TT -8 / +15; HB 0 / +15         mass -0.6 / +2.0
//   legs/measure-thigh-circ       TT -11 / +21; HB -3 / +23                              mass -2.1 / +3.6
//   torso/torso-scale-vert        SH, ERH, ST -42 / +103                                 mass -3.2 / +8.0
//   torso/torso-scale-depth       TT -3 / +9 (chest and back depth)                      mass -3.6 / +5.9
//   torso/measure-shoulder-dist   SB -26 / +51                                           mass -1.0 / +1.6
//   neck/measure-neck-height      SH, ST -30 / +30
//   arms/measure-upperarm-length  ERH +48 / -69 (a longer upper arm lowers the elbow)    mass -0.8 / +1.1
//   arms/measure-lowerarm-length  forearm length only (ERH +-1)                          mass -0.3 / +0.5
struct BodyModifier {
  std::string name;   // a BodyPackModifier name, e.g. "legs/lowerlegs-height"
  float value = 0;
};

// The sliders of one body. Macro sliders use BODY-MODEL.md's convention.
struct BodySliders {
  float gender = 0;      // 0 male, 1 female (MPFB's own macro.json runs the other way); clamped to [0, 1]
  float age = 0.7857f;   // age slider (ageSliderFromYears; 0.7857 = 30 years); the pack's anchors are
                         // young 2/3 (16 years) and old 1 (110 years); clamped to them
  float muscle = 0.5f;   // 0 min, 0.5 average, 1 max muscle; clamped to [0, 1]
  float weight = 0.5f;   // 0 min, 0.5 average, 1 max weight; outside [0, 1] the end segment is
                         // extrapolated linearly (the solver does so for BMIs beyond the stock range)
  float height = 0.5f;   // minheight at 0, maxheight at 1, linear in between and beyond
  std::vector<BodyModifier> modifiers;  // local targets (the calibration's inputs), applied additively
  // Extra soft tissue, metres along the vertex normals after the blend, scaled per vertex by
  // inflationFactor (trunk 1, upper limbs and thighs 0.6-0.9, the distal limbs less, head, hands and feet
  // 0, so stature and soles stay put). 0 for MakeHuman's own shapes; the solver uses it only for masses
  // beyond the weight slider's usable range (extrapolating that slider past ~1.5 folds the mesh).
  float inflate_m = 0;
};

// Per-joint scale of BodySliders::inflate_m; a vertex uses the skin-weighted mean over its joints.
float inflationFactor(Joint joint);

// Average density of the living human body with normal lung air, 985 kg/m^3 (~0.985 kg/L), as commonly
// tabulated (G. Elert, The Physics Factbook, "Density of the Human Body", after Cutnell & Johnson,
// "Physics"; 945 kg/m^3 after a full inhalation). Hydrostatic weighing at residual lung volume gives
// 1.02-1.07 kg/L (Siri 1961) without the lung air; BODY-MODEL.md uses the same 985.
constexpr float kBodyDensity_kg_m3 = 985.0f;

// Years -> age slider, piecewise linear through (0,0) (1,.05) (4,.215) (11,.415) (16,.67) (18,.77)
// (64,.83) (110,1) (BODY-MODEL.md); clamped outside 0-110.
float ageSliderFromYears(float years);

// The muscle slider buildParametricBody uses by default: 0.5 (average) at BMI 21, falling linearly to 0
// at BMI 13 and 29 and beyond. Muscle 0.5 leaves the weight slider only BMI ~20-24 (men) or ~17-22
// (women) to work with, muscle 0 spans ~15-41 (men) and ~13-34 (women) (BODY-MODEL.md), so bodies far
// from a normal BMI need a low muscle slider to reach their mass without extrapolating far.
float defaultMuscleForBmi(float bmi);

// Checks a request: finite numbers, stature 1.0-2.3 m, mass 25-250 kg, BMI 12-70, age 16-110 years,
// optional measurements finite, positive and below the stature. InvalidInput with a plain message.
Status validateBodyParams(const BodyParams& params);

// Gender and age from the params, muscle from defaultMuscleForBmi; height and weight at 0.5, no modifiers.
BodySliders initialBodySliders(const BodyParams& params);

// Blends a body: *out gets the body mesh (pack mesh vertices and triangles, metres, Y up, facing +Z,
// soles on y = 0, the person's left at +X), *joints (optional, may be null) the 18 rest joints in the
// same frame, from the rig's vertex groups (positions documented in tools/build_body_pack.py:
// chest at spine_03's head ~T12, head at the skull base, toe at the ball of the foot).
// InvalidInput for non-finite sliders, unknown modifiers, |modifier value| > 2 or inflate_m outside 0-0.3 m.
Status blendBody(const BodyPack& pack, const BodySliders& sliders, TriangleMesh* out, JointPositions* joints);

// Volume enclosed by a closed, outward-wound triangle mesh (divergence theorem, summed in double), m^3.
// The pack's body mesh is closed (no boundary edges: the eye sockets and mouth of MakeHuman's body
// group are closed surfaces), so its volume needs no correction.
float meshVolume(const TriangleMesh& mesh);

// Knobs of solveBodySliders / buildParametricBody.
struct BodySolveOptions {
  float statureTolerance_m = 0.0002f;   // |stature - requested| at the solution
  float massTolerance = 0.001f;         // |mass - requested| / requested at the solution
  // Search range of the weight slider (extrapolated beyond 0-1). Beyond weightMax the solver keeps
  // weightMax and adds BodySliders::inflate_m (up to inflateMax_m) for the rest of the mass.
  float weightMin = -1.0f, weightMax = 1.5f;
  float inflateMax_m = 0.25f;
  float heightMin = -1.5f, heightMax = 2.5f;  // search range of the height slider
};

// What the solver found.
struct BodySolveReport {
  float stature_m = 0;    // of the solved body
  float mass_kg = 0;      // volume x kBodyDensity_kg_m3
  int iterations = 0;     // outer (weight) iterations
};

// Solves sliders->height and sliders->weight so that the blended body has params.stature_m and
// params.mass_kg (volume x kBodyDensity_kg_m3), keeping the other sliders and the modifiers as given.
// Vertices are linear in the height slider and piecewise linear in the weight slider, so the solver
// blends the six (weight anchor, height 0 / 1) corner bodies once and interpolates: an outer bracketed
// search on weight for the mass, with an inner one on height for the stature at each weight.
// InvalidInput when the params are invalid or the mass is out of reach in the weight range.
Status solveBodySliders(const BodyPack& pack, const BodyParams& params, BodySliders* sliders,
                        const BodySolveOptions& options = {}, BodySolveReport* report = nullptr);

// Options of buildParametricBody. The calibration module fills `modifiers` (and may set `muscle`) from
// the params' stature, mass and optional measurements before the height and weight are solved.
struct BodyBuildOptions {
  std::vector<BodyModifier> modifiers;  // local targets applied before the solve (none by default)
  std::optional<float> muscle;          // muscle slider; default defaultMuscleForBmi(BMI)
  BodySolveOptions solve;
};

// The whole pipeline: a rest-pose Avatar with the requested stature and mass: mesh (soles on y = 0,
// facing +Z), joints, skin weights and per-vertex parts (from the pack), source Parametric,
// anthropometry.stature_m (measured on the mesh) and mass_kg (the request; massGiven = true). The other
// anthropometry fields stay 0 (measured by the anthropometry module). A warning is added when the weight
// slider had to be extrapolated beyond its stock range. *out is unchanged on failure.
Status buildParametricBody(const BodyPack& pack, const BodyParams& params, Avatar* out,
                           const BodyBuildOptions& options = {});

}  // namespace chairfit
