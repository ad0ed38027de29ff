#pragma once
// How the force groups' results reach their particles (P14-P16): gathered, never scattered.
//
// The gather takes the particles in bands (set_order): strips across the body's longer side, a
// particle diameter thick, each walked along the strip, so that a group's corners are close in
// that order whatever order the particles come in (generated packings come in rows or bands, a
// particle file in its own order). A group's owner is its corner that comes first; groups come
// numbered by owner, so a particle's groups are all owned by it or by particles before it, and a
// tile of particles (a run of the order) is complete once the groups it owns are computed. The
// step computes a tile's groups, then each particle of the tile adds the results of its groups in
// one fixed order (ascending), storing nothing into another particle: the sums are the same on
// any number of threads. A thread that starts at tile b also computes the groups owned before b
// that reach into it, so no thread reads what another writes. Results live in a ring per thread,
// large enough for the groups any one tile reads, so they stay in cache.
//
// The order is made from the positions at the start. In a body that flows, the reach grows, and
// the ring with it; the solver then makes the order again from the positions of the moment
// (ParticleSolver::set_gather_regrowth).
#include <algorithm>
#include <array>
#include <cstddef>
#include <omp.h>
#include <vector>

#include "cdem/fem/constitutive.hpp"

namespace cdem::pcmm {

struct GroupGather {
  int tile = 512;  // particles per tile: the default keeps a tile's results in cache

  std::vector<int> rank;         // per particle: its place in the gather order
  std::vector<int> particle_at;  // per place: the particle
  std::vector<int> tile_start;   // per tile: the first group it owns (num_tiles() + 1 entries)
  std::vector<int> reach_start;  // per tile: the first group owned before it that reaches into it
  std::vector<int> entry_start;  // per place: its particle's entries 4 g + corner, ascending
  std::vector<int> entry;
  int ring = 8;  // groups a thread keeps: a power of two, at least any tile's reach

  // The band order (band_order.hpp) from positions x (2 per particle) and radii.
  void set_order(const std::vector<double>& x, const std::vector<double>& radius);
  // A group's owner: the place of its first corner in the order.
  int owner(const std::array<int, 3>& t) const { return std::min(rank[t[0]], std::min(rank[t[1]], rank[t[2]])); }
  int num_tiles() const { return static_cast<int>(tile_start.size()) - 1; }
  // From the groups' triangles in order of their owners (std::logic_error if not).
  void build(const std::vector<std::array<int, 3>>& tri);
  // The checkpoint's fields (checkpoint.hpp): the order and the layout made from it (the order is
  // the one made when the flow last asked for it, so it cannot be made again from the positions).
  template <class A, class S> static void fields(A& a, S& s) {
    a("tile", s.tile), a("rank", s.rank), a("particle_at", s.particle_at), a("tile_start", s.tile_start);
    a("reach_start", s.reach_start), a("entry_start", s.entry_start), a("entry", s.entry), a("ring", s.ring);
  }

 private:
  std::vector<int> places_, own_, last_, fill_;  // build's scratch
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

// What each particle takes from its groups (P14-P16): the forces (already divided by N), and its
// stress and strain as the means over its elements. A particle with no element keeps its stress if
// it has contacts, and is stress-free if it has none (docs/method.md 5, Open).
struct GatherTargets {
  double* force = nullptr;                      // 2 per particle, overwritten
  Stress* stress = nullptr;                     // P16
  std::array<double, 3>* strain = nullptr;      // P15
  double* plastic_strain = nullptr;             // accumulated when the gather's Plastic is true
  const int* elements = nullptr;                // per particle: its elements (copies included)
  const int* touching_start = nullptr;          // per particle: its touching row (compressed)
};

// The element update fused with the gather, tile by tile: `compute(g0, g1, ring, owner)` updates
// the groups [g0, g1) into the ring and returns their plastic work (owner: the tile's own groups,
// which keep their results; otherwise groups owned before the thread's first tile that reach into
// it, computed again to the same bits). Each thread takes a fixed run of tiles, so the sums are
// the same on any number of threads; the tiles' plastic works are added in tile order. An elastic
// material (Plastic false) accumulates no plastic strain.
template <bool Plastic, class Compute>
double gather_tiles(const GroupGather& gg, const GatherTargets& t, std::vector<GroupResults>& rings,
                    std::vector<double>& tile_plastic, Compute&& compute) {
  const int np = static_cast<int>(gg.rank.size()), nb = gg.num_tiles();
  tile_plastic.assign(nb, 0.0);
  if (static_cast<int>(rings.size()) < omp_get_max_threads()) rings.resize(omp_get_max_threads());
#pragma omp parallel
  {
    const int nt = omp_get_num_threads(), tid = omp_get_thread_num();
    GroupResults& ring = rings[tid];
    ring.resize(gg.ring);
    const int b0 = static_cast<int>(static_cast<long>(nb) * tid / nt);
    const int b1 = static_cast<int>(static_cast<long>(nb) * (tid + 1) / nt);
    if (b0 < b1) compute(gg.reach_start[b0], gg.tile_start[b0], ring, false);
    for (int b = b0; b < b1; ++b) {
      tile_plastic[b] = compute(gg.tile_start[b], gg.tile_start[b + 1], ring, true);
      for (int at = b * gg.tile, end = std::min(np, at + gg.tile); at < end; ++at) {
        const int i = gg.particle_at[at];
        double sum[kQuantities] = {};
        double f[2] = {0, 0};
        for (int k = gg.entry_start[at]; k < gg.entry_start[at + 1]; ++k) {
          const int g = gg.entry[k] >> 2, c = gg.entry[k] & 3;
          const double* r = ring.at(g);
          f[0] += r[kF0 + 2 * c];
          f[1] += r[kF0 + 2 * c + 1];
          for (int m = kStress; m < kQuantities; ++m) sum[m] += r[m];
        }
        t.force[2 * i] = f[0];
        t.force[2 * i + 1] = f[1];
        if (const int m = t.elements[i]; m > 0) {
          const double inv = 1.0 / m;
          t.stress[i] = {sum[kStress] * inv, sum[kStress + 1] * inv, sum[kStress + 2] * inv, sum[kStress + 3] * inv};
          for (int k = 0; k < 3; ++k) t.strain[i][k] += sum[kStrain + k] * inv;
          if constexpr (Plastic) t.plastic_strain[i] += sum[kPlastic] * inv;
        } else if (t.touching_start[i + 1] == t.touching_start[i]) {
          t.stress[i] = Stress{};
        }
      }
    }
  }
  double plastic = 0;
  for (double w : tile_plastic) plastic += w;
  return plastic;
}

}  // namespace cdem::pcmm
