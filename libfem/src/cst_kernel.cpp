#include "cdem/fem/cst_kernel.hpp"

#include <algorithm>
#include <cstring>
#include <numbers>

namespace cdem {

namespace {

// Sums over the corners of the shape-function gradient products: sum (dN/dx)^2, sum (dN/dy)^2,
// sum dN/dx dN/dy. They are all of B B^T that the element eigenvalue needs.
struct GradientSums {
  double bb = 0, cc = 0, bc = 0;
};

GradientSums gradient_sums(const double x[6]) {
  const CstGradients g = cst_gradients(x);
  const double inv = 1.0 / g.twice_area;
  GradientSums s;
  for (int a = 0; a < 3; ++a) {
    const double b = g.b[a] * inv, c = g.c[a] * inv;
    s.bb += b * b;
    s.cc += c * c;
    s.bc += b * c;
  }
  return s;
}

}  // namespace

namespace {

Lanes to_lanes(const double (&a)[kCstLanes]) {
  Lanes v;
  std::memcpy(&v, a, sizeof v);
  return v;
}

}  // namespace

void cst_omega_max_sq_lanes(const double (&x)[6][kCstLanes], const Material& m, double (&w2)[kCstLanes]) {
  // The eigenvalues of B^T D B are those of C = (B B^T) D with, for engineering strains,
  // B B^T = [[sbb, 0, sbc], [0, scc, sbc], [sbc, sbc, sbb + scc]] (the sums over the corners of
  // dN/dx dN/dx, dN/dy dN/dy and dN/dx dN/dy) and D = [[a, l, 0], [l, a, 0], [0, 0, G]],
  // a = K + 4G/3, l = K - 2G/3. Its characteristic polynomial x^3 - c2 x^2 + c1 x - c0 has the
  // invariants c2, c1, c0 below.
  const double a = m.K + 4 * m.G / 3, l = m.K - 2 * m.G / 3, G = m.G, aa_ll = a * a - l * l;
  double c2[kCstLanes], c1[kCstLanes], c0[kCstLanes], start[kCstLanes];
  for (int k = 0; k < kCstLanes; ++k) {
    const double xe[6] = {x[0][k], x[1][k], x[2][k], x[3][k], x[4][k], x[5][k]};
    const CstGradients g = cst_gradients(xe);
    const double inv2 = 1.0 / (g.twice_area * g.twice_area);
    const double sbb = (g.b[0] * g.b[0] + g.b[1] * g.b[1] + g.b[2] * g.b[2]) * inv2;
    const double scc = (g.c[0] * g.c[0] + g.c[1] * g.c[1] + g.c[2] * g.c[2]) * inv2;
    const double sbc = (g.b[0] * g.c[0] + g.b[1] * g.c[1] + g.b[2] * g.c[2]) * inv2;
    const double s = sbb + scc;
    c2[k] = s * (a + G);
    c1[k] = sbb * scc * aa_ll + G * (a * s * s - 2 * sbc * sbc * (a + l));
    c0[k] = s * (sbb * scc - sbc * sbc) * aa_ll * G;
    // All roots are real, so the Laguerre-Samuelson bound mean + sqrt(2) * deviation (n = 3) lies
    // above the largest root, and Newton from there descends monotonically onto it: every iterate
    // is an upper bound, and stopping early only makes dt safer. No trigonometric call, so this
    // can run every step.
    const double mean = c2[k] / 3, var = std::max(0.0, (c2[k] * c2[k] - 2 * c1[k]) / 3 - mean * mean);
    start[k] = std::min(c2[k], mean + std::sqrt(2 * var));
  }
  const Lanes C2 = to_lanes(c2), C1 = to_lanes(c1), C0 = to_lanes(c0);
  Lanes r = to_lanes(start);
  LaneMask busy = LaneMask{} - 1;
  for (int it = 0; it < 20; ++it) {
    const Lanes p = ((r - C2) * r + C1) * r - C0, dp = (3 * r - 2 * C2) * r + C1;
    const LaneMask go = busy & (dp > 0) & (p > 0);  // a lane whose step is not downhill stops
    const Lanes step = p / dp, next = r - step;
    r = go ? next : r;
    busy = go & ~(step <= 1e-5 * next);  // the next step would be ~1e-10 x0: converged
    bool any = false;
    for (int k = 0; k < kCstLanes; ++k) any = any || busy[k] != 0;
    if (!any) break;
  }
  for (int k = 0; k < kCstLanes; ++k) w2[k] = 3.0 / m.rho * r[k];
}

double cst_omega_max_sq(const double x[6], const Material& m) {
  // One element in every lane: the lanes' answers are all the one-element answer.
  double lanes[6][kCstLanes], w2[kCstLanes];
  for (int k = 0; k < 6; ++k) std::fill_n(lanes[k], kCstLanes, x[k]);
  cst_omega_max_sq_lanes(lanes, m, w2);
  return w2[0];
}

namespace {

// Largest eigenvalue of a symmetric 3x3 matrix (trigonometric method of O. K. Smith, 1961).
double sym3_max_eigenvalue(const double a[3][3]) {
  const double p1 = a[0][1] * a[0][1] + a[0][2] * a[0][2] + a[1][2] * a[1][2];
  const double q = (a[0][0] + a[1][1] + a[2][2]) / 3.0;
  const double p2 = (a[0][0] - q) * (a[0][0] - q) + (a[1][1] - q) * (a[1][1] - q) +
                    (a[2][2] - q) * (a[2][2] - q) + 2 * p1;
  if (p2 <= 0) return q;
  const double p = std::sqrt(p2 / 6.0);
  double b[3][3];
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) b[i][j] = (a[i][j] - (i == j ? q : 0.0)) / p;
  const double det = b[0][0] * (b[1][1] * b[2][2] - b[1][2] * b[2][1]) -
                     b[0][1] * (b[1][0] * b[2][2] - b[1][2] * b[2][0]) +
                     b[0][2] * (b[1][0] * b[2][1] - b[1][1] * b[2][0]);
  const double r = std::clamp(det / 2.0, -1.0, 1.0);
  return q + 2 * p * std::cos(std::acos(r) / 3.0);
}

}  // namespace

double cst_omega_max_sq_reference(const double x[6], const Material& m) {
  const auto [sbb, scc, sbc] = gradient_sums(x);
  // B B^T for engineering strains (exx, eyy, gxy).
  const double bbt[3][3] = {{sbb, 0, sbc}, {0, scc, sbc}, {sbc, sbc, sbb + scc}};
  // D^(1/2) from D's eigenpairs: (1,1,0)/sqrt2 -> 2K + 2G/3, (1,-1,0)/sqrt2 -> 2G, (0,0,1) -> G.
  const double r1 = std::sqrt(2 * m.K + 2 * m.G / 3), r2 = std::sqrt(2 * m.G), r3 = std::sqrt(m.G);
  const double h = 0.5 * (r1 + r2), d = 0.5 * (r1 - r2);
  const double dh[3][3] = {{h, d, 0}, {d, h, 0}, {0, 0, r3}};
  double t[3][3] = {}, s[3][3] = {};
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      for (int k = 0; k < 3; ++k) t[i][j] += dh[i][k] * bbt[k][j];
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      for (int k = 0; k < 3; ++k) s[i][j] += t[i][k] * dh[k][j];
  return 3.0 / m.rho * sym3_max_eigenvalue(s);
}

}  // namespace cdem
