#include "cdem/pcmm/group_gather.hpp"

#include <algorithm>
#include <stdexcept>
#include <string>

namespace cdem::pcmm {

void GroupGather::build(const std::vector<std::array<int, 3>>& tri, int np) {
  const int ng = static_cast<int>(tri.size()), nb = (np + kBlock - 1) / kBlock;
  for (int g = 1; g < ng; ++g)
    if (tri[g][0] < tri[g - 1][0])
      throw std::logic_error("GroupGather: group " + std::to_string(g) + " is not in order of its smallest corner");
  // Blocks: the first group owned by each (a search over the sorted owners).
  block_start.resize(nb + 1);
  for (int b = 0; b <= nb; ++b)
    block_start[b] = static_cast<int>(
        std::lower_bound(tri.begin(), tri.end(), b * kBlock, [](const auto& t, int i) { return t[0] < i; }) -
        tri.begin());
  // The first group owned before each block with a corner in it or beyond (groups ascend, so the
  // first one met is the least), and the ring that holds any block's reach.
  reach_start.assign(block_start.begin(), block_start.end());
  for (int g = 0; g < ng; ++g) {
    const int last = std::max(tri[g][1], tri[g][2]) / kBlock;
    for (int b = tri[g][0] / kBlock + 1; b <= last; ++b) reach_start[b] = std::min(reach_start[b], g);
  }
  int reach = 8;
  for (int b = 0; b < nb; ++b) reach = std::max(reach, block_start[b + 1] - reach_start[b]);
  for (ring = 8; ring < reach; ring *= 2) {}
  // Each particle's entries, ascending.
  entry_start.assign(np + 1, 0);
  for (const auto& t : tri)
    for (int c = 0; c < 3; ++c) ++entry_start[t[c] + 1];
  for (int i = 0; i < np; ++i) entry_start[i + 1] += entry_start[i];
  entry.resize(entry_start[np]);
  std::vector<int> fill(entry_start.begin(), entry_start.end() - 1);
  for (int g = 0; g < ng; ++g)
    for (int c = 0; c < 3; ++c) entry[fill[tri[g][c]]++] = 4 * g + c;
}

}  // namespace cdem::pcmm
