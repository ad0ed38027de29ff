#pragma once
// The PCMM particle solver (METHOD.md 1-5): particles carry every field; each step the contact
// lists are refreshed, elements are deleted and created from them, and the elements' deformation
// forces (the same constant-strain-triangle kernel and materials as the blocks, divided by N)
// are gathered onto the particles, which then move by the shared central difference update.
#include <memory>
#include <string>
#include <vector>

#include "cdem/fem/material.hpp"
#include "cdem/fem/motion.hpp"
#include "cdem/fem/solver.hpp"
#include "cdem/pcmm/charge.hpp"
#include "cdem/pcmm/contacts.hpp"
#include "cdem/pcmm/elements.hpp"
#include "cdem/pcmm/particles.hpp"

namespace cdem::pcmm {

// Where an element's "old" stress comes from at the start of its update.
enum class StressMemory {
  // P11 as printed: the mean of its three particles' stresses from the last step. Measured to
  // lose the stiffness of short-wavelength modes: after one step the stress no longer remembers a
  // single displaced particle (the stresses of the elements around it cancel in its mean), and the
  // gravity column is stopped by the energy guard within 100 to 300 steps on every packing.
  particles,
  // The element's own stress from the last step while it lives; a new element starts from the
  // mean of its particles' stresses (P11). Particle stresses are still the means of P16.
  elements,
};

class ParticleSolver final : public Solver {
 public:
  // `delta` is the contact search tolerance (P1); candidate lists are built at cutoff + skin.
  ParticleSolver(std::string name, const Material& material, const std::vector<Disc>& discs, double delta,
                 double skin);

  // --- set-up (before finalize) ---
  void set_gravity(double gx, double gy) { gravity_[0] = gx, gravity_[1] = gy; }
  void set_local_damping(double alpha) { alpha_ = alpha; }
  void fix(int particle, int comp) { dofs.fix(particle, comp); }
  int add_velocity_function(const VelocityFunction& f) { return dofs.add_function(f); }
  void prescribe_velocity(int particle, int comp, int function) { dofs.prescribe(particle, comp, function); }
  // The reference path of the exact-skip test: examine every host every step.
  void set_full_rebuild(bool full) { full_ = full; }
  void set_stress_memory(StressMemory m) { memory_ = m; }
  ElementRules& rules() { return rules_; }
  // An explosive charge among the particles (charge.hpp).
  void set_charge(std::unique_ptr<Charge> c) { charge_ = std::move(c); }
  // Makes these particles' part of the set's outer edge a viscous boundary (particle_dashpots.hpp).
  void add_viscous(const std::vector<int>& particles);
  // Builds the first contacts and elements and lumps the masses from them (METHOD.md 4, P5):
  // m_p = sum over the elements holding p of rho S_e / (3 N_e); a particle in no element gets
  // rho pi R^2. Masses never change afterwards.
  void finalize();

  // --- Solver ---
  std::string name() const override { return "particles '" + name_ + "'"; }
  DtEstimate stable_dt() const override;
  void update_topology(const StepInfo& s) override;
  void clear_forces() override;
  void internal_forces(const StepInfo& s) override;
  void boundary_forces(const StepInfo& s) override;
  void integrate(const StepInfo& s) override;
  void add_energy(EnergyLedger& e) const override;
  ForceBalance force_balance() const override;

  // --- queries ---
  int size() const { return p.size(); }
  const ElementSystem& elements() const { return elems_; }
  const ContactLists& contacts() const { return contacts_; }
  const ContactLists& touching() const { return touching_; }
  const CandidateList& candidates() const { return cand_; }
  const Material& material() const { return mat_; }
  std::string particle_name(int i) const { return name() + " particle " + std::to_string(i); }
  std::string element_name(int e) const;
  double kinetic_energy() const;
  std::array<double, 2> momentum() const;
  const std::vector<Stress>& element_stress() const { return elem_stress_; }
  const Charge* charge() const { return charge_.get(); }
  const std::vector<Dashpot>& dashpots() const { return dashpots_; }

  // --- state ---
  ParticleSet p;
  std::vector<double> f_int, f_ext, f_con, f_bnd, reaction_f;
  PointDofs dofs;

 private:
  void rebuild_incidence(const std::vector<ElementSystem::Key>& old_keys);
  double charge_strain_energy() const;
  std::string name_;
  Material mat_;
  double delta_, skin_;
  ElementRules rules_;
  bool full_ = false, finalized_ = false;
  StressMemory memory_ = StressMemory::elements;
  double gravity_[2] = {0, 0};
  double alpha_ = 0;
  CandidateList cand_;
  ContactLists contacts_, touching_;
  ElementSystem elems_;
  // Per element, for the current element set.
  std::vector<std::array<double, 6>> elem_force_;
  std::vector<Stress> elem_stress_;
  std::vector<std::array<double, 3>> elem_deps_;
  std::vector<double> elem_dgamma_;
  // Particle -> (3 e + corner) incidences, in element order, for the gather.
  std::vector<int> inc_start_, inc_;
  std::unique_ptr<Charge> charge_;
  std::vector<char> viscous_;       // per particle: on a viscous boundary (set-up)
  std::vector<Dashpot> dashpots_;
  std::vector<int> dashpot_of_;     // per particle: index into dashpots_, or -1
  MotionSums works_;  // accumulated works of the motion update
  double plastic_ = 0;
};

}  // namespace cdem::pcmm
