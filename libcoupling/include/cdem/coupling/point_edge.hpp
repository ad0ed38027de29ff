#pragma once
// Point-edge contact geometry of docs/method.md 8 (P17, P18): whether a point touches an edge, and the
// weights that split the contact force between the edge's two nodes. The springs, their history
// and the strength law arrive with the coupling issue.
namespace cdem::coupling {

struct EdgeProjection {
  double d;       // signed distance of the point from the edge line along the outward normal
  double wi, wj;  // weights of the edge's nodes i and j (P18), wi + wj = 1
  bool inside;    // the projection falls inside the edge
};

// Edge from (xi, yi) to (xj, yj) of a counter-clockwise block boundary; the outward normal is
// (dy, -dx) / L.
EdgeProjection project_on_edge(double px, double py, double xi, double yi, double xj, double yj);

}  // namespace cdem::coupling
