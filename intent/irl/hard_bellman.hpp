#pragma once
// Optimal (hard-max) finite-horizon planning and exact policy evaluation: what
// the metrics and the expert demonstrations use.

#include <vector>

#include <Eigen/Core>

#include "intent/worlds/mdp.hpp"

namespace intent::irl {

/// A deterministic time-indexed policy: action(t, s) for t < T.
struct GreedyPolicy {
  int horizon = 0;
  int n_states = 0;
  std::vector<int> actions;  ///< [T × S]
  int action(int t, int s) const { return actions[static_cast<std::size_t>(t) * n_states + s]; }
};

/// The optimal policy of `mdp` under the state reward `reward` [S], by finite-
/// horizon value iteration (Q_t = r + γ P V_{t+1}, V_t = max_a Q_t). Ties go to
/// the lowest action index. Throws intent::Error if `reward` has the wrong size
/// or a NaN/inf.
GreedyPolicy optimal_policy(const worlds::TabularMdp& mdp, const Eigen::VectorXd& reward);

/// V^π_t for t in [0, T] of `policy` under `reward`, exactly: [S × (T+1)], column t.
Eigen::MatrixXd policy_values(const worlds::TabularMdp& mdp, const GreedyPolicy& policy, const Eigen::VectorXd& reward);

/// Σ_s p0(s) V^π_0(s): the expected discounted return of `policy` under `reward` from `p0`.
double policy_return(const worlds::TabularMdp& mdp, const GreedyPolicy& policy, const Eigen::VectorXd& reward,
                     const Eigen::VectorXd& p0);

/// Σ_{t<T} γ^t d_t, the exact expected discounted state visitation of `policy`
/// from `p0` [S] (d_0 = p0, d_{t+1} = d_t P_π_t): what infinitely many of its
/// demonstrations would average to, in the convention of DemoStatistics.
/// Throws intent::Error if `p0` has the wrong size.
Eigen::VectorXd expected_visitation(const worlds::TabularMdp& mdp, const GreedyPolicy& policy,
                                    const Eigen::VectorXd& p0);

}  // namespace intent::irl
