// Throughput of the PCMM particle step (Google Benchmark) on case A's regular packing scaled to
// 200 x 200 = 40,000 particles (R = 0.05 m, delta = R), elastic, with a small velocity field so
// that every element strains. Counters are particle-steps per second.
//   BM_PcmmStep/<threads>            a whole scheduler step
//   BM_PcmmPhase/<phase>/<threads>   one phase: 0 candidates (a forced rebuild), 1 touching and
//                                    contact lists, 2 element system update, 3 forces, 4 integrate
#include <benchmark/benchmark.h>

#include <cmath>

#include "cdem/fem/parallel.hpp"
#include "cdem/fem/scheduler.hpp"
#include "cdem/pcmm/packing.hpp"
#include "cdem/pcmm/particle_solver.hpp"

using namespace cdem;
using namespace cdem::pcmm;

namespace {

ParticleSolver make_solver() {
  Material m;
  m.rho = 2000;
  m.K = bulk_modulus(30e9, 0.25);
  m.G = shear_modulus(30e9, 0.25);
  ParticleSolver s("column", m, regular_packing(0.05, 0.05, 200, 200, 0.05), 0.05, 0.01);
  s.finalize();
  for (int i = 0; i < s.size(); ++i) {
    s.p.v[2 * i] = 1e-4 * std::sin(0.37 * i);
    s.p.v[2 * i + 1] = 1e-4 * std::cos(0.91 * i);
  }
  return s;
}

void BM_PcmmStep(benchmark::State& st) {
  set_threads(static_cast<int>(st.range(0)));
  ParticleSolver s = make_solver();
  Scheduler sch;
  sch.add(&s);
  RunControl rc;
  rc.t_end = 1e9;
  rc.max_steps = 20;
  rc.energy_guard = 0;
  for (auto _ : st) sch.run(rc);
  st.counters["particle_steps_per_s"] =
      benchmark::Counter(static_cast<double>(s.size()) * 20 * st.iterations(), benchmark::Counter::kIsRate);
  st.counters["elements"] = s.elements().size();
}
BENCHMARK(BM_PcmmStep)->ArgNames({"threads"})->Arg(1)->Arg(2)->UseRealTime()->Unit(benchmark::kMillisecond);

void BM_PcmmPhase(benchmark::State& st) {
  set_threads(static_cast<int>(st.range(1)));
  ParticleSolver s = make_solver();
  StepInfo step;
  step.dt = 1e-6;
  CandidateList cand;
  ContactLists touching, contacts;
  cand.build(s.p.x, s.p.radius, 0.05, 0.01);
  ElementSystem es;
  build_touching_lists(cand, s.p.x, s.p.radius, 0.05, touching);
  build_contact_lists(cand, s.p.x, s.p.radius, 0.05, contacts);
  es.update(s.p.x, s.p.radius, contacts, touching, s.rules(), true);
  for (auto _ : st) {
    switch (st.range(0)) {
      case 0: cand.build(s.p.x, s.p.radius, 0.05, 0.01); break;
      case 1:
        build_touching_lists(cand, s.p.x, s.p.radius, 0.05, touching);
        build_contact_lists(cand, s.p.x, s.p.radius, 0.05, contacts);
        break;
      case 2: es.update(s.p.x, s.p.radius, contacts, touching, s.rules(), false); break;
      case 3: s.internal_forces(step); break;
      default: s.integrate(step); break;
    }
    benchmark::ClobberMemory();
  }
  st.counters["particle_steps_per_s"] =
      benchmark::Counter(static_cast<double>(s.size()) * st.iterations(), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_PcmmPhase)
    ->ArgNames({"phase", "threads"})
    ->ArgsProduct({{0, 1, 2, 3, 4}, {1, 2}})
    ->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
