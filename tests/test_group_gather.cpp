// GroupGather (group_gather.hpp): the blocks, reaches and per-particle entries that let each
// particle gather its groups' results, checked against brute force on random triangles.
#include <gtest/gtest.h>

#include <algorithm>
#include <random>
#include <stdexcept>

#include "cdem/pcmm/group_gather.hpp"

using namespace cdem::pcmm;

TEST(GroupGather, BlocksReachesAndEntriesMatchBruteForce) {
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
  // In order of the smallest corner, as the solver numbers its groups; out of order is refused.
  GroupGather gg;
  EXPECT_THROW(gg.build(tri, np), std::logic_error);
  std::stable_sort(tri.begin(), tri.end(), [](const auto& s, const auto& t) { return s[0] < t[0]; });
  gg.build(tri, np);
  const int ng = static_cast<int>(tri.size()), nb = gg.num_blocks(), B = GroupGather::kBlock;
  ASSERT_EQ(nb, (np + B - 1) / B);

  // Blocks own the groups of their owners; a block's reach is the first group owned before it
  // with a corner in it or beyond.
  for (int b = 0; b <= nb; ++b) {
    int first = ng;
    for (int g = ng - 1; g >= 0; --g)
      if (tri[g][0] >= b * B) first = g;
    EXPECT_EQ(gg.block_start[b], first) << "block " << b;
  }
  for (int b = 0; b < nb; ++b) {
    int reach = gg.block_start[b];
    for (int g = 0; g < gg.block_start[b]; ++g)
      if (std::max(tri[g][1], tri[g][2]) >= b * B) reach = std::min(reach, g);
    EXPECT_EQ(gg.reach_start[b], reach) << "block " << b;
    EXPECT_GE(gg.ring, gg.block_start[b + 1] - reach) << "block " << b;
  }
  EXPECT_EQ(gg.ring & (gg.ring - 1), 0) << "the ring is addressed by a mask";
  EXPECT_GT(gg.reach_start[1], 0);  // the test has reaches at all
  // Entries: each particle's groups, each corner once, ascending.
  long entries = 0;
  for (int i = 0; i < np; ++i) {
    int count = 0;
    for (const auto& t : tri) count += std::count(t.begin(), t.end(), i);
    ASSERT_EQ(gg.entry_start[i + 1] - gg.entry_start[i], count) << "particle " << i;
    for (int k = gg.entry_start[i]; k < gg.entry_start[i + 1]; ++k) {
      const int g = gg.entry[k] >> 2, c = gg.entry[k] & 3;
      EXPECT_EQ(tri[g][c], i) << "particle " << i;
      if (k > gg.entry_start[i]) EXPECT_LT(gg.entry[k - 1] >> 2, g) << "particle " << i;
    }
    entries += count;
  }
  EXPECT_EQ(entries, 3L * ng);
}
