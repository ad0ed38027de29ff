// Contacts between particles (docs/method.md 2): the bin-grid candidate lists against brute force, the
// rebuild rule, the exact touching lists, and the counter-clockwise 30-degree-pruned contact lists.
#include <gtest/gtest.h>
#include <omp.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include "cdem/pcmm/contacts.hpp"

using namespace cdem::pcmm;

namespace {

constexpr double kPi = 3.14159265358979323846;

struct Cloud {
  std::vector<double> x, r;
  void add(double px, double py, double pr) {
    x.push_back(px);
    x.push_back(py);
    r.push_back(pr);
  }
  int size() const { return static_cast<int>(r.size()); }
};

// Discs of mixed radii in a box, with discs on the box's edges and corners, a coincident pair,
// and a sparse handful `far` away (so most bins are empty; far away enough, the grid's cell count
// is capped and cells grow), the last of them a touching pair.
Cloud random_cloud(int n, double box, double rmin, double rmax, unsigned seed, double far = 100) {
  std::mt19937 gen(seed);
  std::uniform_real_distribution<double> u(0.0, box), ur(rmin, rmax);
  Cloud c;
  for (int i = 0; i < n; ++i) c.add(u(gen), u(gen), ur(gen));
  for (double px : {0.0, box})
    for (double py : {0.0, 0.5 * box, box}) c.add(px, py, ur(gen));
  c.add(0.3 * box, 0.3 * box, rmax);  // two discs at the same point
  c.add(0.3 * box, 0.3 * box, rmin);
  for (int k = 0; k < 6; ++k) c.add(-far + 0.37 * far * k, box + far - 0.11 * far * k, ur(gen));
  c.add(-far + 0.5 * rmin, box + far, rmin);  // touches the first far one
  return c;
}

Cloud square_lattice(int nx, int ny, double spacing, double radius, double x0 = 0, double y0 = 0) {
  Cloud c;
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) c.add(x0 + i * spacing, y0 + j * spacing, radius);
  return c;
}

// Rows of a triangular (hexagonal) packing of unit spacing: each particle's 6 nearest at 60 degrees.
Cloud hex_lattice(int nx, int ny, double radius) {
  Cloud c;
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) c.add(i + 0.5 * (j % 2), j * std::sqrt(3.0) / 2, radius);
  return c;
}

double angle_deg(const Cloud& c, int i, int j) {
  return std::atan2(c.x[2 * j + 1] - c.x[2 * i + 1], c.x[2 * j] - c.x[2 * i]) * 180 / kPi;
}

std::vector<int> row(const ContactLists& l, int i) {
  return {l.nbr.begin() + l.start[i], l.nbr.begin() + l.start[i + 1]};
}

ContactLists contacts(const Cloud& c, double delta, double skin = 0.1) {
  CandidateList cand;
  cand.build(c.x, c.r, delta, skin);
  ContactLists out;
  build_contact_lists(cand, c.x, c.r, delta, out);
  return out;
}

// The rule of docs/method.md 2 written the slow, obvious way: atan2 angles in degrees, sorted by
// (angle, index); while the smallest cyclic gap (first by list position on ties) is below 30
// degrees, drop the farther of its pair (higher index on equal distances).
std::vector<int> reference_contacts(const Cloud& c, int i, double delta) {
  struct E {
    double ang, d2;
    int id;
  };
  std::vector<E> e;
  for (int j = 0; j < c.size(); ++j) {
    if (j == i || !touching(c.x.data(), c.r.data(), i, j, delta)) continue;
    const double dx = c.x[2 * j] - c.x[2 * i], dy = c.x[2 * j + 1] - c.x[2 * i + 1];
    e.push_back({std::atan2(dy, dx) * 180 / kPi, dx * dx + dy * dy, j});
  }
  std::sort(e.begin(), e.end(), [](const E& a, const E& b) { return a.ang < b.ang || (a.ang == b.ang && a.id < b.id); });
  while (e.size() > 1) {
    const int k = static_cast<int>(e.size());
    int best = -1;
    double best_gap = 30;
    for (int q = 0; q < k; ++q) {
      const double g = q + 1 < k ? e[q + 1].ang - e[q].ang : e[0].ang + 360 - e[q].ang;
      if (g < best_gap) best_gap = g, best = q;
    }
    if (best < 0) break;
    const int a = best, b = (best + 1) % k;
    const int v = e[a].d2 != e[b].d2 ? (e[a].d2 > e[b].d2 ? a : b) : (e[a].id > e[b].id ? a : b);
    e.erase(e.begin() + v);
  }
  std::vector<int> ids;
  for (const E& q : e) ids.push_back(q.id);
  return ids;
}

