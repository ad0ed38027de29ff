#pragma once
// How the force groups' results reach their particles (P14-P16): gathered, never scattered.
// Groups are taken in the order of their smallest corner (their owner), so a particle's groups are
// all owned by it or by particles before it. A block of particles is complete once the groups it
// owns are computed: the step computes a block's groups, then each particle of the block adds the
// results of its groups in one fixed order (ascending), with no store into another particle. The
// sums are the same on any number of threads. A thread that starts at block b also computes, into
// a private buffer, the groups owned before b that reach into it, so no thread reads what another
// writes. Results live in a ring of positions per thread, large enough for the positions any one
// block reads, so they stay in cache.
#include <array>
#include <cstddef>
#include <vector>

namespace cdem::pcmm {

struct GroupGather {
  static constexpr int kBlock = 512;  // particles per block: its groups' results stay in cache

  std::vector<int> order;        // position q -> group, by smallest corner (ties in group order)
  std::vector<int> block_start;  // per block: the first position it owns (num_blocks() + 1 entries)
  std::vector<int> reach_start;  // per block: the first position owned before it that reaches into it
  std::vector<int> entry_start;  // per particle: its entries 4 q + corner, ascending (np + 1 entries)
  std::vector<int> entry;
  int ring = 8;  // positions a thread keeps: a power of two, at least any block's reach


  int num_blocks() const { return static_cast<int>(block_start.size()) - 1; }
  // From the groups' triangles (canonical: smallest corner first) and the particle count.
  void build(const std::vector<std::array<int, 3>>& tri, int np);
};

// What the groups hand their particles, in a ring of positions: per position the corner forces,
// and the stress, strain increment and plastic increment already weighted by the group's share of
// its corners' means (its copies; none for a charge's groups). A position's quantities are
// adjacent (two cache lines), so a particle's gather reads few lines.
enum GroupQuantity { kF0 = 0, kStress = 6, kStrain = 10, kPlastic = 13, kQuantities = 14, kStride = 16 };
struct GroupResults {
  std::vector<double> data;
  int mask = 0;
  void resize(int ring) { mask = ring - 1, data.resize(static_cast<std::size_t>(kStride) * ring); }
  // The quantities of the group at position q.
  double* at(int q) { return data.data() + static_cast<std::size_t>(kStride) * (q & mask); }
  const double* at(int q) const { return data.data() + static_cast<std::size_t>(kStride) * (q & mask); }
};

}  // namespace cdem::pcmm
