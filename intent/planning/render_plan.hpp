#pragma once
// A picture of a plan for people: the cost field, the solids, the task's
// cells, the path before and after refinement, the start and the goal.

#include <string>

#include <opencv2/core.hpp>

#include "intent/planning/goal_search.hpp"
#include "intent/planning/world_plan.hpp"

namespace intent::planning {

/// 8-bit BGR, `cell_px` pixels per cell, plus a caption: the cost c(x) per pixel
/// (viridis on log c, cheap = bright), solids in charcoal, goal cells ringed in
/// gold and obstacle cells boxed in red, the planner's path in white, the
/// refined path in orange (box robots: their footprint along it), the start as
/// a green dot and the goal region as a gold circle.
cv::Mat render_plan(const CostField& field, const worlds::GridScene& scene, const WorldPlan& plan,
                    const Footprint& robot, const std::string& title, int cell_px = 48);

/// A classifier-driven goal, side by side: the scene before, the scene with the
/// object at its chosen position (and the classifier's score), and the path
/// that carries it there over the table (render_plan of the search's plane).
cv::Mat render_goal_search(const worlds::TabletopScene& before, const GoalSearchResult& found);

}  // namespace intent::planning
