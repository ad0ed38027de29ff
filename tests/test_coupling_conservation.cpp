// Conservation and closed-form checks of the coupling (issue 4, item 4): linear momentum to
// round-off through particle-edge and vertex-edge impacts, energy through a frictionless elastic
// impact, a block sliding (or sticking) on an inclined block, and thread-count independence.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <map>

#include "cdem/coupling/point_edge_contacts.hpp"
#include "cdem/fem/parallel.hpp"
#include "cdem/fem/scheduler.hpp"
#include "test_coupling_support.hpp"

using namespace cdem;
using namespace cdem::coupling;
using test::totals;

namespace {

// A 4 x 4 particle cluster (cross lattice, r = 5 mm) falling on a free elastic block, at (vx, vy); contacts with
// friction angle phi. Both bodies are free and there is no gravity: every force on the system is
// internal, so its momentum must not change.
struct ClusterOnBlock {
  BlockSolver blocks;
  std::unique_ptr<pcmm::ParticleSolver> cluster;
  std::unique_ptr<PointEdgeContacts> contacts;
  Scheduler sch;
  ClusterOnBlock(double vx, double vy, double phi) {
    blocks.add_block("block", rectangle_mesh(0, 0, 0.2, 0.05, 8, 2, MeshPattern::alternating),
                     test::elastic(2000, 1e8, 0.25));
    blocks.finalize();
    const Material soft = test::elastic(1000, 2e7, 0.3);
    cluster = test::cluster(soft, 0.07, 0.0552, 4, 4, 0.005, vx, vy);
    contacts = std::make_unique<PointEdgeContacts>("cluster-block", default_contact_law(soft, 0, 0, phi), 0.0025);
    contacts->add_particles(*cluster);
    contacts->add_block_edges(blocks, 0);
    contacts->finalize();
    sch.add(&blocks), sch.add(cluster.get()), sch.add(contacts.get());
  }
};

// A small square block (5 cm, one cell), tilted by 10 degrees, falling corner first on a free
// block (20 x 5 cm): block-block contact both ways (each block's vertices against the other's
// edges).
struct BlockOnBlock {
  BlockSolver blocks;
  std::unique_ptr<PointEdgeContacts> contacts;
  Scheduler sch;
  BlockOnBlock(double vx, double vy, double phi) {
    const Material rock = test::elastic(2400, 1e8, 0.25);  // soft: the impact lasts several steps
    blocks.add_block("base", rectangle_mesh(0, 0, 0.2, 0.05, 4, 1, MeshPattern::regular), rock);
    TriMesh top = test::rotated(rectangle_mesh(0, 0, 0.05, 0.05, 1, 1, MeshPattern::regular), 10);
    for (int n = 0; n < top.num_nodes(); ++n) top.xy[2 * n] += 0.08, top.xy[2 * n + 1] += 0.0502;
    blocks.add_block("top", top, rock);
    blocks.finalize();
    for (int n = blocks.blocks()[1].node_begin; n < blocks.blocks()[1].node_end; ++n)
      blocks.v[2 * n] = vx, blocks.v[2 * n + 1] = vy;
    contacts = std::make_unique<PointEdgeContacts>("blocks", default_contact_law(rock, 0, 0, phi), 0.002);
    for (int b = 0; b < 2; ++b) contacts->add_block_vertices(blocks, b), contacts->add_block_edges(blocks, b);
    contacts->finalize();
    sch.add(&blocks), sch.add(contacts.get());
  }
};

// What a run of `steps` steps did to momentum and angular momentum (about the origin).
struct Drift {
  double momentum = 0;     // the largest |p - p0|, relative to sum m |v| at the start
  double L = 0;            // the largest |L - L0|, relative to sum m |x| |v| at the start
  double L_unexplained = 0;  // the largest |L - L0 - friction's torque impulse|, relative likewise
  double L_friction = 0;   // the friction's lever-arm torque impulse, sum over steps of dt sum |d n x F|
  double L_bound = 0;      // its Coulomb bound, sum over steps of dt sum d tan(phi) |F_n| (relative)
};

// Angular momentum. Every force but the contacts' is an element's (symmetric stress: no net
// torque), and a contact puts F on its point at x_p and -w_i F, -w_j F on the edge's nodes, whose
// weighted place is the projection q = x_p - d n (or the vertex, x_p - d n too): its net torque is
// d n x F, which a frictionless spring (F along n) makes 0. With friction the tangential force's
// lever arm d is lost: the particles carry no rotation, and a block vertex has no contact
// radius. Central differences change sum m x(n) x v(n+1/2), which is what the observer sees as
// sum m x(n+1) x v(n+1/2), by exactly dt sum x(n) x F(n); so L - L0 must equal the sum over steps
// of dt sum over contacts of d n x F (computed at x(n), where the contacts found d) to round-off,
// and that sum is bounded by the Coulomb law, |F_t| <= tan(phi) F_n (C = T = 0 here).
template <class Setup>
Drift momentum_drift(Setup& s, const BlockSolver* b, const pcmm::ParticleSolver* p, long steps, long* contacts_seen,
                     double phi_deg, const char* label) {
  const test::Totals t0 = totals(b, p);
  Drift d;
  double Lscale = 0, L_pred = 0, L_abs = 0, L_bound = 0;
  for (std::size_t i = 0; b && i < b->mass.size(); ++i) Lscale += b->mass[i] * std::hypot(b->x[2 * i], b->x[2 * i + 1]) * std::hypot(b->v[2 * i], b->v[2 * i + 1]);
  for (int i = 0; p && i < p->size(); ++i) Lscale += p->p.mass[i] * std::hypot(p->p.x[2 * i], p->p.x[2 * i + 1]) * std::hypot(p->p.v[2 * i], p->p.v[2 * i + 1]);
  const double tan_phi = std::tan(phi_deg * M_PI / 180);
  *contacts_seen = 0;
  s.sch.add_observer([&](const StepInfo& st, const RunResult&) {
    const test::Totals t = totals(b, p);
    for (const PointEdgeContact& c : s.contacts->contacts()) {
      const double torque = c.d * (c.nx * c.fy - c.ny * c.fx), fn = c.fx * c.nx + c.fy * c.ny;
      L_pred += st.dt * torque, L_abs += st.dt * std::abs(torque), L_bound += st.dt * std::abs(c.d) * tan_phi * std::abs(fn);
    }
    d.momentum = std::max(d.momentum, std::hypot(t.px - t0.px, t.py - t0.py) / t0.m_abs_v);
    d.L = std::max(d.L, std::abs(t.L - t0.L) / Lscale);
    d.L_unexplained = std::max(d.L_unexplained, std::abs(t.L - t0.L - L_pred) / Lscale);
    *contacts_seen += static_cast<long>(s.contacts->contacts().size());
  });
  RunControl rc;
  rc.t_end = 1e9;
  rc.max_steps = steps;
  rc.energy_guard = 0;  // the ledger's particle strain energy swings by several percent (see below)
  s.sch.run(rc);
  d.L_friction = L_abs / Lscale, d.L_bound = L_bound / Lscale;
  std::printf("  %s: momentum drift %.3g (relative to sum m|v|), angular momentum drift %.3g, unexplained %.3g, "
              "friction's torque impulse %.3g, its Coulomb bound %.3g (relative to sum m|x||v|)\n",
              label, d.momentum, d.L, d.L_unexplained, d.L_friction, d.L_bound);
  return d;
}

}  // namespace

