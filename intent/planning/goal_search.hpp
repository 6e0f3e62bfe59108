#pragma once
// Classifier-driven goals (DESIGN §7): in a tabletop scene where one object is
// movable, the cross-entropy method searches the object's final position for
// the place a goal classifier likes best *robustly* — the mean
// log-probability over small moves of the object and re-renderings of the
// table, so that the search cannot live on one lucky pixel — then refines
// the last elites' mean and the best candidate locally, and a collision-free path carries the object
// there among the other objects.

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "intent/common/error.hpp"
#include "intent/planning/world_plan.hpp"
#include "intent/worlds/tabletop.hpp"

namespace intent::planning {

/// The log-odds of success for each image (8-bit BGR, 64 × 64), in order:
/// e.g. an adapted goals::GoalClassifier's log_odds. Log-odds rather than p,
/// so that the search still ranks where p rounds to 0 or 1.
using SceneScorer = std::function<std::vector<double>(const std::vector<cv::Mat>&)>;

/// Tabletop pixels per planning unit: the 64-px table is an 8 × 8 plane.
inline constexpr double kTablePxPerUnit = 8.0;

/// The most candidates a CEM iteration may have (GoalSearchOptions::population).
inline constexpr int kMaxCandidates = 4096;

struct GoalSearchOptions {
  int population = 64;  ///< candidates per CEM iteration (the first samples 4× as many uniformly on the table)
  int elites = 8;
  int iterations = 6;
  /// Renderings per candidate in the objective: the candidate as is, and
  /// perturbations - 1 with the object moved by up to ±jitter_px per axis,
  /// another table texture, brightness ×[0.9, 1.1] and light ±0.05.
  int perturbations = 4;
  double jitter_px = 1.5;
  int refine_side = 5;           ///< the local refinement: refine_side² grids ...
  double refine_step_px = 0.75;  ///< ... this far apart, centred on the last elites' mean and on the best candidate
  std::uint64_t seed = 0;
  Planner planner = Planner::BitStar;
  double time_s = 0.5;         ///< planning budget for the carrying path
  int planner_iterations = 0;  ///< PlanRequest::iterations of the carrying path (0: time_s alone)
  bool refine = true;

  /// Throws intent::Error naming the first field out of range: population outside [2, kMaxCandidates],
  /// elites outside [1, population], iterations outside [1, 1000], perturbations outside [1, 64],
  /// refine_side < 1, jitter_px outside [0, 8],
  /// refine_step_px not positive and finite, planner not a Planner, time_s outside (0, kMaxPlanSeconds],
  /// planner_iterations < 0.
  void validate() const;
};

struct GoalSearchResult {
  worlds::TabletopScene goal_scene;        ///< the scene with the object at its chosen position
  double score = 0.0;                      ///< the classifier's p(success) there (unperturbed)
  double objective = 0.0;                  ///< exp(mean log p) over the perturbations there
  std::vector<double> best_per_iteration;  ///< the best objective so far after each CEM iteration, then the refinement
  int candidates_scored = 0;               ///< renderings scored
  worlds::GridScene plane;                 ///< the 8 × 8 plane: the other objects as disc solids
  WorldPlan plan;                          ///< units of the plane (px / kTablePxPerUnit)
  bool solved() const { return plan.plan.solved(); }
};

/// The 8 × 8 planning plane of `scene` for moving object `movable`: every other
/// object is a disc solid of radius kObjectRadius; no task, no terrain cost.
worlds::GridScene tabletop_plane(const worlds::TabletopScene& scene, int movable);

/// The search. Candidates lie where the scene generator puts objects
/// (kPlacementMargin from the border, kObjectSeparation from the others);
/// others are not rendered, nor are perturbations that leave that region. Deterministic in `seed`
/// (and in the OMPL seed of the process, see PlanRequest::seed). Throws
/// intent::Error for `movable` out of range or out-of-range options, or a
/// scorer that returns the wrong number of scores; a path
/// that cannot be found is a result with solved() false and the plan's message.
GoalSearchResult search_goal(const worlds::TabletopScene& scene, int movable, const SceneScorer& score,
                             const GoalSearchOptions& options = {});

/// The rule by which a goal's object is chosen among candidates: `attempt`
/// (a goal search moving that object, returning something with a
/// GoalSearchResult `found`) for each of `candidates` in turn until one's
/// goal scores p >= 0.5 (the first such), else the one whose goal scores
/// best: the object whose move raises the score most, asked in the order
/// given. Throws intent::Error for no candidates, and what `attempt` throws.
template <class Attempt>
auto first_reaching_goal(const std::vector<int>& candidates, Attempt attempt) -> decltype(attempt(0)) {
  if (candidates.empty()) throw Error("", "movable", "expected at least one object to move");
  auto best = attempt(candidates.front());
  for (std::size_t k = 1; k < candidates.size() && best.found.score < 0.5; ++k) {
    auto tried = attempt(candidates[k]);
    if (tried.found.score > best.found.score) best = std::move(tried);
  }
  return best;
}

/// first_reaching_goal over search_goal: the search whose object it picks,
/// with that object's index in `movable`. Throws as search_goal, and
/// intent::Error for no candidates.
GoalSearchResult search_goal_moving_any(const worlds::TabletopScene& scene, const std::vector<int>& candidates,
                                        const SceneScorer& score, const GoalSearchOptions& options, int& movable);

}  // namespace intent::planning
