#pragma once
// Viscous (Lysmer-Kuhlemeyer) non-reflecting boundaries on particles (docs/method.md 10): traction
// -rho c_p v_n normal and -rho c_s v_s tangential, applied on each boundary particle with its share
// of the boundary length, integrated implicitly by the shared motion update (motion.hpp).
//
// The boundary is found from the element system, not from a side's geometry: an edge of the
// particle set's outer edge is an element edge with elements on one side only (PCMM's elements
// overlap, so the block rule "an edge of exactly one triangle" does not hold; the side test does).
// Its outward normal points away from its elements. Each outer edge whose two particles are both
// selected gives each of them half its length; a particle's dashpot has the length and direction
// of the sum of its halves' n L / 2 (as for block nodes).
#include <vector>

#include "cdem/fem/material.hpp"
#include "cdem/fem/motion.hpp"
#include "cdem/pcmm/elements.hpp"
#include "cdem/pcmm/particles.hpp"

namespace cdem::pcmm {

// The dashpots of the `selected` particles (flags, one per particle) on the outer edge of
// `es`, with the impedances of `m`, in particle order.
std::vector<Dashpot> particle_dashpots(const ParticleSet& p, const ElementSystem& es, const std::vector<char>& selected,
                                       const Material& m);

}  // namespace cdem::pcmm
