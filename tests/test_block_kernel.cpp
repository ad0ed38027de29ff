// The constant-strain triangle kernel inside the block solver (docs/method.md 5): patch test and
// objectivity under rigid motion.
#include <gtest/gtest.h>

#include <cmath>

#include "cdem/fem/block_solver.hpp"
#include "cdem/fem/cst_kernel.hpp"
#include "test_support.hpp"

using namespace cdem;

namespace {

// Principal values of the in-plane part of a stress.
std::array<double, 2> principal(const Stress& s) {
  const double c = 0.5 * (s.xx + s.yy), r = std::hypot(0.5 * (s.xx - s.yy), s.xy);
  return {c + r, c - r};
}

BlockSolver patch_block() {
  BlockSolver b;
  b.add_block("patch", test::perturbed_mesh(2.0, 1.5, 6, 5, 0.3), test::rock());
  b.finalize();
  return b;
}

}  // namespace

// Patch test: an affine velocity field v = A x over one step is an affine displacement increment;
// every element must get the exact stress C : sym(A) dt, and every interior node zero force.
// Tolerance 1e-10 relative: the only error is round-off in sums of a few terms.
TEST(BlockKernel, PatchTestAffineFieldGivesExactUniformStressAndZeroInteriorForce) {
  BlockSolver b = patch_block();
  const double A[2][2] = {{2e-4, -3e-4}, {1e-4, -5e-4}};  // general: stretch, shear and spin
  for (int n = 0; n < b.num_nodes(); ++n)
    for (int i = 0; i < 2; ++i) b.v[2 * n + i] = A[i][0] * b.x[2 * n] + A[i][1] * b.x[2 * n + 1];
  StepInfo s;
  s.dt = 1e-3;
  b.internal_forces(s);
  const Material& m = b.blocks()[0].material;
  const double exx = A[0][0] * s.dt, eyy = A[1][1] * s.dt, exy = 0.5 * (A[0][1] + A[1][0]) * s.dt;
  const double lam = m.K - 2 * m.G / 3;
  const Stress want{2 * m.G * exx + lam * (exx + eyy), 2 * m.G * eyy + lam * (exx + eyy), 2 * m.G * exy,
                    lam * (exx + eyy)};
  const double scale = std::abs(want.xx) + std::abs(want.yy) + std::abs(want.xy);
  for (int e = 0; e < b.num_elements(); ++e) {
    EXPECT_NEAR(b.stress[e].xx, want.xx, 1e-10 * scale) << "element " << e;
    EXPECT_NEAR(b.stress[e].yy, want.yy, 1e-10 * scale) << "element " << e;
    EXPECT_NEAR(b.stress[e].xy, want.xy, 1e-10 * scale) << "element " << e;
    EXPECT_NEAR(b.stress[e].zz, want.zz, 1e-10 * scale) << "element " << e;
  }
  // Interior nodes: the uniform stress is in equilibrium, so the gathered force vanishes. The force
  // scale is stress times a cell's edge length.
  const double fscale = scale * (2.0 / 6);
  int interior = 0;
  for (int n = 0; n < b.num_nodes(); ++n) {
    const double x = b.x0[2 * n], y = b.x0[2 * n + 1];
    if (x < 1e-9 || y < 1e-9 || x > 2 - 1e-9 || y > 1.5 - 1e-9) continue;
    ++interior;
    EXPECT_NEAR(b.f_int[2 * n], 0.0, 1e-10 * fscale) << "node " << n;
    EXPECT_NEAR(b.f_int[2 * n + 1], 0.0, 1e-10 * fscale) << "node " << n;
  }
  EXPECT_EQ(interior, 5 * 4);
  // The boundary forces are the tractions of that stress: their sum vanishes (equilibrium).
  double fx = 0, fy = 0;
  for (int n = 0; n < b.num_nodes(); ++n) fx += b.f_int[2 * n], fy += b.f_int[2 * n + 1];
  EXPECT_NEAR(fx, 0.0, 1e-10 * fscale);
  EXPECT_NEAR(fy, 0.0, 1e-10 * fscale);
}

namespace {
const Stress kPrestress{5e6, -2e6, 1.5e6, 1e6};

void prestress(BlockSolver& b) {
  for (auto& s : b.stress) s = kPrestress;
}
}  // namespace

