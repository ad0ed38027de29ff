// The stable time step (docs/method.md 11) and the guards that stop an unstable run.
#include <gtest/gtest.h>
#include <gmock/gmock.h>

#include <cmath>
#include <random>

#include "cdem/fem/block_solver.hpp"
#include "cdem/fem/cst_kernel.hpp"
#include "cdem/fem/errors.hpp"
#include "cdem/fem/scheduler.hpp"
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
