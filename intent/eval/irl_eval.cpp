#include "intent/eval/irl_eval.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <map>
#include <optional>
#include <tuple>

#include "intent/common/error.hpp"
#include "intent/common/json_reader.hpp"
#include "intent/common/option_checks.hpp"
#include "intent/common/progress.hpp"
#include "intent/common/statistics.hpp"
#include "intent/eval/irl_eval_tasks.hpp"
#include "intent/irl/experts.hpp"
#include "intent/irl/laplace.hpp"
#include "intent/irl/mandril/mandril.hpp"
#include "intent/irl/maxent.hpp"
#include "intent/irl/maxent_irl.hpp"
#include "intent/irl/metrics.hpp"

namespace intent::eval {

using irl::demo_statistics;
using irl::expected_value_difference;
using irl::ExpertKind;
using irl::IrlOptions;
using irl::IrlResult;
using irl::maxent_irl;
using irl::MaxEntObjective;
using irl::obstacle_ranking_auc;
using irl::RewardKind;
using irl::RewardModelKind;
using irl::risk_averse_reward;
using irl::sd_calibration;
using irl::SdCalibration;
using irl::success_rate;
using irl::mandril::Adaptation;
using irl::mandril::RewardPrior;
using irl::mandril::TaskFamily;

namespace {

constexpr int kMaxTasks = 10000;  // of the evaluated and of the tuning tasks
const std::vector<std::string> kMethods{"mandril",      "mandril-risk", "mandril-map", "scratch",
                                        "pretrain-all", "linear",       "tied-linear", "oracle-roles"};

struct Score {
  double evd, success, obstacle_auc;
  int argmax;
};

// A diverged adaptation (non-finite rewards, e.g. too large a step) is scored
// as the uninformed zero reward: it knows nothing of the task.
// An MDP has no goal or obstacle cells: its success and obstacle AUC are NaN.
Score score_on_b(const worlds::MetaTask& envs, const Eigen::VectorXd& reward, int* diverged = nullptr) {
  const worlds::TabularMdp mdp = worlds::query_mdp(envs);
  const bool finite = reward.allFinite();
  if (!finite && diverged) ++*diverged;
  const Eigen::VectorXd r = finite ? reward : Eigen::VectorXd::Zero(reward.size());
  Eigen::Index argmax = 0;
  r.maxCoeff(&argmax);
  const double evd = expected_value_difference(mdp, mdp.reward, r);
  if (envs.query_mdp) return {evd, NAN, NAN, static_cast<int>(argmax)};
  const std::vector<int> goals = worlds::goal_cells(envs.query), obstacles = worlds::obstacle_cells(envs.query);
  return {evd, success_rate(mdp, r, goals, obstacles), obstacle_ranking_auc(r, goals, obstacles),
          static_cast<int>(argmax)};
}

// The prior's reward in B and its adaptation in A, in worlds or MDPs alike.
Eigen::VectorXd reward_in_b(const RewardPrior& model, const worlds::MetaTask& envs) {
  return envs.query_mdp ? model.reward(*envs.query_mdp) : model.reward(envs.query);
}

std::vector<RewardPrior> path_in_a(const RewardPrior& prior, const worlds::MetaTask& envs,
                                   const worlds::Demonstrations& demos, const Adaptation& adaptation,
                                   const std::vector<int>& steps) {
  return envs.support_mdp ? prior.adaptation_path(*envs.support_mdp, demos, adaptation, steps)
                          : prior.adaptation_path(envs.support, demos, adaptation, steps);
}

// Linear MaxEnt IRL on A's features; the weights carry over to B's features.
Eigen::VectorXd linear_reward(const TestTask& t, int k) {
  const worlds::TabularMdp a = worlds::support_mdp(t.envs), b = worlds::query_mdp(t.envs);
  IrlOptions options;
  options.model = RewardModelKind::Linear;
  const IrlResult fit = maxent_irl(a, first(t.demos, k), options);
  return b.features * fit.parameters;
}

// The tied linear prior on exact object identities: r = θ·[terrain one-hot,
// objectness, type one-hot], fitted by MAP MaxEnt IRL under a Gaussian prior
// of mean (0, b0, 0) with precision λ_type on the type weights and λ_rest on
// the others. Every type is alike before the demonstrations (a type never
// seen gets b0, "an unknown object is probably bad" when b0 < 0): a typed
// prior's structure with the role identities handed to it and its prior
// tuned per K, a rival (it beats the meta-learned priors in places), not a
// ceiling (oracle-roles is beaten by it at 32×32).
struct TiedPrior {
  double b0 = 0.0, type_precision = 1.0, rest_precision = 1.0;
};

Eigen::MatrixXd tied_features(const worlds::GridScene& scene) {
  const Eigen::MatrixXd f = worlds::cell_features(scene);
  const Eigen::Index terrain = scene.n_terrain_types(), types = f.cols() - terrain;
  Eigen::MatrixXd out(f.rows(), f.cols() + 1);
  out << f.leftCols(terrain), f.rightCols(types).rowwise().sum(), f.rightCols(types);
  return out;
}

Eigen::VectorXd tied_linear_reward(const TestTask& t, int k, const TiedPrior& prior) {
  worlds::TabularMdp a = worlds::grid_mdp(t.envs.support);
  a.features = tied_features(t.envs.support);
  const Eigen::Index F = a.features.cols(), terrain = t.envs.support.n_terrain_types();
  IrlOptions options;
  options.model = RewardModelKind::Linear;
  options.prior_mean = Eigen::VectorXd::Zero(F);
  options.prior_mean[terrain] = prior.b0;
  options.prior_precision = Eigen::VectorXd::Constant(F, prior.rest_precision);
  options.prior_precision.tail(F - terrain - 1).setConstant(prior.type_precision);
  return tied_features(t.envs.query) * maxent_irl(a, first(t.demos, k), options).parameters;
}

// Of `candidates`, the one whose rewards (`reward_of`: a tuning task's
// reward in B) have the lowest mean EVD in B over `tasks`, and that mean.
template <class Candidate>
std::pair<Candidate, double> best_on_tuning(
    const std::vector<Candidate>& candidates, const std::vector<TestTask>& tasks,
    const std::function<Eigen::VectorXd(const TestTask&, const Candidate&)>& reward_of) {
  std::pair<Candidate, double> best{candidates.front(), INFINITY};
  for (const Candidate& c : candidates) {
    double evd = 0.0;
    for (const TestTask& t : tasks) evd += score_on_b(t.envs, reward_of(t, c)).evd;
    if (evd < best.second) best = {c, evd};
  }
  best.second /= static_cast<double>(tasks.size());
  return best;
}

// The tied prior for K = `k`: the best on the tuning tasks over a grid of b0
// and the two precisions, with its tuning EVD as JSON.
std::pair<TiedPrior, nlohmann::json> tune_tied(const std::vector<TestTask>& tasks, int k) {
  std::vector<TiedPrior> grid;
  for (double b0 : {-8.0, -4.0, -2.0, -1.0, 0.0, 1.0})
    for (double type_precision : {0.001, 0.003, 0.03, 0.3})
      for (double rest_precision : {0.1, 1.0, 10.0}) grid.push_back({b0, type_precision, rest_precision});
  const auto [best, evd] = best_on_tuning<TiedPrior>(
      grid, tasks, [k](const TestTask& t, const TiedPrior& p) { return tied_linear_reward(t, k, p); });
  return {best,
          {{"b0", best.b0},
           {"type_precision", best.type_precision},
           {"rest_precision", best.rest_precision},
           {"tuning_evd", evd}}};
}

// mandril-map's implicit step count for K = `k`: the best on the tuning
// tasks, with its tuning EVD as JSON.
std::pair<int, nlohmann::json> tune_implicit_steps(const RewardPrior& prior, const std::vector<TestTask>& tasks,
                                                   int k) {
  const auto [best, evd] = best_on_tuning<int>({1, 3, 10, 30, 100, 300}, tasks, [&](const TestTask& t, const int& n) {
    return prior.map_adapted(t.envs.support, first(t.demos, k), n).reward(t.envs.query);
  });
  return {best, {{"implicit_steps", best}, {"tuning_evd", evd}}};
}

// The Bayes role oracle, a ceiling and never a method: every assignment of
// the generator's roles (goal type, two obstacle types, preferred terrain)
// to the types present in A, with the generator's reward values, weighed by
// the MaxEnt likelihood of the demonstrations in A under a uniform prior;
// the posterior mean reward in B (what maximises the expected return).
Eigen::VectorXd oracle_roles_reward(const TestTask& t, int k) {
  const worlds::GridScene& a = t.envs.support;
  const worlds::TabularMdp mdp = worlds::grid_mdp(a);
  const worlds::Demonstrations demos = first(t.demos, k);
  MaxEntObjective objective(mdp, {demo_statistics(mdp, demos, RewardKind::State, "demos")});
  std::vector<int> present;
  for (int o : a.object)
    if (o >= 0 && std::find(present.begin(), present.end(), o) == present.end()) present.push_back(o);
  std::sort(present.begin(), present.end());
  std::vector<worlds::GridScene> hypotheses;
  std::vector<double> log_likelihood;
  for (int goal : present)
    for (std::size_t i = 0; i < present.size(); ++i)
      for (std::size_t j = i + 1; j < present.size(); ++j) {
        if (present[i] == goal || present[j] == goal) continue;
        for (int terrain = 0; terrain < a.n_terrain_types(); ++terrain) {
          worlds::GridScene h = a;
          h.task->goal_type = goal;
          h.task->obstacle_types = {present[i], present[j]};
          h.task->preferred_terrain = terrain;
          h.task->terrain_reward = worlds::terrain_rewards(a.n_terrain_types(), terrain);
          log_likelihood.push_back(-k * objective.evaluate(worlds::true_reward(h), nullptr));
          hypotheses.push_back(std::move(h));
        }
      }
  const double top = *std::max_element(log_likelihood.begin(), log_likelihood.end());
  Eigen::VectorXd mean = Eigen::VectorXd::Zero(t.envs.query.cells());
  double total = 0.0;
  for (std::size_t h = 0; h < hypotheses.size(); ++h) {
    worlds::GridScene b = t.envs.query;
    b.task = hypotheses[h].task;
    const double w = std::exp(log_likelihood[h] - top);
    mean += w * worlds::true_reward(b);
    total += w;
  }
  return mean / total;
}

// An adaptation to try on the tuning tasks: run once to the largest of
// `steps`, scored after each of them.
struct Candidate {
  Adaptation adaptation;
  std::vector<int> steps;
};

// The baselines' grid: Adam at four step sizes, with and without a proximal
// pull towards the initial model, 10 to 200 steps (enough to converge).
std::vector<Candidate> baseline_candidates() {
  std::vector<Candidate> out;
  for (double lr : {0.003, 0.01, 0.03, 0.1})
    for (double proximal : {0.0, 0.1}) out.push_back({{200, lr, true, proximal}, {10, 25, 50, 100, 200}});
  return out;
}

// MandRIL's own step sizes; the count chosen from 1 to 50.
std::vector<Candidate> prior_candidates(int fixed_steps) {
  if (fixed_steps >= 0) return {{{fixed_steps}, {fixed_steps}}};
  return {{{50}, {1, 2, 3, 5, 10, 20, 50}}};
}

// The candidate and step count with the lowest mean EVD in B at K = `k` on
// the tuning tasks, as an Adaptation, with that EVD as JSON.
std::pair<Adaptation, nlohmann::json> tune(const std::function<RewardPrior(const worlds::MetaTask&, int)>& init,
                                           const std::vector<Candidate>& candidates, const std::vector<TestTask>& tasks,
                                           int k) {
  Adaptation best;
  double best_evd = INFINITY;
  for (const Candidate& c : candidates) {
    std::vector<double> total(c.steps.size(), 0.0);
    for (std::size_t j = 0; j < tasks.size(); ++j) {
      const worlds::MetaTask& envs = tasks[j].envs;
      const std::vector<RewardPrior> path =
          path_in_a(init(envs, static_cast<int>(j)), envs, first(tasks[j].demos, k), c.adaptation, c.steps);
      for (std::size_t n = 0; n < path.size(); ++n)
        total[n] += score_on_b(envs, reward_in_b(path[n], envs)).evd;  // diverged: zero reward
    }
    for (std::size_t n = 0; n < c.steps.size(); ++n)
      if (total[n] < best_evd) best_evd = total[n], best = c.adaptation, best.steps = c.steps[n];
  }
  nlohmann::json chosen{{"steps", best.steps}, {"tuning_evd", best_evd / static_cast<double>(tasks.size())}};
  if (best.adam)
    chosen.update({{"optimizer", "adam"}, {"lr", best.lr}, {"proximal", best.proximal}});
  else
    chosen["lr"] = "meta-learned";
  return {best, chosen};
}

}  // namespace

nlohmann::json IrlEvalConfig::settings() const {
  nlohmann::json j = {{"family", to_string(family)},
                      {"setting", setting},
                      {"shots", shots},
                      {"tasks", tasks},
                      {"methods", methods},
                      {"prior", prior},
                      {"pretrained", pretrained},
                      {"prior_steps", prior_steps},
                      {"tuning_tasks", tuning_tasks},
                      {"risk", risk},
                      {"prior_precision", prior_precision},
                      {"grid", grid},
                      {"counts", worlds::to_string(counts)},
                      {"seed", seed}};
  // The demonstrator and the slip only where they differ from the defaults, so that the settings of every
  // run before they existed (checkpoints to resume) stay what they were.
  if (demonstrator != irl::ExpertKind::Optimal)
    j["demonstrator"] = irl::to_string(demonstrator), j["rationality"] = rationality;
  if (slip != 0.0) j["slip"] = slip;
  if (!task_set.empty()) j["task_set"] = task_set;
  return j;
}

namespace {

// The rows of an evaluation so far and the settings they were computed with.
class EvalCheckpoint {
 public:
  explicit EvalCheckpoint(const IrlEvalConfig& config) : path_(config.checkpoint), settings_(config.settings()) {}

