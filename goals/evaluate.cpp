#include "goals/evaluate.hpp"

#include <algorithm>
#include <optional>

#include "common/error.hpp"
#include "common/progress.hpp"
#include "goals/baselines.hpp"
#include "goals/flo.hpp"
#include "goals/metrics.hpp"
#include "worlds/tabletop.hpp"

namespace intent::goals {

void GoalEvalConfig::validate() const {
  for (const std::string& m : methods)
    if (m != "posterior" && m != "posterior-exact" && m != "flo" && m != "trunk-distance" && m != "trunk-head" &&
        m != "pixel" && m != "embedding" && m != "scratch" && m != "oracle")
      throw Error("", "--methods",
                  "expected posterior, posterior-exact, flo, trunk-distance, trunk-head, pixel, embedding, scratch or "
                  "oracle, got '" +
                      m + "'");
  auto uses = [&](const char* m) { return std::find(methods.begin(), methods.end(), m) != methods.end(); };
  if ((uses("posterior") || uses("posterior-exact")) && posterior.empty())
    throw Error("", "--posterior", "the posterior methods need a posterior prior (goal posterior-prior)");
  if (uses("flo") && prior.empty()) throw Error("", "--prior", "the flo method needs a prior");
  if ((uses("trunk-distance") || uses("trunk-head")) && prior.empty() && pretrained.empty())
    throw Error("", "--pretrained", "the trunk methods need the pretrained net (or --prior, beside which it lies)");
  if (head_steps < 1) throw Error("", "--head-steps", "expected an integer >= 1");
  if (!(head_lr > 0)) throw Error("", "--head-lr", "expected a positive number");
  if (uses("embedding") && autoencoder.empty())
    throw Error("", "--autoencoder", "the embedding method needs an autoencoder");
  if (methods.empty()) throw Error("", "--methods", "expected at least one method");
  if (families.empty()) throw Error("", "--families", "expected at least one family");
  for (const std::string& f : families) worlds::parse_family(f);
  worlds::parse_concept_split(split);
  if (shots.empty()) throw Error("", "--shots", "expected at least one shot count");
  for (int k : shots)
    if (k < 1 || k > 50) throw Error("", "--shots", "expected shot counts in 1..50");
  if (concepts < 1) throw Error("", "--concepts", "expected an integer >= 1");
  if (query < 1) throw Error("", "--query", "expected an integer >= 1");
  if (scratch_negatives < 1) throw Error("", "--scratch-negatives", "expected an integer >= 1");
}

std::vector<GoalEvalRow> evaluate_goals(const GoalEvalConfig& config) {
  config.validate();
  const worlds::ConceptSplit split = worlds::parse_concept_split(config.split);
  std::optional<GoalClassifier> prior, pretrained, posterior;
  std::optional<Autoencoder> encoder;
  for (const std::string& m : config.methods) {
    if (m == "flo" && !prior) prior = GoalClassifier::load(config.prior);
    if ((m == "posterior" || m == "posterior-exact") && !posterior) {
      posterior = GoalClassifier::load(config.posterior);
      if (posterior->method() != "posterior")
        throw Error(config.posterior, "metadata.posterior", "expected a posterior prior (goal posterior-prior)");
    }
    if ((m == "trunk-distance" || m == "trunk-head") && !pretrained)
      pretrained =
          GoalClassifier::load(config.pretrained.empty() ? config.prior + ".pretrained.pt" : config.pretrained);
    if (m == "embedding" && !encoder) encoder = Autoencoder::load(config.autoencoder);
  }
  const int max_shots = *std::max_element(config.shots.begin(), config.shots.end());
  std::vector<GoalEvalRow> rows;
  Progress progress("goal eval", static_cast<std::int64_t>(config.families.size()) * config.concepts, "concept");
  std::int64_t done = 0;
  for (const std::string& family_name : config.families) {
    const worlds::ConceptFamily family = worlds::parse_family(family_name);
    for (int c = 0; c < config.concepts; ++c) {
      // Concept c of a family and its scenes depend only on (seed, family, c).
      Rng rng = Rng(config.seed).split(static_cast<std::uint64_t>(family)).split(static_cast<std::uint64_t>(c));
      const worlds::Concept concept = worlds::sample_concept(family, split, rng);
      std::vector<cv::Mat> support, query, random_scenes;
      std::vector<worlds::TabletopScene> support_scenes, query_scenes;
      std::vector<int> labels, hard_labels;  // hard_labels: -1 for the random negatives, left out of auc_hard
      for (int k = 0; k < max_shots; ++k) {
        support_scenes.push_back(worlds::sample_positive(concept, split, rng));
        support.push_back(worlds::render_tabletop(support_scenes.back()));
      }
      for (int k = 0; k < 2 * config.query; ++k) {
        const bool positive = k < config.query, hard = k < config.query + config.query / 2;
        query_scenes.push_back(positive ? worlds::sample_positive(concept, split, rng)
                               : hard   ? worlds::sample_hard_negative(concept, split, rng)
                                        : worlds::sample_random_negative(concept, split, rng));
        query.push_back(worlds::render_tabletop(query_scenes.back()));
        labels.push_back(positive);
        hard_labels.push_back(positive || hard ? positive : -1);
      }
      for (int k = 0; k < config.scratch_negatives; ++k)
        random_scenes.push_back(worlds::render_tabletop(worlds::sample_random_scene(split, rng)));
      // The posterior's detections of every scene, once per concept; exact ones from the generator.
      std::vector<SceneDetections> detected_support, detected_query, exact_support, exact_query;
      if (posterior) {
        detected_support = posterior->detections(support), detected_query = posterior->detections(query);
        for (const worlds::TabletopScene& s : support_scenes) exact_support.push_back(exact_detections(s));
        for (const worlds::TabletopScene& s : query_scenes) exact_query.push_back(exact_detections(s));
      }
      for (int shots : config.shots) {
        const std::vector<cv::Mat> positives(support.begin(), support.begin() + shots);
        for (const std::string& method : config.methods) {
          std::vector<double> scores;
          double threshold = 0.5;
          if (method == "posterior" || method == "posterior-exact") {
            const bool exact = method == "posterior-exact";
            const std::vector<SceneDetections>& from = exact ? exact_support : detected_support;
            const ConceptPosterior p = ConceptPosterior::fit(
                std::vector<SceneDetections>(from.begin(), from.begin() + shots), posterior->posterior_scalars());
            for (const SceneDetections& q : exact ? exact_query : detected_query) scores.push_back(p.log_odds(q));
            threshold = 0.0;
          } else if (method == "flo") {
            scores = prior->adapted(positives, config.steps).log_odds(query);
            threshold = 0.0;
          } else if (method == "trunk-distance") {
            scores = nearest_positive_scores(pretrained->embeddings(positives), pretrained->embeddings(query));
            threshold = median(scores);
          } else if (method == "trunk-head") {
            scores =
                pretrained->head_fitted(positives, random_scenes, config.head_steps, config.head_lr).log_odds(query);
            threshold = 0.0;
          } else if (method == "pixel") {
            scores = pixel_distance_scores(positives, query);
            threshold = median(scores);
          } else if (method == "embedding") {
            scores = embedding_distance_scores(*encoder, positives, query);
            threshold = median(scores);
          } else if (method == "scratch") {
            ScratchConfig sc;
            sc.seed = config.seed + static_cast<std::uint64_t>(c);
            scores = scratch_scores(positives, random_scenes, query, sc);
          } else {  // oracle
            for (const worlds::TabletopScene& s : query_scenes)
              scores.push_back(worlds::concept_holds(concept, s) ? 1.0 : 0.0);
          }
          std::vector<double> hard_scores;
          std::vector<int> hard_only;
          for (std::size_t q = 0; q < scores.size(); ++q)
            if (hard_labels[q] >= 0) hard_scores.push_back(scores[q]), hard_only.push_back(hard_labels[q]);
          rows.push_back({method, family_name, concept.spec(), shots, c, concept.a, accuracy(scores, labels, threshold),
                          roc_auc(scores, labels), roc_auc(hard_scores, hard_only)});
        }
      }
      progress.update(++done, family_name);
    }
  }
  progress.finish();
  return rows;
}

}  // namespace intent::goals
