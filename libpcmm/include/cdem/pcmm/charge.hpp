#pragma once
// An explosive charge inside a particle set (METHOD.md 7, P25; CASES.md E): the particles of a
// region carry the JWL material, detonated by a programmed burn.
//
// Where the state lives: on the charge's particles, like every other PCMM field (METHOD.md 1).
// The element set changes every step (elements die when contacts break, and are born), so state
// on elements would be lost with them; a particle lives for the whole run. Each charge particle p
// holds:
//   - V0_p, its share of the charge's initial volume, sum over its explosive elements of
//     S_e / (3 N_e) at the start (the same share as the mass lumping P5);
//   - V_p, its relative volume, advanced each step by the ratio of its explosive elements' volume
//     share, sum S_e / (3 N_e), now to the same elements' share at the last positions (so an
//     element that dies or is born changes V_p by nothing: V_p survives the element set);
//   - E_p, the internal energy per unit initial volume, advanced by dE = -p dV with V0_p dV the
//     change of that share: the work the elements' pressure forces do on the particles, so the
//     gas energy and the gas work agree (see settle);
//   - F_p, its burn fraction, and p_p = F_p p(V_p, E_p) (P25), its pressure.
// An element is explosive when all three of its particles are charge particles; its stress is
// -p I, p = F p(V, E) at the element's own relative volume V = S / S(x0) with F and E the means of
// its particles'. The rock elements that hold charge particles at the start are the interface:
// the gas pushes on the rock through the charge particles at the charge's edge, which belong to
// both. Any element that forms later between charge and rock particles is inert (no force, no
// stress, no time step): products do not bond to rock. (Without this, charge particles thrown
// out at several km/s formed elements with the rock surface where they landed, crushed them, and
// the time step collapsed at 0.26 ms in case E.)
//
// The programmed burn (METHOD.md 7, Open): the front leaves the detonation point at time t0 and
// runs at the material's D, reaching particle p at t_p = t0 + |x0_p - x_d| / D; its burn
// fraction then rises linearly from 0 to 1 over the time the front takes to cross `burn_cells`
// particle diameters, and never falls.
#include <array>
#include <vector>

#include "cdem/fem/material.hpp"
#include "cdem/pcmm/elements.hpp"
#include "cdem/pcmm/particles.hpp"

namespace cdem::pcmm {

class Charge {
 public:
  // `in_charge[i]` flags the particles that carry `jwl`; `detonation` is the burn's starting point.
  Charge(const Material& jwl, std::vector<char> in_charge, const ParticleSet& p, const double detonation[2], double t0,
         double burn_cells);

  // After every change of the element set: which elements are explosive.
  void classify(const ElementSystem& es);
  // Once, after the first classify: each charge particle's initial volume share V0_p.
  void set_initial_volumes(const ElementSystem& es, const ParticleSet& p);

  bool particle(int i) const { return in_[i] != 0; }
  bool explosive(int e) const { return elem_[e] == 1; }
  bool inert(int e) const { return elem_[e] == 2; }
  // Per element of the current set: 1 explosive, 2 inert, 0 rock (the rock update skips nonzero).
  const char* explosive_flags() const { return elem_.data(); }
  double rho0() const { return mat_.rho; }
  const Material& material() const { return mat_; }

