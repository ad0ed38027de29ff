// The stability stress suite (docs/testing.md "Stress inputs"): extreme but legal inputs run
// stably or are refused with the key, file, element or particle named; particles that leave the
// domain are removed (libpcmm removal.hpp), on every path and thread count alike, and a restart
// keeps them removed.
#include <gtest/gtest.h>
#include <gmock/gmock.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <unistd.h>

#include "case.hpp"
#include "cdem/fem/block_solver.hpp"
#include "cdem/fem/errors.hpp"
#include "cdem/fem/parallel.hpp"
#include "cdem/fem/scheduler.hpp"
#include "cdem/pcmm/packing.hpp"
#include "cdem/pcmm/particle_solver.hpp"
#include "test_support.hpp"

namespace fs = std::filesystem;
using namespace cdem;
using namespace cdem::pcmm;
using ::testing::HasSubstr;

namespace {

fs::path fresh(const std::string& tag) {
  const fs::path p = fs::temp_directory_path() / ("cdem_stress_" + std::to_string(getpid()) + "_" + tag);
  fs::remove_all(p);
  fs::create_directories(p);
  return p;
}

Material elastic(double E, double rho = 2500, double nu = 0.25) {
  Material m;
  m.name = "m";
  m.model = MaterialModel::elastic;
  m.rho = rho;
  m.K = bulk_modulus(E, nu);
  m.G = shear_modulus(E, nu);
  m.finalize();
  return m;
}

// Staggered rows of touching discs (rows sqrt(3) R apart, odd rows offset by R and one shorter).
std::vector<Disc> staggered(int nx, int ny, double R, double y0 = 0) {
  std::vector<Disc> d;
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < (j % 2 ? nx - 1 : nx); ++i)
      d.push_back({R + 2 * R * i + (j % 2 ? R : 0), y0 + R + std::sqrt(3.0) * R * j, R});
  return d;
}

RunResult run_steps(Scheduler& s, long steps, double guard = 0.05) {
  RunControl rc;
  rc.t_end = 1e9;
  rc.max_steps = steps;
  rc.energy_guard = guard;
  return s.run(rc);
}

template <class T>
bool same_bits(const std::vector<T>& a, const std::vector<T>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(T)) == 0;
}

}  // namespace

// --- extreme but legal inputs ---

// E from 1e3 to 1e12 Pa: a free staggered plate struck by a velocity kick of 1e-4 of its P-wave
// speed. In step units the runs are then one run (the step scales as 1/sqrt(E), the kick as
// sqrt(E), so each step moves the particles alike): after 2000 steps the kinetic energy, relative
// to the kick's, must not grow and must be the same at every E to 1e-9 (rounding over 2000 steps
// of ~1e-16 each, with room). The energy guard is off: the ledger's particle strain estimate misses
// a plate's bending energy (docs/testing.md, margins) at every E alike.
TEST(StressInputs, YoungsModulusFrom1e3To1e12RunsStably) {
  double ratio_ref = -1, dt_ref = 0, E_ref = 0;
  for (double E : {1e3, 1e6, 1e9, 1e12}) {
    ParticleSolver s("plate", elastic(E), staggered(10, 6, 0.05), 0.05, 0.01);
    s.finalize();
    const double c = std::sqrt(E / 2500);
    for (int i = 0; i < s.size(); ++i)
      if (s.p.x[2 * i] < 0.06) s.p.v[2 * i] = 1e-4 * c;
    const double ke0 = s.kinetic_energy();
    Scheduler sch;
    sch.add(&s);
    const RunResult r = run_steps(sch, 2000, 0);
    EXPECT_EQ(r.steps, 2000) << "E = " << E;
    const double ratio = s.kinetic_energy() / ke0;
    EXPECT_LT(ratio, 1.0) << "E = " << E;
    if (ratio_ref < 0) ratio_ref = ratio, dt_ref = r.dt, E_ref = E;
    EXPECT_NEAR(ratio, ratio_ref, 1e-9) << "E = " << E;
    EXPECT_NEAR(r.dt * std::sqrt(E / E_ref) / dt_ref, 1.0, 1e-9) << "E = " << E;
  }
}

