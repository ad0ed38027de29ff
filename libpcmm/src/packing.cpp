// Particle arrangements of docs/cases.md: regular and cross lattices, a dense random packing, and
// particles read from a CSV file.
//
// The random packing (random_packing) is built in three phases, all in one rectangle R:
//
// 1. The boundary ring. A disc is centred on each corner, and each side is filled with discs
//    centred on the side, touching in sequence; the last few radii on a side are chosen so that
//    the row closes exactly on the next corner disc. Boundary discs therefore sit ON the sides
//    (they overhang R by their radius) and every other disc lies inside R, its centre at least r
//    from each side. Why centres on the sides: PCMM's elements join particle centres, so this is
//    what makes the element system cover R exactly (the body has R's area and mass, and its edges
//    lie on the sides), and what lets a boundary condition on a side find the particles on it;
//    the lattices of cases B and C put their centres on the sides the same way. Because the ring
//    leaves no gap along a side, no interior disc can reach within r of it (the check is still
//    made, for rings that cannot close exactly, e.g. rmin == rmax).
//
// 2. An advancing closed front (Feng, Han and Owen, "Filling domains with disks: an advancing
//    front approach", IJNME 56, 2003), run inward: the front is the ring, oriented so that the
//    empty region lies on its left. Each step takes the LOWEST live front disc P and its successor
//    Q and places a disc of a drawn radius touching both, on the empty side. If it overlaps
//    discs, it is first shrunk (down to rmin) until it clears them, so that it touches a third
//    disc and fills the pocket; only if even rmin does not fit is the front between P and the
//    hit front disc n cut out (n becomes the new Q or P) and the same radius tried again, as in
//    FHO. A cut that would shut more than a few front discs out instead splits the front into
//    two loops at the pinch, so that a large pocket is filled rather than lost. Filling the
//    lowest disc first fills the rectangle bottom-up, like a deposit, which keeps the front
//    short and free of deep pockets.
//
// 3. Gap filling: every pair of nearby discs is offered a disc touching both (of a drawn radius,
//    shrunk to fit as above, else of rmin); this fills the pockets the front cut off and the last
//    gaps under the top row. Later passes only revisit pairs near the discs just added.
//
// Why this algorithm. Density: every disc touches two others and most touch three, which is what
// makes constructive packings dense (random sequential addition stalls near 0.55, far from the
// paper's counts). With radii drawn uniformly in [rmin, rmax] it covers about 0.82 of the
// rectangle (0.83 to 0.85 in the interior), with 4.2 to 4.4 contacts per disc, and over seeds 1
// to 10 gives counts within +0.4..+3.4 % (A), +5.3..+6.9 % (B) and +4.0..+6.6 % (C) of the
// paper's 1966, 2246 and 5043 (tests/test_packing.cpp). Uniform draws are the plain reading of
// "radii in a range"; shrinking to fit skews the discs placed toward the small end (their
// root-mean-square radius is 0.98, 0.98 and 0.92 of the mid-range for A, B, C), about the skew
// the paper's counts imply for its own packings at this density (0.98, 1.00 and 0.92). Some skew
// is needed: 5043 discs with radii uniform in case C's range would have 13.6 m^2 of area, more
// than the 12 m^2 bar. Here it comes from the pockets, not from a law picked to match a count.
// Speed: each step is local (a cell grid of 2 rmax cells around the new disc; the front walked
// from P and Q outward), so the cost is linear in the number of discs: about 0.04 s for 5000.
// Reproducibility: std::mt19937_64's output sequence is fixed by the standard, it is mapped to
// doubles by our own arithmetic, and the geometry uses only + - * / and sqrt, which IEEE 754
// rounds exactly; the front's priority queue breaks ties by node id, so no library's heap layout
// matters; and the file forbids fused multiply-adds (below the includes). The same seed therefore
// gives the same discs, bit for bit, on any IEEE-754 machine (tests/test_packing.cpp pins one),
// unless the build overrides that: -ffast-math, or clang's -ffp-contract=fast.
#include "cdem/pcmm/packing.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <fstream>
#include <limits>
#include <queue>
#include <random>
#include <string>
#include <string_view>
#include <tuple>
#include <vector>

#include "cdem/fem/errors.hpp"
#include "cdem/fem/limits.hpp"
#include "cdem/pcmm/band_order.hpp"

