#include "intent/eval/plan_episodes.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "intent/common/error.hpp"
#include "intent/common/statistics.hpp"
#include "intent/planning/collision.hpp"
#include "intent/planning/refine.hpp"
#include "intent/worlds/nav2d.hpp"

namespace intent::eval {

using planning::cell_at;
using planning::cell_centre;
using planning::cells_visited;
using planning::CollisionWorld;
using planning::default_start;
using planning::Footprint;
using planning::GoalSearchOptions;
using planning::kTablePxPerUnit;
using planning::path_valid;
using planning::plan_in_world;
using planning::Pose;
using planning::SceneScorer;
using planning::search_goal;
using planning::WorldPlan;
using planning::WorldPlanOptions;

std::string describe(PlanFailure failure) {
  switch (failure) {
    case PlanFailure::None:
      return "success";
    case PlanFailure::NoPath:
      return "no path";
    case PlanFailure::WrongGoal:
      return "wrong goal";
    case PlanFailure::ObstacleCell:
      return "obstacle cell";
    case PlanFailure::Collision:
      return "collision";
  }
  return "unknown";
}

PlanEpisode plan_episode(const worlds::GridScene& scene, const Eigen::VectorXd& reward, WorldPlanOptions options) {
  const std::vector<int> goals = worlds::goal_cells(scene), obstacles = worlds::obstacle_cells(scene);
  if (goals.empty()) throw Error("", "world", "the scene has no goal cell to judge a plan by");
  options.start = episode_start(scene, options);
  const CollisionWorld world(scene, options.robot);
  PlanEpisode episode;
  episode.plan = plan_in_world(scene, reward, options);
  const WorldPlan& plan = episode.plan;
  if (!plan.plan.solved()) return episode;  // NoPath
  auto is_in = [](const std::vector<int>& cells, int c) {
    return std::find(cells.begin(), cells.end(), c) != cells.end();
  };
  const Pose& end = plan.path().back();
  const std::vector<int> visited = cells_visited(plan.path(), scene.size);
  if (!is_in(goals, cell_at({end.x, end.y}, scene.size)))
    episode.failure = PlanFailure::WrongGoal;
  else if (std::any_of(visited.begin(), visited.end(), [&](int c) { return is_in(obstacles, c); }))
    episode.failure = PlanFailure::ObstacleCell;
  else if (!path_valid(world, plan.path()))
    episode.failure = PlanFailure::Collision;
  else
    episode.failure = PlanFailure::None;
  return episode;
}

Eigen::Vector2d episode_start(const worlds::GridScene& scene, const WorldPlanOptions& options) {
  if (options.start) return *options.start;
  const std::vector<int> goals = worlds::goal_cells(scene);
  if (goals.empty()) throw Error("", "world", "the scene has no goal cell to judge a plan by");
  return default_start(scene, CollisionWorld(scene, options.robot), cell_centre(goals.front(), scene.size));
}

bool route_exists(const worlds::GridScene& scene, const Eigen::Vector2d& start) {
  const std::vector<int> reaching = worlds::start_cells_reaching_goal(scene);
  return std::find(reaching.begin(), reaching.end(), cell_at(start, scene.size)) != reaching.end();
}

namespace {

// The index of the concept's object in `scene` (TabletopScene::find: the
// first object of its type; every positive holds one).
std::size_t concept_object(const worlds::TabletopScene& scene, const worlds::Concept& concept) {
  return static_cast<std::size_t>(scene.find(concept.a) - scene.objects.data());
}

}  // namespace

std::optional<worlds::TabletopScene> goal_plan_start(const worlds::Concept& concept, worlds::ConceptSplit split,
                                                     Rng& rng, int positives, int attempts) {
  constexpr double lo = worlds::kPlacementMargin, hi = worlds::kTabletopPx - worlds::kPlacementMargin;
  for (int p = 0; p < positives; ++p) {
    const worlds::TabletopScene scene = worlds::sample_positive(concept, split, rng);
    const std::size_t a = concept_object(scene, concept);
    for (int k = 0; k < attempts; ++k) {
      const double x = lo + (hi - lo) * rng.uniform(), y = lo + (hi - lo) * rng.uniform();
      if (!worlds::placeable(scene, x, y, static_cast<int>(a))) continue;
      worlds::TabletopScene moved = scene;
      moved.objects[a].x = x;
      moved.objects[a].y = y;
      if (!worlds::concept_holds(concept, moved)) return moved;
    }
  }
  return std::nullopt;
}

double placement_auc(const worlds::Concept& concept, const worlds::TabletopScene& scene, int movable,
                     const SceneScorer& score, double step_px) {
  if (movable < 0 || movable >= static_cast<int>(scene.objects.size()))
    throw Error("", "movable", "expected an object index of the scene");
  if (!(step_px > 0)) throw Error("", "step_px", "expected a positive grid step");
  std::vector<cv::Mat> images;
  std::vector<int> labels;
  for (double y = worlds::kPlacementMargin; y <= worlds::kTabletopPx - worlds::kPlacementMargin; y += step_px)
    for (double x = worlds::kPlacementMargin; x <= worlds::kTabletopPx - worlds::kPlacementMargin; x += step_px) {
      if (!worlds::placeable(scene, x, y, movable)) continue;
      worlds::TabletopScene moved = scene;
      moved.objects[static_cast<std::size_t>(movable)].x = x, moved.objects[static_cast<std::size_t>(movable)].y = y;
      labels.push_back(worlds::concept_holds(concept, moved));
      images.push_back(worlds::render_tabletop(moved));
    }
  const std::vector<double> z = score(images);
  if (z.size() != images.size()) throw Error("", "scorer", "expected one score per image");
  const auto positives = std::count(labels.begin(), labels.end(), 1);
  if (positives == 0 || positives == static_cast<std::ptrdiff_t>(labels.size()))
    return std::numeric_limits<double>::quiet_NaN();
  return roc_auc(z, labels);
}

GoalPlanEpisode goal_plan_from(const worlds::Concept& concept, const worlds::TabletopScene& start, int movable,
                               const SceneScorer& score, const GoalSearchOptions& options, bool measure_placement_auc) {
  if (movable < 0 || movable >= static_cast<int>(start.objects.size()))
    throw Error("", "movable", "expected an object index of the scene");
  GoalPlanEpisode episode;
  episode.start = start;
  episode.movable = movable;
  if (measure_placement_auc) episode.placement_auc = placement_auc(concept, start, movable, score);
  episode.found = search_goal(start, movable, score, options);
  episode.end_scene = episode.found.goal_scene;
  if (episode.found.solved()) {
    const Pose& end = episode.found.plan.path().back();
    worlds::TableObject& moved = episode.end_scene.objects[static_cast<std::size_t>(movable)];
    moved.x = end.x * kTablePxPerUnit, moved.y = end.y * kTablePxPerUnit;
    Footprint object;
    object.shape = Footprint::Shape::Disc;
    object.radius = worlds::kObjectRadius / kTablePxPerUnit;
    episode.collision_free = path_valid(CollisionWorld(episode.found.plane, object), episode.found.plan.path());
  }
  episode.placement_error = worlds::placement_error(concept, episode.end_scene);
  return episode;
}

GoalPlanEpisode goal_plan_episode(const worlds::Concept& concept, worlds::ConceptSplit split, const SceneScorer& score,
                                  const GoalSearchOptions& options, Rng& rng, bool measure_placement_auc) {
  const std::optional<worlds::TabletopScene> start = goal_plan_start(concept, split, rng);
  if (!start) return {};
  return goal_plan_from(concept, *start, static_cast<int>(concept_object(*start, concept)), score, options,
                        measure_placement_auc);
}

}  // namespace intent::eval
