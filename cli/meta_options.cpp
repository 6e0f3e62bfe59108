#include "cli/meta_options.hpp"

namespace intent::cli {

void add_meta_learning_options(CLI::App& verb, MetaLearningConfig& c, const std::string& unit, std::string& out,
                               bool& resume) {
  verb.add_option("--iterations", c.iterations, "Meta-iterations")->capture_default_str();
  verb.add_option("--meta-batch", c.meta_batch, "The " + unit + "s of a meta-iteration")->capture_default_str();
  verb.add_option("--inner-steps", c.inner_steps, "Adaptation steps per " + unit + " in training")
      ->capture_default_str();
  verb.add_option("--order", c.order, "2: exact second-order MAML; 1: first-order")
      ->check(CLI::IsMember({1, 2}))
      ->capture_default_str();
  verb.add_option("--outer-lr", c.outer_lr, "Adam step size")->capture_default_str();
  verb.add_option("--clip", c.clip, "Meta-gradient norm clip (0: none)")->capture_default_str();
  verb.add_option("--seed", c.seed, "Seed of the model's initialisation and the " + unit + " stream")
      ->capture_default_str();
  verb.add_option("--validate-every", c.validation_every, "Iterations between validations (0: never)")
      ->capture_default_str();
  verb.add_option("--checkpoint-every", c.checkpoint_every_s, "Seconds between checkpoints")->capture_default_str();
  verb.add_option("--threads", c.threads,
                  "Worker threads for the meta-batch's " + unit + "s (0: all cores; results do not depend on it)")
      ->capture_default_str();
  verb.add_option("--out", out, "Output prior (LibTorch archive)")->required();
  verb.add_flag("--resume", resume, "Continue from OUT.ckpt if it exists");
}

}  // namespace intent::cli
