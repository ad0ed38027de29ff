#include "cdem/pcmm/group_gather.hpp"

#include <algorithm>

namespace cdem::pcmm {

void GroupGather::build(const std::vector<std::array<int, 3>>& tri, int np) {
  const int ng = static_cast<int>(tri.size()), nb = (np + kBlock - 1) / kBlock;
  // Positions: a counting sort of the groups by owner, stable.
  std::vector<int> at(np + 1, 0);
  for (const auto& t : tri) ++at[t[0] + 1];
  for (int i = 0; i < np; ++i) at[i + 1] += at[i];
  block_start.resize(nb + 1);
  for (int b = 0; b <= nb; ++b) block_start[b] = at[std::min(np, b * kBlock)];
  order.resize(ng);
  for (int g = 0; g < ng; ++g) order[at[tri[g][0]]++] = g;
  // The first position owned before each block with a corner in it or beyond (positions ascend, so
  // the first one met is the least).
  reach_start.assign(block_start.begin(), block_start.end());
  for (int q = 0; q < ng; ++q) {
    const auto& t = tri[order[q]];
    const int last = std::max(t[1], t[2]) / kBlock;
    for (int b = t[0] / kBlock + 1; b <= last; ++b) reach_start[b] = std::min(reach_start[b], q);
  }
  int reach = 8;
  for (int b = 0; b < nb; ++b) reach = std::max(reach, block_start[b + 1] - reach_start[b]);
  for (ring = 8; ring < reach; ring *= 2) {}
  // Each particle's entries, ascending in position.
  entry_start.assign(np + 1, 0);
  for (const auto& t : tri)
    for (int c = 0; c < 3; ++c) ++entry_start[t[c] + 1];
  for (int i = 0; i < np; ++i) entry_start[i + 1] += entry_start[i];
  entry.resize(entry_start[np]);
  std::vector<int> fill(entry_start.begin(), entry_start.end() - 1);
  for (int q = 0; q < ng; ++q) {
    const auto& t = tri[order[q]];
    for (int c = 0; c < 3; ++c) entry[fill[t[c]]++] = 4 * q + c;
  }
}

}  // namespace cdem::pcmm
