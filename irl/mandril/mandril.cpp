#include "irl/mandril/mandril.hpp"

#include <chrono>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <torch/torch.h>

#include "common/atomic_file.hpp"
#include "common/error.hpp"
#include "common/distributed.hpp"
#include "common/json_reader.hpp"
#include "common/torch/data_parallel.hpp"
#include "common/option_checks.hpp"
#include "common/progress.hpp"
#include "irl/experts.hpp"
#include "irl/hard_bellman.hpp"
#include "irl/mandril/maxent_bridge.hpp"
#include "irl/mandril/reward_model.hpp"
#include "irl/metrics.hpp"
#include "worlds/plot.hpp"
#include "worlds/png.hpp"
#include "worlds/sprite_tasks.hpp"

namespace intent::irl::mandril {

using torch::Tensor;

// ---------------------------------------------------------------------------
// Tasks and their data
// ---------------------------------------------------------------------------
namespace {

// Task i of batch t of a family's meta-training stream.
worlds::MetaTask family_task(const MetaTrainConfig& c, std::uint64_t stream_seed, std::uint64_t t, std::uint64_t i) {
  if (c.family == "sprite") {
    worlds::SpriteWorldConfig config;
    config.size = c.grid;
    return worlds::SpriteTaskStream(stream_seed, worlds::SpriteSplit::Train, config).task(t, i);
  }
  Rng rng = Rng(stream_seed).split(t).split(i);
  worlds::GridWorldConfig config;
  config.size = c.grid;
  config.seed = rng.next_u64();
  worlds::MetaTask task;
  task.support = worlds::generate_grid_world(config);
  task.query = worlds::rearrange(task.support, rng.next_u64());
  return task;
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
  d.support_demos = demo_statistics(a, sample_demonstrations(a, a.reward, ExpertKind::Optimal, support_k, worlds::start_cells(task.support), rng));
  if (query_k > 0)
    d.query_demos = demo_statistics(b, sample_demonstrations(b, b.reward, ExpertKind::Optimal, query_k, worlds::start_cells(task.query), rng));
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

// φ = θ - α ∇L after `steps` steps on the support demonstrations of each task
// (one batched solve per step). With create_graph the steps stay differentiable
// (second-order MAML); otherwise φ is detached from the inner gradients.
// `first_losses`, when given, receives the tasks' losses before the first step [B].
std::vector<std::vector<Tensor>> adapt_batch(const RewardModel& model, const std::vector<Tensor>& theta,
                                             const std::vector<Tensor>& alphas, const std::vector<const Observation*>& obs,
                                             std::vector<MaxEntSlot>& slots, int steps, bool create_graph,
                                             Tensor* first_losses = nullptr) {
  const std::size_t B = obs.size(), P = theta.size();
  std::vector<std::vector<Tensor>> phi(B);
  for (auto& p : phi)
    for (const Tensor& t : theta) p.push_back(t.clone());  // distinct nodes: per-task gradients
  for (int step = 0; step < steps; ++step) {
    std::vector<Tensor> rewards;
    for (std::size_t i = 0; i < B; ++i) rewards.push_back(model.forward(phi[i], *obs[i]));
    const Tensor losses = maxent_loss(torch::stack(rewards), slots[step]);
    if (step == 0 && first_losses) *first_losses = losses.detach();
    std::vector<Tensor> flat;
    for (const auto& p : phi) flat.insert(flat.end(), p.begin(), p.end());
    const auto grads = torch::autograd::grad({losses.sum()}, flat, {}, true, create_graph);
    for (std::size_t i = 0; i < B; ++i)
      for (std::size_t j = 0; j < P; ++j) {
        const Tensor g = create_graph ? grads[i * P + j] : grads[i * P + j].detach();
        phi[i][j] = phi[i][j] - alphas[j] * g;
      }
  }
  return phi;
}

}  // namespace

// ---------------------------------------------------------------------------
// Configuration
// ---------------------------------------------------------------------------
void MetaTrainConfig::validate() const {
  if (family != "sprite" && family != "grid") throw Error("", "--family", "expected sprite or grid, got " + family);
  if (!architecture.empty()) parse_architecture(architecture);
  if (family == "grid" && architecture == "cnn") throw Error("", "--model", "grid worlds have no pixels; use mlp or linear");
  for (const auto& [value, option] : {std::pair{iterations, "--iterations"}, {meta_batch, "--meta-batch"},
                                      {support_demos, "--support-demos"}, {query_demos, "--query-demos"},
                                      {hidden, "--hidden"}, {threads, "--threads"}})
    require_at_least(value, 1, option);
  require_in_range(inner_steps, 1, 20, "--inner-steps");
  require_in_range(order, 1, 2, "--order");
  require_positive(inner_lr, "--inner-lr");
  require_positive(outer_lr, "--outer-lr");
  require_in_range(grid, 3, 64, "--size");
  if (query != "demos" && query != "expected") throw Error("", "--query", "expected demos or expected, got " + query);
}

nlohmann::json MetaTrainConfig::to_json() const {
  return {{"family", family},           {"architecture", architecture}, {"iterations", iterations},
          {"meta_batch", meta_batch},   {"inner_steps", inner_steps},   {"inner_lr", inner_lr},
          {"learn_alpha", learn_alpha}, {"order", order},               {"outer_lr", outer_lr},
          {"clip", clip},               {"support_demos", support_demos}, {"query_demos", query_demos}, {"query", query},
          {"grid", grid},               {"hidden", hidden},             {"seed", seed},
          {"validation_every", validation_every}, {"validation_tasks", validation_tasks},
          {"pretrain_all", pretrain_all}, {"cosine_decay", cosine_decay}};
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
  std::ostringstream csv;
  csv << "iteration,meta_loss,support_loss_before,validation_evd,validation_success\n";
  std::size_t v = 0;
  for (std::size_t i = 0; i < c.iteration.size(); ++i) {
    csv << c.iteration[i] << "," << c.meta_loss[i] << "," << c.support_loss[i];
    if (v < c.val_iteration.size() && c.val_iteration[v] == c.iteration[i])
      csv << "," << c.val_evd[v] << "," << c.val_success[v], ++v;
    else
      csv << ",,";
    csv << "\n";
  }
  write_file_atomic(out + ".curves.csv", csv.str());
  const cv::Mat loss = worlds::line_chart({{"query loss after adaptation", c.iteration, worlds::moving_average(c.meta_loss), {}, {}},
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

}  // namespace

MetaTrainSummary meta_train(const MetaTrainConfig& config, const std::string& out, bool resume) {
  config.validate();
  torch::set_num_threads(1);  // determinism; the 2 cores go to the solver threads and the batch
  const std::string arch_name = config.architecture.empty() ? (config.family == "sprite" ? "cnn" : "mlp") : config.architecture;
  const int B = config.meta_batch;
  // Data parallel: this rank computes tasks [first_task, last_task) of every
  // meta-batch; the tasks themselves do not depend on the number of ranks.
  if (distributed::size() > B)
    throw Error("", "--meta-batch", "expected at least one task per rank: " + std::to_string(B) + " tasks, " +
                                        std::to_string(distributed::size()) + " ranks");
  const auto [first_task, last_task] = distributed::slice(B);
  const int local = last_task - first_task;

  const worlds::MetaTask first = family_task(config, config.seed, 0, 0);
  const worlds::TabularMdp mdp = worlds::grid_mdp(first.support);  // shared by every task of the family
  ModelSpec spec;
  spec.architecture = parse_architecture(arch_name);
  spec.n_features = static_cast<int>(mdp.features.cols());
  spec.grid = config.grid;
  spec.hidden = config.hidden;
  RewardModel model(spec, config.seed);
  std::vector<Tensor> alphas;
  for (std::size_t j = 0; j < model.parameters().size(); ++j)
    alphas.push_back(torch::full({}, config.inner_lr, torch::kFloat64).set_requires_grad(config.learn_alpha));
  std::vector<Tensor> trained = model.parameters();
  if (config.learn_alpha) trained.insert(trained.end(), alphas.begin(), alphas.end());
  torch::optim::Adam adam(trained, torch::optim::AdamOptions(config.outer_lr));

  SolverOptions solver_options;
  solver_options.threads = config.threads;
  std::vector<MaxEntSlot> support_slots;
  for (int k = 0; k < config.inner_steps; ++k) support_slots.emplace_back(mdp, 1, solver_options);
  MaxEntSlot query_slot(mdp, 1, solver_options);

  // Validation: fixed tasks from a stream of their own, K = support_demos in A, scored in B.
  std::vector<TaskData> validation;
  const std::uint64_t validation_seed = config.seed ^ 0x7a11da7e5eedULL;
  // Rank 0 alone validates: what it decides (the best prior) only it writes.
  const int validation_count = config.validation_every > 0 && distributed::is_root() ? config.validation_tasks : 0;
  for (int i = 0; i < validation_count; ++i) {
    Rng rng = Rng(validation_seed).split(1u << 20).split(i);
    validation.push_back(task_data(family_task(config, validation_seed, 0, i), config.support_demos, 0, rng));
  }
  std::vector<MaxEntSlot> validation_slots;
  for (int k = 0; k < config.inner_steps; ++k) validation_slots.emplace_back(mdp, 1, solver_options);

  Curves curves;
  const nlohmann::json config_json = config.to_json();
  TrainingState state{model.parameters(), trained, &adam, curves.all()};
  state.tensors.insert(state.tensors.end(), alphas.begin(), alphas.end());
  TrainingRun run(out + ".ckpt", config_json, state);
  run.restore(resume, "meta-train");
  const int start = run.start();
  auto save_checkpoint = [&](int iteration) {
    if (!distributed::is_root()) return;
    run.save(iteration);
    write_curves(out, curves);
  };
  // One block per task: its meta-gradient, meta loss / B and support loss / B.
  GradientBlocks blocks(trained, 2);
  double validation_seconds = 0.0;
  // The prior written is the one with the lowest validation EVD so far
  // (early stopping on validation tasks): meta-training is not monotone.
  double best_evd = INFINITY;
  int best_iteration = 0;
  std::vector<Tensor> best_theta, best_alphas;
  auto validate = [&](int iteration) {
    const auto t0 = std::chrono::steady_clock::now();
    double evd = 0.0, success = 0.0;
    for (const TaskData& task : validation) {
      for (auto& s : validation_slots) s.set_demos({task.support_demos});
      const auto phi = adapt_batch(model, model.parameters(), alphas, {&task.support_obs}, validation_slots,
                                   config.inner_steps, false);
      const worlds::TabularMdp b = worlds::grid_mdp(task.query_scene);
      const Eigen::VectorXd r = to_eigen(model.forward(phi[0], task.query_obs));
      evd += expected_value_difference(b, b.reward, r);
      success += success_rate(b, r, worlds::goal_cells(task.query_scene), worlds::obstacle_cells(task.query_scene));
    }
    curves.val_iteration.push_back(iteration);
    curves.val_evd.push_back(evd / validation.size());
    curves.val_success.push_back(success / validation.size());
    if (curves.val_evd.back() < best_evd) {
      best_evd = curves.val_evd.back();
      best_iteration = iteration;
      best_theta.clear(), best_alphas.clear();
      for (const Tensor& p : model.parameters()) best_theta.push_back(p.detach().clone());
      for (const Tensor& a : alphas) best_alphas.push_back(a.detach().clone());
    }
    validation_seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  };

  Progress progress("meta-train", config.iterations, "it", 10.0, start);
  for (int t = start; t < config.iterations; ++t) {
    if (config.cosine_decay) {
      const double lr = config.outer_lr * (0.1 + 0.45 * (1.0 + std::cos(M_PI * t / config.iterations)));
      for (auto& group : adam.param_groups()) static_cast<torch::optim::AdamOptions&>(group.options()).lr(lr);
    }
    std::vector<TaskData> batch;
    std::vector<DemoStatistics> support, query;
    for (int i = first_task; i < last_task; ++i) {
      Rng rng = Rng(config.seed).split(t).split(i).split(7);
      batch.push_back(task_data(family_task(config, config.seed, t, i), config.support_demos,
                                config.query == "expected" ? -1 : config.query_demos, rng));
      support.push_back(batch.back().support_demos);
      query.push_back(batch.back().query_demos);
    }

    // Task by task, each with solves of its own (batch width 1): a task's
    // meta-gradient is then computed the same way whichever tasks share its
    // rank, and the blocks are summed in task order, so that the step is the
    // same, bit for bit, for any number of ranks. (Batching the tasks' solves
    // measured within 10% of this; a lane's rounding depends on the width.)
    adam.zero_grad();
    for (int i = 0; i < local; ++i) {
      for (auto& s : support_slots) s.set_demos({support[i]});
      query_slot.set_demos({query[i]});
      Tensor support_loss, meta_loss;
      if (config.pretrain_all) {
        support_loss = maxent_loss(model.forward(batch[i].support_obs).unsqueeze(0), support_slots[0]).sum();
        meta_loss = maxent_loss(model.forward(batch[i].query_obs).unsqueeze(0), query_slot).sum();
        (0.5 * (support_loss + meta_loss) / B).backward();
      } else {
        const auto phi = adapt_batch(model, model.parameters(), alphas, {&batch[i].support_obs}, support_slots,
                                     config.inner_steps, config.order == 2, &support_loss);
        meta_loss = maxent_loss(model.forward(phi[0], batch[i].query_obs).unsqueeze(0), query_slot).sum();
        (meta_loss / B).backward();
      }
      blocks.add(trained, {meta_loss.item<double>() / B, support_loss.sum().item<double>() / B});
    }
    const std::vector<double> losses = blocks.reduce();
    if (config.clip > 0) torch::nn::utils::clip_grad_norm_(trained, config.clip);
    adam.step();
    if (config.learn_alpha) {
      torch::NoGradGuard no_grad;
      for (Tensor& a : alphas) a.clamp_min_(0.0);  // a negative step size would ascend the loss
    }

    curves.iteration.push_back(t + 1);
    curves.meta_loss.push_back(losses[0]);
    curves.support_loss.push_back(losses[1]);
    const bool last = t + 1 == config.iterations;
    if (config.validation_every > 0 && ((t + 1) % config.validation_every == 0 || last)) validate(t + 1);
    char status[128];
    std::snprintf(status, sizeof status, "loss %.3f%s", curves.meta_loss.back(),
                  curves.val_evd.empty() ? "" : (" val-EVD " + std::to_string(curves.val_evd.back()).substr(0, 6)).c_str());
    progress.update(t + 1, status);
    if (run.checkpoint_due(config.checkpoint_every_s, last)) save_checkpoint(t + 1);
  }
  progress.finish();
  // Once more, for a run resumed from its final checkpoint (no iteration
  // left to write them), so that its outputs are whole and current.
  if (distributed::is_root()) write_curves(out, curves);

  MetaTrainSummary summary;
  summary.iterations = config.iterations;
  summary.seconds = run.elapsed();
  summary.validation_seconds = validation_seconds;
  summary.irl_seconds = query_slot.seconds();
  for (const MaxEntSlot& s : support_slots) summary.irl_seconds += s.seconds();
  if (!curves.val_evd.empty()) summary.validation_evd = curves.val_evd.back(), summary.validation_success = curves.val_success.back();
  if (!best_theta.empty()) {  // this process saw a validation: ship its best
    torch::NoGradGuard no_grad;
    for (std::size_t j = 0; j < best_theta.size(); ++j) model.parameters()[j].copy_(best_theta[j]), alphas[j].copy_(best_alphas[j]);
    for (std::size_t k = 0; k < curves.val_iteration.size(); ++k)
      if (curves.val_iteration[k] == best_iteration)
        summary.validation_evd = curves.val_evd[k], summary.validation_success = curves.val_success[k];
  }
  nlohmann::json meta = config.provenance;
  meta["kind"] = config.pretrain_all ? "pretrain-all" : "prior";
  meta["family"] = config.family;
  meta["training"] = config_json;
  meta["training"]["seconds"] = summary.seconds;
  meta["training"]["validation_evd"] = summary.validation_evd;
  meta["training"]["validation_success"] = summary.validation_success;
  meta["training"]["best_iteration"] = best_theta.empty() ? config.iterations : best_iteration;
  meta["training"]["validation_curve"] = {{"iteration", curves.val_iteration}, {"evd", curves.val_evd}};
  meta["training"]["ranks"] = distributed::size();
  std::vector<std::pair<std::string, Tensor>> extra;
  for (std::size_t j = 0; j < alphas.size(); ++j) extra.emplace_back("alpha." + std::to_string(j), alphas[j]);
  if (distributed::is_root()) save_model(out, model, meta, extra);
  return summary;
}

// ---------------------------------------------------------------------------
// RewardPrior
// ---------------------------------------------------------------------------
struct RewardPrior::Impl {
  RewardModel model;
  std::vector<Tensor> alphas;
  nlohmann::json metadata;
  int inner_steps = 1;
  std::string source;  // the model file, for errors
};

namespace {

// Throws intent::Error naming the model's file when `scene` is not what the
// model reads: per-cell features of another width, or no sprite picture of
// the size a CNN was trained on.
void check_observable(const ModelSpec& spec, const worlds::GridScene& scene, const std::string& source) {
  const std::string field = "metadata.model.architecture";
  if (spec.architecture == Architecture::Cnn) {
    if (scene.family != "sprite")
      throw Error(source, field, "a CNN reward prior reads the pictures of sprite worlds; this world is of family '" +
                                     scene.family + "' (meta-train a prior with --family " + scene.family + ")");
    if (spec.grid * spec.cell_px != scene.size * 10)
      throw Error(source, "metadata.model.grid", "the prior reads " + std::to_string(spec.grid) + "x" + std::to_string(spec.grid) +
                                                     " worlds; this one is " + std::to_string(scene.size) + "x" + std::to_string(scene.size));
    return;
  }
  const int features = scene.n_terrain_types() + scene.n_object_types;
  if (features != spec.n_features)
    throw Error(source, "metadata.model.n_features", "the prior reads " + std::to_string(spec.n_features) +
                                                         " features per cell; this world has " + std::to_string(features));
}

}  // namespace

RewardPrior RewardPrior::load(const std::string& path) {
  LoadedModel loaded = load_model(path);
  const std::size_t n = loaded.model.parameters().size();
  std::vector<Tensor> alphas(n);
  for (std::size_t j = 0; j < n; ++j)
    for (auto& [name, t] : loaded.extra)
      if (name == "alpha." + std::to_string(j)) alphas[j] = t.to(torch::kFloat64);
  for (std::size_t j = 0; j < n; ++j)
    if (!alphas[j].defined() || (alphas[j].numel() != 1 && alphas[j].sizes() != loaded.model.parameters()[j].sizes()))
      throw Error(path, "extra.alpha." + std::to_string(j), "the model's inner step sizes are missing or of the wrong shape");
  const JsonField metadata(loaded.metadata, path, "metadata");
  int inner_steps = 1;
  if (metadata.has("training") && metadata.at("training").has("inner_steps"))
    inner_steps = static_cast<int>(metadata.at("training").at("inner_steps").integer(0, 100));
  return RewardPrior(std::make_shared<const Impl>(Impl{loaded.model, alphas, loaded.metadata, inner_steps, path}));
}

RewardPrior RewardPrior::random(const std::string& architecture, const worlds::GridScene& scene, std::uint64_t seed,
                                double inner_lr, int hidden) {
  ModelSpec spec;
  spec.architecture = parse_architecture(architecture);
  spec.n_features = scene.n_terrain_types() + scene.n_object_types;
  spec.grid = scene.size;
  spec.hidden = hidden;
  RewardModel model(spec, seed);
  std::vector<Tensor> alphas(model.parameters().size(), torch::full({}, inner_lr, torch::kFloat64));
  nlohmann::json meta{{"kind", "random"}, {"family", scene.family}, {"model", model.describe()}};
  return RewardPrior(std::make_shared<const Impl>(Impl{model, alphas, meta, 1, "a randomly initialised " + architecture + " model"}));
}

Eigen::VectorXd RewardPrior::reward(const worlds::GridScene& scene) const {
  check_observable(impl_->model.spec(), scene, impl_->source);
  torch::NoGradGuard no_grad;  // non-finite values (a diverged adaptation) are returned as they are
  const Tensor r = impl_->model.forward(observe(scene));
  if (r.numel() != scene.cells())
    throw Error("", "model", "the model gives " + std::to_string(r.numel()) + " rewards, the scene has " +
                                 std::to_string(scene.cells()) + " cells");
  return to_eigen(r);
}

RewardPrior RewardPrior::adapted(const worlds::GridScene& scene, const worlds::Demonstrations& demos, int steps,
                                 double lr) const {
  if (steps < 0) throw Error("", "--steps", "expected an integer >= 0");
  check_observable(impl_->model.spec(), scene, impl_->source);
  const worlds::TabularMdp mdp = worlds::grid_mdp(scene);
  const Observation obs = observe(scene);
  std::vector<MaxEntSlot> slots;
  slots.emplace_back(mdp, 1);
  slots[0].set_demos({demo_statistics(mdp, demos, RewardKind::State, "demos")});
  std::vector<Tensor> alphas = impl_->alphas;
  if (lr > 0)
    for (Tensor& a : alphas) a = torch::full({}, lr, torch::kFloat64);
  // One step at a time, stopping if a step diverges: the rewards of a
  // diverged model are non-finite and are returned as they are.
  std::vector<std::vector<Tensor>> phi{impl_->model.parameters()};
  for (int k = 0; k < steps; ++k) {
    bool finite = true;
    for (const Tensor& p : phi[0]) finite = finite && torch::isfinite(p).all().item<bool>();
    if (!finite || !torch::isfinite(impl_->model.forward(phi[0], obs)).all().item<bool>()) break;
    phi = adapt_batch(impl_->model, phi[0], alphas, {&obs}, slots, 1, false);
  }
  std::vector<Tensor> params;
  for (const Tensor& p : phi[0]) params.push_back(p.detach().clone().set_requires_grad(true));
  nlohmann::json meta = impl_->metadata;
  meta["kind"] = "adapted";
  meta["adaptation"] = {{"steps", steps}, {"demonstrations", demos.trajectories.size()}, {"lr", lr}};
  return RewardPrior(std::make_shared<const Impl>(Impl{RewardModel(impl_->model.spec(), params), alphas, meta, impl_->inner_steps, impl_->source}));
}

void RewardPrior::save(const std::string& path, const nlohmann::json& info) const {
  nlohmann::json meta = impl_->metadata;
  meta.update(info);
  std::vector<std::pair<std::string, Tensor>> extra;
  for (std::size_t j = 0; j < impl_->alphas.size(); ++j) extra.emplace_back("alpha." + std::to_string(j), impl_->alphas[j]);
  save_model(path, impl_->model, meta, extra);
}

const nlohmann::json& RewardPrior::metadata() const { return impl_->metadata; }
int RewardPrior::inner_steps() const { return impl_->inner_steps; }

}  // namespace intent::irl::mandril
