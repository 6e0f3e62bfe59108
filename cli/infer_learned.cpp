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
  if (!args.prior.empty()) {
    worlds::check_demos_fit(demos, task.mdp, args.demos);
    steps = args.steps_given ? args.options.max_iterations : loaded.inner_steps();
    applied = loaded.adapted(*task.scene, demos, {steps});
    if (args.uncertainty) applied = applied.with_posterior(*task.scene, demos, args.prior_precision);
    if (!args.model_out.empty()) applied.save(args.model_out, {{"adapted_on", task.source()}, {"demos", args.demos}});
  }
  reward.model = model_file ? "model:" + args.model : "mandril";
  reward.values = applied.reward(*task.scene);
  if (args.uncertainty) reward.sd = applied.reward_sd(*task.scene);
  if (!reward.values.allFinite())
    throw Error("", "--steps", "adaptation diverged (non-finite rewards); use fewer --steps");
  reward.info = {{"source", task.source()},
                 {"model", model_file ? args.model : args.prior},
                 {"steps", steps},
                 {"demonstrations", demos.trajectories.size()}};
  return model_file ? "reward of " + args.model
                    : "MandRIL reward (" + std::to_string(demos.trajectories.size()) + " demos, " +
                          std::to_string(steps) + " steps)";
}

}  // namespace intent::cli
