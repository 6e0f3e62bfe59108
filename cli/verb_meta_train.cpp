// intent meta-train: MandRIL, a reward prior meta-learned over a task family.

#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "cli/meta_options.hpp"
#include "cli/task_input.hpp"
#include "cli/verbs.hpp"
#include "intent/common/distributed.hpp"
#include "intent/irl/mandril/mandril.hpp"

namespace intent::cli {

namespace {

struct MetaTrainArgs {
  irl::mandril::MetaTrainConfig config;
  // Parsed into the config's enums in the callback.
  std::string family = "sprite", query = "demos", adapt = "all", inner_loss = "mean", outer = "maml";
  std::vector<std::string> demonstrators{"optimal"};
  std::string out;
  bool resume = false;
};

// --outer, --demonstrators and --slips: how the meta-gradient is taken, and the mix of tasks it is taken on.
void add_outer_and_mix_options(CLI::App& verb, MetaTrainArgs& args) {
  verb.add_option("--outer", args.outer,
                  "Meta-gradient: maml (through the inner gradient steps) or implicit (iMAML, typed and\n"
                  "typed-pixels: the prior is a Gaussian over w, b and u with one learned precision per tensor, a\n"
                  "task adapts by MAP to convergence, and the query loss is differentiated through the optimum)")
      ->check(CLI::IsMember({"maml", "implicit"}))
      ->capture_default_str();
  verb.add_option("--demonstrators", args.demonstrators,
                  "Who demonstrates in A, each task drawing one: optimal, soft (beta = 1) or soft:beta (the\n"
                  "MaxEnt policy at rationality beta), comma-separated, e.g. optimal,soft:1,soft:3")
      ->delimiter(',')
      ->capture_default_str();
  verb.add_option("--slips", args.config.slips,
                  "The worlds' slip, each task drawing one, comma-separated, e.g. 0,0.1,0.2 (other than 0:\n"
                  "--outer implicit)")
      ->delimiter(',')
      ->capture_default_str();
}

// The string options parsed into the configuration's enums and demonstrators.
void parse_named_options(MetaTrainArgs& args) {
  irl::mandril::MetaTrainConfig& c = args.config;
  c.family = irl::mandril::parse_task_family(args.family);
  c.query = irl::mandril::parse_query_loss(args.query);
  c.adapt = irl::mandril::parse_adapted_tensors(args.adapt);
  c.inner_loss = irl::mandril::parse_inner_loss(args.inner_loss);
  c.outer = irl::mandril::parse_outer_gradient(args.outer);
  c.demonstrators.clear();
  for (const std::string& d : args.demonstrators)
    c.demonstrators.push_back(irl::parse_demonstrator(d, "demonstrators"));
}

}  // namespace

void add_meta_train_verb(CLI::App& app, const std::string& command_line) {
  auto args = std::make_shared<MetaTrainArgs>();
  auto& c = args->config;
  CLI::App* verb = app.add_subcommand(
      "meta-train",
      "Meta-learn a reward prior (MandRIL: MaxEnt IRL inside MAML). Each meta-iteration draws a batch of tasks,\n"
      "adapts to K demonstrations in environment A and scores the adapted reward on demonstrations in the\n"
      "rearranged environment B. Writes the prior, a checkpoint (OUT.ckpt) every few minutes, and training\n"
      "curves (OUT.curves.csv, OUT.curves.png); --resume continues from the checkpoint.");
  verb->add_option("--family", args->family, "Task family: sprite (CNN on pixels) or grid (per-cell features)")
      ->check(CLI::IsMember({"sprite", "grid"}))
      ->capture_default_str();
  verb->add_option("--model", c.architecture,
                   "cnn (pixels, 5x5-cell receptive field), cell (pixels, each cell's own plus a pooled scene\n"
                   "context), mlp, linear or typed (features; typed: terrain weights, an object bias and per-type\n"
                   "weights that start at 0 in every task, so an unseen type gets the prior of a seen one),\n"
                   "typed-pixels (sprite: the typed head on a per-cell read-out of terrain, objectness, shape,\n"
                   "colour and pattern, trained on training sprites first); default: cnn for sprite, mlp for grid");
  add_meta_learning_options(*verb, c, "task", args->out, args->resume);
  verb->add_option("--inner-lr", c.inner_lr, "Inner step size alpha (initial value with --learn-alpha)")
      ->capture_default_str();
  verb->add_flag("--learn-alpha", c.learn_alpha,
                 "Learn the inner step sizes (alpha = exp(rho), one per parameter tensor)");
  verb->add_flag("--alpha-per-element", c.alpha_per_element,
                 "With --learn-alpha: one step size per parameter (Meta-SGD) instead of per tensor");
  verb->add_option("--adapt", args->adapt, "Tensors the inner loop adapts: all, or head (the last layer)")
      ->check(CLI::IsMember({"all", "head"}))
      ->capture_default_str();
  verb->add_option("--inner-loss", args->inner_loss,
                   "Inner loss of the K demos: mean (per demonstration) or sum (K times it: steps grow with K)")
      ->check(CLI::IsMember({"mean", "sum"}))
      ->capture_default_str();
  verb->add_flag("--cosine-decay", c.cosine_decay, "Decay the Adam step size to 10% along a cosine over the run");
  verb->add_option("--support-demos", c.support_demos,
                   "Demonstrations K in A per task; a list (1,2,4,8): each task draws one")
      ->delimiter(',')
      ->capture_default_str();
  verb->add_option("--query-demos", c.query_demos, "Demonstrations in B per task")->capture_default_str();
  verb->add_option("--query", args->query,
                   "Query loss: demos (sampled in B), expected (the expert's exact expected visitation in B) or,\n"
                   "with --outer implicit, return (the negated true return in B of the adapted reward's\n"
                   "soft-optimal policy: what EVD measures)")
      ->check(CLI::IsMember({"demos", "expected", "return"}))
      ->capture_default_str();
  add_outer_and_mix_options(*verb, *args);
  verb->add_option("--size", c.grid, "Grid size N")->capture_default_str();
  add_counts_option(*verb, c.counts);
  verb->add_option("--hidden", c.hidden, "MLP width / CNN channels")->capture_default_str();
  verb->add_option("--validation-tasks", c.validation_tasks,
                   "Validation tasks (the prior kept has the lowest median EVD over them)")
      ->capture_default_str();
  verb->add_option("--validation-shots", c.validation_shots, "Demonstrations K of the validation tasks")
      ->capture_default_str();
  verb->add_flag("--pretrain-all", c.pretrain_all,
                 "Train the pretrain-all baseline instead: one model on all tasks' demonstrations, no inner loop");
  verb->add_option("--init", c.init,
                   "Start from this prior's parameters and step sizes instead of a random initialisation (same\n"
                   "--model and --hidden; e.g. an 8x8 grid prior continued on 32x32 grids)");
  CLI::Option* task_set =
      verb->add_option("--task-set", c.task_set,
                       "Draw the tasks from this task set (a directory with tasks.json: docs/formats.md; intent\n"
                       "tasks writes one) instead of the family's streams: its train tasks in the index's order,\n"
                       "validation on its validation tasks; the set decides the family and the grid size")
          ->check(CLI::ExistingDirectory);
  for (const char* decided : {"--family", "--size", "--counts", "--slips"})
    task_set->excludes(verb->get_option(decided));
  verb->callback([args, command_line] {
    check_output_path(args->out, "--out");
    args->config.provenance = {{"command", command_line}};
    parse_named_options(*args);
    const auto summary = irl::mandril::meta_train(args->config, args->out, args->resume);
    std::printf(
        "{\"iterations\": %d, \"seconds\": %.1f, \"irl_seconds\": %.1f, \"validation_seconds\": %.1f, "
        "\"validation_evd\": %.6g, \"validation_success\": %.6g, \"ranks\": %d, \"communication_seconds\": %.3f}\n",
        summary.iterations, summary.seconds, summary.irl_seconds, summary.validation_seconds, summary.validation_evd,
        summary.validation_success, distributed::size(), distributed::communication_seconds());
  });
}

}  // namespace intent::cli
