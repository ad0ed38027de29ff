// The exact element-system check of validator.hpp.
//
// Overlay: every distinct edge (particle pair) of every non-degenerate element is inserted into a
// CGAL::Arrangement_2 of segments over the exact-constructions kernel (one aggregated sweep). Each
// element triangle is then a union of bounded faces, and the cover sum 1/N_e is constant on each
// face. For a bounded face f we take a halfedge h of its outer boundary (f lies to the left of h),
// shoot a ray from the midpoint m of h along h's left normal, and find the nearest point where the
// ray meets any other boundary edge of f (outer or inner boundaries): the open segment from m to
// that point lies in f, so its midpoint q is a point strictly inside f, constructed exactly. The
// triangles holding q are found with exact orientation tests among the candidates of a bin grid
// over the triangles' bounding boxes. Since every triangle edge is an arrangement edge, q is never
// on a triangle's boundary (checked). Face areas are taken with the shoelace formula over all
// boundaries of the face (outer counter-clockwise, inner clockwise, so holes subtract) from the
// vertices rounded to double.
//
// Regular triangulation: CGAL::Regular_triangulation_2 over the inexact-constructions kernel (its
// predicates are exact, which is all it needs), weighted points (centre, r^2), inserted as one
// range with the particle index as vertex info.
#include "cdem/pcmm/validator.hpp"

#include <CGAL/Arr_segment_traits_2.h>
#include <CGAL/Arrangement_2.h>
#include <CGAL/Exact_predicates_exact_constructions_kernel.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Regular_triangulation_2.h>
#include <CGAL/Triangulation_vertex_base_with_info_2.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <utility>

#include "cdem/pcmm/contacts.hpp"

namespace cdem::pcmm {

namespace {

using Ek = CGAL::Exact_predicates_exact_constructions_kernel;
using EPoint = Ek::Point_2;
using Traits = CGAL::Arr_segment_traits_2<Ek>;
using Arrangement = CGAL::Arrangement_2<Traits>;
using Halfedge = Arrangement::Halfedge_const_handle;
using Face = Arrangement::Face_const_handle;

using Ik = CGAL::Exact_predicates_inexact_constructions_kernel;
using RVb = CGAL::Triangulation_vertex_base_with_info_2<int, Ik, CGAL::Regular_triangulation_vertex_base_2<Ik>>;
using RFb = CGAL::Regular_triangulation_face_base_2<Ik>;
using RTds = CGAL::Triangulation_data_structure_2<RVb, RFb>;
using Regular = CGAL::Regular_triangulation_2<Ik, RTds>;

using Triple = std::array<int, 3>;

Triple sorted(Triple t) {
  std::sort(t.begin(), t.end());
  return t;
}

// A non-degenerate element in the overlay.
struct Tri {
  int v[3];
  CGAL::Orientation o;            // LEFT_TURN or RIGHT_TURN
  double lo[2], hi[2];            // bounding box, slightly inflated
  double w;                       // its weight 1/N
};

// Uniform bin grid over the triangles' (inflated) bounding boxes: candidates for a point.
class TriGrid {
 public:
  explicit TriGrid(const std::vector<Tri>& tris) {
    if (tris.empty()) return;
    lo_[0] = lo_[1] = std::numeric_limits<double>::infinity();
    double hi[2] = {-lo_[0], -lo_[1]}, mean_extent = 0;
    for (const Tri& t : tris) {
      for (int d = 0; d < 2; ++d) {
        lo_[d] = std::min(lo_[d], t.lo[d]);
        hi[d] = std::max(hi[d], t.hi[d]);
      }
      mean_extent += std::max(t.hi[0] - t.lo[0], t.hi[1] - t.lo[1]);
    }
    mean_extent /= static_cast<double>(tris.size());
    const double span = std::max(hi[0] - lo_[0], hi[1] - lo_[1]);
    // About one triangle size per cell, at most ~4 cells per triangle on average; capped so the
    // grid never outgrows the input.
    const double cap = std::sqrt(4.0 * static_cast<double>(tris.size())) + 1;
    h_ = std::max(mean_extent, span / cap);
    if (!(h_ > 0)) h_ = 1;
    for (int d = 0; d < 2; ++d) dim_[d] = std::max(1, static_cast<int>(std::floor((hi[d] - lo_[d]) / h_)) + 1);
    std::vector<int> count(static_cast<std::size_t>(dim_[0]) * dim_[1] + 1, 0);
    auto for_cells = [&](const Tri& t, auto&& fn) {
      const int i0 = cell(t.lo[0], 0), i1 = cell(t.hi[0], 0), j0 = cell(t.lo[1], 1), j1 = cell(t.hi[1], 1);
      for (int j = j0; j <= j1; ++j)
        for (int i = i0; i <= i1; ++i) fn(static_cast<std::size_t>(j) * dim_[0] + i);
    };
    for (const Tri& t : tris) for_cells(t, [&](std::size_t c) { ++count[c + 1]; });
    for (std::size_t c = 1; c < count.size(); ++c) count[c] += count[c - 1];
    start_ = count;
    index_.resize(static_cast<std::size_t>(count.back()));
    for (std::size_t k = 0; k < tris.size(); ++k)
      for_cells(tris[k], [&](std::size_t c) { index_[static_cast<std::size_t>(count[c]++)] = static_cast<int>(k); });
  }

