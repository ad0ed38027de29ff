// The PCMM element system (docs/method.md 3 and 4): the paper's clusters, each creation condition,
// and the superposition count N.
#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <numbers>
#include <vector>

#include "cdem/pcmm/contacts.hpp"
#include "cdem/pcmm/elements.hpp"
#include "cdem/pcmm/packing.hpp"

using namespace cdem::pcmm;

namespace {

struct Cloud {
  std::vector<double> x, r;
  CandidateList cand;
  ContactLists contacts, touching;
  ElementSystem elems;
  ElementRules rules;

  void add(double px, double py, double pr) {
    x.insert(x.end(), {px, py});
    r.push_back(pr);
  }
  void update(bool full = true) {
    cand.build(x, r, rules.delta, 0.1);
    build_touching_lists(cand, x, r, rules.delta, touching);
    build_contact_lists(cand, x, r, rules.delta, contacts);
    elems.update(x, r, contacts, touching, rules, full);
  }
};

// n particles on a circle of radius rho, each of radius `radius`.
Cloud ring(int n, double rho, double radius, double delta) {
  Cloud c;
  c.rules.delta = delta;
  for (int i = 0; i < n; ++i) {
    const double a = 2 * std::numbers::pi * i / n;
    c.add(rho * std::cos(a), rho * std::sin(a), radius);
  }
  return c;
}

}  // namespace

// docs/method.md 4: three mutually touching particles store T123, T231, T312 (3 elements, N = 3).
TEST(PcmmElements, ThreeParticleClusterGivesThreeElements) {
  Cloud c = ring(3, 1.0 / std::sqrt(3.0), 0.5, 0.01);  // side 1, touching
  c.update();
  ASSERT_EQ(c.elems.size(), 3);
  for (int e = 0; e < 3; ++e) EXPECT_EQ(c.elems.n()[e], 3);
  for (int host = 0; host < 3; ++host) EXPECT_EQ(c.elems.keys()[host][0], host);  // one in each list
}

// Four mutually touching particles (a square whose diagonals touch too): 8 elements, each
// particle's two tiling the square, N = 4.
TEST(PcmmElements, FourParticleClusterGivesEightElements) {
  Cloud c = ring(4, std::sqrt(0.5), 0.5, 0.5);  // side 1; diagonal 1.414 < 0.5 + 0.5 + 0.5
  c.update();
  ASSERT_EQ(c.elems.size(), 8);
  for (int e = 0; e < 8; ++e) EXPECT_EQ(c.elems.n()[e], 4);
}

// Five mutually touching particles (a regular pentagon, delta wide enough for the diagonals):
// 15 elements, N = 5.
TEST(PcmmElements, FiveParticleClusterGivesFifteenElements) {
  const double side = 1.0, rho = side / (2 * std::sin(std::numbers::pi / 5));
  Cloud c = ring(5, rho, 0.5, 0.7);  // diagonal 1.618 < 1 + 0.7
  c.update();
  ASSERT_EQ(c.elems.size(), 15);
  for (int e = 0; e < 15; ++e) EXPECT_EQ(c.elems.n()[e], 5);
}

