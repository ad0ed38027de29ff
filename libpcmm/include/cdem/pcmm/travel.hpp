#pragma once
// Displacement margins: the exact skip of tests whose answer cannot have changed.
//
// The contact lists and the element conditions are functions of the positions. When a test is
// evaluated, its slack is the largest displacement u such that, if every particle it reads moves
// by at most u, its answer is certainly the same; afterwards, while no particle it reads can have
// moved that far, the test need not be evaluated again (the answer, and every bit of what is
// computed from it, is what evaluating it would give).
//
// Patches. The bound on how far a test's particles have moved is the clock of the patch its host
// belongs to. A patch is a square of the packing, kPatchDiameters mean particle diameters wide (about
// 256 particles of a dense packing), cut from the positions of the moment; its halo is the set of
// patches that hold a candidate of one of its particles (contacts.hpp). Each step, each patch's clock
// advances by the largest displacement of any particle in its halo, so that for every particle p
// that a test of a host in patch T reads (the host, and its candidates),
//   |x_p(now) - x_p(then)| <= clock_T(now) - clock_T(then)   (triangle inequality).
// A test of an element reads its host and its two neighbours, which touch the host while the
// element holds, so they are candidates of the host at every step of its margin. A patch whose
// particles are all still moves nothing on its clock: far from a flow, margins last.
// A patch keeps its particles while they flow, so its halo grows as they spread; when the halos
// have grown to kRecut times their size at the last cut, the patches are cut again from the
// positions of the moment. The clocks are only comparable within one layout of the patches: when
// the patches are cut again (layout() changes), every margin taken before is dropped. The halos
// change with the candidate lists, and every contact margin is dropped with those already; the
// elements' margins need not be (their neighbours are candidates under any list, as above).
//
// Order within a step: a motion is advanced on the halos of the candidate lists it took place
// under, so advance() comes before a candidate rebuild and set_halos() after it.
//
// Rounding. A clock is a sum of rounded terms, each slack is computed in floating point, and
// the tests themselves round near their thresholds: each slack is therefore taken 1e-6 smaller
// (relative) than computed, and a slack below 1e-12 of the lengths involved is no slack at all.
#include <vector>

namespace cdem::pcmm {

class CandidateList;

inline constexpr double kPatchDiameters = 16;
inline constexpr double kRecut = 2;

class Travel {
 public:
  // Cuts the particles (positions x, 2 per particle, and radii) into patches; every clock restarts
  // at 0 in a new layout.
  void set_patches(const std::vector<double>& x, const std::vector<double>& radius);
  // The halos from the candidate lists (after each build); cuts the patches again first when the
  // halos have grown kRecut times.
  void set_halos(const CandidateList& cand, const std::vector<double>& x, const std::vector<double>& radius);
  // After a motion: advances every patch's clock by the largest displacement in its halo since
  // the last call (the first call only records the positions).
  void advance(const std::vector<double>& x);

  int num_patches() const { return static_cast<int>(clock_.size()); }
  const int* patch_index() const { return patch_of_.data(); }  // per particle: its patch
  const double* clocks() const { return clock_.data(); }
  // How far the patch's clock advanced in the last step.
  double step(int patch) const { return step_[patch]; }
  // The particles of patch t: order()[patch_start(t) .. patch_start(t + 1)), in increasing index.
  const std::vector<int>& order() const { return order_; }
  int patch_start(int t) const { return start_[t]; }
  long layout() const { return layout_; }
  // The checkpoint's fields (checkpoint.hpp): the patches, their halos and clocks.
  template <class A, class S> static void fields(A& a, S& s) {
    a("order", s.order_), a("start", s.start_), a("patch_of", s.patch_of_), a("halo_start", s.halo_start_);
    a("halo", s.halo_), a("clock", s.clock_), a("step", s.step_), a("moved", s.moved_), a("last", s.last_);
    a("layout", s.layout_), a("halo_at_layout", s.halo_at_layout_);
  }

 private:
  std::vector<int> order_, start_, patch_of_, halo_start_, halo_;
  std::vector<double> clock_, step_, moved_, last_;
  long layout_ = 0, halo_at_layout_ = 0;
};

// A test evaluated when its clock was `at`, with slack `slack`, still holds its answer now.
inline bool within_slack(double clock, double at, double slack) { return clock - at < slack; }
// The slack a computed margin m (a displacement) gives, with the rounding allowance above; `scale`
// is the size of the lengths the test compares.
inline double safe_slack(double m, double scale) { return m > 1e-12 * scale ? m * (1 - 1e-6) : -1.0; }

}  // namespace cdem::pcmm