  // The triangles whose bin holds (px, py) (a superset of those whose box holds it).
  std::pair<const int*, const int*> candidates(double px, double py) const {
    if (index_.empty()) return {nullptr, nullptr};
    const std::size_t c = static_cast<std::size_t>(cell(py, 1)) * dim_[0] + cell(px, 0);
    return {index_.data() + start_[c], index_.data() + start_[c + 1]};
  }

 private:
  int cell(double v, int d) const {
    const double s = std::floor((v - lo_[d]) / h_);
    if (!(s > 0)) return 0;
    return std::min(dim_[d] - 1, static_cast<int>(std::min(s, 1e9)));
  }
  double lo_[2] = {0, 0}, h_ = 1;
  int dim_[2] = {1, 1};
  std::vector<int> start_, index_;
};

// Twice the signed area enclosed by one boundary cycle (shoelace, vertices rounded to double).
template <class Circulator>
double twice_area(Circulator first) {
  double s = 0;
  Circulator c = first;
  do {
    const EPoint& a = c->source()->point();
    const EPoint& b = c->target()->point();
    const double ax = CGAL::to_double(a.x()), ay = CGAL::to_double(a.y());
    const double bx = CGAL::to_double(b.x()), by = CGAL::to_double(b.y());
    s += ax * by - ay * bx;
  } while (++c != first);
  return s;
}

// A point strictly inside bounded face f (see the file comment).
EPoint interior_point(Face f) {
  const Halfedge h = f->outer_ccb();
  const EPoint& s = h->source()->point();
  const EPoint& t = h->target()->point();
  const EPoint m = CGAL::midpoint(s, t);
  const Ek::Ray_2 ray(m, Ek::Vector_2(s.y() - t.y(), t.x() - s.x()));  // left normal of s -> t
  bool found = false;
  EPoint best;
  Ek::FT best_d2 = 0;
  auto consider = [&](const EPoint& p) {
    const Ek::FT d2 = CGAL::squared_distance(m, p);
    if (!found || d2 < best_d2) {
      found = true;
      best = p;
      best_d2 = d2;
    }
  };
  auto scan = [&](Arrangement::Ccb_halfedge_const_circulator first) {
    Arrangement::Ccb_halfedge_const_circulator c = first;
    do {
      const Halfedge e = c;
      if (e != h && e != h->twin()) {
        const Ek::Segment_2 seg(e->source()->point(), e->target()->point());
        if (CGAL::do_intersect(ray, seg)) {
          const auto hit = CGAL::intersection(ray, seg);
          if (hit) {
            if (const EPoint* p = boost::get<EPoint>(&*hit)) {
              consider(*p);
            } else if (const Ek::Segment_2* sg = boost::get<Ek::Segment_2>(&*hit)) {
              consider(sg->source());
              consider(sg->target());
            }
          }
        }
      }
    } while (++c != first);
  };
  scan(f->outer_ccb());
  for (auto it = f->inner_ccbs_begin(); it != f->inner_ccbs_end(); ++it) scan(*it);
  for (auto it = f->isolated_vertices_begin(); it != f->isolated_vertices_end(); ++it)
    if (ray.has_on(it->point())) consider(it->point());
  if (!found) throw std::logic_error("validate_elements: no interior point for a bounded face");
  return CGAL::midpoint(m, best);
}

}  // namespace

ValidationReport validate_elements(const std::vector<double>& x, const std::vector<double>& r,
                                   const std::vector<std::array<int, 3>>& keys, const std::vector<int>& n,
                                   double delta) {
  if (n.size() != keys.size()) throw std::invalid_argument("validate_elements: keys and n differ in size");
  std::vector<double> w(n.size());
  for (std::size_t e = 0; e < n.size(); ++e) {
    if (n[e] < 1)
      throw std::invalid_argument("validate_elements: element " + std::to_string(e) + " has N = " +
                                  std::to_string(n[e]));
    w[e] = 1.0 / n[e];
  }
  return validate_elements(x, r, keys, w, delta);
}

ValidationReport validate_elements(const std::vector<double>& x, const std::vector<double>& r,
                                   const std::vector<std::array<int, 3>>& keys, const std::vector<double>& w,
                                   double delta) {
  const int np = static_cast<int>(r.size());
  if (x.size() != 2 * r.size())
    throw std::invalid_argument("validate_elements: x must hold 2 coordinates per radius");
  if (w.size() != keys.size()) throw std::invalid_argument("validate_elements: keys and weights differ in size");
  for (std::size_t e = 0; e < keys.size(); ++e) {
    for (int v : keys[e])
      if (v < 0 || v >= np)
        throw std::invalid_argument("validate_elements: element " + std::to_string(e) + " names particle " +
                                    std::to_string(v) + " of " + std::to_string(np));
    if (!(w[e] > 0 && w[e] <= 1))
      throw std::invalid_argument("validate_elements: element " + std::to_string(e) + " has weight " +
                                  std::to_string(w[e]) + " (1/N must be in (0, 1])");
  }

  ValidationReport rep;
  rep.elements = static_cast<int>(keys.size());

  // Exact points of the particles (double -> exact is lossless).
  std::vector<EPoint> P;
  P.reserve(static_cast<std::size_t>(np));
  for (int i = 0; i < np; ++i) P.emplace_back(x[2 * i], x[2 * i + 1]);

  // Orientation, weighted area, the overlay's triangles and their distinct edges.
  std::vector<Tri> tris;
  std::vector<std::pair<int, int>> edges;
  for (std::size_t e = 0; e < keys.size(); ++e) {
    const auto& k = keys[e];
    const CGAL::Orientation o = CGAL::orientation(P[k[0]], P[k[1]], P[k[2]]);
    if (o == CGAL::COLLINEAR) {
      ++rep.degenerate;
      continue;
    }
    if (o == CGAL::RIGHT_TURN) ++rep.inverted;
    const double* a = &x[2 * k[0]];
    const double* b = &x[2 * k[1]];
    const double* c = &x[2 * k[2]];
    const double S = 0.5 * std::abs((b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0]));
    rep.weighted_area += S * w[e];
    Tri t{{k[0], k[1], k[2]}, o, {0, 0}, {0, 0}, w[e]};
    for (int d = 0; d < 2; ++d) {
      const double lo = std::min({a[d], b[d], c[d]}), hi = std::max({a[d], b[d], c[d]});
      const double pad = 1e-12 * std::max({1.0, std::abs(lo), std::abs(hi), hi - lo});
      t.lo[d] = lo - pad;
      t.hi[d] = hi + pad;
    }
    tris.push_back(t);
    for (int i = 0; i < 3; ++i) {
      const int u = k[i], v = k[(i + 1) % 3];
      edges.emplace_back(std::min(u, v), std::max(u, v));
    }
  }
  std::sort(edges.begin(), edges.end());
  edges.erase(std::unique(edges.begin(), edges.end()), edges.end());

