// The block pacing wrappers (block_pacing.hpp): a subcycled block solver against the block solver
// itself, and a rigid block set.
#include <gtest/gtest.h>

#include "cdem/fem/block_pacing.hpp"
#include "cdem/fem/errors.hpp"
#include "cdem/fem/scheduler.hpp"
#include "test_support.hpp"

using namespace cdem;

namespace {

// A 1 m x 0.25 m elastic plate under gravity, its left side driven at a constant velocity: it
// swings and deforms, so every phase of the block solver does work.
void make_plate(BlockSolver& b) {
  b.add_block("plate", rectangle_mesh(0, 0, 1, 0.25, 8, 2, MeshPattern::alternating), test::rock());
  b.set_gravity(0, -9.81);
  b.finalize();
  VelocityFunction f;
  f.value = 0.5;
  const int k = b.add_velocity_function(f);
  for (int n : b.side_nodes(0, "left", 1e-9)) b.prescribe_velocity(n, 0, k);
}

// A contact set stand-in: a constant load on the plate's right end, written into f_con in the
// contact phase, as a contact set does.
class ConstantContact final : public Solver {
 public:
  explicit ConstantContact(BlockSolver& b) : b_(b), nodes_(b.side_nodes(0, "right", 1e-9)) {}
  std::string name() const override { return "constant contact"; }
  DtEstimate stable_dt() const override { return {}; }
  void clear_forces() override {}
  void contact_forces(const StepInfo&) override {
    for (int n : nodes_) b_.f_con[2 * n + 1] += -2e5;
  }
  void integrate(const StepInfo&) override {}

 private:
  BlockSolver& b_;
  std::vector<int> nodes_;
};

// dt fixed at the first estimate, so two runs take steps of exactly the same size.
RunControl fixed_dt(double t_end) {
  RunControl c;
  c.t_end = t_end;
  c.dt_every = 1 << 30;
  return c;
}

}  // namespace

// With one sub-step the wrapper is the block solver, bit for bit.
TEST(BlockPacing, OneSubStepIsTheBlockSolver) {
  BlockSolver a, b;
  make_plate(a);
  make_plate(b);
  ConstantContact ca(a), cb(b);
  SubcycledBlocks sb(b, 1);
  Scheduler s1, s2;
  s1.add(&a), s1.add(&ca);
  s2.add(&sb), s2.add(&cb);
  const RunResult r1 = s1.run(fixed_dt(2e-4)), r2 = s2.run(fixed_dt(2e-4));
  EXPECT_EQ(r1.steps, r2.steps);
  EXPECT_EQ(a.x, b.x);
  EXPECT_EQ(a.v, b.v);
}

// n = 4 sub-steps per scheduler step take exactly the steps the block solver takes on its own at
// the sub-step (the step sizes agree bit for bit: 4 is a power of two), with the contact force held
// over the sub-steps. So the subcycled run equals the fine run to round-off of the time sums.
TEST(BlockPacing, SubStepsEqualTheFineRun) {
  BlockSolver a, b;
  make_plate(a);
  make_plate(b);
  ConstantContact ca(a), cb(b);
  SubcycledBlocks sb(b, 4);
  EXPECT_EQ(sb.stable_dt().dt, 4 * b.stable_dt().dt);
  Scheduler fine, coarse;
  fine.add(&a), fine.add(&ca);
  coarse.add(&sb), coarse.add(&cb);
  const double dt = 0.8 * a.stable_dt().dt;
  const RunResult rf = fine.run(fixed_dt(400 * dt)), rc = coarse.run(fixed_dt(400 * dt));
  EXPECT_EQ(rf.steps, 4 * rc.steps);
  double umax = 0, diff = 0;
  for (std::size_t i = 0; i < a.x.size(); ++i) {
    umax = std::max(umax, std::abs(a.x[i] - a.x0[i]));
    diff = std::max(diff, std::abs(a.x[i] - b.x[i]));
  }
  ASSERT_GT(umax, 1e-4);  // the plate moved: the comparison means something
  // Only the step times differ (t + k h against a running sum), and the constant velocity and the
  // constant load do not depend on time: the positions agree to round-off.
  EXPECT_LE(diff, 1e-12 * umax);
  const EnergyLedger lf = fine.ledger(), lc = coarse.ledger();
  EXPECT_NEAR(lf.kinetic, lc.kinetic, 1e-9 * lf.kinetic);
  EXPECT_NEAR(lf.external_work, lc.external_work, 1e-9 * std::abs(lf.external_work));
}

