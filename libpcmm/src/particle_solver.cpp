#include "cdem/pcmm/particle_solver.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <numbers>
#include <omp.h>
#include <sstream>
#include <stdexcept>

#include "cdem/fem/constitutive.hpp"
#include "cdem/fem/cst_kernel.hpp"
#include "cdem/fem/energy.hpp"
#include "cdem/fem/errors.hpp"
#include "cdem/fem/parallel.hpp"
#include "cdem/pcmm/particle_dashpots.hpp"

namespace cdem::pcmm {

namespace {

// P11: the mean of an element's three particle stresses, summed from the triangle's smallest
// corner so that every copy of a triangle made at the same step starts from the same bits.
Stress particle_mean(const Stress* ps, const int t[3]) {
  const Stress &s0 = ps[t[0]], &s1 = ps[t[1]], &s2 = ps[t[2]];
  return {(s0.xx + s1.xx + s2.xx) / 3, (s0.yy + s1.yy + s2.yy) / 3, (s0.xy + s1.xy + s2.xy) / 3,
          (s0.zz + s1.zz + s2.zz) / 3};
}

bool same_bits(const Stress& a, const Stress& b) { return std::memcmp(&a, &b, sizeof(Stress)) == 0; }

// One batch of groups in lanes (structure of arrays, so that the kernel runs as a vector loop).
constexpr int kLanes = kCstLanes;
struct Batch {
  double x[6][kLanes], v[6][kLanes];  // corner positions and velocities
  double s[4][kLanes];                // old stress in, new stress out
  double b[3][kLanes], c[3][kLanes], de[3][kLanes], area2[kLanes], dg[kLanes], scale[kLanes];
  double f[6][kLanes];
};

// The shared kernel lane by lane: the trial stress (cst_trial), and the nodal forces from the
// corrected stresses (cst_forces). `restrict` tells the compiler the batch is not the material,
// which is what lets it vectorize the loops.
void batch_trial(Batch& __restrict bt, const Material& m, double dt) {
  for (int l = 0; l < kLanes; ++l) {
    const double xe[6] = {bt.x[0][l], bt.x[1][l], bt.x[2][l], bt.x[3][l], bt.x[4][l], bt.x[5][l]};
    const double ve[6] = {bt.v[0][l], bt.v[1][l], bt.v[2][l], bt.v[3][l], bt.v[4][l], bt.v[5][l]};
    const Stress old{bt.s[0][l], bt.s[1][l], bt.s[2][l], bt.s[3][l]};
    CstResult r;
    const CstGradients gr = cst_trial(xe, ve, old, m, dt, r);
    bt.b[0][l] = gr.b[0], bt.b[1][l] = gr.b[1], bt.b[2][l] = gr.b[2];
    bt.c[0][l] = gr.c[0], bt.c[1][l] = gr.c[1], bt.c[2][l] = gr.c[2];
    bt.de[0][l] = r.deps[0], bt.de[1][l] = r.deps[1], bt.de[2][l] = r.deps[2];
    bt.s[0][l] = r.sigma.xx, bt.s[1][l] = r.sigma.yy, bt.s[2][l] = r.sigma.xy, bt.s[3][l] = r.sigma.zz;
    bt.area2[l] = r.twice_area;
  }
}

void batch_forces(Batch& __restrict bt) {
  for (int l = 0; l < kLanes; ++l) {
    const CstGradients gr{{bt.b[0][l], bt.b[1][l], bt.b[2][l]}, {bt.c[0][l], bt.c[1][l], bt.c[2][l]}, 0};
    CstResult r;
    r.sigma = {bt.s[0][l], bt.s[1][l], bt.s[2][l], bt.s[3][l]};
    cst_forces(gr, bt.scale[l], r);
    bt.f[0][l] = r.f[0], bt.f[1][l] = r.f[1], bt.f[2][l] = r.f[2];
    bt.f[3][l] = r.f[3], bt.f[4][l] = r.f[4], bt.f[5][l] = r.f[5];
  }
}

}  // namespace

ParticleSolver::ParticleSolver(std::string name, const Material& material, const std::vector<Disc>& discs,
                               double delta, double skin)
    : name_(std::move(name)), mat_(material), delta_(delta), skin_(skin) {
  mat_.finalize();
  rules_.delta = delta;
  for (const Disc& d : discs) p.add(d);
  dofs.resize(p.size());
}

void ParticleSolver::finalize() {
  const int n = size();
  for (auto* a : {&f_int, &f_ext, &f_con, &f_bnd, &reaction_f}) a->assign(2 * n, 0.0);
  gather_.set_order(p.x, p.radius);
  update_topology(StepInfo{});
  // Masses from the initial element system (P5), never changed afterwards.
  std::fill(p.mass.begin(), p.mass.end(), 0.0);
  const auto& keys = elems_.keys();
  const std::vector<double> w = element_weights();
  for (int e = 0; e < elems_.size(); ++e) {
    const int t[3] = {keys[e][0], keys[e][1], keys[e][2]};
    double xe[6];
    gather_corners(p.x.data(), t, xe);
    const bool gas = charge_ && charge_->kind(elem_group_[e]) == GroupKind::explosive;
    const double m3 = (gas ? charge_->rho0() : mat_.rho) * 0.5 * cst_gradients(xe).twice_area * w[e] / 3.0;
    for (int c = 0; c < 3; ++c) p.mass[t[c]] += m3;
  }
  for (int i = 0; i < n; ++i)
    if (!(p.mass[i] > 0)) p.mass[i] = mat_.rho * std::numbers::pi * p.radius[i] * p.radius[i];
  if (charge_) charge_->set_initial_volumes(group_tri_, group_scale_, p);
  // Viscous boundaries from the first element system's outer edge.
  if (viscous_.empty()) viscous_.assign(n, 0);
  dashpots_ = particle_dashpots(p, elems_, viscous_, mat_);
  dashpot_of_.assign(n, -1);
  for (std::size_t k = 0; k < dashpots_.size(); ++k) dashpot_of_[dashpots_[k].node] = static_cast<int>(k);
  finalized_ = true;
}

void ParticleSolver::add_viscous(const std::vector<int>& particles) {
  viscous_.resize(size(), 0);
  for (int i : particles) viscous_[i] = 1;
}

void ParticleSolver::update_topology(const StepInfo&) {
  if (charge_) charge_->debit(group_tri_, p);  // the last step's gas work, before elements die (charge.hpp)
  if (cand_.builds() == 0 || cand_.needs_rebuild(p.x)) cand_.build(p.x, p.radius, delta_, skin_);
  travel_.advance(p.x);
  update_contact_lists(cand_, p.x, p.radius, delta_, touching_, contacts_, changes_, full_ ? nullptr : &contact_margins_,
                       travel_.total());
  const bool changed = elems_.update(p.x, p.radius, contacts_, touching_, changes_, rules_, full_, &travel_);
  // The even cover's weights depend on the element set, the N and the positions when either
  // changed (the full path changes them at the same steps). Copies of a triangle are clipped in
  // their canonical corner order, so they get the same weight to the last bit.
  if (cover_ == CoverRule::even && (changed || !grouped_)) {
    std::vector<ElementSystem::Key> tris(elems_.keys().size());
    for (std::size_t e = 0; e < tris.size(); ++e) tris[e] = canonical_triangle(elems_.keys()[e]);
    even_weight_ = even_cover_weights(p.x, tris, elems_.n());
  }
  // The full path rebuilds the groups every step too (the same groups, see rebuild_groups).
  if (changed || !grouped_ || full_) rebuild_groups(elems_.previous_keys());
}

std::vector<double> ParticleSolver::element_weights() const {
  return cover_ == CoverRule::even ? even_weight_ : clique_weights(elems_.n());
}

void ParticleSolver::rebuild_groups(const std::vector<ElementSystem::Key>& old_keys) {
  const int ne = elems_.size(), np = size();
  const auto& keys = elems_.keys();
  const auto& lead = elems_.leaders();
  // Groups: copies of one triangle that hold the same stress bits compute the same update to the
  // last bit, so each group is computed once and counts its copies (mult). A surviving element
  // stays in its group (groups never merge afterwards, even if their stresses came to agree); a
  // new element starts from the mean of its particles' stresses (P11) and joins a group of its
  // triangle with those very bits (its copies made at the same step), or opens one. So the groups
  // depend only on the history of the element set, not on when they were rebuilt, and rebuilding
  // every step (the full path) gives the same groups, in the same order, as rebuilding on change.
  // Groups are numbered by their owner in the gather's order, then in the order of their first
  // element (the opener). Which copies share a group is decided per triangle, from its copies
  // alone, so the triangles are done in parallel; the numbering is then a stable counting sort by
  // owner. The skip path decides again only the triangles that changed (below).
  // Scratch kept across rebuilds (per calling thread); only raw pointers enter parallel regions.
  using Key = ElementSystem::Key;
  static thread_local std::vector<int> old_group_tl, was_tl, other_tl, rep_tl, id_tl, mult_tl;
  static thread_local std::vector<Stress> old_stress_tl;
  static thread_local std::vector<std::array<int, 3>> old_tri_tl;
  static thread_local std::vector<int> old_mult_tl, old_n_tl, old_key_tl;
  old_group_tl.swap(elem_group_), old_stress_tl.swap(group_stress_), old_tri_tl.swap(group_tri_);
  old_mult_tl.swap(group_mult_), old_n_tl.swap(group_n_), old_key_tl.swap(group_key_);
  const int* old_group = old_group_tl.data();
  const Stress* old_stress = old_stress_tl.data();
  elem_group_.resize(ne);
  was_tl.resize(ne), other_tl.resize(2 * static_cast<std::size_t>(ne)), rep_tl.resize(ne), id_tl.resize(ne);
  mult_tl.resize(ne);
  int *was = was_tl.data(), *other = other_tl.data(), *rep = rep_tl.data(), *id = id_tl.data(), *mult = mult_tl.data();
  const int nec = num_chunks(ne);
  const Key* kp = keys.data();
  const int* ld = lead.data();
  // Each element's index in old_keys, the keys elem_group_ belongs to (the element system's
  // previous keys, where it has the index; -1: new, or no groups yet); and each non-leader in its
  // leader's slots: the copy hosted by the leader's second corner, then the third's. A slot is not
  // cleared: it holds a copy only if that element is one now (copies_of checks), so stale slots
  // are harmless.
  if (elems_.previous_index().size() != static_cast<std::size_t>(ne))
    throw std::logic_error("rebuild_groups: the element system's previous index does not match its keys");
  const int* prev = elems_.previous_index().data();
  const long no = grouped_ ? static_cast<long>(old_keys.size()) : 0;
#pragma omp parallel for schedule(static)
  for (int e = 0; e < ne; ++e) {
    was[e] = prev[e] < no ? prev[e] : -1;
    const int L = ld[e];
    if (L != e) other[2 * L + (kp[e][0] == kp[L][1] ? 0 : 1)] = e;
  }
  // The copies of leader L in increasing index: the order in which a triangle's groups are opened
  // and searched.
  auto copies_of = [=](int L, int m[3]) {
    int k = 0;
    m[k++] = L;
    int a = other[2 * L], b = other[2 * L + 1];
    auto is_copy = [&](int v, int s) { return v > L && v < ne && ld[v] == L && kp[v][0] == kp[L][1 + s]; };
    if (!is_copy(a, 0)) a = -1;
    if (!is_copy(b, 1)) b = -1;
    if (a >= 0 && b >= 0) m[k++] = std::min(a, b), m[k++] = std::max(a, b);
    else if (a >= 0 || b >= 0) m[k++] = std::max(a, b);
    return k;
  };
  // A group's stress when element e opens it: its old group's, or the mean of P11.
  const Stress* ps = p.stress.data();
  auto opening_stress = [=](int e) {
    if (was[e] >= 0) return old_stress[old_group[was[e]]];
    const std::array<int, 3> t = canonical_triangle(kp[e]);
    return particle_mean(ps, t.data());
  };
  // Per triangle, each copy's group as the element that opens it (rep, <= the copy): a survivor
  // takes that of the first survivor of its old group; a new copy (all of them have the same P11
  // mean) the first group opened so far with those bits, or its own. Each opener counts its copies.
  // The copies go to m (in increasing index), their count is returned.
  auto open_groups = [=](int L, int m[3]) {
    const int k = copies_of(L, m);
    Stress st{};
    bool have_st = false;
    for (int q = 0; q < k; ++q) {
      const int e = m[q];
      int r = e;
      if (was[e] >= 0) {
        for (int s = 0; s < q && r == e; ++s)
          if (was[m[s]] >= 0 && old_group[was[m[s]]] == old_group[was[e]]) r = rep[m[s]];
      } else {
        if (!have_st) st = opening_stress(e), have_st = true;
        for (int s = 0; s < q && r == e; ++s)
          if (rep[m[s]] == m[s] && same_bits(opening_stress(m[s]), st)) r = m[s];
      }
      rep[e] = r;
      if (r == e) mult[e] = 0;
      ++mult[r];
    }
    return k;
  };
  // A group's force scale: its copies times each copy's weight, 1/N (P14) or the even cover's
  // (that of e, its opener).
  const int* nn = elems_.n().data();
  const bool even = cover_ == CoverRule::even;
  const double* ew = even_weight_.data();
  auto scale_of = [=](int copies, int n, int e) { return even ? copies * ew[e] : static_cast<double>(copies) / n; };
  if (grouped_ && !full_ && !even) {
    // The skip path: the groups of a triangle whose copies are all the ones it had (none new,
    // none deleted) and whose N did not change are the ones it had, with the same opener (its
    // first copy), count and stress. Only the other triangles (changed) are decided again, and
    // their groups merged into the kept ones in the numbering of a rebuild (by owner, then
    // opener): the kept groups are in it already, as their openers keep their order, so it is one
    // merge. The same groups and numbering as rebuilding them all, at the cost of the changes
    // (the rebuild of every group was a fifth of a flowing run); the exact-skip tests compare it
    // with the full path, which rebuilds every step.
    const int ngo = static_cast<int>(old_tri_tl.size()), neo = static_cast<int>(old_group_tl.size());
    const int *old_mult = old_mult_tl.data(), *old_n = old_n_tl.data(), *old_key = old_key_tl.data();
    static thread_local std::vector<int> survivors, new_of_old, new_number, changed_leaders;
    static thread_local std::vector<char> changed;
    static thread_local std::vector<std::pair<int, int>> fresh;  // (owner, opener) of the new groups
    survivors.assign(ngo, 0), new_of_old.assign(neo, -1), changed.assign(ne, 0);
    for (int e = 0; e < ne; ++e)
      if (was[e] >= 0) ++survivors[old_group[was[e]]], new_of_old[was[e]] = e;
    // A triangle changed if it has a new copy, lost one (some old group of it has fewer
    // survivors than copies), or its N changed.
    for (int e = 0; e < ne; ++e) {
      const int g = was[e] >= 0 ? old_group[was[e]] : -1;
      if (g < 0 || survivors[g] != old_mult[g] || old_n[g] != nn[e]) changed[ld[e]] = 1;
    }
    changed_leaders.clear();
    for (int L = 0; L < ne; ++L)
      if (changed[L] && ld[L] == L) changed_leaders.push_back(L);
    fresh.clear();
    triangles_grouped_ += static_cast<long>(changed_leaders.size());
    for (const int L : changed_leaders) {
      int m[3];
      for (int q = 0, k = open_groups(L, m); q < k; ++q)
        if (rep[m[q]] == m[q]) fresh.push_back({gather_.owner(kp[m[q]]), m[q]});
    }
    std::sort(fresh.begin(), fresh.end());
    // The kept groups (all of their copies survive, their triangle did not change) in their old
    // order, merged with the new ones.
    auto kept = [&](int g) {
      return survivors[g] == old_mult[g] && !changed[ld[new_of_old[old_key[g]]]];
    };
    int ng = static_cast<int>(fresh.size());
    for (int g = 0; g < ngo; ++g) ng += kept(g);
    resize_groups(ng);
    new_number.assign(ngo, -1);
    const auto* old_tri = old_tri_tl.data();
    std::size_t f = 0;
    int g = 0, gn = 0;
    auto next_kept = [&] {
      while (g < ngo && !kept(g)) ++g;
    };
    for (next_kept(); g < ngo || f < fresh.size(); ++gn) {
      const bool take_old =
          f == fresh.size() ||
          (g < ngo && std::pair<int, int>{gather_.owner(old_tri[g]), new_of_old[old_key[g]]} < fresh[f]);
      if (take_old) {
        const int e = new_of_old[old_key[g]];
        group_tri_[gn] = old_tri[g], group_mult_[gn] = old_mult[g], group_n_[gn] = old_n[g];
        group_key_[gn] = e, group_stress_[gn] = old_stress[g], group_scale_[gn] = scale_of(old_mult[g], old_n[g], e);
        new_number[g] = gn;
        ++g, next_kept();
      } else {
        const int e = fresh[f++].second;
        group_tri_[gn] = canonical_triangle(kp[e]), group_mult_[gn] = mult[e], group_n_[gn] = nn[ld[e]];
        group_key_[gn] = e, group_stress_[gn] = opening_stress(e);
        group_scale_[gn] = scale_of(mult[e], group_n_[gn], e);
        id[e] = gn;
      }
    }
    int* eg = elem_group_.data();
    const char* ch = changed.data();
    const int* nb = new_number.data();
#pragma omp parallel for schedule(static)
    for (int e = 0; e < ne; ++e) eg[e] = ch[ld[e]] ? id[rep[e]] : nb[old_group[was[e]]];
  } else {
    long grouped = 0;
#pragma omp parallel for schedule(static) reduction(+ : grouped)
    for (int c = 0; c < nec; ++c) {
      const int b0 = c * kChunk, b1 = std::min(ne, b0 + kChunk);
      for (int L = b0; L < b1; ++L)
        if (int m[3]; ld[L] == L) open_groups(L, m), ++grouped;
    }
    triangles_grouped_ += grouped;
    // Each opener's group number: by its owner in the gather's order, ties in element order (a
    // stable counting sort), the numbering GroupGather takes, made here so that no group array is
    // written twice.
    static thread_local std::vector<int> at_tl;
    at_tl.assign(np + 1, 0);
    int* at = at_tl.data();
    for (int e = 0; e < ne; ++e)
      if (rep[e] == e) ++at[(id[e] = gather_.owner(kp[e])) + 1];
    for (int i = 0; i < np; ++i) at[i + 1] += at[i];
    const int ng = at[np];
    for (int e = 0; e < ne; ++e)
      if (rep[e] == e) id[e] = at[id[e]]++;
    resize_groups(ng);
    std::array<int, 3>* gtri = group_tri_.data();
    int *gmult = group_mult_.data(), *gn = group_n_.data(), *gkey = group_key_.data(), *eg = elem_group_.data();
    Stress* gstress = group_stress_.data();
    double* gscale = group_scale_.data();
    // Element by element: its group, and where it opens one the group's data.
#pragma omp parallel for schedule(static)
    for (int c = 0; c < nec; ++c) {
      const int b0 = c * kChunk, b1 = std::min(ne, b0 + kChunk);
      for (int e = b0; e < b1; ++e) {
        const int g = id[rep[e]];
        eg[e] = g;
        if (rep[e] != e) continue;
        gtri[g] = canonical_triangle(kp[e]);
        gmult[g] = mult[e];
        gn[g] = nn[ld[e]];
        gkey[g] = e;
        gstress[g] = opening_stress(e);
        gscale[g] = scale_of(mult[e], gn[g], e);
      }
    }
  }
  order_for_gather();
  // An inert group of a charge (charge.hpp) has no force.
  if (charge_) charge_->classify(group_tri_, p);
  if (charge_)
    for (int g = 0; g < static_cast<int>(group_tri_.size()); ++g)
      if (charge_->kind(g) == GroupKind::inert) group_scale_[g] = 0.0;
  // Each particle's element count (copies included), from its gather entries. Only rock groups
  // enter the particle means (P15, P16): a charge particle's stress is its rock's.
  elem_count_.resize(np);
  const Charge* charge = charge_.get();
#pragma omp parallel for schedule(static)
  for (int at = 0; at < np; ++at) {
    int m = 0;
    for (int k = gather_.entry_start[at]; k < gather_.entry_start[at + 1]; ++k) {
      const int g = gather_.entry[k] >> 2;
      if (!charge || charge->kind(g) == GroupKind::rock) m += group_mult_[g];
    }
    elem_count_[gather_.particle_at[at]] = m;
  }
  grouped_ = true;
}

void ParticleSolver::resize_groups(int ng) {
  group_tri_.resize(ng), group_mult_.resize(ng), group_n_.resize(ng), group_key_.resize(ng);
  group_stress_.resize(ng), group_stress_next_.resize(ng), group_scale_.resize(ng);
}

void ParticleSolver::order_for_gather() {
  // The gather's order is that of the start until the body has flowed so far that a block's reach
  // has grown past `regrowth` times what it was when the order was made (a dam break mixes the
  // top of the column into its front): then it is made again from the positions now. The reach
  // is a function of the groups and the order only, so every path reorders at the same step.
  gather_.build(group_tri_);
  if (ordered_ring_ == 0) {
    ordered_ring_ = gather_.ring;  // the order of the start (finalize)
  } else if (gather_.ring > regrowth_ * ordered_ring_) {
    gather_.set_order(p.x, p.radius);
    order_groups_by_owner();
    gather_.build(group_tri_);
    ordered_ring_ = gather_.ring;
    ++reorders_;
  }
}

void ParticleSolver::order_groups_by_owner() {
  // After the gather's order is made again: the groups renumbered as rebuild_groups numbers them,
  // by their owner in the new order, then by the element that opens each (not by their old
  // numbers: those follow the old owners, and a step that changes nothing would then keep
  // another numbering on the skip path than the full path's rebuild). Only the numbering
  // changes, the same way on every path, so the groups are still the same on every path.
  // A counting sort by owner over the groups in the order of their openers, then every group
  // array gathered in the new order, into scratch kept across calls and swapped in.
  const int ng = static_cast<int>(group_tri_.size()), np = size(), ne = static_cast<int>(elem_group_.size());
  static thread_local std::vector<int> at, old_of, new_of, own, by_opener;
  static thread_local std::vector<double> double_scratch;
  static thread_local std::vector<std::array<int, 3>> tri_scratch;
  static thread_local std::vector<Stress> stress_scratch;
  at.assign(np + 1, 0), old_of.resize(ng), new_of.resize(ng), own.resize(ng), by_opener.assign(ne, -1);
  for (int g = 0; g < ng; ++g) own[g] = gather_.owner(group_tri_[g]), ++at[own[g] + 1], by_opener[group_key_[g]] = g;
  for (int i = 0; i < np; ++i) at[i + 1] += at[i];
  for (int e = 0; e < ne; ++e)
    if (const int g = by_opener[e]; g >= 0) new_of[g] = at[own[g]]++, old_of[new_of[g]] = g;
  // One parallel region for all the arrays (no barrier between them): where a woken thread is
  // slow to come (OMP_WAIT_POLICY=PASSIVE on this machine), each region costs.
  static thread_local std::vector<int> mult_s, n_s, key_s;
  tri_scratch.resize(ng), mult_s.resize(ng), n_s.resize(ng), key_s.resize(ng), stress_scratch.resize(ng);
  double_scratch.resize(ng);
  // Only raw pointers enter the parallel region: the scratch is per thread, and a worker thread
  // naming it would see its own.
  const int* from = old_of.data();
  const int* to = new_of.data();
  int* eg = elem_group_.data();
  const auto* tri_in = group_tri_.data();
  const Stress* stress_in = group_stress_.data();
  const int *mult_in = group_mult_.data(), *n_in = group_n_.data(), *key_in = group_key_.data();
  const double* scale_in = group_scale_.data();
  auto* tri_out = tri_scratch.data();
  Stress* stress_out = stress_scratch.data();
  int *mult_out = mult_s.data(), *n_out = n_s.data(), *key_out = key_s.data();
  double* scale_out = double_scratch.data();
#pragma omp parallel
  {
    auto gather = [&](const auto* in, auto* out) {
#pragma omp for schedule(static) nowait
      for (int g = 0; g < ng; ++g) out[g] = in[from[g]];
    };
    gather(tri_in, tri_out), gather(mult_in, mult_out), gather(n_in, n_out), gather(key_in, key_out);
    gather(stress_in, stress_out), gather(scale_in, scale_out);
#pragma omp for schedule(static) nowait
    for (int e = 0; e < ne; ++e) eg[e] = to[eg[e]];
  }
  group_tri_.swap(tri_scratch), group_mult_.swap(mult_s), group_n_.swap(n_s), group_key_.swap(key_s);
  group_stress_.swap(stress_scratch), group_scale_.swap(double_scratch);
}

std::vector<Stress> ParticleSolver::element_stress() const {
  std::vector<Stress> s(elem_group_.size());
  for (std::size_t e = 0; e < s.size(); ++e) s[e] = group_stress_[elem_group_[e]];
  return s;
}

DtEstimate ParticleSolver::stable_dt() const {
  // The element eigenvalue bound, as for blocks: dividing an element's stiffness and its share of
  // the particle masses by the same N leaves its frequency unchanged. Copies of a triangle have
  // one frequency, so each group is taken once. Per chunk the first largest (the last NaN), then
  // the chunks in order with the same rule: the serial answer on any thread count.
  const int ng = static_cast<int>(group_tri_.size()), nc = num_chunks(ng);
  std::vector<std::pair<double, int>> best_c(nc, {0.0, -1});
#pragma omp parallel for schedule(static)
  for (int c = 0; c < nc; ++c) {
    const int b = c * kChunk, e = std::min(ng, b + kChunk);
    double w2max = 0;
    int arg = -1;
    // Batches of kLanes groups through the lane-wise eigenvalue (a short last batch repeats its
    // last group), then the groups in order.
    for (int g0 = b; g0 < e; g0 += kLanes) {
      const int nl = std::min(kLanes, e - g0);
      double xl[6][kLanes], w2l[kLanes];
      for (int l = 0; l < kLanes; ++l) gather_corner_lanes(p.x.data(), group_tri_[g0 + std::min(l, nl - 1)].data(), xl, l);
      cst_omega_max_sq_lanes(xl, mat_, w2l);
      for (int l = 0; l < nl; ++l) {
        const int g = g0 + l;
        const GroupKind k = charge_ ? charge_->kind(g) : GroupKind::rock;
        if (k == GroupKind::inert) continue;  // no force, no frequency
        double w2 = w2l[l];
        if (k == GroupKind::explosive) {
          double xe[6];
          gather_corners(p.x.data(), group_tri_[g].data(), xe);
          w2 = charge_->omega_max_sq(g, group_tri_[g].data(), xe);
        }
        if (w2 > w2max || !(w2 == w2)) w2max = w2, arg = g;
      }
    }
    best_c[c] = {w2max, arg};
  }
  double w2max = 0;
  int arg = -1;
  for (const auto& [w2, g] : best_c)
    if (g >= 0 && (w2 > w2max || !(w2 == w2))) w2max = w2, arg = g;
  DtEstimate best;
  if (arg >= 0) best = {2.0 / std::sqrt(w2max), element_name(group_key_[arg])};
  if (overlap_.k > 0) {
    const OverlapOmega o = overlap_omega_max_sq(touching_, p.mass, overlap_.k);
    if (o.particle >= 0 && 2.0 / std::sqrt(o.omega_sq) < best.dt)
      best = {2.0 / std::sqrt(o.omega_sq), "overlap springs of " + particle_name(o.particle)};
  }
  return best;
}

void ParticleSolver::clear_forces() {
  const int n = 2 * size();
#pragma omp parallel for schedule(static)
  for (int d = 0; d < n; ++d) f_con[d] = 0, f_ext[d] = 0;
}

template <MaterialModel M>
double ParticleSolver::compute_groups(int g0, int g1, GroupResults& out, bool owner, double dt) {
  // The element update (METHOD.md 5) of the groups [g0, g1), in batches of kLanes:
  // gathered into lanes, updated lane by lane in the compiler's vector loops over the inline
  // kernel (the padding of a short last batch goes through the same code, so a group's bits do not
  // depend on where it falls), and stored in the ring `out`. The groups' owner also keeps
  // the new stresses, the charge's forces and the plastic work.
  const bool memory = memory_ == StressMemory::elements;
  const Stress* pstress = memory ? nullptr : particle_stress_old_.data();
  // A charge's groups (charge.hpp): explosive ones take the stress -p I of their pressure, inert
  // ones none; neither enters the plastic return nor the particle means.
  const GroupKind* kind = charge_ ? charge_->kinds().data() : nullptr;
  const double* gas_p = charge_ ? charge_->group_pressures() : nullptr;
  Batch bt;  // on the stack, where the vector loops can keep it
  double weight[kLanes], plastic = 0;
  for (int gb = g0; gb < g1; gb += kLanes) {
    const int nl = std::min(kLanes, g1 - gb);
    for (int l = 0; l < kLanes; ++l) {
      const int g = gb + std::min(l, nl - 1);
      const int* t = group_tri_[g].data();
      gather_corner_lanes(p.x.data(), t, bt.x, l);
      gather_corner_lanes(p.v.data(), t, bt.v, l);
      const Stress old = memory ? group_stress_[g] : particle_mean(pstress, t);
      bt.s[0][l] = old.xx, bt.s[1][l] = old.yy, bt.s[2][l] = old.xy, bt.s[3][l] = old.zz;
      bt.scale[l] = group_scale_[g];
      weight[l] = !kind || kind[g] == GroupKind::rock ? group_mult_[g] : 0.0;
      bt.dg[l] = 0;
    }
    batch_trial(bt, mat_, dt);
    if (kind)
      for (int l = 0; l < kLanes; ++l) {
        const int g = gb + std::min(l, nl - 1);
        if (kind[g] == GroupKind::rock) continue;
        const double pr = kind[g] == GroupKind::explosive ? gas_p[g] : 0.0;
        bt.s[0][l] = -pr, bt.s[1][l] = -pr, bt.s[2][l] = 0, bt.s[3][l] = -pr;
      }
    if constexpr (M != MaterialModel::elastic) {
      // Mohr-Coulomb: the return's elastic test for the whole batch in vector code first (it was a
      // quarter of a soil-cutting run one trial at a time); a trial it passes needs no return.
      long elastic[kLanes] = {};
      if constexpr (M == MaterialModel::mohr_coulomb) {
        Stress trial[kLanes];
        for (int l = 0; l < kLanes; ++l) trial[l] = {bt.s[0][l], bt.s[1][l], bt.s[2][l], bt.s[3][l]};
        mohr_coulomb_elastic_lanes(trial, mat_, elastic);
      }
      for (int l = 0; l < nl; ++l) {
        if (elastic[l] || (kind && kind[gb + l] != GroupKind::rock)) continue;
        Stress sig{bt.s[0][l], bt.s[1][l], bt.s[2][l], bt.s[3][l]};
        const Stress trial = sig;
        if (plastic_correction<M>(sig, mat_, &bt.dg[l]) != YieldRegion::elastic && owner)
          plastic += 0.5 * bt.area2[l] * bt.scale[l] * plastic_work_density(trial, sig, mat_);
        bt.s[0][l] = sig.xx, bt.s[1][l] = sig.yy, bt.s[2][l] = sig.xy, bt.s[3][l] = sig.zz;
      }
    }
    batch_forces(bt);
    if (owner)
      for (int l = 0; l < nl; ++l) {
        const int g = gb + l;
        group_stress_next_[g] = {bt.s[0][l], bt.s[1][l], bt.s[2][l], bt.s[3][l]};
        if (kind && kind[g] == GroupKind::explosive) {
          const double fg[6] = {bt.f[0][l], bt.f[1][l], bt.f[2][l], bt.f[3][l], bt.f[4][l], bt.f[5][l]};
          charge_->set_force(g, fg);
        }
      }
    for (int l = 0; l < nl; ++l) {
      double* r = out.at(gb + l);
      for (int k = 0; k < 6; ++k) r[kF0 + k] = bt.f[k][l];
      for (int k = 0; k < 4; ++k) r[kStress + k] = weight[l] * bt.s[k][l];
      for (int k = 0; k < 3; ++k) r[kStrain + k] = weight[l] * bt.de[k][l];
      r[kPlastic] = weight[l] * bt.dg[l];
    }
  }
  return plastic;
}

template <MaterialModel M>
double ParticleSolver::update_groups(double dt) {
  // The element update fused with the gather (P15, P16), block by block of particles (GroupGather):
  // a block's groups are computed, then each of its particles adds its groups' results in its
  // fixed order, so the sums are the same on any number of threads.
  const int np = size(), nb = gather_.num_blocks();
  // P11 as printed reads the particle stresses of the last step: keep them while this step's are written.
  if (memory_ != StressMemory::elements) particle_stress_old_ = p.stress;
  block_plastic_.assign(nb, 0.0);
#pragma omp parallel
  {
    static thread_local GroupResults ring;
    ring.resize(gather_.ring);
    const int nt = omp_get_num_threads(), tid = omp_get_thread_num();
    const int b0 = static_cast<int>(static_cast<long>(nb) * tid / nt);
    const int b1 = static_cast<int>(static_cast<long>(nb) * (tid + 1) / nt);
    // The groups owned before this thread's blocks that reach into them: computed here too, to
    // the same bits (their owner keeps its own).
    if (b0 < b1) compute_groups<M>(gather_.reach_start[b0], gather_.block_start[b0], ring, false, dt);
    for (int b = b0; b < b1; ++b) {
      block_plastic_[b] = compute_groups<M>(gather_.block_start[b], gather_.block_start[b + 1], ring, true, dt);
      // The particles: forces (already divided by N), and stress and strain as the means over
      // the particle's elements (P15, P16). A particle with no element keeps its stress if it
      // has contacts, and is stress-free if it has none (METHOD.md 5, Open).
      for (int at = b * gather_.block, end = std::min(np, at + gather_.block); at < end; ++at) {
        const int i = gather_.particle_at[at];
        double sum[kQuantities] = {};
        double f[2] = {0, 0};
        for (int k = gather_.entry_start[at]; k < gather_.entry_start[at + 1]; ++k) {
          const int g = gather_.entry[k] >> 2, c = gather_.entry[k] & 3;
          const double* r = ring.at(g);
          f[0] += r[kF0 + 2 * c];
          f[1] += r[kF0 + 2 * c + 1];
          for (int m = kStress; m < kQuantities; ++m) sum[m] += r[m];
        }
        f_int[2 * i] = f[0];
        f_int[2 * i + 1] = f[1];
        if (const int m = elem_count_[i]; m > 0) {
          const double inv = 1.0 / m;
          p.stress[i] = {sum[kStress] * inv, sum[kStress + 1] * inv, sum[kStress + 2] * inv, sum[kStress + 3] * inv};
          for (int k = 0; k < 3; ++k) p.strain[i][k] += sum[kStrain + k] * inv;
          if constexpr (M != MaterialModel::elastic) p.plastic_strain[i] += sum[kPlastic] * inv;
        } else if (touching_.start[i + 1] == touching_.start[i]) {
          p.stress[i] = Stress{};
        }
      }
    }
  }
  group_stress_.swap(group_stress_next_);
  double plastic = 0;
  for (double w : block_plastic_) plastic += w;
  return plastic;
}

void ParticleSolver::internal_forces(const StepInfo& s) {
  if (charge_) charge_->pressures(s.t, group_tri_, p);
  switch (mat_.model) {
    case MaterialModel::elastic: plastic_ += update_groups<MaterialModel::elastic>(s.dt); break;
    case MaterialModel::mohr_coulomb: plastic_ += update_groups<MaterialModel::mohr_coulomb>(s.dt); break;
    case MaterialModel::water: plastic_ += update_groups<MaterialModel::water>(s.dt); break;
    case MaterialModel::jwl: throw std::logic_error("a particle set's material cannot be jwl (use a charge)");
  }
  if (charge_) charge_->start_work(group_tri_, p, s.dt);
}

void ParticleSolver::contact_forces(const StepInfo&) {
  if (overlap_.k > 0) add_overlap_forces(touching_, p.x, p.radius, overlap_, f_con);
}

void ParticleSolver::boundary_forces(const StepInfo&) {
  if (gravity_[0] == 0 && gravity_[1] == 0) return;
  const int n = size();
#pragma omp parallel for schedule(static)
  for (int i = 0; i < n; ++i) {
    f_ext[2 * i] += p.mass[i] * gravity_[0];
    f_ext[2 * i + 1] += p.mass[i] * gravity_[1];
  }
}

void ParticleSolver::integrate(const StepInfo& s) {
  const PointArrays a{size(),        p.mass.data(),       p.x.data(),        p.v.data(),     f_int.data(),
                      f_ext.data(),  f_con.data(),        f_bnd.data(),      reaction_f.data(),
                      &dofs,         dashpots_.data(),    dashpot_of_.data()};
  const MotionSums sums = integrate_points(a, s.t, s.dt, alpha_);
  if (sums.bad_point >= 0) throw InstabilityError(non_finite_message(a, s, particle_name(sums.bad_point), sums.bad_point));
  works_ += sums;
}

double ParticleSolver::kinetic_energy() const {
  double k = 0;
  for (int i = 0; i < size(); ++i) k += 0.5 * p.mass[i] * (p.v[2 * i] * p.v[2 * i] + p.v[2 * i + 1] * p.v[2 * i + 1]);
  return k;
}

std::array<double, 2> ParticleSolver::momentum() const {
  std::array<double, 2> m{0, 0};
  for (int i = 0; i < size(); ++i) m[0] += p.mass[i] * p.v[2 * i], m[1] += p.mass[i] * p.v[2 * i + 1];
  return m;
}

void ParticleSolver::add_energy(EnergyLedger& l) const {
  // Strain energy lives on particles, as every other field: each holds the volume m_p / rho, less
  // a charge particle's share of the products, rho0 V0_p / rho (charge.hpp).
  double u = 0;
  for (int i = 0; i < size(); ++i) {
    const double gas = charge_ && charge_->particle(i) ? charge_->rho0() * charge_->initial_volume(i) : 0.0;
    u += (p.mass[i] - gas) / mat_.rho * strain_energy_density(p.stress[i], mat_);
  }
  if (charge_) l.explosive += charge_->work(group_tri_, p);
  l.kinetic += kinetic_energy();
  l.strain += u;
  l.plastic += plastic_;
  works_.add_to(l);
}

ForceBalance ParticleSolver::force_balance() const {
  ForceBalance fb;
  double sum = 0;
  for (int i = 0; i < size(); ++i) {
    for (int c = 0; c < 2; ++c) {
      const int d = 2 * i + c;
      const double f = f_int[d] + f_ext[d] + f_con[d];
      if (!dofs.driven(d)) fb.max_unbalanced = std::max(fb.max_unbalanced, std::abs(f));
      sum += 0.5 * (std::abs(f_int[d]) + std::abs(f_ext[d]));
    }
  }
  fb.mean_applied = size() > 0 ? sum / size() : 0;
  return fb;
}

std::string ParticleSolver::element_name(int e) const {
  const auto& k = elems_.keys()[e];
  return name() + " element (" + std::to_string(k[0]) + ", " + std::to_string(k[1]) + ", " + std::to_string(k[2]) + ")";
}

}  // namespace cdem::pcmm
