#pragma once
// The test-time step count of a meta-learned prior, chosen by one rule for
// every learner (MandRIL's rewards, FLO's goal classifiers): what the prior's
// users get by default, so it is chosen on validation tasks, never on test ones.

#include <functional>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

namespace intent {

/// How much better (in the validation score's units: AUC, or −median EVD) a
/// larger count must score than the count chosen so far to replace it: the
/// last digit either score is reported to. A longer adaptation costs every
/// user of the prior time, so it must earn its steps.
inline constexpr double kTestStepMinGain = 1e-3;

/// The counts tried: the training count, then each of 2, 3, 5, 10, 20, 50
/// above it and at most `max_steps`. Throws intent::Error naming
/// `inner_steps` for a training count < 1.
std::vector<int> test_step_candidates(int training_steps, int max_steps);

struct TestStepChoice {
  int steps = 0;  ///< the chosen count
  /// [{"steps": k, "score": s, ...what `score` recorded}], in candidate order:
  /// the metadata's training.test_step_choice.
  nlohmann::json scores = nlohmann::json::array();
};

/// Scores each of `candidates` (score(k): the validation score, higher is
/// better, and a JSON object of what else to record) and keeps the first,
/// replaced by a later one only when it scores more than kTestStepMinGain
/// above the one kept. Throws intent::Error for no candidates.
TestStepChoice choose_test_steps(const std::vector<int>& candidates,
                                 const std::function<std::pair<double, nlohmann::json>(int)>& score);

}  // namespace intent
