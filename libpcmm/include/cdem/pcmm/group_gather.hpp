#pragma once
// How the force groups' results reach their particles (P14-P16): gathered, never scattered.
// Groups come numbered by their smallest corner (their owner), so a particle's groups are all
// owned by it or by particles before it, and a block of particles is complete once the groups it
// owns are computed. The step computes a block's groups, then each particle of the block adds the
// results of its groups in one fixed order (ascending), storing nothing into another particle: the
// sums are the same on any number of threads. A thread that starts at block b also computes the
// groups owned before b that reach into it, so no thread reads what another writes. Results live
// in a ring per thread, large enough for the groups any one block reads, so they stay in cache.
#include <array>
#include <cstddef>
#include <vector>

namespace cdem::pcmm {

struct GroupGather {
  static constexpr int kBlock = 512;  // particles per block

  std::vector<int> block_start;  // per block: the first group it owns (num_blocks() + 1 entries)
  std::vector<int> reach_start;  // per block: the first group owned before it that reaches into it
  std::vector<int> entry_start;  // per particle: its entries 4 g + corner, ascending (np + 1 entries)
  std::vector<int> entry;
  int ring = 8;  // groups a thread keeps: a power of two, at least any block's reach

  int num_blocks() const { return static_cast<int>(block_start.size()) - 1; }
  // From the groups' triangles (canonical: smallest corner first), in order of their smallest
  // corner (std::logic_error if not), and the particle count.
  void build(const std::vector<std::array<int, 3>>& tri, int np);
};

// What the groups hand their particles, in a ring: per group the corner forces, and the stress,
// strain increment and plastic increment already weighted by the group's share of its corners'
// means (its copies; none for a charge's groups). A group's quantities are adjacent (two cache
// lines), so a particle's gather reads few lines.
enum GroupQuantity { kF0 = 0, kStress = 6, kStrain = 10, kPlastic = 13, kQuantities = 14, kStride = 16 };
struct GroupResults {
  std::vector<double> data;
  int mask = 0;
  void resize(int ring) { mask = ring - 1, data.resize(static_cast<std::size_t>(kStride) * ring); }
  // The quantities of group g.
  double* at(int g) { return data.data() + static_cast<std::size_t>(kStride) * (g & mask); }
  const double* at(int g) const { return data.data() + static_cast<std::size_t>(kStride) * (g & mask); }
};

}  // namespace cdem::pcmm
