// Case D (blade_soil): the soil-blade contact set (libcoupling blade_contact.hpp) on a small
// problem, and the case executable's --quick run as a user runs it (its checks read summary.json).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "cdem/coupling/blade_contact.hpp"
#include "cdem/fem/scheduler.hpp"
#include "test_support.hpp"

using namespace cdem;
namespace fs = std::filesystem;

namespace {

Material soil() {
  Material m;
  m.name = "soil";
  m.model = MaterialModel::elastic;
  m.rho = 1750;
  m.K = bulk_modulus(10e6, 0.35);
  m.G = shear_modulus(10e6, 0.35);
  m.finalize();
  return m;
}

// A 3 x 3 cluster of R = 0.01 m particles moving at (vx, vy) toward the right face (x = 0) of a
// free elastic block, with friction.
struct Impact {
  BlockSolver block;
  std::unique_ptr<pcmm::ParticleSolver> cluster;
  std::unique_ptr<coupling::SoilBladeContact> contact;
  Scheduler s;
  Impact(double vx, double vy) {
    block.add_block("blade", rectangle_mesh(-0.1, -0.03, 0.1, 0.12, 4, 4, MeshPattern::alternating), test::rock());
    block.finalize();
    std::vector<pcmm::Disc> discs;
    for (int j = 0; j < 3; ++j)
      for (int i = 0; i < 3; ++i) discs.push_back({0.0105 + 0.02 * i, 0.01 + 0.02 * j, 0.01});
    cluster = std::make_unique<pcmm::ParticleSolver>("cluster", soil(), discs, 0.01, 0.005);
    cluster->finalize();
    for (int i = 0; i < cluster->size(); ++i) cluster->p.v[2 * i] = vx, cluster->p.v[2 * i + 1] = vy;
    coupling::ContactLaw law{1e7, 3.7e6, 0, 0, 20};
    contact = std::make_unique<coupling::SoilBladeContact>(*cluster, block, law, false);
    s.add(cluster.get()), s.add(&block), s.add(contact.get());
  }
  std::array<double, 3> momentum() const {  // px, py, sum of m |v|
    std::array<double, 3> p{0, 0, 0};
    for (int i = 0; i < cluster->size(); ++i) {
      const double m = cluster->p.mass[i], *v = &cluster->p.v[2 * i];
      p[0] += m * v[0], p[1] += m * v[1], p[2] += m * std::hypot(v[0], v[1]);
    }
    for (int n = 0; n < block.num_nodes(); ++n) {
      const double m = block.mass[n], *v = &block.v[2 * n];
      p[0] += m * v[0], p[1] += m * v[1], p[2] += m * std::hypot(v[0], v[1]);
    }
    return p;
  }
};

}  // namespace

// Action and reaction (P23-P24): over 1000 steps of an oblique impact with friction, the total
// linear momentum of the particles and the block stays what it was, to round-off of the sum of
// m |v|; and the contact did act: the block was pushed in -x and the cluster slowed.
TEST(BladeContact, ObliqueImpactConservesMomentum) {
  Impact im(-1.0, 0.5);
  const auto p0 = im.momentum();
  RunControl rc;
  rc.t_end = 1;
  rc.max_steps = 1000;
  rc.energy_guard = 0;  // the test is about momentum
  int most = 0;
  im.s.add_observer([&](const StepInfo&, const RunResult&) { most = std::max(most, im.contact->active()); });
  im.s.run(rc);
  const auto p1 = im.momentum();
  EXPECT_GT(most, 0);
  EXPECT_LE(std::abs(p1[0] - p0[0]), 1e-12 * p1[2]);
  EXPECT_LE(std::abs(p1[1] - p0[1]), 1e-12 * p1[2]);
  double block_px = 0;
  for (int n = 0; n < im.block.num_nodes(); ++n) block_px += im.block.mass[n] * im.block.v[2 * n];
  EXPECT_LT(block_px, 0);
  EXPECT_GT(im.cluster->p.v[0], -1.0);
}

// The force on the block is the negative of the sum of the forces on the particles (P24) in
// every step, and the normal force pushes the particles out of the block (+x).
TEST(BladeContact, ForcesComeInPairs) {
  Impact im(-1.0, 0.0);
  RunControl rc;
  rc.t_end = 1;
  rc.max_steps = 200;
  rc.energy_guard = 0;
  double worst = 0, push = 0;
  im.s.add_observer([&](const StepInfo&, const RunResult&) {
    double fp[2] = {0, 0};
    for (int i = 0; i < im.cluster->size(); ++i) fp[0] += im.cluster->f_con[2 * i], fp[1] += im.cluster->f_con[2 * i + 1];
    const auto& fb = im.contact->blade_force();
    worst = std::max({worst, std::abs(fb[0] + fp[0]), std::abs(fb[1] + fp[1])});
    push = std::max(push, fp[0]);
  });
  im.s.run(rc);
  ASSERT_GT(push, 0);
  EXPECT_LE(worst, 1e-12 * push);
}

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
