#pragma once
// One VTK frame of a particle set's contact network (docs/output.md): a line between every pair of
// touching particles (the symmetric touching relation of docs/method.md 2, d < R_i + R_j + delta),
// each pair once.
// Points: the particles (every one, in their order).
// Cell data: gap (d - R_i - R_j, m: negative when the discs overlap), overlap_force (the overlap
// spring's push, N per m, particle_overlap.hpp; 0 where it does not act or the set has none),
// listed (1 if the pair is in the pruned contact list of either particle, the lists elements are
// made from; 0 if the 30-degree rule pruned it from both).
#include <string>

#include "cdem/pcmm/particle_solver.hpp"

namespace cdem::pcmm {

void write_contact_frame(const std::string& path, const ParticleSolver& p);

}  // namespace cdem::pcmm
