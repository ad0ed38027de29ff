#include "cdem/coupling/point_edge_contacts.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <type_traits>

#include "cdem/coupling/point_edge.hpp"
#include "cdem/fem/checkpoint.hpp"
#include "cdem/fem/errors.hpp"
#include "cdem/fem/parallel.hpp"

namespace cdem::coupling {

namespace {
// A projection this close to an edge's end (as a fraction of its length) counts as at the end: the
// shared vertex of two chained edges then belongs to exactly one of them whatever the round-off.
constexpr double kEndTol = 1e-9;
constexpr double kInf = std::numeric_limits<double>::infinity();
const double kHandOverCos = std::cos(30.0 * std::acos(-1.0) / 180);
}  // namespace

PointEdgeContacts::PointEdgeContacts(std::string name, const ContactLaw& law, double skin)
    : name_(std::move(name)), law_(law), skin_(skin) {
  if (!(law.kn > 0) || !(law.ks >= 0)) throw InputError(this->name() + ": K_n must be > 0 and K_s >= 0");
  if (!(skin > 0)) throw InputError(this->name() + ": the skin must be > 0");
}

int PointEdgeContacts::source_of(std::vector<double>* x, std::vector<double>* v, std::vector<double>* f,
                                 const std::vector<double>* m, const BlockSolver* b, const pcmm::ParticleSolver* p) {
  for (std::size_t k = 0; k < sources_.size(); ++k)
    if (sources_[k].x == x) return static_cast<int>(k);
  sources_.push_back({x, v, f, m, "", b, p});
  return static_cast<int>(sources_.size()) - 1;
}

int PointEdgeContacts::body_of(const void* solver, int block) {
  const std::pair<const void*, int> key{solver, block};
  for (std::size_t k = 0; k < bodies_.size(); ++k)
    if (bodies_[k] == key) return static_cast<int>(k);
  bodies_.push_back(key);
  return static_cast<int>(bodies_.size()) - 1;
}

void PointEdgeContacts::add_particles(pcmm::ParticleSolver& ps) {
  if (finalized_) throw std::logic_error("PointEdgeContacts::add_particles after finalize");
  if (static_cast<int>(ps.f_con.size()) != 2 * ps.size())
    throw std::logic_error("PointEdgeContacts::add_particles: finalize the particle solver first");
  const int src = source_of(&ps.p.x, &ps.p.v, &ps.f_con, &ps.p.mass, nullptr, &ps);
  const int body = body_of(&ps, -1);
  for (int i = 0; i < ps.size(); ++i) {
    point_src_.push_back(src), point_idx_.push_back(i), point_body_.push_back(body);
    point_r_.push_back(ps.p.radius[i]);
    point_area_.push_back(2 * ps.p.radius[i]);
  }
}

void PointEdgeContacts::add_block_vertices(BlockSolver& b, int block) {
  if (finalized_) throw std::logic_error("PointEdgeContacts::add_block_vertices after finalize");
  if (static_cast<int>(b.f_con.size()) != 2 * b.num_nodes())
    throw std::logic_error("PointEdgeContacts::add_block_vertices: finalize the block solver first");
  const int src = source_of(&b.x, &b.v, &b.f_con, &b.mass, &b, nullptr);
  const int body = body_of(&b, block);
  const BlockBoundary bb = block_boundary(b, block);
  for (std::size_t k = 0; k < bb.vertex.size(); ++k) {
    point_src_.push_back(src), point_idx_.push_back(bb.vertex[k]), point_body_.push_back(body);
    point_r_.push_back(0.0);
    point_area_.push_back(bb.tributary[k]);
  }
}

void PointEdgeContacts::add_block_edges(BlockSolver& b, int block) {
  if (finalized_) throw std::logic_error("PointEdgeContacts::add_block_edges after finalize");
  if (static_cast<int>(b.f_con.size()) != 2 * b.num_nodes())
    throw std::logic_error("PointEdgeContacts::add_block_edges: finalize the block solver first");
  const int src = source_of(&b.x, &b.v, &b.f_con, &b.mass, &b, nullptr);
  const int body = body_of(&b, block);
  const BlockBoundary bb = block_boundary(b, block);
  // Edge nodes of this block, one entry per solver node it uses.
  std::vector<int> local(b.num_nodes(), -1);
  auto node = [&](int n) {
    if (local[n] < 0) {
      local[n] = static_cast<int>(node_src_.size());
      node_src_.push_back(src), node_idx_.push_back(n);
    }
    return local[n];
  };
  const int e0 = num_edges();
  for (std::size_t k = 0; k < bb.edge.size(); ++k) {
    edge_a_.push_back(node(bb.edge[k][0]));
    edge_b_.push_back(node(bb.edge[k][1]));
    edge_body_.push_back(body);
    edge_prev_.push_back(bb.prev[k] >= 0 ? e0 + bb.prev[k] : -1);
    edge_next_.push_back(bb.next[k] >= 0 ? e0 + bb.next[k] : -1);
    edge_wall_.push_back(-1);
    edge_local_.push_back(static_cast<int>(k));
    edge_depth_.push_back(law_.depth > 0 ? law_.depth : 0.5 * bb.shortest_edge);
  }
}

void PointEdgeContacts::add_wall(const Wall& w) {
  if (finalized_) throw std::logic_error("PointEdgeContacts::add_wall after finalize");
  if (!(std::hypot(w.to[0] - w.from[0], w.to[1] - w.from[1]) > 0))
    throw InputError(name() + ": wall '" + w.name + "' has zero length");
  const int src = source_of(&wall_x_, &wall_v_, &wall_f_, &wall_m_, nullptr, nullptr);
  const int k = static_cast<int>(walls_.size());
  walls_.push_back(w);
  // The material lies left of from -> to; an edge's outward normal points right of i -> j, so the
  // wall's edge runs to -> from.
  for (const double* q : {w.to, w.from}) {
    wall_x_.push_back(q[0]), wall_x_.push_back(q[1]);
    wall_v_.push_back(0), wall_v_.push_back(0), wall_f_.push_back(0), wall_f_.push_back(0);
    wall_m_.push_back(kInf);
    node_src_.push_back(src), node_idx_.push_back(static_cast<int>(wall_m_.size()) - 1);
  }
  edge_a_.push_back(static_cast<int>(node_src_.size()) - 2);
  edge_b_.push_back(static_cast<int>(node_src_.size()) - 1);
  edge_body_.push_back(body_of(&walls_, k));
  edge_prev_.push_back(-1), edge_next_.push_back(-1);
  edge_wall_.push_back(k);
  edge_local_.push_back(0);
  edge_depth_.push_back(law_.depth);  // <= 0: set in finalize, from the points
}

void PointEdgeContacts::finalize() {
  // A wall's default depth: the largest point size (a particle's radius, half a vertex's
  // tributary length), deep enough for any spring's own penetration, shallow enough that only
  // points near the wall are candidates.
  double size = 0;
  for (int p = 0; p < num_points(); ++p) size = std::max(size, point_r_[p] > 0 ? point_r_[p] : 0.5 * point_area_[p]);
  for (int e = 0; e < num_edges(); ++e)
    if (edge_wall_[e] >= 0 && !(edge_depth_[e] > 0)) edge_depth_[e] = size;
  double depth = 0;
  for (double d : edge_depth_) depth = std::max(depth, d);
  point_reach_.resize(num_points());
  for (int p = 0; p < num_points(); ++p) point_reach_[p] = point_r_[p] + depth;
  finalized_ = true;
  gather();
  cand_.build({&px_, &point_reach_, &nx_, &edge_a_, &edge_b_, &point_body_, &edge_body_}, skin_);
}

void PointEdgeContacts::gather() {
  const int np = num_points(), nn = static_cast<int>(node_src_.size());
  px_.resize(2 * np), pv_.resize(2 * np), nx_.resize(2 * nn), nv_.resize(2 * nn);
  for (int p = 0; p < np; ++p) {
    const Source& s = sources_[point_src_[p]];
    const int i = point_idx_[p];
    for (int c = 0; c < 2; ++c) px_[2 * p + c] = (*s.x)[2 * i + c], pv_[2 * p + c] = (*s.v)[2 * i + c];
  }
  for (int n = 0; n < nn; ++n) {
    const Source& s = sources_[node_src_[n]];
    const int i = node_idx_[n];
    for (int c = 0; c < 2; ++c) nx_[2 * n + c] = (*s.x)[2 * i + c], nv_[2 * n + c] = (*s.v)[2 * i + c];
  }
}

void PointEdgeContacts::update_topology(const StepInfo& s) {
  if (!finalized_) throw std::logic_error("PointEdgeContacts: finalize before the first step");
  gather();
  const EdgeSearchInput in{&px_, &point_reach_, &nx_, &edge_a_, &edge_b_, &point_body_, &edge_body_};
  if (cand_.needs_rebuild(in)) cand_.build(in, skin_);
  find_contacts(s);
  first_ = false;
}

void PointEdgeContacts::find_contacts(const StepInfo& s) {
  const auto& start = cand_.start();
  const auto& index = cand_.index();
  std::vector<PointEdgeContact> fresh, hits;
  for (int p = 0; p < num_points(); ++p) {
    if (start[p] == start[p + 1]) continue;
    const double x = px_[2 * p], y = px_[2 * p + 1], R = point_r_[p];
    hits.clear();
    for (int k = start[p]; k < start[p + 1]; ++k) {
      const int e = index[k];
      if (edge_wall_[e] >= 0 && s.t >= walls_[edge_wall_[e]].removed_at) continue;  // a removed gate
      const int a = edge_a_[e], b = edge_b_[e];
      const double xa = nx_[2 * a], ya = nx_[2 * a + 1], xb = nx_[2 * b], yb = nx_[2 * b + 1];
      const EdgeProjection pr = project_on_edge(x, y, xa, ya, xb, yb);
      const double hi = edge_next_[e] >= 0 ? 1 - kEndTol : 1 + kEndTol;
      PointEdgeContact c;
      c.point = p, c.edge = e;
      if (pr.wj >= -kEndTol && pr.wj < hi) {  // P17: the projection falls inside the edge
        if (!(pr.d < R && pr.d > -edge_depth_[e])) continue;
        const double L = std::hypot(xb - xa, yb - ya);
        c.wj = std::clamp(pr.wj, 0.0, 1.0);
        c.wi = 1 - c.wj;
        c.nx = (yb - ya) / L, c.ny = -(xb - xa) / L;
        c.d = pr.d;
      } else if (R > 0 && pr.d > 0 && (pr.wj >= hi || edge_prev_[e] < 0)) {  // the wedge at an end vertex
        const bool end = pr.wj >= hi;
        const double vx = end ? xb : xa, vy = end ? yb : ya, dist = std::hypot(x - vx, y - vy);
        if (!(dist < R && dist > 0)) continue;
        c.at_vertex = true;
        c.wi = end ? 0 : 1, c.wj = end ? 1 : 0;
        c.nx = (x - vx) / dist, c.ny = (y - vy) / dist;
        c.d = dist;
      } else {
        continue;
      }
      hits.push_back(c);
    }
    // Selection within each body (a body's edges are contiguous, so hits come grouped by body).
    for (std::size_t g0 = 0; g0 < hits.size();) {
      std::size_t g1 = g0;
      while (g1 < hits.size() && edge_body_[hits[g1].edge] == edge_body_[hits[g0].edge]) ++g1;
      bool inside = false;  // the centre is inside this body: no wedge contacts
      for (std::size_t h = g0; h < g1; ++h) inside = inside || (!hits[h].at_vertex && hits[h].d <= 0);
      for (std::size_t h = g0; h < g1; ++h) {
        const PointEdgeContact& c = hits[h];
        if (inside && c.at_vertex) continue;
        if (c.at_vertex && c.wj == 1) {  // dropped if the edge after the vertex has the point inside
          bool taken = false;
          for (std::size_t q = g0; q < g1; ++q) taken = taken || (!hits[q].at_vertex && hits[q].edge == edge_next_[c.edge]);
          if (taken) continue;
        }
        fresh.push_back(c);
      }
      g0 = g1;
    }
  }
  // History by (point, edge): both lists are in (point, edge) order, so one merge walk carries the
  // springs over; a new pair takes over the spring of its point on a chained edge it left.
  std::vector<char> used(contacts_.size(), 0);
  std::size_t j = 0;
  for (PointEdgeContact& c : fresh) {
    while (j < contacts_.size() && (contacts_[j].point < c.point || (contacts_[j].point == c.point && contacts_[j].edge < c.edge))) ++j;
    if (j < contacts_.size() && contacts_[j].point == c.point && contacts_[j].edge == c.edge) {
      c.spring = contacts_[j].spring;
      used[j] = 1;
      continue;
    }
    c.spring.broken = !first_;  // only contacts present at the start are bonded
  }
  // Hand-over, after every kept pair is marked: an old pair still in contact never hands over.
  std::size_t q0 = 0;
  for (PointEdgeContact& c : fresh) {
    while (q0 < contacts_.size() && contacts_[q0].point < c.point) ++q0;
    bool own = false;
    for (std::size_t q = q0; q < contacts_.size() && contacts_[q].point == c.point; ++q)
      own = own || contacts_[q].edge == c.edge;
    if (own) continue;
    for (std::size_t q = q0; q < contacts_.size() && contacts_[q].point == c.point; ++q) {
      const int e = contacts_[q].edge;
      if (used[q] || (e != edge_prev_[c.edge] && e != edge_next_[c.edge])) continue;
      // Only across a vertex the point passes smoothly: normals within 30 degrees (a flat or
      // gently turning chain, or the end of a roll around a corner on the vertex normal). A block
      // vertex that switches from one face of a corner to the other starts afresh.
      if (contacts_[q].nx * c.nx + contacts_[q].ny * c.ny < kHandOverCos) continue;
      c.spring = contacts_[q].spring;
      used[q] = 1;
      break;
    }
  }
  contacts_ = std::move(fresh);
}

void PointEdgeContacts::contact_forces(const StepInfo& s) {
  // Springs (P19-P22) in parallel, each contact on its own; then the forces are added in contact
  // order (P23, P24), so the sums are the same on any number of threads.
  const SpringParams base = law_.spring(1.0);
  const int nc = static_cast<int>(contacts_.size());
  const auto slip = chunked_reduce<1>(nc, [&](int b, int e, std::array<double, 1>& acc) {
    for (int k = b; k < e; ++k) {
      PointEdgeContact& c = contacts_[k];
      const int a = edge_a_[c.edge], bn = edge_b_[c.edge];
      // P19: the point's velocity relative to the edge's point of contact, over the step.
      const double ddx = (pv_[2 * c.point] - (c.wi * nv_[2 * a] + c.wj * nv_[2 * bn])) * s.dt;
      const double ddy = (pv_[2 * c.point + 1] - (c.wi * nv_[2 * a + 1] + c.wj * nv_[2 * bn + 1])) * s.dt;
      // P20: into the edge's frame, normal n and tangent t = (-n_y, n_x).
      //
      // Measured alternative: the normal increment as the change of the gap d between steps (so the
      // normal spring is K_n times the overlap since touching). It let a block sliding on a chained
      // incline invert within 800 steps, and conserved the energy of a cluster impact no better
      // (3.2% against 2.1% at 0.8 x the step); P19's velocities are kept. Their cost: the first
      // increment counts the whole last step's approach, part of it made before touching, so a
      // contact can let go still loaded by up to K_n v dt (its energy is lost, at most 1/2 K_n
      // (v dt)^2 per contact; the ledger counts it as contact work).
      const double ddn = ddx * c.nx + ddy * c.ny, dds = -ddx * c.ny + ddy * c.nx;
      SpringParams sp = base;
      if (!(law_.area > 0)) sp.area = point_area_[c.point];
      double w = 0;
      spring_update(c.spring, sp, ddn, dds, &w);  // P21, P22
      acc[0] += w;
      c.fx = c.spring.fn * c.nx - c.spring.fs * c.ny;
      c.fy = c.spring.fn * c.ny + c.spring.fs * c.nx;
    }
  });
  slip_ += slip[0];
  std::fill(wall_f_.begin(), wall_f_.end(), 0.0);
  for (const PointEdgeContact& c : contacts_) {
    const Source& ps = sources_[point_src_[c.point]];
    const int i = point_idx_[c.point];
    (*ps.f)[2 * i] += c.fx;
    (*ps.f)[2 * i + 1] += c.fy;
    // P23, P24: the edge's nodes take the reaction by the weights; node j takes what node i
    // leaves, so the three forces cancel to round-off.
    const double fax = -c.wi * c.fx, fay = -c.wi * c.fy;
    const double fbx = -c.fx - fax, fby = -c.fy - fay;
    const Source& as = sources_[node_src_[edge_a_[c.edge]]];
    const Source& bs = sources_[node_src_[edge_b_[c.edge]]];
    const int ia = node_idx_[edge_a_[c.edge]], ib = node_idx_[edge_b_[c.edge]];
    (*as.f)[2 * ia] += fax, (*as.f)[2 * ia + 1] += fay;
    (*bs.f)[2 * ib] += fbx, (*bs.f)[2 * ib + 1] += fby;
  }
}

DtEstimate PointEdgeContacts::stable_dt() const {
  // The springs' limit 2 / omega, with omega^2 = k (1 / m + 1 / m_partner) for every point and
  // edge node that springs act on: k the sum of the springs on it (K for each spring at a point,
  // w K for each at an edge node; a node can be both, as a block vertex in block-block contact is),
  // m its own mass and m_partner the lightest at the other end of its springs (a wall is
  // infinitely heavy). A point with candidates but no live spring counts one spring against its
  // lightest candidate edge node, so a contact that forms between two estimates is covered. For a
  // single pair this is 2 sqrt(m / K) with the pair's reduced mass. K is the stiffer of K_n and
  // K_s (they act in orthogonal directions).
  //
  // The springs act on points that the elements already hold, and the frequencies add
  // (lambda_max(A + B) <= lambda_max(A) + lambda_max(B) in the mass metric): a spring as stiff as
  // the element next to it, K_n = M_soft, alone would leave the step 1 / sqrt(2) of either limit,
  // and a run at 0.8 x the smaller goes unstable (measured: a particle cluster on a block). So the
  // estimate returned is 2 / sqrt(omega_springs^2 + omega_elements^2), with the elements' limit
  // of the solvers the springs touch.
  DtEstimate best;
  const double K = std::max(law_.kn, law_.ks);
  const auto& start = cand_.start();
  const auto& index = cand_.index();
  // Per source array entry: summed stiffness, the largest partner inverse mass, and the pair
  // (point, edge) of that partner's spring, which names the limit.
  std::vector<std::vector<double>> k(sources_.size()), inv_partner(sources_.size());
  std::vector<std::vector<std::array<int, 2>>> pair(sources_.size());
  for (std::size_t q = 0; q < sources_.size(); ++q) {
    const std::size_t n = sources_[q].m->size();
    k[q].assign(n, 0.0), inv_partner[q].assign(n, 0.0), pair[q].assign(n, {-1, -1});
  }
  auto mass = [&](int src, int idx) { return (*sources_[src].m)[idx]; };
  auto add = [&](int src, int idx, double kk, double m_partner, int p, int e) {
    k[src][idx] += kk;
    if (1.0 / m_partner >= inv_partner[src][idx]) inv_partner[src][idx] = 1.0 / m_partner, pair[src][idx] = {p, e};
  };
  auto lighter_node = [&](int e) {
    const int a = edge_a_[e], b = edge_b_[e];
    return mass(node_src_[a], node_idx_[a]) <= mass(node_src_[b], node_idx_[b]) ? a : b;
  };
  std::vector<char> live(num_points(), 0);
  for (const PointEdgeContact& c : contacts_) {
    live[c.point] = 1;
    const double mp = mass(point_src_[c.point], point_idx_[c.point]);
    const int n = lighter_node(c.edge);
    add(point_src_[c.point], point_idx_[c.point], K, mass(node_src_[n], node_idx_[n]), c.point, c.edge);
    add(node_src_[edge_a_[c.edge]], node_idx_[edge_a_[c.edge]], c.wi * K, mp, c.point, c.edge);
    add(node_src_[edge_b_[c.edge]], node_idx_[edge_b_[c.edge]], c.wj * K, mp, c.point, c.edge);
  }
  for (int p = 0; p < num_points(); ++p) {
    if (live[p] || start[p] == start[p + 1]) continue;
    int arg = index[start[p]];
    double m_edge = kInf;
    for (int q = start[p]; q < start[p + 1]; ++q) {
      const int n = lighter_node(index[q]);
      if (mass(node_src_[n], node_idx_[n]) < m_edge) m_edge = mass(node_src_[n], node_idx_[n]), arg = index[q];
    }
    add(point_src_[p], point_idx_[p], K, m_edge, p, arg);
  }
  double w2 = 0;
  for (std::size_t q = 0; q < sources_.size(); ++q)
    for (std::size_t i = 0; i < k[q].size(); ++i) {
      if (k[q][i] == 0 || !std::isfinite((*sources_[q].m)[i])) continue;  // a wall does not move
      const double w2i = k[q][i] * (1.0 / (*sources_[q].m)[i] + inv_partner[q][i]);
      if (w2i > w2 || !(w2i == w2i)) {
        w2 = w2i;
        best.limited_by = name() + " spring " + point_name(pair[q][i][0]) + " - " + edge_name(pair[q][i][1]);
      }
    }
  if (!(w2 > 0)) return best;
  double w2e = 0;
  for (const Source& src : sources_) {
    const DtEstimate e = src.particles ? src.particles->stable_dt() : src.blocks ? src.blocks->stable_dt() : DtEstimate{};
    if (std::isfinite(e.dt)) w2e = std::max(w2e, 4.0 / (e.dt * e.dt));
  }
  best.dt = 2.0 / std::sqrt(w2 + w2e);
  if (w2e > 0) best.limited_by += ", with the elements";
  return best;
}

std::array<double, 2> PointEdgeContacts::point_position(int p) const {
  const std::vector<double>& x = *sources_[point_src_[p]].x;
  const int i = point_idx_[p];
  return {x[2 * i], x[2 * i + 1]};
}

std::array<double, 2> PointEdgeContacts::edge_point(const PointEdgeContact& c) const {
  auto node = [this](int n, int comp) { return (*sources_[node_src_[n]].x)[2 * node_idx_[n] + comp]; };
  const int a = edge_a_[c.edge], b = edge_b_[c.edge];
  return {c.wi * node(a, 0) + c.wj * node(b, 0), c.wi * node(a, 1) + c.wj * node(b, 1)};
}

std::string PointEdgeContacts::point_name(int p) const {
  const Source& s = sources_[point_src_[p]];
  return s.particles ? s.particles->particle_name(point_idx_[p]) : s.blocks->node_name(point_idx_[p]);
}

std::string PointEdgeContacts::edge_name(int e) const {
  if (edge_wall_[e] >= 0) return "wall '" + walls_[edge_wall_[e]].name + "'";
  const BlockSolver& b = *sources_[node_src_[edge_a_[e]]].blocks;
  const int i = node_idx_[edge_a_[e]], j = node_idx_[edge_b_[e]];
  const int first = b.blocks()[b.block_of_node(i)].node_begin;
  return b.node_name(i) + " - " + std::to_string(j - first) + " (boundary edge " + std::to_string(edge_local_[e]) + ")";
}

double PointEdgeContacts::stored_energy() const {
  double u = 0;
  for (const PointEdgeContact& c : contacts_) {
    u += 0.5 * c.spring.fn * c.spring.fn / law_.kn;
    if (law_.ks > 0) u += 0.5 * c.spring.fs * c.spring.fs / law_.ks;
  }
  return u;
}

std::array<double, 2> PointEdgeContacts::wall_force(const std::string& wall) const {
  std::array<double, 2> f{0, 0};
  for (int e = 0; e < num_edges(); ++e)
    if (edge_wall_[e] >= 0 && walls_[edge_wall_[e]].name == wall)
      for (int n : {edge_a_[e], edge_b_[e]})
        f[0] += wall_f_[2 * node_idx_[n]], f[1] += wall_f_[2 * node_idx_[n] + 1];
  return f;
}

template <class A, class S>
void PointEdgeContacts::fields(A& a, S& s) {
  a("first", s.first_), a("slip", s.slip_), a("wall_force", s.wall_f_);
  a("points/x", s.px_), a("points/v", s.pv_), a("nodes/x", s.nx_), a("nodes/v", s.nv_);
  {
    typename A::Scope scope(a, "candidates");
    EdgeCandidates::fields(a, s.cand_);
  }
  // The contacts, one array per member (a struct's padding is not state).
  typename A::Scope scope(a, "contacts");
  const std::size_t n = s.contacts_.size();
  std::vector<int> point(n), edge(n);
  std::vector<char> at_vertex(n), broken(n);
  std::vector<std::array<double, 9>> value(n);  // wi, wj, nx, ny, d, fn, fs, fx, fy
  for (std::size_t k = 0; k < n; ++k) {
    const PointEdgeContact& c = s.contacts_[k];
    point[k] = c.point, edge[k] = c.edge, at_vertex[k] = c.at_vertex, broken[k] = c.spring.broken;
    value[k] = {c.wi, c.wj, c.nx, c.ny, c.d, c.spring.fn, c.spring.fs, c.fx, c.fy};
  }
  a("point", point), a("edge", edge), a("at_vertex", at_vertex), a("broken", broken);
  a("wi_wj_nx_ny_d_fn_fs_fx_fy", value);
  if constexpr (!std::is_const_v<S>) {
    if (edge.size() != point.size() || at_vertex.size() != point.size() || broken.size() != point.size() ||
        value.size() != point.size())
      throw InputError("checkpoint: the arrays of " + s.name() + " differ in length");
    s.contacts_.resize(point.size());
    for (std::size_t k = 0; k < point.size(); ++k) {
      PointEdgeContact& c = s.contacts_[k];
      const auto& v = value[k];
      c.point = point[k], c.edge = edge[k], c.at_vertex = at_vertex[k], c.spring.broken = broken[k];
      c.wi = v[0], c.wj = v[1], c.nx = v[2], c.ny = v[3], c.d = v[4], c.spring.fn = v[5], c.spring.fs = v[6];
      c.fx = v[7], c.fy = v[8];
    }
  }
}

void PointEdgeContacts::save(CheckpointWriter& w) const {
  w("num_points", num_points()), w("num_edges", num_edges());
  fields(w, *this);
}

void PointEdgeContacts::load(CheckpointReader& r) {
  int np = 0, ne = 0;
  r("num_points", np), r("num_edges", ne);
  if (np != num_points() || ne != num_edges())
    throw InputError("checkpoint '" + r.path() + "' holds " + std::to_string(np) + " points and " + std::to_string(ne) +
                     " edges in " + name() + "; this run has " + std::to_string(num_points()) + " and " +
                     std::to_string(num_edges()));
  fields(r, *this);
}

}  // namespace cdem::coupling
