#pragma once
// The parameters of one contact relation (METHOD.md 8): the spring stiffnesses K_n and K_s, the
// strength C, T and phi of P22, and the contact-area rule; with the defaults the method leaves
// open, derived from the softer material.
//
// Default stiffness (METHOD.md 8, Open). A contact spring stands for the material between the
// touching point and the edge: a strip of the softer material of width A (the contact area, per
// unit thickness a length) compressed over a length l, whose stiffness is M_soft A / l, with
// M = K + 4G/3 the constrained (P-wave) modulus of 1D compression (for water, G = 0, M = K). For a
// particle A = 2R and l = 2R: the spring is exactly as stiff as the material between two
// neighbouring particles, so a contact neither softens nor stiffens the body at any particle size.
// For a block vertex A = its tributary boundary length and l = the element size behind it, again
// A / l = 1. Hence K_n = M_soft and K_s = G_soft, per unit thickness (N/m per m). Water (G = 0)
// gets K_s = 0: it carries no shear.
#include <cmath>
#include <limits>
#include <string>

#include "cdem/coupling/spring.hpp"
#include "cdem/fem/material.hpp"

namespace cdem::coupling {

struct ContactLaw {
  double kn = 0, ks = 0;       // N/m (per unit thickness)
  double cohesion = 0;         // C, Pa
  double tension = 0;          // T, Pa
  double phi_deg = 0;          // friction angle
  // The contact area A of P22 (a length in 2D). area <= 0: the rule "auto": 2R for a particle,
  // the tributary boundary length (half its two boundary edges) for a block vertex.
  double area = 0;
  // How far behind an edge (inside its body) a point still counts as touching it. <= 0: half the
  // shortest boundary edge of the edge's body, so a point is never taken by the far side of a
  // body, and a point that has sunk this deep is lost (the step or K_n is wrong).
  double depth = 0;

  // The spring parameters for a point of contact area `a` (the law's area if it fixes one).
  SpringParams spring(double a) const {
    return {kn, ks, cohesion, tension, std::tan(phi_deg * std::acos(-1.0) / 180), area > 0 ? area : a};
  }
};

// K_n = M_soft, K_s = G_soft (see above), with the given strength; "auto" area, default depth.
inline ContactLaw default_contact_law(const Material& softer, double cohesion = 0, double tension = 0,
                                      double phi_deg = 0) {
  ContactLaw c;
  c.kn = softer.K + 4.0 * softer.G / 3.0;
  c.ks = softer.G;
  c.cohesion = cohesion, c.tension = tension, c.phi_deg = phi_deg;
  return c;
}

// The softer of two materials: the lower constrained modulus K + 4G/3.
inline const Material& softer(const Material& a, const Material& b) {
  return a.K + 4 * a.G / 3 <= b.K + 4 * b.G / 3 ? a : b;
}

}  // namespace cdem::coupling
