#pragma once
// Goal-concept tasks for FLO (DESIGN §5): a concept with K support positives
// and a balanced query set, drawn deterministically from a seed.

#include <cstdint>
#include <vector>

#include <opencv2/core.hpp>

#include "intent/worlds/tabletop.hpp"

namespace intent::goals {

struct ConceptTask {
  worlds::Concept concept;
  std::vector<cv::Mat> support;  ///< K positives (8-bit BGR, 64 × 64)
  std::vector<cv::Mat> query;    ///< `query_per_class` positives, then as many negatives
  std::vector<int> labels;       ///< of the query images: 1, ..., 1, 0, ..., 0
  std::vector<worlds::TabletopScene> support_scenes, query_scenes;  ///< what the images show
};

/// Task i of batch t of the stream (seed, split): its concept's family is
/// families[i mod |families|] (so a batch mixes them evenly), the scenes are
/// fresh. Negatives are half hard, half random (see worlds::sample_negative).
/// Depends only on the arguments. Throws intent::Error for empty `families`.
ConceptTask concept_task(std::uint64_t seed, worlds::ConceptSplit split,
                         const std::vector<worlds::ConceptFamily>& families, int shots, int query_per_class,
                         std::uint64_t t, std::uint64_t i);

/// Positives and negatives of a given concept, from `rng`.
ConceptTask concept_task(const worlds::Concept& concept, worlds::ConceptSplit split, int shots, int query_per_class,
                         Rng& rng);

/// The same task with its scenes only (support and query left empty), for a
/// caller that transforms the scenes before rendering them with render_task.
ConceptTask concept_task_scenes(std::uint64_t seed, worlds::ConceptSplit split,
                                const std::vector<worlds::ConceptFamily>& families, int shots, int query_per_class,
                                std::uint64_t t, std::uint64_t i);
/// Renders the task's scenes into its support and query images.
void render_task(ConceptTask& task);

}  // namespace intent::goals
