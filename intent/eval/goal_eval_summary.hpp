#pragma once
// The aggregates of the goal-classifier protocol (evaluate_goals' rows): per
// family (and "all", the families pooled), method and K the mean of each
// metric with its 95% interval over held-out object types, and the paired
// ROC-AUC differences against the first method. The CLI formats them.

#include <string>
#include <vector>

#include "intent/eval/goal_eval.hpp"

namespace intent::eval {

/// A mean over concepts with its 95% cluster-bootstrap interval (resampling
/// held-out object types: concepts about one type are not independent).
struct TypeInterval {
  double mean = 0.0, lo = 0.0, hi = 0.0;
};

struct GoalEvalCell {
  std::string family, method;  ///< family "all": every family's concepts
  int shots = 0;
  TypeInterval accuracy, auc, auc_hard;
  double median_auc = 0.0;
  /// The share of goals the explanation check flags and whose top hypothesis names the goal, over the rows
  /// that have them (GoalEvalRow::flagged, named); NaN where none has.
  double flagged = 0.0, named = 0.0;
  /// The rows' query sets pooled (GoalEvalRow::calibration summed; empty for a method that only ranks)
  /// and their expected calibration error (NaN where empty).
  goals::CalibrationBins calibration;
  double calibration_error = 0.0;
};

/// ROC-AUC of `reference` (config.methods' first) minus that of `method`, paired by concept.
struct GoalPairedAuc {
  std::string family, reference, method;
  int shots = 0;
  TypeInterval difference;
};

struct GoalEvalSummary {
  /// config.families (an image set: its concepts, in the rows' order), then "all" when there are several
  std::vector<std::string> families;
  std::vector<GoalEvalCell> cells;    ///< families × config.methods × config.shots, in that order
  std::vector<GoalPairedAuc> paired;  ///< families × shots × the other methods, with two methods or more
};

/// The summary of `rows` (evaluate_goals(config)'s). The bootstrap is seeded,
/// so it is the same in every run.
GoalEvalSummary summarize_goal_eval(const GoalEvalConfig& config, const std::vector<GoalEvalRow>& rows);

}  // namespace intent::eval
