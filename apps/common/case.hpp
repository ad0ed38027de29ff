#pragma once
// What every case executable shares: its options, the run of a scene with monitors, VTK frames
// and the energy ledger, and summary.json. A case's own file then reads as a recipe: run, compare
// with its reference, report.
#include <functional>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>

#include "cdem/coupling/point_edge_contacts.hpp"
#include "cdem/fem/block_solver.hpp"
#include "cdem/fem/monitors.hpp"
#include "cdem/fem/scene.hpp"
#include "cdem/fem/scheduler.hpp"
#include "cdem/pcmm/particle_solver.hpp"

namespace cdem {

struct CaseOptions {
  std::string name;    // the case, e.g. "wave_bar"
  std::string out;     // --out DIR (default out/<case>)
  std::string scene;   // --scene FILE (default scenes/<case>.json)
  std::string model = "fem";  // fem, or a particle model of the scene (regular, cross, random)
  int level = 0;       // --level K: each level halves the cell size
  int threads = 0;     // --threads N (0: OpenMP's default)
  bool quick = false;  // --quick: a short run for CI
  bool plot = true;    // --no-plot skips the PNG
  bool validate = false;  // --validate: check a particle model's element system with CGAL, at the start and the end
  double t_end = 0;    // --t-end T: stop at T instead of the scene's time.t_end (0: the scene's)
  long checkpoint_every = 0;  // --checkpoint-every N: a checkpoint every N steps (restart.hpp)
  std::string restart;        // --restart FILE: continue from a checkpoint
};

// Parses the common options; prints usage (the common options, then `own_options`, the case's own
// lines) and exits on --help; InputError on a bad option. The default scene is
// scenes/<default_scene>.json, scenes/<name>.json when default_scene is empty.
CaseOptions parse_case_options(const std::string& name, int argc, char** argv, const std::string& default_scene = "",
                               const std::string& own_options = "");

// Where the project's scenes/ and scripts/ are: $CDEM_DATA_DIR if set; else the first of the
// executable's folder and its parents (a build tree, build/apps/) that holds both, or
// <prefix>/share/cdem beside an installed bin/; else the current folder. Nothing is compiled in,
// so a build or an installation can be moved.
std::string data_dir();

class CaseRun {
 public:
  explicit CaseRun(CaseOptions opt);
  CaseRun(CaseOptions opt, Scene scene);  // a scene already in memory (tests)

  // Prints the resolved scene, runs to t_end (or equilibrium), samples monitors, writes frames,
  // monitors.csv and profile.csv, and fills the standard summary keys.
  void run();
  // Adds an error (against a reference) or a value to summary.json.
  void error(const std::string& key, double v) { summary_["errors"][key] = v; }
  void value(const std::string& key, double v) { summary_["values"][key] = v; }
  // Writes summary.json and, unless --no-plot, draws the case's PNG with scripts/plot_case.py.
  void finish();

  const CaseOptions& options() const { return opt_; }
  const Scene& scene() const { return scene_; }
  BlockSolver& blocks() { return blocks_; }
  const pcmm::ParticleSolver* particles() const { return particles_.get(); }
  // The scene's particle sets (bodies of particles beside the blocks) and contact relations.
  const std::vector<std::unique_ptr<pcmm::ParticleSolver>>& particle_sets() const { return sets_; }
  const pcmm::ParticleSolver& particle_set(const std::string& name) const;
  const std::vector<std::unique_ptr<coupling::PointEdgeContacts>>& contact_sets() const { return contacts_; }
  // Called after every step, after the monitors and frames (a case's own histories).
  void add_observer(Scheduler::Observer o) { scheduler_.add_observer(std::move(o)); }
  const Monitors& monitors() const { return *monitors_; }
  const Scheduler& scheduler() const { return scheduler_; }
  const RunResult& result() const { return result_; }
  const nlohmann::json& summary() const { return summary_; }
  double t_end() const { return t_end_; }

 private:
  CaseOptions opt_;
  Scene scene_;
  BlockSolver blocks_;
  std::unique_ptr<pcmm::ParticleSolver> particles_;
  std::vector<std::unique_ptr<pcmm::ParticleSolver>> sets_;
  std::vector<std::unique_ptr<coupling::PointEdgeContacts>> contacts_;
  Scheduler scheduler_;
  std::unique_ptr<Monitors> monitors_;
  RunResult result_;
  nlohmann::json summary_;
  double t_end_ = 0;
};

// Runs `body` and turns the two kinds of failure into a message and an exit code:
// 2 for bad input, 3 for a run that went unstable; a run a signal stopped exits with 128 + it.
int case_main(const std::function<void()>& body);

// Relative L2 error of `a` against `b`: ||a - b|| / ||b||.
double rel_l2(const std::vector<double>& a, const std::vector<double>& b);
// summary.json's "gather" of particle sets (group_gather.hpp): how often a flow made the gather's
// order again, and the largest ring (groups a thread keeps) now and when the order was last made.
nlohmann::json gather_summary(const std::vector<const pcmm::ParticleSolver*>& sets);
// summary.json's "dt_by_solver": each solver's own stable step at the last estimate (before the
// safety factor) and what limits it.
nlohmann::json dt_summary(const RunResult& r);

}  // namespace cdem
