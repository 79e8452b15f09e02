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
  LShFlex, RShFlex,            // upper arm forward from hanging, degrees
  LShAbd, RShAbd,              // upper arm out from hanging, degrees
  LElbow, RElbow,              // elbow flexion, degrees
  kDofCount
};
using Params = std::array<float, kDofCount>;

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
// How far a sitter leans back beyond the backrest's own recline to reach it: until the trunk-thigh
// angle opens to 135 degrees (hip flexion 45), the relaxed angle at which the lumbar spine is neutral
// (Keegan, J Bone Joint Surg 35-A (1953) 589-603). The paper's sitters "incline greatly" to reach the
// backrest of a deep seat (Sec 5.1, seat-pan depth) and reach it from a buttock-popliteal length of
// 0.75 x the seat depth (Sec 6.3, Fig 13); further than that the lean would strain the lower back.
constexpr float kRelaxedTrunkThighFlexion_deg = 45.0f;
// The lean's search range beyond the backrest's recline: only a bound for the loop (the hips reach 45
// degrees of flexion well within it).
constexpr float kMaxExtraRecline_deg = 40.0f;
// With the legs along a chaise longue's seat the hips open further: up to 20 degrees beyond the back's
// recline (ours; the lying sitter's trunk line, pelvis to neck, runs ~10-15 degrees flatter than a
// reclined back because the rigid trunk keeps its lumbar curve).
constexpr float kExtraReclineLegsOnSeat_deg = 20.0f;
// The ankle's relaxed angle, plantarflexed from the neutral 90 degrees to the shank: 21 degrees (the
// neutral body posture's ankle of 111 +- 7 degrees between foot and shank, NASA-STD-3000 Vol. I Fig.
// 3.3.4.3-1, the posture muscles take when nothing holds the foot).
constexpr float kRelaxedPlantarflexion_deg = 21.0f;
// Contact distance charged to a candidate off its compartment's surface map (the contact threshold of 2
// cm plus the 3 cm a thigh's curve lifts its side off a flat pan).
constexpr float kOffSurface_m = 0.05f;

