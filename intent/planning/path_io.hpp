#pragma once
// intent.path files (DESIGN §8): the path a robot is to follow, with how it was found.
//
//   {"format": "intent.path", "version": 1, "solved": bool, "message": "...",
//    "planner": "bitstar", "robot": "disc:0.25", "start": [x, y], "goal": [x, y],
//    "goal_tolerance": r, "waypoints": [[x, y, θ], ...], "cost": c,
//    "unrefined": {"waypoints": [...], "cost": c},            (when refinement was accepted)
//    "refine": {"refined": bool, "iterations": n, "message": "...", "seconds": s},
//    "timings": {"first_solution_s": s, "planning_s": s},
//    optional "world": "...", "reward": "..."}
// Cells and radians throughout; cost = ∫ c ds along the waypoints (path_cost).

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "intent/planning/world_plan.hpp"

namespace intent::planning {

struct PathFile {
  bool solved = false;
  std::string planner, robot, message;
  Eigen::Vector2d start{0, 0}, goal{0, 0};
  std::vector<Pose> waypoints;  ///< empty when not solved
  double cost = 0.0;
};

/// The document for `plan`; `robot` as Footprint::parse reads it.
nlohmann::json path_to_json(const WorldPlan& plan, const std::string& robot, double goal_tolerance);
/// Atomic write (temp file + rename).
void write_path(const std::string& file, const nlohmann::json& document);
/// Reads and validates an intent.path file; throws intent::Error naming the
/// file and field (wrong format/version, waypoints that are not [x, y, θ]
/// triples of finite numbers, a solved path with fewer than 2 waypoints).
PathFile read_path(const std::string& file);

}  // namespace intent::planning
