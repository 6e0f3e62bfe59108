#include "intent/planning/goal_search.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

#include "intent/common/error.hpp"
#include "intent/common/logistic.hpp"
#include "intent/common/option_checks.hpp"
#include "intent/common/rng.hpp"

namespace intent::planning {
namespace {

// The robust objective: mean log p over the perturbed renderings of each
// candidate (-infinity for one that does not fit), with log p = log σ(z)
// computed from the log-odds z, so that it keeps ranking where p would round
// to 0 or 1. The perturbations are drawn from
// `rng` in candidate order, so the result depends only on the seed.
constexpr double kUnfit = -std::numeric_limits<double>::infinity();

class RobustObjective {
 public:
  RobustObjective(const worlds::TabletopScene& scene, int movable, const SceneScorer& score,
                  const GoalSearchOptions& options)
      : scene_(scene), movable_(movable), score_(score), options_(options) {}

  std::vector<double> operator()(const std::vector<Eigen::Vector2d>& candidates, Rng& rng, int& scored,
                                 std::vector<double>* unperturbed = nullptr) const {
    std::vector<cv::Mat> images;
    std::vector<int> owner, first(candidates.size(), -1);
    for (std::size_t k = 0; k < candidates.size(); ++k) {
      if (!worlds::placeable(scene_, candidates[k].x(), candidates[k].y(), movable_)) continue;
      for (int r = 0; r < options_.perturbations; ++r) {
        worlds::TabletopScene moved = scene_;
        Eigen::Vector2d at = candidates[k];
        if (r > 0) {
          at += options_.jitter_px * Eigen::Vector2d(2 * rng.uniform() - 1, 2 * rng.uniform() - 1);
          moved.seed = rng.next_u64() >> 11;
          moved.brightness = std::clamp(moved.brightness * (0.9 + 0.2 * rng.uniform()), 0.5, 1.5);
          moved.light_x = std::clamp(moved.light_x + 0.1 * (rng.uniform() - 0.5), -0.5, 0.5);
          moved.light_y = std::clamp(moved.light_y + 0.1 * (rng.uniform() - 0.5), -0.5, 0.5);
          if (!worlds::placeable(scene_, at.x(), at.y(), movable_)) continue;
        }
        moved.objects[movable_].x = at.x(), moved.objects[movable_].y = at.y();
        if (r == 0) first[k] = static_cast<int>(images.size());
        images.push_back(worlds::render_tabletop(moved));
        owner.push_back(static_cast<int>(k));
      }
    }
    std::vector<double> log_sum(candidates.size(), 0.0), count(candidates.size(), 0.0);
    std::vector<double> z;
    if (!images.empty()) {
      z = score_(images);
      if (z.size() != images.size()) throw Error("", "scorer", "expected one score per image");
      scored += static_cast<int>(images.size());
      for (std::size_t j = 0; j < z.size(); ++j) {
        if (std::isnan(z[j])) throw Error("", "scorer", "expected log-odds, got NaN");
        log_sum[owner[j]] += log_logistic(z[j]);
        count[owner[j]] += 1;
      }
    }
    std::vector<double> objective(candidates.size(), kUnfit);
    if (unperturbed) unperturbed->assign(candidates.size(), 0.0);
    for (std::size_t k = 0; k < candidates.size(); ++k) {
      if (count[k] > 0) objective[k] = log_sum[k] / count[k];
      if (unperturbed && first[k] >= 0) (*unperturbed)[k] = logistic(z[first[k]]);
    }
    return objective;
  }

