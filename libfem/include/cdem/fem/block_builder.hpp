#pragma once
// From a scene to a ready block solver: meshes (generated at a refinement level or read with VTK's
// readers), materials, boundary conditions, gravity and damping.
#include "cdem/fem/block_solver.hpp"
#include "cdem/fem/scene.hpp"

namespace cdem {

// The mesh of a block at refinement `level` (each level halves the cell size).
TriMesh build_mesh(const MeshSpec& m, int level, const std::string& scene_file);

// Adds the scene's blocks and boundary conditions to `b` and finalizes it.
void build_blocks(const Scene& s, int level, BlockSolver& b);

}  // namespace cdem
