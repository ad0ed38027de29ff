#include "cdem/fem/scheduler.hpp"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <unistd.h>
#include <sstream>

#include "cdem/fem/errors.hpp"

namespace cdem {

RunControl::Progress progress_mode() {
  if (std::getenv("CI")) return RunControl::Progress::none;
  return isatty(STDERR_FILENO) ? RunControl::Progress::line : RunControl::Progress::log;
}

DtEstimate Scheduler::stable_dt(RunResult& r) const {
  DtEstimate best;
  r.dt_by_solver.clear();
  ++r.dt_estimates;
  for (const Solver* s : solvers_) {
    const DtEstimate e = s->stable_dt();
    r.dt_by_solver.emplace_back(s->name(), e);
    if (!(e.dt >= best.dt)) best = e;  // a NaN estimate wins, so the guard below names it
  }
  return best;
}

EnergyLedger Scheduler::ledger() const {
  EnergyLedger l;
  for (const Solver* s : solvers_) s->add_energy(l);
  // See energy.hpp: what the balance measures.
  const double total =
      l.kinetic + l.strain + l.plastic + l.damping + l.boundary + l.contact - l.external_work - l.explosive;
  if (!have_initial_) {
    initial_energy_ = total;
    have_initial_ = true;
  }
  const double scale = std::abs(l.external_work) + l.kinetic + std::abs(l.strain) + std::abs(l.plastic) +
                       std::abs(l.damping) + std::abs(l.boundary) + std::abs(l.contact) + std::abs(l.explosive);
  energy_scale_ = std::max(energy_scale_, scale);
  l.balance_error = energy_scale_ > 0 ? std::abs(total - initial_energy_) / energy_scale_ : 0.0;
  return l;
}

RunResult Scheduler::run(const RunControl& c) {
  auto phase = [this](const char* name) {
    if (trace_) trace_->push_back(name);
  };
  RunResult r;
  have_initial_ = false;
  energy_scale_ = 0;
  ledger();  // records the initial energy
  phase("stable_dt");
  DtEstimate est = stable_dt(r);
  if (!(est.dt > 0) || !std::isfinite(est.dt))
    throw InstabilityError("before the first step: no finite stable time step (limited by " + est.limited_by + ")");
  const double dt0 = c.safety * est.dt;
  double dt = dt0;
  const auto wall0 = std::chrono::steady_clock::now();
  auto last_print = wall0;
  double next_log = 0.05;  // the next fraction of t_end a log's progress line is due at
  StepInfo s;
  while (s.t < c.t_end * (1 - 1e-12) && (c.max_steps < 0 || s.step < c.max_steps)) {
    s.dt = std::min(dt, c.t_end - s.t);
    phase("update_topology");
    for (Solver* v : solvers_) v->update_topology(s);
    phase("clear_forces");
    for (Solver* v : solvers_) v->clear_forces();
    phase("internal_forces");
    for (Solver* v : solvers_) v->internal_forces(s);
    phase("contact_forces");
    for (Solver* v : solvers_) v->contact_forces(s);
    phase("boundary_forces");
    for (Solver* v : solvers_) v->boundary_forces(s);
    phase("integrate");
    for (Solver* v : solvers_) v->integrate(s);
    StepInfo done = s;
    done.t = s.t + s.dt;
    r.steps = s.step + 1;
    r.t = done.t;
    r.dt = dt;  // the step in force (the last one may be cut short to land on t_end)
    r.dt_limited_by = est.limited_by;
    if (c.equilibrium_ratio > 0 && r.steps % c.equilibrium_every == 0) {
      double mx = 0, mean = 0;
      for (const Solver* v : solvers_) {
        const ForceBalance fb = v->force_balance();
        mx = std::max(mx, fb.max_unbalanced);
        mean += fb.mean_applied;
      }
      r.equilibrium_ratio = mean > 0 ? mx / mean : 0.0;
      r.reached_equilibrium = r.equilibrium_ratio < c.equilibrium_ratio;
    }
    if (c.energy_guard > 0 && r.steps % c.energy_every == 0) {
      const EnergyLedger l = ledger();
      if (l.balance_error > c.energy_guard) {
        std::ostringstream os;
        os << "step " << r.steps << " (t = " << done.t << " s): the energy balance error reached " << l.balance_error
           << " (guard " << c.energy_guard << "): the run is creating energy (kinetic " << l.kinetic << " J, strain "
           << l.strain << " J, plastic " << l.plastic << " J, external work " << l.external_work
           << " J); it is unstable: reduce time.safety (dt " << s.dt << " s, limited by " << est.limited_by << ")";
        throw InstabilityError(os.str());
      }
    }
    phase("observers");
    for (auto& o : observers_) o(done, r);
    if (r.reached_equilibrium) break;
    s.step = r.steps;
    s.t = done.t;
    bool expired = false;
    for (const Solver* v : solvers_) expired = v->dt_expired() || expired;
    if (s.step % c.dt_every != 0 && expired) ++r.dt_expired;
    if (s.step % c.dt_every == 0 || expired) {
      phase("stable_dt");
      // Nothing limits the step once every element and spring is gone (particles thrown free):
      // the step in force is kept. An infinite one would take the run to t_end at once, moving
      // every point through whatever stands in its way before a contact could see it.
      const DtEstimate next = stable_dt(r);
      if (std::isfinite(next.dt) || !(next.dt > 0)) est = next, dt = c.safety * est.dt;
      if (!(dt >= c.dt_collapse_ratio * dt0)) {
        std::ostringstream os;
        os << "step " << s.step << " (t = " << s.t << " s): the time step collapsed to " << dt << " s, below "
           << c.dt_collapse_ratio << " x the first step " << dt0 << " s; limited by " << est.limited_by;
        throw InstabilityError(os.str());
      }
    }
    if (c.progress != RunControl::Progress::none) {
      const auto now = std::chrono::steady_clock::now();
      const bool line = c.progress == RunControl::Progress::line;
      const bool due = line ? now - last_print > std::chrono::seconds(1) : s.t >= next_log * c.t_end;
      if (due) {
        last_print = now;
        const double wall = std::chrono::duration<double>(now - wall0).count();
        const double eta = wall * (c.t_end - s.t) / std::max(s.t, 1e-300);
        std::fprintf(stderr, "%s  t = %.4g s (%3.0f%%)  step %ld  dt %.3g s  %.0f steps/s  %.0f s to go%s",
                     line ? "\r" : "", s.t, 100 * s.t / c.t_end, s.step, dt, s.step / std::max(wall, 1e-300), eta,
                     line ? "   " : "\n");
        while (next_log * c.t_end <= s.t) next_log += 0.05;
      }
    }
  }
  if (c.progress == RunControl::Progress::line) std::fprintf(stderr, "\n");
  return r;
}

}  // namespace cdem
