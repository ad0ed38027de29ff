#pragma once
// The parameters of one contact relation (docs/method.md 8): the spring stiffnesses K_n and K_s, the
// strength C, T and phi of P22, and the contact-area rule; with the defaults the method leaves
// open, derived from the softer material.
//
// Default stiffness (docs/method.md 8, Open). A contact spring stands for the material between the
// touching point and the edge: a strip of the softer material of width A (the contact area, per
// unit thickness a length) compressed over a length l, whose stiffness is M_soft A / l, with
// M = K + 4G/3 the constrained (P-wave) modulus of 1D compression (for water, G = 0, M = K). For a
// particle A = 2R and l = 2R: the spring is exactly as stiff as the material between two
// neighbouring particles, so a contact neither softens nor stiffens the body at any particle size.
// For a block vertex A = its tributary boundary length and l = the element size behind it, again
// A / l = 1. Hence K_n = M_soft and K_s = G_soft, per unit thickness (N/m per m). Water (G = 0)
// gets K_s = 0: it carries no shear.
//
// Between blocks (block vertices against block edges) no material stands between the two faces:
// the spring is a penalty that only keeps them apart, and any stiffness that keeps the overlap
// far below the element size does. As stiff as the elements, it adds their frequency to the
// vertex's (the frequencies add, point_edge_contacts.cpp) and sets the step: in case F's stack the
// block-block springs cut it to 0.37 x the blocks' own. So vertex-edge contact takes
// kVertexPenalty = 0.1 of that stiffness, the default penalty scale of LS-DYNA's contacts
// (SLSFAC = 0.1) for the same reason; a 10 cm block under a four-block stack then overlaps by
// about 1e-6 m.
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

inline constexpr double kVertexPenalty = 0.1;

// K_n = M_soft, K_s = G_soft (see above; times kVertexPenalty when the points are block vertices),
// with the given strength; "auto" area, default depth.
inline ContactLaw default_contact_law(const Material& softer, double cohesion = 0, double tension = 0,
                                      double phi_deg = 0, bool vertex_points = false) {
  ContactLaw c;
  const double scale = vertex_points ? kVertexPenalty : 1.0;
  c.kn = scale * (softer.K + 4.0 * softer.G / 3.0);
  c.ks = scale * softer.G;
  c.cohesion = cohesion, c.tension = tension, c.phi_deg = phi_deg;
  return c;
}

// The softer of two materials: the lower constrained modulus K + 4G/3.
inline const Material& softer(const Material& a, const Material& b) {
  return a.K + 4 * a.G / 3 <= b.K + 4 * b.G / 3 ? a : b;
}

}  // namespace cdem::coupling