class SittingFit {
 public:
  SittingFit(const FitScene& scene, const Avatar& avatar, const Skinner& skinner, const FitOptions& options)
      : scene_(scene), avatar_(avatar), options_(options), rest_(avatar.joints) {
    samples_ = sampleBody(avatar, skinner);
    posed_.resize(samples_.size());
    // Limb radii for self-collision and armrest contact: mean distance of a segment's samples to its bone.
    auto meanRadius = [&](BodyPart part, Joint a, Joint b) {
      double s = 0;
      int n = 0;
      for (const auto& smp : samples_) {
        if (smp.part != part) continue;
        const Joint ja = jointAt(int(a) + (smp.side == 1 ? sideOffset(a) : 0));
        const Joint jb = jointAt(int(b) + (smp.side == 1 ? sideOffset(b) : 0));
        s += pointSegmentDistance(smp.rest, rest_[jointIndex(ja)], rest_[jointIndex(jb)]);
        ++n;
      }
      return n ? float(s / n) : 0.05f;
    };
    thighRadius_ = 0.9f * meanRadius(BodyPart::Thighs, Joint::LHip, Joint::LKnee);
    forearmRadius_ = meanRadius(BodyPart::Forearms, Joint::LElbow, Joint::LWrist);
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
  int hillClimb(Params* x, const std::vector<int>& dofs, FitStepReport* report);

  // Step 1 helpers.
  void translateInSeatFrame(Params* x, const glm::vec3& d) const {
    (*x)[Tx] += d.x;
    (*x)[Ty] += glm::dot(d, panNormal_);
    (*x)[Tz] += glm::dot(d, panForward_);
  }
  void placeOnSeat(Params* x, bool slideBack = true);
  float lowestFootY();
  float kneeWidth();

  // Contact queries in the seat frame.
  float groundAt(const glm::vec3& p) const;
  float chairPenetration(const glm::vec3& p, bool withOther) const;
  float otherPenetration(const glm::vec3& p) const;

  const FitScene& scene_;
  const Avatar& avatar_;
  const FitOptions& options_;
  const JointPositions& rest_;
  std::vector<Sample> samples_;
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
  std::array<std::vector<uint32_t>, 2> armCandidates_;  // forearm points near the armrest (step 4's fine level)
  bool checkOther_ = false, selfCollision_ = false;
  bool legsOnSeat_ = false;  // a chaise longue's seat runs on under the shanks: they rest on it
  int evaluations_ = 0;
  std::array<float, kDofCount> lower_, upper_;  // bounds of each degree of freedom
};

// ------------------------------------------------------------------------------------------------
Pose SittingFit::buildPose(const Params& x) const {
  Pose pose = restPose();
  pose.rootTranslation = glm::vec3(x[Tx], 0, 0) + x[Ty] * panNormal_ + x[Tz] * panForward_;
  const glm::vec3 X(1, 0, 0), Y(0, 1, 0);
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
  forwardKinematics(rest_, pose, nullptr, &global);
  // Feet flat as at rest, toes turned out with the thigh; legs lying on a long seat rest on their heels
  // with the ankle at its relaxed angle to the shank instead (a flat sole would stand the foot on its
  // toes and hold the buttocks off the cushion).
  for (int side = 0; side < 2; ++side) {
    const float out = side == 0 ? 1.0f : -1.0f;
    const Joint ankle = sided(Joint::LAnkle, side), knee = sided(Joint::LKnee, side);
    if (legsOnSeat_) {
      pose.local[jointIndex(ankle)] = glm::angleAxis(kRelaxedPlantarflexion_deg * kDeg, X);
      continue;
    }
    const glm::quat foot = glm::angleAxis(out * x[sideDof(LSpread, side)] * kDeg, Y);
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
  const auto& seatMap = scene_.parts[int(Compartment::Seat)].map;
  const auto& backMap = scene_.parts[int(Compartment::Back)].map;
  const auto& armMap = scene_.parts[int(Compartment::Arm)].map;
  double contact = 0;
  // A candidate that has left its compartment (off the seat's edge, past the backrest's side) costs
  // as much as one kOffSurface_m away, so sliding off the seat does not pay.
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
  for (int side = 0; side < 2; ++side) {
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
      // The hand on the top of the thigh, two thirds of the way to the knee.
      const glm::vec3 hip = joints_[jointIndex(sided(Joint::LHip, side))], knee = joints_[jointIndex(sided(Joint::LKnee, side))];
      const glm::vec3 target = glm::mix(hip, knee, 0.65f) + glm::vec3(0, thighRadius_ / 0.9f + 0.02f, 0);
      const glm::vec3 hand = wrist + 0.5f * (wrist - elbow) * 0.35f;
      const glm::vec3 d = hand - target;
      contact += 3.0 * glm::dot(d, d);
    }
  }
  e.contact = kWContact * contact;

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
  e.collision = kWCollision * collision;

  double joint = 0;
  const auto v = jointLimitViolationsDeg(rest_, pose);
  for (float a : v) joint += double(a * kDeg) * (a * kDeg);
  e.joint = kWJoint * joint;
  return e;
}

// Coordinate hill climbing (the paper's solver [49]): try +-step on each degree of freedom in turn, keep
// a move that lowers E; when a sweep keeps nothing, halve the steps; stop when every step is below its
// resolution. A move that lowers E_contact but raises the collision or joint term is an iteration the
// paper re-solves with the whole energy: counted in resolvedIterations.
int SittingFit::hillClimb(Params* x, const std::vector<int>& dofs, FitStepReport* report) {
  const double t0 = nowMs();
  std::vector<float> step(dofs.size()), minStep(dofs.size());
  for (size_t k = 0; k < dofs.size(); ++k) {
    const bool linear = dofs[k] <= Tz;
    step[k] = linear ? 0.02f : 4.0f;
    minStep[k] = linear ? 0.00025f : 0.05f;
  }
  FitEnergyTerms cur = evaluate(*x);
  int it = 0;
  bool converged = false;
  for (; it < options_.maxIterationsPerStep; ++it) {
    bool moved = false;
    const Params sweepStart = *x;
    for (size_t k = 0; k < dofs.size(); ++k) {
      if (step[k] < minStep[k]) continue;
      for (float dir : {1.0f, -1.0f}) {
        Params trial = *x;
        trial[dofs[k]] = glm::clamp(trial[dofs[k]] + dir * step[k], lower_[dofs[k]], upper_[dofs[k]]);
        if (trial[dofs[k]] == (*x)[dofs[k]]) continue;
        const FitEnergyTerms e = evaluate(trial);
        if (e.contact < cur.contact && e.collision + e.joint > cur.collision + cur.joint + 1e-12) ++report->resolvedIterations;
        if (e.total() < cur.total() - 1e-12) {
          *x = trial;
          cur = e;
          moved = true;
          break;
        }
      }
    }
    if (moved && options_.optimizer == FitOptimizer::PatternSearch) {
      // Hooke-Jeeves pattern move: on along the sweep's displacement (doubling) while it lowers E.
      Params dir{};
      for (int k = 0; k < kDofCount; ++k) dir[k] = (*x)[k] - sweepStart[k];
      for (float scale = 1; scale <= 8; scale *= 2) {
        Params trial = *x;
        for (int d : dofs) trial[d] = glm::clamp(trial[d] + scale * dir[d], lower_[d], upper_[d]);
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
void SittingFit::placeOnSeat(Params* x, bool slideBack) {
  // Buttocks down onto the seat pan at its rear (the SRP) and, with a backrest, against it.
  const auto& seatMap = scene_.parts[int(Compartment::Seat)].map;
  for (int round = 0; round < 3; ++round) {
    poseSamples(*x);
    float lift = -1e30f, rear = 1e30f;
    for (uint32_t i : active_) {
      const Sample& s = samples_[i];
      if (!isOneOf(s.part, {BodyPart::Buttocks, BodyPart::Thighs})) continue;
      float d;
      if (seatMap.frontDistance(posed_[i], &d)) lift = std::max(lift, -d - kButtockCompression_m);
      if (s.part == BodyPart::Buttocks) rear = std::min(rear, posed_[i].z);
    }
    if (lift > -1e29f) translateInSeatFrame(x, glm::vec3(0, lift, 0));
    if (slideBack && rear < 1e29f) translateInSeatFrame(x, glm::vec3(0, 0, sitBackTargetZ_ - rear));
  }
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

Status SittingFit::run(FitResult* out) {
  const double tStart = nowMs();
  const DesignParameters& dp = scene_.parameters;
  const auto& seatMap = scene_.parts[int(Compartment::Seat)].map;
  const auto& backMap = scene_.parts[int(Compartment::Back)].map;
  std::vector<uint32_t> all(samples_.size());
  for (uint32_t i = 0; i < all.size(); ++i) all[i] = i;
  auto select = [&](std::initializer_list<BodyPart> parts) {
    std::vector<uint32_t> v;
    for (uint32_t i = 0; i < samples_.size(); ++i)
      if (isOneOf(samples_[i].part, parts)) v.push_back(i);
    return v;
  };
  const std::vector<uint32_t> noArms = select({BodyPart::Head, BodyPart::Neck, BodyPart::Chest, BodyPart::Back, BodyPart::Waist,
                                               BodyPart::Buttocks, BodyPart::Thighs, BodyPart::Legs, BodyPart::Feet});
  const std::vector<uint32_t> legs = select({BodyPart::Buttocks, BodyPart::Thighs, BodyPart::Legs, BodyPart::Feet});
  const std::vector<uint32_t> arms = select({BodyPart::UpperArms, BodyPart::Forearms, BodyPart::Hands});

  // ---- Step 1: pose initialisation (coarse level) -----------------------------------------------
  FitStepReport init{"initialisation"};
  const double t1 = nowMs();
  Params x{};
  x[LKnee] = x[RKnee] = 90;
  x[LElbow] = x[RElbow] = 90;
  // Thighs parallel to the seat pan (theta_s: + front higher).
  x[LThighElev] = x[RThighElev] = dp.seatAngle_deg;
  x[LKnee] = x[RKnee] = 90 + dp.seatAngle_deg;  // shanks hanging vertically
  x[LSpread] = x[RSpread] = 15;                 // theta_thigh = 30 degrees between the thighs
  // Sitting back (step 2's target for the rearmost buttocks): the backrest's face at its lowest point
  // above the seat when it is behind the seat's rear edge (a gap between pan and back, as on most
  // office chairs: the buttocks' soft tissue overhangs the pan's rear edge into it; at most 12 cm,
  // about the buttocks' depth behind the ischial tuberosities), else the SRP.
  sitBackTargetZ_ = 0;
  if (scene_.hasBack()) {
    for (float y = scene_.srpHeight_m; y < scene_.srpHeight_m + 0.4f; y += 0.01f) {
      const SurfaceSample b = backMap.at(0.0f, y);
      if (!b.valid) continue;
      sitBackTargetZ_ = glm::clamp(b.front, -0.12f, 0.0f);
      break;
    }
  }
  active_ = all;
  placeOnSeat(&x);
  // Knees above the seat (h_knee > h_s): raise the thighs about the hips by the height the feet are
  // below the floor (the paper's |h_knee - h_s| lift of p_knee - J_hip), shanks still vertical.
  auto feetToFloor = [&] {
    for (int round = 0; round < 5; ++round) {
      poseSamples(x);
      const float below = -lowestFootY();
      if (below <= 0.002f) break;
      const float thigh = glm::length(rest_[jointIndex(Joint::LKnee)] - rest_[jointIndex(Joint::LHip)]);
      const float s0 = std::sin(x[LThighElev] * kDeg);
      const float e = std::asin(std::min(0.85f, s0 + below / std::max(0.2f, thigh))) / kDeg;
      x[LThighElev] = x[RThighElev] = e;
      x[LKnee] = x[RKnee] = 90 + e;
      placeOnSeat(&x);
    }
  };
  feetToFloor();
  // A seat that runs on beyond the knees by more than a shank (knee to ankle: a chaise longue, a daybed) carries
  // the legs: knees nearly straight, shanks and heels on the seat (ours; the paper's chairs end at the knee).
  {
    poseSamples(x);
    const float kneeZ = 0.5f * (joints_[jointIndex(Joint::LKnee)].z + joints_[jointIndex(Joint::RKnee)].z);
    const float shank = glm::length(rest_[jointIndex(Joint::LAnkle)] - rest_[jointIndex(Joint::LKnee)]);
    if (scene_.seatFrontZ_m - kneeZ > shank) {
      legsOnSeat_ = true;
      x[LKnee] = x[RKnee] = 10;
      placeOnSeat(&x);
      // The thighs lifted until the calves and heels rest on the seat instead of sinking into it.
      for (float e = dp.seatAngle_deg; e <= dp.seatAngle_deg + 15; e += 0.5f) {
        x[LThighElev] = x[RThighElev] = e;
        poseSamples(x);
        float deepest = 0;
        for (uint32_t i : active_)
          if (isOneOf(samples_[i].part, {BodyPart::Legs, BodyPart::Feet}))
            deepest = std::max(deepest, seatMap.penetration(posed_[i]) - tissueAllowance(samples_[i].part));
        if (deepest < 0.003f) break;
      }
      placeOnSeat(&x);
    }
  }
  // Knees stay flexed 70 degrees or more (the feet under or just ahead of the knees: sitting, not
  // lounging) unless the legs lie on the seat.
  if (!legsOnSeat_) lower_[LKnee] = lower_[RKnee] = 70;
  // Thigh spread: reduced until the knees fit on the seat pan / between the armrests, and (ours) the
  // shanks and feet clear the chair's own legs and frame, which a wide stance would straddle.
  auto legsInFrame = [&] {
    if (scene_.parts[int(Compartment::Other)].bvh.empty()) return false;
    for (uint32_t i : active_)
      if (isOneOf(samples_[i].part, {BodyPart::Legs, BodyPart::Feet}) && otherPenetration(posed_[i]) > 0.003f) return true;
    return false;
  };
  // A frame the legs meet at every spread (a front rail under a deep seat) is left to steps 2 and 4.
  float kneesFit = -1, legsClear = -1;
  for (float s = 15; s >= 0 && legsClear < 0; s -= 1) {
    x[LSpread] = x[RSpread] = s;
    poseSamples(x);
    if (kneeWidth() > 2 * scene_.seatHalfWidth_m) continue;
    if (kneesFit < 0) kneesFit = s;
    if (!legsInFrame()) legsClear = s;
  }
  x[LSpread] = x[RSpread] = legsClear >= 0 ? legsClear : kneesFit >= 0 ? kneesFit : 0.0f;
  placeOnSeat(&x);
  // Closing the thighs lowers the body onto the pan: the feet are brought back onto the floor.
  if (!legsOnSeat_) feetToFloor();
  // Thighs shorter than the seat is deep put the hanging calves through its front: the body starts as
  // far forward along the pan as they need to clear it (the short-thighed sitter of Fig 13, who sits
  // forward; step 2 then slides back as far as the calves allow). The seat map's penetration is the
  // depth below the pan's top, which does not lessen towards its front face, so the hill climber could
  // not find this way out by itself.
  if (!legsOnSeat_) {
    for (int k = 0; k < 40; ++k) {
      poseSamples(x);
      float deepest = 0;
      for (uint32_t i : active_)
        if (samples_[i].part == BodyPart::Legs)
          deepest = std::max(deepest, seatMap.penetration(posed_[i]) - tissueAllowance(BodyPart::Legs));
      if (deepest < 0.003f) break;
      x[Tz] += 0.01f;
      placeOnSeat(&x, /*slideBack=*/false);
    }
  }
  // The fine level again from a previous fit (the paper's alternation with the seat's deformation):
  // its degrees of freedom replace the coarse initialisation.
  const bool warm = options_.warmStart.size() == size_t(kDofCount);
  if (warm) {
    for (int k = 0; k < kDofCount; ++k) x[k] = glm::clamp(options_.warmStart[k], lower_[k], upper_[k]);
    // On a seat that has since given way (the deformation alternation) the body is set down onto it
    // again, straight down: it is otherwise left above the sunk cushion, beyond the contact threshold.
    placeOnSeat(&x, /*slideBack=*/false);
  }
  init.ms = nowMs() - t1;
  out->steps.push_back(init);

  // ---- Steps 2-3: body translation and torso, repeated (the trunk's turn moves the buttocks) -----
  FitStepReport translation{"translation"}, torso{"torso"};
  bool backContact = false, lostBack = false;
  for (int round = 0; round < std::max(1, options_.translationTorsoRounds); ++round) {
    // Step 2: buttocks (and the thighs' rear) onto the pan, back towards the seat's rear.
    active_ = noArms;
    poseSamples(x);
    // Round 2 keeps round 1's seat contacts (the trunk's turn may have lifted them past the threshold).
    const std::vector<uint32_t> previousSeat = seatCandidates_;
    seatCandidates_.clear();
    rearButtocks_.clear();
    float rear = 1e30f;
    for (uint32_t i : active_) {
      const Sample& s = samples_[i];
      if (!isOneOf(s.part, {BodyPart::Buttocks, BodyPart::Thighs})) continue;
      float d;
      if (seatMap.frontDistance(posed_[i], &d) && d < options_.contactThreshold_m) seatCandidates_.push_back(i);
      if (s.part == BodyPart::Buttocks) rear = std::min(rear, posed_[i].z);
    }
    for (uint32_t i : previousSeat)
      if (std::find(seatCandidates_.begin(), seatCandidates_.end(), i) == seatCandidates_.end()) seatCandidates_.push_back(i);
    for (uint32_t i : active_)
      if (samples_[i].part == BodyPart::Buttocks && posed_[i].z < rear + 0.01f) rearButtocks_.push_back(i);
    sitBack_ = true;
    // A back already on the backrest (round 2) stays on it while the body re-seats.
    if (!backContact) backCandidates_.clear();
    // Feet already on the floor stay there while the body slides (ours: otherwise the shanks' swing that
    // clears the calves would lift them).
    footCandidates_.clear();
    for (uint32_t i : active_)
      if (samples_[i].part == BodyPart::Feet && posed_[i].y - groundAt(posed_[i]) < options_.contactThreshold_m)
        footCandidates_.push_back(i);
    checkOther_ = true;
    selfCollision_ = false;
    armContact_ = {false, false};
    handsOnThighs_ = {false, false};
    // The shanks may swing up to 20 degrees forward as the body slides back, so the calves clear the
    // seat's front edge (ours: the paper's step 2 moves the body only, which leaves anyone whose calves
    // reach the front edge short of the backrest).
    const std::array<float, kDofCount> lowerBefore = lower_, upperBefore = upper_;
    for (Dof k : {LKnee, RKnee}) {
      lower_[k] = std::max(lower_[k], x[k] - 20);
      upper_[k] = x[k];
    }
    // Legs lying on the seat slide with the body: their heels lift over the seat as it moves back.
    if (legsOnSeat_) hillClimb(&x, {Ty, Tz, LKnee, RKnee, LThighElev, RThighElev}, &translation);
    else hillClimb(&x, {Ty, Tz, LKnee, RKnee}, &translation);
    lower_ = lowerBefore;
    upper_ = upperBefore;
    sitBack_ = false;

    // Step 3: the back within reach of the backrest leans onto it, each trunk piece on its own part.
    // Reach is judged with the trunk turned to the backrest's own recline from the vertical
    // (theta_b - 90 + theta_s, design_parameters.h), so a reclined backrest reclines the trunk.
    if (!scene_.hasBack()) break;
    const Params upright = x;
    auto nearestBack = [&](std::vector<uint32_t>* within) {
      poseSamples(x);
      float nearest = 1e30f;
      for (uint32_t i : active_) {
        if (samples_[i].part != BodyPart::Back) continue;
        float d;
        if (!backMap.frontDistance(posed_[i], &d)) continue;
        nearest = std::min(nearest, d);
        if (within && d < options_.backReach_m) within->push_back(i);
      }
      return nearest;
    };
    float nearest = 1e30f;
    if (round == 0 && dp.seatToBackAngle_deg) {
      // Lean back to the backrest's angle, and on until the back touches it while the hips stay
      // within their relaxed opening (kRelaxedTrunkThighFlexion_deg). A warm start leans on from its
      // own recline (the body set down into a seat that gave way has left a reclined backrest's face).
      const float backrestRecline = glm::clamp(*dp.seatToBackAngle_deg - 90 + dp.seatAngle_deg, 0.0f, 40.0f);
      const float base = warm ? x[PelvisPitch] : backrestRecline;
      // Legs lying on a long seat (a chaise longue) leave the hips free to open: the trunk lies back
      // further, onto the backrest, rather than sit in an L.
      float extraMax = kExtraReclineLegsOnSeat_deg;
      if (!legsOnSeat_) {
        // The pelvis pitch at which the hips reach their relaxed opening bounds the lean and step 3's
        // climb onto the backrest (a backrest reclined further than that still carries the trunk).
        Params probe = x;
        float cap = base;
        for (float p = base + 1; p <= backrestRecline + kMaxExtraRecline_deg; p += 1) {
          probe[PelvisPitch] = p;
          const Pose pose = buildPose(probe);
          const float hip = 0.5f * (jointAngleDeg(rest_, pose, JointAngle::LHipFlexion) + jointAngleDeg(rest_, pose, JointAngle::RHipFlexion));
          if (hip < kRelaxedTrunkThighFlexion_deg) break;
          cap = p;
        }
        upper_[PelvisPitch] = std::max(cap, base);
        extraMax = cap - base;
      }
      for (float extra = 0; extra <= extraMax; extra += 2) {
        x[PelvisPitch] = base + extra;
        nearest = nearestBack(nullptr);
        if (nearest < options_.contactThreshold_m) break;
      }
      if (!(nearest < options_.contactThreshold_m)) x[PelvisPitch] = base;
    }
    std::vector<uint32_t> back;
    nearest = nearestBack(&back);
    if (!(nearest < options_.backReach_m)) {
      x = upright;
      if (backContact) {
        // The back reached in an earlier round is out of reach now that the body has re-seated (the
        // calves met the seat's front edge and pushed it forward): the trunk sits upright again.
        x[PelvisPitch] = x[ChestPitch] = 0;
        backContact = false;
        backCandidates_.clear();
        lostBack = true;
      }
      break;
    }
    backContact = true;
    backCandidates_ = back;
    hillClimb(&x, {PelvisPitch, ChestPitch}, &torso);
  }
  // The trunk's last turn rolled the pelvis: settle the buttocks once more with the back held on the
  // backrest (the translation of step 2 again, without sliding back).
  if (backContact || lostBack) {
    active_ = noArms;
    sitBack_ = false;
    hillClimb(&x, {Ty, Tz}, &translation);
  }
  out->steps.push_back(translation);
  if (scene_.hasBack()) out->steps.push_back(torso);

  // ---- Step 4: limbs --------------------------------------------------------------------------
  FitStepReport limbs{"limbs"};
  active_ = legs;
  poseSamples(x);
  seatCandidates_.clear();
  backCandidates_.clear();
  footCandidates_.clear();
  for (uint32_t i : active_) {
    const Sample& s = samples_[i];
    float d;
    if (isOneOf(s.part, {BodyPart::Buttocks, BodyPart::Thighs}) && seatMap.frontDistance(posed_[i], &d) &&
        d < options_.contactThreshold_m)
      seatCandidates_.push_back(i);
    if ((s.part == BodyPart::Feet || (legsOnSeat_ && s.part == BodyPart::Legs)) &&
        posed_[i].y - groundAt(posed_[i]) < options_.contactThreshold_m)
      footCandidates_.push_back(i);
  }
  hillClimb(&x, {LKnee, RKnee, LThighElev, RThighElev}, &limbs);
  // Arms: forearms onto the armrests within reach, otherwise the hands onto the thighs.
  active_ = all;
  poseSamples(x);
  seatCandidates_.clear();
  footCandidates_.clear();
  backCandidates_.clear();
  for (int side = 0; side < 2; ++side) {
    const std::optional<float>& ax = side == 0 ? scene_.leftArmX_m : scene_.rightArmX_m;
    armContact_[side] = false;
    if (scene_.hasArms() && ax && scene_.armTop_m) {
      const glm::vec3 elbow = joints_[jointIndex(sided(Joint::LElbow, side))];
      const float dx = elbow.x - *ax, dy = (elbow.y - forearmRadius_) - *scene_.armTop_m;
      armContact_[side] = std::sqrt(dx * dx + dy * dy) < options_.armReach_m;
    }
    handsOnThighs_[side] = !armContact_[side];
  }
  active_ = arms;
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
  hillClimb(&x, {LShFlex, LShAbd, LElbow, RShFlex, RShAbd, RElbow}, &limbs);
  // The forearm bone lies on the armrest's line; its skin within the contact threshold of the armrest
  // then settles onto it (the bone's mean radius misjudges a forearm that thickens towards the elbow).
  {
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
    if (any) hillClimb(&x, {LShFlex, LShAbd, LElbow, RShFlex, RShAbd, RElbow}, &limbs);
  }
  out->steps.push_back(limbs);

  // ---- Result: skin the whole body, measure it -------------------------------------------------
  active_ = all;
  seatCandidates_.clear();
  for (uint32_t i : legs) {
    float d;
    if (isOneOf(samples_[i].part, {BodyPart::Buttocks, BodyPart::Thighs}) && seatMap.frontDistance(posed_[i], &d) &&
        d < options_.contactThreshold_m)
      seatCandidates_.push_back(i);
  }
  out->energy = evaluate(x);
  out->evaluations = evaluations_;
  out->dofs.assign(x.begin(), x.end());
  const Pose seatPose = buildPose(x);
  out->seatFramePose = seatPose;
  for (const auto& s : out->steps) {
    out->iterations += s.iterations;
    out->resolvedIterations += s.resolvedIterations;
  }
  out->converged = std::all_of(out->steps.begin(), out->steps.end(), [](const FitStepReport& s) { return s.converged; });
  out->backOnBackrest = backContact;
  out->forearmsOnArmrests = armContact_[0] || armContact_[1];
  out->handsOnThighs = handsOnThighs_[0] && handsOnThighs_[1];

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
  {
    const glm::vec3 lt = seatJoints[jointIndex(Joint::LKnee)] - seatJoints[jointIndex(Joint::LHip)];
    const glm::vec3 rt = seatJoints[jointIndex(Joint::RKnee)] - seatJoints[jointIndex(Joint::RHip)];
    a.thighSpread = std::acos(glm::clamp(glm::dot(glm::normalize(lt), glm::normalize(rt)), -1.0f, 1.0f)) / kDeg;
  }
  out->totalMs = nowMs() - tStart;
  return Status::success();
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
  SittingFit fit(scene, avatar, *skinner, options);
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

  // Contacts and penetration on the skinned mesh, seat frame.
  {
    const auto& seatMap = scene.parts[int(Compartment::Seat)].map;
    const auto& backMap = scene.parts[int(Compartment::Back)].map;
    const auto& armMap = scene.parts[int(Compartment::Arm)].map;
    const auto& footMap = scene.parts[int(Compartment::Footrest)].map;
    const size_t n = posed.positions.size();
    enum Touch : uint8_t { kSeat = 1, kBack = 2, kArm = 4, kFloor = 8 };
    std::vector<uint8_t> touch(n, 0);
    float maxPen = 0, maxTissue = 0;
    const auto& otherBvh = scene.parts[int(Compartment::Other)].bvh;
    for (size_t i = 0; i < n; ++i) {
      const glm::vec3& p = posed.positions[i];
      float d;
      if (seatMap.frontDistance(p, &d) && d < kContactArea_m && seatMap.penetration(p) >= 0 && d > -0.06f) touch[i] |= kSeat;
      if (!backMap.empty() && backMap.frontDistance(p, &d) && d < kContactArea_m && d > -0.06f) touch[i] |= kBack;
      if (!armMap.empty() && armMap.frontDistance(p, &d) && d < kContactArea_m && d > -0.06f) touch[i] |= kArm;
      float ground = 0;
      if (!footMap.empty() && footMap.frontDistance(p, &d) && d > -0.05f) ground = std::max(ground, p.y - d);
      if (p.y - ground < kContactArea_m) touch[i] |= kFloor;
      float pen = std::max(0.0f, -p.y);
      for (const SurfaceMap* m : {&seatMap, &backMap, &armMap, &footMap})
        if (!m->empty()) pen = std::max(pen, m->penetration(p));
      if (!otherBvh.empty()) pen = std::max(pen, insideDepth(otherBvh, p));
      const float allowance = tissueAllowance(avatar.vertexParts[i]);
      maxTissue = std::max(maxTissue, std::min(pen, allowance));
      pen = std::max(0.0f, pen - allowance);
      maxPen = std::max(maxPen, pen);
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
    out->feetOnFloor = c.feetFloor > 0;
    out->feetOnFootrest = false;
    if (!footMap.empty() && c.feetFloor > 0) {
      for (size_t i = 0; i < n && !out->feetOnFootrest; ++i)
        if (avatar.vertexParts[i] == BodyPart::Feet && (touch[i] & kFloor) && posed.positions[i].y > 0.02f) out->feetOnFootrest = true;
    }
  }

  // Into chair world coordinates: the seat frame's yaw joins the root rotation (pose.h conventions).
  const glm::quat R = scene.frame.rotationToWorld();
  out->pose = out->seatFramePose;
  const glm::vec3 restPelvis = avatar.joints[jointIndex(Joint::Pelvis)];
  out->pose.local[jointIndex(Joint::Pelvis)] = R * out->seatFramePose.local[jointIndex(Joint::Pelvis)];
  out->pose.rootTranslation = scene.frame.toWorld(restPelvis + out->seatFramePose.rootTranslation) - restPelvis;
  for (int j = 0; j < kJointCount; ++j) out->joints[j] = scene.frame.toWorld(seatJoints[j]);
  out->posedMesh.indices = posed.indices;
  out->posedMesh.positions.resize(posed.positions.size());
  for (size_t i = 0; i < posed.positions.size(); ++i) out->posedMesh.positions[i] = scene.frame.toWorld(posed.positions[i]);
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