// The element system finds N host by host from masks over the host's touching row, and calls
// clique_size for N >= 5, so clique_size cannot be the reference. The reference here is brute
// force: the particles touching all of a, b and c, found over every particle with the pair test
// `touching` (contacts.hpp), and every subset of them tried for the largest that touch pairwise;
// N = 3 + its size. A random packing with a wide delta gives N from 3 to beyond 5, so both the
// masks' answers (N = 3, 4) and clique_size's (N >= 5) are compared.
TEST(PcmmElements, EveryNIsTheLargestCliqueOfItsTriangleByBruteForce) {
  Cloud c;
  c.rules.delta = 0.1;
  for (const Disc& d : random_packing(0, 0, 2, 2, 0.04, 0.06, 7)) c.add(d.x, d.y, d.r);
  c.update();
  ASSERT_GT(c.elems.size(), 1000);
  const int np = static_cast<int>(c.r.size());
  auto touch = [&](int i, int j) { return touching(c.x.data(), c.r.data(), i, j, c.rules.delta); };
  int small = 0, large = 0, largest = 0;
  for (int e = 0; e < c.elems.size(); ++e) {
    const auto& k = c.elems.keys()[e];
    std::vector<int> common;
    for (int j = 0; j < np; ++j)
      if (j != k[0] && j != k[1] && j != k[2] && touch(j, k[0]) && touch(j, k[1]) && touch(j, k[2]))
        common.push_back(j);
    ASSERT_LT(common.size(), 20u) << "element " << e;  // 2^20 subsets at most
    int best = 0;
    for (std::uint32_t set = 1; set < (1u << common.size()); ++set) {
      const int size = std::popcount(set);
      if (size <= best) continue;
      bool clique = true;
      for (std::size_t i = 0; i < common.size() && clique; ++i)
        for (std::size_t j = i + 1; j < common.size() && clique; ++j)
          if ((set >> i & 1) && (set >> j & 1)) clique = touch(common[i], common[j]);
      if (clique) best = size;
    }
    const int n = 3 + best;
    ASSERT_EQ(c.elems.n()[e], n) << "element " << e;
    small += n <= 4, large += n >= 5, largest = std::max(largest, n);
  }
  RecordProperty("largest_n", largest);
  EXPECT_GT(small, 0);
  EXPECT_GT(large, 0);
}

namespace {
// A host at the origin and two neighbours at angles 0 and `apex_deg` and distance d: the triangle's
// angle at the host is apex_deg.
Cloud wedge(double apex_deg, double d, double radius, double delta) {
  Cloud c;
  c.rules.delta = delta;
  const double a = apex_deg * std::numbers::pi / 180;
  c.add(0, 0, radius);
  c.add(d, 0, radius);
  c.add(d * std::cos(a), d * std::sin(a), radius);
  return c;
}
}  // namespace

// P2: an interior angle of 29 degrees is rejected, 31 accepted. The angle is at a base vertex (an
// isosceles triangle with a 122-degree apex has 29-degree base angles), because at the host the
// 30-degree pruning of the contact list would already drop a neighbour 29 degrees away.
TEST(PcmmElements, AngleConditionRejects29And151Degrees) {
  // apex 122 -> base angles 29: rejected. apex 118 -> base angles 31: accepted.
  Cloud bad = wedge(122, 1.0, 0.5, 1.0), good = wedge(118, 1.0, 0.5, 1.0);
  bad.update();
  good.update();
  EXPECT_EQ(bad.elems.size(), 0);
  EXPECT_GT(good.elems.size(), 0);
  // 151 degrees: rejected. With a 30-degree minimum any angle of 150 or more is already excluded
  // (the other two sum to 30 or less), so the maximum is tested alone by lowering the minimum to 10:
  // apex 151 (base 14.5) rejected, apex 149 (base 15.5) accepted.
  Cloud obtuse = wedge(151, 1.0, 0.5, 1.0), fine = wedge(149, 1.0, 0.5, 1.0);
  EXPECT_FALSE(element_conditions_hold(obtuse.x.data(), obtuse.r.data(), 0, 1, 2, obtuse.rules));
  obtuse.rules.min_angle_deg = fine.rules.min_angle_deg = 10;
  EXPECT_FALSE(element_conditions_hold(obtuse.x.data(), obtuse.r.data(), 0, 1, 2, obtuse.rules));
  EXPECT_TRUE(element_conditions_hold(fine.x.data(), fine.r.data(), 0, 1, 2, fine.rules));
}

// P3: an edge shorter than 0.5 x the mean radius is rejected.
TEST(PcmmElements, ShortEdgeIsRejected) {
  Cloud c;
  c.rules.delta = 0.1;
  c.add(0, 0, 1.0);
  c.add(0.45, 0, 1.0);  // 0.45 < 0.5 x 1.0
  c.add(0.2, 0.8, 1.0);
  EXPECT_FALSE(element_conditions_hold(c.x.data(), c.r.data(), 0, 1, 2, c.rules));
  c.x[2] = 0.55;  // 0.55 > 0.5: now fine (the other edges are long and the angles in range)
  c.x[4] = 0.275, c.x[5] = 0.7;
  EXPECT_TRUE(element_conditions_hold(c.x.data(), c.r.data(), 0, 1, 2, c.rules));
}

