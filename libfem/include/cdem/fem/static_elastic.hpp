#pragma once
// A linear elastic static solve on a block mesh: the fine-mesh reference that the explicit
// solvers' gravity-column case is compared against (docs/cases.md case A, docs/method.md 5 and 9).
// It uses the same constant-strain triangle as the explicit kernel, so the only difference
// between the two is how equilibrium is reached (a direct sparse Cholesky here, damped
// time stepping there).
#include <array>
#include <cstdint>
#include <vector>

#include "cdem/fem/material.hpp"
#include "cdem/fem/mesh.hpp"

namespace cdem {

struct StaticSolution {
  std::vector<double> u;        // nodal displacement, 2 per node (interleaved), m
  std::vector<Stress> stress;   // per element: xx, yy, xy and zz = nu (xx + yy) (plane strain), Pa
  double residual_rel = 0;      // ||K u - f|| / ||f|| over the free dofs, as solved
};

// Plane-strain static solve with constant-strain triangles.
// - K is assembled sparse from B (shape-function gradients) and D (plane strain, lambda = K - 2G/3,
//   2G on the deviatoric part), the same element as the explicit code (docs/method.md 5).
// - The body force rho * gravity is lumped as rho * g * S / 3 on each element corner, matching the
//   lumped mass rho S / 3 of docs/method.md 9, so the explicit run settles to this discrete solution.
// - A dof with fixed[2 * node + c] != 0 is held at 0. It is eliminated from the system, not
//   penalised, so the residual is that of the reduced system.
// - Solved with CHOLMOD (supernodal LL^T) through Eigen's CholmodSupport.
// Throws InputError on a bad mesh (check_mesh), out-of-range moduli, wrongly sized arrays, a node
// in no element, or a singular system (too few supports: the message names the free rigid motion).
StaticSolution solve_static_elastic(const TriMesh& mesh, double E, double nu, double rho,
                                    std::array<double, 2> gravity, const std::vector<std::uint8_t>& fixed);

// As above, but a fixed dof is held at prescribed[2 * node + c] instead of 0 (`prescribed` has 2
// values per node; those at free dofs are ignored). K_fp u_p moves to the right-hand side.
StaticSolution solve_static_elastic(const TriMesh& mesh, double E, double nu, double rho,
                                    std::array<double, 2> gravity, const std::vector<std::uint8_t>& fixed,
                                    const std::vector<double>& prescribed);

}  // namespace cdem
