// Case B of docs/cases.md: uniaxial compression of a 0.1 m x 0.2 m Mohr-Coulomb rock sample. The bottom
// is fixed; the top is fixed horizontally and driven down slowly; local damping keeps it
// quasi-static; the top's velocity ramps up over 2 ms so the start sends no shock. Reports the mean axial stress (top reaction / width, compression positive)
// against the axial strain, its peak, and for reference the plane-strain elastic slope
// E / (1 - nu^2) and the Mohr-Coulomb uniaxial strength 2 C cos(phi) / (1 - sin(phi)) of a sample
// with free ends.
//
// Sample runs:
//   uniaxial_compression                                        regular mesh (800 cells)
//   uniaxial_compression --scene scenes/uniaxial_compression_cross.json --out out/uc_cross
#include <cmath>

#include "case.hpp"

using namespace cdem;

int main(int argc, char** argv) {
  return case_main([&] {
    // 1. Options, scene and run.
    CaseRun run(parse_case_options("uniaxial_compression", argc, argv));
    run.run();

    // 2. Stress-strain curve from the monitors.
    const Scene& s = run.scene();
    const BlockSpec& bs = s.blocks.at(0);
    const Material& m = s.materials.at(bs.material);
    const auto& mon = run.monitors();
    const auto ry = mon.series("top.ry"), uy = mon.series("top.uy");
    double width = bs.mesh.size[0], height = bs.mesh.size[1];
    if (bs.mesh.pattern == MeshPattern::cross) height = bs.mesh.cells[1] * width / bs.mesh.cells[0] * std::sqrt(3.0) / 2;
    double peak = 0, peak_strain = 0, slope = 0;
    for (double r : ry) peak = std::max(peak, -r / width);
    // A perfectly plastic sample has a plateau, not a peak: report the strain at which the stress
    // first reaches 97% of its maximum: the onset of the plateau (which itself wobbles by ~2%).
    for (std::size_t i = 0; i < ry.size(); ++i)
      if (-ry[i] / width >= 0.97 * peak) {
        peak_strain = -uy[i] / height;
        break;
      }
    // Elastic slope from the first quarter of the peak stress.
    for (std::size_t i = 0; i < ry.size(); ++i) {
      const double stress = -ry[i] / width, strain = -uy[i] / height;
      if (stress > 0.25 * peak) {
        slope = stress / strain;
        break;
      }
    }
    // The plateau: the mean stress over the second half of the run (well past its onset). Its
    // wobble of ~2% makes the peak sensitive to round-off; the mean is the robust figure.
    double plateau = 0;
    int count = 0;
    for (std::size_t i = ry.size() / 2; i < ry.size(); ++i, ++count) plateau += -ry[i] / width;
    run.value("plateau_stress_mpa", count ? plateau / count / 1e6 : 0.0);
    run.value("peak_stress_mpa", peak / 1e6);
    run.value("peak_strain", peak_strain);
    run.value("elastic_slope_gpa", slope / 1e9);
    run.value("plane_strain_modulus_gpa", m.E() / (1 - m.nu() * m.nu()) / 1e9);
    run.value("mohr_coulomb_ucs_mpa", 2 * m.C * m.cos_phi / (1 - m.sin_phi) / 1e6);
    run.finish();
  });
}
