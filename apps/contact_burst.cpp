// Case E of docs/cases.md (paper 4.2): a TNT charge bursting at the top surface of soft rock.
//
// A half-disc of TNT (JWL, docs/method.md 7) of radius 0.15 m sits flush with the top of an 8 m x 2 m
// Mohr-Coulomb rock of 40501 PCMM particles; it is detonated at its centre by a programmed burn
// (charge.hpp). The bottom, left and right sides are non-reflecting (particle_dashpots.hpp).
// Reported against the paper: the horizontal displacement of P1-P3 on the surface (P1's start
// of motion), the peak pressures at P4-P6 below the charge, and the crater at 3.6 ms.
//
// The crater: the rock particles that failed or were thrown out, i.e. that hold no element at
// the end (every element round them failed P1-P3: torn loose from the body, or flying). Its top
// diameter is the span in x, at the reference positions, of the crater particles of the top row;
// its depth is the surface height minus the lowest reference height of a crater particle.
// (Counting also the particles that moved more than a diameter took in the whole heaving
// surface: 3.5 m across on the full run, where P1, 1 m out, moves 36 mm.)
//
// Sample runs:
//   contact_burst                  the paper's lattice, 3.6 ms, out/contact_burst
//   contact_burst --quick          the lattice twice as coarse over 0.6 ms (CI)
//   contact_burst --threads 1
// The paper's figures 22-24, with its values marked: scripts/plot_contact_burst.py OUT.
#include <algorithm>
#include <cmath>

#include "case.hpp"

using namespace cdem;

int main(int argc, char** argv) {
  return case_main([&] {
    // 1. Options: case E exists as a particle model only; --quick runs the coarse scene.
    CaseOptions opt = parse_case_options("contact_burst", argc, argv);
    if (opt.model == "fem") opt.model = "regular";
    if (opt.quick && opt.scene == data_dir() + "/scenes/contact_burst.json")
      opt.scene = data_dir() + "/scenes/contact_burst_quick.json";
    CaseRun run(opt);
    run.run();

    // 2. Monitors: peak pressures (pressure = minus the mean stress) and P1's start of motion,
    //    the first time |ux| exceeds 1% of its largest value.
    const Monitors& m = run.monitors();
    const auto t = m.series("t");
    for (const char* p : {"P4", "P5", "P6"}) {
      const auto s = m.series(std::string(p) + ".p");
      double peak = 0;
      for (double v : s) peak = std::max(peak, -v);
      std::string key = p;
      std::transform(key.begin(), key.end(), key.begin(), ::tolower);
      run.value("peak_pressure_" + key + "_mpa", peak / 1e6);
    }
    const auto ux1 = m.series("P1.ux");
    double umax = 0;
    for (double v : ux1) umax = std::max(umax, std::abs(v));
    double start = -1;
    for (std::size_t i = 0; i < t.size() && start < 0; ++i)
      if (umax > 0 && std::abs(ux1[i]) > 0.01 * umax) start = t[i];
    run.value("p1_start_ms", start * 1e3);
    run.value("p1_ux_max_mm", umax * 1e3);

    // 3. The crater (see above), from the particles at the end.
    const pcmm::ParticleSolver& ps = *run.particles();
    const pcmm::ParticleSet& p = ps.p;
    std::vector<int> held(ps.size(), 0);
    for (const auto& k : ps.elements().keys())
      for (int c = 0; c < 3; ++c) ++held[k[c]];
    double top = -1e300, rmax = 0;
    for (int i = 0; i < ps.size(); ++i) top = std::max(top, p.x0[2 * i + 1]), rmax = std::max(rmax, p.radius[i]);
    double x_lo = 1e300, x_hi = -1e300, y_lo = top;
    int failed = 0;
    for (int i = 0; i < ps.size(); ++i) {
      if (ps.charge()->particle(i)) continue;
      if (held[i] > 0) continue;
      ++failed;
      y_lo = std::min(y_lo, p.x0[2 * i + 1]);
      if (p.x0[2 * i + 1] > top - 0.5 * rmax) x_lo = std::min(x_lo, p.x0[2 * i]), x_hi = std::max(x_hi, p.x0[2 * i]);
    }
    run.value("crater_particles", failed);
    run.value("crater_diameter_m", x_hi > x_lo ? x_hi - x_lo : 0.0);
    run.value("crater_depth_m", top - y_lo);

    // 4. Energy of the charge.
    const pcmm::Charge& c = *ps.charge();
    run.value("chemical_released_j_per_m", c.released());
    run.value("explosive_work_j_per_m", c.work(ps.group_triangles(), p));
    run.value("gas_energy_j_per_m", c.gas_energy(ps.group_triangles(), p));
    // The balance (issue 5): the work equals what the rock and the particles hold or lost.
    const nlohmann::json& l = run.summary().at("energy");
    run.value("rock_energy_j_per_m", l.at("kinetic").get<double>() + l.at("strain").get<double>() +
                                         l.at("plastic").get<double>() + l.at("boundary").get<double>() +
                                         l.at("damping").get<double>());
    run.value("energy_balance_error", l.at("balance_error").get<double>());
    run.value("burnt_fraction_min", [&] {
      double f = 1;
      for (int i = 0; i < ps.size(); ++i)
        if (c.particle(i)) f = std::min(f, c.burn()[i]);
      return f;
    }());
    run.finish();
  });
}
