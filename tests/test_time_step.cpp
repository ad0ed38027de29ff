// The stable time step (docs/method.md 11) and the guards that stop an unstable run.
#include <gtest/gtest.h>
#include <gmock/gmock.h>

#include <cmath>
#include <functional>
#include <random>

#include "cdem/coupling/point_edge_contacts.hpp"
#include "cdem/fem/block_solver.hpp"
#include "cdem/fem/cst_kernel.hpp"
#include "cdem/fem/errors.hpp"
#include "cdem/fem/scheduler.hpp"
#include "cdem/pcmm/particle_solver.hpp"
#include "test_coupling_support.hpp"
#include "test_support.hpp"

using namespace cdem;
using ::testing::HasSubstr;

namespace {

// A free 2 m x 0.6 m plate of 10 cm cells in the given pattern.
BlockSolver plate(MeshPattern p) {
  BlockSolver b;
  b.add_block("plate", rectangle_mesh(0, 0, 2.0, 0.6, 20, 6, p), test::rock());
  b.finalize();
  return b;
}

// The true critical step 2 / omega_max of the assembled lumped-mass system, by power iteration
// on M^-1 K applied through the element kernel itself (zero stress, unit step: f = -K u).
double critical_dt_by_power_iteration(BlockSolver b) {
  const int n = 2 * b.num_nodes();
  std::vector<double> u(n);
  for (int i = 0; i < n; ++i) u[i] = std::sin(1.7 * i) + 0.3 * std::cos(5.3 * i);
  double lambda = 0;
  StepInfo s;
  s.dt = 1;
  for (int it = 0; it < 3000; ++it) {
    double norm = 0;
    for (double x : u) norm += x * x;
    norm = std::sqrt(norm);
    for (double& x : u) x /= norm;
    std::fill(b.stress.begin(), b.stress.end(), Stress{});
    b.v = u;
    b.internal_forces(s);
    lambda = 0;
    for (int i = 0; i < n; ++i) {
      const double ku = -b.f_int[i] / b.mass[i / 2];
      lambda += ku * u[i];
      u[i] = ku;
    }
  }
  return 2 / std::sqrt(lambda);
}

// An undamped free vibration of the plate with its left end fixed, started from a smooth
// velocity field, at `factor` x the estimated stable step.
RunResult vibrate(BlockSolver& b, double factor, long steps) {
  for (int n : b.side_nodes(0, "left", 1e-9)) b.fix(n, 0), b.fix(n, 1);
  for (int n = 0; n < b.num_nodes(); ++n) b.v[2 * n + 1] = 0.1 * b.x0[2 * n] / 2.0;
  Scheduler s;
  s.add(&b);
  RunControl rc;
  rc.t_end = 1e9;
  rc.max_steps = steps;
  rc.safety = factor;
  return s.run(rc);
}

}  // namespace

// The fast eigenvalue (Newton from the Laguerre-Samuelson bound) against the trigonometric
// reference on random triangles: never below it (it must stay an upper bound, so dt stays
// safe) and equal to 1e-8 relative (the Newton stopping rule leaves about 1e-10).
TEST(TimeStep, FastElementEigenvalueMatchesReferenceAndStaysAbove) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1, 1);
  const Material m = test::rock();
  int checked = 0;
  for (int k = 0; k < 20000; ++k) {
    double x[6];
    for (double& c : x) c = u(rng);
    if (cst_gradients(x).twice_area < 1e-3) continue;  // keep the counter-clockwise, non-degenerate ones
    const double fast = cst_omega_max_sq(x, m), ref = cst_omega_max_sq_reference(x, m);
    EXPECT_GE(fast, ref * (1 - 1e-12));
    EXPECT_NEAR(fast, ref, 1e-8 * ref);
    ++checked;
  }
  EXPECT_GT(checked, 5000);
}