  // The report of the checkpoint at `path_` (rows and divergence counts), or
  // an empty report when there is none to resume.
  IrlEvalReport restore(bool resume) const {
    IrlEvalReport report;
    if (!resume || path_.empty() || !std::filesystem::exists(path_)) return report;
    const nlohmann::json doc = read_json_file(path_);
    const JsonField root(doc, path_, "");
    root.expect_format("intent.eval-checkpoint", 1);
    if (root.at("settings").json() != settings_)
      throw Error(path_, "settings", "was written by a run with other settings; resume with the same options");
    const JsonField rows = root.at("rows");
    for (std::size_t i = 0; i < rows.array_size(); ++i) {
      const JsonField r = rows.at(i);
      report.rows.push_back({r.at("method").string(), static_cast<int>(r.at("shots").integer(1, kMaxShots)),
                             static_cast<int>(r.at("task").integer(0, INT32_MAX)), r.at("evd").number(),
                             r.at("success").number(), r.at("obstacle_auc").number(),
                             static_cast<int>(r.at("argmax").integer(0, INT32_MAX)), r.at("sd_coverage").number(),
                             r.at("sd_error_auc").number()});
    }
    if (root.has("diverged")) report.tuning["diverged"] = root.at("diverged").json();
    std::fprintf(stderr, "eval: resuming from %s after %zu runs\n", path_.c_str(), report.rows.size());
    return report;
  }