// Without the hold (f_con cleared after the first sub-step) the load would act on one sub-step in
// four: the held load moves the plate's right end four times as far as a quarter load would.
TEST(BlockPacing, ContactForceIsHeldOverTheSubSteps) {
  BlockSolver b;
  b.add_block("plate", rectangle_mesh(0, 0, 1, 0.25, 8, 2, MeshPattern::alternating), test::rock());
  b.finalize();
  ConstantContact cb(b);
  SubcycledBlocks sb(b, 4);
  Scheduler s;
  s.add(&sb), s.add(&cb);
  const double dt = 4 * 0.8 * b.stable_dt().dt;
  RunControl one = fixed_dt(1.0);
  one.max_steps = 1;
  s.run(one);  // one scheduler step of four sub-steps, from rest
  // Momentum after one scheduler step = load x time, exactly, if the load acts on every sub-step.
  double py = 0;
  for (int n = 0; n < b.num_nodes(); ++n) py += b.mass[n] * b.v[2 * n + 1];
  const double load = -2e5 * b.side_nodes(0, "right", 1e-9).size();
  EXPECT_NEAR(py, load * dt, 1e-9 * std::abs(load * dt));
}

// A rigid block set: every node driven, no element work, no time-step limit; the reactions carry
// the contact load. A free node is an error naming it.
TEST(BlockPacing, RigidBlocksMoveWithTheirDriveAndCarryTheLoad) {
  BlockSolver b;
  b.add_block("plate", rectangle_mesh(0, 0, 1, 0.25, 8, 2, MeshPattern::alternating), test::rock());
  b.finalize();
  try {
    RigidBlocks bad(b);
    ADD_FAILURE() << "a free node was accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("block 'plate' node 0"), std::string::npos) << e.what();
  }
  VelocityFunction f;
  f.value = 0.1;
  const int k = b.add_velocity_function(f);
  for (int n = 0; n < b.num_nodes(); ++n) b.prescribe_velocity(n, 0, k), b.fix(n, 1);
  RigidBlocks r(b);
  EXPECT_FALSE(std::isfinite(r.stable_dt().dt));
  ConstantContact c(b);
  Scheduler s;
  s.add(&r), s.add(&c);
  RunControl rc = fixed_dt(0.01);
  rc.max_steps = 100;
  EXPECT_THROW(s.run(rc), InstabilityError);  // no solver gives a finite step
  // The rigid body moves at its velocity, undeformed: drive it at a step of its own.
  class Pace final : public Solver {
    std::string name() const override { return "pace"; }
    DtEstimate stable_dt() const override { return {1e-3, "pace"}; }
    void clear_forces() override {}
    void integrate(const StepInfo&) override {}
  } pace;
  s.add(&pace);
  const RunResult res = s.run(fixed_dt(0.1));
  for (int n = 0; n < b.num_nodes(); ++n) {
    EXPECT_NEAR(b.x[2 * n] - b.x0[2 * n], 0.1 * res.t, 1e-12);
    EXPECT_EQ(b.x[2 * n + 1], b.x0[2 * n + 1]);
  }
  const auto right = b.side_nodes(0, "right", 1e-9);
  EXPECT_NEAR(b.reaction(right)[1], 2e5 * right.size(), 1e-6);  // the drive holds the load
  EXPECT_EQ(b.strain_energy(), 0.0);
}
