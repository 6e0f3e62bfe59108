#pragma once
// FLO's goal classifier (DESIGN §5), written functionally, logits =
// f(params, images), so that MAML evaluates it at adapted parameters φ without
// copying modules.
//
// Includes LibTorch: include this only from the torch translation units.

#include <cstdint>
#include <string>
#include <vector>

#include <torch/types.h>
#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>

#include "goals/goal_net_spec.hpp"

namespace intent::goals {

/// The reference architecture: 3 × (conv 3×3 stride 2, `channels` filters,
/// layer norm over C×H×W with a per-channel scale and shift, ReLU); spatial
/// soft-argmax (the expected x, y of each channel's softmax over positions,
/// in [-1, 1]); FC `hidden`, ReLU, FC `hidden`, ReLU, FC 2. Logit 1 is
/// "success". Parameters are float32 (a net built from double parameters runs
/// in double, for derivative checks).
class GoalNet {
 public:
  /// Parameters from `seed` (PyTorch's default init; layer-norm scales 1,
  /// shifts 0). Throws intent::Error for an inconsistent spec.
  GoalNet(const GoalNetSpec& spec, std::uint64_t seed);
  /// A net with the given parameters (shapes checked against the spec).
  GoalNet(const GoalNetSpec& spec, std::vector<torch::Tensor> params);

  const GoalNetSpec& spec() const { return spec_; }
  std::vector<torch::Tensor>& parameters() { return params_; }
  const std::vector<torch::Tensor>& parameters() const { return params_; }
  std::vector<std::string> parameter_names() const { return parameter_names(spec_); }
  /// The tensors' names, in order, for a net of `spec`.
  static std::vector<std::string> parameter_names(const GoalNetSpec& spec);
  /// Index of the first parameter of the fully connected head (for head-only adaptation).
  std::size_t head_begin() const;
  std::int64_t parameter_count() const;
  nlohmann::json describe() const;

  /// Logits [N × 2] of `images` [N × 3 × px × px] (RGB in [0, 1]) at `params`.
  torch::Tensor forward(const std::vector<torch::Tensor>& params, const torch::Tensor& images) const;
  torch::Tensor forward(const torch::Tensor& images) const { return forward(params_, images); }
  /// The trunk's features [N × 2·channels] (the soft-argmax keypoints).
  torch::Tensor features(const std::vector<torch::Tensor>& params, const torch::Tensor& images) const;

 private:
  GoalNetSpec spec_;
  std::vector<torch::Tensor> params_;
};

/// FLO's inner loop: φ after `steps` steps of φ_j ← φ_j − α_j ⊙ ∇_j CE(f_φ(positives), success)
/// on the tensors j >= first_adapted (0: all; GoalNet::head_begin(): the head).
/// `alphas` match `theta` in count; each is a scalar or of its tensor's shape.
/// With create_graph the steps stay differentiable in θ and α (second-order
/// MAML); otherwise the gradients are constants. `loss_before`, when not null,
/// receives the loss at θ.
std::vector<torch::Tensor> adapt_to_positives(const GoalNet& net, const std::vector<torch::Tensor>& theta,
                                              const std::vector<torch::Tensor>& alphas, const torch::Tensor& positives,
                                              int steps, std::size_t first_adapted, bool create_graph,
                                              torch::Tensor* loss_before = nullptr);

/// `images` (8-bit BGR, image_px × image_px) as a float [N × 3 × px × px] RGB batch in [0, 1].
torch::Tensor image_batch(const std::vector<cv::Mat>& images);

}  // namespace intent::goals
