#pragma once
// The incremental contact spring of docs/method.md 8 (P21, P22), shared by every point-edge pair:
// particle-edge, block vertex-edge, and particle or vertex against a rigid wall. Forces are in the
// edge's local frame: F_n along the edge's outward normal, positive in compression; F_s along the
// edge's tangent (from node i to node j).
#include <algorithm>
#include <cmath>

namespace cdem::coupling {

// Stiffnesses and strength of one contact. `area` is the contact area A of P22 (per unit
// thickness in 2D: a length).
struct SpringParams {
  double kn = 0, ks = 0;          // N/m
  double cohesion = 0;            // C, Pa
  double tension = 0;             // T, Pa
  double tan_phi = 0;             // tan of the friction angle
  double area = 0;                // A, m (2D)
};

// What a spring remembers between steps (its history, keyed by the pair's identity).
struct SpringState {
  double fn = 0, fs = 0;  // N
  bool broken = false;    // once broken in tension or shear, C = T = 0 from the next step on (P22)
};

// What the strength law did this step.
enum class SpringEvent { none, slid, broke_tension };

// P21 then P22: adds the spring increments for the relative displacement increment (ddn along the
// normal, dds along the tangent, both of the point relative to the edge), then applies the
// strength law. Returns what happened; `slip_work` (if given) receives the elastic energy that a
// shear cap removes from the spring, (F_s_trial^2 - F_s^2) / (2 ks), which sliding dissipates.
inline SpringEvent spring_update(SpringState& s, const SpringParams& p, double ddn, double dds,
                                 double* slip_work = nullptr) {
  if (slip_work) *slip_work = 0;
  const double c = s.broken ? 0.0 : p.cohesion * p.area;
  const double t = s.broken ? 0.0 : p.tension * p.area;
  s.fn -= p.kn * ddn;
  s.fs -= p.ks * dds;
  if (-s.fn > t) {  // tension beyond the strength (or any tension once broken): the pair lets go
    const bool was_bonded = !s.broken;
    s.fn = s.fs = 0;
    s.broken = true;
    return was_bonded && t > 0 ? SpringEvent::broke_tension : SpringEvent::none;
  }
  const double cap = std::max(0.0, s.fn * p.tan_phi + c);
  if (std::abs(s.fs) > cap) {
    const double trial = s.fs;
    s.fs = std::copysign(cap, trial);
    if (slip_work && p.ks > 0) *slip_work = 0.5 * (trial * trial - cap * cap) / p.ks;
    s.broken = true;
    return SpringEvent::slid;
  }
  return SpringEvent::none;
}

}  // namespace cdem::coupling
