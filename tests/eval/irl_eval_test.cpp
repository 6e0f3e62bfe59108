// The meta-test protocol's discipline: the baselines are tuned on tasks of the
// training split only, never on the tasks evaluated (nor their combinations).

#include <gtest/gtest.h>

#include "intent/eval/irl_eval.hpp"
#include "intent/worlds/grid_tasks.hpp"
#include "intent/worlds/sprite_tasks.hpp"
#include "intent/worlds/sprites.hpp"

namespace intent::eval {

using irl::mandril::TaskFamily;

namespace {

TEST(EvalIrl, TunesBaselinesOnTrainingSplitTasksOnly) {
  for (TaskFamily family : {TaskFamily::Sprite, TaskFamily::Grid})
    for (const char* setting : {"test-seen", "test-unseen"}) {
      IrlEvalConfig config;
      config.family = family;
      config.setting = setting;
      config.tasks = 16;
      config.tuning_tasks = 16;
      auto held_out = [&](int type) {
        return family == TaskFamily::Sprite ? worlds::is_held_out_sprite(type) : worlds::is_held_out_grid_type(type, 8);
      };
      const std::string where = to_string(family) + " " + setting;
      const std::vector<worlds::MetaTask> evaluated = evaluated_environments(config),
                                          tuning = tuning_environments(config);
      ASSERT_EQ(tuning.size(), 16u);
      for (const worlds::MetaTask& t : tuning) {
        EXPECT_EQ(t.support.split, "train") << where;
        EXPECT_EQ(t.support.family, to_string(family)) << where;
        const worlds::GridTask& task = *t.support.task;
        for (int type : {task.goal_type, task.obstacle_types[0], task.obstacle_types[1]})
          EXPECT_FALSE(held_out(type)) << where;
        EXPECT_FALSE(worlds::is_test_seen_combination(task.goal_type, task.obstacle_types[0], task.obstacle_types[1]))
            << where;
      }
      for (const worlds::MetaTask& t : evaluated) {
        EXPECT_EQ(t.support.split, setting);
        const worlds::GridTask& task = *t.support.task;
        if (std::string(setting) == "test-unseen")
          EXPECT_TRUE(held_out(task.goal_type)) << where;
        else
          EXPECT_TRUE(worlds::is_test_seen_combination(task.goal_type, task.obstacle_types[0], task.obstacle_types[1]))
              << where;
      }
    }
}

}  // namespace
}  // namespace intent::eval
