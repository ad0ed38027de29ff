// Contacts between particles (docs/method.md 2): bin-grid candidate lists, the exact touching test on
// them, and the counter-clockwise, 30-degree-pruned contact lists.
//
// Every per-particle result depends only on that particle's inputs, and each OpenMP loop writes
// only its own particle's row, so all outputs are bit-identical for any thread count.
#include "cdem/pcmm/contacts.hpp"

#include <algorithm>
#include <climits>
#include <cmath>
#include <cstddef>
#include <stdexcept>
#include <string>

#include "cdem/fem/parallel.hpp"
#include "cdem/pcmm/travel.hpp"

namespace cdem::pcmm {
namespace {

// The candidate test, written once so the bin grid and the brute force round identically. The
// pair cutoff is ((r_i + r_j) + delta) + skin: the first sum commutes exactly, and dx -> -dx
// leaves the squares unchanged, so (i, j) and (j, i) always agree and the lists are symmetric.
inline bool within_cutoff(double xi, double yi, double ri, double xj, double yj, double rj, double delta,
                          double skin) {
  const double dx = xj - xi, dy = yj - yi, s = ri + rj + delta + skin;
  return dx * dx + dy * dy < s * s;
}

void check_sizes(const std::vector<double>& x, const std::vector<double>& r, const char* who) {
  if (x.size() != 2 * r.size())
    throw std::invalid_argument(std::string(who) + ": x holds " + std::to_string(x.size()) +
                                " values, expected 2 per radius (" + std::to_string(r.size()) + " radii)");
  if (r.size() >= static_cast<std::size_t>(INT_MAX)) throw std::length_error(std::string(who) + ": too many particles");
}

// Rows hold few entries (about 4-30), nearly sorted when particles are numbered along the
// domain: insertion sort beats std::sort there, and it is what keeps rows in increasing index.
inline void sort_small(int* a, int m) {
  if (m > 32) {
    std::sort(a, a + m);
    return;
  }
  for (int k = 1; k < m; ++k) {
    const int v = a[k];
    int q = k;
    for (; q > 0 && a[q - 1] > v; --q) a[q] = a[q - 1];
    a[q] = v;
  }
}

// Turns per-row counts held in start[1..n] into row offsets; int offsets (the header's layout)
// so the total is checked.
void prefix_sum(std::vector<int>& start, const char* who) {
  long long total = 0;
  for (std::size_t i = 1; i < start.size(); ++i) {
    total += start[i];
    if (total > INT_MAX) throw std::length_error(std::string(who) + ": more than INT_MAX list entries");
    start[i] = static_cast<int>(total);
  }
}

// A particle as the bin grid stores it: in cell order, so a row of three cells is one contiguous run.

// A touching neighbour while its host's contact list is built.
struct Nbr {
  double ux, uy;  // direction from the host: (dx, dy), or (1, 0) when coincident (atan2(0, 0) = 0)
  double u2;      // |u|^2
  double d2;      // squared distance from the host: "farther" means larger d2
  double p;       // pseudo-angle in (-2, 2], monotone in atan2(dy, dx) over (-pi, pi]
  int id;
};

// A pseudo-angle with the order of atan2 on (-pi, pi], at the cost of one division and no
// trigonometry: t = dy / (|dx| + |dy|) in [-1, 1] on the right half-plane, reflected to (1, 2] and
// (-2, -1] on the left. Rotating by 90 degrees adds 1 (mod 4): p(theta + 90) = p(theta) + 1, so a
// pseudo-angle difference below 1 means a true angle difference below 90 degrees. The negative x
// axis maps to 2 (atan2's +pi) whatever the sign of zero in dy, matching the (-pi, pi] range.
inline double pseudo_angle(double dx, double dy) {
  const double a = std::fabs(dx) + std::fabs(dy);
  if (a == 0) return 0;
  const double t = dy / a;
  if (dx >= 0) return t;
  return dy >= 0 ? 2 - t : -2 - t;
}

// The counter-clockwise gap from a to b (b follows a in the sorted cyclic list, dp = p_b - p_a,
// plus 4 for the wrap-around pair) when it is below 30 degrees, as a key that grows as the gap
// shrinks (cos^2 of the gap, in (3/4, 1]); -1 when the gap is 30 degrees or more.
// The 30-degree test is exact up to the rounding of a few products, with no trigonometric
// approximation: with dp < 1 the gap lies in [0, 90) degrees, where gap < 30 <=> cos(gap) >
// sqrt(3)/2 <=> dot > 0 and 4 dot^2 > 3 |a|^2 |b|^2. Using dp (not the sign of a cross product)
// to place the gap in [0, 90) keeps the test consistent with the sort: two nearly parallel
// neighbours whose rounded pseudo-angles come out in the "wrong" order still count as a gap of
// about 0, never about 360.
inline double close_key(const Nbr& a, const Nbr& b, double dp) {
  if (!(dp < 1)) return -1;
  const double dot = a.ux * b.ux + a.uy * b.uy;
  if (!(dot > 0)) return -1;
  const double dd = dot * dot, nn = a.u2 * b.u2;
  if (!(4 * dd > 3 * nn)) return -1;
  return dd / nn;
}

// After pruning every cyclically adjacent gap is at least 30 degrees and the gaps sum to 360,
// so no list keeps more than 12 neighbours (the exact test misjudges a gap only within rounding
// of 30 degrees, far from the 27.7 degrees a 13th neighbour would force). Each particle's result
// is written into a fixed 12-slot row, then compacted: one pass of the geometry instead of two.
constexpr int kMaxKept = 12;

// Host i's touching candidates, in candidate order: their ids go to touch, and their
// geometry to nb for the counter-clockwise sort. Returns their count.
int touching_of(int i, const int* cand, int m, const double* x, const double* r, double delta, Nbr* nb,
                int* touch) {
  const double xi = x[2 * i], yi = x[2 * i + 1];
  int k = 0;
  for (int c = 0; c < m; ++c) {
    const int j = cand[c];
    // The header's exact test, touching(x, r, i, j, delta), on the same differences: contacts are
    // a subset of touching.
    const double dx = x[2 * j] - xi, dy = x[2 * j + 1] - yi, d2 = dx * dx + dy * dy, s = r[i] + r[j] + delta;
    if (!(d2 < s * s)) continue;
    touch[k] = j;
    Nbr& e = nb[k++];
    e.id = j;
    e.d2 = d2;
    e.p = pseudo_angle(dx, dy);
    if (d2 > 0) {
      e.ux = dx, e.uy = dy, e.u2 = d2;
    } else {
      e.ux = 1, e.uy = 0, e.u2 = 1;
    }
  }
  return k;
}

// One particle's contact list (see build_contact_lists) from its k touching neighbours nb:
// writes the ids into out, returns their count.
int contacts_of(const Nbr* nb, int k, int* out) {
  if (k == 0) return 0;

  // Counter-clockwise from -180 degrees (exclusive) by pseudo-angle, ties by index. The list is
  // sorted as positions o[] into nb (moving ints, not the neighbours).
  auto before = [nb](int a, int b) { return nb[a].p < nb[b].p || (nb[a].p == nb[b].p && nb[a].id < nb[b].id); };
  int ord[64];
  std::vector<int> big_o;  // only for pathological rows longer than 64 (huge delta); never in the hot path
  int* o = ord;
  if (k > 64) {
    big_o.resize(k);
    o = big_o.data();
  }
  for (int q = 0; q < k; ++q) o[q] = q;
  if (k > 24) {
    std::sort(o, o + k, before);
  } else {
    for (int a = 1; a < k; ++a) {
      const int v = o[a];
      int q = a;
      for (; q > 0 && before(v, o[q - 1]); --q) o[q] = o[q - 1];
      o[q] = v;
    }
  }

  // key[q]: the gap from list position q to its successor (the last wraps to the first). With one
  // neighbour the wrap pair is (a, a) with dp = 4: a 360-degree gap, nothing to prune.
  double key[64];
  double* keys = k <= 64 ? key : nullptr;
  std::vector<double> big;
  if (!keys) {
    big.resize(k);
    keys = big.data();
  }
  auto gap_key = [&](int q) {
    const int s = q + 1 == k ? 0 : q + 1;
    const Nbr &a = nb[o[q]], &b = nb[o[s]];
    const double dp = b.p - a.p + (q + 1 == k ? 4.0 : 0.0);
    return close_key(a, b, dp);
  };
  bool any = false;
  for (int q = 0; q < k; ++q) {
    keys[q] = gap_key(q);
    any |= keys[q] >= 0;
  }

  // The 30-degree pruning, in a fixed and documented order so the result is deterministic: while
  // some adjacent pair is closer than 30 degrees, take the pair with the smallest gap (largest
  // key; equal keys: the lowest list position, i.e. the first counter-clockwise from -180
  // degrees), and remove the one of the two farther from the host (equal distances: the higher
  // index). Only the gap of the removed element's predecessor changes; the others are kept.
  // Smallest-gap-first also makes the result independent of where the -180 cut falls, except
  // for exact ties in gap.
  while (any) {
    int best = -1;
    double best_key = -1;
    for (int q = 0; q < k; ++q)
      if (keys[q] > best_key) best_key = keys[q], best = q;
    if (best < 0) break;
    const int a = best, b = best + 1 == k ? 0 : best + 1;
    const Nbr &na = nb[o[a]], &nbb = nb[o[b]];
    const int victim = na.d2 != nbb.d2 ? (na.d2 > nbb.d2 ? a : b) : (na.id > nbb.id ? a : b);
    for (int q = victim; q + 1 < k; ++q) o[q] = o[q + 1], keys[q] = keys[q + 1];
    --k;
    const int pred = victim == 0 ? k - 1 : victim - 1;  // k >= 1 here: a pair had two distinct members
    keys[pred] = gap_key(pred);
  }

  for (int q = 0; q < k; ++q) out[q] = nb[o[q]].id;
  return k;
}

}  // namespace

void CandidateList::build(const std::vector<double>& x, const std::vector<double>& r, double delta, double skin,
                          const char* removed) {
  check_sizes(x, r, "CandidateList::build");
  if (!(skin >= 0)) throw std::invalid_argument("CandidateList::build: skin must be >= 0, got " + std::to_string(skin));
  const int n = static_cast<int>(r.size());
  start_.assign(n + 1, 0);
  index_.clear();
  x_at_build_ = x;
  skin_ = skin;
  ++builds_;
  if (n == 0) return;

  // Bounding box and radius range.
  double xmin = x[0], xmax = x[0], ymin = x[1], ymax = x[1], rmin = r[0], rmax = r[0];
  int bad = 0;
#pragma omp parallel for schedule(static) reduction(min : xmin, ymin, rmin) reduction(max : xmax, ymax, rmax) \
    reduction(+ : bad)
  for (int i = 0; i < n; ++i) {
    const double xi = x[2 * i], yi = x[2 * i + 1], ri = r[i];
    if (!std::isfinite(xi) || !std::isfinite(yi) || !std::isfinite(ri)) ++bad;
    xmin = std::min(xmin, xi), xmax = std::max(xmax, xi);
    ymin = std::min(ymin, yi), ymax = std::max(ymax, yi);
    rmin = std::min(rmin, ri), rmax = std::max(rmax, ri);
  }
  if (bad) throw std::invalid_argument("CandidateList::build: " + std::to_string(bad) + " non-finite positions or radii");
  // A negative pair cutoff s would make d^2 < s^2 accept far pairs: refuse it.
  if (!(rmin + rmin + delta + skin >= 0))
    throw std::invalid_argument("CandidateList::build: r_i + r_j + delta + skin must be >= 0");
  const double reach = rmax + rmax + delta + skin;  // the largest pair cutoff (rounding is monotone)
  if (!std::isfinite(reach)) throw std::invalid_argument("CandidateList::build: non-finite cutoff");
  if (reach == 0) return;  // every cutoff is 0: d^2 < 0 never holds

  // Cell size: the largest cutoff plus a relative margin of 1e-6, so that a pair the rounded test
  // accepts is never put two cells apart by the rounding of the cell coordinates (those errors are
  // ~1e-16 times the cell count per axis). A cloud spread far apart would need a huge, mostly
  // empty grid; cells are then enlarged until there are at most about 2 per particle (larger
  // cells only cost search time, never correctness).
  const double w = xmax - xmin, h = ymax - ymin;
  double cell = reach * (1 + 1e-6), inv = 1 / cell;
  const double max_cells = 2.0 * n + 64;
  while ((std::floor(w * inv) + 1) * (std::floor(h * inv) + 1) > max_cells) cell *= 1.5, inv = 1 / cell;
  const int nx = static_cast<int>(w * inv) + 1, ny = static_cast<int>(h * inv) + 1, ncell = nx * ny;

  // Counting sort into cells: cell_start[c] .. cell_start[c+1] are cell c's particles, in
  // increasing index (the scatter runs serially in i). The scratch is the list's, reused across
  // builds.
  std::vector<int>& cell_of = cell_of_;
  std::vector<int>& cell_start = cell_start_;
  std::vector<Binned>& binned = binned_;
  cell_of.resize(n);
  cell_start.assign(ncell + 1, 0);
  binned.resize(n);
  int* co = cell_of.data();
#pragma omp parallel for schedule(static)
  for (int i = 0; i < n; ++i) {
    const int cx = std::min(static_cast<int>((x[2 * i] - xmin) * inv), nx - 1);
    const int cy = std::min(static_cast<int>((x[2 * i + 1] - ymin) * inv), ny - 1);
    co[i] = cy * nx + cx;
  }
  for (int i = 0; i < n; ++i) ++cell_start[co[i] + 1];
  for (int c = 0; c < ncell; ++c) cell_start[c + 1] += cell_start[c];
  for (int i = 0; i < n; ++i) binned[cell_start[co[i]]++] = {x[2 * i], x[2 * i + 1], r[i], i};
  for (int c = ncell; c > 0; --c) cell_start[c] = cell_start[c - 1];  // the scatter advanced each start to its end
  cell_start[0] = 0;

  // The search of particle i: its 3 x 3 block of cells, as three contiguous runs of `binned`.
  const int* cs = cell_start.data();
  const Binned* bp = binned.data();
  auto search = [&](int i, auto&& emit) {
    const int c = co[i], cy = c / nx, cx = c - cy * nx;
    const int x0 = std::max(cx - 1, 0), x1 = std::min(cx + 1, nx - 1);
    const int y0 = std::max(cy - 1, 0), y1 = std::min(cy + 1, ny - 1);
    const double xi = x[2 * i], yi = x[2 * i + 1], ri = r[i];
    for (int yy = y0; yy <= y1; ++yy) {
      const int e = cs[yy * nx + x1 + 1];
      for (int k = cs[yy * nx + x0]; k < e; ++k) {
        const Binned& p = bp[k];
        if (within_cutoff(xi, yi, ri, p.x, p.y, p.r, delta, skin) && p.id != i && !(removed && removed[p.id])) emit(p.id);
      }
    }
  };

  // One search per particle: each fixed chunk of particles writes its rows, sorted, into its own
  // buffer (the list's, reused), then the buffers are copied in chunk order into the compressed
  // rows.
  const int nch = cdem::num_chunks(n);
  if (rows_.size() < static_cast<std::size_t>(nch)) rows_.resize(nch);
  std::vector<int>* rows = rows_.data();
  int* count = start_.data() + 1;
#pragma omp parallel for schedule(static)
  for (int ch = 0; ch < nch; ++ch) {
    std::vector<int>& buf = rows[ch];
    buf.clear();
    const int i1 = std::min(n, (ch + 1) * cdem::kChunk);
    for (int i = ch * cdem::kChunk; i < i1; ++i) {
      const std::size_t b = buf.size();
      if (!(removed && removed[i])) search(i, [&buf](int j) { buf.push_back(j); });
      const int m = static_cast<int>(buf.size() - b);
      sort_small(buf.data() + b, m);
      count[i] = m;
    }
  }
  prefix_sum(start_, "CandidateList::build");
  index_.resize(start_[n]);
  const int* st = start_.data();
  int* idx = index_.data();
#pragma omp parallel for schedule(static)
  for (int ch = 0; ch < nch; ++ch) std::copy(rows[ch].begin(), rows[ch].end(), idx + st[ch * cdem::kChunk]);
}

bool CandidateList::needs_rebuild(const std::vector<double>& x) const {
  if (builds_ == 0 || x.size() != x_at_build_.size()) return true;
  // Strictly more than skin/2: two particles each within skin/2 of their build positions cannot
  // have closed a gap of more than skin, so every pair now touching was a candidate.
  const double lim2 = 0.25 * skin_ * skin_;
  const std::ptrdiff_t n = static_cast<std::ptrdiff_t>(x.size() / 2);
  const double* a = x.data();
  const double* b = x_at_build_.data();
  bool moved = false;
  // Bitwise or, not ||: the loop has no branch and runs as vector code.
#pragma omp parallel for schedule(static) reduction(| : moved)
  for (std::ptrdiff_t i = 0; i < n; ++i) {
    const double dx = a[2 * i] - b[2 * i], dy = a[2 * i + 1] - b[2 * i + 1];
    moved |= !(dx * dx + dy * dy <= lim2);  // NaN counts as moved
  }
  return moved;
}

void brute_force_candidates(const std::vector<double>& x, const std::vector<double>& r, double delta, double skin,
                            std::vector<int>& start, std::vector<int>& index) {
  check_sizes(x, r, "brute_force_candidates");
  const int n = static_cast<int>(r.size());
  start.assign(n + 1, 0);
  index.clear();
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j)
      if (j != i && within_cutoff(x[2 * i], x[2 * i + 1], r[i], x[2 * j], x[2 * j + 1], r[j], delta, skin))
        index.push_back(j);
    start[i + 1] = static_cast<int>(index.size());
  }
}

