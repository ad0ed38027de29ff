#include "cdem/fem/block_output.hpp"

#include "cdem/fem/output_fields.hpp"

namespace cdem {

void write_block_frame(const std::string& path, const BlockSolver& b) {
  const int nn = b.num_nodes(), ne = b.num_elements();
  std::vector<Stress> nodal(nn);
  Field gamma{"plastic_strain", 1, std::vector<double>(nn)};
  for (int n = 0; n < nn; ++n) {
    nodal[n] = b.nodal_stress(n);
    gamma.values[n] = b.nodal_plastic_strain(n);
  }
  std::vector<Field> point{displacement_field(b.x, b.x0), Field{"velocity", 2, b.v}};
  append_stress_fields(point, nodal);
  point.push_back(std::move(gamma));
  std::vector<Field> cell;
  append_stress_fields(cell, b.stress);
  Field yield{"yield", 1, std::vector<double>(ne)};
  for (int e = 0; e < ne; ++e) yield.values[e] = static_cast<double>(b.region[e]);
  cell.push_back(Field{"plastic_strain", 1, b.plastic_strain});
  cell.push_back(std::move(yield));
  write_vtu(path, b.x, b.tri, point, cell);
}

}  // namespace cdem
