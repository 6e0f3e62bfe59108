#include "irl/mandril/mandril.hpp"

#include <algorithm>
#include <array>
#include <chrono>
#include <deque>
#include <filesystem>
#include <fstream>
#include <optional>

#include <torch/torch.h>
#include <Eigen/QR>

#include "common/atomic_file.hpp"
#include "common/distributed.hpp"
#include "common/enum_names.hpp"
#include "common/error.hpp"
#include "common/json_reader.hpp"
#include "common/option_checks.hpp"
#include "common/progress.hpp"
#include "common/statistics.hpp"
#include "common/test_steps.hpp"
#include "common/torch/meta_loop.hpp"
#include "irl/experts.hpp"
#include "irl/hard_bellman.hpp"
#include "irl/laplace.hpp"
#include "irl/mandril/maxent_bridge.hpp"
#include "irl/mandril/reward_model.hpp"
#include "irl/maxent_irl.hpp"
#include "irl/metrics.hpp"
#include "worlds/grid_tasks.hpp"
#include "worlds/plot.hpp"
#include "worlds/png.hpp"
#include "worlds/sprite_tasks.hpp"
#include "worlds/sprites.hpp"

namespace intent::irl::mandril {

using torch::Tensor;
using torch::optim::Adam;

// ---------------------------------------------------------------------------
// Tasks and their data
// ---------------------------------------------------------------------------
namespace {

// Task i of batch t of a family's meta-training stream (the training split).
worlds::MetaTask family_task(const MetaTrainConfig& c, std::uint64_t stream_seed, std::uint64_t t, std::uint64_t i) {
  return task_stream(c.family, stream_seed, worlds::TaskSplit::Train, c.grid, c.counts)->task(t, i);
}

// One task as the learner sees it: observations and demonstration statistics
// in A (support) and B (query), and B's MDP for scoring.
struct TaskData {
  Observation support_obs, query_obs;
  DemoStatistics support_demos, query_demos;
  worlds::GridScene query_scene;
};

// The optimal expert's exact expected statistics in `mdp`, from a start drawn
// uniformly from `starts`: the limit of demo_statistics over many demonstrations.
DemoStatistics expected_statistics(const worlds::TabularMdp& mdp, const std::vector<int>& starts) {
  DemoStatistics stats;
  stats.start = Eigen::VectorXd::Zero(mdp.n_states);
  for (int s : starts) stats.start[s] += 1.0 / static_cast<double>(starts.size());
  stats.visitation = expected_visitation(mdp, optimal_policy(mdp, mdp.reward), stats.start);
  stats.count = 0;
  return stats;
}

// query_k = 0: no query set; < 0: the expected statistics instead of demonstrations.
TaskData task_data(const worlds::MetaTask& task, int support_k, int query_k, Rng& rng) {
  TaskData d;
  const worlds::TabularMdp a = worlds::grid_mdp(task.support), b = worlds::grid_mdp(task.query);
  d.support_demos = demo_statistics(
      a, sample_demonstrations(a, a.reward, ExpertKind::Optimal, support_k, worlds::start_cells(task.support), rng));
  if (query_k > 0)
    d.query_demos = demo_statistics(
        b, sample_demonstrations(b, b.reward, ExpertKind::Optimal, query_k, worlds::start_cells(task.query), rng));
  else if (query_k < 0)
    d.query_demos = expected_statistics(b, worlds::start_cells(task.query));
  d.support_obs = observe(task.support);
  d.query_obs = observe(task.query);
  d.query_scene = task.query;
  return d;
}

Eigen::VectorXd to_eigen(const Tensor& t) {
  const Tensor c = t.detach().to(torch::kFloat64).contiguous();
  return Eigen::Map<const Eigen::VectorXd>(c.data_ptr<double>(), c.numel());
}

// φ = θ - α ∇(scale · L) after `steps` steps on the support demonstrations
// (one solve per step; slots[k] serves step k). Tensor j with an undefined
// alphas[j] is not adapted. With create_graph the steps stay differentiable
// (second-order MAML); otherwise φ is detached from the inner gradients.
// `first_loss`, when given, receives the loss before the first step.
std::vector<Tensor> adapt(const RewardModel& model, const std::vector<Tensor>& theta, const std::vector<Tensor>& alphas,
                          const Observation& obs, std::vector<MaxEntSlot>& slots, int steps, bool create_graph,
                          double scale, Tensor* first_loss = nullptr) {
  std::vector<Tensor> phi;
  for (const Tensor& t : theta) phi.push_back(t.clone());  // a distinct node: per-task gradients
  std::vector<std::size_t> adapted;
  for (std::size_t j = 0; j < theta.size(); ++j)
    if (alphas[j].defined()) adapted.push_back(j);
  for (int step = 0; step < steps; ++step) {
    const Tensor loss = maxent_loss(model.forward(phi, obs).unsqueeze(0), slots[step]).sum();
    if (step == 0 && first_loss) *first_loss = loss.detach();
    std::vector<Tensor> wrt;
    for (std::size_t j : adapted) wrt.push_back(phi[j]);
    const auto grads = torch::autograd::grad({loss * scale}, wrt, {}, true, create_graph);
    for (std::size_t n = 0; n < adapted.size(); ++n) {
      const std::size_t j = adapted[n];
      phi[j] = phi[j] - alphas[j] * (create_graph ? grads[n] : grads[n].detach());
    }
  }
  return phi;
}

// The inner loss's multiplier for K support demonstrations.
double inner_scale(InnerLoss loss, int k) { return loss == InnerLoss::Sum ? static_cast<double>(k) : 1.0; }

}  // namespace

// ---------------------------------------------------------------------------
// Configuration
// ---------------------------------------------------------------------------
namespace {

constexpr std::array<EnumName<TaskFamily>, 2> kTaskFamilyNames{
    {{TaskFamily::Sprite, "sprite"}, {TaskFamily::Grid, "grid"}}};
constexpr std::array<EnumName<QueryLoss>, 2> kQueryLossNames{
    {{QueryLoss::Demos, "demos"}, {QueryLoss::Expected, "expected"}}};
constexpr std::array<EnumName<AdaptedTensors>, 2> kAdaptedTensorsNames{
    {{AdaptedTensors::All, "all"}, {AdaptedTensors::Head, "head"}}};
constexpr std::array<EnumName<InnerLoss>, 2> kInnerLossNames{{{InnerLoss::Mean, "mean"}, {InnerLoss::Sum, "sum"}}};

}  // namespace

std::string to_string(TaskFamily family) { return name_of(kTaskFamilyNames, family); }

TaskFamily parse_task_family(const std::string& name, const std::string& field) {
  return value_of(kTaskFamilyNames, name, field);
}

std::unique_ptr<worlds::MetaTaskStream> task_stream(TaskFamily family, std::uint64_t seed, worlds::TaskSplit split,
                                                    int size, worlds::ObjectCounts counts) {
  if (family == TaskFamily::Sprite) {
    worlds::SpriteWorldConfig config;
    config.size = size;
    config.counts = counts;
    return std::make_unique<worlds::SpriteTaskStream>(seed, split, config);
  }
  worlds::GridWorldConfig config;
  config.size = size;
  config.counts = counts;
  return std::make_unique<worlds::GridTaskStream>(seed, split, config);
}

std::string to_string(QueryLoss query) { return name_of(kQueryLossNames, query); }

QueryLoss parse_query_loss(const std::string& name, const std::string& field) {
  return value_of(kQueryLossNames, name, field);
}

std::string to_string(AdaptedTensors adapted) { return name_of(kAdaptedTensorsNames, adapted); }

AdaptedTensors parse_adapted_tensors(const std::string& name, const std::string& field) {
  return value_of(kAdaptedTensorsNames, name, field);
}

std::string to_string(InnerLoss loss) { return name_of(kInnerLossNames, loss); }

InnerLoss parse_inner_loss(const std::string& name, const std::string& field) {
  return value_of(kInnerLossNames, name, field);
}

void MetaTrainConfig::validate() const {
  if (!architecture.empty() && reads_pixels(parse_architecture(architecture)) && family == TaskFamily::Grid)
    throw Error("", "architecture", "grid worlds have no pixels; use mlp, typed or linear");
  if (support_demos.empty()) throw Error("", "support_demos", "expected at least one demonstration count");
  for (int k : support_demos) require_in_range(k, 1, 64, "support_demos");
  if (alpha_per_element && !learn_alpha) throw Error("", "alpha_per_element", "needs learn_alpha (learned step sizes)");
  const bool typed = architecture == "typed" || architecture == "typed-pixels";
  if (alpha_per_element && typed)
    throw Error("", "alpha_per_element",
                "a typed prior adapts with one step size per tensor: every object type shares u's (so that "
                "relabelling types changes nothing) and every terrain w's (per-terrain steps would shift the "
                "reward, a direction MaxEnt cannot see)");
  if (typed && pretrain_all)
    throw Error("", "pretrain_all", "a typed model's type weights are the task's own: pretrain a linear model");
  if (architecture == "typed-pixels" && family != TaskFamily::Sprite)
    throw Error("", "architecture", "typed-pixels reads sprite pictures; for grid worlds use typed");
  validate_shared(20);
  for (const auto& [value, field] : {std::pair{validation_shots, "validation_shots"}, {query_demos, "query_demos"}})
    require_at_least(value, 1, field);
  require_positive(inner_lr, "inner_lr");
  require_in_range(grid, 3, 64, "grid");
}

nlohmann::json MetaTrainConfig::to_json() const {
  nlohmann::json j = shared_json();
  j.update({{"family", to_string(family)},
            {"architecture", architecture},
            {"alpha_per_element", alpha_per_element},
            {"adapt", to_string(adapt)},
            {"inner_loss", to_string(inner_loss)},
            {"support_demos", support_demos},
            {"query_demos", query_demos},
            {"query", to_string(query)},
            {"grid", grid},
            {"counts", worlds::to_string(counts)},
            {"validation_tasks", validation_tasks},
            {"validation_shots", validation_shots},
            {"pretrain_all", pretrain_all},
            {"cosine_decay", cosine_decay},
            {"init", init}});
  return j;
}

// ---------------------------------------------------------------------------
// Meta-training
// ---------------------------------------------------------------------------
namespace {

struct Curves {
  std::vector<double> iteration, meta_loss, support_loss, val_iteration, val_evd, val_success;
  std::vector<std::pair<std::string, std::vector<double>*>> all() {
    return {{"iteration", &iteration},         {"meta_loss", &meta_loss}, {"support_loss", &support_loss},
            {"val_iteration", &val_iteration}, {"val_evd", &val_evd},     {"val_success", &val_success}};
  }
};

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

// The solver state one worker thread needs for one task: a slot per inner
// step (each must stay differentiable until the meta-gradient) and the query's.
struct WorkerSlots {
  std::vector<MaxEntSlot> support;
  MaxEntSlot query;
  WorkerSlots(const worlds::TabularMdp& mdp, int inner_steps, SolverOptions options) : query(mdp, 1, options) {
    for (int k = 0; k < inner_steps; ++k) support.emplace_back(mdp, 1, options);
  }
  double seconds() const {
    double s = query.seconds();
    for (const MaxEntSlot& slot : support) s += slot.seconds();
    return s;
  }
};

// The inner step sizes α = exp(ρ) of the adapted tensors (positive by
// construction: a clamp at 0 pinned a tensor there for good); an undefined ρ
// (a tensor not adapted) stays undefined.
std::vector<Tensor> step_sizes(const std::vector<Tensor>& log_alphas) {
  std::vector<Tensor> alphas;
  for (const Tensor& rho : log_alphas) alphas.push_back(rho.defined() ? rho.exp() : Tensor());
  return alphas;
}

// MAML (or pretrain-all) over a task family, for MetaLoop: a task's
// meta-gradient is one solve per inner step in A and one in B, each task
// with solves of its own (batch width 1), so that its rounding is the same
// whichever worker or rank computes it. (Batching the tasks' solves measured
// within 10% of this; a lane's rounding depends on the width.)
class MandrilLearner final : public MetaLearner {
 public:
  MandrilLearner(const MetaTrainConfig& config, const RewardModel& model, std::vector<Tensor> log_alphas,
                 std::vector<Tensor> trained, const worlds::TabularMdp& mdp, Adam& adam, Curves& curves, int workers,
                 std::string out)
      : config_(config),
        model_(model),
        log_alphas_(std::move(log_alphas)),
        trained_(std::move(trained)),
        adam_(adam),
        curves_(curves),
        out_(std::move(out)) {
    for (int w = 0; w < workers; ++w) workers_.emplace_back(mdp, config.inner_steps, SolverOptions{});
    validation_slots_.emplace_back(mdp, 1);
  }