namespace {
int rows_of(const CandidateList& cand, const std::vector<double>& x, const std::vector<double>& r, const char* who) {
  check_sizes(x, r, who);
  const std::size_t rows = cand.start().empty() ? 0 : cand.start().size() - 1;
  if (rows != r.size())
    throw std::invalid_argument(std::string(who) + ": candidate list has " + std::to_string(rows) + " rows for " +
                                std::to_string(r.size()) + " particles");
  return static_cast<int>(rows);
}
}  // namespace

namespace {
// True when row i of the compressed rows `old` (if they are rows for n particles) holds exactly
// the m ids of `row`.
bool same_row(const ContactLists& old, int n, int i, const int* row, int m) {
  if (old.start.size() != static_cast<std::size_t>(n) + 1 || old.start[n] != static_cast<int>(old.nbr.size()))
    return false;
  const int b = old.start[i];
  if (old.start[i + 1] - b != m) return false;
  // An element-wise loop: rows are short, where a call to memcmp costs more than the compare.
  const int* o = old.nbr.data() + b;
  bool same = true;
  for (int q = 0; q < m; ++q) same &= row[q] == o[q];
  return same;
}

// Compacts per-particle rows held at slots + offset(i) with count[i] entries into `out`.
template <class Offset>
void compact(int n, const int* slots, Offset offset, const int* count, ContactLists& out, const char* who) {
  out.start.resize(n + 1);
  out.start[0] = 0;
  for (int i = 0; i < n; ++i) out.start[i + 1] = count[i];
  prefix_sum(out.start, who);
  out.nbr.resize(out.start[n]);
  const int* st = out.start.data();
  int* nb = out.nbr.data();
#pragma omp parallel for schedule(static)
  for (int i = 0; i < n; ++i) std::copy(slots + offset(i), slots + offset(i) + count[i], nb + st[i]);
}
}  // namespace

