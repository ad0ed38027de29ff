// Overlap springs between particles (libpcmm particle_overlap.hpp): the pair force, and why the
// water needs them.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "cdem/fem/energy.hpp"
#include "cdem/fem/scheduler.hpp"
#include "cdem/pcmm/packing.hpp"
#include "cdem/pcmm/particle_overlap.hpp"
#include "cdem/pcmm/particle_solver.hpp"

using namespace cdem;
using namespace cdem::pcmm;

namespace {

Material water(double K) {
  Material m;
  m.name = "water";
  m.model = MaterialModel::water;
  m.rho = 1000, m.K = K, m.G = 0, m.T = 0;
  m.finalize();
  return m;
}

// The largest overlap of any two particles, as a fraction of r_i + r_j.
double max_overlap_now(const ParticleSolver& s) {
  std::vector<Disc> d;
  for (int i = 0; i < s.size(); ++i) d.push_back({s.p.x[2 * i], s.p.x[2 * i + 1], s.p.radius[i]});
  return max_overlap(d).fraction;
}

}  // namespace

// Two discs 1 m in radius, 0.1 m into each other: k (R_i + R_j - d) along the centre line, equal
// and opposite (the closed form of a linear spring); a third disc that only lies within delta of
// them feels nothing. With an onset, the spring's rest length is shorter by that fraction.
TEST(ParticleOverlap, PairForceIsLinearAlongTheCentreLine) {
  const std::vector<double> x = {0, 0, 1.9 * 0.6, 1.9 * 0.8, -2.05, 0}, r = {1, 1, 1};
  const CandidateList cand = [&] {
    CandidateList c;
    c.build(x, r, 0.1, 0.0);
    return c;
  }();
  ContactLists touching;
  build_touching_lists(cand, x, r, 0.1, touching);
  std::vector<double> f(6, 0.0);
  add_overlap_forces(touching, x, r, {1e6, 0}, f);
  EXPECT_NEAR(f[0], -1e6 * 0.1 * 0.6, 1e-6);
  EXPECT_NEAR(f[1], -1e6 * 0.1 * 0.8, 1e-6);
  EXPECT_EQ(f[2], -f[0]);
  EXPECT_EQ(f[3], -f[1]);
  EXPECT_EQ(f[4], 0.0);
  EXPECT_EQ(f[5], 0.0);
  // With an onset of 2% the spring acts from d = 0.98 (R_i + R_j) = 1.96 on: 0.06 m deep.
  std::vector<double> g(6, 0.0);
  add_overlap_forces(touching, x, r, {1e6, 0.02}, g);
  EXPECT_NEAR(g[0], -1e6 * 0.06 * 0.6, 1e-6);
  EXPECT_NEAR(g[1], -1e6 * 0.06 * 0.8, 1e-6);
  // The bound 2 k n_i / m_i over the pairs acting or within the horizon (5% of R_i + R_j here) of
  // acting. Onset 0: particle 0 acts on 1 (d = 1.9) and is 0.05 from acting on 2 (d = 2.05 < 2.1).
  std::vector<int> counted;
  const OverlapOmega w = overlap_omega_max_sq(touching, x, r, {2.0, 1.0, 1.0}, {1e6, 0}, counted);
  EXPECT_EQ(w.particle, 0);
  EXPECT_DOUBLE_EQ(w.omega_sq, 2 * 1e6 * 2 / 2.0);
  EXPECT_EQ(counted, (std::vector<int>{2, 1, 1}));
  // Onset 4%: the pairs closer than (0.96 + 0.05) 2 = 2.02 count, so 0-2 no longer does, and the
  // lighter particle 1 sets the bound.
  const OverlapOmega w4 = overlap_omega_max_sq(touching, x, r, {2.0, 1.0, 1.0}, {1e6, 0.04}, counted);
  EXPECT_EQ(counted, (std::vector<int>{1, 1, 0}));
  EXPECT_EQ(w4.particle, 1);
  EXPECT_DOUBLE_EQ(w4.omega_sq, 2 * 1e6 * 1 / 1.0);
  // The forces ask for a new estimate only when more springs act than were counted.
  std::vector<double> h(6, 0.0);
  EXPECT_FALSE(add_overlap_forces(touching, x, r, {1e6, 0}, h, &counted));  // 0-1 acts, counted
  const std::vector<int> none(3, 0);
  EXPECT_TRUE(add_overlap_forces(touching, x, r, {1e6, 0}, h, &none));
}

