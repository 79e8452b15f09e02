// Names for the avatar enums (avatar.h).
#include "chairfit/body/avatar.h"

namespace chairfit {

const char* bodyPartName(BodyPart part) {
  static const char* names[kBodyPartCount] = {"head", "neck", "chest", "back", "waist", "buttocks",
                                              "thighs", "legs", "feet", "upperArms", "forearms", "hands"};
  return names[static_cast<int>(part)];
}

const char* avatarSourceName(AvatarSource s) {
  switch (s) {
    case AvatarSource::Parametric: return "parametric";
    case AvatarSource::Rigged: return "rigged";
    case AvatarSource::Scan: return "scan";
  }
  return "parametric";
}

}  // namespace chairfit
