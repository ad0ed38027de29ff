#pragma once
// Small builders shared by the tests.
#include <cmath>

#include <nlohmann/json.hpp>

#include "cdem/fem/block_solver.hpp"

namespace cdem::test {

inline Material rock(MaterialModel model = MaterialModel::elastic) {
  Material m;
  m.name = "rock";
  m.model = model;
  m.rho = 2500;
  m.K = bulk_modulus(30e9, 0.25);
  m.G = shear_modulus(30e9, 0.25);
  m.C = 3e6, m.T = 1e6, m.phi_deg = 40;
  m.finalize();
  return m;
}

// A rectangle mesh whose interior nodes are moved by up to `amount` of a cell, deterministically,
// so that no element is a right triangle and patch tests mean something.
inline TriMesh perturbed_mesh(double Lx, double Ly, int nx, int ny, double amount) {
  TriMesh m = rectangle_mesh(0, 0, Lx, Ly, nx, ny, MeshPattern::alternating);
  const double hx = Lx / nx, hy = Ly / ny;
  for (int n = 0; n < m.num_nodes(); ++n) {
    const double x = m.xy[2 * n], y = m.xy[2 * n + 1];
    if (x < 1e-12 || y < 1e-12 || x > Lx - 1e-12 || y > Ly - 1e-12) continue;
    m.xy[2 * n] += amount * hx * std::sin(12.9898 * n);
    m.xy[2 * n + 1] += amount * hy * std::cos(78.233 * n);
  }
  return m;
}

// A scene of one body `b` of material "rock" (from `materials`), modelled by the particle model
// "regular": nx x ny particles of radius r on a lattice of spacing 2r from the origin, delta r.
inline nlohmann::json particle_lattice_scene(int nx, int ny, double r, const nlohmann::json& materials, double t_end) {
  const double Lx = 2 * r * (nx - 1), Ly = 2 * r * (ny - 1);
  return {{"name", "lattice"},
          {"materials", materials},
          {"blocks",
           {{{"name", "b"}, {"material", "rock"},
             {"mesh", {{"rectangle", {{"origin", {0, 0}}, {"size", {Lx, Ly}}, {"cells", {nx - 1, ny - 1}}}}}}}}},
          {"models",
           {{"regular",
             {{"body", "b"}, {"delta", r},
              {"packing", {{"type", "regular"}, {"radius", r}, {"first", {0, 0}}, {"count", {nx, ny}}}}}}}},
          {"time", {{"t_end", t_end}}}};
}

}  // namespace cdem::test
