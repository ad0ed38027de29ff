#pragma once
// Contacts between particles (docs/method.md 2): a static bin grid builds compressed-row candidate
// lists at cutoff + skin, rebuilt only when a particle has moved more than half the skin since
// the last build; every step the exact test d_ij < R_i + R_j + delta is applied to the
// candidates, and each particle's contact list is sorted counter-clockwise by position angle with
// the 30-degree pruning rule (the farther of two neighbours closer than 30 degrees is dropped).
#include <vector>

namespace cdem::pcmm {

class Travel;

// Candidate pairs within max(2R) + delta + skin, as compressed rows: the candidates of particle
// i are index[start[i] .. start[i+1]), every j != i, in increasing j (so lists are symmetric and
// the order never depends on the bin layout or the thread count).
class CandidateList {
 public:
  // (Re)builds from positions x (2 per particle) and radii r; cutoff for a pair is
  // r_i + r_j + delta + skin. Particles flagged in `removed` (removal.hpp; one per particle, or
  // null) have no candidates and are no one's.
  void build(const std::vector<double>& x, const std::vector<double>& r, double delta, double skin,
             const char* removed = nullptr);
  // True when some particle has moved more than skin / 2 since the last build (LAMMPS's rule).
  bool needs_rebuild(const std::vector<double>& x) const;
  const std::vector<int>& start() const { return start_; }
  const std::vector<int>& index() const { return index_; }
  long builds() const { return builds_; }
  // The checkpoint's fields (checkpoint.hpp): the rows and the positions of the last build; the
  // build's scratch is written before it is read.
  template <class A, class S> static void fields(A& a, S& s) {
    a("start", s.start_), a("index", s.index_), a("x_at_build", s.x_at_build_), a("skin", s.skin_);
    a("builds", s.builds_);
  }

