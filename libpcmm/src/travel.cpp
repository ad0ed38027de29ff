#include "cdem/pcmm/travel.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>

namespace cdem::pcmm {

void Travel::advance(const std::vector<double>& x) {
  if (last_.size() == x.size()) {
    const std::ptrdiff_t n = static_cast<std::ptrdiff_t>(x.size() / 2);
    const double* a = x.data();
    double* b = last_.data();
    double m2 = 0;
    bool bad = false;
    // The positions are kept for the next call in the same pass.
#pragma omp parallel for schedule(static) reduction(max : m2) reduction(|| : bad)
    for (std::ptrdiff_t i = 0; i < n; ++i) {
      const double dx = a[2 * i] - b[2 * i], dy = a[2 * i + 1] - b[2 * i + 1], d2 = dx * dx + dy * dy;
      bad = bad || !(d2 == d2);
      m2 = std::max(m2, d2);
      b[2 * i] = a[2 * i], b[2 * i + 1] = a[2 * i + 1];
    }
    // The square root rounds to nearest; one ulp up keeps the bound a bound. A NaN makes every
    // later test be evaluated.
    total_ = bad ? INFINITY : total_ + std::nextafter(std::sqrt(m2), INFINITY);
    return;
  }
  last_ = x;
}

}  // namespace cdem::pcmm
