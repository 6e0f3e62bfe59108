#pragma once
// Whether pictures look like those a goal prior was trained on: a picture is
// described (by the prior's trunk, or by its own colour statistics: the
// caller's choice of view), and its distance to its nearest training
// pictures is ranked among held-out training pictures' own (a
// nearest-neighbour test: Sun et al. 2022). A few positives from elsewhere
// (noise, another camera, another domain) would otherwise get a confident
// goal. Torch-free.

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "intent/common/json_reader.hpp"

namespace intent::goals {

/// Below this confidence the positives as a whole are called unlike the training images.
inline constexpr double kUnfamiliarConfidence = 0.05;
/// Above this share of unfamiliar images a check warns whatever its confidence.
inline constexpr double kUnfamiliarShare = 0.25;

/// What an image's embedding distance means next to the training images'.
struct FamiliarityCheck {
  /// The share of held-out training images whose distance is at least the
  /// positives' median distance: near 1 for typical positives, near 0 for
  /// positives farther than nearly every training image.
  double confidence = 1.0;
  /// Per image: whether it lies no farther than the farthest held-out
  /// training image.
  std::vector<bool> familiar;
  /// Whether a person should be told: confidence below kUnfamiliarConfidence, or more than
  /// kUnfamiliarShare of the images unfamiliar (one in a few hundred training-like images lies past
  /// the farthest held-out one by chance; text() still names it).
  bool warns() const;
  /// "the positives look like the training images (confidence 0.62)", or
  /// what does not, naming positives by their 1-based place.
  std::string text() const;
  nlohmann::json to_json() const;
};

/// Both checks at once: the lower confidence, and an image familiar only where both call it so.
/// Throws intent::Error when they are of different image counts.
FamiliarityCheck both(const FamiliarityCheck& a, const FamiliarityCheck& b);

/// Neighbours an image's distance averages over.
inline constexpr std::size_t kFamiliarityNeighbours = 3;

/// The training images' embeddings a goal prior stores, and how far
/// held-out training images lie from them.
struct Familiarity {
  std::vector<double> mean, scale;        ///< per embedding dimension (scale > 0)
  std::vector<std::vector<double>> bank;  ///< training images' embeddings, standardised (to 0.001)
  std::vector<double> reference;          ///< the held-out training images' distances, ascending

  /// Standardises by `fit`'s mean and scale, keeps `fit` as the bank and
  /// ranks `held_out` (rows of one length; `fit` at least
  /// kFamiliarityNeighbours rows, `held_out` one). Throws intent::Error for
  /// too few or ragged rows.
  static Familiarity fit(const std::vector<std::vector<float>>& fit, const std::vector<std::vector<float>>& held_out);
  /// The mean root-mean-square standardised distance of `row` to its
  /// kFamiliarityNeighbours nearest bank rows: a picture unlike every
  /// training image is far from all of them, wherever the mean lies. Throws
  /// intent::Error for a row of another length.
  double distance(const std::vector<float>& row) const;
  /// (row − mean) / scale. Throws intent::Error for a row of another length.
  std::vector<double> standardised(const std::vector<float>& row) const;
  /// The check of `rows` (one or more embeddings). Throws as distance does, and for no rows.
  FamiliarityCheck check(const std::vector<std::vector<float>>& rows) const;

  nlohmann::json to_json() const;
  /// Throws intent::Error naming the file and field for a malformed record.
  static Familiarity from_json(const JsonField& field);
};

}  // namespace intent::goals