// Bit-reproducibility across machines also needs a*b + c rounded twice, as written: forbid the
// compiler to fuse it into one fused multiply-add, which it does by default wherever the target
// has FMA (e.g. GCC with -march=native, any aarch64 build). This file only; the cost is nil.
#if defined(__clang__)
#pragma clang fp contract(off)
#elif defined(__GNUC__)
#pragma GCC optimize("fp-contract=off")
#elif defined(_MSC_VER)
#pragma fp_contract(off)
#endif

namespace cdem::pcmm {

namespace {

// ---------------------------------------------------------------------------------------------
// A uniform cell grid of disc indices (linked lists per cell). Points outside the grid's box are
// clamped to the border cells; clamping never separates two points by more than one cell per
// cell width of distance, so near-neighbour queries stay exact.
class DiscGrid {
 public:
  DiscGrid(double xmin, double ymin, double xmax, double ymax, double cell) : xmin_(xmin), ymin_(ymin) {
    // Keep the cell count bounded (a few far-apart discs must not allocate a huge grid).
    const double w = std::max(xmax - xmin, 0.0), h = std::max(ymax - ymin, 0.0);
    cell = std::max(cell, std::max(w, h) / 4096.0);
    if (!(cell > 0)) cell = 1.0;
    h_ = cell;
    nx_ = static_cast<int>(w / cell) + 1;
    ny_ = static_cast<int>(h / cell) + 1;
    head_.assign(static_cast<std::size_t>(nx_) * ny_, -1);
  }
  void insert(int id, double x, double y) {
    if (static_cast<std::size_t>(id) >= next_.size()) next_.resize(id + 1, -1);
    int& hd = head_[index(ix(x), iy(y))];
    next_[id] = hd;
    hd = id;
  }

  // Calls f(j) for every disc j in the cells within `reach` (a distance) of (x, y).
  template <class F>
  void for_near(double x, double y, double reach, F&& f) const {
    const int k = static_cast<int>(std::ceil(reach / h_));
    const int cx = ix(x), cy = iy(y);
    for (int j = std::max(cy - k, 0); j <= std::min(cy + k, ny_ - 1); ++j)
      for (int i = std::max(cx - k, 0); i <= std::min(cx + k, nx_ - 1); ++i)
        for (int d = head_[index(i, j)]; d >= 0; d = next_[d]) f(d);
  }

 private:
  int ix(double x) const { return clampi((x - xmin_) / h_, nx_); }
  int iy(double y) const { return clampi((y - ymin_) / h_, ny_); }
  static int clampi(double t, int n) {
    if (!(t > 0)) return 0;  // also NaN
    return t >= n - 1 ? n - 1 : static_cast<int>(t);
  }
  std::size_t index(int i, int j) const { return static_cast<std::size_t>(j) * nx_ + i; }

  double xmin_, ymin_, h_ = 1;
  int nx_ = 1, ny_ = 1;
  std::vector<int> head_, next_;
};

// ---------------------------------------------------------------------------------------------
// Random numbers that are the same everywhere: mt19937_64's sequence is specified by the
// standard; the top 53 bits become a double in [0, 1) exactly.
class Rng {
 public:
  explicit Rng(std::uint64_t seed) : g_(seed) {}
  double uniform() { return static_cast<double>(g_() >> 11) * 0x1.0p-53; }

 private:
  std::mt19937_64 g_;
};

// Touching discs are placed this fraction apart (relative to ri + rj), so that round-off in
// their coordinates (a few ulps of the largest coordinate) can never make them overlap, and an
// overlap tolerance of 0 is honoured too. 1e-10 is far below any contact tolerance delta.
constexpr double kGap = 1e-10;

// Centre of a disc of radius r touching discs a and b (kGap apart), on the left of a -> b.
bool touching_left(const Disc& a, const Disc& b, double r, double& cx, double& cy) {
  const double dx = b.x - a.x, dy = b.y - a.y;
  const double d2 = dx * dx + dy * dy, d = std::sqrt(d2);
  const double ra = (a.r + r) * (1 + kGap), rb = (b.r + r) * (1 + kGap);
  if (!(d > 0) || d > ra + rb || d < std::abs(ra - rb)) return false;
  const double t = (ra * ra - rb * rb + d2) / (2 * d);
  const double h2 = ra * ra - t * t, h = h2 > 0 ? std::sqrt(h2) : 0.0;
  const double ex = dx / d, ey = dy / d;
  cx = a.x + t * ex - h * ey;
  cy = a.y + t * ey + h * ex;
  return true;
}

class RandomPacker {
 public:
  RandomPacker(double x0, double y0, double Lx, double Ly, double rmin, double rmax, std::uint64_t seed,
               double tol)
      : x0_(x0), y0_(y0), x1_(x0 + Lx), y1_(y0 + Ly), rmin_(rmin), rmax_(rmax),
        // Half the allowed overlap is used, so the guarantee survives round-off.
        slack_(1 - 0.5 * tol), rng_(seed),
        // Overlapping discs are less than 2 rmax apart: a 3 x 3 block of 2 rmax cells holds them.
        grid_(x0 - rmax, y0 - rmax, x0 + Lx + rmax, y0 + Ly + rmax, 2 * rmax) {}

