// Throughput of the PCMM particle step (Google Benchmark) on case A's regular packing scaled to
// 200 x 200 = 40,000 particles (R = 0.05 m, delta = R: 316,808 elements, 158,404 distinct
// triangles), elastic, with a small velocity field so that every element strains but no contact
// changes. Counters are particle-steps per second (node-steps for FEM); "threads" is the OpenMP
// thread count.
//   BM_PcmmStep/<threads>             a whole scheduler step, no contact change (100 steps per
//                                     iteration, so the stable step is recomputed every 10 as in
//                                     a run)
//   BM_PcmmStepFullRebuild/<threads>/<skin>  a whole step that rebuilds the touching and contact
//                                     lists, every host's fan, every N and the force groups every
//                                     step; skin 0: the candidate lists too, every step (everything
//                                     from scratch); skin 1: the candidate lists with the runs' skin,
//                                     rebuilt only when a particle moved half of it (never here)
//   BM_PcmmFlow/<threads>             a flowing step: a 200 x 200 water column (the same lattice,
//                                     G = 0, K = rho (10 sqrt(g H))^2 with overlap springs k = K) on
//                                     a fixed floor four times its width, collapsing under gravity;
//                                     timed from step 300 on, when its corners have begun to slump
//                                     and most steps change the contact set (the counter
//                                     topology_changed is the fraction of timed steps that did)
//   BM_FemStepSameNodes/<threads>     a whole FEM block step at about the same node count: 200 x 200
//                                     cells, 40,401 nodes, 80,000 triangles, elastic
//   BM_BuilderPredicate/<predicate>   the cost of the builder's exact predicates (see below)
//   BM_RandomPacking/<case>           the random packing generator on the paper's models (0 case A,
//                                     1 case B, 2 case C: 1966, 2246, 5043 discs in the paper); its
//                                     cost should be linear in the count (it was a timed test)
//   BM_PcmmPhase/<phase>/<threads>    one phase of the step with no contact change:
//                                     0 candidate lists (a forced rebuild; in a run only when a
//                                       particle moved half the skin)
//                                     1 touching and contact lists (one pass, change flags)
//                                     2 element system update (deletion checks, exact skip)
//                                     3 element forces with the gather onto the particles
//                                     4 integration
//                                     5 stable time step (in a run every time.dt_every steps)
//   BM_PcmmFullRebuildPhase/<phase>/<threads>  the parts of BM_PcmmStepFullRebuild's topology
//                                     update (its forces and integration are phases 3 and 4 above):
//                                     0 candidate lists, skin 0
//                                     1 touching and contact lists, every row
//                                     2 element system update, every host's fan and every N
//                                     3 the solver's whole topology update on the full path: 0, 1
//                                       and 2, then the force groups and the gather layout
#include <benchmark/benchmark.h>

#include <cmath>
#include <memory>

#include "cdem/fem/block_solver.hpp"
#include "cdem/fem/parallel.hpp"
#include "cdem/fem/scheduler.hpp"
#include "cdem/pcmm/packing.hpp"
#include "cdem/pcmm/particle_solver.hpp"

using namespace cdem;
using namespace cdem::pcmm;

