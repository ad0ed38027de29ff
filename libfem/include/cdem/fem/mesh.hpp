#pragma once
// A block's triangle mesh: nodes as one interleaved coordinate array, elements as
// counter-clockwise index triples (docs/method.md 9).
#include <array>
#include <string>
#include <vector>

namespace cdem {

struct TriMesh {
  std::vector<double> xy;               // node coordinates: x0, y0, x1, y1, ...
  std::vector<std::array<int, 3>> tri;  // node indices, counter-clockwise

  int num_nodes() const { return static_cast<int>(xy.size() / 2); }
  int num_elements() const { return static_cast<int>(tri.size()); }
};

// Twice the signed area of element e (positive for counter-clockwise).
double twice_signed_area(const TriMesh& mesh, int e);

// Rejects node indices out of range and inverted or degenerate triangles
// (area <= rel_tol * h^2 where h is the longest edge), naming `source` and the element.
void check_mesh(const TriMesh& mesh, const std::string& source, double rel_tol = 1e-12);

// How a rectangle's cells are split into triangles.
enum class MeshPattern {
  regular,      // every square cell split by its rising diagonal
  alternating,  // diagonals alternate in a checkerboard, so the mesh has no preferred direction
  cross,        // staggered rows (hexagonal, "cross" in the paper): rows offset by half a spacing
};

// A rectangle [x0, x0+Lx] x [y0, y0+Ly] of nx by ny cells.
// For `cross`, nx is the number of nodes in a full row minus one, spacing Lx/nx, and the
// row spacing is spacing*sqrt(3)/2; odd rows hold nx nodes offset by half a spacing, so
// the left and right sides zig-zag. ny is then the number of row gaps and the height is
// ny*spacing*sqrt(3)/2 (Ly is ignored).
TriMesh rectangle_mesh(double x0, double y0, double Lx, double Ly, int nx, int ny, MeshPattern pattern);

}  // namespace cdem
