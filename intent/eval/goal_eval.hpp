#pragma once
// The FLO meta-test protocol (DESIGN §5): for each held-out concept, K
// positives; each method scores a balanced query set of fresh positives and
// negatives (half hard, half random); accuracy, ROC-AUC, and ROC-AUC against
// the hard negatives alone, per concept.
// This header does not include LibTorch.

#include <cstdint>
#include <functional>
#include <limits>
#include <string>
#include <vector>

#include "intent/goals/metrics.hpp"

namespace intent::eval {

struct GoalEvalConfig {
  std::string prior;      ///< FLO prior, for flo
  std::string posterior;  ///< posterior prior (goal posterior-prior), for posterior and posterior-exact
  /// The prior's net before meta-training, for trunk-distance and trunk-head
  /// (empty: prior + ".pretrained.pt", as goal meta-train writes it; on an
  /// image set, the prior itself where that file does not exist).
  std::string pretrained;
  std::string autoencoder;  ///< for embedding
  int concepts = 32;        ///< per family
  std::vector<int> shots{1, 5, 10};
  /// present, zone, near, offset; FAMILY-colour, FAMILY-shape; near-and-zone; between, left-of, pair;
  /// noise, blurred, recoloured (eval/goal_families.hpp).
  std::vector<std::string> families{"present", "zone", "near", "offset"};
  /// posterior (the concept posterior over the posterior prior's
  /// detections); posterior-exact (the same posterior on the generator's own
  /// objects: the ceiling a perfect detector would give, never a method);
  /// posterior-types (the posterior of types alone, without categories and
  /// conjunctions: the grammar before it was opened, an ablation); flo; trunk-distance (nearest positive in the
  /// pretrained net's embedding); trunk-head (the pretrained net's head fitted on the positives against
  /// scratch_negatives random scenes); pixel; embedding (autoencoder); scratch; oracle. The first is the reference of
  /// the paired table.
  std::vector<std::string> methods{"flo", "trunk-distance", "trunk-head", "pixel", "embedding", "scratch", "oracle"};
  std::string split = "test";
  int query = 20;              ///< positives and as many negatives per concept
  int steps = -1;              ///< FLO adaptation steps; -1: as chosen in training
  int scratch_negatives = 20;  ///< random scenes scratch and trunk-head train against
  int head_steps = 100;        ///< trunk-head: full-batch Adam steps ...
  double head_lr = 0.03;       ///< ... of this size
  std::uint64_t seed = 1;
  /// The posterior methods' PosteriorScalars::conjunction_log_prior instead of the prior's (NaN: the prior's):
  /// how it is chosen on training-split goals.
  double conjunction_log_prior = std::numeric_limits<double>::quiet_NaN();
  /// An image set (intent/goals/image_set.hpp) whose concepts of `split`
  /// (train, validation or test) are evaluated instead of generated goals
  /// ("": none); `families` are not used (a row's family is its concept's name). Each
  /// concept runs `episodes` draws of K support positives and a query of
  /// `query` other positives and as many of its negatives; scratch and
  /// trunk-head train against scratch_negatives pictures of the train
  /// concepts. Methods: flo, trunk-distance, trunk-head, pixel, scratch.
  std::string image_set;
  int episodes = 20;
  /// When set, called for every row with its method, K, its query's scores (as the row's metrics read
  /// them: log-odds, probabilities or distances) and labels: what goal calibrate fits to.
  std::function<void(const std::string& method, int shots, const std::vector<double>& scores,
                     const std::vector<int>& labels)>
      on_scores;

  /// Throws intent::Error naming the option for an unknown method or family,
  /// a method without its model file, or shots outside 1..50.
  void validate() const;
};

struct GoalEvalRow {
  std::string method, family, concept_spec;
  int shots = 0;
  int concept_index = 0;
  int held_out_type = 0;  ///< the goal's object A, a descriptor (what CIs cluster by; noise: the goal's index)
  double accuracy = 0.0;
  double auc = 0.0;
  double auc_hard = 0.0;  ///< positives against the hard negatives alone
  /// 1 when goal learn would warn about the positives, else 0: for posterior and posterior-types, the
  /// explanation check (goals::Explanation::warns) or the prior's familiarity check
  /// (goals::FamiliarityCheck::warns); for posterior-exact, the explanation check alone; for flo, the
  /// familiarity check. -1 for the other methods and for a flo prior without a familiarity record.
  double flagged = -1;
  /// posterior methods: 1 when the top hypothesis names the goal's atoms (parameters aside), else 0; -1 for
  /// the rest and for goals outside the grammar.
  double named = -1;
  /// The query's predicted probabilities against its labels (posterior, flo and trunk-head: the sigmoid of
  /// their log-odds; scratch and oracle: their probabilities); empty for the distance baselines, which
  /// only rank.
  goals::CalibrationBins calibration;
  /// calibration's expected calibration error over this concept's query; -1 where it is empty.
  double calibration_error = -1;
};

/// Runs the protocol; shows progress on stderr. The query negatives are
/// query/2 hard ones (worlds::sample_hard_negative) and the rest random
/// scenes where the concept does not hold. Scores are log-odds where a
/// method has them (posterior, flo, trunk-head), so that AUCs do not tie
/// where p rounds to 1. Accuracy thresholds: posterior, flo, trunk-head and
/// scratch at p = 0.5; the distance baselines, which have no calibrated
/// threshold, at the median query score (they are told the query set is
/// balanced).
std::vector<GoalEvalRow> evaluate_goals(const GoalEvalConfig& config);

}  // namespace intent::eval
