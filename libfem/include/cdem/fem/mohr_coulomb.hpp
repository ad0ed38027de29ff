#pragma once
// Mohr-Coulomb shear yield with a tension cutoff, perfectly plastic, return mapping in principal
// stresses (docs/method.md 6). Stress is positive in tension.
//
// Nine linear planes in principal space:
//   shear    f_ij = (s_i - s_j) + (s_i + s_j) sin(phi) - 2 C cos(phi),  i != j, flow potential with psi;
//   tension  f_ti = s_i - T_eff, associated, T_eff = min(T, C cot(phi)) for phi > 0 (the MC apex caps
//            the cutoff, as in FLAC), T_eff = T for phi = 0.
// The return is sigma = s_trial - sum_a lambda_a D m_a over an active set chosen by trying candidate
// sets in a fixed order (no sector formula that round-off could mislead).
#include <algorithm>

#include "cdem/fem/cst_kernel.hpp"
#include "cdem/fem/material.hpp"

namespace cdem {

// Tolerance relative to the stress scale max(|s|, C, T, 1). Round-off in a return is a few ulps
// times the condition of a <= 3x3 system (well under 1e-13 relative); 1e-11 leaves margin for that
// while being far below any physically meaningful stress difference.
inline constexpr double kMohrCoulombRelTol = 1e-11;

// T_eff: the cutoff may not lie beyond the MC apex C cot(phi) (FLAC's convention); phi = 0 has no
// apex.
inline double mohr_coulomb_tension_limit(const Material& m) {
  if (m.sin_phi > 0) return std::min(m.T, m.C * m.cos_phi / m.sin_phi);
  return m.T;
}

// Principal-space return (any input order). s[3] in/out: principal stresses, tension positive.
// dep[3] out: principal plastic strain increments (zero if elastic). Returns the region.
// Throws std::logic_error if no active set is accepted (not expected to happen).
YieldRegion mohr_coulomb_return_principal(double s[3], const Material& m, double dep[3]);

// Plane-strain tensor return: the in-plane eigen-decomposition of (xx, yy, xy) plus zz (a principal
// direction) gives three principal stresses; they are returned and the tensor is rebuilt with the same
// eigenvectors. Adds the equivalent plastic strain increment sqrt(2/3 e:e) (e the deviatoric part of
// dep) to *dgamma_p when dgamma_p != nullptr. The elastic path only checks admissibility.
YieldRegion mohr_coulomb_return(Stress& s, const Material& m, double* dgamma_p);

// The elastic path's test of mohr_coulomb_return: true when the return leaves the trial as it is
// (admissible, or not finite). The same for kCstLanes trials at once in vector code (elastic[l]
// != 0); both give every trial the same answer, so a lane the batch passes needs no return.
bool mohr_coulomb_admissible(const Stress& trial, const Material& m);
void mohr_coulomb_elastic_lanes(const Stress (&trial)[kCstLanes], const Material& m, long (&elastic)[kCstLanes]);

}  // namespace cdem
