#pragma once
// Meta-learning the concept posterior's scalars (DESIGN §5.1): on training
// concepts, the posterior fitted to each concept's K positives scores the
// concept's query scenes; the noise, the softness and the family priors are
// chosen by coordinate search on the mean query cross-entropy, and for each
// choice the log-odds' scale, relative threshold and bias by exact logistic regression. The
// posterior itself is closed form, so no gradient passes through it.
// This header does not include LibTorch.

#include <string>
#include <vector>

#include "intent/goals/concept_posterior.hpp"

namespace intent::goals {

/// One training concept as the posterior sees it.
struct PosteriorTask {
  std::vector<SceneDetections> support;  ///< K positives
  std::vector<SceneDetections> query;
  std::vector<int> labels;  ///< of the query scenes: 1 positive, 0 negative
};

struct PosteriorFitOptions {
  /// The most coordinate-search rounds. Each doubles the steps that found an
  /// improvement (up to 4× their start) and halves the others; the search
  /// stops sooner, converged, after a round that moved nothing once every
  /// step is at most 1/8 of its start.
  int rounds = 24;
  int threads = 0;  ///< worker threads over tasks (0: all cores); results do not depend on it
  /// Throws intent::Error naming the first field out of range: rounds < 0, threads < 0.
  void validate() const;
};

struct PosteriorFitResult {
  PosteriorScalars scalars;
  double query_cross_entropy = 0.0;  ///< mean over the query scenes, nats
  double start_cross_entropy = 0.0;  ///< at the starting scalars (with their scale and bias fitted)
  int evaluations = 0;               ///< settings scored
  int rounds = 0;                    ///< rounds run
  bool converged = false;            ///< stopped by the rule above, not by the round limit
  std::vector<std::string> log;      ///< one line per accepted move, for the record
};

/// Throws intent::Error for no tasks, a task without support, query or with
/// labels that do not match its query, or invalid starting scalars.
PosteriorFitResult fit_posterior_scalars(const std::vector<PosteriorTask>& tasks, const PosteriorScalars& start,
                                         const PosteriorFitOptions& options = {});

/// The log-odds of every query scene of every task under `scalars`, task by
/// task, in order (threads as above).
std::vector<std::vector<double>> query_log_odds(const std::vector<PosteriorTask>& tasks,
                                                const PosteriorScalars& scalars, int threads = 0);

}  // namespace intent::goals
