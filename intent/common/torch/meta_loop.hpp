#pragma once
// The meta-training loop that MandRIL and FLO share: tasks of a meta-batch
// computed on worker threads and MPI ranks, their gradients summed in task
// order, clipped Adam steps, validation with best-snapshot tracking,
// resumable checkpoints, progress and curves. A learner supplies only what
// differs: a task's gradient, what is recorded of it, and its validation.
//
// Bit-identical results — for any number of threads, any number of ranks,
// and a run resumed from any checkpoint — rest on this order of work:
//   1. each task's gradient depends only on (iteration, task index) and the
//      parameters at the start of the iteration (never on the worker or rank
//      that computes it, nor on the other tasks: one solve and one autograd
//      graph per task, LibTorch intra-op threads fixed at 1);
//   2. the gradients are summed in double, in task order (GradientBlocks);
//   3. then clip, Adam step, record(), validation, checkpoint,
//      always in that order, so that a checkpoint written after iteration t
//      holds exactly what iteration t + 1 reads: the trained tensors, Adam's
//      moments, the curves, and the best snapshot so far with its score.
//
// Includes LibTorch: include this only from the torch translation units.

#include <functional>
#include <string>
#include <utility>
#include <vector>

#include <torch/torch.h>
#include <nlohmann/json.hpp>

#include "intent/common/torch/model_archive.hpp"

namespace intent {

/// One task's contribution to a meta-iteration.
struct TaskGradient {
  /// d(task loss)/d(trained tensor), in the trained tensors' order and
  /// shapes; an undefined tensor counts as zero. Already scaled as it is to
  /// be summed (e.g. divided by the meta-batch size).
  std::vector<torch::Tensor> gradients;
  /// Exactly MetaLoopOptions::scalars numbers (losses, counts), summed over
  /// the batch's tasks for record().
  std::vector<double> scalars;
};

/// What a meta-learner supplies to MetaLoop::run.
class MetaLearner {
 public:
  virtual ~MetaLearner() = default;
  /// Before the tasks of iteration `t` (0-based), on every rank: schedules, curricula.
  virtual void begin_iteration(int t) { (void)t; }
  /// The gradient of task `task` (0-based, of the meta-batch) of iteration
  /// `t`. Called concurrently from the worker threads, `worker` (0 ≤ worker <
  /// MetaLoop::workers()) naming the per-thread resources to use; the result
  /// must not depend on `worker`. Must not write the trained tensors.
  virtual TaskGradient task_gradient(int t, int task, int worker) = 0;
  /// The sums of the tasks' scalars of iteration `done` (1-based: iterations done).
  virtual void record(int done, const std::vector<double>& sums) = 0;
  /// Scores the current parameters after `done` iterations (rank 0 only);
  /// higher is better. Records it in the curves as the learner likes.
  virtual double validate(int done) = 0;
  /// A short status for the progress line (e.g. "loss 0.12 val-EVD 1.3").
  virtual std::string status() const = 0;
  /// Writes the learner's curves (CSV and PNG; rank 0 only).
  virtual void write_curves() const = 0;
};

struct MetaLoopOptions {
  std::string who;           ///< the verb, for messages ("meta-train")
  std::string checkpoint;    ///< the checkpoint file
  nlohmann::json config;     ///< what a resume must match (all but "iterations")
  int iterations = 1;        ///< total, including those of earlier processes
  int meta_batch = 1;        ///< tasks per iteration (≥ the number of ranks)
  int scalars = 0;           ///< numbers per TaskGradient
  int threads = 1;           ///< worker threads of this process (≥ 1; results do not depend on it)
  int validation_every = 0;  ///< iterations between validations (0: never; always after the last when > 0)
  double clip = 0.0;         ///< meta-gradient norm clip (0: none)
  double checkpoint_every_s = 120;
  std::function<void(int, int)> on_iteration;  ///< MetaLearningConfig::on_iteration

