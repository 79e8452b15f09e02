// An adjustable seat height (a gas lift, as on office chairs): the chair at another height setting.
#pragma once
#include <cstddef>

#include "chairfit/chair/chair_analysis.h"
#include "chairfit/core/status.h"

namespace chairfit {

// Moves the parts a gas lift carries (the triangles labelled seat, back, arm and headrest) vertically so that
// seat `seatIndex` is `seatHeight_m` high (the design parameter h_s of Mao et al. 2021, Sec 5.1: the seat's
// foremost top point above the floor); the base (legs, column, casters, frame, footrest ring: every other
// label) and the floor stay where they are. The other design parameters are measured from the seat
// reference point or along the seat, which all move together, so they are unchanged; the seat points, the
// bounds and an OMI_seat's back and knee points move with the seat (its foot point stays on the floor). InvalidInput for a seat that does not exist or a height
// that is not a positive number.
Status setSeatHeight(ChairAnalysis* chair, size_t seatIndex, float seatHeight_m);

}  // namespace chairfit
