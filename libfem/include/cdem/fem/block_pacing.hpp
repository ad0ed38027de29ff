#pragma once
// Two ways to step a block solver other than one step per scheduler step, each a Solver wrapper
// that the scheduler takes in place of the BlockSolver (docs/design.md "What a scene doesn't need is
// not run"). Both exist for a stiff block among soft particles, like the steel blade of case D,
// whose own stable step is about 100 x smaller than the soil's.
//
// SubcycledBlocks: n sub-steps of dt / n per scheduler step. Phases 1-5 run for the first
// sub-step inside the scheduler's phases; phase 6 then runs that sub-step and, for each further
// one, the blocks' own phases 2, 3, 5 and 6. Contact forces (phase 4, written by contact sets
// into f_con) are computed once per scheduler step and held over its sub-steps (zero-order
// hold). With n = 1 it is the BlockSolver, bit for bit; with f_con = 0 and a power-of-two n it
// takes exactly the steps the BlockSolver would take on its own at dt / n.
//
// RigidBlocks: every node is driven (fixed or by a velocity function), so the elements never
// deform: no element update, no stable-step limit, and the reactions of the driven nodes carry
// the contact forces.
#include "cdem/fem/block_solver.hpp"

namespace cdem {

class SubcycledBlocks final : public Solver {
 public:
  SubcycledBlocks(BlockSolver& blocks, int substeps);
  int substeps() const { return n_; }

  std::string name() const override;
  // n times the blocks' stable step: each sub-step is then within the blocks' own limit.
  DtEstimate stable_dt() const override;
  void update_topology(const StepInfo& s) override { b_.update_topology(sub(s, 0)); }
  void clear_forces() override { b_.clear_forces(); }
  void internal_forces(const StepInfo& s) override { b_.internal_forces(sub(s, 0)); }
  void contact_forces(const StepInfo& s) override { b_.contact_forces(sub(s, 0)); }
  void boundary_forces(const StepInfo& s) override { b_.boundary_forces(sub(s, 0)); }
  void integrate(const StepInfo& s) override;
  void add_energy(EnergyLedger& e) const override { b_.add_energy(e); }
  ForceBalance force_balance() const override { return b_.force_balance(); }
  // The blocks' state (held_ is made again at each step).
  void save(CheckpointWriter& w) const override { b_.save(w); }
  void load(CheckpointReader& r) override { b_.load(r); }

 private:
  // Sub-step k of scheduler step s: steps are numbered s.step * n + k.
  StepInfo sub(const StepInfo& s, int k) const;
  BlockSolver& b_;
  int n_;
  std::vector<double> held_;  // f_con over the sub-steps
};

class RigidBlocks final : public Solver {
 public:
  // Every dof of `blocks` must already be driven; an InputError names the first free node.
  explicit RigidBlocks(BlockSolver& blocks);

  std::string name() const override { return b_.name() + " (rigid)"; }
  DtEstimate stable_dt() const override { return {}; }  // no limit: nothing deforms
  void clear_forces() override { b_.clear_forces(); }
  void boundary_forces(const StepInfo& s) override { b_.boundary_forces(s); }
  void integrate(const StepInfo& s) override { b_.integrate(s); }
  void add_energy(EnergyLedger& e) const override { b_.add_energy(e); }
  void save(CheckpointWriter& w) const override { b_.save(w); }
  void load(CheckpointReader& r) override { b_.load(r); }

 private:
  BlockSolver& b_;
};

}  // namespace cdem
