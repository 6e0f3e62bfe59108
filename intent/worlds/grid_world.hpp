#pragma once
// The grid scene model shared by the `grid` and `sprite` families: an N×N grid
// of cells, each with a terrain type and at most one object, plus a task that
// says which object is the goal, which two are obstacles, and which terrain is
// preferred (DESIGN §6).

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "intent/common/rng.hpp"
#include "intent/worlds/mdp.hpp"

namespace intent::worlds {

/// Number of grid actions: stay, then the 8 neighbours clockwise from north.
inline constexpr int kGridActions = 9;
/// (d_row, d_col) of each grid action; row grows downwards (south).
const std::array<std::array<int, 2>, kGridActions>& grid_moves();
const std::vector<std::string>& grid_action_names();

/// What the person wants in a grid scene.
struct GridTask {
  int goal_type = 0;                          ///< the goal is the cell holding this object type
  std::array<int, 2> obstacle_types{{1, 2}};  ///< cells holding these are to be avoided
  int preferred_terrain = 0;
  std::vector<double> terrain_reward;  ///< one per terrain type; 0 for the preferred one
  double goal_reward = 1.0;            ///< +R_goal on goal cells
  // Strongly negative: with +1 per step at the goal, crossing an obstacle must
  // cost more than any short detour, or the optimal expert walks through it.
  double obstacle_reward = -5.0;  ///< -R_obs on obstacle cells
};

/// A solid obstacle in world units (1 unit = 1 cell, x = column, y = row), for
/// continuous planning. Never part of the tabular MDP (obstacles there are penalised).
struct Solid {
  enum class Shape { Box, Disc } shape = Shape::Box;
  double x = 0.0, y = 0.0;           ///< centre
  double width = 0.0, height = 0.0;  ///< Box only
  double angle = 0.0;                ///< Box only, radians
  double radius = 0.0;               ///< Disc only
};

struct GridScene {
  std::string family = "grid";
  std::string split;  ///< sprite scenes: "train", "test-seen" or "test-unseen"
  std::uint64_t seed = 0;
  int size = 8;                            ///< N: cells (row, col), state = row * N + col
  std::vector<std::string> terrain_names;  ///< one per terrain type
  int n_object_types = 0;
  std::vector<int> terrain;  ///< [N*N] terrain type of each cell
  std::vector<int> object;   ///< [N*N] object type of each cell, -1 for none
  double slip = 0.0;         ///< probability that a move is replaced by another action
  int horizon = 16;
  double discount = 0.99;
  std::optional<GridTask> task;
  std::vector<Solid> solids;

  int cells() const { return size * size; }
  int n_terrain_types() const { return static_cast<int>(terrain_names.size()); }
};

/// How many cells each object type of a task's scene covers.
enum class ObjectCounts {
  /// The goal once, each obstacle type `per_obstacle` times, `distractors`
  /// objects of random other types: a type's count names its role ("three
  /// copies: an obstacle"), a shortcut no user's world keeps.
  Fixed,
  /// Counts that say nothing of roles: the goal on 1–3 cells, each obstacle
  /// type and each of two distractor types (fewer when the pool is smaller)
  /// on m..3m cells, m = max(1, per_obstacle / 3), every count drawn
  /// uniformly and independently. At N = 8 every role covers 1–3 cells.
  Random,
};
/// "fixed", "random"; parse throws intent::Error naming `field` otherwise.
std::string to_string(ObjectCounts counts);
ObjectCounts parse_counts(const std::string& name, const std::string& field = "counts");

struct GridWorldConfig {
  int size = 8;  ///< N >= 2
  std::uint64_t seed = 0;
  double slip = 0.0;  ///< in [0, 1)
  int horizon = 0;    ///< 0: 2N
  double discount = 0.99;
  int n_terrain_types = 3;     ///< 1..4 (grass, dirt, sand, gravel)
  int n_object_types = 8;      ///< >= 3
  int obstacles_per_type = 0;  ///< cells per obstacle type; 0: max(1, N²/20)
  int distractors = 0;         ///< objects of other types; 0: max(1, N²/32)
  /// For the task splits (generate_grid_split_world, GridTaskStream): how
  /// many cells each role covers. generate_grid_world always uses Fixed.
  ObjectCounts counts = ObjectCounts::Fixed;

  /// Throws intent::Error naming the first field out of range: size outside [2, 4096], slip outside
  /// [0, 1), horizon < 0, discount outside [0, 1], n_terrain_types outside [1, 4], n_object_types < 3,
  /// obstacles_per_type or distractors < 0, counts not an ObjectCounts.
  void validate() const;
};

/// A `grid` scene of `config`'s size, terrain types, object types and
/// dynamics, with no terrain, objects or task yet. Throws intent::Error for
/// out-of-range configuration.
GridScene blank_grid_scene(const GridWorldConfig& config);
/// The cells per obstacle type and the distractor count `config` asks for, its 0 defaults resolved.
int obstacle_cells_per_type(const GridWorldConfig& config);
int distractor_count(const GridWorldConfig& config);

/// A random `grid` scene with a random task, fully determined by `config`.
/// Throws intent::Error for out-of-range configuration (too many objects for the grid).
GridScene generate_grid_world(const GridWorldConfig& config);

/// Scene-building pieces shared by the families that use this scene model.
/// [N²] contiguous terrain patches: each cell takes the type of its nearest of
/// max(3, N²/12) random seed points (the first n_types seeds cover every type).
std::vector<int> random_terrain(int n, int n_types, Rng& rng);
/// Terrain rewards of a task: 0 for `preferred`, then -0.1, -0.2, ... for the others in index order.
std::vector<double> terrain_rewards(int n_types, int preferred);
/// The objects of a task's scene: the goal once, each obstacle `per_obstacle` times, then `distractors`.
std::vector<int> task_objects(const GridTask& task, int per_obstacle, const std::vector<int>& distractors);
/// Clears the scene's objects and puts `objects` (types) on distinct random cells.
/// Throws intent::Error if they do not fit.
void place_objects(GridScene& scene, const std::vector<int>& objects, Rng& rng);

/// Cells holding the goal object, and cells holding either obstacle object.
/// Both empty when the scene has no task.
std::vector<int> goal_cells(const GridScene& scene);
std::vector<int> obstacle_cells(const GridScene& scene);

/// Cells holding neither a goal nor an obstacle: where demonstrations and
/// success rates start. All cells when the scene has no task.
std::vector<int> start_cells(const GridScene& scene);

/// [N²] true reward of the scene's task (DESIGN §6). Throws intent::Error if the scene has no task.
Eigen::VectorXd true_reward(const GridScene& scene);

/// [N² × F] per-cell features: one-hot terrain, then one-hot object type (all
/// zero for an empty cell), F = n_terrain_types + n_object_types; with names.
Eigen::MatrixXd cell_features(const GridScene& scene, std::vector<std::string>* names = nullptr);

/// The scene's tabular MDP: 9 actions, moves off the grid stay put, with
/// probability `slip` the action is replaced by one of the 8 others uniformly;
/// uniform start over all cells; features and (if the task is known) the true reward.
TabularMdp grid_mdp(const GridScene& scene);
/// state_digest(grid_mdp(scene)), without building the MDP's transitions (a
/// world's cells always have features, so the transitions do not enter it).
std::string state_digest(const GridScene& scene);

/// Throws intent::Error naming `file` when the scene is inconsistent (sizes,
/// type indices, task types that do not exist, a goal type placed nowhere).
void validate_scene(const GridScene& scene, const std::string& file);

}  // namespace intent::worlds