 private:
  const worlds::TabletopScene& scene_;
  int movable_;
  const SceneScorer& score_;
  const GoalSearchOptions& options_;
};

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

void GoalSearchOptions::validate() const {
  require_in_range(population, 2, kMaxCandidates, "population");
  require_in_range(elites, 1, population, "elites");
  require_in_range(iterations, 1, 1000, "iterations");
  require_in_range(perturbations, 1, 64, "perturbations");
  require_at_least(refine_side, 1, "refine_side");
  require_number_in_range(jitter_px, 0.0, 8.0, "jitter_px");
  require_finite(refine_step_px, "refine_step_px");
  require_positive(refine_step_px, "refine_step_px");
  PlanRequest request;  // the carrying path's budget, checked as plan_path checks it
  request.planner = planner, request.time_s = time_s, request.iterations = planner_iterations;
  request.validate();
}

GoalSearchResult search_goal(const worlds::TabletopScene& scene, int movable, const SceneScorer& score,
                             const GoalSearchOptions& options) {
  if (movable < 0 || movable >= static_cast<int>(scene.objects.size()))
    throw Error("", "movable", "expected an object index in [0, " + std::to_string(scene.objects.size()) + ")");
  options.validate();
  Rng rng(options.seed ^ 0xce3'5eedULL);
  const RobustObjective objective(scene, movable, score, options);
  constexpr double lo = worlds::kPlacementMargin, hi = worlds::kTabletopPx - worlds::kPlacementMargin;
  Eigen::Vector2d mean = Eigen::Vector2d::Constant(worlds::kTabletopPx / 2.0), spread = Eigen::Vector2d::Zero();
  GoalSearchResult result;
  double best = kUnfit;
  Eigen::Vector2d best_at = mean;
  for (int it = 0; it < options.iterations; ++it) {
    // The first iteration covers the table uniformly, 4× as densely: a goal region can be a 4-px disc.
    std::vector<Eigen::Vector2d> candidates(it == 0 ? 4 * options.population : options.population);
    for (Eigen::Vector2d& c : candidates)
      c = it == 0 ? Eigen::Vector2d(lo + (hi - lo) * rng.uniform(), lo + (hi - lo) * rng.uniform())
                  : Eigen::Vector2d(mean + spread.cwiseProduct(Eigen::Vector2d(rng.normal(), rng.normal())));
    const std::vector<double> scores = objective(candidates, rng, result.candidates_scored);
    std::vector<int> order(candidates.size());
    std::iota(order.begin(), order.end(), 0);
    std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return scores[a] > scores[b]; });
    if (scores[order[0]] > best) best = scores[order[0]], best_at = candidates[order[0]];
    // Refit to the elites among the candidates that fit; keep a floor on the spread so the search never freezes early.
    Eigen::Vector2d sum = Eigen::Vector2d::Zero(), sq = Eigen::Vector2d::Zero();
    int used = 0;
    for (int e = 0; e < options.elites && scores[order[e]] > kUnfit; ++e, ++used) sum += candidates[order[e]];
    if (used > 0) {
      mean = sum / used;
      for (int e = 0; e < used; ++e) sq += (candidates[order[e]] - mean).cwiseAbs2();
      spread = (sq / used).cwiseSqrt().cwiseMax(1.0);
    } else if (it == 0) {
      spread = Eigen::Vector2d::Constant((hi - lo) / 4);  // nothing fit: search around the centre
    }
    result.best_per_iteration.push_back(std::exp(best));
  }
  // The last elites' mean and the best candidate seen, each refined on a small grid around it by the same
  // objective (the mean alone can fall between two good regions).
  std::vector<Eigen::Vector2d> grid;
  const double half = (options.refine_side - 1) / 2.0;
  for (const Eigen::Vector2d& centre : {mean, best_at})
    for (int i = 0; i < options.refine_side; ++i)
      for (int j = 0; j < options.refine_side; ++j)
        grid.push_back(centre + options.refine_step_px * Eigen::Vector2d(j - half, i - half));
  std::vector<double> plain;
  const std::vector<double> refined = objective(grid, rng, result.candidates_scored, &plain);
  const std::size_t chosen =
      static_cast<std::size_t>(std::max_element(refined.begin(), refined.end()) - refined.begin());
  Eigen::Vector2d goal(scene.objects[movable].x, scene.objects[movable].y);
  if (refined[chosen] > kUnfit)
    goal = grid[chosen], result.objective = std::exp(refined[chosen]), result.score = plain[chosen];
  result.best_per_iteration.push_back(std::exp(std::max(best, refined[chosen])));
  result.goal_scene = scene;
  result.goal_scene.objects[movable].x = goal.x(), result.goal_scene.objects[movable].y = goal.y();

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
  plan.goal = goal / kTablePxPerUnit;
  plan.goal_tolerance = 0.05;
  result.plan = plan_in_world(result.plane, Eigen::VectorXd::Zero(result.plane.cells()), plan);
  return result;
}

GoalSearchResult search_goal_moving_any(const worlds::TabletopScene& scene, const std::vector<int>& candidates,
                                        const SceneScorer& score, const GoalSearchOptions& options, int& movable) {
  struct Tried {
    int movable;
    GoalSearchResult found;
  };
  Tried best = first_reaching_goal(candidates, [&](int candidate) {
    return Tried{candidate, search_goal(scene, candidate, score, options)};
  });
  movable = best.movable;
  return std::move(best.found);
}

}  // namespace intent::planning
