#pragma once
// Particle sets of PCMM (docs/method.md 1-2): every field lives on particles, one contiguous array per
// field (structure of arrays).
#include <array>
#include <string>
#include <vector>

#include "cdem/fem/material.hpp"

namespace cdem::pcmm {

// One disc: centre and radius (what the packing generators and readers produce).
struct Disc {
  double x, y, r;
};

struct ParticleSet {
  std::vector<double> x0, x, v;          // reference and current position, velocity: 2 per particle
  std::vector<double> radius, mass;
  std::vector<Stress> stress;            // particle stress (P16)
  std::vector<std::array<double, 3>> strain;  // particle strain xx, yy, xy (P15)
  std::vector<double> plastic_strain;    // accumulated equivalent plastic strain

  int size() const { return static_cast<int>(radius.size()); }
  // Appends a particle at rest, stress-free; returns its index.
  int add(const Disc& d);
};

}  // namespace cdem::pcmm