  // Writes `report` when a second has passed since the last write, or `force`.
  void save(const IrlEvalReport& report, bool force) {
    if (path_.empty()) return;
    const auto now = std::chrono::steady_clock::now();
    if (!force && now - last_ < std::chrono::seconds(1)) return;
    nlohmann::json doc = new_document("intent.eval-checkpoint", 1);
    doc["settings"] = settings_;
    nlohmann::json rows = nlohmann::json::array();
    for (const IrlEvalRow& r : report.rows)
      rows.push_back({{"method", r.method},
                      {"shots", r.shots},
                      {"task", r.task},
                      {"evd", r.evd},
                      {"success", r.success},
                      {"obstacle_auc", r.obstacle_auc},
                      {"argmax", r.argmax},
                      {"sd_coverage", r.sd_coverage},
                      {"sd_error_auc", r.sd_error_auc}});
    doc["rows"] = rows;
    if (report.tuning.contains("diverged")) doc["diverged"] = report.tuning["diverged"];
    write_json_file(path_, doc);
    last_ = now;
  }

 private:
  std::string path_;
  nlohmann::json settings_;
  std::chrono::steady_clock::time_point last_ = std::chrono::steady_clock::now();
};

}  // namespace

void IrlEvalConfig::validate() const {
  require_known(irl::mandril::to_string(family), "family");
  if (family == TaskFamily::Mdp && task_set.empty())
    throw Error("", "family", "MDP tasks come from a task set (task_set)");
  if (family != TaskFamily::Mdp && (grid < 3 || grid > 64))
    throw Error("", "grid", "expected a grid size in [3, 64], got " + std::to_string(grid));
  require_known(worlds::to_string(counts), "counts");
  require_in_range(tuning_tasks, 1, kMaxTasks, "tuning_tasks");
  require_at_least(prior_steps, -1, "prior_steps");
  require_known(irl::to_string(demonstrator), "demonstrator");
  require_finite(rationality, "rationality");
  require_positive(rationality, "rationality");
  if (!(slip >= 0.0 && slip < 1.0)) throw Error("", "slip", "expected a number in [0, 1)");
  if (setting != "validation") {
    worlds::parse_split(setting, "setting");
    if (setting == "train")
      throw Error("", "setting", "evaluate on test-seen, test-unseen or validation (training-split) tasks");
  }
  for (const std::string& m : methods) {
    if (std::find(kMethods.begin(), kMethods.end(), m) == kMethods.end())
      throw Error("", "methods",
                  "unknown method \"" + m +
                      "\" (mandril, mandril-risk, mandril-map, scratch, pretrain-all, linear, tied-linear, "
                      "oracle-roles)");
    if ((m == "mandril" || m == "mandril-risk" || m == "mandril-map") && prior.empty())
      throw Error("", "prior", "the " + m + " method needs a prior");
    if (m == "pretrain-all" && pretrained.empty())
      throw Error("", "pretrained", "the pretrain-all method needs a pretrained model");
  }
  if (shots.empty()) throw Error("", "shots", "expected at least one demonstration count");
  for (int k : shots)
    if (k < 1 || k > kMaxShots) throw Error("", "shots", "expected shots in 1..64, got " + std::to_string(k));
  if (tasks < 2) throw Error("", "tasks", "expected at least 2 tasks (for a confidence interval)");
  require_in_range(tasks, 2, kMaxTasks, "tasks");
  if (!(risk >= 0 && std::isfinite(risk))) throw Error("", "risk", "expected a finite number >= 0");
  if (!(prior_precision >= 0 && std::isfinite(prior_precision)))
    throw Error("", "prior_precision", "expected a number >= 0 (0: the implicit prior of the gradient steps)");
}

void AdaptedRewardsOptions::validate() const { require_finite_at_least(prior_precision, 0.0, "prior_precision"); }

std::vector<AdaptedTask> adapted_rewards(const IrlEvalConfig& config, int shots, const AdaptedRewardsOptions& options) {
  options.validate();
  IrlEvalConfig mandril = config;
  mandril.methods = {"mandril"}, mandril.shots = {shots};
  mandril.validate();
  if (config.family == TaskFamily::Mdp)
    throw Error("", "task_set", "adapted rewards in worlds (for planning) need world tasks, not MDPs");
  const RewardPrior prior = RewardPrior::load(config.prior);
  const ProtocolTasks tasks = protocol_tasks(config, true, !options.tuning);
  const std::vector<TestTask>& tuning = tasks.tuning;
  // A prior with a learned precision adapts by its rule, MAP: nothing to tune.
  const bool by_map = prior.has_learned_precision();
  const Adaptation adaptation = by_map ? Adaptation{}
                                       : tune([&](const worlds::MetaTask&, int) { return prior; },
                                              prior_candidates(config.prior_steps), tuning, shots)
                                             .first;
  std::vector<AdaptedTask> out;
  for (const TestTask& t : options.tuning ? tuning : tasks.evaluated) {
    const worlds::Demonstrations demos = first(t.demos, shots);
    const RewardPrior model =
        by_map ? prior.map_adapted(t.envs.support, demos) : prior.adapted(t.envs.support, demos, adaptation);
    AdaptedTask task{t.envs.query, model.reward(t.envs.query), {}};
    if (options.uncertainty)
      task.sd = model.with_posterior(t.envs.support, demos, options.prior_precision).reward_sd(t.envs.query);
    out.push_back(std::move(task));
  }
  return out;
}

namespace {

// A reward and, for mandril-risk, its posterior sd, both in B.
struct Estimate {
  Eigen::VectorXd reward, sd;
};

// The evaluated methods ready to run: the models they start from, and what
// the tuning tasks chose per method and K, before any test task is seen
// (kept by a resumed run's checkpoint settings). The choices go into
// report.tuning.
class Methods {
 public:
  Methods(const IrlEvalConfig& config, const std::vector<TestTask>& tuning, IrlEvalReport& report) : config_(config) {
    if (uses("mandril") || uses("mandril-risk") || uses("mandril-map")) {  // mandril-risk adapts as mandril does
      prior_ = RewardPrior::load(config.prior);
      init_["mandril"] = [this](const worlds::MetaTask&, int) { return *prior_; };
      candidates_["mandril"] = prior_candidates(config.prior_steps);
    }
    // scratch: the prior's architecture and width, freshly initialised per task.
    const std::string family_default = config.family == TaskFamily::Sprite ? "cnn" : "mlp";
    const std::string arch =
        prior_ ? prior_->metadata().at("model").value("architecture", family_default) : family_default;
    const int hidden = prior_ ? prior_->metadata().at("model").value("hidden", 32) : 32;
    if (uses("scratch")) {
      init_["scratch"] = [arch, hidden](const worlds::MetaTask& envs, int j) {
        return envs.support_mdp ? RewardPrior::random(arch, *envs.support_mdp, 1000 + j, 0.1, hidden)
                                : RewardPrior::random(arch, envs.support, 1000 + j, 0.1, hidden);
      };
      candidates_["scratch"] = baseline_candidates();
    }
    if (uses("pretrain-all")) {
      pretrained_ = RewardPrior::load(config.pretrained);
      init_["pretrain-all"] = [this](const worlds::MetaTask&, int) { return *pretrained_; };
      candidates_["pretrain-all"] = baseline_candidates();
    }
    for (const auto& [method, from] : init_)
      for (int k : config.shots) {
        auto [adaptation, record] = tune(from, candidates_.at(method), tuning, k);
        chosen_[{method, k}] = adaptation;
        report.tuning[method][std::to_string(k)] = record;
      }
    if (uses("scratch")) report.tuning["scratch"]["architecture"] = arch;
    for (int k : config.shots) {
      if (uses("mandril-map") && prior_->has_learned_precision()) {
        implicit_steps_[k] = 0;  // its own meta-learned prior: nothing to tune
        report.tuning["mandril-map"][std::to_string(k)] = {{"prior", "learned"}};
      } else if (uses("mandril-map")) {
        auto [n, record] = tune_implicit_steps(*prior_, tuning, k);
        implicit_steps_[k] = n;
        report.tuning["mandril-map"][std::to_string(k)] = record;
      }
      if (uses("tied-linear")) {
        auto [p, record] = tune_tied(tuning, k);
        tied_[k] = p;
        report.tuning["tied-linear"][std::to_string(k)] = record;
      }
    }
  }

