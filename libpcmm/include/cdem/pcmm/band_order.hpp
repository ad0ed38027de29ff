#pragma once
// The band order of a set of particles: strips across the body's longer side, one median
// diameter thick, each walked along the strip. Particles close in space come close in this order
// whatever order they were made in, so it serves both as the order random packings are numbered
// in (their neighbours' data then share cache lines) and as the order the force groups reach
// their particles in (group_gather.hpp).
#include <vector>

namespace cdem::pcmm {

// The particles in band order (a permutation of 0 .. n-1), from their positions x (2 per
// particle) and radii. Ties are broken by index, so the order is a function of the input alone.
std::vector<int> band_order(const std::vector<double>& x, const std::vector<double>& radius);

}  // namespace cdem::pcmm
