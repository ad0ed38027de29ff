// Case F (water and blocks) as a user runs it: water_blocks --quick, and the scene checks of the
// coupling's contact parameters.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "cdem/fem/errors.hpp"
#include "cdem/fem/scene.hpp"

namespace fs = std::filesystem;

TEST(CouplingCases, WaterBlocksQuickRuns) {
  // Two columns, weakly compressible, 4 ms: the gate is gone, the water starts to move, the
  // blocks stand (the surge reaches them after about 0.2 s). The front lies between the gate and
  // Ritter's bound x_gate + 2 sqrt(g H) t (plus a particle radius: the front is a centre).
  const fs::path out = fs::temp_directory_path() / "cdem_case_water_blocks";
  fs::remove_all(out);
  const std::string cmd = std::string(CDEM_APPS_DIR) + "/water_blocks --quick --weakly-compressible --scene " +
                          CDEM_SOURCE_DIR + "/scenes/water_two_columns.json --out " + out.string() + " > " +
                          out.string() + ".log 2>&1";
  ASSERT_EQ(std::system(cmd.c_str()), 0) << cmd;
  std::ifstream in(out / "summary.json");
  const auto s = nlohmann::json::parse(in);
  const auto& v = s.at("values");
  EXPECT_GT(s.at("point_edge_contacts").get<double>(), 100);  // water on the floor and walls, blocks on blocks
  EXPECT_GT(v.at("front_final_m").get<double>(), 0.78);
  EXPECT_LT(v.at("front_final_m").get<double>(), v.at("front_ritter_m").get<double>() + 0.008);
  EXPECT_LT(v.at("blocks_max_ux_m").get<double>(), 1e-4);
  EXPECT_EQ(v.at("blocks_toppled").get<double>(), 0);
  EXPECT_LT(s.at("energy").at("balance_error").get<double>(), 0.01);
  EXPECT_TRUE(fs::exists(out / "particles_water.pvd"));
  EXPECT_TRUE(fs::exists(out / "blocks.pvd"));
}

namespace {
nlohmann::json scene_with_contact(const nlohmann::json& contact) {
  nlohmann::json j = nlohmann::json::parse(R"({
    "name": "t", "materials": {"rock": {"rho": 2400, "E": 3e9, "nu": 0.25}},
    "blocks": [{"name": "a", "material": "rock", "mesh": {"rectangle": {"size": [1, 1], "cells": [1, 1]}}}],
    "walls": [{"name": "floor", "from": [0, 0], "to": [1, 0]}],
    "time": {"t_end": 1}})");
  j["contacts"] = nlohmann::json::array({contact});
  return j;
}
std::string error_of(const nlohmann::json& j) {
  try {
    cdem::parse_scene(j, "s.json");
  } catch (const cdem::InputError& e) {
    return e.what();
  }
  return "";
}
}  // namespace

TEST(CouplingCases, ContactParametersAreChecked) {
  const nlohmann::json ok = {{"name", "c"}, {"points", {"a"}}, {"edges", {"floor"}}, {"phi", 25}};
  EXPECT_EQ(error_of(scene_with_contact(ok)), "");
  auto with = [&](const char* k, const nlohmann::json& v) {
    nlohmann::json c = ok;
    c[k] = v;
    return error_of(scene_with_contact(c));
  };
  EXPECT_NE(with("phi", 90).find("contacts[0].phi"), std::string::npos);
  EXPECT_NE(with("K_n", 0).find("contacts[0].K_n"), std::string::npos);
  EXPECT_NE(with("C", -1).find("contacts[0].C"), std::string::npos);
  EXPECT_NE(with("edges", {"nowhere"}).find("nowhere"), std::string::npos);
  EXPECT_NE(with("Kn", 1e9).find("unknown key 'contacts[0].Kn'"), std::string::npos);
  const std::string e = with("Kn", 1e9);
  EXPECT_NE(e.find("s.json"), std::string::npos) << e;
}
