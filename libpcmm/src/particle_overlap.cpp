#include "cdem/pcmm/particle_overlap.hpp"

#include <cmath>

namespace cdem::pcmm {

void add_overlap_forces(const ContactLists& touching, const std::vector<double>& x, const std::vector<double>& r,
                        const OverlapSprings& springs, std::vector<double>& f) {
  const int n = static_cast<int>(r.size());
  const double k = springs.k, reach = 1 - springs.onset;
#pragma omp parallel for schedule(static)
  for (int i = 0; i < n; ++i) {
    double fx = 0, fy = 0;
    for (int a = touching.start[i]; a < touching.start[i + 1]; ++a) {
      const int j = touching.nbr[a];
      const double dx = x[2 * i] - x[2 * j], dy = x[2 * i + 1] - x[2 * j + 1], s = reach * (r[i] + r[j]);
      const double d2 = dx * dx + dy * dy;
      if (d2 >= s * s || d2 == 0) continue;
      const double d = std::sqrt(d2), push = k * (s - d) / d;
      fx += push * dx, fy += push * dy;
    }
    f[2 * i] += fx, f[2 * i + 1] += fy;
  }
}

OverlapOmega overlap_omega_max_sq(const ContactLists& touching, const std::vector<double>& mass, double k) {
  OverlapOmega best{0, -1};
  for (int i = 0; i + 1 < static_cast<int>(touching.start.size()); ++i) {
    const int ni = touching.start[i + 1] - touching.start[i];
    const double w2 = 2 * k * ni / mass[i];
    if (ni > 0 && w2 > best.omega_sq) best = {w2, i};
  }
  return best;
}

}  // namespace cdem::pcmm
