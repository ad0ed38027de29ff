#include "case.hpp"

#include <sys/resource.h>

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

std::string data_dir() {
  if (const char* d = std::getenv("CDEM_DATA_DIR"); d && *d) return d;
  auto holds = [](const fs::path& p) { return fs::is_directory(p / "scenes") && fs::is_directory(p / "scripts"); };
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (!ec)
    for (fs::path p = exe.parent_path(); !p.empty(); p = p.parent_path()) {
      if (holds(p)) return p.string();
      if (holds(p / "share" / "cdem")) return (p / "share" / "cdem").string();
      if (p == p.root_path()) break;
    }
  return ".";
}

CaseOptions parse_case_options(const std::string& name, int argc, char** argv, const std::string& default_scene,
                               const std::string& own_options) {
  CaseOptions o;
  o.name = name;
  o.out = "out/" + name;
  const std::string scene_name = default_scene.empty() ? name : default_scene;
  o.scene = data_dir() + "/scenes/" + scene_name + ".json";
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
    else if (a == "--t-end") {
      const std::string v = need(i);
      char* end = nullptr;
      o.t_end = std::strtod(v.c_str(), &end);
      if (v.empty() || *end || !(o.t_end > 0)) throw InputError("option --t-end must be a time > 0 (s), got '" + v + "'");
    }
    else if (a == "--quick") o.quick = true;
    else if (a == "--no-plot") o.plot = false;
    else if (a == "--validate") o.validate = true;
    else if (a == "--help" || a == "-h") {
      std::cout << "usage: " << name
                << " [--out DIR] [--scene FILE] [--model fem|regular|cross|random] [--level K] [--threads N] [--t-end T] [--quick] [--no-plot] [--validate]\n"
                   "  --out DIR     output folder (default out/" << name << ")\n"
                   "  --scene FILE  scene file (default scenes/" << scene_name << ".json)\n"
                   "  --model NAME  fem (blocks), or a PCMM particle model of the scene's \"models\"\n"
                   "  --level K     refinement: each level halves the cell size (default 0)\n"
                   "  --threads N   OpenMP threads\n"
                   "  --t-end T     stop at T (s) instead of the scene's time.t_end\n"
                   "  --quick       a short run (the scene's time.quick_t_end), for CI\n"
                   "  --no-plot     do not draw the PNG\n"
                   "  --validate    check a particle model's elements with CGAL at the start and the end\n"
                << own_options;
      std::exit(0);
    } else {
      throw InputError("unknown option '" + a + "' (see --help)");
    }
  }
  return o;
}

CaseRun::CaseRun(CaseOptions opt) : CaseRun(opt, load_scene(opt.scene)) {}

namespace {

// The contact law of a scene's contact relation: the scene's values, and where it gives none the
// defaults of the softer material of the bodies it names (contact_law.hpp).
coupling::ContactLaw contact_law(const Scene& s, const ContactSpec& c) {
  const Material* soft = nullptr;
  auto consider = [&](const std::string& body) {
    const Material* m = nullptr;
    for (const auto& b : s.blocks)
      if (b.name == body) m = &s.materials.at(b.material);
    for (const auto& p : s.particle_sets)
      if (p.name == body) m = &s.materials.at(p.material);
    if (m) soft = soft ? &coupling::softer(*soft, *m) : m;  // walls are rigid: no material
  };
  bool vertices = true;  // every point is a block's vertex (no particle set)
  for (const auto& n : c.points) {
    consider(n);
    for (const auto& p : s.particle_sets) vertices = vertices && p.name != n;
  }
  for (const auto& n : c.edges) consider(n);
  coupling::ContactLaw law = coupling::default_contact_law(*soft, c.C, c.T, c.phi_deg, vertices);
  // An explosive's products have no modulus of their own (K = G = 0, jwl.hpp): a contact with an
  // explosive block as its softer body has no default stiffness.
  if (!(c.kn > 0) && !(law.kn > 0))
    throw InputError(s.file + ": contact '" + c.name + "' needs 'K_n': its softer material '" + soft->name +
                     "' has no stiffness to take the default from (K + 4G/3 = 0)");
  if (c.kn > 0) law.kn = c.kn;
  if (c.ks >= 0) law.ks = c.ks;
  law.area = c.area;
  law.depth = c.depth;
  return law;
}

// The default skin of a contact relation: half the largest particle radius of its particle sets,
// or, with block vertices only, 5% of the smallest rectangle block it names.
double contact_skin(const Scene& s, const ContactSpec& c) {
  if (c.skin > 0) return c.skin;
  double r = 0, size = 1e300;
  for (const auto& n : c.points) {
    for (const auto& p : s.particle_sets)
      if (p.name == n) r = std::max(r, p.packing.type == "random" ? p.packing.rmax : p.packing.radius);
    for (const auto& b : s.blocks)
      if (b.name == n) size = std::min({size, b.mesh.size[0], b.mesh.size[1]});
  }
  if (r > 0) return 0.5 * r;
  return size < 1e300 ? 0.05 * size : 1e-3;
}

}  // namespace

