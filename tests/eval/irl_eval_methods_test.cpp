// The IRL protocol's methods on the shipped priors: the sprite prior, adapted to
// held-out tasks, carries what training learned (a random model of its
// architecture does not), and the ceilings (the role oracle, the tied prior) find
// the goal of unseen types.

#include <algorithm>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "intent/common/rng.hpp"
#include "intent/eval/irl_eval.hpp"
#include "intent/irl/experts.hpp"
#include "intent/irl/mandril/mandril.hpp"
#include "intent/irl/metrics.hpp"
#include "intent/worlds/grid_tasks.hpp"
#include "intent/worlds/sprite_tasks.hpp"

namespace intent::eval {
namespace {

using irl::mandril::RewardPrior;
using irl::mandril::TaskFamily;

worlds::Demonstrations optimal_demos(const worlds::GridScene& scene, int k, std::uint64_t seed) {
  const worlds::TabularMdp mdp = worlds::grid_mdp(scene);
  Rng rng(seed);
  return irl::sample_demonstrations(mdp, mdp.reward, irl::ExpertKind::Optimal, k, worlds::start_cells(scene), rng);
}

TEST(ShippedPrior, BeatsARandomModelOfTheSameArchitectureOnHeldOutTasks) {
  // The prior in data/priors, adapted to 4 demonstrations of held-out tasks
  // (test-seen and test-unseen) with its own step sizes and count, against a
  // random model of its architecture fitted to them from scratch (Adam, 100
  // steps): the shipped file must carry what training learned.
  const RewardPrior prior = RewardPrior::load(std::string(INTENT_SOURCE_DIR) + "/data/priors/sprite.pt");
  EXPECT_EQ(prior.inner_steps(), 50);  // its "adaptation_steps", written before the key was "test_steps"
  const std::string arch = prior.metadata().at("model").at("architecture");
  for (const char* setting : {"test-seen", "test-unseen"}) {
    IrlEvalConfig config;
    config.setting = setting;
    config.tasks = 8;
    double evd = 0.0, random_evd = 0.0, success = 0.0;
    int j = 0;
    for (const worlds::MetaTask& t : evaluated_environments(config)) {
      const worlds::Demonstrations demos = optimal_demos(t.support, 4, 100 + j);
      const worlds::TabularMdp b = worlds::grid_mdp(t.query);
      const RewardPrior random = RewardPrior::random(arch, t.support, 50 + j++, 0.1);
      const Eigen::VectorXd r = prior.adapted(t.support, demos).reward(t.query);  // its own step count
      evd += irl::expected_value_difference(b, b.reward, r) / config.tasks;
      success += irl::success_rate(b, r, worlds::goal_cells(t.query), worlds::obstacle_cells(t.query)) / config.tasks;
      const Eigen::VectorXd fitted = random.adapted(t.support, demos, {100, 0.01, true}).reward(t.query);
      random_evd +=
          irl::expected_value_difference(b, b.reward, fitted.allFinite() ? fitted : 0 * fitted) / config.tasks;
    }
    EXPECT_LT(evd, 2.0) << setting;
    EXPECT_LT(evd, 0.5 * random_evd) << setting << ": EVD " << evd << ", random " << random_evd;
    EXPECT_GT(success, 0.8) << setting;
  }
}

TEST(TypedPrior, TheRoleOracleAndTheTiedPriorFindTheGoalOfUnseenTypes) {
  // The ceilings of eval irl: on held-out goal types with random counts, from 4 demonstrations.
  IrlEvalConfig config;
  config.family = TaskFamily::Grid;
  config.setting = "test-unseen";
  config.counts = worlds::ObjectCounts::Random;
  config.methods = {"oracle-roles", "tied-linear"};
  config.shots = {4};
  config.tasks = 4;
  config.tuning_tasks = 4;  // the tied prior tunes 72 candidates on each: most of the test's cost
  const IrlEvalReport report = evaluate_irl(config);
  ASSERT_EQ(report.rows.size(), 8u);
  const std::vector<worlds::MetaTask> tasks = evaluated_environments(config);
  for (const IrlEvalRow& row : report.rows) {
    const std::vector<int> goals = worlds::goal_cells(tasks[row.task].query);
    EXPECT_NE(std::find(goals.begin(), goals.end(), row.argmax), goals.end()) << row.method << " " << row.task;
    EXPECT_GT(row.success, 0.9) << row.method << " " << row.task;
  }
}

}  // namespace
}  // namespace intent::eval
