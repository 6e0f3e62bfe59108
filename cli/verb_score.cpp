// intent score: how good a reward is, under the task's true reward.

#include <cstdio>
#include <memory>

#include <nlohmann/json.hpp>

#include "cli/task_input.hpp"
#include "cli/verbs.hpp"
#include "intent/common/error.hpp"
#include "intent/irl/metrics.hpp"
#include "intent/worlds/demonstrations.hpp"
#include "intent/worlds/reward_io.hpp"

namespace intent::cli {

void add_score_verb(CLI::App& app) {
  struct Args {
    TaskInput task;
    std::string reward, demos;
  };
  auto args = std::make_shared<Args>();
  CLI::App* verb = app.add_subcommand(
      "score",
      "Score a reward: EVD under the true reward, success rate (worlds with a goal), action NLL of held-out demos.\n"
      "Prints one JSON object on stdout.");
  args->task.add_options(*verb);
  verb->add_option("--reward", args->reward, "Reward to score (intent.reward)")->required();
  verb->add_option("--demos", args->demos, "Held-out demonstrations for the action NLL (intent.demos)");
  verb->callback([args] {
    TaskInput& task = args->task;
    task.load();
    const worlds::RewardFile reward = worlds::read_reward(args->reward);
    worlds::check_reward_fits(reward, task.mdp, args->reward, task.source());
    nlohmann::json score = nlohmann::json::object();
    if (task.mdp.reward.size() > 0)
      score["evd"] = irl::expected_value_difference(task.mdp, task.mdp.reward, reward.values);
    if (task.scene && task.scene->task)
      score["success"] = irl::success_rate(task.mdp, reward.values, worlds::goal_cells(*task.scene),
                                           worlds::obstacle_cells(*task.scene));
    if (!args->demos.empty()) {
      const worlds::Demonstrations demos = worlds::read_demos(args->demos);
      worlds::check_demos_fit(demos, task.mdp, args->demos);
      score["nll"] = irl::demo_action_nll(task.mdp, reward.values, demos);
    }
    if (score.empty())
      throw Error(task.source(), "reward",
                  "nothing to score: the MDP has no true reward (for EVD) and no --demos were given (for NLL)");
    std::printf("%s\n", score.dump().c_str());
  });
}

}  // namespace intent::cli
