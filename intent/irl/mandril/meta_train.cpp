// MandRIL meta-training (DESIGN §4): the task streams and the configuration, and the
// learner that meta_train runs; the prior it writes is RewardPrior's (reward_prior.cpp).
#include "intent/irl/mandril/mandril.hpp"

#include <algorithm>
#include <array>
#include <chrono>
#include <deque>

#include <torch/torch.h>

#include "intent/common/atomic_file.hpp"
#include "intent/common/distributed.hpp"
#include "intent/common/enum_names.hpp"
#include "intent/common/error.hpp"
#include "intent/common/option_checks.hpp"
#include "intent/common/progress.hpp"
#include "intent/common/statistics.hpp"
#include "intent/common/test_steps.hpp"
#include "intent/common/torch/meta_loop.hpp"
#include "intent/irl/experts.hpp"
#include "intent/irl/hard_bellman.hpp"
#include "intent/irl/mandril/adaptation.hpp"
#include "intent/irl/mandril/maxent_bridge.hpp"
#include "intent/irl/mandril/reward_model.hpp"
#include "intent/irl/mandril/training_tasks.hpp"
#include "intent/irl/metrics.hpp"
#include "intent/worlds/grid_tasks.hpp"
#include "intent/worlds/plot.hpp"
#include "intent/worlds/png.hpp"
#include "intent/worlds/sprite_tasks.hpp"
#include "intent/worlds/sprites.hpp"

namespace intent::irl::mandril {

using torch::Tensor;
using torch::optim::Adam;

// ---------------------------------------------------------------------------
// Tasks and their data
// ---------------------------------------------------------------------------
namespace {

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
  for (int step = 0; step < steps; ++step) {
    const Tensor loss = maxent_loss(model.forward(phi, obs).unsqueeze(0), slots[step]).sum();
    if (step == 0 && first_loss) *first_loss = loss.detach();
    adaptation_step(phi, alphas, loss * scale, create_graph ? StepGraph::SecondOrder : StepGraph::FirstOrder);
  }
  return phi;
}

}  // namespace

// ---------------------------------------------------------------------------
// Configuration
// ---------------------------------------------------------------------------
namespace {

constexpr std::array<EnumName<TaskFamily>, 3> kTaskFamilyNames{
    {{TaskFamily::Sprite, "sprite"}, {TaskFamily::Grid, "grid"}, {TaskFamily::Mdp, "mdp"}}};
constexpr std::array<EnumName<QueryLoss>, 3> kQueryLossNames{
    {{QueryLoss::Demos, "demos"}, {QueryLoss::Expected, "expected"}, {QueryLoss::Return, "return"}}};
constexpr std::array<EnumName<AdaptedTensors>, 2> kAdaptedTensorsNames{
    {{AdaptedTensors::All, "all"}, {AdaptedTensors::Head, "head"}}};
constexpr std::array<EnumName<InnerLoss>, 2> kInnerLossNames{{{InnerLoss::Mean, "mean"}, {InnerLoss::Sum, "sum"}}};
constexpr std::array<EnumName<OuterGradient>, 2> kOuterGradientNames{
    {{OuterGradient::Maml, "maml"}, {OuterGradient::Implicit, "implicit"}}};

}  // namespace

std::string to_string(TaskFamily family) { return name_of(kTaskFamilyNames, family); }

TaskFamily parse_task_family(const std::string& name, const std::string& field) {
  return value_of(kTaskFamilyNames, name, field);
}

std::unique_ptr<worlds::MetaTaskStream> task_stream(TaskFamily family, std::uint64_t seed, worlds::TaskSplit split,
                                                    int size, worlds::ObjectCounts counts, double slip) {
  if (family == TaskFamily::Mdp) throw Error("", "family", "MDP tasks come from a task set (task_set), not a stream");
  if (family == TaskFamily::Sprite) {
    worlds::SpriteWorldConfig config;
    config.size = size;
    config.counts = counts;
    config.slip = slip;
    return std::make_unique<worlds::SpriteTaskStream>(seed, split, config);
  }
  worlds::GridWorldConfig config;
  config.size = size;
  config.counts = counts;
  config.slip = slip;
  return std::make_unique<worlds::GridTaskStream>(seed, split, config);
}

std::uint64_t validation_stream_seed(std::uint64_t seed) { return seed ^ 0x7a11da7e5eedULL; }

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

std::string to_string(OuterGradient outer) { return name_of(kOuterGradientNames, outer); }

OuterGradient parse_outer_gradient(const std::string& name, const std::string& field) {
  return value_of(kOuterGradientNames, name, field);
}

