// Typed priors meta-trained by implicit gradients (iMAML): a learned Gaussian over w, b and u whose
// MAP is the test-time rule. Meta-training on noisy and slipping demonstrators improves the MAP on
// held-out types over the prior it started from; the MAP converges where gradient steps of too large a
// size diverge; the posterior gives a type the demonstrations never saw exactly the learned prior's
// variance, and shrinks on a seen type as K grows.

#include <algorithm>
#include <vector>

#include <gtest/gtest.h>
#include <torch/torch.h>

#include "intent/common/rng.hpp"
#include "intent/common/statistics.hpp"
#include "intent/irl/experts.hpp"
#include "intent/irl/mandril/mandril.hpp"
#include "intent/irl/mandril/reward_model.hpp"
#include "intent/irl/maxent.hpp"
#include "intent/irl/metrics.hpp"
#include "intent/worlds/grid_tasks.hpp"
#include "tests/support/temp_dir.hpp"

namespace intent::irl::mandril {
namespace {

MetaTrainConfig implicit_config(int iterations) {
  MetaTrainConfig c;
  c.family = TaskFamily::Grid;
  c.architecture = "typed";
  c.outer = OuterGradient::Implicit;
  c.counts = worlds::ObjectCounts::Random;
  c.demonstrators = {parse_demonstrator("soft:1"), parse_demonstrator("optimal")};
  c.slips = {0.0, 0.1};
  c.support_demos = {1, 4};
  c.query = QueryLoss::Return;
  c.iterations = iterations;
  c.meta_batch = 8;
  c.outer_lr = 0.1;
  c.validation_every = 0;
  c.threads = 1;
  c.seed = 5;
  return c;
}

RewardPrior implicit_prior(const testing::TempDir& dir, int iterations) {
  const std::string path = dir.file("implicit-" + std::to_string(iterations) + ".pt");
  meta_train(implicit_config(iterations), path, false);
  return RewardPrior::load(path);
}

struct HeldOutTask {
  worlds::GridScene a, b;
  worlds::Demonstrations demos;
};

// Held-out object types, demonstrated by the soft expert at β = 1.
HeldOutTask held_out_task(std::uint64_t seed, int k) {
  worlds::GridWorldConfig config;
  config.seed = seed;
  config.counts = worlds::ObjectCounts::Random;
  HeldOutTask t{worlds::generate_grid_split_world(worlds::TaskSplit::TestUnseen, config), {}, {}};
  t.b = worlds::rearrange(t.a, seed + 1);
  const worlds::TabularMdp mdp = worlds::grid_mdp(t.a);
  Rng rng(seed + 2);
  t.demos = sample_demonstrations(mdp, mdp.reward, ExpertKind::Soft, k, worlds::start_cells(t.a), rng, 1.0);
  return t;
}

double evd_in_b(const HeldOutTask& t, const Eigen::VectorXd& reward) {
  const worlds::TabularMdp b = worlds::grid_mdp(t.b);
  return expected_value_difference(b, b.reward, reward);
}

TEST(ImplicitPrior, MetaTrainingImprovesTheMapOnHeldOutTypesOverThePriorItStartedFrom) {
  testing::TempDir dir;
  const RewardPrior start = implicit_prior(dir, 1), trained = implicit_prior(dir, 60);
  ASSERT_TRUE(trained.has_learned_precision());
  std::vector<double> before, after;
  for (std::uint64_t seed = 100; seed < 124; ++seed) {
    const HeldOutTask t = held_out_task(seed, 4);
    before.push_back(evd_in_b(t, start.map_adapted(t.a, t.demos).reward(t.b)));
    after.push_back(evd_in_b(t, trained.map_adapted(t.a, t.demos).reward(t.b)));
  }
  // The median: soft demonstrators at β = 1 make a few tasks hopeless at any prior, and they move a mean of 24.
  EXPECT_LT(quantile(after, 0.5), 0.8 * quantile(before, 0.5))
      << "mean " << mean_ci(before).first << " -> " << mean_ci(after).first;
}

TEST(ImplicitPrior, ItsMapConvergesWhereGradientStepsOfTooLargeASizeDiverge) {
  testing::TempDir dir;
  const RewardPrior prior = implicit_prior(dir, 1);
  const HeldOutTask t = held_out_task(120, 16);
  Adaptation large;
  large.steps = 30;
  large.lr = 20.0;
  const Eigen::VectorXd stepped = prior.adapted(t.a, t.demos, large).reward(t.a);
  const RewardPrior map = prior.map_adapted(t.a, t.demos);
  const nlohmann::json& how = map.metadata().at("adaptation");
  EXPECT_TRUE(how.at("converged").get<bool>());
  EXPECT_LE(how.at("gradient_norm").get<double>(), 1e-6);
  EXPECT_EQ(how.at("prior").get<std::string>(), "learned");
  // The demonstrations' negative log-likelihood in A: the MAP trades it against the prior and lands near its
  // minimum; the oversized steps overshoot it, and end far above.
  const worlds::TabularMdp a = worlds::grid_mdp(t.a);
  MaxEntObjective nll(a, {demo_statistics(a, t.demos)});
  const double map_nll = nll.evaluate(map.reward(t.a), nullptr);
  const double stepped_nll = stepped.allFinite() ? nll.evaluate(stepped, nullptr) : INFINITY;
  EXPECT_GT(stepped_nll, map_nll + 1.0) << "gradient steps of size 20 did not diverge: NLL " << stepped_nll
                                        << " against the MAP's " << map_nll;
}

// The learned precision of tensor j ("prior.precision.j") of the prior file at `path`, element 0.
double learned_precision(const std::string& path, int j) {
  for (const auto& [name, t] : load_model(path).extra)
    if (name == "prior.precision." + std::to_string(j)) return t.view(-1)[0].item<double>();
  ADD_FAILURE() << "no prior.precision." << j;
  return 0.0;
}

torch::Tensor saved_covariance(const RewardPrior& posterior, const testing::TempDir& dir) {
  posterior.save(dir.file("posterior.pt"), nullptr);
  for (const auto& [name, t] : load_model(dir.file("posterior.pt")).extra)
    if (name == "posterior.covariance") return t;
  return {};
}

TEST(ImplicitPrior, ItsPosteriorGivesAnUnseenTypeThePriorVarianceAndShrinksOnASeenOneAsKGrows) {
  testing::TempDir dir;
  implicit_prior(dir, 20);
  const std::string path = dir.file("implicit-20.pt");
  const RewardPrior prior = RewardPrior::load(path);
  const HeldOutTask few = held_out_task(130, 1), many = held_out_task(130, 16);
  const worlds::GridScene& a = few.a;
  int absent = -1;
  for (int t = 0; t < a.n_object_types && absent < 0; ++t)
    if (std::find(a.object.begin(), a.object.end(), t) == a.object.end()) absent = t;
  ASSERT_GE(absent, 0);
  const int goal = a.task->goal_type, terrain = a.n_terrain_types();
  const torch::Tensor c1 = saved_covariance(prior.map_adapted(a, few.demos).with_posterior(a, few.demos, 0.0), dir);
  const torch::Tensor c16 = saved_covariance(prior.map_adapted(a, many.demos).with_posterior(a, many.demos, 0.0), dir);
  ASSERT_TRUE(c1.defined() && c16.defined());
  const int u_absent = terrain + 1 + absent, u_goal = terrain + 1 + goal;
  const double prior_variance = 1.0 / learned_precision(path, 2);
  EXPECT_NEAR(c1[u_absent][u_absent].item<double>(), prior_variance, 1e-9 * prior_variance);
  EXPECT_NEAR(c16[u_absent][u_absent].item<double>(), prior_variance, 1e-9 * prior_variance);
  EXPECT_LT(c16[u_goal][u_goal].item<double>(), c1[u_goal][u_goal].item<double>());
  EXPECT_LT(c1[u_goal][u_goal].item<double>(), prior_variance);
}

}  // namespace
}  // namespace intent::irl::mandril
