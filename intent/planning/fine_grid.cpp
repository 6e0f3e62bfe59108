#include "intent/planning/fine_grid.hpp"

#include <cmath>
#include <limits>
#include <queue>

#include "intent/common/error.hpp"

namespace intent::planning {

double path_cost(const CostField& field, const std::vector<Eigen::Vector2d>& waypoints, double step) {
  double total = 0.0;
  for (std::size_t k = 1; k < waypoints.size(); ++k) {
    const Eigen::Vector2d a = waypoints[k - 1], b = waypoints[k];
    const double length = (b - a).norm();
    const int pieces = std::max(1, static_cast<int>(std::ceil(length / step)));
    double previous = field.cost(a.x(), a.y());
    for (int p = 1; p <= pieces; ++p) {
      const Eigen::Vector2d q = a + (b - a) * (static_cast<double>(p) / pieces);
      const double c = field.cost(q.x(), q.y());
      total += 0.5 * (previous + c) * length / pieces;
      previous = c;
    }
  }
  return total;
}

namespace {

// The 8 neighbours and the 8 knight moves (16-connected: headings every ~26.6°
// instead of 45°, so a lattice path costs at most ~2.7% more than the straight
// line rather than ~8.2%).
constexpr std::pair<int, int> kMoves[] = {{1, 0}, {-1, 0}, {0, 1},  {0, -1}, {1, 1},  {1, -1}, {-1, 1},  {-1, -1},
                                          {1, 2}, {2, 1},  {-1, 2}, {-2, 1}, {1, -2}, {2, -1}, {-1, -2}, {-2, -1}};

}  // namespace

ReferencePath fine_grid_optimum(const CostField& field, const CollisionWorld& world, const Eigen::Vector2d& start,
                                const Eigen::Vector2d& goal, int resolution, bool knight_moves) {
  if (resolution < 1 || resolution > 64) throw Error("", "resolution", "expected 1..64 lattice nodes per cell");
  const double n = world.size();
  for (const Eigen::Vector2d* p : {&start, &goal})
    if (!(p->x() >= 0 && p->x() <= n && p->y() >= 0 && p->y() <= n)) throw Error("", "start/goal", "outside the plane");
  // Nodes at the centres of the sub-cells: (i + ½) / resolution.
  const int side = world.size() * resolution;
  const double h = 1.0 / resolution;
  auto position = [&](int node) { return Eigen::Vector2d((node % side + 0.5) * h, (node / side + 0.5) * h); };
  std::vector<signed char> free(static_cast<std::size_t>(side) * side, -1);  // -1 unknown, 0 blocked, 1 free
  auto is_free = [&](int node) {
    if (free[node] < 0) {
      const Eigen::Vector2d p = position(node);
      free[node] = world.valid({p.x(), p.y(), 0.0}) ? 1 : 0;
    }
    return free[node] == 1;
  };
  auto nearest = [&](const Eigen::Vector2d& p) {
    const int i = std::clamp(static_cast<int>(p.x() / h), 0, side - 1),
              j = std::clamp(static_cast<int>(p.y() / h), 0, side - 1);
    return j * side + i;
  };
  const int source = nearest(start), target = nearest(goal);
  ReferencePath path;
  if (!is_free(source) || !is_free(target) || !world.valid({start.x(), start.y(), 0}) ||
      !world.valid({goal.x(), goal.y(), 0}))
    return path;

  std::vector<double> dist(free.size(), std::numeric_limits<double>::infinity());
  std::vector<int> parent(free.size(), -1);
  using Item = std::pair<double, int>;
  std::priority_queue<Item, std::vector<Item>, std::greater<Item>> open;
  dist[source] = 0.0;
  open.push({0.0, source});
  while (!open.empty()) {
    const auto [d, u] = open.top();
    open.pop();
    if (d > dist[u]) continue;
    if (u == target) break;
    const Eigen::Vector2d pu = position(u);
    const double cu = field.cost(pu.x(), pu.y());
    for (const auto& [dx, dy] : kMoves) {
      const bool knight = std::abs(dx) + std::abs(dy) == 3;
      if (knight && !knight_moves) continue;
      const int x = u % side + dx, y = u / side + dy;
      if (x < 0 || y < 0 || x >= side || y >= side) continue;
      const int v = y * side + x;
      if (!is_free(v)) continue;
      const Eigen::Vector2d pv = position(v), mid = 0.5 * (pu + pv);
      if (knight) {
        // It passes between two lattice nodes, at the midpoint of theirs: both free, and the midpoint.
        const int sx = std::abs(dx) == 2 ? dx / 2 : 0, sy = std::abs(dy) == 2 ? dy / 2 : 0;
        if (!is_free((u / side + sy) * side + u % side + sx) || !is_free((y - sy) * side + x - sx)) continue;
      }
      if ((dx && dy) && !world.valid({mid.x(), mid.y(), 0.0})) continue;  // no corner cutting
      // Trapezoid through the midpoint for the longer knight edges.
      const double w =
          knight ? (0.25 * (cu + field.cost(pv.x(), pv.y())) + 0.5 * field.cost(mid.x(), mid.y())) * (pv - pu).norm()
                 : 0.5 * (cu + field.cost(pv.x(), pv.y())) * (pv - pu).norm();
      if (dist[u] + w < dist[v]) {
        dist[v] = dist[u] + w;
        parent[v] = u;
        open.push({dist[v], v});
      }
    }
  }
  if (!std::isfinite(dist[target])) return path;
  std::vector<Eigen::Vector2d> reversed{goal};
  for (int v = target; v != -1; v = parent[v]) reversed.push_back(position(v));
  reversed.push_back(start);
  path.waypoints.assign(reversed.rbegin(), reversed.rend());
  path.found = true;
  path.cost = path_cost(field, path.waypoints);
  return path;
}

}  // namespace intent::planning
