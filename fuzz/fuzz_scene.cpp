// libFuzzer harness for the scene reader (docs/testing.md "Fuzzing"): the input is a scene file's
// text. It is parsed and resolved (libfem params.cpp, scene.cpp), then every solver the scene asks
// for is built as the case executables build it (the blocks, particle sets and contacts of the
// fem model, and each particle model), so that values the reader accepts reach the builders'
// own checks. Nothing is run and nothing is written.
#include <cstddef>
#include <cstdint>
#include <string>

#include "case.hpp"
#include "cdem/fem/params.hpp"
#include "cdem/fem/scene.hpp"
#include "contract.hpp"

namespace {

// The scene is placed in the project's scenes/ folder, so that relative mesh and particle files
// resolve as they do for the committed scenes (e.g. "../meshes/blade.vtu").
const std::string kSceneFile = std::string(CDEM_SOURCE_DIR) + "/scenes/fuzz.json";

// A harness's limit, not the library's: a legal scene of a million particles takes far longer than
// the campaign's 1 s per input to build, and says nothing a small one does not. Builds above this
// many triangles and particles are skipped (the scene is still read and resolved).
constexpr double kBuildBudget = 4000;

double packing_size(const cdem::PackingSpec& p) {
  if (p.type == "regular" || p.type == "cross") return static_cast<double>(p.count[0]) * p.count[1];
  // A random packing holds at most its box's area over a smallest disc's.
  if (p.type == "random") return (p.box[2] - p.box[0]) * (p.box[3] - p.box[1]) / (3.14159 * p.rmin * p.rmin);
  return 0;  // a file: only the files of the project can be named, all small
}

double fem_size(const cdem::Scene& s) {
  double n = 0;
  for (const auto& b : s.blocks)
    if (b.mesh.file.empty()) n += 2.0 * b.mesh.cells[0] * b.mesh.cells[1];
  for (const auto& p : s.particle_sets) n += packing_size(p.packing);
  return n;
}

void build(const cdem::Scene& s, const std::string& model) {
  cdem::CaseOptions opt;
  opt.name = "fuzz";
  opt.scene = s.file;
  opt.model = model;
  opt.threads = 1;
  cdem::CaseRun run(opt, s);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  cdem::Scene s;
  bool read = false;
  cdem::fuzz::run_contract([&] {
    const std::string text(reinterpret_cast<const char*>(data), size);
    s = cdem::parse_scene(cdem::parse_json_text(text, kSceneFile), kSceneFile);
    read = true;
  });
  if (!read) return 0;
  // Each build on its own, so that a model refused does not hide the others.
  if (fem_size(s) <= kBuildBudget) cdem::fuzz::run_contract([&] { build(s, "fem"); });
  for (const auto& model : s.models)
    if (packing_size(model.second.packing) <= kBuildBudget) cdem::fuzz::run_contract([&] { build(s, model.first); });
  return 0;
}
