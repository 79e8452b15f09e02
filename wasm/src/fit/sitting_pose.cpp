// Constraint-based sitting pose generation (Mao et al. 2021, Sec 5.2): see sitting_pose.h.
#include "chairfit/fit/sitting_pose.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <tuple>

#include <glm/gtc/quaternion.hpp>

namespace chairfit {
namespace {

constexpr float kPi = 3.14159265358979f;
constexpr float kDeg = kPi / 180.0f;
double nowMs() {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

// ---------------------------------------------------------------------------------------------------
// Degrees of freedom of the fit. The pose is built from them (buildPose) so that each step moves only
// what the paper's step moves: the thighs and upper arms are aimed in the seat frame, so turning the
// trunk (step 3) leaves the legs and arms where step 1 put them.
enum Dof {
  Tx, Ty, Tz,                  // root translation, metres: across, off and along the seat pan (panNormal_, panForward_)
  PelvisPitch, ChestPitch,     // trunk pieces pelvis->chest and chest->neck, degrees, + reclined
  LThighElev, RThighElev,      // thigh above the horizontal, degrees
  LSpread, RSpread,            // thigh away from the sagittal plane, degrees (30 between the thighs = 15 each)
  LKnee, RKnee,                // knee flexion, degrees (0 straight)
  LAnkle, RAnkle,              // foot pitch, degrees, + toes down: sitting, from lying flat as at rest (the foot
                               //   heading where the shank heads); legs along a seat, against the shank; the ankle's
                               //   angles held within its limits (skeleton.h) by E_joint
  LShFlex, RShFlex,            // upper arm forward from hanging, degrees
  LShAbd, RShAbd,              // upper arm out from hanging, degrees
  LElbow, RElbow,              // elbow flexion, degrees
  kDofCount
};
using Params = std::array<float, kDofCount>;

// Joint moves of two degrees of freedom at once, offered to the hill climber beside the coordinates
// (index kDofCount + n): a forearm lying on its armrest stays there while the upper arm swings forward
// only if the elbow opens by as much as the shoulder flexes, and a foot on the floor stays there while
// the thigh turns only if the knee turns with it. Each is a valley across two coordinates that
// coordinate moves would follow in a zig-zag of steps far below the valley's length (the arms' climb
// ran out of its 300 sweeps creeping along it).
struct PairedMove {
  Dof a;
  float ca;
  Dof b;
  float cb;
};
constexpr PairedMove kPairedMoves[] = {
    {LShFlex, 1, LElbow, -1}, {RShFlex, 1, RElbow, -1},     // forearm held, upper arm swinging
    {LThighElev, 1, LKnee, 1}, {RThighElev, 1, RKnee, 1},   // shank held, thigh turning
};
constexpr int kArmPairL = kDofCount, kArmPairR = kDofCount + 1, kLegPairL = kDofCount + 2, kLegPairR = kDofCount + 3;

int sideDof(Dof left, int side) { return int(left) + side; }  // side 0 = left, 1 = right

// Body sample points: the avatar's vertices thinned to one per 1.5 cm cell and body part, with their
// skin weights and optimised centre of rotation, posed exactly as the final mesh is (skinning.h): linear
// blending would collapse the flexed hip's buttock crease by ~2 cm and hide its penetration of the seat.
struct Sample {
  glm::vec3 rest;
  glm::vec3 cor;
  bool hasCor = false;
  std::array<uint8_t, 4> joint;
  std::array<float, 4> weight;
  BodyPart part;
  int side;  // 0 left (+X), 1 right
};

constexpr float kSampleCell_m = 0.015f;

std::vector<Sample> sampleBody(const Avatar& avatar, const Skinner& skinner) {
  std::map<std::tuple<int, int, int, int>, size_t> cells;
  std::vector<Sample> out;
  const auto& P = avatar.mesh.positions;
  for (size_t i = 0; i < P.size(); ++i) {
    if (!std::isfinite(P[i].x) || !std::isfinite(P[i].y) || !std::isfinite(P[i].z)) continue;
    const auto key = std::make_tuple(int(std::floor(P[i].x / kSampleCell_m)), int(std::floor(P[i].y / kSampleCell_m)),
                                     int(std::floor(P[i].z / kSampleCell_m)), int(avatar.vertexParts[i]));
    if (!cells.emplace(key, i).second) continue;
    Sample s;
    s.rest = P[i];
    s.joint = avatar.skin.joints[i];
    s.weight = avatar.skin.weights[i];
    s.part = avatar.vertexParts[i];
    s.side = P[i].x >= 0 ? 0 : 1;
    s.hasCor = skinner.centerOfRotation(i, &s.cor);
    float sum = 0;
    for (float w : s.weight) sum += w;
    if (sum > 0)
      for (float& w : s.weight) w /= sum;
    out.push_back(s);
  }
  return out;
}

bool isOneOf(BodyPart p, std::initializer_list<BodyPart> set) {
  for (BodyPart q : set)
    if (p == q) return true;
  return false;
}

// Depth of a point inside a part known only by its triangles (legs, frames, bases): within 4 cm of the
// surface, behind the nearest face (its normal points away) and inside by ray parity along two
// directions (countCrossings; watertight parts). Both tests must agree: open shells and flipped normals,
// common in real files, fool either one alone.
float insideDepth(const TriangleBvh& bvh, const glm::vec3& p) {
  const ClosestPointHit hit = bvh.closestPoint(p, 0.04f);
  if (!hit.found || glm::dot(p - hit.point, hit.faceNormal) >= 0) return 0;
  if (bvh.countCrossings(p, glm::vec3(0.0137f, 1, 0.0071f)) % 2 == 0) return 0;
  if (bvh.countCrossings(p, glm::vec3(1, 0.0113f, 0.0191f)) % 2 == 0) return 0;
  return hit.distance;
}

float pointSegmentDistance(const glm::vec3& p, const glm::vec3& a, const glm::vec3& b) {
  const glm::vec3 ab = b - a;
  const float l2 = glm::dot(ab, ab);
  const float t = l2 > 0 ? glm::clamp(glm::dot(p - a, ab) / l2, 0.0f, 1.0f) : 0.0f;
  return glm::length(p - (a + t * ab));
}

// ---------------------------------------------------------------------------------------------------
// Energy weights. Contact is metres squared per candidate (eq. 3); a collision counts 10^3 times a
// contact of the same depth, so the hill climber gives up contact before it accepts penetration (the paper re-solves an iteration rather than accept a collision); joint excess is radians
// squared (eq. 5) at 10x, so 10 degrees over a limit weighs like 30 contact points 2 cm off.
constexpr double kWContact = 1.0, kWCollision = 1.0e3, kWJoint = 10.0;
// Soft tissue: the body is rigid in the fit, but a sitter's tissue compresses where it bears load.
// Under the buttocks and thighs by 2 cm, the compression the body's anthropometry assumes for their
// lowest point (anthropometry.cpp kSeatCompression_m: gluteal tissue of 3-5 cm loses ~40-60% of its thickness under the ischial
// tuberosities, Linder-Ganz et al., J Biomech 40 (2007) 1443-1454); the calves and back by 5 mm.
// The buttocks' and thighs' seat contact aims at that depth; only what lies deeper is a collision, and the
// reported penetration is what lies deeper (the compression itself is reported apart).
constexpr float kButtockCompression_m = 0.02f;
constexpr float kSoftTissue_m = 0.005f;
float tissueAllowance(BodyPart p) {
  switch (p) {
    case BodyPart::Buttocks: case BodyPart::Thighs: return kButtockCompression_m + kSoftTissue_m;
    case BodyPart::Back: case BodyPart::Waist: case BodyPart::Legs: return kSoftTissue_m;
    default: return 0.0f;
  }
}
// The paper's 10 mm receptor distance (Sec 5.3), for contact areas.
constexpr float kContactArea_m = 0.010f;
// Deep seats (paper Sec 6.3, Fig 13 chair III): a sitter whose buttock-popliteal length is over 0.75 x
// the seat-pan depth inclines to the backrest "slightly"; under it the back stays straight, unsupported.
constexpr float kBackrestReachRatio = 0.75f;
// How far beyond the backrest's own recline the trunk may incline to reach it: the lean the paper's rule
// asks at its own boundary ("slightly"). A sitter whose buttock-popliteal length is exactly 0.75 x l_sd,
// sitting back until the calves meet the front edge, has a gap between back and backrest that is this
// sitter's own gap plus (BPL - 0.75 l_sd); the trunk may turn about the hips until its upper back (the
// chest joint and half the chest-neck piece above the pelvis) has bridged that gap, and never more than
// 25 degrees: the boundary's lean on a 0.60 m deep seat, the deepest of ordinary sofas and lounge chairs,
// for the 5th-percentile woman (a 0.15 m gap bridged 0.35 m up her back). The Keegan (1953) 135 degree
// trunk-thigh opening is not used: it was measured on people lying on their side.
constexpr float kMaxLeanBeyondBackrest_deg = 25.0f;
// With the legs along a chaise longue's seat the hips open further: up to 20 degrees beyond the back's
// recline (ours; the lying sitter's trunk line, pelvis to neck, runs ~10-15 degrees flatter than a
// reclined back because the rigid trunk keeps its lumbar curve).
constexpr float kExtraReclineLegsOnSeat_deg = 20.0f;
// Feet and the floor (paper Sec 6.3, Fig 13 avatar C, and step 1's h_knee <= h_s): the body sits back on
// the pan with the thighs along it; the feet reach the floor when the popliteal height, plus the depth
// the thighs sink into their own tissue at the seat's front edge (kButtockCompression_m + kSoftTissue_m,
// the fit's allowance below) and a shoe's heel (25 mm, the allowance ANSI/HFES 100-2007 adds to popliteal
// height for its seat-height range; ANSUR II measures barefoot, and a shopper tries a chair in shoes),
// reaches the seat's front height h_s. Further up they hang: the sitter neither perches on the front
// edge nor stretches the legs. The avatar is drawn barefoot: its ankles make up the heel (toes down).
constexpr float kFeetReach_m = kButtockCompression_m + kSoftTissue_m;
constexpr float kShoeHeel_m = 0.025f;
// The soles: foot points within this height of the foot's lowest point in the standing rest pose. On the
// floor the whole sole is a contact candidate (not only points already within the contact threshold), so
// a foot left above the floor is lowered onto it.
constexpr float kSole_m = 0.02f;
// The ankle's relaxed angle, plantarflexed from the neutral 90 degrees to the shank: 21 degrees (the
// neutral body posture's ankle of 111 +- 7 degrees between foot and shank, NASA-STD-3000 Vol. I Fig.
// 3.3.4.3-1, the posture muscles take when nothing holds the foot).
constexpr float kRelaxedPlantarflexion_deg = 21.0f;
// How far the seat's front edge may swing the shanks forward before it pushes the body forward along the
// pan: 30 degrees of knee opening (ours: a sitter pressed by a deep seat's front edge sits back with the
// shanks forward, knees at 60-70 degrees of flexion, rather than on the front of the pan; further, the
// legs stretch out and the fit has them meet the seat's front face).
constexpr float kCalfKneeOpening_deg = 30.0f;
constexpr float kCalfKneeMinFlexion_deg = 60.0f;  // and to no less than 60 degrees of knee flexion
// The legs' fine level starts from the coarse drop onto the floor with this step (the other steps' 4).
constexpr float kLegsStartStep_deg = 2.0f;
// Contact distance charged to a candidate off its compartment's surface map (the contact threshold of 2
// cm plus the 3 cm a thigh's curve lifts its side off a flat pan).
constexpr float kOffSurface_m = 0.05f;

// The tops of what may carry hanging feet, one point per map cell: the rungs (fit_scene.h) and a footrest.
std::vector<glm::vec3> restTopsOf(const FitScene& scene) {
  std::vector<glm::vec3> tops;
  for (const SurfaceMap* m : {&scene.rungs, &scene.parts[int(Compartment::Footrest)].map}) {
    if (m->empty()) continue;
    for (int j = 0; j < m->rows(); ++j)
      for (int i = 0; i < m->columns(); ++i) {
        const float u = m->uvMin().x + (i + 0.5f) * m->cellSize(), v = m->uvMin().y + (j + 0.5f) * m->cellSize();
        const SurfaceSample q = m->at(u, v);
        if (q.valid) tops.emplace_back(u, q.front, v);
      }
  }
  return tops;
}

// What the stages of SittingFit::run hand on to each other: the degrees of freedom and the steps' reports.
struct FitRun {
  Params x{};
  bool warm = false;         // started from FitOptions::warmStart (the deformation alternation)
  bool backContact = false;  // the back rests on the backrest (step 3)
  bool lostBack = false;     // a backrest reached in an earlier round is out of reach after re-seating
  FitStepReport init{"initialisation"}, translation{"translation"}, torso{"torso"}, limbs{"limbs"};
};

// Legs along the seat (a chaise longue's, a daybed's): the seat must carry the thighs and the shanks to
// the heels at real scale, the sitter's own buttock-popliteal length plus knee-to-heel, and be no shorter
// than the 95th-percentile man's (ANSUR II: buttock-popliteal length 0.548 m plus popliteal height 0.471
// m, 1.02 m): a deep armchair or sofa, however deep, is sat on (ours; the paper's chairs end at the knee).
// A model flagged suspectScale (chair_analysis.h) is measured at its suggested factor for this decision,
// so a game-scale armchair's 0.93 m seat (0.62 m at real scale) never lays the legs along it.
constexpr float kChaiseMinSeatDepth_m = 1.02f;
float realScaleFactor(const ChairAnalysis& chair) {
  for (const ChairWarning& w : chair.warnings)
    if (w.code == "suspectScale" && w.suggestedFactor && *w.suggestedFactor > 0) return *w.suggestedFactor;
  return 1.0f;
}

class SittingFit {
 public:
  SittingFit(const FitScene& scene, const Avatar& avatar, const Skinner& skinner, const FitOptions& options, float realScale)
      : scene_(scene), avatar_(avatar), options_(options), rest_(avatar.joints), realScale_(realScale) {
    samples_ = sampleBody(avatar, skinner);
    posed_.resize(samples_.size());
    // Limb radii for self-collision and armrest contact: mean distance of a segment's samples to its bone.
    auto meanRadius = [&](BodyPart part, Joint a, Joint b) {
      double s = 0;
      int n = 0;
      for (const auto& smp : samples_) {
        if (smp.part != part) continue;
        s += pointSegmentDistance(smp.rest, rest_[jointIndex(sided(a, smp.side))], rest_[jointIndex(sided(b, smp.side))]);
        ++n;
      }
      return n ? float(s / n) : 0.05f;
    };
    thighRadius_ = 0.9f * meanRadius(BodyPart::Thighs, Joint::LHip, Joint::LKnee);
    forearmRadius_ = meanRadius(BodyPart::Forearms, Joint::LElbow, Joint::LWrist);
    float soleY[2] = {1e30f, 1e30f};
    for (const auto& s : samples_)
      if (s.part == BodyPart::Feet) soleY[s.side] = std::min(soleY[s.side], s.rest.y);
    for (uint32_t i = 0; i < samples_.size(); ++i) {
      const BodyPart p = samples_[i].part;
      all_.push_back(i);
      if (p == BodyPart::Hands) hands_[samples_[i].side].push_back(i);
      if (p == BodyPart::Feet && samples_[i].rest.y < soleY[samples_[i].side] + kSole_m) soles_.push_back(i);
      if (isOneOf(p, {BodyPart::UpperArms, BodyPart::Forearms, BodyPart::Hands})) arms_.push_back(i);
      else noArms_.push_back(i);
      if (isOneOf(p, {BodyPart::Buttocks, BodyPart::Thighs, BodyPart::Legs, BodyPart::Feet})) legs_.push_back(i);
    }
    lower_.fill(-1e30f);
    upper_.fill(1e30f);
    const float pan = glm::clamp(scene.parameters.seatAngle_deg, -30.0f, 30.0f) * kDeg;
    panForward_ = glm::vec3(0, std::sin(pan), std::cos(pan));
    panNormal_ = glm::vec3(0, std::cos(pan), -std::sin(pan));
  }

  Status run(FitResult* out);

 private:
  static int sideOffset(Joint left) {
    switch (left) {
      case Joint::LShoulder: case Joint::LElbow: case Joint::LWrist: return 3;
      case Joint::LHip: case Joint::LKnee: case Joint::LAnkle: case Joint::LToe: return 4;
      default: return 0;
    }
  }
  static Joint sided(Joint left, int side) { return side == 0 ? left : jointAt(int(left) + sideOffset(left)); }

  Pose buildPose(const Params& x) const;
  Pose poseSamples(const Params& x);
  FitEnergyTerms evaluate(const Params& x);
  double contactEnergy();
  double spreadHold(const Params& x) const;
  double armContactEnergy(int side);
  double collisionEnergy();
  // startStep_deg: the angles' first step (4 degrees from the coarse level; smaller where a coarse move
  // has already put the pose near its contacts).
  // dofs: indices into Params, or kDofCount + n for kPairedMoves[n].
  int hillClimb(Params* x, const std::vector<int>& dofs, FitStepReport* report, float startStep_deg = 4.0f);

  // The stages of run(), in order (paper Sec 5.2's four steps).
  void initialisePose(FitRun* r);             // step 1, the coarse level
  void applyWarmStart(FitRun* r);             // the fine level again from a previous fit's degrees of freedom
  void translateBody(FitRun* r, int round);   // step 2
  bool turnTrunk(FitRun* r, int round);       // step 3; false when the back stays free of the backrest
  void settleBody(FitRun* r);                 // step 2 again with the back held on the backrest
  void fitLegs(FitRun* r);                    // step 4: feet onto the floor, a footrest or a rung, or hanging
  void restFeetOnRung(FitRun* r);
  void fitArms(FitRun* r);                    // step 4: forearms onto armrests, else hands onto the thighs
  void chooseArmContacts();
  void report(const FitRun& r, FitResult* out);

  // Step 1 helpers.
  void translateInSeatFrame(Params* x, const glm::vec3& d) const {
    (*x)[Tx] += d.x;
    (*x)[Ty] += glm::dot(d, panNormal_);
    (*x)[Tz] += glm::dot(d, panForward_);
  }
  float sitBackTarget() const;
  void placeOnSeat(Params* x, bool slideBack = true);
  void raiseThighsToFloor(Params* x);
  void decideLegsOnSeat(Params* x);
  void narrowThighSpread(Params* x);
  void clearCalvesOfSeatFront(Params* x);
  void flattenFeet(Params* x);
  bool legsInFrame();
  float lowestFootY();
  float restDistance2(int side) const;
  std::vector<glm::vec3> restTops() const;
  float kneeWidth();
  float nearestBack(std::vector<uint32_t>* within);
  float leanAtRuleBoundary(float gap) const;

  // Contact queries in the seat frame.
  float groundAt(const glm::vec3& p) const;
  float chairPenetration(const glm::vec3& p, bool withOther) const;
  float otherPenetration(const glm::vec3& p) const;
  void selectSeatCandidates(const std::vector<uint32_t>& from);

  const FitScene& scene_;
  const Avatar& avatar_;
  const FitOptions& options_;
  const JointPositions& rest_;
  const float realScale_;  // the chair's suggested factor when it is suspect-scale, else 1
  std::vector<Sample> samples_;
  std::vector<uint32_t> all_, noArms_, legs_, arms_, soles_;  // sample index sets
  std::array<std::vector<uint32_t>, 2> hands_;
  std::vector<glm::vec3> posed_;
  JointPositions joints_{};
  JointRotations global_{};
  float thighRadius_ = 0.07f, forearmRadius_ = 0.035f;
  // The body's translation runs along and off the seat pan (theta_s, front up), so that sliding on a
  // tilted pan is one degree of freedom for the hill climber, not a diagonal it cannot take.
  glm::vec3 panForward_{0, 0, 1}, panNormal_{0, 1, 0};

  // The active step's terms.
  std::vector<uint32_t> active_;          // samples posed and checked for collision
  std::vector<uint32_t> seatCandidates_, backCandidates_, footCandidates_, rearButtocks_;
  bool sitBack_ = false;
  float sitBackTargetZ_ = 0;
  std::array<bool, 2> armContact_{false, false}, handsOnThighs_{false, false};
  std::vector<glm::vec3> restTops_;     // tops of the rungs and footrest that may carry hanging feet
  std::array<float, 2> spread0_{15, 15};  // step 1's thigh spread, held by spreadHold
  float tx0_ = 0;                          // step 1's lateral position (the seat's centre line), held likewise
  std::array<std::vector<glm::vec3>, 2> thighSkin_;  // the thighs' upper skin where the hands rest (step 4)
  std::array<std::vector<uint32_t>, 2> armCandidates_;  // forearm points near the armrest (step 4's fine level)
  bool checkOther_ = false, selfCollision_ = false;
  bool legsOnSeat_ = false;   // a chaise longue's seat runs on under the shanks: they rest on it
  bool feetReach_ = false;    // with the thighs along the pan the feet reach the floor (or a footrest)
  bool feetOnRung_ = false;   // the feet hang above the floor and rest on a rung or footrest instead
  bool restingSoles_ = false; // step 4's contact: each foot's lowest sole point onto the rung or footrest
  bool leansToBackrest_ = true;  // the paper's deep-seat rule allows the trunk to incline to the backrest
  int evaluations_ = 0;
  std::array<float, kDofCount> lower_, upper_;  // bounds of each degree of freedom
};

// ------------------------------------------------------------------------------------------------
Pose SittingFit::buildPose(const Params& x) const {
  Pose pose = restPose();
  pose.rootTranslation = glm::vec3(x[Tx], 0, 0) + x[Ty] * panNormal_ + x[Tz] * panForward_;
  const glm::vec3 X(1, 0, 0);
  // Recline turns the trunk backwards: about +X a positive angle tilts +Y towards +Z (forwards).
  pose.local[jointIndex(Joint::Pelvis)] = glm::angleAxis(-x[PelvisPitch] * kDeg, X);
  pose.local[jointIndex(Joint::Chest)] = glm::angleAxis(-x[ChestPitch] * kDeg, X);
  JointRotations global;
  forwardKinematics(rest_, pose, nullptr, &global);
  // The head keeps half of the trunk's recline (eyes towards the horizon); ours, the paper is silent.
  pose.local[jointIndex(Joint::Neck)] =
      glm::inverse(global[jointIndex(Joint::Chest)]) * glm::angleAxis(-0.5f * (x[PelvisPitch] + x[ChestPitch]) * kDeg, X);
  for (int side = 0; side < 2; ++side) {
    const float out = side == 0 ? 1.0f : -1.0f;
    const float e = x[sideDof(LThighElev, side)] * kDeg, s = x[sideDof(LSpread, side)] * kDeg;
    const glm::vec3 thigh(out * std::cos(e) * std::sin(s), std::sin(e), std::cos(e) * std::cos(s));
    pose.local[jointIndex(sided(Joint::LHip, side))] = aimLocalRotation(rest_, global, sided(Joint::LHip, side), thigh);
    const float f = x[sideDof(LShFlex, side)] * kDeg, a = x[sideDof(LShAbd, side)] * kDeg;
    const glm::vec3 arm(out * std::sin(a), -std::cos(f) * std::cos(a), std::sin(f) * std::cos(a));
    pose.local[jointIndex(sided(Joint::LShoulder, side))] =
        aimLocalRotation(rest_, global, sided(Joint::LShoulder, side), arm);
    pose.local[jointIndex(sided(Joint::LKnee, side))] = hingeLocalRotation(rest_, sided(Joint::LKnee, side), x[sideDof(LKnee, side)]);
    pose.local[jointIndex(sided(Joint::LElbow, side))] =
        hingeLocalRotation(rest_, sided(Joint::LElbow, side), x[sideDof(LElbow, side)]);
  }
  // The ankles. Sitting, the foot heads where the shank heads and is pitched from lying flat as at
  // rest (+ toes down); the ankle's angles against the shank are held within its limits by E_joint. Legs
  // lying on a long seat carry the foot on the shank instead, pitched by the DOF (their relaxed angle).
  forwardKinematics(rest_, pose, nullptr, &global);
  const glm::vec3 Y(0, 1, 0);
  for (int side = 0; side < 2; ++side) {
    const float out = side == 0 ? 1.0f : -1.0f;
    const Joint ankle = sided(Joint::LAnkle, side), knee = sided(Joint::LKnee, side);
    const glm::quat pitch = glm::angleAxis(x[sideDof(LAnkle, side)] * kDeg, X);
    if (legsOnSeat_) {
      pose.local[jointIndex(ankle)] = pitch;
      continue;
    }
    // The foot's heading follows the shank's (the foot turns with the leg about the vertical, so the
    // ankle is not twisted against the shank): the rest foot's toe direction carried by the shank.
    const glm::vec3 toe0 = rest_[jointIndex(sided(Joint::LToe, side))] - rest_[jointIndex(ankle)];
    const glm::vec3 toe1 = global[jointIndex(knee)] * toe0;
    const float yaw0 = std::atan2(toe0.x, toe0.z), yaw1 = std::atan2(toe1.x, toe1.z);
    const float yaw = glm::length(glm::vec2(toe1.x, toe1.z)) > 1e-4f ? yaw1 - yaw0 : out * x[sideDof(LSpread, side)] * kDeg;
    const glm::quat foot = glm::angleAxis(yaw, Y) * pitch;
    pose.local[jointIndex(ankle)] = glm::inverse(global[jointIndex(knee)]) * foot;
  }
  return pose;
}

Pose SittingFit::poseSamples(const Params& x) {
  const Pose pose = buildPose(x);
  forwardKinematics(rest_, pose, &joints_, &global_);
  for (uint32_t i : active_) {
    const Sample& s = samples_[i];
    if (!s.hasCor) {
      glm::vec3 p(0);
      for (int k = 0; k < 4; ++k) {
        if (s.weight[k] == 0) continue;
        const int j = s.joint[k];
        p += s.weight[k] * (global_[j] * (s.rest - rest_[j]) + joints_[j]);
      }
      posed_[i] = p;
      continue;
    }
    // q_i (v - c_i) + LBS(c_i), q_i the blend of the influences' rotations in the dominant one's
    // hemisphere (Le & Hodgins 2016; skinning.h).
    int dominant = 0;
    for (int k = 1; k < 4; ++k)
      if (s.weight[k] > s.weight[dominant]) dominant = k;
    const glm::quat& q0 = global_[s.joint[dominant]];
    glm::quat qb(0, 0, 0, 0);
    glm::vec3 c(0);
    for (int k = 0; k < 4; ++k) {
      if (s.weight[k] == 0) continue;
      const int j = s.joint[k];
      const glm::quat& q = global_[j];
      const float w = glm::dot(q, q0) < 0 ? -s.weight[k] : s.weight[k];
      qb.w += w * q.w; qb.x += w * q.x; qb.y += w * q.y; qb.z += w * q.z;
      c += s.weight[k] * (q * (s.cor - rest_[j]) + joints_[j]);
    }
    posed_[i] = glm::normalize(qb) * (s.rest - s.cor) + c;
  }
  return pose;
}

float SittingFit::groundAt(const glm::vec3& p) const {
  float g = 0;  // the floor
  if (legsOnSeat_) {
    float d;
    if (scene_.parts[int(Compartment::Seat)].map.frontDistance(p, &d) && d > -0.05f) g = std::max(g, p.y - d);
  }
  const auto& fr = scene_.parts[int(Compartment::Footrest)].map;
  if (!fr.empty()) {
    float d;
    if (fr.frontDistance(p, &d) && d > -0.05f) g = std::max(g, p.y - d);
  }
  // Feet that cannot reach the floor rest on a rung of the frame when there is one (fit_scene.h).
  if (feetOnRung_ && !scene_.rungs.empty()) {
    float d;
    if (scene_.rungs.frontDistance(p, &d) && d > -0.05f) g = std::max(g, p.y - d);
  }
  return g;
}

float SittingFit::otherPenetration(const glm::vec3& p) const {
  const auto& part = scene_.parts[int(Compartment::Other)];
  if (part.bvh.empty()) return 0;
  return insideDepth(part.bvh, p);
}

float SittingFit::chairPenetration(const glm::vec3& p, bool withOther) const {
  float d = std::max(0.0f, -p.y);  // under the floor
  for (Compartment c : {Compartment::Seat, Compartment::Back, Compartment::Arm, Compartment::Footrest}) {
    const auto& m = scene_.parts[int(c)].map;
    if (!m.empty()) d = std::max(d, m.penetration(p));
  }
  if (withOther) d = std::max(d, otherPenetration(p));
  return d;
}

FitEnergyTerms SittingFit::evaluate(const Params& x) {
  ++evaluations_;
  const Pose pose = poseSamples(x);
  FitEnergyTerms e;
  e.contact = kWContact * (contactEnergy() + spreadHold(x));
  e.collision = kWCollision * collisionEnergy();
  double joint = 0;
  const auto v = jointLimitViolationsDeg(rest_, pose);
  for (float a : v) joint += double(a * kDeg) * (a * kDeg);
  e.joint = kWJoint * joint;
  return e;
}

// The paper's thigh spread (step 1: 30 degrees, or less where the knees must fit) held as a contact of
// each knee with where step 1 put it: the spread is a degree of freedom that gives way to a collision or
// a contact, never drifting for nothing (the knee's displacement, metres squared, as a contact's). The
// lateral position is held on the seat's centre line, where step 1 sets the body down (the
// paper's step 2 translates the body onto the pan; across a flat pan no contact tells one place from
// another, and a sitter sits in the middle of it): it gives way to a collision or a contact.
double SittingFit::spreadHold(const Params& x) const {
  const float thigh = glm::length(rest_[jointIndex(Joint::LKnee)] - rest_[jointIndex(Joint::LHip)]);
  // The lateral hold weighs as every seat contact candidate displaced as far (the seat's friction
  // under the buttocks and thighs holds them where they were set down).
  const double lateral = x[Tx] - tx0_;
  double e = double(std::max<size_t>(1, seatCandidates_.size())) * lateral * lateral;
  for (int side = 0; side < 2; ++side) {
    const double d = thigh * (x[sideDof(LSpread, side)] - spread0_[side]) * kDeg;
    e += d * d;
  }
  return e;
}

// E_contact (eq. 3) of the active step's candidates, on the samples as last posed. A candidate that has
// left its compartment (off the seat's edge, past the backrest's side) costs as much as one
// kOffSurface_m away, so sliding off the seat does not pay.
double SittingFit::contactEnergy() {
  const auto& seatMap = scene_.parts[int(Compartment::Seat)].map;
  const auto& backMap = scene_.parts[int(Compartment::Back)].map;
  double contact = 0;
  for (uint32_t i : seatCandidates_) {
    float d;
    if (!seatMap.frontDistance(posed_[i], &d)) d = kOffSurface_m;
    else if (isOneOf(samples_[i].part, {BodyPart::Buttocks, BodyPart::Thighs})) d += kButtockCompression_m;
    contact += double(d) * d;
  }
  for (uint32_t i : backCandidates_) {
    float d;
    if (!backMap.frontDistance(posed_[i], &d)) d = kOffSurface_m;
    contact += double(d) * d;
  }
  for (uint32_t i : footCandidates_) {
    // Legs lying on a long seat: a heel past its front edge has left its support (as a seat candidate
    // off the pan does), not come within reach of the floor below.
    float d;
    if (legsOnSeat_ && !seatMap.frontDistance(posed_[i], &d)) d = kOffSurface_m;
    else d = posed_[i].y - groundAt(posed_[i]);
    contact += double(d) * d;
  }
  if (sitBack_ && !rearButtocks_.empty()) {
    // Sitting back: the rearmost buttock points to the backrest's face at their height, or where the
    // backrest does not reach down that far (or there is none), to the seat's rear edge (z = 0).
    double z = 0, target = 0;
    for (uint32_t i : rearButtocks_) {
      z += posed_[i].z;
      const SurfaceSample b = backMap.empty() ? SurfaceSample() : backMap.at(posed_[i].x, posed_[i].y);
      target += b.valid ? std::max(b.front, sitBackTargetZ_) : sitBackTargetZ_;
    }
    // One pair (the mean rear point to the mean target), weighted as one candidate: sliding back stops
    // at the first collision.
    const double d = (z - target) / rearButtocks_.size();
    contact += d * d;
  }
  for (int side = 0; side < 2; ++side) contact += armContactEnergy(side);
  if (restingSoles_)
    for (int side = 0; side < 2; ++side) {
      // Each foot's sole point nearest to a rest top, onto it (eq. 3 with one pair per foot, weighted as
      // the thirty sole points of a foot flat on the floor, the support it stands for).
      const float best = restDistance2(side);
      if (best < 1e29f) contact += 30.0 * best;
    }
  return contact;
}

// The arm's contact (step 4): the forearm on its armrest, or the hand on the thigh.
double SittingFit::armContactEnergy(int side) {
  const auto& armMap = scene_.parts[int(Compartment::Arm)].map;
  double contact = 0;
  const glm::vec3 elbow = joints_[jointIndex(sided(Joint::LElbow, side))];
  const glm::vec3 wrist = joints_[jointIndex(sided(Joint::LWrist, side))];
  if (armContact_[side] && !armCandidates_[side].empty()) {
    // Fine level: the forearm's own skin points near the armrest onto its top (eq. 3).
    for (uint32_t i : armCandidates_[side]) {
      float d;
      if (!armMap.frontDistance(posed_[i], &d)) d = kOffSurface_m;
      contact += double(d) * d;
    }
  } else if (armContact_[side]) {
    const std::optional<float>& ax = side == 0 ? scene_.leftArmX_m : scene_.rightArmX_m;
    // The forearm bone resting on the armrest's top line (eq. 3 with the bone's own points).
    for (float t : {0.15f, 0.5f, 0.85f}) {
      const glm::vec3 p = glm::mix(elbow, wrist, t);
      float top = scene_.armTop_m.value_or(p.y);
      const SurfaceSample s = armMap.at(*ax, p.z);
      if (s.valid) top = s.front;
      const double dy = p.y - (top + forearmRadius_), dx = p.x - *ax;
      contact += 3.0 * (dx * dx + dy * dy);
    }
  } else if (handsOnThighs_[side]) {
    // The hand touching the thigh (paper Sec 5.2 step 4, "a hand touches the body, such as a thigh"):
    // the hand above the thigh two thirds of the way to the knee, its skin on the thigh's own skin (the
    // posed thigh's upper surface there, thighSkin_).
    const glm::vec3 hip = joints_[jointIndex(sided(Joint::LHip, side))], knee = joints_[jointIndex(sided(Joint::LKnee, side))];
    const glm::vec3 onThigh = glm::mix(hip, knee, 0.65f);
    const glm::vec3 hand = wrist + 0.5f * (wrist - elbow) * 0.35f;
    float nearest = 1e30f;
    for (uint32_t i : hands_[side])
      for (const glm::vec3& q : thighSkin_[side]) nearest = std::min(nearest, glm::dot(posed_[i] - q, posed_[i] - q));
    const double dx = hand.x - onThigh.x, dz = hand.z - onThigh.z, dy = thighSkin_[side].empty() ? 0.0 : std::sqrt(nearest);
    contact += 3.0 * (dx * dx + dy * dy + dz * dz);
  }
  return contact;
}

// E_collision (eq. 4): the squared depth of the active samples inside the chair beyond their tissue's
// allowance, and (step 4's arms) of the hands and forearms inside the thighs.
double SittingFit::collisionEnergy() {
  double collision = 0;
  for (uint32_t i : active_) {
    const Sample& s = samples_[i];
    const bool limbEnd = isOneOf(s.part, {BodyPart::Legs, BodyPart::Feet, BodyPart::Hands, BodyPart::Forearms});
    float d = chairPenetration(posed_[i], checkOther_ && limbEnd);
    d = std::max(0.0f, d - tissueAllowance(s.part));
    if (selfCollision_ && isOneOf(s.part, {BodyPart::Hands, BodyPart::Forearms})) {
      for (int side = 0; side < 2; ++side) {
        const float dist = pointSegmentDistance(posed_[i], joints_[jointIndex(sided(Joint::LHip, side))],
                                                joints_[jointIndex(sided(Joint::LKnee, side))]);
        d = std::max(d, thighRadius_ - dist);
      }
    }
    collision += double(d) * d;
  }
  return collision;
}

// Coordinate hill climbing (the paper's solver [49]): try +-step on each degree of freedom in turn, keep
// a move that lowers E; when a sweep keeps nothing, halve the steps; stop when every step is below its
// resolution. A move that lowers E_contact but raises the collision or joint term is an iteration the
// paper re-solves with the whole energy: counted in resolvedIterations.
int SittingFit::hillClimb(Params* x, const std::vector<int>& dofs, FitStepReport* report, float startStep_deg) {
  const double t0 = nowMs();
  std::vector<float> step(dofs.size()), minStep(dofs.size()), firstDir(dofs.size(), 1.0f);
  for (size_t k = 0; k < dofs.size(); ++k) {
    const bool linear = dofs[k] <= Tz;
    step[k] = linear ? 0.02f : startStep_deg;
    minStep[k] = linear ? 0.00025f : 0.05f;
  }
  const std::vector<float> startStep = step;
  std::vector<int> run(dofs.size(), 0);  // successive moves the same way
  FitEnergyTerms cur = evaluate(*x);
  int it = 0;
  bool converged = false;
  for (; it < options_.maxIterationsPerStep; ++it) {
    bool moved = false;
    const Params sweepStart = *x;
    for (size_t k = 0; k < dofs.size(); ++k) {
      if (step[k] < minStep[k]) continue;
      // The direction that paid last time on this degree of freedom is tried first (a valley is
      // followed downhill in one direction; the other is tried when it fails).
      for (float dir : {firstDir[k], -firstDir[k]}) {
        Params trial = *x;
        if (dofs[k] >= kDofCount) {
          const PairedMove& m = kPairedMoves[dofs[k] - kDofCount];
          trial[m.a] = glm::clamp(trial[m.a] + m.ca * dir * step[k], lower_[m.a], upper_[m.a]);
          trial[m.b] = glm::clamp(trial[m.b] + m.cb * dir * step[k], lower_[m.b], upper_[m.b]);
          if (trial[m.a] == (*x)[m.a] || trial[m.b] == (*x)[m.b]) continue;
        } else {
          trial[dofs[k]] = glm::clamp(trial[dofs[k]] + dir * step[k], lower_[dofs[k]], upper_[dofs[k]]);
          if (trial[dofs[k]] == (*x)[dofs[k]]) continue;
        }
        const FitEnergyTerms e = evaluate(trial);
        if (e.contact < cur.contact && e.collision + e.joint > cur.collision + cur.joint + 1e-12) ++report->resolvedIterations;
        if (e.total() < cur.total() - 1e-12) {
          *x = trial;
          cur = e;
          moved = true;
          // The third move in a row the same way on a degree of freedom doubles its step again, up to the
          // first: a barrier that halved the steps (a collision met at the coarse step) does not leave
          // the rest of a long way to steps of a fraction of a degree.
          run[k] = dir == firstDir[k] ? run[k] + 1 : 1;
          firstDir[k] = dir;
          if (run[k] >= 3) {
            step[k] = std::min(2 * step[k], startStep[k]);
            run[k] = 0;
          }
          break;
        }
      }
    }
    if (moved && options_.optimizer == FitOptimizer::PatternSearch) {
      // Hooke-Jeeves pattern move: on along the sweep's displacement (doubling) while it lowers E.
      // Only along a diagonal (two or more degrees of freedom moved): along one coordinate the next
      // sweep's move, which tries the direction that paid first, is the same trial.
      Params dir{};
      int movedDofs = 0;
      for (int k = 0; k < kDofCount; ++k) {
        dir[k] = (*x)[k] - sweepStart[k];
        movedDofs += dir[k] != 0;
      }
      for (float scale = 1; scale <= 8 && movedDofs >= 2; scale *= 2) {
        Params trial = *x;
        for (int d = 0; d < kDofCount; ++d)
          if (dir[d] != 0) trial[d] = glm::clamp(trial[d] + scale * dir[d], lower_[d], upper_[d]);
        const FitEnergyTerms e = evaluate(trial);
        if (!(e.total() < cur.total() - 1e-12)) break;
        *x = trial;
        cur = e;
      }
    }
    if (!moved) {
      bool any = false;
      for (size_t k = 0; k < dofs.size(); ++k) {
        step[k] *= 0.5f;
        any |= step[k] >= minStep[k];
      }
      if (!any) {
        converged = true;
        ++it;
        break;
      }
    }
  }
  report->iterations += it;
  report->converged = report->converged && converged;
  report->ms += nowMs() - t0;
  return it;
}

// ------------------------------------------------------------------------------------------------
// Step 1 helpers.
float SittingFit::sitBackTarget() const {
  // Sitting back (step 2's target for the rearmost buttocks): the backrest's face at its lowest point
  // above the seat when it is behind the seat's rear edge (a gap between pan and back, as on most
  // office chairs: the buttocks' soft tissue overhangs the pan's rear edge into it; at most 12 cm,
  // about the buttocks' depth behind the ischial tuberosities), else the SRP.
  if (!scene_.hasBack()) return 0;
  const auto& backMap = scene_.parts[int(Compartment::Back)].map;
  for (float y = scene_.srpHeight_m; y < scene_.srpHeight_m + 0.4f; y += 0.01f) {
    const SurfaceSample b = backMap.at(0.0f, y);
    if (b.valid) return glm::clamp(b.front, -0.12f, 0.0f);
  }
  return 0;
}

void SittingFit::placeOnSeat(Params* x, bool slideBack) {
  // Buttocks down onto the seat pan at its rear (the SRP) and, with a backrest, against it. The lift is
  // read off the buttocks and the thighs' rear half: thighs sloping down to feet on the floor press their
  // front into the seat's front edge, which must not lift the buttocks off the pan.
  const auto& seatMap = scene_.parts[int(Compartment::Seat)].map;
  for (int round = 0; round < 3; ++round) {
    poseSamples(*x);
    float lift = -1e30f, rear = 1e30f;
    for (uint32_t i : active_) {
      const Sample& s = samples_[i];
      if (!isOneOf(s.part, {BodyPart::Buttocks, BodyPart::Thighs})) continue;
      if (s.part == BodyPart::Thighs) {
        const glm::vec3 hip = joints_[jointIndex(sided(Joint::LHip, s.side))], knee = joints_[jointIndex(sided(Joint::LKnee, s.side))];
        if (glm::dot(posed_[i] - hip, knee - hip) > 0.5f * glm::dot(knee - hip, knee - hip)) continue;
      }
      float d;
      if (seatMap.frontDistance(posed_[i], &d)) lift = std::max(lift, -d - kButtockCompression_m);
      if (s.part == BodyPart::Buttocks) rear = std::min(rear, posed_[i].z);
    }
    if (lift > -1e29f) translateInSeatFrame(x, glm::vec3(0, lift, 0));
    if (slideBack && rear < 1e29f) translateInSeatFrame(x, glm::vec3(0, 0, sitBackTargetZ_ - rear));
  }
}

// Knees above the seat (h_knee > h_s): raise the thighs about the hips by the height the feet are below
// the floor (the paper's |h_knee - h_s| lift of p_knee - J_hip), shanks still vertical.
void SittingFit::raiseThighsToFloor(Params* x) {
  for (int round = 0; round < 5; ++round) {
    poseSamples(*x);
    const float below = -lowestFootY();
    if (below <= 0.002f) break;
    const float thigh = glm::length(rest_[jointIndex(Joint::LKnee)] - rest_[jointIndex(Joint::LHip)]);
    const float s0 = std::sin((*x)[LThighElev] * kDeg);
    const float e = std::asin(std::min(0.85f, s0 + below / std::max(0.2f, thigh))) / kDeg;
    (*x)[LThighElev] = (*x)[RThighElev] = e;
    (*x)[LKnee] = (*x)[RKnee] = 90 + e;
    placeOnSeat(x);
  }
}

// A seat that runs on beyond the knees by more than a shank (knee to ankle: a chaise longue, a daybed),
// and is long at real scale (realScaleFactor), carries the legs: knees nearly straight, shanks and heels
// on the seat, the thighs parallel (the legs hip-width apart, not spread), the ankles at their relaxed
// plantarflexion (NASA-STD-3000's neutral posture: a flat sole would stand the foot on its toes).
void SittingFit::decideLegsOnSeat(Params* x) {
  const DesignParameters& dp = scene_.parameters;
  const auto& seatMap = scene_.parts[int(Compartment::Seat)].map;
  poseSamples(*x);
  const float kneeZ = 0.5f * (joints_[jointIndex(Joint::LKnee)].z + joints_[jointIndex(Joint::RKnee)].z);
  const float shank = glm::length(rest_[jointIndex(Joint::LAnkle)] - rest_[jointIndex(Joint::LKnee)]);
  const float thigh = glm::length(rest_[jointIndex(Joint::LKnee)] - rest_[jointIndex(Joint::LHip)]);
  const float bpl = avatar_.anthropometry.buttockPoplitealLength_m > 0 ? avatar_.anthropometry.buttockPoplitealLength_m : thigh;
  const bool longAtRealScale = dp.seatDepth_m * realScale_ >= std::max(bpl + shank, kChaiseMinSeatDepth_m);
  if (!(scene_.seatFrontZ_m - kneeZ > shank) || !longAtRealScale) return;
  legsOnSeat_ = true;
  (*x)[LKnee] = (*x)[RKnee] = 10;
  (*x)[LSpread] = (*x)[RSpread] = 0;
  (*x)[LAnkle] = (*x)[RAnkle] = kRelaxedPlantarflexion_deg;
  placeOnSeat(x);
  // The thighs lifted until the calves and heels rest on the seat instead of sinking into it.
  for (float e = dp.seatAngle_deg; e <= dp.seatAngle_deg + 15; e += 0.5f) {
    (*x)[LThighElev] = (*x)[RThighElev] = e;
    poseSamples(*x);
    float deepest = 0;
    for (uint32_t i : active_)
      if (isOneOf(samples_[i].part, {BodyPart::Legs, BodyPart::Feet}))
        deepest = std::max(deepest, seatMap.penetration(posed_[i]) - tissueAllowance(samples_[i].part));
    if (deepest < 0.003f) break;
  }
  placeOnSeat(x);
}

bool SittingFit::legsInFrame() {
  if (scene_.parts[int(Compartment::Other)].bvh.empty()) return false;
  for (uint32_t i : active_)
    if (isOneOf(samples_[i].part, {BodyPart::Legs, BodyPart::Feet}) && otherPenetration(posed_[i]) > 0.003f) return true;
  return false;
}

// Thigh spread (paper step 1: theta_thigh = 30 degrees, decreased until the knee width l_knee fits the
// seat pan's width or between the armrests) and (ours) until the shanks and feet clear the chair's own
// legs and frame, which a wide stance would straddle. A frame the legs meet at every spread (a front rail
// under a deep seat) is left to steps 2 and 4, where the spread is a degree of freedom of its own.
void SittingFit::narrowThighSpread(Params* x) {
  float kneesFit = -1, legsClear = -1;
  for (float s = (*x)[LSpread]; s >= 0 && legsClear < 0; s -= 1) {
    (*x)[LSpread] = (*x)[RSpread] = s;
    poseSamples(*x);
    if (kneeWidth() > 2 * scene_.seatHalfWidth_m) continue;
    if (kneesFit < 0) kneesFit = s;
    if (!legsInFrame()) legsClear = s;
  }
  (*x)[LSpread] = (*x)[RSpread] = legsClear >= 0 ? legsClear : kneesFit >= 0 ? kneesFit : 0.0f;
  placeOnSeat(x);
}

// Thighs shorter than the seat is deep put the hanging calves through its front: the body starts as far
// forward along the pan as they need to clear it (the short-thighed sitter of Fig 13, who sits forward;
// step 2 then slides back until the calves meet the front edge). The seat map's penetration is the depth
// below the pan's top, which does not lessen towards its front face, so the hill climber could not find
// this way out by itself.
// At each position the knees may first open by up to kCalfKneeOpening_deg: the front edge pressing the
// calves swings the shanks forward before it pushes the body forward (a sitter whose thighs are about as
// long as the seat is deep sits back with the shanks a little forward, not on the front half of the pan).
void SittingFit::clearCalvesOfSeatFront(Params* x) {
  const auto& seatMap = scene_.parts[int(Compartment::Seat)].map;
  auto calvesIn = [&](const Params& t) {
    poseSamples(t);
    float deepest = 0;
    for (uint32_t i : active_)
      if (samples_[i].part == BodyPart::Legs)
        deepest = std::max(deepest, seatMap.penetration(posed_[i]) - tissueAllowance(BodyPart::Legs));
    return deepest >= 0.003f;
  };
  const float knee0 = (*x)[LKnee];
  const float maxOpen = std::min(kCalfKneeOpening_deg, std::max(0.0f, knee0 - kCalfKneeMinFlexion_deg));
  for (int k = 0; k < 40; ++k) {
    bool clear = false;
    for (float open = 0; open <= maxOpen && !clear; open += 2) {
      Params t = *x;
      t[LKnee] = t[RKnee] = knee0 - open;
      if (!calvesIn(t)) {
        *x = t;
        clear = true;
      }
    }
    if (clear) break;
    (*x)[Tz] += 0.01f;
    placeOnSeat(x, /*slideBack=*/false);
  }
}

// The feet flat on the floor as at rest (the ankle DOF's zero; buildPose).
void SittingFit::flattenFeet(Params* x) { (*x)[LAnkle] = (*x)[RAnkle] = 0; }

// The rest tops within reach of the hanging feet: no further from a knee than the shank and the foot
// reach (knee to ankle, ankle to toe), thinned to one per 1 cm (a foot's sole points are 1.5 cm apart:
// at 2 cm the nearest top could lie a contact threshold from any of them).
std::vector<glm::vec3> SittingFit::restTops() const {
  std::vector<glm::vec3> near;
  const float leg = glm::length(rest_[jointIndex(Joint::LKnee)] - rest_[jointIndex(Joint::LAnkle)]) +
                    glm::length(rest_[jointIndex(Joint::LToe)] - rest_[jointIndex(Joint::LAnkle)]);
  std::map<std::pair<int, int>, bool> taken;
  for (const glm::vec3& t : restTopsOf(scene_)) {
    const float dl = glm::length(t - joints_[jointIndex(Joint::LKnee)]), dr = glm::length(t - joints_[jointIndex(Joint::RKnee)]);
    if (std::min(dl, dr) > leg) continue;
    if (!taken.emplace(std::make_pair(int(std::floor(t.x / 0.01f)), int(std::floor(t.z / 0.01f))), true).second) continue;
    near.push_back(t);
  }
  return near;
}

// Squared distance from a foot's sole points to the nearest rest top (restTops_), on the samples as posed.
float SittingFit::restDistance2(int side) const {
  float best = 1e30f;
  for (uint32_t i : soles_) {
    if (samples_[i].side != side) continue;
    for (const glm::vec3& t : restTops_) best = std::min(best, glm::dot(posed_[i] - t, posed_[i] - t));
  }
  return best;
}

float SittingFit::lowestFootY() {
  float y = 1e30f;
  for (uint32_t i : active_)
    if (samples_[i].part == BodyPart::Feet) y = std::min(y, posed_[i].y - groundAt(posed_[i]));
  return y;
}

float SittingFit::kneeWidth() {
  // Outer surfaces of the knees (l_knee in the paper): the lateral extent of the thighs and shanks at the knee joints.
  float lo = 1e30f, hi = -1e30f;
  for (uint32_t i : active_) {
    const Sample& s = samples_[i];
    if (!isOneOf(s.part, {BodyPart::Thighs, BodyPart::Legs, BodyPart::Feet})) continue;
    // Legs lying on a long seat must fit on it over their whole length (shanks and feet too).
    if (legsOnSeat_ && isOneOf(s.part, {BodyPart::Legs, BodyPart::Feet})) {
      lo = std::min(lo, posed_[i].x);
      hi = std::max(hi, posed_[i].x);
      continue;
    }
    if (s.part == BodyPart::Feet) continue;
    const glm::vec3 knee = joints_[jointIndex(sided(Joint::LKnee, s.side))];
    // The knee's own cross-section: within 4 cm of the joint along the thigh, at any distance across it.
    const glm::vec3 hip = joints_[jointIndex(sided(Joint::LHip, s.side))];
    const glm::vec3 along = glm::normalize(knee - hip);
    if (std::fabs(glm::dot(posed_[i] - knee, along)) > 0.04f || glm::length(posed_[i] - knee) > 0.12f) continue;
    lo = std::min(lo, posed_[i].x);
    hi = std::max(hi, posed_[i].x);
  }
  return hi > lo ? hi - lo : 0.0f;
}

void SittingFit::selectSeatCandidates(const std::vector<uint32_t>& from) {
  const auto& seatMap = scene_.parts[int(Compartment::Seat)].map;
  seatCandidates_.clear();
  for (uint32_t i : from) {
    float d;
    if (isOneOf(samples_[i].part, {BodyPart::Buttocks, BodyPart::Thighs}) && seatMap.frontDistance(posed_[i], &d) &&
        d < options_.contactThreshold_m)
      seatCandidates_.push_back(i);
  }
}

// ------------------------------------------------------------------------------------------------
// Step 1: pose initialisation (the coarse level). Arms hanging with the elbows at 90 degrees, thighs
// parallel to the seat pan (theta_s: + front higher), shanks hanging vertically, feet flat, theta_thigh =
// 30 degrees between the thighs; the body set down on the pan at its rear; then the feet's, the legs'
// and the back's rules of Fig 13 decided on this pose.
void SittingFit::initialisePose(FitRun* r) {
  const double t0 = nowMs();
  const DesignParameters& dp = scene_.parameters;
  Params& x = r->x;
  x = Params{};
  x[LElbow] = x[RElbow] = 90;
  x[LThighElev] = x[RThighElev] = dp.seatAngle_deg;
  x[LKnee] = x[RKnee] = 90 + dp.seatAngle_deg;
  x[LSpread] = x[RSpread] = 15;
  // The degrees of freedom that have bounds: the foot's pitch over the ankle's range (skeleton.h:
  // dorsiflexion 20, plantarflexion 50 degrees; E_joint holds its angles against the shank), the spread
  // between thighs parallel and the paper's 30 degrees.
  lower_[LAnkle] = lower_[RAnkle] = -20;
  upper_[LAnkle] = upper_[RAnkle] = 50;
  lower_[LSpread] = lower_[RSpread] = 0;
  upper_[LSpread] = upper_[RSpread] = 15;
  sitBackTargetZ_ = sitBackTarget();
  active_ = all_;
  placeOnSeat(&x);
  raiseThighsToFloor(&x);
  decideLegsOnSeat(&x);
  if (legsOnSeat_) upper_[LSpread] = upper_[RSpread] = 5;
  narrowThighSpread(&x);
  if (!legsOnSeat_) {
    raiseThighsToFloor(&x);  // closing the thighs lowered the body onto the pan
    clearCalvesOfSeatFront(&x);
    // Fig 13 avatar C: the feet reach the floor or hang (kFeetReach_m, kShoeHeel_m), decided on the
    // chair's h_s, the same in every round of the deformation alternation. An avatar without
    // measurements is judged on this pose: its feet within the same allowance of the floor.
    const float ph = avatar_.anthropometry.poplitealHeight_m;
    poseSamples(x);
    feetReach_ = ph > 0 ? ph + kFeetReach_m + kShoeHeel_m >= dp.seatHeight_m : lowestFootY() <= kFeetReach_m + kShoeHeel_m;
  }
  spread0_ = {x[LSpread], x[RSpread]};
  tx0_ = x[Tx];
  // Fig 13 chair III: the trunk inclines to the backrest only when the buttock-popliteal length is at
  // least 0.75 x the seat depth (an avatar without measurements is left to the geometry).
  const float bpl = avatar_.anthropometry.buttockPoplitealLength_m;
  leansToBackrest_ = legsOnSeat_ || bpl <= 0 || dp.seatDepth_m <= 0 || bpl >= kBackrestReachRatio * dp.seatDepth_m;
  r->init.ms = nowMs() - t0;
}

// The fine level again from a previous fit (the paper's alternation with the seat's deformation): its
// degrees of freedom replace the coarse initialisation. On a seat that has since given way the body is
// set down onto it again, straight down: it is otherwise left above the sunk cushion, beyond the
// contact threshold.
void SittingFit::applyWarmStart(FitRun* r) {
  const double t0 = nowMs();
  r->warm = true;
  for (int k = 0; k < kDofCount; ++k) r->x[k] = glm::clamp(options_.warmStart[k], lower_[k], upper_[k]);
  active_ = all_;
  placeOnSeat(&r->x, /*slideBack=*/false);
  // Feet on the floor stay there while the buttocks sink: the thighs turn up about the hips by the depth
  // the soles went below the floor, the knees opening by as much (the shanks keep their slope), so step
  // 2 does not lift the body back out of the seat to free the feet.
  const float thigh = glm::length(rest_[jointIndex(Joint::LKnee)] - rest_[jointIndex(Joint::LHip)]);
  for (int round = 0; round < 3 && !legsOnSeat_; ++round) {
    poseSamples(r->x);
    const float below = -lowestFootY();
    if (below <= 0.001f) break;
    const float turn = std::asin(std::min(0.5f, below / std::max(0.2f, thigh))) / kDeg;
    for (Dof d : {LThighElev, RThighElev, LKnee, RKnee}) r->x[d] += turn;
    placeOnSeat(&r->x, /*slideBack=*/false);
  }
  r->init.ms += nowMs() - t0;
}

// Step 2: body translation. The buttocks (and the thighs' rear) onto the pan and back towards the seat's
// rear: the paper moves the body only, along, off and across the pan, so a body whose calves meet the
// seat's front edge stops there (a short-thighed sitter in a deep seat sits forward, Fig 13 chair III).
void SittingFit::translateBody(FitRun* r, int round) {
  active_ = noArms_;
  poseSamples(r->x);
  // Round 2 keeps round 1's seat contacts (the trunk's turn may have lifted them past the threshold).
  const std::vector<uint32_t> previousSeat = seatCandidates_;
  selectSeatCandidates(active_);
  for (uint32_t i : previousSeat)
    if (std::find(seatCandidates_.begin(), seatCandidates_.end(), i) == seatCandidates_.end()) seatCandidates_.push_back(i);
  float rear = 1e30f;
  for (uint32_t i : active_)
    if (samples_[i].part == BodyPart::Buttocks) rear = std::min(rear, posed_[i].z);
  rearButtocks_.clear();
  for (uint32_t i : active_)
    if (samples_[i].part == BodyPart::Buttocks && posed_[i].z < rear + 0.01f) rearButtocks_.push_back(i);
  sitBack_ = true;
  // A back already on the backrest (round 2) stays on it while the body re-seats.
  if (!r->backContact) backCandidates_.clear();
  // Feet already on the floor stay there while the body slides.
  footCandidates_.clear();
  for (uint32_t i : active_)
    if (samples_[i].part == BodyPart::Feet && posed_[i].y - groundAt(posed_[i]) < options_.contactThreshold_m)
      footCandidates_.push_back(i);
  checkOther_ = true;
  selfCollision_ = false;
  armContact_ = {false, false};
  handsOnThighs_ = {false, false};
  (void)round;
  // Legs lying on the seat slide with the body: their heels lift over the seat as it moves back.
  if (legsOnSeat_) hillClimb(&r->x, {Tx, Ty, Tz, LKnee, RKnee, LThighElev, RThighElev}, &r->translation);
  else hillClimb(&r->x, {Tx, Ty, Tz}, &r->translation);
  sitBack_ = false;
}

float SittingFit::nearestBack(std::vector<uint32_t>* within) {
  const auto& backMap = scene_.parts[int(Compartment::Back)].map;
  float nearest = 1e30f;
  for (uint32_t i : active_) {
    if (samples_[i].part != BodyPart::Back) continue;
    float d;
    if (!backMap.frontDistance(posed_[i], &d)) continue;
    nearest = std::min(nearest, d);
    if (within && d < options_.backReach_m) within->push_back(i);
  }
  return nearest;
}

// The lean beyond the backrest's recline that the deep-seat rule allows (kBackrestReachRatio): enough to
// bridge the gap the back would have at the rule's boundary, `gap` being this sitter's own gap now.
float SittingFit::leanAtRuleBoundary(float gap) const {
  const DesignParameters& dp = scene_.parameters;
  const float bpl = avatar_.anthropometry.buttockPoplitealLength_m;
  if (!(gap < 1e29f)) return 0;
  const float boundaryGap = std::max(0.0f, gap) + std::max(0.0f, bpl - kBackrestReachRatio * dp.seatDepth_m);
  const glm::vec3 pelvis = rest_[jointIndex(Joint::Pelvis)], chest = rest_[jointIndex(Joint::Chest)], neck = rest_[jointIndex(Joint::Neck)];
  const float upperBack = glm::length(chest - pelvis) + 0.5f * glm::length(neck - chest);
  return std::asin(std::min(1.0f, boundaryGap / upperBack)) / kDeg;
}

// Step 3: torso. The trunk turns to the backrest's own recline from the vertical (theta_b - 90 + theta_s,
// design_parameters.h) and, when the deep-seat rule lets it (leansToBackrest_), inclines further until
// the back touches it, at most leanAtRuleBoundary (and kMaxLeanBeyondBackrest_deg) beyond. A back within
// reach then leans onto the backrest, each trunk piece (pelvis->chest, chest->neck) on its own part.
bool SittingFit::turnTrunk(FitRun* r, int round) {
  if (!scene_.hasBack()) return false;
  const DesignParameters& dp = scene_.parameters;
  Params& x = r->x;
  const Params upright = x;
  float nearest = 1e30f;
  if (round == 0 && dp.seatToBackAngle_deg) {
    const float backrestRecline = glm::clamp(*dp.seatToBackAngle_deg - 90 + dp.seatAngle_deg, 0.0f, 40.0f);
    // A warm start leans on from its own recline (the body set down into a seat that gave way has left
    // a reclined backrest's face).
    const float base = r->warm ? x[PelvisPitch] : backrestRecline;
    x[PelvisPitch] = base;
    poseSamples(x);
    const float lean = legsOnSeat_ ? kExtraReclineLegsOnSeat_deg : std::min(kMaxLeanBeyondBackrest_deg, leanAtRuleBoundary(nearestBack(nullptr)));
    const float maxRecline = backrestRecline + lean;
    // A warm start (the seat deformed under the previous pose) leans no further than that pose: the
    // body is set down into the seat that gave way; a backrest's foam giving under the back would
    // otherwise draw the trunk back a little further every round (27 -> 36 degrees over three rounds
    // for the 5th-percentile woman on an office chair fitted to her).
    upper_[PelvisPitch] = r->warm ? base : std::max(maxRecline, base);
    lower_[ChestPitch] = -30;  // the chest piece follows a backrest curving forward at the shoulders,
    upper_[ChestPitch] = 0;    // and reclines no further than the pelvis piece
    const float reach = leansToBackrest_ ? upper_[PelvisPitch] - base : 0.0f;
    for (float extra = 0;; extra = std::min(extra + 2, reach)) {
      x[PelvisPitch] = base + extra;
      poseSamples(x);
      nearest = nearestBack(nullptr);
      if (nearest < options_.contactThreshold_m || extra >= reach) break;
    }
    if (!(nearest < options_.contactThreshold_m)) x[PelvisPitch] = leansToBackrest_ ? base : 0.0f;
  }
  std::vector<uint32_t> back;
  poseSamples(x);
  nearest = nearestBack(&back);
  // Out of the rule's reach the back rests on the backrest only where it already touches it.
  const float reach = leansToBackrest_ ? options_.backReach_m : options_.contactThreshold_m;
  if (!(nearest < reach)) {
    x = upright;
    if (!leansToBackrest_) x[PelvisPitch] = x[ChestPitch] = 0;
    if (r->backContact) {
      // The back reached in an earlier round is out of reach now that the body has re-seated (the
      // calves met the seat's front edge and pushed it forward): the trunk sits upright again.
      x[PelvisPitch] = x[ChestPitch] = 0;
      r->backContact = false;
      backCandidates_.clear();
      r->lostBack = true;
    }
    return false;
  }
  r->backContact = true;
  backCandidates_ = back;
  hillClimb(&x, {PelvisPitch, ChestPitch}, &r->torso);
  return true;
}

// The trunk's last turn rolled the pelvis: settle the buttocks once more with the back held on the
// backrest (the translation of step 2 again, without sliding back).
void SittingFit::settleBody(FitRun* r) {
  active_ = noArms_;
  sitBack_ = false;
  hillClimb(&r->x, {Tx, Ty, Tz}, &r->translation);
}

// Step 4, the legs. Feet that reach the floor (feetReach_) are lowered onto it: every sole point is a
// contact candidate, the knees, thighs, ankles and spread are free. Feet that cannot reach hang (the
// shanks vertical, Fig 13 avatar C), unless a footrest or a rung of the frame lies within their reach:
// then they rest on it (the paper's "the feet contact is the floor" in most cases; a stool's foot ring
// or a footrest carries them otherwise). Legs along a chaise rest their calves and heels on it.
void SittingFit::fitLegs(FitRun* r) {
  Params& x = r->x;
  active_ = legs_;
  poseSamples(x);
  selectSeatCandidates(active_);
  backCandidates_.clear();
  footCandidates_.clear();
  if (legsOnSeat_) {
    for (uint32_t i : active_)
      if (isOneOf(samples_[i].part, {BodyPart::Feet, BodyPart::Legs}) && posed_[i].y - groundAt(posed_[i]) < options_.contactThreshold_m)
        footCandidates_.push_back(i);
    hillClimb(&x, {LKnee, RKnee, LThighElev, RThighElev, LSpread, RSpread}, &r->limbs);
    return;
  }
  if (feetReach_) {
    // Coarse level first: the thighs lowered about the hips (the shanks kept vertical) by the height the
    // soles are above the floor, so the fine level starts at the floor, with 1 degree steps.
    flattenFeet(&x);
    poseSamples(x);
    float gap = 1e30f;
    for (uint32_t i : soles_) gap = std::min(gap, posed_[i].y - groundAt(posed_[i]));
    const float thigh = glm::length(rest_[jointIndex(Joint::LKnee)] - rest_[jointIndex(Joint::LHip)]);
    if (gap > 0 && gap < 1e29f) {
      const float drop = std::asin(std::min(0.5f, gap / std::max(0.2f, thigh))) / kDeg;
      for (Dof d : {LThighElev, RThighElev, LKnee, RKnee}) x[d] -= drop;
    }
    footCandidates_ = soles_;
    hillClimb(&x, {LKnee, RKnee, LThighElev, RThighElev, LAnkle, RAnkle, LSpread, RSpread, kLegPairL, kLegPairR}, &r->limbs,
              kLegsStartStep_deg);
    return;
  }
  restTops_ = restTops();
  if (!restTops_.empty()) restFeetOnRung(r);
  // Hanging feet: only the spread may still give way to the frame.
  footCandidates_.clear();
  if (!feetOnRung_) hillClimb(&x, {LSpread, RSpread}, &r->limbs);
}

// Feet out of the floor's reach onto a rung or footrest (restTops_): the knees flexed (coarse, in 5
// degree steps, the thighs level or sloping down to 10 degrees) until the soles come nearest to a top,
// then the fine level on knees, ankles, thighs and spread (the ball of the foot on a stool's ring, toes
// down, as on a bar stool). Kept only when both feet end on it and clear of the floor; otherwise the feet
// hang as they were, and the trial's iterations count but not its convergence.
void SittingFit::restFeetOnRung(FitRun* r) {
  Params& x = r->x;
  feetOnRung_ = true;
  restingSoles_ = true;
  const Params hanging = x;
  Params best = x;
  double bestE = 1e30;
  for (float thigh : {0.0f, -5.0f, -10.0f})
    for (float k = x[LKnee]; k <= 135; k += 5) {
      Params t = x;
      t[LThighElev] = t[RThighElev] = x[LThighElev] + thigh;
      t[LKnee] = t[RKnee] = k;
      flattenFeet(&t);
      t[LAnkle] = std::min(upper_[LAnkle], t[LAnkle] + 20);  // the toes pointed at the rung
      t[RAnkle] = std::min(upper_[RAnkle], t[RAnkle] + 20);
      const double e = evaluate(t).total();
      if (e < bestE) bestE = e, best = t;
    }
  x = best;
  FitStepReport trial{"limbs"};
  hillClimb(&x, {LKnee, RKnee, LAnkle, RAnkle, LThighElev, RThighElev, LSpread, RSpread, kLegPairL, kLegPairR}, &trial);
  restingSoles_ = false;
  poseSamples(x);
  const float reach2 = options_.contactThreshold_m * options_.contactThreshold_m;
  float floorClearance = 1e30f;
  for (uint32_t i : legs_)
    if (samples_[i].part == BodyPart::Feet) floorClearance = std::min(floorClearance, posed_[i].y);
  r->limbs.iterations += trial.iterations;
  r->limbs.resolvedIterations += trial.resolvedIterations;
  r->limbs.ms += trial.ms;
  if (restDistance2(0) < reach2 && restDistance2(1) < reach2 && floorClearance >= kContactArea_m) {
    r->limbs.converged = r->limbs.converged && trial.converged;
    return;
  }
  feetOnRung_ = false;  // nothing within reach carries them: they hang
  x = hanging;
}

// Each forearm rests on its armrest when the elbow is within armReach_m of the armrest's top line, else
// the hand rests on the thigh, whose upper skin (half to four fifths of the way to the knee, as posed by
// the legs' step) is kept for the hand's contact.
void SittingFit::chooseArmContacts() {
  for (int side = 0; side < 2; ++side) {
    const std::optional<float>& ax = side == 0 ? scene_.leftArmX_m : scene_.rightArmX_m;
    armContact_[side] = false;
    if (scene_.hasArms() && ax && scene_.armTop_m) {
      const glm::vec3 elbow = joints_[jointIndex(sided(Joint::LElbow, side))];
      const float dx = elbow.x - *ax, dy = (elbow.y - forearmRadius_) - *scene_.armTop_m;
      armContact_[side] = std::sqrt(dx * dx + dy * dy) < options_.armReach_m;
    }
    handsOnThighs_[side] = !armContact_[side];
    // The thigh's upper skin from half to four fifths of the way to the knee, as posed by the legs' step.
    const glm::vec3 hip = joints_[jointIndex(sided(Joint::LHip, side))], knee = joints_[jointIndex(sided(Joint::LKnee, side))];
    const glm::vec3 bone = knee - hip;
    thighSkin_[side].clear();
    for (uint32_t i : legs_) {
      if (samples_[i].part != BodyPart::Thighs || samples_[i].side != side) continue;
      const float t = glm::dot(posed_[i] - hip, bone) / glm::dot(bone, bone);
      if (t >= 0.5f && t <= 0.8f && posed_[i].y > (hip + t * bone).y) thighSkin_[side].push_back(posed_[i]);
    }
  }
}

// Step 4, the arms: forearms onto the armrests within reach, otherwise the hands onto the thighs.
void SittingFit::fitArms(FitRun* r) {
  Params& x = r->x;
  active_ = all_;
  poseSamples(x);
  seatCandidates_.clear();
  footCandidates_.clear();
  backCandidates_.clear();
  chooseArmContacts();
  active_ = arms_;
  selfCollision_ = true;
  // Multi-start for the arms (ours): the trunk's lean may have put the hanging arms inside a winged
  // backrest or an armrest, a collision the hill climber cannot leave; each arm starts from the
  // lowest-energy pose of a coarse grid of shoulder flexion, abduction and elbow flexion.
  for (int side = 0; side < 2; ++side) {
    Params best = x;
    double bestE = evaluate(x).total();
    for (float f : {0.0f, 20.0f, 40.0f})
      for (float a : {0.0f, 10.0f, 20.0f, 30.0f})
        for (float el : {60.0f, 90.0f}) {
          Params t = x;
          t[sideDof(LShFlex, side)] = f;
          t[sideDof(LShAbd, side)] = a;
          t[sideDof(LElbow, side)] = el;
          const double e = evaluate(t).total();
          if (e < bestE) bestE = e, best = t;
        }
    x = best;
  }
  const std::vector<int> armDofs = {LShFlex, LShAbd, LElbow, RShFlex, RShAbd, RElbow, kArmPairL, kArmPairR};
  hillClimb(&x, armDofs, &r->limbs);
  // The forearm bone lies on the armrest's line; its skin within the contact threshold of the armrest
  // then settles onto it (the bone's mean radius misjudges a forearm that thickens towards the elbow).
  poseSamples(x);
  const auto& armMap = scene_.parts[int(Compartment::Arm)].map;
  bool any = false;
  for (int side = 0; side < 2; ++side) {
    armCandidates_[side].clear();
    if (!armContact_[side]) continue;
    for (uint32_t i : active_) {
      float d;
      if (samples_[i].side == side && isOneOf(samples_[i].part, {BodyPart::Forearms, BodyPart::Hands}) &&
          armMap.frontDistance(posed_[i], &d) && d < options_.contactThreshold_m && d > -0.02f)
        armCandidates_[side].push_back(i);
    }
    any |= !armCandidates_[side].empty();
  }
  if (any) hillClimb(&x, armDofs, &r->limbs, 1.0f);  // from the first climb's converged pose
}

// The result: the energy with the final contacts, the pose in the seat frame, its angles and flags.
void SittingFit::report(const FitRun& r, FitResult* out) {
  out->steps = {r.init, r.translation};
  if (scene_.hasBack()) out->steps.push_back(r.torso);
  out->steps.push_back(r.limbs);
  active_ = all_;
  poseSamples(r.x);
  selectSeatCandidates(legs_);
  out->energy = evaluate(r.x);
  out->evaluations = evaluations_;
  out->dofs.assign(r.x.begin(), r.x.end());
  const Pose seatPose = buildPose(r.x);
  out->seatFramePose = seatPose;
  for (const auto& s : out->steps) {
    out->iterations += s.iterations;
    out->resolvedIterations += s.resolvedIterations;
  }
  out->converged = std::all_of(out->steps.begin(), out->steps.end(), [](const FitStepReport& s) { return s.converged; });
  out->backOnBackrest = r.backContact;
  out->forearmsOnArmrests = armContact_[0] || armContact_[1];
  out->handsOnThighs = handsOnThighs_[0] && handsOnThighs_[1];
  out->legsOnSeat = legsOnSeat_;
  out->feetReachFloor = feetReach_;
  out->feetOnRung = feetOnRung_;
  out->trunkLeansToBackrest = leansToBackrest_;

  // Angles (pose.h definitions).
  FitAngles& a = out->angles;
  a.lKnee = jointAngleDeg(rest_, seatPose, JointAngle::LKneeFlexion);
  a.rKnee = jointAngleDeg(rest_, seatPose, JointAngle::RKneeFlexion);
  a.lHipFlexion = jointAngleDeg(rest_, seatPose, JointAngle::LHipFlexion);
  a.rHipFlexion = jointAngleDeg(rest_, seatPose, JointAngle::RHipFlexion);
  a.lElbow = jointAngleDeg(rest_, seatPose, JointAngle::LElbowFlexion);
  a.rElbow = jointAngleDeg(rest_, seatPose, JointAngle::RElbowFlexion);
  a.trunkRecline = jointAngleDeg(rest_, seatPose, JointAngle::TrunkRecline);
  JointPositions seatJoints;
  forwardKinematics(rest_, seatPose, &seatJoints, nullptr);
  const glm::vec3 lt = seatJoints[jointIndex(Joint::LKnee)] - seatJoints[jointIndex(Joint::LHip)];
  const glm::vec3 rt = seatJoints[jointIndex(Joint::RKnee)] - seatJoints[jointIndex(Joint::RHip)];
  a.thighSpread = std::acos(glm::clamp(glm::dot(glm::normalize(lt), glm::normalize(rt)), -1.0f, 1.0f)) / kDeg;
}

// The driver: the paper's four steps (Sec 5.2), steps 2-3 repeated (the trunk's turn moves the buttocks).
Status SittingFit::run(FitResult* out) {
  const double t0 = nowMs();
  FitRun r;
  initialisePose(&r);
  if (options_.warmStart.size() == size_t(kDofCount)) applyWarmStart(&r);
  for (int round = 0; round < std::max(1, options_.translationTorsoRounds); ++round) {
    translateBody(&r, round);
    if (!turnTrunk(&r, round)) break;
  }
  if (r.backContact || r.lostBack) settleBody(&r);
  fitLegs(&r);
  fitArms(&r);
  report(r, out);
  out->totalMs = nowMs() - t0;
  return Status::success();
}

// Contacts and penetration of the skinned body (seat frame), the paper's 10 mm receptor distance: per
// vertex which chair parts it touches, then per triangle whose corners all touch, its area.
void measureContacts(const FitScene& scene, const Avatar& avatar, const TriangleMesh& posed, FitResult* out) {
  const auto& seatMap = scene.parts[int(Compartment::Seat)].map;
  const auto& backMap = scene.parts[int(Compartment::Back)].map;
  const auto& armMap = scene.parts[int(Compartment::Arm)].map;
  const auto& footMap = scene.parts[int(Compartment::Footrest)].map;
  const auto& otherBvh = scene.parts[int(Compartment::Other)].bvh;
  const size_t n = posed.positions.size();
  enum Touch : uint8_t { kSeat = 1, kBack = 2, kArm = 4, kFloor = 8 };
  std::vector<uint8_t> touch(n, 0);
  float maxPen = 0, maxTissue = 0;
  const std::vector<glm::vec3> restTops = out->feetOnRung ? restTopsOf(scene) : std::vector<glm::vec3>();
  for (size_t i = 0; i < n; ++i) {
    const glm::vec3& p = posed.positions[i];
    float d;
    if (seatMap.frontDistance(p, &d) && d < kContactArea_m && seatMap.penetration(p) >= 0 && d > -0.06f) touch[i] |= kSeat;
    if (!backMap.empty() && backMap.frontDistance(p, &d) && d < kContactArea_m && d > -0.06f) touch[i] |= kBack;
    if (!armMap.empty() && armMap.frontDistance(p, &d) && d < kContactArea_m && d > -0.06f) touch[i] |= kArm;
    // What carries the feet: the floor, a footrest, or (feet that cannot reach the floor) the top of a
    // rung or footrest within the receptor distance.
    float ground = 0;
    if (!footMap.empty() && footMap.frontDistance(p, &d) && d > -0.05f) ground = std::max(ground, p.y - d);
    if (p.y - ground < kContactArea_m) touch[i] |= kFloor;
    if (avatar.vertexParts[i] == BodyPart::Feet)
      for (const glm::vec3& t : restTops)
        if (glm::dot(p - t, p - t) < kContactArea_m * kContactArea_m) touch[i] |= kFloor;
    float pen = std::max(0.0f, -p.y);
    for (const SurfaceMap* m : {&seatMap, &backMap, &armMap, &footMap})
      if (!m->empty()) pen = std::max(pen, m->penetration(p));
    if (!otherBvh.empty()) pen = std::max(pen, insideDepth(otherBvh, p));
    const float allowance = tissueAllowance(avatar.vertexParts[i]);
    maxTissue = std::max(maxTissue, std::min(pen, allowance));
    maxPen = std::max(maxPen, std::max(0.0f, pen - allowance));
  }
  out->maxPenetration_m = maxPen;
  out->maxTissueCompression_m = maxTissue;
  FitContacts& c = out->contacts;
  for (size_t t = 0; t < posed.triangleCount(); ++t) {
    const uint32_t i0 = posed.indices[3 * t], i1 = posed.indices[3 * t + 1], i2 = posed.indices[3 * t + 2];
    const uint8_t all = touch[i0] & touch[i1] & touch[i2];
    if (!all) continue;
    const BodyPart part = avatar.vertexParts[i0];
    const float area = posed.triangleArea(t);
    if (all & kSeat) {
      if (part == BodyPart::Buttocks) c.buttocksSeat += area;
      else if (part == BodyPart::Thighs) c.thighsSeat += area;
    }
    if ((all & kBack) && (part == BodyPart::Back || part == BodyPart::Waist)) c.backBackrest += area;
    if ((all & kFloor) && part == BodyPart::Feet) c.feetFloor += area;
    if ((all & kArm) && (part == BodyPart::Forearms || part == BodyPart::Hands)) c.forearmsArmrest += area;
  }
  // The feet are supported when they touch the floor, a footrest or a rung; on the footrest when what
  // carries them is above the floor.
  // A rung is a bar a few centimetres wide: a foot resting on it touches it along a line, so there any
  // foot vertex within the receptor distance counts.
  out->feetOnFloor = c.feetFloor > 0;
  out->feetOnFootrest = false;
  if (!footMap.empty() || out->feetOnRung)
    for (size_t i = 0; i < n && !out->feetOnFootrest; ++i)
      if (avatar.vertexParts[i] == BodyPart::Feet && (touch[i] & kFloor) && posed.positions[i].y > 0.02f &&
          (c.feetFloor > 0 || out->feetOnRung))
        out->feetOnFootrest = true;
  if (out->feetOnFootrest) out->feetOnFloor = true;
}

// The seat-frame pose and body into chair world coordinates: the seat frame's yaw joins the root
// rotation (pose.h conventions).
void toChairWorld(const FitScene& scene, const Avatar& avatar, const JointPositions& seatJoints, const TriangleMesh& posed, FitResult* out) {
  const glm::quat R = scene.frame.rotationToWorld();
  out->pose = out->seatFramePose;
  const glm::vec3 restPelvis = avatar.joints[jointIndex(Joint::Pelvis)];
  out->pose.local[jointIndex(Joint::Pelvis)] = R * out->seatFramePose.local[jointIndex(Joint::Pelvis)];
  out->pose.rootTranslation = scene.frame.toWorld(restPelvis + out->seatFramePose.rootTranslation) - restPelvis;
  for (int j = 0; j < kJointCount; ++j) out->joints[j] = scene.frame.toWorld(seatJoints[j]);
  out->posedMesh.indices = posed.indices;
  out->posedMesh.positions.resize(posed.positions.size());
  for (size_t i = 0; i < posed.positions.size(); ++i) out->posedMesh.positions[i] = scene.frame.toWorld(posed.positions[i]);
}

}  // namespace

// ---------------------------------------------------------------------------------------------------
Status fitSittingPose(const ChairAnalysis& chair, const Avatar& avatar, const Skinner* prebuilt, const FitOptions& options,
                      FitResult* out) {
  *out = FitResult();
  const double t0 = nowMs();
  if (avatar.mesh.positions.empty() || avatar.skin.joints.size() != avatar.mesh.positions.size() ||
      avatar.vertexParts.size() != avatar.mesh.positions.size())
    return Status::error(StatusCode::InvalidInput, "the avatar has no skinned, labelled mesh to fit");
  for (const auto& j : avatar.joints)
    if (!std::isfinite(j.x) || !std::isfinite(j.y) || !std::isfinite(j.z))
      return Status::error(StatusCode::InvalidInput, "the avatar's skeleton has non-finite joint positions");
  FitScene scene;
  Status st = buildFitScene(chair, options.seatIndex, FitSceneOptions{}, &scene);
  if (!st.ok()) return st;
  out->sceneMs = nowMs() - t0;
  Skinner own;
  const Skinner* skinner = prebuilt;
  if (!skinner) {
    st = own.build(avatar.mesh, avatar.joints, avatar.skin);
    if (!st.ok()) return st;
    skinner = &own;
  }
  // A chair flagged suspectScale is fitted as it is, and the result says so (FitResult::suspectScale).
  for (const ChairWarning& w : chair.warnings)
    if (w.code == "suspectScale") {
      out->suspectScale = true;
      out->suggestedScale = w.suggestedFactor;
    }
  SittingFit fit(scene, avatar, *skinner, options, realScaleFactor(chair));
  st = fit.run(out);
  if (!st.ok()) return st;

  // Skinning of the whole mesh (the paper's eq. 1 with optimised centres of rotation).
  const double ts = nowMs();
  JointPositions seatJoints;
  JointRotations global;
  forwardKinematics(avatar.joints, out->seatFramePose, &seatJoints, &global);
  TriangleMesh posed;
  posed.indices = avatar.mesh.indices;
  skinner->deform(seatJoints, global, options.skinning, &posed.positions);
  for (const auto& p : posed.positions)
    if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z))
      return Status::error(StatusCode::InvalidInput, "the fitted pose gave a non-finite body (check the avatar's skin weights)");
  out->skinningMs = nowMs() - ts;
  measureContacts(scene, avatar, posed, out);
  toChairWorld(scene, avatar, seatJoints, posed, out);
  out->totalMs = nowMs() - t0;
  return Status::success();
}

const char* fitOptimizerName(FitOptimizer o) {
  return o == FitOptimizer::PatternSearch ? "pattern-search" : "hill-climbing";
}

bool parseFitOptimizer(const std::string& name, FitOptimizer* out) {
  if (name == "hill-climbing") *out = FitOptimizer::HillClimbing;
  else if (name == "pattern-search") *out = FitOptimizer::PatternSearch;
  else return false;
  return true;
}

float meanPerJointPositionError(const JointPositions& a, const JointPositions& b) {
  double s = 0;
  for (int j = 0; j < kJointCount; ++j) s += glm::length(a[j] - b[j]);
  return float(s / kJointCount);
}

}  // namespace chairfit
