#include "cdem/coupling/blade_contact.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>

#include "cdem/coupling/point_edge.hpp"
#include "cdem/fem/errors.hpp"

namespace cdem::coupling {

SoilBladeContact::SoilBladeContact(pcmm::ParticleSolver& soil, BlockSolver& blade, const ContactLaw& law,
                                   bool blade_driven)
    : soil_(soil), blade_(blade), law_(law), tan_phi_(std::tan(law.phi_deg * M_PI / 180)) {
  if (!(law.kn > 0) || !(law.ks >= 0)) throw InputError("soil-blade contact: kn must be > 0 and ks >= 0");
  // Boundary edges: those of exactly one triangle, kept in their triangle's (counter-clockwise)
  // order, so that the outward normal is (dy, -dx) / L (point_edge.hpp).
  std::map<std::pair<int, int>, int> count;
  for (const auto& t : blade.tri)
    for (int k = 0; k < 3; ++k) ++count[{std::min(t[k], t[(k + 1) % 3]), std::max(t[k], t[(k + 1) % 3])}];
  for (const auto& t : blade.tri)
    for (int k = 0; k < 3; ++k) {
      const int a = t[k], b = t[(k + 1) % 3];
      if (count[{std::min(a, b), std::max(a, b)}] == 1) edges_.push_back({a, b});
    }
  const int n = soil.size();
  spring_.assign(n, {});
  node_i_.assign(n, -1);
  node_j_.assign(n, -1);
  wi_.assign(n, 0.0);
  force_.assign(2 * n, 0.0);
  // The spring's stable step, from the smallest masses (they do not change).
  double mp = std::numeric_limits<double>::infinity(), mn = mp;
  int arg = 0;
  for (int i = 0; i < n; ++i)
    if (soil.p.mass[i] < mp) mp = soil.p.mass[i], arg = i;
  if (!blade_driven)
    for (const auto& e : edges_) mn = std::min({mn, blade.mass[e[0]], blade.mass[e[1]]});
  const double mu = 1.0 / (1.0 / mp + 1.0 / mn);
  dt_.dt = 2 * std::sqrt(mu / law.kn);
  dt_.limited_by = "soil-blade contact spring (" + soil.particle_name(arg) + ")";
}

DtEstimate SoilBladeContact::stable_dt() const { return dt_; }

void SoilBladeContact::build_edge_grid() {
  double rmax = 0;
  for (double r : soil_.p.radius) rmax = std::max(rmax, r);
  double lo[2] = {1e300, 1e300}, hi[2] = {-1e300, -1e300}, lmax = 0;
  const std::vector<double>& x = blade_.x;
  for (const auto& e : edges_) {
    for (int c = 0; c < 2; ++c)
      for (int k : e) lo[c] = std::min(lo[c], x[2 * k + c]), hi[c] = std::max(hi[c], x[2 * k + c]);
    lmax = std::max(lmax, std::hypot(x[2 * e[1]] - x[2 * e[0]], x[2 * e[1] + 1] - x[2 * e[0] + 1]));
  }
  cell_ = std::max(lmax, 2 * rmax);
  for (int c = 0; c < 2; ++c) {
    grid_lo_[c] = lo[c] - rmax;
    grid_n_[c] = static_cast<int>((hi[c] + rmax - grid_lo_[c]) / cell_) + 1;
  }
  // Each edge goes into every cell its box, grown by the largest radius, overlaps.
  std::vector<std::vector<int>> cells(static_cast<std::size_t>(grid_n_[0]) * grid_n_[1]);
  for (int k = 0; k < static_cast<int>(edges_.size()); ++k) {
    const auto& e = edges_[k];
    int c0[2], c1[2];
    for (int c = 0; c < 2; ++c) {
      const double a = std::min(x[2 * e[0] + c], x[2 * e[1] + c]) - rmax, b = std::max(x[2 * e[0] + c], x[2 * e[1] + c]) + rmax;
      c0[c] = std::max(0, static_cast<int>((a - grid_lo_[c]) / cell_));
      c1[c] = std::min(grid_n_[c] - 1, static_cast<int>((b - grid_lo_[c]) / cell_));
    }
    for (int iy = c0[1]; iy <= c1[1]; ++iy)
      for (int ix = c0[0]; ix <= c1[0]; ++ix) cells[static_cast<std::size_t>(iy) * grid_n_[0] + ix].push_back(k);
  }
  cell_start_.assign(cells.size() + 1, 0);
  cell_edges_.clear();
  for (std::size_t c = 0; c < cells.size(); ++c) {
    cell_edges_.insert(cell_edges_.end(), cells[c].begin(), cells[c].end());
    cell_start_[c + 1] = static_cast<int>(cell_edges_.size());
  }
}

void SoilBladeContact::contact_forces(const StepInfo& s) {
  build_edge_grid();
  const int n = soil_.size();
  const std::vector<double>&xp = soil_.p.x, &vp = soil_.p.v, &xb = blade_.x, &vb = blade_.v;
#pragma omp parallel for schedule(static)
  for (int i = 0; i < n; ++i) {
    node_i_[i] = -1;
    const double px = xp[2 * i], py = xp[2 * i + 1], R = soil_.p.radius[i];
    const int ix = static_cast<int>(std::floor((px - grid_lo_[0]) / cell_)),
              iy = static_cast<int>(std::floor((py - grid_lo_[1]) / cell_));
    double best = R, nx = 0, ny = 0, wi = 0;
    int bi = -1, bj = -1;
    if (ix >= 0 && iy >= 0 && ix < grid_n_[0] && iy < grid_n_[1]) {
      const std::size_t c = static_cast<std::size_t>(iy) * grid_n_[0] + ix;
      for (int k = cell_start_[c]; k < cell_start_[c + 1]; ++k) {
        const auto& e = edges_[cell_edges_[k]];
        const double xi = xb[2 * e[0]], yi = xb[2 * e[0] + 1], xj = xb[2 * e[1]], yj = xb[2 * e[1] + 1];
        const EdgeProjection pr = project_on_edge(px, py, xi, yi, xj, yj);
        if (pr.inside) {
          // P17: -R < d < R; the distance that ranks features is |d|.
          if (pr.d > -R && std::abs(pr.d) < best) {
            const double L = std::hypot(xj - xi, yj - yi);
            best = std::abs(pr.d), nx = (yj - yi) / L, ny = -(xj - xi) / L, wi = pr.wi, bi = e[0], bj = e[1];
          }
        } else {
          // Outside the edge: its nearest point is a vertex.
          const bool at_i = pr.wj < 0;
          const double vx = at_i ? xi : xj, vy = at_i ? yi : yj, dist = std::hypot(px - vx, py - vy);
          if (dist < best && dist > 0) {
            best = dist, nx = (px - vx) / dist, ny = (py - vy) / dist, wi = 1.0, bi = bj = at_i ? e[0] : e[1];
          }
        }
      }
    }
    if (bi < 0) {
      spring_[i] = {};  // out of contact: the history is forgotten
      continue;
    }
    // P19-P20: the relative displacement increment in the contact frame (n outward from the
    // blade, t = (-n_y, n_x)).
    const double wj = 1 - wi;
    const double dvx = vp[2 * i] - (wi * vb[2 * bi] + wj * vb[2 * bj]);
    const double dvy = vp[2 * i + 1] - (wi * vb[2 * bi + 1] + wj * vb[2 * bj + 1]);
    const double ddn = (dvx * nx + dvy * ny) * s.dt, dds = (-dvx * ny + dvy * nx) * s.dt;
    const SpringParams sp{law_.kn, law_.ks, law_.cohesion, law_.tension, tan_phi_, 2 * R};
    spring_update(spring_[i], sp, ddn, dds);  // P21-P22
    const double fn = spring_[i].fn, fs = spring_[i].fs;
    node_i_[i] = bi, node_j_[i] = bj, wi_[i] = wi;
    force_[2 * i] = fn * nx - fs * ny;  // P23: fn n + fs t, on the particle
    force_[2 * i + 1] = fn * ny + fs * nx;
  }
  // P24: the particle takes F, the edge's nodes -w_i F and -w_j F, summed in particle order.
  active_ = 0;
  blade_force_ = {0, 0};
  for (int i = 0; i < n; ++i) {
    if (node_i_[i] < 0) continue;
    ++active_;
    const double w[2] = {wi_[i], 1 - wi_[i]};
    const int nodes[2] = {node_i_[i], node_j_[i]};
    for (int c = 0; c < 2; ++c) {
      const double f = force_[2 * i + c];
      soil_.f_con[2 * i + c] += f;
      for (int k = 0; k < 2; ++k) blade_.f_con[2 * nodes[k] + c] -= w[k] * f;
      blade_force_[c] -= f;
    }
  }
}

}  // namespace cdem::coupling
