// Case E (contact_burst --quick): the coarse lattice over 0.6 ms, run as a user runs it; the
// checks read summary.json.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

namespace fs = std::filesystem;

// What must hold on the quick lattice: the burn completes; the pressure below the charge falls
// with depth (P4 > P5 > P6 > 0: the wave spreads and decays, docs/cases.md E), its peaks at P4 and
// P6 within the quick lattice's resolution of the paper's 1369 and 699.6 MPa (below); the products
// did work on the rock; the run is within the default energy guard, 5% (measured 1.2%).
// P1's arrival against an independent reference, the rock's P-wave speed: the detonation front
// reaches the charge's edge at 0.15 m / D = 21.6 us (D 6930 m/s), and the P wave (c_p 3098 m/s of
// E 20 GPa, nu 0.25, rho 2500) crosses the 0.85 m from there to P1, 1 m from the centre, in
// 274.4 us: 0.2960 ms. P1 "starts" when |ux| first passes 1% of its largest value. Tolerance: the
// lattice's own resolution, one particle spacing (4 cm in the quick scene) at c_p, 12.9 us, plus
// one monitor sample (0.6 ms / 600): 0.0139 ms (measured 0.2977 ms, 1.7 us late).
TEST(Cases, ContactBurstQuick) {
  const fs::path out = fs::temp_directory_path() / "cdem_case_contact_burst";
  fs::remove_all(out);
  const std::string cmd = std::string(CDEM_APPS_DIR) + "/contact_burst --quick --out " + out.string() +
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
  // The quick lattice's peaks against the paper's, within what its resolution moves them: a
  // particle's pressure is the mean over its elements, a cell of one spacing h = 4 cm, and the
  // charge's edge is placed on the lattice to a spacing too; each moves the sampled depth by up
  // to h, so the band is the paper's fall of the peak over 2 h (P4-P5: 437 MPa over 0.15 m, 117
  // MPa per spacing; P5-P6: 232 MPa, 62 MPa per spacing). Measured at 0d96851: 1262.1 and 603.5.
  // (The fine scene's 1973 MPa, 44% above, is outside: this band is the quick lattice's.)
  const double h = 0.04;
  EXPECT_NEAR(p4, 1369, 2 * h * (1369 - 931.8) / 0.15);
  EXPECT_NEAR(p6, 699.6, 2 * h * (931.8 - 699.6) / 0.15);
  const double c_p = std::sqrt(20e9 * (1 - 0.25) / ((1 + 0.25) * (1 - 2 * 0.25)) / 2500);
  const double arrival_ms = (0.15 / 6930 + 0.85 / c_p) * 1e3;
  EXPECT_NEAR(v("p1_start_ms"), arrival_ms, (0.04 / c_p + 0.6e-3 / 600) * 1e3);
  EXPECT_GT(v("explosive_work_j_per_m"), 0.0);
  EXPECT_LT(v("explosive_work_j_per_m"), v("chemical_released_j_per_m"));
  EXPECT_LT(s.at("energy").at("balance_error").get<double>(), 0.05);
  EXPECT_GT(v("crater_depth_m"), 0.0);
  EXPECT_GT(v("crater_diameter_m"), 0.0);
}