  // The overlay.
  Arrangement arr;
  {
    std::vector<Traits::Curve_2> segs;
    segs.reserve(edges.size());
    for (const auto& [u, v] : edges) segs.emplace_back(P[u], P[v]);
    CGAL::insert(arr, segs.begin(), segs.end());
  }
  const TriGrid grid(tris);
  bool any_face = false;
  double cover_area = 0, off_area = 0, dev2_area = 0;
  std::vector<std::pair<double, int>> per_w;  // (weight, number of covering elements with that weight)
  for (auto f = arr.faces_begin(); f != arr.faces_end(); ++f) {
    if (f->is_unbounded()) continue;
    double area2 = twice_area(f->outer_ccb());
    for (auto it = f->inner_ccbs_begin(); it != f->inner_ccbs_end(); ++it) area2 += twice_area(*it);
    const double area = 0.5 * area2;

    const EPoint q = interior_point(f);
    const double qx = CGAL::to_double(q.x()), qy = CGAL::to_double(q.y());
    per_w.clear();
    const auto [cb, ce] = grid.candidates(qx, qy);
    for (const int* it = cb; it != ce; ++it) {
      const Tri& t = tris[static_cast<std::size_t>(*it)];
      if (qx < t.lo[0] || qx > t.hi[0] || qy < t.lo[1] || qy > t.hi[1]) continue;
      const EPoint& A = P[t.v[0]];
      const EPoint& B = P[t.v[1]];
      const EPoint& C = P[t.v[2]];
      const CGAL::Orientation o1 = CGAL::orientation(A, B, q);
      if (o1 == CGAL::opposite(t.o)) continue;
      const CGAL::Orientation o2 = CGAL::orientation(B, C, q);
      if (o2 == CGAL::opposite(t.o)) continue;
      const CGAL::Orientation o3 = CGAL::orientation(C, A, q);
      if (o3 == CGAL::opposite(t.o)) continue;
      if (o1 == CGAL::COLLINEAR || o2 == CGAL::COLLINEAR || o3 == CGAL::COLLINEAR)
        throw std::logic_error("validate_elements: a face's interior point lies on an element edge");
      auto p = std::find_if(per_w.begin(), per_w.end(), [&](const auto& pw) { return pw.first == t.w; });
      if (p == per_w.end())
        per_w.emplace_back(t.w, 1);
      else
        ++p->second;
    }
    if (per_w.empty()) continue;  // a hole of the element system
    std::sort(per_w.begin(), per_w.end());
    double cover = 0;
    for (const auto& [ww, cnt] : per_w) cover += cnt * ww;
    if (!any_face) {
      rep.cover_min = rep.cover_max = cover;
      any_face = true;
    }
    rep.cover_min = std::min(rep.cover_min, cover);
    rep.cover_max = std::max(rep.cover_max, cover);
    rep.union_area += area;
    cover_area += cover * area;
    if (std::abs(cover - 1) > 1e-9) off_area += area;
    dev2_area += (cover - 1) * (cover - 1) * area;
  }
  if (rep.union_area > 0) {
    rep.coverage_identity_error = std::abs(rep.weighted_area - rep.union_area) / rep.union_area;
    rep.cover_mean = cover_area / rep.union_area;
    rep.cover_area_off = off_area / rep.union_area;
    rep.cover_rms_deviation = std::sqrt(dev2_area / rep.union_area);
  }

