#pragma once
// The central difference update of docs/method.md 1, shared by every set of points that moves: block
// nodes and particles. v(n+1/2) = v(n-1/2) + dt F(n) / m, x(n+1) = x(n) + dt v(n+1/2), with each
// degree of freedom free, fixed or driven by a velocity function, local damping, and viscous
// (Lysmer-Kuhlemeyer) dashpots integrated implicitly.
#include <cstdint>
#include <string>
#include <vector>

#include "cdem/fem/boundary.hpp"
#include "cdem/fem/solver.hpp"

namespace cdem {

// How a degree of freedom is driven.
enum class DofKind : std::uint8_t { free = 0, fixed = 1, velocity = 2 };

// A point on a viscous (Lysmer-Kuhlemeyer) boundary: its outward unit normal and its share of the
// boundary length (docs/method.md 10).
struct Dashpot {
  int node;
  double nx, ny, length;
  double rho_cp, rho_cs;  // impedances of the material
};

// How each degree of freedom of a set of points is driven (docs/method.md 10): free, fixed, or by a
// velocity function of time. Shared by block nodes and particles.
struct PointDofs {
  std::vector<DofKind> kind;               // 2 per point
  std::vector<int> function;               // index into functions for a driven dof, else -1
  std::vector<VelocityFunction> functions;

  // Makes every dof of n points free, unless the table already has that size.
  void resize(int n) {
    if (kind.size() == static_cast<std::size_t>(2 * n)) return;
    kind.assign(2 * n, DofKind::free);
    function.assign(2 * n, -1);
  }
  void fix(int point, int comp) {
    kind[2 * point + comp] = DofKind::fixed;
    function[2 * point + comp] = -1;
  }
  int add_function(const VelocityFunction& f) {
    functions.push_back(f);
    return static_cast<int>(functions.size()) - 1;
  }
  void prescribe(int point, int comp, int f) {
    kind[2 * point + comp] = DofKind::velocity;
    function[2 * point + comp] = f;
  }
  bool driven(int d) const { return kind[d] != DofKind::free; }
};

// The flat arrays of n points (2 entries per point where a vector). dashpot_of_node[n] indexes
// dashpots, or is -1.
struct PointArrays {
  int n;
  const double* mass;
  double *x, *v;
  const double *f_int, *f_ext, *f_con;
  double *f_bnd, *reaction;  // written: viscous boundary force and reaction of driven dofs
  const PointDofs* dofs;
  const Dashpot* dashpots;
  const int* dashpot_of_node;
};

// Works of the step, F(n) . (v(n-1/2) + v(n+1/2)) dt / 2 (energy.hpp), and the first point whose
// velocity or position is not finite (-1 if none).
struct MotionSums {
  double external = 0, damping = 0, boundary = 0, contact = 0;
  int bad_point = -1;
  // Accumulates the works of a step (a solver's running totals).
  MotionSums& operator+=(const MotionSums& o) {
    external += o.external, damping += o.damping, boundary += o.boundary, contact += o.contact;
    return *this;
  }
  // Adds these running works to the ledger's damping, boundary, contact and external work.
  void add_to(EnergyLedger& l) const;
};

// One step for all points, in parallel, deterministic (chunked sums).
MotionSums integrate_points(const PointArrays& p, double t, double dt, double alpha);

// The guard's message for a non-finite point (named by `point_name`).
std::string non_finite_message(const PointArrays& p, const StepInfo& s, const std::string& point_name, int point);

}  // namespace cdem