namespace {

constexpr double kR = 0.05, kDelta = 0.05, kSkin = 0.01;

Material rock() {
  Material m;
  m.rho = 2000;
  m.K = bulk_modulus(30e9, 0.25);
  m.G = shear_modulus(30e9, 0.25);
  return m;
}

ParticleSolver make_solver(double skin = kSkin, bool full = false) {
  ParticleSolver s("column", rock(), regular_packing(kR, kR, 200, 200, kR), kDelta, skin);
  s.set_full_rebuild(full);
  s.finalize();
  for (int i = 0; i < s.size(); ++i) {
    s.p.v[2 * i] = 1e-4 * std::sin(0.37 * i);
    s.p.v[2 * i + 1] = 1e-4 * std::cos(0.91 * i);
  }
  return s;
}

long distinct_triangles(const ElementSystem& es) {
  long n = 0;
  for (int e = 0; e < es.size(); ++e) n += es.leaders()[e] == e;
  return n;
}

// Runs `steps` scheduler steps per iteration; counts points x steps.
template <class S>
void run_steps(benchmark::State& st, S& s, int points, int steps, const char* counter) {
  Scheduler sch;
  sch.add(&s);
  RunControl rc;
  rc.t_end = 1e9;
  rc.max_steps = steps;
  rc.energy_guard = 0;
  for (auto _ : st) sch.run(rc);
  st.counters[counter] =
      benchmark::Counter(static_cast<double>(points) * steps * st.iterations(), benchmark::Counter::kIsRate);
}

void BM_PcmmStep(benchmark::State& st) {
  set_threads(static_cast<int>(st.range(0)));
  ParticleSolver s = make_solver();
  const long builds = s.candidates().builds();
  run_steps(st, s, s.size(), 100, "particle_steps_per_s");
  st.counters["elements"] = s.elements().size();
  st.counters["distinct_triangles"] = distinct_triangles(s.elements());
  st.counters["candidate_rebuilds"] = s.candidates().builds() - builds;
}
BENCHMARK(BM_PcmmStep)->ArgNames({"threads"})->Arg(1)->Arg(2)->UseRealTime()->Unit(benchmark::kMillisecond);

void BM_PcmmStepFullRebuild(benchmark::State& st) {
  set_threads(static_cast<int>(st.range(0)));
  ParticleSolver s = make_solver(st.range(1) ? kSkin : 0.0, true);
  const long builds = s.candidates().builds();
  constexpr int steps = 20;
  run_steps(st, s, s.size(), steps, "particle_steps_per_s");
  st.counters["elements"] = s.elements().size();
  st.counters["candidate_rebuilds_per_step"] =
      static_cast<double>(s.candidates().builds() - builds) / (steps * static_cast<double>(st.iterations()));
}
BENCHMARK(BM_PcmmStepFullRebuild)
    ->ArgNames({"threads", "skin"})
    ->ArgsProduct({{1, 2}, {0, 1}})
    ->UseRealTime()
    ->Unit(benchmark::kMillisecond);

// The collapsing column of BM_PcmmFlow, after `warmup` steps.
struct Flow {
  std::unique_ptr<ParticleSolver> s;
  Scheduler sch;
  long steps = 0, changed = 0;
};

void BM_PcmmFlow(benchmark::State& st) {
  set_threads(static_cast<int>(st.range(0)));
  constexpr int kSide = 200, kFloor = 4 * kSide;
  constexpr double g = 9.81, H = 2 * kR * kSide;
  Material water;
  water.model = MaterialModel::water;
  water.rho = 1000;
  water.K = water.rho * 100 * g * H;  // sound speed ten times the collapse's sqrt(g H)
  water.G = 0;
  // The floor: two rows of fixed particles under the column, from its left side to four widths
  // away; the column stands on it at its left end.
  std::vector<Disc> d = regular_packing(kR, kR, kFloor, 2, kR);
  const int floor = static_cast<int>(d.size());
  for (const Disc& c : regular_packing(kR, 5 * kR, kSide, kSide, kR)) d.push_back(c);
  Flow f;
  f.s = std::make_unique<ParticleSolver>("column", water, d, kDelta, kSkin);
  f.s->set_overlap_springs({water.K, 0});
  f.s->set_gravity(0, -g);
  for (int i = 0; i < floor; ++i) f.s->fix(i, 0), f.s->fix(i, 1);
  f.s->finalize();
  f.sch.add(f.s.get());
  f.sch.add_observer([&f](const StepInfo&, const RunResult&) {
    const ContactChanges& c = f.s->contact_changes();
    ++f.steps, f.changed += c.any_touching || c.any_contacts;
  });
  RunControl rc;
  rc.t_end = 1e9;
  rc.energy_guard = 0;
  rc.max_steps = 300;
  f.sch.run(rc);  // the flow begins
  f.steps = f.changed = 0;
  constexpr int steps = 20;
  rc.max_steps = steps;
  for (auto _ : st) f.sch.run(rc);
  st.counters["particle_steps_per_s"] =
      benchmark::Counter(static_cast<double>(f.s->size()) * steps * st.iterations(), benchmark::Counter::kIsRate);
  st.counters["topology_changed"] = static_cast<double>(f.changed) / std::max(1L, f.steps);
  st.counters["elements"] = f.s->elements().size();
}
BENCHMARK(BM_PcmmFlow)->ArgNames({"threads"})->Arg(1)->Arg(2)->UseRealTime()->Unit(benchmark::kMillisecond);

void BM_FemStepSameNodes(benchmark::State& st) {
  set_threads(static_cast<int>(st.range(0)));
  BlockSolver b;
  b.add_block("column", rectangle_mesh(0, 0, 20, 20, 200, 200, MeshPattern::alternating), rock());
  for (int n : b.side_nodes(0, "bottom", 1e-9)) b.fix(n, 0), b.fix(n, 1);
  b.finalize();
  for (int i = 0; i < b.num_nodes(); ++i) {  // the particles' velocity field
    b.v[2 * i] = 1e-4 * std::sin(0.37 * i);
    b.v[2 * i + 1] = 1e-4 * std::cos(0.91 * i);
  }
  run_steps(st, b, b.num_nodes(), 100, "node_steps_per_s");
  st.counters["nodes"] = b.num_nodes();
  st.counters["elements"] = b.num_elements();
}
BENCHMARK(BM_FemStepSameNodes)->ArgNames({"threads"})->Arg(1)->Arg(2)->UseRealTime()->Unit(benchmark::kMillisecond);

void BM_PcmmPhase(benchmark::State& st) {
  set_threads(static_cast<int>(st.range(1)));
  ParticleSolver s = make_solver();
  StepInfo step;
  step.dt = 1e-6;
  CandidateList cand;
  ContactLists touching, contacts;
  ContactChanges changes;
  cand.build(s.p.x, s.p.radius, kDelta, kSkin);
  ElementSystem es;
  update_contact_lists(cand, s.p.x, s.p.radius, kDelta, touching, contacts, changes);
  es.update(s.p.x, s.p.radius, contacts, touching, changes, s.rules(), false);
  update_contact_lists(cand, s.p.x, s.p.radius, kDelta, touching, contacts, changes);  // no change now
  for (auto _ : st) {
    switch (st.range(0)) {
      case 0: cand.build(s.p.x, s.p.radius, kDelta, kSkin); break;
      case 1: update_contact_lists(cand, s.p.x, s.p.radius, kDelta, touching, contacts, changes); break;
      case 2: es.update(s.p.x, s.p.radius, contacts, touching, changes, s.rules(), false); break;
      case 3: s.internal_forces(step); break;
      case 4: s.integrate(step); break;
      default: benchmark::DoNotOptimize(s.stable_dt()); break;
    }
    benchmark::ClobberMemory();
  }
  st.counters["particle_steps_per_s"] =
      benchmark::Counter(static_cast<double>(s.size()) * st.iterations(), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_PcmmPhase)
    ->ArgNames({"phase", "threads"})
    ->ArgsProduct({{0, 1, 2, 3, 4, 5}, {1, 2}})
    ->UseRealTime();

void BM_PcmmFullRebuildPhase(benchmark::State& st) {
  set_threads(static_cast<int>(st.range(1)));
  ParticleSolver s = make_solver(0.0, true);
  StepInfo step;
  step.dt = 1e-6;
  CandidateList cand;
  ContactLists touching, contacts;
  ContactChanges changes;
  ElementSystem es;
  cand.build(s.p.x, s.p.radius, kDelta, 0.0);
  update_contact_lists(cand, s.p.x, s.p.radius, kDelta, touching, contacts, changes);
  es.update(s.p.x, s.p.radius, contacts, touching, changes, s.rules(), true);
  for (auto _ : st) {
    switch (st.range(0)) {
      case 0: cand.build(s.p.x, s.p.radius, kDelta, 0.0); break;
      case 1: update_contact_lists(cand, s.p.x, s.p.radius, kDelta, touching, contacts, changes); break;
      case 2: es.update(s.p.x, s.p.radius, contacts, touching, changes, s.rules(), true); break;
      default: s.update_topology(step); break;
    }
    benchmark::ClobberMemory();
  }
  st.counters["particle_steps_per_s"] =
      benchmark::Counter(static_cast<double>(s.size()) * st.iterations(), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_PcmmFullRebuildPhase)
    ->ArgNames({"phase", "threads"})
    ->ArgsProduct({{0, 1, 2, 3}, {1, 2}})
    ->UseRealTime()
    ->Unit(benchmark::kMillisecond);

// The builder's predicates over every element of the lattice (316,808 triangles), one thread:
// 0 CGAL's filtered exact orientation (gap_below_180), 1 the same determinant in plain floating
// point (the hand-written test it replaced), 2 the conditions P1-P3 (element_conditions_hold).
void BM_BuilderPredicate(benchmark::State& st) {
  set_threads(1);
  ParticleSolver s = make_solver();
  const ElementRules rules = s.rules();
  const auto& keys = s.elements().keys();
  const double* x = s.p.x.data();
  for (auto _ : st) {
    long yes = 0;
    for (const auto& k : keys) {
      switch (st.range(0)) {
        case 0: yes += gap_below_180(x, k[0], k[1], k[2]); break;
        case 1: {
          const double abx = x[2 * k[1]] - x[2 * k[0]], aby = x[2 * k[1] + 1] - x[2 * k[0] + 1];
          const double acx = x[2 * k[2]] - x[2 * k[0]], acy = x[2 * k[2] + 1] - x[2 * k[0] + 1];
          yes += abx * acy - aby * acx > 0;
          break;
        }
        default: yes += element_conditions_hold(x, s.p.radius.data(), k[0], k[1], k[2], rules); break;
      }
    }
    benchmark::DoNotOptimize(yes);
  }
  st.counters["predicates_per_s"] =
      benchmark::Counter(static_cast<double>(keys.size()) * st.iterations(), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_BuilderPredicate)->ArgNames({"predicate"})->Arg(0)->Arg(1)->Arg(2)->UseRealTime();

void BM_RandomPacking(benchmark::State& st) {
  struct Box {
    double Lx, Ly, rmin, rmax;
  };
  const Box cases[3] = {{20, 20, 0.168, 0.312}, {0.1, 0.2, 1.09e-3, 2.02e-3}, {20, 0.6, 1.39e-2, 4.23e-2}};
  const Box& b = cases[st.range(0)];
  std::size_t n = 0;
  for (auto _ : st) {
    const auto d = random_packing(0, 0, b.Lx, b.Ly, b.rmin, b.rmax, 1);
    n = d.size();
    benchmark::DoNotOptimize(d.data());
  }
  st.counters["discs"] = static_cast<double>(n);
  st.counters["discs_per_s"] = benchmark::Counter(static_cast<double>(n) * st.iterations(), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_RandomPacking)->ArgNames({"case"})->Arg(0)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
