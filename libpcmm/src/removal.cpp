#include "cdem/pcmm/removal.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace cdem::pcmm {

void Removal::set_box(const std::array<double, 4>& box) {
  if (!(box[2] > box[0] && box[3] > box[1]))
    throw std::invalid_argument("Removal::set_box: the box must be [x0, y0, x1, y1] with x1 > x0 and y1 > y0");
  box_ = box;
}

int Removal::remove_outside(ParticleSet& p, const PointDofs& dofs, long step) {
  const int n = p.size();
  int now = 0;
  for (int i = 0; i < n; ++i) {
    const double x = p.x[2 * i], y = p.x[2 * i + 1];
    // Not inside, rather than outside: a NaN position is left to the motion's guard, which names it.
    if (x >= box_[0] && x <= box_[2] && y >= box_[1] && y <= box_[3]) continue;
    if (!(std::isfinite(x) && std::isfinite(y))) continue;
    if ((count_ > 0 && removed_[i]) || dofs.driven(2 * i) || dofs.driven(2 * i + 1)) continue;
    if (removed_.empty()) removed_.assign(n, 0), at_.assign(n, -1);
    removed_[i] = 1, at_[i] = step;
    ++count_, ++now;
    const double vx = p.v[2 * i], vy = p.v[2 * i + 1];
    energy_ += 0.5 * p.mass[i] * (vx * vx + vy * vy);
    p.v[2 * i] = p.v[2 * i + 1] = 0;
    p.stress[i] = Stress{};
  }
  return now;
}

}  // namespace cdem::pcmm
