#pragma once
// Displacement margins: the exact skip of tests whose answer cannot have changed.
//
// The contact lists and the element conditions are functions of the positions. When a test is
// evaluated, its slack is the largest displacement u such that, if every particle it reads moves
// by at most u, its answer is certainly the same; afterwards, while no particle can have moved
// that far, the test need not be evaluated again (the answer, and every bit of what is computed
// from it, is what evaluating it would give). The bound on how far any particle has moved is the
// travel: the sum over steps of the largest displacement of any particle in that step, so that
// |x_i(now) - x_i(then)| <= travel(now) - travel(then) for every particle (triangle inequality).
//
// Rounding. The travel is a sum of rounded terms, each slack is computed in floating point, and
// the tests themselves round near their thresholds: each slack is therefore taken 1e-6 smaller
// (relative) than computed, and a slack below 1e-12 of the lengths involved is no slack at all.
#include <vector>

namespace cdem::pcmm {

class Travel {
 public:
  // After a motion: adds the largest displacement of any particle since the last call.
  void advance(const std::vector<double>& x);
  double total() const { return total_; }

 private:
  std::vector<double> last_;
  double total_ = 0;
};

// A test evaluated when the travel was `at`, with slack `slack`, still holds its answer now.
inline bool within_slack(double travel, double at, double slack) { return travel - at < slack; }

// The slack a computed margin m (a displacement) gives, with the rounding allowance above; `scale`
// is the size of the lengths the test compares.
inline double safe_slack(double m, double scale) { return m > 1e-12 * scale ? m * (1 - 1e-6) : -1.0; }

}  // namespace cdem::pcmm