void expect_candidates_match_brute_force(const Cloud& c, double delta, double skin) {
  CandidateList cand;
  cand.build(c.x, c.r, delta, skin);
  std::vector<int> bs, bi;
  brute_force_candidates(c.x, c.r, delta, skin, bs, bi);
  ASSERT_EQ(cand.start(), bs) << "skin " << skin;
  ASSERT_EQ(cand.index(), bi) << "skin " << skin;
  // The layout promised by the header: no self, strictly increasing, symmetric.
  const auto &s = cand.start(), &ix = cand.index();
  for (int i = 0; i < c.size(); ++i)
    for (int k = s[i]; k < s[i + 1]; ++k) {
      ASSERT_NE(ix[k], i);
      if (k > s[i]) {
        ASSERT_LT(ix[k - 1], ix[k]);
      }
      const int j = ix[k];
      ASSERT_TRUE(std::binary_search(ix.begin() + s[j], ix.begin() + s[j + 1], i)) << i << " " << j;
    }
}

}  // namespace

TEST(Contacts, BinGridCandidatesEqualBruteForceOnRandomCloud) {
  const Cloud c = random_cloud(3000, 60.0, 0.05, 0.6, 7);
  for (double skin : {0.0, 0.01, 0.25, 1.5}) expect_candidates_match_brute_force(c, 0.1, skin);
  // Very far apart: the cell count is capped, the box falls into a few large cells.
  for (double skin : {0.0, 0.25}) expect_candidates_match_brute_force(random_cloud(3000, 60.0, 0.05, 0.6, 8, 1e4), 0.1, skin);
  // Small discs in a big box: many cells, nearly all empty or holding one disc.
  for (double skin : {0.0, 0.05}) expect_candidates_match_brute_force(random_cloud(2000, 400.0, 0.02, 0.3, 9, 50), 0.0, skin);
  // Not vacuous: the cloud has many candidate pairs, including the coincident pair and the far pair.
  CandidateList cand;
  cand.build(c.x, c.r, 0.1, 0.25);
  EXPECT_GT(cand.index().size(), 5000u);
  const int far = c.size() - 1, coincident = 3000 + 6;
  EXPECT_EQ(cand.start()[far + 1] - cand.start()[far], 1);
  EXPECT_TRUE(std::binary_search(cand.index().begin() + cand.start()[coincident],
                                 cand.index().begin() + cand.start()[coincident + 1], coincident + 1));
}

TEST(Contacts, BinGridCandidatesEqualBruteForceOnSquareLattice) {
  // Spacing 1, R = 0.5: cutoffs 1.05 .. 2.05 never sit on a lattice distance (1, 1.414, 2, 2.236).
  const Cloud c = square_lattice(40, 30, 1.0, 0.5, -3.7, 2.1);
  for (double skin : {0.0, 0.3, 0.5, 1.0}) expect_candidates_match_brute_force(c, 0.05, skin);
  CandidateList cand;
  cand.build(c.x, c.r, 0.05, 0.5);  // cutoff 1.55: 8 neighbours inside
  const int interior = 15 * 40 + 20;
  EXPECT_EQ(cand.start()[interior + 1] - cand.start()[interior], 8);
}