// The estimate is the element eigenvalue bound: it must never exceed the true critical step,
// and it should not be far below it. Measured ratios true/estimate: regular 1.07, alternating
// 1.24, cross 1.17 (docs/validation.md quotes them).
TEST(TimeStep, EstimateIsSafeAndCloseToTheTrueCriticalStep) {
  for (MeshPattern p : {MeshPattern::regular, MeshPattern::alternating, MeshPattern::cross}) {
    BlockSolver b = plate(p);
    const double est = b.stable_dt().dt, crit = critical_dt_by_power_iteration(b);
    RecordProperty("ratio_pattern_" + std::to_string(static_cast<int>(p)), std::to_string(crit / est));
    EXPECT_LE(est, crit * (1 + 1e-6)) << "pattern " << static_cast<int>(p);
    EXPECT_GE(est, 0.75 * crit) << "pattern " << static_cast<int>(p);
  }
}

// 0.9 x the estimate: bounded over 10^4 steps (kinetic energy never exceeds the initial one,
// since the only energy is the initial kinetic energy).
TEST(TimeStep, NinetyPercentOfEstimateStaysBoundedOver10kSteps) {
  for (MeshPattern p : {MeshPattern::regular, MeshPattern::alternating}) {
    BlockSolver b = plate(p);
    const RunResult r = vibrate(b, 0.9, 10000);
    EXPECT_EQ(r.steps, 10000);
    double ke = 0, ke0 = 0;
    for (int n = 0; n < b.num_nodes(); ++n) {
      ke += 0.5 * b.mass[n] * (b.v[2 * n] * b.v[2 * n] + b.v[2 * n + 1] * b.v[2 * n + 1]);
      const double v0 = 0.1 * b.x0[2 * n] / 2.0;
      ke0 += 0.5 * b.mass[n] * v0 * v0;
    }
    EXPECT_LT(ke, 1.01 * ke0);
  }
}

// 1.2 x the estimate on the regular mesh exceeds the true critical step (ratio 1.07), so the
// run must blow up, and a guard must stop it with the step and the entity named.
TEST(TimeStep, OneTwentyPercentIsCaughtByTheGuards) {
  BlockSolver b = plate(MeshPattern::regular);
  try {
    vibrate(b, 1.2, 10000);
    FAIL() << "the run at 1.2 x the critical step did not stop";
  } catch (const InstabilityError& e) {
    EXPECT_THAT(e.what(), HasSubstr("step "));
    EXPECT_THAT(e.what(), HasSubstr("block 'plate'"));
  }
}

// The same step in a Mohr-Coulomb plate does not blow up: plasticity caps the stresses and the
// run silently makes energy (measured: kinetic energy from 4 J to 1.6 kJ in 10^4 steps). The
// energy guard must catch it.
TEST(TimeStep, OneTwentyPercentIsCaughtInAPlasticBodyToo) {
  BlockSolver b;
  b.add_block("plate", rectangle_mesh(0, 0, 2.0, 0.6, 20, 6, MeshPattern::regular),
              test::rock(MaterialModel::mohr_coulomb));
  b.finalize();
  try {
    vibrate(b, 1.2, 10000);
    FAIL() << "the run at 1.2 x the critical step did not stop";
  } catch (const InstabilityError& e) {
    EXPECT_THAT(e.what(), HasSubstr("energy balance"));
    EXPECT_THAT(e.what(), HasSubstr("block 'plate' element"));  // what limits dt
  }
}

// Guard: a NaN velocity stops the run at that step, naming the node.
TEST(TimeStep, NaNIsCaughtWithStepAndNode) {
  BlockSolver b = plate(MeshPattern::regular);
  b.v[2 * 17 + 1] = std::nan("");
  StepInfo s;
  s.step = 42;
  s.dt = 1e-6;
  b.clear_forces();
  b.internal_forces(s);
  b.boundary_forces(s);
  try {
    b.integrate(s);
    FAIL() << "no guard fired";
  } catch (const InstabilityError& e) {
    EXPECT_THAT(e.what(), HasSubstr("step 42"));
    EXPECT_THAT(e.what(), HasSubstr("node"));
    EXPECT_THAT(e.what(), HasSubstr("non-finite"));
  }
}

