#include "goals/flo.hpp"

#include <chrono>
#include <cmath>
#include <deque>
#include <filesystem>
#include <numeric>
#include <sstream>

#include <torch/torch.h>

#include "common/atomic_file.hpp"
#include "common/distributed.hpp"
#include "common/error.hpp"
#include "common/option_checks.hpp"
#include "common/progress.hpp"
#include "common/torch/data_parallel.hpp"
#include "common/torch/model_archive.hpp"
#include "goals/concept_tasks.hpp"
#include "goals/goal_net.hpp"
#include "goals/metrics.hpp"
#include "worlds/plot.hpp"
#include "worlds/png.hpp"

namespace intent::goals {

using torch::Tensor;
namespace F = torch::nn::functional;

namespace {

// Brightness ×[0.8, 1.2] and a shift of up to ±8 px (edges replicated), per image.
Tensor augment(const Tensor& images, Rng& rng) {
  constexpr int kShift = 8;
  const std::int64_t n = images.size(0), px = images.size(2);
  const Tensor padded = F::pad(images, F::PadFuncOptions({kShift, kShift, kShift, kShift}).mode(torch::kReplicate));
  std::vector<Tensor> out;
  for (std::int64_t i = 0; i < n; ++i) {
    const std::int64_t dx = static_cast<std::int64_t>(rng.below(2 * kShift + 1)), dy = static_cast<std::int64_t>(rng.below(2 * kShift + 1));
    const double gain = 0.8 + 0.4 * rng.uniform();
    out.push_back((padded[i].narrow(1, dy, px).narrow(2, dx, px) * gain).clamp(0.0, 1.0));
  }
  return torch::stack(out);
}

Tensor probabilities_of(const GoalNet& net, const std::vector<Tensor>& params, const Tensor& images) {
  return torch::softmax(net.forward(params, images), 1).select(1, 1);
}

std::vector<double> to_vector(const Tensor& t) { return tensor_vector(t.detach()); }

std::vector<worlds::ConceptFamily> parse_families(const std::vector<std::string>& names) {
  std::vector<worlds::ConceptFamily> families;
  for (const std::string& n : names) families.push_back(worlds::parse_family(n));
  return families;
}

}  // namespace

// ---------------------------------------------------------------------------
// Configuration
// ---------------------------------------------------------------------------
void FloConfig::validate() const {
  if (families.empty()) throw Error("", "--families", "expected at least one of present, zone, near, offset");
  parse_families(families);
  if (curriculum != "none" && curriculum != "ladder") throw Error("", "--curriculum", "expected none or ladder, got " + curriculum);
  for (const auto& [value, option] : {std::pair{iterations, "--iterations"}, {meta_batch, "--meta-batch"}, {shots, "--shots"},
                                      {query, "--query"}, {channels, "--channels"}, {hidden, "--hidden"},
                                      {threads, "--threads"}, {validation_concepts, "--validation-concepts"}})
    require_at_least(value, 1, option);
  require_in_range(inner_steps, 1, 10, "--inner-steps");
  require_in_range(order, 1, 2, "--order");
  require_positive(inner_lr, "--inner-lr");
  require_positive(outer_lr, "--outer-lr");
  require_at_least(validation_every, 0, "--validate-every");
  require_at_least(pretrain_trunk, 0, "--pretrain-trunk");
}

nlohmann::json FloConfig::to_json() const {
  return {{"families", families},       {"curriculum", curriculum},   {"iterations", iterations},
          {"meta_batch", meta_batch},   {"shots", shots},             {"query", query},
          {"inner_steps", inner_steps}, {"inner_lr", inner_lr},       {"learn_alpha", learn_alpha},
          {"head_only", head_only},     {"order", order},             {"outer_lr", outer_lr},
          {"clip", clip},               {"augment", augment},         {"coords", coords},
          {"channels", channels},       {"hidden", hidden},           {"seed", seed},
          {"validation_every", validation_every}, {"validation_concepts", validation_concepts},
          {"threads", threads},         {"pretrain_trunk", pretrain_trunk}};
}

// ---------------------------------------------------------------------------
// Meta-training
// ---------------------------------------------------------------------------
namespace {

struct Curves {
  std::vector<double> iteration, query_loss, support_loss, query_accuracy, val_iteration, val_auc, val_accuracy;
  std::vector<double> collapse_warnings;  // the iterations at which the collapse warning was given
  std::vector<std::pair<std::string, std::vector<double>*>> all() {
    return {{"iteration", &iteration},     {"query_loss", &query_loss}, {"support_loss", &support_loss},
            {"query_accuracy", &query_accuracy}, {"val_iteration", &val_iteration}, {"val_auc", &val_auc},
            {"val_accuracy", &val_accuracy}, {"collapse_warnings", &collapse_warnings}};
  }
};

void write_curves(const std::string& out, Curves& c) {
  std::ostringstream csv;
  csv << "iteration,query_loss,support_loss_before,query_accuracy,validation_auc,validation_accuracy\n";
  std::size_t v = 0;
  for (std::size_t i = 0; i < c.iteration.size(); ++i) {
    csv << c.iteration[i] << "," << c.query_loss[i] << "," << c.support_loss[i] << "," << c.query_accuracy[i];
    if (v < c.val_iteration.size() && c.val_iteration[v] == c.iteration[i])
      csv << "," << c.val_auc[v] << "," << c.val_accuracy[v], ++v;
    else
      csv << ",,";
    csv << "\n";
  }
  write_file_atomic(out + ".curves.csv", csv.str());
  const std::vector<double> ln2(c.iteration.size(), std::log(2.0));
  cv::Mat chart = worlds::line_chart({{"query loss after adaptation", c.iteration, worlds::moving_average(c.query_loss), {}, {}},
                                      {"support loss before", c.iteration, worlds::moving_average(c.support_loss), {}, {}},
                                      {"ln 2 (constant 0.5: collapse)", c.iteration, ln2, {}, {}}},
                                     "FLO meta-training", "meta-iteration", "cross-entropy");
  if (!c.val_iteration.empty()) {
    const cv::Mat val = worlds::line_chart({{"validation ROC-AUC", c.val_iteration, c.val_auc, {}, {}},
                                            {"validation accuracy", c.val_iteration, c.val_accuracy, {}, {}}},
                                           "validation concepts (K positives, balanced queries)", "meta-iteration", "");
    cv::vconcat(chart, val, chart);
  }
  worlds::write_png(out + ".curves.png", chart);
}

struct ValidationTask {
  Tensor support, query;
  std::vector<int> labels;
};

struct Validation {
  double auc = 0.0, accuracy = 0.0;
};

Validation validate(const GoalNet& net, const std::vector<Tensor>& theta, const std::vector<Tensor>& alphas,
                    const std::vector<ValidationTask>& tasks, int steps, std::size_t first_adapted) {
  Validation v;
  for (const ValidationTask& task : tasks) {
    const std::vector<Tensor> phi = adapt_to_positives(net, theta, alphas, task.support, steps, first_adapted, false);
    torch::NoGradGuard no_grad;
    const std::vector<double> p = to_vector(probabilities_of(net, phi, task.query));
    v.auc += roc_auc(p, task.labels);
    v.accuracy += accuracy(p, task.labels, 0.5);
  }
  v.auc /= static_cast<double>(tasks.size());
  v.accuracy /= static_cast<double>(tasks.size());
  return v;
}

nlohmann::json model_metadata(const GoalNet& net, int inner_steps, int test_steps, bool head_only) {
  return {{"model", net.describe()},
          {"adaptation", {{"inner_steps", inner_steps}, {"test_steps", test_steps}, {"head_only", head_only}}}};
}

NamedTensors named(const GoalNet& net, const std::vector<Tensor>& tensors) {
  NamedTensors out;
  const auto names = net.parameter_names();
  for (std::size_t j = 0; j < names.size(); ++j) out.emplace_back(names[j], tensors[j]);
  return out;
}

NamedTensors alpha_entries(const GoalNet& net, const std::vector<Tensor>& alphas) {
  NamedTensors out = named(net, alphas);
  for (auto& [name, t] : out) name = "alpha." + name;
  return out;
}

// What the generator knows about a scene, per attribute (8 shapes, 8 colours,
// 4 zone colours): present or not, and the mean centre in [-1, 1] coordinates.
constexpr int kAttributes = worlds::kTabletopShapes + worlds::kTabletopColours + worlds::kZoneColours;

void scene_attributes(const worlds::TabletopScene& s, float* present, float* position) {
  std::fill(present, present + kAttributes, 0.0f);
  std::fill(position, position + 2 * kAttributes, 0.0f);
  auto add = [&](int a, double x, double y) {
    present[a] += 1.0f;
    position[2 * a] += static_cast<float>(2.0 * x / worlds::kTabletopPx - 1.0);
    position[2 * a + 1] += static_cast<float>(2.0 * y / worlds::kTabletopPx - 1.0);
  };
  for (const worlds::TableObject& o : s.objects) {
    add(o.type / worlds::kTabletopColours, o.x, o.y);
    add(worlds::kTabletopShapes + o.type % worlds::kTabletopColours, o.x, o.y);
  }
  for (const worlds::TableZone& z : s.zones)
    add(worlds::kTabletopShapes + worlds::kTabletopColours + z.colour, 0.5 * (z.x0 + z.x1), 0.5 * (z.y0 + z.y1));
  for (int a = 0; a < kAttributes; ++a)
    if (present[a] > 0) position[2 * a] /= present[a], position[2 * a + 1] /= present[a], present[a] = 1.0f;
}

// Supervised pretraining of the trunk (the convolutions) on random training
// scenes: a linear read-out of the keypoints predicts each attribute's
// presence (logistic) and position (squared error, where present). Gives
// the inner loop features that already say what is where.
void pretrain_trunk(GoalNet& net, const FloConfig& config) {
  const std::int64_t features = 2 * config.channels;
  auto generator = at::detail::createCPUGenerator(config.seed ^ 0x97e7ULL);
  Tensor readout = torch::empty({features, 3 * kAttributes}, torch::kFloat32)
                       .uniform_(-1.0 / std::sqrt(double(features)), 1.0 / std::sqrt(double(features)), generator)
                       .requires_grad_(true);
  Tensor bias = torch::zeros({3 * kAttributes}, torch::kFloat32).requires_grad_(true);
  std::vector<Tensor> trained(net.parameters().begin(), net.parameters().begin() + static_cast<std::ptrdiff_t>(net.head_begin()));
  trained.push_back(readout);
  trained.push_back(bias);
  torch::optim::Adam adam(trained, torch::optim::AdamOptions(config.outer_lr));
  constexpr int kBatch = 32;
  Progress progress("trunk pretrain", config.pretrain_trunk, "it");
  for (int t = 0; t < config.pretrain_trunk; ++t) {
    Rng rng = Rng(config.seed).split(0x97e7).split(t);
    std::vector<cv::Mat> images;
    Tensor present = torch::empty({kBatch, kAttributes}, torch::kFloat32), position = torch::empty({kBatch, 2 * kAttributes}, torch::kFloat32);
    for (int i = 0; i < kBatch; ++i) {
      const worlds::TabletopScene s = worlds::sample_random_scene(worlds::ConceptSplit::Train, rng);
      images.push_back(worlds::render_tabletop(s));
      scene_attributes(s, present[i].data_ptr<float>(), position[i].data_ptr<float>());
    }
    const Tensor out = torch::addmm(bias, net.features(net.parameters(), image_batch(images)), readout);
    const Tensor logits = out.narrow(1, 0, kAttributes), where = out.narrow(1, kAttributes, 2 * kAttributes);
    const Tensor mask = present.repeat_interleave(2, 1);
    const Tensor loss = F::binary_cross_entropy_with_logits(logits, present) +
                        4.0 * ((where - position).pow(2) * mask).sum() / mask.sum().clamp_min(1.0);
    adam.zero_grad();
    loss.backward();
    adam.step();
    char status[48];
    std::snprintf(status, sizeof status, "loss %.4f", loss.item<double>());
    progress.update(t + 1, status);
  }
  progress.finish();
}

}  // namespace

FloSummary flo_meta_train(const FloConfig& config, const std::string& out, bool resume) {
  config.validate();
  torch::set_num_threads(config.threads);
  const std::vector<worlds::ConceptFamily> families = parse_families(config.families);

  GoalNetSpec spec;
  spec.channels = config.channels;
  spec.hidden = config.hidden;
  spec.coords = config.coords;
  GoalNet net(spec, config.seed);
  const std::size_t first_adapted = config.head_only ? net.head_begin() : 0;
  std::vector<Tensor> alphas;
  for (const Tensor& p : net.parameters())
    alphas.push_back(torch::full(config.learn_alpha ? p.sizes() : torch::IntArrayRef{}, config.inner_lr, torch::kFloat32)
                         .requires_grad_(config.learn_alpha));
  std::vector<Tensor> trained = net.parameters();
  if (config.learn_alpha) trained.insert(trained.end(), alphas.begin(), alphas.end());
  torch::optim::Adam adam(trained, torch::optim::AdamOptions(config.outer_lr));

  // Validation: fixed concepts of the training split, from a stream of their own.
  std::vector<ValidationTask> validation;
  const std::uint64_t validation_seed = config.seed ^ 0x7a11da7e5eedULL;
  // Rank 0 alone validates: what it decides (the best prior, the test-time
  // steps) only it writes.
  const int validation_count = config.validation_every > 0 && distributed::is_root() ? config.validation_concepts : 0;
  for (int i = 0; i < validation_count; ++i) {
    const ConceptTask t = concept_task(validation_seed, worlds::ConceptSplit::Train, families, config.shots, 10, 0, i);
    validation.push_back({image_batch(t.support), image_batch(t.query), t.labels});
  }

  Curves curves;
  const nlohmann::json config_json = config.to_json();
  TrainingState state{net.parameters(), trained, &adam, curves.all()};
  state.tensors.insert(state.tensors.end(), alphas.begin(), alphas.end());
  TrainingRun run(out + ".ckpt", config_json, state);
  if (!run.restore(resume, "goal meta-train") && config.pretrain_trunk > 0) pretrain_trunk(net, config);
  const int start = run.start();
  auto save_checkpoint = [&](int iteration) {
    if (!distributed::is_root()) return;
    run.save(iteration);
    write_curves(out, curves);
  };
  // Data parallel: this rank computes tasks [first_task, last_task) of every
  // meta-batch; the tasks themselves do not depend on the number of ranks.
  if (distributed::size() > config.meta_batch)
    throw Error("", "--meta-batch", "expected at least one task per rank: " + std::to_string(config.meta_batch) +
                                        " tasks, " + std::to_string(distributed::size()) + " ranks");
  const auto [first_task, last_task] = distributed::slice(config.meta_batch);
  GradientBlocks blocks(trained, 4);  // per task: query loss, support loss, correct, seen

  double best_auc = -1.0;
  int best_iteration = 0;
  std::vector<Tensor> best_theta, best_alphas;
  auto run_validation = [&](int iteration) {
    const Validation v = validate(net, net.parameters(), alphas, validation, config.inner_steps, first_adapted);
    curves.val_iteration.push_back(iteration);
    curves.val_auc.push_back(v.auc);
    curves.val_accuracy.push_back(v.accuracy);
    if (v.auc > best_auc) {
      best_auc = v.auc;
      best_iteration = iteration;
      best_theta.clear(), best_alphas.clear();
      for (const Tensor& p : net.parameters()) best_theta.push_back(p.detach().clone());
      for (const Tensor& a : alphas) best_alphas.push_back(a.detach().clone());
    }
  };

  // The collapse: adapted outputs 0.5 on every query image, query loss ln 2.
  constexpr int kCollapseWindow = 100;
  std::deque<double> recent(curves.query_loss.end() - std::min<std::ptrdiff_t>(kCollapseWindow, curves.query_loss.size()),
                            curves.query_loss.end());
  int last_warning = curves.collapse_warnings.empty() ? -1000000 : static_cast<int>(curves.collapse_warnings.back()) - 1;

  Progress progress("goal meta-train", config.iterations, "it", 10.0, start);
  for (int t = start; t < config.iterations; ++t) {
    std::vector<worlds::ConceptFamily> active = families;
    if (config.curriculum == "ladder") {
      const int eighth = std::max(1, config.iterations / 8);
      active.resize(std::min<std::size_t>(families.size(), 1 + static_cast<std::size_t>(t / eighth)));
    }
    // One gradient block per task, summed over all tasks in task order on
    // every rank: the step is the same, bit for bit, for any number of ranks.
    adam.zero_grad();
    for (int i = first_task; i < last_task; ++i) {
      const ConceptTask task = concept_task(config.seed, worlds::ConceptSplit::Train, active, config.shots, config.query, t, i);
      Tensor support = image_batch(task.support), query = image_batch(task.query);
      if (config.augment) {
        Rng rng = Rng(config.seed).split(t).split(i).split(0xa06);
        support = augment(support, rng);
        query = augment(query, rng);
      }
      Tensor before;
      const std::vector<Tensor> phi =
          adapt_to_positives(net, net.parameters(), alphas, support, config.inner_steps, first_adapted, config.order == 2, &before);
      const Tensor logits = net.forward(phi, query);
      const Tensor labels = torch::tensor(std::vector<std::int64_t>(task.labels.begin(), task.labels.end()), torch::kInt64);
      const Tensor query_loss = F::cross_entropy(logits, labels) / config.meta_batch;
      query_loss.backward();
      blocks.add(trained, {query_loss.item<double>(), (before / config.meta_batch).item<double>(),
                  (logits.argmax(1) == labels).sum().item<double>(), static_cast<double>(labels.size(0))});
    }
    const std::vector<double> sums = blocks.reduce();
    const double query_loss = sums[0], support_loss = sums[1], correct = sums[2], seen = sums[3];
    if (config.clip > 0) torch::nn::utils::clip_grad_norm_(trained, config.clip);
    adam.step();

    curves.iteration.push_back(t + 1);
    curves.query_loss.push_back(query_loss);
    curves.support_loss.push_back(support_loss);
    curves.query_accuracy.push_back(correct / seen);
    recent.push_back(curves.query_loss.back());
    if (static_cast<int>(recent.size()) > kCollapseWindow) recent.pop_front();
    const double recent_mean = std::accumulate(recent.begin(), recent.end(), 0.0) / static_cast<double>(recent.size());
    if (static_cast<int>(recent.size()) == kCollapseWindow && std::abs(recent_mean - std::log(2.0)) < 0.01 &&
        t - last_warning >= 500) {
      curves.collapse_warnings.push_back(t + 1);
      last_warning = t;
      if (distributed::is_root())
        std::fprintf(stderr,
                   "\ngoal meta-train: warning: the query loss has sat at ln 2 = 0.693 for %d iterations (at %d): the "
                   "adapted classifier says 0.5 to everything. Try a smaller or learned --inner-lr, --clip, or "
                   "--curriculum ladder.\n",
                   kCollapseWindow, t + 1);
    }
    const bool last = t + 1 == config.iterations;
    if (config.validation_every > 0 && ((t + 1) % config.validation_every == 0 || last)) run_validation(t + 1);
    char status[128];
    std::snprintf(status, sizeof status, "loss %.3f acc %.2f%s", recent_mean,
                  curves.query_accuracy.back(),
                  curves.val_auc.empty() ? "" : (" val-AUC " + std::to_string(curves.val_auc.back()).substr(0, 5)).c_str());
    progress.update(t + 1, status);
    if (run.checkpoint_due(config.checkpoint_every_s, last)) save_checkpoint(t + 1);
  }
  progress.finish();
  // Once more, for a run resumed from its final checkpoint (no iteration
  // left to write them), so that its outputs are whole and current.
  if (distributed::is_root()) write_curves(out, curves);

  FloSummary summary;
  summary.iterations = config.iterations;
  summary.collapse_warnings = static_cast<int>(curves.collapse_warnings.size());
  if (!best_theta.empty()) {  // this process saw a validation: ship its best
    torch::NoGradGuard no_grad;
    for (std::size_t j = 0; j < best_theta.size(); ++j) net.parameters()[j].copy_(best_theta[j]), alphas[j].copy_(best_alphas[j]);
  }
  // Test-time steps: more than in training only where the validation concepts say it helps.
  nlohmann::json step_choice = nlohmann::json::object();
  if (!validation.empty()) {
    for (int steps : {1, 2, 3, 5, 10}) {
      const Validation v = validate(net, net.parameters(), alphas, validation, steps, first_adapted);
      step_choice[std::to_string(steps)] = {{"auc", v.auc}, {"accuracy", v.accuracy}};
      if (steps == 1 || v.auc > summary.validation_auc + 1e-3)
        summary.validation_auc = v.auc, summary.validation_accuracy = v.accuracy, summary.test_steps = steps;
    }
  } else {
    summary.test_steps = config.inner_steps;
  }
  summary.seconds = run.elapsed();
  nlohmann::json meta = config.provenance;
  meta.update(model_metadata(net, config.inner_steps, summary.test_steps, config.head_only));
  meta["kind"] = "goal-prior";
  meta["family"] = "tabletop";
  meta["training"] = config_json;
  meta["training"]["seconds"] = summary.seconds;
  meta["training"]["best_iteration"] = best_theta.empty() ? config.iterations : best_iteration;
  meta["training"]["validation_auc"] = summary.validation_auc;
  meta["training"]["validation_accuracy"] = summary.validation_accuracy;
  meta["training"]["validation_by_steps"] = step_choice;
  meta["training"]["collapse_warnings"] = curves.collapse_warnings;
  meta["training"]["ranks"] = distributed::size();
  if (distributed::is_root()) save_model_file(out, meta, named(net, net.parameters()), alpha_entries(net, alphas));
  return summary;
}

// ---------------------------------------------------------------------------
// GoalClassifier
// ---------------------------------------------------------------------------
void set_compute_threads(int threads) { torch::set_num_threads(std::max(1, threads)); }

struct GoalClassifier::Impl {
  GoalNet net;
  std::vector<Tensor> alphas;
  nlohmann::json metadata;
  GoalAdaptation adaptation;
};

GoalClassifier GoalClassifier::load(const std::string& path) {
  ModelFile file = load_model_file(path, "goal");
  const GoalModelRecord record = goal_model_record(file.metadata, path);
  try {
    std::vector<Tensor> params, alphas;
    for (const std::string& name : GoalNet::parameter_names(record.spec)) {
      params.push_back(read_tensor(file.archive, "param." + name, path).to(torch::kFloat32).set_requires_grad(true));
      alphas.push_back(read_tensor(file.archive, "extra.alpha." + name, path).to(torch::kFloat32));
    }
    return GoalClassifier(std::make_shared<const Impl>(
        Impl{GoalNet(record.spec, std::move(params)), alphas, file.metadata, record.adaptation}));
  } catch (const Error& e) {
    if (!e.file().empty()) throw;
    throw Error(path, e.field(), "does not match the architecture recorded in the metadata");
  }
}

int GoalClassifier::image_px() const { return impl_->net.spec().image_px; }

GoalClassifier GoalClassifier::adapted(const std::vector<cv::Mat>& positives, int steps) const {
  if (positives.empty()) throw Error("", "--positives", "expected at least one positive image");
  if (steps < 0) steps = impl_->adaptation.test_steps;
  const std::size_t first = impl_->adaptation.head_only ? impl_->net.head_begin() : 0;
  const std::vector<Tensor> phi = adapt_to_positives(impl_->net, impl_->net.parameters(), impl_->alphas, image_batch(positives), steps, first, false);
  std::vector<Tensor> params;
  for (const Tensor& p : phi) params.push_back(p.detach().clone().set_requires_grad(true));
  nlohmann::json meta = impl_->metadata;
  meta["kind"] = "goal";
  meta["adapted"] = {{"steps", steps}, {"positives", positives.size()}};
  return GoalClassifier(std::make_shared<const Impl>(Impl{GoalNet(impl_->net.spec(), params), impl_->alphas, meta, impl_->adaptation}));
}

std::vector<double> GoalClassifier::probabilities(const std::vector<cv::Mat>& images) const {
  torch::InferenceMode inference;
  std::vector<double> out;
  constexpr std::size_t kChunk = 256;
  for (std::size_t b = 0; b < images.size(); b += kChunk) {
    const std::vector<cv::Mat> chunk(images.begin() + static_cast<std::ptrdiff_t>(b),
                                     images.begin() + static_cast<std::ptrdiff_t>(std::min(images.size(), b + kChunk)));
    const std::vector<double> p = to_vector(probabilities_of(impl_->net, impl_->net.parameters(), image_batch(chunk)));
    out.insert(out.end(), p.begin(), p.end());
  }
  return out;
}

void GoalClassifier::save(const std::string& path, const nlohmann::json& info) const {
  nlohmann::json meta = impl_->metadata;
  meta.update(info);
  save_model_file(path, meta, named(impl_->net, impl_->net.parameters()), alpha_entries(impl_->net, impl_->alphas));
}

const nlohmann::json& GoalClassifier::metadata() const { return impl_->metadata; }

}  // namespace intent::goals
