// A block made of explosive (jwl_block.hpp): the JWL products on a triangle mesh, with the
// programmed burn and dE = -p dV by the work of the elements' corner forces.
#include <gtest/gtest.h>

#include <cstdio>
#include <string>

#include "cdem/fem/block_builder.hpp"
#include "cdem/fem/energy.hpp"
#include "cdem/fem/errors.hpp"
#include "cdem/fem/jwl.hpp"
#include "cdem/fem/scene.hpp"
#include "cdem/fem/scheduler.hpp"

using namespace cdem;

namespace {

constexpr double kRho0 = 1630;
// The paper's TNT (scenes/contact_burst.json), at detonation speed D.
nlohmann::json tnt_json(double D) {
  return {{"model", "jwl"}, {"rho", kRho0}, {"A", 371.2e9}, {"B", 3.2e9}, {"R1", 4.2}, {"R2", 0.95},
          {"w", 0.3},       {"E0", 7.0e9},  {"D", D}};
}

// One block "tnt" of explosive, an nx x ny cell rectangle of size Lx x Ly, detonated at `det`.
nlohmann::json tnt_block_scene(double Lx, double Ly, int nx, int ny, const std::vector<double>& det, double D,
                               double t_end) {
  return {{"name", "tnt_block"},
          {"materials", {{"tnt", tnt_json(D)}}},
          {"blocks",
           {{{"name", "tnt"}, {"material", "tnt"},
             {"mesh", {{"rectangle", {{"origin", {0, 0}}, {"size", {Lx, Ly}}, {"cells", {nx, ny}}, {"pattern", "alternating"}}}}}}}},
          {"charges", {{{"body", "tnt"}, {"material", "tnt"}, {"detonation", det}}}},
          {"time", {{"t_end", t_end}, {"dt_every", 1}}}};
}

struct BlockRun {
  Scene s;
  BlockSolver b;
  Scheduler sch;
  double worst = 0;
  explicit BlockRun(const nlohmann::json& j) : s(parse_scene(j, "tnt_block.json")) {
    build_blocks(s, 0, b);
    sch.add(&b);
    sch.add_observer([&](const StepInfo&, const RunResult&) { worst = std::max(worst, sch.ledger().balance_error); });
  }
};

}  // namespace

// The programmed burn in a block strip held in 1D strain (150 x 1 cells of 2 mm, every node fixed
// in y), detonated at its left end against a rigid wall (fixed in x), at the products' own CJ
// speed: as for the particle strip (test_jwl.cpp, ProgrammedBurn), a steady front carries P_CJ
// (20.27 GPa). Every element's peak over 0.1-0.2 m within 12% of P_CJ and none above it by more
// than 5%, as for the particles; measured 18.67-20.18 GPa with a 5-cell ramp. (With the
// particles' 3-cell ramp the elements' own pressures, not averaged over a particle's elements as
// the particles' are, ring above the front to 21.65 GPa, 6.8% over P_CJ, with no artificial
// viscosity to damp them: the ramp is the front's width, a scene parameter.) Every force is a gas force and each element's
// energy is debited with its corner forces' work in the ledger's pairing: the balance holds to
// round-off (bound 1e-9).
TEST(JwlBlock, ProgrammedBurnReachesTheChapmanJouguetState) {
  const CjState cj = jwl_cj_state({371.2e9, 3.2e9, 4.2, 0.95, 0.3, 7.0e9, 6930}, kRho0);
  const int nx = 150;
  const double h = 2e-3, L = h * nx;
  nlohmann::json j = tnt_block_scene(L, h, nx, 1, {0, 0.5 * h}, cj.D, 0.8 * L / cj.D);
  j["boundaries"] = {{{"block", "tnt"}, {"box", {-1, -1, 1, 1}}, {"fix", {"y"}}},
                     {{"block", "tnt"}, {"side", "left"}, {"fix", {"x"}}}};
  j["charges"][0]["burn_cells"] = 5;
  BlockRun r(j);
  const JwlBlock& jb = *r.b.jwl(0);
  std::vector<double> peak(r.b.num_elements(), 0.0);
  r.sch.add_observer([&](const StepInfo&, const RunResult&) {
    for (int e = 0; e < r.b.num_elements(); ++e) peak[e] = std::max(peak[e], jb.pressure()[e]);
  });
  r.sch.run(r.s.time);
  double lo = 1e300, hi = 0, first = 0, last = 0;
  for (int e = 0; e < r.b.num_elements(); ++e) {
    const auto& t = r.b.tri[e];
    const double cx = (r.b.x0[2 * t[0]] + r.b.x0[2 * t[1]] + r.b.x0[2 * t[2]]) / 3;
    if (cx < 0.1 || cx > 0.2) continue;
    lo = std::min(lo, peak[e]), hi = std::max(hi, peak[e]);
    if (first == 0) first = peak[e];
    last = peak[e];
  }
  std::printf("block burn: CJ %.3f GPa, front peaks %.3f - %.3f GPa, worst balance %.3g\n", cj.p / 1e9, lo / 1e9,
              hi / 1e9, r.worst);
  EXPECT_GT(lo, 0.88 * cj.p);
  EXPECT_LT(hi, 1.05 * cj.p);
  EXPECT_GT(last, first);
  EXPECT_EQ(jb.burn()[r.b.num_elements() / 2], 1.0);
  EXPECT_LT(r.worst, 1e-9);
}

