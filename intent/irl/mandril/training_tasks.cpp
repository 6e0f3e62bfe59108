#include "intent/irl/mandril/training_tasks.hpp"

#include <opencv2/core.hpp>

#include "intent/common/atomic_file.hpp"
#include "intent/common/torch/meta_loop.hpp"
#include "intent/irl/hard_bellman.hpp"
#include "intent/worlds/plot.hpp"
#include "intent/worlds/png.hpp"

namespace intent::irl::mandril {

worlds::MetaTask family_task(const MetaTrainConfig& c, std::uint64_t stream_seed, std::uint64_t t, std::uint64_t i,
                             double slip) {
  return task_stream(c.family, stream_seed, worlds::TaskSplit::Train, c.grid, c.counts, slip)->task(t, i);
}

DemoStatistics expected_statistics(const worlds::TabularMdp& mdp, const std::vector<int>& starts) {
  DemoStatistics stats;
  stats.start = Eigen::VectorXd::Zero(mdp.n_states);
  for (int s : starts) stats.start[s] += 1.0 / static_cast<double>(starts.size());
  stats.visitation = expected_visitation(mdp, optimal_policy(mdp, mdp.reward), stats.start);
  stats.count = 0;
  return stats;
}

TaskData task_data(const worlds::MetaTask& task, int support_k, int query_k, Rng& rng,
                   const Demonstrator& demonstrator) {
  TaskData d;
  const worlds::TabularMdp a = worlds::grid_mdp(task.support), b = worlds::grid_mdp(task.query);
  d.support_demos =
      demo_statistics(a, sample_demonstrations(a, a.reward, demonstrator.kind, support_k,
                                               worlds::start_cells(task.support), rng, demonstrator.rationality));
  if (query_k > 0)
    d.query_demos = demo_statistics(
        b, sample_demonstrations(b, b.reward, ExpertKind::Optimal, query_k, worlds::start_cells(task.query), rng));
  else if (query_k < 0)
    d.query_demos = expected_statistics(b, worlds::start_cells(task.query));
  d.support_obs = observe(task.support);
  d.query_obs = observe(task.query);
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
