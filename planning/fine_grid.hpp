#pragma once
// The reference for "how good is a path" (DESIGN §7): the optimal cost on a
// lattice `resolution` times finer than the cells, by Dijkstra, with the same
// cost field and the same collision checks as the planners.

#include <vector>

#include <Eigen/Core>

#include "planning/collision.hpp"
#include "planning/cost_field.hpp"

namespace intent::planning {

struct ReferencePath {
  bool found = false;                       // false: the goal is unreachable on the lattice (not an error)
  double cost = 0.0;                        // Σ ½(c(a) + c(b)) |b − a| over the lattice edges
  std::vector<Eigen::Vector2d> waypoints;   // start, lattice nodes, goal (cells)
};

/// The cheapest 8-connected lattice path from `start` to `goal` (cells, θ = 0
/// throughout) through nodes where the robot touches nothing, over edges whose
/// midpoints are free too. Start and goal join the lattice at their nearest
/// free nodes (within one lattice step). Throws intent::Error for a resolution
/// outside [1, 64] or a start or goal outside the plane.
ReferencePath fine_grid_optimum(const CostField& field, const CollisionWorld& world, const Eigen::Vector2d& start,
                                const Eigen::Vector2d& goal, int resolution = 8);

/// Σ ½(c(a) + c(b)) |b − a| along `waypoints`, each segment split into pieces of
/// at most `step` cells (trapezoid rule): the cost every planner reports.
double path_cost(const CostField& field, const std::vector<Eigen::Vector2d>& waypoints, double step = 0.05);

}  // namespace intent::planning
