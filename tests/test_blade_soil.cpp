// Case D (blade_soil): the case executable's --quick run as a user runs it (its checks read
// summary.json).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

namespace fs = std::filesystem;

// The CI run of case D (--quick): the geostatic stage, then the rigid blade's first 0.1 s with
// density scaling. It runs to the end without a guard firing (no NaN, energy balance within the
// guard), the blade meets the soil, and the soil pushes back on the blade (-x), while the blade has
// moved its 0.1 m/s x 0.1 s.
TEST(BladeSoil, QuickRunPushesTheSoil) {
  const fs::path out = fs::temp_directory_path() / "cdem_case_blade_soil";
  fs::remove_all(out);
  const std::string cmd = std::string(CDEM_APPS_DIR) + "/blade_soil --quick --no-plot --blade rigid --density-scale 100 --out " +
                          out.string() + " > " + out.string() + ".log 2>&1";
  ASSERT_EQ(std::system(cmd.c_str()), 0) << cmd;
  std::ifstream in(out / "summary.json");
  ASSERT_TRUE(in.good());
  const auto s = nlohmann::json::parse(in);
  EXPECT_LE(s.at("t_end").get<double>(), 1.0);
  EXPECT_EQ(s.at("particles"), 7701);
  EXPECT_GT(s.at("contacts").get<int>(), 0);
  EXPECT_LT(s.at("energy").at("balance_error").get<double>(), 0.05);  // the scheduler's guard
  const auto& v = s.at("values");
  EXPECT_LT(v.at("blade_fx_end").get<double>(), 0);
  EXPECT_NEAR(v.at("blade_x_end").get<double>(), 0.1 * s.at("t_end").get<double>(), 1e-9);
  EXPECT_TRUE(fs::exists(out / "blade_soil.pvd"));
}