  // Validation: fixed tasks from a stream of their own, K = validation_shots in A, scored in B.
  void set_validation_tasks() {
    const std::uint64_t seed = config_.seed ^ 0x7a11da7e5eedULL;
    for (int i = 0; i < config_.validation_tasks; ++i) {
      Rng rng = Rng(seed).split(1u << 20).split(i);
      validation_.push_back(task_data(family_task(config_, seed, 0, i), config_.validation_shots, 0, rng));
    }
  }

  double validation_seconds() const { return validation_seconds_; }
  double irl_seconds() const {
    double s = 0.0;
    for (const WorkerSlots& w : workers_) s += w.seconds();
    return s;
  }

  void begin_iteration(int t) override {
    if (!config_.cosine_decay) return;
    const double lr = config_.outer_lr * (0.1 + 0.45 * (1.0 + std::cos(M_PI * t / config_.iterations)));
    for (auto& group : adam_.param_groups()) static_cast<torch::optim::AdamOptions&>(group.options()).lr(lr);
  }

  TaskGradient task_gradient(int t, int i, int worker) override {
    Rng rng = Rng(config_.seed).split(t).split(i).split(7);
    const std::vector<int>& shots = config_.support_demos;
    const int k =
        shots.size() == 1 ? shots[0] : shots[Rng(config_.seed).split(t).split(i).split(9).below(shots.size())];
    const TaskData task = task_data(family_task(config_, config_.seed, t, i), k,
                                    config_.query == QueryLoss::Expected ? -1 : config_.query_demos, rng);
    WorkerSlots& slots = workers_[static_cast<std::size_t>(worker)];
    for (MaxEntSlot& s : slots.support) s.set_demos({task.support_demos});
    slots.query.set_demos({task.query_demos});
    const double B = config_.meta_batch;
    Tensor support_loss, meta_loss, objective;
    if (config_.pretrain_all) {
      support_loss = maxent_loss(model_.forward(task.support_obs).unsqueeze(0), slots.support[0]).sum();
      meta_loss = maxent_loss(model_.forward(task.query_obs).unsqueeze(0), slots.query).sum();
      objective = 0.5 * (support_loss + meta_loss) / B;
    } else {
      const auto phi =
          adapt(model_, model_.parameters(), step_sizes(log_alphas_), task.support_obs, slots.support,
                config_.inner_steps, config_.order == 2, inner_scale(config_.inner_loss, k), &support_loss);
      meta_loss = maxent_loss(model_.forward(phi, task.query_obs).unsqueeze(0), slots.query).sum();
      objective = meta_loss / B;
    }
    TaskGradient g;
    g.gradients = torch::autograd::grad({objective}, trained_, {}, false, false, true);
    g.scalars = {meta_loss.item<double>() / B, support_loss.sum().item<double>() / B};
    return g;
  }

