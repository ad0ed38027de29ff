// Case A of docs/cases.md: a 20 m x 20 m elastic rock column under gravity, bottom fixed, brought to
// static equilibrium by local damping.
//
// Along x = 10 m the profile is compared with
//   - the closed form for free sides in plane strain: sigma_yy = -rho g (H - y),
//     u_y = -rho g (1 - nu^2) / E (H y - y^2 / 2);
//   - the precise reference: a static linear FEM solve of the same scene (bottom fixed in x and
//     y, so the field is two-dimensional near the base) on a fine mesh, with SuiteSparse CHOLMOD.
//
// Sample runs:
//   gravity_column                   level 0 (1 m cells), out/gravity_column
//   gravity_column --level 2 --out out/gc_l2
#include <cmath>
#include <fstream>

#include "case.hpp"
#include "cdem/fem/block_builder.hpp"
#include "cdem/fem/static_elastic.hpp"

using namespace cdem;

int main(int argc, char** argv) {
  return case_main([&] {
    // 1. Options, scene and the explicit run to equilibrium.
    CaseRun run(parse_case_options("gravity_column", argc, argv));
    run.run();

    // 2. The CHOLMOD reference: the same block and supports, two levels finer (at least level 4).
    const Scene& s = run.scene();
    const BlockSpec& bs = s.blocks.at(0);
    const Material& m = s.materials.at(bs.material);
    const int ref_level = std::max(run.options().level + 2, 4);
    BlockSolver ref;
    ref.add_block(bs.name, build_mesh(bs.mesh, ref_level, s.file), m);
    std::vector<std::uint8_t> fixed(2 * ref.num_nodes(), 0);
    for (const auto& bc : s.boundaries)
      for (int n : select_nodes(ref, bc.where))
        for (int c = 0; c < 2; ++c) fixed[2 * n + c] |= bc.fix[c];
    ref.finalize();
    TriMesh fine{ref.x0, ref.tri};
    const StaticSolution sol = solve_static_elastic(fine, m.E(), m.nu(), m.rho, {s.gravity[0], s.gravity[1]}, fixed);
    for (int i = 0; i < 2 * ref.num_nodes(); ++i) ref.x[i] = ref.x0[i] + sol.u[i];
    ref.stress = sol.stress;

    // 3. Errors along the profile line.
    const double H = bs.mesh.origin[1] + bs.mesh.size[1], g = -s.gravity[1];
    std::vector<double> uy, uy_cf, uy_ref, syy, syy_cf;
    std::ofstream out(run.options().out + "/profile_reference.csv");
    out.precision(10);
    out << "y,uy_closed,syy_closed,uy_ref,syy_ref\n";
    for (const ProfileRow& r : run.monitors().profile()) {
      const MaterialPoint p = locate(ref, s.profile.x, r.y);
      uy.push_back(r.uy);
      syy.push_back(r.syy);
      uy_cf.push_back(-m.rho * g * (1 - m.nu() * m.nu()) / m.E() * (H * r.y - 0.5 * r.y * r.y));
      syy_cf.push_back(-m.rho * g * (H - r.y));
      uy_ref.push_back(point_value(ref, p, "uy"));
      out << r.y << "," << uy_cf.back() << "," << syy_cf.back() << "," << uy_ref.back() << ","
          << point_value(ref, p, "syy") << "\n";
    }
    out.close();  // the plot in finish() reads it
    run.error("sigma_yy_rel_l2", rel_l2(syy, syy_cf));
    run.error("uy_rel_l2", rel_l2(uy, uy_cf));
    run.error("uy_rel_l2_ref", rel_l2(uy, uy_ref));
    // How far the closed form itself is from the fine reference: the base restraint's share.
    run.value("closed_form_vs_ref_uy_rel_l2", rel_l2(uy_cf, uy_ref));
    run.value("uy_top_mm", 1e3 * uy.back());
    run.value("uy_top_ref_mm", 1e3 * uy_ref.back());
    run.value("uy_top_closed_mm", 1e3 * uy_cf.back());
    run.value("reference_level", ref_level);
    run.value("reference_residual_rel", sol.residual_rel);
    run.finish();
  });
}
