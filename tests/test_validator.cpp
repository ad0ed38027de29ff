// The exact element-system check (validator.hpp) on hand-built element systems: the paper's 3-,
// 4- and 5-clusters (docs/method.md 4), a wrong N, an incomplete fan, inverted and degenerate
// elements, holes, and the comparison with CGAL's regular triangulation on lattices.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <vector>

#include "cdem/pcmm/validator.hpp"

using namespace cdem::pcmm;

namespace {

using Key = std::array<int, 3>;

struct Sys {
  std::vector<double> x, r;
  std::vector<Key> keys;
  std::vector<int> n;

  int add(double px, double py, double pr) {
    x.insert(x.end(), {px, py});
    r.push_back(pr);
    return static_cast<int>(r.size()) - 1;
  }
  void element(int a, int b, int c, int N) {
    keys.push_back({a, b, c});
    n.push_back(N);
  }
  // Three mutually touching particles, counter-clockwise: T123, T231, T312.
  void cluster3(int a, int b, int c, int N = 3) {
    element(a, b, c, N);
    element(b, c, a, N);
    element(c, a, b, N);
  }
  // Four particles of a convex quadrilateral, counter-clockwise: each particle's two elements
  // tile it (the brief's keys for 0, 1, 2, 3).
  void cluster4(int p0, int p1, int p2, int p3, int N = 4) {
    const int p[4] = {p0, p1, p2, p3};
    for (int h = 0; h < 4; ++h) {
      element(p[h], p[(h + 1) % 4], p[(h + 2) % 4], N);
      element(p[h], p[(h + 2) % 4], p[(h + 3) % 4], N);
    }
  }
  ValidationReport check(double delta) const { return validate_elements(x, r, keys, n, delta); }
};

// The unit-radius square 0 (0,0), 1 (2,0), 2 (2,2), 3 (0,2): touching sides, and the diagonals
// (2.83) are contacts for delta = 1.
Sys square() {
  Sys s;
  s.add(0, 0, 1);
  s.add(2, 0, 1);
  s.add(2, 2, 1);
  s.add(0, 2, 1);
  return s;
}

void expect_exact_cover_one(const ValidationReport& v) {
  EXPECT_EQ(v.cover_min, 1.0);
  EXPECT_EQ(v.cover_max, 1.0);
  EXPECT_NEAR(v.cover_mean, 1.0, 1e-14);
  EXPECT_EQ(v.cover_area_off, 0.0);
}

}  // namespace

TEST(Validator, ThreeClusterCoversOnceExactly) {
  Sys s;
  s.add(0, 0, 1);
  s.add(2, 0, 1);
  s.add(1, 2, 1);  // sides 2, 2.236, 2.236: contacts for delta = 0.5
  s.cluster3(0, 1, 2);
  const ValidationReport v = s.check(0.5);
  EXPECT_EQ(v.elements, 3);
  EXPECT_EQ(v.inverted, 0);
  EXPECT_EQ(v.degenerate, 0);
  EXPECT_EQ(v.weighted_area, 2.0);
  EXPECT_EQ(v.union_area, 2.0);
  EXPECT_EQ(v.coverage_identity_error, 0.0);
  expect_exact_cover_one(v);
  EXPECT_EQ(v.regular_faces, 1);
  EXPECT_EQ(v.regular_faces_matched, 1);
  EXPECT_EQ(v.elements_not_regular, 0);
}

// The regular triangulation of the square picks one diagonal (the 4 centres are co-circular);
// whichever it is, its 2 faces are elements and the other diagonal's 2 triangles are not faces.
TEST(Validator, FourClusterSquareCoversOnce) {
  Sys s = square();
  s.cluster4(0, 1, 2, 3);
  ASSERT_EQ(s.keys.size(), 8u);
  const ValidationReport v = s.check(1.0);
  EXPECT_EQ(v.inverted, 0);
  EXPECT_EQ(v.union_area, 4.0);
  EXPECT_EQ(v.weighted_area, 4.0);
  EXPECT_EQ(v.coverage_identity_error, 0.0);
  expect_exact_cover_one(v);
  EXPECT_EQ(v.regular_faces, 2);
  EXPECT_EQ(v.regular_faces_matched, 2);
  EXPECT_EQ(v.elements_not_regular, 2);
}

