#include "cdem/fem/material.hpp"

#include <cmath>
#include <numbers>

namespace cdem {

double bulk_modulus(double E, double nu) { return E / (3 * (1 - 2 * nu)); }
double shear_modulus(double E, double nu) { return E / (2 * (1 + nu)); }

double Material::p_wave_speed() const { return std::sqrt((K + 4.0 * G / 3.0) / rho); }
double Material::s_wave_speed() const { return std::sqrt(G / rho); }

void Material::finalize() {
  constexpr double deg = std::numbers::pi / 180.0;
  sin_phi = std::sin(phi_deg * deg);
  cos_phi = std::cos(phi_deg * deg);
  sin_psi = std::sin(psi_deg * deg);
}

}  // namespace cdem
