#include "intent/goals/baselines.hpp"

#include <cmath>
#include <limits>

#include <torch/torch.h>

#include "intent/common/error.hpp"
#include "intent/common/json_reader.hpp"
#include "intent/common/option_checks.hpp"
#include "intent/common/progress.hpp"
#include "intent/common/torch/model_archive.hpp"
#include "intent/goals/goal_net.hpp"
#include "intent/worlds/plot.hpp"
#include "intent/worlds/png.hpp"
#include "intent/worlds/tabletop.hpp"

namespace intent::goals {

using torch::Tensor;
namespace nn = torch::nn;
namespace F = torch::nn::functional;

namespace {

void check_positives(const std::vector<cv::Mat>& positives) {
  if (positives.empty()) throw Error("", "positives", "expected at least one positive image");
}

// −min over rows of `refs` of the L2 distance to each row of `x`.
std::vector<double> nearest_scores(const Tensor& refs, const Tensor& x) {
  const Tensor d = torch::cdist(x.to(torch::kFloat64), refs.to(torch::kFloat64));  // [N × K]
  return tensor_vector(-std::get<0>(d.min(1)));
}

}  // namespace

std::vector<double> pixel_distance_scores(const std::vector<cv::Mat>& positives, const std::vector<cv::Mat>& images) {
  check_positives(positives);
  if (images.empty()) return {};
  const Tensor p = image_batch(positives), x = image_batch(images);
  if (p.sizes().slice(1) != x.sizes().slice(1)) throw Error("", "images", "positives and images differ in size");
  return nearest_scores(p.flatten(1), x.flatten(1));
}

// ---------------------------------------------------------------------------
// Autoencoder
// ---------------------------------------------------------------------------
void AutoencoderConfig::validate() const {
  if (iterations < 1) throw Error("", "iterations", "expected an integer >= 1");
  if (batch < 1) throw Error("", "batch", "expected an integer >= 1");
  if (latent < 1 || latent > 4096) throw Error("", "latent", "expected a width in [1, 4096]");
  if (!(lr > 0)) throw Error("", "lr", "expected a positive number");
  if (threads < 1) throw Error("", "threads", "expected an integer >= 1");
}

struct Autoencoder::Impl {
  nn::Sequential encoder, decoder;
  nlohmann::json metadata;
  explicit Impl(int latent) {
    constexpr int C = 32;
    const int side = worlds::kTabletopPx / 8;
    encoder = nn::Sequential(nn::Conv2d(nn::Conv2dOptions(3, C, 3).stride(2).padding(1)), nn::ReLU(),
                             nn::Conv2d(nn::Conv2dOptions(C, C, 3).stride(2).padding(1)), nn::ReLU(),
                             nn::Conv2d(nn::Conv2dOptions(C, C, 3).stride(2).padding(1)), nn::ReLU(), nn::Flatten(),
                             nn::Linear(C * side * side, latent));
    decoder = nn::Sequential(
        nn::Linear(latent, C * side * side), nn::ReLU(), nn::Unflatten(nn::UnflattenOptions(1, {C, side, side})),
        nn::ConvTranspose2d(nn::ConvTranspose2dOptions(C, C, 4).stride(2).padding(1)), nn::ReLU(),
        nn::ConvTranspose2d(nn::ConvTranspose2dOptions(C, C, 4).stride(2).padding(1)), nn::ReLU(),
        nn::ConvTranspose2d(nn::ConvTranspose2dOptions(C, 3, 4).stride(2).padding(1)), nn::Sigmoid());
  }
  NamedTensors parameters() const {
    NamedTensors out;
    for (const auto& p : encoder->named_parameters()) out.emplace_back("encoder." + p.key(), p.value());
    for (const auto& p : decoder->named_parameters()) out.emplace_back("decoder." + p.key(), p.value());
    return out;
  }
};

Autoencoder Autoencoder::train(const AutoencoderConfig& config, const std::string& out) {
  config.validate();
  torch::set_num_threads(config.threads);
  torch::manual_seed(config.seed);  // the module initialisers draw from the global generator
  auto impl = std::make_shared<Impl>(config.latent);
  std::vector<Tensor> params;
  for (const auto& [name, p] : impl->parameters()) params.push_back(p);
  torch::optim::Adam adam(params, torch::optim::AdamOptions(config.lr));
  std::vector<double> iteration, loss;
  Progress progress("autoencoder", config.iterations, "it");
  for (int t = 0; t < config.iterations; ++t) {
    Rng rng = Rng(config.seed).split(t);
    std::vector<cv::Mat> images;
    for (int i = 0; i < config.batch; ++i)
      images.push_back(worlds::render_tabletop(worlds::sample_random_scene(worlds::ConceptSplit::Train, rng)));
    const Tensor x = image_batch(images);
    const Tensor l = F::mse_loss(impl->decoder->forward(impl->encoder->forward(x)), x);
    adam.zero_grad();
    l.backward();
    adam.step();
    iteration.push_back(t + 1);
    loss.push_back(l.item<double>());
    char status[64];
    std::snprintf(status, sizeof status, "mse %.5f", loss.back());
    progress.update(t + 1, status);
  }
  progress.finish();
  impl->metadata = config.provenance;
  impl->metadata["kind"] = "autoencoder";
  impl->metadata["model"] = {{"kind", "autoencoder"}, {"latent", config.latent}, {"image_px", worlds::kTabletopPx}};
  impl->metadata["training"] = {{"iterations", config.iterations},
                                {"batch", config.batch},
                                {"lr", config.lr},
                                {"seed", config.seed},
                                {"final_mse", loss.back()}};
  save_model_file(out, impl->metadata, impl->parameters(), {});
  worlds::write_png(out + ".curves.png", worlds::line_chart({{"reconstruction MSE", iteration, loss, {}, {}}},
                                                            "autoencoder training", "iteration", "MSE"));
  return Autoencoder(impl);
}

Autoencoder Autoencoder::load(const std::string& path) {
  ModelFile file = load_model_file(path, "autoencoder");
  const int latent =
      static_cast<int>(JsonField(file.metadata, path, "metadata").at("model").at("latent").integer(1, 4096));
  auto impl = std::make_shared<Impl>(latent);
  torch::NoGradGuard no_grad;
  for (auto& [name, p] : impl->parameters()) {
    const Tensor t = read_tensor(file.archive, "param." + name, path);
    if (t.sizes() != p.sizes()) throw Error(path, "param." + name, "has the wrong shape");
    p.copy_(t);
  }
  impl->metadata = file.metadata;
  return Autoencoder(impl);
}

std::vector<std::vector<float>> Autoencoder::encode(const std::vector<cv::Mat>& images) const {
  torch::InferenceMode inference;
  const Tensor z = impl_->encoder->forward(image_batch(images)).contiguous();
  std::vector<std::vector<float>> out(images.size());
  for (std::size_t i = 0; i < images.size(); ++i)
    out[i].assign(z[i].data_ptr<float>(), z[i].data_ptr<float>() + z.size(1));
  return out;
}

std::vector<cv::Mat> Autoencoder::reconstruct(const std::vector<cv::Mat>& images) const {
  torch::InferenceMode inference;
  const Tensor y = impl_->decoder->forward(impl_->encoder->forward(image_batch(images)));
  const Tensor bytes = (y * 255).round().clamp(0, 255).to(torch::kUInt8).permute({0, 2, 3, 1}).flip(3).contiguous();
  std::vector<cv::Mat> out;
  for (std::int64_t i = 0; i < bytes.size(0); ++i)
    out.push_back(
        cv::Mat(static_cast<int>(bytes.size(1)), static_cast<int>(bytes.size(2)), CV_8UC3, bytes[i].data_ptr())
            .clone());
  return out;
}

const nlohmann::json& Autoencoder::metadata() const { return impl_->metadata; }

std::vector<double> nearest_positive_scores(const std::vector<std::vector<float>>& positives,
                                            const std::vector<std::vector<float>>& images) {
  if (positives.empty()) throw Error("", "positives", "expected at least one positive image");
  if (images.empty()) return {};
  const std::size_t width = positives[0].size();
  auto stack = [&](const std::vector<std::vector<float>>& rows) {
    Tensor t =
        torch::empty({static_cast<std::int64_t>(rows.size()), static_cast<std::int64_t>(width)}, torch::kFloat32);
    for (std::size_t i = 0; i < rows.size(); ++i) {
      if (rows[i].size() != width) throw Error("", "embeddings", "expected rows of one length");
      std::copy(rows[i].begin(), rows[i].end(), t[i].data_ptr<float>());
    }
    return t;
  };
  return nearest_scores(stack(positives), stack(images));
}

std::vector<double> embedding_distance_scores(const Autoencoder& encoder, const std::vector<cv::Mat>& positives,
                                              const std::vector<cv::Mat>& images) {
  check_positives(positives);
  if (images.empty()) return {};
  return nearest_positive_scores(encoder.encode(positives), encoder.encode(images));
}

// ---------------------------------------------------------------------------
// From scratch
// ---------------------------------------------------------------------------
void ScratchConfig::validate() const {
  require_at_least(steps, 0, "steps");
  require_finite(lr, "lr");
  require_positive(lr, "lr");
}

std::vector<double> scratch_scores(const std::vector<cv::Mat>& positives, const std::vector<cv::Mat>& negatives,
                                   const std::vector<cv::Mat>& images, const ScratchConfig& config) {
  config.validate();
  check_positives(positives);
  if (negatives.empty()) throw Error("", "negatives", "expected at least one negative image");
  GoalNetSpec spec;
  spec.image_px = positives.front().rows;  // the images' own side (an image set's may be other than 64)
  GoalNet net(spec, config.seed);
  std::vector<cv::Mat> train = positives;
  train.insert(train.end(), negatives.begin(), negatives.end());
  const Tensor x = image_batch(train);
  Tensor labels = torch::zeros({x.size(0)}, torch::kInt64);
  labels.narrow(0, 0, static_cast<std::int64_t>(positives.size())).fill_(1);
  // Balanced: each positive weighs as much as all negatives over their count.
  const double ratio = static_cast<double>(negatives.size()) / static_cast<double>(positives.size());
  const Tensor weight = torch::tensor({1.0f, static_cast<float>(ratio)});
  torch::optim::Adam adam(net.parameters(), torch::optim::AdamOptions(config.lr));
  for (int step = 0; step < config.steps; ++step) {
    const Tensor loss = F::cross_entropy(net.forward(x), labels, F::CrossEntropyFuncOptions().weight(weight));
    adam.zero_grad();
    loss.backward();
    adam.step();
  }
  torch::InferenceMode inference;
  return tensor_vector(torch::softmax(net.forward(image_batch(images)), 1).select(1, 1));
}

}  // namespace intent::goals
