// The JWL explosive (METHOD.md 7, P25) and its programmed burn in a particle set (charge.hpp).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>

#include "cdem/fem/energy.hpp"
#include "cdem/fem/errors.hpp"
#include "cdem/fem/jwl.hpp"
#include "cdem/fem/scene.hpp"
#include "cdem/fem/scheduler.hpp"
#include "cdem/pcmm/particle_builder.hpp"
#include "test_support.hpp"

using namespace cdem;

namespace {

// TNT with the paper's A, B, R1, R2, w and the handbook's E0 and D (scenes/contact_burst.json).
JwlParams paper_tnt() { return {371.2e9, 3.2e9, 4.2, 0.95, 0.3, 7.0e9, 6930}; }
// The handbook's TNT (Dobratz & Crawford, LLNL Explosives Handbook, 1985): B 3.231 GPa, R1 4.15.
JwlParams handbook_tnt() { return {371.2e9, 3.231e9, 4.15, 0.95, 0.3, 7.0e9, 6930}; }
constexpr double kRho0 = 1630;

nlohmann::json tnt_json(double D) {
  return {{"model", "jwl"}, {"rho", kRho0}, {"A", 371.2e9}, {"B", 3.2e9}, {"R1", 4.2}, {"R2", 0.95},
          {"w", 0.3},       {"E0", 7.0e9},  {"D", D}};
}

// A block of nx x ny particles (radius r, lattice spacing 2r, delta r) of `rock`, with a charge.
nlohmann::json particle_scene(int nx, int ny, double r, const nlohmann::json& rock, const nlohmann::json& charge,
                              double D, double t_end) {
  nlohmann::json j = test::particle_lattice_scene(nx, ny, r, {{"rock", rock}, {"tnt", tnt_json(D)}}, t_end);
  nlohmann::json c = charge;
  c["body"] = "b", c["material"] = "tnt";
  j["charges"] = {c};
  j["time"]["dt_every"] = 1;
  return j;
}

}  // namespace

// P25 against its own isentrope through (V = 1, E0), in closed form (jwl.hpp): on it p = -dE/dV
// (a central difference of E_s, step 1e-5 V: truncation ~1e-10 relative, round-off ~1e-9), and
// p(V, E_s(V)) is the isentrope's pressure (same formula rearranged: round-off, 1e-12).
TEST(Jwl, PressureIsMinusDEdVAlongTheReferenceIsentrope) {
  const JwlParams j = paper_tnt();
  for (double V : {0.6, 0.8, 1.0, 1.5, 2.0, 4.0, 7.0}) {
    const double ps = jwl_isentrope_pressure(j, V), h = 1e-5 * V;
    const double dEdV = (jwl_isentrope_energy(j, V + h) - jwl_isentrope_energy(j, V - h)) / (2 * h);
    EXPECT_NEAR(-dEdV, ps, 1e-8 * ps) << "V = " << V;
    EXPECT_NEAR(jwl_pressure(j, V, jwl_isentrope_energy(j, V)), ps, 1e-12 * ps) << "V = " << V;
  }
  EXPECT_NEAR(jwl_isentrope_energy(j, 1.0), j.E0, 1e-12 * j.E0);
  // dE = -p(V, E) dV integrated from (1, E0) by the midpoint rule, steps of 1e-3 to V = 7, stays
  // on the closed-form isentrope (global error O(dV^2), ~1e-7 of E; bound 1e-5).
  double V = 1, E = j.E0;
  const double dV = 1e-3;
  for (int k = 0; k < 6000; ++k) {
    const double Em = E - 0.5 * dV * jwl_pressure(j, V, E);
    E -= dV * jwl_pressure(j, V + 0.5 * dV, Em);
    V += dV;
  }
  EXPECT_NEAR(E, jwl_isentrope_energy(j, V), 1e-5 * jwl_isentrope_energy(j, V));
}

// The sound speed that sets the time step is the isentrope's slope, c^2 = -V^2/rho0 dp_s/dV
// (central difference, 1e-8 relative).
TEST(Jwl, SoundSpeedIsTheSlopeOfTheIsentrope) {
  const JwlParams j = paper_tnt();
  for (double V : {0.7, 1.0, 2.0, 5.0}) {
    const double h = 1e-5 * V;
    const double slope = (jwl_isentrope_pressure(j, V + h) - jwl_isentrope_pressure(j, V - h)) / (2 * h);
    const double c2 = jwl_sound_speed_sq(j, kRho0, V, jwl_isentrope_energy(j, V));
    EXPECT_NEAR(c2, -V * V / kRho0 * slope, 1e-7 * c2) << "V = " << V;
  }
}