  // dE = -p dV is integrated as the trapezoid E(n) = E(n-1) - (p(n-1) + p(n)) / 2 dV, split in
  // two halves taken over the element set that exists when each pressure acts:
  //  - settle (the topology phase of step n+1, before elements are deleted): the first half, with
  //    the old pressure p(n), over the elements that carried it, dV their volume change from x(n)
  //    to x(n+1) = x(n) + dt(n) v(n+1/2);
  //  - update (the internal forces phase of step n+1): the second half, with the new pressure
  //    (jwl_energy_step, solved exactly), over the current elements, dV their volume change from
  //    x(n+1) - dt(n+1) v(n+1/2) to x(n+1).
  // So each element's pressure p(n) is debited its area change over dt(n) (v(n-1/2) + v(n+1/2)) / 2,
  // the ledger's work F(n) . (v(n-1/2) + v(n+1/2)) dt(n) / 2 (energy.hpp), exactly where the
  // area is linear in the motion (1D strain) and to second order in a step's strain otherwise,
  // even when it dies at the next step. (Using x(n) - x(n-1) for the second half instead left
  // the dt changes of every step in the balance: 8% in the burn test.) (Taking the halves over one set lost the work of every element that
  // died under pressure: the balance was 70% off.) The volume change is the exact change of area
  // between the last positions and these, not S dtheta: in a detonation a step strains an element
  // by up to a third, and S dtheta's first-order error there is as large.
  void settle(const ElementSystem& es, const ParticleSet& p, const std::vector<int>& inc_start,
              const std::vector<int>& inc);
  // The explosive elements' update at time t (the internal forces phase): their strain increments,
  // then each charge particle's F, V, E and p, then each element's stress -p I and its corner
  // forces divided by N (P14); zero for the inert elements. Writes the arrays of those only;
  // `inc_start`/`inc` are the particle -> (3 e + corner) incidences of the current set.
  void update(const ElementSystem& es, const ParticleSet& p, const std::vector<int>& inc_start,
              const std::vector<int>& inc, double t, double dt, std::array<double, 6>* force, Stress* stress,
              std::array<double, 3>* deps, double* dgamma);

  // omega^2 of explosive element (corners t, positions xe) for the stable step (METHOD.md 11): the
  // element eigenvalue of a bulk material with the products' current sound speed at the element's
  // own relative volume (jwl_sound_speed_sq, taken at F = 1, an upper bound).
  double omega_max_sq(const int t[3], const double xe[6]) const;

  // Energies, per unit thickness: the chemical energy released so far, sum V0_p E0 F_p; the
  // internal energy of the charge (burned or not), sum V0_p E_p; and the work the products have
  // done on the particles up to the current positions, the initial internal energy minus the
  // current one plus the half step that settle has still to debit (es and p as after the motion).
  double released() const;
  double internal_energy() const;
  double work(const ElementSystem& es, const ParticleSet& p) const;
  // The energy left in the gas: what was released and not yet turned into work.
  double gas_energy(const ElementSystem& es, const ParticleSet& p) const { return released() - work(es, p); }

  // Per particle (0 outside the charge): burn fraction, relative volume, pressure.
  const std::vector<double>& burn() const { return F_; }
  const std::vector<double>& relative_volume() const { return V_; }
  const std::vector<double>& pressure() const { return p_; }

 private:
  Material mat_;
  std::vector<char> in_;
  std::vector<int> particles_;        // the charge particles
  std::vector<double> t_front_, ramp_;  // front arrival time, burn rise time
  std::vector<double> F_, V_, E_, p_, V0_;
  std::vector<char> elem_;            // per element of the current set
  std::vector<int> explosive_, inert_;  // indices of the explosive and the inert elements
  std::vector<ElementSystem::Key> interface_;  // the initial rock elements holding a charge particle, sorted
  std::vector<double> share_, dshare_;  // per element: S / (3 N) and its change over a half step
  std::vector<double> elem_p_, elem_V_;  // per element: pressure, relative volume
  std::vector<double> x_last_;        // positions at the last update
  std::vector<double> x0_;            // reference positions (the elements' reference triangles)
  double internal0_ = 0;
  // share_ and dshare_ of the explosive elements: the change from the positions `from` - dt v to
  // the current ones.
  void element_shares(const ElementSystem& es, const ParticleSet& p, const double* from, double dt);
  // Debits each charge particle's energy with its part of half its explosive elements' work,
  // elem_p_ times dshare_ (each element's work shared equally by its three particles).
  void debit(const std::vector<int>& inc_start, const std::vector<int>& inc);
};

}  // namespace cdem::pcmm
