#pragma once
// The nav2d family (DESIGN §6): a grid or sprite scene seen as a continuous
// plane (world units = cells, x = column, y = row) with solid obstacles that a
// robot may never touch. The reward model never sees the solids; the planner does.

#include <cstdint>
#include <vector>

#include "intent/worlds/grid_world.hpp"

namespace intent::worlds {

/// Robot clearance (cells) assumed when judging whether a passage is open:
/// a disc of radius up to 0.3 fits any passage this check calls open.
inline constexpr double kPassageClearance = 0.3;

/// True when point (x, y) lies within `inflate` cells of solid `s`.
bool near_solid(const Solid& s, double x, double y, double inflate = 0.0);

/// The start cells (start_cells, ascending) that reach a goal cell through
/// moves between edge-adjacent cells that enter no obstacle cell and whose
/// centre-to-centre segment stays kPassageClearance away from every solid.
/// A cell the 8-connected grid MDP leaves only diagonally between two
/// obstacle corners is not among them: a disc cannot pass there. Empty when
/// the scene has no task or no goal cell.
std::vector<int> start_cells_reaching_goal(const GridScene& scene);

/// True when every start cell is among start_cells_reaching_goal. False when
/// the scene has no task or no goal cell.
bool goal_reachable_around_solids(const GridScene& scene);

/// Adds `walls` straight walls (boxes `thickness` cells thick along interior
/// grid lines, 1 to max(1, N/2) cells long, never over a cell centre) to the
/// scene's solids, one at a time, each drawn until every start cell that
/// reached the goal before the walls still does (start_cells_reaching_goal;
/// cells already cut off stay so, and planning does not start there). The
/// scene keeps its family (grid or sprite: what a reward model sees); the
/// solids are what makes it nav2d. Deterministic in `seed`. Throws
/// intent::Error when walls < 0, the scene has no task, no start cell
/// reaches its goal, or a wall cannot be placed in 200 draws.
void add_walls(GridScene& scene, int walls, std::uint64_t seed, double thickness = 0.2);

/// A random nav2d world for benchmarks and tests: the grid world
/// (generate_grid_world, `size` × `size`) of the first seed from `next_seed`
/// on whose goal every start cell reaches around the obstacle cells, with
/// `walls` walls added (add_walls, seeded by that world's seed). Advances
/// `next_seed` past the seed used.
GridScene random_nav2d_world(int size, int walls, std::uint64_t& next_seed);

}  // namespace intent::worlds