  // Whether anything the methods use is chosen on tuning tasks.
  static bool needs_tuning(const IrlEvalConfig& config) {
    for (const std::string& m : config.methods)
      if (m != "linear" && m != "oracle-roles") return true;
    return false;
  }

  // `method`'s estimate for test task `j` (`t`) from its first `k` demonstrations.
  Estimate estimate(const std::string& method, const TestTask& t, int k, int j) const {
    const worlds::GridScene &a = t.envs.support, &b = t.envs.query;
    const worlds::Demonstrations demos = first(t.demos, k);
    if (method == "linear") return {linear_reward(t, k), {}};
    if (method == "tied-linear") return {tied_linear_reward(t, k, tied_.at(k)), {}};
    if (method == "oracle-roles") return {oracle_roles_reward(t, k), {}};
    if (method == "mandril-map") return {prior_->map_adapted(a, demos, implicit_steps_.at(k)).reward(b), {}};
    const std::string from = method == "mandril-risk" ? "mandril" : method;
    // A prior with a learned precision is adapted by its rule, MAP, and its posterior is centred there.
    if (t.envs.support_mdp) {  // mlp and linear priors on MDPs: gradient steps only (the methods are checked)
      const Adaptation& adaptation = chosen_.at({from, k});
      const RewardPrior start = init_.at(from)(t.envs, j);
      const int steps = adaptation.steps >= 0 ? adaptation.steps : start.inner_steps();
      return {reward_in_b(path_in_a(start, t.envs, demos, adaptation, {steps}).front(), t.envs), {}};
    }
    const RewardPrior model = method == "mandril-risk" && prior_->has_learned_precision()
                                  ? prior_->map_adapted(a, demos)
                                  : init_.at(from)(t.envs, j).adapted(a, demos, chosen_.at({from, k}));
    Estimate e{model.reward(b), {}};
    if (method == "mandril-risk" && e.reward.allFinite())
      e.sd = model.with_posterior(a, demos, config_.prior_precision).reward_sd(b);
    return e;
  }

