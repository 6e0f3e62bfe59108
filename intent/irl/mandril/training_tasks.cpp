#include "intent/irl/mandril/training_tasks.hpp"

#include <algorithm>

#include <opencv2/core.hpp>

#include "intent/common/atomic_file.hpp"
#include "intent/common/error.hpp"
#include "intent/common/torch/meta_loop.hpp"
#include "intent/irl/hard_bellman.hpp"
#include "intent/worlds/plot.hpp"
#include "intent/worlds/png.hpp"

namespace intent::irl::mandril {

namespace {

worlds::MetaTask family_task(const MetaTrainConfig& c, std::uint64_t stream_seed, std::uint64_t t, std::uint64_t i,
                             double slip = 0.0) {
  return task_stream(c.family, stream_seed, worlds::TaskSplit::Train, c.grid, c.counts, slip)->task(t, i);
}

// Whether two environments move alike: the solver slots MAML shares need one set of dynamics.
bool same_dynamics(const worlds::TabularMdp& a, const worlds::TabularMdp& b) {
  return a.n_states == b.n_states && a.n_actions == b.n_actions && a.horizon == b.horizon && a.discount == b.discount &&
         a.transitions.row_ptr == b.transitions.row_ptr && a.transitions.col == b.transitions.col &&
         a.transitions.value == b.transitions.value;
}

// Where demonstrations in B start: the query world's start cells; for an MDP its start distribution (empty).
std::vector<int> query_starts(const worlds::MetaTask& task) {
  return task.query_mdp ? std::vector<int>{} : worlds::start_cells(task.query);
}

// `recorded`'s demonstrations, or `count` of them drawn from `rng` when it holds more.
worlds::Demonstrations subset(const worlds::Demonstrations& recorded, int count, Rng& rng) {
  worlds::Demonstrations out = recorded;
  if (static_cast<std::size_t>(count) >= out.trajectories.size()) return out;
  rng.draw_front(out.trajectories, static_cast<std::size_t>(count));
  out.trajectories.resize(static_cast<std::size_t>(count));
  return out;
}

}  // namespace

std::shared_ptr<const worlds::TaskSet> adopt_task_set(MetaTrainConfig& config) {
  if (config.task_set.empty()) return nullptr;
  auto set = std::make_shared<const worlds::TaskSet>(worlds::read_task_set(config.task_set));
  config.family = set->family == "sprite" ? TaskFamily::Sprite
                  : set->family == "mdp"  ? TaskFamily::Mdp
                                          : TaskFamily::Grid;
  config.grid = set->size;
  if (config.outer == OuterGradient::Maml) {
    const worlds::TabularMdp first = worlds::support_mdp(set->tasks.front().task);
    for (std::size_t j = 0; j < set->tasks.size(); ++j) {
      const worlds::MetaTask& task = set->tasks[j].task;
      for (const auto& [mdp, key] :
           {std::pair{worlds::support_mdp(task), "support"}, {worlds::query_mdp(task), "query"}})
        if (!same_dynamics(mdp, first))
          throw Error(set->index, "tasks[" + std::to_string(j) + "]." + key,
                      "expected the first task's dynamics (states, actions, transitions, horizon, discount): "
                      "MAML's solver slots share one (--outer implicit, for typed priors, solves each task's own)");
    }
  }
  return set;
}

TrainingTasks::TrainingTasks(const MetaTrainConfig& config, std::shared_ptr<const worlds::TaskSet> set)
    : config_(config), set_(std::move(set)) {
  if (!set_) return;
  train_ = set_->of(worlds::TaskSetSplit::Train);
  validation_ = set_->of(worlds::TaskSetSplit::Validation);
  if (train_.empty()) throw Error(set_->index, "tasks", "expected at least one task of split train");
}

worlds::MetaTask TrainingTasks::train(std::uint64_t t, std::uint64_t i, double slip) const {
  if (!set_) return family_task(config_, config_.seed, t, i, slip);
  const std::uint64_t j = t * static_cast<std::uint64_t>(config_.meta_batch) + i;
  return train_[j % train_.size()]->task;
}

worlds::MetaTask TrainingTasks::validation(int i, double slip) const {
  if (!set_) return family_task(config_, validation_stream_seed(config_.seed), 0, static_cast<std::uint64_t>(i), slip);
  return validation_.at(static_cast<std::size_t>(i))->task;
}

int TrainingTasks::validation_count() const {
  if (!set_) return config_.validation_tasks;
  return std::min(config_.validation_tasks, static_cast<int>(validation_.size()));
}

worlds::GridScene TrainingTasks::readout_scene(int it, int i, int per_iteration) const {
  if (!set_)
    return task_stream(config_.family, config_.seed ^ 0x4ead07ULL, worlds::TaskSplit::Train, config_.grid,
                       config_.counts)
        ->task(static_cast<std::uint64_t>(it), static_cast<std::uint64_t>(i))
        .support;
  return train_[static_cast<std::size_t>(it * per_iteration + i) % train_.size()]->task.support;
}

DemoStatistics expected_statistics(const worlds::TabularMdp& mdp, const std::vector<int>& starts) {
  DemoStatistics stats;
  stats.start = starts.empty() ? mdp.start : Eigen::VectorXd::Zero(mdp.n_states);
  for (int s : starts) stats.start[s] += 1.0 / static_cast<double>(starts.size());
  stats.visitation = expected_visitation(mdp, optimal_policy(mdp, mdp.reward), stats.start);
  stats.count = 0;
  return stats;
}

TaskData task_data(const worlds::MetaTask& task, int support_k, int query_k, Rng& rng,
                   const Demonstrator& demonstrator) {
  TaskData d;
  d.support_mdp = worlds::support_mdp(task), d.query_mdp = worlds::query_mdp(task);
  const worlds::TabularMdp &a = d.support_mdp, &b = d.query_mdp;
  d.support_demos = demo_statistics(
      a, task.support_demos ? subset(*task.support_demos, support_k, rng)
                            : sample_demonstrations(a, a.reward, demonstrator.kind, support_k,
                                                    worlds::support_starts(task), rng, demonstrator.rationality));
  if (query_k != 0 && task.query_demos)
    d.query_demos = demo_statistics(b, *task.query_demos);
  else if (query_k > 0)
    d.query_demos =
        demo_statistics(b, sample_demonstrations(b, b.reward, ExpertKind::Optimal, query_k, query_starts(task), rng));
  else if (query_k < 0)
    d.query_demos = expected_statistics(b, query_starts(task));
  d.has_worlds = !task.support_mdp;
  d.support_obs = d.has_worlds ? observe(task.support) : observe(a);
  d.query_obs = d.has_worlds ? observe(task.query) : observe(b);
  d.support_scene = task.support;
  d.query_scene = task.query;
  return d;
}

std::vector<std::pair<std::string, std::vector<double>*>> Curves::all() {
  return {{"iteration", &iteration},         {"meta_loss", &meta_loss}, {"support_loss", &support_loss},
          {"val_iteration", &val_iteration}, {"val_evd", &val_evd},     {"val_success", &val_success}};
}

void Curves::record(int done, const std::vector<double>& sums) {
  iteration.push_back(done);
  meta_loss.push_back(sums[0]);
  support_loss.push_back(sums[1]);
}

void write_curves(const std::string& out, const Curves& c) {
  const std::string csv =
      curves_csv("iteration,meta_loss,support_loss_before,validation_evd,validation_success", c.iteration,
                 {&c.meta_loss, &c.support_loss}, c.val_iteration, {&c.val_evd, &c.val_success});
  write_file_atomic(out + ".curves.csv", csv);
  const cv::Mat loss =
      worlds::line_chart({{"query loss after adaptation", c.iteration, worlds::moving_average(c.meta_loss), {}, {}},
                          {"support loss before", c.iteration, worlds::moving_average(c.support_loss), {}, {}}},
                         "MandRIL meta-training", "meta-iteration", "MaxEnt loss");
  cv::Mat chart = loss;
  if (!c.val_iteration.empty()) {
    const cv::Mat evd = worlds::line_chart({{"validation EVD", c.val_iteration, c.val_evd, {}, {}}},
                                           "validation tasks (rearranged environment B)", "meta-iteration", "EVD");
    cv::vconcat(loss, evd, chart);
  }
  worlds::write_png(out + ".curves.png", chart);
}

NamedTensors step_size_extras(const std::vector<torch::Tensor>& log_alphas) {
  NamedTensors extra;
  for (std::size_t j = 0; j < log_alphas.size(); ++j)
    extra.emplace_back("alpha." + std::to_string(j),
                       log_alphas[j].defined() ? log_alphas[j].detach().exp() : torch::zeros({}, torch::kFloat64));
  return extra;
}

}  // namespace intent::irl::mandril
