// The best seat-height setting of an adjustable chair for a body (adjustable_seat.h).
#include "chairfit/rating/adjustable_seat.h"

#include <algorithm>

#include "chairfit/chair/chair_generator.h"
#include "chairfit/rating/design_search.h"
#include "chairfit/rating/ergonomic_rating.h"

namespace chairfit {

float bestSeatHeight(const Avatar& avatar, float lo_m, float hi_m) {
  const float ideal = designFittingBody(avatar, ChairKind::Office).seatHeight_m;
  return std::clamp(ideal, std::min(lo_m, hi_m), std::max(lo_m, hi_m));
}

}  // namespace chairfit
