#pragma once
// The options of `intent infer`, shared by its torch-free part (verb_infer.cpp)
// and its LibTorch part (infer_learned.cpp, learned_reward).

#include <string>

#include "cli/task_input.hpp"
#include "intent/irl/maxent_irl.hpp"

namespace intent::cli {

struct InferArgs {
  TaskInput task;
  std::string demos;
  std::string model = "tabular";
  irl::IrlOptions options;
  bool steps_given = false;  // --steps on the command line (else a prior adapts with its own count)
  std::string prior;
  std::string adaptation;  // with --prior: map | steps; empty: map for a prior with a learned precision, else steps
  std::string model_out;
  std::string out, png, sd_png;
  bool uncertainty = false;
  double prior_precision = 1.0;
  bool prior_precision_given = false;  // else a prior with a learned precision uses that one
  std::string validation_demos;
  bool model_file() const { return model != "tabular" && model != "linear" && model != "mlp"; }
  /// --model r.json: a reward file (intent.reward) whose linear or mlp model is applied, not a LibTorch model.
  bool reward_file() const {
    return model_file() && model.size() > 5 && model.compare(model.size() - 5, 5, ".json") == 0;
  }
};

}  // namespace intent::cli