  std::vector<Disc> run() {
    build_ring();
    advance_front();
    fill_gaps();
    // Numbered in band order (band_order.hpp), not in the order they were made (the boundary
    // ring first, the gap fillers last): then a disc's neighbours are near it in memory too,
    // which every per-particle loop of a run reads them by.
    std::vector<double> x(2 * d_.size()), r(d_.size());
    for (std::size_t i = 0; i < d_.size(); ++i) x[2 * i] = d_[i].x, x[2 * i + 1] = d_[i].y, r[i] = d_[i].r;
    std::vector<Disc> sorted;
    sorted.reserve(d_.size());
    for (const int i : band_order(x, r)) sorted.push_back(d_[i]);
    return sorted;
  }

 private:
  // Drawn radii are uniform on [rmin, rmax] (u in [0, 1), so the clamp only guards round-off).
  double draw_radius() { return std::clamp(rmin_ + rng_.uniform() * (rmax_ - rmin_), rmin_, rmax_); }

  int add_disc(double x, double y, double r) {
    d_.push_back({x, y, r});
    const int id = static_cast<int>(d_.size()) - 1;
    grid_.insert(id, x, y);
    return id;
  }

  // Discs overlapping a candidate by more than the tolerance; `hits` receives them.
  bool clear(double x, double y, double r, std::vector<int>* hits) const {
    bool ok = true;
    grid_.for_near(x, y, 2 * rmax_, [&](int j) {
      const double dx = d_[j].x - x, dy = d_[j].y - y, s = (d_[j].r + r) * slack_;
      if (dx * dx + dy * dy < s * s) {
        ok = false;
        if (hits) hits->push_back(j);
      }
    });
    return ok;
  }
  // Interior discs keep their centre at least r from every side.
  bool inside(double x, double y, double r) const {
    return x - x0_ >= r && x1_ - x >= r && y - y0_ >= r && y1_ - y >= r;
  }

  // A disc touching a and b (left of a -> b) whose radius r overlaps the discs `hits`: shrinks r
  // (down to rlo) until the disc clears every one of them, so it then touches a third disc
  // and fills the pocket instead of leaving it. The radius is found by bisection, which needs
  // only + - * / and sqrt (reproducible). On success r, cx, cy are the fitted disc.
  bool shrink_to_fit(const Disc& a, const Disc& b, double rlo, const std::vector<int>& hits, double& r, double& cx,
                     double& cy) const {
    // Squared clearance to the nearest hit disc (negative: overlap), for radius t.
    const auto clearance = [&](double t, double& x, double& y) {
      if (!touching_left(a, b, t, x, y)) return -1.0;
      double worst = std::numeric_limits<double>::infinity();
      for (const int k : hits) {
        const double dx = d_[k].x - x, dy = d_[k].y - y, s = (d_[k].r + t) * (1 + kGap);
        worst = std::min(worst, dx * dx + dy * dy - s * s);
      }
      return worst;
    };
    double x = 0, y = 0;
    if (!(rlo < r) || clearance(rlo, x, y) < 0) return false;
    double lo = rlo, hi = r;
    for (int it = 0; it < 64; ++it) {
      const double mid = 0.5 * (lo + hi);
      if (!(mid > lo && mid < hi)) break;
      (clearance(mid, x, y) >= 0 ? lo : hi) = mid;
    }
    if (clearance(lo, x, y) < 0 || !inside(x, y, lo) || !clear(x, y, lo, nullptr)) return false;
    r = lo, cx = x, cy = y;
    return true;
  }

