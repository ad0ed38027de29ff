// Case A's statics: the explicit solver with local damping must converge to the same discrete
// equilibrium as the implicit CHOLMOD solve of the same mesh, and both to the closed form.
#include <gtest/gtest.h>

#include <cmath>

#include "cdem/fem/block_builder.hpp"
#include "cdem/fem/monitors.hpp"
#include "cdem/fem/scene.hpp"
#include "cdem/fem/scheduler.hpp"
#include "cdem/fem/static_elastic.hpp"

using namespace cdem;

TEST(Statics, ExplicitGravityColumnReachesTheCholmodEquilibriumOfTheSameMesh) {
  const Scene scene = load_scene(std::string(CDEM_SOURCE_DIR) + "/scenes/gravity_column.json");
  BlockSolver b;
  build_blocks(scene, 0, b);
  Scheduler s;
  s.add(&b);
  const RunResult r = s.run(scene.time);
  ASSERT_TRUE(r.reached_equilibrium) << "ratio " << r.equilibrium_ratio;

  const Material& m = b.blocks()[0].material;
  std::vector<std::uint8_t> fixed(2 * b.num_nodes(), 0);
  for (int n = 0; n < b.num_nodes(); ++n)
    for (int c = 0; c < 2; ++c) fixed[2 * n + c] = b.dofs.kind[2 * n + c] == DofKind::fixed;
  const StaticSolution sol =
      solve_static_elastic(TriMesh{b.x0, b.tri}, m.E(), m.nu(), m.rho, {scene.gravity[0], scene.gravity[1]}, fixed);
  double umax = 0, diff = 0;
  for (int i = 0; i < 2 * b.num_nodes(); ++i) {
    umax = std::max(umax, std::abs(sol.u[i]));
    diff = std::max(diff, std::abs(b.x[i] - b.x0[i] - sol.u[i]));
  }
  RecordProperty("max_displacement_difference_rel", std::to_string(diff / umax));
  // Same mesh, same discrete equations: what is left is the geometric nonlinearity of the updated
  // Lagrangian explicit run against the small-strain solve, of the order of the strain itself:
  // at most rho g H / E = 1.31e-5 at the base (the scene's 2000 kg/m^3, 20 m, 30 GPa), and the
  // distance from equilibrium at the stopping ratio 1e-7 (force), an order below. Bound: twice the
  // largest strain, 2.6e-5, for displacements and stresses alike; measured 6e-6 of the largest.
  const double bound = 2 * m.rho * 9.81 * 20 / m.E();
  EXPECT_LT(diff / umax, bound);
  double smax = 0, sdiff = 0;
  for (int e = 0; e < b.num_elements(); ++e) {
    smax = std::max(smax, std::abs(sol.stress[e].yy));
    sdiff = std::max(sdiff, std::abs(b.stress[e].yy - sol.stress[e].yy));
  }
  RecordProperty("max_syy_difference_rel", std::to_string(sdiff / smax));
  EXPECT_LT(sdiff / smax, bound);
}
