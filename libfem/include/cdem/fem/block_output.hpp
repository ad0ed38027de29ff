#pragma once
// One VTK frame of the block solver (docs/design.md output conventions).
// Point data: displacement, velocity, sxx, syy, sxy, szz, mean_stress, plastic_strain.
// Cell data: sxx, syy, sxy, szz, mean_stress, plastic_strain, yield (the YieldRegion code,
// 0 elastic, 1 shear, 2 tension, 3 shear edge, 4 corner, 5 apex).
#include <string>

#include "cdem/fem/block_solver.hpp"

namespace cdem {

void write_block_frame(const std::string& path, const BlockSolver& b);

}  // namespace cdem
