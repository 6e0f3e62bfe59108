#pragma once
// How good an inferred reward is (DESIGN §4), always judged under the true reward.

#include <vector>

#include <Eigen/Core>

#include "intent/irl/hard_bellman.hpp"
#include "intent/worlds/demonstrations.hpp"
#include "intent/worlds/mdp.hpp"

namespace intent::irl {

/// EVD = V^{π*}(p0) - V^{π_learned}(p0): π* optimal for `true_reward`, π_learned
/// optimal for `learned_reward`, both evaluated exactly under `true_reward` from
/// the uniform distribution over all states. >= 0 up to rounding.
double expected_value_difference(const worlds::TabularMdp& mdp, const Eigen::VectorXd& true_reward,
                                 const Eigen::VectorXd& learned_reward);

/// For each state: the probability that `policy`, started there, is in a goal
/// state at some step t < T without having entered an obstacle state before.
/// Goal states count as reached at once; obstacle states (not goals) fail at once.
Eigen::VectorXd success_probability(const worlds::TabularMdp& mdp, const GreedyPolicy& policy,
                                    const std::vector<int>& goals, const std::vector<int>& obstacles);

/// Success rate of the greedy policy under `learned_reward`: the mean of
/// success_probability over the start states that are neither goal nor
/// obstacle (exact; equals the fraction of such cells under deterministic dynamics).
/// Throws intent::Error if `goals` is empty.
double success_rate(const worlds::TabularMdp& mdp, const Eigen::VectorXd& learned_reward, const std::vector<int>& goals,
                    const std::vector<int>& obstacles);

/// ROC-AUC with which `reward` [S] ranks the obstacle states below the free
/// states that are not goals: 1 when every obstacle is below every free
/// state, 0.5 for chance (ties count 1/2) and when either set is empty.
double obstacle_ranking_auc(const Eigen::VectorXd& reward, const std::vector<int>& goals,
                            const std::vector<int>& obstacles);

/// Action NLL of `demos` under the soft-optimal policy of `reward` (see irl::action_nll).
double demo_action_nll(const worlds::TabularMdp& mdp, const Eigen::VectorXd& reward,
                       const worlds::Demonstrations& demos);

}  // namespace intent::irl
