#pragma once
// The MaxEnt loss as a twice-differentiable LibTorch function (DESIGN §3).
//
//   losses = maxent_loss(rewards [B × R], slot)                 [B]
//   d losses_b / d rewards_b = μ_b - μ_D,b                      (VisitationGap)
//   d/d rewards of <VisitationGap, v> = H_b v_b                 (the solver's exact HVP)
//
// so MAML's second-order meta-gradient is exact without unrolling value
// iteration in autograd. Includes LibTorch: include only from torch TUs.

#include <cstdint>
#include <vector>

#include <torch/types.h>
#include <Eigen/Core>

#include "intent/irl/maxent.hpp"

namespace intent::irl::mandril {

/// One batched solve's worth of solver state. The backward passes of a loss
/// (first and second order) read the solver state of the forward that made
/// it, so a slot serves one forward at a time: solving again in the same slot
/// makes the earlier loss's backward throw std::logic_error. Use one slot per
/// solve that must stay differentiable (e.g. one per MAML inner step).
class MaxEntSlot {
 public:
  MaxEntSlot(const worlds::TabularMdp& mdp, int batch, SolverOptions options = {});
  /// The demonstrations of the next solves, one per batch item.
  void set_demos(std::vector<DemoStatistics> demos) { objective_.set_demos(std::move(demos)); }
  MaxEntObjective& objective() { return objective_; }
  std::uint64_t generation() const { return generation_; }

  /// Solves at `rewards` [B × R] (double); returns the losses [B] and keeps μ - μ_D.
  torch::Tensor solve(const torch::Tensor& rewards);
  const torch::Tensor& gap() const { return gap_; }
  /// Wall time spent in this slot's solves and HVPs: the IRL share of training.
  double seconds() const { return seconds_; }
  /// H·v at the last solve, for tangents [B × R].
  torch::Tensor hvp(const torch::Tensor& tangents, std::uint64_t generation);

 private:
  MaxEntObjective objective_;
  std::uint64_t generation_ = 0;
  torch::Tensor gap_;
  double seconds_ = 0.0;
};

/// The MaxEnt losses [B] of `rewards` [B × R] (double, contiguous) against the
/// slot's demonstrations; differentiable twice w.r.t. `rewards`.
torch::Tensor maxent_loss(const torch::Tensor& rewards, MaxEntSlot& slot);

/// The values of `t` (any shape, any floating type) as a double vector, row-major; detached.
Eigen::VectorXd to_eigen(const torch::Tensor& t);

}  // namespace intent::irl::mandril
