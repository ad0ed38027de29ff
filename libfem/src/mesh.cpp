#include "cdem/fem/mesh.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "cdem/fem/errors.hpp"

namespace cdem {

double twice_signed_area(const TriMesh& mesh, int e) {
  const auto& t = mesh.tri[e];
  const double* p = mesh.xy.data();
  const double ax = p[2 * t[0]], ay = p[2 * t[0] + 1];
  return (p[2 * t[1]] - ax) * (p[2 * t[2] + 1] - ay) - (p[2 * t[2]] - ax) * (p[2 * t[1] + 1] - ay);
}

void check_mesh(const TriMesh& mesh, const std::string& source, double rel_tol) {
  const int n = mesh.num_nodes();
  if (mesh.num_elements() == 0) throw InputError(source + ": the mesh has no triangles");
  for (int e = 0; e < mesh.num_elements(); ++e) {
    const auto& t = mesh.tri[e];
    for (int k = 0; k < 3; ++k)
      if (t[k] < 0 || t[k] >= n) {
        std::ostringstream os;
        os << source << ": element " << e << " names node " << t[k] << ", but the mesh has " << n
           << " nodes";
        throw InputError(os.str());
      }
    if (t[0] == t[1] || t[1] == t[2] || t[0] == t[2]) {
      std::ostringstream os;
      os << source << ": element " << e << " repeats a node (" << t[0] << ", " << t[1] << ", " << t[2]
         << ")";
      throw InputError(os.str());
    }
    double h2 = 0;
    for (int k = 0; k < 3; ++k) {
      const int a = t[k], b = t[(k + 1) % 3];
      const double dx = mesh.xy[2 * b] - mesh.xy[2 * a], dy = mesh.xy[2 * b + 1] - mesh.xy[2 * a + 1];
      h2 = std::max(h2, dx * dx + dy * dy);
    }
    const double a2 = twice_signed_area(mesh, e);
    if (a2 <= 2 * rel_tol * h2) {
      std::ostringstream os;
      os << source << ": element " << e << " (nodes " << t[0] << ", " << t[1] << ", " << t[2] << ") is "
         << (a2 < 0 ? "inverted (clockwise)" : "degenerate") << ", signed area " << 0.5 * a2;
      throw InputError(os.str());
    }
  }
}

TriMesh rectangle_mesh(double x0, double y0, double Lx, double Ly, int nx, int ny, MeshPattern pattern) {
  TriMesh m;
  if (pattern == MeshPattern::cross) {
    // Staggered rows: even rows nx+1 nodes, odd rows nx nodes offset by half a spacing.
    const double s = Lx / nx, dy = s * std::sqrt(3.0) / 2;
    std::vector<int> row_start(ny + 2);
    for (int j = 0; j <= ny; ++j) {
      row_start[j] = m.num_nodes();
      const bool odd = j % 2;
      const int count = odd ? nx : nx + 1;
      for (int i = 0; i < count; ++i) {
        m.xy.push_back(x0 + (i + (odd ? 0.5 : 0.0)) * s);
        m.xy.push_back(y0 + j * dy);
      }
    }
    for (int j = 0; j < ny; ++j) {
      const int lo = row_start[j], hi = row_start[j + 1];
      if (j % 2 == 0) {  // lower row full (nx+1), upper row offset (nx)
        for (int i = 0; i < nx; ++i) m.tri.push_back({lo + i, lo + i + 1, hi + i});
        for (int i = 0; i + 1 < nx; ++i) m.tri.push_back({hi + i, lo + i + 1, hi + i + 1});
      } else {  // lower row offset (nx), upper row full (nx+1)
        for (int i = 0; i < nx; ++i) m.tri.push_back({lo + i, hi + i + 1, hi + i});
        for (int i = 0; i + 1 < nx; ++i) m.tri.push_back({lo + i, lo + i + 1, hi + i + 1});
      }
    }
    return m;
  }
  const double hx = Lx / nx, hy = Ly / ny;
  for (int j = 0; j <= ny; ++j)
    for (int i = 0; i <= nx; ++i) {
      m.xy.push_back(x0 + i * hx);
      m.xy.push_back(y0 + j * hy);
    }
  auto id = [nx](int i, int j) { return j * (nx + 1) + i; };
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) {
      const int a = id(i, j), b = id(i + 1, j), c = id(i + 1, j + 1), d = id(i, j + 1);
      const bool rising = pattern == MeshPattern::regular || (i + j) % 2 == 0;
      if (rising) {
        m.tri.push_back({a, b, c});
        m.tri.push_back({a, c, d});
      } else {
        m.tri.push_back({a, b, d});
        m.tri.push_back({b, c, d});
      }
    }
  return m;
}

}  // namespace cdem
