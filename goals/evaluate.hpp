#pragma once
// The FLO meta-test protocol (DESIGN §5): for each held-out concept, K
// positives; each method scores a balanced query set of fresh positives and
// negatives (half hard, half random); accuracy and ROC-AUC per concept.
// This header does not include LibTorch.

#include <cstdint>
#include <string>
#include <vector>

namespace intent::goals {

struct GoalEvalConfig {
  std::string prior;        ///< FLO prior, for flo
  std::string autoencoder;  ///< for embedding
  int concepts = 32;        ///< per family
  std::vector<int> shots{1, 5, 10};
  std::vector<std::string> families{"present", "zone", "near", "offset"};
  std::vector<std::string> methods{"flo", "pixel", "embedding", "scratch", "oracle"};
  std::string split = "test";
  int query = 20;              ///< positives and as many negatives per concept
  int steps = -1;              ///< FLO adaptation steps; -1: as chosen in training
  int scratch_negatives = 20;  ///< random scenes the scratch classifier trains against
  std::uint64_t seed = 1;

  /// Throws intent::Error naming the option for an unknown method or family,
  /// a method without its model file, or shots outside 1..50.
  void validate() const;
};

struct GoalEvalRow {
  std::string method, family, concept_spec;
  int shots = 0;
  int concept_index = 0;
  double accuracy = 0.0;
  double auc = 0.0;
};

/// Runs the protocol; shows progress on stderr. Accuracy thresholds: FLO and
/// scratch at p = 0.5; the distance baselines, which have no calibrated
/// threshold, at the median query score (they are told the query set is balanced).
std::vector<GoalEvalRow> evaluate_goals(const GoalEvalConfig& config);

}  // namespace intent::goals
