#pragma once
// From a scene's particle model to a ready particle solver: the packing, the material, and the
// boundary conditions, gravity and damping of the body it replaces.
#include <memory>
#include <string>
#include <vector>

#include "cdem/fem/scene.hpp"
#include "cdem/pcmm/particle_solver.hpp"

namespace cdem::pcmm {

// The discs of a packing spec. Discs overlapping by more than 1% of r_i + r_j are an InputError
// naming the two particles and the file.
std::vector<Disc> build_packing(const PackingSpec& p, const std::string& scene_file);

// The particle set of `model`, with the boundaries that name its body. `level` must be 0: the
// packings are defined at one resolution so far.
std::unique_ptr<ParticleSolver> build_particles(const Scene& s, const ParticleModelSpec& model, int level);

// The particles a selection names. A particle is on a side of the set when its centre lies within
// max(tol, r_i / 2) of that side of the centres' bounding box: the lattices' outer rows and the
// random packing's boundary ring (centres on the sides) are taken, and no disc of the interior
// (centres at least r_i inside). A box takes the particles whose centre lies in it.
std::vector<int> select_particles(const ParticleSolver& p, const Selection& s);

}  // namespace cdem::pcmm
