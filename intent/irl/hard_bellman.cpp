#include "intent/irl/hard_bellman.hpp"

#include <string>

#include "intent/common/error.hpp"
#include "intent/irl/sweep_loops.hpp"

namespace intent::irl {
namespace {

void check_reward(const worlds::TabularMdp& mdp, const Eigen::VectorXd& reward) {
  if (reward.size() != mdp.n_states)
    throw Error("", "reward",
                "expected " + std::to_string(mdp.n_states) + " values, got " + std::to_string(reward.size()));
  if (!reward.allFinite()) throw Error("", "reward", "expected finite values");
}

double expected_next(const worlds::SparseRows& P, int row, const double* v) {
  double sum = 0.0;
  for (std::int64_t k = P.row_ptr[row]; k < P.row_ptr[row + 1]; ++k) sum += P.value[k] * v[P.col[k]];
  return sum;
}

}  // namespace

GreedyPolicy optimal_policy(const worlds::TabularMdp& mdp, const Eigen::VectorXd& reward) {
  check_reward(mdp, reward);
  const int S = mdp.n_states, A = mdp.n_actions, T = mdp.horizon;
  GreedyPolicy policy{T, S, std::vector<int>(static_cast<std::size_t>(T) * S)};
  Eigen::VectorXd next = Eigen::VectorXd::Zero(S), current(S);
  Eigen::ArrayXd best(S);
  const detail::CsrRowsView P{mdp.transitions.row_ptr.data(), mdp.transitions.col.data(), mdp.transitions.value.data()};
  for (int t = T - 1; t >= 0; --t) {
    // Ties go to the lowest action index, as the contract says.
    detail::sweep_loops().greedy_backup(P, S, A, next.data(), best.data(),
                                        policy.actions.data() + static_cast<std::size_t>(t) * S);
    for (int s = 0; s < S; ++s) current[s] = reward[s] + mdp.discount * best[s];
    std::swap(next, current);
  }
  return policy;
}

Eigen::MatrixXd policy_values(const worlds::TabularMdp& mdp, const GreedyPolicy& policy,
                              const Eigen::VectorXd& reward) {
  check_reward(mdp, reward);
  const int S = mdp.n_states, T = mdp.horizon;
  Eigen::MatrixXd V = Eigen::MatrixXd::Zero(S, T + 1);
  for (int t = T - 1; t >= 0; --t)
    for (int s = 0; s < S; ++s)
      V(s, t) = reward[s] +
                mdp.discount * expected_next(mdp.transitions, mdp.row(s, policy.action(t, s)), V.col(t + 1).data());
  return V;
}

double policy_return(const worlds::TabularMdp& mdp, const GreedyPolicy& policy, const Eigen::VectorXd& reward,
                     const Eigen::VectorXd& p0) {
  return policy_values(mdp, policy, reward).col(0).dot(p0);
}

Eigen::VectorXd expected_visitation(const worlds::TabularMdp& mdp, const GreedyPolicy& policy,
                                    const Eigen::VectorXd& p0) {
  const int S = mdp.n_states;
  if (p0.size() != S)
    throw Error("", "start",
                "expected a distribution over " + std::to_string(S) + " states, got " + std::to_string(p0.size()));
  const worlds::SparseRows& P = mdp.transitions;
  Eigen::VectorXd d = p0, next(S), mu = Eigen::VectorXd::Zero(S);
  double discount = 1.0;
  for (int t = 0; t < mdp.horizon; ++t, discount *= mdp.discount) {
    mu += discount * d;
    next.setZero();
    for (int s = 0; s < S; ++s) {
      if (d[s] == 0.0) continue;
      const int row = mdp.row(s, policy.action(t, s));
      for (std::int64_t e = P.row_ptr[row]; e < P.row_ptr[row + 1]; ++e) next[P.col[e]] += d[s] * P.value[e];
    }
    d.swap(next);
  }
  return mu;
}

}  // namespace intent::irl