// P1: a pair that does not touch (beyond R_i + R_j + delta) gives no element.
TEST(PcmmElements, NonTouchingPairIsRejected) {
  Cloud c = wedge(60, 1.0, 0.5, 0.0);  // equilateral, exactly touching: d = R_i + R_j is not < it
  c.update();
  EXPECT_EQ(c.elems.size(), 0);
  c.rules.delta = 1e-9;  // now d < R_i + R_j + delta
  c.update();
  EXPECT_EQ(c.elems.size(), 3);
}

// docs/method.md 3 "Subtlety": a corner particle whose two neighbours are 270 degrees apart
// counter-clockwise (90 degrees the other way) makes the element only on the 90-degree side.
TEST(PcmmElements, GapOfHalfTurnOrMoreSpansNoTriangle) {
  Cloud c;
  c.rules.delta = 0.5;
  c.add(0, 0, 0.5);
  c.add(1, 0, 0.5);
  c.add(0, 1, 0.5);
  EXPECT_TRUE(gap_below_180(c.x.data(), 0, 1, 2));
  EXPECT_FALSE(gap_below_180(c.x.data(), 0, 2, 1));
  c.update();
  for (const auto& k : c.elems.keys()) EXPECT_TRUE(gap_below_180(c.x.data(), k[0], k[1], k[2]));
  EXPECT_EQ(c.elems.size(), 3);  // one per host, all counter-clockwise
}

namespace {
// The orientation determinant as the builder once computed it: differences from the host, then
// two rounded products. `volatile` keeps each product rounded (no fused multiply-add).
int naive_orientation(const std::vector<double>& x, int a, int b, int c) {
  volatile double abx = x[2 * b] - x[2 * a], aby = x[2 * b + 1] - x[2 * a + 1];
  volatile double acx = x[2 * c] - x[2 * a], acy = x[2 * c + 1] - x[2 * a + 1];
  volatile double p = abx * acy, q = aby * acx;
  return (p > q) - (p < q);
}
}  // namespace

// docs/method.md 3 "Subtlety", decided exactly (CGAL's filtered orientation). Three points on the
// line y = 3x, with x chosen so that 3x is a double (checked: fma(3, x, -y) is 0 only when
// y = 3x exactly): host a between b and c, so both gaps at a are exactly 180 degrees and neither
// spans a triangle. Rounding the host-relative differences makes the naive determinant claim one
// of the two gaps is below 180 (a zero-area "element" on a straight row of particles).
TEST(PcmmElements, ExactHalfTurnOnCollinearPointsIsNotBelow180) {
  const double xs[3] = {0x1.cedaa715b05a8p-2, -0x1.872b04933e8f8p+1, 0x1.03f304558a530p+4};  // a, b, c
  std::vector<double> x;
  for (double v : xs) {
    x.insert(x.end(), {v, 3 * v});
    ASSERT_EQ(std::fma(3.0, v, -3 * v), 0.0);  // y = 3x exactly: the three points are collinear
  }
  EXPECT_FALSE(gap_below_180(x.data(), 0, 1, 2));
  EXPECT_FALSE(gap_below_180(x.data(), 0, 2, 1));
  EXPECT_EQ(naive_orientation(x, 0, 1, 2), 1);  // the naive test would take this gap for < 180
}

