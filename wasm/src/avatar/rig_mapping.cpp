// Rig mapping (rig_mapping.h): source bone names or geometry -> the 18 joints of Mao et al. 2021, Sec 4.2.
// Name tables: Mixamo / Ready Player Me (mixamo.com skeleton), MPFB2 game_engine rig (rigs/standard/
// rig.game_engine.json) and the Unreal mannequin, VRM 0.x / 1.0 humanoid bone names (vrm-c/vrm-specification,
// humanoid.md), the Khronos glTF sample models CesiumMan and RiggedFigure, and a token matcher for the
// usual generic spellings (Unity humanoid, VRoid J_Bip_*, 3ds Max Biped, Blender .L/.R, Character Creator).
#include "chairfit/avatar/rig_mapping.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <set>

namespace chairfit {
namespace {

std::string lower(const std::string& s) {
  std::string out(s);
  for (char& c : out) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return out;
}

// The part after a namespace ("mixamorig:Hips" -> "Hips", "Armature|Hips" -> "Hips").
std::string stripNamespace(const std::string& s) {
  const size_t p = s.find_last_of(":|");
  return p == std::string::npos ? s : s.substr(p + 1);
}

// Word tokens: split at non-alphanumerics, camelCase (lower->Upper, end of an ALLCAPS run) and
// letter<->digit changes; lower case.
std::vector<std::string> wordTokens(const std::string& name) {
  std::vector<std::string> out;
  std::string cur;
  auto flush = [&] {
    if (!cur.empty()) out.push_back(cur);
    cur.clear();
  };
  for (size_t i = 0; i < name.size(); ++i) {
    const unsigned char ch = static_cast<unsigned char>(name[i]);
    if (!std::isalnum(ch)) { flush(); continue; }
    if (!cur.empty()) {
      const unsigned char prev = static_cast<unsigned char>(name[i - 1]);
      const bool digitChange = std::isdigit(ch) != std::isdigit(prev);
      const bool nextLower = i + 1 < name.size() && std::islower(static_cast<unsigned char>(name[i + 1]));
      const bool camel = std::isupper(ch) && (std::islower(prev) || (std::isupper(prev) && nextLower));
      if (digitChange || camel) flush();
    }
    cur.push_back(static_cast<char>(std::tolower(ch)));
  }
  flush();
  return out;
}

bool allDigits(const std::string& s) {
  return !s.empty() && std::all_of(s.begin(), s.end(), [](unsigned char c) { return std::isdigit(c); });
}

// Trailing number of a name ("spine_02" -> 2, "Spine" -> 0).
int trailingNumber(const std::string& s) {
  size_t i = s.size();
  while (i > 0 && std::isdigit(static_cast<unsigned char>(s[i - 1]))) --i;
  if (i == s.size() || s.size() - i > 6) return 0;
  return std::atoi(s.c_str() + i);
}

// "mixamorig:", "mixamorig1:", "mixamorig_", "mixamorig12" at the start: removed. Returns true when present.
bool stripMixamoPrefix(std::string* s) {
  const std::string l = lower(*s);
  if (l.rfind("mixamorig", 0) != 0) return false;
  size_t i = 9;
  while (i < l.size() && std::isdigit(static_cast<unsigned char>(l[i]))) ++i;
  if (i < l.size() && (l[i] == ':' || l[i] == '_')) ++i;
  *s = s->substr(i);
  return true;
}

BoneName make(BoneRole role, int side = 0, int index = 0) { return BoneName{role, side, index}; }

BoneName parseMixamo(std::string name) {
  stripMixamoPrefix(&name);
  name = lower(stripNamespace(name));
  int side = 0;
  if (name.rfind("left", 0) == 0) { side = -1; name = name.substr(4); }
  else if (name.rfind("right", 0) == 0) { side = 1; name = name.substr(5); }
  struct Entry { const char* name; BoneRole role; bool sided; };
  static const Entry kTable[] = {
      {"hips", BoneRole::Pelvis, false},  {"spine", BoneRole::Spine, false},   {"spine1", BoneRole::Spine, false},
      {"spine2", BoneRole::Spine, false}, {"spine3", BoneRole::Spine, false},  {"neck", BoneRole::Neck, false},
      {"neck1", BoneRole::Neck, false},   {"head", BoneRole::Head, false},     {"shoulder", BoneRole::Clavicle, true},
      {"arm", BoneRole::UpperArm, true},  {"forearm", BoneRole::Forearm, true}, {"hand", BoneRole::Hand, true},
      {"upleg", BoneRole::Thigh, true},   {"leg", BoneRole::Shin, true},       {"foot", BoneRole::Foot, true},
      {"toebase", BoneRole::Toe, true},
  };
  for (const auto& e : kTable)
    if (name == e.name && e.sided == (side != 0)) return make(e.role, side, trailingNumber(name));
  return {};
}

BoneName parseGameEngine(const std::string& raw) {
  std::string name = lower(stripNamespace(raw));
  int side = 0;
  if (name.size() > 2 && name[name.size() - 2] == '_' && (name.back() == 'l' || name.back() == 'r')) {
    side = name.back() == 'l' ? -1 : 1;
    name.resize(name.size() - 2);
  }
  if (side == 0) {
    if (name == "pelvis") return make(BoneRole::Pelvis);
    if (name == "head") return make(BoneRole::Head);
    for (const char* base : {"spine_", "neck_"}) {
      const std::string b(base);
      if (name.size() == b.size() + 2 && name.compare(0, b.size(), b) == 0 && allDigits(name.substr(b.size())))
        return make(b == "spine_" ? BoneRole::Spine : BoneRole::Neck, 0, std::atoi(name.c_str() + b.size()));
    }
    return {};
  }
  struct Entry { const char* name; BoneRole role; };
  static const Entry kTable[] = {{"clavicle", BoneRole::Clavicle}, {"upperarm", BoneRole::UpperArm}, {"lowerarm", BoneRole::Forearm},
                                 {"hand", BoneRole::Hand},         {"thigh", BoneRole::Thigh},       {"calf", BoneRole::Shin},
                                 {"foot", BoneRole::Foot},         {"ball", BoneRole::Toe}};
  for (const auto& e : kTable)
    if (name == e.name) return make(e.role, side);
  return {};
}

// CesiumMan: Skeleton_torso_joint_1, torso_joint_3, Skeleton_arm_joint_L__4_, Skeleton_arm_joint_R__2_,
// leg_joint_L_5, Skeleton_neck_joint_2; RiggedFigure: the same without "Skeleton_" and with arm_joint_L_1.
BoneName parseKhronos(const std::string& raw) {
  std::string name = lower(stripNamespace(raw));
  if (name.rfind("skeleton_", 0) == 0) name = name.substr(9);
  for (const char* part : {"torso", "neck", "arm", "leg"}) {
    const std::string prefix = std::string(part) + "_joint";
    if (name.rfind(prefix, 0) != 0) continue;
    std::string rest = name.substr(prefix.size());  // "_1", "_l__4_", "_r", "_l_5"
    int side = 0;
    if (rest.size() >= 2 && rest[0] == '_' && (rest[1] == 'l' || rest[1] == 'r') && (rest.size() == 2 || rest[2] == '_')) {
      side = rest[1] == 'l' ? -1 : 1;
      rest = rest.substr(2);
    }
    int index = 0;
    for (char c : rest) {
      if (std::isdigit(static_cast<unsigned char>(c))) index = index * 10 + (c - '0');
      else if (c != '_') return {};
    }
    const std::string p(part);
    if (p == "torso") return side ? BoneName{} : make(index <= 1 ? BoneRole::Pelvis : BoneRole::Spine, 0, index);
    if (p == "neck") return side ? BoneName{} : make(BoneRole::NeckChain, 0, index);
    if (side == 0) return {};
    return make(p == "arm" ? BoneRole::ArmChain : BoneRole::LegChain, side, index);
  }
  return {};
}

bool inSet(const std::string& t, const std::set<std::string>& s) { return s.count(t) > 0; }

BoneName parseGeneric(std::string name) {
  stripMixamoPrefix(&name);
  std::vector<std::string> tokens = wordTokens(stripNamespace(name));
  static const std::set<std::string> kExclude = {
      "end", "top", "tip", "nub", "roll", "ik", "fk", "pole", "target", "ctrl", "control", "helper", "corrective",
      "adjust", "bend", "share", "socket", "attach", "prop", "weapon", "null", "dummy", "root", "thumb", "index",
      "middle", "ring", "pinky", "pinkie", "little", "finger", "fingers", "eye", "eyes", "jaw", "tongue", "teeth",
      "brow", "lid", "lip", "cheek", "nose", "ear", "hair", "breast", "bust", "skirt", "cloth", "tail", "mch", "org",
      "offset", "scale", "pivot", "metacarpal", "carpal", "wing"};
  static const std::set<std::string> kNoise = {"j", "bip", "biped", "def", "cc", "base", "jnt", "joint", "bone", "b", "c",
                                               "mixamorig", "armature", "skeleton", "rig", "sk", "character", "bn", "sbui"};
  int side = 0;
  int index = 0;
  bool twist = false;
  std::string key;
  for (size_t i = 0; i < tokens.size(); ++i) {
    std::string t = tokens[i];
    if (inSet(t, kExclude)) return {};
    if (t == "twist") { twist = true; continue; }
    if (allDigits(t)) { if (!key.empty()) index = std::atoi(t.c_str()); continue; }
    if (t == "l" || t == "left") { side = -1; continue; }
    if (t == "r" || t == "right") { side = 1; continue; }
    if (inSet(t, kNoise)) continue;
    // "lefthand", "rightupleg" (lower case, no separators)
    if (t.size() > 4 && t.rfind("left", 0) == 0) { side = -1; t = t.substr(4); }
    else if (t.size() > 5 && t.rfind("right", 0) == 0) { side = 1; t = t.substr(5); }
    key += t;
  }
  if (twist && key != "neck") return {};
  if (key.empty()) return {};
  struct Entry { const char* key; BoneRole role; int sided; };  // sided: 0 midline only, 1 sided only
  static const Entry kTable[] = {
      {"hips", BoneRole::Pelvis, 0},       {"hip", BoneRole::Pelvis, 0},          {"pelvis", BoneRole::Pelvis, 0},
      {"spine", BoneRole::Spine, 0},       {"chest", BoneRole::Spine, 0},         {"upperchest", BoneRole::Spine, 0},
      {"torso", BoneRole::Spine, 0},       {"abdomen", BoneRole::Spine, 0},       {"abdomenupper", BoneRole::Spine, 0},
      {"abdomenlower", BoneRole::Spine, 0}, {"waist", BoneRole::Spine, 0},        {"chestupper", BoneRole::Spine, 0},
      {"neck", BoneRole::Neck, 0},         {"head", BoneRole::Head, 0},
      {"clavicle", BoneRole::Clavicle, 1}, {"collar", BoneRole::Clavicle, 1},     {"collarbone", BoneRole::Clavicle, 1},
      {"shoulder", BoneRole::Shoulder, 1}, {"arm", BoneRole::UpperArm, 1},        {"upperarm", BoneRole::UpperArm, 1},
      {"uparm", BoneRole::UpperArm, 1},    {"humerus", BoneRole::UpperArm, 1},    {"forearm", BoneRole::Forearm, 1},
      {"lowerarm", BoneRole::Forearm, 1},  {"loarm", BoneRole::Forearm, 1},       {"elbow", BoneRole::Forearm, 1},
      {"hand", BoneRole::Hand, 1},         {"wrist", BoneRole::Hand, 1},          {"upleg", BoneRole::Thigh, 1},
      {"upperleg", BoneRole::Thigh, 1},    {"thigh", BoneRole::Thigh, 1},         {"femur", BoneRole::Thigh, 1},
      {"hip", BoneRole::Thigh, 1},         {"hips", BoneRole::Thigh, 1},          {"leg", BoneRole::Leg, 1},
      {"lowerleg", BoneRole::Shin, 1},     {"loleg", BoneRole::Shin, 1},          {"calf", BoneRole::Shin, 1},
      {"shin", BoneRole::Shin, 1},         {"knee", BoneRole::Shin, 1},           {"foot", BoneRole::Foot, 1},
      {"ankle", BoneRole::Foot, 1},        {"toe", BoneRole::Toe, 1},             {"toes", BoneRole::Toe, 1},
      {"ball", BoneRole::Toe, 1},
  };
  for (const auto& e : kTable)
    if (key == e.key && (e.sided == 1) == (side != 0)) return make(e.role, side, index);
  return {};
}

// ---- skeleton helpers ----

int depthOf(const std::vector<RigBone>& bones, int b) {
  int d = 0;
  for (int p = bones[b].parent; p >= 0 && d <= static_cast<int>(bones.size()); p = bones[p].parent) ++d;
  return d;
}

bool isAncestor(const std::vector<RigBone>& bones, int ancestor, int b) {
  int guard = 0;
  for (int p = bones[b].parent; p >= 0 && guard <= static_cast<int>(bones.size()); p = bones[p].parent, ++guard)
    if (p == ancestor) return true;
  return false;
}

bool validParents(const std::vector<RigBone>& bones) {
  for (size_t i = 0; i < bones.size(); ++i) {
    if (bones[i].parent >= static_cast<int>(bones.size()) || bones[i].parent == static_cast<int>(i)) return false;
    if (depthOf(bones, static_cast<int>(i)) > static_cast<int>(bones.size())) return false;  // cycle
  }
  return true;
}

Joint sided(Joint left, int side) { return side > 0 ? mirrorJoint(left) : left; }

// The chest: the bone on the path from the neck (or head) down to the pelvis nearest kChestFraction of the
// way up (rig_mapping.h).
int chooseChest(const std::vector<RigBone>& bones, const RigMapping& m) {
  const int pelvis = m.bone[jointIndex(Joint::Pelvis)];
  const int neck = m.bone[jointIndex(Joint::Neck)];
  const int head = m.bone[jointIndex(Joint::Head)];
  const int top = neck >= 0 ? neck : head;
  if (pelvis < 0 || top < 0) return -1;
  const glm::vec3 p0 = bones[pelvis].position;
  const glm::vec3 p1 = neck >= 0 ? bones[neck].position : p0 + 0.87f * (bones[head].position - p0);
  const glm::vec3 axis = p1 - p0;
  const float len2 = glm::dot(axis, axis);
  if (!(len2 > 0)) return -1;
  int best = -1;
  float bestErr = 1e30f;
  int guard = 0;
  for (int b = bones[top].parent; b >= 0 && guard <= static_cast<int>(bones.size()); b = bones[b].parent, ++guard) {
    if (b == pelvis || isAncestor(bones, b, pelvis)) break;
    const float t = glm::dot(bones[b].position - p0, axis) / len2;
    const float err = std::fabs(t - kChestFraction);
    if (t > -0.05f && t < 0.95f && err < bestErr) { bestErr = err; best = b; }
  }
  return best;
}

// Fills foldedInto / mapped from m.bone.
void computeFolds(const std::vector<RigBone>& bones, RigMapping* m) {
  const size_t n = bones.size();
  m->mapped.assign(n, false);
  std::vector<int> own(n, -1);
  for (int j = 0; j < kJointCount; ++j)
    if (m->bone[j] >= 0) { own[m->bone[j]] = j; m->mapped[m->bone[j]] = true; }
  m->foldedInto.assign(n, Joint::Pelvis);
  for (size_t i = 0; i < n; ++i) {
    int guard = 0;
    for (int b = static_cast<int>(i); b >= 0 && guard <= static_cast<int>(n); b = bones[b].parent, ++guard)
      if (own[b] >= 0) { m->foldedInto[i] = jointAt(own[b]); break; }
  }
}

// Core joints present and the limb chains ordered (each joint below the previous one).
bool checkAndFinish(const std::vector<RigBone>& bones, RigMapping* m) {
  static const Joint kCore[] = {Joint::Pelvis, Joint::Head,  Joint::LShoulder, Joint::LElbow, Joint::LWrist,
                                Joint::RShoulder, Joint::RElbow, Joint::RWrist, Joint::LHip,  Joint::LKnee,
                                Joint::LAnkle, Joint::RHip,  Joint::RKnee,   Joint::RAnkle};
  for (Joint j : kCore)
    if (m->bone[jointIndex(j)] < 0) return false;
  auto below = [&](Joint child, Joint parent) {
    return isAncestor(bones, m->bone[jointIndex(parent)], m->bone[jointIndex(child)]);
  };
  for (int s : {-1, 1}) {
    if (!below(sided(Joint::LKnee, s), sided(Joint::LHip, s)) || !below(sided(Joint::LAnkle, s), sided(Joint::LKnee, s)) ||
        !below(sided(Joint::LElbow, s), sided(Joint::LShoulder, s)) || !below(sided(Joint::LWrist, s), sided(Joint::LElbow, s)))
      return false;
    const Joint toe = sided(Joint::LToe, s);
    if (m->bone[jointIndex(toe)] >= 0 && !below(toe, sided(Joint::LAnkle, s))) m->bone[jointIndex(toe)] = -1;
  }
  // Distinct bones.
  std::set<int> used;
  for (int j = 0; j < kJointCount; ++j)
    if (m->bone[j] >= 0 && !used.insert(m->bone[j]).second) return false;
  if (m->bone[jointIndex(Joint::Neck)] >= 0 && !below(Joint::Head, Joint::Neck)) m->bone[jointIndex(Joint::Neck)] = -1;
  if (m->bone[jointIndex(Joint::Chest)] < 0) m->bone[jointIndex(Joint::Chest)] = chooseChest(bones, *m);
  computeFolds(bones, m);
  return true;
}

// Assigns joints from per-bone roles (shared by the name tables and the VRM humanoid maps).
bool mapFromRoles(const std::vector<RigBone>& bones, std::vector<BoneName> roles, RigMapping* m) {
  const size_t n = bones.size();
  // Ambiguous words: "Leg" is the shin when the side also has a thigh; "Shoulder" the clavicle when
  // the side also has an upper arm.
  for (int s : {-1, 1}) {
    bool thigh = false, upperArm = false;
    for (const auto& r : roles) {
      if (r.side != s) continue;
      thigh |= r.role == BoneRole::Thigh;
      upperArm |= r.role == BoneRole::UpperArm;
    }
    for (auto& r : roles) {
      if (r.side != s) continue;
      if (r.role == BoneRole::Leg) r.role = thigh ? BoneRole::Shin : BoneRole::Thigh;
      if (r.role == BoneRole::Shoulder) r.role = upperArm ? BoneRole::Clavicle : BoneRole::UpperArm;
    }
  }
  // Khronos chains: hierarchy order gives the joint.
  auto chain = [&](BoneRole role, int side, std::initializer_list<BoneRole> order) {
    std::vector<int> members;
    for (size_t i = 0; i < n; ++i)
      if (roles[i].role == role && roles[i].side == side) members.push_back(static_cast<int>(i));
    std::sort(members.begin(), members.end(), [&](int a, int b) { return depthOf(bones, a) < depthOf(bones, b); });
    size_t k = 0;
    for (BoneRole r : order) {
      if (k < members.size()) roles[members[k]].role = r;
      ++k;
    }
    for (; k < members.size(); ++k) roles[members[k]].role = BoneRole::None;
  };
  for (int s : {-1, 1}) {
    chain(BoneRole::ArmChain, s, {BoneRole::UpperArm, BoneRole::Forearm, BoneRole::Hand});
    chain(BoneRole::LegChain, s, {BoneRole::Thigh, BoneRole::Shin, BoneRole::Foot, BoneRole::Toe});
  }
  chain(BoneRole::NeckChain, 0, {BoneRole::Neck, BoneRole::Head});

  struct Target { BoneRole role; Joint left; bool sidedRole; };
  static const Target kTargets[] = {
      {BoneRole::Pelvis, Joint::Pelvis, false}, {BoneRole::Neck, Joint::Neck, false},   {BoneRole::Head, Joint::Head, false},
      {BoneRole::UpperArm, Joint::LShoulder, true}, {BoneRole::Forearm, Joint::LElbow, true}, {BoneRole::Hand, Joint::LWrist, true},
      {BoneRole::Thigh, Joint::LHip, true},     {BoneRole::Shin, Joint::LKnee, true},   {BoneRole::Foot, Joint::LAnkle, true},
      {BoneRole::Toe, Joint::LToe, true},
  };
  for (const auto& t : kTargets) {
    for (int s : (t.sidedRole ? std::vector<int>{-1, 1} : std::vector<int>{0})) {
      int best = -1;
      for (size_t i = 0; i < n; ++i) {
        if (roles[i].role != t.role || roles[i].side != s) continue;
        if (best < 0) { best = static_cast<int>(i); continue; }
        // The ancestor-most wins (upperarm01 over upperarm02, Hips over a child Pelvis); then the lower number.
        const int di = depthOf(bones, static_cast<int>(i)), db = depthOf(bones, best);
        if (di < db || (di == db && roles[i].index < roles[best].index)) best = static_cast<int>(i);
      }
      m->bone[jointIndex(s > 0 ? mirrorJoint(t.left) : t.left)] = best;
    }
  }
  return checkAndFinish(bones, m);
}

// ---- geometry ----

struct Chain {
  std::vector<int> nodes;  // from the start bone to the far end
  float length = 0;        // along the bones
  glm::vec3 end{0};
};

class GeometryMapper {
 public:
  explicit GeometryMapper(const std::vector<RigBone>& bones) : bones_(bones), n_(bones.size()) {}

