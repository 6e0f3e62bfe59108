// intent.maxent_irl, IrlResult and reward_sd: MaxEnt IRL (tabular, linear, mlp) and its posterior sd.

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <pybind11/stl.h>

#include "intent/common/error.hpp"
#include "intent/irl/feature_reward.hpp"
#include "intent/irl/laplace.hpp"
#include "intent/irl/maxent_irl.hpp"
#include "intent/worlds/reward_io.hpp"
#include "python/src/core_bindings.hpp"
#include "python/src/errors.hpp"
#include "python/src/numpy_eigen.hpp"

namespace intent::python {

using worlds::Demonstrations;
using worlds::TabularMdp;

namespace {

irl::IrlOptions irl_options(const std::string& model, double l2, const std::string& reward) {
  irl::IrlOptions options;
  options.model = irl::parse_reward_model(model, "model");
  options.l2 = l2;
  options.reward = irl::parse_reward_kind(reward);
  return options;
}

irl::IrlResult maxent_irl(const MdpPtr& mdp, const py::object& demos, const std::string& model, double l2, int steps,
                          std::vector<int> hidden, std::uint64_t seed, const py::object& validation, int patience,
                          int threads, const std::string& reward) {
  irl::IrlOptions options = irl_options(model, l2, reward);
  options.max_iterations = steps, options.hidden = std::move(hidden), options.seed = seed;
  options.patience = patience, options.threads = threads;
  const Demonstrations d = to_demos(demos, *mdp);
  std::optional<Demonstrations> held_out;
  if (!validation.is_none()) held_out = to_demos(validation, *mdp, "validation");
  py::gil_scoped_release release;
  return with_keywords({{"max_iterations", "steps"}}, [&] {
    return irl::maxent_irl(*mdp, d, options, "demos", held_out ? &*held_out : nullptr, "validation");
  });
}

py::array_t<double> reward_sd(const MdpPtr& mdp, const py::object& demos, const Array& reward, const std::string& model,
                              double l2, double prior_precision) {
  const irl::IrlOptions options = irl_options(model, l2, "state");
  const Demonstrations d = to_demos(demos, *mdp);
  const Eigen::VectorXd r = vector_view(reward, mdp->n_states, "reward");
  py::gil_scoped_release release;
  return to_numpy(irl::maxent_reward_sd(*mdp, d, r, options, prior_precision, "demos"));
}

// reward_sd, risk_averse_reward, apply_reward: what a fitted reward says about itself, and rewards from files.
void bind_posterior_and_rewards(py::module_& m) {
  m.def("reward_sd", &reward_sd, py::arg("mdp"), py::arg("demos"), py::arg("reward"), py::arg("model") = "tabular",
        py::arg("l2") = 0.01, py::arg("prior_precision") = 1.0, R"doc(
[S]: the Laplace posterior standard deviation of each state's reward, for a
tabular or linear `reward` [S] that maxent_irl fitted to `demos` with `model`
and `l2` (as `intent infer --uncertainty`): large where the demonstrations
say little. prior_precision > 0: the Gaussian prior on the values or weights
(the fit's L2 penalty over all K demonstrations is added). Releases the GIL.

Examples
--------
>>> import numpy as np
>>> mdp = intent.MDP.load("data/examples/corridor.mdp.json")  # 5 states, the charger at 4
>>> demos = "data/examples/corridor-demos.json"  # or Demos, or (states, actions) pairs
>>> fit = intent.maxent_irl(mdp, demos)
>>> sd = intent.reward_sd(mdp, demos, fit.reward)
>>> sd.shape
(5,))doc");
  m.def(
      "risk_averse_reward",
      [](const Array& reward, const Array& sd, double kappa) {
        const Eigen::VectorXd r = vector_view(reward, -1, "reward");
        return to_numpy(irl::risk_averse_reward(r, vector_view(sd, r.size(), "sd"), kappa));
      },
      py::arg("reward"), py::arg("sd"), py::arg("kappa"), R"doc(
[S]: ``r - kappa * sd`` everywhere but at the point estimate's argmax (the goal,
which keeps r): what `intent plan --risk kappa` plans with, so that a plan
avoids the cells the demonstrations left uncertain. kappa >= 0.

Examples
--------
>>> import numpy as np
>>> intent.risk_averse_reward(np.array([0.0, 1.0, 2.0]), np.array([1.0, 1.0, 1.0]), kappa=2.0)
array([-2., -1.,  2.]))doc");

  m.def(
      "apply_reward",
      [](const std::string& path, const MdpPtr& mdp) {
        return to_numpy(irl::apply_feature_reward(worlds::read_reward(path), *mdp, path));
      },
      py::arg("path"), py::arg("mdp"), R"doc(
[S]: the linear or mlp reward of an intent.reward file (`intent infer --model
linear|mlp`) recomputed on mdp's per-state features: a reward inferred in one
world, applied to another (a rearranged one, another size) with the same
features. IntentError naming the file for any other model (a tabular reward's
values describe only the states they were inferred on) or other features.

Examples
--------
>>> world = intent.World.load("data/examples/grid8-world.json")
>>> reward = intent.apply_reward("data/examples/grid8-reward-linear.json", world.mdp())
>>> bool(reward.argmax() == world.true_reward().argmax())
True)doc");
}

}  // namespace

void bind_irl(py::module_& m) {
  py::class_<irl::IrlResult>(m, "IrlResult", R"doc(What maxent_irl returns.

Examples
--------
>>> mdp = intent.MDP.load("data/examples/corridor.mdp.json")  # features: mud, charger
>>> fit = intent.maxent_irl(mdp, "data/examples/corridor-demos.json", model="linear")
>>> fit.parameters.shape, fit.loss_curve[-1] < fit.loss_curve[0]  # one weight per feature; the loss fell
((2,), True)
>>> len(fit.loss_curve) == fit.iterations + 1  # at the start and after each iteration
True)doc")
      .def_property_readonly(
          "reward", [](const irl::IrlResult& r) { return to_numpy(Eigen::VectorXd(r.reward)); },
          "[S] the inferred reward")
      .def_property_readonly(
          "parameters", [](const irl::IrlResult& r) { return to_numpy(Eigen::VectorXd(r.parameters)); },
          "theta: [S] (tabular), [F] (linear) or the mlp's weights")
      .def_readonly("loss_curve", &irl::IrlResult::loss_curve, "Regularised loss at the start and after each iteration")
      .def_readonly("iterations", &irl::IrlResult::iterations, "L-BFGS iterations run")
      .def_property_readonly(
          "stop_reason", [](const irl::IrlResult& r) { return irl::describe(r.stop); }, "Why the fit stopped")
      .def_property_readonly("converged", &irl::IrlResult::converged,
                             "A tolerance was met (not the iteration limit, a failed line search or early stopping)")
      .def_readonly("visitation_gap", &irl::IrlResult::visitation_gap, "||mu - mu_D||_inf at the result")
      .def_readonly("validation_curve", &irl::IrlResult::validation_curve,
                    "With validation demos: their MaxEnt loss at the start and after each iteration")
      .def_readonly("best_iteration", &irl::IrlResult::best_iteration,
                    "With validation demos: the iteration whose parameters are returned");
  m.def("maxent_irl", &maxent_irl, py::arg("mdp"), py::arg("demos"), py::arg("model") = "tabular", py::arg("l2") = 0.01,
        py::arg("steps") = 200, py::arg("hidden") = std::vector<int>{64, 64}, py::arg("seed") = 0,
        py::arg("validation") = py::none(), py::arg("patience") = 10, py::arg("threads") = 1,
        py::arg("reward") = "state", R"doc(
MaxEnt IRL from scratch: minimises ``L(r(theta)) + (l2/2) |theta|^2`` with L-BFGS.
model: "tabular" (a value per state), "linear" (weights on mdp.features) or
"mlp" (deep MaxEnt IRL: a tanh MLP on the features, widths `hidden`, initial
weights from `seed`). validation: held-out demos for early stopping (patience
iterations without improvement; the best parameters are returned).
reward: "state" (r [S]) or, tabular only, "state-action" (r [A*S], index a*S + s).
demos and validation: Demos, a path, or (states, actions) pairs. Releases the GIL.

Examples
--------
>>> import numpy as np
>>> mdp = intent.MDP.load("data/examples/corridor.mdp.json")  # 5 states, the charger at 4
>>> demos = "data/examples/corridor-demos.json"  # or Demos, or (states, actions) pairs
>>> fit = intent.maxent_irl(mdp, demos, model="tabular")
>>> int(fit.reward.argmax())  # where the demonstrations went
4
>>> fit.stop_reason
'gradient norm below tolerance')doc");

  bind_posterior_and_rewards(m);
}

// Grid worlds and planning.

}  // namespace intent::python
