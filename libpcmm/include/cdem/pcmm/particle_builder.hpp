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

// The packing of `model` at refinement `level`: each level halves the radii (and delta and the
// skin with them) over the same body. A lattice axis whose first centre is inset by R from the
// body's origin stays inset (count x 2); any other keeps its first centre and its span (count - 1
// gaps become 2 (count - 1)). A random packing keeps its box and seed. A file cannot be refined.
ParticleModelSpec refine(const Scene& s, const ParticleModelSpec& model, int level);

// The scene's charge in `body` (ChargeSpec), if any, on the particles whose centre lies in its
// region. A second charge in the same body, or one that holds no particle, is an InputError.
void add_charge(const Scene& s, const std::string& body, ParticleSolver& ps);

// The particle set of `model` at `level`, with the boundaries and the charge that name its body.
std::unique_ptr<ParticleSolver> build_particles(const Scene& s, const ParticleModelSpec& model, int level);

// The particles a selection names. A particle is on a side of the set when its centre lies within
// max(tol, r_i / 2) of that side of the centres' bounding box: the lattices' outer rows and the
// random packing's boundary ring (centres on the sides) are taken, and no disc of the interior
// (centres at least r_i inside). A box takes the particles whose centre lies in it.
std::vector<int> select_particles(const ParticleSolver& p, const Selection& s);

}  // namespace cdem::pcmm