void MetaTrainConfig::validate() const {
  require_known(to_string(family), "family");
  require_known(to_string(adapt), "adapt");
  require_known(to_string(inner_loss), "inner_loss");
  require_known(to_string(query), "query");
  require_known(worlds::to_string(counts), "counts");
  if (!architecture.empty() && reads_pixels(parse_architecture(architecture)) && family == TaskFamily::Grid)
    throw Error("", "architecture", "grid worlds have no pixels; use mlp, typed or linear");
  if (family == TaskFamily::Mdp && !architecture.empty() && architecture != "mlp" && architecture != "linear" &&
      architecture != "typed")
    throw Error("", "architecture",
                "an MDP's states have features, not pictures: use mlp, linear, or typed (object-type columns named "
                "\"object:...\")");
  if (family == TaskFamily::Mdp && task_set.empty())
    throw Error("", "family", "MDP tasks come from a task set (task_set)");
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
  require_known(to_string(outer), "outer");
  if (demonstrators.empty()) throw Error("", "demonstrators", "expected at least one demonstrator");
  for (const Demonstrator& d : demonstrators) {
    require_known(to_string(d.kind), "demonstrators");
    require_finite(d.rationality, "demonstrators");
    require_positive(d.rationality, "demonstrators");
  }
  if (slips.empty()) throw Error("", "slips", "expected at least one slip");
  if (!task_set.empty() && slips != std::vector<double>{0.0})
    throw Error("", "slips", "a task set's worlds carry their own slip");
  for (double slip : slips) require_number_in_range(slip, 0.0, 0.99, "slips");
  if (outer == OuterGradient::Maml && slips != std::vector<double>{0.0})
    throw Error("", "slips", "MAML's solver slots share one world's dynamics; slipping worlds need outer implicit");
  if (query == QueryLoss::Return && outer != OuterGradient::Implicit)
    throw Error("", "query", "the return query differentiates through a MAP: it needs outer implicit");
  if (outer == OuterGradient::Implicit) {
    if (!typed) throw Error("", "outer", "implicit meta-gradients need a typed or typed-pixels architecture");
    if (architecture == "typed-pixels" && init.empty())
      throw Error("", "init", "implicit meta-training of typed-pixels keeps its read-out: give a prior to start from");
  }
  validate_shared(20);
  for (const auto& [value, field] : {std::pair{validation_shots, "validation_shots"}, {query_demos, "query_demos"}})
    require_at_least(value, 1, field);
  require_finite(inner_lr, "inner_lr");
  require_positive(inner_lr, "inner_lr");
  if (family != TaskFamily::Mdp) require_in_range(grid, 3, 64, "grid");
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
  // Only where they differ from the defaults: a MAML run's record (and checkpoint) stays as it was.
  if (outer != OuterGradient::Maml) j["outer"] = to_string(outer);
  if (demonstrators.size() != 1 || demonstrators[0].kind != ExpertKind::Optimal) {
    j["demonstrators"] = nlohmann::json::array();
    for (const Demonstrator& d : demonstrators) j["demonstrators"].push_back(irl::to_string(d));
  }
  if (slips != std::vector<double>{0.0}) j["slips"] = slips;
  if (!task_set.empty()) j["task_set"] = task_set;
  return j;
}

// ---------------------------------------------------------------------------
// Meta-training
// ---------------------------------------------------------------------------
namespace {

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
  MandrilLearner(const MetaTrainConfig& config, const TrainingTasks& tasks, const RewardModel& model,
                 std::vector<Tensor> log_alphas, std::vector<Tensor> trained, const worlds::TabularMdp& mdp, Adam& adam,
                 Curves& curves, int workers, std::string out)
      : config_(config),
        tasks_(tasks),
        model_(model),
        log_alphas_(std::move(log_alphas)),
        trained_(std::move(trained)),
        adam_(adam),
        curves_(curves),
        out_(std::move(out)) {
    for (int w = 0; w < workers; ++w) workers_.emplace_back(mdp, config.inner_steps, SolverOptions{});
    validation_slots_.emplace_back(mdp, 1);
  }

