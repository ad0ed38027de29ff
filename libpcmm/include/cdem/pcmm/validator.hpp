#pragma once
// An exact check of a PCMM element system (docs/method.md 3 and 4, the Open points on N and the cover),
// computed with CGAL: orientation of every element, the coverage identity sum_e S_e / N_e = area of
// the element system, the cover sum_e 1/N_e at every point of the element system, and a comparison
// of the elements with the regular (weighted Delaunay) triangulation of the particles. It is a
// diagnostic, run on the initial and the final element system (about a second for 10^4 elements),
// never per step.
#include <array>
#include <vector>

namespace cdem::pcmm {

struct ValidationReport {
  int elements = 0;  // keys.size()

  // Orientation of (host, b, c) at the current positions, by CGAL's exact predicate: inverted =
  // clockwise (an element turned inside out), degenerate = collinear (zero area; such elements
  // cover nothing and take no part in the overlay below).
  int inverted = 0, degenerate = 0;

  // sum over elements of S_e / N_e, with S_e the unsigned triangle area: the element system's area
  // as the solver's masses and forces count it (docs/method.md 4, P5).
  double weighted_area = 0;
  // The area of the union of all element triangles (the region the element system really covers),
  // from the arrangement of all element edges: the total area of its faces with cover > 0.
  double union_area = 0;
  // |weighted_area - union_area| / union_area (0 when union_area is 0): the coverage identity, 0
  // when N counts the superposition right on average.
  double coverage_identity_error = 0;

  // The cover of a point: the sum of 1/N_e over the elements whose triangle holds it (ideally 1
  // everywhere). It is constant on each face of the arrangement (overlay) of all element edges, and
  // is evaluated exactly there: an interior point of each bounded face, exact point-in-triangle
  // tests, then cover = sum over distinct weights w of count_w x w (so a fan of k copies of 1/k is
  // 1 to the last bit). Over the faces inside the union (cover > 0): the minimum, the maximum, the area-weighted
  // mean (= weighted_area / union_area up to rounding), and the fraction of the union's area where
  // |cover - 1| > 1e-9. Holes in the element system (cover 0) are not part of the union and count
  // in none of these. All five (with the RMS deviation below) are 0 when there are no non-degenerate elements.
  double cover_min = 0, cover_max = 0;
  double cover_mean = 0;
  double cover_area_off = 0;
  // The area-weighted root mean square of (cover - 1) over the union: how far from even the cover
  // is, as one number.
  double cover_rms_deviation = 0;

  // CGAL's regular triangulation of all particle centres, weights r^2 (the weighted Delaunay /
  // power-diagram dual), restricted to its finite faces whose three edges are all contact pairs
  // (d < r_i + r_j + delta, the exact test P1 of contacts.hpp); hidden particles are in no face.
  int regular_faces = 0;
  // Of those faces, the ones that appear among the elements (as a set of three particles).
  int regular_faces_matched = 0;
  // Distinct element particle sets (copies of one triangle count once) that are not such faces: for
  // 3-clusters 0; a 4-cluster adds the two triangles of the other diagonal, a 5-cluster the 7
  // triangles that are not the regular triangulation's 3, and so on. Note: where 4 or more centres
  // are co-circular in the power metric (a square lattice of equal discs) the regular triangulation
  // is not unique; CGAL then keeps whichever diagonal its insertion order produced (it flips only on
  // a strict power test), so only counts that do not depend on that choice are meaningful.
  int elements_not_regular = 0;
};

// x: 2 coordinates per particle (current positions), r: radii, keys: the elements as (host, b, c)
// particle triples (ElementSystem::keys(), counter-clockwise when valid), n: N of each element
// (ElementSystem::n()), delta: the contact search tolerance. Throws std::invalid_argument when the
// sizes disagree, a key names a particle out of range, or an N is below 1.
ValidationReport validate_elements(const std::vector<double>& x, const std::vector<double>& r,
                                   const std::vector<std::array<int, 3>>& keys, const std::vector<int>& n,
                                   double delta);
// The same with each element's weight 1/N_e given directly (cover.hpp: the even-cover weights are
// not reciprocals of integers). Throws std::invalid_argument for a weight outside (0, 1].
ValidationReport validate_elements(const std::vector<double>& x, const std::vector<double>& r,
                                   const std::vector<std::array<int, 3>>& keys, const std::vector<double>& w,
                                   double delta);

}  // namespace cdem::pcmm
