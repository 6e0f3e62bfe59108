// intent infer: a reward from demonstrations (MaxEnt IRL).

#include <cstdio>
#include <memory>

#include "cli/task_input.hpp"
#include "cli/verbs.hpp"
#include "irl/maxent_irl.hpp"
#include "worlds/demonstrations.hpp"
#include "worlds/png.hpp"
#include "worlds/render_grid.hpp"
#include "worlds/reward_io.hpp"

namespace intent::cli {

void add_infer_verb(CLI::App& app) {
  struct Args {
    TaskInput task;
    std::string demos;
    std::string model = "tabular";
    irl::IrlOptions options;
    std::string out, png;
  };
  auto args = std::make_shared<Args>();
  CLI::App* verb = app.add_subcommand("infer", "Infer a reward from demonstrations (MaxEnt IRL)");
  args->task.add_options(*verb);
  verb->add_option("--demos", args->demos, "Demonstrations (intent.demos)")->required();
  verb->add_option("--model", args->model, "tabular: a value per state; linear: weights on the per-state features")
      ->check(CLI::IsMember({"tabular", "linear"}))
      ->capture_default_str();
  verb->add_option("--steps", args->options.max_iterations, "Maximum L-BFGS iterations")->capture_default_str();
  verb->add_option("--l2", args->options.l2, "L2 penalty (l2/2)*|theta|^2")->capture_default_str();
  verb->add_option("--threads", args->options.threads, "Solver threads")->check(CLI::Range(1, 256))->capture_default_str();
  verb->add_option("--out", args->out, "Output reward (intent.reward)")->required();
  verb->add_option("--png", args->png, "Also write the reward as a heat map (grid tasks)");
  verb->callback([args] {
    check_output_path(args->out, "--out");
    check_output_path(args->png, "--png");
    TaskInput& task = args->task;
    task.load();
    const worlds::Demonstrations demos = worlds::read_demos(args->demos);
    args->options.model = args->model == "linear" ? irl::RewardModelKind::Linear : irl::RewardModelKind::Tabular;
    args->options.show_progress = true;
    const irl::IrlResult fit = irl::maxent_irl(task.mdp, demos, args->options, args->demos);

    worlds::RewardFile reward;
    reward.model = args->model;
    reward.values = fit.reward;
    reward.grid_rows = task.mdp.grid_rows;
    reward.grid_cols = task.mdp.grid_cols;
    if (args->model == "linear") {
      reward.weights = fit.parameters;
      reward.feature_names = task.mdp.feature_names;
    }
    reward.info = {{"source", task.source()},
                   {"demos", args->demos},
                   {"demonstrations", demos.trajectories.size()},
                   {"l2", args->options.l2},
                   {"iterations", fit.iterations},
                   {"converged", fit.converged},
                   {"stop_reason", fit.stop_reason},
                   {"loss", fit.loss_curve.back()},
                   {"loss_curve", fit.loss_curve},
                   {"visitation_gap", fit.visitation_gap}};
    worlds::write_reward(args->out, reward);
    if (args->png.empty()) return;
    if (task.mdp.grid_rows > 0) {
      const std::string title = "inferred reward (" + args->model + ", " + std::to_string(demos.trajectories.size()) +
                                " demos, " + std::to_string(fit.iterations) + " iterations)";
      worlds::write_png(args->png, worlds::render_reward(fit.reward, task.mdp.grid_rows, task.mdp.grid_cols,
                                                         task.scene ? &*task.scene : nullptr, title, &demos));
    } else {
      std::fprintf(stderr, "intent: notice: %s has no grid layout, so no heat map is drawn (--png skipped)\n",
                   task.source().c_str());
    }
  });
}

}  // namespace intent::cli
