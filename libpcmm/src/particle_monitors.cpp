#include "cdem/pcmm/particle_monitors.hpp"

#include <stdexcept>

#include "cdem/fem/errors.hpp"
#include "cdem/fem/output_fields.hpp"
#include "cdem/pcmm/particle_builder.hpp"

namespace cdem::pcmm {

int nearest_particle(const ParticleSolver& p, double x, double y) {
  int best = -1;
  double d2 = 1e300;
  for (int i = 0; i < p.size(); ++i) {
    const double dx = p.p.x0[2 * i] - x, dy = p.p.x0[2 * i + 1] - y, d = dx * dx + dy * dy;
    if (d < d2) d2 = d, best = i;
  }
  return best;
}

double particle_value(const ParticleSolver& ps, int i, const std::string& q) {
  const ParticleSet& p = ps.p;
  const Stress& s = p.stress[i];
  if (q == "ux") return p.x[2 * i] - p.x0[2 * i];
  if (q == "uy") return p.x[2 * i + 1] - p.x0[2 * i + 1];
  if (q == "vx") return p.v[2 * i];
  if (q == "vy") return p.v[2 * i + 1];
  if (q == "sxx") return s.xx;
  if (q == "syy") return s.yy;
  if (q == "sxy") return s.xy;
  if (q == "szz") return s.zz;
  if (q == "p") return (s.xx + s.yy + s.zz) / 3;
  if (q == "gamma_p") return p.plastic_strain[i];
  throw std::invalid_argument("unknown point quantity '" + q + "'");
}

ParticleMonitors::ParticleMonitors(const Scene& scene, const ParticleSolver& particles)
    : Monitors(scene.profile), p_(particles) {
  for (const auto& pm : scene.points) {
    probes_.push_back({nearest_particle(p_, pm.at[0], pm.at[1]), pm.quantities});
    for (const auto& q : pm.quantities) columns_.push_back(pm.name + "." + q);
  }
  for (const auto& r : scene.reactions) {
    reaction_sets_.push_back(select_particles(p_, r.where));
    if (reaction_sets_.back().empty())
      throw InputError(scene.file + ": reaction monitor '" + r.name + "' selects no particle");
    for (const char* q : {".rx", ".ry", ".ux", ".uy"}) columns_.push_back(r.name + q);
  }
  if (profile_.enabled)
    for (int i = 0; i < profile_.n; ++i) profile_particles_.push_back(nearest_particle(p_, profile_.x, profile_y(i)));
}

std::vector<double> ParticleMonitors::values() const {
  std::vector<double> row;
  for (const auto& [i, qs] : probes_)
    for (const auto& q : qs) row.push_back(particle_value(p_, i, q));
  for (const auto& set : reaction_sets_) {
    double r[2] = {0, 0}, u[2] = {0, 0};
    for (int i : set)
      for (int c = 0; c < 2; ++c) {
        if (p_.dofs.driven(2 * i + c)) r[c] += p_.reaction_f[2 * i + c];
        u[c] += (p_.p.x[2 * i + c] - p_.p.x0[2 * i + c]) / set.size();
      }
    row.insert(row.end(), {r[0], r[1], u[0], u[1]});
  }
  return row;
}

std::vector<ProfileRow> ParticleMonitors::profile() const {
  std::vector<ProfileRow> rows;
  for (std::size_t k = 0; k < profile_particles_.size(); ++k) {
    const int i = profile_particles_[k];
    // The particle's own height, not the profile point's: the profile samples particles.
    rows.push_back({p_.p.x0[2 * i + 1], particle_value(p_, i, "ux"), particle_value(p_, i, "uy"),
                    particle_value(p_, i, "sxx"), particle_value(p_, i, "syy"), particle_value(p_, i, "sxy")});
  }
  return rows;
}

void write_particle_frame(const std::string& path, const ParticleSolver& ps) {
  const ParticleSet& p = ps.p;
  std::vector<Field> f{displacement_field(p.x, p.x0), Field{"velocity", 2, p.v}, Field{"radius", 1, p.radius},
                       Field{"mass", 1, p.mass}};
  append_stress_fields(f, p.stress);
  Field elems{"elements", 1, std::vector<double>(ps.size(), 0.0)};
  for (const auto& k : ps.elements().keys())
    for (int c = 0; c < 3; ++c) elems.values[k[c]] += 1;
  f.push_back(Field{"plastic_strain", 1, p.plastic_strain});
  f.push_back(std::move(elems));
  // The pressure of the overlap springs (particle_overlap.hpp), beside the elements' mean_stress.
  std::vector<double> area(ps.size());
  for (int i = 0; i < ps.size(); ++i) area[i] = p.mass[i] / ps.material().rho;
  f.push_back(Field{"overlap_pressure", 1, overlap_pressure(ps.touching(), p.x, p.radius, ps.overlap_springs(), area)});
  if (const Charge* c = ps.charge()) {
    f.push_back(Field{"burn_fraction", 1, c->burn()});
    f.push_back(Field{"gas_pressure", 1, c->pressure()});
    f.push_back(Field{"relative_volume", 1, c->relative_volume()});
  }
  write_vtu_points(path, p.x, f);
}

}  // namespace cdem::pcmm
