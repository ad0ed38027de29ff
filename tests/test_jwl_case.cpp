// Case E (contact_burst --quick): the coarse lattice over 0.6 ms, run as a user runs it; the
// checks read summary.json.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

namespace fs = std::filesystem;

// What must hold whatever the lattice: the burn completes; the pressure below the charge falls
// with depth (P4 > P5 > P6 > 0: the wave spreads and decays, CASES.md E) and is of the paper's
// order (peaks within a factor 2 of 1369, 931.8, 699.6 MPa); P1, 1 m from the centre, starts
// moving no earlier than the P wave from the charge's edge can reach it, (1 - 0.15) m / c_p
// (c_p = 3098 m/s: 0.274 ms), and before 0.6 ms; the products did work on the rock, less than
// they released; the run is within the default energy guard, 5% (measured 1.2%).
TEST(Cases, ContactBurstQuick) {
  const fs::path out = fs::temp_directory_path() / "cdem_case_contact_burst";
  fs::remove_all(out);
  const std::string cmd = std::string(CDEM_APPS_DIR) + "/contact_burst --quick --no-plot --out " + out.string() +
                          " > " + out.string() + ".log 2>&1";
  ASSERT_EQ(std::system(cmd.c_str()), 0) << cmd;
  std::ifstream in(out / "summary.json");
  ASSERT_TRUE(in.good());
  const nlohmann::json s = nlohmann::json::parse(in);
  auto v = [&](const char* k) { return s.at("values").at(k).get<double>(); };
  EXPECT_EQ(v("burnt_fraction_min"), 1.0);
  const double p4 = v("peak_pressure_p4_mpa"), p5 = v("peak_pressure_p5_mpa"), p6 = v("peak_pressure_p6_mpa");
  EXPECT_GT(p4, p5);
  EXPECT_GT(p5, p6);
  EXPECT_GT(p6, 0.0);
  EXPECT_NEAR(p4, 1369, 0.5 * 1369);
  EXPECT_NEAR(p6, 699.6, 0.5 * 699.6);
  EXPECT_GE(v("p1_start_ms"), 0.85 / 3098 * 1e3);
  EXPECT_LT(v("p1_start_ms"), 0.6);
  EXPECT_GT(v("explosive_work_j_per_m"), 0.0);
  EXPECT_LT(v("explosive_work_j_per_m"), v("chemical_released_j_per_m"));
  EXPECT_GT(v("gas_energy_j_per_m"), 0.0);
  EXPECT_LT(s.at("energy").at("balance_error").get<double>(), 0.05);
  EXPECT_GT(v("crater_depth_m"), 0.0);
  EXPECT_GT(v("crater_diameter_m"), 0.0);
}
