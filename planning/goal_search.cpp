#include "planning/goal_search.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>

#include "common/error.hpp"
#include "common/rng.hpp"

namespace intent::planning {
namespace {

constexpr double kClearancePx = 0.5;  // between the moved object and any other, beyond touching

bool fits(const worlds::TabletopScene& scene, int movable, double x, double y) {
  const double r = worlds::kObjectRadius;
  if (x < r + 1 || y < r + 1 || x > worlds::kTabletopPx - r - 1 || y > worlds::kTabletopPx - r - 1) return false;
  for (int k = 0; k < static_cast<int>(scene.objects.size()); ++k)
    if (k != movable && std::hypot(scene.objects[k].x - x, scene.objects[k].y - y) < 2 * r + kClearancePx) return false;
  return true;
}

}  // namespace

worlds::GridScene tabletop_plane(const worlds::TabletopScene& scene, int movable) {
  worlds::GridScene plane;
  plane.family = "tabletop";
  plane.size = static_cast<int>(worlds::kTabletopPx / kTablePxPerUnit);
  plane.terrain_names = {"table"};
  plane.terrain.assign(plane.cells(), 0);
  plane.object.assign(plane.cells(), -1);
  for (int k = 0; k < static_cast<int>(scene.objects.size()); ++k) {
    if (k == movable) continue;
    worlds::Solid disc;
    disc.shape = worlds::Solid::Shape::Disc;
    disc.x = scene.objects[k].x / kTablePxPerUnit, disc.y = scene.objects[k].y / kTablePxPerUnit;
    disc.radius = worlds::kObjectRadius / kTablePxPerUnit;
    plane.solids.push_back(disc);
  }
  return plane;
}

GoalSearchResult search_goal(const worlds::TabletopScene& scene, int movable, const SceneScorer& score,
                             const GoalSearchOptions& options) {
  if (movable < 0 || movable >= static_cast<int>(scene.objects.size()))
    throw Error("", "--movable", "expected an object index in [0, " + std::to_string(scene.objects.size()) + ")");
  if (options.population < 2 || options.elites < 1 || options.elites > options.population || options.iterations < 1)
    throw Error("", "search options", "expected population >= 2, 1 <= elites <= population, iterations >= 1");
  Rng rng(options.seed ^ 0xce3'5eedULL);
  const double half = worlds::kTabletopPx / 2.0;
  Eigen::Vector2d mean(half, half), spread(half / 2, half / 2);
  GoalSearchResult result;
  Eigen::Vector2d best(scene.objects[movable].x, scene.objects[movable].y);
  result.score = -1.0;
  for (int it = 0; it < options.iterations; ++it) {
    std::vector<Eigen::Vector2d> candidates(options.population);
    std::vector<double> scores(options.population, 0.0);
    std::vector<cv::Mat> images;
    std::vector<int> rendered;
    for (int k = 0; k < options.population; ++k) {
      candidates[k] = mean + Eigen::Vector2d(spread.x() * rng.normal(), spread.y() * rng.normal());
      if (!fits(scene, movable, candidates[k].x(), candidates[k].y())) continue;
      worlds::TabletopScene moved = scene;
      moved.objects[movable].x = candidates[k].x(), moved.objects[movable].y = candidates[k].y();
      images.push_back(worlds::render_tabletop(moved));
      rendered.push_back(k);
    }
    if (!images.empty()) {
      const std::vector<double> p = score(images);
      if (p.size() != images.size()) throw Error("", "scorer", "expected one score per image");
      for (std::size_t j = 0; j < rendered.size(); ++j) scores[rendered[j]] = p[j];
      result.candidates_scored += static_cast<int>(images.size());
    }
    std::vector<int> order(options.population);
    std::iota(order.begin(), order.end(), 0);
    std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return scores[a] > scores[b]; });
    if (!rendered.empty() && scores[order[0]] > result.score)
      result.score = scores[order[0]], best = candidates[order[0]];
    // Refit to the elites among the candidates that fit; keep a floor on the spread so the search never freezes early.
    Eigen::Vector2d sum = Eigen::Vector2d::Zero(), sq = Eigen::Vector2d::Zero();
    int used = 0;
    for (int e = 0; e < options.elites && e < static_cast<int>(rendered.size()); ++e, ++used)
      sum += candidates[order[e]];
    if (used > 0) {
      mean = sum / used;
      for (int e = 0; e < used; ++e) sq += (candidates[order[e]] - mean).cwiseAbs2();
      spread = (sq / used).cwiseSqrt().cwiseMax(1.0);
    }
    result.best_per_iteration.push_back(std::max(result.score, 0.0));
  }
  result.score = std::max(result.score, 0.0);
  result.goal_scene = scene;
  result.goal_scene.objects[movable].x = best.x(), result.goal_scene.objects[movable].y = best.y();

  result.plane = tabletop_plane(scene, movable);
  WorldPlanOptions plan;
  plan.planner = options.planner;
  plan.time_s = options.time_s;
  plan.planner_iterations = options.planner_iterations;
  plan.seed = options.seed;
  plan.refine = options.refine;
  plan.robot.shape = Footprint::Shape::Disc;
  plan.robot.radius = worlds::kObjectRadius / kTablePxPerUnit;
  plan.start = Eigen::Vector2d(scene.objects[movable].x, scene.objects[movable].y) / kTablePxPerUnit;
  plan.goal = best / kTablePxPerUnit;
  plan.goal_tolerance = 0.05;
  result.plan = plan_in_world(result.plane, Eigen::VectorXd::Zero(result.plane.cells()), plan);
  return result;
}

}  // namespace intent::planning
