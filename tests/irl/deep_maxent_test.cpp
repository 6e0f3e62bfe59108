// Deep MaxEnt IRL: the MLP reward's pullback against central differences, the
// IRL loss's gradient through it, early stopping on held-out demonstrations,
// and the outcome the model exists for: on a reward that is nonlinear in the
// features, an mlp recovers what a linear reward cannot.

#include <algorithm>
#include <cmath>

#include <gtest/gtest.h>

#include "intent/common/error.hpp"
#include "intent/common/rng.hpp"
#include "intent/irl/experts.hpp"
#include "intent/irl/maxent.hpp"
#include "intent/irl/maxent_irl.hpp"
#include "intent/irl/metrics.hpp"
#include "intent/irl/mlp_reward.hpp"
#include "intent/worlds/objectworld.hpp"

namespace intent::irl {
namespace {

Eigen::VectorXd random_vector(int n, Rng& rng) {
  Eigen::VectorXd v(n);
  for (int i = 0; i < n; ++i) v[i] = rng.normal();
  return v;
}

TEST(MlpReward, PullbackMatchesCentralDifferences) {
  Rng rng(5);
  Eigen::MatrixXd features(12, 3);
  for (Eigen::Index i = 0; i < features.size(); ++i) features.data()[i] = 3.0 * rng.normal() + 1.0;
  for (const std::vector<int>& hidden : {std::vector<int>{5, 4}, std::vector<int>{7}, std::vector<int>{}}) {
    const MlpReward mlp(features, hidden);
    const Eigen::VectorXd theta = mlp.initial_parameters(3) + 0.3 * random_vector(mlp.n_parameters(), rng);
    const Eigen::VectorXd g = random_vector(mlp.n_states(), rng);
    const Eigen::VectorXd analytic = mlp.pullback(theta, g);
    ASSERT_EQ(analytic.size(), mlp.n_parameters());
    constexpr double h = 1e-6;
    for (int p = 0; p < mlp.n_parameters(); ++p) {
      Eigen::VectorXd plus = theta, minus = theta;
      plus[p] += h, minus[p] -= h;
      const double numeric = (g.dot(mlp.reward(plus)) - g.dot(mlp.reward(minus))) / (2 * h);
      EXPECT_NEAR(analytic[p], numeric, 1e-7 * std::max(1.0, std::abs(numeric)))
          << "parameter " << p << " of " << mlp.n_parameters() << ", " << hidden.size() << " hidden layers";
    }
  }
}

// Another world's features are read on the training features' scale: the
// same states give the same rewards, and shifted features give other rewards
// (standardising them anew would hide the shift).
TEST(MlpReward, AppliedToOtherFeaturesItKeepsTheTrainingStandardisation) {
  Rng rng(8);
  Eigen::MatrixXd features(10, 2);
  for (Eigen::Index i = 0; i < features.size(); ++i) features.data()[i] = 4.0 * rng.normal();
  const MlpReward mlp(features, {6});
  const Eigen::VectorXd theta = mlp.initial_parameters(2);
  EXPECT_LT((mlp.reward(theta, features) - mlp.reward(theta)).cwiseAbs().maxCoeff(), 1e-12);
  const Eigen::MatrixXd shifted = features.array() + 3.0;
  EXPECT_GT((mlp.reward(theta, shifted) - mlp.reward(theta)).cwiseAbs().maxCoeff(), 1e-3);
  EXPECT_THROW(mlp.reward(theta, Eigen::MatrixXd::Zero(10, 3)), intent::Error);
}

TEST(DeepMaxEnt, TheIrlLossGradientThroughTheMlpMatchesCentralDifferences) {
  worlds::ObjectWorldConfig config;
  config.size = 5;
  config.objects = 4;
  const worlds::TabularMdp mdp = worlds::objectworld(config);
  Rng rng(2);
  const worlds::Demonstrations demos = sample_demonstrations(mdp, mdp.reward, ExpertKind::Optimal, 4, {}, rng);
  MaxEntObjective objective(mdp, {demo_statistics(mdp, demos, RewardKind::State, "demos")});
  const MlpReward mlp(mdp.features, {6, 5});
  const Eigen::VectorXd theta = mlp.initial_parameters(1);
  Eigen::VectorXd grad_r;
  objective.evaluate(mlp.reward(theta), &grad_r);
  const Eigen::VectorXd analytic = mlp.pullback(theta, grad_r);
  constexpr double h = 1e-6;
  for (int p = 0; p < mlp.n_parameters(); ++p) {
    Eigen::VectorXd plus = theta, minus = theta;
    plus[p] += h, minus[p] -= h;
    const double numeric =
        (objective.evaluate(mlp.reward(plus), nullptr) - objective.evaluate(mlp.reward(minus), nullptr)) / (2 * h);
    EXPECT_NEAR(analytic[p], numeric, 1e-7 * std::max(1.0, std::abs(numeric))) << "parameter " << p;
  }
}

TEST(DeepMaxEnt, EarlyStoppingReturnsTheParametersOfTheLowestHeldOutLoss) {
  worlds::ObjectWorldConfig config;
  config.size = 8;
  const worlds::TabularMdp mdp = worlds::objectworld(config);
  Rng rng(4);
  const worlds::Demonstrations train = sample_demonstrations(mdp, mdp.reward, ExpertKind::Optimal, 4, {}, rng);
  const worlds::Demonstrations held_out = sample_demonstrations(mdp, mdp.reward, ExpertKind::Optimal, 4, {}, rng);
  IrlOptions options;
  options.model = RewardModelKind::Mlp;
  options.hidden = {16, 16};
  options.l2 = 1e-4;  // weak: the fit overfits four demonstrations, so the held-out loss turns up
  options.patience = 5;
  const IrlResult fit = maxent_irl(mdp, train, options, "train", &held_out);
  ASSERT_FALSE(fit.validation_curve.empty());
  const auto lowest = std::min_element(fit.validation_curve.begin(), fit.validation_curve.end());
  EXPECT_EQ(fit.best_iteration, lowest - fit.validation_curve.begin());
  MaxEntObjective held_out_loss(mdp, {demo_statistics(mdp, held_out, RewardKind::State, "held out")});
  EXPECT_NEAR(held_out_loss.evaluate(fit.reward, nullptr), *lowest, 1e-9);
  // It stopped on the validation loss, `patience` iterations after its minimum, well before the limit.
  EXPECT_EQ(fit.stop, LbfgsStop::Stopped);
  EXPECT_EQ(fit.iterations, fit.best_iteration + options.patience);
  EXPECT_LT(fit.iterations, options.max_iterations);
}

// ObjectWorld's reward is a conjunction of distance thresholds. Over four
// 12 x 12 worlds with 16 optimal demonstrations each, the mlp's greedy policy
// loses clearly less value than the linear reward's (measured: mean EVD 0.99
// vs 1.76; on 16 x 16 worlds `intent eval deep-irl` measures 1.06 vs 3.49,
// data/irl/deep-irl/summary.md).
TEST(DeepMaxEnt, OnARewardNonlinearInTheFeaturesAnMlpLosesLessValueThanALinearReward) {
  double mlp_evd = 0.0, linear_evd = 0.0;
  for (std::uint64_t seed = 1; seed <= 4; ++seed) {
    worlds::ObjectWorldConfig config;
    config.size = 12;
    config.objects = 10;
    config.seed = seed;
    const worlds::TabularMdp mdp = worlds::objectworld(config);
    Rng rng(seed + 100);
    const worlds::Demonstrations demos = sample_demonstrations(mdp, mdp.reward, ExpertKind::Optimal, 16, {}, rng);
    IrlOptions options;
    options.l2 = 0.1;
    options.model = RewardModelKind::Linear;
    linear_evd += expected_value_difference(mdp, mdp.reward, maxent_irl(mdp, demos, options).reward);
    options.model = RewardModelKind::Mlp;
    mlp_evd += expected_value_difference(mdp, mdp.reward, maxent_irl(mdp, demos, options).reward);
  }
  EXPECT_LT(mlp_evd, 0.75 * linear_evd) << "mlp " << mlp_evd / 4 << ", linear " << linear_evd / 4;
}

TEST(DeepMaxEnt, BadModelsAreRefusedNamingTheOption) {
  worlds::ObjectWorldConfig config;
  config.size = 4;
  worlds::TabularMdp mdp = worlds::objectworld(config);
  Rng rng(1);
  const worlds::Demonstrations demos = sample_demonstrations(mdp, mdp.reward, ExpertKind::Optimal, 2, {}, rng);
  IrlOptions options;
  options.model = RewardModelKind::Mlp;
  options.hidden = {8, 0};
  try {
    maxent_irl(mdp, demos, options);
    FAIL() << "a zero-width layer was accepted";
  } catch (const Error& e) {
    EXPECT_EQ(e.field(), "hidden") << e.what();
  }
  options.hidden = {8};
  mdp.features.resize(mdp.n_states, 0);
  try {
    maxent_irl(mdp, demos, options);
    FAIL() << "an MDP without features was accepted";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("mlp reward needs per-state features"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace intent::irl
