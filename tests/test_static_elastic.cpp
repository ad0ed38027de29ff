// Tests of the static CST reference solve (static_elastic.hpp; docs/cases.md case A, docs/method.md 5 and 9).
#include "cdem/fem/static_elastic.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "cdem/fem/errors.hpp"

namespace cdem {
namespace {

// Case A's material and geometry (docs/cases.md A).
constexpr double kH = 20, kRho = 2000, kE = 30e9, kNu = 0.25, kG = 9.81;

// A deterministic value in [-1, 1] from an integer, so the perturbed mesh is the same on every
// platform (std::uniform_real_distribution is not specified bit for bit).
double hash_unit(int i) {
  std::uint32_t h = static_cast<std::uint32_t>(i) * 2654435761u;
  h ^= h >> 15;
  h *= 2246822519u;
  h ^= h >> 13;
  return 2.0 * (h & 0xFFFFFF) / double(0xFFFFFF) - 1.0;
}

bool on_boundary(double x, double y, double x0, double y0, double x1, double y1) {
  const double eps = 1e-12 * std::max(x1 - x0, y1 - y0);
  return std::abs(x - x0) < eps || std::abs(x - x1) < eps || std::abs(y - y0) < eps || std::abs(y - y1) < eps;
}

// --- Patch test -----------------------------------------------------------------------------------
// Reference: a constant-strain element reproduces any affine displacement exactly (the patch test).
// With the boundary held at an affine field and no body force, the discrete solution is that field
// at every interior node, and every element carries the same stress D eps. Only rounding separates
// them: K here has a condition number of ~1e3, so 1e-10 relative leaves a wide margin while a wrong
// B, D or assembly term gives an O(1) error.
TEST(StaticElastic, PatchTestReproducesAffineFieldOnIrregularMesh) {
  const double Lx = 2, Ly = 1;
  const int nx = 8, ny = 5;
  TriMesh mesh = rectangle_mesh(0, 0, Lx, Ly, nx, ny, MeshPattern::alternating);
  // Move interior nodes by up to 0.3 of a cell so no two elements are alike.
  for (int a = 0; a < mesh.num_nodes(); ++a) {
    double& x = mesh.xy[2 * a];
    double& y = mesh.xy[2 * a + 1];
    if (on_boundary(x, y, 0, 0, Lx, Ly)) continue;
    x += 0.3 * (Lx / nx) * hash_unit(2 * a);
    y += 0.3 * (Ly / ny) * hash_unit(2 * a + 1);
  }
  ASSERT_NO_THROW(check_mesh(mesh, "patch mesh"));

  // u = u0 + A x with a general (non-symmetric) A: stretch, shear and a rotation part.
  const double u0[2] = {1e-3, -2e-3};
  const double A[2][2] = {{2e-3, 5e-4}, {-1e-3, -1.5e-3}};
  auto affine = [&](int a, int c) { return u0[c] + A[c][0] * mesh.xy[2 * a] + A[c][1] * mesh.xy[2 * a + 1]; };

  const int n = mesh.num_nodes();
  std::vector<std::uint8_t> fixed(2 * n, 0);
  std::vector<double> prescribed(2 * n, 0.0);
  int interior = 0;
  for (int a = 0; a < n; ++a) {
    if (!on_boundary(mesh.xy[2 * a], mesh.xy[2 * a + 1], 0, 0, Lx, Ly)) {
      ++interior;
      continue;
    }
    for (int c = 0; c < 2; ++c) {
      fixed[2 * a + c] = 1;
      prescribed[2 * a + c] = affine(a, c);
    }
  }
  ASSERT_EQ(interior, (nx - 1) * (ny - 1));

  const StaticSolution sol = solve_static_elastic(mesh, kE, kNu, 0.0, {0, 0}, fixed, prescribed);
  ASSERT_EQ(sol.u.size(), 2u * n);
  ASSERT_EQ(sol.stress.size(), mesh.tri.size());

  const double u_scale = 5e-3;  // |u| on this domain is a few 1e-3
  for (int a = 0; a < n; ++a)
    for (int c = 0; c < 2; ++c) EXPECT_NEAR(sol.u[2 * a + c], affine(a, c), 1e-10 * u_scale) << "node " << a;

  // Exact stress from eps = sym(A): sigma = 2G eps + lambda theta I, sigma_zz = lambda theta.
  const double G = shear_modulus(kE, kNu), lambda = bulk_modulus(kE, kNu) - 2 * G / 3;
  const double exx = A[0][0], eyy = A[1][1], exy = 0.5 * (A[0][1] + A[1][0]), theta = exx + eyy;
  const Stress exact{2 * G * exx + lambda * theta, 2 * G * eyy + lambda * theta, 2 * G * exy, lambda * theta};
  const double s_scale = std::abs(exact.xx) + std::abs(exact.yy) + std::abs(exact.xy);
  for (int e = 0; e < mesh.num_elements(); ++e) {
    const Stress& s = sol.stress[e];
    EXPECT_NEAR(s.xx, exact.xx, 1e-10 * s_scale) << "element " << e;
    EXPECT_NEAR(s.yy, exact.yy, 1e-10 * s_scale) << "element " << e;
    EXPECT_NEAR(s.xy, exact.xy, 1e-10 * s_scale) << "element " << e;
    // Plane strain: sigma_zz = nu (sigma_xx + sigma_yy), the header's contract.
    EXPECT_NEAR(s.zz, kNu * (s.xx + s.yy), 1e-10 * s_scale) << "element " << e;
  }
}

// --- Gravity column (docs/cases.md case A) -----------------------------------------------------------------
// The docs/cases.md closed form, sigma_xx = sigma_xy = 0, sigma_yy = -rho g (H - y), is the exact continuum
// stress of a plane-strain column whose sides and top are free. Its displacement is
//   u_x = nu (1 + nu) rho g (H - y)(x - xc) / E,
//   u_y = -rho g (1 - nu^2)/E (H y - y^2/2) + nu (1 + nu) rho g (x - xc)^2 / (2E),
// so the base does not stay flat: the Poisson bulge bends it by nu (1 + nu) rho g (x - xc)^2 / (2E),
// 10 um at the corners against the 123 um top settlement. Plain rollers (u_y = 0 on the base) therefore
// do NOT give the closed form (see RollersAloneDoNotGiveTheClosedForm). Holding the base nodes at the
// exact u_y trace, free in x (sigma_xy = 0 there, as rollers) and pinned in x at x = xc where u_x = 0,
// makes the closed form exact, and along x = xc it is the docs/cases.md formula itself.
struct ColumnErrors {
  double stress_yy;  // max over elements of |sigma_yy - exact| at the centroid, Pa
  double u_y;        // max over nodes of |u_y - exact|, m
  double residual_rel;
};

double column_uy(double x, double y, bool with_bulge) {
  const double xc = kH / 2;
  const double uy = -kRho * kG * (1 - kNu * kNu) / kE * (kH * y - y * y / 2);
  return uy + (with_bulge ? kNu * (1 + kNu) * kRho * kG * (x - xc) * (x - xc) / (2 * kE) : 0.0);
}

// Solves the 20 m column with `cells` x `cells` squares; the base held at the exact trace if
// `exact_base`, else on plain rollers. Errors are against the matching closed form (with the bulge
// term if exact_base; the x-independent docs/cases.md formula if not).
ColumnErrors solve_column(int cells, MeshPattern pattern, bool exact_base, StaticSolution* out = nullptr,
                          TriMesh* mesh_out = nullptr) {
  const TriMesh mesh = rectangle_mesh(0, 0, kH, kH, cells, cells, pattern);
  const int n = mesh.num_nodes();
  std::vector<std::uint8_t> fixed(2 * n, 0);
  std::vector<double> prescribed(2 * n, 0.0);
  int pinned = 0;
  for (int a = 0; a < n; ++a) {
    const double x = mesh.xy[2 * a], y = mesh.xy[2 * a + 1];
    if (y != 0) continue;
    fixed[2 * a + 1] = 1;
    prescribed[2 * a + 1] = column_uy(x, 0, exact_base);
    if (std::abs(x - kH / 2) < 1e-9) fixed[2 * a] = 1, ++pinned;  // stops the x translation
  }
  EXPECT_EQ(pinned, 1) << "need a base node at x = H/2: use an even cell count";
  StaticSolution sol = solve_static_elastic(mesh, kE, kNu, kRho, {0, -kG}, fixed, prescribed);

  ColumnErrors err{0, 0, sol.residual_rel};
  for (int e = 0; e < mesh.num_elements(); ++e) {
    double yc = 0;
    for (int a : mesh.tri[e]) yc += mesh.xy[2 * a + 1] / 3;
    err.stress_yy = std::max(err.stress_yy, std::abs(sol.stress[e].yy + kRho * kG * (kH - yc)));
  }
  for (int a = 0; a < n; ++a)
    err.u_y = std::max(err.u_y, std::abs(sol.u[2 * a + 1] - column_uy(mesh.xy[2 * a], mesh.xy[2 * a + 1], exact_base)));
  if (out) *out = std::move(sol);
  if (mesh_out) *mesh_out = mesh;
  return err;
}

// Reference: the exact continuum solution above. The CST stress is constant per element and the
// exact sigma_yy is linear, so the centroid error is first order (halves per refinement); nodal
// displacement converges at close to second order (measured 3.3x per halving in the max norm).
// The ratio bands reject a solver that stalls (ratio ~1, e.g. a wrong load or boundary) while
// allowing the pre-asymptotic scatter; the 40x40 bounds are ~1.4x the measured errors of the
// regular pattern (0.74% of rho g H and 0.25% of the top settlement).
TEST(StaticElastic, GravityColumnConvergesToClosedForm) {
  const double stress_scale = kRho * kG * kH;                      // 392 kPa at the base
  const double uy_scale = std::abs(column_uy(kH / 2, kH, false));  // 0.123 mm at the top
  for (MeshPattern pattern : {MeshPattern::regular, MeshPattern::alternating}) {
    SCOPED_TRACE(pattern == MeshPattern::regular ? "regular" : "alternating");
    const ColumnErrors coarse = solve_column(20, pattern, true);
    const ColumnErrors fine = solve_column(40, pattern, true);
    const double stress_ratio = coarse.stress_yy / fine.stress_yy, uy_ratio = coarse.u_y / fine.u_y;
    EXPECT_GT(stress_ratio, 1.8);
    EXPECT_LT(stress_ratio, 4.5);
    EXPECT_GT(uy_ratio, 3.0);
    EXPECT_LT(uy_ratio, 4.5);
    EXPECT_LT(fine.stress_yy, 0.01 * stress_scale);
    EXPECT_LT(fine.u_y, 0.0035 * uy_scale);
  }
}

// Reference: the same continuum argument. With a flat base the bulge term is suppressed, a
// self-equilibrated base traction appears, and the FE solution converges to a different field:
// the error against the x-independent formula stays at ~5% of the top settlement and ~10% of
// rho g H however fine the mesh (measured 5.9%/5.6%/5.5% at 20/40/80 cells). This guards the
// reasoning in the column test: if it ever converged, that reasoning (or the solver) is wrong.
TEST(StaticElastic, RollersAloneDoNotGiveTheClosedForm) {
  const double uy_scale = std::abs(column_uy(kH / 2, kH, false));
  const ColumnErrors coarse = solve_column(20, MeshPattern::regular, false);
  const ColumnErrors fine = solve_column(40, MeshPattern::regular, false);
  EXPECT_GT(fine.u_y, 0.03 * uy_scale);
  EXPECT_GT(fine.stress_yy, 0.05 * kRho * kG * kH);
  EXPECT_LT(coarse.u_y / fine.u_y, 1.2);  // no convergence
}

// Reference: the linear system itself. residual_rel is what the solver reports; CHOLMOD's backward
// error is ~1e-16 times the condition number (~1e3 here), so 1e-10 is a loose bound that still
// catches a bad solve. Independently of K, the explicit code's nodal force (docs/method.md 5, P13-P14:
// F_p = -sigma . sum of n L / 2 over the two edges at p, plus the lumped weight rho g S / 3) must
// vanish at every free dof: the static field is an equilibrium state of the explicit solver.
TEST(StaticElastic, ResidualIsTinyAndExplicitForcesBalance) {
  StaticSolution sol;
  TriMesh mesh;
  const ColumnErrors err = solve_column(40, MeshPattern::alternating, true, &sol, &mesh);
  EXPECT_LT(err.residual_rel, 1e-10);
  EXPECT_GT(err.residual_rel, 0.0);  // it was actually computed

  std::vector<double> force(mesh.xy.size(), 0.0);
  for (int e = 0; e < mesh.num_elements(); ++e) {
    const auto& t = mesh.tri[e];
    const double S = 0.5 * twice_signed_area(mesh, e);
    const Stress& s = sol.stress[e];
    for (int k = 0; k < 3; ++k) {  // edge k from t[k] to t[k+1]; outward normal times length for CCW
      const int a = t[k], b = t[(k + 1) % 3];
      const double nLx = mesh.xy[2 * b + 1] - mesh.xy[2 * a + 1], nLy = -(mesh.xy[2 * b] - mesh.xy[2 * a]);
      for (int p : {a, b}) {  // half the edge to each end
        force[2 * p] -= 0.5 * (s.xx * nLx + s.xy * nLy);
        force[2 * p + 1] -= 0.5 * (s.xy * nLx + s.yy * nLy);
      }
    }
    for (int a : t) force[2 * a + 1] += kRho * -kG * S / 3;
  }
  const double cell = kH / 40, node_weight = kRho * kG * cell * cell;  // weight carried by one node
  for (int a = 0; a < mesh.num_nodes(); ++a) {
    if (mesh.xy[2 * a + 1] == 0) continue;  // base nodes carry the support reaction
    EXPECT_NEAR(force[2 * a], 0.0, 1e-8 * node_weight) << "node " << a;
    EXPECT_NEAR(force[2 * a + 1], 0.0, 1e-8 * node_weight) << "node " << a;
  }
}

// --- Bad input ---------------------------------------------------------------------------------------
// Reference: rigid-body motions are in K's null space. With no supports all three are free and K is
// singular; the solve must refuse (InputError) and say why, rather than return garbage.
TEST(StaticElastic, NoSupportsRaisesInputError) {
  const TriMesh mesh = rectangle_mesh(0, 0, kH, kH, 4, 4, MeshPattern::regular);
  const std::vector<std::uint8_t> none(2 * mesh.num_nodes(), 0);
  try {
    solve_static_elastic(mesh, kE, kNu, kRho, {0, -kG}, none);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("not enough supports"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("3 of its 3"), std::string::npos) << e.what();
  }
}

// Reference: the same null-space argument, for partial supports. Base on rollers with no x pin
// leaves the x translation; one pinned node leaves the rotation about it.
TEST(StaticElastic, PartialSupportsNameTheFreeMotion) {
  const TriMesh mesh = rectangle_mesh(0, 0, kH, kH, 4, 4, MeshPattern::regular);
  std::vector<std::uint8_t> rollers(2 * mesh.num_nodes(), 0);
  for (int a = 0; a <= 4; ++a) rollers[2 * a + 1] = 1;  // base row: nodes 0..4
  try {
    solve_static_elastic(mesh, kE, kNu, kRho, {0, -kG}, rollers);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("translate rigidly along (1, 0)"), std::string::npos) << e.what();
  }
  std::vector<std::uint8_t> pin(2 * mesh.num_nodes(), 0);
  pin[0] = pin[1] = 1;  // node 0 at (0, 0)
  try {
    solve_static_elastic(mesh, kE, kNu, kRho, {0, -kG}, pin);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("rotate rigidly about (0, 0)"), std::string::npos) << e.what();
  }
}

