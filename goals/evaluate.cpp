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
    if (m != "flo" && m != "pixel" && m != "embedding" && m != "scratch" && m != "oracle")
      throw Error("", "--methods", "expected flo, pixel, embedding, scratch or oracle, got '" + m + "'");
  auto uses = [&](const char* m) { return std::find(methods.begin(), methods.end(), m) != methods.end(); };
  if (uses("flo") && prior.empty()) throw Error("", "--prior", "the flo method needs a prior");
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
  std::optional<GoalClassifier> prior;
  std::optional<Autoencoder> encoder;
  for (const std::string& m : config.methods) {
    if (m == "flo" && !prior) prior = GoalClassifier::load(config.prior);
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
      std::vector<worlds::TabletopScene> query_scenes;
      std::vector<int> labels;
      for (int k = 0; k < max_shots; ++k)
        support.push_back(worlds::render_tabletop(worlds::sample_positive(concept, split, rng)));
      for (int label = 1; label >= 0; --label)
        for (int k = 0; k < config.query; ++k) {
          query_scenes.push_back(label ? worlds::sample_positive(concept, split, rng)
                                       : worlds::sample_negative(concept, split, rng));
          query.push_back(worlds::render_tabletop(query_scenes.back()));
          labels.push_back(label);
        }
      for (int k = 0; k < config.scratch_negatives; ++k)
        random_scenes.push_back(worlds::render_tabletop(worlds::sample_random_scene(split, rng)));
      for (int shots : config.shots) {
        const std::vector<cv::Mat> positives(support.begin(), support.begin() + shots);
        for (const std::string& method : config.methods) {
          std::vector<double> scores;
          double threshold = 0.5;
          if (method == "flo") {
            scores = prior->adapted(positives, config.steps).probabilities(query);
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
          rows.push_back({method, family_name, concept.spec(), shots, c, accuracy(scores, labels, threshold),
                          roc_auc(scores, labels)});
        }
      }
      progress.update(++done, family_name);
    }
  }
  progress.finish();
  return rows;
}

}  // namespace intent::goals
