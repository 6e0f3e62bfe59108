#include "intent/goals/concept_tasks.hpp"

#include "intent/common/error.hpp"

namespace intent::goals {

namespace {

ConceptTask sample_scenes(const worlds::Concept& concept, worlds::ConceptSplit split, int shots, int query_per_class,
                          Rng& rng) {
  ConceptTask task;
  task.concept = concept;
  for (int k = 0; k < shots; ++k) task.support_scenes.push_back(worlds::sample_positive(concept, split, rng));
  for (int label = 1; label >= 0; --label)
    for (int k = 0; k < query_per_class; ++k) {
      task.query_scenes.push_back(label ? worlds::sample_positive(concept, split, rng)
                                        : worlds::sample_negative(concept, split, rng));
      task.labels.push_back(label);
    }
  return task;
}

}  // namespace

void render_task(ConceptTask& task) {
  task.support.clear();
  task.query.clear();
  for (const worlds::TabletopScene& s : task.support_scenes) task.support.push_back(worlds::render_tabletop(s));
  for (const worlds::TabletopScene& s : task.query_scenes) task.query.push_back(worlds::render_tabletop(s));
}

ConceptTask concept_task(const worlds::Concept& concept, worlds::ConceptSplit split, int shots, int query_per_class,
                         Rng& rng) {
  ConceptTask task = sample_scenes(concept, split, shots, query_per_class, rng);
  render_task(task);
  return task;
}

ConceptTask concept_task_scenes(std::uint64_t seed, worlds::ConceptSplit split,
                                const std::vector<worlds::ConceptFamily>& families, int shots, int query_per_class,
                                std::uint64_t t, std::uint64_t i) {
  if (families.empty()) throw Error("", "families", "expected at least one concept family");
  Rng rng = Rng(seed).split(static_cast<std::uint64_t>(split)).split(t).split(i);
  const worlds::Concept concept = worlds::sample_concept(families[i % families.size()], split, rng);
  return sample_scenes(concept, split, shots, query_per_class, rng);
}

ConceptTask concept_task(std::uint64_t seed, worlds::ConceptSplit split,
                         const std::vector<worlds::ConceptFamily>& families, int shots, int query_per_class,
                         std::uint64_t t, std::uint64_t i) {
  ConceptTask task = concept_task_scenes(seed, split, families, shots, query_per_class, t, i);
  render_task(task);
  return task;
}

}  // namespace intent::goals
