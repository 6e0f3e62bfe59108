#include "intent/goals/posterior_prior.hpp"

#include <chrono>
#include <iterator>

#include "intent/common/error.hpp"
#include "intent/common/progress.hpp"
#include "intent/goals/concept_tasks.hpp"

namespace intent::goals {

void PosteriorPriorConfig::validate() const {
  if (concepts < 1 || concepts > 10000) throw Error("", "concepts", "expected 1..10000 concepts per family");
  if (shots.empty()) throw Error("", "shots", "expected at least one shot count");
  for (int k : shots)
    if (k < 1 || k > 50) throw Error("", "shots", "expected 1..50 positives");
  if (query < 1 || query > 1000) throw Error("", "query", "expected 1..1000 query scenes per class");
  fit.validate();
  if (fit.rounds > 100) throw Error("", "rounds", "expected 0..100 rounds");
  if (fit.threads > 256) throw Error("", "threads", "expected 0..256 threads");
  start.validate();
}

nlohmann::json PosteriorPriorConfig::to_json() const {
  return {{"concepts_per_family", concepts}, {"shots", shots}, {"query", query}, {"seed", seed}, {"rounds", fit.rounds},
          {"start", start.to_json()}};
}

PosteriorPriorResult make_posterior_prior(const GoalClassifier& trunk, const PosteriorPriorConfig& config) {
  config.validate();
  const auto started = std::chrono::steady_clock::now();
  const std::vector<worlds::ConceptFamily> families(std::begin(worlds::kConceptFamilies),
                                                    std::end(worlds::kConceptFamilies));
  const int n = config.concepts * static_cast<int>(families.size());
  std::vector<PosteriorTask> tasks;
  Progress progress("posterior prior: detecting", n, "concept");
  for (int i = 0; i < n; ++i) {
    // Concepts i of one family are i, i + 4, ...: their index within the family picks the shot count.
    const int shots =
        config.shots[static_cast<std::size_t>(i / static_cast<int>(families.size())) % config.shots.size()];
    const ConceptTask t = concept_task(config.seed, worlds::ConceptSplit::Train, families, shots, config.query, 0,
                                       static_cast<std::uint64_t>(i));
    tasks.push_back({trunk.detections(t.support), trunk.detections(t.query), t.labels});
    progress.update(i + 1);
  }
  progress.finish();
  PosteriorFitResult fit = fit_posterior_scalars(tasks, config.start, config.fit);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  nlohmann::json training = config.to_json();
  training["query_cross_entropy"] = fit.query_cross_entropy;
  training["start_cross_entropy"] = fit.start_cross_entropy;
  training["evaluations"] = fit.evaluations;
  training["rounds_run"] = fit.rounds;
  training["converged"] = fit.converged;
  training["moves"] = fit.log;
  training["seconds"] = seconds;
  // The familiarity record goal learn checks positives against, made as goal meta-train makes it (the trunk's
  // own may be absent: a pretrained net's file has none).
  GoalClassifier prior =
      trunk.with_posterior(fit.scalars, {{"posterior_training", training}}).with_familiarity("", config.seed);
  return {prior, fit};
}

}  // namespace intent::goals
