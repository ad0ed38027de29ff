#pragma once
// The superposition weight of each element (docs/method.md 4): the factor 1/N_e by which its mass share
// (P5) and its corner forces (P14) are divided. The cover of a point is the sum of the weights of
// the elements that hold it; it should be 1 everywhere, so that the superposed system has the
// body's mass and stiffness once.
#include <array>
#include <vector>

namespace cdem::pcmm {

enum class CoverRule {
  // The paper's rule: N_e = the largest clique of mutually touching particles that holds e. Exact
  // on the lattices (cover 1 everywhere); on a random packing the cover runs from 0.25 to 1.25.
  clique,
  // A builder mode that evens the cover out: weights balanced so that the mean cover over every
  // element is 1 (see even_cover_weights).
  even,
};

// The even-cover weights. The mean cover over element e is
//   c_e = sum over the elements f that overlap e of w_f |e n f| / |e|   (f = e included),
// and the weights are balanced toward c_e = 1 for every element: starting from the paper's 1/N_e,
// `passes` times w_e <- min(1, w_e / c_e) (a Sinkhorn-like scaling; test_cover.cpp measures what
// it leaves). On the lattices 1/N_e is already balanced (every element's mean cover is 1), so the
// weights stay the paper's to round-off. The overlaps are exact triangle clippings, so a triangle
// that only touches another along an edge counts zero, whatever the rounding. The weights depend
// on the positions and the keys: the solver recomputes them when the element set changes.
// Parallel over elements, each result written by one thread: deterministic.
std::vector<double> even_cover_weights(const std::vector<double>& x, const std::vector<std::array<int, 3>>& keys,
                                       const std::vector<int>& n, int passes = 30);

// The paper's weights: 1/N of each element.
std::vector<double> clique_weights(const std::vector<int>& n);

}  // namespace cdem::pcmm
