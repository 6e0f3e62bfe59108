// iMAML for typed reward priors (MetaTrainConfig::outer = implicit): the
// prior is a Gaussian over the block the reward is linear in (w, b, u),
// with mean θ (u's at 0: every type alike before the demonstrations) and one
// learned precision per tensor; a task adapts by MAP (irl::linear_map), and
// the query loss in B is differentiated through the MAP's optimum
// (irl::prior_meta_gradient), not through a fixed number of steps. No step
// size enters the inner problem, so it converges on any demonstrator.
#include <chrono>
#include <cmath>
#include <cstdio>

#include <torch/torch.h>

#include "intent/common/distributed.hpp"
#include "intent/common/statistics.hpp"
#include "intent/common/torch/meta_loop.hpp"
#include "intent/irl/linear_map.hpp"
#include "intent/irl/mandril/maxent_bridge.hpp"
#include "intent/irl/mandril/prior_block.hpp"
#include "intent/irl/mandril/training_tasks.hpp"
#include "intent/irl/metrics.hpp"

namespace intent::irl::mandril {

using torch::Tensor;
using torch::optim::Adam;

namespace {

template <class T>
const T& drawn(const std::vector<T>& options, Rng& rng) {
  return options[options.size() == 1 ? 0 : rng.below(options.size())];
}

// What task i of batch t draws from the configuration's lists: its support count, demonstrator and slip.
struct TaskDraw {
  int k;
  Demonstrator demonstrator;
  double slip;
};
TaskDraw draw(const MetaTrainConfig& c, std::uint64_t seed, std::uint64_t t, std::uint64_t i) {
  Rng pick = Rng(seed).split(t).split(i).split(9);
  const int k = drawn(c.support_demos, pick);
  const Demonstrator demonstrator = drawn(c.demonstrators, pick);
  return {k, demonstrator, drawn(c.slips, pick)};
}

// The return query needs B's start distribution alone: the expected statistics carry it.
int query_count(const MetaTrainConfig& c) { return c.query == QueryLoss::Demos ? c.query_demos : -1; }

Tensor to_tensor(const Eigen::VectorXd& v, torch::IntArrayRef shape) {
  return torch::from_blob(const_cast<double*>(v.data()), {v.size()}, torch::kFloat64).clone().view(shape);
}

class ImplicitLearner final : public MetaLearner {
 public:
  ImplicitLearner(const MetaTrainConfig& config, const TrainingTasks& tasks, const RewardModel& model,
                  std::vector<Tensor> log_precisions, Curves& curves, std::string out)
      : config_(config),
        tasks_(tasks),
        model_(model),
        block_(posterior_block(model)),
        log_precisions_(std::move(log_precisions)),
        curves_(curves),
        out_(std::move(out)) {}

  void set_validation_tasks() {
    const std::uint64_t seed = validation_stream_seed(config_.seed);
    for (int i = 0; i < tasks_.validation_count(); ++i) {
      Rng rng = Rng(seed).split(1u << 20).split(i);
      const TaskDraw d = draw(config_, seed, 0, i);
      validation_.push_back(
          task_data(tasks_.validation(i, d.slip), config_.validation_shots, query_count(config_), rng, d.demonstrator));
    }
  }

