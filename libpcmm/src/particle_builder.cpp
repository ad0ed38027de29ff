#include "cdem/pcmm/particle_builder.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>

#include "cdem/fem/block_builder.hpp"
#include "cdem/fem/errors.hpp"
#include "cdem/pcmm/packing.hpp"

namespace cdem::pcmm {

std::vector<Disc> build_packing(const PackingSpec& p, const std::string& scene_file) {
  std::vector<Disc> d;
  if (p.type == "regular") {
    d = regular_packing(p.first[0], p.first[1], p.count[0], p.count[1], p.radius);
  } else if (p.type == "cross") {
    d = cross_packing(p.first[0], p.first[1], p.count[0], p.count[1], p.radius);
  } else if (p.type == "random") {
    d = random_packing(p.box[0], p.box[1], p.box[2] - p.box[0], p.box[3] - p.box[1], p.rmin, p.rmax,
                       static_cast<std::uint64_t>(p.seed), p.overlap_tol);
  } else {
    std::filesystem::path f = p.file;
    if (f.is_relative()) {
      const auto beside = std::filesystem::path(scene_file).parent_path() / f;
      if (std::filesystem::exists(beside)) f = beside;
    }
    d = read_particles(f.string());
  }
  if (d.empty()) throw InputError(scene_file + ": the " + p.type + " packing holds no particle");
  const Overlap o = max_overlap(d);
  if (o.fraction > 0.01)
    throw InputError(scene_file + ": particles " + std::to_string(o.i) + " and " + std::to_string(o.j) + " of the " +
                     p.type + " packing overlap by " + std::to_string(100 * o.fraction) + "% of their radii's sum");
  return d;
}

std::vector<int> select_particles(const ParticleSolver& ps, const Selection& s) {
  const auto& x = ps.p.x0;
  const auto& r = ps.p.radius;  // the tolerance scales with each particle's radius
  std::vector<int> out;
  const int n = ps.size();
  if (s.side.empty()) {
    for (int i = 0; i < n; ++i)
      if (x[2 * i] >= s.box[0] - s.tol && x[2 * i] <= s.box[2] + s.tol && x[2 * i + 1] >= s.box[1] - s.tol &&
          x[2 * i + 1] <= s.box[3] + s.tol)
        out.push_back(i);
    return out;
  }
  const int c = (s.side == "left" || s.side == "right") ? 0 : 1;
  const bool low = s.side == "left" || s.side == "bottom";
  double edge = low ? 1e300 : -1e300;
  for (int i = 0; i < n; ++i) edge = low ? std::min(edge, x[2 * i + c]) : std::max(edge, x[2 * i + c]);
  for (int i = 0; i < n; ++i) {
    const double gap = low ? x[2 * i + c] - edge : edge - x[2 * i + c];
    if (gap <= std::max(s.tol, 0.5 * r[i])) out.push_back(i);
  }
  return out;
}

ParticleModelSpec refine(const Scene& s, const ParticleModelSpec& model, int level) {
  ParticleModelSpec m = model;
  if (level == 0) return m;
  PackingSpec& k = m.packing;
  if (k.type == "file")
    throw InputError(s.file + ": model '" + m.name + "' reads its particles from a file, which --level cannot refine");
  const int f = 1 << level;
  m.delta /= f;
  m.skin /= f;
  if (k.type == "random") {
    k.rmin /= f, k.rmax /= f;
    return m;
  }
  const BlockSpec* body = nullptr;
  for (const auto& b : s.blocks)
    if (b.name == m.body) body = &b;
  const double R = k.radius, Rf = R / f;
  for (int c = 0; c < 2; ++c) {
    // Rows of a cross lattice are sqrt(3) R apart and its first row is not inset: span rule.
    const bool inset = !(k.type == "cross" && c == 1) && std::abs(k.first[c] - body->mesh.origin[c] - R) < 1e-9 * R;
    if (inset) {
      k.first[c] = body->mesh.origin[c] + Rf;
      k.count[c] *= f;
    } else {
      k.count[c] = (k.count[c] - 1) * f + 1;
    }
  }
  k.radius = Rf;
  return m;
}

void add_charge(const Scene& s, const std::string& body, ParticleSolver& ps) {
  const ChargeSpec* spec = nullptr;
  for (std::size_t k = 0; k < s.charges.size(); ++k) {
    if (s.charges[k].body != body) continue;
    if (spec) throw InputError(s.file + ": key 'charges[" + std::to_string(k) + "]' is a second charge in '" + body +
                               "'; a particle set holds one");
    spec = &s.charges[k];
  }
  if (!spec) return;
  const ChargeSpec& c = *spec;
  std::vector<char> in(ps.size(), 0);
  int count = 0;
  for (int i = 0; i < ps.size(); ++i) {
    const double x = ps.p.x0[2 * i], y = ps.p.x0[2 * i + 1];
    const bool inside = c.disc ? std::hypot(x - c.centre[0], y - c.centre[1]) <= c.radius * (1 + 1e-9)
                               : x >= c.box[0] && x <= c.box[2] && y >= c.box[1] && y <= c.box[3];
    count += in[i] = inside;
  }
  if (count == 0) throw InputError(s.file + ": the charge in '" + body + "' holds no particle");
  ps.set_charge(std::make_unique<Charge>(s.materials.at(c.material), std::move(in), ps.p, c.detonation, c.time,
                                         c.burn_cells));
}

std::unique_ptr<ParticleSolver> build_particles(const Scene& s, const ParticleModelSpec& level0, int level) {
  const ParticleModelSpec m = refine(s, level0, level);
  auto ps = std::make_unique<ParticleSolver>(m.body, s.materials.at(m.material), build_packing(m.packing, s.file),
                                             m.delta, m.skin);
  apply_boundaries(
      s, ps->dofs, [&](const BoundarySpec& bc) { return bc.where.block == m.body; },
      [&](const Selection& w) { return select_particles(*ps, w); }, "particle", [&](int i) { return ps->particle_name(i); },
      [&](int, const std::vector<int>& particles) { ps->add_viscous(particles); });
  add_charge(s, m.body, *ps);
  ps->set_gravity(s.gravity[0], s.gravity[1]);
  ps->set_local_damping(s.local_damping);
  ps->set_cover_rule(m.even_cover ? CoverRule::even : CoverRule::clique);
  const Material& mat = s.materials.at(m.material);
  ps->set_overlap_springs({m.overlap_stiffness.value_or(mat.model == MaterialModel::water ? mat.K : 0.0), m.overlap_onset});
  ps->finalize();
  return ps;
}

}  // namespace cdem::pcmm
