#include "cdem/pcmm/particle_solver.hpp"

#include <cmath>
#include <numbers>
#include <sstream>
#include <stdexcept>

#include "cdem/fem/constitutive.hpp"
#include "cdem/fem/cst_kernel.hpp"
#include "cdem/fem/energy.hpp"
#include "cdem/fem/errors.hpp"
#include "cdem/fem/incidence.hpp"
#include "cdem/fem/parallel.hpp"
#include "cdem/pcmm/particle_dashpots.hpp"

namespace cdem::pcmm {

namespace {

// P11: the mean of an element's three particle stresses.
Stress particle_mean(const ParticleSet& p, const int t[3]) {
  const Stress &s0 = p.stress[t[0]], &s1 = p.stress[t[1]], &s2 = p.stress[t[2]];
  return {(s0.xx + s1.xx + s2.xx) / 3, (s0.yy + s1.yy + s2.yy) / 3, (s0.xy + s1.xy + s2.xy) / 3,
          (s0.zz + s1.zz + s2.zz) / 3};
}

// Element update (METHOD.md 5) of PCMM: the old stress is the mean of the three particles'
// stresses (P11); the corner forces are divided by N (P14). Elements flagged in `skip` (a charge's
// explosive elements, charge.hpp) are left to their own update. Returns {plastic work, 0}.
template <MaterialModel M>
std::array<double, 2> update_pcmm_elements(const ElementSystem& es, const ParticleSet& p, const Material& mat,
                                           double dt, bool element_memory, const char* skip, std::array<double, 6>* force,
                                           Stress* stress, std::array<double, 3>* deps, double* dgamma) {
  const auto& keys = es.keys();
  const auto& n = es.n();
  return chunked_reduce<2>(es.size(), [&](int b, int e, std::array<double, 2>& acc) {
    for (int k = b; k < e; ++k) {
      if (skip && skip[k]) continue;
      const int t[3] = {keys[k][0], keys[k][1], keys[k][2]};
      double xe[6], ve[6];
      gather_corners(p.x.data(), t, xe);
      gather_corners(p.v.data(), t, ve);
      const Stress old = element_memory ? stress[k] : particle_mean(p, t);
      CstResult r;
      const CstGradients g = cst_trial(xe, ve, old, mat, dt, r);
      const double inv_n = 1.0 / n[k];
      dgamma[k] = 0;
      if constexpr (M != MaterialModel::elastic) {
        const Stress trial = r.sigma;
        if (plastic_correction<M>(r.sigma, mat, &dgamma[k]) != YieldRegion::elastic)
          acc[0] += 0.5 * r.twice_area * inv_n * plastic_work_density(trial, r.sigma, mat);
      }
      cst_forces(g, inv_n, r);
      for (int c = 0; c < 6; ++c) force[k][c] = r.f[c];
      stress[k] = r.sigma;
      deps[k] = {r.deps[0], r.deps[1], r.deps[2]};
    }
  });
}

}  // namespace

ParticleSolver::ParticleSolver(std::string name, const Material& material, const std::vector<Disc>& discs,
                               double delta, double skin)
    : name_(std::move(name)), mat_(material), delta_(delta), skin_(skin) {
  mat_.finalize();
  rules_.delta = delta;
  for (const Disc& d : discs) p.add(d);
  dofs.resize(p.size());
}

void ParticleSolver::finalize() {
  const int n = size();
  for (auto* a : {&f_int, &f_ext, &f_con, &f_bnd, &reaction_f}) a->assign(2 * n, 0.0);
  update_topology(StepInfo{});
  // Masses from the initial element system (P5), never changed afterwards.
  std::fill(p.mass.begin(), p.mass.end(), 0.0);
  const auto& keys = elems_.keys();
  for (int e = 0; e < elems_.size(); ++e) {
    const int t[3] = {keys[e][0], keys[e][1], keys[e][2]};
    double xe[6];
    gather_corners(p.x.data(), t, xe);
    const double rho = charge_ && charge_->explosive(e) ? charge_->rho0() : mat_.rho;
    const double m3 = rho * 0.5 * cst_gradients(xe).twice_area / (3.0 * elems_.n()[e]);
    for (int c = 0; c < 3; ++c) p.mass[t[c]] += m3;
  }
  for (int i = 0; i < n; ++i)
    if (!(p.mass[i] > 0)) p.mass[i] = mat_.rho * std::numbers::pi * p.radius[i] * p.radius[i];
  if (charge_) charge_->set_initial_volumes(elems_, p);
  // Viscous boundaries from the first element system's outer edge.
  if (viscous_.empty()) viscous_.assign(n, 0);
  dashpots_ = particle_dashpots(p, elems_, viscous_, mat_);
  dashpot_of_.assign(n, -1);
  for (std::size_t k = 0; k < dashpots_.size(); ++k) dashpot_of_[dashpots_[k].node] = static_cast<int>(k);
  finalized_ = true;
}

void ParticleSolver::add_viscous(const std::vector<int>& particles) {
  viscous_.resize(size(), 0);
  for (int i : particles) viscous_[i] = 1;
}

void ParticleSolver::update_topology(const StepInfo&) {
  if (charge_) charge_->settle(elems_, p, inc_start_, inc_);  // before elements die (charge.hpp)
  if (cand_.builds() == 0 || cand_.needs_rebuild(p.x)) cand_.build(p.x, p.radius, delta_, skin_);
  build_touching_lists(cand_, p.x, p.radius, delta_, touching_);
  build_contact_lists(cand_, p.x, p.radius, delta_, contacts_);
  if (elems_.update(p.x, p.radius, contacts_, touching_, rules_, full_) || inc_start_.empty()) {
    rebuild_incidence(elems_.previous_keys());
    if (charge_) charge_->classify(elems_);
  }
}

void ParticleSolver::rebuild_incidence(const std::vector<ElementSystem::Key>& old_keys) {
  const int ne = elems_.size();
  const auto& keys = elems_.keys();
  corner_incidence(size(), keys, inc_start_, inc_);
  // Carry each surviving element's stress over (both key lists are sorted: one merge walk); a new
  // element starts from the mean of its particles' stresses (P11).
  std::vector<Stress> carried(ne);
  std::size_t j = 0;
  for (int e = 0; e < ne; ++e) {
    while (j < old_keys.size() && old_keys[j] < keys[e]) ++j;
    const int t[3] = {keys[e][0], keys[e][1], keys[e][2]};
    carried[e] = (j < old_keys.size() && old_keys[j] == keys[e] && j < elem_stress_.size()) ? elem_stress_[j]
                                                                                               : particle_mean(p, t);
  }
  elem_stress_ = std::move(carried);
  elem_force_.resize(ne);
  elem_deps_.resize(ne);
  elem_dgamma_.resize(ne);
}

DtEstimate ParticleSolver::stable_dt() const {
  // The element eigenvalue bound, as for blocks: dividing an element's stiffness and its share of
  // the particle masses by the same N leaves its frequency unchanged.
  DtEstimate best;
  const auto& keys = elems_.keys();
  double w2max = 0;
  int arg = -1;
  for (int e = 0; e < elems_.size(); ++e) {
    const int t[3] = {keys[e][0], keys[e][1], keys[e][2]};
    double xe[6];
    gather_corners(p.x.data(), t, xe);
    if (charge_ && charge_->inert(e)) continue;
    const double w2 = charge_ && charge_->explosive(e) ? charge_->omega_max_sq(t, xe) : cst_omega_max_sq(xe, mat_);
    if (w2 > w2max || !(w2 == w2)) w2max = w2, arg = e;
  }
  if (arg >= 0) best = {2.0 / std::sqrt(w2max), element_name(arg)};
  return best;
}

void ParticleSolver::clear_forces() {
  std::fill(f_con.begin(), f_con.end(), 0.0);
  std::fill(f_ext.begin(), f_ext.end(), 0.0);
}

void ParticleSolver::internal_forces(const StepInfo& s) {
  std::array<double, 2> r{};
  const auto run = [&]<MaterialModel M>() {
    r = update_pcmm_elements<M>(elems_, p, mat_, s.dt, memory_ == StressMemory::elements,
                                charge_ ? charge_->explosive_flags() : nullptr, elem_force_.data(),
                                elem_stress_.data(), elem_deps_.data(), elem_dgamma_.data());
  };
  switch (mat_.model) {
    case MaterialModel::elastic: run.template operator()<MaterialModel::elastic>(); break;
    case MaterialModel::mohr_coulomb: run.template operator()<MaterialModel::mohr_coulomb>(); break;
    case MaterialModel::water: run.template operator()<MaterialModel::water>(); break;
    case MaterialModel::jwl: throw std::logic_error("a particle set's material cannot be jwl (use a charge)");
  }
  if (charge_)
    charge_->update(elems_, p, inc_start_, inc_, s.t, s.dt, elem_force_.data(), elem_stress_.data(), elem_deps_.data(),
                    elem_dgamma_.data());
  plastic_ += r[0];
  // Gather onto the particles, each in element order: forces (already divided by N), and the
  // particle stress and strain as the means over the particle's elements (P15, P16). A particle
  // with no element keeps its stress if it has contacts, and is stress-free if it has none
  // (METHOD.md 5, Open).
  const int n = size();
#pragma omp parallel for schedule(static)
  for (int i = 0; i < n; ++i) {
    const int k0 = inc_start_[i], k1 = inc_start_[i + 1];
    double fx = 0, fy = 0;
    Stress sm;
    double de[3] = {0, 0, 0}, dg = 0;
    for (int k = k0; k < k1; ++k) {
      const int e = inc_[k] / 3, c = inc_[k] % 3;
      fx += elem_force_[e][2 * c];
      fy += elem_force_[e][2 * c + 1];
      sm.xx += elem_stress_[e].xx, sm.yy += elem_stress_[e].yy, sm.xy += elem_stress_[e].xy, sm.zz += elem_stress_[e].zz;
      for (int q = 0; q < 3; ++q) de[q] += elem_deps_[e][q];
      dg += elem_dgamma_[e];
    }
    f_int[2 * i] = fx;
    f_int[2 * i + 1] = fy;
    if (k1 > k0) {
      const double inv = 1.0 / (k1 - k0);
      p.stress[i] = {sm.xx * inv, sm.yy * inv, sm.xy * inv, sm.zz * inv};
      for (int q = 0; q < 3; ++q) p.strain[i][q] += de[q] * inv;
      p.plastic_strain[i] += dg * inv;
    } else if (touching_.start[i + 1] == touching_.start[i]) {
      p.stress[i] = Stress{};
    }
  }
}

void ParticleSolver::boundary_forces(const StepInfo&) {
  if (gravity_[0] == 0 && gravity_[1] == 0) return;
  const int n = size();
#pragma omp parallel for schedule(static)
  for (int i = 0; i < n; ++i) {
    f_ext[2 * i] += p.mass[i] * gravity_[0];
    f_ext[2 * i + 1] += p.mass[i] * gravity_[1];
  }
}

void ParticleSolver::integrate(const StepInfo& s) {
  const PointArrays a{size(),        p.mass.data(),       p.x.data(),        p.v.data(),     f_int.data(),
                      f_ext.data(),  f_con.data(),        f_bnd.data(),      reaction_f.data(),
                      &dofs,         dashpots_.data(),    dashpot_of_.data()};
  const MotionSums sums = integrate_points(a, s.t, s.dt, alpha_);
  if (sums.bad_point >= 0) throw InstabilityError(non_finite_message(a, s, particle_name(sums.bad_point), sums.bad_point));
  works_ += sums;
}

double ParticleSolver::kinetic_energy() const {
  double k = 0;
  for (int i = 0; i < size(); ++i) k += 0.5 * p.mass[i] * (p.v[2 * i] * p.v[2 * i] + p.v[2 * i + 1] * p.v[2 * i + 1]);
  return k;
}

std::array<double, 2> ParticleSolver::momentum() const {
  std::array<double, 2> m{0, 0};
  for (int i = 0; i < size(); ++i) m[0] += p.mass[i] * p.v[2 * i], m[1] += p.mass[i] * p.v[2 * i + 1];
  return m;
}

void ParticleSolver::add_energy(EnergyLedger& l) const {
  // Strain energy lives on particles, as every other field: each holds the volume m_p / rho.
  double u = 0;
  for (int i = 0; i < size(); ++i)
    if (!charge_ || !charge_->particle(i)) u += p.mass[i] / mat_.rho * strain_energy_density(p.stress[i], mat_);
  if (charge_) {
    u += charge_strain_energy();
    l.explosive += charge_->work(elems_, p);
  }
  l.kinetic += kinetic_energy();
  l.strain += u;
  l.plastic += plastic_;
  l.damping += works_.damping;
  l.boundary += works_.boundary;
  l.contact += works_.contact;
  l.external_work += works_.external;
}

ForceBalance ParticleSolver::force_balance() const {
  ForceBalance fb;
  double sum = 0;
  for (int i = 0; i < size(); ++i) {
    for (int c = 0; c < 2; ++c) {
      const int d = 2 * i + c;
      const double f = f_int[d] + f_ext[d] + f_con[d];
      if (!dofs.driven(d)) fb.max_unbalanced = std::max(fb.max_unbalanced, std::abs(f));
      sum += 0.5 * (std::abs(f_int[d]) + std::abs(f_ext[d]));
    }
  }
  fb.mean_applied = size() > 0 ? sum / size() : 0;
  return fb;
}

double ParticleSolver::charge_strain_energy() const {
  // A charge particle's stress mixes gas and rock elements: its rock strain energy is taken from
  // its rock elements themselves, each giving S_e / (3 N_e) of its energy density.
  double u = 0;
  const auto& keys = elems_.keys();
  for (int i = 0; i < size(); ++i) {
    if (!charge_->particle(i)) continue;
    for (int k = inc_start_[i]; k < inc_start_[i + 1]; ++k) {
      const int e = inc_[k] / 3;
      if (charge_->explosive(e) || charge_->inert(e)) continue;
      const int t[3] = {keys[e][0], keys[e][1], keys[e][2]};
      double xe[6];
      gather_corners(p.x.data(), t, xe);
      u += 0.5 * cst_gradients(xe).twice_area / (3.0 * elems_.n()[e]) * strain_energy_density(elem_stress_[e], mat_);
    }
  }
  return u;
}

std::string ParticleSolver::element_name(int e) const {
  const auto& k = elems_.keys()[e];
  return name() + " element (" + std::to_string(k[0]) + ", " + std::to_string(k[1]) + ", " + std::to_string(k[2]) + ")";
}

}  // namespace cdem::pcmm