TEST(CouplingConservation, ParticleEdgeImpactConservesMomentum) {
  // Linear momentum is conserved to round-off (<= 1e-12 of sum m|v|) over 1500 steps of an
  // oblique impact, frictionless and with friction: the contact forces come in exact pairs (P23,
  // P24), and nothing else acts. Angular momentum (momentum_drift): frictionless, to round-off;
  // with friction, L - L0 is the friction's lever-arm torque impulse to round-off, and that is
  // within its Coulomb bound (a particle's lever arm is d, about its radius: 2% of the scale).
  for (double phi : {0.0, 30.0}) {
    ClusterOnBlock s(0.6, -1.0, phi);
    long seen = 0;
    const Drift d = momentum_drift(s, &s.blocks, s.cluster.get(), 1500, &seen, phi, phi > 0 ? "particle-edge, phi 30" : "particle-edge, phi 0");
    EXPECT_LE(d.momentum, 1e-12) << "phi " << phi;
    EXPECT_LE(d.L_unexplained, 1e-12) << "phi " << phi;
    if (phi == 0) EXPECT_LE(d.L, 1e-12);
    else EXPECT_GT(d.L, 1e-3);  // friction did take torque: the check above saw it
    EXPECT_LE(d.L_friction, d.L_bound * (1 + 1e-9) + 1e-15) << "phi " << phi;  // + round-off at phi 0
    EXPECT_GT(seen, 20) << "the cluster did hit the block";
  }
}

