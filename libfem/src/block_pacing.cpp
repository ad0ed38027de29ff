#include "cdem/fem/block_pacing.hpp"

#include <algorithm>

#include "cdem/fem/errors.hpp"

namespace cdem {

SubcycledBlocks::SubcycledBlocks(BlockSolver& blocks, int substeps) : b_(blocks), n_(substeps) {
  if (n_ < 1) throw InputError("sub-steps of " + blocks.name() + " must be at least 1, got " + std::to_string(n_));
}

std::string SubcycledBlocks::name() const { return b_.name() + " (" + std::to_string(n_) + " sub-steps)"; }

DtEstimate SubcycledBlocks::stable_dt() const {
  DtEstimate e = b_.stable_dt();
  e.dt *= n_;
  e.limited_by += " (x " + std::to_string(n_) + " sub-steps)";
  return e;
}

StepInfo SubcycledBlocks::sub(const StepInfo& s, int k) const {
  const double h = s.dt / n_;
  return {s.step * n_ + k, s.t + k * h, h};
}

void SubcycledBlocks::integrate(const StepInfo& s) {
  b_.integrate(sub(s, 0));
  if (n_ == 1) return;
  held_.assign(b_.f_con.begin(), b_.f_con.end());
  for (int k = 1; k < n_; ++k) {
    const StepInfo sk = sub(s, k);
    b_.clear_forces();
    std::copy(held_.begin(), held_.end(), b_.f_con.begin());
    b_.internal_forces(sk);
    b_.boundary_forces(sk);
    b_.integrate(sk);
  }
}

RigidBlocks::RigidBlocks(BlockSolver& blocks) : b_(blocks) {
  for (int n = 0; n < b_.num_nodes(); ++n)
    for (int c = 0; c < 2; ++c)
      if (!b_.dofs.driven(2 * n + c))
        throw InputError(b_.node_name(n) + " is free (" + (c ? "y" : "x") +
                         "): a rigid block needs every node fixed or driven");
}

}  // namespace cdem
