// Rating an adjustable chair: the seat-height setting best for a body, within the range the product offers.
#pragma once
#include "chairfit/body/avatar.h"

namespace chairfit {

// The setting of a seat adjustable from lo_m to hi_m (metres) best for `avatar`: the middle of the checklist's
// seat-height range for the body, (popliteal height + 2.5 cm shoe) x cos 30 .. x cos 5 (Parcells et al. 1999;
// the same rule as the seatHeight checklist item and designFittingBody), clamped to [lo_m, hi_m]: the setting
// a fitter would choose, and the one that scores the seat-height item best. The other checklist items do not
// depend on the setting (they are measured from the seat reference point, which moves with the seat) except
// feet on the floor, which the same rule serves.
float bestSeatHeight(const Avatar& avatar, float lo_m, float hi_m);

}  // namespace chairfit
