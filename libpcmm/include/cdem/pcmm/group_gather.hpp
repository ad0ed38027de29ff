#pragma once
// How the force groups' results reach their particles (P14-P16): gathered, never scattered.
//
// The gather takes the particles in bands (set_order): strips across the body's longer side, a
// particle diameter thick, each walked along the strip, so that a group's corners are close in
// that order whatever order the particles come in (generated packings come in rows or bands, a
// particle file in its own order). A group's owner is its corner that comes first; groups come
// numbered by owner, so a particle's groups are all owned by it or by particles before it, and a
// block of particles is complete once the groups it owns are computed. The step computes a
// block's groups, then each particle of the block adds the results of its groups in one fixed
// order (ascending), storing nothing into another particle: the sums are the same on any number
// of threads. A thread that starts at block b also computes the groups owned before b that reach
// into it, so no thread reads what another writes. Results live in a ring per thread, large
// enough for the groups any one block reads, so they stay in cache.
//
// The order is made from the positions at the start. In a body that flows, the reach grows, and
// the ring with it; the solver then makes the order again from the positions of the moment
// (ParticleSolver::set_gather_regrowth).
#include <algorithm>
#include <array>
#include <cstddef>
#include <vector>

namespace cdem::pcmm {

struct GroupGather {
  int block = 512;  // particles per block: the default keeps a block's results in cache

  std::vector<int> rank;         // per particle: its place in the gather order
  std::vector<int> particle_at;  // per place: the particle
  std::vector<int> block_start;  // per block: the first group it owns (num_blocks() + 1 entries)
  std::vector<int> reach_start;  // per block: the first group owned before it that reaches into it
  std::vector<int> entry_start;  // per place: its particle's entries 4 g + corner, ascending
  std::vector<int> entry;
  int ring = 8;  // groups a thread keeps: a power of two, at least any block's reach

  // The band order (band_order.hpp) from positions x (2 per particle) and radii.
  void set_order(const std::vector<double>& x, const std::vector<double>& radius);
  // A group's owner: the place of its first corner in the order.
  int owner(const std::array<int, 3>& t) const { return std::min(rank[t[0]], std::min(rank[t[1]], rank[t[2]])); }
  int num_blocks() const { return static_cast<int>(block_start.size()) - 1; }
  // From the groups' triangles in order of their owners (std::logic_error if not).
  void build(const std::vector<std::array<int, 3>>& tri);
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
