// A block made of explosive (jwl_block.hpp): the JWL products on a triangle mesh, with the
// programmed burn and dE = -p dV by the work of the elements' corner forces.
#include <gtest/gtest.h>

#include <cmath>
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

namespace {
// The block burst below at time.safety `safety`: released, kinetic energy, the gas's energy from
// the closed-form isentropes, the worst and mean relative difference of the elements' pressures
// from their isentropes', the ledger's explosive work and worst balance.
struct BurstAccount {
  double released = 0, block_released = 0, kinetic = 0, gas = 0, p_worst = 0, p_mean = 0, explosive = 0, worst = 0;
  long steps = 0;
};
BurstAccount block_burst(double safety) {
  nlohmann::json j = tnt_block_scene(0.2, 0.2, 40, 40, {0.1, 0.1}, 6930, 4e-5);
  j["time"]["safety"] = safety;
  BlockRun r(j);
  const JwlParams J{371.2e9, 3.2e9, 4.2, 0.95, 0.3, 7.0e9, 6930};  // the scene's (tnt_json)
  const int ne = r.b.num_elements();
  auto twice_area = [&](const std::vector<double>& x, int e) {
    const auto& t = r.b.tri[e];
    return (x[2 * t[1]] - x[2 * t[0]]) * (x[2 * t[2] + 1] - x[2 * t[0] + 1]) -
           (x[2 * t[2]] - x[2 * t[0]]) * (x[2 * t[1] + 1] - x[2 * t[0] + 1]);
  };
  auto isentrope_p = [&](double C, double V) { return J.A * std::exp(-J.R1 * V) + J.B * std::exp(-J.R2 * V) + C * std::pow(V, -1 - J.w); };
  std::vector<double> C(ne, 0.0), x_prev = r.b.x, x_last = r.b.x;
  std::vector<char> burnt(ne, 0);
  const JwlBlock& jb = *r.b.jwl(0);
  r.sch.add_observer([&](const StepInfo&, const RunResult&) {
    // This step's pressures were computed at its start, at x(n) (x_prev here).
    for (int e = 0; e < ne; ++e) {
      if (burnt[e] || jb.burn()[e] < 1) continue;
      const double V = twice_area(x_prev, e) / twice_area(r.b.x0, e);
      C[e] = (jb.pressure()[e] - isentrope_p(0, V)) * std::pow(V, 1 + J.w);
      burnt[e] = 1;
    }
    x_last = x_prev, x_prev = r.b.x;
  });
  BurstAccount a;
  a.steps = r.sch.run(r.s.time).steps;
  for (int e = 0; e < ne; ++e) {
    EXPECT_TRUE(burnt[e]) << "element " << e;
    const double S0 = 0.5 * twice_area(r.b.x0, e), V = twice_area(r.b.x, e) / twice_area(r.b.x0, e);
    a.gas += S0 * (J.A / J.R1 * std::exp(-J.R1 * V) + J.B / J.R2 * std::exp(-J.R2 * V) + C[e] / J.w * std::pow(V, -J.w));
    const double Vl = twice_area(x_last, e) / twice_area(r.b.x0, e), ps = isentrope_p(C[e], Vl);
    const double rel = std::abs(jb.pressure()[e] - ps) / ps;
    a.p_worst = std::max(a.p_worst, rel), a.p_mean += rel / ne;
  }
  a.released = 0.2 * 0.2 * J.E0;
  a.block_released = jb.released();
  a.kinetic = r.sch.ledger().kinetic, a.explosive = r.sch.ledger().explosive, a.worst = r.worst;
  std::printf("block burst at %.2f: released %.6g J/m, kinetic %.6g, gas (isentropes) %.6g, gas (block) %.6g; "
              "(gas + kinetic - released) / released %.3g; pressures off their isentropes by %.3g at the worst, "
              "%.3g in the mean; worst balance %.3g, %ld steps\n",
              safety, a.released, a.kinetic, a.gas, jb.internal_energy(), (a.gas + a.kinetic - a.released) / a.released,
              a.p_worst, a.p_mean, a.worst, a.steps);
  return a;
}
}  // namespace

// Energy accounting on a block in 2D: a 0.2 m square of explosive (40 x 40 cells), detonated at
// its centre, bursts into free space for 40 us; its elements stretch and shear. Each term is
// computed its own way:
// - released: E0 times the square's area (the burn is over by 21 us);
// - the work the products did: the nodes' kinetic energy (the ledger's, from the velocities), all
//   there is here;
// - what remains in the gas: from the closed-form isentrope (jwl.hpp), not from the block's
//   bookkeeping. FEM elements never die, and once an element has burnt (F = 1) its products
//   follow dE = -p dV, the isentrope through its state at that moment: E_s(V) = A/R1 e^(-R1 V) +
//   B/R2 e^(-R2 V) + C/w V^-w, p_s = A e^(-R1 V) + B e^(-R2 V) + C V^-(1+w), each element's C
//   from its pressure and relative volume at the first step it is burnt. The gas's energy is
//   sum S0 E_s(V) at the end, and each element's pressure must be its isentrope's.
// The block debits each element with its corner forces' work in the ledger's pairing. Its energy
// when its pressure is computed at step n holds the work up to v(n-1/2) only, half a step behind
// its volume, so the products follow their isentropes to first order in the step (not second):
// measured (gas + kinetic - released) / released -2.8e-3, -1.1e-3, -5.3e-4 and mean pressure
// errors 1.9%, 0.90%, 0.44% at safety 0.8, 0.4 and 0.2. So the checks: at the default 0.8, the
// account within 0.5% and the mean pressure within 4% (the first-order error, twice measured);
// at 0.4, both smaller by at least 1.8 x (first order: 2). The kinetic energy equals the ledger's
// work of the products' forces to round-off (bound 1e-9 relative; sums of ~10^4 terms).
TEST(JwlBlock, BurstReleasedEqualsWorkPlusWhatRemainsInTheGas) {
  const BurstAccount a = block_burst(0.8), b = block_burst(0.4);
  EXPECT_NEAR(a.block_released, a.released, 1e-9 * a.released);  // all burned
  const double ea = std::abs(a.gas + a.kinetic - a.released) / a.released;
  const double eb = std::abs(b.gas + b.kinetic - b.released) / b.released;
  EXPECT_LT(ea, 5e-3);
  EXPECT_LT(a.p_mean, 0.04);
  EXPECT_GT(ea / eb, 1.8);
  EXPECT_GT(a.p_mean / b.p_mean, 1.8);
  EXPECT_GT(a.kinetic, 0.05 * a.released);
  EXPECT_NEAR(a.kinetic, a.explosive, 1e-9 * a.explosive);
  EXPECT_LT(a.worst, 1e-9);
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
