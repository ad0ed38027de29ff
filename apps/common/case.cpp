#include "case.hpp"

#include <sys/resource.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>

#include "cdem/fem/block_builder.hpp"
#include "cdem/fem/block_output.hpp"
#include "cdem/fem/errors.hpp"
#include "cdem/fem/parallel.hpp"
#include "cdem/fem/vtk_io.hpp"
#include "cdem/pcmm/particle_builder.hpp"
#include "cdem/pcmm/particle_monitors.hpp"
#include "cdem/pcmm/validator.hpp"

namespace fs = std::filesystem;

namespace cdem {

std::string source_dir() { return CDEM_SOURCE_DIR; }

CaseOptions parse_case_options(const std::string& name, int argc, char** argv) {
  CaseOptions o;
  o.name = name;
  o.out = "out/" + name;
  o.scene = source_dir() + "/scenes/" + name + ".json";
  auto need = [&](int& i) -> std::string {
    if (i + 1 >= argc) throw InputError(std::string("option ") + argv[i] + " needs a value");
    return argv[++i];
  };
  auto to_int = [](const std::string& opt, const std::string& v, int lo, int hi) {
    char* end = nullptr;
    const long x = std::strtol(v.c_str(), &end, 10);
    if (v.empty() || *end || x < lo || x > hi)
      throw InputError("option " + opt + " must be an integer in [" + std::to_string(lo) + ", " +
                       std::to_string(hi) + "], got '" + v + "'");
    return static_cast<int>(x);
  };
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--out") o.out = need(i);
    else if (a == "--scene") o.scene = need(i);
    else if (a == "--model") o.model = need(i);
    else if (a == "--level") o.level = to_int(a, need(i), 0, 8);
    else if (a == "--threads") o.threads = to_int(a, need(i), 1, 1024);
    else if (a == "--quick") o.quick = true;
    else if (a == "--no-plot") o.plot = false;
    else if (a == "--validate") o.validate = true;
    else if (a == "--help" || a == "-h") {
      std::cout << "usage: " << name
                << " [--out DIR] [--scene FILE] [--model fem|regular|cross|random] [--level K] [--threads N] [--quick] [--no-plot] [--validate]\n"
                   "  --out DIR     output folder (default out/" << name << ")\n"
                   "  --scene FILE  scene file (default scenes/" << name << ".json)\n"
                   "  --model NAME  fem (blocks), or a PCMM particle model of the scene's \"models\"\n"
                   "  --level K     refinement: each level halves the cell size (default 0)\n"
                   "  --threads N   OpenMP threads\n"
                   "  --quick       a short run (the scene's time.quick_t_end), for CI\n"
                   "  --no-plot     do not draw the PNG\n"
                   "  --validate    check a particle model's elements with CGAL at the start and the end\n";
      std::exit(0);
    } else {
      throw InputError("unknown option '" + a + "' (see --help)");
    }
  }
  return o;
}

CaseRun::CaseRun(CaseOptions opt) : CaseRun(opt, load_scene(opt.scene)) {}

CaseRun::CaseRun(CaseOptions opt, Scene scene) : opt_(std::move(opt)), scene_(std::move(scene)) {
  set_threads(opt_.threads);
  if (opt_.model == "fem") {
    build_blocks(scene_, opt_.level, blocks_);
    monitors_ = std::make_unique<BlockMonitors>(scene_, blocks_);
    scheduler_.add(&blocks_);
  } else {
    const auto it = scene_.models.find(opt_.model);
    if (it == scene_.models.end()) {
      std::string known = "fem";
      for (const auto& [name, m] : scene_.models) known += ", " + name;
      throw InputError("--model '" + opt_.model + "' is not available for " + scene_.file + " (models: " + known + ")");
    }
    const ParticleModelSpec& m = it->second;
    if (scene_.blocks.size() != 1)
      throw InputError(scene_.file + ": a particle model replaces the scene's one block; scenes with more blocks "
                       "need the coupling layer");
    particles_ = pcmm::build_particles(scene_, m, opt_.level);
    monitors_ = std::make_unique<pcmm::ParticleMonitors>(scene_, *particles_);
    scheduler_.add(particles_.get());
  }
  t_end_ = opt_.quick ? std::min(scene_.quick_t_end, scene_.time.t_end) : scene_.time.t_end;
}