  void record(int done, const std::vector<double>& sums) override {
    curves_.iteration.push_back(done);
    curves_.meta_loss.push_back(sums[0]);
    curves_.support_loss.push_back(sums[1]);
  }

  // The median EVD, not the mean: one catastrophic task moved a 16-task mean by ~4.
  double validate(int done) override {
    const auto t0 = std::chrono::steady_clock::now();
    const ValidationScore score = validation_scores({config_.inner_steps}).front();
    curves_.val_iteration.push_back(done);
    curves_.val_evd.push_back(score.median_evd);
    curves_.val_success.push_back(score.success);
    validation_seconds_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    return -score.median_evd;
  }

  struct ValidationScore {
    double median_evd, success;
  };
  // The validation tasks' median EVD and mean success after each of `steps`
  // (ascending) adaptation steps of one run per task, at the current parameters.
  std::vector<ValidationScore> validation_scores(const std::vector<int>& steps) {
    std::vector<std::vector<double>> evd(steps.size());
    std::vector<double> success(steps.size(), 0.0);
    const std::vector<Tensor> alphas = step_sizes(log_alphas_);
    for (const TaskData& task : validation_) {
      validation_slots_[0].set_demos({task.support_demos});
      std::vector<Tensor> phi = model_.parameters();
      const worlds::TabularMdp b = worlds::grid_mdp(task.query_scene);
      for (std::size_t n = 0, done = 0; n < steps.size(); ++n) {
        // Without a graph to keep, one slot serves every step.
        for (; static_cast<int>(done) < steps[n]; ++done)
          phi = adapt(model_, phi, alphas, task.support_obs, validation_slots_, 1, false,
                      inner_scale(config_.inner_loss, config_.validation_shots));
        const Eigen::VectorXd r = to_eigen(model_.forward(phi, task.query_obs));
        evd[n].push_back(expected_value_difference(b, b.reward, r));
        success[n] +=
            success_rate(b, r, worlds::goal_cells(task.query_scene), worlds::obstacle_cells(task.query_scene));
      }
    }
    std::vector<ValidationScore> out;
    for (std::size_t n = 0; n < steps.size(); ++n)
      out.push_back({quantile(evd[n], 0.5), success[n] / static_cast<double>(validation_.size())});
    return out;
  }

  std::string status() const override {
    char status[128];
    std::snprintf(
        status, sizeof status, "loss %.3f%s", curves_.meta_loss.back(),
        curves_.val_evd.empty() ? "" : (" val-EVD " + std::to_string(curves_.val_evd.back()).substr(0, 6)).c_str());
    return status;
  }

  void write_curves() const override { mandril::write_curves(out_, curves_); }

