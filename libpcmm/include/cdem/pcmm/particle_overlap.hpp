#pragma once
// Overlap springs between the particles of one set (METHOD.md 2, Open; README "Water").
//
// Why: PCMM resists motion only through its elements, and with G = 0 (the water of CASES.md F)
// an element resists only a change of area. Two particles can then close on each other at no
// cost while the third corner moves out; once their edge is shorter than P3 allows, the element
// is deleted and nothing at all keeps them apart. Measured on a water column at rest in a closed
// box (1.4 m, K = 5.49 MPa): 4072 pairs overlapping by more than 60% of R_i + R_j and the top
// down from 1.4 m to 1.03 m by t = 0.4 s, the column falling through itself. PCMM is built on
// the DEM's particles, so the DEM's own remedy closes the gap: a linear normal spring on every
// pair that overlaps, f = k (R_i + R_j - d) along the centre line, no friction, no history.
//
// A solid resists those modes through G while it is elastic, and its particles overlap by no more
// than its strain (0.2% of R_i + R_j in case D's soil at rest): a spring from the first touch
// would stiffen it. So the spring may start at an onset: it acts once a pair overlaps by more
// than `onset` (R_i + R_j), with f = k ((1 - onset)(R_i + R_j) - d). Soil that flows plastically
// has lost its shear stiffness as the water has, and goes the same way without them (measured
// in case D with the rigid blade: 326 pairs more than 60% into each other at t = 3 s).
//
// The force depends on the positions only, so it is conservative; it enters f_con and the
// ledger counts its work as contact energy. Each particle sums the pushes of its own touching
// list (the relation is symmetric), a gather: deterministic on any thread count.
#include <vector>

#include "cdem/pcmm/contacts.hpp"

namespace cdem::pcmm {

// The springs of one particle set: stiffness k (N/m per m of thickness; 0 for none) and onset.
struct OverlapSprings {
  double k = 0, onset = 0;
};

// Adds k ((1 - onset)(R_i + R_j) - d) n_ij to f (2 per particle) for every pair of `touching`
// closer than (1 - onset)(R_i + R_j).
void add_overlap_forces(const ContactLists& touching, const std::vector<double>& x, const std::vector<double>& r,
                        const OverlapSprings& springs, std::vector<double>& f);

// The springs' largest frequency bound, omega^2 <= 2 k n_i / m_i (Gershgorin over the pairs that
// touch now: any of them may overlap before the next estimate), and the particle that sets it;
// {0, -1} without touching pairs.
struct OverlapOmega {
  double omega_sq;
  int particle;
};
OverlapOmega overlap_omega_max_sq(const ContactLists& touching, const std::vector<double>& mass, double k);

}  // namespace cdem::pcmm