// The springs' pressure on a square lattice squeezed so that each pair overlaps by eps (R_i + R_j):
// the closed form of a lattice under pressure p, one contact force p 2R (1 - eps) per cell face,
// gives p = k eps / (1 - eps) at an interior particle (area (2R (1 - eps))^2).
TEST(ParticleOverlap, PressureOfASqueezedLattice) {
  const double R = 0.01, eps = 0.02, a = 2 * R * (1 - eps), k = 1e7;
  std::vector<double> x, r, area;
  for (int j = 0; j < 5; ++j)
    for (int i = 0; i < 5; ++i) x.insert(x.end(), {i * a, j * a}), r.push_back(R), area.push_back(a * a);
  CandidateList cand;
  cand.build(x, r, 0.0, 0.0);
  ContactLists touching;
  build_touching_lists(cand, x, r, 0.0, touching);
  const auto p = overlap_pressure(touching, x, r, {k, 0}, area);
  EXPECT_NEAR(p[12], k * eps / (1 - eps), 1e-9 * k);
}

// A 0.1 m x 0.15 m water column (random packing, R 3-8 mm, delta 5 mm, K 1 MPa) at rest on a fixed
// base between fixed side walls, 0.3 s under gravity with no damping. Without the springs the
// water falls through itself: particles whose elements failed P3 have nothing to keep them
// apart (measured in case F's 1.4 m column in a walled box: 4072 pairs more than 60% into each
// other at 0.4 s). With them no pair overlaps by more than 2% (the hydrostatic push at the
// base, rho g H 2R, needs 0.15% of R_i + R_j at k = K), the column keeps its height to 0.5% (the
// whole hydrostatic compression, rho g H / K, is 0.15%), and the ledger balances to 1% (the
// guard's scale; the run makes and deletes elements every step).
TEST(ParticleOverlap, WaterColumnKeepsItsVolume) {
  auto run = [](bool springs, double damping, double& top, double& overlap, double& balance) {
    const Material m = water(1e6);
    ParticleSolver s("water", m, random_packing(0, 0, 0.1, 0.15, 0.003, 0.008, 1), 0.005, 0.004);
    s.set_gravity(0, -9.81);
    s.set_local_damping(damping);
    if (springs) s.set_overlap_springs({m.K, 0});
    double top0 = 0;
    for (int i = 0; i < s.size(); ++i) top0 = std::max(top0, s.p.x0[2 * i + 1]);
    for (int i = 0; i < s.size(); ++i) {
      const double x = s.p.x0[2 * i], y = s.p.x0[2 * i + 1];
      if (y < 1e-9) s.fix(i, 0), s.fix(i, 1);
      if (x < 1e-9 || x > 0.1 - 1e-9) s.fix(i, 0);
    }
    s.finalize();
    Scheduler sch;
    sch.add(&s);
    RunControl rc;
    rc.t_end = 0.3;
    rc.energy_guard = 0;
    sch.run(rc);
    top = 0;
    for (int i = 0; i < s.size(); ++i) top = std::max(top, s.p.x[2 * i + 1]);
    top /= top0;
    overlap = max_overlap_now(s);
    balance = sch.ledger().balance_error;
  };
  double top, overlap, balance;
  run(false, 0.0, top, overlap, balance);
  RecordProperty("without_springs_max_overlap", std::to_string(overlap));
  EXPECT_GT(overlap, 0.3);
  run(true, 0.0, top, overlap, balance);
  RecordProperty("with_springs_top_ratio", std::to_string(top));
  RecordProperty("with_springs_balance", std::to_string(balance));
  EXPECT_LT(overlap, 0.02);
  EXPECT_NEAR(top, 1.0, 0.005);
  EXPECT_LT(balance, 0.01);
}
