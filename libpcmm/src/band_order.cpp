#include "cdem/pcmm/band_order.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>

namespace cdem::pcmm {

std::vector<int> band_order(const std::vector<double>& x, const std::vector<double>& radius) {
  const int np = static_cast<int>(radius.size());
  std::vector<int> order(np);
  std::iota(order.begin(), order.end(), 0);
  if (np == 0) return order;
  double lo[2] = {x[0], x[1]}, hi[2] = {x[0], x[1]};
  for (int i = 0; i < np; ++i)
    for (int c = 0; c < 2; ++c) lo[c] = std::min(lo[c], x[2 * i + c]), hi[c] = std::max(hi[c], x[2 * i + c]);
  // Strips across the longer side (a square body: rows), one median diameter thick, a lattice's
  // rows in their middles (not on their edges, where round-off would split them).
  const int across = hi[0] - lo[0] > hi[1] - lo[1] ? 0 : 1, along = 1 - across;
  std::vector<double> r(radius);
  std::nth_element(r.begin(), r.begin() + np / 2, r.end());
  const double thick = r[np / 2] > 0 ? 2 * r[np / 2] : 1.0;
  std::vector<long> strip(np);
  for (int i = 0; i < np; ++i) strip[i] = std::lround(std::floor((x[2 * i + across] - lo[across]) / thick + 0.5));
  // Only comparisons, one division and a floor: the same order on any IEEE-754 machine, as the
  // random packings need (tests/test_packing.cpp pins one, order included).
  std::sort(order.begin(), order.end(), [&](int a, int b) {
    if (strip[a] != strip[b]) return strip[a] < strip[b];
    if (x[2 * a + along] != x[2 * b + along]) return x[2 * a + along] < x[2 * b + along];
    return a < b;
  });
  return order;
}

}  // namespace cdem::pcmm
