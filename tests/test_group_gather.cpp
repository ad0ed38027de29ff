// GroupGather (group_gather.hpp): the positions, blocks, reaches and per-particle entries that let
// each particle gather its groups' results, checked against brute force on random triangles.
#include <gtest/gtest.h>

#include <algorithm>
#include <random>

#include "cdem/pcmm/group_gather.hpp"

using namespace cdem::pcmm;

TEST(GroupGather, PositionsBlocksReachesAndEntriesMatchBruteForce) {
  // Triangles of three distinct particles, smallest corner first (canonical), of spans up to 700
  // particles: wider than a block, so that some reach back over more than one block.
  const int np = 5 * GroupGather::kBlock + 77;
  std::mt19937 rng(11);
  std::uniform_int_distribution<int> owner(0, np - 3), span(1, 700);
  std::vector<std::array<int, 3>> tri;
  while (tri.size() < 6000) {
    const int a = owner(rng), b = std::min(np - 1, a + span(rng)), c = std::min(np - 1, a + span(rng));
    if (b != c) tri.push_back(rng() % 2 ? std::array<int, 3>{a, b, c} : std::array<int, 3>{a, c, b});
  }
  GroupGather gg;
  gg.build(tri, np);
  const int ng = static_cast<int>(tri.size()), nb = gg.num_blocks(), B = GroupGather::kBlock;
  ASSERT_EQ(nb, (np + B - 1) / B);

  // Positions: every group once, by owner, ties in group order.
  ASSERT_EQ(static_cast<int>(gg.order.size()), ng);
  std::vector<int> seen(ng, 0);
  for (int q = 0; q < ng; ++q) ++seen[gg.order[q]];
  EXPECT_TRUE(std::all_of(seen.begin(), seen.end(), [](int n) { return n == 1; }));
  for (int q = 1; q < ng; ++q) {
    const int g0 = gg.order[q - 1], g1 = gg.order[q];
    EXPECT_TRUE(tri[g0][0] < tri[g1][0] || (tri[g0][0] == tri[g1][0] && g0 < g1)) << "position " << q;
  }
  // Blocks own the positions of their owners; a block's reach is the first position owned before
  // it whose group has a corner in it or beyond.
  for (int b = 0; b <= nb; ++b) {
    int first = ng;
    for (int q = ng - 1; q >= 0; --q)
      if (tri[gg.order[q]][0] >= b * B) first = q;
    EXPECT_EQ(gg.block_start[b], first) << "block " << b;
  }
  for (int b = 0; b < nb; ++b) {
    int reach = gg.block_start[b];
    for (int q = 0; q < gg.block_start[b]; ++q) {
      const auto& t = tri[gg.order[q]];
      if (std::max(t[1], t[2]) >= b * B) reach = std::min(reach, q);
    }
    EXPECT_EQ(gg.reach_start[b], reach) << "block " << b;
    EXPECT_GE(gg.ring, gg.block_start[b + 1] - reach) << "block " << b;
  }
  EXPECT_EQ(gg.ring & (gg.ring - 1), 0) << "the ring is addressed by a mask";
  EXPECT_GT(gg.reach_start[1], 0);  // the test has reaches at all
  // Entries: each particle's groups, each corner once, ascending in position.
  long entries = 0;
  for (int i = 0; i < np; ++i) {
    int count = 0;
    for (const auto& t : tri) count += std::count(t.begin(), t.end(), i);
    ASSERT_EQ(gg.entry_start[i + 1] - gg.entry_start[i], count) << "particle " << i;
    for (int k = gg.entry_start[i]; k < gg.entry_start[i + 1]; ++k) {
      const int q = gg.entry[k] >> 2, c = gg.entry[k] & 3;
      EXPECT_EQ(tri[gg.order[q]][c], i) << "particle " << i;
      if (k > gg.entry_start[i]) EXPECT_LT(gg.entry[k - 1] >> 2, q) << "particle " << i;
    }
    entries += count;
  }
  EXPECT_EQ(entries, 3L * ng);
}
