#pragma once
// The aggregates of the MandRIL meta-test protocol (evaluate_irl's rows):
// per method and K the mean, 95% interval and median of each metric, and the
// per-task paired differences against MandRIL that the tables and Python
// report. The CLI formats them; it computes nothing.

#include <string>
#include <vector>

#include "intent/eval/irl_eval.hpp"

namespace intent::eval {

/// One metric over tasks: the mean with its 95% Student-t half-width, and the median.
struct MetricSummary {
  double mean = 0.0, ci = 0.0, median = 0.0;
};

/// One (method, K) cell of the evaluation table.
struct MethodSummary {
  std::string method;
  int shots = 0;
  MetricSummary evd, success, obstacle_auc;
};

/// EVD(mandril) − EVD(baseline), paired on the tasks (< 0: MandRIL better):
/// mean, its 95% bootstrap interval [lo, hi], median, and in how many of the
/// tasks MandRIL's EVD was lower.
struct PairedEvd {
  std::string baseline;
  int shots = 0;
  double mean = 0.0, lo = 0.0, hi = 0.0, median = 0.0;
  int mandril_better = 0, tasks = 0;
};

struct IrlEvalSummary {
  std::vector<MethodSummary> methods;  ///< config.methods × config.shots, in that order
  /// The method the others are paired against: mandril, else mandril-map; empty (no pairs) with neither.
  std::string reference;
  std::vector<PairedEvd> paired;  ///< every other method × K, against the reference
};

/// The summary of `report` (evaluate_irl(config)'s). The bootstrap draws
/// 10,000 resamples from config.seed, so it is the same in every run.
IrlEvalSummary summarize_irl_eval(const IrlEvalConfig& config, const IrlEvalReport& report);

}  // namespace intent::eval