  bool run(RigMapping* m) {
    if (n_ < 10) return false;
    children_.assign(n_, {});
    for (size_t i = 0; i < n_; ++i)
      if (bones_[i].parent >= 0) children_[bones_[i].parent].push_back(static_cast<int>(i));
    // Live bones: weighted, or above a weighted bone (end bones carry no weight). Without weights: all.
    bool anyWeight = false;
    for (const auto& b : bones_) anyWeight |= b.weight > 0;
    live_.assign(n_, !anyWeight);
    reach_.assign(n_, 0.0f);
    std::vector<int> order = postOrder();
    for (int b : order) {
      if (anyWeight && bones_[b].weight > 0) live_[b] = true;
      for (int c : children_[b]) {
        if (!live_[c]) continue;
        live_[b] = true;
        const float r = glm::length(bones_[c].position - bones_[b].position) + reach_[c];
        reach_[b] = std::max(reach_[b], r);
      }
    }
    Box box;
    for (size_t i = 0; i < n_; ++i)
      if (live_[i]) box.expand(bones_[i].position);
    diag_ = glm::length(box.size());
    if (!(diag_ > 0)) return false;

    float bestScore = 0;
    Candidate best;
    for (size_t b = 0; b < n_; ++b) {
      Candidate c;
      if (tryPelvis(static_cast<int>(b), &c) && c.score > bestScore) { bestScore = c.score; best = c; }
    }
    if (bestScore <= 0) return false;
    return assign(best, m);
  }

