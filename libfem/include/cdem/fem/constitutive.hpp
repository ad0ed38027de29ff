#pragma once
// The plastic correction P12 for each material model, chosen at compile time so that an elastic
// material takes no return at all (DESIGN.md "What a scene doesn't need is not run").
#include "cdem/fem/material.hpp"
#include "cdem/fem/mohr_coulomb.hpp"

namespace cdem {

// Water-like material (METHOD.md 7): G = 0 keeps the stress isotropic; the mean stress may not
// exceed the tensile strength T (0 by default: water takes no tension).
inline YieldRegion water_return(Stress& s, const Material& m) {
  const double p = (s.xx + s.yy + s.zz) / 3.0;
  if (p <= m.T) {
    s = {p, p, 0.0, p};
    return YieldRegion::elastic;
  }
  s = {m.T, m.T, 0.0, m.T};
  return YieldRegion::tension;
}

template <MaterialModel M>
inline YieldRegion plastic_correction(Stress& s, const Material& m, double* dgamma_p) {
  if constexpr (M == MaterialModel::elastic) {
    (void)s, (void)m, (void)dgamma_p;
    return YieldRegion::elastic;
  } else if constexpr (M == MaterialModel::mohr_coulomb) {
    return mohr_coulomb_return(s, m, dgamma_p);
  } else {
    (void)dgamma_p;
    return water_return(s, m);
  }
}

// Elastic strain energy density of a stress (plane strain, sigma_zz included):
// s_dev : s_dev / (4G) + p^2 / (2K). Water (G = 0) stores only the volumetric part.
inline double strain_energy_density(const Stress& s, const Material& m) {
  const double p = (s.xx + s.yy + s.zz) / 3.0;
  const double dxx = s.xx - p, dyy = s.yy - p, dzz = s.zz - p;
  const double dev2 = dxx * dxx + dyy * dyy + dzz * dzz + 2 * s.xy * s.xy;
  return (m.G > 0 ? dev2 / (4 * m.G) : 0.0) + p * p / (2 * m.K);
}

}  // namespace cdem
