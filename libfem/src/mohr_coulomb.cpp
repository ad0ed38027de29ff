// Mohr-Coulomb + tension cutoff return mapping (docs/method.md 6). See mohr_coulomb.hpp for the model.
//
// docs/method.md 6 names three pitfalls; how each is avoided here:
//  - round-off choosing the return sector: no sector formula. The trial is sorted, and candidate active
//    sets are tried in a fixed order; a set is accepted only if its multipliers are non-negative and its
//    result satisfies all nine planes. Near a sector boundary either neighbouring set passes only when
//    the two results agree to the tolerance, so a round-off-level change in the trial cannot move the
//    result by more than round-off.
//  - an unmapped intermediate stress in the tension return: the correction is the full vector
//    lambda D m, so s2 (and every other component) moves by the Lame term too.
//  - phi = 0 dividing by zero: the only division by sin(phi) is the apex cap, guarded by sin(phi) > 0;
//    the dependent Tresca plane triple is a singular system and is skipped.
#include "cdem/fem/mohr_coulomb.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace cdem {

namespace {

// A pivot this small relative to the system's largest entry means the planes are (numerically)
// dependent, e.g. the three Tresca planes at phi = 0, whose normals sum to zero in pairs.
constexpr double kSingular = 1e-12;

double stress_scale(const double s[3], const Material& m) {
  return std::max({std::abs(s[0]), std::abs(s[1]), std::abs(s[2]), std::abs(m.C), std::abs(m.T), 1.0});
}

// Largest of the nine yield functions (six MC orderings, three tension planes) at s.
double max_yield(const double s[3], const Material& m, double t_eff) {
  const double kmc = 2 * m.C * m.cos_phi;
  double f = -1e300;
  for (int i = 0; i < 3; ++i) {
    f = std::max(f, s[i] - t_eff);
    for (int j = 0; j < 3; ++j)
      if (i != j) f = std::max(f, (s[i] - s[j]) + (s[i] + s[j]) * m.sin_phi - kmc);
  }
  return f;
}

// One candidate plane in the sorted frame (s1 >= s2 >= s3): f = n . s - k, flow direction mflow.
struct Plane {
  double n[3];
  double mflow[3];
  double k;
  bool shear;
};

// Solves A x = b (n <= 3) by Gaussian elimination with partial pivoting. False if singular.
bool solve_small(int n, double A[3][3], double b[3], double x[3]) {
  double amax = 0;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) amax = std::max(amax, std::abs(A[i][j]));
  if (amax == 0) return false;
  for (int c = 0; c < n; ++c) {
    int p = c;
    for (int r = c + 1; r < n; ++r)
      if (std::abs(A[r][c]) > std::abs(A[p][c])) p = r;
    if (std::abs(A[p][c]) <= kSingular * amax) return false;
    if (p != c) {
      for (int j = 0; j < n; ++j) std::swap(A[c][j], A[p][j]);
      std::swap(b[c], b[p]);
    }
    for (int r = c + 1; r < n; ++r) {
      const double l = A[r][c] / A[c][c];
      for (int j = c; j < n; ++j) A[r][j] -= l * A[c][j];
      b[r] -= l * b[c];
    }
  }
  for (int r = n - 1; r >= 0; --r) {
    double v = b[r];
    for (int j = r + 1; j < n; ++j) v -= A[r][j] * x[j];
    x[r] = v / A[r][r];
  }
  return true;
}

YieldRegion classify(int n_shear, int n_tension) {
  if (n_shear == 3 || n_tension == 3) return YieldRegion::apex;
  if ((n_shear > 0 && n_tension > 0) || n_tension == 2) return YieldRegion::corner;
  if (n_shear == 2) return YieldRegion::shear_edge;
  if (n_shear == 1) return YieldRegion::shear;
  return YieldRegion::tension;
}