 private:
  struct Box {
    glm::vec3 lo{1e30f}, hi{-1e30f};
    void expand(const glm::vec3& p) { lo = glm::min(lo, p); hi = glm::max(hi, p); }
    glm::vec3 size() const { return lo.x > hi.x ? glm::vec3(0) : hi - lo; }
  };
  struct Candidate {
    int pelvis = -1, chest = -1;
    int legs[2] = {-1, -1}, arms[2] = {-1, -1}, head = -1;  // first bones of the chains
    float score = 0;
  };

  std::vector<int> postOrder() const {
    std::vector<int> out, stack;
    std::vector<uint8_t> seen(n_, 0);
    for (size_t r = 0; r < n_; ++r) {
      if (bones_[r].parent >= 0) continue;
      stack.push_back(static_cast<int>(r));
      while (!stack.empty()) {
        const int b = stack.back();
        if (seen[b] == 0) {
          seen[b] = 1;
          for (int c : children_[b]) stack.push_back(c);
        } else {
          stack.pop_back();
          if (seen[b] == 1) { seen[b] = 2; out.push_back(b); }
        }
      }
    }
    return out;
  }

  std::vector<int> liveChildren(int b) const {
    std::vector<int> out;
    for (int c : children_[b])
      if (live_[c]) out.push_back(c);
    return out;
  }

