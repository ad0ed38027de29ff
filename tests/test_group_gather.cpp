// GroupGather (group_gather.hpp): the band order, and the tiles, reaches and per-place entries
// that let each particle gather its groups' results, checked against brute force.
#include <gtest/gtest.h>

#include <algorithm>
#include <numeric>
#include <random>
#include <stdexcept>

#include "cdem/pcmm/group_gather.hpp"

using namespace cdem::pcmm;

// A tall body is cut in rows, a wide one in columns, each walked along its strip; the order is a
// permutation whatever order the particles came in.
TEST(GroupGather, BandOrderCutsStripsAcrossTheLongerSide) {
  // A 3 x 5 lattice of spacing 1 (radius 0.5), numbered in a scrambled order.
  std::vector<int> id(15);
  std::iota(id.begin(), id.end(), 0);
  std::shuffle(id.begin(), id.end(), std::mt19937(3));
  auto lattice = [&](int nx, int ny) {
    std::vector<double> x(2 * nx * ny);
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i) x[2 * id[j * nx + i]] = i, x[2 * id[j * nx + i] + 1] = j;
    return x;
  };
  const std::vector<double> r(15, 0.5);
  GroupGather tall, wide;
  tall.set_order(lattice(3, 5), r);  // 3 wide, 5 tall: rows of 3, bottom to top
  wide.set_order(lattice(5, 3), r);  // 5 wide, 3 tall: columns of 3, left to right
  for (int k = 0; k < 15; ++k) {
    EXPECT_EQ(tall.particle_at[k], id[k]) << "place " << k;
    EXPECT_EQ(wide.particle_at[k], id[(k % 3) * 5 + k / 3]) << "place " << k;
    EXPECT_EQ(tall.rank[tall.particle_at[k]], k);
    EXPECT_EQ(wide.rank[wide.particle_at[k]], k);
  }
}

TEST(GroupGather, BlocksReachesAndEntriesMatchBruteForce) {
  // Triangles of three distinct particles under a scrambled order, of spans up to 700 places:
  // wider than a tile, so that some reach back over more than one tile.
  const int np = 5 * GroupGather{}.tile + 77;
  std::mt19937 rng(11);
  GroupGather gg;
  gg.particle_at.resize(np), gg.rank.resize(np);
  std::iota(gg.particle_at.begin(), gg.particle_at.end(), 0);
  std::shuffle(gg.particle_at.begin(), gg.particle_at.end(), rng);
  for (int k = 0; k < np; ++k) gg.rank[gg.particle_at[k]] = k;
  std::uniform_int_distribution<int> first(0, np - 3), span(1, 700);
  std::vector<std::array<int, 3>> tri;
  while (tri.size() < 6000) {
    const int a = first(rng), b = std::min(np - 1, a + span(rng)), c = std::min(np - 1, a + span(rng));
    if (b == c) continue;
    const std::array<int, 3> places = rng() % 2 ? std::array<int, 3>{a, b, c} : std::array<int, 3>{a, c, b};
    tri.push_back({gg.particle_at[places[0]], gg.particle_at[places[1]], gg.particle_at[places[2]]});
  }
  // In order of the owner, as the solver numbers its groups; out of order is refused.
  EXPECT_THROW(gg.build(tri), std::logic_error);
  std::stable_sort(tri.begin(), tri.end(), [&](const auto& s, const auto& t) { return gg.owner(s) < gg.owner(t); });
  gg.build(tri);
  const int ng = static_cast<int>(tri.size()), nb = gg.num_tiles(), B = GroupGather{}.tile;
  ASSERT_EQ(nb, (np + B - 1) / B);
  auto last_place = [&](const std::array<int, 3>& t) {
    return std::max({gg.rank[t[0]], gg.rank[t[1]], gg.rank[t[2]]});
  };

  // Tiles own the groups of their owners; a tile's reach is the first group owned before it
  // with a corner in it or beyond.
  for (int b = 0; b <= nb; ++b) {
    int start = ng;
    for (int g = ng - 1; g >= 0; --g)
      if (gg.owner(tri[g]) >= b * B) start = g;
    EXPECT_EQ(gg.tile_start[b], start) << "tile " << b;
  }
  for (int b = 0; b < nb; ++b) {
    int reach = gg.tile_start[b];
    for (int g = 0; g < gg.tile_start[b]; ++g)
      if (last_place(tri[g]) >= b * B) reach = std::min(reach, g);
    EXPECT_EQ(gg.reach_start[b], reach) << "tile " << b;
    EXPECT_GE(gg.ring, gg.tile_start[b + 1] - reach) << "tile " << b;
  }
  EXPECT_EQ(gg.ring & (gg.ring - 1), 0) << "the ring is addressed by a mask";
  EXPECT_GT(gg.reach_start[1], 0);                   // groups before tile 1 that do not reach it
  EXPECT_LT(gg.reach_start[1], gg.tile_start[1]);  // and some that do
  // Entries: each place's particle's groups, each corner once, ascending.
  long entries = 0;
  for (int k = 0; k < np; ++k) {
    const int i = gg.particle_at[k];
    int count = 0;
    for (const auto& t : tri) count += std::count(t.begin(), t.end(), i);
    ASSERT_EQ(gg.entry_start[k + 1] - gg.entry_start[k], count) << "particle " << i;
    for (int e = gg.entry_start[k]; e < gg.entry_start[k + 1]; ++e) {
      const int g = gg.entry[e] >> 2, c = gg.entry[e] & 3;
      EXPECT_EQ(tri[g][c], i) << "particle " << i;
      if (e > gg.entry_start[k]) {
        EXPECT_LT(gg.entry[e - 1] >> 2, g) << "particle " << i;
      }
    }
    entries += count;
  }
  EXPECT_EQ(entries, 3L * ng);
}
