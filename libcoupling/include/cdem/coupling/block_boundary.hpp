#pragma once
// The boundary of a block as the coupling sees it: its boundary edges, each oriented as in its
// counter-clockwise triangle (so the outward normal is (dy, -dx) / L, as project_on_edge takes
// it), chained to the edges before and after it around the boundary; and its boundary vertices
// with their tributary lengths (the contact area of a vertex, docs/method.md 8).
#include <array>
#include <vector>

#include "cdem/fem/block_solver.hpp"

namespace cdem::coupling {

struct BlockBoundary {
  std::vector<std::array<int, 2>> edge;  // solver node indices (i, j), in boundary order of the loops
  std::vector<int> prev, next;           // the edge ending at i / starting at j (-1 if none)
  std::vector<int> vertex;               // boundary nodes, increasing
  std::vector<double> tributary;         // per vertex: half the reference lengths of its boundary edges
  double shortest_edge = 0;              // reference length
};

BlockBoundary block_boundary(const BlockSolver& b, int block);

}  // namespace cdem::coupling