// A radius ratio of 1:20: a random packing of radii 0.005 to 0.1 m on a fixed base under gravity
// holds 2000 steps at the default guard; its step is set by the small particles' elements.
TEST(StressInputs, RadiusRatioOneToTwentyRunsStably) {
  const auto d = random_packing(0, 0, 0.6, 0.4, 0.005, 0.1, 5);
  double rmin = 1, rmax = 0;
  for (const Disc& q : d) rmin = std::min(rmin, q.r), rmax = std::max(rmax, q.r);
  ASSERT_GT(rmax / rmin, 10);  // the packing really spans the ratio
  ParticleSolver s("mix", test::rock(), d, 0.2 * 0.005, 0.01);
  s.set_gravity(0, -9.81);
  for (int i = 0; i < s.size(); ++i)
    if (s.p.x[2 * i + 1] < 0.01) s.fix(i, 0), s.fix(i, 1);
  s.finalize();
  Scheduler sch;
  sch.add(&s);
  const RunResult r = run_steps(sch, 2000);
  EXPECT_EQ(r.steps, 2000);
  EXPECT_LT(sch.ledger().balance_error, 0.05);
}

// Nearly coincident particles (centres 1e-9 R apart) are refused, naming both and the file.
TEST(StressInputs, NearlyCoincidentParticlesAreRefusedNamingThem) {
  const fs::path dir = fresh("coincident");
  {
    std::ofstream f(dir / "p.csv");
    f << "x,y,r\n0.05,0.05,0.05\n0.15,0.05,0.05\n0.15,0.05000000005,0.05\n0.25,0.05,0.05\n";
  }
  nlohmann::json j = test::particle_lattice_scene(4, 2, 0.05, {{"rock", {{"rho", 2500}, {"E", 1e9}, {"nu", 0.25}}}}, 1e-3);
  j["models"]["regular"]["packing"] = {{"type", "file"}, {"file", (dir / "p.csv").string()}};
  CaseOptions o;
  o.name = "stress";
  o.model = "regular";
  o.out = (dir / "out").string();
  try {
    CaseRun run(o, parse_scene(j, "near.json"));
    FAIL() << "nearly coincident particles were accepted";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("near.json"));
    EXPECT_THAT(e.what(), HasSubstr("particles 1 and 2"));
  }
}

// A sliver in a mesh (a triangle 1e-3 as high as it is long): the stable step is the sliver's
// and says so, and 0.9 x it holds 2000 steps. A sliver of zero area is refused, naming the element.
TEST(StressInputs, SliverInAMeshIsTheStepsLimitOrRefused) {
  // Two unit triangles and, between them, a sliver (1, 0) (2, 0) (1.5, 1e-3) on the base.
  TriMesh m;
  m.xy = {0, 0, 1, 0, 2, 0, 3, 0, 1.5, 1e-3, 1.5, 1};
  m.tri = {{0, 1, 5}, {1, 4, 5}, {1, 2, 4}, {4, 2, 5}, {2, 3, 5}};
  BlockSolver b;
  b.add_block("plate", m, test::rock());
  b.finalize();
  const DtEstimate e = b.stable_dt();
  EXPECT_THAT(e.limited_by, HasSubstr("block 'plate' element 2"));
  for (int n = 0; n < b.num_nodes(); ++n) b.v[2 * n + 1] = 0.01 * b.x0[2 * n];
  Scheduler sch;
  sch.add(&b);
  RunControl rc;
  rc.t_end = 1e9;
  rc.max_steps = 2000;
  rc.safety = 0.9;
  EXPECT_EQ(sch.run(rc).steps, 2000);
  EXPECT_LT(sch.ledger().balance_error, 0.05);

  TriMesh flat = m;
  flat.xy[9] = 0;  // the sliver's apex on its base: zero area
  BlockSolver z;
  try {
    z.add_block("plate", flat, test::rock());
    z.finalize();
    FAIL() << "a zero-area element was accepted";
  } catch (const InputError& err) {
    EXPECT_THAT(err.what(), HasSubstr("block 'plate': element 2"));
  }
}

// Zero gravity and a scene with nothing to move: a body at rest stays at rest, every energy is 0
// and the balance error is 0 (not 0/0), on blocks and particles; with every particle fixed the
// run still ends at t_end.
TEST(StressInputs, ZeroGravityAndNothingToMoveEndQuietly) {
  nlohmann::json j = test::particle_lattice_scene(5, 4, 0.05, {{"rock", {{"rho", 2500}, {"E", 1e9}, {"nu", 0.25}}}}, 2e-3);
  j["output"] = {{"frames", 0}};
  for (const std::string model : {"fem", "regular"}) {
    CaseOptions o;
    o.name = "stress";
    o.model = model;
    o.out = fresh("rest_" + model).string();
    CaseRun run(o, parse_scene(j, "rest.json"));
    run.run();
    const nlohmann::json& e = run.summary().at("energy");
    for (const char* k : {"kinetic", "strain", "external_work", "balance_error"})
      EXPECT_EQ(e.at(k).get<double>(), 0.0) << model << " " << k;
    EXPECT_GT(run.summary().at("steps").get<long>(), 10) << model;
  }
  // Everything fixed: no free degree of freedom.
  j["boundaries"] = {{{"block", "b"}, {"box", {-1, -1, 10, 10}}, {"fix", {"x", "y"}}}};
  j["gravity"] = {0, -9.81};
  for (const std::string model : {"fem", "regular"}) {
    CaseOptions o;
    o.name = "stress";
    o.model = model;
    o.out = fresh("fixed_" + model).string();
    CaseRun run(o, parse_scene(j, "fixed.json"));
    run.run();
    EXPECT_NEAR(run.summary().at("t_end").get<double>(), 2e-3, 1e-12) << model;
    EXPECT_EQ(run.summary().at("energy").at("kinetic").get<double>(), 0.0) << model;
    EXPECT_TRUE(std::isfinite(run.summary().at("energy").at("balance_error").get<double>())) << model;
  }
}

