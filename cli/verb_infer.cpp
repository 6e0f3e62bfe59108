// intent infer: a reward from demonstrations (MaxEnt IRL).

#include <cstdio>
#include <memory>
#include <optional>
#include <tuple>

#include "cli/torch_seams.hpp"
#include "cli/verb_infer.hpp"
#include "cli/verbs.hpp"
#include "intent/common/error.hpp"
#include "intent/irl/feature_reward.hpp"
#include "intent/irl/maxent_irl.hpp"
#include "intent/irl/mlp_reward.hpp"
#include "intent/worlds/demonstrations.hpp"
#include "intent/worlds/png.hpp"
#include "intent/worlds/render_grid.hpp"
#include "intent/worlds/reward_io.hpp"

namespace intent::cli {

namespace {

// MaxEnt IRL from scratch: tabular, linear or mlp. Returns the title.
std::string fitted_reward(InferArgs& args, const worlds::Demonstrations& demos, worlds::RewardFile& reward) {
  const TaskInput& task = args.task;
  args.options.model = irl::parse_reward_model(args.model);
  args.options.show_progress = true;
  if (args.uncertainty && args.model == "mlp")
    throw Error("", "--uncertainty", "has no Laplace posterior for an mlp reward: use --model linear or tabular");
  std::optional<worlds::Demonstrations> validation;
  if (!args.validation_demos.empty()) validation = worlds::read_demos(args.validation_demos);
  const irl::IrlResult fit = irl::maxent_irl(task.mdp, demos, args.options, args.demos,
                                             validation ? &*validation : nullptr, args.validation_demos);
  reward.model = args.model;
  reward.values = fit.reward;
  if (args.model == "linear") {
    reward.weights = fit.parameters;
    reward.feature_names = task.mdp.feature_names;
  }
  if (args.model == "mlp") {  // the network itself, so that infer --model applies it to other states
    const irl::MlpReward network(task.mdp.features, args.options.hidden);
    reward.mlp_hidden = args.options.hidden;
    reward.mlp_parameters = fit.parameters;
    reward.feature_mean = network.feature_mean().transpose();
    reward.feature_scale = network.feature_scale().transpose();
    reward.feature_names = task.mdp.feature_names;
  }
  if (args.uncertainty)
    reward.sd = irl::maxent_reward_sd(task.mdp, demos, fit.reward, args.options, args.prior_precision, args.demos);
  reward.info = {{"source", task.source()},
                 {"demos", args.demos},
                 {"demonstrations", demos.trajectories.size()},
                 {"l2", args.options.l2},
                 {"iterations", fit.iterations},
                 {"converged", fit.converged()},
                 {"stop_reason", irl::describe(fit.stop)},
                 {"loss", fit.loss_curve.back()},
                 {"loss_curve", fit.loss_curve},
                 {"visitation_gap", fit.visitation_gap}};
  if (args.model == "mlp")
    reward.info["mlp"] = {{"hidden", args.options.hidden},
                          {"parameters", fit.parameters.size()},
                          {"seed", args.options.seed},
                          {"activation", "tanh"}};
  if (validation)
    reward.info["validation"] = {{"demos", args.validation_demos},
                                 {"patience", args.options.patience},
                                 {"best_iteration", fit.best_iteration},
                                 {"loss_curve", fit.validation_curve}};
  return "inferred reward (" + args.model + ", " + std::to_string(demos.trajectories.size()) + " demos, " +
         std::to_string(fit.iterations) + " iterations)";
}

// --model r.json: the reward file's linear or mlp model recomputed on this task's features.
std::string applied_reward(const InferArgs& args, worlds::RewardFile& reward) {
  const worlds::RewardFile source = worlds::read_reward(args.model);
  reward = irl::reward_on(source, args.task.mdp, args.model);
  reward.info = {{"source", args.task.source()},
                 {"applied", args.model},
                 {"inferred_on", source.info.value("source", std::string())}};
  return source.model + " reward of " + args.model;
}

void infer(InferArgs& args) {
  check_output_path(args.out, "--out");
  check_output_path(args.png, "--png");
  check_output_path(args.model_out, "--model-out");
  check_output_path(args.sd_png, "--sd-png");
  if (!args.sd_png.empty() && !args.uncertainty) throw Error("", "--sd-png", "needs --uncertainty");
  if (!args.adaptation.empty() && args.prior.empty()) throw Error("", "--adaptation", "needs --prior");
  TaskInput& task = args.task;
  const bool model_file = args.model_file();
  if (!args.prior.empty() && model_file)
    throw Error("", "--prior", "give a prior to adapt or a model to apply, not both");
  if (args.reward_file() && args.uncertainty)
    throw Error("", "--uncertainty",
                "a reward file's sd describes the states it was inferred on; infer the posterior here from --demos");
  if (model_file && !args.demos.empty())
    throw Error("", "--demos", "a saved model is applied as it is; to adapt it, give it as --prior");
  if (!model_file && args.demos.empty()) throw Error("", "--demos", "required (the demonstrations to learn from)");
  task.load();
  worlds::Demonstrations demos;
  if (!args.demos.empty()) demos = worlds::read_demos(args.demos);

  worlds::RewardFile reward;
  reward.grid_rows = task.mdp.grid_rows;
  reward.grid_cols = task.mdp.grid_cols;
  const std::string title = args.reward_file()                  ? applied_reward(args, reward)
                            : !args.prior.empty() || model_file ? learned_reward(args, demos, reward)
                                                                : fitted_reward(args, demos, reward);
  reward.states_digest = worlds::state_digest(task.mdp);
  if (args.uncertainty) reward.info["posterior"] = {{"prior_precision", args.prior_precision}};
  worlds::write_reward(args.out, reward);
  for (const auto& [png, values, what] :
       {std::tuple{args.png, &reward.values, title}, {args.sd_png, &reward.sd, "posterior sd of the " + title}}) {
    if (png.empty()) continue;
    if (task.mdp.grid_rows > 0) {
      worlds::write_png(png, worlds::render_reward(*values, task.mdp.grid_rows, task.mdp.grid_cols,
                                                   task.scene ? &*task.scene : nullptr, what,
                                                   demos.trajectories.empty() ? nullptr : &demos));
    } else {
      std::fprintf(stderr, "intent: notice: %s has no grid layout, so no heat map is drawn (%s skipped)\n",
                   task.source().c_str(), png == args.png ? "--png" : "--sd-png");
    }
  }
}

}  // namespace

void add_infer_verb(CLI::App& app) {
  auto args = std::make_shared<InferArgs>();
  CLI::App* verb = app.add_subcommand(
      "infer",
      "Infer a reward from demonstrations (MaxEnt IRL), from scratch or from a meta-learned prior.\n"
      "  --model tabular|linear   fit a value per state, or weights on the per-state features;\n"
      "  --model mlp              deep MaxEnt IRL: a tanh MLP on the per-state features (--hidden, --seed),\n"
      "                           early-stopped on --validation-demos when given;\n"
      "  --prior prior.pt         adapt a MandRIL prior to the demonstrations (--model-out keeps the result);\n"
      "  --model adapted.pt       apply a saved (adapted) model to this world, without demonstrations;\n"
      "  --model reward.json      apply a linear or mlp reward inferred elsewhere to this task's features.");
  args->task.add_options(*verb);
  verb->add_option("--demos", args->demos, "Demonstrations (intent.demos)");
  verb->add_option("--model", args->model, "tabular, linear, mlp, a saved model (.pt) or a linear/mlp reward (.json)")
      ->capture_default_str();
  verb->add_option("--hidden", args->options.hidden, "mlp: hidden layer widths, comma-separated")
      ->delimiter(',')
      ->capture_default_str();
  verb->add_option("--seed", args->options.seed, "mlp: seed of the initial weights")->capture_default_str();
  verb->add_option("--validation-demos", args->validation_demos,
                   "Held-out demonstrations (intent.demos): stop when their MaxEnt loss has not improved for\n"
                   "--patience iterations, and keep the parameters where it was lowest");
  verb->add_option("--patience", args->options.patience, "With --validation-demos: iterations without improvement")
      ->capture_default_str();  // checked by maxent_irl, which names it
  verb->add_option("--prior", args->prior, "A MandRIL prior to adapt (LibTorch archive from meta-train)");
  verb->add_option("--adaptation", args->adaptation,
                   "With --prior: map (Newton to the MAP under the prior's Gaussian: typed priors; it cannot\n"
                   "diverge) or steps (the prior's gradient steps); default: map for a prior meta-trained with\n"
                   "--outer implicit, else steps")
      ->check(CLI::IsMember({"map", "steps"}));
  verb->add_option("--model-out", args->model_out, "With --prior: write the adapted model here");
  auto* steps_option = verb->add_option("--steps", args->options.max_iterations,
                                        "Maximum L-BFGS iterations; with --prior, adaptation steps (default: the "
                                        "prior's own, chosen in meta-training); with --adaptation map, the steps\n"
                                        "whose implicit prior the MAP uses (default: the prior's learned one)")
                           ->capture_default_str();
  verb->add_option("--l2", args->options.l2, "L2 penalty (l2/2)*|theta|^2")->capture_default_str();
  verb->add_option("--threads", args->options.threads, "Solver threads")->capture_default_str();
  verb->add_option("--out", args->out, "Output reward (intent.reward)")->required();
  verb->add_option("--png", args->png, "Also write the reward as a heat map (grid tasks)");
  verb->add_flag("--uncertainty", args->uncertainty,
                 "Also compute the reward's posterior standard deviation per state (Laplace, exact Hessian): for\n"
                 "--prior over the adapted model's head (kept by --model-out, so that --model gives it in other\n"
                 "worlds), for tabular and linear over their parameters; written as \"sd\" in --out");
  auto* precision_option =
      verb->add_option("--prior-precision", args->prior_precision,
                       "With --uncertainty: precision of the Gaussian prior on the posterior's parameters (for a\n"
                       "--prior with a learned precision, default: that one)")
          ->check(positive_number())
          ->capture_default_str();
  verb->add_option("--sd-png", args->sd_png, "With --uncertainty: the standard deviation as a heat map");
  verb->callback([args, steps_option, precision_option] {
    args->steps_given = steps_option->count() > 0;
    args->prior_precision_given = precision_option->count() > 0;
    infer(*args);
  });
}

}  // namespace intent::cli
