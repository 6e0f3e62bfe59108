// FLO meta-training (DESIGN §5): the learner that flo_meta_train runs, on
// tabletop concepts or an image set, and the goal prior it writes (read by
// goal_classifier.cpp).
#include "intent/goals/flo.hpp"

#include <array>
#include <chrono>
#include <cmath>
#include <deque>
#include <filesystem>
#include <functional>
#include <map>
#include <numeric>
#include <optional>
#include <thread>

#include <torch/torch.h>

#include "intent/common/atomic_file.hpp"
#include "intent/common/distributed.hpp"
#include "intent/common/error.hpp"
#include "intent/common/json_reader.hpp"
#include "intent/common/logistic.hpp"
#include "intent/common/option_checks.hpp"
#include "intent/common/progress.hpp"
#include "intent/common/test_steps.hpp"
#include "intent/common/torch/meta_loop.hpp"
#include "intent/common/torch/model_archive.hpp"
#include "intent/goals/anchored_head.hpp"
#include "intent/goals/cell_head.hpp"
#include "intent/goals/concept_tasks.hpp"
#include "intent/goals/flo_training_data.hpp"
#include "intent/goals/goal_net.hpp"
#include "intent/goals/image_set.hpp"
#include "intent/goals/metrics.hpp"
#include "intent/worlds/plot.hpp"
#include "intent/worlds/png.hpp"