// Energy accounting on a block in 2D: a 0.2 m square of explosive (40 x 40 cells), detonated at
// its centre, bursts into free space for 40 us; its elements stretch and shear. The chemical
// energy released (all of it: the burn is over by 21 us) is what the products did as work on
// the nodes (ledger: explosive) plus what remains in them (their internal energy); the work is
// all kinetic here, and equals the kinetic energy to round-off, since the debit is the ledger's
// own pairing of force and motion (bound 1e-9 relative; sums of ~10^4 terms).
TEST(JwlBlock, BurstReleasedEqualsWorkPlusWhatRemainsInTheGas) {
  BlockRun r(tnt_block_scene(0.2, 0.2, 40, 40, {0.1, 0.1}, 6930, 4e-5));
  const long steps = r.sch.run(r.s.time).steps;
  const JwlBlock& jb = *r.b.jwl(0);
  const EnergyLedger l = r.sch.ledger();
  const double work = jb.work(r.b.tri.data(), r.b.v.data(), r.b.elem_force.data());
  const double gas = jb.internal_energy();
  std::printf("block burst: released %.6g J/m, work %.6g, gas %.6g, kinetic %.6g, worst balance %.3g, %ld steps\n",
              jb.released(), work, gas, l.kinetic, r.worst, steps);
  EXPECT_NEAR(jb.released(), 0.2 * 0.2 * 7.0e9, 1e-9 * jb.released());  // all burned
  EXPECT_DOUBLE_EQ(l.explosive, work);
  // The debited work and the internal energy add up to the release (the pending step's work, in
  // the work and not yet debited, is the difference: well under a percent of it).
  EXPECT_NEAR(jb.released(), work + gas, 0.01 * jb.released());
  EXPECT_GT(work, 0.05 * jb.released());
  EXPECT_NEAR(l.kinetic, work, 1e-9 * work);
  EXPECT_LT(r.worst, 1e-9);
}

// A block of explosive is a charge as a whole: its 'charges' entry gives the detonation and no
// region; bad input names the file and the key.
TEST(JwlBlock, InputErrorsNameTheKey) {
  auto message = [](const nlohmann::json& j) {
    try {
      const Scene s = parse_scene(j, "bad.json");
      BlockSolver b;
      build_blocks(s, 0, b);
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  nlohmann::json j = tnt_block_scene(0.1, 0.1, 4, 4, {0.05, 0.05}, 6930, 1e-5);
  j["charges"][0]["disc"] = {{"centre", {0.05, 0.05}}, {"radius", 0.01}};
  EXPECT_NE(message(j).find("key 'charges[0].disc' is not allowed: block 'tnt' is explosive as a whole"),
            std::string::npos)
      << message(j);
  j = tnt_block_scene(0.1, 0.1, 4, 4, {0.05, 0.05}, 6930, 1e-5);
  j["charges"][0].erase("detonation");
  EXPECT_NE(message(j).find("key 'charges[0].detonation' is required for the explosive block 'tnt'"), std::string::npos)
      << message(j);
  j = tnt_block_scene(0.1, 0.1, 4, 4, {0.05, 0.05}, 6930, 1e-5);
  j.erase("charges");
  EXPECT_NE(message(j).find("bad.json: block 'tnt' is made of the explosive 'tnt' and has no burn"), std::string::npos)
      << message(j);
}
