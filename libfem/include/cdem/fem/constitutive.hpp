#pragma once
// The plastic correction P12 for each material model, chosen at compile time so that an elastic
// material takes no return at all (docs/design.md "What a scene doesn't need is not run").
#include "cdem/fem/material.hpp"
#include "cdem/fem/mohr_coulomb.hpp"

namespace cdem {

// Water-like material (docs/method.md 7): G = 0 keeps the stress isotropic; the mean stress may not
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

// Plastic work density of one return: the returned stress times the plastic strain increment
// C^-1 (trial - returned). Non-negative for a return onto the yield surface (docs/method.md 6), so the
// ledger's plastic dissipation is measured, not inferred from the balance.
inline double plastic_work_density(const Stress& trial, const Stress& s, const Material& m) {
  const Stress d{trial.xx - s.xx, trial.yy - s.yy, trial.xy - s.xy, trial.zz - s.zz};
  const double p = (d.xx + d.yy + d.zz) / 3.0;
  const double vol = p / (3 * m.K), dev = m.G > 0 ? 1.0 / (2 * m.G) : 0.0;
  const double exx = (d.xx - p) * dev + vol, eyy = (d.yy - p) * dev + vol, ezz = (d.zz - p) * dev + vol;
  const double exy = d.xy * dev;
  return s.xx * exx + s.yy * eyy + s.zz * ezz + 2 * s.xy * exy;
}

}  // namespace cdem
