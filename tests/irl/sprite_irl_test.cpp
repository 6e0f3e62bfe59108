// SpriteWorld environments under the solver: experts solve them, and tabular
// MaxEnt IRL on their demonstrations finds the goal (the true reward and the
// demonstrations agree).

#include <algorithm>

#include <gtest/gtest.h>

#include "intent/irl/experts.hpp"
#include "intent/irl/maxent_irl.hpp"
#include "intent/irl/metrics.hpp"
#include "intent/worlds/sprite_tasks.hpp"
#include "intent/worlds/sprites.hpp"

namespace intent::irl {
namespace {

using worlds::start_cells;

TEST(SpriteEnvironments, OptimalExpertsReachTheGoalFromEveryStartAvoidingObstacles) {
  const worlds::SpriteTaskStream stream(3, worlds::TaskSplit::Train);
  for (std::uint64_t i = 0; i < 40; ++i) {
    const worlds::MetaTask m = stream.task(0, i);
    for (const worlds::GridScene* scene : {&m.support, &m.query}) {
      const auto mdp = worlds::grid_mdp(*scene);
      const auto goals = worlds::goal_cells(*scene), obstacles = worlds::obstacle_cells(*scene);
      EXPECT_DOUBLE_EQ(success_rate(mdp, mdp.reward, goals, obstacles), 1.0) << "task " << i;
      Rng rng(i);
      const auto demos = sample_demonstrations(mdp, mdp.reward, ExpertKind::Optimal, 4, start_cells(*scene), rng);
      for (const auto& t : demos.trajectories) {
        EXPECT_EQ(t.states.back(), goals[0]);
        for (int s : t.states) EXPECT_EQ(std::count(obstacles.begin(), obstacles.end(), s), 0) << "task " << i;
      }
    }
  }
}

TEST(SpriteEnvironments, TabularMaxEntIrlRecoversTheGoal) {
  for (worlds::TaskSplit split : {worlds::TaskSplit::Train, worlds::TaskSplit::TestUnseen}) {
    for (std::uint64_t seed = 1; seed <= 5; ++seed) {
      const worlds::GridScene scene = worlds::generate_sprite_world(split, {}, seed);
      const auto mdp = worlds::grid_mdp(scene);
      ASSERT_EQ(mdp.features.cols(), 2 + worlds::kSprites);  // one-hot terrain, one-hot sprite
      Rng rng(seed);
      const auto demos = sample_demonstrations(mdp, mdp.reward, ExpertKind::Optimal, 16, start_cells(scene), rng);
      const IrlResult fit = maxent_irl(mdp, demos, IrlOptions{});
      Eigen::Index best;
      fit.reward.maxCoeff(&best);
      EXPECT_EQ(static_cast<int>(best), worlds::goal_cells(scene)[0]) << "seed " << seed;
      IrlOptions linear;
      linear.model = RewardModelKind::Linear;
      const IrlResult lin = maxent_irl(mdp, demos, linear);
      EXPECT_LT(expected_value_difference(mdp, mdp.reward, lin.reward),
                0.1 * expected_value_difference(mdp, mdp.reward, Eigen::VectorXd::Zero(mdp.n_states)))
          << "seed " << seed;
    }
  }
}

}  // namespace
}  // namespace intent::irl
