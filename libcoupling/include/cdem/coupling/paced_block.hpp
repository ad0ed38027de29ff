#pragma once
// A block driven at a constant velocity through PCMM particles (the steel blade of case D in its
// soil), stepped other than with them: rigid or subcycled (cdem/fem/block_pacing.hpp), or
// deformable, one step for all at the steel's stable step. docs/coupling.md "A paced block".
//
// The contact set between them then needs its own stable step. PointEdgeContacts adds to its
// springs' frequency the element frequency of every solver they touch, the block's included; but
// a rigid block has no element frequency, and a subcycled one meets its own in its sub-steps. So
// beside a paced block the step is that of the springs on the particles' side with the particles'
// elements, 2 / sqrt(omega_s^2 + omega_p^2), where omega_s^2 = K (1 / m_p + 1 / m_node) for the
// lightest particle and block node (1 / m_node = 0 for a rigid block, whose every node is driven).
#include <memory>
#include <string>
#include <vector>

#include "cdem/coupling/point_edge_contacts.hpp"
#include "cdem/fem/block_solver.hpp"
#include "cdem/fem/params.hpp"
#include "cdem/pcmm/particle_solver.hpp"

namespace cdem::coupling {

// The nodes of the block's trailing face: on boundary edges whose outward normal points against
// the velocity (within 60 degrees), where a pushing tool is driven.
std::vector<int> trailing_face_nodes(const BlockSolver& b, const double velocity[2]);

// Drives `nodes` of the block at the constant `velocity`.
void drive_nodes(BlockSolver& b, const std::vector<int>& nodes, const double velocity[2]);

class ContactsBesidePacedBlock final : public Solver {
 public:
  // `rigid`: every node of `block` is driven.
  ContactsBesidePacedBlock(PointEdgeContacts& c, const pcmm::ParticleSolver& particles, const BlockSolver& block,
                           bool rigid);
  std::string name() const override { return c_.name(); }
  DtEstimate stable_dt() const override;
  void update_topology(const StepInfo& s) override { c_.update_topology(s); }
  void clear_forces() override { c_.clear_forces(); }
  void contact_forces(const StepInfo& s) override { c_.contact_forces(s); }
  void integrate(const StepInfo& s) override { c_.integrate(s); }
  void save(CheckpointWriter& w) const override { c_.save(w); }
  void load(CheckpointReader& r) override { c_.load(r); }

 private:
  PointEdgeContacts& c_;
  const pcmm::ParticleSolver& particles_;
  double w2_;
};

// A scene's paced block (case D's section "cutting"): which block, its velocity, how it is stepped
// ("deformable": one step for all; "subcycled": `substeps` sub-steps, or with 0 the smallest count
// that keeps it stable within the contacts' step; "rigid": every node driven), and the law and
// skin of its contacts with the particles.
struct PacedBlockSpec {
  std::string block, mode;
  double velocity[2] = {0.1, 0};
  int substeps = 0;
  ContactLaw law;
  double skin = 0.005;
};
// Reads the spec's keys of `p` (block, velocity, mode, substeps and the object "contact") and leaves
// the object's other keys to the caller; the law's springs default to those of `softer`
// (contact_law.hpp), frictional at its phi without cohesion.
PacedBlockSpec read_paced_block(Params& p, const Material& softer);

// The block driven (its trailing face, or every node when rigid), its contact set with the
// particles, and what the scheduler takes in place of the block and of the contact set (both
// null when deformable: the block and the contact set as they are).
struct PacedBlock {
  std::unique_ptr<PointEdgeContacts> contacts;
  std::unique_ptr<Solver> block, contact_solver;
  int substeps = 0;  // as used
};
PacedBlock pace_block(BlockSolver& blocks, pcmm::ParticleSolver& particles, const PacedBlockSpec& spec,
                      const std::string& name);

}  // namespace cdem::coupling
