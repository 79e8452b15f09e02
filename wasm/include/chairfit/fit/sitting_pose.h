// Constraint-based sitting pose generation: Mao et al. 2021, Sec 5.2. Any avatar (avatar.h) is sat on
// one seat of any analysed chair (chair_analysis.h) by a coarse-to-fine fit in four steps:
//   1 pose initialisation from the design parameters (coarse level): arms hanging with the elbows at
//     90 degrees, the thighs lifted about the hip joint (the paper's quaternion from p_knee - J_hip with
//     y raised by |h_knee - h_s|): parallel to the seat pan when the knees are not above the seat
//     (popliteal height <= seat height), otherwise raised so the feet stand on the floor; the shanks
//     hanging vertically, the feet flat; thigh spread 30 degrees, reduced until the knees fit between
//     the armrests or on the seat pan. The rules of the paper's Fig 13 (Sec 6.3) are decided on this pose:
//     the feet reach the floor or hang (avatar C), the trunk may incline to the backrest of a deep seat
//     only with a buttock-popliteal length of 0.75 x the seat depth or more (chair III), and the legs lie
//     along a seat only when it is long at real scale (a chaise longue; ours);
//   2 body translation: the buttocks' contact points onto the seat pan and back to the seat's rear, the
//     body moving along, off and across the pan (a body whose calves meet the front edge stops there);
//   3 torso: the trunk as two pieces (pelvis->chest, chest->neck) turned onto the backrest when the back
//     is within reach (curved backrests included: each piece is fitted to its own part of the back),
//     inclined beyond the backrest's own recline no further than the deep-seat rule's boundary asks;
//   4 limbs: feet onto the floor with the ankles, knees, thighs and spread free (or onto a footrest or a
//     rung when the floor is out of reach), forearms onto the armrests, hands onto the armrests or the
//     thighs;
// each step minimising eq. (2) E = E_contact (eq. 3) + E_collision (eq. 4) + E_joint (eq. 5) over its
// own degrees of freedom by hill climbing (the paper's solver [49]).
//
// Reading of the paper's terms (where it is vague, the choices below are ours):
// - Contact candidates (footnote 1) are the body points of a part within `contactThreshold` of the
//   chair part it rests on once the previous step is done (the soles of feet that reach the floor are
//   candidates wherever they are); their distance is read along the part's normal direction from its
//   surface map (surface_map.h), which for a pan, an armrest top and a backrest face is the closest-point
//   distance of eq. (3) away from their edges.
// - Collision (eq. 4, Fig 7): body points inside the chair's solid (the surface maps' slabs, and every
//   other part through the BVH's closest point and its outward normal), the feet below the floor, and
//   self-collision of the hands and forearms with the thighs (bone-segment distances, case (a)). The
//   energy is the squared penetration depth, which equals eq. (4)'s squared change of the
//   point-to-bone distance for a point pushed back to the surface.
// - Joint limits (eq. 5): the squared excess of each joint's anatomical angles over its limits
//   (pose.h jointLimitViolationsDeg), in radians; for small excesses it equals eq. (5)'s squared
//   difference of unit bone vectors.
// - The solver: coordinate hill climbing with a step that halves when no move lowers the energy (and
//   doubles again, up to its first, after three moves the same way), converged when every step is below
//   its resolution (0.05 degrees, 0.25 mm); beside the coordinates it tries two paired moves that follow
//   the fit's own valleys (shoulder flexion with the elbow opening: the forearm held on its armrest;
//   thigh elevation with the knee: the shank held, the foot on the floor). Every move is judged on
//   the whole energy E, its collision and joint terms weighted so that the climber gives up contact
//   before it accepts penetration; a move that would lower E_contact but raises the collision or joint
//   term is one of the paper's re-solved iterations (counted in `resolvedIterations`) and is kept only
//   when E as a whole falls.
//   FitOptimizer::PatternSearch (Hooke-Jeeves) adds, after each sweep that moved, a move along the
//   sweep's whole displacement: a valley that runs across the degrees of freedom (translation and knee
//   together) is followed in one move instead of a zig-zag of coordinate steps.
#pragma once
#include <array>
#include <optional>
#include <string>
#include <vector>

#include <glm/glm.hpp>

#include "chairfit/body/avatar.h"
#include "chairfit/chair/chair_analysis.h"
#include "chairfit/fit/fit_scene.h"
#include "chairfit/core/mesh.h"
#include "chairfit/body/pose.h"
#include "chairfit/body/skinning.h"
#include "chairfit/core/status.h"

