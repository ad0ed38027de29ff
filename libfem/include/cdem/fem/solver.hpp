#pragma once
// The interface through which each solver (blocks, particles, a contact set) takes part in the
// shared step (docs/design.md "One step, one scheduler"). The scheduler makes one virtual call per
// solver per phase; the loops inside are free functions over flat arrays.
#include <limits>
#include <string>

#include "cdem/fem/errors.hpp"

namespace cdem {

struct EnergyLedger;
class CheckpointWriter;
class CheckpointReader;

// Where the current step is, for the phases and for error messages.
struct StepInfo {
  long step = 0;   // index of the step being taken (0 for the first)
  double t = 0;    // time at the start of the step
  double dt = 0;   // the step
};

// A stable time step and the entity that limits it, e.g. "block 'bar' element 17".
struct DtEstimate {
  double dt = std::numeric_limits<double>::infinity();
  std::string limited_by = "none";
};

// How far a quasi-static run is from equilibrium: the largest unbalanced force on a free degree
// of freedom, and the mean magnitude of the applied (internal plus external) force per node.
struct ForceBalance {
  double max_unbalanced = 0;
  double mean_applied = 0;
};

class Solver {
 public:
  virtual ~Solver() = default;
  virtual std::string name() const = 0;

  // Phase 8 (and before the first step): the largest stable step of this solver.
  virtual DtEstimate stable_dt() const = 0;
  // True when the last stable_dt no longer covers what acts now (a spring it did not count has
  // started to act): the scheduler then estimates the step again at once, not at its next turn.
  virtual bool dt_expired() const { return false; }
  // Phase 1: neighbour lists, element rebuild, contact detection.
  virtual void update_topology(const StepInfo&) {}
  // Phase 2.
  virtual void clear_forces() = 0;
  // Phase 3: deformation forces from the elements.
  virtual void internal_forces(const StepInfo&) {}
  // Phase 4 is owned by contact sets, which write into other solvers' force arrays.
  virtual void contact_forces(const StepInfo&) {}
  // Phase 5: gravity, viscous boundaries, then local damping on the total force.
  virtual void boundary_forces(const StepInfo&) {}
  // Phase 6: central difference update; checks for NaN/Inf and names the entity.
  virtual void integrate(const StepInfo&) = 0;
  // Phase 7: adds this solver's energies to the ledger.
  virtual void add_energy(EnergyLedger&) const {}
  virtual ForceBalance force_balance() const { return {}; }
  // Checkpoints (docs/design.md "Checkpoints"), taken between two steps: everything the next
  // steps read that set-up does not make again, so that a freshly built solver that loads it
  // continues bit for bit. A solver that cannot be checkpointed says so.
  virtual void save(CheckpointWriter&) const { throw InputError(name() + " cannot be checkpointed"); }
  virtual void load(CheckpointReader&) { throw InputError(name() + " cannot be restarted from a checkpoint"); }
};

}  // namespace cdem
