#include "cdem/coupling/spring_output.hpp"

#include "cdem/fem/vtk_io.hpp"

namespace cdem::coupling {

void write_spring_frame(const std::string& path, const PointEdgeContacts& cs) {
  const std::vector<PointEdgeContact>& contacts = cs.contacts();
  const int n = static_cast<int>(contacts.size());
  std::vector<double> xy;
  xy.reserve(4 * n);
  std::vector<std::array<int, 2>> lines(n);
  Field fn{"fn", 1, {}}, fs{"fs", 1, {}}, force{"force", 2, {}}, broken{"broken", 1, {}}, vertex{"at_vertex", 1, {}},
      d{"d", 1, {}};
  for (int k = 0; k < n; ++k) {
    const PointEdgeContact& c = contacts[k];
    const auto p = cs.point_position(c.point), q = cs.edge_point(c);
    xy.insert(xy.end(), {p[0], p[1], q[0], q[1]});
    lines[k] = {2 * k, 2 * k + 1};
    fn.values.push_back(c.spring.fn);
    fs.values.push_back(c.spring.fs);
    force.values.insert(force.values.end(), {c.fx, c.fy});
    broken.values.push_back(c.spring.broken ? 1.0 : 0.0);
    vertex.values.push_back(c.at_vertex ? 1.0 : 0.0);
    d.values.push_back(c.d);
  }
  write_vtu_lines(path, xy, lines, {}, {fn, fs, force, broken, vertex, d});
}

}  // namespace cdem::coupling
