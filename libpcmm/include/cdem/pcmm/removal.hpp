#pragma once
// Particles that leave the scene's domain (docs/scenes.md "domain"): a particle whose centre lies
// outside the domain's box at the start of a step is removed. It is frozen, not deleted, so that
// no index changes (the contact rows, elements, force groups and the gather's order all name
// particles by index): it has no candidates and is no one's candidate (contacts.hpp), hence no
// contacts, no elements and no forces; gravity skips it; its velocity and stress are set to zero,
// so it does not move and adds nothing to the kinetic energy or the stable step. The kinetic
// energy it carried out is booked once, as energy that left through the boundary; the strain
// energy of its elements leaves with them, in the ledger's topology term (docs/method.md 12). A particle with a driven degree of freedom follows its drive and is never
// removed.
#include <array>
#include <limits>
#include <vector>

#include "cdem/fem/motion.hpp"
#include "cdem/pcmm/particles.hpp"

namespace cdem::pcmm {

class Removal {
 public:
  // The domain [x0, y0, x1, y1]; unbounded (nothing removed) until set.
  void set_box(const std::array<double, 4>& box);
  const std::array<double, 4>& box() const { return box_; }
  // Removes the free particles whose centre lies outside the box at the start of step `step`.
  // Returns how many were removed now. Serial in index order: the same on any thread count.
  int remove_outside(ParticleSet& p, const PointDofs& dofs, long step);
  // One flag per particle (1: removed), or null while none is: the candidate list's mask.
  const char* mask() const { return count_ > 0 ? removed_.data() : nullptr; }
  bool removed(int i) const { return count_ > 0 && removed_[i]; }
  // The step at which particle i was removed, or -1.
  long removed_at(int i) const { return count_ > 0 ? at_[i] : -1; }
  long count() const { return count_; }
  // The kinetic energy the removed particles carried out of the domain.
  double energy() const { return energy_; }

  template <class A, class S> static void fields(A& a, S& s) {
    a("flags", s.removed_), a("at", s.at_), a("count", s.count_), a("energy", s.energy_);
  }

 private:
  std::array<double, 4> box_ = {-std::numeric_limits<double>::infinity(), -std::numeric_limits<double>::infinity(),
                                std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity()};
  std::vector<char> removed_;  // per particle, sized at the first removal
  std::vector<long> at_;
  long count_ = 0;
  double energy_ = 0;
};

}  // namespace cdem::pcmm
