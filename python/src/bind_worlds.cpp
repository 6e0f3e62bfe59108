// intent.World: grid worlds, their MDPs, true rewards and expert demonstrations.

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <pybind11/stl.h>

#include "intent/common/error.hpp"
#include "intent/common/rng.hpp"
#include "intent/irl/experts.hpp"
#include "intent/worlds/grid_world.hpp"
#include "intent/worlds/world_io.hpp"
#include "python/src/core_bindings.hpp"
#include "python/src/errors.hpp"
#include "python/src/numpy_eigen.hpp"

namespace intent::python {

using worlds::Demonstrations;
using worlds::GridScene;
using worlds::TabularMdp;

void bind_worlds(py::module_& m) {
  py::class_<GridScene>(m, "World", R"doc(A grid world (intent.world): scene, task and true reward.

Examples
--------
>>> world = intent.World.load("data/examples/grid8-world.json")
>>> world.size, world.mdp().n_states
(8, 64)
>>> len(world.expert_demos(count=4))
4)doc")
      .def_static("load", &worlds::read_world, py::arg("path"), "Reads an intent.world file.")
      .def_static(
          "generate",
          [](int size, std::uint64_t seed) {
            worlds::GridWorldConfig config;
            config.size = size, config.seed = seed;
            return worlds::generate_grid_world(config);
          },
          py::arg("size") = 8, py::arg("seed") = 0, "A grid world as `intent world --size N --seed K` makes it.")
      .def(
          "save", [](const GridScene& w, const std::string& path) { worlds::write_world(path, w); }, py::arg("path"))
      .def_readonly("size", &GridScene::size, "N: the world has N x N cells, state = row * N + col")
      .def(
          "mdp", [](const GridScene& w) { return MdpPtr(std::make_shared<TabularMdp>(worlds::grid_mdp(w))); },
          "The world's tabular MDP (features, true reward included)")
      .def(
          "true_reward", [](const GridScene& w) { return to_numpy(worlds::true_reward(w)); }, "[N*N]")
      .def(
          "expert_demos",
          [](const GridScene& w, int count, std::uint64_t seed) {
            const TabularMdp mdp = worlds::grid_mdp(w);
            Rng rng(seed);
            return irl::sample_demonstrations(mdp, mdp.reward, irl::ExpertKind::Optimal, count, worlds::start_cells(w),
                                              rng);
          },
          py::arg("count") = 8, py::arg("seed") = 0,
          "Optimal-expert demonstrations of the true reward from the world's start cells");
}

}  // namespace intent::python