 private:
  const MetaTrainConfig& config_;
  const RewardModel& model_;
  std::vector<Tensor> log_alphas_, trained_;
  Adam& adam_;
  Curves& curves_;
  std::string out_;
  std::deque<WorkerSlots> workers_;           // a deque: slots do not move
  std::vector<MaxEntSlot> validation_slots_;  // one: validation keeps no graph
  std::vector<TaskData> validation_;
  double validation_seconds_ = 0.0;
};

// typed-pixels: trains the read-out (the model's first kReadoutTensors) to
// tell each cell's terrain, whether it holds a sprite and that sprite's
// shape, colour and pattern, on rendered scenes of the training split only
// (held-out sprites never), by Adam on the summed cross-entropies.
// Deterministic: the scenes are drawn from the configuration's seed.
void pretrain_readout(RewardModel& model, const MetaTrainConfig& config) {
  constexpr int kIterations = 600, kScenes = 4;
  std::vector<Tensor> params = model.parameters();
  std::vector<Tensor> readout(params.begin(), params.begin() + RewardModel::kReadoutTensors);
  Adam adam(readout, torch::optim::AdamOptions(3e-3));
  const auto stream =
      task_stream(config.family, config.seed ^ 0x4ead07ULL, worlds::TaskSplit::Train, config.grid, config.counts);
  const std::int64_t terrains = model.spec().n_terrain;
  Progress progress("read-out", kIterations, "it");
  double accuracy = 0.0;
  for (int it = 0; it < kIterations; ++it) {
    Tensor loss = torch::zeros({}, torch::kFloat64);
    double correct = 0.0, objects = 0.0;
    for (int i = 0; i < kScenes; ++i) {
      const worlds::GridScene scene =
          stream->task(static_cast<std::uint64_t>(it), static_cast<std::uint64_t>(i)).support;
      const Tensor logits = model.readout_logits(params, observe(scene));
      std::vector<std::int64_t> terrain(scene.terrain.begin(), scene.terrain.end()), cells;
      std::vector<double> occupied;
      std::vector<std::array<std::int64_t, 3>> look;
      for (int c = 0; c < scene.cells(); ++c) {
        occupied.push_back(scene.object[c] >= 0 ? 1.0 : 0.0);
        if (scene.object[c] < 0) continue;
        const worlds::SpriteLook l = worlds::sprite_look(scene.object[c]);
        cells.push_back(c), look.push_back({l.shape, l.colour, l.pattern});
      }
      loss = loss + torch::nn::functional::cross_entropy(logits.narrow(1, 0, terrains), torch::tensor(terrain));
      loss = loss + torch::nn::functional::binary_cross_entropy_with_logits(logits.select(1, terrains),
                                                                            torch::tensor(occupied, torch::kFloat64));
      if (cells.empty()) continue;  // no sprite: nothing to name
      const Tensor on = logits.index_select(0, torch::tensor(cells));
      std::int64_t offset = terrains + 1;
      for (std::size_t a = 0; a < RewardModel::kAttributeWidths.size(); ++a) {
        const std::int64_t width = RewardModel::kAttributeWidths[a];
        std::vector<std::int64_t> label;
        for (const auto& l : look) label.push_back(l[a]);
        const Tensor part = on.narrow(1, offset, width), target = torch::tensor(label);
        loss = loss + torch::nn::functional::cross_entropy(part, target);
        correct += part.argmax(1).eq(target).sum().item<double>();
        offset += width;
      }
      objects += static_cast<double>(RewardModel::kAttributeWidths.size() * cells.size());
    }
    adam.zero_grad();
    loss.backward();
    adam.step();
    accuracy = correct / objects;
    progress.update(it + 1, "attribute accuracy " + std::to_string(accuracy).substr(0, 5));
  }
  progress.finish("attribute accuracy " + std::to_string(accuracy).substr(0, 5) + " (last batch)");
}

// θ, and ρ = log α of the tensors that both adapt, from the prior at `path`.
void start_from(const std::string& path, RewardModel& model, std::vector<Tensor>& log_alphas) {
  LoadedModel prior = load_model(path);
  const std::vector<Tensor>& from = prior.model.parameters();
  std::vector<Tensor>& to = model.parameters();
  const std::string advice = " (give the model the prior's architecture and hidden width)";
  if (from.size() != to.size())
    throw Error(path, "",
                "holds " + std::to_string(from.size()) + " parameter tensors, the model trained has " +
                    std::to_string(to.size()) + advice);
  torch::NoGradGuard no_grad;
  for (std::size_t j = 0; j < to.size(); ++j) {
    if (from[j].sizes() != to[j].sizes())
      throw Error(path, "",
                  "parameter tensor " + std::to_string(j) + " has another shape than the model trained's" + advice);
    to[j].copy_(from[j]);
  }
  for (std::size_t j = 0; j < log_alphas.size(); ++j) {
    if (!log_alphas[j].defined()) continue;
    for (const auto& [name, alpha] : prior.extra) {
      // α = 0 marks a tensor the prior did not adapt: it keeps --inner-lr;
      // per-tensor α here and per-element there: the same.
      if (name != "alpha." + std::to_string(j) || !(alpha > 0).all().item<bool>()) continue;
      if (alpha.numel() != 1 && alpha.sizes() != log_alphas[j].sizes()) continue;
      log_alphas[j].copy_(alpha.to(torch::kFloat64).log().expand_as(log_alphas[j]));
    }
  }
}

bool is_typed(Architecture a) { return a == Architecture::Typed || a == Architecture::TypedPixels; }

// The architecture meta-training builds for scenes like `scene` (whose MDP is `mdp`).
ModelSpec trained_spec(const MetaTrainConfig& config, const std::string& architecture, const worlds::GridScene& scene,
                       const worlds::TabularMdp& mdp) {
  ModelSpec spec;
  spec.architecture = parse_architecture(architecture);
  spec.n_features = static_cast<int>(mdp.features.cols());
  spec.n_terrain = scene.n_terrain_types();
  spec.grid = config.grid;
  spec.hidden = config.hidden;
  return spec;
}

// ρ = log α per adapted tensor, at log(inner_lr): the head (every
// architecture's last weight) or all, never the last bias, a constant shift
// that MaxEnt cannot see (its gradient is 0: a step there only adds
// rounding); typed adapts w, b and u, never a read-out. Undefined for a
// tensor not adapted.
std::vector<Tensor> initial_log_step_sizes(const RewardModel& model, const MetaTrainConfig& config) {
  const Architecture a = model.spec().architecture;
  const std::size_t P = model.parameters().size();
  const std::size_t first = a == Architecture::TypedPixels ? RewardModel::kReadoutTensors : 0;
  std::vector<Tensor> log_alphas(P);
  for (std::size_t j = first; j < P; ++j) {
    if (!is_typed(a) && (j + 1 == P || (config.adapt == AdaptedTensors::Head && j + 2 < P))) continue;
    const auto shape = config.alpha_per_element ? model.parameters()[j].sizes() : torch::IntArrayRef{};
    log_alphas[j] =
        torch::full(shape, std::log(config.inner_lr), torch::kFloat64).set_requires_grad(config.learn_alpha);
  }
  return log_alphas;
}

// The adaptation steps a user of the prior gets by default (the one rule,
// common/test_steps.hpp, on −median validation EVD at the parameters kept;
// more steps than in training often help: later steps push back what the
// first raised), and each candidate's scores. The training count when
// nothing validates (no validation, another rank, pretrain-all).
TestStepChoice choose_steps(MandrilLearner& learner, const MetaTrainConfig& config) {
  if (config.validation_every <= 0 || !distributed::is_root() || config.pretrain_all)
    return {config.inner_steps, nlohmann::json::array()};
  const std::vector<int> candidates = test_step_candidates(config.inner_steps, 50);
  const auto scores = learner.validation_scores(candidates);  // one adaptation path for all counts
  return choose_test_steps(candidates, [&](int k) {
    const auto& v = scores[std::find(candidates.begin(), candidates.end(), k) - candidates.begin()];
    return std::pair{-v.median_evd, nlohmann::json{{"median_evd", v.median_evd}, {"success", v.success}}};
  });
}

}  // namespace

MetaTrainSummary meta_train(const MetaTrainConfig& requested, const std::string& out, bool resume) {
  requested.validate();
  MetaTrainConfig config = requested;
  if (config.threads == 0) config.threads = distributed::cores_per_rank();
  const std::string arch_name =
      config.architecture.empty() ? (config.family == TaskFamily::Sprite ? "cnn" : "mlp") : config.architecture;

  const worlds::MetaTask first = family_task(config, config.seed, 0, 0);
  const worlds::TabularMdp mdp = worlds::grid_mdp(first.support);  // shared by every task of the family
  RewardModel model(trained_spec(config, arch_name, first.support, mdp), config.seed);
  std::vector<Tensor> log_alphas = initial_log_step_sizes(model, config);
  const std::size_t readout = model.spec().architecture == Architecture::TypedPixels ? RewardModel::kReadoutTensors : 0;
  if (!config.init.empty())
    start_from(config.init, model, log_alphas);
  else if (readout > 0)
    pretrain_readout(model, config);
  // typed's u (the last tensor) is the task's own: it starts at 0 in every
  // task, so meta-training does not move it; nor the read-out, fixed.
  std::vector<Tensor> snapshot = model.parameters();
  std::vector<Tensor> trained(snapshot.begin() + static_cast<std::ptrdiff_t>(readout), snapshot.end());
  if (is_typed(model.spec().architecture)) trained.pop_back();
  for (const Tensor& rho : log_alphas)
    if (rho.defined()) {
      snapshot.push_back(rho);
      if (config.learn_alpha) trained.push_back(rho);
    }
  Adam adam(trained, torch::optim::AdamOptions(config.outer_lr));

  // Per task: meta loss / B, support loss / B.
  const MetaLoopOptions options = meta_loop_options(config, "meta-train", out, 2);
  Curves curves;
  MetaLoop loop(options, snapshot, trained, adam, curves.all());
  MandrilLearner learner(config, model, log_alphas, trained, mdp, adam, curves, loop.workers(), out);
  // Rank 0 alone validates: what it decides (the best prior) only it writes.
  if (config.validation_every > 0 && distributed::is_root()) learner.set_validation_tasks();
  loop.restore(resume);
  const MetaLoopResult result = loop.run(learner);
  const TestStepChoice steps = choose_steps(learner, config);

  MetaTrainSummary summary;
  summary.iterations = config.iterations;
  summary.seconds = result.seconds;
  summary.resumed_from = result.first_iteration;
  summary.validation_seconds = learner.validation_seconds();
  summary.irl_seconds = learner.irl_seconds();
  for (std::size_t k = 0; k < curves.val_iteration.size(); ++k)
    if (curves.val_iteration[k] == result.best_iteration)
      summary.validation_evd = curves.val_evd[k], summary.validation_success = curves.val_success[k];
  nlohmann::json meta = config.provenance;
  meta["kind"] = config.pretrain_all ? "pretrain-all" : "prior";
  meta["family"] = to_string(config.family);
  meta["training"] = training_record(options, result, loop.workers(), steps.scores);
  meta["training"]["irl_seconds"] = summary.irl_seconds;  // summed over worker threads, this process's
  meta["training"]["validation_evd"] = summary.validation_evd;
  meta["training"]["validation_success"] = summary.validation_success;
  meta["training"]["validation_curve"] = {{"iteration", curves.val_iteration}, {"median_evd", curves.val_evd}};
  meta["test_steps"] = steps.steps;
  // The step sizes as the prior uses them: α = exp(ρ), 0 for a tensor not adapted.
  std::vector<std::pair<std::string, Tensor>> extra;
  for (std::size_t j = 0; j < log_alphas.size(); ++j)
    extra.emplace_back("alpha." + std::to_string(j),
                       log_alphas[j].defined() ? log_alphas[j].detach().exp() : torch::zeros({}, torch::kFloat64));
  if (distributed::is_root()) save_model(out, model, meta, extra);
  return summary;
}

// ---------------------------------------------------------------------------
// RewardPrior
// ---------------------------------------------------------------------------
struct RewardPrior::Impl {
  RewardModel model;
  std::vector<Tensor> alphas;  // a tensor whose step sizes are all 0 is not adapted
  nlohmann::json metadata;
  int inner_steps = 1;
  InnerLoss inner_loss = InnerLoss::Mean;
  std::string source;  // the model file, for errors
  Tensor covariance;   // the head's Laplace posterior [P × P], undefined when none
};

namespace {

// Throws intent::Error naming the model's file when `scene` is not what the
// model reads: per-cell features of another width, or no sprite picture of
// the size a pixel model was trained on.
void check_observable(const ModelSpec& spec, const worlds::GridScene& scene, const std::string& source) {
  const std::string field = "metadata.model.architecture";
  if (reads_pixels(spec.architecture)) {
    if (scene.family != "sprite")
      throw Error(source, field,
                  "a pixel reward prior (" + to_string(spec.architecture) +
                      ") reads the pictures of sprite worlds; this world is of family '" + scene.family +
                      "' (meta-train a prior on that family)");
    if (spec.grid * spec.cell_px != scene.size * 10)
      throw Error(source, "metadata.model.grid",
                  "the prior reads " + std::to_string(spec.grid) + "x" + std::to_string(spec.grid) +
                      " worlds; this one is " + std::to_string(scene.size) + "x" + std::to_string(scene.size));
    return;
  }
  const int features = scene.n_terrain_types() + scene.n_object_types;
  if (spec.architecture == Architecture::Typed && spec.n_terrain != scene.n_terrain_types())
    throw Error(source, "metadata.model.n_terrain",
                "the prior reads " + std::to_string(spec.n_terrain) + " terrain types; this world has " +
                    std::to_string(scene.n_terrain_types()));
  if (features != spec.n_features)
    throw Error(source, "metadata.model.n_features",
                "the prior reads " + std::to_string(spec.n_features) + " features per cell; this world has " +
                    std::to_string(features));
}

// The tensors of the posterior's block: those in which the reward is linear
// and that a task changes. The head (the last weight and bias) of the deep
// models; every tensor of linear and typed; typed-pixels' w, b and u.
std::vector<std::size_t> posterior_block(const RewardModel& model) {
  const std::size_t n = model.parameters().size();
  const Architecture a = model.spec().architecture;
  if (a == Architecture::Linear || a == Architecture::Typed) {
    std::vector<std::size_t> all(n);
    for (std::size_t j = 0; j < n; ++j) all[j] = j;
    return all;
  }
  if (a == Architecture::TypedPixels) return {n - 3, n - 2, n - 1};  // w, b, u: not the read-out
  return {n - 2, n - 1};
}

std::int64_t head_size(const RewardModel& model) {
  std::int64_t n = 0;
  for (std::size_t j : posterior_block(model)) n += model.parameters()[j].numel();
  return n;
}

// [S × P] the derivative of the reward of `obs` w.r.t. the block at the
// model's parameters: the reward is linear in the block, so column k is the
// reward with the block set to the k-th unit vector (in the block's tensor
// order, each flattened).
Eigen::MatrixXd head_jacobian(const RewardModel& model, const Observation& obs) {
  torch::NoGradGuard no_grad;
  const Architecture a = model.spec().architecture;
  if (is_typed(a)) {  // the features it reads: one forward pass
    const Tensor f = model.typed_features(model.parameters(), obs).contiguous();
    return Eigen::Map<const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>(
        f.data_ptr<double>(), f.size(0), f.size(1));
  }
  std::vector<Tensor> p;
  for (const Tensor& t : model.parameters()) p.push_back(t.detach());
  const std::vector<std::size_t> block = posterior_block(model);
  Eigen::MatrixXd j;
  Eigen::Index column = 0;
  for (std::size_t unit : block)
    for (std::int64_t k = 0; k < p[unit].numel(); ++k, ++column) {
      for (std::size_t b : block) p[b] = torch::zeros_like(model.parameters()[b]);
      p[unit].view(-1)[k] = 1.0;
      const Eigen::VectorXd r = to_eigen(model.forward(p, obs));
      if (j.size() == 0) j.resize(r.size(), head_size(model));
      j.col(column) = r;
    }
  return j;
}

// [P] the direction of the block along which the reward of every scene moves
// by the same constant (J·v = 1): MaxEnt cannot see it, so it has no place in
// the posterior. typed: every terrain weight (each cell's terrain weights sum to 1);
// the others: the last bias.
Eigen::VectorXd shift_direction(const RewardModel& model) {
  Eigen::VectorXd v = Eigen::VectorXd::Zero(head_size(model));
  const Architecture a = model.spec().architecture;
  if (is_typed(a))  // terrain one-hot or probabilities: they sum to 1
    v.head(model.spec().n_terrain).setOnes();
  else
    v[v.size() - 1] = 1.0;
  return v;
}

// [P × (P − 1)] an orthonormal basis of the block's directions orthogonal to `shift`.
Eigen::MatrixXd complement_basis(const Eigen::VectorXd& shift) {
  const Eigen::Index P = shift.size();
  Eigen::MatrixXd a(P, P);
  a.col(0) = shift.normalized();
  a.rightCols(P - 1) = Eigen::MatrixXd::Identity(P, P).leftCols(P - 1);
  const Eigen::HouseholderQR<Eigen::MatrixXd> qr(a);
  return (qr.householderQ() * Eigen::MatrixXd::Identity(P, P)).rightCols(P - 1);
}

}  // namespace

RewardPrior RewardPrior::with_posterior(const worlds::GridScene& scene, const worlds::Demonstrations& demos,
                                        double prior_precision) const {
  check_observable(impl_->model.spec(), scene, impl_->source);
  const worlds::TabularMdp mdp = worlds::grid_mdp(scene);
  const DemoStatistics stats = demo_statistics(mdp, demos, RewardKind::State, "demos");
  const Observation obs = observe(scene);  // rendered once, for the reward and the Jacobian
  Eigen::VectorXd at;                      // the reward at this model's parameters
  {
    torch::NoGradGuard no_grad;
    at = to_eigen(impl_->model.forward(obs));
  }
  // The posterior of the directions the demonstrations can inform: a prior
  // variance along the shift would add the same σ to every cell.
  const Eigen::MatrixXd q = complement_basis(shift_direction(impl_->model));
  const Eigen::MatrixXd jq = head_jacobian(impl_->model, obs) * q;
  if (!(prior_precision >= 0 && std::isfinite(prior_precision)))
    throw Error("", "prior_precision", "expected a number >= 0 (0: the implicit prior of the gradient steps)");
  const Eigen::MatrixXd sigma =
      q *
      (prior_precision > 0
           ? laplace_covariance(mdp, stats, at, jq, prior_precision)
           : laplace_covariance(
                 mdp, stats, at, jq,
                 Eigen::MatrixXd(
                     q.transpose() *
                     (std::max(1, stats.count) * implicit_precision(stats.count, impl_->inner_steps)).asDiagonal() *
                     q))) *
      q.transpose();
  Impl impl = *impl_;
  impl.covariance = torch::from_blob(const_cast<double*>(sigma.data()), {sigma.rows(), sigma.cols()},
                                     torch::kFloat64)
                        .clone();  // symmetric: column-major data is its own row-major transpose
  impl.metadata["posterior"] = {{"block", "head"},
                                {"without", "the constant shift"},
                                {"parameters", sigma.rows()},
                                {"prior_precision", prior_precision},
                                {"demonstrations", demos.trajectories.size()}};
  return RewardPrior(std::make_shared<const Impl>(std::move(impl)));
}

Eigen::VectorXd RewardPrior::implicit_precision(int demonstrations, int steps) const {
  const double scale = inner_scale(impl_->inner_loss, std::max(1, demonstrations));
  Eigen::VectorXd precision(head_size(impl_->model));
  Eigen::Index e = 0;
  for (std::size_t j : posterior_block(impl_->model)) {
    const Tensor& param = impl_->model.parameters()[j];
    const Eigen::VectorXd alpha = to_eigen(impl_->alphas[j].expand_as(param));
    for (Eigen::Index i = 0; i < alpha.size(); ++i, ++e)
      precision[e] = alpha[i] > 0 ? 1.0 / (steps * alpha[i] * scale) : 1e12;  // never adapted: fixed
  }
  return precision;
}

bool RewardPrior::has_posterior() const { return impl_->covariance.defined(); }

Eigen::VectorXd RewardPrior::reward_sd(const worlds::GridScene& scene) const {
  if (!has_posterior())
    throw Error(impl_->source, "posterior",
                "the model holds no posterior; adapt it with a posterior (uncertainty) to compute one");
  check_observable(impl_->model.spec(), scene, impl_->source);
  const Tensor c = impl_->covariance.contiguous();
  const Eigen::Map<const Eigen::MatrixXd> sigma(c.data_ptr<double>(), c.size(0), c.size(1));
  return irl::reward_sd(head_jacobian(impl_->model, observe(scene)), sigma);
}

RewardPrior RewardPrior::load(const std::string& path) {
  LoadedModel loaded = load_model(path);
  const std::size_t n = loaded.model.parameters().size();
  std::vector<Tensor> alphas(n);
  for (std::size_t j = 0; j < n; ++j)
    for (auto& [name, t] : loaded.extra)
      if (name == "alpha." + std::to_string(j)) alphas[j] = t.to(torch::kFloat64);
  for (std::size_t j = 0; j < n; ++j)
    if (!alphas[j].defined() || (alphas[j].numel() != 1 && alphas[j].sizes() != loaded.model.parameters()[j].sizes()))
      throw Error(path, "extra.alpha." + std::to_string(j),
                  "the model's inner step sizes are missing or of the wrong shape");
  const JsonField metadata(loaded.metadata, path, "metadata");
  int inner_steps = 1;
  InnerLoss inner_loss = InnerLoss::Mean;
  if (metadata.has("training")) {
    const JsonField training = metadata.at("training");
    if (training.has("inner_steps")) inner_steps = static_cast<int>(training.at("inner_steps").integer(0, 100));
    for (const char* key : {"test_steps", "adaptation_steps"})  // the second: priors written before the one rule
      if (metadata.has(key)) {
        inner_steps = static_cast<int>(metadata.at(key).integer(0, 1000));
        break;
      }
    if (training.has("inner_loss")) {
      try {
        inner_loss = parse_inner_loss(training.at("inner_loss").string());
      } catch (const Error& e) {
        throw Error(path, "metadata.training.inner_loss", e.message());
      }
    }
  }
  Tensor covariance;
  for (auto& [name, t] : loaded.extra)
    if (name == "posterior.covariance") covariance = t.to(torch::kFloat64);
  const std::int64_t head = head_size(loaded.model);
  if (covariance.defined() && covariance.sizes() != torch::IntArrayRef{head, head})
    throw Error(
        path, "extra.posterior.covariance",
        "expected a " + std::to_string(head) + " x " + std::to_string(head) + " covariance over the model's head");
  return RewardPrior(std::make_shared<const Impl>(
      Impl{loaded.model, alphas, loaded.metadata, inner_steps, inner_loss, path, covariance}));
}

RewardPrior RewardPrior::random(const std::string& architecture, const worlds::GridScene& scene, std::uint64_t seed,
                                double inner_lr, int hidden) {
  ModelSpec spec;
  spec.architecture = parse_architecture(architecture);
  spec.n_features = scene.n_terrain_types() + scene.n_object_types;
  spec.n_terrain = scene.n_terrain_types();
  spec.grid = scene.size;
  spec.hidden = hidden;
  RewardModel model(spec, seed);
  std::vector<Tensor> alphas(model.parameters().size(), torch::full({}, inner_lr, torch::kFloat64));
  nlohmann::json meta{{"kind", "random"}, {"family", scene.family}, {"model", model.describe()}};
  return RewardPrior(std::make_shared<const Impl>(
      Impl{model, alphas, meta, 1, InnerLoss::Mean, "a randomly initialised " + architecture + " model", {}}));
}

RewardPrior RewardPrior::map_adapted(const worlds::GridScene& scene, const worlds::Demonstrations& demos,
                                     int implicit_steps) const {
  const RewardModel& model = impl_->model;
  const Architecture a = model.spec().architecture;
  if (!is_typed(a))
    throw Error(
        impl_->source, "metadata.model.architecture",
        "MAP adaptation needs a reward linear in the tensors it adapts (typed, typed-pixels), not " + to_string(a));
  if (implicit_steps < 1) throw Error("", "implicit_steps", "expected an integer >= 1");
  check_observable(model.spec(), scene, impl_->source);
  worlds::TabularMdp mdp = worlds::grid_mdp(scene);
  mdp.features = head_jacobian(model, observe(scene));  // r = J·φ over the block, exactly
  const std::vector<std::size_t> block = posterior_block(model);
  Eigen::VectorXd theta(mdp.features.cols());
  Eigen::Index k = 0;
  for (std::size_t j : block) {
    const Eigen::VectorXd values = to_eigen(model.parameters()[j]);
    theta.segment(k, values.size()) = values, k += values.size();
  }
  const Eigen::VectorXd precision = implicit_precision(static_cast<int>(demos.trajectories.size()), implicit_steps);
  IrlOptions options;
  options.model = RewardModelKind::Linear;
  options.max_iterations = 1000;
  options.prior_mean = theta;
  options.prior_precision = precision;
  const Eigen::VectorXd phi = maxent_irl(mdp, demos, options, "demos").parameters;
  std::vector<Tensor> params;
  for (const Tensor& p : model.parameters()) params.push_back(p.detach().clone());
  k = 0;
  for (std::size_t j : block) {
    auto flat = params[j].view(-1);
    for (std::int64_t e = 0; e < flat.numel(); ++e, ++k) flat[e] = phi[k];
    params[j].set_requires_grad(true);
  }
  nlohmann::json meta = impl_->metadata;
  meta["kind"] = "adapted";
  meta["adaptation"] = {
      {"method", "map"}, {"implicit_steps", implicit_steps}, {"demonstrations", demos.trajectories.size()}};
  return RewardPrior(std::make_shared<const Impl>(Impl{RewardModel(model.spec(), params),
                                                       impl_->alphas,
                                                       meta,
                                                       impl_->inner_steps,
                                                       impl_->inner_loss,
                                                       impl_->source,
                                                       {}}));
}

Eigen::VectorXd RewardPrior::reward(const worlds::GridScene& scene) const {
  check_observable(impl_->model.spec(), scene, impl_->source);
  torch::NoGradGuard no_grad;  // non-finite values (a diverged adaptation) are returned as they are
  const Tensor r = impl_->model.forward(observe(scene));
  if (r.numel() != scene.cells())
    throw Error("", "model",
                "the model gives " + std::to_string(r.numel()) + " rewards, the scene has " +
                    std::to_string(scene.cells()) + " cells");
  return to_eigen(r);
}

RewardPrior RewardPrior::adapted(const worlds::GridScene& scene, const worlds::Demonstrations& demos,
                                 const Adaptation& adaptation) const {
  const int steps = adaptation.steps >= 0 ? adaptation.steps : impl_->inner_steps;
  return adaptation_path(scene, demos, adaptation, {steps}).front();
}

std::vector<RewardPrior> RewardPrior::adaptation_path(const worlds::GridScene& scene,
                                                      const worlds::Demonstrations& demos, const Adaptation& adaptation,
                                                      const std::vector<int>& at_steps) const {
  if (at_steps.empty()) throw Error("", "at_steps", "expected at least one step count");
  for (std::size_t n = 0; n < at_steps.size(); ++n)
    if (at_steps[n] < 0 || (n > 0 && at_steps[n] < at_steps[n - 1]) ||
        (adaptation.steps >= 0 && at_steps[n] > adaptation.steps))
      throw Error("", "at_steps", "expected ascending step counts >= 0 (and within the adaptation's steps)");
  if (adaptation.adam && !(adaptation.lr > 0)) throw Error("", "lr", "Adam adaptation needs a step size > 0");
  if (!(adaptation.proximal >= 0)) throw Error("", "proximal", "expected a number >= 0");
  check_observable(impl_->model.spec(), scene, impl_->source);
  const worlds::TabularMdp mdp = worlds::grid_mdp(scene);
  const Observation obs = observe(scene);
  std::vector<MaxEntSlot> slots;
  slots.emplace_back(mdp, 1);
  const DemoStatistics stats = demo_statistics(mdp, demos, RewardKind::State, "demos");
  slots[0].set_demos({stats});
  const double scale = inner_scale(impl_->inner_loss, stats.count);

  const std::vector<Tensor>& theta = impl_->model.parameters();
  std::vector<Tensor> alphas;  // the prior's own: undefined for the tensors it does not adapt
  for (const Tensor& a : impl_->alphas)
    alphas.push_back(adaptation.lr > 0             ? torch::full({}, adaptation.lr, torch::kFloat64)
                     : (a != 0).any().item<bool>() ? a
                                                   : Tensor());
  std::vector<Tensor> phi;
  for (const Tensor& t : theta) phi.push_back(t.detach().clone().set_requires_grad(true));
  std::optional<Adam> adam;
  if (adaptation.adam) adam.emplace(phi, torch::optim::AdamOptions(adaptation.lr));

  auto snapshot = [&](int done) {
    std::vector<Tensor> params;
    for (const Tensor& p : phi) params.push_back(p.detach().clone().set_requires_grad(true));
    nlohmann::json meta = impl_->metadata;
    meta["kind"] = "adapted";
    meta["adaptation"] = {{"steps", done},
                          {"demonstrations", demos.trajectories.size()},
                          {"lr", adaptation.lr},
                          {"optimizer", adaptation.adam ? "adam" : "gradient"},
                          {"proximal", adaptation.proximal}};
    return RewardPrior(std::make_shared<const Impl>(Impl{RewardModel(impl_->model.spec(), params),
                                                         impl_->alphas,
                                                         meta,
                                                         impl_->inner_steps,
                                                         impl_->inner_loss,
                                                         impl_->source,
                                                         {}}));  // a posterior is of the model it was computed at
  };
  std::vector<RewardPrior> path;
  std::size_t next = 0;
  bool diverged = false;
  for (int done = 0; next < at_steps.size(); ++done) {
    while (next < at_steps.size() && at_steps[next] == done) path.push_back(snapshot(done)), ++next;
    if (next == at_steps.size()) break;
    // A diverged model (non-finite parameters or rewards) is kept as it is.
    for (const Tensor& p : phi) diverged = diverged || !torch::isfinite(p).all().item<bool>();
    if (diverged) continue;
    const Tensor rewards = impl_->model.forward(phi, obs);
    diverged = !torch::isfinite(rewards).all().item<bool>();
    if (diverged) continue;
    Tensor loss = maxent_loss(rewards.unsqueeze(0), slots[0]).sum() * scale;
    if (adaptation.proximal > 0)
      for (std::size_t j = 0; j < phi.size(); ++j)
        loss = loss + 0.5 * adaptation.proximal * (phi[j] - theta[j].detach()).pow(2).sum();
    if (adam) {
      adam->zero_grad();
      loss.backward();
      adam->step();
      continue;
    }
    std::vector<Tensor> wrt;
    for (std::size_t j = 0; j < phi.size(); ++j)
      if (alphas[j].defined()) wrt.push_back(phi[j]);
    const auto grads = torch::autograd::grad({loss}, wrt);
    for (std::size_t j = 0, n = 0; j < phi.size(); ++j)
      if (alphas[j].defined()) phi[j] = (phi[j] - alphas[j] * grads[n++]).detach().set_requires_grad(true);
  }
  return path;
}

void RewardPrior::save(const std::string& path, const nlohmann::json& info) const {
  nlohmann::json meta = impl_->metadata;
  if (!info.is_null()) meta.update(info);
  std::vector<std::pair<std::string, Tensor>> extra;
  for (std::size_t j = 0; j < impl_->alphas.size(); ++j)
    extra.emplace_back("alpha." + std::to_string(j), impl_->alphas[j]);
  if (impl_->covariance.defined()) extra.emplace_back("posterior.covariance", impl_->covariance);
  save_model(path, impl_->model, meta, extra);
}

const nlohmann::json& RewardPrior::metadata() const { return impl_->metadata; }
int RewardPrior::inner_steps() const { return impl_->inner_steps; }

}  // namespace intent::irl::mandril
