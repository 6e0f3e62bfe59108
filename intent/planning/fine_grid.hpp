#pragma once
// The reference for "how good is a path" (DESIGN §7): the optimal cost on a
// lattice `resolution` times finer than the cells, by Dijkstra, with the same
// cost field and the same collision checks as the planners.

#include <vector>

#include <Eigen/Core>

#include "intent/planning/collision.hpp"
#include "intent/planning/cost_field.hpp"

namespace intent::planning {

struct ReferencePath {
  bool found = false;                      ///< false: the goal is unreachable on the lattice (not an error)
  double cost = 0.0;                       ///< Σ ½(c(a) + c(b)) |b − a| over the lattice edges
  std::vector<Eigen::Vector2d> waypoints;  ///< start, lattice nodes, goal (cells)
};

/// The cheapest 16-connected lattice path (8 neighbours and, with
/// `knight_moves`, the 8 knight moves) from `start` to `goal` (cells, θ = 0
/// throughout) through nodes where the robot touches nothing, over edges whose
/// midpoints (and, for knight moves, the two nodes they pass between) are free
/// too. 16 headings bound the lattice's excess over a straight line by ~2.7%
/// (8-connected: ~8.2%). Start and goal join the lattice at their nearest
/// free nodes (within one lattice step). Throws intent::Error for a resolution
/// outside [1, 64] or a start or goal outside the plane.
ReferencePath fine_grid_optimum(const CostField& field, const CollisionWorld& world, const Eigen::Vector2d& start,
                                const Eigen::Vector2d& goal, int resolution = 8, bool knight_moves = true);

/// Σ ½(c(a) + c(b)) |b − a| along `waypoints`, each segment split into pieces of
/// at most `step` cells (trapezoid rule): the cost every planner reports.
double path_cost(const CostField& field, const std::vector<Eigen::Vector2d>& waypoints, double step = 0.05);

}  // namespace intent::planning