// The Chapman-Jouguet point of the handbook's TNT JWL is its published detonation: D 6930 m/s and
// P_CJ 21.0 GPa (Dobratz & Crawford), to the 3-4 digits they are printed with. The paper's rounded
// B and R1 move it to D 6830 m/s, P 20.3 GPa: the scene's D = 6930 overdrives these products by
// 1.5%, and a burn forced at 6930 settles on the weak Rayleigh-Hugoniot point (16.5 GPa).
TEST(Jwl, ChapmanJouguetPointOfTnt) {
  const CjState h = jwl_cj_state(handbook_tnt(), kRho0);
  EXPECT_NEAR(h.D, 6930, 5);
  EXPECT_NEAR(h.p, 21.0e9, 0.05e9);
  EXPECT_NEAR(h.p, kRho0 * h.D * h.D * (1 - h.V), 1e-9 * h.p);  // on the Rayleigh line
  const CjState p = jwl_cj_state(paper_tnt(), kRho0);
  RecordProperty("paper_cj_D", std::to_string(p.D));
  RecordProperty("paper_cj_p_gpa", std::to_string(p.p / 1e9));
  EXPECT_NEAR(p.D, 6830, 5);
  EXPECT_NEAR(p.p, 20.27e9, 0.05e9);
}

// The programmed burn in a strip of explosive held in 1D strain (two rows, every particle fixed
// in y), detonated at its left end against a rigid wall (fixed in x), at the products' own CJ
// speed. Behind a steady front the state moves along the Rayleigh line p = rho0 D^2 (1 - V) as
// the burn fraction rises, and at D = D_CJ that line touches the products' Hugoniot only at the
// CJ point: a steady front carries P_CJ (20.27 GPa). The discrete front (a 3-cell ramp, no
// artificial viscosity) steepens toward it over its run: its peaks at 0.1-0.2 m were measured at
// 18.1-19.0 GPa, rising along the strip. So: every peak there within 12% of P_CJ and none above
// it by more than 5% (the front must not overshoot the CJ state), the peaks rising with distance.
// Energy: in 1D strain an element's area is linear in the motion, so the products' energy change
// and the ledger's work are the same sum (charge.hpp, settle): the balance holds to round-off.
TEST(ProgrammedBurn, ReachesTheChapmanJouguetState) {
  const CjState cj = jwl_cj_state(paper_tnt(), kRho0);
  const int nx = 150;
  const double r = 1e-3, L = 2 * r * (nx - 1);
  nlohmann::json j = particle_scene(nx, 2, r, {{"model", "elastic"}, {"rho", 2500}, {"E", 20e9}, {"nu", 0.25}},
                                    {{"box", {-1, -1, 1, 1}}, {"detonation", {0, r}}}, cj.D, 0.8 * L / cj.D);
  j["boundaries"] = {{{"block", "b"}, {"box", {-1, -1, 1, 1}}, {"fix", {"y"}}},
                     {{"block", "b"}, {"side", "left"}, {"fix", {"x"}}}};
  const Scene s = parse_scene(j, "burn_strip.json");
  auto ps = pcmm::build_particles(s, s.models.at("regular"), 0);
  Scheduler sch;
  sch.add(ps.get());
  std::vector<double> peak(ps->size(), 0.0);
  double worst = 0;
  sch.add_observer([&](const StepInfo&, const RunResult&) {
    for (int i = 0; i < ps->size(); ++i) peak[i] = std::max(peak[i], ps->charge()->pressure()[i]);
    worst = std::max(worst, sch.ledger().balance_error);
  });
  sch.run(s.time);
  double lo = 1e300, hi = 0, first = 0, last = 0;
  for (int i = 0; i < ps->size(); ++i) {
    const double x = ps->p.x0[2 * i], y = ps->p.x0[2 * i + 1];
    if (y > 1e-9 || x < 0.1 || x > 0.2) continue;  // the bottom row, swept by a near-steady front
    lo = std::min(lo, peak[i]), hi = std::max(hi, peak[i]);
    if (first == 0) first = peak[i];
    last = peak[i];
  }
  RecordProperty("peak_min_gpa", std::to_string(lo / 1e9));
  RecordProperty("peak_max_gpa", std::to_string(hi / 1e9));
  std::printf("burn: CJ %.3f GPa (D %.1f), front peaks %.3f - %.3f GPa\n", cj.p / 1e9, cj.D, lo / 1e9, hi / 1e9);
  EXPECT_GT(lo, 0.88 * cj.p);
  EXPECT_LT(hi, 1.05 * cj.p);
  EXPECT_GT(last, first);
  EXPECT_LT(worst, 1e-9);
}