TEST(Contacts, NeedsRebuildAfterMovingMoreThanHalfTheSkin) {
  Cloud c = square_lattice(20, 20, 1.0, 0.5);
  CandidateList cand;
  EXPECT_TRUE(cand.needs_rebuild(c.x));  // never built
  const double skin = 0.2;
  cand.build(c.x, c.r, 0.05, skin);
  EXPECT_EQ(cand.builds(), 1);
  EXPECT_FALSE(cand.needs_rebuild(c.x));
  // Every particle moves a little less than skin / 2, in varied directions.
  std::vector<double> moved = c.x;
  for (int i = 0; i < c.size(); ++i) {
    const double a = 0.37 * i;
    moved[2 * i] += 0.099 * std::cos(a), moved[2 * i + 1] += 0.099 * std::sin(a);
  }
  EXPECT_FALSE(cand.needs_rebuild(moved));
  // One particle goes just over skin / 2 (diagonally, so both components count).
  std::vector<double> one = c.x;
  const double d = 0.5 * skin * (1 + 1e-9) / std::sqrt(2.0);
  one[2 * 123] += d, one[2 * 123 + 1] -= d;
  EXPECT_TRUE(cand.needs_rebuild(one));
  // ...and just under does not.
  std::vector<double> under = c.x;
  const double e = 0.5 * skin * (1 - 1e-9) / std::sqrt(2.0);
  under[2 * 123] += e, under[2 * 123 + 1] -= e;
  EXPECT_FALSE(cand.needs_rebuild(under));
  // Rebuilding at the new positions resets the reference.
  cand.build(one, c.r, 0.05, skin);
  EXPECT_EQ(cand.builds(), 2);
  EXPECT_FALSE(cand.needs_rebuild(one));
  EXPECT_TRUE(cand.needs_rebuild(c.x));  // going back is the same move the other way
  std::vector<double> fewer(c.x.begin(), c.x.end() - 2);
  EXPECT_TRUE(cand.needs_rebuild(fewer));  // a different particle count always rebuilds
}

TEST(Contacts, TouchingListsMatchBruteForceAndAreSymmetric) {
  const Cloud c = random_cloud(2500, 45.0, 0.1, 0.7, 11);
  const double delta = 0.15;
  CandidateList cand;
  cand.build(c.x, c.r, delta, 0.3);
  ContactLists t;
  build_touching_lists(cand, c.x, c.r, delta, t);
  ASSERT_EQ(t.start.size(), c.r.size() + 1);
  long pairs = 0;
  for (int i = 0; i < c.size(); ++i) {
    std::vector<int> ref;
    for (int j = 0; j < c.size(); ++j)
      if (j != i && touching(c.x.data(), c.r.data(), i, j, delta)) ref.push_back(j);
    ASSERT_EQ(row(t, i), ref) << "particle " << i;
    for (int j : ref) {
      const std::vector<int> back = row(t, j);
      ASSERT_TRUE(std::binary_search(back.begin(), back.end(), i)) << i << " " << j;
    }
    pairs += static_cast<long>(ref.size());
  }
  EXPECT_GT(pairs, 2000);  // not vacuous
}

TEST(Contacts, SquareLatticeKeepsAllEightNeighbours) {
  // R = 0.5, spacing 1, delta = 0.5: cutoff 1.5 takes the diagonals (1.414) but not 2; the
  // neighbours sit 45 degrees apart, so nothing is pruned.
  const int n = 12;
  const Cloud c = square_lattice(n, n, 1.0, 0.5);
  const ContactLists l = contacts(c, 0.5);
  auto id = [n](int i, int j) { return j * n + i; };
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      const int p = id(i, j), len = l.start[p + 1] - l.start[p];
      const bool ex = i == 0 || i == n - 1, ey = j == 0 || j == n - 1;
      EXPECT_EQ(len, ex && ey ? 3 : (ex || ey ? 5 : 8)) << i << "," << j;
    }
  // Interior: counter-clockwise from just past -180 degrees, ending at the left neighbour (+180).
  const int i = 5, j = 7;
  const std::vector<int> expect = {id(i - 1, j - 1), id(i, j - 1),     id(i + 1, j - 1), id(i + 1, j),
                                   id(i + 1, j + 1), id(i, j + 1),     id(i - 1, j + 1), id(i - 1, j)};
  EXPECT_EQ(row(l, id(i, j)), expect);
  EXPECT_EQ(row(l, id(0, 0)), (std::vector<int>{id(1, 0), id(1, 1), id(0, 1)}));
}

TEST(Contacts, HexagonalLatticeHasSixNeighboursSixtyDegreesApart) {
  const int nx = 14, ny = 12;
  const Cloud c = hex_lattice(nx, ny, 0.5);
  const ContactLists l = contacts(c, 0.05);
  int checked = 0;
  for (int j = 1; j < ny - 1; ++j)
    for (int i = 1; i < nx - 1; ++i) {
      const int p = j * nx + i;
      const std::vector<int> nb = row(l, p);
      ASSERT_EQ(nb.size(), 6u) << i << "," << j;
      for (int k = 1; k < 6; ++k) EXPECT_NEAR(angle_deg(c, p, nb[k]) - angle_deg(c, p, nb[k - 1]), 60.0, 1e-9);
      ++checked;
    }
  EXPECT_EQ(checked, 12 * 10);
}

