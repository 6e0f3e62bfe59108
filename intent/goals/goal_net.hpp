#pragma once
// FLO's goal classifier (DESIGN §5), written functionally, logits =
// f(params, images), so that MAML evaluates it at adapted parameters φ without
// copying modules.
//
// Includes LibTorch: include this only from the torch translation units.

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include <torch/types.h>
#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>

#include "intent/goals/cell_head.hpp"
#include "intent/goals/goal_net_spec.hpp"

namespace intent::goals {

/// convnet, the reference architecture: 3 × (conv 3×3 stride 2, `channels`
/// filters, layer norm over C×H×W with a per-channel scale and shift, ReLU);
/// spatial soft-argmax (the expected x, y of each channel's softmax over
/// positions, in [-1, 1]); FC `hidden`, ReLU, FC `hidden`, ReLU, FC 2.
/// cells: 4 such blocks with strides 2, 2, 1, 1 (the last dilated 2) to a
/// 16 × 16 map, a 1 × 1 read-out (intent/goals/cell_head.hpp), detections and the
/// pooled unary and pair head; logits (0, head logit). Logit 1 is "success".
/// Parameters are float32 (a net built from double parameters runs in
/// double, for derivative checks).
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
  /// Index of the first parameter of the head (for head-only adaptation; cells nets always adapt only the head).
  std::size_t head_begin() const;
  /// False for the cells head's prototype tensors: they start at zero, are
  /// moved only by the inner loop, and are not meta-trained, so that no
  /// object type (the held-out ones never appear in training) gets a prior of
  /// its own.
  bool meta_trained(std::size_t j) const;
  /// Tensor j's role (trunk tensors: MetaTrained).
  cells::HeadRole role(std::size_t j) const;
  /// Whether each step size holds one entry per inner step (the anchored head) rather than one for all.
  bool per_step_sizes() const;
  /// Tensor j's initial inner step size in units of the configured one:
  /// convnet 1; cells, the head's HeadTensor::step_scale (0 for the bias,
  /// which starts unadapted) and 0 for the trunk.
  double initial_step_scale(std::size_t j) const;
  std::int64_t parameter_count() const;
  nlohmann::json describe() const;

  /// Logits [N × 2] of `images` [N × 3 × px × px] (RGB in [0, 1]) at `params`.
  torch::Tensor forward(const std::vector<torch::Tensor>& params, const torch::Tensor& images) const {
    return head(params, trunk(params, images));
  }
  torch::Tensor forward(const torch::Tensor& images) const { return forward(params_, images); }
  /// The trunk's features: convnet, [N × 2·channels] soft-argmax keypoints
  /// (pooled: then each channel's mean, [N × 3·channels]); cells,
  /// cells::pooled_embedding of the detections.
  torch::Tensor features(const std::vector<torch::Tensor>& params, const torch::Tensor& images) const;
  /// What the familiarity check (intent/goals/familiarity.hpp) compares:
  /// convnet, the keypoints and each channel's mean and largest activation
  /// of the last convolution, [N × 4·channels] (keypoints alone say where,
  /// not what: a picture from elsewhere can put them where training images
  /// do); cells, each read-out channel's mean and largest value over the
  /// cells, [N × 2·kReadout] (the detections' pooled embedding runs to
  /// thousands of numbers).
  torch::Tensor descriptor(const std::vector<torch::Tensor>& params, const torch::Tensor& images) const;
  /// What the head reads: convnet, the keypoints [N × 2·channels]; cells, the read-out.
  torch::Tensor trunk(const std::vector<torch::Tensor>& params, const torch::Tensor& images) const;
  /// Logits [N × 2] from `trunk_output` (of trunk()) with the head tensors of `params`.
  torch::Tensor head(const std::vector<torch::Tensor>& params, const torch::Tensor& trunk_output) const;
  /// Cells nets: the read-out [N × cells::kReadout × 16 × 16]. Throws intent::Error for a convnet.
  torch::Tensor readout(const std::vector<torch::Tensor>& params, const torch::Tensor& images) const;

 private:
  GoalNetSpec spec_;
  std::vector<torch::Tensor> params_;
};

/// FLO's inner loop: φ after `steps` steps of φ_j ← φ_j − α_j ⊙ ∇_j CE(f_φ(positives), success)
/// on the tensors j >= first_adapted (0: all; GoalNet::head_begin(): the head,
/// whose trunk output is then computed once). `alphas` match `theta` in count;
/// each is a scalar or of its tensor's shape, or with per_step_sizes() a
/// vector with step k's size at k (the last one for later steps). An
/// anchored head starts from shift 0 and ends with anchored_shift on the positives.
/// With create_graph the steps stay differentiable in θ and α (second-order
/// MAML); otherwise the gradients are constants. `loss_before`, when not null,
/// receives the loss at θ.
std::vector<torch::Tensor> adapt_to_positives(const GoalNet& net, const std::vector<torch::Tensor>& theta,
                                              const std::vector<torch::Tensor>& alphas, const torch::Tensor& positives,
                                              int steps, std::size_t first_adapted, bool create_graph,
                                              torch::Tensor* loss_before = nullptr);
/// adapt_to_positives of the head alone, from the positives' trunk output `positives_trunk` (GoalNet::trunk).
std::vector<torch::Tensor> adapt_head(const GoalNet& net, const std::vector<torch::Tensor>& theta,
                                      const std::vector<torch::Tensor>& alphas, const torch::Tensor& positives_trunk,
                                      int steps, bool create_graph, torch::Tensor* loss_before = nullptr);

/// `tensors` (one per parameter of `net`, in its order) paired with the parameters' names: the
/// NamedTensors a model file stores (intent/common/torch/model_archive.hpp, which this header does not include).
std::vector<std::pair<std::string, torch::Tensor>> named_tensors(const GoalNet& net,
                                                                 const std::vector<torch::Tensor>& tensors);
/// The step sizes `alphas` (one per parameter) named "alpha.<parameter name>", likewise.
std::vector<std::pair<std::string, torch::Tensor>> alpha_entries(const GoalNet& net,
                                                                 const std::vector<torch::Tensor>& alphas);

/// What a picture looks like before any network reads it, per image of a
/// [N × 3 × H × W] batch in [0, 1]: each channel's mean, standard deviation
/// and mean absolute difference between neighbouring pixels (grain), [N × 9].
/// The trunk's layer norms make it blind to much of this (uniform noise can
/// read like a textured table); the familiarity check looks at both.
torch::Tensor picture_statistics(const torch::Tensor& images);

/// The rows of a float [N × D] tensor (any layout), as N vectors of D.
std::vector<std::vector<float>> tensor_rows(const torch::Tensor& z);

/// `images` (8-bit BGR, image_px × image_px) as a float [N × 3 × px × px] RGB batch in [0, 1].
torch::Tensor image_batch(const std::vector<cv::Mat>& images);

}  // namespace intent::goals
