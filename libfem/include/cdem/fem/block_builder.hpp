#pragma once
// From a scene to a ready block solver: meshes (generated at a refinement level or read with VTK's
// readers), materials, boundary conditions, gravity and damping.
#include <functional>

#include "cdem/fem/block_solver.hpp"
#include "cdem/fem/scene.hpp"

namespace cdem {

// The mesh of a block at refinement `level` (each level halves the cell size).
TriMesh build_mesh(const MeshSpec& m, int level, const std::string& scene_file);

// Applies the scene's fixed and velocity boundaries to `dofs` (sized for the points), for the
// boundaries that `use` accepts, `select` giving the points of one. A selection that finds no
// point (a `noun`: node, particle), or two boundaries that disagree on a dof (fixed by one and driven by another, or driven
// by two), is an InputError naming the boundaries and the point. Calls `viscous(i, points)` for
// each boundary i that asks for a viscous boundary.
void apply_boundaries(const Scene& s, PointDofs& dofs, const std::function<bool(const BoundarySpec&)>& use,
                      const std::function<std::vector<int>(const Selection&)>& select,
                      const std::string& noun, const std::function<std::string(int)>& point_name,
                      const std::function<void(int, const std::vector<int>&)>& viscous);

// Adds the scene's blocks and boundary conditions to `b` and finalizes it.
void build_blocks(const Scene& s, int level, BlockSolver& b);

}  // namespace cdem
