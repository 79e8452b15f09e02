// The paper's seven design parameters of a seat (Mao et al. 2021, Sec 5.1, Fig 5) and their measurement
// for one seat of a segmented chair.
#pragma once
#include <cstddef>
#include <optional>

#include <glm/glm.hpp>

#include "chairfit/chair/chair_segmentation.h"
#include "chairfit/core/mesh.h"

namespace chairfit {

// The seven design parameters of the paper (Sec 5.1), in metres and degrees. Heights of the backrest,
// the lumbar point and the armrests are measured above the seat reference point (SRP): the seat surface at
// its rear edge, where the buttocks rest and the backrest meets the seat.
struct DesignParameters {
  float seatHeight_m = 0;          // h_s: foremost top point of the seat pan above the floor
  float seatWidth_m = 0;           // l_sw: maximum width; between the armrests when there are armrests
  float seatDepth_m = 0;           // l_sd: front edge to the backrest's front face (or the rear edge)
  float seatAngle_deg = 0;         // theta_s: seat-pan tilt, positive when the front is higher
  std::optional<float> seatToBackAngle_deg;  // theta_b: 90 for an upright back, larger when reclined; none without a back
  std::optional<float> backrestTop_m;    // h_b (upper): top of the backrest above the SRP; none without a back
  std::optional<float> lumbarHeight_m;   // lumbar point above the SRP; none when the back has no lumbar bulge
  std::optional<float> armrestHeight_m;  // h_r: armrest top above the SRP; none without armrests
};

// One seat as measured: where it is (world coordinates) and its design parameters.
struct SeatMeasurement {
  glm::vec3 centre{0};           // centre of the seat's top surface (world)
  glm::vec3 frontPoint{0};       // foremost top point of the seat pan (world)
  glm::vec3 referencePoint{0};   // SRP (world)
  float lateralMin_m = 0, lateralMax_m = 0;  // extent along the sitter's right axis, seat frame
  DesignParameters parameters;
};

// Measures seat `index` of a segmentation. Definitions (also in README.md):
//  seat height   the seat plane at the seat's front edge (the foremost top point), above the floor;
//  seat angle    tilt of a least-squares plane through the seat's inner top surface, + when the front is higher;
//  seat depth    front edge to the backrest's front-face line at seat level, or to the seat's rear edge;
//  seat width    the widest row of the seat top; between the armrests' inner faces when both exist;
//  seat-to-back  90 + backrest recline from vertical - seat angle (the backrest line is fitted to the
//                front-face profile from 10 cm above the SRP to 3 cm below its top, the lumbar bulge excluded);
//  backrest top, lumbar point (largest forward bulge >= 6 mm in the lower back), armrest top: above the SRP.
SeatMeasurement measureSeat(const TriangleMesh& mesh, const SegmentationResult& seg, size_t index);

}  // namespace chairfit
