#pragma once
// The block of a reward model in which its reward is linear and that a task
// changes: what MAP adaptation, the Laplace posterior and the implicit
// meta-gradient work on. Internal; includes LibTorch.

#include <cstddef>
#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "intent/irl/mandril/reward_model.hpp"

namespace intent::irl::mandril {

/// The block's tensors (indices into model.parameters()): the head (the last
/// weight and bias) of the deep models; every tensor of linear and typed;
/// typed-pixels' w, b and u (not the read-out).
std::vector<std::size_t> posterior_block(const RewardModel& model);

/// P, the block's parameter count.
std::int64_t head_size(const RewardModel& model);

/// [S × P] the derivative of the reward of `obs` w.r.t. the block at the
/// model's parameters, the block's tensors flattened in order. The reward is
/// linear in the block, so the reward is this times block_values() (plus what
/// the other tensors give: nothing for typed models).
Eigen::MatrixXd head_jacobian(const RewardModel& model, const Observation& obs);

/// The values of `tensors`, each flattened, one after the other.
Eigen::VectorXd flattened(const std::vector<torch::Tensor>& tensors);

/// [P] the block's values, flattened as head_jacobian's columns.
Eigen::VectorXd block_values(const RewardModel& model);

}  // namespace intent::irl::mandril