TEST(CouplingConservation, VertexEdgeImpactConservesMomentum) {
  // As above, between blocks: a vertex has no radius, so friction's lever arm is only the
  // spring's overlap d (measured: 8e-5 of the scale lost with friction).
  for (double phi : {0.0, 30.0}) {
    BlockOnBlock s(0.5, -1.0, phi);
    long seen = 0;
    const Drift d = momentum_drift(s, &s.blocks, nullptr, 1500, &seen, phi, phi > 0 ? "vertex-edge, phi 30" : "vertex-edge, phi 0");
    EXPECT_LE(d.momentum, 1e-12) << "phi " << phi;
    EXPECT_LE(d.L_unexplained, 1e-12) << "phi " << phi;
    if (phi == 0) {
      EXPECT_LE(d.L, 1e-12);
    }
    EXPECT_LE(d.L_friction, d.L_bound * (1 + 1e-9) + 1e-15) << "phi " << phi;  // + round-off at phi 0
    EXPECT_GT(seen, 5) << "the blocks did touch";  // a corner impact: a few steps, then it rolls off
  }
}

TEST(CouplingConservation, FrictionlessElasticImpactConservesEnergy) {
  // The cluster falls at 1 m/s on the free block and bounces off, at the scenes' default step
  // (0.8 x the stable one). The energy that central differences conserve for springs and
  // elements is, at step n, the strain energy of the stresses sigma(n) (blocks, and the particles'
  // elements, test_coupling_support.hpp), what the contact springs hold, and the kinetic energy
  // 1/2 m v(n - 1/2) . v(n + 1/2): the half-step kinetic energy alone swings by tens of percent in
  // the fastest modes. That quantity is conserved exactly by a linear system at a constant step;
  // what breaks it here, step by step:
  // - a contact's onset and release within a step (point_edge_contacts.cpp, contact_forces): a
  //   spring's first increment counts the whole last step's approach, part of it made before
  //   touching, so it can start holding energy nothing paid for, at most its first-step energy
  //   F_n^2 / (2 K_n); and it lets go still loaded, losing what it held at its last step. Both
  //   are computed below from the springs themselves, at the steps where a contact is made or lost;
  // - the elements' and springs' geometric nonlinearity, and this measure's own lag: the particle
  //   elements' areas are read at x(n+1) against stresses of x(n), an error of their strain
  //   energy (up to 0.54 E0 at the impact's peak) times the strain of one step, v dt / (2r) =
  //   1 m/s x 2.46e-5 s / 1 cm = 2.5e-3: 1.4e-3 E0 per step at most, and it does not accumulate;
  // - a change of the step: the conserved quantity depends on dt (by (omega dt)^2 / 4 of each
  //   mode's energy), so each recomputation of the stable step (time.dt_every, 10) moves it. The
  //   springs enter and leave the stable step as contacts come and go: at 0.8 the error in all is
  //   2.1% with dt_every 10, 3.6% with dt_every 1, 0.64% with the step held. That is the time
  //   integration's, not the coupling's, so this test holds the first step (dt_every beyond the run).
  // The bounds: at a step with no contact made or lost, |dE| <= 1.4e-3 E0 (measured 4.1e-4 E0); at a
  // step with one, |dE| <= their energies + 1.4e-3 E0; in all, |E - E0| <= the sum of those
  // energies over the run (measured 0.64% against 24.7%: the onsets' and releases' errors are
  // each at most their energy and of either sign).
  ClusterOnBlock s(0.0, -1.0, 0.0);
  const double e0 = s.blocks.kinetic_energy() + s.cluster->kinetic_energy();
  auto velocities = [&] {
    std::vector<double> v = s.blocks.v;
    v.insert(v.end(), s.cluster->p.v.begin(), s.cluster->p.v.end());
    return v;
  };
  std::vector<double> m = s.blocks.mass;
  m.insert(m.end(), s.cluster->p.mass.begin(), s.cluster->p.mass.end());
  std::vector<double> v_prev = velocities();
  double worst = 0, over = -1, events_energy = 0, e_last = e0, quiet = 0, eventful = -1, dt = 0;
  long touching = 0, events = 0;
  const double kn = s.contacts->law().kn;
  std::map<std::pair<int, int>, double> live;  // (point, edge) -> F_n at the last step
  s.sch.add_observer([&](const StepInfo& st, const RunResult&) {
    dt = st.dt;
    const std::vector<double> v = velocities();
    double ke = 0;
    for (std::size_t i = 0; i < m.size(); ++i) ke += 0.5 * m[i] * (v_prev[2 * i] * v[2 * i] + v_prev[2 * i + 1] * v[2 * i + 1]);
    v_prev = v;
    std::map<std::pair<int, int>, double> now;
    double step_energy = 0;
    int step_events = 0;
    for (const PointEdgeContact& c : s.contacts->contacts()) {
      const auto key = std::make_pair(c.point, c.edge);
      if (!live.count(key)) step_energy += c.spring.fn * c.spring.fn / (2 * kn), ++step_events;  // made this step
      now[key] = c.spring.fn;
    }
    for (const auto& [key, fn] : live)
      if (!now.count(key)) step_energy += fn * fn / (2 * kn), ++step_events;  // let go this step, holding fn
    live = std::move(now);
    events_energy += step_energy, events += step_events;
    const double e = ke + s.blocks.strain_energy() + test::element_strain_energy(*s.cluster) + s.contacts->stored_energy();
    if (step_events == 0) quiet = std::max(quiet, std::abs(e - e_last) / e0);
    else eventful = std::max(eventful, (std::abs(e - e_last) - step_energy) / e0);
    e_last = e;
    worst = std::max(worst, std::abs(e - e0) / e0);
    over = std::max(over, (std::abs(e - e0) - events_energy) / e0);
    touching += !s.contacts->contacts().empty();
  });
  RunControl rc;
  rc.t_end = 1e9;
  rc.max_steps = 3000;
  rc.dt_every = 1000000;  // the first step held (see above); the safety is the default, 0.8
  rc.energy_guard = 0;  // the ledger's particle estimate swings by several percent; this test measures its own
  s.sch.run(rc);
  std::printf("  energy: largest |E - E0| / E0 = %.3g over the impact (%ld steps in contact), %ld contacts made or "
              "lost holding %.3g E0; largest step change without one %.3g E0, with one beyond their energy %.3g E0; dt %.3g s\n",
              worst, touching, events, events_energy / e0, quiet, eventful, dt);
  EXPECT_GT(touching, 10);
  EXPECT_GT(events, 0);
  EXPECT_LT(quiet, 1.4e-3);
  EXPECT_LT(eventful, 1.4e-3);
  EXPECT_LE(over, 0.0);
  // It did bounce: the cluster moves up at the end (momentum went into the block as well).
  EXPECT_GT(s.cluster->momentum()[1], 0.0);
}

