#include "intent/eval/goal_eval.hpp"

#include <algorithm>
#include <optional>

#include "intent/common/error.hpp"
#include "intent/common/progress.hpp"
#include "intent/goals/baselines.hpp"
#include "intent/goals/flo.hpp"
#include "intent/goals/metrics.hpp"
#include "intent/worlds/tabletop.hpp"

namespace intent::eval {

using goals::accuracy;
using goals::Autoencoder;
using goals::ConceptPosterior;
using goals::embedding_distance_scores;
using goals::exact_detections;
using goals::GoalClassifier;
using goals::median;
using goals::nearest_positive_scores;
using goals::pixel_distance_scores;
using goals::SceneDetections;
using goals::scratch_scores;
using goals::ScratchConfig;

void GoalEvalConfig::validate() const {
  for (const std::string& m : methods)
    if (m != "posterior" && m != "posterior-exact" && m != "flo" && m != "trunk-distance" && m != "trunk-head" &&
        m != "pixel" && m != "embedding" && m != "scratch" && m != "oracle")
      throw Error("", "methods",
                  "expected posterior, posterior-exact, flo, trunk-distance, trunk-head, pixel, embedding, scratch or "
                  "oracle, got '" +
                      m + "'");
  auto uses = [&](const char* m) { return std::find(methods.begin(), methods.end(), m) != methods.end(); };
  if ((uses("posterior") || uses("posterior-exact")) && posterior.empty())
    throw Error("", "posterior", "the posterior methods need a posterior prior (goal posterior-prior)");
  if (uses("flo") && prior.empty()) throw Error("", "prior", "the flo method needs a prior");
  if ((uses("trunk-distance") || uses("trunk-head")) && prior.empty() && pretrained.empty())
    throw Error("", "pretrained", "the trunk methods need the pretrained net (or a prior, beside which it lies)");
  if (head_steps < 1) throw Error("", "head_steps", "expected an integer >= 1");
  if (!(head_lr > 0)) throw Error("", "head_lr", "expected a positive number");
  if (uses("embedding") && autoencoder.empty())
    throw Error("", "autoencoder", "the embedding method needs an autoencoder");
  if (methods.empty()) throw Error("", "methods", "expected at least one method");
  if (families.empty()) throw Error("", "families", "expected at least one family");
  for (const std::string& f : families) worlds::parse_family(f);
  worlds::parse_concept_split(split);
  if (shots.empty()) throw Error("", "shots", "expected at least one shot count");
  for (int k : shots)
    if (k < 1 || k > 50) throw Error("", "shots", "expected shot counts in 1..50");
  if (concepts < 1) throw Error("", "concepts", "expected an integer >= 1");
  if (query < 1) throw Error("", "query", "expected an integer >= 1");
  if (scratch_negatives < 1) throw Error("", "scratch_negatives", "expected an integer >= 1");
}

namespace {

// The models the configured methods need, each loaded once.
struct Models {
  std::optional<GoalClassifier> prior, pretrained, posterior;
  std::optional<Autoencoder> encoder;
};

Models load_models(const GoalEvalConfig& config) {
  Models m;
  for (const std::string& method : config.methods) {
    if (method == "flo" && !m.prior) m.prior = GoalClassifier::load(config.prior);
    if ((method == "posterior" || method == "posterior-exact") && !m.posterior) {
      m.posterior = GoalClassifier::load(config.posterior);
      if (m.posterior->method() != "posterior")
        throw Error(config.posterior, "metadata.posterior", "expected a posterior prior (goal posterior-prior)");
    }
    if ((method == "trunk-distance" || method == "trunk-head") && !m.pretrained)
      m.pretrained =
          GoalClassifier::load(config.pretrained.empty() ? config.prior + ".pretrained.pt" : config.pretrained);
    if (method == "embedding" && !m.encoder) m.encoder = Autoencoder::load(config.autoencoder);
  }
  return m;
}

// One held-out concept with its scenes, pictures and (for the posterior methods) detections.
struct EvalConcept {
  worlds::Concept concept;
  std::vector<worlds::TabletopScene> support_scenes, query_scenes;
  std::vector<cv::Mat> support, query, random_scenes;
  std::vector<int> labels, hard_labels;  // hard_labels: -1 for the random negatives, left out of auc_hard
  // The posterior's detections of every scene, once per concept; exact ones from the generator.
  std::vector<SceneDetections> detected_support, detected_query, exact_support, exact_query;
};

// Concept c of a family and its scenes: they depend only on (seed, family, c).
EvalConcept draw_concept(const GoalEvalConfig& config, worlds::ConceptFamily family, int c, int max_shots,
                         const Models& models) {
  const worlds::ConceptSplit split = worlds::parse_concept_split(config.split);
  Rng rng = Rng(config.seed).split(static_cast<std::uint64_t>(family)).split(static_cast<std::uint64_t>(c));
  EvalConcept t;
  t.concept = worlds::sample_concept(family, split, rng);
  for (int k = 0; k < max_shots; ++k) {
    t.support_scenes.push_back(worlds::sample_positive(t.concept, split, rng));
    t.support.push_back(worlds::render_tabletop(t.support_scenes.back()));
  }
  for (int k = 0; k < 2 * config.query; ++k) {
    const bool positive = k < config.query, hard = k < config.query + config.query / 2;
    t.query_scenes.push_back(positive ? worlds::sample_positive(t.concept, split, rng)
                             : hard   ? worlds::sample_hard_negative(t.concept, split, rng)
                                      : worlds::sample_random_negative(t.concept, split, rng));
    t.query.push_back(worlds::render_tabletop(t.query_scenes.back()));
    t.labels.push_back(positive);
    t.hard_labels.push_back(positive || hard ? positive : -1);
  }
  for (int k = 0; k < config.scratch_negatives; ++k)
    t.random_scenes.push_back(worlds::render_tabletop(worlds::sample_random_scene(split, rng)));
  if (models.posterior) {
    t.detected_support = models.posterior->detections(t.support);
    t.detected_query = models.posterior->detections(t.query);
    for (const worlds::TabletopScene& s : t.support_scenes) t.exact_support.push_back(exact_detections(s));
    for (const worlds::TabletopScene& s : t.query_scenes) t.exact_query.push_back(exact_detections(s));
  }
  return t;
}

struct Scored {
  std::vector<double> scores;
  double threshold = 0.5;  // of accuracy
};

// `method`'s scores of t's queries from its first `shots` positives (concept index c seeds scratch).
Scored score_method(const std::string& method, int shots, int c, const GoalEvalConfig& config, const Models& m,
                    const EvalConcept& t) {
  const std::vector<cv::Mat> positives(t.support.begin(), t.support.begin() + shots);
  Scored s;
  if (method == "posterior" || method == "posterior-exact") {
    const bool exact = method == "posterior-exact";
    const std::vector<SceneDetections>& from = exact ? t.exact_support : t.detected_support;
    const ConceptPosterior p = ConceptPosterior::fit(std::vector<SceneDetections>(from.begin(), from.begin() + shots),
                                                     m.posterior->posterior_scalars());
    for (const SceneDetections& q : exact ? t.exact_query : t.detected_query) s.scores.push_back(p.log_odds(q));
    s.threshold = 0.0;
  } else if (method == "flo") {
    s.scores = m.prior->adapted(positives, config.steps).log_odds(t.query);
    s.threshold = 0.0;
  } else if (method == "trunk-distance") {
    s.scores = nearest_positive_scores(m.pretrained->embeddings(positives), m.pretrained->embeddings(t.query));
    s.threshold = median(s.scores);
  } else if (method == "trunk-head") {
    s.scores =
        m.pretrained->head_fitted(positives, t.random_scenes, config.head_steps, config.head_lr).log_odds(t.query);
    s.threshold = 0.0;
  } else if (method == "pixel") {
    s.scores = pixel_distance_scores(positives, t.query);
    s.threshold = median(s.scores);
  } else if (method == "embedding") {
    s.scores = embedding_distance_scores(*m.encoder, positives, t.query);
    s.threshold = median(s.scores);
  } else if (method == "scratch") {
    ScratchConfig sc;
    sc.seed = config.seed + static_cast<std::uint64_t>(c);
    s.scores = scratch_scores(positives, t.random_scenes, t.query, sc);
  } else {  // oracle
    for (const worlds::TabletopScene& q : t.query_scenes)
      s.scores.push_back(worlds::concept_holds(t.concept, q) ? 1.0 : 0.0);
  }
  return s;
}

}  // namespace

std::vector<GoalEvalRow> evaluate_goals(const GoalEvalConfig& config) {
  config.validate();
  const Models models = load_models(config);
  const int max_shots = *std::max_element(config.shots.begin(), config.shots.end());
  std::vector<GoalEvalRow> rows;
  Progress progress("goal eval", static_cast<std::int64_t>(config.families.size()) * config.concepts, "concept");
  std::int64_t done = 0;
  for (const std::string& family_name : config.families) {
    const worlds::ConceptFamily family = worlds::parse_family(family_name);
    for (int c = 0; c < config.concepts; ++c) {
      const EvalConcept t = draw_concept(config, family, c, max_shots, models);
      for (int shots : config.shots)
        for (const std::string& method : config.methods) {
          const Scored s = score_method(method, shots, c, config, models, t);
          std::vector<double> hard_scores;
          std::vector<int> hard_only;
          for (std::size_t q = 0; q < s.scores.size(); ++q)
            if (t.hard_labels[q] >= 0) hard_scores.push_back(s.scores[q]), hard_only.push_back(t.hard_labels[q]);
          rows.push_back({method, family_name, t.concept.spec(), shots, c, t.concept.a,
                          accuracy(s.scores, t.labels, s.threshold), roc_auc(s.scores, t.labels),
                          roc_auc(hard_scores, hard_only)});
        }
      progress.update(++done, family_name);
    }
  }
  progress.finish();
  return rows;
}

}  // namespace intent::eval