// The plastic return for a trial already known to be inadmissible.
YieldRegion return_plastic(double s[3], const Material& m, double dep[3], double t_eff, double tol) {
  // Sort descending, keeping the permutation: t[k] = s[perm[k]]. Ties keep input order (stable),
  // so the choice is deterministic.
  int perm[3] = {0, 1, 2};
  std::stable_sort(perm, perm + 3, [&](int a, int b) { return s[a] > s[b]; });
  const double t[3] = {s[perm[0]], s[perm[1]], s[perm[2]]};

  // The six planes that can be active in the ordered sextant: f_13, f_12, f_23, t1, t2, t3.
  const double sp = m.sin_phi, sq = m.sin_psi, kmc = 2 * m.C * m.cos_phi;
  const Plane planes[6] = {
      {{1 + sp, 0, -1 + sp}, {1 + sq, 0, -1 + sq}, kmc, true},  // f_13 (the MC criterion)
      {{1 + sp, -1 + sp, 0}, {1 + sq, -1 + sq, 0}, kmc, true},  // f_12 (extension edge s2 = s3)
      {{0, 1 + sp, -1 + sp}, {0, 1 + sq, -1 + sq}, kmc, true},  // f_23 (compression edge s1 = s2)
      {{1, 0, 0}, {1, 0, 0}, t_eff, false},                     // t1
      {{0, 1, 0}, {0, 1, 0}, t_eff, false},                     // t2
      {{0, 0, 1}, {0, 0, 1}, t_eff, false},                     // t3
  };

  // D m_a with D = (K - 2G/3) 1 1^T + 2G I; the planes are linear and D constant, so the trial yield
  // values and A_ba = n_b . D m_a fix every candidate's multipliers (docs/method.md 6).
  const double lame = m.K - 2 * m.G / 3;
  double Dm[6][3], ftr[6], Afull[6][6];
  for (int a = 0; a < 6; ++a) {
    const double* mf = planes[a].mflow;
    const double tr = mf[0] + mf[1] + mf[2];
    for (int i = 0; i < 3; ++i) Dm[a][i] = lame * tr + 2 * m.G * mf[i];
    const double* n = planes[a].n;
    ftr[a] = n[0] * t[0] + n[1] * t[1] + n[2] * t[2] - planes[a].k;
  }
  for (int b = 0; b < 6; ++b)
    for (int a = 0; a < 6; ++a) {
      const double* n = planes[b].n;
      Afull[b][a] = n[0] * Dm[a][0] + n[1] * Dm[a][1] + n[2] * Dm[a][2];
    }

  // Tries the active set idx[0..n); on success writes the result back in input order.
  YieldRegion region = YieldRegion::elastic;
  auto try_set = [&](const int* idx, int n) -> bool {
    double A[3][3], rhs[3], lam[3];
    for (int r = 0; r < n; ++r) {
      rhs[r] = ftr[idx[r]];
      for (int c = 0; c < n; ++c) A[r][c] = Afull[idx[r]][idx[c]];
    }
    if (!solve_small(n, A, rhs, lam)) return false;
    // lambda_a * A_aa is the stress-scale drop of plane a's own function: compare it with tol.
    for (int r = 0; r < n; ++r)
      if (lam[r] * Afull[idx[r]][idx[r]] < -tol) return false;
    double sig[3] = {t[0], t[1], t[2]}, de[3] = {0, 0, 0};
    for (int r = 0; r < n; ++r)
      for (int i = 0; i < 3; ++i) {
        sig[i] -= lam[r] * Dm[idx[r]][i];
        de[i] += lam[r] * planes[idx[r]].mflow[i];
      }
    if (!(max_yield(sig, m, t_eff) <= tol)) return false;  // all nine planes; also rejects NaN
    int n_shear = 0, n_tension = 0;
    for (int r = 0; r < n; ++r) (planes[idx[r]].shear ? n_shear : n_tension)++;
    for (int k = 0; k < 3; ++k) {
      s[perm[k]] = sig[k];
      dep[perm[k]] = de[k];
    }
    // At the apex the multipliers are not unique (more than three planes meet there; e.g. {f_23, t1,
    // t3} can reproduce a hydrostatic return), so report the apex from the result itself: all three
    // principal stresses at the cutoff. dep is unique regardless, since D dep = s_trial - sigma.
    if (std::min({sig[0], sig[1], sig[2]}) >= t_eff - tol) n_tension = 3;  // all three at T_eff
    region = classify(n_shear, n_tension);
    return true;
  };

  // Fixed order: all single planes, then pairs, then triples (lexicographic in the plane order
  // above). Smallest sets first, so a plane with no work to do is not reported as active.
  for (int i = 0; i < 6; ++i) {
    const int idx[1] = {i};
    if (try_set(idx, 1)) return region;
  }
  for (int i = 0; i < 6; ++i)
    for (int j = i + 1; j < 6; ++j) {
      const int idx[2] = {i, j};
      if (try_set(idx, 2)) return region;
    }
  for (int i = 0; i < 6; ++i)
    for (int j = i + 1; j < 6; ++j)
      for (int k = j + 1; k < 6; ++k) {
        const int idx[3] = {i, j, k};
        if (try_set(idx, 3)) return region;
      }

  std::ostringstream msg;
  msg.precision(17);
  msg << "mohr_coulomb_return_principal: no active set accepted for trial (" << t[0] << ", " << t[1]
      << ", " << t[2] << ") with C = " << m.C << ", T_eff = " << t_eff << ", phi = " << m.phi_deg
      << ", psi = " << m.psi_deg;
  throw std::logic_error(msg.str());
}

}  // namespace

