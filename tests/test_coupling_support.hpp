#pragma once
// Small scenes of the coupling tests: particle clusters, blocks, and the totals (momentum,
// angular momentum, energy) over particles and block nodes.
#include <array>
#include <cmath>
#include <memory>
#include <vector>

#include "cdem/coupling/point_edge_contacts.hpp"
#include "cdem/fem/block_solver.hpp"
#include "cdem/fem/constitutive.hpp"
#include "cdem/fem/cst_kernel.hpp"
#include "cdem/fem/energy.hpp"
#include "cdem/pcmm/particle_solver.hpp"

namespace cdem::test {

inline Material elastic(double rho, double E, double nu) {
  Material m;
  m.name = "elastic";
  m.rho = rho;
  m.K = bulk_modulus(E, nu);
  m.G = shear_modulus(E, nu);
  m.finalize();
  return m;
}

// A staggered (cross) lattice of nx x ny particles of radius r, rows sqrt(3) r apart and odd rows
// offset by r, first centre (x0, y0), moving at (vx, vy): every particle is in elements from the
// start, so the cluster is one elastic body.
inline std::unique_ptr<pcmm::ParticleSolver> cluster(const Material& m, double x0, double y0, int nx, int ny,
                                                     double r, double vx, double vy) {
  std::vector<pcmm::Disc> d;
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) d.push_back({x0 + 2 * r * i + (j % 2) * r, y0 + std::sqrt(3.0) * r * j, r});
  auto p = std::make_unique<pcmm::ParticleSolver>("cluster", m, d, 0.1 * r, 0.5 * r);
  p->finalize();
  for (int i = 0; i < p->size(); ++i) p->p.v[2 * i] = vx, p->p.v[2 * i + 1] = vy;
  return p;
}

// Rotates a mesh by `deg` about the origin.
inline TriMesh rotated(TriMesh m, double deg) {
  const double c = std::cos(deg * M_PI / 180), s = std::sin(deg * M_PI / 180);
  for (int n = 0; n < m.num_nodes(); ++n) {
    const double x = m.xy[2 * n], y = m.xy[2 * n + 1];
    m.xy[2 * n] = c * x - s * y, m.xy[2 * n + 1] = s * x + c * y;
  }
  return m;
}

// Strain energy of a particle set summed over its elements, sum_e S_e / N_e * w(sigma_e): the
// energy the element forces store (each element's force is divided by N_e, P14), so the one that
// a conservation test must count. The ledger's particle estimate (volume m_p / rho at the mean
// particle stress) smooths it, and swings by a few percent in a vibrating cluster.
inline double element_strain_energy(const pcmm::ParticleSolver& p) {
  const auto& keys = p.elements().keys();
  const auto& n = p.elements().n();
  double u = 0;
  for (std::size_t e = 0; e < keys.size(); ++e) {
    const int t[3] = {keys[e][0], keys[e][1], keys[e][2]};
    double xe[6];
    gather_corners(p.p.x.data(), t, xe);
    u += 0.5 * cst_gradients(xe).twice_area / n[e] * strain_energy_density(p.element_stress()[e], p.material());
  }
  return u;
}

// Totals over every point of the solvers given: momentum, angular momentum about the origin,
// and sum m |v| (the scale of the momentum test).
struct Totals {
  double px = 0, py = 0, L = 0, m_abs_v = 0;
};
inline void add_points(Totals& t, const std::vector<double>& m, const std::vector<double>& x,
                       const std::vector<double>& v) {
  for (std::size_t i = 0; i < m.size(); ++i) {
    t.px += m[i] * v[2 * i], t.py += m[i] * v[2 * i + 1];
    t.L += m[i] * (x[2 * i] * v[2 * i + 1] - x[2 * i + 1] * v[2 * i]);
    t.m_abs_v += m[i] * std::hypot(v[2 * i], v[2 * i + 1]);
  }
}
inline Totals totals(const BlockSolver* b, const pcmm::ParticleSolver* p) {
  Totals t;
  if (b) add_points(t, b->mass, b->x, b->v);
  if (p) add_points(t, p->p.mass, p->p.x, p->p.v);
  return t;
}

}  // namespace cdem::test
