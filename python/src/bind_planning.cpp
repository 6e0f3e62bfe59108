// intent.plan and Plan: OMPL and grid planners over a reward's cost field, Ipopt refinement.

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <pybind11/stl.h>

#include "intent/common/error.hpp"
#include "intent/planning/world_plan.hpp"
#include "intent/worlds/grid_world.hpp"
#include "python/src/core_bindings.hpp"
#include "python/src/errors.hpp"
#include "python/src/numpy_eigen.hpp"

namespace intent::python {

using worlds::Demonstrations;
using worlds::GridScene;
using worlds::TabularMdp;

namespace {

struct Plan {
  py::array_t<double> waypoints;  // [N, 3]: x, y (cells), theta
  double cost;
  bool solved;
  std::string message, planner;
};

Plan plan(const GridScene& world, const Array& reward, const std::string& planner, double time, bool refine,
          const std::optional<std::pair<double, double>>& start, const std::optional<std::pair<double, double>>& goal,
          std::uint64_t seed, const std::string& robot, int iterations, double tolerance) {
  planning::WorldPlanOptions options;
  options.planner = planning::parse_planner(planner, "planner");
  options.time_s = time, options.refine = refine, options.seed = seed, options.planner_iterations = iterations;
  options.goal_tolerance = tolerance;
  options.robot = planning::Footprint::parse(robot, "robot");
  if (start) options.start = Eigen::Vector2d(start->first, start->second);
  if (goal) options.goal = Eigen::Vector2d(goal->first, goal->second);
  const Eigen::VectorXd r = vector_view(reward, world.cells(), "reward");
  planning::WorldPlan result;
  {
    py::gil_scoped_release release;
    result = with_keywords({{"time_s", "time"}}, [&] { return planning::plan_in_world(world, r, options); });
  }
  RowMatrix points(static_cast<Eigen::Index>(result.path().size()), 3);
  for (std::size_t i = 0; i < result.path().size(); ++i)
    points.row(static_cast<Eigen::Index>(i)) << result.path()[i].x, result.path()[i].y, result.path()[i].theta;
  return {to_numpy(std::move(points)), result.cost(), result.plan.solved(), result.plan.message(),
          planning::to_string(result.plan.planner)};
}

}  // namespace

void bind_planning(py::module_& m) {
  py::class_<Plan>(m, "Plan", R"doc(What plan returns.

Examples
--------
>>> world = intent.World.load("data/examples/grid8-world.json")
>>> path = intent.plan(world, world.true_reward(), planner="grid-optimal")
>>> path.solved, path.planner, path.waypoints.shape[1]
(True, 'grid-optimal', 3))doc")
      .def_readonly("waypoints", &Plan::waypoints, "[N, 3]: x, y (cells) and theta of each waypoint")
      .def_readonly("cost", &Plan::cost, "The path's cost: the integral of the reward's cost field along it")
      .def_readonly("solved", &Plan::solved, "Whether a path was found")
      .def_readonly("message", &Plan::message, "Why not solved (or \"solved\"), with the budget where it ran out")
      .def_readonly("planner", &Plan::planner, "The planner that ran");
  m.def("plan", &plan, py::arg("world"), py::arg("reward"), py::arg("planner") = "bitstar", py::arg("time") = 1.0,
        py::arg("refine") = true, py::arg("start") = py::none(), py::arg("goal") = py::none(), py::arg("seed") = 0,
        py::arg("robot") = "disc:0.25", py::arg("iterations") = 0, py::arg("tolerance") = 0.25, R"doc(
A collision-free path in `world` over the cost field of `reward` [N*N] (as
`intent plan`): OMPL's `planner` (rrtstar, informed-rrtstar, bitstar, prmstar,
fmtstar; grid-optimal, grid-soft) for `time` seconds (or `iterations`), then
Ipopt refinement when `refine`. start and goal: (x, y) in cells (defaults: as
the CLI chooses). An unreachable goal is a plan with solved False, not an
error. Releases the GIL.

Examples
--------
>>> world = intent.World.load("data/examples/grid8-world.json")
>>> path = intent.plan(world, world.true_reward(), planner="bitstar", iterations=500)
>>> path.solved
True)doc");
}

}  // namespace intent::python
