#pragma once
// The broad phase of point-edge contact (docs/design.md "Candidate lists"): a bin grid over the edges
// gives each point the edges within its reach plus a skin, as compressed rows; the rows are
// rebuilt only when some point or some edge node has moved more than half the skin since the last
// build (LAMMPS's rule: a pair that was farther than reach + skin apart cannot have closed the
// skin while neither end moved more than half of it). No all-pairs search.
#include <vector>

namespace cdem::coupling {

// The geometry the broad phase reads: point positions and reaches, edge node positions, edges as
// node pairs, and a body per point and per edge (a point never touches an edge of its own body).
struct EdgeSearchInput {
  const std::vector<double>* point_x;  // 2 per point
  const std::vector<double>* reach;    // per point: radius + depth + anything else the test allows
  const std::vector<double>* node_x;   // 2 per edge node
  const std::vector<int>* edge_a;      // per edge: its two nodes
  const std::vector<int>* edge_b;
  const std::vector<int>* point_body;
  const std::vector<int>* edge_body;
};

class EdgeCandidates {
 public:
  // Candidates of point p: the edges whose segment lies within reach[p] + skin of it, in
  // increasing edge index (so the order never depends on the grid or on threads).
  void build(const EdgeSearchInput& in, double skin);
  bool needs_rebuild(const EdgeSearchInput& in) const;
  const std::vector<int>& start() const { return start_; }
  const std::vector<int>& index() const { return index_; }
  long builds() const { return builds_; }
  long cells() const { return cells_; }  // of the last build's grid
  // The checkpoint's fields (checkpoint.hpp): the rows and the positions of the last build.
  template <class A, class S> static void fields(A& a, S& s) {
    a("start", s.start_), a("index", s.index_), a("cells", s.cells_), a("point_x", s.point_x_);
    a("node_x", s.node_x_), a("skin", s.skin_), a("builds", s.builds_);
  }

 private:
  std::vector<int> start_, index_;
  long cells_ = 0;
  std::vector<double> point_x_, node_x_;  // positions at the last build
  double skin_ = 0;
  long builds_ = 0;
};

// Squared distance from (px, py) to the segment a-b.
double segment_distance_sq(double px, double py, double ax, double ay, double bx, double by);

// The same rows by brute force over every pair (the tests' reference).
void brute_force_edge_candidates(const EdgeSearchInput& in, double skin, std::vector<int>& start,
                                 std::vector<int>& index);

}  // namespace cdem::coupling
