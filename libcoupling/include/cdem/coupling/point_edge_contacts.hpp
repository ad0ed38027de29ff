#pragma once
// A set of point-edge contacts (docs/method.md 8, P17-P24) between points (PCMM particles of radius R,
// or block boundary vertices, R = 0) and edges (block boundary edges, or rigid walls and gates),
// all through one contact law. It is a Solver: phase 1 finds the contacts (broad phase over the
// edges through a bin grid with a skin, then the exact test), phase 4 updates their springs and
// writes the forces into the particle and block solvers' f_con, and its stable step is the
// springs' limit 2 sqrt(m / K).
//
// Rules where the method is silent, each tested (tests/test_coupling_*.cpp):
// - Contact test (P17): d < R with the projection inside the edge, and d > -depth (a point is not
//   taken by the far side of a body). The shared vertex of two chained edges belongs to the edge
//   that starts there, so a point crossing from one edge to the next touches one of them.
// - A particle past the end of an edge but within R of its end vertex (the wedge outside a convex
//   corner) touches the vertex: normal from the vertex to the particle, all the weight on the
//   vertex. So a particle rolling over a corner keeps one spring whose normal turns smoothly.
// - A point whose centre is inside a body (d <= 0 on some edge) keeps every face it is inside of
//   (no wedge contact). Keeping only the least deep face let a block vertex at the corner of the
//   block stacked on it be taken by that block's side face, which carries no weight: stacks sank.
// - History (fn, fs, broken) is keyed by the (point, edge) pair; a new pair whose point touched an
//   edge chained to the new one the step before, with a normal within 30 degrees of the new one,
//   takes over that spring: no force jump at a vertex.
// - C and T bond only the contacts present at the first step; a contact made later starts broken
//   (C = T = 0): nothing glues on impact.
// - Force split (P23, P24): the point takes F, the edge nodes -w_i F and -F - (-w_i F), so
//   action and reaction cancel to round-off; the contact work enters the energy ledger through
//   the solvers' f_con (MotionSums::contact).
// Everything is computed in a fixed order of points and edges, so runs are identical on any
// number of threads.
#include <array>
#include <memory>
#include <string>
#include <vector>

#include "cdem/coupling/block_boundary.hpp"
#include "cdem/coupling/contact_law.hpp"
#include "cdem/coupling/edge_candidates.hpp"
#include "cdem/coupling/spring.hpp"
#include "cdem/coupling/wall.hpp"
#include "cdem/fem/block_solver.hpp"
#include "cdem/fem/solver.hpp"
#include "cdem/pcmm/particle_solver.hpp"

namespace cdem::coupling {

// One live contact: the pair, where on the edge (P18 weights) and in which frame, and its spring.
struct PointEdgeContact {
  int point = -1, edge = -1;
  bool at_vertex = false;  // the wedge rule above: the point touches the edge's end vertex
  double wi = 0, wj = 0;   // P18
  double nx = 0, ny = 0;   // unit normal (out of the edge's body); tangent (-ny, nx)
  double d = 0;            // distance of the point's centre along the normal
  SpringState spring;
  double fx = 0, fy = 0;   // force on the point this step (global axes)
};

class PointEdgeContacts final : public Solver {
 public:
  // `skin`: candidate rows reach R + depth + skin and are rebuilt when something moved skin / 2.
  PointEdgeContacts(std::string name, const ContactLaw& law, double skin);

  // --- set-up (after the solvers are finalized, before finalize) ---
  // Points: every particle of a set, or the boundary vertices of one block.
  void add_particles(pcmm::ParticleSolver& p);
  void add_block_vertices(BlockSolver& b, int block);
  // Edges: the boundary edges of one block, or a rigid wall (a gate if removed_at is finite).
  void add_block_edges(BlockSolver& b, int block);
  void add_wall(const Wall& w);
  void finalize();

  // --- Solver ---
  std::string name() const override { return "contacts '" + name_ + "'"; }
  const std::string& relation() const { return name_; }  // the scene's name of the relation
  DtEstimate stable_dt() const override;
  void update_topology(const StepInfo& s) override;
  void clear_forces() override {}
  void contact_forces(const StepInfo& s) override;
  void integrate(const StepInfo&) override {}
  // The contacts with their springs' history, the candidates, the slip work and the forces on
  // the walls.
  void save(CheckpointWriter& w) const override;
  void load(CheckpointReader& r) override;

  // --- queries ---
  const ContactLaw& law() const { return law_; }
  // The law may be changed between runs (e.g. a test settles a block with one friction angle and
  // then lets it slide with another); the candidates' reach is fixed at finalize.
  ContactLaw& law() { return law_; }
  const std::vector<PointEdgeContact>& contacts() const { return contacts_; }
  int num_points() const { return static_cast<int>(point_r_.size()); }
  int num_edges() const { return static_cast<int>(edge_a_.size()); }
  const EdgeCandidates& candidates() const { return cand_; }
  // Where a contact's ends are now, from the solvers' current positions (not the step's gathered
  // ones): the point, and its foot on the edge w_i x_i + w_j x_j (P18, the end vertex at a wedge
  // contact). A frame draws the spring between them (spring_output.hpp).
  std::array<double, 2> point_position(int p) const;
  std::array<double, 2> edge_point(const PointEdgeContact& c) const;
  std::string point_name(int p) const;
  std::string edge_name(int e) const;
  // Elastic energy held in the springs now, sum fn^2 / 2 K_n + fs^2 / 2 K_s; and the energy that
  // sliding has dissipated so far (the slip work of P22's cap). The ledger's `contact` (the work
  // the contact forces took from the points) is their sum plus what breakage released.
  double stored_energy() const;
  double slip_dissipation() const { return slip_; }
  // Sum of the contact forces on a wall from the last step (what the points push it with).
  std::array<double, 2> wall_force(const std::string& wall) const;

 private:
  // A set of points or edge nodes in some solver's arrays (or the walls' own).
  struct Source {
    std::vector<double> *x, *v, *f;
    const std::vector<double>* m;
    std::string kind;               // for names
    const BlockSolver* blocks = nullptr;
    const pcmm::ParticleSolver* particles = nullptr;
  };
  int source_of(std::vector<double>* x, std::vector<double>* v, std::vector<double>* f, const std::vector<double>* m,
                const BlockSolver* b, const pcmm::ParticleSolver* p);
  int body_of(const void* solver, int block);
  void gather();
  void find_contacts(const StepInfo& s);

  std::string name_;
  ContactLaw law_;
  double skin_;
  bool finalized_ = false, first_ = true;
  std::vector<Source> sources_;
  std::vector<std::pair<const void*, int>> bodies_;
  // Points.
  std::vector<int> point_src_, point_idx_, point_body_;
  std::vector<double> point_r_, point_area_, point_reach_;
  // Edge nodes and edges.
  std::vector<int> node_src_, node_idx_;
  std::vector<int> edge_a_, edge_b_, edge_body_, edge_prev_, edge_next_, edge_wall_, edge_local_;
  std::vector<double> edge_depth_;
  // Walls: their node arrays (at rest, infinitely heavy) and the forces on them.
  std::vector<Wall> walls_;
  std::vector<double> wall_x_, wall_v_, wall_f_, wall_m_;
  // Gathered state of the step: x(n), v(n - 1/2) of points and edge nodes.
  std::vector<double> px_, pv_, nx_, nv_;
  EdgeCandidates cand_;
  std::vector<PointEdgeContact> contacts_;
  double slip_ = 0;
  template <class A, class S> static void fields(A& a, S& s);
};

}  // namespace cdem::coupling
