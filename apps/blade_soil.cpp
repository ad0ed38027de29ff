// Case D of docs/cases.md: a steel blade cutting a 3 m x 1 m cohesive-frictional soil (PCMM particles).
//
// 1. The soil (151 x 51 particles, R 0.01 m) is brought to its geostatic state: gravity with local
//    damping until the unbalanced force falls below the scene's ratio (blade absent).
// 2. The blade (an elastic triangle block, meshes/blade.vtu) is driven on its back face at 0.1 m/s
//    toward the soil; the soil-blade contact is libcoupling's point-edge contact set (docs/method.md 8,
//    point_edge_contacts.hpp). Monitors: P1-P3 (top surface, vertical displacement from the geostatic
//    state), P4 (bulk stress), the soil's push on the blade, and the soil's kinetic and strain
//    energy.
//
// Speed options (scene "cutting", or the command line), each measured against the full physics:
//   --blade deformable   one step for all, at the steel's stable step (the full physics)
//   --blade subcycled    the blade takes n sub-steps per soil step (block_pacing.hpp);
//                        --substeps N, or 0 for the smallest n that keeps the blade stable
//   --blade rigid        every blade node driven at the blade velocity: no element work, no
//                        steel time-step limit
//   --density-scale S    soil density x S with gravity / S (the same weight, the same stresses
//                        at rest), so the soil's step grows by sqrt(S); reports the added mass
//                        and the kinetic / strain energy ratio
//   --t-end T            a shorter window than the scene's
//   --geostatic-t T      the geostatic stage's longest time (scene: cutting.geostatic.t_max)
//
// Sample runs:
//   blade_soil --blade rigid --density-scale 25           the fastest full 30 s run
//   blade_soil --blade subcycled --t-end 2 --out out/blade_soil_sub
//   blade_soil --quick --blade rigid --density-scale 25   the CI run
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>

#include "cdem/coupling/contact_law.hpp"
#include "cdem/coupling/point_edge_contacts.hpp"
#include "case.hpp"
#include "cdem/fem/block_builder.hpp"
#include "cdem/fem/block_output.hpp"
#include "cdem/fem/block_pacing.hpp"
#include "cdem/fem/errors.hpp"
#include "cdem/fem/parallel.hpp"
#include "cdem/fem/vtk_io.hpp"
#include "cdem/pcmm/particle_builder.hpp"
#include "cdem/pcmm/particle_monitors.hpp"

using namespace cdem;
namespace fs = std::filesystem;

