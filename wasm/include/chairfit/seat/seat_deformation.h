// Seat deformation and contact pressure (Mao et al. 2021, Sec 5.3): the chair voxelised into a
// mass-spring system (springs by Hooke's law, eq. 6), loaded by the seated body, solved to its steady
// state; the chair surface moved by the voxel displacements; pressure per chair and body vertex in kPa.
//
// Everything is in the seat frame of fit_scene.h (metres, Y up, floor y = 0, the sitter facing +Z).
#pragma once
#include <array>
#include <optional>
#include <string>
#include <vector>

#include <glm/glm.hpp>

#include "chairfit/body/avatar.h"
#include "chairfit/body/body_model.h"
#include "chairfit/fit/fit_scene.h"
#include "chairfit/core/mesh.h"
#include "chairfit/body/skeleton.h"
#include "chairfit/core/status.h"
#include "chairfit/seat/seat_materials.h"

namespace chairfit {

enum class DeformationSolver {
  Static,          // the default: Newton's method on the system's (convex) energy, each step solved by
                   // conjugate gradients on the tangent stiffness of the nonlinear foam springs
  MidpointDynamic, // the paper: masses, springs and damping integrated by the midpoint method to rest
};

enum class LoadModel {
  Contact,  // default: the body (a rigid core under a soft-tissue layer) sinks into the seat and pitches
            // until the seat pan carries its share of the weight with its centre of pressure under the
            // body's centre of mass, and the back its share (see .cpp; rigidBody for the literal
            // "nodes under the skin pushed onto it" model)
  Paper,    // the paper's Sec 5.3: nodes within 10 mm of the skin share G / A_touch on the seat pan and
            // k_e F cos(theta_b) on the backrest
};

struct DeformationOptions {
  float voxel_m = 0;                 // 0: chosen from the seat size (about its width / 40, 8-20 mm)
  DeformationSolver solver = DeformationSolver::Static;
  LoadModel load = LoadModel::Contact;
  std::string material;              // a preset (or a name seatMaterialFromName knows) for every seat and back triangle; "" = triangleMaterial as given
  float receptorDistance_m = 0.010f; // the paper's 10 mm
  float backrestFactor = 0.3f;       // k_e of the paper's backrest load (see .cpp for the choice)
  float seatLoadShare = 0;           // share of the body weight on the seat pan; 0: from the pose (feet on the floor or not)
  int maxIterations = 20000;         // dynamic: time steps; static: Newton iterations, at most 100
  float tolerance = 1e-4f;           // relative residual |f| / |forces carried|; dynamic also: the motion left under the damping
  // Contact model: false (default): the body's soft tissue (a strain-stiffening layer, see .cpp) lies in
  // series between its rigid core and the seat. true: the body is rigid and the nodes under the skin are
  // moved exactly onto it (prescribed displacement; slower, and a rigid seat under a rigid body has no
  // defined pressure, so rigid voxels keep the tissue layer).
  bool rigidBody = false;
  float contactThreshold_kPa = 0.5f;   // a node counts as in contact above this pressure (summary, rating inputs)
  float maxCushionDepth_m = 0.15f;   // deformable layer at most this deep below a seat/back surface; deeper voxels are fixed
  size_t maxNodes = 40000;           // the voxel size grows (x1.25 steps) until the node count is at most this
};

// What the body brings: its posed, skinned mesh in the seat frame and its labels and mass.
struct SeatedBody {
  const TriangleMesh* mesh = nullptr;               // posed body, seat frame
  const std::vector<BodyPart>* parts = nullptr;     // per body vertex
  float mass_kg = 0;
  bool feetOnFloor = true;                          // for the default seat-load share
  const JointPositions* joints = nullptr;           // posed joints, seat frame (optional: ischial tuberosities)
  std::optional<Sex> sex;                           // for the segment masses (de Leva 1996); unknown: both tables' mean
};

// Over the nodes "in contact": pressure above options.contactThreshold_kPa (0.5 kPa).
struct PressureSummary {
  float seatPeak_kPa = 0, seatMean_kPa = 0, backPeak_kPa = 0, backMean_kPa = 0;  // mean: over the contact nodes
  float seatContact_m2 = 0, backContact_m2 = 0;  // contact nodes x voxel face area
  // Share of the seat-pan load (all loaded nodes) within 5 cm (horizontally) of the ischial tuberosities,
  // estimated 6 cm either side of the pelvis midline below the hip joints (see .cpp).
  float ischialShare = 0;
  // Of the total contact force, by the body part at each loaded node (back = back, waist and chest).
  float buttocksShare = 0, thighsShare = 0, backShare = 0;
  float seatForce_N = 0, backForce_N = 0;     // total contact force on the seat pan and the back
  float seatTarget_N = 0, backTarget_N = 0;   // what the load model asked for (Contact: share x weight; Paper: G)
  float seatIndentation_m = 0, backIndentation_m = 0;  // Contact: how far the body was moved into the seat / back
  float bodyPitch_deg = 0;      // Contact: the body's rotation about the lateral axis (+: the knees go down)
  float pitchPivotZ_m = 0;      // the axis' z (seat frame): the estimated centre of mass of what the seat carries
  std::array<glm::vec3, 2> ischialTuberosities{};     // estimated (left, right), seat frame
};

struct SeatDeformation {
  float voxel_m = 0;
  size_t nodes = 0, springs = 0, fixedNodes = 0;  // fixedNodes: by the voxel model (support, rigid, depth cap)
  int iterations = 0;                              // Newton iterations or time steps, over all solves
  bool converged = false;
  std::vector<glm::vec3> nodePositions;      // rest positions of the mass nodes (voxel centres)
  std::vector<glm::vec3> nodeDisplacements;  // steady state
  std::vector<float> nodePressure_kPa;       // contact force / h^2 on loaded nodes (0 inside / away from the body)
  std::vector<uint8_t> nodeSurface;          // 1 for surface voxels
  std::vector<uint8_t> nodeCompartment;      // Compartment (fit_scene.h)
  TriangleMesh deformedChair;                // the chair mesh (scene.mesh) moved by the voxels (paper's rule)
  std::vector<float> chairVertexPressure_kPa;  // per scene.mesh vertex (the paper's rule, as for the positions)
  std::vector<float> bodyVertexPressure_kPa;   // per body vertex: of the nearest loaded node's body point within one voxel
  std::vector<int> triangleMaterial;           // index into seatMaterials() per scene.mesh triangle
  PressureSummary summary;
  // The paper's rating inputs (Sec 5.4): per surface voxel in contact, displacement magnitude v_i (m) and
  // displacement gradient magnitude g_i (dimensionless: |du/dx| over the neighbouring surface voxels,
  // central differences along the surface's two axes); and n, the number of voxels in contact.
  std::vector<float> contactDisplacement_m, contactGradient;
  size_t contactVoxels = 0;
  double ms = 0;
};

// Deforms the seat of `scene` under `body` (posed, seat frame). triangleMaterial: per scene triangle
// (chairTriangleMaterials, seat_materials.h), or empty for medium foam on the seat and back and wood elsewhere. Fails with
// InvalidInput (no body, a bad mass, non-finite vertices, an empty scene, mismatched materials, a body
// not on the seat, bad options), NoSeat (no seat surface) or TooLarge (cannot be voxelised within the
// limits); a steady state not reached within the iterations is reported by `converged`.
Status deformSeat(const FitScene& scene, const std::vector<int>& triangleMaterial, const SeatedBody& body,
                  const DeformationOptions& options, SeatDeformation* out);

}  // namespace chairfit
