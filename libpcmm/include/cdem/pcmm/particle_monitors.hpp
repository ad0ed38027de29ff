#pragma once
// Monitors of a particle set. Fields live on particles, so a point probe reports the particle
// nearest to the point where it starts, and follows it; a reaction monitor sums the reactions of
// the selected particles (and their mean displacement); the profile takes the particle nearest
// to each profile point.
#include <string>
#include <vector>

#include "cdem/fem/monitors.hpp"
#include "cdem/pcmm/particle_solver.hpp"

namespace cdem::pcmm {

// The particle nearest to (x, y) in the reference configuration (the lowest index on a tie).
int nearest_particle(const ParticleSolver& p, double x, double y);
// A point quantity (see point_quantities()) of particle i.
double particle_value(const ParticleSolver& p, int i, const std::string& quantity);

class ParticleMonitors final : public Monitors {
 public:
  ParticleMonitors(const Scene& scene, const ParticleSolver& particles);
  std::vector<ProfileRow> profile() const override;

 private:
  std::vector<double> values() const override;
  const ParticleSolver& p_;
  std::vector<std::pair<int, std::vector<std::string>>> probes_;
  std::vector<std::vector<int>> reaction_sets_;
  std::vector<int> profile_particles_;
};

// One VTK frame of a particle set: points with displacement, velocity, radius, mass, sxx, syy,
// sxy, szz, mean_stress, plastic_strain and elements (the number of elements holding the particle);
// with a charge also burn_fraction, gas_pressure and relative_volume (0 outside the charge).
void write_particle_frame(const std::string& path, const ParticleSolver& p);

}  // namespace cdem::pcmm