namespace {

// The case's own scene section "cutting", declared once with its defaults.
struct Cutting {
  std::string soil_model, blade;
  double velocity[2] = {0.1, 0};
  std::string mode;          // deformable | subcycled | rigid
  int substeps = 0;          // subcycled: 0 = the smallest stable count
  double density_scale = 1;  // soil density x S, gravity on the soil / S
  double geo_damping = 0.8, geo_ratio = 1e-4, geo_t_max = 2, geo_quick_t_max = 0.05;  // the geostatic stage
  coupling::ContactLaw law;
  double contact_skin = 0.005;
};

Cutting read_cutting(Params p, const Scene& s) {
  Cutting c;
  c.soil_model = p.text("soil_model", "regular");
  c.blade = p.text("blade", "blade");
  const auto v = p.numbers("velocity", {0.1, 0.0});
  if (v.size() != 2) p.fail("velocity", "must hold 2 numbers");
  c.velocity[0] = v[0], c.velocity[1] = v[1];
  c.mode = p.choice("mode", "rigid", {"deformable", "subcycled", "rigid"});
  c.substeps = p.integer("substeps", 0, Range::closed(0, 1e6));
  c.density_scale = p.number("density_scale", 1.0, Range::closed(1, 1e6));
  Params g = p.object("geostatic");
  c.geo_damping = g.number("damping", 0.8, Range::half_open(0, 1));
  c.geo_ratio = g.number("equilibrium_ratio", 1e-4, Range::open(0, 1));
  c.geo_t_max = g.number("t_max", 2.0, Range::positive());
  c.geo_quick_t_max = g.number("quick_t_max", 0.05, Range::positive());
  g.finish();
  // Contact springs from the softer material, the soil (contact_law.hpp: K_n = K + 4G/3, K_s = G
  // per unit thickness). The interface defaults to frictional without cohesion, phi of the soil.
  const Material& soil = s.materials.at(s.models.at(c.soil_model).material);
  Params k = p.object("contact");
  const coupling::ContactLaw def = coupling::default_contact_law(soil);
  c.law = def;
  c.law.kn = k.number("kn", def.kn, Range::positive());
  c.law.ks = k.number("ks", def.ks, Range::non_negative());
  c.law.cohesion = k.number("C", 0.0, Range::non_negative());
  c.law.tension = k.number("T", 0.0, Range::non_negative());
  c.law.phi_deg = k.number("phi", soil.phi_deg, Range::half_open(0, 90));
  c.contact_skin = k.number("skin", 0.005, Range::positive());
  k.finish();
  p.finish();
  return c;
}

// The case's options beyond the common ones; the rest go to parse_case_options.
struct Overrides {
  std::string mode;
  int substeps = -1;
  double density_scale = 0, geostatic_t = 0;
};

Overrides take_overrides(int& argc, char** argv) {
  Overrides o;
  int out = 1;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= argc) throw InputError("option " + a + " needs a value");
      return argv[++i];
    };
    auto number = [&](const std::string& v, double lo) {
      char* end = nullptr;
      const double x = std::strtod(v.c_str(), &end);
      if (v.empty() || *end || !(x >= lo)) throw InputError("option " + a + " must be a number >= " + std::to_string(lo) + ", got '" + v + "'");
      return x;
    };
    if (a == "--blade") {
      o.mode = value();
      if (o.mode != "deformable" && o.mode != "subcycled" && o.mode != "rigid")
        throw InputError("option --blade must be deformable, subcycled or rigid, got '" + o.mode + "'");
    } else if (a == "--substeps") o.substeps = static_cast<int>(number(value(), 0));
    else if (a == "--density-scale") o.density_scale = number(value(), 1);
    else if (a == "--geostatic-t") o.geostatic_t = number(value(), 1e-12);
    else argv[out++] = argv[i];
  }
  argc = out;
  return o;
}

// The nodes of the blade's back face: on boundary edges whose outward normal points back (-x).
std::vector<int> back_face_nodes(const BlockSolver& b) {
  std::map<std::pair<int, int>, int> count;
  for (const auto& t : b.tri)
    for (int k = 0; k < 3; ++k) ++count[{std::min(t[k], t[(k + 1) % 3]), std::max(t[k], t[(k + 1) % 3])}];
  std::vector<char> on(b.num_nodes(), 0);
  for (const auto& t : b.tri)
    for (int k = 0; k < 3; ++k) {
      const int i = t[k], j = t[(k + 1) % 3];
      const double dx = b.x0[2 * j] - b.x0[2 * i], dy = b.x0[2 * j + 1] - b.x0[2 * i + 1];
      if (count[{std::min(i, j), std::max(i, j)}] == 1 && dy / std::hypot(dx, dy) < -0.5) on[i] = on[j] = 1;
    }
  std::vector<int> nodes;
  for (int n = 0; n < b.num_nodes(); ++n)
    if (on[n]) nodes.push_back(n);
  return nodes;
}

