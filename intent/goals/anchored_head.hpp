#pragma once
// FLO's anchored head over a cells net's detections (intent/goals/cell_head.hpp).
//
// The pooled head scores every ordered pair of detections, so a positive's
// step on the relation prototypes is spread over pairs that have nothing to
// do with the goal, and bumps (625 features) and distance steps (21) share
// one step size. Here:
// - a subject distribution a = softmax(u + log w) over the detections, u the
//   adapted unary scores, picks the goal's object A; only pairs with the
//   subject are pooled (its partners j, under their weights);
// - a partner is scored by its type, and its type bound to the displacement
//   (bumps) and to the distance (steps), each with its own tensor and step
//   size; the step sizes are per inner step;
// - every prototype's feature is centred on its mean over random scenes
//   (E(x) subtracts ⟨P, M⟩, M = ∇_P of the mean pooled score at P = 0), so
//   the first step on positives moves only along what they share beyond
//   what any scene shows: the size principle, for a gradient step;
// - after adaptation the logit is bias − threshold + scale·(E(x) − relative·Ē),
//   Ē the support's mean evidence: the threshold sits relative to how well
//   the adapted head explains its own positives.
//
// Includes LibTorch: include this only from the torch translation units.

#include <vector>

#include <torch/types.h>

#include "intent/goals/cell_head.hpp"

namespace intent::goals::cells {

/// Coarse displacement bumps: a 13 × 13 grid 4 px apart over ±24 px, σ 3 px,
/// so that five positives of an offset span its tolerance disc rather than
/// five points of it (the fine bumps' σ is 1.5 px).
inline constexpr int kCoarseBumpSide = 13, kCoarseBumpFeatures = kCoarseBumpSide * kCoarseBumpSide;
inline constexpr double kCoarseBumpStep = 4.0, kCoarseBumpSigma = 3.0;

/// [N × D × D × kCoarseBumpFeatures] coarse bumps of the displacements position_i − position_j.
torch::Tensor coarse_bumps(const torch::Tensor& position);

/// The anchored head's tensors, in this order: the prototypes
/// unary_type [64], unary_type_zone [64·kZoneClasses], pair_second [64],
/// pair_bumps [64 × kBumpFeatures], pair_coarse_bumps [64 × kCoarseBumpFeatures],
/// pair_distance [64 × kDistanceFeatures];
/// the meta-trained scalars bias (−1), scale (1), relative (0) and threshold
/// (0); the constants background.PROTOTYPE (the prototypes' shapes: M) and
/// shift [1] (0 in a prior; set by anchored_shift when it adapts).
std::vector<HeadTensor> anchored_head_tensors();

/// Indices into the anchored head's tensors.
enum AnchoredTensor : int {
  kUnaryType,
  kUnaryTypeZone,
  kPairSecond,
  kPairBumps,
  kPairCoarseBumps,
  kPairDistance,
  kAnchoredPrototypes,
  kBias = kAnchoredPrototypes,
  kScale,
  kRelative,
  kThreshold,
  kBackground,  ///< the first of kAnchoredPrototypes background means, in the prototypes' order
  kShift = kBackground + kAnchoredPrototypes,
  kAnchoredTensors,
};

/// The subject distribution [N × D]: softmax over detections of u_i + log w_i.
torch::Tensor subject_weights(const Detections& detections, const std::vector<torch::Tensor>& head);

/// The evidence E [N]: the unary scores' log-mean-exp under the detection
/// weights, plus Σ_i a_i · (log-mean-exp over partners j ≠ i of the pair
/// score), minus Σ_k ⟨P_k, M_k⟩. 0 with the prototypes at zero.
torch::Tensor anchored_evidence(const Detections& detections, const std::vector<torch::Tensor>& head);

/// The "success" logit [N]: bias + scale·E − shift.
torch::Tensor anchored_logit(const Detections& detections, const std::vector<torch::Tensor>& head);

/// The background means M_k (one per prototype, of its shape): the gradient
/// of the mean pooled score of `background` (random scenes' detections, N ≥ 1)
/// with respect to each prototype at zero. Not differentiable.
std::vector<torch::Tensor> background_means(const Detections& background);

/// The shift [1] of a head adapted to `support` (the positives' detections):
/// relative·scale·mean(E(support)) + threshold; differentiable in `head`.
torch::Tensor anchored_shift(const Detections& support, const std::vector<torch::Tensor>& head);

}  // namespace intent::goals::cells