TEST(Validator, WrongNShowsInCoverAndIdentity) {
  Sys s = square();
  s.cluster4(0, 1, 2, 3, /*N=*/3);
  const ValidationReport v = s.check(1.0);
  EXPECT_DOUBLE_EQ(v.cover_min, 4.0 / 3.0);
  EXPECT_DOUBLE_EQ(v.cover_max, 4.0 / 3.0);
  EXPECT_DOUBLE_EQ(v.cover_mean, 4.0 / 3.0);
  EXPECT_EQ(v.cover_area_off, 1.0);
  EXPECT_EQ(v.union_area, 4.0);
  EXPECT_NEAR(v.coverage_identity_error, 1.0 / 3.0, 1e-15);
}

// Drop (0, 1, 2): the triangle 0-1-2 (half the square) keeps one copy of itself and two of the
// other diagonal's triangles, cover 3/4; the other half keeps 1.
TEST(Validator, IncompleteFanLeavesThreeQuarterCover) {
  Sys s = square();
  s.cluster4(0, 1, 2, 3);
  s.keys.erase(s.keys.begin());
  s.n.erase(s.n.begin());
  const ValidationReport v = s.check(1.0);
  EXPECT_EQ(v.cover_min, 0.75);
  EXPECT_EQ(v.cover_max, 1.0);
  EXPECT_DOUBLE_EQ(v.cover_mean, 0.875);
  EXPECT_DOUBLE_EQ(v.cover_area_off, 0.5);
  EXPECT_EQ(v.union_area, 4.0);
  EXPECT_EQ(v.weighted_area, 3.5);
  EXPECT_DOUBLE_EQ(v.coverage_identity_error, 0.125);
  EXPECT_EQ(v.regular_faces_matched, 2);  // (0,1,2) is still held by host 2
}

TEST(Validator, ClockwiseElementIsInverted) {
  Sys s;
  s.add(0, 0, 1);
  s.add(2, 0, 1);
  s.add(1, 2, 1);
  s.element(0, 1, 2, 3);
  s.element(1, 0, 2, 3);  // clockwise copy
  s.element(2, 0, 1, 3);
  const ValidationReport v = s.check(0.5);
  EXPECT_EQ(v.inverted, 1);
  EXPECT_EQ(v.degenerate, 0);
  // The cover and the areas are unsigned: the inverted copy still covers its triangle.
  expect_exact_cover_one(v);
  EXPECT_EQ(v.union_area, 2.0);
  EXPECT_EQ(v.coverage_identity_error, 0.0);
}

TEST(Validator, CollinearElementIsDegenerateAndCoversNothing) {
  Sys s;
  s.add(0, 0, 1);
  s.add(1, 0, 1);
  s.add(2, 0, 1);
  s.add(1, 1.5, 1);
  s.element(0, 1, 2, 1);  // collinear
  s.element(0, 2, 3, 1);
  const ValidationReport v = s.check(0.5);
  EXPECT_EQ(v.degenerate, 1);
  EXPECT_EQ(v.inverted, 0);
  EXPECT_EQ(v.union_area, 1.5);
  EXPECT_EQ(v.weighted_area, 1.5);
  expect_exact_cover_one(v);
}

TEST(Validator, NothingToCover) {
  Sys s;
  s.add(0, 0, 1);
  s.add(1, 0, 1);
  s.add(2, 0, 1);
  s.element(0, 1, 2, 3);
  const ValidationReport v = s.check(0.5);
  EXPECT_EQ(v.elements, 1);
  EXPECT_EQ(v.degenerate, 1);
  EXPECT_EQ(v.union_area, 0.0);
  EXPECT_EQ(v.coverage_identity_error, 0.0);
  EXPECT_EQ(v.cover_min, 0.0);
  EXPECT_EQ(v.cover_max, 0.0);
  EXPECT_EQ(v.regular_faces, 0);  // collinear centres: the triangulation has no faces
  const ValidationReport empty = validate_elements({}, {}, {}, std::vector<int>{}, 0.1);
  EXPECT_EQ(empty.elements, 0);
  EXPECT_EQ(empty.union_area, 0.0);
}