// The contact set as the scheduler sees it beside a rigid or subcycled blade. PointEdgeContacts
// adds to its springs' frequency the element frequency of every solver they touch, the steel's
// included (point_edge_contacts.hpp); but a rigid blade has no element frequency, and a
// subcycled one meets its own in its sub-steps. So here the step is the springs' on the soil side
// with the soil's elements, 2 / sqrt(omega_s^2 + omega_soil^2), where omega_s^2 = K (1 / m_p +
// 1 / m_node) for the lightest particle and blade node (1 / m_node = 0 for a driven blade).
class ContactsBesidePacedBlade final : public Solver {
 public:
  ContactsBesidePacedBlade(coupling::PointEdgeContacts& c, const pcmm::ParticleSolver& soil, const BlockSolver& blade,
                           bool rigid)
      : c_(c), soil_(soil) {
    double mp = 1e300, inv_mn = 0;
    for (double m : soil.p.mass) mp = std::min(mp, m);
    if (!rigid)
      for (double m : blade.mass) inv_mn = std::max(inv_mn, 1 / m);
    w2_ = std::max(c.law().kn, c.law().ks) * (1 / mp + inv_mn);
  }
  std::string name() const override { return c_.name(); }
  DtEstimate stable_dt() const override {
    const double dt = soil_.stable_dt().dt;
    return {2 / std::sqrt(w2_ + 4 / (dt * dt)), c_.name() + " springs on the soil side, with the soil's elements"};
  }
  void update_topology(const StepInfo& s) override { c_.update_topology(s); }
  void clear_forces() override { c_.clear_forces(); }
  void contact_forces(const StepInfo& s) override { c_.contact_forces(s); }
  void integrate(const StepInfo& s) override { c_.integrate(s); }

 private:
  coupling::PointEdgeContacts& c_;
  const pcmm::ParticleSolver& soil_;
  double w2_;
};

double soil_mass(const pcmm::ParticleSolver& p) {
  double m = 0;
  for (double x : p.p.mass) m += x;
  return m;
}

}  // namespace

