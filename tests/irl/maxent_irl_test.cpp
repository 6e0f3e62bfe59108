// MaxEnt IRL that works: rewards inferred from demonstrations put the goal
// where the demonstrations went, and the optimiser underneath converges.

#include <algorithm>
#include <cmath>
#include <functional>

#include <gtest/gtest.h>

#include "intent/common/error.hpp"

#include "intent/irl/experts.hpp"
#include "intent/irl/lbfgs.hpp"
#include "intent/irl/maxent.hpp"
#include "intent/irl/maxent_irl.hpp"
#include "intent/irl/metrics.hpp"
#include "intent/worlds/grid_world.hpp"

namespace intent::irl {
namespace {

TEST(EnumNames, EveryRewardModelKindRoundTripsThroughItsName) {
  for (RewardModelKind v : {RewardModelKind::Tabular, RewardModelKind::Linear, RewardModelKind::Mlp})
    EXPECT_EQ(parse_reward_model(to_string(v)), v);
  for (RewardKind v : {RewardKind::State, RewardKind::StateAction}) EXPECT_EQ(parse_reward_kind(to_string(v)), v);
}

struct GridTaskFixture {
  explicit GridTaskFixture(std::uint64_t seed, int demos = 16) {
    worlds::GridWorldConfig config;
    config.size = 8;
    config.seed = seed;
    scene = worlds::generate_grid_world(config);
    mdp = worlds::grid_mdp(scene);
    goals = worlds::goal_cells(scene);
    obstacles = worlds::obstacle_cells(scene);
    starts = worlds::start_cells(scene);
    Rng rng(seed + 1000);
    this->demos = sample_demonstrations(mdp, mdp.reward, ExpertKind::Optimal, demos, starts, rng);
  }
  worlds::GridScene scene;
  worlds::TabularMdp mdp;
  std::vector<int> goals, obstacles, starts;
  worlds::Demonstrations demos;
};

// Over ten 8 x 8 grid tasks (16 optimal demonstrations each): the greedy
// policy of every inferred reward loses less than 10% of what a zero reward
// loses, and reaches the goal from at least 90% of start cells on average (at
// least 80% on every task: with 16 demos a tabular reward knows nothing of
// obstacles no demonstration passed near). Measured over 30 tasks: mean
// success 0.96, mean EVD ratio 0.01.
TEST(TabularIrl, SixteenOptimalDemosRecoverGridTasks) {
  double total_success = 0.0;
  constexpr int kTasks = 10;
  for (std::uint64_t seed = 1; seed <= kTasks; ++seed) {
    const GridTaskFixture task(seed);
    const IrlResult fit = maxent_irl(task.mdp, task.demos, IrlOptions{});
    ASSERT_TRUE(fit.reward.allFinite());
    const double evd = expected_value_difference(task.mdp, task.mdp.reward, fit.reward);
    const double evd_zero =
        expected_value_difference(task.mdp, task.mdp.reward, Eigen::VectorXd::Zero(task.mdp.n_states));
    EXPECT_GT(evd_zero, 0.0);
    EXPECT_LT(evd, 0.1 * evd_zero) << "seed " << seed << ": EVD " << evd << " vs zero reward " << evd_zero;
    const double success = success_rate(task.mdp, fit.reward, task.goals, task.obstacles);
    EXPECT_GE(success, 0.8) << "seed " << seed;
    total_success += success;
    // The loss went down and the reward is highest where the demonstrations end.
    EXPECT_LT(fit.loss_curve.back(), fit.loss_curve.front());
    Eigen::Index best;
    fit.reward.maxCoeff(&best);
    EXPECT_EQ(static_cast<int>(best), task.goals[0]) << "seed " << seed;
  }
  EXPECT_GE(total_success / kTasks, 0.9);
}

TEST(LinearIrl, RecoversTheSignPatternOfTheTrueWeights) {
  const GridTaskFixture task(4, 32);
  IrlOptions options;
  options.model = RewardModelKind::Linear;
  const IrlResult fit = maxent_irl(task.mdp, task.demos, options);
  const worlds::GridTask& truth = *task.scene.task;
  const int n_terrain = task.scene.n_terrain_types();
  const Eigen::VectorXd& w = fit.parameters;
  ASSERT_EQ(w.size(), n_terrain + task.scene.n_object_types);
  // Objects are measured against an empty cell: the goal attracts, obstacles repel.
  EXPECT_GT(w[n_terrain + truth.goal_type], 0.0);
  EXPECT_LT(w[n_terrain + truth.obstacle_types[0]], 0.0);
  EXPECT_LT(w[n_terrain + truth.obstacle_types[1]], 0.0);
  for (int o = 0; o < task.scene.n_object_types; ++o) {
    if (o != truth.goal_type) {
      EXPECT_GT(w[n_terrain + truth.goal_type], w[n_terrain + o]);
    }
  }
  // Terrain weights are identified only up to a constant: compare them with each other.
  for (int t = 0; t < n_terrain; ++t) {
    if (t != truth.preferred_terrain) {
      EXPECT_GT(w[truth.preferred_terrain], w[t]) << "terrain " << t;
    }
  }
}

TEST(LinearIrl, AGaussianPriorGivesTheMapEstimate) {
  // At the MAP estimate the loss's gradient balances the prior's pull: ∇L(θ) + Λ(θ − μ) = 0, checked with
  // the loss's own gradient at the returned θ; a prior too strong to move pins θ at μ.
  const GridTaskFixture t(4, 2);
  const Eigen::Index F = t.mdp.features.cols();
  IrlOptions options;
  options.model = RewardModelKind::Linear;
  options.max_iterations = 500;
  options.gradient_tolerance = 1e-10;
  options.prior_mean = Eigen::VectorXd::LinSpaced(F, -1.0, 1.0);
  options.prior_precision = Eigen::VectorXd::LinSpaced(F, 0.05, 0.5);
  const IrlResult fit = maxent_irl(t.mdp, t.demos, options);
  ASSERT_TRUE(fit.converged());
  MaxEntObjective objective(t.mdp, {demo_statistics(t.mdp, t.demos, RewardKind::State, "demos")});
  Eigen::VectorXd grad_r;
  objective.evaluate(fit.reward, &grad_r);
  const Eigen::VectorXd stationarity =
      t.mdp.features.transpose() * grad_r + options.prior_precision.cwiseProduct(fit.parameters - options.prior_mean);
  // L-BFGS stops at a relative loss change of 1e-12, which leaves a gradient of a few 1e-6; a prior
  // centred elsewhere (μ = 0) leaves O(0.1).
  EXPECT_LT(stationarity.lpNorm<Eigen::Infinity>(), 1e-4);
  EXPECT_GT((fit.parameters - options.prior_mean).norm(), 0.1);  // the demonstrations moved it
  options.prior_precision.setConstant(1e9);
  EXPECT_LT((maxent_irl(t.mdp, t.demos, options).parameters - options.prior_mean).lpNorm<Eigen::Infinity>(), 1e-6);
  options.prior_precision.resize(2);
  EXPECT_THROW(maxent_irl(t.mdp, t.demos, options), Error);
}

TEST(MaxEntIrl, RejectsLinearModelWithoutFeatures) {
  GridTaskFixture task(5, 2);
  task.mdp.features.resize(0, 0);
  task.mdp.feature_names.clear();
  IrlOptions options;
  options.model = RewardModelKind::Linear;
  EXPECT_THROW(maxent_irl(task.mdp, task.demos, options), Error);
}

TEST(Lbfgs, MinimisesRosenbrock) {
  const SmoothObjective f = [](const Eigen::VectorXd& x, Eigen::VectorXd* g) {
    const double a = 1 - x[0], b = x[1] - x[0] * x[0];
    g->resize(2);
    (*g)[0] = -2 * a - 400 * x[0] * b;
    (*g)[1] = 200 * b;
    return a * a + 100 * b * b;
  };
  LbfgsOptions options;
  options.max_iterations = 500;
  options.gradient_tolerance = 1e-9;
  options.loss_tolerance = 0;
  const LbfgsResult result = minimize_lbfgs(f, Eigen::Vector2d(-1.2, 1.0), options);
  EXPECT_TRUE(result.converged()) << describe(result.stop);
  EXPECT_NEAR(result.x[0], 1.0, 1e-6);
  EXPECT_NEAR(result.x[1], 1.0, 1e-6);
  EXPECT_TRUE(std::is_sorted(result.loss_curve.rbegin(), result.loss_curve.rend()));
}

TEST(Lbfgs, RefusesOptionsOutOfRangeNamingTheField) {
  const SmoothObjective square = [](const Eigen::VectorXd& x, Eigen::VectorXd* g) {
    *g = 2 * x;
    return x.squaredNorm();
  };
  const std::vector<std::pair<std::string, std::function<void(LbfgsOptions&)>>> cases{
      {"max_iterations", [](LbfgsOptions& o) { o.max_iterations = -1; }},
      {"memory", [](LbfgsOptions& o) { o.memory = 0; }},
      {"gradient_tolerance", [](LbfgsOptions& o) { o.gradient_tolerance = NAN; }},
      {"loss_tolerance", [](LbfgsOptions& o) { o.loss_tolerance = -1; }},
      {"max_line_search_steps", [](LbfgsOptions& o) { o.max_line_search_steps = 0; }}};
  for (const auto& [field, spoil] : cases) {
    LbfgsOptions options;
    spoil(options);
    try {
      minimize_lbfgs(square, Eigen::VectorXd::Ones(2), options);
      ADD_FAILURE() << field << " accepted";
    } catch (const Error& e) {
      EXPECT_EQ(e.field(), field);
    }
  }
  // The defaults are in range.
  EXPECT_TRUE(minimize_lbfgs(square, Eigen::VectorXd::Ones(2), {}).converged());
}

TEST(Lbfgs, ReportsTheIterationLimitAsAnOutcome) {
  const SmoothObjective f = [](const Eigen::VectorXd& x, Eigen::VectorXd* g) {
    *g = 2 * x;
    return x.squaredNorm();
  };
  LbfgsOptions options;
  options.max_iterations = 0;
  const LbfgsResult result = minimize_lbfgs(f, Eigen::Vector3d(1, 2, 3), options);
  EXPECT_EQ(result.stop, LbfgsStop::IterationLimit);
  EXPECT_FALSE(result.converged());
}

}  // namespace
}  // namespace intent::irl
