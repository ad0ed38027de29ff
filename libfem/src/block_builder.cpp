#include "cdem/fem/block_builder.hpp"

#include <filesystem>

#include "cdem/fem/errors.hpp"
#include "cdem/fem/monitors.hpp"
#include "cdem/fem/vtk_io.hpp"

namespace cdem {

TriMesh build_mesh(const MeshSpec& m, int level, const std::string& scene_file) {
  if (!m.file.empty()) {
    if (level != 0)
      throw InputError(scene_file + ": mesh file '" + m.file +
                       "' cannot be refined by --level; use a 'rectangle' mesh or one file per level");
    // A relative path is taken from the scene file's folder, then from the working directory.
    std::filesystem::path p = m.file;
    if (p.is_relative()) {
      const auto beside = std::filesystem::path(scene_file).parent_path() / p;
      if (std::filesystem::exists(beside)) p = beside;
    }
    return read_mesh(p.string());
  }
  const int f = 1 << level;
  TriMesh mesh = rectangle_mesh(m.origin[0], m.origin[1], m.size[0], m.size[1], m.cells[0] * f, m.cells[1] * f,
                                m.pattern);
  check_mesh(mesh, scene_file);
  return mesh;
}

void build_blocks(const Scene& s, int level, BlockSolver& b) {
  for (const auto& bs : s.blocks) b.add_block(bs.name, build_mesh(bs.mesh, level, s.file), s.materials.at(bs.material));
  for (std::size_t i = 0; i < s.boundaries.size(); ++i) {
    const BoundarySpec& bc = s.boundaries[i];
    const std::vector<int> nodes = select_nodes(b, bc.where);
    if (nodes.empty())
      throw InputError(s.file + ": key 'boundaries[" + std::to_string(i) + "]' selects no node of block '" +
                       bc.where.block + "'");
    for (int c = 0; c < 2; ++c) {
      if (bc.fix[c])
        for (int n : nodes) b.fix(n, c);
      if (bc.velocity[c]) {
        const int f = b.add_velocity_function(*bc.velocity[c]);
        for (int n : nodes) b.prescribe_velocity(n, c, f);
      }
    }
    if (bc.viscous) b.add_viscous_boundary(block_index(b, bc.where.block), nodes);
  }
  b.set_gravity(s.gravity[0], s.gravity[1]);
  b.set_local_damping(s.local_damping);
  b.finalize();
}

}  // namespace cdem