namespace {
// Host i's slack (ContactMargins), from its m candidates and its k touching neighbours nb; `row`
// holds the `kept` ids of its contact list as evaluated. The pruning is replayed on true angles:
// every decision it takes must survive the motion, i.e. each gap it looks at stays on its side of
// 30 degrees, the smallest gap stays the smallest, and the farther neighbour stays the farther.
// A gap between neighbours at distances >= d_min changes by at most 2 pi u / d_min, a distance by
// at most 2u. -1 when a decision is a tie, or the replay disagrees with the row.
double host_slack(int i, const int* cand, int m, const double* x, const double* r, double delta, const Nbr* nb, int k,
                  const int* row, int kept) {
  constexpr double pi = 3.14159265358979323846, deg30 = pi / 6;
  constexpr int kMax = 32;
  if (k > kMax) return -1;
  const double xi = x[2 * i], yi = x[2 * i + 1];
  double u = INFINITY, scale = 0;
  for (int c = 0; c < m; ++c) {
    const int j = cand[c];
    const double dx = x[2 * j] - xi, dy = x[2 * j + 1] - yi, s = r[i] + r[j] + delta;
    u = std::min(u, 0.5 * std::fabs(std::sqrt(dx * dx + dy * dy) - s));
    scale = std::max(scale, s);
  }
  if (k == 0) return safe_slack(u, scale);
  double ang[kMax], dist[kMax];
  int id[kMax];
  double dmin = INFINITY;
  for (int q = 0; q < k; ++q) {
    const double a = std::atan2(nb[q].uy, nb[q].ux), d = std::sqrt(nb[q].d2);
    int p = q;  // insertion by angle
    for (; p > 0 && ang[p - 1] > a; --p) ang[p] = ang[p - 1], dist[p] = dist[p - 1], id[p] = id[p - 1];
    ang[p] = a, dist[p] = d, id[p] = nb[q].id;
    dmin = std::min(dmin, d);
  }
  if (!(dmin > 0)) return -1;
  u = std::min(u, 0.5 * dmin);
  const double turn = 2 * pi / dmin;  // the largest change of a gap per unit of u
  int n = k;
  auto gap = [&](int q) { return q + 1 == n ? ang[0] - ang[q] + 2 * pi : ang[q + 1] - ang[q]; };
  while (n > 1) {
    int best = -1;
    double g1 = INFINITY, g2 = INFINITY;
    for (int q = 0; q < n; ++q) {
      const double g = gap(q);
      u = std::min(u, std::fabs(g - deg30) / turn);
      if (g < deg30) {
        if (g < g1) g2 = g1, g1 = g, best = q;
        else g2 = std::min(g2, g);
      }
    }
    if (best < 0) break;
    if (g2 < INFINITY) u = std::min(u, (g2 - g1) / (2 * turn));
    const int a = best, b = best + 1 == n ? 0 : best + 1;
    u = std::min(u, 0.25 * std::fabs(dist[a] - dist[b]));
    const int victim = dist[a] > dist[b] ? a : b;
    for (int q = victim; q + 1 < n; ++q) ang[q] = ang[q + 1], dist[q] = dist[q + 1], id[q] = id[q + 1];
    --n;
  }
  // The replay must give the row as a cyclic sequence.
  if (n != kept) return -1;
  int start = 0;
  while (start < n && id[start] != row[0]) ++start;
  for (int q = 0; q < n; ++q)
    if (start == n || id[(start + q) % n] != row[q]) return -1;
  return safe_slack(u, scale);
}
}  // namespace

