// The meta-test protocol's discipline: the baselines are tuned on tasks of the
// training split only, never on the tasks evaluated (nor their combinations).

#include <gtest/gtest.h>

#include "irl/mandril/evaluate.hpp"
#include "worlds/sprite_tasks.hpp"
#include "worlds/sprites.hpp"

namespace intent::irl::mandril {
namespace {

TEST(EvalIrl, TunesBaselinesOnTrainingSplitTasksOnly) {
  for (const char* setting : {"test-seen", "test-unseen"}) {
    EvalConfig config;
    config.setting = setting;
    config.tasks = 16;
    config.tuning_tasks = 16;
    const std::vector<worlds::MetaTask> evaluated = evaluated_environments(config), tuning = tuning_environments(config);
    ASSERT_EQ(tuning.size(), 16u);
    for (const worlds::MetaTask& t : tuning) {
      EXPECT_EQ(t.support.split, "train") << setting;
      const worlds::GridTask& task = *t.support.task;
      for (int sprite : {task.goal_type, task.obstacle_types[0], task.obstacle_types[1]})
        EXPECT_FALSE(worlds::is_held_out_sprite(sprite)) << setting;
      EXPECT_FALSE(worlds::is_test_seen_combination(task.goal_type, task.obstacle_types[0], task.obstacle_types[1]))
          << setting;
    }
    for (const worlds::MetaTask& t : evaluated) {
      EXPECT_EQ(t.support.split, setting);
      const worlds::GridTask& task = *t.support.task;
      if (std::string(setting) == "test-unseen")
        EXPECT_TRUE(worlds::is_held_out_sprite(task.goal_type));
      else
        EXPECT_TRUE(worlds::is_test_seen_combination(task.goal_type, task.obstacle_types[0], task.obstacle_types[1]));
    }
  }
}

}  // namespace
}  // namespace intent::irl::mandril
