#include "cdem/pcmm/element_output.hpp"

#include "cdem/fem/output_fields.hpp"

namespace cdem::pcmm {

void write_element_frame(const std::string& path, const ParticleSolver& ps) {
  const ElementSystem& es = ps.elements();
  const int ne = es.size();
  std::vector<Field> cell;
  append_stress_fields(cell, ps.element_stress());
  Field n{"N", 1, std::vector<double>(ne)}, host{"host", 1, std::vector<double>(ne)};
  for (int e = 0; e < ne; ++e) n.values[e] = es.n()[e], host.values[e] = es.keys()[e][0];
  cell.push_back(std::move(n));
  cell.push_back(Field{"cover_weight", 1, ps.element_weights()});
  cell.push_back(std::move(host));
  write_vtu(path, ps.p.x, es.keys(), {}, cell);
}

}  // namespace cdem::pcmm