namespace {
// A host at the origin with neighbours at the given (angle in degrees, distance); all touch it.
Cloud star(const std::vector<std::pair<double, double>>& nbrs) {
  Cloud c;
  c.add(0, 0, 1.0);
  for (auto [a, d] : nbrs) c.add(d * std::cos(a * kPi / 180), d * std::sin(a * kPi / 180), 0.5);
  return c;
}
// delta 0.6: every neighbour within distance 2.1 of the host touches it.
std::vector<int> host_row(const Cloud& c) { return row(contacts(c, 0.6), 0); }
}  // namespace

TEST(Contacts, TwentyNineDegreesApartDropsTheFartherThirtyOneKeepsBoth) {
  EXPECT_EQ(host_row(star({{10, 1.0}, {39, 1.05}})), (std::vector<int>{1}));
  EXPECT_EQ(host_row(star({{10, 1.05}, {39, 1.0}})), (std::vector<int>{2}));  // the farther is first
  EXPECT_EQ(host_row(star({{10, 1.0}, {41, 1.05}})), (std::vector<int>{1, 2}));
  EXPECT_EQ(host_row(star({{10, 1.05}, {41, 1.0}})), (std::vector<int>{1, 2}));
  // Just either side of 30 degrees, to show the test is exact rather than a rounded atan2.
  EXPECT_EQ(host_row(star({{0, 1.0}, {30 - 1e-6, 1.05}})), (std::vector<int>{1}));
  EXPECT_EQ(host_row(star({{0, 1.0}, {30 + 1e-6, 1.05}})), (std::vector<int>{1, 2}));
}

TEST(Contacts, PruningWrapsAroundTheMinus180Line) {
  // Sorted: -161 (id 2), 0 (id 3), 170 (id 1): the close pair is the wrap pair (last, first).
  EXPECT_EQ(host_row(star({{170, 1.0}, {-161, 1.05}, {0, 1.0}})), (std::vector<int>{3, 1}));
  EXPECT_EQ(host_row(star({{170, 1.05}, {-161, 1.0}, {0, 1.0}})), (std::vector<int>{2, 3}));
  EXPECT_EQ(host_row(star({{170, 1.0}, {-159, 1.05}, {0, 1.0}})), (std::vector<int>{2, 3, 1}));
  // Straddling exactly: +175 and -175 are 10 degrees apart.
  EXPECT_EQ(host_row(star({{175, 1.0}, {-175, 1.05}})), (std::vector<int>{1}));
}

TEST(Contacts, TiesAreBrokenDeterministically) {
  // Same angle: the gap is 0, the farther goes whatever the indices.
  EXPECT_EQ(host_row(star({{20, 1.0}, {20, 1.5}})), (std::vector<int>{1}));
  EXPECT_EQ(host_row(star({{20, 1.5}, {20, 1.0}})), (std::vector<int>{2}));
  // Same distance (mirror images, bit-identical lengths), 20 degrees apart: the higher index goes.
  {
    Cloud c;
    c.add(0, 0, 1.0);
    const double co = std::cos(10 * kPi / 180), si = std::sin(10 * kPi / 180);
    c.add(co, -si, 0.5);
    c.add(co, si, 0.5);
    EXPECT_EQ(host_row(c), (std::vector<int>{1}));
    std::swap(c.x[2], c.x[4]), std::swap(c.x[3], c.x[5]);
    EXPECT_EQ(host_row(c), (std::vector<int>{1}));  // now id 1 is the upper one: still the lower id stays
  }
  // Two equal 20-degree gaps (A at -20, B at 0, C at +20, with C exactly 2 x mirror(A) so the
  // gaps are bit-identical): the pair first in the list, (A, B), goes first, dropping B (farther
  // than A); then A and C are 40 degrees apart and both stay. Had (B, C) gone first, C then B
  // would go, leaving only A. The result is the same for every labelling of A, B, C.
  const double co = std::cos(20 * kPi / 180), si = std::sin(20 * kPi / 180);
  const double px[3][2] = {{co, -si}, {1.5, 0}, {2 * co, 2 * si}};  // A, B, C
  const int perms[6][3] = {{0, 1, 2}, {0, 2, 1}, {1, 0, 2}, {1, 2, 0}, {2, 0, 1}, {2, 1, 0}};
  for (const auto& perm : perms) {
    Cloud c;
    c.add(0, 0, 1.0);
    int id_of[3];
    for (int k = 0; k < 3; ++k) {
      c.add(px[perm[k]][0], px[perm[k]][1], 0.5);
      id_of[perm[k]] = k + 1;
    }
    EXPECT_EQ(host_row(c), (std::vector<int>{id_of[0], id_of[2]})) << perm[0] << perm[1] << perm[2];
  }
}

