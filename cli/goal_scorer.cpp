// plan --scene's goal classifier: the LibTorch part of plan (intent-torch only).

#include <memory>

#include "cli/torch_seams.hpp"
#include "intent/goals/flo.hpp"

namespace intent::cli {

LoadedGoal load_goal(const std::string& path) {
  auto classifier = std::make_shared<const goals::GoalClassifier>(goals::GoalClassifier::load(path));
  LoadedGoal out;
  out.score = [classifier](const std::vector<cv::Mat>& images) { return classifier->log_odds(images); };
  out.subject_objects = [classifier](const worlds::TabletopScene& scene) { return classifier->subject_objects(scene); };
  return out;
}

}  // namespace intent::cli
