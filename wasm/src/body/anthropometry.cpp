// Seated anthropometry from geometry (see anthropometry.h for the definitions and sources).
#include "chairfit/body/anthropometry.h"

#include <algorithm>
#include <cmath>

namespace chairfit {
namespace {

constexpr float kSeatCompression_m = 0.02f;

bool isPart(BodyPart p, std::initializer_list<BodyPart> set) { return std::find(set.begin(), set.end(), p) != set.end(); }

}  // namespace

Pose standardSeatedPose(const JointPositions& rest) {
  Pose pose = restPose();
  JointRotations global;
  // World axes, not the pelvis frame: an avatar stands facing +Z with Y up (avatar.h), and a rest trunk
  // that leans a little back must not tilt the "level" thighs.
  const glm::vec3 forward(0, 0, 1), down(0, -1, 0);
  // Thighs forward and level; the knee hinges bring the shanks back to vertical.
  forwardKinematics(rest, pose, nullptr, &global);
  for (Joint hip : {Joint::LHip, Joint::RHip}) pose.local[jointIndex(hip)] = aimLocalRotation(rest, global, hip, forward);
  // Upper arms straight down (from a T or A rest pose).
  for (Joint sh : {Joint::LShoulder, Joint::RShoulder}) pose.local[jointIndex(sh)] = aimLocalRotation(rest, global, sh, down);
  for (Joint knee : {Joint::LKnee, Joint::RKnee}) pose.local[jointIndex(knee)] = hingeLocalRotation(rest, knee, 90.0f);
  for (Joint elbow : {Joint::LElbow, Joint::RElbow}) pose.local[jointIndex(elbow)] = hingeLocalRotation(rest, elbow, 90.0f);
  return pose;
}

Status measureAvatar(Avatar* avatar, const Skinner* prebuilt) {
  Skinner own;
  const Skinner* skinner = prebuilt;
  if (!skinner) {
    Status s = own.build(avatar->mesh, avatar->joints, avatar->skin);
    if (!s.ok()) return s;
    skinner = &own;
  }
  const Pose pose = standardSeatedPose(avatar->joints);
  JointPositions posedJoints;
  JointRotations global;
  forwardKinematics(avatar->joints, pose, &posedJoints, &global);
  TriangleMesh seated;
  seated.indices = avatar->mesh.indices;
  skinner->deform(posedJoints, global, SkinningMethod::OptimizedCentersOfRotation, &seated.positions);
  const float mass = avatar->anthropometry.mass_kg;
  avatar->anthropometry = measureSeatedBody(seated, posedJoints, avatar->vertexParts);
  avatar->anthropometry.stature_m = standingStature(avatar->mesh);
  avatar->anthropometry.mass_kg = avatar->massGiven ? mass : bodyMassFromVolume(avatar->mesh);
  return Status::success();
}

float standingStature(const TriangleMesh& rest) {
  if (rest.positions.empty()) return 0;
  const Aabb b = boundsOf(rest.positions);
  return b.max.y - b.min.y;
}

float bodyMassFromVolume(const TriangleMesh& m) {
  double v = 0;
  for (size_t t = 0; t < m.triangleCount(); ++t) v += glm::dot(m.vertex(t, 0), glm::cross(m.vertex(t, 1), m.vertex(t, 2)));
  return float(std::fabs(v) / 6.0 * 985.0);
}

Anthropometry measureSeatedBody(const TriangleMesh& seated, const JointPositions& J, const std::vector<BodyPart>& parts) {
  Anthropometry a;
  const auto& P = seated.positions;
  const size_t n = std::min(P.size(), parts.size());
  auto jp = [&](Joint j) { return J[jointIndex(j)]; };
  float floorY = 1e30f, seatY = 1e30f, headTop = -1e30f;
  for (size_t i = 0; i < n; ++i) {
    if (parts[i] == BodyPart::Feet) floorY = std::min(floorY, P[i].y);
    if (isPart(parts[i], {BodyPart::Buttocks, BodyPart::Thighs}) && P[i].z < 0.5f * (jp(Joint::LHip).z + jp(Joint::LKnee).z))
      seatY = std::min(seatY, P[i].y);
    headTop = std::max(headTop, P[i].y);
  }
  // ANSUR measures seated on a hard flat seat, where the buttocks' soft tissue is compressed; this body is
  // unloaded. The seat plane is put kSeatCompression_m above the lowest unloaded point (gluteal tissue
  // under the ischial tuberosities is ~3-5 cm thick and loses ~40-60% of it in sitting: Linder-Ganz et
  // al., J Biomech 40 (2007) 1443-1454).
  seatY += kSeatCompression_m;
  a.sittingHeight_m = headTop - seatY;

  // Per leg: popliteal point (underside of the thigh within 6 cm behind the knee joint), back of the
  // knee (rearmost shank point within 8 cm below the knee joint) and the knee top.
  float ph = 0, bpl = 0, kh = 0, tt = 0;
  int legs = 0;
  float buttockRear = 1e30f;
  for (size_t i = 0; i < n; ++i)
    if (isPart(parts[i], {BodyPart::Buttocks, BodyPart::Thighs, BodyPart::Waist}) && P[i].y < jp(Joint::Pelvis).y + 0.05f)
      buttockRear = std::min(buttockRear, P[i].z);
  for (int side = 0; side < 2; ++side) {
    const glm::vec3 knee = jp(side == 0 ? Joint::LKnee : Joint::RKnee);
    const glm::vec3 hip = jp(side == 0 ? Joint::LHip : Joint::RHip);
    const float halfX = 0.5f * std::fabs(jp(Joint::LHip).x - jp(Joint::RHip).x);
    float under = 1e30f, backOfKnee = 1e30f, top = -1e30f, thighTop = -1e30f;
    for (size_t i = 0; i < n; ++i) {
      const glm::vec3& p = P[i];
      if (std::fabs(p.x - knee.x) > std::max(0.09f, halfX)) continue;
      const bool thigh = parts[i] == BodyPart::Thighs;
      const bool shank = parts[i] == BodyPart::Legs;
      if (thigh && p.z < knee.z - 0.01f && p.z > knee.z - 0.07f) under = std::min(under, p.y);
      if (shank && p.y < knee.y && p.y > knee.y - 0.08f) backOfKnee = std::min(backOfKnee, p.z);
      // Knee top: the suprapatellar point, over the patella, which sits in front of the joint centre.
      if ((thigh || shank) && p.z > knee.z - 0.02f && p.z < knee.z + 0.08f) top = std::max(top, p.y);
      // Thigh clearance: the top of the thigh over its middle third (not the groin, not the knee).
      if (thigh && p.z > hip.z + 0.33f * (knee.z - hip.z) && p.z < hip.z + 0.67f * (knee.z - hip.z)) thighTop = std::max(thighTop, p.y);
    }
    if (under > 1e29f || backOfKnee > 1e29f || top < -1e29f) continue;
    ph += under - floorY;
    bpl += backOfKnee - buttockRear;
    kh += top - floorY;
    tt += thighTop - seatY;
    ++legs;
  }
  if (legs > 0) {
    a.poplitealHeight_m = ph / legs;
    a.buttockPoplitealLength_m = bpl / legs;
    a.kneeHeight_m = kh / legs;
    a.thighThickness_m = tt / legs;
  }

  // Hip breadth: widest lateral extent of hips and thighs between the seat and the hip joints.
  {
    float lo = 1e30f, hi = -1e30f;
    const float hipY = 0.5f * (jp(Joint::LHip).y + jp(Joint::RHip).y);
    for (size_t i = 0; i < n; ++i)
      if (isPart(parts[i], {BodyPart::Buttocks, BodyPart::Thighs, BodyPart::Waist}) && P[i].y <= hipY + 0.03f &&
          P[i].z < jp(Joint::LHip).z + 0.15f) {
        lo = std::min(lo, P[i].x);
        hi = std::max(hi, P[i].x);
      }
    if (hi > lo) a.hipBreadthSitting_m = hi - lo;
  }

  // Elbow rest height: the underside of each elbow (upper arm or forearm within 4 cm of the elbow joint).
  {
    float sum = 0;
    int arms = 0;
    for (Joint e : {Joint::LElbow, Joint::RElbow}) {
      const glm::vec3 elbow = jp(e);
      float low = 1e30f;
      for (size_t i = 0; i < n; ++i)
        if (isPart(parts[i], {BodyPart::UpperArms, BodyPart::Forearms}) && glm::length(P[i] - elbow) < 0.07f)
          low = std::min(low, P[i].y);
      if (low < 1e29f) { sum += low - seatY; ++arms; }
    }
    if (arms) a.sittingElbowHeight_m = sum / arms;
  }

  // Biacromial breadth: lateral extent of the trunk (chest, back, neck; not the upper arms, whose deltoids
  // make the bideltoid breadth) in a band 2-6 cm above the shoulder joints, where the acromia sit.
  {
    const float sy = 0.5f * (jp(Joint::LShoulder).y + jp(Joint::RShoulder).y);
    float lo = 1e30f, hi = -1e30f;
    for (size_t i = 0; i < n; ++i)
      if (isPart(parts[i], {BodyPart::Chest, BodyPart::Back, BodyPart::Neck}) && P[i].y > sy + 0.02f && P[i].y < sy + 0.06f) {
        lo = std::min(lo, P[i].x);
        hi = std::max(hi, P[i].x);
      }
    if (hi > lo) a.shoulderBreadth_m = hi - lo;
  }

  // Lumbar point: on the back's midline between the seat and the chest joint, the most forward point.
  {
    float bestZ = -1e30f, bestY = 0;
    const float chestY = jp(Joint::Chest).y;
    for (size_t i = 0; i < n; ++i)
      if (isPart(parts[i], {BodyPart::Back, BodyPart::Waist}) && std::fabs(P[i].x - jp(Joint::Pelvis).x) < 0.02f &&
          P[i].z < jp(Joint::Pelvis).z && P[i].y > seatY + 0.08f && P[i].y < chestY && P[i].z > bestZ) {
        bestZ = P[i].z;
        bestY = P[i].y;
      }
    if (bestZ > -1e29f) a.lumbarHeight_m = bestY - seatY;
  }
  return a;
}

}  // namespace chairfit