// --- particles leaving the domain ---

namespace {

// A plate of particles at rest and one particle thrown at 10 m/s to the right, out of the box
// [-1, -1, 2, 2], with no gravity.
struct Throw {
  ParticleSolver s;
  Scheduler sch;
  int thrown;
  Throw(int threads) : s("set", test::rock(), plate_and_stone(), 0.05, 0.01) {
    set_threads(threads);
    thrown = s.size() - 1;
    s.set_domain({-1, -1, 2, 2});
    s.finalize();
    s.p.v[2 * thrown] = 10;
    sch.add(&s);
  }
  static std::vector<Disc> plate_and_stone() {
    std::vector<Disc> d = staggered(6, 4, 0.05);
    d.push_back({1.0, 0.2, 0.05});
    return d;
  }
};

}  // namespace

// The thrown particle is removed at the first step that starts with its centre outside the box:
// frozen there (no motion, no velocity), counted, its kinetic energy booked as leaving through the
// boundary (so the ledger closes to rounding), and the run goes on to its last step.
TEST(Removal, AThrownParticleIsRemovedAtTheStepItLeaves) {
  Throw t(2);
  const double m = t.s.p.mass[t.thrown];
  long left_after = -1;  // the step whose motion carried the centre out
  double x_removed = 0;
  t.sch.add_observer([&](const StepInfo& s, const RunResult&) {
    const long at = t.s.removal().removed_at(t.thrown);
    if (left_after < 0 && t.s.p.x[2 * t.thrown] > 2) left_after = s.step, x_removed = t.s.p.x[2 * t.thrown];
    if (left_after >= 0 && s.step > left_after) {
      ASSERT_EQ(at, left_after + 1);
      EXPECT_EQ(t.s.p.x[2 * t.thrown], x_removed);  // frozen where it was removed
      EXPECT_EQ(t.s.p.v[2 * t.thrown], 0.0);
    } else {
      ASSERT_EQ(at, -1) << "removed at step " << s.step << " while inside";
    }
  });
  const RunResult r = run_steps(t.sch, 8000);
  set_threads(0);
  ASSERT_GT(left_after, 0) << "the particle never left";
  EXPECT_EQ(r.steps, 8000);
  EXPECT_EQ(t.s.removal().count(), 1);
  for (int i = 0; i < t.thrown; ++i) EXPECT_FALSE(t.s.removal().removed(i));
  // 1/2 m v^2 left with it: the ledger's boundary term, and nothing else moves.
  const EnergyLedger l = t.sch.ledger();
  EXPECT_NEAR(l.boundary, 0.5 * m * 100, 1e-12 * 0.5 * m * 100);
  EXPECT_LT(l.kinetic, 1e-20);
  EXPECT_LT(l.balance_error, 1e-12);
}

