#include "goals/concept_tasks.hpp"

#include "common/error.hpp"

namespace intent::goals {

ConceptTask concept_task(const worlds::Concept& concept, worlds::ConceptSplit split, int shots, int query_per_class,
                         Rng& rng) {
  ConceptTask task;
  task.concept = concept;
  for (int k = 0; k < shots; ++k)
    task.support.push_back(worlds::render_tabletop(worlds::sample_positive(concept, split, rng)));
  for (int k = 0; k < query_per_class; ++k) {
    task.query.push_back(worlds::render_tabletop(worlds::sample_positive(concept, split, rng)));
    task.labels.push_back(1);
  }
  for (int k = 0; k < query_per_class; ++k) {
    task.query.push_back(worlds::render_tabletop(worlds::sample_negative(concept, split, rng)));
    task.labels.push_back(0);
  }
  return task;
}

ConceptTask concept_task(std::uint64_t seed, worlds::ConceptSplit split,
                         const std::vector<worlds::ConceptFamily>& families, int shots, int query_per_class,
                         std::uint64_t t, std::uint64_t i) {
  if (families.empty()) throw Error("", "--families", "expected at least one concept family");
  Rng rng = Rng(seed).split(static_cast<std::uint64_t>(split)).split(t).split(i);
  const worlds::Concept concept = worlds::sample_concept(families[i % families.size()], split, rng);
  return concept_task(concept, split, shots, query_per_class, rng);
}

}  // namespace intent::goals
