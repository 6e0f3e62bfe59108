// intent infer: a reward from demonstrations (MaxEnt IRL).

#include <cstdio>
#include <memory>
#include <optional>
#include <tuple>

#include "cli/torch_seams.hpp"
#include "cli/verb_infer.hpp"
#include "cli/verbs.hpp"
#include "common/error.hpp"
#include "irl/laplace.hpp"
#include "irl/maxent_irl.hpp"
#include "worlds/demonstrations.hpp"
#include "worlds/png.hpp"
#include "worlds/render_grid.hpp"
#include "worlds/reward_io.hpp"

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
  if (args.uncertainty) {
    // The Laplace posterior of the fitted parameters: J = I (tabular) or the
    // features (linear); the L2 penalty of all K demonstrations' loss adds
    // K·l2 to the prior's precision.
    constexpr int kMaxTabularStates = 4096;  // S Hessian-vector products and an S × S inverse
    if (args.model == "tabular" && task.mdp.n_states > kMaxTabularStates)
      throw Error("", "--uncertainty",
                  "a tabular posterior needs one Hessian-vector product per state; this MDP has " +
                      std::to_string(task.mdp.n_states) + " (at most " + std::to_string(kMaxTabularStates) +
                      "): use --model linear");
    const Eigen::MatrixXd jacobian = args.model == "linear"
                                         ? Eigen::MatrixXd(task.mdp.features)
                                         : Eigen::MatrixXd::Identity(task.mdp.n_states, task.mdp.n_states);
    const irl::DemoStatistics stats = irl::demo_statistics(task.mdp, demos, irl::RewardKind::State, args.demos);
    const double precision = args.prior_precision + stats.count * args.options.l2;
    reward.sd = irl::reward_sd(jacobian, irl::laplace_covariance(task.mdp, stats, fit.reward, jacobian, precision));
  }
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

void infer(InferArgs& args) {
  check_output_path(args.out, "--out");
  check_output_path(args.png, "--png");
  check_output_path(args.model_out, "--model-out");
  check_output_path(args.sd_png, "--sd-png");
  if (!args.sd_png.empty() && !args.uncertainty) throw Error("", "--sd-png", "needs --uncertainty");
  TaskInput& task = args.task;
  const bool model_file = args.model_file();
  if (!args.prior.empty() && model_file)
    throw Error("", "--prior", "give a prior to adapt or a model to apply, not both");
  if ((!args.prior.empty() || model_file) && task.world_path.empty())
    throw Error("", "--world", "learned reward models see worlds (--world), not tabular MDPs");
  if (model_file && !args.demos.empty())
    throw Error("", "--demos", "a saved model is applied as it is; to adapt it, give it as --prior");
  if (!model_file && args.demos.empty()) throw Error("", "--demos", "required (the demonstrations to learn from)");
  task.load();
  worlds::Demonstrations demos;
  if (!args.demos.empty()) demos = worlds::read_demos(args.demos);

  worlds::RewardFile reward;
  reward.grid_rows = task.mdp.grid_rows;
  reward.grid_cols = task.mdp.grid_cols;
  const std::string title =
      !args.prior.empty() || model_file ? learned_reward(args, demos, reward) : fitted_reward(args, demos, reward);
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
      "  --model adapted.pt       apply a saved (adapted) model to this world, without demonstrations.");
  args->task.add_options(*verb);
  verb->add_option("--demos", args->demos, "Demonstrations (intent.demos)");
  verb->add_option("--model", args->model, "tabular, linear, mlp, or a saved model file (.pt)")->capture_default_str();
  verb->add_option("--hidden", args->options.hidden, "mlp: hidden layer widths, comma-separated")
      ->delimiter(',')
      ->capture_default_str();
  verb->add_option("--seed", args->options.seed, "mlp: seed of the initial weights")->capture_default_str();
  verb->add_option("--validation-demos", args->validation_demos,
                   "Held-out demonstrations (intent.demos): stop when their MaxEnt loss has not improved for\n"
                   "--patience iterations, and keep the parameters where it was lowest");
  verb->add_option("--patience", args->options.patience, "With --validation-demos: iterations without improvement")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  verb->add_option("--prior", args->prior, "A MandRIL prior to adapt (LibTorch archive from meta-train)");
  verb->add_option("--model-out", args->model_out, "With --prior: write the adapted model here");
  auto* steps_option = verb->add_option("--steps", args->options.max_iterations,
                                        "Maximum L-BFGS iterations; with --prior, adaptation steps (default: the "
                                        "prior's own, chosen in meta-training)")
                           ->capture_default_str();
  verb->add_option("--l2", args->options.l2, "L2 penalty (l2/2)*|theta|^2")->capture_default_str();
  verb->add_option("--threads", args->options.threads, "Solver threads")
      ->check(CLI::Range(1, 256))
      ->capture_default_str();
  verb->add_option("--out", args->out, "Output reward (intent.reward)")->required();
  verb->add_option("--png", args->png, "Also write the reward as a heat map (grid tasks)");
  verb->add_flag("--uncertainty", args->uncertainty,
                 "Also compute the reward's posterior standard deviation per state (Laplace, exact Hessian): for\n"
                 "--prior over the adapted model's head (kept by --model-out, so that --model gives it in other\n"
                 "worlds), for tabular and linear over their parameters; written as \"sd\" in --out");
  verb->add_option("--prior-precision", args->prior_precision,
                   "With --uncertainty: precision of the Gaussian prior on the posterior's parameters")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  verb->add_option("--sd-png", args->sd_png, "With --uncertainty: the standard deviation as a heat map");
  verb->callback([args, steps_option] {
    args->steps_given = steps_option->count() > 0;
    infer(*args);
  });
}

}  // namespace intent::cli
