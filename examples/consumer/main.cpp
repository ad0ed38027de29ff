// A particle column on a fixed floor row settling under gravity, through the installed libraries:
// the PCMM solver (cdem::pcmm) in the shared scheduler (cdem::fem). Prints the step count, the
// step, what limited it and the energy balance; exits non-zero if the balance fails.
#include <cstdio>

#include "cdem/fem/material.hpp"
#include "cdem/fem/scheduler.hpp"
#include "cdem/pcmm/packing.hpp"
#include "cdem/pcmm/particle_solver.hpp"

int main() {
  using namespace cdem;
  Material rock;
  rock.rho = 2000;
  rock.K = bulk_modulus(30e9, 0.25);
  rock.G = shear_modulus(30e9, 0.25);
  const double R = 0.5;
  pcmm::ParticleSolver column("column", rock, pcmm::regular_packing(R, R, 10, 20, R), R, 0.1 * R);
  for (int i = 0; i < 10; ++i) column.fix(i, 0), column.fix(i, 1);  // the bottom row
  column.set_gravity(0, -9.81);
  column.set_local_damping(0.8);
  column.finalize();
  Scheduler scheduler;
  scheduler.add(&column);
  RunControl run;
  run.t_end = 0.05;
  const RunResult r = scheduler.run(run);
  const EnergyLedger l = scheduler.ledger();
  std::printf("%ld steps to t = %g s, dt %g s (limited by %s); %d elements; energy balance error %g\n", r.steps, r.t,
              r.dt, r.dt_limited_by.c_str(), column.elements().size(), l.balance_error);
  return l.balance_error < run.energy_guard ? 0 : 1;
}