YieldRegion mohr_coulomb_return_principal(double s[3], const Material& m, double dep[3]) {
  dep[0] = dep[1] = dep[2] = 0;
  const double t_eff = mohr_coulomb_tension_limit(m);
  const double tol = kMohrCoulombRelTol * stress_scale(s, m);
  if (max_yield(s, m, t_eff) <= tol) return YieldRegion::elastic;
  return return_plastic(s, m, dep, t_eff, tol);
}

YieldRegion mohr_coulomb_return(Stress& st, const Material& m, double* dgamma_p) {
  // Fast elastic path: admissibility only, the tensor is left untouched.
  if (mohr_coulomb_admissible(st, m)) return YieldRegion::elastic;
  // In-plane principal stresses from Mohr's circle: centre c, radius r (a plain square root, as
  // in the test); if h and xy are subnormal r may underflow to 0, which the rebuild below handles.
  const double c = 0.5 * (st.xx + st.yy), h = 0.5 * (st.xx - st.yy);
  const double r = std::sqrt(h * h + st.xy * st.xy);
  double s[3] = {c + r, c - r, st.zz};
  const double t_eff = mohr_coulomb_tension_limit(m);
  const double tol = kMohrCoulombRelTol * stress_scale(s, m);

  double dep[3] = {0, 0, 0};
  const YieldRegion region = return_plastic(s, m, dep, t_eff, tol);

  // Rebuild with the trial eigenvectors: s[0] acts along angle theta, cos 2theta = h/r,
  // sin 2theta = xy/r. When r == 0 every in-plane direction is principal; take theta = 0.
  // |h/r| <= 1 whenever r > 0 (even subnormal), so no NaN can arise.
  const double c2 = r > 0 ? h / r : 1.0, s2 = r > 0 ? st.xy / r : 0.0;
  const double cn = 0.5 * (s[0] + s[1]), rn = 0.5 * (s[0] - s[1]);
  st.xx = cn + rn * c2;
  st.yy = cn - rn * c2;
  st.xy = rn * s2;
  st.zz = s[2];

  if (dgamma_p != nullptr) {
    const double mean = (dep[0] + dep[1] + dep[2]) / 3;
    const double e0 = dep[0] - mean, e1 = dep[1] - mean, e2 = dep[2] - mean;
    *dgamma_p += std::sqrt(2.0 / 3.0 * (e0 * e0 + e1 * e1 + e2 * e2));
  }
  return region;
}

}  // namespace cdem
