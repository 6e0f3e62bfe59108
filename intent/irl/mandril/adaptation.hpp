#pragma once
// One step of MandRIL's gradient adaptation: the rule that meta-training
// differentiates through and that RewardPrior::adapted applies at test time
// (DESIGN §4). Both call adaptation_step, so a prior adapts at test time by
// exactly the step it was trained with. Internal to intent_mandril: it
// includes LibTorch's tensor types.

#include <vector>

#include <torch/types.h>

#include "intent/irl/mandril/mandril.hpp"

namespace intent::irl::mandril {

/// The inner loss's multiplier for k support demonstrations: k for the
/// summed loss (InnerLoss::Sum), 1 for the mean.
double inner_scale(InnerLoss loss, int k);

/// What the step's result keeps of the graph that led to it.
enum class StepGraph {
  SecondOrder,  ///< the gradient keeps its graph: the step is differentiable twice (MAML)
  FirstOrder,   ///< the gradient is a constant: φ' is a function of φ and α only (first-order MAML)
  Detached,     ///< φ' are new leaves that require grad (test time: nothing differentiates through)
};

/// φ_j ← φ_j − α_j ∂loss/∂φ_j for every j whose alphas[j] is defined; the
/// other tensors are left as they are. `loss` is a scalar computed from
/// `phi`; alphas.size() == phi.size(), each defined α_j a scalar or of φ_j's
/// shape. Under SecondOrder and FirstOrder the loss's graph is kept (a
/// meta-gradient goes back through it later).
void adaptation_step(std::vector<torch::Tensor>& phi, const std::vector<torch::Tensor>& alphas,
                     const torch::Tensor& loss, StepGraph graph);

}  // namespace intent::irl::mandril
