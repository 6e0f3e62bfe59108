#include "intent/eval/deep_irl_eval.hpp"

#include <cmath>
#include <limits>
#include <map>
#include <utility>

#include "intent/common/error.hpp"
#include "intent/common/option_checks.hpp"
#include "intent/common/rng.hpp"
#include "intent/common/statistics.hpp"
#include "intent/irl/experts.hpp"
#include "intent/irl/maxent_irl.hpp"
#include "intent/irl/metrics.hpp"
#include "intent/irl/mlp_reward.hpp"
#include "intent/worlds/objectworld.hpp"

namespace intent::eval {

using irl::expected_value_difference;
using irl::ExpertKind;
using irl::IrlOptions;
using irl::IrlResult;
using irl::maxent_irl;
using irl::MlpReward;
using irl::parse_reward_model;
using irl::RewardModelKind;
using irl::sample_demonstrations;

namespace {

// A world of the benchmark and the expert demonstrations of it, all from one key:
// world i of a split (0: train, 1: test), K demonstrations.
struct Instance {
  worlds::TabularMdp mdp;
  worlds::Demonstrations demos;
};

Instance instance(const DeepIrlEvalConfig& config, int split, int world, int demos) {
  const Rng key = Rng(config.seed).split(static_cast<std::uint64_t>(split)).split(static_cast<std::uint64_t>(world));
  worlds::ObjectWorldConfig oc;
  oc.size = config.size;
  oc.objects = config.objects;
  oc.seed = Rng(key).split(0).next_u64();
  Instance out{worlds::objectworld(oc), {}};
  Rng rng = Rng(key).split(1 + static_cast<std::uint64_t>(demos));
  out.demos = sample_demonstrations(out.mdp, out.mdp.reward, ExpertKind::Optimal, demos, {}, rng);
  return out;
}

// EVD of one fit in its own world, and of the same parameters applied to the
// features of `transfer` (another world's layout; NaN for tabular, which has no features to carry).
std::pair<double, double> fit_evd(const DeepIrlEvalConfig& config, const std::string& method, const Instance& task,
                                  const Instance* transfer, double l2) {
  IrlOptions options;
  options.l2 = l2;
  options.max_iterations = config.max_iterations;
  options.hidden = config.hidden;
  options.seed = config.seed;
  options.model = parse_reward_model(method == "mlp+val" ? "mlp" : method);
  IrlResult fit;
  if (method == "mlp+val") {
    // The last quarter of the demonstrations is held out for early stopping.
    worlds::Demonstrations train = task.demos, held_out = task.demos;
    const std::size_t k = task.demos.trajectories.size(), v = k / 4;
    train.trajectories.assign(task.demos.trajectories.begin(), task.demos.trajectories.end() - v);
    held_out.trajectories.assign(task.demos.trajectories.end() - v, task.demos.trajectories.end());
    fit = maxent_irl(task.mdp, train, options, "demonstrations", &held_out);
  } else {
    fit = maxent_irl(task.mdp, task.demos, options);
  }
  const double evd = expected_value_difference(task.mdp, task.mdp.reward, fit.reward);
  if (!transfer || options.model == RewardModelKind::Tabular) return {evd, std::numeric_limits<double>::quiet_NaN()};
  const Eigen::MatrixXd& phi = transfer->mdp.features;
  const Eigen::VectorXd carried = options.model == RewardModelKind::Linear
                                      ? Eigen::VectorXd(phi * fit.parameters)
                                      : MlpReward(task.mdp.features, config.hidden).reward(fit.parameters, phi);
  return {evd, expected_value_difference(transfer->mdp, transfer->mdp.reward, carried)};
}

}  // namespace

const std::vector<std::string>& deep_irl_eval_methods() {
  static const std::vector<std::string> methods = {"tabular", "linear", "mlp", "mlp+val"};
  return methods;
}

void DeepIrlEvalConfig::validate() const {
  require_in_range(size, 4, 64, "size");
  worlds::ObjectWorldConfig world;
  world.size = size, world.objects = objects;
  world.validate();
  require_in_range(test_worlds, 1, 10000, "test_worlds");
  require_in_range(train_worlds, 1, 10000, "train_worlds");
  if (demos.empty()) throw Error("", "demos", "expected at least one number of demonstrations");
  for (int k : demos)
    if (k < 1) throw Error("", "demos", "expected numbers >= 1, got " + std::to_string(k));
  if (l2_grid.empty()) throw Error("", "l2_grid", "expected at least one L2 value");
  for (double l2 : l2_grid) require_finite_at_least(l2, 0.0, "l2_grid");
  for (int w : hidden)
    if (w < 1) throw Error("", "hidden", "expected widths >= 1, got " + std::to_string(w));
  require_in_range(max_iterations, 1, 100000, "max_iterations");
}

std::vector<DeepIrlEvalResult> evaluate_deep_irl(const DeepIrlEvalConfig& config,
                                                 const std::function<void(int, int)>& on_fit) {
  config.validate();
  const auto& methods = deep_irl_eval_methods();
  int total = 0;
  for (const std::string& m : methods)
    for (int k : config.demos)
      if (m != "mlp+val" || k >= 4)
        total += config.train_worlds * static_cast<int>(config.l2_grid.size()) + config.test_worlds;
  int done = 0;
  const auto tick = [&] {
    if (on_fit) on_fit(++done, total);
  };

  std::vector<DeepIrlEvalResult> results;
  for (int k : config.demos) {
    std::vector<Instance> train, test;
    for (int i = 0; i < config.train_worlds; ++i) train.push_back(instance(config, 0, i, k));
    for (int i = 0; i < config.test_worlds; ++i) test.push_back(instance(config, 1, i, k));
    for (const std::string& method : methods) {
      if (method == "mlp+val" && k < 4) continue;
      double best_l2 = config.l2_grid.front(), best = std::numeric_limits<double>::infinity();
      for (double l2 : config.l2_grid) {
        double sum = 0.0;
        for (const Instance& task : train) sum += fit_evd(config, method, task, nullptr, l2).first, tick();
        if (sum < best) best = sum, best_l2 = l2;
      }
      for (int i = 0; i < config.test_worlds; ++i) {
        const Instance* next = config.test_worlds > 1 ? &test[(i + 1) % config.test_worlds] : nullptr;
        const auto [evd, transfer] = fit_evd(config, method, test[i], next, best_l2);
        results.push_back({method, k, i, best_l2, evd, transfer});
        tick();
      }
    }
  }
  return results;
}

DeepIrlEvalSummary summarize_deep_irl_eval(const DeepIrlEvalConfig& config,
                                           const std::vector<DeepIrlEvalResult>& rows) {
  // evd[method][K] and transfer[method][K] in world order (the rows come world by world), and each method's L2.
  using Table = std::map<std::string, std::map<int, std::vector<double>>>;
  Table evd, transfer;
  std::map<std::string, std::map<int, double>> l2;
  for (const auto& r : rows) {
    evd[r.method][r.demos].push_back(r.evd);
    if (!std::isnan(r.transfer_evd)) transfer[r.method][r.demos].push_back(r.transfer_evd);
    l2[r.method][r.demos] = r.l2;
  }
  const auto metric = [](const std::vector<double>& v) {
    const auto [mean, ci] = mean_ci(v);
    return WorldsMetric{mean, ci, quantile(v, 0.5)};
  };
  DeepIrlEvalSummary summary;
  for (int k : config.demos)
    for (const std::string& m : deep_irl_eval_methods()) {
      if (!evd[m].count(k)) continue;
      DeepIrlEvalCell cell{k, m, l2[m][k], metric(evd[m][k]), transfer[m].count(k) > 0, {}};
      if (cell.has_transfer) cell.transfer = metric(transfer[m][k]);
      summary.cells.push_back(cell);
    }
  const auto paired = [&](const Table& table, const std::string& a, const std::string& b, int k,
                          const std::string& label) {
    const auto ia = table.find(a), ib = table.find(b);
    if (ia == table.end() || ib == table.end() || !ia->second.count(k) || !ib->second.count(k)) return;
    const std::vector<double>& x = ia->second.at(k);
    const std::vector<double>& y = ib->second.at(k);
    std::vector<double> d;
    for (std::size_t i = 0; i < x.size(); ++i) d.push_back(x[i] - y[i]);
    const auto [lo, hi] = bootstrap_mean_ci(d, 10000, config.seed);
    summary.paired.push_back({k, label, mean_ci(d).first, lo, hi});
  };
  for (int k : config.demos) {
    for (const auto& [a, b] : {std::pair{"mlp", "linear"}, {"mlp", "tabular"}, {"mlp+val", "mlp"}})
      paired(evd, a, b, k, std::string(a) + " - " + b);
    paired(transfer, "mlp", "linear", k, "transferred: mlp - linear");
  }
  return summary;
}

}  // namespace intent::eval
