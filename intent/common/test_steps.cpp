#include "intent/common/test_steps.hpp"

#include "intent/common/error.hpp"

namespace intent {

std::vector<int> test_step_candidates(int training_steps, int max_steps) {
  if (training_steps < 1) throw Error("", "inner_steps", "expected an integer >= 1");
  std::vector<int> candidates{training_steps};
  for (int k : {2, 3, 5, 10, 20, 50})
    if (k > training_steps && k <= max_steps) candidates.push_back(k);
  return candidates;
}

TestStepChoice choose_test_steps(const std::vector<int>& candidates,
                                 const std::function<std::pair<double, nlohmann::json>(int)>& score) {
  if (candidates.empty()) throw Error("", "test_steps", "expected at least one step count to choose from");
  TestStepChoice choice;
  double best = 0.0;
  for (std::size_t n = 0; n < candidates.size(); ++n) {
    auto [value, record] = score(candidates[n]);
    record["steps"] = candidates[n];
    record["score"] = value;
    choice.scores.push_back(record);
    if (n == 0 || value > best + kTestStepMinGain) best = value, choice.steps = candidates[n];
  }
  return choice;
}

}  // namespace intent
