#include "cdem/fem/cst_kernel.hpp"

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

double cst_omega_max_sq(const double x[6], const Material& m) {
  const auto [sbb, scc, sbc] = gradient_sums(x);
  // The eigenvalues of B^T D B are those of C = (B B^T) D with, for engineering strains,
  // B B^T = [[sbb, 0, sbc], [0, scc, sbc], [sbc, sbc, sbb + scc]] and
  // D = [[a, l, 0], [l, a, 0], [0, 0, G]], a = K + 4G/3, l = K - 2G/3. Its characteristic
  // polynomial x^3 - c2 x^2 + c1 x - c0 has these invariants:
  const double a = m.K + 4 * m.G / 3, l = m.K - 2 * m.G / 3, G = m.G, s = sbb + scc;
  const double c2 = s * (a + G);
  const double c1 = sbb * scc * (a * a - l * l) + G * (a * s * s - 2 * sbc * sbc * (a + l));
  const double c0 = s * (sbb * scc - sbc * sbc) * (a * a - l * l) * G;
  // All roots are real, so the Laguerre-Samuelson bound mean + sqrt(2) * deviation (n = 3) lies
  // above the largest root, and Newton from there descends monotonically onto it: every iterate
  // is an upper bound, and stopping early only makes dt safer. No trigonometric call, so this can
  // run every step.
  const double mean = c2 / 3, var = std::max(0.0, (c2 * c2 - 2 * c1) / 3 - mean * mean);
  double x0 = std::min(c2, mean + std::sqrt(2 * var));
  for (int it = 0; it < 20; ++it) {
    const double p = ((x0 - c2) * x0 + c1) * x0 - c0;
    const double dp = (3 * x0 - 2 * c2) * x0 + c1;
    if (!(dp > 0) || !(p > 0)) break;
    const double step = p / dp;
    x0 -= step;
    if (step <= 1e-5 * x0) break;  // the next step would be ~1e-10 x0: converged
  }
  return 3.0 / m.rho * x0;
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
