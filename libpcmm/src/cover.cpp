#include "cdem/pcmm/cover.hpp"

#include <algorithm>
#include <cmath>

namespace cdem::pcmm {

namespace {

using Tri = std::array<int, 3>;

struct Box {
  double x0, y0, x1, y1;
};

// Area of the intersection of two triangles: t clipped by the three edge half-planes of u
// (Sutherland-Hodgman). Continuous in the positions: triangles that only share an edge or touch
// at a point intersect in zero area, whatever rounding decides about the touching points.
double overlap_area(const double* x, const Tri& t, const Tri& u) {
  double poly[2][9][2];
  int n = 3;
  for (int c = 0; c < 3; ++c) poly[0][c][0] = x[2 * t[c]], poly[0][c][1] = x[2 * t[c] + 1];
  // Orientation of u, so that "inside" is the left of each of its edges when counter-clockwise.
  const double* a = &x[2 * u[0]];
  const double* b = &x[2 * u[1]];
  const double* c = &x[2 * u[2]];
  const double sign = ((b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0])) >= 0 ? 1.0 : -1.0;
  int cur = 0;
  for (int k = 0; k < 3 && n > 0; ++k) {
    const double* p = &x[2 * u[k]];
    const double* q = &x[2 * u[(k + 1) % 3]];
    const double ex = q[0] - p[0], ey = q[1] - p[1];
    auto side = [&](const double* v) { return sign * (ex * (v[1] - p[1]) - ey * (v[0] - p[0])); };
    int m = 0;
    for (int i = 0; i < n; ++i) {
      const double* v = poly[cur][i];
      const double* w = poly[cur][(i + 1) % n];
      const double sv = side(v), sw = side(w);
      if (sv >= 0) poly[1 - cur][m][0] = v[0], poly[1 - cur][m][1] = v[1], ++m;
      if ((sv >= 0) != (sw >= 0)) {
        const double s = sv / (sv - sw);
        poly[1 - cur][m][0] = v[0] + s * (w[0] - v[0]);
        poly[1 - cur][m][1] = v[1] + s * (w[1] - v[1]);
        ++m;
      }
    }
    n = m;
    cur = 1 - cur;
  }
  double area2 = 0;
  for (int i = 0; i < n; ++i) {
    const double* v = poly[cur][i];
    const double* w = poly[cur][(i + 1) % n];
    area2 += v[0] * w[1] - v[1] * w[0];
  }
  return 0.5 * std::abs(area2);
}

double area(const double* x, const Tri& t) {
  const double* a = &x[2 * t[0]];
  const double* b = &x[2 * t[1]];
  const double* c = &x[2 * t[2]];
  return 0.5 * std::abs((b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0]));
}