namespace {

// A 10 cm square block resting on a fixed 60 x 10 cm block, both tilted by theta. First it is
// settled with local damping and a friction angle that holds it; then, undamped, it is released
// with friction angle phi. Returns the block's acceleration down the slope, fitted by least squares
// to s(t) = s0 + v0 t + a t^2 / 2 over the release.
double slide_acceleration(double theta, double phi, double t_release, double* travel) {
  const Material rock = test::elastic(2400, 3e9, 0.25);
  BlockSolver b;
  b.add_block("incline", test::rotated(rectangle_mesh(0, 0, 0.6, 0.1, 6, 1, MeshPattern::regular), theta), rock);
  b.add_block("block", test::rotated(rectangle_mesh(0.05, 0.1, 0.1, 0.1, 1, 1, MeshPattern::regular), theta), rock);
  b.finalize();
  for (int n = b.blocks()[0].node_begin; n < b.blocks()[0].node_end; ++n) b.fix(n, 0), b.fix(n, 1);
  b.set_gravity(0, -9.81);
  PointEdgeContacts c("blocks", default_contact_law(rock, 0, 0, 60), 0.002);
  for (int k = 0; k < 2; ++k) c.add_block_vertices(b, k), c.add_block_edges(b, k);
  c.finalize();
  Scheduler sch;
  sch.add(&b), sch.add(&c);
  const Block& blk = b.blocks()[1];
  auto centre = [&] {
    double x = 0, y = 0;
    for (int n = blk.node_begin; n < blk.node_end; ++n) x += b.x[2 * n], y += b.x[2 * n + 1];
    const int k = blk.node_end - blk.node_begin;
    return std::array<double, 2>{x / k, y / k};
  };
  b.set_local_damping(0.8);
  RunControl settle;
  settle.t_end = 0.05;
  sch.run(settle);
  for (double& v : b.v) v = 0;
  b.set_local_damping(0);
  c.law().phi_deg = phi;
  const double th = theta * M_PI / 180, dx = -std::cos(th), dy = -std::sin(th);  // down the slope
  const auto c0 = centre();
  std::vector<double> t, s;
  sch.add_observer([&](const StepInfo& st, const RunResult&) {
    const auto p = centre();
    t.push_back(st.t), s.push_back((p[0] - c0[0]) * dx + (p[1] - c0[1]) * dy);
  });
  RunControl run;
  run.t_end = t_release;
  sch.run(run);
  *travel = s.back();
  // Least squares for s = c0 + c1 t + c2 t^2 (normal equations, 3 x 3).
  double A[3][3] = {}, r[3] = {};
  for (std::size_t k = 0; k < t.size(); ++k) {
    const double f[3] = {1, t[k], t[k] * t[k]};
    for (int i = 0; i < 3; ++i) {
      r[i] += f[i] * s[k];
      for (int j = 0; j < 3; ++j) A[i][j] += f[i] * f[j];
    }
  }
  for (int i = 0; i < 3; ++i)
    for (int k = i + 1; k < 3; ++k) {
      const double q = A[k][i] / A[i][i];
      for (int j = 0; j < 3; ++j) A[k][j] -= q * A[i][j];
      r[k] -= q * r[i];
    }
  const double c2 = r[2] / A[2][2];
  return 2 * c2;
}

}  // namespace