  // Validation: fixed tasks (TrainingTasks::validation), K = validation_shots in A, scored in B.
  void set_validation_tasks() {
    for (int i = 0; i < tasks_.validation_count(); ++i) {
      Rng rng = Rng(validation_stream_seed(config_.seed)).split(1u << 20).split(i);
      validation_.push_back(task_data(tasks_.validation(i), config_.validation_shots, 0, rng));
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
    const std::vector<Demonstrator>& who = config_.demonstrators;
    const Demonstrator& demonstrator =
        who[who.size() == 1 ? 0 : Rng(config_.seed).split(t).split(i).split(10).below(who.size())];
    const TaskData task = task_data(tasks_.train(t, i), k,
                                    config_.query == QueryLoss::Expected ? -1 : config_.query_demos, rng, demonstrator);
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

  void record(int done, const std::vector<double>& sums) override { curves_.record(done, sums); }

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
      const worlds::TabularMdp& b = task.query_mdp;
      bool diverged = false;
      for (std::size_t n = 0, done = 0; n < steps.size(); ++n) {
        // Without a graph to keep, one slot serves every step. A step that made the rewards non-finite
        // ends the adaptation, which is scored as the uninformed zero reward (as evaluation scores it).
        for (; !diverged && static_cast<int>(done) < steps[n]; ++done) {
          phi = adapt(model_, phi, alphas, task.support_obs, validation_slots_, 1, false,
                      inner_scale(config_.inner_loss, config_.validation_shots));
          diverged = !torch::isfinite(model_.forward(phi, task.support_obs)).all().item<bool>();
        }
        Eigen::VectorXd r = to_eigen(model_.forward(phi, task.query_obs));
        if (diverged || !r.allFinite()) r.setZero();
        evd[n].push_back(expected_value_difference(b, b.reward, r));
        if (task.has_worlds)
          success[n] +=
              success_rate(b, r, worlds::goal_cells(task.query_scene), worlds::obstacle_cells(task.query_scene));
      }
    }
    std::vector<ValidationScore> out;
    // MDPs have no goal cells: success is -1, "none", as without validation.
    const bool worlds = validation_.front().has_worlds;
    for (std::size_t n = 0; n < steps.size(); ++n)
      out.push_back({quantile(evd[n], 0.5), worlds ? success[n] / static_cast<double>(validation_.size()) : -1.0});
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
  const TrainingTasks& tasks_;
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
void pretrain_readout(RewardModel& model, const TrainingTasks& tasks) {
  constexpr int kIterations = 600, kScenes = 4;
  std::vector<Tensor> params = model.parameters();
  std::vector<Tensor> readout(params.begin(), params.begin() + RewardModel::kReadoutTensors);
  Adam adam(readout, torch::optim::AdamOptions(3e-3));
  const std::int64_t terrains = model.spec().n_terrain;
  Progress progress("read-out", kIterations, "it");
  double accuracy = 0.0;
  for (int it = 0; it < kIterations; ++it) {
    Tensor loss = torch::zeros({}, torch::kFloat64);
    double correct = 0.0, objects = 0.0;
    for (int i = 0; i < kScenes; ++i) {
      const worlds::GridScene scene = tasks.readout_scene(it, i, kScenes);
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

// The architecture meta-training builds for tasks like `task` (whose A's MDP is `mdp`).
ModelSpec trained_spec(const MetaTrainConfig& config, const std::string& architecture, const worlds::MetaTask& task,
                       const worlds::TabularMdp& mdp) {
  ModelSpec spec;
  spec.architecture = parse_architecture(architecture);
  spec.n_features = static_cast<int>(mdp.features.cols());
  spec.n_terrain = task.support_mdp ? 0 : task.support.n_terrain_types();
  if (task.support_mdp && spec.architecture == Architecture::Typed) {
    spec.n_terrain = typed_terrain_columns(mdp.feature_names, "task set");
    if (spec.n_terrain < 0)
      throw Error("", "architecture",
                  "a typed prior reads an MDP's object-type columns, named \"object:...\"; these MDPs have none");
  }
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
  const TrainingTasks tasks(config, adopt_task_set(config));
  config.validate();  // again: the family a task set decides must fit the architecture
  if (tasks.validation_count() == 0 && config.validation_every > 0) {
    std::fprintf(stderr, "meta-train: the task set has no validation task: the prior written is the last\n");
    config.validation_every = 0;
  }
  if (config.threads == 0) config.threads = distributed::cores_per_rank();
  const std::string arch_name =
      config.architecture.empty() ? (config.family == TaskFamily::Sprite ? "cnn" : "mlp") : config.architecture;

  const worlds::MetaTask first = tasks.train(0, 0);
  const worlds::TabularMdp mdp = worlds::support_mdp(first);  // its dynamics shared by every task (MAML)
  RewardModel model(trained_spec(config, arch_name, first, mdp), config.seed);
  std::vector<Tensor> log_alphas = initial_log_step_sizes(model, config);
  const std::size_t readout = model.spec().architecture == Architecture::TypedPixels ? RewardModel::kReadoutTensors : 0;
  if (!config.init.empty())
    start_from(config.init, model, log_alphas);
  else if (readout > 0)
    pretrain_readout(model, tasks);
  if (config.outer == OuterGradient::Implicit)
    return implicit_meta_train(config, tasks, model, log_alphas, out, resume);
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
  MandrilLearner learner(config, tasks, model, log_alphas, trained, mdp, adam, curves, loop.workers(), out);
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
  if (distributed::is_root()) save_model(out, model, meta, step_size_extras(log_alphas));
  return summary;
}

}  // namespace intent::irl::mandril