  // The main chain from `start`: follow the child with the farthest reach.
  Chain chainFrom(int start) const {
    Chain ch;
    int b = start;
    while (b >= 0) {
      ch.nodes.push_back(b);
      int next = -1;
      float bestR = -1;
      for (int c : children_[b]) {
        if (!live_[c]) continue;
        const float r = glm::length(bones_[c].position - bones_[b].position) + reach_[c];
        if (r > bestR) { bestR = r; next = c; }
      }
      if (next >= 0) ch.length += glm::length(bones_[next].position - bones_[b].position);
      b = next;
    }
    ch.end = bones_[ch.nodes.back()].position;
    return ch;
  }

  float chainLengthFrom(int parent, const Chain& ch) const {
    return glm::length(bones_[ch.nodes.front()].position - bones_[parent].position) + ch.length;
  }

  // The first bone from `start` down its main chain with three or more live children.
  int firstBranch(int start) const {
    int b = start;
    for (size_t guard = 0; b >= 0 && guard <= n_; ++guard) {
      const auto kids = liveChildren(b);
      if (kids.size() >= 3) return b;
      if (kids.empty()) return -1;
      int next = kids[0];
      for (int c : kids)
        if (reach_[c] + glm::length(bones_[c].position - bones_[b].position) >
            reach_[next] + glm::length(bones_[next].position - bones_[b].position))
          next = c;
      b = next;
    }
    return -1;
  }

