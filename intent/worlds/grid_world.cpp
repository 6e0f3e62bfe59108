#include "intent/worlds/grid_world.hpp"

#include <algorithm>
#include <numeric>

#include "intent/common/enum_names.hpp"
#include "intent/common/error.hpp"
#include "intent/common/option_checks.hpp"
#include "intent/common/rng.hpp"

namespace intent::worlds {

void GridWorldConfig::validate() const {
  require_in_range(size, 2, 4096, "size");
  if (!(slip >= 0.0 && slip < 1.0)) throw Error("", "slip", "expected a number in [0, 1), got " + std::to_string(slip));
  require_at_least(horizon, 0, "horizon");
  require_number_in_range(discount, 0.0, 1.0, "discount");
  require_in_range(n_terrain_types, 1, 4, "terrain types");
  if (n_object_types < 3)
    throw Error("", "object types",
                "expected at least 3 (goal + two obstacles), got " + std::to_string(n_object_types));
  require_at_least(obstacles_per_type, 0, "obstacles_per_type");
  require_at_least(distractors, 0, "distractors");
  require_known(to_string(counts), "counts");
}

const std::array<std::array<int, 2>, kGridActions>& grid_moves() {
  static const std::array<std::array<int, 2>, kGridActions> moves{
      {{0, 0}, {-1, 0}, {-1, 1}, {0, 1}, {1, 1}, {1, 0}, {1, -1}, {0, -1}, {-1, -1}}};
  return moves;
}

const std::vector<std::string>& grid_action_names() {
  static const std::vector<std::string> names{"stay", "n", "ne", "e", "se", "s", "sw", "w", "nw"};
  return names;
}

namespace {

const char* const kTerrainNames[] = {"grass", "dirt", "sand", "gravel"};

std::vector<int> cells_where(const GridScene& scene, bool (*pred)(const GridTask&, int)) {
  std::vector<int> out;
  if (!scene.task) return out;
  for (int c = 0; c < scene.cells(); ++c)
    if (scene.object[c] >= 0 && pred(*scene.task, scene.object[c])) out.push_back(c);
  return out;
}

}  // namespace

// Voronoi patches: each cell takes the terrain of its nearest seed point, which
// gives contiguous regions rather than salt-and-pepper noise.
std::vector<int> random_terrain(int n, int n_types, Rng& rng) {
  const int n_seeds = std::max(3, n * n / 12);
  std::vector<std::array<int, 3>> seeds(n_seeds);
  for (int i = 0; i < n_seeds; ++i)
    seeds[i] = {static_cast<int>(rng.below(n)), static_cast<int>(rng.below(n)),
                i < n_types ? i : static_cast<int>(rng.below(n_types))};
  std::vector<int> terrain(static_cast<std::size_t>(n) * n);
  for (int r = 0; r < n; ++r) {
    for (int c = 0; c < n; ++c) {
      int best = 0;
      int best_d = INT32_MAX;
      for (int i = 0; i < n_seeds; ++i) {
        const int d = (seeds[i][0] - r) * (seeds[i][0] - r) + (seeds[i][1] - c) * (seeds[i][1] - c);
        if (d < best_d) best_d = d, best = i;
      }
      terrain[r * n + c] = seeds[best][2];
    }
  }
  return terrain;
}

std::vector<double> terrain_rewards(int n_types, int preferred) {
  std::vector<double> w(n_types, 0.0);
  for (int t = 0, rank = 0; t < n_types; ++t)
    if (t != preferred) w[t] = -0.1 * ++rank;
  return w;
}

std::vector<int> task_objects(const GridTask& task, int per_obstacle, const std::vector<int>& distractors) {
  std::vector<int> objects{task.goal_type};
  for (int k = 0; k < 2; ++k) objects.insert(objects.end(), per_obstacle, task.obstacle_types[k]);
  objects.insert(objects.end(), distractors.begin(), distractors.end());
  return objects;
}

void place_objects(GridScene& scene, const std::vector<int>& objects, Rng& rng) {
  if (objects.size() > static_cast<std::size_t>(scene.cells()))
    throw Error("", "size",
                "a " + std::to_string(scene.size) + "x" + std::to_string(scene.size) + " grid cannot hold " +
                    std::to_string(objects.size()) + " objects");
  scene.object.assign(scene.cells(), -1);
  std::vector<int> cells(scene.cells());
  std::iota(cells.begin(), cells.end(), 0);
  rng.shuffle(cells);
  for (std::size_t i = 0; i < objects.size(); ++i) scene.object[cells[i]] = objects[i];
}

GridScene blank_grid_scene(const GridWorldConfig& config) {
  config.validate();
  const int n = config.size;
  GridScene scene;
  scene.family = "grid";
  scene.seed = config.seed;
  scene.size = n;
  scene.terrain_names.assign(kTerrainNames, kTerrainNames + config.n_terrain_types);
  scene.n_object_types = config.n_object_types;
  scene.slip = config.slip;
  scene.horizon = config.horizon > 0 ? config.horizon : 2 * n;
  scene.discount = config.discount;
  return scene;
}

namespace {

constexpr std::array<EnumName<ObjectCounts>, 2> kCountsNames{
    {{ObjectCounts::Fixed, "fixed"}, {ObjectCounts::Random, "random"}}};

}  // namespace

std::string to_string(ObjectCounts counts) { return name_of(kCountsNames, counts); }

ObjectCounts parse_counts(const std::string& name, const std::string& field) {
  return value_of(kCountsNames, name, field);
}

int obstacle_cells_per_type(const GridWorldConfig& config) {
  return config.obstacles_per_type > 0 ? config.obstacles_per_type : std::max(1, config.size * config.size / 20);
}

int distractor_count(const GridWorldConfig& config) {
  if (config.distractors > 0) return config.distractors;
  return config.n_object_types > 3 ? std::max(1, config.size * config.size / 32) : 0;
}

GridScene generate_grid_world(const GridWorldConfig& config) {
  GridScene scene = blank_grid_scene(config);
  Rng rng(config.seed);
  GridTask task;
  std::vector<int> types(config.n_object_types);
  std::iota(types.begin(), types.end(), 0);
  rng.shuffle(types);
  task.goal_type = types[0];
  task.obstacle_types = {types[1], types[2]};
  task.preferred_terrain = static_cast<int>(rng.below(config.n_terrain_types));
  task.terrain_reward = terrain_rewards(config.n_terrain_types, task.preferred_terrain);

  scene.terrain = random_terrain(scene.size, config.n_terrain_types, rng);
  std::vector<int> distractor_types(distractor_count(config));
  for (int& d : distractor_types) d = types[3 + rng.below(config.n_object_types - 3)];
  place_objects(scene, task_objects(task, obstacle_cells_per_type(config), distractor_types), rng);
  scene.task = task;
  return scene;
}

std::vector<int> goal_cells(const GridScene& scene) {
  return cells_where(scene, [](const GridTask& t, int type) { return type == t.goal_type; });
}

std::vector<int> obstacle_cells(const GridScene& scene) {
  return cells_where(
      scene, [](const GridTask& t, int type) { return type == t.obstacle_types[0] || type == t.obstacle_types[1]; });
}

std::vector<int> start_cells(const GridScene& scene) {
  std::vector<char> excluded(scene.cells(), 0);
  for (int c : goal_cells(scene)) excluded[c] = 1;
  for (int c : obstacle_cells(scene)) excluded[c] = 1;
  std::vector<int> starts;
  for (int c = 0; c < scene.cells(); ++c)
    if (!excluded[c]) starts.push_back(c);
  return starts;
}

Eigen::VectorXd true_reward(const GridScene& scene) {
  if (!scene.task) throw Error("", "task", "the scene has no task, so it has no true reward");
  const GridTask& task = *scene.task;
  Eigen::VectorXd r(scene.cells());
  for (int c = 0; c < scene.cells(); ++c) {
    const int o = scene.object[c];
    if (o == task.goal_type)
      r[c] = task.goal_reward;
    else if (o == task.obstacle_types[0] || o == task.obstacle_types[1])
      r[c] = task.obstacle_reward;
    else
      r[c] = task.terrain_reward[scene.terrain[c]];
  }
  return r;
}

Eigen::MatrixXd cell_features(const GridScene& scene, std::vector<std::string>* names) {
  const int T = scene.n_terrain_types();
  Eigen::MatrixXd f = Eigen::MatrixXd::Zero(scene.cells(), T + scene.n_object_types);
  for (int c = 0; c < scene.cells(); ++c) {
    f(c, scene.terrain[c]) = 1.0;
    if (scene.object[c] >= 0) f(c, T + scene.object[c]) = 1.0;
  }
  if (names) {
    names->clear();
    for (const auto& t : scene.terrain_names) names->push_back("terrain:" + t);
    for (int o = 0; o < scene.n_object_types; ++o) names->push_back("object:" + std::to_string(o));
  }
  return f;
}

TabularMdp grid_mdp(const GridScene& scene) {
  const int n = scene.size;
  const int S = scene.cells();
  TabularMdp mdp;
  mdp.n_states = S;
  mdp.n_actions = kGridActions;
  mdp.horizon = scene.horizon;
  mdp.discount = scene.discount;
  mdp.start = Eigen::VectorXd::Constant(S, 1.0 / S);
  mdp.grid_rows = n;
  mdp.grid_cols = n;
  mdp.action_names = grid_action_names();
  mdp.features = cell_features(scene, &mdp.feature_names);
  if (scene.task) mdp.reward = true_reward(scene);

  const auto& moves = grid_moves();
  auto destination = [&](int s, int a) {
    const int r = s / n + moves[a][0];
    const int c = s % n + moves[a][1];
    return (r < 0 || r >= n || c < 0 || c >= n) ? s : r * n + c;
  };
  const double p_other = scene.slip / (kGridActions - 1);
  SparseRowsBuilder builder(S * kGridActions, S,
                            static_cast<std::int64_t>(S) * kGridActions * (scene.slip > 0 ? 9 : 1));
  for (int a = 0; a < kGridActions; ++a) {
    for (int s = 0; s < S; ++s) {
      for (int b = 0; b < kGridActions; ++b) {
        const double p = (b == a) ? 1.0 - scene.slip : p_other;
        if (p > 0.0) builder.add(destination(s, b), p);
      }
      builder.end_row();
    }
  }
  mdp.transitions = builder.finish();
  return mdp;
}

std::string state_digest(const GridScene& scene) {
  return state_digest(scene.cells(), scene.size, scene.size, cell_features(scene), SparseRows{});
}

void validate_scene(const GridScene& scene, const std::string& file) {
  const int n = scene.size;
  if (n < 2 || n > 4096) throw Error(file, "size", "expected an integer in [2, 4096], got " + std::to_string(n));
  if (scene.terrain_names.empty()) throw Error(file, "terrain_types", "expected at least one terrain type");
  if (scene.terrain.size() != static_cast<std::size_t>(n) * n) throw Error(file, "terrain", "expected N*N cells");
  for (int t : scene.terrain)
    if (t < 0 || t >= scene.n_terrain_types())
      throw Error(file, "terrain", "terrain type " + std::to_string(t) + " does not exist");
  if (scene.object.size() != static_cast<std::size_t>(n) * n) throw Error(file, "objects", "expected N*N cells");
  if (!(scene.slip >= 0.0 && scene.slip < 1.0)) throw Error(file, "slip", "expected a number in [0, 1)");
  if (scene.horizon < 1) throw Error(file, "horizon", "expected an integer >= 1");
  if (!(scene.discount >= 0.0 && scene.discount <= 1.0)) throw Error(file, "discount", "expected a number in [0, 1]");
  if (!scene.task) return;
  const GridTask& task = *scene.task;
  auto check_type = [&](int type, const std::string& field) {
    if (type < 0 || type >= scene.n_object_types)
      throw Error(file, field,
                  "expected an object type in [0, " + std::to_string(scene.n_object_types - 1) + "], got " +
                      std::to_string(type));
  };
  check_type(task.goal_type, "task.goal");
  check_type(task.obstacle_types[0], "task.obstacles[0]");
  check_type(task.obstacle_types[1], "task.obstacles[1]");
  if (task.goal_type == task.obstacle_types[0] || task.goal_type == task.obstacle_types[1])
    throw Error(file, "task.obstacles", "the goal type cannot also be an obstacle");
  if (task.terrain_reward.size() != scene.terrain_names.size())
    throw Error(file, "task.terrain_reward", "expected one value per terrain type");
  if (task.preferred_terrain < 0 || task.preferred_terrain >= scene.n_terrain_types())
    throw Error(file, "task.preferred_terrain", "terrain type does not exist");
  if (goal_cells(scene).empty())
    throw Error(file, "task.goal",
                "no object of the goal type " + std::to_string(task.goal_type) + " is placed in the scene");
}

}  // namespace intent::worlds
