#pragma once
// One VTK frame of a contact relation's point-edge springs (docs/output.md): a line per live
// contact, from the point (a particle's centre or a block vertex) to its foot on the edge.
// Points: two per contact, the point then the foot.
// Cell data: fn, fs (the spring's normal and shear force in the edge's frame, N per m; fn > 0 in
// compression, spring.hpp), force (the force on the point, global axes), broken (1 once the bond
// broke or never was: C = T = 0, P22), at_vertex (1 for the wedge rule's vertex contact),
// d (the point's distance along the normal, m).
#include <string>

#include "cdem/coupling/point_edge_contacts.hpp"

namespace cdem::coupling {

void write_spring_frame(const std::string& path, const PointEdgeContacts& c);

}  // namespace cdem::coupling