// Guard: an element turned inside out stops the run, naming the element.
TEST(TimeStep, InvertedElementIsCaughtWithStepAndElement) {
  BlockSolver b = plate(MeshPattern::regular);
  // Element 0 is (0, 1, 22) of the regular pattern; push node 22 (x = 0.1, y = 0.1) below the base.
  const auto t = b.tri[0];
  b.x[2 * t[2] + 1] = -0.2;
  StepInfo s;
  s.step = 7;
  s.dt = 1e-6;
  try {
    b.internal_forces(s);
    FAIL() << "no guard fired";
  } catch (const InstabilityError& e) {
    EXPECT_THAT(e.what(), HasSubstr("step 7"));
    EXPECT_THAT(e.what(), HasSubstr("block 'plate' element 0 inverted"));
  }
}

namespace {
// A solver whose stable step halves at each call: the scheduler must stop the run.
class ShrinkingSolver : public Solver {
 public:
  std::string name() const override { return "shrinking"; }
  DtEstimate stable_dt() const override {
    dt_ *= 0.5;
    return {dt_, "shrinking thing 3"};
  }
  void clear_forces() override {}
  void integrate(const StepInfo&) override {}
  mutable double dt_ = 1.0;
};
}  // namespace

// Guard: a collapsing time step stops the run, naming the step and what limits it.
TEST(TimeStep, CollapsingStepIsCaught) {
  ShrinkingSolver solver;
  Scheduler s;
  s.add(&solver);
  RunControl rc;
  rc.t_end = 1e9;
  rc.dt_every = 1;
  try {
    s.run(rc);
    FAIL() << "no guard fired";
  } catch (const InstabilityError& e) {
    EXPECT_THAT(e.what(), HasSubstr("collapsed"));
    EXPECT_THAT(e.what(), HasSubstr("shrinking thing 3"));
    EXPECT_THAT(e.what(), HasSubstr("step 10"));  // 0.5^10 < 1e-3 x the first step
  }
}

// ---- Margins of the particles' and the springs' stable steps (issue 20, finding 4) -------------
namespace {

// The runs below at `factor` x the estimated stable step, guards as the scenes have them unless
// `energy_guard` is 0. What a guard said, or "" when the run went its `steps`.
std::string run_at(Scheduler& s, double factor, long steps, double energy_guard = 0.05, RunResult* out = nullptr) {
  RunControl rc;
  rc.t_end = 1e9;
  rc.max_steps = steps;
  rc.safety = factor;
  rc.energy_guard = energy_guard;
  try {
    const RunResult r = s.run(rc);
    if (out) *out = r;
  } catch (const InstabilityError& e) {
    return e.what();
  }
  return "";
}

// A free 2 m x 0.6 m plate of PCMM particles (R 5 cm, staggered rows: equilateral elements, one
// copy each), its left end fixed, started from a smooth velocity field as the block plate above.
struct ParticlePlate {
  std::unique_ptr<pcmm::ParticleSolver> s;
  Scheduler sch;
  double e0 = 0;
  std::vector<double> v_prev;
  double worst = 0;  // the largest |E - E0| / E0 of the conserved energy below
  ParticlePlate() {
    std::vector<pcmm::Disc> d;
    for (int j = 0; j < 7; ++j)
      for (int i = 0; i < (j % 2 ? 19 : 20); ++i) d.push_back({0.05 + 0.1 * i + (j % 2 ? 0.05 : 0), 0.05 + std::sqrt(3.0) * 0.05 * j, 0.05});
    s = std::make_unique<pcmm::ParticleSolver>("plate", test::rock(), d, 0.05, 0.01);
    for (int i = 0; i < s->size(); ++i)
      if (s->p.x0[2 * i] < 0.06) s->fix(i, 0), s->fix(i, 1);
    s->finalize();
    for (int i = 0; i < s->size(); ++i) s->p.v[2 * i + 1] = 0.1 * s->p.x0[2 * i] / 2.0;
    e0 = s->kinetic_energy();
    v_prev = s->p.v;
    sch.add(s.get());
    // The energy central differences conserve for a linear system at a constant step, measured
    // at step n: 1/2 m v(n-1/2) . v(n+1/2) plus the elements' strain energy (the forces' own,
    // test_coupling_support.hpp). The ledger's particle estimate (m_p / rho at the mean particle
    // stress, P16) misses 14% of this plate's strain energy in bending: the mean over a
    // particle's elements smooths a stress that changes sign across 7 rows (measured at step 99
    // at safety 0.8: 1.49 J against the elements' 1.72 J), so the ledger's balance error reaches
    // 0.064 at safety 0.8 and the default guard (0.05) stops this sound run at step 100.
    sch.add_observer([this](const StepInfo&, const RunResult&) {
      double ke = 0;
      for (int i = 0; i < s->size(); ++i) ke += 0.5 * s->p.mass[i] * (v_prev[2 * i] * s->p.v[2 * i] + v_prev[2 * i + 1] * s->p.v[2 * i + 1]);
      v_prev = s->p.v;
      worst = std::max(worst, std::abs(ke + test::element_strain_energy(*s) - e0) / e0);
    });
  }
};

}  // namespace

