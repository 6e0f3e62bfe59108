// intent.World: grid worlds, their MDPs, true rewards and expert demonstrations.

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <pybind11/numpy.h>
#include <pybind11/stl.h>
#include <opencv2/core.hpp>

#include "intent/common/error.hpp"
#include "intent/common/rng.hpp"
#include "intent/irl/experts.hpp"
#include "intent/worlds/grid_world.hpp"
#include "intent/worlds/nav2d.hpp"
#include "intent/worlds/png.hpp"
#include "intent/worlds/render_grid.hpp"
#include "intent/worlds/task_set.hpp"
#include "intent/worlds/world_generation.hpp"
#include "intent/worlds/world_io.hpp"
#include "python/src/core_bindings.hpp"
#include "python/src/errors.hpp"
#include "python/src/numpy_eigen.hpp"

namespace intent::python {

using worlds::Demonstrations;
using worlds::GridScene;
using worlds::TabularMdp;

namespace {

// World.generate: the arguments of `intent world`, as worlds::generate_world takes them.
GridScene generated_world(int size, std::uint64_t seed, const std::string& family,
                          const std::optional<std::string>& split, const std::string& counts, double slip, int horizon,
                          double discount, int object_types) {
  worlds::WorldSpec spec;
  spec.family = family, spec.split = split;
  worlds::GridWorldConfig& c = spec.config;
  c.size = size, c.seed = seed, c.slip = slip, c.horizon = horizon, c.discount = discount;
  c.n_object_types = object_types, c.counts = worlds::parse_counts(counts);
  return worlds::generate_world(spec);
}

constexpr const char* kGenerateDoc =
    R"doc(The world `intent world --family FAMILY --size N --seed K [--split S] ...` makes, the same for the
same arguments. family: "grid" (split None: any object types in any role; "train", "test-seen",
"test-unseen": the meta-learning splits) or "sprite" (split None: "train"; "test-unseen": held-out
sprites). counts: "fixed" or "random" (every role's cell count drawn). slip: the probability that a
move is replaced by another. horizon 0: 2N. object_types: grid only. Raises IntentError naming the
argument for a value out of range.

Examples
--------
>>> world = intent.World.generate(8, 3, family="sprite", split="test-unseen")
>>> world.render().shape  # 40-px sprite cells, and a caption strip below
(402, 320, 3))doc";

}  // namespace

py::array_t<std::uint8_t> rgb_array(const cv::Mat& bgr) {
  py::array_t<std::uint8_t> rgb({bgr.rows, bgr.cols, 3});
  auto out = rgb.mutable_unchecked<3>();
  for (int y = 0; y < bgr.rows; ++y)
    for (int x = 0; x < bgr.cols; ++x) {
      const cv::Vec3b& p = bgr.at<cv::Vec3b>(y, x);
      out(y, x, 0) = p[2], out(y, x, 1) = p[1], out(y, x, 2) = p[0];
    }
  return rgb;
}

namespace {

// intent.Task and intent.Tasks: a task set (worlds/task_set.hpp) as read.
void bind_task_sets(py::module_& m) {
  using worlds::TaskSet;
  using worlds::TaskSetEntry;
  py::class_<TaskSetEntry>(m, "Task", R"doc(One task of a task set: the support environment A and the query
environment B (worlds, or MDPs in a set of intent.mdp files), the demonstrations recorded in each (None
where the set gives none) and its split.

Examples
--------
>>> task = intent.Tasks.load("examples/task-set").split("test")[0]
>>> task.name, task.split, task.support.size, task.support_demos is None
('test-00', 'test', 5, True))doc")
      .def_readonly("name", &TaskSetEntry::name, "The index entry's name, else \"task <i>\"")
      .def_property_readonly(
          "split", [](const TaskSetEntry& t) { return worlds::to_string(t.split); }, "train, validation or test")
      .def_property_readonly(
          "support",
          [](const TaskSetEntry& t) { return t.task.support_mdp ? std::nullopt : std::optional(t.task.support); },
          "World A, or None in a set of MDPs")
      .def_property_readonly(
          "query", [](const TaskSetEntry& t) { return t.task.query_mdp ? std::nullopt : std::optional(t.task.query); },
          "World B, or None in a set of MDPs")
      .def_property_readonly(
          "support_mdp",
          [](const TaskSetEntry& t) { return MdpPtr(std::make_shared<TabularMdp>(worlds::support_mdp(t.task))); },
          "A's MDP: the set's, or the world's")
      .def_property_readonly(
          "query_mdp",
          [](const TaskSetEntry& t) { return MdpPtr(std::make_shared<TabularMdp>(worlds::query_mdp(t.task))); },
          "B's MDP: the set's, or the world's")
      .def_property_readonly(
          "support_demos", [](const TaskSetEntry& t) { return t.task.support_demos; }, "Demos recorded in A, or None")
      .def_property_readonly(
          "query_demos", [](const TaskSetEntry& t) { return t.task.query_demos; }, "Demos recorded in B, or None");
  py::class_<TaskSet>(m, "Tasks", R"doc(A task set (a directory with the index tasks.json, docs/formats.md): what
`intent meta-train --task-set DIR` and `intent eval irl --task-set DIR` read.

Examples
--------
>>> tasks = intent.Tasks.load("examples/task-set")
>>> len(tasks), tasks.family, tasks.size
(48, 'grid', 5)
>>> [len(tasks.split(s)) for s in ("train", "validation", "test")]
[24, 8, 16]
>>> tasks[0].support.true_reward().shape
(25,))doc")
      .def_static("load", &worlds::read_task_set, py::arg("directory"),
                  "Reads the set in `directory` and every file its index names. Raises IntentError naming the "
                  "index and the entry's field, or the file, for anything the readers refuse.")
      .def_readonly("family", &TaskSet::family, "grid, sprite or nav2d: of every world; mdp for a set of MDPs")
      .def_readonly("size", &TaskSet::size, "N of every world; 0 for MDPs")
      .def_readonly("feature_names", &TaskSet::feature_names, "Of every MDP (empty for worlds)")
      .def("__len__", [](const TaskSet& s) { return s.tasks.size(); })
      .def(
          "__getitem__",
          [](const TaskSet& s, std::size_t i) {
            if (i >= s.tasks.size()) throw py::index_error("task index out of range");
            return s.tasks[i];
          },
          py::arg("i"))
      .def(
          "split",
          [](const TaskSet& s, const std::string& name) {
            std::vector<TaskSetEntry> out;
            for (const TaskSetEntry* t : s.of(worlds::parse_task_set_split(name, "", "split"))) out.push_back(*t);
            return out;
          },
          py::arg("name"), "The tasks of split `name` (train, validation or test), in the index's order");
}

}  // namespace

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
      .def_static("generate", &generated_world, py::arg("size") = 8, py::arg("seed") = 0, py::kw_only(),
                  py::arg("family") = "grid", py::arg("split") = py::none(), py::arg("counts") = "fixed",
                  py::arg("slip") = 0.0, py::arg("horizon") = 0, py::arg("discount") = 0.99,
                  py::arg("object_types") = 8, kGenerateDoc)
      .def(
          "with_walls",
          [](const GridScene& w, int walls, std::uint64_t seed) {
            if (walls < 0 || walls > 64) throw Error("", "walls", "expected 0 to 64 walls");
            GridScene out = w;
            worlds::add_walls(out, walls, seed);
            return out;
          },
          py::arg("walls") = 4, py::arg("seed") = 0,
          "This world with `walls` walls added for the continuous planner, as `intent world --family nav2d "
          "--from world.json --walls W --seed K` adds them (every start cell that reached the goal still does)")
      .def(
          "render", [](const GridScene& w) { return rgb_array(worlds::render_scene(w)); },
          "[H, W, 3] uint8 RGB: the picture `intent world --png` writes (the cells, then a caption strip)")
      .def(
          "save_png",
          [](const GridScene& w, const std::string& path) { worlds::write_png(path, worlds::render_scene(w)); },
          py::arg("path"), "Writes render()'s picture as a PNG (atomically): the file `intent world --png` writes.")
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
  bind_task_sets(m);
}

}  // namespace intent::python
