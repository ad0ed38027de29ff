// libFuzzer harness for the particle file reader (docs/testing.md "Fuzzing"): the input is a
// particle file (CSV x,y,r), taken as a scene's packing of type "file" takes it: read and checked
// for overlaps (libpcmm packing.cpp, particle_builder.cpp build_packing), then built into a
// particle solver, whose first contacts and elements are made from the discs.
#include <algorithm>
#include <cstddef>
#include <cstdint>

#include "cdem/fem/material.hpp"
#include "cdem/fem/scene.hpp"
#include "cdem/pcmm/particle_builder.hpp"
#include "cdem/pcmm/particle_solver.hpp"
#include "contract.hpp"
#include "input_file.hpp"

namespace {

// A harness's limit, not the library's: a file of a million discs takes far longer than the
// campaign's 1 s per input to build and says nothing a small one does not. Larger files are read
// and checked, but not built into a solver.
constexpr std::size_t kBuildBudget = 5000;

cdem::Material rock() {
  cdem::Material m;
  m.name = "rock";
  m.rho = 2500;
  m.K = cdem::bulk_modulus(1e9, 0.25);
  m.G = cdem::shear_modulus(1e9, 0.25);
  m.finalize();
  return m;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return cdem::fuzz::run_contract([&] {
    cdem::PackingSpec spec;
    spec.type = "file";
    spec.file = cdem::fuzz::write_input(data, size, "particles", ".csv");
    const auto discs = cdem::pcmm::build_packing(spec, "fuzz.json");
    if (discs.size() > kBuildBudget) return;
    static const cdem::Material material = rock();
    // The scene's default skin with delta = 0 (libfem scene.cpp): a quarter of 2 r_max.
    double rmax = 0;
    for (const auto& d : discs) rmax = std::max(rmax, d.r);
    cdem::pcmm::ParticleSolver ps("fuzz", material, discs, 0.0, 0.5 * rmax);
    ps.finalize();
  });
}
