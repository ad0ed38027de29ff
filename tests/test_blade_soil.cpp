// Case D (blade_soil): the case executable's --quick run as a user runs it (its checks read
// summary.json).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <sys/wait.h>
#include <nlohmann/json.hpp>

namespace fs = std::filesystem;

// The CI run of case D (--quick): the geostatic stage, then the rigid blade's first 0.1 s with
// density scaling. It runs to the end without a guard firing (no NaN, energy balance within the
// guard), the blade meets the soil, and the soil pushes back on the blade (-x), while the blade has
// moved its 0.1 m/s x 0.1 s.
TEST(BladeSoil, QuickRunPushesTheSoil) {
  const fs::path out = fs::temp_directory_path() / "cdem_case_blade_soil";
  fs::remove_all(out);
  const std::string cmd = std::string(CDEM_APPS_DIR) + "/blade_soil --quick --blade rigid --density-scale 100 --out " +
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
  EXPECT_TRUE(fs::exists(out / "particles.pvd"));
  EXPECT_TRUE(fs::exists(out / "blocks.pvd"));
  // The geostatic stage ran before the cutting (CaseRun's stages).
  EXPECT_GT(s.at("stages").at("geostatic").at("steps").get<long>(), 0);
}

// The case's own options sit on the same parser as the common ones: --help lists both, and a bad
// value of its own is refused as bad input (exit code 2), naming the option and the value.
TEST(BladeSoil, OwnOptionsAreListedAndChecked) {
  const fs::path log = fs::temp_directory_path() / "cdem_blade_soil_options.log";
  auto run = [&](const std::string& args) {
    const std::string cmd = std::string(CDEM_APPS_DIR) + "/blade_soil " + args + " > " + log.string() + " 2>&1";
    const int rc = std::system(cmd.c_str());
    std::ifstream in(log);
    return std::make_pair(WEXITSTATUS(rc), std::string(std::istreambuf_iterator<char>(in), {}));
  };
  const auto [help_rc, help] = run("--help");
  EXPECT_EQ(help_rc, 0);
  for (const char* o : {"--out", "--t-end", "--quick", "--blade", "--substeps", "--density-scale", "--geostatic-t"})
    EXPECT_NE(help.find(o), std::string::npos) << o << " is not in --help:\n" << help;
  const auto [bad_rc, bad] = run("--blade bogus");
  EXPECT_EQ(bad_rc, 2);
  EXPECT_NE(bad.find("--blade"), std::string::npos) << bad;
  EXPECT_NE(bad.find("'bogus'"), std::string::npos) << bad;
  const auto [low_rc, low] = run("--density-scale 0.5");
  EXPECT_EQ(low_rc, 2);
  EXPECT_NE(low.find("--density-scale"), std::string::npos) << low;
  EXPECT_NE(low.find("'0.5'"), std::string::npos) << low;
}