CaseRun::CaseRun(CaseOptions opt, Scene scene) : opt_(std::move(opt)), scene_(std::move(scene)) {
  set_threads(opt_.threads);
  if (opt_.model == "fem") {
    if (!scene_.blocks.empty()) {
      build_blocks(scene_, opt_.level, blocks_);
      scheduler_.add(&blocks_);
    }
    monitors_ = std::make_unique<BlockMonitors>(scene_, blocks_);
    // Particle sets beside the blocks, then the contacts between them (the coupling layer).
    for (const auto& ps : scene_.particle_sets) {
      if (opt_.level > 0 && ps.packing.type != "random")
        throw InputError(scene_.file + ": --level refines only random particle sets ('" + ps.name + "' is " +
                         ps.packing.type + ")");
      sets_.push_back(pcmm::build_particles(scene_, ps, opt_.level));
      scheduler_.add(sets_.back().get());
    }
    for (const auto& c : scene_.contacts) {
      auto cs = std::make_unique<coupling::PointEdgeContacts>(c.name, contact_law(scene_, c), contact_skin(scene_, c));
      for (const auto& n : c.points) {
        bool block = false;
        for (const auto& b : scene_.blocks) block = block || b.name == n;
        if (block) cs->add_block_vertices(blocks_, block_index(blocks_, n));
        else
          for (std::size_t k = 0; k < sets_.size(); ++k)
            if (scene_.particle_sets[k].name == n) cs->add_particles(*sets_[k]);
      }
      for (const auto& n : c.edges) {
        bool block = false;
        for (const auto& b : scene_.blocks) block = block || b.name == n;
        if (block) {
          cs->add_block_edges(blocks_, block_index(blocks_, n));
          continue;
        }
        for (const auto& w : scene_.walls)
          if (w.name == n) {
            coupling::Wall wall;
            wall.name = w.name;
            wall.from[0] = w.from[0], wall.from[1] = w.from[1], wall.to[0] = w.to[0], wall.to[1] = w.to[1];
            wall.removed_at = w.removed_at;
            cs->add_wall(wall);
          }
      }
      cs->finalize();
      const coupling::ContactLaw& l = cs->law();
      scene_.resolved["contacts_resolved"][c.name] = {{"K_n", l.kn}, {"K_s", l.ks}, {"C", l.cohesion}, {"T", l.tension},
                                                      {"phi", l.phi_deg}, {"area", l.area > 0 ? nlohmann::json(l.area) : nlohmann::json("auto")},
                                                      {"skin", contact_skin(scene_, c)}};
      scheduler_.add(cs.get());
      contacts_.push_back(std::move(cs));
    }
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
  t_end_ = opt_.t_end > 0 ? opt_.t_end : opt_.quick ? std::min(scene_.quick_t_end, scene_.time.t_end) : scene_.time.t_end;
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

const pcmm::ParticleSolver& CaseRun::particle_set(const std::string& name) const {
  for (const auto& p : sets_)
    if (p->name() == "particles '" + name + "'") return *p;
  throw InputError(scene_.file + ": no particle set named '" + name + "'");
}

void CaseRun::run() {
  fs::create_directories(opt_.out);
  nlohmann::json resolved = scene_.resolved;
  resolved["run"] = {{"case", opt_.name}, {"model", opt_.model}, {"level", opt_.level}, {"quick", opt_.quick},
                     {"t_end", t_end_}, {"threads", set_threads(0)}};
  std::ofstream(opt_.out + "/scene_resolved.json") << resolved.dump(2) << "\n";
  long n_particles = particles_ ? particles_->size() : 0;
  for (const auto& p : sets_) n_particles += p->size();
  std::cout << "scene '" << scene_.name << "' (" << scene_.file << "): " << n_particles << " particles, "
            << blocks_.num_nodes() << " block nodes, " << blocks_.num_elements() << " block elements, " << contacts_.size()
            << " contact relations; t_end " << t_end_ << " s, " << set_threads(0)
            << " threads; the resolved scene is in " << opt_.out << "/scene_resolved.json\n";

  RunControl rc = scene_.time;
  rc.t_end = t_end_;
  rc.progress = progress_mode();

  // One series per body kind: the blocks, the particle model, and each particle set.
  struct Series {
    std::string stem;
    std::function<void(const std::string&)> write;
    PvdSeries pvd;
  };
  std::vector<Series> series;
  if (particles_) series.push_back({"particles", [&](const std::string& f) { pcmm::write_particle_frame(f, *particles_); },
                                    PvdSeries(opt_.out + "/particles.pvd")});
  else if (blocks_.num_nodes() > 0)
    series.push_back({"blocks", [&](const std::string& f) { write_block_frame(f, blocks_); }, PvdSeries(opt_.out + "/blocks.pvd")});
  for (std::size_t k = 0; k < sets_.size(); ++k) {
    const std::string stem = "particles_" + scene_.particle_sets[k].name;
    const pcmm::ParticleSolver* ps = sets_[k].get();
    series.push_back({stem, [ps](const std::string& f) { pcmm::write_particle_frame(f, *ps); }, PvdSeries(opt_.out + "/" + stem + ".pvd")});
  }
  int frame = 0;
  auto write_frame = [&](double t) {
    for (Series& s : series) {
      const std::string f = frame_name(s.stem.c_str(), frame);
      s.write(opt_.out + "/" + f);
      s.pvd.add(t, f);
      s.pvd.write();
    }
    ++frame;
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
    const pcmm::ValidationReport v =
        pcmm::validate_elements(particles_->p.x, particles_->p.radius, particles_->elements().keys(),
                                particles_->element_weights(), scene_.models.at(opt_.model).delta);
    validation[when] = {{"elements", v.elements},
                        {"inverted", v.inverted},
                        {"degenerate", v.degenerate},
                        {"coverage_identity_error", v.coverage_identity_error},
                        {"cover_min", v.cover_min},
                        {"cover_max", v.cover_max},
                        {"cover_mean", v.cover_mean},
                        {"cover_area_off", v.cover_area_off},
                        {"cover_rms_deviation", v.cover_rms_deviation},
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
  long elements = blocks_.num_elements() + (particles_ ? particles_->elements().size() : 0);
  long particles = particles_ ? particles_->size() : 0, point_edge = 0;
  for (const auto& p : sets_) elements += p->elements().size(), particles += p->size();
  for (const auto& c : contacts_) point_edge += static_cast<long>(c->contacts().size());
  std::vector<const pcmm::ParticleSolver*> all_sets;
  if (particles_) all_sets.push_back(particles_.get());
  for (const auto& s : sets_) all_sets.push_back(s.get());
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
      {"dt_by_solver", dt_summary(result_)},
      {"dt_estimates", result_.dt_estimates},
      {"dt_expired", result_.dt_expired},
      {"equilibrium_ratio", result_.equilibrium_ratio},
      {"nodes", blocks_.num_nodes()},
      {"particles", particles},
      {"point_edge_contacts", point_edge},
      {"gather", gather_summary(all_sets)},
      {"elements", elements},
      {"contacts", particles_ ? static_cast<long>(particles_->touching().nbr.size() / 2) : 0L},
      {"element_steps_per_s", wall > 0 ? elements * static_cast<double>(result_.steps) / wall : 0.0},
      {"particle_steps_per_s", wall > 0 ? particles * static_cast<double>(result_.steps) / wall : 0.0},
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
    const std::string script = data_dir() + "/scripts/plot_case.py";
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

nlohmann::json gather_summary(const std::vector<const pcmm::ParticleSolver*>& sets) {
  long reorders = 0;
  int ring = 0, ring_ordered = 0;
  for (const pcmm::ParticleSolver* s : sets)
    reorders += s->gather_reorders(), ring = std::max(ring, s->gather_ring()),
        ring_ordered = std::max(ring_ordered, s->gather_ring_when_ordered());
  return {{"reorders", reorders}, {"ring", ring}, {"ring_when_ordered", ring_ordered}};
}

nlohmann::json dt_summary(const RunResult& r) {
  nlohmann::json j = nlohmann::json::object();
  for (const auto& [name, e] : r.dt_by_solver)
    j[name] = {{"stable_dt", std::isfinite(e.dt) ? nlohmann::json(e.dt) : nlohmann::json(nullptr)}, {"limited_by", e.limited_by}};
  return j;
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