namespace chairfit {

enum class FitOptimizer {
  HillClimbing,   // the paper's solver (Sec 5.2, [49]): coordinate moves only
  PatternSearch,  // Hooke & Jeeves (J ACM 8 (1961) 212-229): the same coordinate sweeps, each successful
                  // sweep followed by a move along the sweep's whole displacement, repeated while it pays
};
const char* fitOptimizerName(FitOptimizer o);  // "hill-climbing", "pattern-search"
bool parseFitOptimizer(const std::string& name, FitOptimizer* out);

struct FitOptions {
  size_t seatIndex = 0;
  FitOptimizer optimizer = FitOptimizer::HillClimbing;
  // Contact candidates (paper footnote 1: "within a small distance threshold"): 2 cm for the seat, the
  // floor and the backrest, which the fit reaches by translation and trunk rotation; arms start 15 cm
  // from an armrest (an armrest 20-25 cm above the seat, ERGONOMICS.md, against an elbow rest height of
  // 18-29 cm, ANSUR II 5th-95th percentile), so their reach is larger.
  float contactThreshold_m = 0.02f;
  // A back within this distance of the backrest after step 2 leans onto it (step 3). 5 cm is a
  // shoulder blade's travel when the pelvis rolls back ~10 degrees.
  float backReach_m = 0.05f;
  float armReach_m = 0.15f;
  // Hill-climbing budget per step (iterations = sweeps over the step's degrees of freedom).
  int maxIterationsPerStep = 300;
  // Steps 2-3 are repeated this many times (the trunk's rotation moves the buttocks).
  int translationTorsoRounds = 2;
  // The fit's degrees of freedom from a previous result (FitResult::dofs) to start the fine level from
  // instead of the coarse initialisation (used when alternating with the seat's deformation); empty: none.
  std::vector<float> warmStart;
  // Skin the output with optimised centres of rotation (the paper's eq. 1 with Le & Hodgins' CoRs).
  SkinningMethod skinning = SkinningMethod::OptimizedCentersOfRotation;
};

struct FitEnergyTerms {
  double contact = 0, collision = 0, joint = 0;
  double total() const { return contact + collision + joint; }
};

// Contact area per body part and chair part (m^2): body triangles whose corners all lie within 10 mm of
// the chair part (the paper's 10 mm pressure receptor distance, Sec 5.3) or inside it.
struct FitContacts {
  float buttocksSeat = 0, thighsSeat = 0, backBackrest = 0, feetFloor = 0, forearmsArmrest = 0;
};

struct FitAngles {
  float lKnee = 0, rKnee = 0, lHipFlexion = 0, rHipFlexion = 0, lElbow = 0, rElbow = 0;
  float trunkRecline = 0, thighSpread = 0;
};

struct FitStepReport {
  std::string name;     // "initialisation", "translation", "torso", "limbs"
  int iterations = 0;
  int resolvedIterations = 0;
  bool converged = true;
  double ms = 0;
};

struct FitResult {
  Pose pose;                 // in chair world coordinates (the root rotation holds the chair's facing)
  Pose seatFramePose;        // the same pose in the seat frame (fit_scene.h)
  JointPositions joints{};   // posed joints, chair world
  TriangleMesh posedMesh;    // skinned body, chair world
  FitAngles angles;
  FitContacts contacts;
  float maxPenetration_m = 0;        // deepest body point inside the chair beyond the sitter's tissue compression
  float maxTissueCompression_m = 0;  // deepest compression of the sitter's soft tissue (buttocks up to 2.5 cm)
  FitEnergyTerms energy;
  int iterations = 0, resolvedIterations = 0;
  int evaluations = 0;       // energy evaluations over all steps (the optimisers' cost)
  bool converged = false;
  bool feetOnFloor = false, feetOnFootrest = false, backOnBackrest = false, forearmsOnArmrests = false,
       handsOnThighs = false;
  // The rules the fit decided (sitting_pose.cpp names their sources): the feet reach the floor with the
  // thighs along the pan (else they hang, or rest on a rung or footrest: feetOnRung); the deep-seat rule
  // lets the trunk incline to the backrest; the legs lie along a seat that is long at real scale.
  bool feetReachFloor = false, feetOnRung = false, trunkLeansToBackrest = false, legsOnSeat = false;
  // The chair carries a suspectScale warning (chair_analysis.h): it was fitted as it is, at a size no
  // real chair has; suggestedScale is the analysis' factor to real scale, when it has one.
  bool suspectScale = false;
  std::optional<float> suggestedScale;
  std::vector<FitStepReport> steps;
  std::vector<float> dofs;   // the fit's internal degrees of freedom (translation, trunk, limb angles), for warmStart
  double skinningMs = 0, sceneMs = 0, totalMs = 0;
};

// Fits `avatar` onto seat options.seatIndex of `chair`. `skinner` may be a prebuilt Skinner of the avatar
// (null: built here). Fails with NoSeat / InvalidInput naming the problem (seat index out of range, an
// avatar without skin weights or joints, a non-finite pose).
Status fitSittingPose(const ChairAnalysis& chair, const Avatar& avatar, const Skinner* skinner,
                      const FitOptions& options, FitResult* out);

// Mean per-joint position error between two poses of the same skeleton (the paper's eq. 8), metres:
// the mean over the 18 joints of |a_j - b_j|.
float meanPerJointPositionError(const JointPositions& a, const JointPositions& b);

}  // namespace chairfit
