// Numeric edge cases of the solver, the MaxEnt loss, IRL and the metrics:
// extreme rewards, horizons 1 and 1000, discount 1, unreachable goals,
// disconnected MDPs and demonstrations the MDP cannot produce. Each has a
// defined outcome, and nothing that comes out is NaN or infinite.

#include <gtest/gtest.h>

#include <string>

#include "intent/common/error.hpp"
#include "intent/irl/maxent.hpp"
#include "intent/irl/maxent_irl.hpp"
#include "intent/irl/metrics.hpp"
#include "intent/irl/soft_bellman.hpp"
#include "intent/worlds/demonstrations.hpp"
#include "intent/worlds/mdp.hpp"

namespace intent::irl {
namespace {

// Two chains of `n` states each, 0..n-1 and n..2n-1, with actions left (0)
// and right (1) along a chain and no way across: a disconnected MDP. Starts
// uniformly on the first chain unless `start` is given.
worlds::TabularMdp two_chains(int n, int horizon, double discount) {
  worlds::TabularMdp mdp;
  mdp.n_states = 2 * n;
  mdp.n_actions = 2;
  mdp.horizon = horizon;
  mdp.discount = discount;
  worlds::SparseRowsBuilder builder(2 * mdp.n_states, mdp.n_states);
  for (int a = 0; a < 2; ++a)
    for (int s = 0; s < mdp.n_states; ++s) {
      const int base = s < n ? 0 : n, i = s - base;
      builder.add(base + std::clamp(i + (a == 0 ? -1 : 1), 0, n - 1), 1.0);
      builder.end_row();
    }
  mdp.transitions = builder.finish();
  mdp.start = Eigen::VectorXd::Zero(mdp.n_states);
  mdp.start.head(n).setConstant(1.0 / n);
  mdp.features = Eigen::MatrixXd::Identity(mdp.n_states, mdp.n_states);
  worlds::validate_mdp(mdp, "two-chains");
  return mdp;
}

// Walks right along the first chain from state 0 for `steps` steps.
worlds::Demonstrations walk_right(const worlds::TabularMdp& mdp, int steps, int count = 3) {
  worlds::Demonstrations demos;
  demos.n_states = mdp.n_states;
  demos.n_actions = mdp.n_actions;
  for (int k = 0; k < count; ++k) {
    worlds::Trajectory t;
    for (int i = 0; i <= steps; ++i) {
      t.states.push_back(std::min(i, mdp.n_states / 2 - 1));
      if (i < steps) t.actions.push_back(1);
    }
    demos.trajectories.push_back(t);
  }
  return demos;
}

void expect_all_finite(const Eigen::Ref<const Eigen::MatrixXd>& m, const std::string& what) {
  for (Eigen::Index i = 0; i < m.size(); ++i) ASSERT_TRUE(std::isfinite(m.data()[i])) << what << " entry " << i;
}

// The solver's outputs are finite and its policies distributions.
void expect_sound_solution(const SoftBellmanSolver& solver) {
  expect_all_finite(solver.visitation(), "visitation");
  expect_all_finite(solver.start_value(), "start value");
  for (int t = 0; t < solver.horizon(); ++t) {
    const Eigen::MatrixXd pi = solver.policy(0, t);
    expect_all_finite(pi, "policy");
    for (int s = 0; s < solver.n_states(); ++s) EXPECT_NEAR(pi.col(s).sum(), 1.0, 1e-12) << "t " << t << " s " << s;
  }
}

TEST(NumericEdgeCases, RewardsOfPlusMinusAThousandGiveFiniteValuesPoliciesAndGradients) {
  const worlds::TabularMdp mdp = two_chains(6, 12, 0.95);
  Eigen::VectorXd reward = Eigen::VectorXd::Constant(mdp.n_states, -1e3);
  reward[5] = 1e3;  // the end of the first chain
  SoftBellmanSolver solver(mdp);
  solver.solve(reward.transpose(), mdp.start.transpose());
  expect_sound_solution(solver);
  // With a 2000-nat margin the soft policy is the hard one: always right.
  EXPECT_NEAR(solver.policy(0, 0)(1, 0), 1.0, 1e-12);

  MaxEntObjective objective(mdp, {demo_statistics(mdp, walk_right(mdp, 11))});
  Eigen::VectorXd gradient;
  const double loss = objective.evaluate(reward, &gradient);
  EXPECT_TRUE(std::isfinite(loss));
  expect_all_finite(gradient, "gradient");
  expect_all_finite(objective.hvp(Eigen::VectorXd::Ones(mdp.n_states)), "hvp");
  EXPECT_TRUE(std::isfinite(expected_value_difference(mdp, reward, -reward)));
}

TEST(NumericEdgeCases, HorizonOneVisitsOnlyTheStartAndLeavesTheRewardUnidentified) {
  const worlds::TabularMdp mdp = two_chains(4, 1, 0.9);
  SoftBellmanSolver solver(mdp);
  solver.solve(Eigen::VectorXd::Zero(mdp.n_states).transpose(), mdp.start.transpose());
  expect_sound_solution(solver);
  EXPECT_TRUE(solver.visitation().row(0).transpose().isApprox(mdp.start, 1e-15));

  // The loss starts from the demonstrations' own first states, and nothing
  // the reward does changes a one-step visitation: ∇L = μ - μ_D = 0 anywhere.
  MaxEntObjective objective(mdp, {demo_statistics(mdp, walk_right(mdp, 0))});
  Eigen::VectorXd gradient;
  Eigen::VectorXd reward = Eigen::VectorXd::LinSpaced(mdp.n_states, -3.0, 5.0);
  EXPECT_TRUE(std::isfinite(objective.evaluate(reward, &gradient)));
  EXPECT_LT(gradient.cwiseAbs().maxCoeff(), 1e-14);
  const IrlResult fit = maxent_irl(mdp, walk_right(mdp, 0), {});
  EXPECT_EQ(fit.reward.cwiseAbs().maxCoeff(), 0.0) << "no evidence: the reward stays at the prior's θ = 0";
}

TEST(NumericEdgeCases, HorizonOneThousandWithDiscountOneStaysFiniteAndRecoversTheGoal) {
  const worlds::TabularMdp mdp = two_chains(5, 1000, 1.0);
  Eigen::VectorXd reward = Eigen::VectorXd::Zero(mdp.n_states);
  reward[4] = 1.0;
  SoftBellmanSolver solver(mdp);
  solver.solve(reward.transpose(), mdp.start.transpose());
  expect_sound_solution(solver);
  // Undiscounted, the visitation sums to the horizon: every step is somewhere.
  EXPECT_NEAR(solver.visitation().sum(), 1000.0, 1e-8);
  // ~1000 steps of reward 1 at the end of the chain: V_0 grows with T, finitely.
  EXPECT_GT(solver.start_value()[0], 990.0);

  IrlOptions options;
  options.max_iterations = 60;
  const IrlResult fit = maxent_irl(mdp, walk_right(mdp, 999), options);
  expect_all_finite(fit.reward, "reward");
  for (double l : fit.loss_curve) ASSERT_TRUE(std::isfinite(l));
  Eigen::Index best = 0;
  fit.reward.head(5).maxCoeff(&best);
  EXPECT_EQ(best, 4) << "the demonstrations end at state 4";
}

TEST(NumericEdgeCases, ADisconnectedPartAndAnUnreachableGoalAreDefined) {
  const worlds::TabularMdp mdp = two_chains(5, 10, 0.9);
  const worlds::Demonstrations demos = walk_right(mdp, 9);
  const IrlResult fit = maxent_irl(mdp, demos, {});
  expect_all_finite(fit.reward, "reward");
  // States no policy can visit get no gradient from the data, only from the
  // L2 penalty: they stay at θ = 0.
  for (int s = 5; s < 10; ++s) EXPECT_EQ(fit.reward[s], 0.0) << "unreachable state " << s;

  // A goal on the other chain cannot be reached from any start on it; the
  // success rate over the first chain's cells is 0, and defined.
  Eigen::VectorXd learned = fit.reward;
  EXPECT_EQ(success_rate(mdp, learned, {9}, {}), 0.0);
  // A reward is its own optimum: no value lost, unreachable states or not.
  EXPECT_NEAR(expected_value_difference(mdp, learned, learned), 0.0, 1e-12);
}

TEST(NumericEdgeCases, DemonstrationsWithATransitionOfProbabilityZeroAreRefusedNamingTheStep) {
  const worlds::TabularMdp mdp = two_chains(4, 6, 0.9);
  worlds::Demonstrations demos = walk_right(mdp, 3, 1);
  demos.trajectories[0].states[2] = 6;  // jumps across to the other chain
  try {
    maxent_irl(mdp, demos, {}, "d.json");
    FAIL() << "accepted an impossible transition";
  } catch (const Error& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("d.json"), std::string::npos) << what;
    EXPECT_NE(what.find("step 1"), std::string::npos) << what;
    EXPECT_NE(what.find("probability 0"), std::string::npos) << what;
  }
  EXPECT_THROW(demo_action_nll(mdp, Eigen::VectorXd::Zero(mdp.n_states), demos), Error);
}

TEST(NumericEdgeCases, NonFiniteRewardsAreRefusedNotPropagated) {
  const worlds::TabularMdp mdp = two_chains(3, 4, 0.9);
  SoftBellmanSolver solver(mdp);
  for (double bad : {std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity()}) {
    Eigen::VectorXd reward = Eigen::VectorXd::Zero(mdp.n_states);
    reward[1] = bad;
    EXPECT_THROW(solver.solve(reward.transpose(), mdp.start.transpose()), Error);
  }
}

}  // namespace
}  // namespace intent::irl
