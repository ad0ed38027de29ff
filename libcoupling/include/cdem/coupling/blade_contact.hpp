#pragma once
// The soil-blade contact of case D: every particle of a set against the boundary edges of a block
// set, through the point-edge spring of METHOD.md 8 (P17-P24) with the shared spring law of
// libcoupling/spring.hpp. A minimal contact set for the blade_soil case (apps/blade_soil.cpp), written while the general
// particle-edge contact of libcoupling was not yet there; it is meant to give way to it.
//
// - Broad phase: the boundary edges go into a cell grid each step (the blade moves); a particle
//   looks only at the edges of its own cell.
// - One contact per particle and block set, with the closest boundary feature: an edge (P17, the
//   projection inside it, -R < d < R), or a vertex (the projection falls outside every nearby edge
//   and the particle is within R of the vertex: the normal then points from the vertex to the
//   particle, and the vertex node takes the whole reaction). So a particle crossing from one edge
//   to the next, or rounding a corner, keeps one spring whose normal turns continuously.
// - History is keyed by the particle (its index never changes): the spring survives edge-to-edge
//   hand-over and is forgotten when the particle leaves contact.
// - Force split P23-P24: the particle takes F, the edge nodes -w_i F and -w_j F; computed per
//   particle in parallel (each writes its own entry), the node sums serially in particle order, so
//   the result is the same on any thread count and momentum is conserved to round-off.
#include <array>
#include <string>
#include <vector>

#include "cdem/coupling/spring.hpp"
#include "cdem/fem/block_solver.hpp"
#include "cdem/fem/solver.hpp"
#include "cdem/pcmm/particle_solver.hpp"

namespace cdem::coupling {

// Spring parameters per unit thickness; C and T act on the area A = 2 R of each particle.
struct ContactLaw {
  double kn = 0, ks = 0;       // N/m
  double cohesion = 0, tension = 0;  // Pa
  double phi_deg = 0;          // friction angle
};

class SoilBladeContact final : public Solver {
 public:
  // `blade_driven`: every blade node is driven (a rigid blade), so its masses do not enter the
  // spring's stable step.
  SoilBladeContact(pcmm::ParticleSolver& soil, BlockSolver& blade, const ContactLaw& law, bool blade_driven);

  std::string name() const override { return "soil-blade contact"; }
  // The spring limit of METHOD.md 11: 2 sqrt(mu / K_n), mu the smallest reduced mass of a
  // particle and a blade node.
  DtEstimate stable_dt() const override;
  void clear_forces() override {}
  void contact_forces(const StepInfo& s) override;
  void integrate(const StepInfo&) override {}

  int active() const { return active_; }
  // The force the soil puts on the blade in the last step (sum over the blade nodes), N per m.
  const std::array<double, 2>& blade_force() const { return blade_force_; }

 private:
  void build_edge_grid();
  pcmm::ParticleSolver& soil_;
  BlockSolver& blade_;
  ContactLaw law_;
  double tan_phi_;
  DtEstimate dt_;
  std::vector<std::array<int, 2>> edges_;  // boundary edges, oriented as in their counter-clockwise triangle
  // Cell grid of edges, rebuilt each step: CSR over cells.
  double grid_lo_[2] = {0, 0}, cell_ = 0;
  int grid_n_[2] = {0, 0};
  std::vector<int> cell_start_, cell_edges_;
  // Per particle: spring history, and this step's contact (-1: none) with its weights and force.
  std::vector<SpringState> spring_;
  std::vector<int> node_i_, node_j_;
  std::vector<double> wi_, force_;  // wj = 1 - wi; force 2 per particle (on the particle)
  int active_ = 0;
  std::array<double, 2> blade_force_{0, 0};
};

}  // namespace cdem::coupling
