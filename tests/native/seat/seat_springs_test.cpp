// The seat's mass-spring system (seat/seat_springs.h) on systems small enough to solve by hand: a spring
// pair, the same pair in a foam's plateau, and a three-mass chain, each by both solvers (Newton-CG and
// the paper's midpoint-method dynamics), against the hand solution.
#include <gtest/gtest.h>

#include <cmath>

#include "seat/seat_springs.h"

using namespace chairfit::detail;

namespace {

// A straight stress-strain curve sigma = E eps in compression and tension (Pa).
StressCurve linearCurve(double E) {
  StressCurve c;
  c.strain = {0.0, 1.0};
  c.stress = {0.0, E};
  c.tensionModulus = E;
  c.prepare();
  return c;
}

// Nodes along +X, h apart, node 0 fixed; axial springs (q = 1) between neighbours with the given c
// (metres: the spring's stiffness is c E); no anchors; 1 kg masses for the dynamic solver.
SpringSystem chain(int nodes, double h, const std::vector<float>& c) {
  SpringSystem s;
  s.resize(size_t(nodes));
  for (int i = 0; i < nodes; ++i) {
    s.rest[i] = glm::dvec3(i * h, 0, 0);
    s.mass[i] = 1.0;
  }
  s.state[0] = kFixed;
  for (int i = 0; i + 1 < nodes; ++i) {
    Spring sp;
    sp.i = i;
    sp.j = i + 1;
    sp.restLength = float(h);
    sp.c = c[size_t(i)];
    sp.q = 1;
    sp.curve = 0;
    s.springs.push_back(sp);
  }
  s.anchor = 0;
  return s;
}

SystemState solve(const SpringSystem& s, bool dynamic) {
  SolveSettings st;
  st.tolerance = 1e-8;
  st.maxIterations = dynamic ? 400000 : 100;
  SystemState x;
  const SolveResult r = dynamic ? solveDynamic(s, st, &x) : solveStatic(s, st, &x);
  EXPECT_TRUE(r.converged) << (dynamic ? "dynamic" : "static") << " residual " << r.relativeResidual;
  return x;
}

}  // namespace

// A spring pair, linear material:
//
//   [0] fixed ----- c E ----- [1] <-- F
//    x = 0                     x = h
//
// The spring's force is c L0 sigma(eps) = c L0 E (-u1 / L0) = -c E u1, so u1 = -F / (c E).
// E = 10 kPa, c = 0.01 m (k = 100 N/m), F = 0.1 N: u1 = -1 mm (the spring shortened by 10%).
TEST(SeatSprings, SpringPairByHand) {
  SpringSystem s = chain(2, 0.01, {0.01f});
  s.curves = {linearCurve(1e4)};
  s.external[1] = glm::dvec3(-0.1, 0, 0);
  for (bool dynamic : {false, true}) {
    const SystemState x = solve(s, dynamic);
    EXPECT_NEAR(x.u[1].x, -1e-3, 1e-8) << dynamic;
    EXPECT_EQ(x.u[0], glm::dvec3(0));
    EXPECT_NEAR(x.u[1].y, 0.0, 1e-12);
  }
}

// The same pair with a foam-like curve: slope 10 kPa up to 10% strain, then a plateau of slope 1 kPa
//
//   stress (Pa)
//   1400 |                              ___---
//   1000 |        ______-------^^^^^^^^
//        |      /
//      0 +-----+------------------------------ strain
//        0    0.1                         0.5
//
// c = 1 m, L0 = 10 mm: the force is c L0 sigma = 0.01 sigma. F = 12 N needs sigma = 1200 Pa, on the
// plateau at eps = 0.1 + 200 / 1000 = 0.3 (far from the kink, so the solver's 1% rounding of the curve
// does not touch it): u1 = -0.3 x 10 mm = -3 mm.
TEST(SeatSprings, SpringPairOnTheFoamPlateauByHand) {
  SpringSystem s = chain(2, 0.01, {1.0f});
  StressCurve foam;
  foam.strain = {0.0, 0.1, 0.5};
  foam.stress = {0.0, 1000.0, 1400.0};
  foam.tensionModulus = 1e4;
  foam.prepare();
  s.curves = {foam};
  s.external[1] = glm::dvec3(-12.0, 0, 0);
  for (bool dynamic : {false, true}) {
    const SystemState x = solve(s, dynamic);
    EXPECT_NEAR(x.u[1].x, -3e-3, 1e-8) << dynamic;
  }
}

// A three-mass chain pulled at its end:
//
//   [0] fixed --- k1 --- [1] --- k2 --- [2] --- k3 --- [3] --> F
//
// Every spring carries F, so u1 = F / k1, u2 = u1 + F / k2, u3 = u2 + F / k3. E = 10 kPa and
// c = 0.01, 0.02, 0.04 m give k = 100, 200, 400 N/m; F = 0.1 N: u = 1, 1.5, 1.75 mm.
TEST(SeatSprings, ThreeMassChainByHand) {
  SpringSystem s = chain(4, 0.01, {0.01f, 0.02f, 0.04f});
  s.curves = {linearCurve(1e4)};
  s.external[3] = glm::dvec3(0.1, 0, 0);
  for (bool dynamic : {false, true}) {
    const SystemState x = solve(s, dynamic);
    EXPECT_NEAR(x.u[1].x, 1.0e-3, 1e-8) << dynamic;
    EXPECT_NEAR(x.u[2].x, 1.5e-3, 1e-8) << dynamic;
    EXPECT_NEAR(x.u[3].x, 1.75e-3, 1e-8) << dynamic;
    // The spring forces balance the load at every free node.
    std::vector<glm::dvec3> total, spring;
    nodeForces(s, x, &total, &spring);
    for (int i = 1; i <= 3; ++i) EXPECT_NEAR(glm::length(total[i]), 0.0, 1e-8) << i;
    // The first spring pulls the fixed node towards the load with the whole load (its support holds it back).
    EXPECT_NEAR(spring[0].x, 0.1, 1e-8);
  }
}

// A prescribed displacement: node 2 of the chain moved by 3 mm, node 1 free between two springs
// k1 = 100 N/m and k2 = 200 N/m in series: u1 = 3 mm x k2 / (k1 + k2) = 2 mm, and the reaction at
// node 2 is k1 k2 / (k1 + k2) x 3 mm = 0.2 N.
TEST(SeatSprings, PrescribedEndByHand) {
  SpringSystem s = chain(3, 0.01, {0.01f, 0.02f});
  s.curves = {linearCurve(1e4)};
  s.state[2] = kPrescribed;
  s.target[2] = glm::dvec3(3e-3, 0, 0);
  for (bool dynamic : {false, true}) {
    const SystemState x = solve(s, dynamic);
    EXPECT_NEAR(x.u[1].x, 2e-3, 1e-8) << dynamic;
    EXPECT_NEAR(x.u[2].x, 3e-3, 0.0) << dynamic;
    std::vector<glm::dvec3> total, spring;
    nodeForces(s, x, &total, &spring);
    EXPECT_NEAR(spring[2].x, -0.2, 1e-8) << dynamic;  // the springs pull node 2 back
  }
}
