#pragma once
// The central difference update of METHOD.md 1, shared by every set of points that moves: block
// nodes and particles. v(n+1/2) = v(n-1/2) + dt F(n) / m, x(n+1) = x(n) + dt v(n+1/2), with each
// degree of freedom free, fixed or driven by a velocity function, local damping, and viscous
// (Lysmer-Kuhlemeyer) dashpots integrated implicitly.
#include <cstdint>
#include <string>

#include "cdem/fem/boundary.hpp"
#include "cdem/fem/solver.hpp"

namespace cdem {

// How a degree of freedom is driven.
enum class DofKind : std::uint8_t { free = 0, fixed = 1, velocity = 2 };

// A point on a viscous (Lysmer-Kuhlemeyer) boundary: its outward unit normal and its share of the
// boundary length (METHOD.md 10).
struct Dashpot {
  int node;
  double nx, ny, length;
  double rho_cp, rho_cs;  // impedances of the material
};

// The flat arrays of n points (2 entries per point where a vector). dashpot_of_node[n] indexes
// dashpots, or is -1.
struct PointArrays {
  int n;
  const double* mass;
  double *x, *v;
  const double *f_int, *f_ext, *f_con;
  double *f_bnd, *reaction;  // written: viscous boundary force and reaction of driven dofs
  const DofKind* dof;
  const int* dof_function;
  const VelocityFunction* functions;
  const Dashpot* dashpots;
  const int* dashpot_of_node;
};

// Works of the step, F(n) . (v(n-1/2) + v(n+1/2)) dt / 2 (energy.hpp), and the first point whose
// velocity or position is not finite (-1 if none).
struct MotionSums {
  double external = 0, damping = 0, boundary = 0, contact = 0;
  int bad_point = -1;
};

// One step for all points, in parallel, deterministic (chunked sums).
MotionSums integrate_points(const PointArrays& p, double t, double dt, double alpha);

// The guard's message for a non-finite point (named by `point_name`).
std::string non_finite_message(const PointArrays& p, const StepInfo& s, const std::string& point_name, int point);

}  // namespace cdem
