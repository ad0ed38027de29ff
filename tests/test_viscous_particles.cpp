// Viscous (Lysmer-Kuhlemeyer) boundaries on particles (docs/method.md 10, particle_dashpots.hpp): a
// pulse leaves through them, and a fixed or free end keeps it, for contrast.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "cdem/fem/energy.hpp"
#include "cdem/fem/scene.hpp"
#include "cdem/fem/scheduler.hpp"
#include "cdem/pcmm/particle_builder.hpp"
#include "test_support.hpp"

using namespace cdem;

namespace {

// A regular lattice of nx x ny particles of radius r (spacing 2r, delta r) of elastic rock
// (rho 2500, E 20 GPa, nu 0.25: c_p 3098 m/s, c_s 1789 m/s), with `boundaries`.
nlohmann::json lattice_scene(int nx, int ny, double r, const nlohmann::json& boundaries, double t_end) {
  nlohmann::json j = test::particle_lattice_scene(
      nx, ny, r, {{"rock", {{"model", "elastic"}, {"rho", 2500}, {"E", 20e9}, {"nu", 0.25}}}}, t_end);
  j["boundaries"] = boundaries;
  return j;
}

nlohmann::json pulse(double amplitude, double duration) {
  return {{"type", "sine_pulse"}, {"amplitude", amplitude}, {"period", 2 * duration}, {"duration", duration}};
}

// Runs the scene; returns {kinetic + strain energy at the end, the most the driver put in}.
std::array<double, 2> energy_left(const nlohmann::json& j) {
  const Scene s = parse_scene(j, "viscous_particles.json");
  auto ps = pcmm::build_particles(s, s.models.at("regular"), 0);
  Scheduler sch;
  sch.add(ps.get());
  double input = 0;
  sch.add_observer([&](const StepInfo&, const RunResult&) { input = std::max(input, sch.ledger().external_work); });
  sch.run(s.time);
  const EnergyLedger l = sch.ledger();
  return {l.kinetic + l.strain, input};
}

// A bar 4 m long (101 x 3 particles, r 2 cm) in 1D strain, driven at its left end by a 0.2 ms
// half-sine (0.62 m long for P, 0.36 m for S); its right end `end` is viscous, fixed or free.
// Run to 2.2 ms: the P pulse (at c_p, 1.29 ms to the end) or the S pulse (at c_s, 2.24 ms) has
// reached it and, through a viscous end, left.
std::array<double, 2> bar(const std::string& wave, const std::string& end, double t_end) {
  const bool p = wave == "P";
  nlohmann::json right = {{"block", "b"}, {"side", "right"}};
  if (end == "viscous") right["viscous"] = true;
  if (end == "fixed") right["fix"] = {"x", "y"};
  nlohmann::json b = {{{"block", "b"}, {"box", {-1, -1, 10, 10}}, {"fix", {p ? "y" : "x"}}},
                      {{"block", "b"}, {"side", "left"}, {"velocity", {{p ? "x" : "y", pulse(1.0, 2e-4)}}}}};
  if (end != "free") b.push_back(right);
  return energy_left(lattice_scene(101, 3, 0.02, b, t_end));
}

}  // namespace

// Normal incidence. The dashpot's impedances rho c_p and rho c_s are the lattice's own in 1D
// strain (the regular lattice passes the patch test, so its P and S speeds are the continuum's),
// so the reflection comes only from the discreteness of the lattice and the time step: the bound
// is the 5% of the incident energy, and measured it is far below (RecordProperty). A fixed
// end and a free end, for contrast, keep it all (more than 90%).
TEST(ViscousParticles, NormalPAndSWavesLeaveAFixedOrFreeEndKeepsThem) {
  for (const char* w : {"P", "S"}) {
    const double t_end = std::string(w) == "P" ? 1.6e-3 : 2.6e-3;
    const auto v = bar(w, "viscous", t_end), f = bar(w, "fixed", t_end), fr = bar(w, "free", t_end);
    RecordProperty(std::string(w) + "_viscous_left_over_input", std::to_string(v[0] / v[1]));
    RecordProperty(std::string(w) + "_fixed_left_over_input", std::to_string(f[0] / f[1]));
    RecordProperty(std::string(w) + "_free_left_over_input", std::to_string(fr[0] / fr[1]));
    std::printf("%s wave: left in the bar: viscous %.4g%%, fixed %.4g%%, free %.4g%%\n", w, 100 * v[0] / v[1],
                100 * f[0] / f[1], 100 * fr[0] / fr[1]);
    EXPECT_LT(v[0], 0.05 * v[1]) << w;
    EXPECT_GT(f[0], 0.9 * f[1]) << w;
    EXPECT_GT(fr[0], 0.9 * fr[1]) << w;
  }
}

// Oblique incidence: a 0.1 ms pressure pulse (a downward velocity on the 3 particles of the top
// surface's centre) spreads into a 2 m x 1 m body (51 x 26 particles, r 2 cm) whose bottom, left and right are viscous (the
// contact burst's boundaries); its P, S and surface waves meet them at every angle. The
// Lysmer-Kuhlemeyer dashpot absorbs a P wave fully only at normal incidence (at 60 degrees it
// reflects about a third of the amplitude), so the bound is looser: less than 15% of the input
// left after 1.5 ms, when the P wave has crossed twice; with the three sides fixed more than 50%.
TEST(ViscousParticles, ObliqueWavesFromASurfaceSourceLeaveMostly) {
  auto run = [&](bool viscous) {
    nlohmann::json b = nlohmann::json::array();
    for (const char* side : {"left", "right", "bottom"}) {
      nlohmann::json s = {{"block", "b"}, {"side", side}};
      if (viscous) s["viscous"] = true;
      else s["fix"] = {"x", "y"};
      b.push_back(s);
    }
    b.push_back({{"block", "b"}, {"box", {0.95, 0.99, 1.05, 1.01}}, {"velocity", {{"y", pulse(-1.0, 1e-4)}}}});
    return energy_left(lattice_scene(51, 26, 0.02, b, 1.5e-3));
  };
  const auto v = run(true), f = run(false);
  RecordProperty("oblique_viscous_left_over_input", std::to_string(v[0] / v[1]));
  RecordProperty("oblique_fixed_left_over_input", std::to_string(f[0] / f[1]));
  std::printf("surface source: left in the body: viscous %.4g%%, fixed %.4g%%\n", 100 * v[0] / v[1], 100 * f[0] / f[1]);
  EXPECT_LT(v[0], 0.15 * v[1]);
  EXPECT_GT(f[0], 0.5 * f[1]);
}