  // ---- phase 1: discs centred on the sides ----------------------------------------------------

  // The discs between two corner discs (radii ra, rb) a distance L apart: their radii, touching
  // in sequence and closing exactly on the second corner disc, and the extra spacing between
  // consecutive discs (0 unless no exact closure exists).
  struct Row {
    std::vector<double> r;
    double pad = 0;
  };
  Row side_row(double L, double ra, double rb) {
    Row row;
    std::vector<double>& r = row.r;
    double used = ra * (1 + kGap);  // from the first corner's centre to the last disc's far edge
    const double end = L - rb * (1 + kGap);
    for (;;) {
      const double next = draw_radius();
      if (used + 2 * next * (1 + kGap) <= end) {
        r.push_back(next);
        used += 2 * next * (1 + kGap);
        continue;
      }
      // The drawn disc does not fit: close the row with m equal discs of radius G / m in
      // [rmin, rmax], taking back the last discs placed until such an m exists.
      double G = (end - used) / (2 * (1 + kGap));
      for (;;) {
        if (G <= 0) return row;
        const double mlo = std::ceil(G / rmax_), mhi = std::floor(G / rmin_);
        if (mlo >= 1 && mlo <= mhi) {
          // Shrink by a relative 1e-12 so round-off cannot make the row overlap the corner disc.
          const double rr = std::clamp(G / mlo * (1 - 1e-12), rmin_, rmax_);
          for (int k = 0; k < static_cast<int>(mlo); ++k) r.push_back(rr);
          return row;
        }
        if (r.empty()) break;
        G += r.back();
        r.pop_back();
      }
      // No exact closure exists (e.g. rmin == rmax and L not a multiple of 2r): redo the greedy
      // row and spread the leftover gap evenly between its discs, so that every gap is small
      // (under 2 rmax / the number of gaps) and within any contact tolerance of its neighbours.
      r.clear();
      used = ra * (1 + kGap);
      for (;;) {
        const double again = draw_radius();
        if (used + 2 * again * (1 + kGap) > end) break;
        r.push_back(again);
        used += 2 * again * (1 + kGap);
      }
      row.pad = (end - used) / static_cast<double>(r.size() + 1) * (1 - 1e-12);
      return row;
    }
  }

  // Places the discs of one side from corner disc a to corner disc b (centres on the segment);
  // returns their ids in order.
  std::vector<int> place_side(int a, int b) {
    const Disc A = d_[a], B = d_[b];
    const double dx = B.x - A.x, dy = B.y - A.y, L = std::sqrt(dx * dx + dy * dy);
    const double ex = dx / L, ey = dy / L;
    const Row row = side_row(L, A.r, B.r);
    std::vector<int> ids;
    double s = A.r * (1 + kGap);
    for (const double r : row.r) {
      s += row.pad + r * (1 + kGap);
      // Keep the centre exactly on the side: one coordinate is copied, not computed.
      const double x = ey == 0 ? A.x + s * ex : A.x, y = ex == 0 ? A.y + s * ey : A.y;
      ids.push_back(add_disc(x, y, r));
      s += r * (1 + kGap);
    }
    return ids;
  }

  // A corner disc of radius rc keeps the first discs of its two sides (radii up to rmax, at
  // right angles around it) apart only if rc^2 + 2 rc rmax >= rmax^2, i.e. rc >= (sqrt2 - 1) rmax;
  // wide radius ranges (case C: rmax / rmin = 3) need the floor.
  double corner_radius() { return std::clamp(std::max(draw_radius(), 0.4143 * rmax_), rmin_, rmax_); }

  void build_ring() {
    const int bl = add_disc(x0_, y0_, corner_radius());
    const int br = add_disc(x1_, y0_, corner_radius());
    const int tr = add_disc(x1_, y1_, corner_radius());
    const int tl = add_disc(x0_, y1_, corner_radius());
    // Counter-clockwise, so that the rectangle lies on the left of the front.
    std::vector<int> ring{bl};
    for (const auto& [a, b] : {std::pair{bl, br}, {br, tr}, {tr, tl}, {tl, bl}}) {
      const std::vector<int> side = place_side(a, b);
      ring.insert(ring.end(), side.begin(), side.end());
      if (b != bl) ring.push_back(b);
    }
    const int n = static_cast<int>(ring.size());
    for (int k = 0; k < n; ++k) new_node(ring[k]);
    for (int k = 0; k < n; ++k) {
      nodes_[k].next = (k + 1) % n;
      nodes_[k].prev = (k + n - 1) % n;
      push(k);
    }
  }