TEST(Contacts, RandomCloudMatchesTheAtan2ReferenceAndIsSortedCounterClockwise) {
  // Dense and with a large delta: ~15 touching neighbours each, so pruning does real work.
  const Cloud c = random_cloud(1500, 22.0, 0.2, 0.5, 3);
  const double delta = 0.6;
  const ContactLists l = contacts(c, delta, 0.2);
  ContactLists t;
  {
    CandidateList cand;
    cand.build(c.x, c.r, delta, 0.2);
    build_touching_lists(cand, c.x, c.r, delta, t);
  }
  long pruned = 0;
  for (int i = 0; i < c.size(); ++i) {
    const std::vector<int> got = row(l, i), touch = row(t, i);
    ASSERT_EQ(got, reference_contacts(c, i, delta)) << "particle " << i;
    ASSERT_LE(got.size(), 12u);
    for (int j : got) ASSERT_TRUE(std::binary_search(touch.begin(), touch.end(), j));
    for (std::size_t k = 1; k < got.size(); ++k) {
      const double a = angle_deg(c, i, got[k - 1]), b = angle_deg(c, i, got[k]);
      ASSERT_LT(a, b) << "particle " << i;  // counter-clockwise
      ASSERT_GE(b - a, 30.0);
    }
    if (got.size() > 1) {
      ASSERT_GE(angle_deg(c, i, got[0]) + 360 - angle_deg(c, i, got.back()), 30.0);
    }
    pruned += static_cast<long>(touch.size() - got.size());
  }
  EXPECT_GT(pruned, 5000);  // not vacuous
}

TEST(Contacts, ContactListsDoNotDependOnTheSkin) {
  const Cloud c = random_cloud(2000, 30.0, 0.1, 0.6, 5);
  const ContactLists a = contacts(c, 0.3, 0.0), b = contacts(c, 0.3, 0.7);
  EXPECT_EQ(a.start, b.start);
  EXPECT_EQ(a.nbr, b.nbr);
}

TEST(Contacts, IdenticalOnOneAndTwoThreads) {
  const Cloud c = random_cloud(20000, 150.0, 0.1, 0.6, 13);
  const double delta = 0.4, skin = 0.2;
  CandidateList cand[2];
  ContactLists touch[2], cont[2];
  const int saved = omp_get_max_threads();
  for (int k = 0; k < 2; ++k) {
    omp_set_num_threads(k + 1);
    cand[k].build(c.x, c.r, delta, skin);
    build_touching_lists(cand[k], c.x, c.r, delta, touch[k]);
    build_contact_lists(cand[k], c.x, c.r, delta, cont[k]);
  }
  omp_set_num_threads(saved);
  EXPECT_EQ(cand[0].start(), cand[1].start());
  EXPECT_EQ(cand[0].index(), cand[1].index());
  EXPECT_EQ(touch[0].start, touch[1].start);
  EXPECT_EQ(touch[0].nbr, touch[1].nbr);
  EXPECT_EQ(cont[0].start, cont[1].start);
  EXPECT_EQ(cont[0].nbr, cont[1].nbr);
  EXPECT_GT(cont[0].nbr.size(), 40000u);
}

TEST(Contacts, RejectsMismatchedInputs) {
  CandidateList cand;
  std::vector<double> x = {0, 0, 1, 0}, r = {0.5};
  EXPECT_THROW(cand.build(x, r, 0.1, 0.1), std::invalid_argument);
  r = {0.5, 0.5};
  EXPECT_THROW(cand.build(x, r, 0.1, -0.1), std::invalid_argument);
  cand.build(x, r, 0.1, 0.1);
  ContactLists out;
  std::vector<double> r3 = {0.5, 0.5, 0.5}, x3 = {0, 0, 1, 0, 2, 0};
  EXPECT_THROW(build_contact_lists(cand, x3, r3, 0.1, out), std::invalid_argument);
  EXPECT_THROW(build_touching_lists(cand, x3, r3, 0.1, out), std::invalid_argument);
}
