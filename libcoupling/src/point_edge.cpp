#include "cdem/coupling/point_edge.hpp"

#include <cmath>

namespace cdem::coupling {

EdgeProjection project_on_edge(double px, double py, double xi, double yi, double xj, double yj) {
  const double dx = xj - xi, dy = yj - yi, L = std::hypot(dx, dy);
  const double s = ((px - xi) * dx + (py - yi) * dy) / (L * L);  // |iP'| / |ij|
  EdgeProjection e;
  e.d = ((px - xi) * dy - (py - yi) * dx) / L;
  e.wi = 1 - s;
  e.wj = s;
  e.inside = s >= 0 && s <= 1;
  return e;
}

}  // namespace cdem::coupling