  // The regular triangulation, restricted to contact faces, against the element particle sets.
  std::vector<Triple> elem_sets;
  elem_sets.reserve(keys.size());
  for (const auto& k : keys) elem_sets.push_back(sorted(k));
  std::sort(elem_sets.begin(), elem_sets.end());
  elem_sets.erase(std::unique(elem_sets.begin(), elem_sets.end()), elem_sets.end());

  std::vector<Triple> reg_sets;
  if (np >= 3) {
    std::vector<std::pair<Regular::Weighted_point, int>> wp;
    wp.reserve(static_cast<std::size_t>(np));
    for (int i = 0; i < np; ++i)
      wp.emplace_back(Regular::Weighted_point(Ik::Point_2(x[2 * i], x[2 * i + 1]), r[i] * r[i]), i);
    Regular rt;
    rt.insert(wp.begin(), wp.end());
    if (rt.dimension() == 2) {
      for (auto f = rt.finite_faces_begin(); f != rt.finite_faces_end(); ++f) {
        const Triple t = {f->vertex(0)->info(), f->vertex(1)->info(), f->vertex(2)->info()};
        bool contact = true;
        for (int i = 0; i < 3 && contact; ++i) contact = touching(x.data(), r.data(), t[i], t[(i + 1) % 3], delta);
        if (contact) reg_sets.push_back(sorted(t));
      }
    }
  }
  std::sort(reg_sets.begin(), reg_sets.end());
  reg_sets.erase(std::unique(reg_sets.begin(), reg_sets.end()), reg_sets.end());
  rep.regular_faces = static_cast<int>(reg_sets.size());
  for (const Triple& t : reg_sets)
    if (std::binary_search(elem_sets.begin(), elem_sets.end(), t)) ++rep.regular_faces_matched;
  for (const Triple& t : elem_sets)
    if (!std::binary_search(reg_sets.begin(), reg_sets.end(), t)) ++rep.elements_not_regular;
  return rep;
}

}  // namespace cdem::pcmm
