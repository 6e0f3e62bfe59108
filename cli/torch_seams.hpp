#pragma once
// The LibTorch parts of verbs that otherwise run without it (infer, plan).
// `intent` is built without LibTorch, so that a call that needs none starts in
// milliseconds instead of the ~1 s LibTorch's libraries take to load; there,
// each function below replaces the process with intent-torch, run on the same
// arguments (run_in_torch_binary). intent-torch defines them for real.
// Both are called after the verb has read its inputs and before it writes
// anything, so the run that continues in intent-torch starts from scratch.

#include <functional>
#include <optional>
#include <string>

#include "intent/planning/goal_search.hpp"
#include "intent/worlds/demonstrations.hpp"
#include "intent/worlds/reward_io.hpp"

namespace intent::cli {

struct InferArgs;

/// The reward of a learned model on the task's world (`infer --prior` adapted
/// to `demos`, or a saved `infer --model m.pt` applied as it is), written into
/// `reward`; returns the picture's title. Throws intent::Error for bad input.
std::string learned_reward(InferArgs& args, const worlds::Demonstrations& demos, worlds::RewardFile& reward);

/// A goal classifier loaded from `path` (intent goal learn): its log-odds of
/// success for tabletop pictures, and the indices of the objects of a scene
/// its goal is about (GoalClassifier::subject_objects; none for a pooled-head FLO model).
/// Throws intent::Error naming `path` when it cannot be used.
struct LoadedGoal {
  planning::SceneScorer score;
  std::function<std::vector<int>(const worlds::TabletopScene&)> subject_objects;
};
LoadedGoal load_goal(const std::string& path);

/// `intent` only: records the process's arguments for run_in_torch_binary
/// (main calls it first).
void remember_arguments(int argc, char** argv);

/// `intent` only: replaces this process with intent-torch (beside this
/// binary, or in ../libexec/intent/) on the remembered arguments; the exit
/// status, output and signals are then intent-torch's. When intent-torch is
/// not installed or cannot be run, prints one line saying so and exits with 1
/// (an installation fault, not bad input).
[[noreturn]] void run_in_torch_binary();

}  // namespace intent::cli
