// intent.RewardPrior: MandRIL reward priors, adapted to a user's demonstrations.

#include <exception>
#include <optional>
#include <string>
#include <vector>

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

namespace {

// Raised through meta-training when the Python progress callback raised: the
// Python error itself is rethrown once the GIL is held again.
struct CallbackRaised {};

constexpr const char* kMetaTrainDoc =
    R"doc(Meta-trains a MandRIL prior as `intent meta-train` does and returns it (also written to `out`,
with out.ckpt, out.curves.csv and out.curves.png). task_set: a task set's directory (Tasks.load), which
then decides family and size; else the family's streams ("grid" or "sprite") of N = size. model: "" (the
family's default), "linear", "mlp", "typed", "cnn", "cell" or "typed-pixels". outer: "maml" or
"implicit". progress: called as progress(done, total) after each iteration; what it raises stops the
run and reaches the caller (the last checkpoint stays; resume=True continues from it). Raises
IntentError naming the argument for a value out of range, or the file for a task set it refuses.

Examples
--------
>>> import tempfile
>>> tmp = tempfile.mkdtemp()
>>> prior = intent.meta_train(tmp + "/rooms.pt", task_set="examples/task-set", iterations=20,
...                           validation_every=10, progress=lambda done, total: None)
>>> prior.metadata["training"]["iterations"], prior.metadata["model"]["architecture"]
(20, 'mlp'))doc";

RewardPrior meta_train(const std::string& out, const std::optional<std::string>& task_set, const std::string& family,
                       int size, const std::string& model, int iterations, int meta_batch, int inner_steps,
                       double inner_lr, bool learn_alpha, const std::string& outer, double outer_lr,
                       const std::vector<int>& support_demos, int query_demos, int validation_tasks,
                       int validation_every, int hidden, std::uint64_t seed, int threads, bool resume,
                       const py::object& progress) {
  irl::mandril::MetaTrainConfig c;
  c.task_set = task_set.value_or("");
  c.family = irl::mandril::parse_task_family(family);
  c.grid = size, c.architecture = model, c.iterations = iterations, c.meta_batch = meta_batch;
  c.inner_steps = inner_steps, c.inner_lr = inner_lr, c.learn_alpha = learn_alpha;
  c.outer = irl::mandril::parse_outer_gradient(outer), c.outer_lr = outer_lr;
  c.support_demos = support_demos, c.query_demos = query_demos;
  c.validation_tasks = validation_tasks, c.validation_every = validation_every;
  c.hidden = hidden, c.seed = seed, c.threads = threads;
  c.provenance = {{"command", "intent.meta_train (Python)"}};
  std::exception_ptr raised;
  if (!progress.is_none())
    c.on_iteration = [&progress, &raised](int done, int total) {
      py::gil_scoped_acquire gil;
      try {
        progress(done, total);
      } catch (py::error_already_set&) {
        raised = std::current_exception();
        throw CallbackRaised{};
      }
    };
  try {
    py::gil_scoped_release release;
    irl::mandril::meta_train(c, out, resume);
  } catch (const CallbackRaised&) {
    std::rethrow_exception(raised);
  }
  return RewardPrior::load(out);
}

}  // namespace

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
  m.def("meta_train", &meta_train, py::arg("out"), py::kw_only(), py::arg("task_set") = py::none(),
        py::arg("family") = "grid", py::arg("size") = 8, py::arg("model") = "", py::arg("iterations") = 2000,
        py::arg("meta_batch") = 8, py::arg("inner_steps") = 1, py::arg("inner_lr") = 0.1,
        py::arg("learn_alpha") = false, py::arg("outer") = "maml", py::arg("outer_lr") = 1e-3,
        py::arg("support_demos") = std::vector<int>{4}, py::arg("query_demos") = 16, py::arg("validation_tasks") = 64,
        py::arg("validation_every") = 100, py::arg("hidden") = 32, py::arg("seed") = 0, py::arg("threads") = 0,
        py::arg("resume") = false, py::arg("progress") = py::none(), kMetaTrainDoc);
}

}  // namespace intent::python
