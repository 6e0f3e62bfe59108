// GoalClassifier: a goal prior's file (FLO's network or the concept
// posterior's scalars), adapted to a user's positives and scoring images.
#include "intent/goals/flo.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <optional>

#include <torch/torch.h>

#include "intent/common/error.hpp"
#include "intent/common/json_reader.hpp"
#include "intent/common/logistic.hpp"
#include "intent/common/option_checks.hpp"
#include "intent/common/torch/model_archive.hpp"
#include "intent/goals/anchored_head.hpp"
#include "intent/goals/cell_head.hpp"
#include "intent/goals/concept_grammar.hpp"
#include "intent/goals/flo_calibration.hpp"
#include "intent/goals/flo_training_data.hpp"
#include "intent/goals/goal_net.hpp"
#include "intent/goals/image_set.hpp"

namespace intent::goals {

using torch::Tensor;
namespace F = torch::nn::functional;

void set_compute_threads(int threads) { torch::set_num_threads(std::max(1, threads)); }

struct GoalClassifier::Impl {
  GoalNet net;
  std::vector<Tensor> alphas;
  nlohmann::json metadata;
  GoalAdaptation adaptation;
  std::string method = "flo";
  /// posterior: the prior's scalars; the adapted posterior when adapted.
  std::optional<PosteriorScalars> posterior_scalars;
  std::shared_ptr<const ConceptPosterior> posterior;
  /// flo: the map an adapted model applies to its log-odds (metadata adapted.calibration; the identity
  /// for a prior, and for a model adapted from a prior without a calibration table).
  LogisticCalibration calibration;
};

namespace {

// The posterior part of a model's metadata: none, a prior's scalars, or an adapted posterior.
void read_posterior(GoalClassifier::Impl& impl, const std::string& path) {
  const JsonField root(impl.metadata, path, "metadata");
  if (!root.has("posterior")) return;
  if (impl.net.spec().architecture != GoalArchitecture::Cells)
    root.at("posterior").fail("no posterior: the posterior reads a cells net's detections, this is a convnet");
  const JsonField f = root.at("posterior");
  impl.method = "posterior";
  impl.posterior_scalars = PosteriorScalars::from_json(f.at("scalars"));
  if (f.has("hypotheses")) impl.posterior = std::make_shared<const ConceptPosterior>(ConceptPosterior::from_json(f));
}

}  // namespace

GoalClassifier GoalClassifier::load(const std::string& path) {
  ModelFile file = load_model_file(path, "goal");
  const GoalModelRecord record = goal_model_record(file.metadata, path);
  try {
    std::vector<Tensor> params, alphas;
    for (const std::string& name : GoalNet::parameter_names(record.spec)) {
      params.push_back(read_tensor(file.archive, "param." + name, path).to(torch::kFloat32).set_requires_grad(true));
      alphas.push_back(read_tensor(file.archive, "extra.alpha." + name, path).to(torch::kFloat32));
    }
    auto impl = std::make_shared<Impl>(Impl{GoalNet(record.spec, std::move(params)),
                                            alphas,
                                            file.metadata,
                                            record.adaptation,
                                            "flo",
                                            std::nullopt,
                                            nullptr,
                                            {}});
    read_posterior(*impl, path);
    impl->calibration = read_calibration(JsonField(impl->metadata, path, "metadata")).second;
    // A damaged record is refused here, naming the file, rather than at the first check.
    if (impl->metadata.contains("familiarity"))
      for (const char* part : {"trunk", "pictures"})
        Familiarity::from_json(JsonField(impl->metadata, path, "metadata").at("familiarity").at(part));
    return GoalClassifier(impl);
  } catch (const Error& e) {
    if (!e.file().empty()) throw;
    throw Error(path, e.field(), "does not match the architecture recorded in the metadata");
  }
}

const std::string& GoalClassifier::method() const { return impl_->method; }

const ConceptPosterior* GoalClassifier::posterior() const { return impl_->posterior.get(); }

const PosteriorScalars& GoalClassifier::posterior_scalars() const {
  if (!impl_->posterior_scalars) throw Error("", "model", "a flo model has no posterior scalars");
  return *impl_->posterior_scalars;
}

GoalClassifier GoalClassifier::with_posterior(const PosteriorScalars& scalars, const nlohmann::json& info) const {
  if (impl_->net.spec().architecture != GoalArchitecture::Cells)
    throw Error("", "prior", "the posterior reads a cells net's detections; this is a convnet");
  scalars.validate();
  auto impl = std::make_shared<Impl>(*impl_);
  impl->metadata.update(info);
  impl->metadata["kind"] = "goal-prior";
  impl->metadata["method"] = "posterior";
  impl->metadata["posterior"] = {{"scalars", scalars.to_json()}};
  impl->metadata.erase("adapted");
  impl->method = "posterior";
  impl->posterior_scalars = scalars;
  impl->posterior.reset();
  return GoalClassifier(impl);
}

int GoalClassifier::image_px() const { return impl_->net.spec().image_px; }

int GoalClassifier::test_steps() const { return impl_->adaptation.test_steps; }

GoalClassifier GoalClassifier::adapted(const std::vector<cv::Mat>& positives, int steps) const {
  require_in_range(steps, -1, kMaxAdaptationSteps, "steps");
  if (positives.empty()) throw Error("", "positives", "expected at least one positive image");
  if (impl_->posterior_scalars) {
    auto impl = std::make_shared<Impl>(*impl_);
    impl->posterior = std::make_shared<const ConceptPosterior>(
        ConceptPosterior::fit(detections(positives), *impl_->posterior_scalars));
    impl->metadata["kind"] = "goal";
    impl->metadata["posterior"] = impl->posterior->to_json();
    impl->metadata["adapted"] = {{"steps", 0}, {"positives", positives.size()}};
    return GoalClassifier(impl);
  }
  if (steps < 0) steps = impl_->adaptation.test_steps;
  const std::size_t first = impl_->adaptation.head_only ? impl_->net.head_begin() : 0;
  const std::vector<Tensor> phi = adapt_to_positives(impl_->net, impl_->net.parameters(), impl_->alphas,
                                                     image_batch(positives), steps, first, false);
  std::vector<Tensor> params;
  for (const Tensor& p : phi) params.push_back(p.detach().clone().set_requires_grad(true));
  nlohmann::json meta = impl_->metadata;
  meta["kind"] = "goal";
  meta["adapted"] = {{"steps", steps}, {"positives", positives.size()}};
  meta.erase("familiarity");  // the prior's trunk's statistics: adaptation may have moved the trunk
  LogisticCalibration calibration;
  if (const CalibrationTable table = read_calibration(JsonField(meta, "", "metadata")).first; !table.shots.empty()) {
    const auto [fitted_for, map] = table.for_shots(static_cast<int>(positives.size()));
    calibration = map;
    meta["adapted"]["calibration"] = {{"shots", fitted_for}, {"scale", map.scale}, {"offset", map.offset}};
  }
  return GoalClassifier(
      std::make_shared<const Impl>(Impl{GoalNet(impl_->net.spec(), params), impl_->alphas, meta, impl_->adaptation,
                                        "flo", std::nullopt, nullptr, calibration}));
}

namespace {

// f(batch) for `images` in batches of 256 (memory stays bounded), the rows concatenated: [N × ...].
Tensor in_batches(const std::vector<cv::Mat>& images, const std::function<Tensor(const Tensor&)>& f) {
  torch::InferenceMode inference;
  constexpr std::size_t kBatch = 256;
  std::vector<Tensor> parts;
  for (std::size_t b = 0; b < images.size(); b += kBatch) {
    const std::vector<cv::Mat> batch(images.begin() + static_cast<std::ptrdiff_t>(b),
                                     images.begin() + static_cast<std::ptrdiff_t>(std::min(images.size(), b + kBatch)));
    parts.push_back(f(image_batch(batch)));
  }
  return parts.empty() ? Tensor() : torch::cat(parts).contiguous();
}

void check_image_batch(const GoalNet& net, const std::vector<cv::Mat>& images) {
  const int px = net.spec().image_px;
  for (const cv::Mat& m : images)
    if (m.rows != px || m.cols != px || m.type() != CV_8UC3)
      throw Error("", "images", "expected 8-bit BGR images of " + std::to_string(px) + " x " + std::to_string(px));
}

}  // namespace

std::vector<double> GoalClassifier::probabilities(const std::vector<cv::Mat>& images) const {
  std::vector<double> p = log_odds(images);
  for (double& z : p) z = logistic(z);
  return p;
}

std::vector<double> GoalClassifier::log_odds(const std::vector<cv::Mat>& images) const {
  if (images.empty()) return {};
  if (impl_->posterior_scalars) {
    if (!impl_->posterior) {
      check_image_batch(impl_->net, images);
      return std::vector<double>(images.size(), impl_->posterior_scalars->bias);
    }
    // The posterior's sums per image on as many threads as LibTorch's (set_compute_threads).
    const std::vector<SceneDetections> found = detections(images);
    std::vector<double> out(found.size());
    const std::size_t threads = std::min<std::size_t>(found.size(), static_cast<std::size_t>(torch::get_num_threads()));
    std::vector<std::thread> pool;
    auto work = [&](std::size_t w) {
      for (std::size_t i = w; i < found.size(); i += threads) out[i] = impl_->posterior->log_odds(found[i]);
    };
    for (std::size_t w = 1; w < threads; ++w) pool.emplace_back(work, w);
    work(0);
    for (std::thread& t : pool) t.join();
    return out;
  }
  const Tensor logits =
      in_batches(images, [&](const Tensor& x) { return impl_->net.forward(impl_->net.parameters(), x); });
  std::vector<double> out = tensor_vector((logits.select(1, 1) - logits.select(1, 0)).detach().to(torch::kFloat64));
  for (double& z : out) z = impl_->calibration(z);
  return out;
}

std::vector<SceneDetections> GoalClassifier::detections(const std::vector<cv::Mat>& images) const {
  if (impl_->net.spec().architecture != GoalArchitecture::Cells)
    throw Error("", "model", "only cells nets detect objects; this is a convnet");
  if (images.empty()) return {};
  const Tensor readout =
      in_batches(images, [&](const Tensor& x) { return impl_->net.readout(impl_->net.parameters(), x); });
  torch::InferenceMode inference;
  return cells::scene_detections(cells::detect(readout));
}

namespace {

// The index of the object of `scene` nearest (x, y), px; `scene` holds at least one.
int nearest_object(const worlds::TabletopScene& scene, double x, double y) {
  const auto distance = [&](const worlds::TableObject& o) { return std::hypot(o.x - x, o.y - y); };
  const auto nearest = std::min_element(scene.objects.begin(), scene.objects.end(),
                                        [&](const auto& u, const auto& v) { return distance(u) < distance(v); });
  return static_cast<int>(nearest - scene.objects.begin());
}

void add_distinct(std::vector<int>& out, int index) {
  if (std::find(out.begin(), out.end(), index) == out.end()) out.push_back(index);
}

}  // namespace

std::vector<int> GoalClassifier::subject_objects(const worlds::TabletopScene& scene) const {
  std::vector<int> out;
  if (scene.objects.empty()) return out;
  const bool anchored = impl_->net.per_step_sizes() && impl_->metadata.contains("adapted");
  if (!impl_->posterior && !anchored) return out;
  const cv::Mat image = worlds::render_tabletop(scene);
  if (anchored) {
    // The detections in order of the adapted head's subject weights (those at least as likely as not objects).
    torch::InferenceMode inference;
    const std::vector<Tensor>& p = impl_->net.parameters();
    const cells::Detections d = cells::detect(impl_->net.readout(p, image_batch({image})));
    const std::vector<Tensor> head(p.begin() + static_cast<std::ptrdiff_t>(impl_->net.head_begin()), p.end());
    const Tensor order = std::get<1>(cells::subject_weights(d, head)[0].sort(0, true));
    for (std::int64_t k = 0; k < order.size(0); ++k) {
      const std::int64_t i = order[k].item<std::int64_t>();
      if (d.log_weight[0][i].item<double>() < std::log(0.5)) continue;
      add_distinct(out, nearest_object(scene, d.position[0][i][0].item<double>(), d.position[0][i][1].item<double>()));
    }
    return out;
  }
  const SceneDetections found = detections({image}).front();
  for (int subject : impl_->posterior->subjects()) {
    const Detection* best = nullptr;
    double best_p = 0;
    for (const Detection& d : found)
      if (const double p = grammar::descriptor_probability(d, subject); p > best_p) best = &d, best_p = p;
    if (best) add_distinct(out, nearest_object(scene, best->x, best->y));
  }
  return out;
}

std::vector<std::vector<float>> GoalClassifier::embeddings(const std::vector<cv::Mat>& images) const {
  if (images.empty()) return {};
  return tensor_rows(
      in_batches(images, [&](const Tensor& x) { return impl_->net.features(impl_->net.parameters(), x); }));
}

GoalClassifier GoalClassifier::head_fitted(const std::vector<cv::Mat>& positives, const std::vector<cv::Mat>& negatives,
                                           int steps, double lr) const {
  if (positives.empty() || negatives.empty())
    throw Error("", "images", "fitting a head needs at least one positive and one negative");
  std::vector<Tensor> params;
  for (const Tensor& p : impl_->net.parameters()) params.push_back(p.detach().clone());
  const GoalNet net(impl_->net.spec(), params);
  // The head's prototypes and scalars; an anchored head's constants (background means, shift) stay.
  std::vector<Tensor> head;
  for (std::size_t j = impl_->net.head_begin(); j < params.size(); ++j)
    if (net.role(j) != cells::HeadRole::Constant) head.push_back(params[j].requires_grad_(true));
  std::vector<cv::Mat> images = positives;
  images.insert(images.end(), negatives.begin(), negatives.end());
  Tensor trunk;
  {
    // The trunk is fixed: its output is computed once.
    torch::NoGradGuard no_grad;
    trunk = net.trunk(params, image_batch(images));
  }
  Tensor labels = torch::zeros({trunk.size(0)}, torch::kInt64);
  labels.narrow(0, 0, static_cast<std::int64_t>(positives.size())).fill_(1);
  const double ratio = static_cast<double>(negatives.size()) / static_cast<double>(positives.size());
  const Tensor weight = torch::tensor({1.0f, static_cast<float>(ratio)});
  torch::optim::Adam adam(head, torch::optim::AdamOptions(lr));
  for (int step = 0; step < steps; ++step) {
    const Tensor loss = F::cross_entropy(net.head(params, trunk), labels, F::CrossEntropyFuncOptions().weight(weight));
    adam.zero_grad();
    loss.backward();
    adam.step();
  }
  for (Tensor& p : params) p = p.detach().set_requires_grad(true);
  nlohmann::json meta = impl_->metadata;
  meta["kind"] = "goal";
  meta.erase("familiarity");
  meta.erase("calibration");  // fitted for the prior's adaptation, not for a head trained against negatives
  if (meta.contains("adapted")) meta["adapted"].erase("calibration");
  meta["head_fitted"] = {
      {"steps", steps}, {"lr", lr}, {"positives", positives.size()}, {"negatives", negatives.size()}};
  return GoalClassifier(std::make_shared<const Impl>(Impl{
      GoalNet(impl_->net.spec(), params), impl_->alphas, meta, impl_->adaptation, "flo", std::nullopt, nullptr, {}}));
}

void GoalClassifier::save(const std::string& path, const nlohmann::json& info) const {
  nlohmann::json meta = impl_->metadata;
  if (!info.is_null()) meta.update(info);  // `{}` in C++ is null: nothing to add
  save_model_file(path, meta, named_tensors(impl_->net, impl_->net.parameters()),
                  alpha_entries(impl_->net, impl_->alphas));
}

const nlohmann::json& GoalClassifier::metadata() const { return impl_->metadata; }

GoalClassifier GoalClassifier::with_calibration(const CalibrationTable& table, const nlohmann::json& info) const {
  if (impl_->posterior_scalars)
    throw Error("", "prior", "expected a flo prior: the posterior's log-odds are its own fitted scalars'");
  if (impl_->metadata.contains("adapted") || impl_->metadata.contains("head_fitted"))
    throw Error("", "prior", "expected a goal prior: the table serves the models adapted from it");
  table.validate();
  auto impl = std::make_shared<Impl>(*impl_);
  nlohmann::json record = table.to_json();
  if (!info.is_null()) record.update(info);
  impl->metadata["calibration"] = std::move(record);
  return GoalClassifier(impl);
}

LogisticCalibration GoalClassifier::calibration() const { return impl_->calibration; }

GoalClassifier GoalClassifier::with_familiarity(const std::string& image_set, std::uint64_t seed) const {
  if (impl_->metadata.contains("adapted") || impl_->metadata.contains("head_fitted"))
    throw Error("", "prior", "expected a goal prior: a learned classifier's trunk may have moved from its prior's");
  std::optional<ImageSet> images;
  if (!image_set.empty()) images = read_image_set(image_set, image_px(), nullptr);
  auto impl = std::make_shared<Impl>(*impl_);
  nlohmann::json record = training_familiarity(impl->net, seed, images ? &*images : nullptr);
  if (record.is_null())
    throw Error(image_set, "concepts",
                "expected " + std::to_string(2 * kFamiliarityNeighbours) +
                    " or more pictures in the train concepts, to rank pictures against");
  impl->metadata["familiarity"] = std::move(record);
  return GoalClassifier(impl);
}

std::optional<FamiliarityCheck> GoalClassifier::familiarity(const std::vector<cv::Mat>& images) const {
  if (images.empty()) throw Error("", "images", "expected at least one image");
  check_image_batch(impl_->net, images);
  if (!impl_->metadata.contains("familiarity")) return std::nullopt;
  const JsonField root(impl_->metadata, "", "metadata");
  const JsonField record = root.at("familiarity");
  const FamiliarityCheck trunk =
      Familiarity::from_json(record.at("trunk")).check(tensor_rows(in_batches(images, [&](const Tensor& x) {
        return impl_->net.descriptor(impl_->net.parameters(), x);
      })));
  const FamiliarityCheck pictures =
      Familiarity::from_json(record.at("pictures")).check(tensor_rows(in_batches(images, picture_statistics)));
  return both(trunk, pictures);
}

}  // namespace intent::goals