  TaskGradient task_gradient(int t, int i, int /*worker*/) override {
    Rng rng = Rng(config_.seed).split(t).split(i).split(7);
    const TaskDraw d = draw(config_, config_.seed, t, i);
    const TaskData task = task_data(tasks_.train(t, i, d.slip), d.k, query_count(config_), rng, d.demonstrator);
    const worlds::TabularMdp &a = task.support_mdp, &b = task.query_mdp;
    const bool by_return = config_.query == QueryLoss::Return;
    DemoStatistics query_demos = task.query_demos;
    if (by_return) query_demos.visitation.setZero();
    MaxEntObjective support(a, {task.support_demos}), query(b, {query_demos});
    const QueryObjective objective = by_return ? soft_return_query_loss(query, b.reward) : maxent_query_loss(query);
    const Eigen::MatrixXd ja = head_jacobian(model_, task.support_obs), jb = head_jacobian(model_, task.query_obs);
    const Eigen::VectorXd mean = block_values(model_), precision = precisions();
    const double support_before = support.evaluate(Eigen::VectorXd(ja * mean), nullptr);
    const PriorMetaGradient g = prior_meta_gradient(support, ja, objective, jb, mean, precision);
    const double B = config_.meta_batch;
    TaskGradient out;
    // The trained tensors: the means of w and b (u's stays at 0), then one log-precision per block tensor.
    Eigen::Index e = 0;
    std::vector<Tensor> log_precision_gradients;
    for (std::size_t n = 0; n < block_.size(); ++n) {
      const Tensor& param = model_.parameters()[block_[n]];
      const Eigen::Index size = param.numel();
      if (n + 1 < block_.size()) out.gradients.push_back(to_tensor(g.d_mean.segment(e, size) / B, param.sizes()));
      log_precision_gradients.push_back(torch::full({}, g.d_log_precision.segment(e, size).sum() / B, torch::kFloat64));
      e += size;
    }
    out.gradients.insert(out.gradients.end(), log_precision_gradients.begin(), log_precision_gradients.end());
    out.scalars = {g.query_loss / B, support_before / B};
    return out;
  }

  void record(int done, const std::vector<double>& sums) override { curves_.record(done, sums); }

  // The median EVD in B of the MAP at validation_shots demonstrations.
  double validate(int done) override {
    const auto t0 = std::chrono::steady_clock::now();
    std::vector<double> evd;
    double success = 0.0;
    const Eigen::VectorXd mean = block_values(model_), precision = precisions();
    for (const TaskData& task : validation_) {
      const worlds::TabularMdp &a = task.support_mdp, &b = task.query_mdp;
      MaxEntObjective support(a, {task.support_demos});
      const LinearMapResult map = linear_map(support, head_jacobian(model_, task.support_obs), mean, precision);
      const Eigen::VectorXd r = head_jacobian(model_, task.query_obs) * map.weights;
      evd.push_back(expected_value_difference(b, b.reward, r));
      if (task.has_worlds)
        success += success_rate(b, r, worlds::goal_cells(task.query_scene), worlds::obstacle_cells(task.query_scene));
    }
    curves_.val_iteration.push_back(done);
    curves_.val_evd.push_back(quantile(evd, 0.5));
    // MDPs have no goal cells: success is -1, "none", as MAML's validation says.
    curves_.val_success.push_back(validation_.front().has_worlds ? success / static_cast<double>(validation_.size())
                                                                 : -1.0);
    validation_seconds_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    return -curves_.val_evd.back();
  }

  std::string status() const override {
    char status[160];
    std::snprintf(
        status, sizeof status, "loss %.3f%s precision %.3g/%.3g/%.3g", curves_.meta_loss.back(),
        curves_.val_evd.empty() ? "" : (" val-EVD " + std::to_string(curves_.val_evd.back()).substr(0, 6)).c_str(),
        std::exp(log_precisions_[0].item<double>()), std::exp(log_precisions_[1].item<double>()),
        std::exp(log_precisions_[2].item<double>()));
    return status;
  }

  void write_curves() const override { mandril::write_curves(out_, curves_); }
  double validation_seconds() const { return validation_seconds_; }

  // [P] λ = exp(ρ_j) for every parameter of block tensor j.
  Eigen::VectorXd precisions() const {
    Eigen::VectorXd out(head_size(model_));
    Eigen::Index e = 0;
    for (std::size_t n = 0; n < block_.size(); ++n) {
      const Eigen::Index size = model_.parameters()[block_[n]].numel();
      out.segment(e, size).setConstant(std::exp(log_precisions_[n].item<double>()));
      e += size;
    }
    return out;
  }

