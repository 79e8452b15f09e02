// Internal to seat_deformation.cpp: the mass-spring system of the voxelised chair and its two solvers
// (Mao et al. 2021, Sec 5.3, eq. 6). Not a public header.
//
// Nodes at voxel centres; springs to the 6 face neighbours (axial, rest length h) and the 12 edge
// neighbours (face diagonals, h sqrt 2); the 8 corner diagonals are left out (the face diagonals already
// give the lattice shear stiffness). Spring force along the spring's rest direction n, positive in
// compression:
//   P = c L0 sigma(q eps) / q,   eps = -(u_j - u_i) . n / L0,
// sigma the material's stress-strain curve (Pa), q = 1 for axial and 2 for diagonal springs (a diagonal
// sees half the strain of an axial spring in uniaxial compression, so with q = 2 both follow the same
// curve and a block keeps the curve's shape also in the plateau and densification). In the linear range
// this is Hooke's law (eq. 6) with K = c E (see seat_deformation.cpp for c).
// Geometrically linear (the strain is the displacement projected on the rest direction, eq. 6 with the
// current direction replaced by the rest one): a cushion under a seated body compresses a lot but
// rotates little, and with the current direction a strongly compressed lattice buckles (a column of
// springs squeezed past the plateau lowers its energy by shearing sideways). Linear geometry with a
// monotone stress-strain curve makes the energy convex: the steady state is unique and both solvers
// find the same one.
//
// Contact springs (the body's soft tissue) join a node to a rigid body that translates along the
// contact normal by delta (the body sinking into the seat) and may pitch by phi: engagement
// g = depth + delta + lever phi + u . n, force
// A sigma_t(g / t) for g > 0 (A the node's face area, sigma_t the tissue's stress-strain curve, t the
// tissue's thickness there) pushing the node along -n and the body back along its delta. A body's delta is either
// given or an unknown loaded by `load` (the weight share it must put on the seat).
#pragma once
#include <cstdint>
#include <vector>

#include <glm/glm.hpp>

namespace chairfit::detail {

// A material's stress-strain curve for the solvers: the piecewise-linear preset averaged over a strain
// window of +-halfWidth (a box filter), which rounds its kinks so that the stress has a continuous slope
// and Newton's method converges; away from the kinks (e.g. at the defining 25% point) it is unchanged.
struct StressCurve {        // compression positive, Pa
  std::vector<double> strain, stress;
  double tensionModulus = 0;
  double halfWidth = 0.01;
  // Call after filling strain / stress / tensionModulus.
  void prepare();
  // Stress at `eps`, and its slope d(stress)/d(eps) in *slope.
  double eval(double eps, double* slope) const;
  // The strain energy density up to `eps`: the integral of the stress from 0 (J/m^3).
  double energy(double eps) const;

 private:
  std::vector<double> int1_, int2_;  // first and second integrals of the raw curve at the points
  double raw(double x) const;        // the piecewise-linear curve
  double rawInt1(double x) const;
  double rawInt2(double x) const;
};

struct Spring {
  int32_t i = 0, j = 0;
  float restLength = 0, c = 0, q = 1;
  int32_t curve = 0;
};

enum NodeState : uint8_t { kFree = 0, kFixed = 1, kPrescribed = 2 };

struct RigidBody {
  double load = 0;    // N along its delta (free bodies)
  double mass = 1;    // kg (dynamic solver)
  bool free = false;  // false: delta is given
};

struct SpringSystem {
  std::vector<glm::dvec3> rest;    // node rest positions
  std::vector<uint8_t> state;      // NodeState
  std::vector<glm::dvec3> target;  // prescribed displacement (state kPrescribed)
  std::vector<double> mass;        // kg
  std::vector<glm::dvec3> external;  // N
  // Contact springs (contactArea 0: none); on fixed nodes they still push their body.
  std::vector<double> contactArea, contactDepth;
  std::vector<glm::dvec3> contactNormal;
  std::vector<int8_t> contactBody;  // -1: depth alone (no body)
  // A second body degree of freedom per contact with a lever: g += contactLever * delta[contactBody2]
  // (the body's pitch: radians times the contact's distance in front of the pivot).
  std::vector<int8_t> contactBody2;
  std::vector<double> contactLever;
  std::vector<RigidBody> bodies;
  std::vector<Spring> springs;
  std::vector<StressCurve> curves;
  StressCurve tissue;              // the contact springs' law (strain = engagement / contactThickness)
  std::vector<double> contactThickness;  // per node: the tissue layer's thickness (m)
  double anchor = 0;               // N/m: every free node's weak tie to its rest position (no mechanisms)
  size_t size() const { return rest.size(); }
  void resize(size_t n);
};

struct SystemState {
  std::vector<glm::dvec3> u;  // node displacements
  std::vector<double> delta;  // body translations
};

struct SolveSettings {
  int maxIterations = 20000;  // Newton iterations (static) or time steps (dynamic)
  double tolerance = 1e-4;    // |residual| <= tolerance * |applied and reaction forces|
};

struct SolveResult {
  int iterations = 0;         // Newton iterations / time steps
  int innerIterations = 0;    // conjugate-gradient iterations (static)
  bool converged = false;
  double relativeResidual = 0;
};

// Engagement of node i's contact spring (> 0: pressing), and its force (>= 0, N).
double contactEngagement(const SpringSystem& s, const SystemState& x, size_t i);
double contactForce(const SpringSystem& s, const SystemState& x, size_t i);

// The force on every node: springs + anchors + contact springs + external loads; *springOnly (optional)
// the springs' part alone (the reaction at prescribed nodes); *bodyForce (optional) per body its load
// minus the contact forces on it.
void nodeForces(const SpringSystem& s, const SystemState& x, std::vector<glm::dvec3>* total,
                std::vector<glm::dvec3>* springOnly = nullptr, std::vector<double>* bodyForce = nullptr);

// The potential energy: springs (c L0^2 / q^2 times the curve's energy density at q eps), anchors,
// contact springs, minus the work of the external loads and the free bodies' loads. nodeForces is minus
// its gradient.
double potentialEnergy(const SpringSystem& s, const SystemState& x);

// Static equilibrium: Newton's method on the (convex) potential energy with the exact tangent
// stiffness, each step solved by block-Jacobi preconditioned conjugate gradients (inexact: relative
// tolerance <= 0.1, tighter near the solution), then a backtracking Armijo line search on the energy.
// `x` holds the start and gets the solution.
SolveResult solveStatic(const SpringSystem& s, const SolveSettings& settings, SystemState* x);

// The paper's dynamic solve: m a = f(u) - d v integrated by the explicit midpoint method (RK2) until the
// residual and the motion are tiny. Time step 0.3 / omega_max (Gershgorin bound of the tangent, renewed
// every 100 steps); mass-proportional damping, critical for a Rayleigh-quotient estimate of the slow
// modes still settling.
SolveResult solveDynamic(const SpringSystem& s, const SolveSettings& settings, SystemState* x);

}  // namespace chairfit::detail
