#pragma once
// What both meta-learners of the project are configured with (MandRIL's
// reward priors, FLO's goal classifiers): the MAML loop, its validation and
// its checkpoints. Their configurations derive from it and set their own
// defaults; what only one of them has stays in its own.

#include <cstdint>
#include <functional>

#include <nlohmann/json.hpp>

namespace intent {

struct MetaLearningConfig {
  int iterations = 2000;
  int meta_batch = 8;          ///< tasks (or concepts) per meta-iteration
  int inner_steps = 1;         ///< gradient steps of the inner loop in training
  double inner_lr = 0.1;       ///< α (the initial value when learned)
  bool learn_alpha = false;    ///< learned step sizes
  int order = 2;               ///< 2: exact second-order MAML; 1: first-order
  double outer_lr = 1e-3;      ///< Adam
  double clip = 10.0;          ///< meta-gradient norm clip (0: none)
  int hidden = 32;             ///< the model's width (each learner says of what)
  std::uint64_t seed = 0;      ///< the model's initialisation and the task stream
  int validation_every = 100;  ///< iterations between validations (0: never)
  double checkpoint_every_s = 120;
  /// Worker threads computing the meta-batch in parallel (0: this rank's
  /// cores). Results are bit-identical for any count, so it is not part of
  /// the configuration a resume must match.
  int threads = 0;
  nlohmann::json provenance = nlohmann::json::object();  ///< recorded in the model (e.g. the command line)
  /// Called on the root rank after each iteration with (iterations done,
  /// total), e.g. a caller's progress display; empty: none. What it throws
  /// ends the run (the last checkpoint stays). Not part of the configuration.
  std::function<void(int, int)> on_iteration;

  /// Throws intent::Error naming the field of a shared value out of range;
  /// `max_inner_steps` bounds inner_steps (each learner's inner loop its own).
  /// inner_lr is the learner's to check (its 0 may mean a default).
  void validate_shared(int max_inner_steps) const;
  /// The shared fields of the configuration a checkpoint must match and a
  /// model records (all but threads, checkpoint_every_s and provenance).
  nlohmann::json shared_json() const;
};

}  // namespace intent