  // ---- phase 2: the advancing front -------------------------------------------------------------

  // A front node: a disc in one loop of the front (after a split, a disc can sit in two loops).
  struct Node {
    int disc, next = -1, prev = -1;
    bool alive = true, closed = false;
  };

  int new_node(int disc) {
    nodes_.push_back({disc});
    return static_cast<int>(nodes_.size()) - 1;
  }
  // Lowest first; ties by x, then by node id, so the order is total and reproducible.
  using Key = std::tuple<double, double, int>;
  void push(int node) {
    const Disc& c = d_[nodes_[node].disc];
    heap_.push({c.y, c.x, node});
  }
  void kill(int node) { nodes_[node].alive = false; }
  // Removes the nodes strictly between a and b (going forward from a) from the front.
  void cut(int a, int b) {
    for (int k = nodes_[a].next; k != b; k = nodes_[k].next) kill(k);
    nodes_[a].next = b;
    nodes_[b].prev = a;
  }

  // A front disc whose pair cannot take a disc of `r` is closed: it is no longer chosen as P
  // (it still bounds the front). A smaller disc is tried first.
  void close_or_retry(int p, double& r, bool& again) {
    if (r > rmin_) {
      r = rmin_;
      again = true;
    } else {
      nodes_[p].closed = true;
      again = false;
    }
  }

  // The pocket size (front discs cut off) above which the front is split rather than cut.
  static constexpr int kMaxCut = 3;

  void advance_front() {
    // A generous cap on the work (each pass places, cuts, splits or closes something).
    const double area = (x1_ - x0_ + 2 * rmax_) * (y1_ - y0_ + 2 * rmax_);
    const long cap = 64 * static_cast<long>(area / (3.0 * rmin_ * rmin_)) + 10000;
    std::vector<int> hits;
    for (long iter = 0; iter < cap && !heap_.empty(); ++iter) {
      const int p0 = std::get<2>(heap_.top());
      if (!nodes_[p0].alive || nodes_[p0].closed) {
        heap_.pop();
        continue;
      }
      int p = p0;
      double r = draw_radius();
      for (int attempt = 0; attempt < 1000; ++attempt) {
        const int q = nodes_[p].next;
        if (nodes_[q].next == p || q == p) {  // a loop of one or two discs holds nothing
          kill(p);
          kill(q);
          break;
        }
        const Disc P = d_[nodes_[p].disc], Q = d_[nodes_[q].disc];
        // A pair left apart by a cut needs at least the radius that bridges it.
        double rr = r;
        const double dist = std::sqrt((Q.x - P.x) * (Q.x - P.x) + (Q.y - P.y) * (Q.y - P.y));
        const double bridge = 0.5 * (dist / (1 + kGap) - P.r - Q.r) * (1 + 1e-9);
        if (bridge > rr) rr = bridge;
        double cx = 0, cy = 0;
        if (rr > rmax_ || !touching_left(P, Q, rr, cx, cy)) {
          nodes_[p].closed = true;
          break;
        }
        hits.clear();
        const bool free = clear(cx, cy, rr, &hits);
        if ((free && inside(cx, cy, rr)) ||
            (!hits.empty() && shrink_to_fit(P, Q, std::max(rmin_, bridge), hits, rr, cx, cy))) {
          const int c = new_node(add_disc(cx, cy, rr));
          nodes_[c].prev = p;
          nodes_[c].next = q;
          nodes_[p].next = c;
          nodes_[q].prev = c;
          push(c);
          break;
        }
        // Find the hit front disc nearest to P or Q along this loop, walking both ways at once.
        auto is_hit = [&](int node) {
          return std::find(hits.begin(), hits.end(), nodes_[node].disc) != hits.end();
        };
        int f = q, b = p, found = -1, cutoff = 0;
        bool forward = false;
        for (int steps = 0;; ++steps) {
          f = nodes_[f].next;
          if (f == b) break;
          if (is_hit(f)) {
            found = f, forward = true, cutoff = steps + 1;  // q and the nodes before f
            break;
          }
          b = nodes_[b].prev;
          if (b == f) break;
          if (is_hit(b)) {
            found = b, forward = false, cutoff = steps + 1;  // p and the nodes after b
            break;
          }
        }
        if (found < 0) {  // hit only discs off this loop, or the side: try smaller, then close
          bool again = false;
          close_or_retry(p, r, again);
          if (!again) break;
          continue;
        }
        if (cutoff <= kMaxCut) {  // FHO: cut the small pocket off and try the same disc again
          if (forward) {
            cut(p, found);
          } else {
            cut(found, q);
            p = found;
          }
          continue;
        }
        split(p, found, forward);
        break;
      }
    }
  }

