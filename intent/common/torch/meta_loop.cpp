#include "intent/common/torch/meta_loop.hpp"

#include <algorithm>
#include <exception>
#include <sstream>
#include <thread>

#include "intent/common/distributed.hpp"
#include "intent/common/error.hpp"
#include "intent/common/option_checks.hpp"
#include "intent/common/progress.hpp"
#include "intent/common/torch/data_parallel.hpp"

namespace intent {

namespace {

std::vector<torch::Tensor> detached_clones(const std::vector<torch::Tensor>& tensors) {
  std::vector<torch::Tensor> out;
  for (const torch::Tensor& t : tensors) out.push_back(t.detach().clone());
  return out;
}

template <typename T>
std::vector<T> joined(std::vector<T> a, const std::vector<T>& b) {
  a.insert(a.end(), b.begin(), b.end());
  return a;
}

// The task gradients of tasks [first, last) of iteration t, computed by
// `workers` threads (worker w takes tasks first + w, first + w + workers, …).
std::vector<TaskGradient> task_gradients(MetaLearner& learner, int t, int first, int last, int workers) {
  std::vector<TaskGradient> out(static_cast<std::size_t>(last - first));
  std::vector<std::exception_ptr> failures(static_cast<std::size_t>(workers));
  auto work = [&](int w) {
    try {
      for (int i = first + w; i < last; i += workers)
        out[static_cast<std::size_t>(i - first)] = learner.task_gradient(t, i, w);
    } catch (...) {
      failures[static_cast<std::size_t>(w)] = std::current_exception();
    }
  };
  std::vector<std::thread> threads;
  for (int w = 1; w < workers; ++w)
    threads.emplace_back([&, w] {
      at::init_num_threads();  // this thread's OpenMP / BLAS threads as the process's (1)
      work(w);
    });
  work(0);
  for (std::thread& th : threads) th.join();
  for (const std::exception_ptr& f : failures)
    if (f) std::rethrow_exception(f);
  return out;
}

}  // namespace

void MetaLoopOptions::validate() const {
  require_at_least(iterations, 1, "iterations");
  require_at_least(meta_batch, 1, "meta_batch");
  require_at_least(scalars, 0, "scalars");
  require_at_least(threads, 1, "threads");
  require_at_least(validation_every, 0, "validation_every");
  require_finite_at_least(clip, 0.0, "clip");
  require_finite_at_least(checkpoint_every_s, 0.0, "checkpoint_every_s");
}

namespace {

// `options`, once validate() passed: the first member's initialiser, so that nothing is built from options out
// of range.
MetaLoopOptions validated(MetaLoopOptions options) {
  options.validate();
  return options;
}

}  // namespace

MetaLoop::MetaLoop(MetaLoopOptions options, std::vector<torch::Tensor> snapshot, std::vector<torch::Tensor> trained,
                   torch::optim::Adam& adam, std::vector<std::pair<std::string, std::vector<double>*>> curves)
    : options_(validated(std::move(options))),
      snapshot_(std::move(snapshot)),
      best_(detached_clones(snapshot_)),
      trained_(std::move(trained)),
      adam_(adam),
      run_(options_.checkpoint, options_.config,
           TrainingState{joined(snapshot_, best_), trained_, &adam_, joined(curves, {{"best", &best_record_}})}) {
  // Data parallel: this rank computes tasks [first_task_, last_task_) of every
  // meta-batch; the tasks themselves do not depend on the number of ranks.
  if (distributed::size() > options_.meta_batch)
    throw Error("", "meta_batch",
                "expected at least one task per rank: " + std::to_string(options_.meta_batch) + " tasks, " +
                    std::to_string(distributed::size()) + " ranks");
  std::tie(first_task_, last_task_) = distributed::slice(options_.meta_batch);
  workers_ = std::max(1, std::min(options_.threads, last_task_ - first_task_));
  // One autograd graph per task on each worker; LibTorch's own intra-op
  // threads would make a task's rounding depend on how many there are.
  torch::set_num_threads(1);
}

bool MetaLoop::restore(bool resume) { return run_.restore(resume, options_.who); }

void MetaLoop::keep_best(int done, double score) {
  if (!best_record_.empty() && score <= best_record_[1]) return;
  best_record_ = {static_cast<double>(done), score};
  torch::NoGradGuard no_grad;
  for (std::size_t j = 0; j < snapshot_.size(); ++j) best_[j].copy_(snapshot_[j]);
}

MetaLoopResult MetaLoop::run(MetaLearner& learner) {
  GradientBlocks blocks(trained_, options_.scalars);
  const bool root = distributed::is_root();
  Progress progress(options_.who, options_.iterations, "it", 10.0, run_.start());
  for (int t = run_.start(); t < options_.iterations; ++t) {
    learner.begin_iteration(t);
    for (TaskGradient& g : task_gradients(learner, t, first_task_, last_task_, workers_))
      blocks.add(g.gradients, g.scalars);
    const std::vector<double> sums = blocks.reduce();
    if (options_.clip > 0) torch::nn::utils::clip_grad_norm_(trained_, options_.clip);
    adam_.step();
    learner.record(t + 1, sums);
    const bool last = t + 1 == options_.iterations;
    if (root && options_.validation_every > 0 && ((t + 1) % options_.validation_every == 0 || last))
      keep_best(t + 1, learner.validate(t + 1));
    progress.update(t + 1, learner.status());
    if (root && options_.on_iteration) options_.on_iteration(t + 1, options_.iterations);
    if (root && run_.checkpoint_due(options_.checkpoint_every_s, last)) {
      run_.save(t + 1);
      learner.write_curves();
    }
  }
  progress.finish();
  // Once more, for a run resumed from its final checkpoint (no iteration
  // left to write them), so that its outputs are whole and current.
  if (root) learner.write_curves();

  MetaLoopResult result;
  result.seconds = run_.elapsed();
  result.first_iteration = run_.start();
  if (!best_record_.empty()) {
    result.best_iteration = static_cast<int>(best_record_[0]);
    result.best_score = best_record_[1];
    torch::NoGradGuard no_grad;
    for (std::size_t j = 0; j < snapshot_.size(); ++j) snapshot_[j].copy_(best_[j]);
  }
  return result;
}

std::string curves_csv(const std::string& header, const std::vector<double>& iteration,
                       const std::vector<const std::vector<double>*>& per_iteration,
                       const std::vector<double>& val_iteration,
                       const std::vector<const std::vector<double>*>& per_validation) {
  std::ostringstream csv;
  csv << header << "\n";
  std::size_t v = 0;
  for (std::size_t i = 0; i < iteration.size(); ++i) {
    csv << iteration[i];
    for (const std::vector<double>* column : per_iteration) csv << "," << (*column)[i];
    const bool validated = v < val_iteration.size() && val_iteration[v] == iteration[i];
    for (const std::vector<double>* column : per_validation) {
      csv << ",";
      if (validated) csv << (*column)[v];
    }
    if (validated) ++v;
    csv << "\n";
  }
  return csv.str();
}

nlohmann::json training_record(const MetaLoopOptions& options, const MetaLoopResult& result, int workers,
                               const nlohmann::json& test_step_choice) {
  nlohmann::json record = options.config;
  record["seconds"] = result.seconds;
  record["best_iteration"] = result.best_iteration > 0 ? result.best_iteration : options.iterations;
  record["test_step_choice"] = test_step_choice;
  record["ranks"] = distributed::size();
  record["threads"] = workers;
  return record;
}

}  // namespace intent
