#include "intent/irl/metrics.hpp"

#include "intent/common/error.hpp"
#include "intent/common/statistics.hpp"
#include "intent/irl/maxent.hpp"
#include "intent/irl/soft_bellman.hpp"

namespace intent::irl {

double expected_value_difference(const worlds::TabularMdp& mdp, const Eigen::VectorXd& true_reward,
                                 const Eigen::VectorXd& learned_reward) {
  const Eigen::VectorXd uniform = Eigen::VectorXd::Constant(mdp.n_states, 1.0 / mdp.n_states);
  const double best = policy_return(mdp, optimal_policy(mdp, true_reward), true_reward, uniform);
  const double learned = policy_return(mdp, optimal_policy(mdp, learned_reward), true_reward, uniform);
  return best - learned;
}

Eigen::VectorXd success_probability(const worlds::TabularMdp& mdp, const GreedyPolicy& policy,
                                    const std::vector<int>& goals, const std::vector<int>& obstacles) {
  const int S = mdp.n_states;
  std::vector<char> kind(S, 0);  // 1 goal, 2 obstacle
  for (int s : obstacles) kind[s] = 2;
  for (int s : goals) kind[s] = 1;
  // P_{T-1}(s) = [goal]; P_t(s) = 1 at a goal, 0 at an obstacle, else E[P_{t+1}(s')].
  Eigen::VectorXd next(S), current(S);
  for (int s = 0; s < S; ++s) next[s] = kind[s] == 1 ? 1.0 : 0.0;
  const auto& P = mdp.transitions;
  for (int t = mdp.horizon - 2; t >= 0; --t) {
    for (int s = 0; s < S; ++s) {
      if (kind[s] != 0) {
        current[s] = kind[s] == 1 ? 1.0 : 0.0;
        continue;
      }
      const int row = mdp.row(s, policy.action(t, s));
      double p = 0.0;
      for (std::int64_t k = P.row_ptr[row]; k < P.row_ptr[row + 1]; ++k) p += P.value[k] * next[P.col[k]];
      current[s] = p;
    }
    std::swap(next, current);
  }
  return next;
}

double success_rate(const worlds::TabularMdp& mdp, const Eigen::VectorXd& learned_reward, const std::vector<int>& goals,
                    const std::vector<int>& obstacles) {
  if (goals.empty()) throw Error("", "task", "success rate needs a goal, and this task has none");
  const Eigen::VectorXd p = success_probability(mdp, optimal_policy(mdp, learned_reward), goals, obstacles);
  std::vector<char> excluded(mdp.n_states, 0);
  for (int s : goals) excluded[s] = 1;
  for (int s : obstacles) excluded[s] = 1;
  double total = 0.0;
  int count = 0;
  for (int s = 0; s < mdp.n_states; ++s)
    if (!excluded[s]) total += p[s], ++count;
  return count > 0 ? total / count : 1.0;
}

double obstacle_ranking_auc(const Eigen::VectorXd& reward, const std::vector<int>& goals,
                            const std::vector<int>& obstacles) {
  std::vector<int> label(static_cast<std::size_t>(reward.size()), 1);  // 1: free, 0: obstacle, -1: goal
  for (int s : obstacles) label[s] = 0;
  for (int s : goals) label[s] = -1;
  std::vector<double> scores;
  std::vector<int> labels;
  for (Eigen::Index s = 0; s < reward.size(); ++s)
    if (label[s] >= 0) scores.push_back(reward[s]), labels.push_back(label[s]);
  return roc_auc(scores, labels);
}

double demo_action_nll(const worlds::TabularMdp& mdp, const Eigen::VectorXd& reward,
                       const worlds::Demonstrations& demos) {
  SoftBellmanSolver solver(mdp);
  const BatchMatrix r = reward.transpose();
  const BatchMatrix p0 = mdp.start.transpose();
  solver.solve(r, p0);
  return action_nll(solver, demos);
}

}  // namespace intent::irl