  static float cosAngle(const glm::vec3& a, const glm::vec3& b) {
    const float la = glm::length(a), lb = glm::length(b);
    return la > 0 && lb > 0 ? glm::dot(a, b) / (la * lb) : 0.0f;
  }

  bool tryPelvis(int p, Candidate* out) const {
    const auto kids = liveChildren(p);
    if (kids.size() < 3) return false;
    const glm::vec3 pp = bones_[p].position;
    // Legs: the best pair of long, parallel chains of similar length.
    float bestLegs = 0;
    int la = -1, lb = -1;
    for (size_t i = 0; i < kids.size(); ++i)
      for (size_t j = i + 1; j < kids.size(); ++j) {
        const Chain a = chainFrom(kids[i]), b = chainFrom(kids[j]);
        const float lenA = chainLengthFrom(p, a), lenB = chainLengthFrom(p, b);
        if (std::min(lenA, lenB) < 0.25f * diag_ || std::min(lenA, lenB) < 0.7f * std::max(lenA, lenB)) continue;
        const float c = cosAngle(a.end - pp, b.end - pp);
        if (c < 0.7f) continue;
        const float s = (lenA + lenB) * c;
        if (s > bestLegs) { bestLegs = s; la = kids[i]; lb = kids[j]; }
      }
    if (la < 0) return false;
    const glm::vec3 down = glm::normalize((chainFrom(la).end - pp) + (chainFrom(lb).end - pp));
    // Spine: a third child whose first branching bone is opposite the legs, with two mirrored arms and a head.
    for (int s : kids) {
      if (s == la || s == lb) continue;
      const int c = firstBranch(s);
      if (c < 0) continue;
      const glm::vec3 up = bones_[c].position - pp;
      if (cosAngle(up, down) > -0.7f) continue;
      const glm::vec3 upDir = glm::normalize(up);
      const auto ck = liveChildren(c);
      float bestArms = 0;
      int aa = -1, ab = -1;
      for (size_t i = 0; i < ck.size(); ++i)
        for (size_t j = i + 1; j < ck.size(); ++j) {
          const Chain a = chainFrom(ck[i]), b = chainFrom(ck[j]);
          const float lenA = chainLengthFrom(c, a), lenB = chainLengthFrom(c, b);
          if (std::min(lenA, lenB) < 0.15f * diag_ || std::min(lenA, lenB) < 0.6f * std::max(lenA, lenB)) continue;
          const glm::vec3 diff = a.end - b.end;
          if (std::fabs(cosAngle(diff, upDir)) > 0.5f) continue;
          // Mirrored: the two ends are on opposite sides of the trunk axis.
          const glm::vec3 ra = a.end - bones_[c].position, rb = b.end - bones_[c].position;
          const glm::vec3 latA = ra - glm::dot(ra, upDir) * upDir, latB = rb - glm::dot(rb, upDir) * upDir;
          if (cosAngle(latA, latB) > -0.5f) continue;
          const float sc = lenA + lenB;
          if (sc > bestArms) { bestArms = sc; aa = ck[i]; ab = ck[j]; }
        }
      if (aa < 0) continue;
      int head = -1;
      float bestUp = 0.5f;
      for (int k : ck) {
        if (k == aa || k == ab) continue;
        const Chain h = chainFrom(k);
        const float cu = cosAngle(h.end - bones_[c].position, upDir);
        if (cu > bestUp) { bestUp = cu; head = k; }
      }
      if (head < 0) continue;
      Candidate cand;
      cand.pelvis = p;
      cand.chest = c;
      cand.legs[0] = la; cand.legs[1] = lb;
      cand.arms[0] = aa; cand.arms[1] = ab;
      cand.head = head;
      cand.score = bestLegs + bestArms;
      if (cand.score > out->score) *out = cand;
    }
    return out->score > 0;
  }

