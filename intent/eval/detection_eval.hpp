#pragma once
// The detection benchmark (goal detect-eval): how well a cells trunk reads
// the objects of tabletop scenes — per object type, held out of
// meta-training or not: found, type, shape, colour and zone right, position
// error — and which types it mistakes for which. The concept posterior reads
// nothing else, so this is where its errors on held-out types come from.
// This header does not include LibTorch.

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "intent/goals/concept_posterior.hpp"
#include "intent/worlds/tabletop.hpp"

namespace intent::eval {

struct DetectionEvalConfig {
  std::string prior;         ///< a goal model with a cells trunk (a posterior prior or a FLO prior)
  int scenes_per_type = 16;  ///< scenes per object type: a test-split random scene whose first object is that type
  std::uint64_t seed = 1;
  /// A detection is an object's when its weight is at least 0.5 and its
  /// centre lies within this many px of the object's (matched nearest first, each once).
  double match_px = 4.0;

  /// Throws intent::Error naming the option for an empty prior, scenes_per_type outside 1..1000 or
  /// match_px outside (0, 16].
  void validate() const;
};

/// What the detections say of a set of objects (one type, or a pool of types).
struct DetectionTally {
  int objects = 0;
  int found = 0;                ///< matched by a detection
  int type_right = 0;           ///< found, and the most probable type is the object's
  int shape_right = 0;          ///< found, and the most probable shape (type probabilities summed over colours) is its
  int colour_right = 0;         ///< likewise for colours
  int zone_right = 0;           ///< found, and the most probable zone class is the one under its centre
  double type_probability = 0;  ///< Σ over found objects of the probability given to the object's type
  double position_error = 0;    ///< Σ over found objects of the centre error, px

  void add(const DetectionTally& other);
  /// Shares of `objects` (a missed object counts as wrong); NaN for none.
  double recall() const;
  double type_accuracy() const;
  double shape_accuracy() const;
  double colour_accuracy() const;
  double zone_accuracy() const;
  /// Means over the found objects; NaN for none.
  double mean_type_probability() const;
  double mean_position_error() const;
};

struct DetectionEvalReport {
  std::array<DetectionTally, worlds::kTabletopTypes> per_type{};
  /// confusions[t][u]: found objects of type t read as type u (t ≠ u counts as an error).
  std::array<std::array<int, worlds::kTabletopTypes>, worlds::kTabletopTypes> confusions{};
  /// zone_confusions[z][y]: found objects whose centre lies in zone class z (0 none, 1 + zone colour) read as y.
  std::array<std::array<int, goals::kDetectionZones>, goals::kDetectionZones> zone_confusions{};
  int scenes = 0;
  int false_detections = 0;  ///< detections of weight ≥ 0.5 matched to no object

  /// per_type pooled over the held-out types (true) or the training types (false).
  DetectionTally pooled(bool held_out) const;

  struct Confusion {
    int truth, read_as, count;
  };
  /// The off-diagonal confusions, most frequent first (ties by type), at most `limit`.
  std::vector<Confusion> top_confusions(std::size_t limit) const;
};

/// Scores `detections` (one list per scene) against `scenes`' objects and
/// adds them to `report`. Throws intent::Error when the sizes differ.
void score_detections(const std::vector<worlds::TabletopScene>& scenes,
                      const std::vector<goals::SceneDetections>& detections, double match_px,
                      DetectionEvalReport& report);

/// The benchmark's scenes: for each of the 64 types in order,
/// scenes_per_type test-split random scenes whose first object is recast as
/// that type; deterministic in the seed.
std::vector<worlds::TabletopScene> detection_eval_scenes(const DetectionEvalConfig& config);

/// Loads the prior, renders detection_eval_scenes and scores its trunk's
/// detections. Throws intent::Error for an invalid config or a prior without a
/// cells trunk.
DetectionEvalReport evaluate_detections(const DetectionEvalConfig& config);

}  // namespace intent::eval
