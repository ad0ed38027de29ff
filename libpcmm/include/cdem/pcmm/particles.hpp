#pragma once
// Particle sets of PCMM (METHOD.md 1-2): every field lives on particles, one contiguous array per
// field (structure of arrays). The contact lists, element builder and forces arrive with the PCMM
// issue; this store is what they will work on.
#include <vector>

namespace cdem::pcmm {

struct ParticleSet {
  std::vector<double> x, v, f;  // 2 per particle, interleaved
  std::vector<double> radius, mass;

  int size() const { return static_cast<int>(radius.size()); }
  // Appends a particle at (px, py) of radius r at rest; returns its index.
  int add(double px, double py, double r);
};

}  // namespace cdem::pcmm
