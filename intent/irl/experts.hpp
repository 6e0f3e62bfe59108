#pragma once
// Expert demonstrations: rollouts of the optimal or soft-optimal policy of a
// known reward, used to make test data and the shipped examples.

#include <string>
#include <vector>

#include <Eigen/Core>

#include "intent/common/rng.hpp"
#include "intent/worlds/demonstrations.hpp"
#include "intent/worlds/mdp.hpp"

namespace intent::irl {

enum class ExpertKind {
  Optimal,  // greedy w.r.t. the optimal Q_t (ties to the lowest action)
  Soft      // samples a ~ π_t(·|s) of soft value iteration (the MaxEnt model of the expert)
};

/// `count` trajectories of T states (and T actions) under `reward` [S], each
/// from a start drawn uniformly from `starts` (from mdp.start when empty), moving
/// by sampling the MDP's transitions. Deterministic given `rng`'s state.
/// Throws intent::Error for count < 1, a bad reward, or starts out of range.
worlds::Demonstrations sample_demonstrations(const worlds::TabularMdp& mdp, const Eigen::VectorXd& reward,
                                             ExpertKind kind, int count, const std::vector<int>& starts, Rng& rng);

}  // namespace intent::irl
