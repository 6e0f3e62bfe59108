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
             std::optional<int> steps, std::optional<std::string> adaptation) {
            const auto demos = py::module_::import("intent._intent")
                                   .attr("Demos")
                                   .attr("coerce")(demo_input)
                                   .cast<worlds::Demonstrations>();
            if (adaptation && *adaptation != "map" && *adaptation != "steps")
              throw Error("", "adaptation", "expected 'map' or 'steps', got '" + *adaptation + "'");
            const bool map = adaptation ? *adaptation == "map" : prior.has_learned_precision();
            py::gil_scoped_release release;
            if (map) return prior.map_adapted(world, demos, steps ? *steps : 0);
            irl::mandril::Adaptation by_steps;
            by_steps.steps = steps ? *steps : -1;
            return prior.adapted(world, demos, by_steps);
          },
          py::arg("world"), py::arg("demos"), py::arg("steps") = py::none(), py::arg("adaptation") = py::none(),
          "The prior adapted to `demos` (Demos, a path, or (states, actions) pairs) in `world` (World). "
          "`adaptation`: \"map\" (Newton to the MAP under the prior's Gaussian: typed priors), \"steps\" "
          "(`steps` gradient steps, default the prior's own), or None: map for a prior with a learned "
          "precision (meta-trained with outer=\"implicit\"), else steps. With map, `steps` names the implicit "
          "prior of that many steps instead of the learned one. Releases the GIL.")
      .def_property_readonly("has_learned_precision", &RewardPrior::has_learned_precision,
                             "Whether the prior holds a learned Gaussian over its typed block (MAP is its rule)")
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
