// intent demos: expert demonstrations of a world's (or MDP's) true reward.

#include <cstdio>
#include <memory>

#include "cli/task_input.hpp"
#include "cli/verbs.hpp"
#include "intent/common/error.hpp"
#include "intent/common/rng.hpp"
#include "intent/irl/experts.hpp"
#include "intent/worlds/demonstrations.hpp"
#include "intent/worlds/png.hpp"
#include "intent/worlds/render_grid.hpp"

namespace intent::cli {

void add_demos_verb(CLI::App& app) {
  struct Args {
    TaskInput task;
    int count = 8;
    std::string policy = "optimal";
    double rationality = 1.0;
    std::uint64_t seed = 0;
    std::string out, png;
  };
  auto args = std::make_shared<Args>();
  CLI::App* verb = app.add_subcommand("demos", "Record expert demonstrations of the true reward");
  args->task.add_options(*verb);
  verb->add_option("--count", args->count, "Number of trajectories")->capture_default_str();
  verb->add_option("--policy", args->policy, "optimal: greedy; soft: sampled from the MaxEnt policy")
      ->check(CLI::IsMember({"optimal", "soft"}))
      ->capture_default_str();
  CLI::Option* rationality =
      verb->add_option("--rationality", args->rationality,
                       "With --policy soft: beta > 0 of pi ~ exp(beta Q) (1: the MaxEnt model; smaller: noisier; "
                       "large: near optimal)")
          ->capture_default_str();
  verb->add_option("--seed", args->seed, "Random seed for starts, slips and soft actions")->capture_default_str();
  verb->add_option("--out", args->out, "Output demonstrations (intent.demos)")->required();
  verb->add_option("--png", args->png, "Also write a picture of the trajectories (grid tasks)");
  verb->callback([args, rationality] {
    if (rationality->count() > 0 && args->policy != "soft")
      throw Error("", "--rationality", "only the soft expert has one: give --policy soft");
    check_output_path(args->out, "--out");
    check_output_path(args->png, "--png");
    TaskInput& task = args->task;
    task.load();
    if (task.mdp.reward.size() == 0)
      throw Error(task.source(), "reward", "demonstrations need the true reward, and this MDP has none");
    // Worlds: any cell but goals and obstacles; MDPs: drawn from "start".
    const std::vector<int> starts = task.scene ? worlds::start_cells(*task.scene) : std::vector<int>{};
    Rng rng(args->seed);
    worlds::Demonstrations demos =
        irl::sample_demonstrations(task.mdp, task.mdp.reward, irl::parse_expert_kind(args->policy, "--policy"),
                                   args->count, starts, rng, args->rationality);
    demos.world = task.source();
    worlds::write_demos(args->out, demos);
    if (args->png.empty()) return;
    if (task.scene) {
      cv::Mat img = worlds::render_scene(*task.scene);
      worlds::draw_trajectories(img, demos, task.scene->size);
      worlds::write_png(args->png, img);
    } else if (task.mdp.grid_rows > 0) {
      worlds::write_png(args->png, worlds::render_reward(task.mdp.reward, task.mdp.grid_rows, task.mdp.grid_cols,
                                                         nullptr, "true reward and demonstrations", &demos));
    } else {
      std::fprintf(stderr, "intent: notice: %s has no grid layout, so no picture is drawn (--png skipped)\n",
                   task.source().c_str());
    }
  });
}

}  // namespace intent::cli