  // Splits the loop through p at the pinch between p and m into two loops, each closed by a
  // link between the two discs. forward: m lies after p's successor.
  void split(int p, int m, bool forward) {
    if (forward) {
      // p -> q ... m -> p, and m' -> (old next of m) ... (old prev of p) -> p' -> m'.
      const int p2 = new_node(nodes_[p].disc), m2 = new_node(nodes_[m].disc);
      const int mn = nodes_[m].next, pp = nodes_[p].prev;
      nodes_[m].next = p, nodes_[p].prev = m;
      nodes_[m2].next = mn, nodes_[mn].prev = m2;
      nodes_[pp].next = p2, nodes_[p2].prev = pp;
      nodes_[p2].next = m2, nodes_[m2].prev = p2;
      push(p2), push(m2);
    } else {
      // m -> ... -> p -> m, and p' -> (old next of p) ... (old prev of m) -> m' -> p'.
      const int p2 = new_node(nodes_[p].disc), m2 = new_node(nodes_[m].disc);
      const int pn = nodes_[p].next, mp = nodes_[m].prev;
      nodes_[p].next = m, nodes_[m].prev = p;
      nodes_[p2].next = pn, nodes_[pn].prev = p2;
      nodes_[mp].next = m2, nodes_[m2].prev = mp;
      nodes_[m2].next = p2, nodes_[p2].prev = m2;
      push(p2), push(m2);
    }
  }

  // ---- phase 3: gap filling ---------------------------------------------------------------------

  bool try_place(const Disc& a, const Disc& b, double r) {
    double cx = 0, cy = 0;
    if (!touching_left(a, b, r, cx, cy)) return false;
    std::vector<int>& hits = scratch_;
    hits.clear();
    const bool free = clear(cx, cy, r, &hits);
    if (!(free && inside(cx, cy, r)) && !(!hits.empty() && shrink_to_fit(a, b, rmin_, hits, r, cx, cy)))
      return false;
    add_disc(cx, cy, r);
    return true;
  }

  void fill_gaps() {
    // Pass 1 visits every disc; later passes only the discs near those the last pass added
    // (a pair that could not take a disc of rmin never can later: discs only accumulate). Passes
    // run until one adds nothing, which leaves the packing saturated: no pair of discs can take
    // a disc of rmin touching both. Each pass adds a disc or ends the loop, so it ends.
    std::vector<char> visit(d_.size(), 1);
    for (;;) {
      const std::size_t before = d_.size();
      for (std::size_t i = 0; i < visit.size(); ++i) {
        if (!visit[i]) continue;
        const double reach = d_[i].r + 3 * rmax_;
        std::vector<int> near;
        grid_.for_near(d_[i].x, d_[i].y, reach, [&](int j) { near.push_back(j); });
        std::sort(near.begin(), near.end());  // the grid's list order is not the search order
        for (const int j : near) {
          if (j == static_cast<int>(i)) continue;
          const Disc a = d_[i], b = d_[j];
          const double dx = b.x - a.x, dy = b.y - a.y;
          if (dx * dx + dy * dy >= (a.r + b.r + 2 * rmax_) * (a.r + b.r + 2 * rmax_)) continue;
          // Each ordered pair offers its left side; (j, i) offers the other.
          const double r = draw_radius();
          if (!try_place(a, b, r) && r > rmin_) try_place(a, b, rmin_);
        }
      }
      if (d_.size() == before) break;
      std::vector<char> next(d_.size(), 0);
      for (std::size_t k = before; k < d_.size(); ++k)
        grid_.for_near(d_[k].x, d_[k].y, 4 * rmax_, [&](int j) { next[j] = 1; });
      visit.swap(next);
    }
  }