  float height(const glm::vec3& p, const glm::vec3& up) const { return glm::dot(p, up); }

  bool assign(const Candidate& c, RigMapping* m) const {
    const glm::vec3 pp = bones_[c.pelvis].position;
    const glm::vec3 up = glm::normalize(bones_[c.chest].position - pp);
    m->bone[jointIndex(Joint::Pelvis)] = c.pelvis;
    assignHead(c.head, m);
    for (int k = 0; k < 2; ++k)
      if (!assignLeg(c.legs[k], k == 0 ? Joint::LHip : Joint::RHip, up, m)) return false;
    const float stature = height(bones_[m->bone[jointIndex(Joint::Head)]].position, up) -
                          std::min(height(bones_[m->bone[jointIndex(Joint::LAnkle)]].position, up),
                                   height(bones_[m->bone[jointIndex(Joint::RAnkle)]].position, up));
    for (int k = 0; k < 2; ++k)
      if (!assignArm(c.arms[k], k == 0 ? Joint::LShoulder : Joint::RShoulder, pp, up, stature, m)) return false;
    m->sidesFromNames = false;
    m->convention = "geometry";
    return checkAndFinish(bones_, m);
  }

  // Head chain: the neck is its first bone; the head the heaviest bone after it (the last without weights).
  void assignHead(int chainStart, RigMapping* m) const {
    const Chain h = chainFrom(chainStart);
    if (h.nodes.size() < 2) {
      m->bone[jointIndex(Joint::Head)] = h.nodes[0];
      return;
    }
    m->bone[jointIndex(Joint::Neck)] = h.nodes[0];
    int head = h.nodes.back();
    float bestW = 0;
    for (size_t i = 1; i < h.nodes.size(); ++i)
      if (bones_[h.nodes[i]].weight > bestW) { bestW = bones_[h.nodes[i]].weight; head = h.nodes[i]; }
    m->bone[jointIndex(Joint::Head)] = head;
  }

