// Measurement of the paper's seven design parameters (Mao et al. 2021, Sec 5.1, Fig 5) for one seat of a
// segmented chair.
#pragma once
#include "chairfit/chair/chair_analysis.h"
#include "chairfit/chair/chair_segmentation.h"

namespace chairfit {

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
