#pragma once
// Whether pictures look like those a goal prior was trained on: the prior's
// trunk embeds them, and their distance from the training images' embeddings
// is ranked among held-out training images' own. A few positives from
// elsewhere (noise, another camera, another domain) would otherwise get a
// confident goal. Torch-free.

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "intent/common/json_reader.hpp"

namespace intent::goals {

/// What an image's embedding distance means next to the training images'.
struct FamiliarityCheck {
  /// The share of held-out training images whose distance is at least the
  /// positives' median distance: near 1 for typical positives, near 0 for
  /// positives farther than nearly every training image.
  double confidence = 1.0;
  /// Per image: whether it lies no farther than the farthest held-out
  /// training image.
  std::vector<bool> familiar;
  /// Whether a person should be told: confidence below kUnfamiliarConfidence or an image unfamiliar.
  bool warns() const;
  /// "the positives look like the training images (confidence 0.62)", or
  /// what does not, naming positives by their 1-based place.
  std::string text() const;
  nlohmann::json to_json() const;
};

/// Below this confidence the positives as a whole are called unlike the training images.
inline constexpr double kUnfamiliarConfidence = 0.05;

/// The training images' embedding statistics a goal prior stores.
struct Familiarity {
  std::vector<double> mean, scale;  ///< per embedding dimension (scale > 0)
  std::vector<double> reference;    ///< the held-out training images' distances, ascending

  /// Fits mean and scale on `fit` and ranks `held_out` (rows of one length;
  /// both non-empty). Throws intent::Error for empty or ragged rows.
  static Familiarity fit(const std::vector<std::vector<float>>& fit, const std::vector<std::vector<float>>& held_out);
  /// The root-mean-square standardised distance of `row` from the mean.
  /// Throws intent::Error for a row of another length.
  double distance(const std::vector<float>& row) const;
  /// The check of `rows` (one or more embeddings). Throws as distance does, and for no rows.
  FamiliarityCheck check(const std::vector<std::vector<float>>& rows) const;

  nlohmann::json to_json() const;
  /// Throws intent::Error naming the file and field for a malformed record.
  static Familiarity from_json(const JsonField& field);
};

}  // namespace intent::goals
