#include "cdem/pcmm/charge.hpp"

#include <algorithm>
#include <cmath>

#include "cdem/fem/cst_kernel.hpp"
#include "cdem/fem/jwl.hpp"
#include "cdem/fem/parallel.hpp"

namespace cdem::pcmm {

Charge::Charge(const Material& jwl, std::vector<char> in_charge, const ParticleSet& p, const double detonation[2],
               double t0, double burn_cells)
    : mat_(jwl), in_(std::move(in_charge)) {
  const int n = p.size();
  for (auto* a : {&t_front_, &ramp_, &F_, &V_, &E_, &p_, &V0_}) a->assign(n, 0.0);
  x_last_ = p.x;
  x0_ = p.x0;
  for (int i = 0; i < n; ++i) {
    if (!in_[i]) continue;
    particles_.push_back(i);
    t_front_[i] = t0 + std::hypot(p.x0[2 * i] - detonation[0], p.x0[2 * i + 1] - detonation[1]) / mat_.jwl.D;
    ramp_[i] = burn_cells * 2 * p.radius[i] / mat_.jwl.D;
    V_[i] = 1;
    E_[i] = mat_.jwl.E0;
  }
}

void Charge::classify(const ElementSystem& es) {
  const auto& keys = es.keys();
  elem_.assign(es.size(), 0);
  explosive_.clear();
  inert_.clear();
  for (int e = 0; e < es.size(); ++e) {
    const int c = in_[keys[e][0]] + in_[keys[e][1]] + in_[keys[e][2]];
    if (c == 3) {
      elem_[e] = 1, explosive_.push_back(e);
    } else if (c > 0 && !std::binary_search(interface_.begin(), interface_.end(), keys[e])) {
      elem_[e] = 2, inert_.push_back(e);
    }
  }
  for (auto* a : {&share_, &dshare_, &elem_p_, &elem_V_}) a->assign(es.size(), 0.0);
}

void Charge::set_initial_volumes(const ElementSystem& es, const ParticleSet& p) {
  std::fill(V0_.begin(), V0_.end(), 0.0);
  for (int e : explosive_) {
    const int t[3] = {es.keys()[e][0], es.keys()[e][1], es.keys()[e][2]};
    double xe[6];
    gather_corners(p.x.data(), t, xe);
    const double s = 0.5 * cst_gradients(xe).twice_area / (3.0 * es.n()[e]);
    for (int c = 0; c < 3; ++c) V0_[t[c]] += s;
  }
  // A charge particle in no explosive element holds no share of the charge: it is rock.
  std::vector<int> kept;
  for (int i : particles_)
    if (V0_[i] > 0) kept.push_back(i);
    else in_[i] = 0;
  particles_ = std::move(kept);
  // The rock elements that hold a charge particle now are the charge's interface; any other that
  // forms later (products or flying charge particles meeting rock) is inert (charge.hpp).
  interface_.clear();
  for (int e = 0; e < es.size(); ++e) {
    const auto& k = es.keys()[e];
    const int c = in_[k[0]] + in_[k[1]] + in_[k[2]];
    if (c > 0 && c < 3) interface_.push_back(k);
  }
  std::sort(interface_.begin(), interface_.end());
  classify(es);
  internal0_ = internal_energy();
}

void Charge::element_shares(const ElementSystem& es, const ParticleSet& p, const double* from, double dt) {
  const auto& keys = es.keys();
  const auto& n = es.n();
  const int ne = static_cast<int>(explosive_.size());
#pragma omp parallel for schedule(static)
  for (int k = 0; k < ne; ++k) {
    const int e = explosive_[k];
    const int tc[3] = {keys[e][0], keys[e][1], keys[e][2]};
    double xe[6], xo[6];
    gather_corners(p.x.data(), tc, xe);
    gather_corners(from, tc, xo);
    if (dt != 0) {
      double ve[6];
      gather_corners(p.v.data(), tc, ve);
      for (int c = 0; c < 6; ++c) xo[c] -= dt * ve[c];
    }
    share_[e] = 0.5 * cst_gradients(xe).twice_area / (3.0 * n[e]);
    dshare_[e] = share_[e] - 0.5 * cst_gradients(xo).twice_area / (3.0 * n[e]);
  }
}

void Charge::debit(const std::vector<int>& inc_start, const std::vector<int>& inc) {
  // Half of each element's work p_e dS_e / N_e, shared by its three particles.
  const int np = static_cast<int>(particles_.size());
#pragma omp parallel for schedule(static)
  for (int q = 0; q < np; ++q) {
    const int i = particles_[q];
    double w = 0;
    for (int k = inc_start[i]; k < inc_start[i + 1]; ++k) {
      const int e = inc[k] / 3;
      if (elem_[e]) w += elem_p_[e] * dshare_[e];
    }
    E_[i] -= 0.5 * w / V0_[i];
  }
}

void Charge::settle(const ElementSystem& es, const ParticleSet& p, const std::vector<int>& inc_start,
                    const std::vector<int>& inc) {
  if (explosive_.empty()) return;
  element_shares(es, p, x_last_.data(), 0.0);
  debit(inc_start, inc);
}

void Charge::update(const ElementSystem& es, const ParticleSet& p, const std::vector<int>& inc_start,
                    const std::vector<int>& inc, double t, double dt, std::array<double, 6>* force, Stress* stress,
                    std::array<double, 3>* deps, double* dgamma) {
  const auto& keys = es.keys();
  const auto& n = es.n();
  const int ne = static_cast<int>(explosive_.size()), np = static_cast<int>(particles_.size());
  const JwlParams& j = mat_.jwl;
  for (int i : particles_) F_[i] = std::max(F_[i], std::clamp((t - t_front_[i]) / ramp_[i], 0.0, 1.0));
  // 1. Each explosive element: its strain increment (P6, P7, for the particles' strain P15), its
  //    own relative volume S / S(x0) (its particles' reference triangle), and its pressure
  //    F p(V, E) (P25) with F and E the means of its particles'. The element's own volume, not
  //    its particles' mean, is what resists a zig-zag of the particles: with the particles' mean
  //    the zig-zag changes no particle's volume and grows freely (the burn strip collapsed).
#pragma omp parallel for schedule(static)
  for (int k = 0; k < ne; ++k) {
    const int e = explosive_[k];
    const int tc[3] = {keys[e][0], keys[e][1], keys[e][2]};
    double xe[6], ve[6], x0[6];
    gather_corners(p.x.data(), tc, xe);
    gather_corners(p.v.data(), tc, ve);
    gather_corners(x0_.data(), tc, x0);
    CstResult r;
    const CstGradients g = cst_trial(xe, ve, Stress{}, mat_, dt, r);  // K = G = 0: the kinematics only
    deps[e] = {r.deps[0], r.deps[1], r.deps[2]};
    dgamma[e] = 0;
    const double a0 = cst_gradients(x0).twice_area;
    const double V = a0 > 0 ? r.twice_area / a0 : (V_[tc[0]] + V_[tc[1]] + V_[tc[2]]) / 3;
    const double E = (E_[tc[0]] + E_[tc[1]] + E_[tc[2]]) / 3, F = (F_[tc[0]] + F_[tc[1]] + F_[tc[2]]) / 3;
    // An element inverted within the step (the products' elements can be turned inside out by a
    // fast particle before P2 deletes them) carries no pressure: P25 has no meaning at V <= 0.
    elem_V_[e] = V;
    elem_p_[e] = r.twice_area > 0 && V > 0 ? F * jwl_pressure(j, V, E) : 0.0;
    r.sigma = {-elem_p_[e], -elem_p_[e], 0.0, -elem_p_[e]};
    cst_forces(g, 1.0 / n[e], r);
    stress[e] = r.sigma;
    for (int c = 0; c < 6; ++c) force[e][c] = r.f[c];
  }
  for (int e : inert_) {
    stress[e] = Stress{};
    force[e] = {0, 0, 0, 0, 0, 0};
    deps[e] = {0, 0, 0};
    dgamma[e] = 0;
  }
  // 2. The second half of each element's work, over the step's first half dt v(n-1/2).
  element_shares(es, p, p.x.data(), dt);
  debit(inc_start, inc);
  // 3. Each charge particle's pressure and relative volume: the means over its explosive elements.
#pragma omp parallel for schedule(static)
  for (int q = 0; q < np; ++q) {
    const int i = particles_[q];
    x_last_[2 * i] = p.x[2 * i], x_last_[2 * i + 1] = p.x[2 * i + 1];
    double sp = 0, sv = 0;
    int m = 0;
    for (int k = inc_start[i]; k < inc_start[i + 1]; ++k) {
      const int e = inc[k] / 3;
      if (elem_[e]) sp += elem_p_[e], sv += elem_V_[e], ++m;
    }
    if (m > 0) p_[i] = sp / m, V_[i] = sv / m;
  }
}

double Charge::omega_max_sq(const int t[3], const double xe[6]) const {
  // The element's own relative volume at these positions (as in update) and its particles' mean
  // energy: the sound speed of the state the next step starts from.
  double x0[6];
  gather_corners(x0_.data(), t, x0);
  const double a0 = cst_gradients(x0).twice_area;
  const double V = a0 > 0 ? cst_gradients(xe).twice_area / a0 : (V_[t[0]] + V_[t[1]] + V_[t[2]]) / 3;
  const double E = (E_[t[0]] + E_[t[1]] + E_[t[2]]) / 3;
  const double c2 = V > 0 ? jwl_sound_speed_sq(mat_.jwl, mat_.rho, V, E) : 0.0;  // inverted: no pressure
  // A bulk material of unit density and K = c^2: the element eigenvalue 3 c^2 sum |grad N|^2 is
  // then that of the products, whose mass share rho0 S0 / 3 and stiffness rho c^2 S scale alike.
  Material bulk;
  bulk.rho = 1, bulk.K = c2, bulk.G = 0;
  return cst_omega_max_sq(xe, bulk);
}

double Charge::work(const ElementSystem& es, const ParticleSet& p) const {
  // The first half of the current pressures' work, from the positions of their update to these
  // (the half that settle will debit): the ledger's work of this step already holds it.
  const auto& keys = es.keys();
  double pending = 0;
  for (int e : explosive_) {
    const int tc[3] = {keys[e][0], keys[e][1], keys[e][2]};
    double xe[6], xo[6];
    gather_corners(p.x.data(), tc, xe);
    gather_corners(x_last_.data(), tc, xo);
    pending += 0.5 * elem_p_[e] * 0.5 * (cst_gradients(xe).twice_area - cst_gradients(xo).twice_area) / es.n()[e];
  }
  return internal0_ - internal_energy() + pending;
}

double Charge::released() const {
  double r = 0;
  for (int i : particles_) r += V0_[i] * mat_.jwl.E0 * F_[i];
  return r;
}

double Charge::internal_energy() const {
  double u = 0;
  for (int i : particles_) u += V0_[i] * E_[i];
  return u;
}

}  // namespace cdem::pcmm
