// intent.RewardPrior: MandRIL reward priors, adapted to a user's demonstrations.

#include <optional>
#include <string>

#include <pybind11/stl.h>

#include "intent/common/error.hpp"
#include "intent/irl/mandril/mandril.hpp"
#include "intent/worlds/demonstrations.hpp"
#include "intent/worlds/grid_world.hpp"
#include "python/src/errors.hpp"
#include "python/src/numpy_eigen.hpp"
#include "python/src/torch_bindings.hpp"

namespace intent::python {

using irl::mandril::RewardPrior;

// MandRIL reward priors.
void bind_reward_priors(py::module_& m) {
  py::class_<RewardPrior>(m, "RewardPrior", R"doc(
A MandRIL reward prior (from `intent meta-train`), or a model adapted from one.

Examples
--------
>>> world = intent.World.load("data/examples/grid8-world.json")
>>> prior = intent.RewardPrior.load("data/priors/grid8.pt")
>>> reward = prior.adapt(world, world.expert_demos(count=4)).reward(world)
>>> bool(reward.argmax() == world.true_reward().argmax())  # the goal, from 4 demonstrations
True)doc")
      .def_static("load", &RewardPrior::load, py::arg("path"), "Reads a prior or adapted model (.pt).")
      .def(
          "adapt",
          [](const RewardPrior& prior, const worlds::GridScene& world, const py::object& demo_input,
             std::optional<int> steps) {
            const auto demos = py::module_::import("intent._intent")
                                   .attr("Demos")
                                   .attr("coerce")(demo_input)
                                   .cast<worlds::Demonstrations>();
            irl::mandril::Adaptation adaptation;
            adaptation.steps = steps ? *steps : -1;
            py::gil_scoped_release release;
            return prior.adapted(world, demos, adaptation);
          },
          py::arg("world"), py::arg("demos"), py::arg("steps") = py::none(),
          "The prior adapted to `demos` (Demos, a path, or (states, actions) pairs) in `world` (World), `steps` "
          "gradient steps (default: the prior's "
          "own). Releases the GIL.")
      .def(
          "reward", [](const RewardPrior& p, const worlds::GridScene& world) { return to_numpy(p.reward(world)); },
          py::arg("world"), "[N*N]: the model's reward in `world`")
      .def(
          "save", [](const RewardPrior& p, const std::string& path) { p.save(path, nlohmann::json::object()); },
          py::arg("path"), "Writes the model (.pt), atomically.")
      .def_property_readonly("inner_steps", &RewardPrior::inner_steps,
                             "The adaptation steps chosen in meta-training (adapt's default)")
      .def_property_readonly(
          "metadata", [](const RewardPrior& p) { return json_to_python(p.metadata()); },
          "The model file's metadata (architecture, training command and settings) as a dict");
}

}  // namespace intent::python
