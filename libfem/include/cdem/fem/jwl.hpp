#pragma once
// The JWL equation of state of detonation products (docs/method.md 7, P25), with V the relative volume
// rho0/rho and E the internal energy per unit initial volume:
//   p(V, E) = A (1 - w/(R1 V)) e^(-R1 V) + B (1 - w/(R2 V)) e^(-R2 V) + w E / V.
// Free functions over the parameters, shared by every solver that carries explosive.
#include <algorithm>
#include <cmath>

#include "cdem/fem/material.hpp"

namespace cdem {

double jwl_pressure(const JwlParams& j, double V, double E);

// Squared isentropic sound speed c^2 = dp/drho at constant entropy, with dE = -p dV:
// c^2 = (V^2 / rho0) (w p / V - dp/dV|_E). Feeds the stable time step (docs/method.md 11).
double jwl_sound_speed_sq(const JwlParams& j, double rho0, double V, double E);

// omega^2 of a constant-strain triangle at positions xe carrying products at (V, E), for the stable
// step (docs/method.md 11): the element eigenvalue of a bulk material with the products' current sound
// speed (taken at burn fraction 1, an upper bound); no pressure (0) when V <= 0.
double jwl_omega_max_sq(const JwlParams& j, double rho0, double V, double E, const double xe[6]);

// The programmed burn (docs/method.md 7, Open): the front leaves the detonation point at time t0 at the
// material's D and reaches a point at distance r at t0 + r / D; the burn fraction there then rises
// linearly from 0 to 1 over `ramp` seconds (the front's time to cross `burn_cells` cells). The
// solvers keep the largest value seen, so it never falls.
inline double jwl_arrival(const JwlParams& j, double t0, double r) { return t0 + r / j.D; }
inline double jwl_burn_fraction(double t, double arrival, double ramp) {
  return std::clamp((t - arrival) / ramp, 0.0, 1.0);
}

// The isentrope through (V = 1, E0): p_s = A e^(-R1 V) + B e^(-R2 V) + C V^-(1+w) and
// E_s = A/R1 e^(-R1 V) + B/R2 e^(-R2 V) + C/w V^-w, with C from E_s(1) = E0. p_s = -dE_s/dV, and
// p(V, E_s(V)) = p_s(V).
double jwl_isentrope_pressure(const JwlParams& j, double V);
double jwl_isentrope_energy(const JwlParams& j, double V);

// The Chapman-Jouguet point of the products (docs/method.md 7, Open): on the products' Hugoniot
// E = E0 + p (1 - V) / 2, the state where the Rayleigh line p = rho0 D^2 (1 - V) is tangent, i.e.
// where D^2 = p_H(V) / (rho0 (1 - V)) is least. Found by golden-section search on V in (0.4, 1).
struct CjState {
  double D, V, p;
};
CjState jwl_cj_state(const JwlParams& j, double rho0);
// The pressure on the products' Hugoniot at relative volume V.
double jwl_hugoniot_pressure(const JwlParams& j, double V);

}  // namespace cdem
