#include "cdem/coupling/paced_block.hpp"

#include <algorithm>
#include <cmath>
#include <map>

#include "cdem/fem/block_pacing.hpp"
#include "cdem/fem/errors.hpp"
#include "cdem/fem/monitors.hpp"

namespace cdem::coupling {

std::vector<int> trailing_face_nodes(const BlockSolver& b, const double velocity[2]) {
  const double speed = std::hypot(velocity[0], velocity[1]);
  if (!(speed > 0)) throw InputError(b.name() + ": a trailing face needs a velocity other than 0");
  std::map<std::pair<int, int>, int> count;  // an edge of one triangle only is on the boundary
  for (const auto& t : b.tri)
    for (int k = 0; k < 3; ++k) ++count[{std::min(t[k], t[(k + 1) % 3]), std::max(t[k], t[(k + 1) % 3])}];
  std::vector<char> on(b.num_nodes(), 0);
  for (const auto& t : b.tri)
    for (int k = 0; k < 3; ++k) {
      const int i = t[k], j = t[(k + 1) % 3];
      const double dx = b.x0[2 * j] - b.x0[2 * i], dy = b.x0[2 * j + 1] - b.x0[2 * i + 1], len = std::hypot(dx, dy);
      // Counter-clockwise triangles: the outward normal of edge i -> j is (dy, -dx) / len.
      const double against = -(dy / len) * (velocity[0] / speed) - (-dx / len) * (velocity[1] / speed);
      if (count[{std::min(i, j), std::max(i, j)}] == 1 && against > 0.5) on[i] = on[j] = 1;
    }
  std::vector<int> nodes;
  for (int n = 0; n < b.num_nodes(); ++n)
    if (on[n]) nodes.push_back(n);
  return nodes;
}

void drive_nodes(BlockSolver& b, const std::vector<int>& nodes, const double velocity[2]) {
  for (int c = 0; c < 2; ++c) {
    VelocityFunction f;
    f.kind = VelocityFunction::Kind::constant;
    f.value = velocity[c];
    const int k = b.add_velocity_function(f);
    for (int n : nodes) b.prescribe_velocity(n, c, k);
  }
}

ContactsBesidePacedBlock::ContactsBesidePacedBlock(PointEdgeContacts& c, const pcmm::ParticleSolver& particles,
                                                   const BlockSolver& block, bool rigid)
    : c_(c), particles_(particles) {
  double mp = 1e300, inv_mn = 0;
  for (double m : particles.p.mass) mp = std::min(mp, m);
  if (!rigid)
    for (double m : block.mass) inv_mn = std::max(inv_mn, 1 / m);
  w2_ = std::max(c.law().kn, c.law().ks) * (1 / mp + inv_mn);
}

DtEstimate ContactsBesidePacedBlock::stable_dt() const {
  const double dt = particles_.stable_dt().dt;
  return {2 / std::sqrt(w2_ + 4 / (dt * dt)), c_.name() + " springs on the soil side, with the soil's elements"};
}

PacedBlockSpec read_paced_block(Params& p, const Material& softer) {
  PacedBlockSpec b;
  b.block = p.text("blade", "blade");
  const auto v = p.numbers("velocity", {0.1, 0.0});
  if (v.size() != 2) p.fail("velocity", "must hold 2 numbers");
  b.velocity[0] = v[0], b.velocity[1] = v[1];
  b.mode = p.choice("mode", "rigid", {"deformable", "subcycled", "rigid"});
  b.substeps = p.integer("substeps", 0, Range::closed(0, 1e6));
  Params k = p.object("contact");
  b.law = default_contact_law(softer);
  b.law.kn = k.number("kn", b.law.kn, Range::positive());
  b.law.ks = k.number("ks", b.law.ks, Range::non_negative());
  b.law.cohesion = k.number("C", 0.0, Range::non_negative());
  b.law.tension = k.number("T", 0.0, Range::non_negative());
  b.law.phi_deg = k.number("phi", softer.phi_deg, Range::half_open(0, 90));
  b.skin = k.number("skin", 0.005, Range::positive());
  k.finish();
  return b;
}

PacedBlock pace_block(BlockSolver& blocks, pcmm::ParticleSolver& particles, const PacedBlockSpec& spec,
                      const std::string& name) {
  const int k = block_index(blocks, spec.block);
  const Block& b = blocks.blocks().at(k);
  std::vector<int> driven;
  if (spec.mode == "rigid")
    for (int n = b.node_begin; n < b.node_end; ++n) driven.push_back(n);
  else
    for (int n : trailing_face_nodes(blocks, spec.velocity))
      if (n >= b.node_begin && n < b.node_end) driven.push_back(n);
  drive_nodes(blocks, driven, spec.velocity);
  PacedBlock p;
  p.contacts = std::make_unique<PointEdgeContacts>(name, spec.law, spec.skin);
  p.contacts->add_particles(particles);
  p.contacts->add_block_edges(blocks, k);
  p.contacts->finalize();
  p.substeps = spec.substeps;
  if (spec.mode == "deformable") return p;
  if (spec.mode == "rigid") {
    p.block = std::make_unique<RigidBlocks>(blocks);
  } else {
    if (p.substeps == 0) {
      const double outer = ContactsBesidePacedBlock(*p.contacts, particles, blocks, false).stable_dt().dt;
      p.substeps = std::max(1, static_cast<int>(std::ceil(outer / blocks.stable_dt().dt)));
    }
    p.block = std::make_unique<SubcycledBlocks>(blocks, p.substeps);
  }
  p.contact_solver = std::make_unique<ContactsBesidePacedBlock>(*p.contacts, particles, blocks, spec.mode == "rigid");
  return p;
}

}  // namespace cdem::coupling
