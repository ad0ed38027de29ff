#include "cdem/coupling/edge_candidates.hpp"

#include <algorithm>
#include <cmath>

namespace cdem::coupling {

double segment_distance_sq(double px, double py, double ax, double ay, double bx, double by) {
  const double dx = bx - ax, dy = by - ay, L2 = dx * dx + dy * dy;
  double s = L2 > 0 ? ((px - ax) * dx + (py - ay) * dy) / L2 : 0.0;
  s = std::clamp(s, 0.0, 1.0);
  const double ex = ax + s * dx - px, ey = ay + s * dy - py;
  return ex * ex + ey * ey;
}

namespace {

// The one candidate test, shared by the grid and the brute force so both round alike.
inline bool is_candidate(const EdgeSearchInput& in, int p, int e, double skin) {
  if ((*in.point_body)[p] == (*in.edge_body)[e]) return false;
  const auto& x = *in.point_x;
  const auto& nx = *in.node_x;
  const int a = (*in.edge_a)[e], b = (*in.edge_b)[e];
  const double r = (*in.reach)[p] + skin;
  return segment_distance_sq(x[2 * p], x[2 * p + 1], nx[2 * a], nx[2 * a + 1], nx[2 * b], nx[2 * b + 1]) < r * r;
}

}  // namespace

void EdgeCandidates::build(const EdgeSearchInput& in, double skin) {
  const auto& x = *in.point_x;
  const auto& nx = *in.node_x;
  const int np = static_cast<int>(x.size() / 2), ne = static_cast<int>(in.edge_a->size());
  skin_ = skin;
  point_x_ = x;
  node_x_ = nx;
  ++builds_;
  start_.assign(np + 1, 0);
  index_.clear();
  cells_ = 0;
  if (np == 0 || ne == 0) return;
  // Cells as large as the longest reach + skin: a point looks in its own cell only, so each edge
  // is entered in every cell its box, grown by that size, overlaps.
  double h = skin;
  for (double r : *in.reach) h = std::max(h, r + skin);
  double lo[2] = {1e300, 1e300}, hi[2] = {-1e300, -1e300}, elo_all[2] = {1e300, 1e300}, ehi_all[2] = {-1e300, -1e300};
  for (int p = 0; p < np; ++p)
    for (int c = 0; c < 2; ++c) lo[c] = std::min(lo[c], x[2 * p + c]), hi[c] = std::max(hi[c], x[2 * p + c]);
  for (int e = 0; e < ne; ++e)
    for (const int v : {(*in.edge_a)[e], (*in.edge_b)[e]})
      for (int c = 0; c < 2; ++c) elo_all[c] = std::min(elo_all[c], nx[2 * v + c]), ehi_all[c] = std::max(ehi_all[c], nx[2 * v + c]);
  // Cells beyond the points' box hold nothing a point could look up, and a point beyond the edges'
  // box grown by h has no candidate: clip the grid to both. A point outside it is clamped to a
  // border cell, whose edges the exact test then rejects. (Clipping to the points' box alone
  // let one particle that fell 160 m below case D's blade make a 4e6-cell grid, rebuilt every
  // other step.)
  for (int c = 0; c < 2; ++c) lo[c] = std::max(lo[c], elo_all[c] - h), hi[c] = std::min(hi[c], ehi_all[c] + h);
  if (!(lo[0] <= hi[0] && lo[1] <= hi[1])) return;  // no point near any edge
  int n[2];
  for (int c = 0; c < 2; ++c) n[c] = std::max(1, static_cast<int>((hi[c] - lo[c]) / h) + 1);
  while (static_cast<double>(n[0]) * n[1] > 4e6) {  // a few points far apart: coarser cells
    h *= 2;
    for (int c = 0; c < 2; ++c) n[c] = std::max(1, static_cast<int>((hi[c] - lo[c]) / h) + 1);
  }
  auto cell_of = [&](double v, int c) { return std::clamp(static_cast<int>((v - lo[c]) / h), 0, n[c] - 1); };
  cells_ = static_cast<long>(n[0]) * n[1];
  std::vector<int> cstart(n[0] * n[1] + 1, 0), cedge;
  auto for_cells = [&](int e, auto&& f) {
    const int a = (*in.edge_a)[e], b = (*in.edge_b)[e];
    double elo[2], ehi[2];
    for (int c = 0; c < 2; ++c) {
      elo[c] = std::min(nx[2 * a + c], nx[2 * b + c]) - h;
      ehi[c] = std::max(nx[2 * a + c], nx[2 * b + c]) + h;
    }
    if (ehi[0] < lo[0] || elo[0] > hi[0] || ehi[1] < lo[1] || elo[1] > hi[1]) return;
    for (int j = cell_of(elo[1], 1); j <= cell_of(ehi[1], 1); ++j)
      for (int i = cell_of(elo[0], 0); i <= cell_of(ehi[0], 0); ++i) f(j * n[0] + i);
  };
  for (int e = 0; e < ne; ++e) for_cells(e, [&](int k) { ++cstart[k + 1]; });
  for (std::size_t k = 1; k < cstart.size(); ++k) cstart[k] += cstart[k - 1];
  cedge.resize(cstart.back());
  std::vector<int> fill(cstart.begin(), cstart.end() - 1);
  for (int e = 0; e < ne; ++e) for_cells(e, [&](int k) { cedge[fill[k]++] = e; });  // increasing e per cell
  // Rows: each point tests its cell's edges; two passes (count, fill) in parallel, each point
  // writing only its own row.
  auto scan = [&](int p, int* out) {
    const int k = cell_of(x[2 * p + 1], 1) * n[0] + cell_of(x[2 * p], 0);
    int m = 0;
    for (int q = cstart[k]; q < cstart[k + 1]; ++q)
      if (is_candidate(in, p, cedge[q], skin)) {
        if (out) out[m] = cedge[q];
        ++m;
      }
    return m;
  };
#pragma omp parallel for schedule(static)
  for (int p = 0; p < np; ++p) start_[p + 1] = scan(p, nullptr);
  for (int p = 0; p < np; ++p) start_[p + 1] += start_[p];
  index_.resize(start_[np]);
#pragma omp parallel for schedule(static)
  for (int p = 0; p < np; ++p) scan(p, index_.data() + start_[p]);
}

bool EdgeCandidates::needs_rebuild(const EdgeSearchInput& in) const {
  const double lim = 0.25 * skin_ * skin_;  // (skin / 2)^2
  auto moved = [&](const std::vector<double>& now, const std::vector<double>& then) {
    if (now.size() != then.size()) return true;
    for (std::size_t i = 0; i + 1 < now.size(); i += 2) {
      const double dx = now[i] - then[i], dy = now[i + 1] - then[i + 1];
      if (dx * dx + dy * dy > lim) return true;
    }
    return false;
  };
  return builds_ == 0 || moved(*in.point_x, point_x_) || moved(*in.node_x, node_x_);
}

void brute_force_edge_candidates(const EdgeSearchInput& in, double skin, std::vector<int>& start,
                                 std::vector<int>& index) {
  const int np = static_cast<int>(in.point_x->size() / 2), ne = static_cast<int>(in.edge_a->size());
  start.assign(np + 1, 0);
  index.clear();
  for (int p = 0; p < np; ++p) {
    for (int e = 0; e < ne; ++e)
      if (is_candidate(in, p, e, skin)) index.push_back(e);
    start[p + 1] = static_cast<int>(index.size());
  }
}

}  // namespace cdem::coupling
