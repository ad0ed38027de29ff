#pragma once
// Mohr-Coulomb shear yield with a tension cutoff, perfectly plastic, return mapping in principal
// stresses (METHOD.md 6). Stress is positive in tension.
//
// Nine linear planes in principal space:
//   shear    f_ij = (s_i - s_j) + (s_i + s_j) sin(phi) - 2 C cos(phi),  i != j, flow potential with psi;
//   tension  f_ti = s_i - T_eff, associated, T_eff = min(T, C cot(phi)) for phi > 0 (the MC apex caps
//            the cutoff, as in FLAC), T_eff = T for phi = 0.
// The return is sigma = s_trial - sum_a lambda_a D m_a over an active set chosen by trying candidate
// sets in a fixed order (no sector formula that round-off could mislead).
#include "cdem/fem/material.hpp"

namespace cdem {

// Principal-space return (any input order). s[3] in/out: principal stresses, tension positive.
// dep[3] out: principal plastic strain increments (zero if elastic). Returns the region.
// Throws std::logic_error if no active set is accepted (not expected to happen).
YieldRegion mohr_coulomb_return_principal(double s[3], const Material& m, double dep[3]);

// Plane-strain tensor return: the in-plane eigen-decomposition of (xx, yy, xy) plus zz (a principal
// direction) gives three principal stresses; they are returned and the tensor is rebuilt with the same
// eigenvectors. Adds the equivalent plastic strain increment sqrt(2/3 e:e) (e the deviatoric part of
// dep) to *dgamma_p when dgamma_p != nullptr. The elastic path only checks admissibility.
YieldRegion mohr_coulomb_return(Stress& s, const Material& m, double* dgamma_p);

}  // namespace cdem
