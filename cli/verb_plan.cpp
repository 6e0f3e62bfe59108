// intent plan: plan with an inferred objective. Either in a world, over the
// cost field of a reward (inferred or true), with OMPL and Ipopt; or in a
// tabletop scene, moving one object to where a goal classifier says success is.

#include <cstdio>
#include <memory>
#include <sstream>

#include <nlohmann/json.hpp>

#include "cli/planner_options.hpp"
#include "cli/task_input.hpp"
#include "cli/torch_seams.hpp"
#include "cli/verbs.hpp"
#include "intent/common/error.hpp"
#include "intent/common/json_reader.hpp"
#include "intent/irl/laplace.hpp"
#include "intent/planning/goal_search.hpp"
#include "intent/planning/path_io.hpp"
#include "intent/planning/render_plan.hpp"
#include "intent/worlds/grid_world.hpp"
#include "intent/worlds/png.hpp"
#include "intent/worlds/render_grid.hpp"
#include "intent/worlds/reward_io.hpp"
#include "intent/worlds/tabletop.hpp"
#include "intent/worlds/world_io.hpp"

namespace intent::cli {
namespace {

Eigen::Vector2d parse_point(const std::string& text, const std::string& option) {
  std::istringstream in(text);
  double x = 0, y = 0;
  char comma = 0;
  if (!(in >> x >> comma >> y) || comma != ',' || !in.eof() || !std::isfinite(x) || !std::isfinite(y))
    throw Error("", option, "expected x,y (cells), got '" + text + "'");
  return {x, y};
}

std::string format_cost(double c) {
  char text[32];
  std::snprintf(text, sizeof text, "%.3f", c);
  return text;
}

// What both modes report: the path file, the picture, one summary line, and exit 1 when no path was found.
void finish(const planning::WorldPlan& plan, const std::string& robot, double tolerance, nlohmann::json extra,
            const std::string& out, const std::string& png, const cv::Mat& picture) {
  nlohmann::json document = planning::path_to_json(plan, robot, tolerance);
  for (auto& [key, value] : extra.items()) document[key] = value;
  planning::write_path(out, document);
  if (!png.empty()) worlds::write_png(png, picture);
  if (!plan.plan.solved()) {
    std::fprintf(stderr, "intent: no path: %s\n", plan.plan.message().c_str());
    exit_status() = 1;
    return;
  }
  std::string line = planning::to_string(plan.plan.planner) + ": cost " + format_cost(plan.plan.cost);
  if (plan.refined)
    line += plan.refined->refined() ? ", refined " + format_cost(plan.refined->cost)
                                    : ", not refined (" + plan.refined->message() + ")";
  std::printf("%s, %zu waypoints\n", line.c_str(), plan.path().size());
}

// The options of both modes; the callback parses them into the libraries' types.
struct PlanArgs {
  std::string world, reward, scene;
  std::string start, goal, out, png;
  bool true_reward = false;
  PlannerArgs planner_args;
  double tolerance = 0.25, risk = 0.0;
  std::uint64_t seed = 0;
  int movable = -1, movable_type = -1;  // -1, -1: the object the goal model's goal is about
  planning::GoalSearchOptions search;
};

// The reward of a world-mode plan: the world's true one, or --reward's (with --risk, its lower bound).
Eigen::VectorXd world_reward(const PlanArgs& args, const worlds::GridScene& scene) {
  if (args.true_reward) {
    if (!scene.task) throw Error(args.world, "task", "--true-reward needs a world with a task");
    return worlds::true_reward(scene);
  }
  const worlds::RewardFile file = worlds::read_reward(args.reward);
  worlds::check_reward_fits(file, scene.cells(), worlds::state_digest(scene), args.reward, args.world);
  if (args.risk == 0) return file.values;
  if (file.sd.size() == 0)
    throw Error(args.reward, "sd", "--risk needs the reward's standard deviations (intent infer --uncertainty)");
  return irl::risk_averse_reward(file.values, file.sd, args.risk);
}

// --world: OMPL (or a grid rollout) over the reward's cost field, then Ipopt.
void plan_world(const PlanArgs& args) {
  if (args.reward.empty() && !args.true_reward) throw Error("", "--reward", "give --reward r.json or --true-reward");
  if (args.risk > 0 && args.true_reward) throw Error("", "--risk", "the true reward has no uncertainty to avoid");
  const worlds::GridScene scene = worlds::read_world(args.world);
  const Eigen::VectorXd values = world_reward(args, scene);
  planning::WorldPlanOptions options = args.planner_args.applied_to({});
  options.seed = args.seed, options.goal_tolerance = args.tolerance;
  if (!args.start.empty()) options.start = parse_point(args.start, "--start");
  if (!args.goal.empty()) options.goal = parse_point(args.goal, "--goal");
  const planning::WorldPlan plan = planning::plan_in_world(scene, values, options);
  const planning::CostField field = planning::world_cost_field(values, scene.size);
  const bool refined = plan.refined && plan.refined->refined();
  const std::string title = std::string(plan.plan.solved() ? "" : "NO PATH: " + plan.plan.message() + "  ") +
                            planning::to_string(plan.plan.planner) + "  cost " + format_cost(plan.cost()) +
                            (refined ? " (refined from " + format_cost(plan.plan.cost) + ")" : "") +
                            "  white: planner, orange: refined";
  nlohmann::json extra = {
      {"world", args.world}, {"reward", args.true_reward ? "true" : args.reward}, {"risk", args.risk}};
  finish(plan, args.planner_args.robot, args.tolerance, extra, args.out, args.png,
         args.png.empty() ? cv::Mat() : planning::render_plan(field, scene, plan, options.robot, title));
}

// --scene: CEM over the movable object's position with the goal classifier, then a path there.
void plan_scene(const PlanArgs& args) {
  if (args.goal.empty())
    throw Error("", "--goal", "--scene needs a goal classifier (--goal goal.pt, from intent goal learn)");
  const worlds::TabletopScene table = worlds::scene_from_json(read_json_file(args.scene), args.scene);
  const LoadedGoal goal = load_goal(args.goal);
  // --movable, --movable-type, else the objects the goal model's goal is about (a pooled FLO model names none: 0).
  std::vector<int> candidates{args.movable};
  if (args.movable_type >= 0) {
    const worlds::TableObject* found = table.find(args.movable_type);
    if (!found)
      throw Error(args.scene, "objects",
                  "no object of type " + std::to_string(args.movable_type) + " (--movable-type)");
    candidates = {static_cast<int>(found - table.objects.data())};
  } else if (args.movable < 0) {
    candidates = goal.subject_objects(table);
    if (candidates.empty()) candidates = {0};
  }
  if (candidates.front() >= static_cast<int>(table.objects.size()))
    throw Error(args.scene, "objects", "no object " + std::to_string(candidates.front()) + " (--movable)");
  const planning::SceneScorer& score = goal.score;
  planning::GoalSearchOptions search = args.search;
  const planning::WorldPlanOptions chosen = args.planner_args.applied_to({});
  search.seed = args.seed, search.planner = chosen.planner, search.time_s = chosen.time_s;
  search.refine = chosen.refine, search.planner_iterations = chosen.planner_iterations;
  int index = candidates.front();
  const planning::GoalSearchResult found = planning::search_goal_moving_any(table, candidates, score, search, index);
  nlohmann::json extra = {{"scene", args.scene},
                          {"goal_model", args.goal},
                          {"movable", index},
                          {"goal_score", found.score},
                          {"candidates_scored", found.candidates_scored},
                          {"units", "tabletop px / 8"},
                          {"goal_scene", worlds::scene_to_json(found.goal_scene)}};
  const cv::Mat picture = args.png.empty() ? cv::Mat() : planning::render_goal_search(table, found);
  std::printf("goal p(success) %.3f after %d candidates\n", found.score, found.candidates_scored);
  finish(found.plan, "disc:" + format_cost(worlds::kObjectRadius / planning::kTablePxPerUnit), 0.05, extra, args.out,
         args.png, picture);
}

}  // namespace

int& exit_status() {
  static int status = 0;
  return status;
}

void add_cem_options(CLI::App& verb, planning::GoalSearchOptions& search, const std::string& prefix) {
  verb.add_option("--population", search.population, prefix + "CEM candidates per iteration")->capture_default_str();
  verb.add_option("--elites", search.elites, prefix + "CEM elites")->capture_default_str();
  verb.add_option("--iterations", search.iterations, prefix + "CEM iterations")->capture_default_str();
  verb.add_option("--perturbations", search.perturbations,
                  prefix +
                      "Renderings per candidate in the objective (mean log p): the candidate, then moved by up\n"
                      "to --jitter px with another table texture, brightness and light")
      ->capture_default_str();
  verb.add_option("--jitter", search.jitter_px, prefix + "Largest move of a perturbation per axis, px")
      ->capture_default_str();
}

void add_plan_verb(CLI::App& app) {
  auto args = std::make_shared<PlanArgs>();
  CLI::App* verb = app.add_subcommand(
      "plan",
      "Plan with an inferred objective.\n"
      "  --world w.json (--reward r.json | --true-reward): a path for the robot from --start to the goal (the\n"
      "    highest-reward cell unless --goal), minimising the integral of c(x) = softplus(r_max - r(x)) + eps over "
      "the\n"
      "    bicubic interpolation of the per-cell reward, touching no solid of the world; OMPL, then Ipopt refinement.\n"
      "  --scene s.json --goal goal.pt: moves one object of a tabletop scene to where the goal classifier\n"
      "    (intent goal learn) scores success highest (cross-entropy method over its position), along a path\n"
      "    that touches no other object.\n"
      "Writes an intent.path file and, with --png, a picture. Exit 1 when no path is found (the file says why).");
  auto* world =
      verb->add_option("--world", args->world, "World file (intent.world), e.g. from intent world --family nav2d");
  auto* reward =
      verb->add_option("--reward", args->reward, "Reward to plan with (intent.reward), e.g. from intent infer");
  auto* true_reward = verb->add_flag("--true-reward", args->true_reward, "Plan with the world's true reward");
  verb->add_option("--risk", args->risk,
                   "World: plan on r - risk * sd (the reward's lower confidence bound; the goal stays the point\n"
                   "estimate's best cell); needs a --reward from intent infer --uncertainty (0: the point estimate)")
      ->capture_default_str();
  auto* scene = verb->add_option("--scene", args->scene, "Tabletop scene (intent.scene), e.g. from intent scenes");
  world->excludes(scene), reward->excludes(true_reward), reward->needs(world), true_reward->needs(world);
  add_planner_options(*verb, args->planner_args);
  verb->add_option("--start", args->start, "World start x,y in cells (default: the start cell farthest from the goal)");
  verb->add_option("--goal", args->goal,
                   "World: the goal x,y in cells (default: the centre of the highest-reward cell).\n"
                   "Scene: the adapted goal classifier (from intent goal learn), required");
  verb->add_option("--tolerance", args->tolerance, "World goal region radius, cells")->capture_default_str();
  auto* movable =
      verb->add_option("--movable", args->movable,
                       "Scene: index of the object to move (default: the object the goal model's top hypothesis\n"
                       "is about as its trunk reads the scene, e.g. A of near(A, B) and zone(A, z), then a\n"
                       "relation's other object if moving the first reaches no p >= 0.5; an anchored FLO\n"
                       "model: its detections in order of its subject weights; a pooled FLO model: 0)");
  verb->add_option("--movable-type", args->movable_type, "Scene: move the first object of this type instead")
      ->check(CLI::Range(0, worlds::kTabletopTypes - 1))
      ->excludes(movable);
  add_cem_options(*verb, args->search, "Scene: ");
  verb->add_option("--seed", args->seed, "Random seed (OMPL, the grid-soft rollout, CEM)")->capture_default_str();
  verb->add_option("--out", args->out, "Output path file (intent.path)")->required();
  verb->add_option("--png", args->png, "Also write a picture of the plan");
  verb->callback([args] {
    check_output_path(args->out, "--out");
    check_output_path(args->png, "--png");
    if (args->world.empty() == args->scene.empty())
      throw Error("", "--world", "give --world (with --reward or --true-reward) or --scene (with --goal goal.pt)");
    if (!args->world.empty())
      plan_world(*args);
    else
      plan_scene(*args);
  });
}

}  // namespace intent::cli
