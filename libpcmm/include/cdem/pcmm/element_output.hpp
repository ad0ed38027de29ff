#pragma once
// One VTK frame of a particle set's element system (docs/output.md): the PCMM elements as
// triangles over the particles, one cell per element (host, b, c), so the copies of a triangle
// that different hosts store are drawn on top of each other, as the method counts them.
// Points: the particles (every one, in their order; a particle in no element is a point of no cell).
// Cell data: sxx, syy, sxy, szz, mean_stress (the element's stress), N (the superposition count,
// docs/method.md 4), cover_weight (1/N under the clique rule, or the even cover's weight: what
// scales the element's mass share and forces), host (the particle whose list stores it).
#include <string>

#include "cdem/pcmm/particle_solver.hpp"

namespace cdem::pcmm {

void write_element_frame(const std::string& path, const ParticleSolver& p);

}  // namespace cdem::pcmm
