#include "cdem/pcmm/travel.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "cdem/pcmm/contacts.hpp"

namespace cdem::pcmm {

void Travel::set_patches(const std::vector<double>& x, const std::vector<double>& radius) {
  const int n = static_cast<int>(radius.size());
  if (x.size() != 2 * radius.size()) throw std::logic_error("Travel::set_patches: 2 coordinates per radius expected");
  double xmin = INFINITY, ymin = INFINITY, xmax = -INFINITY, ymax = -INFINITY, rsum = 0;
  for (int i = 0; i < n; ++i) {
    xmin = std::min(xmin, x[2 * i]), xmax = std::max(xmax, x[2 * i]);
    ymin = std::min(ymin, x[2 * i + 1]), ymax = std::max(ymax, x[2 * i + 1]);
    rsum += radius[i];
  }
  // Squares of the grid over the bounding box, numbered row by row; a cloud spread far apart
  // (or not finite) gets at most one square per particle. The squares are counted as the grid
  // has them, whole squares per axis: a cloud far longer than wide would otherwise have a product
  // of sides within bounds while one axis alone needs billions of squares.
  double side = n > 0 ? kPatchDiameters * 2 * rsum / n : 1;
  int nx = 1, ny = 1;
  if (n > 0 && std::isfinite(xmax - xmin) && std::isfinite(ymax - ymin) && side > 0) {
    const auto squares = [&](double w) { return std::floor(w / side) + 1; };
    while (squares(xmax - xmin) * squares(ymax - ymin) > n) side *= 2;
    nx = static_cast<int>(squares(xmax - xmin)), ny = static_cast<int>(squares(ymax - ymin));
  }
  patch_of_.assign(n, 0);
  std::vector<int> count(static_cast<std::size_t>(nx) * ny + 1, 0);
  for (int i = 0; i < n; ++i) {
    const double cx = (x[2 * i] - xmin) / side, cy = (x[2 * i + 1] - ymin) / side;
    const int ix = std::clamp(std::isfinite(cx) ? static_cast<int>(cx) : 0, 0, nx - 1);
    const int iy = std::clamp(std::isfinite(cy) ? static_cast<int>(cy) : 0, 0, ny - 1);
    patch_of_[i] = iy * nx + ix;
    ++count[patch_of_[i] + 1];
  }
  // Empty squares are no patches: renumber the others densely, in the same order.
  std::vector<int> dense(static_cast<std::size_t>(nx) * ny, -1);
  int nt = 0;
  for (int c = 0; c < nx * ny; ++c)
    if (count[c + 1] > 0) dense[c] = nt++;
  start_.assign(nt + 1, 0);
  for (int i = 0; i < n; ++i) ++start_[(patch_of_[i] = dense[patch_of_[i]]) + 1];
  for (int t = 0; t < nt; ++t) start_[t + 1] += start_[t];
  order_.resize(n);
  std::vector<int> fill(start_.begin(), start_.end() - 1);
  for (int i = 0; i < n; ++i) order_[fill[patch_of_[i]]++] = i;
  clock_.assign(nt, 0.0), step_.assign(nt, 0.0), moved_.assign(nt, 0.0);
  // No halo until set_halos but each patch itself.
  halo_start_.resize(nt + 1), halo_.resize(nt);
  for (int t = 0; t <= nt; ++t) halo_start_[t] = t;
  for (int t = 0; t < nt; ++t) halo_[t] = t;
  halo_at_layout_ = 0;
  ++layout_;
}

void Travel::set_halos(const CandidateList& cand, const std::vector<double>& x, const std::vector<double>& radius) {
  const auto& start = cand.start();
  const auto& index = cand.index();
  if (start.size() != patch_of_.size() + 1) throw std::logic_error("Travel::set_halos: candidate lists of another set");
  for (bool again = true; again;) {
    // Each patch's halo on its own (in parallel, each with its own marks), then joined in patch order.
    const int nt = num_patches();
    std::vector<std::vector<int>> halo(nt);
#pragma omp parallel
    {
      std::vector<int> seen(nt, -1);
#pragma omp for schedule(dynamic, 4)
      for (int t = 0; t < nt; ++t) {
        std::vector<int>& h = halo[t];
        seen[t] = t, h.push_back(t);
        for (int k = start_[t]; k < start_[t + 1]; ++k) {
          const int i = order_[k];
          for (int q = start[i]; q < start[i + 1]; ++q)
            if (const int u = patch_of_[index[q]]; seen[u] != t) seen[u] = t, h.push_back(u);
        }
      }
    }
    halo_.clear();
    for (int t = 0; t < nt; ++t) {
      halo_.insert(halo_.end(), halo[t].begin(), halo[t].end());
      halo_start_[t + 1] = static_cast<int>(halo_.size());
    }
    // The first halos of a layout set its measure; halos grown kRecut times that cut it again.
    again = halo_at_layout_ > 0 && static_cast<double>(halo_.size()) > kRecut * halo_at_layout_;
    if (again) set_patches(x, radius);
    else if (halo_at_layout_ == 0) halo_at_layout_ = static_cast<long>(halo_.size());
  }
}

void Travel::advance(const std::vector<double>& x) {
  const int nt = num_patches();
  if (last_.size() != x.size()) {
    last_ = x;
    return;
  }
  const int n = static_cast<int>(patch_of_.size());
  const double* a = x.data();
  double* b = last_.data();
  const int* patch = patch_of_.data();
  // Each patch's largest displacement (squared, then rooted once): the particles in index order
  // (contiguous), each thread's maxima per patch, then the threads' maxima (a max does not depend
  // on the order). The positions are kept for the next call in the same pass. A NaN makes the
  // clocks infinite: every later test is evaluated.
  std::fill(moved_.begin(), moved_.end(), 0.0);
#pragma omp parallel
  {
    std::vector<double> m2(nt, 0.0);
    bool bad = false;
#pragma omp for schedule(static) nowait
    for (int i = 0; i < n; ++i) {
      const double dx = a[2 * i] - b[2 * i], dy = a[2 * i + 1] - b[2 * i + 1], d2 = dx * dx + dy * dy;
      bad = bad || !(d2 == d2);
      m2[patch[i]] = std::max(m2[patch[i]], d2);
      b[2 * i] = a[2 * i], b[2 * i + 1] = a[2 * i + 1];
    }
#pragma omp critical(cdem_travel_advance)
    for (int t = 0; t < nt; ++t) moved_[t] = bad ? INFINITY : std::max(moved_[t], m2[t]);
  }
  // The square root rounds to nearest; one ulp up keeps the bound a bound.
  for (int t = 0; t < nt; ++t) moved_[t] = std::nextafter(std::sqrt(moved_[t]), INFINITY);
  for (int t = 0; t < nt; ++t) {
    double m = 0;
    for (int q = halo_start_[t]; q < halo_start_[t + 1]; ++q) m = std::max(m, moved_[halo_[q]]);
    step_[t] = m;
    clock_[t] += m;
  }
}

}  // namespace cdem::pcmm