// Reference: two triangles sharing only a node form a hinge, a mechanism with no rigid motion of
// the whole mesh; the support check cannot see it, so the factorisation must catch it.
TEST(StaticElastic, HingeMechanismRaisesInputError) {
  TriMesh mesh;
  mesh.xy = {0, 0, 1, 0, 1, 1, 2, 1, 2, 2};
  mesh.tri = {{0, 1, 2}, {2, 3, 4}};
  std::vector<std::uint8_t> fixed(2 * mesh.num_nodes(), 0);
  for (int d = 0; d < 4; ++d) fixed[d] = 1;  // nodes 0 and 1: the first triangle is held
  EXPECT_THROW(solve_static_elastic(mesh, kE, kNu, kRho, {0, -kG}, fixed), InputError);
}

// Reference: check_mesh's contract (mesh.hpp) and the header's: a clockwise triangle, a wrongly
// sized `fixed`, nu = 0.5 and a node in no element are all rejected as input errors.
TEST(StaticElastic, BadInputRaisesInputError) {
  TriMesh mesh = rectangle_mesh(0, 0, 1, 1, 2, 2, MeshPattern::regular);
  std::vector<std::uint8_t> fixed(2 * mesh.num_nodes(), 1);
  EXPECT_NO_THROW(solve_static_elastic(mesh, kE, kNu, kRho, {0, -kG}, fixed));  // all held: u = 0

  TriMesh inverted = mesh;
  std::swap(inverted.tri[0][1], inverted.tri[0][2]);
  EXPECT_THROW(solve_static_elastic(inverted, kE, kNu, kRho, {0, -kG}, fixed), InputError);

  EXPECT_THROW(solve_static_elastic(mesh, kE, kNu, kRho, {0, -kG}, std::vector<std::uint8_t>(3, 1)), InputError);
  EXPECT_THROW(solve_static_elastic(mesh, kE, 0.5, kRho, {0, -kG}, fixed), InputError);

  TriMesh orphan = mesh;
  orphan.xy.insert(orphan.xy.end(), {5.0, 5.0});
  std::vector<std::uint8_t> fixed_orphan(2 * orphan.num_nodes(), 1);
  fixed_orphan.back() = 0;
  EXPECT_THROW(solve_static_elastic(orphan, kE, kNu, kRho, {0, -kG}, fixed_orphan), InputError);
}

}  // namespace
}  // namespace cdem