 private:
  const MetaTrainConfig& config_;
  const TrainingTasks& tasks_;
  const RewardModel& model_;
  std::vector<std::size_t> block_;
  std::vector<Tensor> log_precisions_;
  Curves& curves_;
  std::string out_;
  std::vector<TaskData> validation_;
  double validation_seconds_ = 0.0;
};

}  // namespace

MetaTrainSummary implicit_meta_train(const MetaTrainConfig& config, const TrainingTasks& tasks, RewardModel& model,
                                     const std::vector<Tensor>& log_alphas, const std::string& out, bool resume) {
  const std::vector<std::size_t> block = posterior_block(model);
  {
    torch::NoGradGuard no_grad;
    model.parameters()[block.back()].zero_();  // u: every type alike before the demonstrations
  }
  std::vector<Tensor> log_precisions;
  for (std::size_t n = 0; n < block.size(); ++n)
    log_precisions.push_back(torch::zeros({}, torch::kFloat64).set_requires_grad(true));  // λ = 1 to start
  std::vector<Tensor> trained;
  for (std::size_t n = 0; n + 1 < block.size(); ++n) trained.push_back(model.parameters()[block[n]]);
  trained.insert(trained.end(), log_precisions.begin(), log_precisions.end());
  std::vector<Tensor> snapshot = trained;
  Adam adam(trained, torch::optim::AdamOptions(config.outer_lr));

  const MetaLoopOptions options = meta_loop_options(config, "meta-train", out, 2);
  Curves curves;
  MetaLoop loop(options, snapshot, trained, adam, curves.all());
  ImplicitLearner learner(config, tasks, model, log_precisions, curves, out);
  if (config.validation_every > 0 && distributed::is_root()) learner.set_validation_tasks();
  loop.restore(resume);
  const MetaLoopResult result = loop.run(learner);

  MetaTrainSummary summary;
  summary.iterations = config.iterations;
  summary.seconds = result.seconds;
  summary.resumed_from = result.first_iteration;
  summary.validation_seconds = learner.validation_seconds();
  for (std::size_t k = 0; k < curves.val_iteration.size(); ++k)
    if (curves.val_iteration[k] == result.best_iteration)
      summary.validation_evd = curves.val_evd[k], summary.validation_success = curves.val_success[k];
  nlohmann::json meta = config.provenance;
  meta["kind"] = "prior";
  meta["family"] = to_string(config.family);
  meta["training"] = training_record(options, result, loop.workers(), nlohmann::json::array());
  meta["training"]["validation_evd"] = summary.validation_evd;
  meta["training"]["validation_success"] = summary.validation_success;
  meta["training"]["validation_curve"] = {{"iteration", curves.val_iteration}, {"median_evd", curves.val_evd}};
  meta["test_steps"] = config.inner_steps;  // gradient-step adaptation, by name; MAP is the rule
  meta["adaptation"] = "map";
  // What was learned, readable without LibTorch: the mean of w and b and the precision of each tensor.
  const char* names[] = {"w", "b", "u"};
  for (std::size_t n = 0; n < block.size(); ++n) {
    const std::string name = n < 3 ? names[n] : std::to_string(block[n]);
    if (n + 1 < block.size()) {
      const Eigen::VectorXd mean = to_eigen(model.parameters()[block[n]]);
      meta["learned_prior"]["mean"][name] = std::vector<double>(mean.data(), mean.data() + mean.size());
    }
    meta["learned_prior"]["precision"][name] = std::exp(log_precisions[n].item<double>());
  }
  NamedTensors extra = step_size_extras(log_alphas);
  for (std::size_t n = 0; n < block.size(); ++n)
    extra.emplace_back(
        "prior.precision." + std::to_string(block[n]),
        torch::full(model.parameters()[block[n]].sizes(), std::exp(log_precisions[n].item<double>()), torch::kFloat64));
  if (distributed::is_root()) save_model(out, model, meta, extra);
  return summary;
}

}  // namespace intent::irl::mandril