 private:
  bool uses(const char* m) const {
    return std::find(config_.methods.begin(), config_.methods.end(), m) != config_.methods.end();
  }

  const IrlEvalConfig& config_;
  std::optional<RewardPrior> prior_, pretrained_;
  std::map<std::string, std::function<RewardPrior(const worlds::MetaTask&, int)>> init_;
  std::map<std::string, std::vector<Candidate>> candidates_;
  std::map<std::pair<std::string, int>, Adaptation> chosen_;
  std::map<int, int> implicit_steps_;
  std::map<int, TiedPrior> tied_;
};

// The row of `method` on test task `j` at K = `k`, from its estimate; counts
// a diverged estimate in report.tuning["diverged"].
IrlEvalRow score_row(const IrlEvalConfig& config, const std::string& method, int k, int j, const worlds::MetaTask& envs,
                     const Estimate& e, IrlEvalReport& report) {
  int diverged = 0;
  const Score s = score_on_b(envs, e.sd.size() ? risk_averse_reward(e.reward, e.sd, config.risk) : e.reward, &diverged);
  IrlEvalRow row{method, k, j, s.evd, s.success, s.obstacle_auc, s.argmax};
  if (e.sd.size()) {
    const SdCalibration c = sd_calibration(worlds::true_reward(envs.query), e.reward, e.sd);
    row.sd_coverage = c.coverage, row.sd_error_auc = c.error_auc;
  }
  if (diverged) {
    nlohmann::json& count = report.tuning["diverged"];
    if (!count.is_object()) count = nlohmann::json::object();
    count[method] = count.value(method, 0) + 1;
  }
  return row;
}

// Refuses the methods that read what `tasks` lack: on MDP tasks, those that read worlds (object types, goal
// cells, a posterior over a typed head); oracle-roles on a world without the task it reads the roles from.
void check_methods_fit(const IrlEvalConfig& config, const std::vector<TestTask>& tasks) {
  const bool oracle = std::find(config.methods.begin(), config.methods.end(), "oracle-roles") != config.methods.end();
  for (const std::string& m : config.methods)
    if (config.family == TaskFamily::Mdp && m != "mandril" && m != "scratch" && m != "pretrain-all" && m != "linear")
      throw Error("", "methods",
                  m + " reads worlds (object types, roles or a typed head); on MDP tasks use mandril, scratch, "
                      "pretrain-all or linear");
  for (std::size_t j = 0; oracle && j < tasks.size(); ++j)
    if (!tasks[j].envs.support.task)
      throw Error("", "methods",
                  "oracle-roles reads the roles from A's task, and test task " + std::to_string(j) +
                      "'s support world has none (only recorded demonstrations)");
}

}  // namespace

IrlEvalReport evaluate_irl(const IrlEvalConfig& config) {
  config.validate();
  EvalCheckpoint checkpoint(config);
  IrlEvalReport report = checkpoint.restore(config.resume);
  const std::size_t resumed = report.rows.size();
  const ProtocolTasks protocol = protocol_tasks(config, Methods::needs_tuning(config), true);
  const std::vector<TestTask>&tuning = protocol.tuning, &tasks = protocol.evaluated;
  check_methods_fit(config, tasks);
  const Methods methods(config, tuning, report);

  const std::int64_t total = static_cast<std::int64_t>(config.tasks) * config.shots.size() * config.methods.size();
  if (resumed > static_cast<std::size_t>(total))
    throw Error(config.checkpoint, "rows", "holds more runs than these settings make");
  Progress progress("eval", total, "run");
  std::int64_t done = 0;
  for (const std::string& method : config.methods)
    for (int k : config.shots)
      for (int j = 0; j < config.tasks; ++j) {
        if (static_cast<std::size_t>(done) < resumed) {  // the checkpoint's rows are these, in this order
          const IrlEvalRow& r = report.rows[done];
          if (r.method != method || r.shots != k || r.task != j)
            throw Error(config.checkpoint, "rows[" + std::to_string(done) + "]", "is not the run this position holds");
          progress.update(++done, "resumed");
          continue;
        }
        const Estimate e = methods.estimate(method, tasks[j], k, j);
        report.rows.push_back(score_row(config, method, k, j, tasks[j].envs, e, report));
        progress.update(++done, method + " K=" + std::to_string(k));
        checkpoint.save(report, false);
      }
  checkpoint.save(report, true);
  progress.finish();
  return report;
}

}  // namespace intent::eval