namespace intent::goals {

using torch::Tensor;
namespace F = torch::nn::functional;

namespace {

// Brightness ×[0.8, 1.2], per image. (Shifts are applied to the scenes, where
// they can keep the objects on the table: worlds::shifted_on_table.)
Tensor brighten(const Tensor& images, Rng& rng) {
  std::vector<Tensor> out;
  for (std::int64_t i = 0; i < images.size(0); ++i)
    out.push_back((images[i] * (0.8 + 0.4 * rng.uniform())).clamp(0.0, 1.0));
  return torch::stack(out);
}

// Each image's colours mixed by its own random matrix: a permutation of the
// three channels with gains ×[0.6, 1.4], and for a quarter of the images a
// desaturation towards grey by a uniform share. Silhouettes stay; hues move
// anywhere, so a shape read-out trained on these cannot lean on an object's
// colour (the shortcut that misreads held-out shape–colour pairs).
Tensor recolour(const Tensor& images, Rng& rng) {
  std::vector<Tensor> out;
  for (std::int64_t i = 0; i < images.size(0); ++i) {
    std::array<std::int64_t, 3> order{0, 1, 2};
    for (std::size_t k = 2; k > 0; --k) std::swap(order[k], order[rng.below(k + 1)]);
    Tensor mix = torch::zeros({3, 3}, torch::kFloat32);
    for (std::int64_t c = 0; c < 3; ++c) mix[c][order[static_cast<std::size_t>(c)]] = 0.6 + 0.8 * rng.uniform();
    if (rng.below(4) == 0) {
      const double grey = rng.uniform();
      mix = (1.0 - grey) * mix + grey * mix.mean(0, true).expand({3, 3});
    }
    out.push_back(torch::einsum("cd,dhw->chw", {mix, images[i]}).clamp(0.0, 1.0));
  }
  return torch::stack(out);
}

std::vector<cv::Mat> render_all(const std::vector<worlds::TabletopScene>& scenes) {
  std::vector<cv::Mat> images;
  for (const worlds::TabletopScene& s : scenes) images.push_back(worlds::render_tabletop(s));
  return images;
}

Tensor probabilities_of(const GoalNet& net, const std::vector<Tensor>& params, const Tensor& images) {
  return torch::softmax(net.forward(params, images), 1).select(1, 1);
}

std::vector<double> to_vector(const Tensor& t) { return tensor_vector(t.detach()); }

}  // namespace

// ---------------------------------------------------------------------------
// Meta-training
// ---------------------------------------------------------------------------
namespace {

struct Curves {
  std::vector<double> iteration, query_loss, support_loss, query_accuracy, val_iteration, val_auc, val_accuracy;
  std::vector<double> collapse_warnings;  // the iterations at which the collapse warning was given
  std::vector<std::pair<std::string, std::vector<double>*>> all() {
    return {{"iteration", &iteration},         {"query_loss", &query_loss},
            {"support_loss", &support_loss},   {"query_accuracy", &query_accuracy},
            {"val_iteration", &val_iteration}, {"val_auc", &val_auc},
            {"val_accuracy", &val_accuracy},   {"collapse_warnings", &collapse_warnings}};
  }
};

void write_curves(const std::string& out, const Curves& c) {
  const std::string csv = curves_csv(
      "iteration,query_loss,support_loss_before,query_accuracy,validation_auc,validation_accuracy", c.iteration,
      {&c.query_loss, &c.support_loss, &c.query_accuracy}, c.val_iteration, {&c.val_auc, &c.val_accuracy});
  write_file_atomic(out + ".curves.csv", csv);
  const std::vector<double> ln2(c.iteration.size(), std::log(2.0));
  cv::Mat chart =
      worlds::line_chart({{"query loss after adaptation", c.iteration, worlds::moving_average(c.query_loss), {}, {}},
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
          {"adaptation", {{"inner_steps", inner_steps}, {"head_only", head_only}}},
          {"test_steps", test_steps}};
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

constexpr int kPretrainBatch = 32;

// The pretraining loss of one batch of random training scenes: convnet, a linear read-out of the keypoints
// predicts each attribute's presence (logistic) and position (squared error, where present); cells, the
// per-cell read-out learns its dense targets.
Tensor scene_pretraining_loss(const GoalNet& net, const FloConfig& config, const Tensor& readout, const Tensor& bias,
                              Rng& rng) {
  std::vector<worlds::TabletopScene> scenes;
  for (int i = 0; i < kPretrainBatch; ++i)
    scenes.push_back(worlds::sample_random_scene(worlds::ConceptSplit::Train, rng));
  const Tensor images = image_batch(render_all(scenes));
  if (net.spec().architecture == GoalArchitecture::Cells) {
    const cells::DenseTargets targets = cells::dense_targets(scenes);
    Tensor loss =
        cells::dense_loss(net.readout(net.parameters(), images), targets,
                          config.recoloured_shapes_only ? cells::DenseTerms::ShapeFree : cells::DenseTerms::All,
                          config.object_zone_weight);
    if (config.recolour_weight > 0)
      loss = loss + config.recolour_weight * cells::dense_loss(net.readout(net.parameters(), recolour(images, rng)),
                                                               targets, cells::DenseTerms::ColourFree);
    return loss;
  }
  Tensor present = torch::empty({kPretrainBatch, kAttributes}, torch::kFloat32),
         position = torch::empty({kPretrainBatch, 2 * kAttributes}, torch::kFloat32);
  for (int i = 0; i < kPretrainBatch; ++i)
    scene_attributes(scenes[static_cast<std::size_t>(i)], present[i].data_ptr<float>(), position[i].data_ptr<float>());
  const Tensor out = torch::addmm(bias, net.features(net.parameters(), images), readout);
  const Tensor logits = out.narrow(1, 0, kAttributes), where = out.narrow(1, kAttributes, 2 * kAttributes);
  const Tensor mask = present.repeat_interleave(2, 1);
  return F::binary_cross_entropy_with_logits(logits, present) +
         4.0 * ((where - position).pow(2) * mask).sum() / mask.sum().clamp_min(1.0);
}

// The pretraining loss of one batch of an image set's train pictures: a linear read-out of the keypoints
// says which train concept's positive each is (cross-entropy over the concepts).
Tensor image_set_pretraining_loss(const GoalNet& net, const FloConfig& config, const ImageSet& set,
                                  const Tensor& readout, const Tensor& bias, Rng& rng) {
  const std::vector<std::size_t> train = set.of(worlds::TaskSetSplit::Train);
  std::vector<cv::Mat> pictures;
  std::vector<std::int64_t> labels;
  for (int i = 0; i < kPretrainBatch; ++i) {
    const std::size_t k = rng.below(train.size());
    const std::vector<cv::Mat>& positives = set.concepts[train[k]].positives;
    pictures.push_back(positives[rng.below(positives.size())]);
    labels.push_back(static_cast<std::int64_t>(k));
  }
  Tensor images = image_batch(pictures);
  if (config.augment) images = brighten(images, rng);
  return F::cross_entropy(torch::addmm(bias, net.features(net.parameters(), images), readout),
                          torch::tensor(labels, torch::kInt64));
}

// Supervised pretraining of the trunk (scene_pretraining_loss; an image set's: image_set_pretraining_loss),
// which gives the inner loop features that already say what is where. Checkpoints to `checkpoint` every
// checkpoint_every_s and at the end; with `resume`, continues from it (each iteration's batch depends only
// on its index, so a resumed run is the same).
void pretrain_trunk(GoalNet& net, const FloConfig& config, const ImageSet* images, const std::string& checkpoint,
                    bool resume) {
  const bool cells = net.spec().architecture == GoalArchitecture::Cells;
  const std::int64_t features = (net.spec().pooled ? 3 : 2) * config.channels,
                     outputs = images ? static_cast<std::int64_t>(images->of(worlds::TaskSetSplit::Train).size())
                                      : 3 * kAttributes;
  auto generator = at::detail::createCPUGenerator(config.seed ^ 0x97e7ULL);
  Tensor readout = torch::empty({features, outputs}, torch::kFloat32)
                       .uniform_(-1.0 / std::sqrt(double(features)), 1.0 / std::sqrt(double(features)), generator)
                       .requires_grad_(true);
  Tensor bias = torch::zeros({outputs}, torch::kFloat32).requires_grad_(true);
  std::vector<Tensor> trained(net.parameters().begin(),
                              net.parameters().begin() + static_cast<std::ptrdiff_t>(net.head_begin()));
  if (!cells) trained.insert(trained.end(), {readout, bias});
  torch::optim::Adam adam(trained, torch::optim::AdamOptions(config.outer_lr));
  TrainingRun run(checkpoint, config.to_json(), {trained, trained, &adam, {}});
  run.restore(resume, "goal meta-train (trunk pretraining)");
  Progress progress("trunk pretrain", config.pretrain_trunk, "it", 10.0, run.start());
  for (int t = run.start(); t < config.pretrain_trunk; ++t) {
    Rng rng = Rng(config.seed).split(0x97e7).split(t);
    const Tensor loss = images ? image_set_pretraining_loss(net, config, *images, readout, bias, rng)
                               : scene_pretraining_loss(net, config, readout, bias, rng);
    adam.zero_grad();
    loss.backward();
    adam.step();
    char status[48];
    std::snprintf(status, sizeof status, "loss %.4f", loss.item<double>());
    progress.update(t + 1, status);
    if (distributed::is_root() && run.checkpoint_due(config.checkpoint_every_s, t + 1 == config.pretrain_trunk))
      run.save(t + 1);
  }
  progress.finish();
}

// FLO for MetaLoop: a concept's meta-gradient is the query cross-entropy
// after adapting to its positives, on one autograd graph of its own.
class FloLearner final : public MetaLearner {
 public:
  FloLearner(const FloConfig& config, const std::vector<worlds::ConceptFamily>& families, const ImageSet* images,
             const GoalNet& net, std::vector<Tensor> alphas, std::vector<Tensor> trained, std::size_t first_adapted,
             Curves& curves, std::string out)
      : config_(config),
        families_(families),
        images_(images),
        train_concepts_(images ? images->of(worlds::TaskSetSplit::Train) : std::vector<std::size_t>{}),
        net_(net),
        alphas_(std::move(alphas)),
        trained_(std::move(trained)),
        first_adapted_(first_adapted),
        curves_(curves),
        out_(std::move(out)),
        // A resumed run goes on with the window and the warnings it had.
        recent_(curves.query_loss.end() - std::min<std::ptrdiff_t>(kCollapseWindow, curves.query_loss.size()),
                curves.query_loss.end()),
        last_warning_(curves.collapse_warnings.empty() ? -1000000
                                                       : static_cast<int>(curves.collapse_warnings.back()) - 1) {}

  // Validation: fixed concepts of the training split (an image set: tasks of its validation concepts in
  // turn), from a stream of their own.
  void set_validation_concepts() {
    const std::uint64_t seed = config_.seed ^ 0x7a11da7e5eedULL;
    const std::vector<std::size_t> concepts =
        images_ ? images_->of(worlds::TaskSetSplit::Validation) : std::vector<std::size_t>{};
    for (int i = 0; i < config_.validation_concepts; ++i) {
      ConceptTask t;
      if (images_) {
        Rng rng = Rng(seed).split(static_cast<std::uint64_t>(i));
        t = image_task(*images_, concepts[static_cast<std::size_t>(i) % concepts.size()], shots_of(i), 10, rng);
      } else {
        t = concept_task(seed, worlds::ConceptSplit::Train, families_, shots_of(i), 10, 0, i);
      }
      validation_.push_back({image_batch(t.support), image_batch(t.query), t.labels});
    }
  }
  const std::vector<ValidationTask>& validation_concepts() const { return validation_; }

  void begin_iteration(int t) override {
    active_ = families_;
    if (config_.curriculum == Curriculum::Ladder) {
      const int eighth = std::max(1, config_.iterations / 8);
      active_.resize(std::min<std::size_t>(families_.size(), 1 + static_cast<std::size_t>(t / eighth)));
    }
  }

  TaskGradient task_gradient(int t, int i, int) override {
    Rng rng = Rng(config_.seed).split(t).split(i).split(0xa06);
    const ConceptTask task = draw_task(t, i, rng);
    Tensor support = image_batch(task.support), query = image_batch(task.query);
    if (config_.augment) {
      support = brighten(support, rng);
      query = brighten(query, rng);
    }
    Tensor before, logits;
    const bool second_order = config_.order == 2;
    if (first_adapted_ >= net_.head_begin()) {
      const Tensor support_trunk = trunk_output(support), query_trunk = trunk_output(query);
      const std::vector<Tensor> phi =
          adapt_head(net_, net_.parameters(), alphas_, support_trunk, config_.inner_steps, second_order, &before);
      logits = net_.head(phi, query_trunk);
    } else {
      const std::vector<Tensor> phi = adapt_to_positives(net_, net_.parameters(), alphas_, support, config_.inner_steps,
                                                         first_adapted_, second_order, &before);
      logits = net_.forward(phi, query);
    }
    const Tensor labels =
        torch::tensor(std::vector<std::int64_t>(task.labels.begin(), task.labels.end()), torch::kInt64);
    Tensor query_loss = F::cross_entropy(logits, labels) / config_.meta_batch;
    const double meta_loss = query_loss.item<double>();
    if (net_.spec().architecture == GoalArchitecture::Cells && config_.dense_weight > 0 && !config_.keeps_trunk()) {
      // The read-out's own targets on this concept's scenes (the support's read-out is evaluated again: cheap).
      std::vector<worlds::TabletopScene> scenes = task.support_scenes;
      scenes.insert(scenes.end(), task.query_scenes.begin(), task.query_scenes.end());
      query_loss = query_loss + config_.dense_weight / config_.meta_batch *
                                    cells::dense_loss(net_.readout(net_.parameters(), torch::cat({support, query})),
                                                      cells::dense_targets(scenes));
    }
    TaskGradient g;
    g.gradients = torch::autograd::grad({query_loss}, trained_, {}, false, false, true);
    g.scalars = {meta_loss, (before / config_.meta_batch).item<double>(),
                 (logits.argmax(1) == labels).sum().item<double>(), static_cast<double>(labels.size(0))};
    return g;
  }

  void record(int done, const std::vector<double>& sums) override {
    curves_.iteration.push_back(done);
    curves_.query_loss.push_back(sums[0]);
    curves_.support_loss.push_back(sums[1]);
    curves_.query_accuracy.push_back(sums[2] / sums[3]);
    recent_.push_back(sums[0]);
    if (static_cast<int>(recent_.size()) > kCollapseWindow) recent_.pop_front();
    recent_mean_ = std::accumulate(recent_.begin(), recent_.end(), 0.0) / static_cast<double>(recent_.size());
    // The collapse: adapted outputs 0.5 on every query image, query loss ln 2.
    const int t = done - 1;
    // Every loss of the window near ln 2, not only their mean: a loss falling past ln 2 has that mean too.
    const bool flat =
        std::all_of(recent_.begin(), recent_.end(), [](double loss) { return std::abs(loss - std::log(2.0)) < 0.05; });
    if (static_cast<int>(recent_.size()) == kCollapseWindow && std::abs(recent_mean_ - std::log(2.0)) < 0.01 && flat &&
        t - last_warning_ >= 500) {
      curves_.collapse_warnings.push_back(done);
      last_warning_ = t;
      if (distributed::is_root())
        std::fprintf(
            stderr,
            "\ngoal meta-train: warning: the query loss has sat at ln 2 = 0.693 for %d iterations (at %d): the "
            "adapted classifier says 0.5 to everything. Try a smaller or learned inner step "
            "size, gradient clipping, or the ladder curriculum.\n",
            kCollapseWindow, done);
    }
  }

  double validate(int done) override {
    const Validation v =
        goals::validate(net_, net_.parameters(), alphas_, validation_, config_.inner_steps, first_adapted_);
    curves_.val_iteration.push_back(done);
    curves_.val_auc.push_back(v.auc);
    curves_.val_accuracy.push_back(v.accuracy);
    return v.auc;
  }

  std::string status() const override {
    char status[128];
    std::snprintf(
        status, sizeof status, "loss %.3f acc %.2f%s", recent_mean_, curves_.query_accuracy.back(),
        curves_.val_auc.empty() ? "" : (" val-AUC " + std::to_string(curves_.val_auc.back()).substr(0, 5)).c_str());
    return status;
  }

  void write_curves() const override { goals::write_curves(out_, curves_); }

 private:
  // The shot count of the n-th concept: the counts in turn.
  int shots_of(int n) const { return config_.shots[static_cast<std::size_t>(n) % config_.shots.size()]; }
  // Task i of iteration t: an image set's train concept (t·B + i) mod n, or a tabletop concept whose scenes
  // are shifted (augment) before anything is rendered.
  ConceptTask draw_task(int t, int i, Rng& rng) const {
    const int shots = shots_of(t * config_.meta_batch + i);
    if (images_) {
      const std::size_t n =
          static_cast<std::size_t>(t) * static_cast<std::size_t>(config_.meta_batch) + static_cast<std::size_t>(i);
      return image_task(*images_, train_concepts_[n % train_concepts_.size()], shots, config_.query, rng);
    }
    ConceptTask task = concept_task_scenes(config_.seed, worlds::ConceptSplit::Train, active_, shots, config_.query,
                                           static_cast<std::uint64_t>(t), static_cast<std::uint64_t>(i));
    if (config_.augment)
      for (auto* scenes : {&task.support_scenes, &task.query_scenes})
        for (worlds::TabletopScene& scene : *scenes) scene = worlds::shifted_on_table(scene, 8, rng);
    render_task(task);
    return task;
  }
  // The trunk's output at θ; a frozen trunk's without a graph (nothing is trained through it).
  Tensor trunk_output(const Tensor& images) const {
    if (!config_.keeps_trunk()) return net_.trunk(net_.parameters(), images);
    torch::NoGradGuard no_grad;
    return net_.trunk(net_.parameters(), images);
  }

  static constexpr int kCollapseWindow = 100;
  const FloConfig& config_;
  const std::vector<worlds::ConceptFamily>& families_;
  const ImageSet* images_;                   // null: tabletop concepts
  std::vector<std::size_t> train_concepts_;  // the image set's, drawn in turn
  std::vector<worlds::ConceptFamily> active_;
  const GoalNet& net_;
  std::vector<Tensor> alphas_, trained_;
  std::size_t first_adapted_;
  Curves& curves_;
  std::string out_;
  std::vector<ValidationTask> validation_;
  std::deque<double> recent_;
  double recent_mean_ = 0.0;
  int last_warning_;
};

// The inner step sizes before meta-training: one per tensor (per entry for a
// learned convnet; per inner step for the anchored head), inner_lr times the
// tensor's scale. Cells: the bias starts unadapted (α = 0); a step of
// inner_lr on the bias alone would call every image a success.
std::vector<Tensor> initial_step_sizes(const GoalNet& net, const FloConfig& config) {
  const bool cells = config.architecture == GoalArchitecture::Cells;
  const std::vector<std::int64_t> per_step{config.inner_steps};
  std::vector<Tensor> alphas;
  for (std::size_t j = 0; j < net.parameters().size(); ++j) {
    const torch::IntArrayRef shape = net.per_step_sizes()           ? torch::IntArrayRef(per_step)
                                     : config.learn_alpha && !cells ? net.parameters()[j].sizes()
                                                                    : torch::IntArrayRef{};
    alphas.push_back(torch::full(shape, config.inner_lr * net.initial_step_scale(j), torch::kFloat32)
                         .requires_grad_(config.learn_alpha));
  }
  return alphas;
}

// Whether meta-training learns tensor j's step size: every adapted tensor's,
// but in the anchored head only the prototypes' (its scalars and constants
// do not adapt).
bool step_size_learned(const GoalNet& net, std::size_t j) {
  return !net.per_step_sizes() || net.role(j) == cells::HeadRole::Prototype;
}

// The trunk and read-out of the cells goal model `path` copied into `net`.
void load_trunk(GoalNet& net, const std::string& path) {
  ModelFile file = load_model_file(path, "goal");
  const GoalModelRecord record = goal_model_record(file.metadata, path);
  if (record.spec.architecture != GoalArchitecture::Cells || record.spec.channels != net.spec().channels ||
      record.spec.coords != net.spec().coords)
    throw Error(path, "model",
                "expected a cells goal model with " + std::to_string(net.spec().channels) +
                    " channels and the same coordinate channels, for its trunk");
  const std::vector<std::string> names = net.parameter_names();
  torch::NoGradGuard no_grad;
  for (std::size_t j = 0; j < net.head_begin(); ++j)
    net.parameters()[j].copy_(read_tensor(file.archive, "param." + names[j], path).to(torch::kFloat32));
}

// The anchored head's background means (cells::background_means) on 256
// random training scenes of their own stream, written into `net`.
void set_background_means(GoalNet& net, const FloConfig& config) {
  Rng rng = Rng(config.seed).split(0xb6c6);
  std::vector<worlds::TabletopScene> scenes;
  for (int i = 0; i < 256; ++i) scenes.push_back(worlds::sample_random_scene(worlds::ConceptSplit::Train, rng));
  Tensor readout;
  {
    torch::NoGradGuard no_grad;
    readout = net.readout(net.parameters(), image_batch(render_all(scenes)));
  }
  const std::vector<Tensor> means = cells::background_means(cells::detect(readout));
  torch::NoGradGuard no_grad;
  for (int k = 0; k < cells::kAnchoredPrototypes; ++k)
    net.parameters()[net.head_begin() + cells::kBackground + static_cast<std::size_t>(k)].copy_(
        means[static_cast<std::size_t>(k)]);
}

// What explains the prior's behaviour, for its metadata: each adapted
// tensor's step sizes and the head's meta-trained scalars (cells nets).
nlohmann::json learned_scalars(const GoalNet& net, const std::vector<Tensor>& alphas) {
  nlohmann::json out = nlohmann::json::object();
  if (net.spec().architecture != GoalArchitecture::Cells) return out;
  const std::vector<std::string> names = net.parameter_names();
  for (std::size_t j = net.head_begin(); j < names.size(); ++j) {
    if (net.role(j) == cells::HeadRole::Prototype) out["step_size." + names[j]] = to_vector(alphas[j].flatten());
    if (net.role(j) == cells::HeadRole::MetaTrained && net.parameters()[j].numel() == 1)
      out[names[j]] = net.parameters()[j].item<double>();
  }
  return out;
}

// What every goal prior's metadata says before its training record: provenance, model, adaptation, kind.
nlohmann::json prior_metadata(const FloConfig& config, const GoalNet& net, int test_steps) {
  nlohmann::json meta = config.provenance;
  meta.update(model_metadata(net, config.inner_steps, test_steps, config.head_only));
  meta["kind"] = "goal-prior";
  meta["family"] = config.image_set.empty() ? "tabletop" : "image-set";
  return meta;
}

// What the outer loop trains: the meta-trained tensors (the head's alone
// when the trunk is kept: the anchored head) and the learned step sizes.
// Cells: the step sizes and the head's scalars set the adapted classifier's
// scale and calibration; they are `fast`, learning 10× faster.
struct OuterTensors {
  std::vector<Tensor> slow, fast;
};
OuterTensors outer_tensors(const GoalNet& net, const std::vector<Tensor>& alphas, const FloConfig& config,
                           std::size_t first_adapted) {
  const bool cells = config.architecture == GoalArchitecture::Cells;
  OuterTensors out;
  for (std::size_t j = config.keeps_trunk() ? net.head_begin() : 0; j < net.parameters().size(); ++j)
    if (net.meta_trained(j))
      (cells && net.parameters()[j].numel() <= 2 ? out.fast : out.slow).push_back(net.parameters()[j]);
  if (config.learn_alpha)
    for (std::size_t j = first_adapted; j < alphas.size(); ++j)
      if (step_size_learned(net, j)) (cells ? out.fast : out.slow).push_back(alphas[j]);
  return out;
}

// Before meta-training: the given trunk or a pretrained one, the anchored
// head's background means on it, and `out`.pretrained.pt, the net as it
// then is, for the baselines.
void prepare_trunk(GoalNet& net, const std::vector<Tensor>& alphas, const FloConfig& config, const ImageSet* images,
                   const std::string& out, bool resume) {
  if (!config.trunk.empty()) load_trunk(net, config.trunk);
  if (config.pretrain_trunk > 0) pretrain_trunk(net, config, images, out + ".pretrain.ckpt", resume);
  if (config.head == CellHead::Anchored) set_background_means(net, config);
  if (config.pretrain_trunk == 0 && config.trunk.empty()) return;
  nlohmann::json meta = prior_metadata(config, net, config.inner_steps);
  meta["training"] = {{"pretrain_trunk", config.pretrain_trunk}, {"trunk", config.trunk}, {"meta_iterations", 0}};
  if (distributed::is_root())
    save_model_file(out + ".pretrained.pt", meta, named_tensors(net, net.parameters()), alpha_entries(net, alphas));
}

}  // namespace

FloSummary flo_meta_train(const FloConfig& requested, const std::string& out, bool resume) {
  requested.validate();
  FloConfig config = requested;
  if (config.threads == 0) config.threads = distributed::cores_per_rank();
  const std::vector<worlds::ConceptFamily>& families = config.families;

  const std::optional<ImageSet> images = read_training_images(config);
  const bool cells = config.architecture == GoalArchitecture::Cells;
  if (config.inner_lr == 0) config.inner_lr = cells ? 10.0 : 0.1;
  if (cells) config.head_only = true;
  GoalNetSpec spec;
  spec.image_px = config.image_px;
  spec.architecture = config.architecture;
  spec.channels = config.channels;
  spec.hidden = config.hidden;
  spec.coords = config.coords;
  spec.pooled = config.pooled;
  spec.head = config.head;
  GoalNet net(spec, config.seed);
  const std::size_t first_adapted = config.head_only ? net.head_begin() : 0;
  std::vector<Tensor> alphas = initial_step_sizes(net, config);
  const OuterTensors outer = outer_tensors(net, alphas, config, first_adapted);
  std::vector<Tensor> trained = outer.slow;
  trained.insert(trained.end(), outer.fast.begin(), outer.fast.end());
  std::vector<torch::optim::OptimizerParamGroup> groups;
  groups.emplace_back(outer.slow, std::make_unique<torch::optim::AdamOptions>(config.outer_lr));
  if (!outer.fast.empty())
    groups.emplace_back(outer.fast, std::make_unique<torch::optim::AdamOptions>(10 * config.outer_lr));
  torch::optim::Adam adam(groups, torch::optim::AdamOptions(config.outer_lr));

  // Per task: query loss, support loss, correct, seen.
  const MetaLoopOptions options = meta_loop_options(config, "goal meta-train", out, 4);
  std::vector<Tensor> snapshot = net.parameters();
  snapshot.insert(snapshot.end(), alphas.begin(), alphas.end());
  Curves curves;
  MetaLoop loop(options, snapshot, trained, adam, curves.all());
  if (!loop.restore(resume)) prepare_trunk(net, alphas, config, images ? &*images : nullptr, out, resume);
  FloLearner learner(config, families, images ? &*images : nullptr, net, alphas, trained, first_adapted, curves, out);
  // Rank 0 alone validates: what it decides (the best prior, the test-time
  // steps) only it writes.
  if (config.validation_every > 0 && distributed::is_root()) learner.set_validation_concepts();
  const MetaLoopResult result = loop.run(learner);

  FloSummary summary;
  summary.iterations = config.iterations;
  summary.collapse_warnings = static_cast<int>(curves.collapse_warnings.size());
  // Test-time steps: more than in training only where the validation concepts say it helps (the one rule,
  // common/test_steps.hpp, on validation AUC).
  TestStepChoice steps{config.inner_steps, nlohmann::json::array()};
  const std::vector<ValidationTask>& validation = learner.validation_concepts();
  if (!validation.empty()) {
    std::map<int, Validation> by_steps;
    // The anchored head's per-step sizes were learned for inner_steps steps: it adapts with as many.
    const int most_steps = net.per_step_sizes() ? config.inner_steps : 10;
    steps = choose_test_steps(test_step_candidates(config.inner_steps, most_steps), [&](int k) {
      const Validation v = by_steps[k] = validate(net, net.parameters(), alphas, validation, k, first_adapted);
      return std::pair{v.auc, nlohmann::json{{"auc", v.auc}, {"accuracy", v.accuracy}}};
    });
    summary.validation_auc = by_steps[steps.steps].auc, summary.validation_accuracy = by_steps[steps.steps].accuracy;
  }
  summary.test_steps = steps.steps;
  summary.seconds = result.seconds;
  summary.resumed_from = result.first_iteration;
  nlohmann::json meta = prior_metadata(config, net, summary.test_steps);
  meta["training"] = training_record(options, result, loop.workers(), steps.scores);
  meta["training"]["validation_auc"] = summary.validation_auc;
  meta["training"]["validation_accuracy"] = summary.validation_accuracy;
  meta["training"]["collapse_warnings"] = curves.collapse_warnings;
  meta["training"]["learned"] = learned_scalars(net, alphas);
  // A set of a handful of pictures has no record (goal learn then checks nothing) rather than a failed run.
  if (nlohmann::json record = training_familiarity(net, config.seed, images ? &*images : nullptr); !record.is_null())
    meta["familiarity"] = std::move(record);
  if (!config.image_set.empty()) meta["image_set"] = image_set_record(*images);
  if (distributed::is_root())
    save_model_file(out, meta, named_tensors(net, net.parameters()), alpha_entries(net, alphas));
  return summary;
}

}  // namespace intent::goals