int main(int argc, char** argv) {
  return case_main([&] {
    // 1. Options and scene: the common scene, and this case's "cutting" section.
    const Overrides ov = take_overrides(argc, argv);
    const CaseOptions opt = parse_case_options(
        "blade_soil", argc, argv, "",
        "  --blade MODE         rigid, subcycled or deformable (default: the scene's cutting.mode)\n"
        "  --substeps N         blade sub-steps per soil step when subcycled (0: from the steel's dt)\n"
        "  --density-scale S    soil density x S (S >= 1), the added mass reported\n"
        "  --geostatic-t T      the geostatic stage's time limit\n");
    if (opt.checkpoint_every > 0 || !opt.restart.empty())
      throw InputError("blade_soil has no checkpoints yet: its staged run has its own scheduler (docs/design.md \"Checkpoints\")");
    set_threads(opt.threads);
    nlohmann::json j = read_json_file(opt.scene);
    nlohmann::json jc = j.contains("cutting") ? j["cutting"] : nlohmann::json::object();
    j.erase("cutting");
    Scene scene = parse_scene(j, opt.scene);
    nlohmann::json resolved_cutting;
    Cutting cut = read_cutting(Params::root(jc, opt.scene + " (cutting)", &resolved_cutting), scene);
    if (!ov.mode.empty()) cut.mode = ov.mode;
    if (ov.substeps >= 0) cut.substeps = ov.substeps;
    if (ov.density_scale > 0) cut.density_scale = ov.density_scale;
    if (ov.geostatic_t > 0) cut.geo_t_max = cut.geo_quick_t_max = ov.geostatic_t;
    // --t-end counts the cutting stage's time, which starts after the geostatic stage.
    const double t_end = opt.t_end > 0 ? opt.t_end : opt.quick ? std::min(1.0, scene.quick_t_end) : scene.time.t_end;
    if (opt.quick && t_end > 1.0) throw InputError("--quick runs at most 1 s of simulated time");

    // 2. The soil: the particle model, with density scaling (the same weight: rho S, g / S).
    const auto model = scene.models.find(cut.soil_model);
    if (model == scene.models.end()) throw InputError(opt.scene + ": cutting.soil_model names no model of the scene");
    scene.materials.at(model->second.material).rho *= cut.density_scale;
    auto soil = pcmm::build_particles(scene, model->second, opt.level);
    soil->set_gravity(scene.gravity[0] / cut.density_scale, scene.gravity[1] / cut.density_scale);
    scene.materials.at(model->second.material).rho /= cut.density_scale;

    // 3. The geostatic state: gravity with local damping to equilibrium (docs/cases.md D).
    fs::create_directories(opt.out);
    const RunControl::Progress progress = progress_mode();
    const auto wall0 = std::chrono::steady_clock::now();
    RunControl geo = scene.time;
    geo.t_end = opt.quick ? cut.geo_quick_t_max : cut.geo_t_max;
    geo.equilibrium_ratio = cut.geo_ratio;
    geo.progress = progress;
    soil->set_local_damping(cut.geo_damping);
    Scheduler settle;
    settle.add(soil.get());
    const RunResult g = settle.run(geo);
    std::cout << "geostatic: " << g.steps << " steps to t = " << g.t << " s, unbalanced-force ratio "
              << g.equilibrium_ratio << (g.reached_equilibrium ? " (equilibrium)" : " (NOT reached)") << std::endl;
    soil->set_local_damping(scene.local_damping);
    const std::vector<double> x_geo = soil->p.x;

    // 4. The blade: its block alone from the scene, driven on its back face (or everywhere, rigid).
    Scene blade_scene = scene;
    blade_scene.blocks.clear();
    for (const auto& b : scene.blocks)
      if (b.name == cut.blade) blade_scene.blocks.push_back(b);
    if (blade_scene.blocks.empty()) throw InputError(opt.scene + ": cutting.blade names no block of the scene");
    blade_scene.boundaries.clear();
    for (const auto& b : scene.boundaries)
      if (b.where.block == cut.blade) blade_scene.boundaries.push_back(b);
    BlockSolver blade;
    build_blocks(blade_scene, 0, blade);
    std::vector<int> driven = back_face_nodes(blade);
    if (cut.mode == "rigid") {
      driven.resize(blade.num_nodes());
      for (int n = 0; n < blade.num_nodes(); ++n) driven[n] = n;
    }
    for (int c = 0; c < 2; ++c) {
      VelocityFunction f;
      f.kind = VelocityFunction::Kind::constant;
      f.value = cut.velocity[c];
      const int k = blade.add_velocity_function(f);
      for (int n : driven) blade.prescribe_velocity(n, c, k);
    }
    coupling::PointEdgeContacts contact("soil-blade", cut.law, cut.contact_skin);
    contact.add_particles(*soil);
    contact.add_block_edges(blade, 0);
    contact.finalize();
    // The soil's push on the blade: minus the contact forces on the particles (P24).
    auto blade_force = [&contact] {
      std::array<double, 2> f{0, 0};
      for (const auto& c : contact.contacts()) f[0] -= c.fx, f[1] -= c.fy;
      return f;
    };

    // 5. The scheduler: soil, blade (as chosen), contact.
    std::unique_ptr<Solver> pacing, paced_contact;
    Solver* blade_solver = &blade;
    Solver* contact_solver = &contact;
    if (cut.mode == "rigid") {
      pacing = std::make_unique<RigidBlocks>(blade);
    } else if (cut.mode == "subcycled") {
      if (cut.substeps == 0) {
        const double outer = ContactsBesidePacedBlade(contact, *soil, blade, false).stable_dt().dt;
        cut.substeps = std::max(1, static_cast<int>(std::ceil(outer / blade.stable_dt().dt)));
      }
      pacing = std::make_unique<SubcycledBlocks>(blade, cut.substeps);
    }
    if (pacing) {
      blade_solver = pacing.get();
      paced_contact = std::make_unique<ContactsBesidePacedBlade>(contact, *soil, blade, cut.mode == "rigid");
      contact_solver = paced_contact.get();
    }
    Scheduler sched;
    sched.add(soil.get());
    sched.add(blade_solver);
    sched.add(contact_solver);

    nlohmann::json resolved = scene.resolved;
    resolved["cutting"] = resolved_cutting;
    resolved["cutting"]["mode"] = cut.mode;
    resolved["cutting"]["substeps"] = cut.substeps;
    resolved["cutting"]["density_scale"] = cut.density_scale;
    resolved["run"] = {{"t_end", t_end}, {"quick", opt.quick}, {"threads", set_threads(0)}};
    std::cout << "scene '" << scene.name << "' (" << opt.scene << "): " << soil->size() << " soil particles, blade "
              << blade.num_nodes() << " nodes, " << blade.num_elements() << " elements (" << cut.mode
              << "); t_end " << t_end << " s; the resolved scene is in " << opt.out << "/scene_resolved.json\n";
    std::ofstream(opt.out + "/scene_resolved.json") << resolved.dump(2) << "\n";

    // 6. Monitors (nearest particles, as ParticleMonitors does) and frames.
    std::vector<int> probe;
    std::vector<std::string> probe_name;
    for (const auto& p : scene.points) {
      probe.push_back(pcmm::nearest_particle(*soil, p.at[0], p.at[1]));
      probe_name.push_back(p.name);
    }
    std::ofstream csv(opt.out + "/monitors.csv");
    csv.precision(10);
    csv << "t,step,dt,elements";
    for (const auto& n : probe_name) csv << "," << n << ".uy," << n << ".p";
    csv << ",blade.fx,blade.fy,contacts,soil.kinetic,soil.strain,kinetic,strain,plastic,damping,contact,external_work,"
           "balance_error\n";
    double ratio_max = 0, ratio_sum = 0, p1_peak = -1e300, p1_peak_t = 0, p4_min = 1e300, p4_min_t = 0;
    int ratio_n = 0, max_contacts = 0;
    auto sample = [&](double t, long step, double dt) {
      EnergyLedger soil_e;
      soil->add_energy(soil_e);
      const EnergyLedger l = sched.ledger();
      csv << t << "," << step << "," << dt << "," << soil->elements().size();
      for (std::size_t k = 0; k < probe.size(); ++k) {
        const int i = probe[k];
        const double uy = soil->p.x[2 * i + 1] - x_geo[2 * i + 1], p = pcmm::particle_value(*soil, i, "p");
        csv << "," << uy << "," << p;
        if (probe_name[k] == "P1" && uy > p1_peak) p1_peak = uy, p1_peak_t = t;
        if (probe_name[k] == "P4" && p < p4_min) p4_min = p, p4_min_t = t;
      }
      const auto fb = blade_force();
      const int active = static_cast<int>(contact.contacts().size());
      csv << "," << fb[0] << "," << fb[1] << "," << active << ","
          << soil_e.kinetic << "," << soil_e.strain << "," << l.kinetic << "," << l.strain << "," << l.plastic << ","
          << l.damping << "," << l.contact << "," << l.external_work << "," << l.balance_error << "\n";
      max_contacts = std::max(max_contacts, active);
      if (soil_e.strain > 0 && t > 0) {
        const double r = soil_e.kinetic / soil_e.strain;
        ratio_max = std::max(ratio_max, r), ratio_sum += r, ++ratio_n;
      }
    };
    PvdSeries pvd(opt.out + "/blade_soil.pvd");
    int frame = 0;
    auto write_frame = [&](double t) {
      char pf[64], bf[64];
      std::snprintf(pf, sizeof pf, "particles_%05d.vtu", frame);
      std::snprintf(bf, sizeof bf, "blade_%05d.vtu", frame++);
      pcmm::write_particle_frame(opt.out + "/" + pf, *soil);
      write_block_frame(opt.out + "/" + bf, blade);
      pvd.add(t, pf, 0);
      pvd.add(t, bf, 1);
      pvd.write();
    };
    const double sample_dt = t_end / scene.monitor_samples, frame_dt = scene.frames > 0 ? t_end / scene.frames : 0;
    double next_sample = sample_dt, next_frame = frame_dt;
    sample(0, 0, 0);
    if (scene.frames > 0) write_frame(0);
    sched.add_observer([&](const StepInfo& s, const RunResult&) {
      const bool last = s.t >= t_end * (1 - 1e-12);
      if (s.t >= next_sample * (1 - 1e-12) || last) {
        sample(s.t, s.step, s.dt);
        csv.flush();  // a long run can be followed as it goes
        while (next_sample <= s.t * (1 + 1e-12)) next_sample += sample_dt;
      }
      if (scene.frames > 0 && (s.t >= next_frame * (1 - 1e-12) || last)) {
        write_frame(s.t);
        while (next_frame <= s.t * (1 + 1e-12)) next_frame += frame_dt;
      }
    });

    // 7. Cutting.
    RunControl rc = scene.time;
    rc.t_end = t_end;
    rc.equilibrium_ratio = 0;
    rc.progress = progress;
    const auto t0 = std::chrono::steady_clock::now();
    const RunResult r = sched.run(rc);
    const auto t1 = std::chrono::steady_clock::now();
    csv.close();
    const double wall = std::chrono::duration<double>(t1 - t0).count();
    const double wall_all = std::chrono::duration<double>(t1 - wall0).count();

    // 8. summary.json.
    const EnergyLedger l = sched.ledger();
    const double mass = soil_mass(*soil);
    nlohmann::json sum = {
        {"case", "blade_soil"}, {"scene", scene.name}, {"model", cut.soil_model}, {"level", opt.level},
        {"quick", opt.quick}, {"threads", set_threads(0)}, {"blade_mode", cut.mode}, {"substeps", cut.substeps},
        {"density_scale", cut.density_scale}, {"wall_s", wall}, {"wall_with_geostatic_s", wall_all},
        {"steps", r.steps}, {"t_end", r.t}, {"dt", r.dt}, {"dt_limited_by", r.dt_limited_by},
        {"dt_by_solver", dt_summary(r)}, {"dt_estimates", r.dt_estimates}, {"dt_expired", r.dt_expired},
        {"geostatic", {{"steps", g.steps}, {"t", g.t}, {"equilibrium_ratio", g.equilibrium_ratio},
                       {"reached", g.reached_equilibrium}}},
        {"nodes", blade.num_nodes()}, {"particles", soil->size()},
        {"elements", blade.num_elements() + soil->elements().size()}, {"contacts", max_contacts},
        {"gather", gather_summary({soil.get()})},
        {"energy", {{"kinetic", l.kinetic}, {"strain", l.strain}, {"plastic", l.plastic}, {"damping", l.damping},
                    {"boundary", l.boundary}, {"contact", l.contact}, {"external_work", l.external_work},
                    {"balance_error", l.balance_error}}},
        {"errors", nlohmann::json::object()},
        {"values", {{"soil_mass_kg", mass}, {"added_mass_kg", mass * (1 - 1 / cut.density_scale)},
                    {"kinetic_strain_ratio_max", ratio_max},
                    {"kinetic_strain_ratio_mean", ratio_n ? ratio_sum / ratio_n : 0.0},
                    {"P1_peak_uy_m", p1_peak}, {"P1_peak_t_s", p1_peak_t},
                    {"P4_min_p_mpa", p4_min / 1e6}, {"P4_min_t_s", p4_min_t},
                    {"blade_fx_end", blade_force()[0]}, {"blade_fy_end", blade_force()[1]},
                    {"blade_x_end", blade.x[0] - blade.x0[0]}}}};
    std::ofstream(opt.out + "/summary.json") << sum.dump(2) << "\n";
    std::cout << "done: " << r.steps << " steps to t = " << r.t << " s in " << wall << " s (dt " << r.dt
              << " s, limited by " << r.dt_limited_by << "); energy balance error " << l.balance_error << "\n"
              << "  values = " << sum["values"].dump() << "\n";
    if (opt.plot) {
      const std::string cmd = "/usr/bin/python3 '" + data_dir() + "/scripts/plot_blade_soil.py' '" + opt.out + "'";
      if (fs::exists(data_dir() + "/scripts/plot_blade_soil.py") && std::system(cmd.c_str()) != 0)
        std::cerr << "warning: the plot failed (" << cmd << ")\n";
    }
    std::cout << "output in " << fs::absolute(opt.out).string() << "\n";
  });
}