// For every element e, the elements f whose triangle overlaps it, with the fraction |e n f| / |e|
// (f = e included): compressed rows in element order. Candidates come from a uniform bin grid of
// the elements' bounding boxes, cell = the largest box side.
void overlaps(const double* x, const std::vector<Tri>& keys, std::vector<int>& start, std::vector<int>& other,
              std::vector<double>& fraction) {
  const int ne = static_cast<int>(keys.size());
  std::vector<Box> box(ne);
  Box all{1e300, 1e300, -1e300, -1e300};
  double cell = 0;
  for (int e = 0; e < ne; ++e) {
    Box b{1e300, 1e300, -1e300, -1e300};
    for (int c = 0; c < 3; ++c) {
      const double px = x[2 * keys[e][c]], py = x[2 * keys[e][c] + 1];
      b = {std::min(b.x0, px), std::min(b.y0, py), std::max(b.x1, px), std::max(b.y1, py)};
    }
    box[e] = b;
    all = {std::min(all.x0, b.x0), std::min(all.y0, b.y0), std::max(all.x1, b.x1), std::max(all.y1, b.y1)};
    cell = std::max({cell, b.x1 - b.x0, b.y1 - b.y0});
  }
  start.assign(ne + 1, 0);
  other.clear();
  fraction.clear();
  if (ne == 0) return;
  cell = std::max(cell, 1e-300);
  const int nx = static_cast<int>((all.x1 - all.x0) / cell) + 1, ny = static_cast<int>((all.y1 - all.y0) / cell) + 1;
  auto bin = [&](double v, double lo, int n) { return std::clamp(static_cast<int>((v - lo) / cell), 0, n - 1); };
  // Elements by the bin of their box's lower corner (counting sort: element order within a bin);
  // a box spans at most two cells per axis, so a query looks one cell back.
  std::vector<int> bin_start(static_cast<std::size_t>(nx) * ny + 1, 0), in_bin(ne);
  auto bin_of = [&](int e) { return bin(box[e].y0, all.y0, ny) * nx + bin(box[e].x0, all.x0, nx); };
  for (int e = 0; e < ne; ++e) ++bin_start[bin_of(e) + 1];
  for (std::size_t b = 1; b < bin_start.size(); ++b) bin_start[b] += bin_start[b - 1];
  std::vector<int> fill(bin_start.begin(), bin_start.end() - 1);
  for (int e = 0; e < ne; ++e) in_bin[fill[bin_of(e)]++] = e;
  std::vector<std::vector<std::pair<int, double>>> rows(ne);
#pragma omp parallel for schedule(static)
  for (int e = 0; e < ne; ++e) {
    const Box& b = box[e];
    const double ae = area(x, keys[e]);
    if (!(ae > 0)) continue;
    for (int j = std::max(0, bin(b.y0, all.y0, ny) - 1); j <= bin(b.y1, all.y0, ny); ++j)
      for (int i = std::max(0, bin(b.x0, all.x0, nx) - 1); i <= bin(b.x1, all.x0, nx); ++i)
        for (int k = bin_start[j * nx + i]; k < bin_start[j * nx + i + 1]; ++k) {
          const int f = in_bin[k];
          const Box& c = box[f];
          if (c.x0 >= b.x1 || c.x1 <= b.x0 || c.y0 >= b.y1 || c.y1 <= b.y0) continue;
          const double a = overlap_area(x, keys[e], keys[f]);
          if (a > 0) rows[e].emplace_back(f, a / ae);
        }
    std::sort(rows[e].begin(), rows[e].end());
  }
  for (int e = 0; e < ne; ++e) start[e + 1] = start[e] + static_cast<int>(rows[e].size());
  other.resize(start[ne]);
  fraction.resize(start[ne]);
  for (int e = 0; e < ne; ++e)
    for (std::size_t k = 0; k < rows[e].size(); ++k)
      other[start[e] + k] = rows[e][k].first, fraction[start[e] + k] = rows[e][k].second;
}

}  // namespace

std::vector<double> even_cover_weights(const std::vector<double>& xs, const std::vector<Tri>& keys,
                                       const std::vector<int>& n, int passes) {
  const int ne = static_cast<int>(keys.size());
  std::vector<int> start, other;
  std::vector<double> fraction;
  overlaps(xs.data(), keys, start, other, fraction);
  std::vector<double> w = clique_weights(n), next(ne);
  for (int pass = 0; pass < passes; ++pass) {
#pragma omp parallel for schedule(static)
    for (int e = 0; e < ne; ++e) {
      double cover = 0;
      for (int k = start[e]; k < start[e + 1]; ++k) cover += w[other[k]] * fraction[k];
      next[e] = cover > 0 ? std::min(1.0, w[e] / cover) : w[e];
    }
    w.swap(next);
  }
  return w;
}

std::vector<double> clique_weights(const std::vector<int>& n) {
  std::vector<double> w(n.size());
  for (std::size_t e = 0; e < n.size(); ++e) w[e] = 1.0 / n[e];
  return w;
}

}  // namespace cdem::pcmm