// Eight triangles tiling a square annulus: the hole (cover 0) is not part of the union.
TEST(Validator, HoleIsNotInTheUnion) {
  Sys s;
  const int o0 = s.add(0, 0, 1), o1 = s.add(6, 0, 1), o2 = s.add(6, 6, 1), o3 = s.add(0, 6, 1);
  const int i0 = s.add(2, 2, 1), i1 = s.add(4, 2, 1), i2 = s.add(4, 4, 1), i3 = s.add(2, 4, 1);
  s.element(o0, o1, i1, 1);
  s.element(o0, i1, i0, 1);
  s.element(o1, o2, i2, 1);
  s.element(o1, i2, i1, 1);
  s.element(o2, o3, i3, 1);
  s.element(o2, i3, i2, 1);
  s.element(o3, o0, i0, 1);
  s.element(o3, i0, i3, 1);
  const ValidationReport v = s.check(0.1);
  EXPECT_EQ(v.inverted, 0);
  EXPECT_EQ(v.union_area, 32.0);
  EXPECT_EQ(v.weighted_area, 32.0);
  expect_exact_cover_one(v);
}

// A small triangle strictly inside a big one: the big triangle minus the small one is a face with
// a hole (an inner boundary), cover 1; the small triangle has cover 2.
TEST(Validator, NestedTriangleGivesFaceWithInnerBoundary) {
  Sys s;
  s.add(0, 0, 1);
  s.add(10, 0, 1);
  s.add(0, 10, 1);
  s.add(1, 1, 0.1);
  s.add(2, 1, 0.1);
  s.add(1, 2, 0.1);
  s.element(0, 1, 2, 1);
  s.element(3, 4, 5, 1);
  const ValidationReport v = s.check(0.1);
  EXPECT_EQ(v.union_area, 50.0);
  EXPECT_EQ(v.weighted_area, 50.5);
  EXPECT_EQ(v.cover_min, 1.0);
  EXPECT_EQ(v.cover_max, 2.0);
  EXPECT_DOUBLE_EQ(v.cover_area_off, 0.5 / 50.0);
  EXPECT_DOUBLE_EQ(v.coverage_identity_error, 0.01);
}

// A regular pentagon: 15 elements, N = 5, every point covered by the 5 fans once. Any
// triangulation of it has 3 triangles; the 10 triangles of the 5 particles are all elements.
TEST(Validator, FiveClusterCoversOnce) {
  Sys s;
  const double rho = 1.0 / (2 * std::sin(std::numbers::pi / 5));  // side 1
  for (int i = 0; i < 5; ++i) {
    const double a = 2 * std::numbers::pi * i / 5;
    s.add(rho * std::cos(a), rho * std::sin(a), 0.5);
  }
  for (int h = 0; h < 5; ++h)
    for (int k = 1; k <= 3; ++k) s.element(h, (h + k) % 5, (h + k + 1) % 5, 5);
  const ValidationReport v = s.check(0.7);  // diagonal 1.618 < 0.5 + 0.5 + 0.7
  EXPECT_EQ(v.elements, 15);
  expect_exact_cover_one(v);
  EXPECT_NEAR(v.coverage_identity_error, 0, 1e-14);
  EXPECT_EQ(v.regular_faces, 3);
  EXPECT_EQ(v.regular_faces_matched, 3);
  EXPECT_EQ(v.elements_not_regular, 7);
}