TEST(CouplingConservation, BlockSlidesOnInclineAtCoulombAcceleration) {
  // a = g (sin theta - tan phi cos theta): the closed form of a rigid block on a Coulomb incline;
  // within 2% (the block is elastic and rocks a little on its two corner contacts).
  const double theta = 20, phi = 10;
  double travel = 0;
  const double a = slide_acceleration(theta, phi, 0.15, &travel);
  const double th = theta * M_PI / 180, ref = 9.81 * (std::sin(th) - std::tan(phi * M_PI / 180) * std::cos(th));
  std::printf("  incline: a = %.5g m/s^2, closed form %.5g, travel %.4g m\n", a, ref, travel);
  EXPECT_NEAR(a / ref, 1.0, 0.02);
  EXPECT_GT(travel, 0.01);  // it did slide, across chained edges of the incline (6 cm cells)
}

TEST(CouplingConservation, BlockSticksWhenFrictionHolds) {
  // tan phi > tan theta: the block stays, against the 2 cm it would slide frictionless in 0.1 s.
  // It is released from the state the damped settle left (velocities zeroed), so all it can do
  // without slipping is oscillate about its equilibrium, by no more than the whole elastic give
  // of its load along the slope: the shear springs', m g sin(theta) / K_s with the whole load on
  // one spring (K_s = G per contact, default_contact_law), plus the block's own shear strain over
  // its height, rho g sin(theta) H^2 / G. That is 1.1e-7 m here; measured 4.3e-9 m.
  double travel = 0;
  const double theta = 20 * M_PI / 180, rho = 2400, H = 0.1, G = test::elastic(2400, 3e9, 0.25).G;
  const double give = 2 * rho * H * H * 9.81 * std::sin(theta) / G;  // the two parts are equal
  slide_acceleration(20, 25, 0.1, &travel);
  std::printf("  incline, phi 25: travel %.3g m, elastic give %.3g m\n", travel, give);
  EXPECT_LT(std::abs(travel), give);
}

