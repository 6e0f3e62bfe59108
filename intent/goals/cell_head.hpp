#pragma once
// The object-centric part of the "cells" goal net: a dense read-out of the
// trunk's 16 × 16 feature map says, per 4-px cell, whether an object's centre
// lies there and what shape, colour and zone it has; the strongest cells
// become detections; the head scores detections (unary: type, type in zone)
// and ordered pairs of them (the first's type at a displacement from the
// second) and pools both with log-sum-exp.
//
// Why this shape: a never-seen shape–colour pair still has sharp shape and
// colour read-outs (each was trained with other partners), and their outer
// product is a one-hot of its own, so one gradient step on positives binds
// the pair; the displacement features give offsets and distances the
// resolution that pooled keypoints lack.
//
// Includes LibTorch: include this only from the torch translation units.

#include <vector>

#include <torch/types.h>

#include "intent/goals/concept_posterior.hpp"
#include "intent/goals/goal_net_spec.hpp"
#include "intent/worlds/tabletop.hpp"

namespace intent::goals::cells {

inline constexpr int kGrid = 16;     ///< feature-map side (64-px images)
inline constexpr int kCellPx = 4;    ///< image px per cell
inline constexpr int kReadout = 24;  ///< read-out channels, in the order below
inline constexpr int kObjectness = 0, kShape = 1, kColour = 9, kZone = 17, kOffset = 22;
inline constexpr int kZoneClasses = kDetectionZones;  ///< none, then the zone colours
inline constexpr int kDetections = 6;                 ///< cells kept per image (scenes hold 2–4 objects)
inline constexpr int kTypeZone = worlds::kTabletopTypes * kZoneClasses;

/// The displacement features of a pair: kBumpFeatures = a 25 × 25 grid of
/// Gaussian bumps (2 px apart, σ 1.5 px) over displacements of ±24 px, then
/// kDistanceFeatures = 21 soft steps "closer than ρ" for ρ = 10 … 30 px.
inline constexpr int kBumpFeatures = 25 * 25, kDistanceFeatures = 21;
int relation_feature_count();

struct Detections {
  torch::Tensor log_weight;  ///< [N × D] log σ(objectness) of each detection
  torch::Tensor type;        ///< [N × D × 64] outer product of its shape and colour probabilities
  torch::Tensor zone;        ///< [N × D × kZoneClasses] zone probabilities under the detection (none first)
  torch::Tensor type_zone;   ///< [N × D × 64·kZoneClasses] the type times the zone probabilities
  torch::Tensor position;    ///< [N × D × 2] centre, image px
};

/// The kDetections cells of `readout` [N × kReadout × kGrid × kGrid] with the
/// highest objectness among its 3 × 3 local maxima. The choice of cells is
/// not differentiated; everything read at them is.
Detections detect(const torch::Tensor& readout);

/// The detections of each image, for the concept posterior: those with an
/// object probability of at least `min_weight`, in `detect`'s order.
std::vector<SceneDetections> scene_detections(const Detections& detections, double min_weight = 0.05);

/// [N × D × D × side²] Gaussian bumps (σ `sigma` px) of the displacements
/// `delta` [N × D × D × 2] (px) at centres on a side × side grid `step` px
/// apart, centred on 0, x fastest.
torch::Tensor displacement_bumps(const torch::Tensor& delta, int side, double step, double sigma);

/// [N × D × D × relation_feature_count()] features of the displacements
/// position_i − position_j (px) of `position` [N × D × 2].
torch::Tensor relation_features(const torch::Tensor& position);

/// What trains a head tensor.
enum class HeadRole {
  Prototype,    ///< starts at zero and only the inner loop moves it (see GoalNet::meta_trained)
  MetaTrained,  ///< the outer loop trains it; the inner loop may (pooled head's bias)
  Constant,     ///< neither: set when the prior is made or when it adapts (anchored head)
};

/// [1 × D × D] in `like`'s options: 0 off the diagonal, -1e4 on it (added to
/// pair scores: no detection pairs with itself).
torch::Tensor self_pair_mask(const torch::Tensor& like);

/// The head's tensors, in order, with their shapes.
struct HeadTensor {
  const char* name;
  std::vector<std::int64_t> shape;
  HeadRole role;
  double initial;  ///< every entry's initial value
  /// Prototypes: the initial inner step size, in units of FloConfig::inner_lr
  /// (the displacement features are larger than the type features); 0 for the rest.
  double step_scale;
};
/// The tensors of `head` (pooled: below; anchored: intent/goals/anchored_head.hpp).
std::vector<HeadTensor> head_tensors(CellHead head = CellHead::Pooled);

/// The "success" logit [N] of `detections` under the head tensors `head`
/// (in head_tensors() order): bias + LME_i(u_i) + LME_{i≠j}(p_ij),
/// LME the log-mean-exp under the detection weights w_i (pairs w_i·w_j),
/// u_i linear in type and type-in-zone, p_ij = first·type_i + second·type_j
/// + type_iᵀ·R·φ(x_i − x_j) + type_jᵀ·R₂·φ(x_i − x_j). With the prototypes at
/// zero the logit is the bias.
torch::Tensor head_logit(const Detections& detections, const std::vector<torch::Tensor>& head);

/// An order-free embedding [N × (64·kZoneClasses + 64·Φ)] of the detections:
/// Σ_i w_i type_zone_i and Σ_{i≠j} w_i w_j type_i ⊗ φ(x_i − x_j), the
/// features the head is linear in before pooling.
torch::Tensor pooled_embedding(const Detections& detections);

/// Per-cell targets of the read-out for `scenes` (what the generator knows).
struct DenseTargets {
  torch::Tensor objectness;  ///< [N × 256] float: 1 at the cell of each object's centre
  torch::Tensor shape;       ///< [N × 256] int64: the shape of the object a cell belongs to, -1 for none
  torch::Tensor colour;      ///< [N × 256] int64, likewise
  torch::Tensor zone;        ///< [N × 256] int64: 0 none, 1 + zone colour (at the object's centre on its cells)
  torch::Tensor offset;      ///< [N × 2 × 256] float: object centre − cell centre, in cells
  torch::Tensor owned;       ///< [N × 256] float: 1 where a cell belongs to an object
};
/// A cell belongs to the nearest object whose centre cell is within one cell of it (max-norm).
DenseTargets dense_targets(const std::vector<worlds::TabletopScene>& scenes);

/// Which terms dense_loss sums: all; all but colour and zone (for
/// recoloured images, whose colours are no longer the targets'); or all but
/// shape (when shapes are learned from recoloured images alone).
enum class DenseTerms { All, ColourFree, ShapeFree };

/// The supervised loss of `readout` against `targets`: objectness BCE
/// (positives weighted 4×), shape, colour and zone cross-entropy, smooth-L1
/// offsets on owned cells; with `object_zone_weight` > 0 (and a zone term),
/// plus that times the zone cross-entropy over owned cells alone (objects are
/// few of the cells, and those in zones fewer: the plain mean reads them as
/// "no zone").
torch::Tensor dense_loss(const torch::Tensor& readout, const DenseTargets& targets, DenseTerms terms = DenseTerms::All,
                         double object_zone_weight = 0.0);

}  // namespace intent::goals::cells