// 0.9 x the particles' estimate (the element bound, docs/method.md 11): the conserved energy stays
// at its initial value over 10^4 steps. The energy guard is off: the ledger's particle estimate is
// not this energy (ParticlePlate). Bound 1e-3: the scheme conserves this quantity exactly for a
// linear system; what moves it is the geometric nonlinearity (strains ~1e-6 here) and the step's
// recomputation every 10 steps as the elements rotate (measured 3.2e-5 over the first 100 steps).
TEST(TimeStep, ParticlesHoldAtNinetyPercentFor10kSteps) {
  ParticlePlate p;
  EXPECT_EQ(run_at(p.sch, 0.9, 10000, 0), "");
  std::printf("particle plate at 0.9: |E - E0| / E0 at most %.3g over 10^4 steps\n", p.worst);
  EXPECT_LT(p.worst, 1e-3);
}

// 1.2 x: the run blows up (the element bound is within 1.2 of the true step on this lattice; on
// the square lattice, with two copies of each of four triangles per cell, it is 1.2-1.4 below and
// 1.2 x holds), and the energy guard stops it naming what limits the step. That it is a blow-up
// and not the ledger's error: the conserved energy has grown by more than 10^3 (measured 2e6 by
// step 99).
TEST(TimeStep, ParticlesAtOneTwentyPercentAreCaught) {
  ParticlePlate p;
  const std::string e = run_at(p.sch, 1.2, 10000);
  EXPECT_THAT(e, HasSubstr("step "));
  EXPECT_THAT(e, HasSubstr("limited by particles 'plate' element"));
  EXPECT_GT(p.worst, 1e3);
}

