#include "cdem/pcmm/particle_overlap.hpp"

#include <cmath>

namespace cdem::pcmm {

namespace {

// Calls pair(j, d, dx, dy, magnitude) for each spring acting on particle i.
template <class Pair>
void springs_of(int i, const ContactLists& touching, const std::vector<double>& x, const std::vector<double>& r,
                const OverlapSprings& springs, Pair&& pair) {
  const double reach = 1 - springs.onset;
  for (int a = touching.start[i]; a < touching.start[i + 1]; ++a) {
    const int j = touching.nbr[a];
    const double dx = x[2 * i] - x[2 * j], dy = x[2 * i + 1] - x[2 * j + 1], s = reach * (r[i] + r[j]);
    const double d2 = dx * dx + dy * dy;
    if (d2 >= s * s || d2 == 0) continue;
    const double d = std::sqrt(d2);
    pair(j, d, dx, dy, springs.k * (s - d));
  }
}

}  // namespace

void add_overlap_forces(const ContactLists& touching, const std::vector<double>& x, const std::vector<double>& r,
                        const OverlapSprings& springs, std::vector<double>& f) {
  const int n = static_cast<int>(r.size());
#pragma omp parallel for schedule(static)
  for (int i = 0; i < n; ++i) {
    double fx = 0, fy = 0;
    springs_of(i, touching, x, r, springs, [&](int, double d, double dx, double dy, double fn) {
      fx += fn * dx / d, fy += fn * dy / d;
    });
    f[2 * i] += fx, f[2 * i + 1] += fy;
  }
}

std::vector<double> overlap_pressure(const ContactLists& touching, const std::vector<double>& x,
                                     const std::vector<double>& r, const OverlapSprings& springs,
                                     const std::vector<double>& area) {
  std::vector<double> p(r.size(), 0.0);
  if (springs.k <= 0) return p;
  for (int i = 0; i < static_cast<int>(r.size()); ++i) {
    double sum = 0;
    springs_of(i, touching, x, r, springs, [&](int j, double d, double, double, double fn) {
      sum += fn * d * r[i] / (r[i] + r[j]);
    });
    p[i] = sum / (2 * area[i]);
  }
  return p;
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