// A rigid translation of a prestressed body changes no stress: the velocity gradient is zero.
TEST(BlockKernel, RigidTranslationOfPrestressedBodyLeavesStressUnchanged) {
  BlockSolver b = patch_block();
  prestress(b);
  StepInfo s;
  s.dt = 1e-4;
  for (int step = 0; step < 1000; ++step) {
    for (int n = 0; n < b.num_nodes(); ++n) b.v[2 * n] = 3.0, b.v[2 * n + 1] = -2.0;
    b.update_elements(s);
    for (int i = 0; i < 2 * b.num_nodes(); ++i) b.x[i] += s.dt * b.v[i];
  }
  for (int e = 0; e < b.num_elements(); ++e) {
    // Round-off only: the gradient of a constant field is a difference of equal products.
    EXPECT_NEAR(b.stress[e].xx, kPrestress.xx, 1e-9 * 5e6);
    EXPECT_NEAR(b.stress[e].yy, kPrestress.yy, 1e-9 * 5e6);
    EXPECT_NEAR(b.stress[e].xy, kPrestress.xy, 1e-9 * 5e6);
    EXPECT_NEAR(b.stress[e].zz, kPrestress.zz, 1e-9 * 5e6);
  }
}

// A rigid rotation through 90 degrees in 2000 steps: the Jaumann term (Hughes-Winget rotation,
// docs/method.md 5 Open) must carry the stress with the body, keep its principal values, and add no
// spurious strain. The nodes are moved by the exact rotation of each step's angle 2 atan(w/2).
TEST(BlockKernel, RigidRotationKeepsPrincipalStressesAndTurnsTheTensor) {
  BlockSolver b = patch_block();
  prestress(b);
  const int steps = 2000;
  StepInfo s;
  s.dt = 1e-3;
  const double omega = 0.5 * M_PI / (steps * s.dt);  // rad/s, approximately 90 degrees in all
  const double cx = 1.0, cy = 0.75;
  double total = 0;
  for (int step = 0; step < steps; ++step) {
    for (int n = 0; n < b.num_nodes(); ++n) {
      b.v[2 * n] = -omega * (b.x[2 * n + 1] - cy);
      b.v[2 * n + 1] = omega * (b.x[2 * n] - cx);
    }
    b.update_elements(s);
    const double w = omega * s.dt, phi = 2 * std::atan(0.5 * w);
    const double c = std::cos(phi), sn = std::sin(phi);
    for (int n = 0; n < b.num_nodes(); ++n) {
      const double dx = b.x[2 * n] - cx, dy = b.x[2 * n + 1] - cy;
      b.x[2 * n] = cx + c * dx - sn * dy;
      b.x[2 * n + 1] = cy + sn * dx + c * dy;
    }
    total += phi;
  }
  const auto p0 = principal(kPrestress);
  const double c = std::cos(total), sn = std::sin(total);
  const Stress want{c * c * kPrestress.xx - 2 * c * sn * kPrestress.xy + sn * sn * kPrestress.yy,
                    sn * sn * kPrestress.xx + 2 * c * sn * kPrestress.xy + c * c * kPrestress.yy,
                    c * sn * (kPrestress.xx - kPrestress.yy) + (c * c - sn * sn) * kPrestress.xy, kPrestress.zz};
  for (int e = 0; e < b.num_elements(); ++e) {
    const auto p = principal(b.stress[e]);
    // Principal values: the rotation is orthogonal to round-off; 2000 steps of it drift by
    // about 2000 ulps at most, so 1e-11 relative.
    EXPECT_NEAR(p[0], p0[0], 1e-11 * 6e6) << "element " << e;
    EXPECT_NEAR(p[1], p0[1], 1e-11 * 6e6) << "element " << e;
    // The tensor itself follows the exact rotation; the strain left by the nodes' round-off
    // is of order 1e-16 per step times the modulus, far below 1e-8 relative.
    EXPECT_NEAR(b.stress[e].xx, want.xx, 1e-8 * 6e6) << "element " << e;
    EXPECT_NEAR(b.stress[e].yy, want.yy, 1e-8 * 6e6) << "element " << e;
    EXPECT_NEAR(b.stress[e].xy, want.xy, 1e-8 * 6e6) << "element " << e;
    EXPECT_NEAR(b.stress[e].zz, want.zz, 1e-8 * 6e6) << "element " << e;
  }
  EXPECT_NEAR(total, 0.5 * M_PI, 1e-6);  // sanity: the body did turn by 90 degrees
}

// Without the rotation term the same motion would leave the stress behind: check that the
// test above would catch a kernel that ignored the spin (the stress must have changed a lot).
TEST(BlockKernel, RotationTermIsActuallyExercised) {
  BlockSolver b = patch_block();
  prestress(b);
  StepInfo s;
  s.dt = 1e-3;
  for (int n = 0; n < b.num_nodes(); ++n) {
    b.v[2 * n] = -100.0 * (b.x[2 * n + 1] - 0.75);
    b.v[2 * n + 1] = 100.0 * (b.x[2 * n] - 1.0);
  }
  b.update_elements(s);
  // One step of 0.1 rad: sxy changes by about w (sxx - syy) = 0.7 MPa.
  EXPECT_GT(std::abs(b.stress[0].xy - kPrestress.xy), 0.5e6);
}