namespace {

// The largest kinetic energy of the run over its initial one.
struct KineticWatch {
  double ke0 = 0, max_ratio = 0;
  void watch(Scheduler& s, std::function<double()> ke) {
    ke0 = ke();
    s.add_observer([this, ke](const StepInfo&, const RunResult&) { max_ratio = std::max(max_ratio, ke() / ke0); });
  }
};

// A 6 x 4 cluster of soft particles (cross lattice, r 5 mm) resting on an elastic block whose base
// is fixed, under gravity, through particle-edge springs of the default law (K_n = M_soft: a spring
// as stiff as the particles' elements, the setting in which a run at 0.8 x once blew up); small
// velocities on every particle.
struct ClusterOnFixedBlock {
  BlockSolver blocks;
  std::unique_ptr<pcmm::ParticleSolver> cluster;
  std::unique_ptr<coupling::PointEdgeContacts> contacts;
  Scheduler sch;
  KineticWatch ke;
  ClusterOnFixedBlock() {
    blocks.add_block("block", rectangle_mesh(0, 0, 0.2, 0.05, 8, 2, MeshPattern::alternating), test::elastic(2000, 1e8, 0.25));
    blocks.finalize();
    for (int n : blocks.side_nodes(0, "bottom", 1e-9)) blocks.fix(n, 0), blocks.fix(n, 1);
    blocks.set_gravity(0, -9.81);
    const Material soft = test::elastic(1000, 2e7, 0.3);
    cluster = test::cluster(soft, 0.07, 0.0549, 6, 4, 0.005, 0, 0);
    cluster->set_gravity(0, -9.81);
    for (int i = 0; i < cluster->size(); ++i)
      cluster->p.v[2 * i] = 0.01 * std::cos(78.233 * i), cluster->p.v[2 * i + 1] = 0.01 * std::sin(12.9898 * i);
    contacts = std::make_unique<coupling::PointEdgeContacts>("cluster-block", coupling::default_contact_law(soft, 0, 0, 30), 0.0025);
    contacts->add_particles(*cluster);
    contacts->add_block_edges(blocks, 0);
    contacts->finalize();
    sch.add(&blocks), sch.add(cluster.get()), sch.add(contacts.get());
    ke.watch(sch, [this] { return blocks.kinetic_energy() + cluster->kinetic_energy(); });
  }
};

// A 5 cm one-cell block resting on a 20 x 5 cm block whose base is fixed, under gravity, through
// vertex-edge springs of the default penalty (kVertexPenalty x M) both ways; small velocities on
// the top block's nodes.
struct BlockOnFixedBlock {
  BlockSolver blocks;
  std::unique_ptr<coupling::PointEdgeContacts> contacts;
  Scheduler sch;
  KineticWatch ke;
  BlockOnFixedBlock() {
    const Material rock = test::elastic(2400, 1e8, 0.25);
    blocks.add_block("base", rectangle_mesh(0, 0, 0.2, 0.05, 4, 1, MeshPattern::regular), rock);
    blocks.add_block("top", rectangle_mesh(0.08, 0.0499, 0.05, 0.05, 1, 1, MeshPattern::regular), rock);
    blocks.finalize();
    for (int n : blocks.side_nodes(0, "bottom", 1e-9)) blocks.fix(n, 0), blocks.fix(n, 1);
    blocks.set_gravity(0, -9.81);
    for (int n = blocks.blocks()[1].node_begin; n < blocks.blocks()[1].node_end; ++n) blocks.v[2 * n + 1] = 0.01 * std::sin(3.1 * n);
    contacts = std::make_unique<coupling::PointEdgeContacts>("blocks", coupling::default_contact_law(rock, 0, 0, 30, true), 0.002);
    for (int b = 0; b < 2; ++b) contacts->add_block_vertices(blocks, b), contacts->add_block_edges(blocks, b);
    contacts->finalize();
    sch.add(&blocks), sch.add(contacts.get());
    ke.watch(sch, [this] { return blocks.kinetic_energy(); });
  }
};

}  // namespace

// The springs' estimate, 2 / sqrt(omega_springs^2 + omega_elements^2) (point_edge_contacts.cpp),
// at 0.9 x over 10^4 steps: the kinetic energy stays of the order of what the start gave it (the
// initial velocities, the settling under gravity and the 0.1 mm initial overlaps; measured at most
// 1.14 x and 1.73 x the initial). Bound 3 x: an unstable mode grows without limit (measured 10^10
// within a few hundred steps in the runs below). The energy guard is off for the cluster: its
// ledger carries the particles' strain estimate (ParticlePlate); the blocks' ledger is exact for
// elements, and its balance at 0.9 x is bounded by what the springs' onsets hold: off too, the test
// measures its own.
TEST(TimeStep, SpringsHoldAtNinetyPercentFor10kSteps) {
  ClusterOnFixedBlock pe;
  EXPECT_EQ(run_at(pe.sch, 0.9, 10000, 0), "");
  EXPECT_GT(pe.contacts->contacts().size(), 0u);
  EXPECT_LT(pe.ke.max_ratio, 3.0);
  BlockOnFixedBlock ve;
  EXPECT_EQ(run_at(ve.sch, 0.9, 10000, 0), "");
  EXPECT_GT(ve.contacts->contacts().size(), 0u);
  EXPECT_LT(ve.ke.max_ratio, 3.0);
  std::printf("springs at 0.9: kinetic energy at most %.3g (particle-edge), %.3g (vertex-edge) x the initial\n",
              pe.ke.max_ratio, ve.ke.max_ratio);
}