void update_contact_lists(const CandidateList& cand, const std::vector<double>& x, const std::vector<double>& r,
                          double delta, ContactLists& touching_lists, ContactLists& contacts, ContactChanges& changes,
                          ContactMargins* margins, const Travel* travel) {
  const int n = rows_of(cand, x, r, "update_contact_lists");
  if (margins && !travel) throw std::logic_error("update_contact_lists: margins need the patches' travel");
  // The margins hold only for the lists they were taken with, on the same candidates and clocks.
  const bool have_lists = touching_lists.start.size() == static_cast<std::size_t>(n) + 1 &&
                          contacts.start.size() == static_cast<std::size_t>(n) + 1;
  const int nt = travel ? travel->num_patches() : 0;
  if (margins && (margins->candidate_build != cand.builds() || margins->layout != travel->layout() || !have_lists ||
                  margins->at.size() != static_cast<std::size_t>(n))) {
    margins->at.assign(n, 0.0);
    margins->slack.assign(n, -1.0);
    margins->wait.assign(n, 0);
    margins->patch_at_min.assign(nt, 0.0);
    margins->patch_slack_min.assign(nt, -1.0);
    margins->candidate_build = cand.builds();
    margins->layout = travel->layout();
  }
  // A patch is skipped whole when the least margin of its hosts holds from their earliest
  // evaluation: clock - at_i <= clock - at_min < slack_min <= slack_i (rounding is monotone).
  // When every patch is, no row is evaluated and none changes.
  const double* clock = travel ? travel->clocks() : nullptr;
  auto patch_within = [&](int t) { return within_slack(clock[t], margins->patch_at_min[t], margins->patch_slack_min[t]); };
  if (margins) {
    bool all = true;
    for (int t = 0; t < nt && all; ++t) all = patch_within(t);
    if (all) {
      changes.touching.assign(n, 0), changes.contacts.assign(n, 0);
      changes.any_touching = changes.any_contacts = false;
      changes.hosts_evaluated = 0;
      return;
    }
  }
  double* m_at = margins ? margins->at.data() : nullptr;
  double* m_slack = margins ? margins->slack.data() : nullptr;
  unsigned char* m_wait = margins ? margins->wait.data() : nullptr;
  // Which hosts were within their margin (only with margins: the full path evaluates every host).
  if (margins) changes.skipped.assign(n, 0);
  char* skipped = changes.skipped.data();
  const int* cs = cand.start().data();
  const int* ci = cand.index().data();
  const double* xp = x.data();
  const double* rp = r.data();
  // Rows are written into fixed slots (touching: the candidate row's own slots; contacts: 12 per
  // particle, kMaxKept), the changes' scratch reused across calls, compared with the last rows,
  // and compacted only if some row changed.
  const std::size_t nc = cand.index().size();
  if (changes.touching_slots.size() < nc) changes.touching_slots.resize(nc);
  if (changes.contact_slots.size() < static_cast<std::size_t>(n) * kMaxKept)
    changes.contact_slots.resize(static_cast<std::size_t>(n) * kMaxKept);
  changes.touching_count.resize(n);
  changes.contact_count.resize(n);
  int *tslots = changes.touching_slots.data(), *cslots = changes.contact_slots.data();
  int *tcount = changes.touching_count.data(), *ccount = changes.contact_count.data();
  changes.touching.resize(n);
  changes.contacts.resize(n);
  char *tch = changes.touching.data(), *cch = changes.contacts.data();
  bool any_t = false, any_c = false;
  long evaluated = 0;
  // A host within its margin keeps its rows (counted); any other is evaluated, and its margin
  // renewed on its patch's clock `now` (the patch advanced by `step` in the last motion).
  auto keep = [&](int i) {
    skipped[i] = 1, tch[i] = cch[i] = 0;
    tcount[i] = touching_lists.start[i + 1] - touching_lists.start[i];
    ccount[i] = contacts.start[i + 1] - contacts.start[i];
  };
  auto evaluate = [&](int i, std::vector<Nbr>& buf, double now, double step) {
    const int m = cs[i + 1] - cs[i];
    if (buf.size() < static_cast<std::size_t>(m)) buf.resize(m);
    int* trow = tslots + cs[i];
    int* crow = cslots + static_cast<std::size_t>(i) * kMaxKept;
    const int k = touching_of(i, ci + cs[i], m, xp, rp, delta, buf.data(), trow);
    tcount[i] = k;
    ccount[i] = contacts_of(buf.data(), k, crow);
    if (m_slack) {
      if (m_wait[i] > 0) {
        --m_wait[i], m_slack[i] = -1.0;
      } else {
        m_slack[i] = host_slack(i, ci + cs[i], m, xp, rp, delta, buf.data(), k, crow, ccount[i]);
        if (m_slack[i] < 2 * step) m_wait[i] = kMarginWait;
      }
      m_at[i] = now;
    }
    tch[i] = !same_row(touching_lists, n, i, trow, k);
    cch[i] = !same_row(contacts, n, i, crow, ccount[i]);
    return tch[i] || cch[i];
  };
  if (margins) {
    const int* order = travel->order().data();
    double* t_at = margins->patch_at_min.data();
    double* t_slack = margins->patch_slack_min.data();
#pragma omp parallel reduction(|| : any_t, any_c) reduction(+ : evaluated)
    {
      // Each worker's neighbour buffer, grown to the longest row it meets.
      std::vector<Nbr> buf(32);
#pragma omp for schedule(dynamic, 1)
      for (int t = 0; t < nt; ++t) {
        const int k0 = travel->patch_start(t), k1 = travel->patch_start(t + 1);
        if (patch_within(t)) {
          for (int k = k0; k < k1; ++k) keep(order[k]);
          continue;
        }
        const double now = clock[t], step = travel->step(t);
        double at_min = INFINITY, slack_min = INFINITY;
        for (int k = k0; k < k1; ++k) {
          const int i = order[k];
          if (within_slack(now, m_at[i], m_slack[i])) {
            keep(i);
          } else {
            ++evaluated;
            evaluate(i, buf, now, step);
            any_t = any_t || tch[i], any_c = any_c || cch[i];
          }
          at_min = std::min(at_min, m_at[i]), slack_min = std::min(slack_min, m_slack[i]);
        }
        t_at[t] = at_min, t_slack[t] = slack_min;
      }
    }
  } else {
#pragma omp parallel reduction(|| : any_t, any_c) reduction(+ : evaluated)
    {
      std::vector<Nbr> buf(32);
#pragma omp for schedule(static)
      for (int i = 0; i < n; ++i) {
        ++evaluated;
        evaluate(i, buf, 0, 0);
        any_t = any_t || tch[i], any_c = any_c || cch[i];
      }
    }
  }
  changes.any_touching = any_t;
  changes.any_contacts = any_c;
  changes.hosts_evaluated = evaluated;
  // A host that was not evaluated keeps its rows: into its slots, if the lists are rewritten.
  if (margins && (any_t || any_c)) {
#pragma omp parallel for schedule(static)
    for (int i = 0; i < n; ++i)
      if (skipped[i]) {
        std::copy(touching_lists.nbr.begin() + touching_lists.start[i], touching_lists.nbr.begin() + touching_lists.start[i + 1],
                  tslots + cs[i]);
        std::copy(contacts.nbr.begin() + contacts.start[i], contacts.nbr.begin() + contacts.start[i + 1],
                  cslots + static_cast<std::size_t>(i) * kMaxKept);
      }
  }
  if (any_t || touching_lists.start.size() != static_cast<std::size_t>(n) + 1)
    compact(n, tslots, [cs](int i) { return static_cast<std::size_t>(cs[i]); }, tcount, touching_lists,
            "update_contact_lists");
  if (any_c || contacts.start.size() != static_cast<std::size_t>(n) + 1)
    compact(n, cslots, [](int i) { return static_cast<std::size_t>(i) * kMaxKept; }, ccount, contacts,
            "update_contact_lists");
}

void build_touching_lists(const CandidateList& cand, const std::vector<double>& x, const std::vector<double>& r,
                          double delta, ContactLists& out) {
  ContactLists contacts;
  ContactChanges changes;
  update_contact_lists(cand, x, r, delta, out, contacts, changes);
}

void build_contact_lists(const CandidateList& cand, const std::vector<double>& x, const std::vector<double>& r,
                         double delta, ContactLists& out) {
  ContactLists touching_lists;
  ContactChanges changes;
  update_contact_lists(cand, x, r, delta, touching_lists, out, changes);
}

}  // namespace cdem::pcmm
