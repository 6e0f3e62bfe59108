#include "intent/worlds/nav2d.hpp"

#include <algorithm>
#include <cmath>
#include <deque>
#include <string>
#include <vector>

#include "intent/common/error.hpp"

namespace intent::worlds {

bool near_solid(const Solid& s, double x, double y, double inflate) {
  const double dx = x - s.x, dy = y - s.y;
  if (s.shape == Solid::Shape::Disc) return std::hypot(dx, dy) <= s.radius + inflate;
  // Into the box's frame, then the distance to the box.
  const double c = std::cos(s.angle), sn = std::sin(s.angle);
  const double u = std::abs(c * dx + sn * dy) - s.width / 2, v = std::abs(-sn * dx + c * dy) - s.height / 2;
  return std::hypot(std::max(u, 0.0), std::max(v, 0.0)) + std::min(std::max(u, v), 0.0) <= inflate;
}

namespace {

// Whether the straight move between the centres of cells a and b keeps clear of every solid.
bool passage_open(const GridScene& scene, int a, int b) {
  const int n = scene.size;
  const double ax = a % n + 0.5, ay = a / n + 0.5, bx = b % n + 0.5, by = b / n + 0.5;
  constexpr int kSamples = 20;
  for (int k = 0; k <= kSamples; ++k) {
    const double t = static_cast<double>(k) / kSamples;
    for (const Solid& s : scene.solids)
      if (near_solid(s, ax + t * (bx - ax), ay + t * (by - ay), kPassageClearance)) return false;
  }
  return true;
}

}  // namespace

std::vector<int> start_cells_reaching_goal(const GridScene& scene) {
  if (!scene.task) return {};
  const int n = scene.size;
  std::vector<char> blocked(scene.cells(), 0);
  for (int c : obstacle_cells(scene)) blocked[c] = 1;
  std::vector<char> reached(scene.cells(), 0);
  std::deque<int> frontier;
  for (int c : goal_cells(scene)) reached[c] = 1, frontier.push_back(c);
  static constexpr int kSteps[4][2] = {{-1, 0}, {1, 0}, {0, -1}, {0, 1}};
  while (!frontier.empty()) {
    const int c = frontier.front();
    frontier.pop_front();
    for (const auto& step : kSteps) {
      const int r = c / n + step[0], col = c % n + step[1];
      if (r < 0 || r >= n || col < 0 || col >= n) continue;
      const int next = r * n + col;
      if (blocked[next] || reached[next] || !passage_open(scene, c, next)) continue;
      reached[next] = 1;
      frontier.push_back(next);
    }
  }
  std::vector<int> out;
  for (int c : start_cells(scene))
    if (reached[c]) out.push_back(c);
  return out;
}

bool goal_reachable_around_solids(const GridScene& scene) {
  return scene.task && !goal_cells(scene).empty() &&
         start_cells_reaching_goal(scene).size() == start_cells(scene).size();
}

void add_walls(GridScene& scene, int walls, std::uint64_t seed, double thickness) {
  if (walls < 0) throw Error("", "walls", "expected a non-negative number of walls");
  if (!(thickness > 0 && thickness < 0.5)) throw Error("", "thickness", "expected a wall thickness in (0, 0.5) cells");
  if (!scene.task) throw Error("", "task", "walls keep the goal reachable, so the world needs a task");
  // Start cells already cut off (a pocket the 8-connected grid leaves through a
  // diagonal between two obstacle corners, which no disc passes) stay so;
  // every wall must keep each of the others reaching the goal.
  const std::size_t reaching = start_cells_reaching_goal(scene).size();
  if (walls > 0 && reaching == 0) throw Error("", "solids", "the goal is unreachable from every start cell");
  const int n = scene.size;
  if (n < 3 && walls > 0) throw Error("", "size", "walls need a grid of at least 3 x 3 cells");
  Rng rng(seed ^ 0x3a11'5eedULL);
  const int longest = std::max(1, n / 2);
  constexpr int kDraws = 200;
  for (int w = 0; w < walls; ++w) {
    bool placed = false;
    for (int draw = 0; draw < kDraws && !placed; ++draw) {
      // Along an interior grid line: horizontal at y = line, x from start to start + length (or transposed).
      const bool horizontal = rng.uniform() < 0.5;
      const int length = 1 + static_cast<int>(rng.below(longest));
      const int line = 1 + static_cast<int>(rng.below(n - 1));
      const int start = static_cast<int>(rng.below(n - length + 1));
      Solid wall;
      wall.shape = Solid::Shape::Box;
      const double middle = start + length / 2.0;
      wall.x = horizontal ? middle : line;
      wall.y = horizontal ? line : middle;
      wall.width = horizontal ? length + thickness : thickness;
      wall.height = horizontal ? thickness : length + thickness;
      scene.solids.push_back(wall);
      placed = start_cells_reaching_goal(scene).size() == reaching;  // walls only ever cut cells off
      if (!placed) scene.solids.pop_back();
    }
    if (!placed)
      throw Error("", "walls",
                  "could not place wall " + std::to_string(w + 1) + " of " + std::to_string(walls) + " in " +
                      std::to_string(kDraws) + " draws while keeping the goal reachable; ask for fewer");
  }
}

GridScene random_nav2d_world(int size, int walls, std::uint64_t& next_seed) {
  GridWorldConfig config;
  config.size = size;
  GridScene scene;
  do {
    config.seed = next_seed++;
    scene = generate_grid_world(config);
  } while (!goal_reachable_around_solids(scene));
  add_walls(scene, walls, config.seed);
  return scene;
}

}  // namespace intent::worlds
