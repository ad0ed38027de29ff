#include "cdem/pcmm/particle_dashpots.hpp"

#include <algorithm>
#include <array>
#include <cmath>

namespace cdem::pcmm {

std::vector<Dashpot> particle_dashpots(const ParticleSet& p, const ElementSystem& es, const std::vector<char>& selected,
                                       const Material& m) {
  const double* x = p.x0.data();
  // Each element edge (a < b) with the side of a -> b its third particle lies on: 1 left, 2 right.
  std::vector<std::array<int, 3>> sides;
  for (const auto& k : es.keys())
    for (int c = 0; c < 3; ++c) {
      const int a = std::min(k[c], k[(c + 1) % 3]), b = std::max(k[c], k[(c + 1) % 3]), o = k[(c + 2) % 3];
      const double cross = (x[2 * b] - x[2 * a]) * (x[2 * o + 1] - x[2 * a + 1]) -
                           (x[2 * b + 1] - x[2 * a + 1]) * (x[2 * o] - x[2 * a]);
      sides.push_back({a, b, cross > 0 ? 1 : 2});
    }
  std::sort(sides.begin(), sides.end());
  std::vector<std::array<double, 2>> nl(p.size(), {0.0, 0.0});  // sum of n L / 2
  for (std::size_t s = 0; s < sides.size();) {
    std::size_t e = s;
    int mask = 0;
    for (; e < sides.size() && sides[e][0] == sides[s][0] && sides[e][1] == sides[s][1]; ++e) mask |= sides[e][2];
    const int a = sides[s][0], b = sides[s][1];
    s = e;
    if ((mask != 1 && mask != 2) || !selected[a] || !selected[b]) continue;
    // The right normal of a -> b is (dy, -dx); it points outward when the elements lie on the left.
    const double dx = x[2 * b] - x[2 * a], dy = x[2 * b + 1] - x[2 * a + 1], sg = mask == 1 ? 1.0 : -1.0;
    for (int q : {a, b}) nl[q][0] += 0.5 * sg * dy, nl[q][1] -= 0.5 * sg * dx;
  }
  std::vector<Dashpot> d;
  for (int i = 0; i < p.size(); ++i) {
    const double len = std::hypot(nl[i][0], nl[i][1]);
    if (len > 0) d.push_back({i, nl[i][0] / len, nl[i][1] / len, len, m.rho * m.p_wave_speed(), m.rho * m.s_wave_speed()});
  }
  return d;
}

}  // namespace cdem::pcmm