// Near-degenerate (Kettner et al.'s classroom example): p is 9 units in the last place above the
// line through q = (12, 12) and r = (24, 24), so (p, q, r) is exactly counter-clockwise, by
// 108 x 2^-53 in the determinant. The exact test says so for each rotation, as every copy of a
// triangle must agree on it; the naive one calls the rotation (r, p, q) collinear.
TEST(PcmmElements, OrientationIsTheSameForEveryRotationOfATriangle) {
  const std::vector<double> x = {0.5, 0.5 + 9 * 0x1p-53, 12, 12, 24, 24};  // p, q, r
  EXPECT_TRUE(gap_below_180(x.data(), 0, 1, 2));
  EXPECT_TRUE(gap_below_180(x.data(), 1, 2, 0));
  EXPECT_TRUE(gap_below_180(x.data(), 2, 0, 1));
  EXPECT_FALSE(gap_below_180(x.data(), 0, 2, 1));
  EXPECT_EQ(naive_orientation(x, 0, 1, 2), 1);
  EXPECT_EQ(naive_orientation(x, 2, 0, 1), 0);  // where floating point fails
}

// The conditions P1-P3 are one triangle's, whichever copy asks: (a, b, c), (b, c, a) and
// (c, a, b) get the same answer even on a threshold. Radii 0.1, 0.2 and 0.3 have a mean that
// depends on the order of the sum ((0.1 + 0.2) + 0.3 != (0.2 + 0.3) + 0.1 in doubles), and edge
// 0-1 is cut so that its squared length lies between the two P3 limits that the two orders give:
// summed from each host, the copies would disagree about P3.
TEST(PcmmElements, ConditionsDoNotDependOnTheHost) {
  ASSERT_NE((0.1 + 0.2) + 0.3, (0.2 + 0.3) + 0.1);
  Cloud c;
  c.rules.delta = 1.0;
  const double L = 0x1.999999999999ap-4;  // about 0.1; L^2 is between the two limits
  c.add(0, 0, 0.1);
  c.add(L, 0, 0.2);
  c.add(L / 2, 0.12, 0.3);  // angles 67, 67 and 45 degrees: only P3 is in question
  const auto limit2 = [](double sum) { const double l = 0.5 * sum / 3; return l * l; };
  ASSERT_GT(L * L, std::min(limit2((0.1 + 0.2) + 0.3), limit2((0.2 + 0.3) + 0.1)));
  ASSERT_LT(L * L, std::max(limit2((0.1 + 0.2) + 0.3), limit2((0.2 + 0.3) + 0.1)));
  const bool h = element_conditions_hold(c.x.data(), c.r.data(), 0, 1, 2, c.rules);
  EXPECT_EQ(element_conditions_hold(c.x.data(), c.r.data(), 1, 2, 0, c.rules), h);
  EXPECT_EQ(element_conditions_hold(c.x.data(), c.r.data(), 2, 0, 1, c.rules), h);
}

// An element whose triangle turned over keeps its angles, so only the counter-clockwise test
// (done eight triangles at a time with CGAL's static filter, CGAL's exact predicate where the
// filter is unsure) deletes it. A 12 x 12 lattice is mirrored (x -> -x) in one step: every
// triangle turns over, none may survive, and the system rebuilt on the new lists must be the one
// a new system builds from scratch there.
TEST(PcmmElements, ElementsThatTurnOverAreDeleted) {
  Cloud c;
  c.rules.delta = 0.05;
  for (const Disc& d : regular_packing(0.05, 0.05, 12, 12, 0.05)) c.add(d.x, d.y, d.r);
  c.update(false);
  const auto before = c.elems.keys();
  ASSERT_GT(before.size(), 500u);
  for (std::size_t i = 0; i < c.r.size(); ++i) c.x[2 * i] = -c.x[2 * i];
  c.update(false);
  for (const auto& k : c.elems.keys()) {
    EXPECT_TRUE(gap_below_180(c.x.data(), k[0], k[1], k[2]));
    EXPECT_FALSE(std::binary_search(before.begin(), before.end(), k));
  }
  Cloud fresh;
  fresh.rules = c.rules;
  fresh.x = c.x, fresh.r = c.r;
  fresh.update(true);
  EXPECT_EQ(c.elems.keys(), fresh.elems.keys());
  EXPECT_EQ(c.elems.n(), fresh.elems.n());
}
