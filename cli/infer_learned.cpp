// intent infer --prior / --model m.pt: the LibTorch part of infer (intent-torch only).

#include "cli/torch_seams.hpp"
#include "cli/verb_infer.hpp"
#include "intent/common/error.hpp"
#include "intent/irl/mandril/mandril.hpp"

namespace intent::cli {

std::string learned_reward(InferArgs& args, const worlds::Demonstrations& demos, worlds::RewardFile& reward) {
  const TaskInput& task = args.task;
  const bool model_file = args.model_file();
  const auto loaded = irl::mandril::RewardPrior::load(model_file ? args.model : args.prior);
  auto applied = loaded;
  int steps = 0;
  bool map = false;
  // An MDP (--mdp): mlp, linear and typed priors read its features and adapt by their gradient steps.
  const bool on_mdp = !task.scene;
  if (on_mdp && (args.adaptation == "map" || args.uncertainty))
    throw Error("", args.uncertainty ? "--uncertainty" : "--adaptation",
                "MAP and the posterior are of typed priors in worlds (--world); on an MDP a prior adapts by its "
                "gradient steps");
  if (!args.prior.empty()) {
    worlds::check_demos_fit(demos, task.mdp, args.demos);
    map = !on_mdp && (args.adaptation == "map" || (args.adaptation.empty() && loaded.has_learned_precision()));
    steps = args.steps_given ? args.options.max_iterations : map ? 0 : loaded.inner_steps();
    applied = map      ? loaded.map_adapted(*task.scene, demos, steps)
              : on_mdp ? loaded.adapted(task.mdp, demos, {steps})
                       : loaded.adapted(*task.scene, demos, {steps});
    if (args.uncertainty) {
      // 0: the prior's own learned precision (the posterior of the MAP problem it adapted by).
      if (loaded.has_learned_precision() && !args.prior_precision_given) args.prior_precision = 0.0;
      applied = applied.with_posterior(*task.scene, demos, args.prior_precision);
    }
    if (!args.model_out.empty()) applied.save(args.model_out, {{"adapted_on", task.source()}, {"demos", args.demos}});
  }
  reward.model = model_file ? "model:" + args.model : "mandril";
  reward.values = on_mdp ? applied.reward(task.mdp) : applied.reward(*task.scene);
  if (args.uncertainty) reward.sd = applied.reward_sd(*task.scene);
  if (!reward.values.allFinite())
    throw Error("", "--steps", "adaptation diverged (non-finite rewards); use fewer --steps");
  reward.info = {{"source", task.source()},
                 {"model", model_file ? args.model : args.prior},
                 {"adaptation", model_file ? "none"
                                : map      ? "map"
                                           : "steps"},
                 {"steps", steps},
                 {"demonstrations", demos.trajectories.size()}};
  const std::string how = map ? (steps == 0 ? "MAP" : "MAP, implicit prior of " + std::to_string(steps) + " steps")
                              : std::to_string(steps) + " steps";
  return model_file ? "reward of " + args.model
                    : "MandRIL reward (" + std::to_string(demos.trajectories.size()) + " demos, " + how + ")";
}

}  // namespace intent::cli