 private:
  std::vector<int> start_, index_;
  std::vector<double> x_at_build_;
  // The build's scratch, reused: each particle's cell, the cells' starts, the particles in cell
  // order, and each chunk of particles' rows.
  struct Binned {
    double x, y, r;
    int id;
  };
  std::vector<int> cell_of_, cell_start_;
  std::vector<Binned> binned_;
  std::vector<std::vector<int>> rows_;
  double skin_ = 0;
  long builds_ = 0;
};

// All pairs within r_i + r_j + delta + skin by brute force, in the same layout (the tests'
// reference for CandidateList).
void brute_force_candidates(const std::vector<double>& x, const std::vector<double>& r, double delta,
                            double skin, std::vector<int>& start, std::vector<int>& index);

// The exact contact test (P1).
inline bool touching(const double* x, const double* r, int i, int j, double delta) {
  const double dx = x[2 * j] - x[2 * i], dy = x[2 * j + 1] - x[2 * i + 1], s = r[i] + r[j] + delta;
  return dx * dx + dy * dy < s * s;
}

// Each particle's contact list: the touching candidates sorted counter-clockwise by position
// angle (atan2 from the host, in (-pi, pi]), then pruned: walking the sorted list cyclically,
// wherever two adjacent neighbours are less than 30 degrees apart the one farther from the host
// is removed, and the walk repeats until no adjacent pair is closer than 30 degrees. Lists are
// therefore not symmetric. Ties in angle are broken by index, so the result is deterministic.
struct ContactLists {
  std::vector<int> start, nbr;  // compressed rows, as CandidateList
  template <class A, class S> static void fields(A& a, S& s) { a("start", s.start), a("nbr", s.nbr); }
};
// Which rows changed in the last update_contact_lists, per particle (1: the row differs from the
// one the lists held before, or they held none), and whether any did.
struct ContactChanges {
  std::vector<char> touching, contacts;
  bool any_touching = true, any_contacts = true;
  long hosts_evaluated = 0;  // hosts whose rows were computed (the others were within their margin)
  // update_contact_lists' scratch, reused across calls so that a step allocates nothing: which
  // hosts kept their rows, and the rows in fixed slots with their lengths.
  std::vector<char> skipped;
  std::vector<int> touching_slots, contact_slots, touching_count, contact_count;
  template <class A, class S> static void fields(A& a, S& s) {
    a("touching", s.touching), a("contacts", s.contacts), a("any_touching", s.any_touching);
    a("any_contacts", s.any_contacts), a("hosts_evaluated", s.hosts_evaluated), a("skipped", s.skipped);
    a("touching_slots", s.touching_slots), a("contact_slots", s.contact_slots);
    a("touching_count", s.touching_count), a("contact_count", s.contact_count);
  }
};
// Each host's displacement margin (travel.hpp): its patch's clock when its rows were last computed
// and their slack. Its rows cannot change while no particle has moved by the least of
//  - half the gap between each candidate's distance and its touching cutoff r_i + r_j + delta;
//  - the displacement that could change a decision of the 30-degree pruning: a gap crossing 30
//    degrees, the smallest gap ceasing to be the smallest, the farther neighbour of a pair the
//    nearer. A neighbour at distance d turns by at most asin(2u / d) <= pi u / d when both ends
//    move by u, so a gap changes by at most 2 pi u / d_min;
//  - half the nearest neighbour's distance (where the bound on the turn holds).
// An exact tie in a decision leaves no margin: such a host is evaluated every step.
// A neighbour may cross the list's start at -180 degrees meanwhile: the row kept is then the one
// evaluating would give, rotated. Nothing downstream sees the start of a row: the candidate
// triangles are its cyclically adjacent pairs, and the pruning does not depend on where the
// cut falls (except in exact ties, which leave no margin). A lattice has a neighbour on the cut
// at every host.
// A margin shorter than two steps' travel saves a step or two at most, and costs more than the
// rows it spares (it replays the pruning on true angles, with atan2). Such a host then goes
// without a margin (slack -1: evaluated every step, which is always exact) for its next
// kMarginWait evaluations, and tries again.
// Per patch, the earliest evaluation and the least slack over its hosts: a patch within that least
// margin on its clock is skipped whole.
inline constexpr int kMarginWait = 8;
struct ContactMargins {
  std::vector<double> at, slack;
  std::vector<unsigned char> wait;  // per host: evaluations left without a margin
  std::vector<double> patch_at_min, patch_slack_min;
  long candidate_build = -1;  // the candidate list the margins were taken on
  long layout = -1;           // the patches' layout whose clocks they were taken on
  template <class A, class S> static void fields(A& a, S& s) {
    a("at", s.at), a("slack", s.slack), a("wait", s.wait), a("patch_at_min", s.patch_at_min);
    a("patch_slack_min", s.patch_slack_min), a("candidate_build", s.candidate_build), a("layout", s.layout);
  }
};
// Refreshes both lists of every particle in one pass over its candidates (the rows are those of
// build_touching_lists and build_contact_lists below), and reports which rows changed. Rows that
// did not change are not rewritten: when none did, the lists are left exactly as they were, which
// is what makes a step without contact changes cheap (the element system's exact skip reads the
// flags instead of comparing rows). With `margins` (and the patches' `travel`), a host still within
// its margin is not evaluated (its rows are what evaluating them would give), nor is a patch whose
// hosts all are, and the margins of the hosts evaluated are renewed; a new candidate list or a new
// layout of the patches renews them all.
void update_contact_lists(const CandidateList& cand, const std::vector<double>& x, const std::vector<double>& r,
                          double delta, ContactLists& touching, ContactLists& contacts, ContactChanges& changes,
                          ContactMargins* margins = nullptr, const Travel* travel = nullptr);
void build_contact_lists(const CandidateList& cand, const std::vector<double>& x, const std::vector<double>& r,
                         double delta, ContactLists& out);
// The unpruned touching relation (symmetric), same layout: what the element conditions use.
void build_touching_lists(const CandidateList& cand, const std::vector<double>& x, const std::vector<double>& r,
                          double delta, ContactLists& out);

}  // namespace cdem::pcmm
