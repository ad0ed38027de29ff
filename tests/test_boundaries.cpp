// Boundary conditions of docs/method.md 10: prescribed velocity functions and the viscous
// (Lysmer-Kuhlemeyer) non-reflecting boundary.
#include <gtest/gtest.h>

#include <cmath>

#include "cdem/fem/block_builder.hpp"
#include "cdem/fem/boundary.hpp"
#include "cdem/fem/scene.hpp"
#include "cdem/fem/scheduler.hpp"

using namespace cdem;

TEST(Boundaries, VelocityFunctions) {
  VelocityFunction pulse;
  pulse.kind = VelocityFunction::Kind::sine_pulse;
  pulse.amplitude = 10, pulse.period = 0.006, pulse.duration = 0.003;
  EXPECT_DOUBLE_EQ(pulse(0.0015), 10.0);  // the crest at a quarter period
  EXPECT_EQ(pulse(0.0031), 0.0);          // held at zero after the half sine
  EXPECT_EQ(pulse(-1e-9), 0.0);
  VelocityFunction ramp;
  ramp.kind = VelocityFunction::Kind::table;
  ramp.t = {0, 0.002, 0.004};
  ramp.v = {0, -0.02, -0.02};
  EXPECT_DOUBLE_EQ(ramp(0.001), -0.01);  // linear between the points
  EXPECT_DOUBLE_EQ(ramp(1.0), -0.02);    // held after the last
  EXPECT_DOUBLE_EQ(ramp(-1.0), 0.0);     // and before the first
}

namespace {
// The wave bar with its right end `right`: "fixed" or "viscous". Returns {kinetic + strain energy
// left in the bar at 9 ms, after the pulse reached the right end (at 5.6 ms, gone by 8.4 ms); the
// energy the driver put in}.
std::array<double, 2> bar_energy_after_pulse(const std::string& right) {
  nlohmann::json j = read_json_file(std::string(CDEM_SOURCE_DIR) + "/scenes/wave_bar.json");
  j["boundaries"][0] = right == "fixed" ? nlohmann::json{{"block", "bar"}, {"side", "right"}, {"fix", {"x", "y"}}}
                                        : nlohmann::json{{"block", "bar"}, {"side", "right"}, {"viscous", true}};
  j["time"]["t_end"] = 0.009;
  j["time"].erase("quick_t_end");
  const Scene scene = parse_scene(j, "viscous_bar.json");
  BlockSolver b;
  build_blocks(scene, 0, b);
  Scheduler s;
  s.add(&b);
  double input = 0;
  s.add_observer([&](const StepInfo&, const RunResult&) { input = std::max(input, s.ledger().external_work); });
  s.run(scene.time);
  const EnergyLedger l = s.ledger();
  return {l.kinetic + l.strain, input};
}
}  // namespace

// A normal-incidence pulse leaves the bar through a viscous boundary: the dashpot's impedance
// rho c_p differs from the bar's rho c_bar (c_bar/c_p = 0.943) by a reflection coefficient of
// 2.9%, i.e. 0.09% of the energy (measured: 0.093%); 2D effects at the end may add a little, so
// the bound is 0.5%. A fixed end, for contrast, keeps it all (measured 99.99%).
TEST(Boundaries, ViscousEndAbsorbsTheWaveAFixedEndReflects) {
  const auto viscous = bar_energy_after_pulse("viscous"), fixed = bar_energy_after_pulse("fixed");
  RecordProperty("viscous_left_over_input", std::to_string(viscous[0] / viscous[1]));
  RecordProperty("fixed_left_over_input", std::to_string(fixed[0] / fixed[1]));
  EXPECT_LT(viscous[0], 0.005 * viscous[1]);
  EXPECT_GT(fixed[0], 0.9 * fixed[1]);
}
