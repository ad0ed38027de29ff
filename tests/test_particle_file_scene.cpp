// A scene whose particles come from a file (packing.type "file", particle_builder.hpp): the file is
// found beside the scene and its discs are the particles; an overlapping pair, a file with no
// particle and --level are refused with errors naming the scene, the model or the pair.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "cdem/fem/errors.hpp"
#include "cdem/fem/scene.hpp"
#include "cdem/pcmm/particle_builder.hpp"
#include "test_support.hpp"

using namespace cdem;
namespace fs = std::filesystem;

namespace {

class ParticleFileScene : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("test_particle_file_scene_" + std::to_string(getpid()));
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  // A scene in dir_ over a 4 x 4 cm block whose model reads `particles.csv` (relative: beside the
  // scene), the file holding `csv`.
  Scene scene(const std::string& csv) {
    std::ofstream(dir_ / "particles.csv") << csv;
    nlohmann::json j = test::particle_lattice_scene(
        3, 3, 0.01, {{"rock", {{"model", "elastic"}, {"rho", 2500}, {"E", 20e9}, {"nu", 0.25}}}}, 1e-5);
    j["models"]["regular"]["packing"] = {{"type", "file"}, {"file", "particles.csv"}};
    return parse_scene(j, (dir_ / "scene.json").string());
  }
  // Building the model's particles at `level` fails with an InputError holding every one of `what`.
  void expect_refused(const Scene& s, int level, std::initializer_list<std::string> what) {
    try {
      pcmm::build_particles(s, s.models.at("regular"), level);
      ADD_FAILURE() << "accepted";
    } catch (const InputError& e) {
      for (const std::string& w : what) EXPECT_NE(std::string(e.what()).find(w), std::string::npos) << e.what();
    }
  }
  fs::path dir_;
};

constexpr const char* kThreeDiscs = "x,y,r\n0.01,0.01,0.01\n0.03,0.01,0.01\n0.01,0.03,0.01\n";

}  // namespace

// The file beside the scene is read, disc for disc, in its order.
TEST_F(ParticleFileScene, ReadsTheDiscsBesideTheScene) {
  const Scene s = scene(kThreeDiscs);
  const auto ps = pcmm::build_particles(s, s.models.at("regular"), 0);
  ASSERT_EQ(ps->size(), 3);
  const double x[6] = {0.01, 0.01, 0.03, 0.01, 0.01, 0.03};
  for (int k = 0; k < 6; ++k) EXPECT_EQ(ps->p.x0[k], x[k]) << k;
  for (int i = 0; i < 3; ++i) EXPECT_EQ(ps->p.radius[i], 0.01) << i;
}

// Two discs overlapping by 5% of their radii's sum (more than the 1% the builder allows): the error
// names the scene and the pair. Touching discs (the file above) pass.
TEST_F(ParticleFileScene, RefusesAnOverlappingPair) {
  const Scene s = scene("x,y,r\n0.01,0.01,0.01\n0.03,0.01,0.01\n0.049,0.01,0.01\n");
  expect_refused(s, 0, {(dir_ / "scene.json").string() + ": particles 1 and 2 of the file packing overlap by 5"});
}

// A file with its header and no disc holds no particle; a file with nothing in it has no header.
TEST_F(ParticleFileScene, RefusesAnEmptyFile) {
  expect_refused(scene("x,y,r\n# no discs\n"), 0, {(dir_ / "scene.json").string() + ": the file packing holds no particle"});
  expect_refused(scene(""), 0, {"particles.csv:1: no header `x,y,r` (the file holds no data)"});
}

// --level refines a lattice or a random packing by their parameters; a file's discs have none.
TEST_F(ParticleFileScene, RefusesLevel) {
  const Scene s = scene(kThreeDiscs);
  expect_refused(s, 1, {(dir_ / "scene.json").string() + ": model 'regular' reads its particles from a file, which "
                                                         "--level cannot refine"});
}