  // A leg chain: hip, the knee nearest half its height span, the ankle nearest 0.92 of it, the toe after.
  bool assignLeg(int chainStart, Joint hip, const glm::vec3& up, RigMapping* m) const {
    const Chain leg = chainFrom(chainStart);
    const auto& nd = leg.nodes;
    if (nd.size() < 3) return false;
    const float h0 = height(bones_[nd[0]].position, up);
    float hMin = h0;
    for (int b : nd) hMin = std::min(hMin, height(bones_[b].position, up));
    const float span = h0 - hMin;
    if (!(span > 0)) return false;
    auto frac = [&](int b) { return (h0 - height(bones_[b].position, up)) / span; };
    size_t knee = 1;
    for (size_t i = 1; i < nd.size(); ++i)
      if (std::fabs(frac(nd[i]) - 0.5f) < std::fabs(frac(nd[knee]) - 0.5f)) knee = i;
    if (knee + 1 >= nd.size()) return false;
    size_t ankle = knee + 1;
    for (size_t i = knee + 1; i < nd.size(); ++i)
      if (std::fabs(frac(nd[i]) - 0.92f) < std::fabs(frac(nd[ankle]) - 0.92f)) ankle = i;
    m->bone[jointIndex(hip)] = nd[0];
    m->bone[jointIndex(hip) + 1] = nd[knee];
    m->bone[jointIndex(hip) + 2] = nd[ankle];
    m->bone[jointIndex(hip) + 3] = ankle + 1 < nd.size() ? nd[ankle + 1] : -1;
    return true;
  }

  // An arm chain: the shoulder is the first bone 0.06 stature off the trunk's axis; the wrist the first
  // bone with two live children (the hand's fingers) or 0.8 of the upper arm past the elbow; the elbow at
  // 0.55 of the way to the wrist.
  bool assignArm(int chainStart, Joint shoulder, const glm::vec3& pp, const glm::vec3& up, float stature, RigMapping* m) const {
    const Chain arm = chainFrom(chainStart);
    const auto& nd = arm.nodes;
    auto offAxis = [&](int b) {
      const glm::vec3 r = bones_[b].position - pp;
      return glm::length(r - glm::dot(r, up) * up);
    };
    size_t sh = 0;
    while (sh + 1 < nd.size() && offAxis(nd[sh]) < 0.06f * stature) ++sh;
    if (sh + 2 >= nd.size()) {
      if (nd.size() < 3) return false;
      sh = nd.size() - 3;
    }
    std::vector<float> along(nd.size(), 0.0f);  // path length from the shoulder
    for (size_t i = sh + 1; i < nd.size(); ++i)
      along[i] = along[i - 1] + glm::length(bones_[nd[i]].position - bones_[nd[i - 1]].position);
    size_t wrist = 0;
    for (size_t i = sh + 2; i < nd.size(); ++i)
      if (liveChildren(nd[i]).size() >= 2) { wrist = i; break; }
    size_t elbow = sh + 1;
    if (wrist) {
      for (size_t i = sh + 1; i < wrist; ++i)
        if (std::fabs(along[i] - 0.55f * along[wrist]) < std::fabs(along[elbow] - 0.55f * along[wrist])) elbow = i;
    } else {
      const float total = along.back();
      for (size_t i = sh + 1; i + 1 < nd.size(); ++i)
        if (std::fabs(along[i] - 0.55f * total) < std::fabs(along[elbow] - 0.55f * total)) elbow = i;
      if (elbow + 1 >= nd.size()) return false;
      const float upper = along[elbow];
      wrist = elbow + 1;
      for (size_t i = elbow + 1; i < nd.size(); ++i)
        if (std::fabs(along[i] - along[elbow] - 0.8f * upper) < std::fabs(along[wrist] - along[elbow] - 0.8f * upper)) wrist = i;
    }
    m->bone[jointIndex(shoulder)] = nd[sh];
    m->bone[jointIndex(shoulder) + 1] = nd[elbow];
    m->bone[jointIndex(shoulder) + 2] = nd[wrist];
    return true;
  }