  /// Throws intent::Error naming the first field out of range: iterations, meta_batch or threads < 1,
  /// scalars or validation_every < 0, clip or checkpoint_every_s negative or not finite.
  void validate() const;
};

/// The options of a trainer's configuration `c` (any type with iterations,
/// meta_batch, threads, validation_every, clip, checkpoint_every_s and
/// to_json()), checkpointing to `out`.ckpt, `scalars` numbers per task.
template <typename Config>
MetaLoopOptions meta_loop_options(const Config& c, std::string who, const std::string& out, int scalars) {
  MetaLoopOptions o;
  o.who = std::move(who);
  o.checkpoint = out + ".ckpt";
  o.config = c.to_json();
  o.iterations = c.iterations;
  o.meta_batch = c.meta_batch;
  o.scalars = scalars;
  o.threads = c.threads;
  o.validation_every = c.validation_every;
  o.clip = c.clip;
  o.checkpoint_every_s = c.checkpoint_every_s;
  o.on_iteration = c.on_iteration;
  return o;
}

struct MetaLoopResult {
  int best_iteration = 0;  ///< the validation whose parameters the snapshot holds (0: none was run)
  double best_score = 0.0;
  double seconds = 0.0;     ///< of training, earlier processes included
  int first_iteration = 0;  ///< where this process began: 0, or a resumed checkpoint's iteration count
};

/// The "training" record of a meta-learned model's metadata, as both learners
/// write it: the configuration (options.config), the training seconds, the
/// iteration whose parameters were kept (the last when nothing validated),
/// the test-step choice (intent/common/test_steps.hpp), and the ranks and this
/// process's `workers` it ran on. Each learner adds its own scores.
nlohmann::json training_record(const MetaLoopOptions& options, const MetaLoopResult& result, int workers,
                               const nlohmann::json& test_step_choice);

class MetaLoop {
 public:
  /// `snapshot`: the tensors a best validation keeps (parameters, step sizes),
  /// restored in place at the end of run(). `trained`: the optimizer's tensors,
  /// in its order. `curves`: the learner's curves, checkpointed by name.
  /// Keeps references: `adam` and the vectors `curves` points to must outlive
  /// the loop (the tensors are shared handles, so their storage lives on).
  /// Throws intent::Error if the meta-batch has fewer tasks than there are ranks.
  MetaLoop(MetaLoopOptions options, std::vector<torch::Tensor> snapshot, std::vector<torch::Tensor> trained,
           torch::optim::Adam& adam, std::vector<std::pair<std::string, std::vector<double>*>> curves);

  /// With `resume` and an existing checkpoint, restores everything from it
  /// (saying so on stderr); returns whether it did. Throws intent::Error as
  /// restore_training_state does.
  bool restore(bool resume);
  /// The iterations done before run() (after restore()).
  int start() const { return run_.start(); }
  /// The worker threads task_gradient() is called from.
  int workers() const { return workers_; }

  /// Runs iterations start() … options.iterations − 1, checkpointing (rank 0)
  /// every checkpoint_every_s and after the last, and writes the curves once
  /// more at the end. On return the snapshot tensors hold the best validation's
  /// values (the current ones when nothing was validated). Exceptions of a
  /// task are rethrown here after every worker has stopped.
  MetaLoopResult run(MetaLearner& learner);

 private:
  void keep_best(int done, double score);

  MetaLoopOptions options_;
  std::vector<torch::Tensor> snapshot_, best_, trained_;
  torch::optim::Adam& adam_;
  std::vector<double> best_record_;  ///< {iteration, score}; empty until a validation
  TrainingRun run_;
  int first_task_ = 0, last_task_ = 0, workers_ = 1;
};

/// A training run's curves as CSV: `header`, then one row per entry of
/// `iteration` with its `per_iteration` values, followed by the
/// `per_validation` values on the rows whose iteration is in `val_iteration`
/// (ascending) and empty fields elsewhere. Every column has its index's length.
std::string curves_csv(const std::string& header, const std::vector<double>& iteration,
                       const std::vector<const std::vector<double>*>& per_iteration,
                       const std::vector<double>& val_iteration,
                       const std::vector<const std::vector<double>*>& per_validation);

}  // namespace intent