TEST(CouplingConservation, SameResultOnOneAndTwoThreads) {
  // docs/design.md "Threads": the contact set computes in a fixed order, so the run is bit-identical.
  std::vector<double> x1, x2;
  for (int threads : {1, 2}) {
    set_threads(threads);
    ClusterOnBlock s(0.6, -1.0, 30.0);
    RunControl rc;
    rc.t_end = 1e9;
    rc.max_steps = 600;
    rc.energy_guard = 0;  // as above
    s.sch.run(rc);
    std::vector<double>& x = threads == 1 ? x1 : x2;
    x = s.blocks.x;
    x.insert(x.end(), s.cluster->p.x.begin(), s.cluster->p.x.end());
  }
  set_threads(0);
  EXPECT_EQ(x1, x2);
}

TEST(CouplingConservation, AlignedStackHoldsUnderGravity) {
  // Three 10 cm one-cell blocks stacked exactly (corners coincide) on a floor wall, under gravity
  // and local damping. Each interface must carry the blocks above. Measured before the fix (a
  // block vertex at the corner of the block above kept only that block's side face, whose spring
  // carries no weight): the upper blocks of case F sank 1-2 cm in 0.4 s, about 2.5 mm here in
  // 0.1 s. Now 2.7e-5 m in 0.1 s, still creeping at about 0.2 mm/s (a known defect: the springs'
  // give alone is m g / K_n ~ 1e-7 m), so the bound is the sinking's, not the springs'.
  const Material rock = test::elastic(2400, 3e9, 0.25);
  BlockSolver b;
  for (int k = 0; k < 3; ++k)
    b.add_block("b" + std::to_string(k), rectangle_mesh(0, 0.1 * k, 0.1, 0.1, 1, 1, MeshPattern::regular), rock);
  b.finalize();
  b.set_gravity(0, -9.81);
  b.set_local_damping(0.8);
  PointEdgeContacts blocks("blocks", default_contact_law(rock, 0, 0, 25), 0.005);
  PointEdgeContacts floor("floor", default_contact_law(rock, 0, 0, 25), 0.005);
  Wall w;
  w.name = "floor";
  w.from[0] = -1, w.to[0] = 1;
  floor.add_wall(w);
  for (int k = 0; k < 3; ++k) {
    blocks.add_block_vertices(b, k), blocks.add_block_edges(b, k);
    floor.add_block_vertices(b, k);
  }
  blocks.finalize(), floor.finalize();
  Scheduler sch;
  sch.add(&b), sch.add(&blocks), sch.add(&floor);
  auto settlement = [&] {
    double sink = 0;
    for (int n = 0; n < b.num_nodes(); ++n) sink = std::max(sink, b.x0[2 * n + 1] - b.x[2 * n + 1]);
    return sink;
  };
  RunControl rc;
  rc.t_end = 0.05;
  sch.run(rc);
  const double s1 = settlement();
  sch.run(rc);  // 0.05 s more
  const double s2 = settlement();
  std::printf("  stack: settlement %.3g m after 0.05 s, %.3g m after 0.1 s\n", s1, s2);
  EXPECT_LT(s2, 1e-4);
}
