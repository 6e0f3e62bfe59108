#pragma once
// A Bayesian goal model over detected objects (DESIGN §5.1): from K positive
// scenes alone, a posterior over readable goal hypotheses — present(A),
// in-zone(A, z), near(A, B, ρ), offset(A, B, c, τ), where an object is a
// type, a colour or a shape, and conjunctions of two such atoms — and, for
// any scene, the log-odds that the goal holds there under the posterior
// predictive. Beside the hypotheses the posterior weighs a background (the
// positives are random scenes, no hypothesis of the grammar): its mass is
// what the model cannot explain, reported with which positives the top
// hypothesis leaves unexplained.
//
// Why this shape: each hypothesis names objects by type, so a type never seen
// in training is handled exactly like a trained one, and the relation is a
// parameter fitted to the positives' own detections rather than a
// prototype an inner loop must write; the size principle (a positive is
// 1/|h| times likelier under a hypothesis h that holds in a fraction |h| of
// random scenes) prefers the tightest hypothesis the positives agree on, so
// five offsets make an offset, not "A near B". What is meta-learned is a
// handful of scalars (PosteriorScalars), fitted on training concepts by the
// query cross-entropy (intent/goals/concept_posterior_fit.hpp).
//
// This header does not include LibTorch.

#include <array>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "intent/common/json_reader.hpp"
#include "intent/worlds/tabletop.hpp"

namespace intent::goals {

/// Zone classes of a detection: none, then each zone colour.
inline constexpr int kDetectionZones = worlds::kZoneColours + 1;

/// One object as a detector saw it.
struct Detection {
  double x = 0, y = 0;                                ///< centre, image px
  double weight = 1;                                  ///< probability that an object is there, [0, 1]
  std::array<double, worlds::kTabletopTypes> type{};  ///< probability of each object type (type = shape · 8 + colour)
  std::array<double, kDetectionZones> zone{};         ///< probability of each zone class under the centre
};
using SceneDetections = std::vector<Detection>;

/// The generator's own objects as detections: weight 1, one-hot type, the
/// zone under each centre. The input of the posterior's falsifier (an exact
/// detector) and of its tests.
SceneDetections exact_detections(const worlds::TabletopScene& scene);

/// The meta-learned scalars of the posterior.
struct PosteriorScalars {
  /// ε: the probability that a scene follows no hypothesis (a missed or
  /// mistyped detection); a positive then counts as a random scene. (0, 0.5].
  double noise = 0.02;
  /// Width of the soft boundaries of distances, px (detections' position noise). [0.05, 5].
  double softness_px = 0.5;
  /// Log prior of each family (present, zone, near, offset), up to a constant. Finite.
  std::array<double, 4> family_log_prior{0.0, 0.0, 0.0, 0.0};
  /// log-odds = scale · (log R(x) − relative · log R_max) + bias, R(x) =
  /// p(x | positives) / p(x) and R_max the ratio of a scene that meets the
  /// posterior's hypotheses perfectly: with relative > 0 the threshold
  /// follows how much a positive of this posterior can score (a present
  /// concept's positives score far less than an offset's). scale in (0, 100],
  /// relative in [-2, 2], bias finite.
  double scale = 1.0;
  double relative = 0.0;
  double bias = 0.0;
  /// The log prior of a conjunction's second atom beyond its own prior, [-30, 0]. Not meta-learned (the
  /// training concepts are single atoms, which would drive it to -30): chosen on training-split
  /// near-and-zone and single-atom goals (data/goals/README.md).
  double conjunction_log_prior = -4.5;

  /// Throws intent::Error naming the field for a value outside its range.
  void validate() const;
  nlohmann::json to_json() const;
  /// Reads and validates what to_json wrote; throws intent::Error naming the file and field.
  static PosteriorScalars from_json(const JsonField& field);
};

/// One goal hypothesis with its posterior.
struct Hypothesis {
  /// Family, A (and B, the zone colour); near: the distance ρ; offset: the
  /// target displacement (dx, dy) of A from B and the tolerance τ. A and B
  /// are object descriptors (a type, a colour or a shape).
  worlds::Concept concept;
  /// A conjunction's second atom: the goal holds where both do.
  std::optional<worlds::Concept> also;
  double log_size = 0.0;       ///< log |h|: log of the fraction of random scenes where h holds
  double log_posterior = 0.0;  ///< normalised over the posterior's hypotheses
};

/// Hypotheses that differ only in their continuous parameters, pooled: what a
/// person reads.
struct HypothesisSummary {
  worlds::Concept mean;                      ///< the posterior mean of ρ or of (dx, dy) and τ
  std::optional<worlds::Concept> also_mean;  ///< a conjunction's second atom, its parameters' mean
  double spread_px = 0;  ///< near: the sd of ρ; offset: the sd of the target displacement (rms over axes)
  double mass = 0;       ///< posterior probability of the group
  std::string text;      ///< e.g. "offset: red cross at (+12.1, -3.0) px ± 1.1 from the cyan ring (τ 4.0 px): 0.93"
};

/// What the posterior makes of its own positives.
struct Explanation {
  /// Per positive: whether the top group of hypotheses holds there: its membership averaged over the group's
  /// posterior is >= 0.1, a tenth of a scene that meets it fully (an object detected at a boundary counts, a
  /// missing one does not).
  std::vector<bool> explained;
  /// Per positive: why the top group, at its parameters' posterior mean, does not hold there, in words (an object not
  /// read, with what the likeliest detection reads as instead; or the zone, distance or displacement read);
  /// empty where the positive is explained. Empty altogether in a record written before there were reasons.
  std::vector<std::string> reasons;
  /// Per positive: whether some detection is confident (weight and top type probability >= 0.5).
  std::vector<bool> detected;
  /// p(the goal is a hypothesis of the grammar | positives), against the background. [0, 1].
  double confidence = 1.0;

