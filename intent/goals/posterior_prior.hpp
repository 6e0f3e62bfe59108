#pragma once
// Making a posterior prior (DESIGN §5.1): a cells net's trunk, whose
// detections the concept posterior reads, and the posterior's scalars
// meta-learned on training concepts (intent/goals/concept_posterior_fit.hpp).
// This header does not include LibTorch.

#include <cstdint>
#include <vector>

#include <nlohmann/json.hpp>

#include "intent/goals/concept_posterior_fit.hpp"
#include "intent/goals/flo.hpp"

namespace intent::goals {

struct PosteriorPriorConfig {
  int concepts = 32;          ///< training concepts per family (present, zone, near, offset)
  std::vector<int> shots{5};  ///< K support positives: concept i of a family has shots[i mod |shots|]
  int query = 8;              ///< query positives and as many negatives (half hard, half random) per concept
  std::uint64_t seed = 0;
  PosteriorFitOptions fit;
  PosteriorScalars start;  ///< where the coordinate search starts

  /// Throws intent::Error naming the parameter for a value out of range.
  void validate() const;
  nlohmann::json to_json() const;
};

struct PosteriorPriorResult {
  GoalClassifier prior;  ///< trunk's net with the fitted scalars; its metadata records the fit
  PosteriorFitResult fit;
};

/// Draws the training concepts (train split, the families in turn), detects
/// their scenes' objects with `trunk`, and fits the scalars. Shows progress
/// on stderr. Throws intent::Error for a convnet trunk or a bad configuration.
PosteriorPriorResult make_posterior_prior(const GoalClassifier& trunk, const PosteriorPriorConfig& config);

}  // namespace intent::goals