// Energy accounting: a charge burning against elastic rock. A strip in 1D strain (150 x 2
// particles, r 1 mm, every particle fixed in y): the left 0.1 m is TNT detonated at its left end
// (a rigid wall), the rest rock (E 20 GPa). At 40 us the burn is complete and the products have
// pushed a wave well into the rock. The chemical energy released is the charge's volume times
// E0; it equals the work the products did on the particles (ledger: explosive) plus what remains
// in the gas (the charge's own bookkeeping, to round-off); and that work is the kinetic and
// strain energy of rock and products (the ledger's balance, which is what this test is about).
// In 1D strain the products' energy change is the ledger's work exactly (charge.hpp), so what
// is left is the rock's incremental (rate-form) elasticity under a 10 GPa compression: the
// stored energy measured from the current stresses differs from the stress work by the order of
// the volumetric strain times the strain energy: measured 0.61% of the work (balance error
// 0.3%). Bound: 1%. (In 2D, round a disc charge in rock, the same account is 0.4% off at 20 us
// and 12-19% off at 22-30 us, once the products crush the rock elements at the charge's edge:
// a known limit, see the report.)
TEST(ChargeEnergy, ReleasedEqualsWorkOnTheRockPlusWhatRemainsInTheGas) {
  const int nx = 150;
  const double r = 1e-3;
  nlohmann::json j = particle_scene(nx, 2, r, {{"model", "elastic"}, {"rho", 2500}, {"E", 20e9}, {"nu", 0.25}},
                                    {{"box", {-1, -1, 0.1, 1}}, {"detonation", {0, r}}, {"burn_cells", 1}}, 6930, 4e-5);
  j["boundaries"] = {{{"block", "b"}, {"box", {-1, -1, 1, 1}}, {"fix", {"y"}}},
                     {{"block", "b"}, {"side", "left"}, {"fix", {"x"}}}};
  const Scene s = parse_scene(j, "charge_energy.json");
  auto ps = pcmm::build_particles(s, s.models.at("regular"), 0);
  Scheduler sch;
  sch.add(ps.get());
  sch.run(s.time);
  const pcmm::Charge& c = *ps->charge();
  double fmin = 1;
  int count = 0;
  for (int i = 0; i < ps->size(); ++i)
    if (c.particle(i)) fmin = std::min(fmin, c.burn()[i]), ++count;
  EXPECT_EQ(fmin, 1.0);
  // Released: E0 times the charge's volume, the area its particles' elements cover (the lattice
  // cell 2r x 2r per particle, less the half cells at the strip's sides: (columns - 1) x 2r x 2r).
  EXPECT_NEAR(c.released(), 7.0e9 * (count / 2 - 1) * 4 * r * r, 1e-9 * c.released());
  const EnergyLedger l = sch.ledger();
  const double work = c.work(ps->group_triangles(), ps->p), gas = c.gas_energy(ps->group_triangles(), ps->p);
  EXPECT_NEAR(c.released(), work + gas, 1e-9 * c.released());
  EXPECT_GT(work, 0.05 * c.released());  // the products have pushed the rock
  EXPECT_DOUBLE_EQ(l.explosive, work);
  const double moved = l.kinetic + l.strain + l.plastic + l.boundary;
  RecordProperty("work_over_released", std::to_string(work / c.released()));
  RecordProperty("rock_and_products_minus_work_over_work", std::to_string((moved - work) / work));
  RecordProperty("balance_error", std::to_string(l.balance_error));
  std::printf("charge energy: released %.6g J/m, work %.6g, gas %.6g, KE + U %.6g (%.3g%% of the work off), "
              "balance %.3g\n", c.released(), work, gas, moved, 100 * (moved - work) / work, l.balance_error);
  EXPECT_NEAR(moved, work, 0.01 * work);
  EXPECT_LT(l.balance_error, 0.01);
}

// Bad charge input is an InputError naming the file and the key or the body.
TEST(ChargeInput, ErrorsNameTheKey) {
  const nlohmann::json rock = {{"model", "elastic"}, {"rho", 2500}, {"E", 20e9}, {"nu", 0.25}};
  auto message = [](const nlohmann::json& j) {
    try {
      const Scene s = parse_scene(j, "bad.json");
      pcmm::build_particles(s, s.models.at("regular"), 0);
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  nlohmann::json j = particle_scene(5, 5, 0.01, rock, {{"disc", {{"centre", {0.04, 0.04}}, {"radius", 0.01}}}}, 6930, 1e-5);
  j["charges"][0]["material"] = "rock";
  EXPECT_NE(message(j).find("key 'charges[0].material' must be a jwl material"), std::string::npos) << message(j);
  j = particle_scene(5, 5, 0.01, rock, {{"disc", {{"centre", {1, 1}}, {"radius", 0.01}}}}, 6930, 1e-5);
  EXPECT_NE(message(j).find("bad.json: the charge in 'b' holds no particle"), std::string::npos) << message(j);
  j = particle_scene(5, 5, 0.01, rock, {{"disc", {{"centre", {0.04, 0.04}}, {"radius", 0.01}}}}, 6930, 1e-5);
  j["blocks"][0]["material"] = "tnt";
  EXPECT_NE(message(j).find("key 'models.regular.material' names the explosive 'tnt'"), std::string::npos)
      << message(j);
  j.erase("models");
  j.erase("charges");
  try {
    parse_scene(j, "bad.json");
    ADD_FAILURE() << "a block of explosive was accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("bad.json: block 'b' is made of the explosive 'tnt'"), std::string::npos)
        << e.what();
  }
  j = particle_scene(5, 5, 0.01, rock, {{"disc", {{"centre", {0.04, 0.04}}, {"radius", 0.01}}}}, 6930, 1e-5);
  j["materials"]["tnt"]["w"] = 1.5;
  EXPECT_NE(message(j).find("materials.tnt.w"), std::string::npos) << message(j);
}