// Beyond the estimate a guard stops the run naming the entity. Vertex-edge springs (the penalty,
// 0.1 M, is soft beside the blocks' elements: the sum of squares is close to the true frequency):
// 1.2 x blows up within 30 steps and the inverted-element guard names the block and element.
// Particle-edge springs as stiff as the particles' elements: the sum of the two frequencies
// squared is the bound of a sum of two matrices, tight only when their top modes coincide, and
// here they do not: 1.2 x holds (measured: 1.2 x holds 10^4 steps, 1.5 x blows up at step 2155; the
// same with K_n = 100 M: 1.5 x holds, 2 x blows up). So the particle-edge margin is checked at 1.5 x.
TEST(TimeStep, SpringsBeyondTheirStepAreCaught) {
  BlockOnFixedBlock ve;
  std::string e = run_at(ve.sch, 1.2, 10000);
  EXPECT_THAT(e, HasSubstr("step "));
  EXPECT_THAT(e, HasSubstr("block '"));
  EXPECT_THAT(e, HasSubstr("' element "));
  EXPECT_GT(ve.ke.max_ratio, 1e3);
  ClusterOnFixedBlock pe;
  e = run_at(pe.sch, 1.5, 10000);
  EXPECT_THAT(e, HasSubstr("step "));
  EXPECT_THAT(e, HasSubstr("contacts 'cluster-block' spring particles 'cluster' particle"));
  EXPECT_GT(pe.ke.max_ratio, 1e3);
}

namespace {
// 12 particles (r 5 mm) in a row 0.99 x 2r apart: every neighbour pair 1% into each other, held by
// overlap springs (k = 10 M, onset 0) and nothing else (a row forms no element); the end
// particles fixed, every particle fixed in y; small x velocities.
struct OverlapChain {
  std::unique_ptr<pcmm::ParticleSolver> s;
  Scheduler sch;
  KineticWatch ke;
  explicit OverlapChain(bool fixed_ends) {
    const Material m = test::elastic(1000, 1e6, 0.25);
    std::vector<pcmm::Disc> d;
    for (int i = 0; i < 12; ++i) d.push_back({0.005 + 0.0099 * i, 0.005, 0.005});
    s = std::make_unique<pcmm::ParticleSolver>("row", m, d, 0.005, 0.002);
    s->set_overlap_springs({10 * (m.K + 4 * m.G / 3), 0});
    for (int i = 0; i < s->size(); ++i) {
      s->fix(i, 1);
      if (fixed_ends && (i == 0 || i == 11)) s->fix(i, 0);
    }
    s->finalize();
    for (int i = 0; i < s->size(); ++i) s->p.v[2 * i] = 0.01 * std::sin(12.9898 * i);
    sch.add(s.get());
    ke.watch(sch, [this] { return s->kinetic_energy(); });
  }
};
}  // namespace

// Overlap springs (particle_overlap.hpp): their bound 2 k n_i / m_i is Gershgorin's, tight for a
// row's alternating mode (4 k / m with 2 springs), so the row tests both margins, with the
// default guard on. The ledger holds the springs' stored energy (particle_solver.cpp, add_energy)
// beside the half-step kinetic energy, which differs from the energy central differences conserve
// by up to (omega dt / 2)^2 of each mode's energy: at 0.9 x the balance stays within a tenth of the
// guard, 5e-3 (measured 6.6e-4), over 10^4 steps. 1.2 x is stopped by the energy guard, naming
// the particle whose springs limit the step. (With the springs' work in the ledger instead, the
// balance closed to 1e-33 while the row's kinetic energy grew 10^34-fold, and no guard fired.)
TEST(TimeStep, OverlapSpringsHoldAtNinetyPercentAndAreCaughtAtOneTwenty) {
  OverlapChain ok(true);
  EXPECT_EQ(run_at(ok.sch, 0.9, 10000), "");
  EXPECT_LT(ok.sch.ledger().balance_error, 5e-3);
  OverlapChain bad(true);
  const std::string e = run_at(bad.sch, 1.2, 10000);
  EXPECT_THAT(e, HasSubstr("energy balance"));
  EXPECT_THAT(e, HasSubstr("overlap springs of particles 'row' particle"));
}

// When every element and spring is gone (the row's free ends let it fly apart), no solver limits
// the step: the scheduler keeps the step in force rather than taking one step to t_end (it did:
// the run ended at step 1501 at t = 1e9 s, every particle moved by v x 1e9 s, through whatever stood
// in its way).
TEST(TimeStep, NothingLeftToLimitTheStepKeepsTheStepInForce) {
  OverlapChain row(false);
  RunResult r;
  EXPECT_EQ(run_at(row.sch, 0.9, 2000, 0.05, &r), "");
  EXPECT_EQ(r.steps, 2000);
  EXPECT_LT(r.t, 1.0);
}