  double x0_, y0_, x1_, y1_, rmin_, rmax_, slack_;
  Rng rng_;
  DiscGrid grid_;
  std::vector<Disc> d_;
  std::vector<Node> nodes_;
  std::vector<int> scratch_;
  std::priority_queue<Key, std::vector<Key>, std::greater<Key>> heap_;
};

// ---------------------------------------------------------------------------------------------
// CSV reading helpers.

std::string_view trim(std::string_view s) {
  const auto ws = [](char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\n'; };
  while (!s.empty() && ws(s.front())) s.remove_prefix(1);
  while (!s.empty() && ws(s.back())) s.remove_suffix(1);
  return s;
}

std::vector<std::string_view> split_commas(std::string_view s) {
  std::vector<std::string_view> out;
  for (;;) {
    const std::size_t k = s.find(',');
    out.push_back(trim(s.substr(0, k)));
    if (k == std::string_view::npos) return out;
    s.remove_prefix(k + 1);
  }
}

// A finite number filling the whole field (from_chars: locale-independent, no partial parses).
bool parse_number(std::string_view s, double& v) {
  if (!s.empty() && s.front() == '+') s.remove_prefix(1);
  if (s.empty()) return false;
  const auto [ptr, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  return ec == std::errc() && ptr == s.data() + s.size() && std::isfinite(v);
}

}  // namespace

// ---------------------------------------------------------------------------------------------

std::vector<Disc> regular_packing(double x0, double y0, int nx, int ny, double R) {
  if (nx < 0 || ny < 0 || !(R > 0) || !std::isfinite(R))
    throw InputError("regular_packing: need nx, ny >= 0 and R > 0 (got nx " + std::to_string(nx) + ", ny " +
                     std::to_string(ny) + ", R " + std::to_string(R) + ")");
  std::vector<Disc> d;
  d.reserve(static_cast<std::size_t>(nx) * ny);
  // Row by row from the bottom; coordinates by multiplication, not accumulation, so that
  // neighbours are 2R apart to round-off of one product.
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) d.push_back({x0 + 2 * R * i, y0 + 2 * R * j, R});
  return d;
}

std::vector<Disc> cross_packing(double x0, double y0, int nx, int ny, double R) {
  if (nx < 1 || ny < 0 || !(R > 0) || !std::isfinite(R))
    throw InputError("cross_packing: need nx >= 1, ny >= 0 and R > 0 (got nx " + std::to_string(nx) + ", ny " +
                     std::to_string(ny) + ", R " + std::to_string(R) + ")");
  std::vector<Disc> d;
  d.reserve(cross_count(nx, ny));
  const double dy = std::sqrt(3.0) * R;  // row spacing: discs of adjacent rows touch (R, sqrt3 R)
  for (int j = 0; j < ny; ++j) {
    const bool odd = j % 2 == 1;
    const int n = odd ? nx - 1 : nx;
    const double xs = odd ? x0 + R : x0;
    for (int i = 0; i < n; ++i) d.push_back({xs + 2 * R * i, y0 + dy * j, R});
  }
  return d;
}

std::vector<Disc> random_packing(double x0, double y0, double Lx, double Ly, double rmin, double rmax,
                                 std::uint64_t seed, double overlap_tol) {
  const auto finite = [](double v) { return std::isfinite(v); };
  if (!finite(x0) || !finite(y0) || !finite(Lx) || !finite(Ly) || !(rmin > 0) || !(rmax >= rmin) ||
      !finite(rmax) || !(overlap_tol >= 0) || !(overlap_tol < 1))
    throw InputError("random_packing: need finite x0, y0, Lx, Ly, 0 < rmin <= rmax and 0 <= overlap_tol < 1 "
                     "(got rmin " + std::to_string(rmin) + ", rmax " + std::to_string(rmax) +
                     ", overlap_tol " + std::to_string(overlap_tol) + ")");
  // The corner discs (up to rmax) must not overlap: each side is at least 2 rmax long.
  if (!(Lx >= 2 * rmax * (1 + 1e-9)) || !(Ly >= 2 * rmax * (1 + 1e-9)))
    throw InputError("random_packing: the rectangle " + std::to_string(Lx) + " x " + std::to_string(Ly) +
                     " is smaller than 2 rmax = " + std::to_string(2 * rmax) + " across");
  // A bound on memory (a disc, its front nodes and grid cell take about 100 bytes), far above
  // any case of the paper: at most about 5e7 discs of rmin fit.
  if (!(Lx * Ly / (3.14159 * rmin * rmin) <= 5e7))
    throw InputError("random_packing: more than 5e7 discs could fit (the rectangle is too large for rmin = " +
                     std::to_string(rmin) + ")");
  return RandomPacker(x0, y0, Lx, Ly, rmin, rmax, seed, overlap_tol).run();
}

std::vector<Disc> read_particles(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw InputError(path + ": cannot open the particle file");
  const auto fail = [&](int line, const std::string& what) {
    throw InputError(path + ":" + std::to_string(line) + ": " + what);
  };
  std::vector<Disc> d;
  std::string text;
  int line = 0;
  bool header = false;
  while (std::getline(in, text)) {
    ++line;
    std::string_view s = text;
    if (line == 1 && s.starts_with("\xEF\xBB\xBF")) s.remove_prefix(3);  // a UTF-8 byte-order mark
    if (const std::size_t hash = s.find('#'); hash != std::string_view::npos) s = s.substr(0, hash);
    s = trim(s);
    if (s.empty()) continue;
    const std::vector<std::string_view> f = split_commas(s);
    if (!header) {
      if (f.size() != 3 || f[0] != "x" || f[1] != "y" || f[2] != "r")
        fail(line, "the header must be `x,y,r`, found `" + std::string(s) + "`");
      header = true;
      continue;
    }
    if (f.size() != 3)
      fail(line, "expected 3 fields x,y,r, found " + std::to_string(f.size()) + " in `" + std::string(s) + "`");
    double v[3];
    static constexpr const char* names[3] = {"x", "y", "r"};
    for (int k = 0; k < 3; ++k)
      if (!parse_number(f[k], v[k]))
        fail(line, std::string(names[k]) + " is not a finite number: `" + std::string(f[k]) + "`");
    if (!(v[2] > 0)) fail(line, "r must be > 0, found " + std::string(f[2]));
    if (v[2] < kMinRadius) fail(line, "r must be at least 1e-100 (limits.hpp), found " + std::string(f[2]));
    for (int k = 0; k < 3; ++k)
      if (std::abs(v[k]) > kMaxLength)
        fail(line, std::string(names[k]) + " must be at most 1e100 in magnitude (limits.hpp), found " + std::string(f[k]));
    d.push_back({v[0], v[1], v[2]});
  }
  if (in.bad()) fail(line, "read error");
  if (!header) fail(std::max(line, 1), "no header `x,y,r` (the file holds no data)");
  return d;
}

Overlap max_overlap(const std::vector<Disc>& d) {
  Overlap worst{0.0, -1, -1};
  if (d.size() < 2) return worst;
  double xmin = d[0].x, xmax = d[0].x, ymin = d[0].y, ymax = d[0].y, rmax = 0;
  for (const Disc& c : d) {
    xmin = std::min(xmin, c.x), xmax = std::max(xmax, c.x);
    ymin = std::min(ymin, c.y), ymax = std::max(ymax, c.y);
    rmax = std::max(rmax, c.r);
  }
  if (!(rmax > 0)) return worst;
  // Cells of 2 rmax: any overlapping pair lies in one 3 x 3 block. Keep about n cells at most.
  const double area = (xmax - xmin) * (ymax - ymin);
  const double cell = std::max(2 * rmax, std::sqrt(area / static_cast<double>(d.size())));
  DiscGrid grid(xmin, ymin, xmax, ymax, cell);
  for (int i = 0; i < static_cast<int>(d.size()); ++i) grid.insert(i, d[i].x, d[i].y);
  for (int i = 0; i < static_cast<int>(d.size()); ++i) {
    grid.for_near(d[i].x, d[i].y, 2 * rmax, [&](int j) {
      if (j <= i) return;
      const double s = d[i].r + d[j].r;
      if (!(s > 0)) return;
      const double dx = d[j].x - d[i].x, dy = d[j].y - d[i].y;
      const double f = (s - std::sqrt(dx * dx + dy * dy)) / s;
      // Ties go to the lowest pair (the grid's visiting order is not index order).
      if (f > worst.fraction ||
          (f == worst.fraction && f > 0 && std::pair{i, j} < std::pair{worst.i, worst.j})) {
        worst = {f, i, j};
      }
    });
  }
  return worst;
}

}  // namespace cdem::pcmm