// Staggered rows of touching unit discs (a hexagonal lattice, unique weighted Delaunay): every
// lattice triangle is a 3-cluster, a regular face and an element; the hull's long edges (3.46)
// are not contacts, so the hull's slivers are not counted.
TEST(Validator, HexagonalLatticeMatchesRegularTriangulation) {
  const int nx = 6, ny = 5;
  Sys s;
  std::vector<std::vector<int>> row(ny);
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < (j % 2 ? nx - 1 : nx); ++i) row[j].push_back(s.add((j % 2) + 2.0 * i, j * std::sqrt(3.0), 1));
  int triangles = 0;
  for (int j = 0; j + 1 < ny; ++j) {
    const auto& lo = row[j];
    const auto& hi = row[j + 1];
    const bool lo_long = lo.size() > hi.size();
    // Between a long row L (nx) and a short one S (nx - 1) offset by +1: up/down triangles.
    const auto& L = lo_long ? lo : hi;
    const auto& S = lo_long ? hi : lo;
    for (std::size_t i = 0; i < S.size(); ++i) {
      // L[i], L[i+1], S[i]: counter-clockwise when S is above L.
      if (lo_long) {
        s.cluster3(L[i], L[i + 1], S[i]);
        if (i + 1 < S.size()) s.cluster3(S[i], L[i + 1], S[i + 1]);
      } else {
        s.cluster3(L[i], S[i], L[i + 1]);
        if (i + 1 < S.size()) s.cluster3(S[i], S[i + 1], L[i + 1]);
      }
      triangles += (i + 1 < S.size()) ? 2 : 1;
    }
  }
  ASSERT_EQ(triangles, (ny - 1) * (2 * nx - 3));
  const ValidationReport v = s.check(0.1);
  EXPECT_EQ(v.inverted, 0);
  EXPECT_EQ(v.degenerate, 0);
  expect_exact_cover_one(v);
  EXPECT_NEAR(v.union_area, triangles * std::sqrt(3.0), 1e-12);
  EXPECT_NEAR(v.coverage_identity_error, 0, 1e-14);
  EXPECT_EQ(v.regular_faces, triangles);
  EXPECT_EQ(v.regular_faces_matched, triangles);
  EXPECT_EQ(v.elements_not_regular, 0);
}

// A 3 x 3 square lattice of touching unit discs, delta = R: every cell is a 4-cluster. The
// weighted Delaunay triangulation is degenerate (each cell's 4 centres are co-circular) and CGAL
// keeps one diagonal per cell, whichever its insertion order gave; so test only what does not
// depend on the choice: 2 regular faces per cell, all elements, and 2 element triangles per cell
// (the other diagonal's) that are not regular faces.
TEST(Validator, SquareLatticeRegularComparisonIsChoiceFree) {
  Sys s;
  int id[3][3];
  for (int j = 0; j < 3; ++j)
    for (int i = 0; i < 3; ++i) id[j][i] = s.add(2.0 * i, 2.0 * j, 1);
  for (int j = 0; j < 2; ++j)
    for (int i = 0; i < 2; ++i) s.cluster4(id[j][i], id[j][i + 1], id[j + 1][i + 1], id[j + 1][i]);
  const ValidationReport v = s.check(1.0);
  EXPECT_EQ(v.elements, 32);
  EXPECT_EQ(v.union_area, 16.0);
  EXPECT_EQ(v.coverage_identity_error, 0.0);
  expect_exact_cover_one(v);
  EXPECT_EQ(v.regular_faces, 8);
  EXPECT_EQ(v.regular_faces_matched, 8);
  EXPECT_EQ(v.elements_not_regular, 8);
}

TEST(Validator, BadInputThrows) {
  Sys s = square();
  s.cluster4(0, 1, 2, 3);
  EXPECT_THROW(validate_elements(s.x, s.r, s.keys, std::vector<int>(7, 4), 1.0), std::invalid_argument);
  std::vector<int> n0 = s.n;
  n0[3] = 0;
  EXPECT_THROW(validate_elements(s.x, s.r, s.keys, n0, 1.0), std::invalid_argument);
  std::vector<Key> k = s.keys;
  k[0][1] = 4;
  EXPECT_THROW(validate_elements(s.x, s.r, k, s.n, 1.0), std::invalid_argument);
  std::vector<double> x = s.x;
  x.pop_back();
  EXPECT_THROW(validate_elements(x, s.r, s.keys, s.n, 1.0), std::invalid_argument);
}