// A plate sheared as it falls out of the bottom of the box, row by row: particles leave while
// they still hold elements with particles inside. The exact skip equals the full rebuild bit for
// bit, and 1 and 3 threads give the same bits, the removal steps included; all leave.
TEST(Removal, AFallingPlateLeavesTheSameOnEveryPathAndThreadCount) {
  struct Fall {
    ParticleSolver s;
    Scheduler sch;
    RunResult r;
    Fall(bool full, int threads) : s("plate", test::rock(), staggered(8, 8, 0.05, 0.1), 0.05, 0.01) {
      set_threads(threads);
      s.set_full_rebuild(full);
      s.set_gravity(0, -9.81);
      s.set_domain({-1, 0, 2, 2});
      s.finalize();
      for (int i = 0; i < s.size(); ++i) s.p.v[2 * i + 1] = -20 - 0.2 * s.p.x[2 * i];
      sch.add(&s);
      r = run_steps(sch, 4500, 0);  // the paths are the subject here, not the ledger
      set_threads(0);
    }
    std::vector<long> at() const {
      std::vector<long> a(s.size());
      for (int i = 0; i < s.size(); ++i) a[i] = s.removal().removed_at(i);
      return a;
    }
  };
  const Fall skip(false, 1), full(true, 1), three(false, 3);
  EXPECT_EQ(skip.s.removal().count(), skip.s.size());
  const std::vector<long> at = skip.at();
  EXPECT_GT(*std::max_element(at.begin(), at.end()), *std::min_element(at.begin(), at.end()) + 100);  // row by row
  for (const Fall* o : {&full, &three}) {
    EXPECT_TRUE(same_bits(skip.s.p.x, o->s.p.x));
    EXPECT_TRUE(same_bits(skip.s.p.v, o->s.p.v));
    EXPECT_EQ(at, o->at());
    EXPECT_EQ(skip.s.removal().energy(), o->s.removal().energy());
  }
  EXPECT_EQ(skip.s.elements().size(), 0);
}

namespace {

// A scene of a 4 x 4 lattice of grains falling out of the bottom of its declared domain.
nlohmann::json falling_grains(double t_end) {
  return {{"name", "grains"},
          {"materials", {{"rock", {{"rho", 2500}, {"E", 1e9}, {"nu", 0.25}}}}},
          {"particles",
           {{{"name", "grains"}, {"material", "rock"}, {"delta", 0.05},
             {"packing", {{"type", "regular"}, {"radius", 0.05}, {"first", {0.05, 0.05}}, {"count", {4, 4}}}}}}},
          {"gravity", {0, -9.81}},
          {"domain", {{"box", {-1, -0.05, 1, 1}}}},
          {"time", {{"t_end", t_end}}},
          {"output", {{"frames", 0}}}};
}

}  // namespace

// summary.json counts the removed particles; a checkpoint taken between the rows' exits holds the
// flags, and the run restarted from it ends in the same state and summary.
TEST(Removal, SummaryCountsThemAndARestartKeepsThem) {
  const nlohmann::json j = falling_grains(0.4);
  CaseOptions o;
  o.name = "cdem_run";
  o.threads = 1;
  o.out = fresh("grains_a").string();
  o.checkpoint_every = 2500;  // the last two are kept: 2500 (a row gone) and 5000
  CaseRun a(o, parse_scene(j, "grains.json"));
  a.run();
  EXPECT_EQ(a.summary().at("particles_removed").get<long>(), 16);
  const ParticleSolver& pa = a.particle_set("grains");
  // The first checkpoint with some, not all, removed.
  long at = -1;
  for (long k = 2500; k < a.summary().at("steps").get<long>(); k += 2500) {
    long n = 0;
    for (int i = 0; i < pa.size(); ++i) n += pa.removal().removed_at(i) >= 0 && pa.removal().removed_at(i) <= k;
    if (n > 0 && n < 16) {
      at = k;
      break;
    }
  }
  ASSERT_GT(at, 0) << "no checkpoint between the first and the last removal";
  o.checkpoint_every = 0;
  o.restart = o.out + "/checkpoint_" + std::to_string(at) + ".h5";
  ASSERT_TRUE(fs::exists(o.restart)) << o.restart;
  o.out = fresh("grains_b").string();
  CaseRun b(o, parse_scene(j, "grains.json"));
  b.run();
  const ParticleSolver& pb = b.particle_set("grains");
  EXPECT_EQ(b.summary().at("particles_removed").get<long>(), 16);
  EXPECT_TRUE(same_bits(pa.p.x, pb.p.x));
  for (int i = 0; i < pa.size(); ++i) EXPECT_EQ(pa.removal().removed_at(i), pb.removal().removed_at(i)) << i;
  EXPECT_EQ(a.summary().at("energy"), b.summary().at("energy"));
}

// A declared domain must hold every particle at the start: the key and the particle are named.
TEST(Removal, ADomainThatDoesNotHoldTheParticlesIsRefused) {
  nlohmann::json j = falling_grains(0.01);
  j["domain"]["box"] = {-1, 0.1, 1, 1};
  CaseOptions o;
  o.name = "cdem_run";
  o.out = fresh("grains_bad").string();
  try {
    CaseRun r(o, parse_scene(j, "grains.json"));
    FAIL() << "a domain below the particles was accepted";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("key 'domain.box'"));
    EXPECT_THAT(e.what(), HasSubstr("particles 'grains' particle 0"));
  }
  j["domain"]["box"] = {1, 0, -1, 1};
  EXPECT_THROW((void)parse_scene(j, "grains.json"), InputError);
}