namespace {
double peak_rss_mb() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return u.ru_maxrss / 1024.0;  // ru_maxrss is in KiB on Linux
}
std::string frame_name(const char* what, int k) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%s_%05d.vtu", what, k);
  return buf;
}
}  // namespace

void CaseRun::run() {
  fs::create_directories(opt_.out);
  nlohmann::json resolved = scene_.resolved;
  resolved["run"] = {{"case", opt_.name}, {"model", opt_.model}, {"level", opt_.level}, {"quick", opt_.quick},
                     {"t_end", t_end_}, {"threads", set_threads(0)}};
  std::cout << "scene " << scene_.file << " (resolved, defaults included):\n" << resolved.dump(2) << "\n";
  std::ofstream(opt_.out + "/scene_resolved.json") << resolved.dump(2) << "\n";

  RunControl rc = scene_.time;
  rc.t_end = t_end_;
  rc.progress = isatty(STDERR_FILENO) && !std::getenv("CI");

  PvdSeries pvd(opt_.out + (particles_ ? "/particles.pvd" : "/blocks.pvd"));
  int frame = 0;
  auto write_frame = [&](double t) {
    const std::string f = frame_name(particles_ ? "particles" : "blocks", frame++);
    if (particles_) pcmm::write_particle_frame(opt_.out + "/" + f, *particles_);
    else write_block_frame(opt_.out + "/" + f, blocks_);
    pvd.add(t, f);
    pvd.write();
  };
  const double sample_dt = t_end_ / scene_.monitor_samples;
  const double frame_dt = scene_.frames > 0 ? t_end_ / scene_.frames : 0;
  double next_sample = sample_dt, next_frame = frame_dt;
  monitors_->sample(0.0);
  if (scene_.frames > 0) write_frame(0.0);
  scheduler_.add_observer([&](const StepInfo& s, const RunResult& r) {
    const bool last = s.t >= t_end_ * (1 - 1e-12) || r.reached_equilibrium ||
                      (rc.max_steps >= 0 && r.steps >= rc.max_steps);
    if (s.t >= next_sample * (1 - 1e-12) || last) {
      monitors_->sample(s.t);
      while (next_sample <= s.t * (1 + 1e-12)) next_sample += sample_dt;
    }
    if (scene_.frames > 0 && (s.t >= next_frame * (1 - 1e-12) || last)) {
      write_frame(s.t);
      while (next_frame <= s.t * (1 + 1e-12)) next_frame += frame_dt;
    }
  });
  // --validate (particle models): the CGAL checks of the element system (validator.hpp).
  nlohmann::json validation;
  auto validate = [&](const std::string& when) {
    if (!opt_.validate || !particles_) return;
    const auto& e = particles_->elements();
    const pcmm::ValidationReport v = pcmm::validate_elements(particles_->p.x, particles_->p.radius, e.keys(), e.n(),
                                                             scene_.models.at(opt_.model).delta);
    validation[when] = {{"elements", v.elements},
                        {"inverted", v.inverted},
                        {"degenerate", v.degenerate},
                        {"coverage_identity_error", v.coverage_identity_error},
                        {"cover_min", v.cover_min},
                        {"cover_max", v.cover_max},
                        {"cover_mean", v.cover_mean},
                        {"cover_area_off", v.cover_area_off},
                        {"regular_faces", v.regular_faces},
                        {"regular_faces_matched", v.regular_faces_matched},
                        {"elements_not_regular", v.elements_not_regular}};
    std::cout << "validation (" << when << "): " << validation[when].dump() << "\n";
  };
  validate("start");
  const auto t0 = std::chrono::steady_clock::now();
  result_ = scheduler_.run(rc);
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

  monitors_->write_csv(opt_.out + "/monitors.csv");
  if (monitors_->has_profile()) monitors_->write_profile_csv(opt_.out + "/profile.csv");
  const EnergyLedger l = scheduler_.ledger();
  const long elements = blocks_.num_elements() + (particles_ ? particles_->elements().size() : 0);
  summary_ = {
      {"case", opt_.name},
      {"scene", scene_.name},
      {"model", opt_.model},
      {"level", opt_.level},
      {"quick", opt_.quick},
      {"threads", set_threads(0)},
      {"wall_s", wall},
      {"steps", result_.steps},
      {"t_end", result_.t},
      {"dt", result_.dt},
      {"dt_limited_by", result_.dt_limited_by},
      {"equilibrium_ratio", result_.equilibrium_ratio},
      {"nodes", blocks_.num_nodes()},
      {"particles", particles_ ? particles_->size() : 0},
      {"elements", elements},
      {"contacts", particles_ ? static_cast<long>(particles_->touching().nbr.size() / 2) : 0L},
      {"element_steps_per_s", wall > 0 ? elements * static_cast<double>(result_.steps) / wall : 0.0},
      {"particle_steps_per_s", wall > 0 && particles_ ? particles_->size() * static_cast<double>(result_.steps) / wall : 0.0},
      {"peak_rss_mb", peak_rss_mb()},
      {"energy",
       {{"kinetic", l.kinetic},
        {"strain", l.strain},
        {"plastic", l.plastic},
        {"damping", l.damping},
        {"boundary", l.boundary},
        {"contact", l.contact},
        {"external_work", l.external_work},
        {"explosive", l.explosive},
        {"balance_error", l.balance_error}}},
      {"errors", nlohmann::json::object()},
      {"values", nlohmann::json::object()},
  };
  validate("end");
  if (!validation.empty()) {
    summary_["validation"] = validation;
    for (const char* k : {"coverage_identity_error", "cover_min", "cover_max"}) {
      summary_["values"][k] = validation["end"][k];
      summary_["values"][std::string(k) + "_start"] = validation["start"][k];
    }
  }
  std::cout << "done: " << result_.steps << " steps to t = " << result_.t << " s in " << wall << " s (dt " << result_.dt
            << " s, limited by " << result_.dt_limited_by << "); energy balance error " << l.balance_error << "\n";
}

