// intent world: make a world (scene, task, true reward) from a seed, or
// rearrange an existing one.

#include <memory>

#include "cli/task_input.hpp"
#include "cli/verbs.hpp"
#include "intent/common/error.hpp"
#include "intent/worlds/grid_world.hpp"
#include "intent/worlds/mdp_io.hpp"
#include "intent/worlds/meta_tasks.hpp"
#include "intent/worlds/nav2d.hpp"
#include "intent/worlds/png.hpp"
#include "intent/worlds/render_grid.hpp"
#include "intent/worlds/world_generation.hpp"
#include "intent/worlds/world_io.hpp"

namespace intent::cli {

void add_world_verb(CLI::App& app) {
  struct Args {
    std::string family = "grid";
    std::string split = "train";
    std::string rearrange, from;
    int walls = 3;
    worlds::GridWorldConfig config;
    std::string out, png, mdp_out;
  };
  auto args = std::make_shared<Args>();
  CLI::App* verb = app.add_subcommand(
      "world",
      "Make a world: a scene with a task and its true reward.\n"
      "  grid:   terrain and numbered objects; features are one-hot terrain and object type. Without --split,\n"
      "          any of the object types in any role; with it, the meta-learning split's tasks (types 6 and 7\n"
      "          held out of train; test-seen: reserved combinations of 0-5; test-unseen: 6 or 7 is the goal),\n"
      "          laid out so that the goal is reachable from every non-obstacle cell.\n"
      "  sprite: the same scene model drawn with 100 sprites over textured terrain (what a reward CNN sees);\n"
      "          --split picks training sprites, unseen combinations of them, or held-out sprites.\n"
      "  nav2d:  an existing world (--from) with --walls solid walls added, the goal kept reachable from\n"
      "          every start cell; the scene keeps its family, the walls are for the planner (intent plan).\n"
      "With --rearrange, the same task with its objects moved and its terrain re-tiled.");
  auto* family = verb->add_option("--family", args->family, "Task family")
                     ->check(CLI::IsMember({"grid", "sprite", "nav2d"}))
                     ->capture_default_str();
  verb->add_option("--from", args->from, "nav2d: the world file to add walls to");
  verb->add_option("--walls", args->walls, "nav2d: number of walls to add")
      ->check(CLI::Range(0, 64))
      ->capture_default_str();
  verb->add_option("--size", args->config.size, "Grid size N (N x N cells)")->capture_default_str();
  verb->add_option("--seed", args->config.seed, "Random seed: same seed, same world")->capture_default_str();
  auto* split = verb->add_option("--split", args->split, "Meta-learning split: train, test-seen or test-unseen")
                    ->check(CLI::IsMember({"train", "test-seen", "test-unseen"}))
                    ->capture_default_str();
  verb->add_option("--rearrange", args->rearrange, "A world file to rearrange (same task, new layout)")
      ->excludes(family);
  verb->add_option("--slip", args->config.slip, "Probability that a move is replaced by another")
      ->capture_default_str();
  verb->add_option("--horizon", args->config.horizon, "Horizon T (0: 2N)")->capture_default_str();
  verb->add_option("--discount", args->config.discount, "Discount in [0, 1] (0: a myopic expert)")
      ->capture_default_str();
  verb->add_option("--object-types", args->config.n_object_types, "Grid worlds: number of object types")
      ->capture_default_str();
  add_counts_option(*verb, args->config.counts);
  verb->add_option("--out", args->out, "Output world file (intent.world)")->required();
  verb->add_option("--png", args->png, "Also write a picture of the world");
  verb->add_option("--mdp-out", args->mdp_out,
                   "Also write the world's tabular MDP (intent.mdp: transitions, start, horizon, discount, features\n"
                   "and the true reward), for what takes MDPs: intent infer --mdp, Python's intent.MDP.load");
  verb->callback([args, split] {
    check_output_path(args->out, "--out");
    check_output_path(args->png, "--png");
    check_output_path(args->mdp_out, "--mdp-out");
    worlds::GridScene scene;
    if (args->family == "nav2d") {
      if (args->from.empty())
        throw Error("", "--from", "--family nav2d adds walls to an existing world: give --from world.json");
      scene = worlds::read_world(args->from);
      worlds::add_walls(scene, args->walls, args->config.seed);
    } else if (!args->rearrange.empty()) {
      scene = worlds::rearrange(worlds::read_world(args->rearrange), args->config.seed);
    } else {
      worlds::WorldSpec spec{args->family, std::nullopt, args->config};
      if (split->count() > 0 || args->family == "sprite") spec.split = args->split;
      scene = worlds::generate_world(spec);
    }
    worlds::write_world(args->out, scene);
    if (!args->png.empty()) worlds::write_png(args->png, worlds::render_scene(scene));
    if (!args->mdp_out.empty()) worlds::write_mdp(args->mdp_out, worlds::grid_mdp(scene));
  });
}

}  // namespace intent::cli
