// Anthropometry measured on the body's geometry in the standard seated pose (paper Fig 8; ANSUR II
// definitions: Gordon et al., "2012 Anthropometric Survey of U.S. Army Personnel", 2014): upper arms
// hanging, elbows at 90 degrees with the forearms forward, thighs horizontal, knees at 90 degrees, shanks
// vertical, feet flat on the floor, sitting on a flat hard seat.
#pragma once
#include <vector>

#include "chairfit/body/avatar.h"
#include "chairfit/core/mesh.h"
#include "chairfit/body/pose.h"
#include "chairfit/body/skeleton.h"
#include "chairfit/body/skinning.h"
#include "chairfit/core/status.h"

namespace chairfit {

// Measures a body already posed seated (facing +Z, Y up). The floor is the lowest foot point and the
// seat the lowest point of the buttocks and thighs. Stature and mass are not measured here (see below).
//   sittingHeight        seat to the top of the head
//   poplitealHeight      floor to the underside of the thigh just behind the knee
//   buttockPopliteal     rearmost point of the buttocks to the back of the knee, horizontally
//   hipBreadthSitting    widest lateral extent of the hips and thighs below the hip joints
//   sittingElbowHeight   seat to the underside of the elbow (elbow rest height)
//   shoulderBreadth      biacromial: lateral extent of the shoulders at the top of the shoulder joints
//   kneeHeight           floor to the top of the knee
//   thighThickness       seat to the highest point of the thigh (thigh clearance)
//   lumbarHeight         seat to the lumbar point: the deepest (most forward) point of the lower back
Anthropometry measureSeatedBody(const TriangleMesh& seated, const JointPositions& seatedJoints,
                                const std::vector<BodyPart>& parts);

// The standard seated pose for measuring, from the rest joints: trunk as at rest, thighs level and
// pointing forward (hip flexion 90), knees flexed 90 (shanks vertical), feet as at rest, upper arms
// hanging straight down, elbows flexed 90 (forearms forward).
Pose standardSeatedPose(const JointPositions& rest);

// Poses the avatar seated (skinning with optimised centres of rotation), measures it, and fills
// avatar->anthropometry; stature from the rest mesh; mass from the volume unless avatar->massGiven.
// `skinner` may be a prebuilt Skinner of this avatar (null: built here).
Status measureAvatar(Avatar* avatar, const Skinner* skinner = nullptr);

// Standing height of a rest-pose mesh (top of the head above the lowest point).
float standingStature(const TriangleMesh& rest);

// Mass of a closed body mesh: volume x 985 kg/m^3 (whole-body density of adults, Dempster 1955 /
// Winter, "Biomechanics and Motor Control of Human Movement", 4th ed., Table 4.1: ~0.98-1.0 g/cm^3).
float bodyMassFromVolume(const TriangleMesh& closedMesh);

}  // namespace chairfit
