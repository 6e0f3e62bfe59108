#pragma once
// Fitting a FLO prior's calibration table (intent/goals/flo_calibration.hpp)
// on concepts it is not tested on: goal eval's protocol with the flo method,
// a Platt map per K fitted to the pooled query log-odds. This header does not
// include LibTorch.

#include <cstdint>
#include <string>
#include <vector>

#include "intent/goals/flo_calibration.hpp"

namespace intent::eval {

struct GoalCalibrationConfig {
  std::string prior;  ///< a flo prior (goal meta-train)
  int concepts = 32;  ///< per family (present, zone, near, offset), of `split`
  /// train (training types), or test with a seed other than the test protocol's 1 (held-out types, other
  /// concepts: a validation set, though about the test's held-out types).
  std::string split = "train";
  std::vector<int> shots{1, 5, 10};
  int query = 20;  ///< positives and as many negatives per concept, as goal eval's
  std::uint64_t seed = 0;

  /// Throws intent::Error naming the field: no prior, an unknown split, concepts or query < 1, shots
  /// empty or outside 1..50 or repeated.
  void validate() const;
};

struct ShotCalibration {
  int shots = 0;
  /// The map a model adapted to `shots` positives should apply: the fit composed with the map the prior
  /// already applied there (its own table's, if it has one), so that refitting refines.
  goals::LogisticCalibration map;
  int items = 0;  ///< query items it was fitted to
  /// On the fitting concepts' queries, before and after: expected calibration error, accuracy at p = 0.5.
  double calibration_error_before = 0, calibration_error_after = 0;
  double accuracy_before = 0, accuracy_after = 0;
};

/// One entry per config.shots, ascending. Shows progress on stderr. Throws intent::Error for a bad
/// configuration, a prior that is not a flo prior, or scores no monotone map calibrates
/// (goals::fit_logistic_calibration).
std::vector<ShotCalibration> fit_goal_calibration(const GoalCalibrationConfig& config);

/// The table of `fits` (their maps by K).
goals::CalibrationTable calibration_table(const std::vector<ShotCalibration>& fits);

}  // namespace intent::eval
