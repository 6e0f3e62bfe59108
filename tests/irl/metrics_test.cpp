// Metrics and experts: EVD, success rate, action NLL and demonstrations.

#include <cmath>

#include <gtest/gtest.h>

#include "intent/common/error.hpp"

#include "intent/irl/experts.hpp"
#include "intent/irl/hard_bellman.hpp"
#include "intent/irl/maxent.hpp"
#include "intent/irl/metrics.hpp"
#include "intent/worlds/grid_world.hpp"
#include "tests/support/random_mdp.hpp"

namespace intent::irl {
namespace {

// A corridor of `n` cells; action 0 = left, 1 = right (walls clamp). Deterministic.
worlds::TabularMdp corridor(int n, int horizon) {
  worlds::TabularMdp mdp;
  mdp.n_states = n;
  mdp.n_actions = 2;
  mdp.horizon = horizon;
  mdp.discount = 1.0;
  worlds::SparseRowsBuilder b(2 * n, n);
  for (int a = 0; a < 2; ++a)
    for (int s = 0; s < n; ++s) b.add(a == 0 ? std::max(0, s - 1) : std::min(n - 1, s + 1), 1.0), b.end_row();
  mdp.transitions = b.finish();
  mdp.start = Eigen::VectorXd::Constant(n, 1.0 / n);
  return mdp;
}

TEST(Metrics, EvdIsZeroForTheTrueRewardAndPositiveForAWrongOne) {
  const auto mdp = corridor(6, 8);
  Eigen::VectorXd truth = Eigen::VectorXd::Zero(6);
  truth[5] = 1.0;
  EXPECT_NEAR(expected_value_difference(mdp, truth, truth), 0.0, 1e-12);
  EXPECT_NEAR(expected_value_difference(mdp, truth, 7.0 * truth), 0.0, 1e-12);  // scale does not matter
  Eigen::VectorXd wrong = Eigen::VectorXd::Zero(6);
  wrong[0] = 1.0;
  // Optimal: from start s, 8 - (5 - s) steps at the goal. Going left: nothing,
  // except the one step of a start at the goal itself.
  double expected = -1.0 / 6.0;
  for (int s = 0; s < 6; ++s) expected += (8 - (5 - s)) / 6.0;
  EXPECT_NEAR(expected_value_difference(mdp, truth, wrong), expected, 1e-12);
}

TEST(Metrics, SuccessProbabilityCountsOnlyGoalsReachedInTimeAvoidingObstacles) {
  const auto mdp = corridor(6, 4);  // states s_0..s_3: three moves
  Eigen::VectorXd right = Eigen::VectorXd::LinSpaced(6, 0, 5);
  const GreedyPolicy policy = optimal_policy(mdp, right);
  const Eigen::VectorXd p = success_probability(mdp, policy, {5}, {1});
  EXPECT_DOUBLE_EQ(p[5], 1.0);  // at the goal already
  EXPECT_DOUBLE_EQ(p[4], 1.0);
  EXPECT_DOUBLE_EQ(p[2], 1.0);                                      // 3 moves: 2 -> 5
  EXPECT_DOUBLE_EQ(p[1], 0.0);                                      // an obstacle
  EXPECT_DOUBLE_EQ(p[0], 0.0);                                      // passes the obstacle at state 1
  EXPECT_DOUBLE_EQ(success_rate(mdp, right, {5}, {1}), 3.0 / 4.0);  // starts 0, 2, 3, 4
  EXPECT_THROW(success_rate(mdp, right, {}, {1}), Error);
}

TEST(Experts, OptimalDemonstrationsReachTheGoalAndAvoidObstacles) {
  worlds::GridWorldConfig config;
  config.seed = 11;
  const auto scene = worlds::generate_grid_world(config);
  const auto mdp = worlds::grid_mdp(scene);
  const auto goals = worlds::goal_cells(scene);
  const auto obstacles = worlds::obstacle_cells(scene);
  const std::vector<int> starts = worlds::start_cells(scene);
  Rng rng(12);
  const auto demos = sample_demonstrations(mdp, mdp.reward, ExpertKind::Optimal, 20, starts, rng);
  ASSERT_EQ(demos.trajectories.size(), 20u);
  for (const auto& t : demos.trajectories) {
    EXPECT_EQ(static_cast<int>(t.states.size()), mdp.horizon);
    EXPECT_EQ(t.states.back(), goals[0]);
    for (int s : t.states) EXPECT_EQ(std::count(obstacles.begin(), obstacles.end(), s), 0);
  }
  worlds::check_demos_fit(demos, mdp, "demos");
  EXPECT_NEAR(success_rate(mdp, mdp.reward, goals, obstacles), 1.0, 1e-12);
}

TEST(Experts, SameSeedSameDemonstrations) {
  const auto mdp = testing::random_mdp(10, 3, 3, 6, 0.9, 13);
  const Eigen::VectorXd r = testing::random_vector(10, 14);
  Rng a(15), b(15);
  const auto da = sample_demonstrations(mdp, r, ExpertKind::Soft, 5, {}, a);
  const auto db = sample_demonstrations(mdp, r, ExpertKind::Soft, 5, {}, b);
  for (int k = 0; k < 5; ++k) {
    EXPECT_EQ(da.trajectories[k].states, db.trajectories[k].states);
    EXPECT_EQ(da.trajectories[k].actions, db.trajectories[k].actions);
  }
  worlds::check_demos_fit(da, mdp, "demos");
}

TEST(Experts, ExpectedVisitationIsTheLimitOfManyDemonstrations) {
  // Stochastic dynamics: the mean statistics of 20k optimal rollouts approach
  // the exact expected visitation (standard error ~ 1/sqrt(20k)).
  const auto mdp = testing::random_mdp(10, 3, 3, 6, 0.9, 21);
  const Eigen::VectorXd r = testing::random_vector(10, 22);
  const GreedyPolicy policy = optimal_policy(mdp, r);
  Rng rng(23);
  const auto demos = sample_demonstrations(mdp, r, ExpertKind::Optimal, 20000, {}, rng);
  const DemoStatistics sampled = demo_statistics(mdp, demos);
  const Eigen::VectorXd exact = expected_visitation(mdp, policy, mdp.start);
  EXPECT_NEAR(exact.sum(), (1 - std::pow(0.9, 6)) / (1 - 0.9), 1e-12);  // Σ_t γ^t over T = 6 steps
  EXPECT_LT((exact - sampled.visitation).cwiseAbs().maxCoeff(), 0.05) << exact.transpose() << "\n"
                                                                      << sampled.visitation.transpose();
  // Deterministic corridor from cell 0 towards a goal at 3: 0, 1, 2, 3, 3.
  const auto c = corridor(4, 5);
  Eigen::VectorXd goal = Eigen::VectorXd::Zero(4), p0 = Eigen::VectorXd::Zero(4);
  goal[3] = 1, p0[0] = 1;
  EXPECT_TRUE(expected_visitation(c, optimal_policy(c, goal), p0).isApprox(Eigen::Vector4d(1, 1, 1, 2)));
  EXPECT_THROW(expected_visitation(c, optimal_policy(c, goal), Eigen::VectorXd::Zero(3)), Error);
}

TEST(Metrics, ActionNllIsLowerForTheRewardThatProducedTheDemonstrations) {
  const auto mdp = testing::random_mdp(12, 3, 2, 8, 0.95, 16);
  const Eigen::VectorXd r = testing::random_vector(12, 17, 3.0);
  Rng rng(18);
  const auto demos = sample_demonstrations(mdp, r, ExpertKind::Soft, 200, {}, rng);
  EXPECT_LT(demo_action_nll(mdp, r, demos), demo_action_nll(mdp, Eigen::VectorXd::Zero(12), demos));
}

}  // namespace
}  // namespace intent::irl
