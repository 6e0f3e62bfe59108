#pragma once
// Reward models for MandRIL (DESIGN §3): a task observation -> one reward per
// state. Written functionally, r = f(params, observation), so that MAML can
// evaluate them at adapted parameters φ = θ - α∇L without copying modules.
//
// Includes LibTorch: include this only from the torch translation units.

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include <torch/types.h>
#include <nlohmann/json.hpp>

#include "intent/common/torch/model_archive.hpp"
#include "intent/irl/mandril/model_spec.hpp"

#include "intent/worlds/grid_world.hpp"

namespace intent::irl::mandril {

/// What a model sees of one environment.
struct Observation {
  torch::Tensor features;  ///< [S × F] double: one-hot terrain and object type
  torch::Tensor image;     ///< [3 × H × W] double in [0, 1], RGB: sprite scenes only
};
/// The observation of `scene`: features always, the 10-px rendering for sprite scenes.
Observation observe(const worlds::GridScene& scene);
/// The observation of an MDP: its per-state features (no image).
Observation observe(const worlds::TabularMdp& mdp);

/// A reward model's architecture and parameters θ (double, requiring grad).
///
/// CNN: on pixels - 0.5, conv k=cell_px stride=cell_px (one 32-d embedding per cell), ReLU,
/// conv 3×3 (hidden), ReLU, conv 3×3 (hidden), ReLU, conv 1×1 -> 1: receptive
/// field 5×5 cells, output N×N.
/// Typed: r = terrain·w + o·(b + u·type) on the one-hot features (u zero in the prior).
/// TypedPixels: the same head on what a per-cell read-out (four towers of conv
/// k=cell_px, ReLU, 1×1, ReLU, 1×1) sees: terrain probabilities, objectness o and the outer
/// product of the shape, colour and pattern probabilities (100 type columns).
/// Cell: the same per-cell embedding e (hidden wide), then 1×1 layers only on
/// [e, e ⊙ mean over cells of e], ReLU, 1×1 (hidden), ReLU, 1×1 -> 1: a cell's
/// reward reads its own pixels and how much of the scene looks like it, never
/// its neighbours (a rearrangement moves every neighbourhood).
class RewardModel {
 public:
  /// Parameters initialised from `seed` (PyTorch's default init: uniform in
  /// ±1/sqrt(fan_in)). Throws intent::Error for an inconsistent spec.
  RewardModel(const ModelSpec& spec, std::uint64_t seed);
  /// A model with the given parameters (shapes checked against the spec).
  RewardModel(const ModelSpec& spec, std::vector<torch::Tensor> params);

  const ModelSpec& spec() const { return spec_; }
  std::vector<torch::Tensor>& parameters() { return params_; }
  const std::vector<torch::Tensor>& parameters() const { return params_; }
  std::vector<std::string> parameter_names() const;
  std::int64_t parameter_count() const;
  /// Architecture and parameter counts, recorded in saved models.
  nlohmann::json describe() const;

  /// [S] rewards at parameters `params` (θ or an adapted φ, same shapes).
  /// Throws intent::Error when the observation does not fit the spec.
  torch::Tensor forward(const std::vector<torch::Tensor>& params, const Observation& obs) const;
  torch::Tensor forward(const Observation& obs) const { return forward(params_, obs); }

  /// typed, typed-pixels: [S × (n_terrain + 1 + types)] what the head reads,
  /// [terrain, o, o·τ] per cell (one-hot, or the read-out's probabilities),
  /// so that the reward is this times [w; b; u]: the head's exact Jacobian.
  /// Throws intent::Error for another architecture or an observation that does not fit.
  torch::Tensor typed_features(const std::vector<torch::Tensor>& params, const Observation& obs) const;
  /// typed-pixels: the first kReadoutTensors parameters are the per-cell
  /// read-out, trained on training sprites (pretrain_readout) and then fixed.
  static constexpr std::size_t kReadoutTensors = 24;
  /// typed-pixels: the read-out's attribute logits after terrain and
  /// objectness: shape, colour, pattern, as worlds::SpriteLook numbers them.
  static constexpr std::array<std::int64_t, 3> kAttributeWidths{5, 5, 4};
  /// typed-pixels: [S × (n_terrain + 15)] the read-out's logits per cell
  /// (row-major cells): terrain, objectness, then the sprite's shape (5),
  /// colour (5) and pattern (4) as worlds::SpriteLook numbers them. Throws
  /// intent::Error for another architecture or an observation without the image.
  torch::Tensor readout_logits(const std::vector<torch::Tensor>& params, const Observation& obs) const;

 private:
  void check_image(const Observation& obs) const;  // throws unless obs holds the image this model reads
  // What a typed head reads per cell: terrain [S × n_terrain], objectness o [S], type code τ [S × types].
  struct TypedParts {
    torch::Tensor terrain, object, type;
  };
  TypedParts typed_parts(const std::vector<torch::Tensor>& params, const Observation& obs) const;
  ModelSpec spec_;
  std::vector<torch::Tensor> params_;
};

/// Writes a LibTorch archive holding the parameters, a JSON "metadata" entry
/// (the architecture, plus `metadata`), and any extra named tensors;
/// atomically (temp file + rename). Throws intent::Error on I/O failure.
void save_model(const std::string& path, const RewardModel& model, const nlohmann::json& metadata,
                const NamedTensors& extra = {});

struct LoadedModel {
  RewardModel model;
  nlohmann::json metadata;
  NamedTensors extra;
};
/// Reads what save_model wrote, extra tensors included (sorted by name).
/// Throws intent::Error naming the file for a missing, truncated or corrupted
/// archive, a wrong kind of archive, or parameters that do not match the
/// recorded architecture.
LoadedModel load_model(const std::string& path);

}  // namespace intent::irl::mandril
