// plan --scene's goal classifier: the LibTorch part of plan (intent-torch only).

#include <memory>

#include "cli/torch_seams.hpp"
#include "intent/goals/flo.hpp"

namespace intent::cli {

planning::SceneScorer load_goal_scorer(const std::string& path) {
  auto classifier = std::make_shared<const goals::GoalClassifier>(goals::GoalClassifier::load(path));
  return [classifier](const std::vector<cv::Mat>& images) { return classifier->log_odds(images); };
}

}  // namespace intent::cli
