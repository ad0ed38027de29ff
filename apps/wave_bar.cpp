// Case C of docs/cases.md: a half-sine velocity pulse in a 20 m x 0.6 m elastic rock bar.
//
// The left end is driven in x; the right end is fixed. At x = 10 m the velocity and sigma_xx are
// compared with the 1D closed form for a bar with free sides, whose wave speed in plane strain is
// c = sqrt(E / (rho (1 - nu^2))): the incident pulse f(t - x/c) and, later, its inverted reflection
// from the fixed end, -f(t - (2L - x)/c); sigma_xx = -rho c (f(t - x/c) + f(t - (2L - x)/c)).
//
// Sample runs:
//   wave_bar                      level 0 (10 cm cells), out/wave_bar
//   wave_bar --level 2 --out out/wave_bar_l2
#include <cmath>
#include <fstream>

#include "case.hpp"

using namespace cdem;

namespace {
// First time the series rises through `level` (linear interpolation), or -1.
double first_crossing(const std::vector<double>& t, const std::vector<double>& v, double level) {
  for (std::size_t i = 1; i < t.size(); ++i)
    if (v[i - 1] < level && v[i] >= level) return t[i - 1] + (level - v[i - 1]) / (v[i] - v[i - 1]) * (t[i] - t[i - 1]);
  return -1;
}
}  // namespace

int main(int argc, char** argv) {
  return case_main([&] {
    // 1. Options, scene and run.
    CaseRun run(parse_case_options("wave_bar", argc, argv));
    run.run();

    // 2. The closed form, from the scene's own material, bar length and driving function.
    const Scene& s = run.scene();
    const Material& m = s.materials.at(s.blocks.at(0).material);
    const double L = s.blocks.at(0).mesh.size[0], x = 10.0;
    const double c = std::sqrt(m.E() / (m.rho * (1 - m.nu() * m.nu())));
    VelocityFunction f;
    for (const auto& b : s.boundaries)
      if (b.velocity[0]) f = *b.velocity[0];
    auto pulse = [&](double tau) { return tau >= 0 ? f(tau) : 0.0; };
    auto v_ref = [&](double t) { return pulse(t - x / c) - pulse(t - (2 * L - x) / c); };
    auto sxx_ref = [&](double t) { return -m.rho * c * (pulse(t - x / c) + pulse(t - (2 * L - x) / c)); };

    // 3. Errors at x = 10 m over 0-8 ms (the case's window).
    const auto t = run.monitors().series("t"), vx = run.monitors().series("x10.vx"),
               sxx = run.monitors().series("x10.sxx");
    std::vector<double> tw, vw, rw;
    double peak = 0, peak_ref = 0, amp = 0;
    std::ofstream ref(run.options().out + "/reference.csv");
    ref.precision(10);
    ref << "t,vx,sxx\n";
    for (std::size_t i = 0; i < t.size(); ++i) {
      ref << t[i] << "," << v_ref(t[i]) << "," << sxx_ref(t[i]) << "\n";
      if (t[i] > 8e-3 * (1 + 1e-9)) continue;
      tw.push_back(t[i]);
      vw.push_back(vx[i]);
      rw.push_back(v_ref(t[i]));
      peak = std::max(peak, std::abs(sxx[i]));
      peak_ref = std::max(peak_ref, std::abs(sxx_ref(t[i])));
      amp = std::max(amp, std::abs(v_ref(t[i])));
    }
    ref.close();  // the plot in finish() reads it
    // Arrival: the first rise through half the pulse amplitude, for both.
    std::vector<double> tf, vf;
    for (int i = 0; i <= 100000; ++i) {
      tf.push_back(8e-3 * i / 100000);
      vf.push_back(v_ref(tf.back()));
    }
    const double arrival = first_crossing(tw, vw, 0.5 * amp), arrival_ref = first_crossing(tf, vf, 0.5 * amp);
    run.error("velocity_rel_l2", rel_l2(vw, rw));
    run.error("peak_stress_rel", std::abs(peak - peak_ref) / peak_ref);
    run.error("arrival_time_rel", arrival < 0 ? 1.0 : std::abs(arrival - arrival_ref) / arrival_ref);
    run.value("wave_speed_m_s", c);
    run.value("peak_stress_mpa", peak / 1e6);
    run.value("peak_stress_ref_mpa", peak_ref / 1e6);
    run.value("arrival_time_s", arrival);
    run.value("arrival_time_ref_s", arrival_ref);
    run.finish();
  });
}
