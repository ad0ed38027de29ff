#include "cdem/fem/block_output.hpp"

#include "cdem/fem/vtk_io.hpp"

namespace cdem {

void write_block_frame(const std::string& path, const BlockSolver& b) {
  const int nn = b.num_nodes(), ne = b.num_elements();
  Field disp{"displacement", 2, {}}, vel{"velocity", 2, b.v};
  disp.values.resize(2 * nn);
  for (int i = 0; i < 2 * nn; ++i) disp.values[i] = b.x[i] - b.x0[i];
  Field psxx{"sxx", 1, {}}, psyy{"syy", 1, {}}, psxy{"sxy", 1, {}}, pszz{"szz", 1, {}}, pmean{"mean_stress", 1, {}},
      pgam{"plastic_strain", 1, {}};
  for (int n = 0; n < nn; ++n) {
    const Stress s = b.nodal_stress(n);
    psxx.values.push_back(s.xx);
    psyy.values.push_back(s.yy);
    psxy.values.push_back(s.xy);
    pszz.values.push_back(s.zz);
    pmean.values.push_back((s.xx + s.yy + s.zz) / 3);
    pgam.values.push_back(b.nodal_plastic_strain(n));
  }
  Field csxx{"sxx", 1, {}}, csyy{"syy", 1, {}}, csxy{"sxy", 1, {}}, cszz{"szz", 1, {}}, cmean{"mean_stress", 1, {}},
      cgam{"plastic_strain", 1, b.plastic_strain}, cyield{"yield", 1, {}};
  for (int e = 0; e < ne; ++e) {
    const Stress& s = b.stress[e];
    csxx.values.push_back(s.xx);
    csyy.values.push_back(s.yy);
    csxy.values.push_back(s.xy);
    cszz.values.push_back(s.zz);
    cmean.values.push_back((s.xx + s.yy + s.zz) / 3);
    cyield.values.push_back(static_cast<double>(b.region[e]));
  }
  write_vtu(path, b.x, b.tri, {disp, vel, psxx, psyy, psxy, pszz, pmean, pgam},
            {csxx, csyy, csxy, cszz, cmean, cgam, cyield});
}

}  // namespace cdem