void CaseRun::finish() {
  std::ofstream(opt_.out + "/summary.json") << summary_.dump(2) << "\n";
  for (const char* k : {"errors", "values"})
    for (auto it = summary_[k].begin(); it != summary_[k].end(); ++it)
      std::cout << "  " << k << "." << it.key() << " = " << it.value() << "\n";
  if (opt_.plot) {
    const std::string script = source_dir() + "/scripts/plot_case.py";
    if (fs::exists(script) && fs::exists("/usr/bin/python3")) {
      const std::string cmd = "/usr/bin/python3 '" + script + "' " + opt_.name + " '" + opt_.out + "'";
      if (std::system(cmd.c_str()) != 0) std::cerr << "warning: the plot failed (" << cmd << ")\n";
    }
  }
  std::cout << "output in " << fs::absolute(opt_.out).string() << "\n";
}

int case_main(const std::function<void()>& body) {
  try {
    body();
    return 0;
  } catch (const InputError& e) {
    std::cerr << "input error: " << e.what() << "\n";
    return 2;
  } catch (const InstabilityError& e) {
    std::cerr << "run stopped: " << e.what() << "\n";
    return 3;
  }
}

double rel_l2(const std::vector<double>& a, const std::vector<double>& b) {
  double num = 0, den = 0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    num += (a[i] - b[i]) * (a[i] - b[i]);
    den += b[i] * b[i];
  }
  return den > 0 ? std::sqrt(num / den) : std::sqrt(num);
}

}  // namespace cdem
