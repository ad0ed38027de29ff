#include "cdem/fem/jwl.hpp"

#include <cmath>

#include "cdem/fem/cst_kernel.hpp"

namespace cdem {

namespace {
// The two exponential terms of P25 and their V-derivative at constant E.
struct Cold {
  double f, df;
};
Cold cold_terms(const JwlParams& j, double V) {
  const double e1 = std::exp(-j.R1 * V), e2 = std::exp(-j.R2 * V);
  const double a = j.w / (j.R1 * V), b = j.w / (j.R2 * V);
  Cold c;
  c.f = j.A * (1 - a) * e1 + j.B * (1 - b) * e2;
  // d/dV [(1 - w/(R V)) e^(-R V)] = (w/(R V^2) - R (1 - w/(R V))) e^(-R V)
  c.df = j.A * (a / V - j.R1 * (1 - a)) * e1 + j.B * (b / V - j.R2 * (1 - b)) * e2;
  return c;
}
double isentrope_constant(const JwlParams& j) {
  return j.w * (j.E0 - j.A / j.R1 * std::exp(-j.R1) - j.B / j.R2 * std::exp(-j.R2));
}
}  // namespace

double jwl_pressure(const JwlParams& j, double V, double E) { return cold_terms(j, V).f + j.w * E / V; }

double jwl_sound_speed_sq(const JwlParams& j, double rho0, double V, double E) {
  const Cold c = cold_terms(j, V);
  const double p = c.f + j.w * E / V;
  const double dp_dV_E = c.df - j.w * E / (V * V);
  return std::max(0.0, V * V / rho0 * (j.w * p / V - dp_dV_E));
}

double jwl_omega_max_sq(const JwlParams& j, double rho0, double V, double E, const double xe[6]) {
  const double c2 = V > 0 ? jwl_sound_speed_sq(j, rho0, V, E) : 0.0;
  // A bulk material of unit density and K = c^2: the element eigenvalue 3 c^2 sum |grad N|^2 is
  // then that of the products, whose mass share rho0 S0 / 3 and stiffness rho c^2 S scale alike.
  Material bulk;
  bulk.rho = 1, bulk.K = c2, bulk.G = 0;
  return cst_omega_max_sq(xe, bulk);
}

double jwl_isentrope_pressure(const JwlParams& j, double V) {
  return j.A * std::exp(-j.R1 * V) + j.B * std::exp(-j.R2 * V) + isentrope_constant(j) * std::pow(V, -(1 + j.w));
}

double jwl_isentrope_energy(const JwlParams& j, double V) {
  return j.A / j.R1 * std::exp(-j.R1 * V) + j.B / j.R2 * std::exp(-j.R2 * V) +
         isentrope_constant(j) / j.w * std::pow(V, -j.w);
}

double jwl_hugoniot_pressure(const JwlParams& j, double V) {
  // p = f(V) + (w / V) (E0 + p (1 - V) / 2), solved for p.
  return (cold_terms(j, V).f + j.w * j.E0 / V) / (1 - j.w * (1 - V) / (2 * V));
}

CjState jwl_cj_state(const JwlParams& j, double rho0) {
  const auto d2 = [&](double V) { return jwl_hugoniot_pressure(j, V) / (rho0 * (1 - V)); };
  const double g = (std::sqrt(5.0) - 1) / 2;
  double a = 0.4, b = 1 - 1e-9;
  double c = b - g * (b - a), d = a + g * (b - a);
  for (int it = 0; it < 200 && b - a > 1e-12; ++it) {
    if (d2(c) < d2(d)) b = d;
    else a = c;
    c = b - g * (b - a), d = a + g * (b - a);
  }
  const double V = 0.5 * (a + b);
  return {std::sqrt(d2(V)), V, jwl_hugoniot_pressure(j, V)};
}

}  // namespace cdem
