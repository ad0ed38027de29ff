// The PCMM element system (METHOD.md 3 and 4): the paper's clusters, each creation condition,
// and the superposition count N.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "cdem/pcmm/contacts.hpp"
#include "cdem/pcmm/elements.hpp"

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

// METHOD.md 4: three mutually touching particles store T123, T231, T312 (3 elements, N = 3).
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

// METHOD.md 3 "Subtlety": a corner particle whose two neighbours are 270 degrees apart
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
