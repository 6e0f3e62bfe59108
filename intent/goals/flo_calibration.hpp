#pragma once
// The calibration a FLO prior's adapted models apply to their log-odds: per
// number of positives K, a Platt map (goals::fit_logistic_calibration) fitted
// on training concepts (intent goal calibrate). FLO's threshold is learned
// for the K it was meta-trained with; one positive leaves its evidence lower
// and its p(success) too low, which ranking does not see and accuracy does.
// Torch-free.

#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "intent/common/json_reader.hpp"
#include "intent/goals/metrics.hpp"

namespace intent::goals {

struct CalibrationTable {
  std::vector<int> shots;                 ///< ascending, each ≥ 1
  std::vector<LogisticCalibration> maps;  ///< one per entry of shots, each scale > 0

  /// The entry for a model adapted to `positives` (≥ 1) positives: the K nearest in log K, the smaller
  /// of two as near. Throws intent::Error for an empty table or positives < 1.
  std::pair<int, LogisticCalibration> for_shots(int positives) const;
  /// Throws intent::Error naming the field for an empty table, lengths that differ, shot counts not
  /// ascending or below 1, or a scale that is not positive and finite.
  void validate() const;
  /// {"shots": [...], "scale": [...], "offset": [...]}.
  nlohmann::json to_json() const;
  /// Throws intent::Error naming the file and field for a malformed record (as validate).
  static CalibrationTable from_json(const JsonField& field);
};

/// A goal model's calibration records, read from its metadata `root`: the prior's table
/// ("calibration", empty where absent) and the map an adapted model applies ("adapted.calibration",
/// the identity where absent). Throws intent::Error naming the file and field for a malformed one.
std::pair<CalibrationTable, LogisticCalibration> read_calibration(const JsonField& root);

}  // namespace intent::goals