  const std::vector<RigBone>& bones_;
  size_t n_;
  std::vector<std::vector<int>> children_;
  std::vector<bool> live_;
  std::vector<float> reach_;
  float diag_ = 0;
};

}  // namespace

Joint mirrorJoint(Joint joint) {
  switch (joint) {
    case Joint::LShoulder: return Joint::RShoulder;
    case Joint::LElbow: return Joint::RElbow;
    case Joint::LWrist: return Joint::RWrist;
    case Joint::RShoulder: return Joint::LShoulder;
    case Joint::RElbow: return Joint::LElbow;
    case Joint::RWrist: return Joint::LWrist;
    case Joint::LHip: return Joint::RHip;
    case Joint::LKnee: return Joint::RKnee;
    case Joint::LAnkle: return Joint::RAnkle;
    case Joint::LToe: return Joint::RToe;
    case Joint::RHip: return Joint::LHip;
    case Joint::RKnee: return Joint::LKnee;
    case Joint::RAnkle: return Joint::LAnkle;
    case Joint::RToe: return Joint::LToe;
    default: return joint;
  }
}

void swapSides(const std::vector<RigBone>& bones, RigMapping* m, bool arms, bool legs) {
  const std::array<int, kJointCount> b = m->bone;
  for (int j = 0; j < kJointCount; ++j) {
    const Joint joint = jointAt(j);
    const bool arm = joint >= Joint::LShoulder && joint <= Joint::RWrist;
    const bool leg = joint >= Joint::LHip;
    if ((arm && arms) || (leg && legs)) m->bone[jointIndex(mirrorJoint(joint))] = b[j];
  }
  computeFolds(bones, m);
}

BoneName parseBoneName(const std::string& name, RigConvention convention) {
  switch (convention) {
    case RigConvention::Mixamo: return parseMixamo(name);
    case RigConvention::GameEngine: return parseGameEngine(name);
    case RigConvention::KhronosSample: return parseKhronos(name);
    case RigConvention::Generic: return parseGeneric(name);
  }
  return {};
}

BoneName parseVrmHumanBone(const std::string& vrmBone) {
  std::string name = vrmBone;
  int side = 0;
  if (name.rfind("left", 0) == 0) { side = -1; name = name.substr(4); }
  else if (name.rfind("right", 0) == 0) { side = 1; name = name.substr(5); }
  struct Entry { const char* name; BoneRole role; bool sided; };
  static const Entry kTable[] = {
      {"hips", BoneRole::Pelvis, false},         {"spine", BoneRole::Spine, false},      {"chest", BoneRole::Spine, false},
      {"upperChest", BoneRole::Spine, false},    {"neck", BoneRole::Neck, false},        {"head", BoneRole::Head, false},
      {"Shoulder", BoneRole::Clavicle, true},    {"UpperArm", BoneRole::UpperArm, true}, {"LowerArm", BoneRole::Forearm, true},
      {"Hand", BoneRole::Hand, true},            {"UpperLeg", BoneRole::Thigh, true},    {"LowerLeg", BoneRole::Shin, true},
      {"Foot", BoneRole::Foot, true},            {"Toes", BoneRole::Toe, true},
  };
  for (const auto& e : kTable)
    if (name == e.name && e.sided == (side != 0)) return make(e.role, side);
  return {};
}

bool mapRigByNames(const std::vector<RigBone>& bones, RigConvention convention, RigMapping* out) {
  *out = RigMapping{};
  if (!validParents(bones)) return false;
  std::vector<BoneName> roles(bones.size());
  bool prefixed = false;
  for (size_t i = 0; i < bones.size(); ++i) {
    roles[i] = parseBoneName(bones[i].name, convention);
    std::string n = bones[i].name;
    if (convention == RigConvention::Mixamo && roles[i].role != BoneRole::None) prefixed |= stripMixamoPrefix(&n);
  }
  if (!mapFromRoles(bones, roles, out)) { *out = RigMapping{}; return false; }
  switch (convention) {
    case RigConvention::Mixamo: out->convention = prefixed ? "mixamo" : "readyplayerme"; break;
    case RigConvention::GameEngine: out->convention = "game_engine"; break;
    case RigConvention::KhronosSample: out->convention = "khronos-sample"; break;
    case RigConvention::Generic: out->convention = "generic"; break;
  }
  return true;
}

bool mapRigByHumanoid(const std::vector<RigBone>& bones, const HumanoidMap& humanoid, RigMapping* out) {
  *out = RigMapping{};
  if (!validParents(bones)) return false;
  std::vector<BoneName> roles(bones.size());
  for (const auto& [vrmName, index] : humanoid.bones) {
    if (index < 0 || index >= static_cast<int>(bones.size())) continue;
    const BoneName r = parseVrmHumanBone(vrmName);
    if (r.role != BoneRole::None) roles[index] = r;
  }
  if (!mapFromRoles(bones, roles, out)) { *out = RigMapping{}; return false; }
  out->convention = humanoid.convention;
  return true;
}

bool mapRigByGeometry(const std::vector<RigBone>& bones, RigMapping* out) {
  *out = RigMapping{};
  if (!validParents(bones)) return false;
  GeometryMapper g(bones);
  if (!g.run(out)) { *out = RigMapping{}; return false; }
  return true;
}

Status mapRig(const std::vector<RigBone>& bones, const HumanoidMap* humanoid, RigMapping* out) {
  if (!validParents(bones)) return Status::error(StatusCode::InvalidInput, "the skeleton's bone hierarchy is broken (a cycle or a bad parent)");
  if (humanoid && !humanoid->bones.empty() && mapRigByHumanoid(bones, *humanoid, out)) return Status::success();
  for (RigConvention c : {RigConvention::Mixamo, RigConvention::GameEngine, RigConvention::KhronosSample, RigConvention::Generic})
    if (mapRigByNames(bones, c, out)) return Status::success();
  if (mapRigByGeometry(bones, out)) return Status::success();
  return Status::error(StatusCode::InvalidInput,
                       "not a humanoid skeleton: no bone names or branching that give a pelvis with two legs, two arms and a head "
                       "(is it a chair or another object?)");
}

}  // namespace chairfit