  int explained_count() const;
  /// Whether a person should be told: a positive unexplained or undetected, or confidence < 0.5.
  bool warns() const;
  /// E.g. "explains 5/5 positives", "explains 4/5: positive 4 is not explained by the top hypothesis (4: no
  /// orange hexagon is read, the likeliest object reads as the orange circle with p(orange hexagon) 0.04)",
  /// with "; no object was confidently detected in positives 1 and 3" and "; confidence 0.02" as they apply.
  std::string text() const;
  nlohmann::json to_json() const;
  /// Throws intent::Error naming the file and field for a broken record.
  static Explanation from_json(const JsonField& field);
};

/// Which parts of the grammar a posterior weighs (each on by default); with
/// both off it is the posterior of types alone, as before the open grammar
/// (an ablation for `eval goal`'s posterior-types).
struct GrammarOptions {
  bool categories = true;    ///< colour and shape descriptors
  bool conjunctions = true;  ///< two-atom conjunctions
};

class ConceptPosterior {
 public:
  /// The posterior given `positives` (the detections of K >= 1 positive
  /// scenes). Candidate objects are the (at most 4) types, 2 colours and 2
  /// shapes the positives share best; conjunctions pair the atoms of the 12
  /// most probable groups; hypotheses with a posterior below e^-16 of the
  /// best are dropped and at most 4096 are kept. Throws intent::Error for no
  /// positives, no detection in any positive, or invalid scalars.
  static ConceptPosterior fit(const std::vector<SceneDetections>& positives, const PosteriorScalars& scalars,
                              const GrammarOptions& grammar = {});

  /// log(p(scene | positives) / p(scene)), the posterior predictive over the
  /// grammar's hypotheses (the background left out: it ranks no scene above
  /// another) against a random scene: finite.
  double log_predictive_ratio(const SceneDetections& scene) const;
  /// log R_max: the log predictive ratio of a scene in which every hypothesis holds fully.
  double log_ratio_max() const { return log_ratio_max_; }
  /// scale · (log_predictive_ratio − relative · log_ratio_max) + bias: the log-odds that the goal holds. Finite.
  double log_odds(const SceneDetections& scene) const;

  /// Most probable first.
  const std::vector<Hypothesis>& hypotheses() const { return hypotheses_; }
  /// The `top` most probable groups of hypotheses, most probable first.
  std::vector<HypothesisSummary> summary(std::size_t top = 5) const;
  const PosteriorScalars& scalars() const { return scalars_; }
  int positives() const { return positives_; }
  const Explanation& explanation() const { return explanation_; }
  /// The objects a person might move to reach the goal, as descriptors, the
  /// likeliest first: the top group's A, or for a conjunction the object both
  /// atoms name (near(A, B) ∧ zone(A, z): A); then a relation's other object
  /// (moving B also makes "A near B" hold). One or two, distinct.
  std::vector<int> subjects() const;

  nlohmann::json to_json() const;
  /// Reads what to_json wrote (a file without an explanation, written before
  /// there was one, reads as explaining every positive with confidence 1).
  /// Throws intent::Error naming the file and the field for a broken
  /// hypothesis table (unknown family, types out of range, parameters
  /// outside the family's range, non-finite or unnormalised masses).
  static ConceptPosterior from_json(const JsonField& field);

 private:
  /// Sets log_ratio_max_ and the groups from the hypotheses.
  void finish();
  /// Sets the explanation's per-positive flags (its confidence is set by fit).
  void explain(const std::vector<SceneDetections>& positives);

  PosteriorScalars scalars_;
  std::vector<Hypothesis> hypotheses_;
  int positives_ = 0;
  Explanation explanation_;
  double log_ratio_max_ = 0.0;
  /// Atoms that share family and objects share one candidate list per
  /// scene: atom_group_[i] holds the groups of hypothesis i's atoms (the
  /// second -1 for one atom), each represented by group_concept_.
  std::vector<std::array<int, 2>> atom_group_;
  std::vector<worlds::Concept> group_concept_;
};

}  // namespace intent::goals
