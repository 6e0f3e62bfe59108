// The baselines FLO is compared with: each must beat chance where it plainly
// should — positives that are near-copies of one scene, negatives that are
// random scenes — or the comparison with FLO says nothing.

#include <algorithm>

#include <gtest/gtest.h>

#include "intent/common/error.hpp"
#include "intent/common/rng.hpp"
#include "intent/goals/baselines.hpp"
#include "intent/goals/flo.hpp"
#include "intent/goals/metrics.hpp"
#include "intent/worlds/tabletop.hpp"

namespace intent::goals {
namespace {

struct EasyTask {
  std::vector<cv::Mat> positives, negatives, query;
  std::vector<int> labels;
};

// One scene, jittered (objects moved by up to 1 px, brightness ±5%): the
// positives and half the queries; random scenes: the negatives and the rest.
EasyTask near_copies(std::uint64_t seed) {
  Rng rng(seed);
  const worlds::TabletopScene base = worlds::sample_random_scene(worlds::ConceptSplit::Train, rng);
  auto jittered = [&] {
    worlds::TabletopScene s = base;
    for (worlds::TableObject& o : s.objects) o.x += rng.uniform() * 2 - 1, o.y += rng.uniform() * 2 - 1;
    s.brightness = std::clamp(s.brightness * (0.95 + 0.1 * rng.uniform()), 0.5, 1.5);
    return worlds::render_tabletop(s);
  };
  auto random_scene = [&] {
    return worlds::render_tabletop(worlds::sample_random_scene(worlds::ConceptSplit::Train, rng));
  };
  EasyTask t;
  for (int i = 0; i < 5; ++i) t.positives.push_back(jittered()), t.negatives.push_back(random_scene());
  for (int i = 0; i < 10; ++i) {
    t.query.push_back(jittered()), t.labels.push_back(1);
    t.query.push_back(random_scene()), t.labels.push_back(0);
  }
  return t;
}

TEST(Baselines, EachBeatsChanceOnNearCopiesOfOneScene) {
  const Autoencoder encoder = Autoencoder::load(std::string(INTENT_SOURCE_DIR) + "/data/goals/autoencoder.pt");
  double pixel = 0, embedding = 0, scratch = 0;
  const int tasks = 3;
  for (int k = 0; k < tasks; ++k) {
    const EasyTask t = near_copies(10 + k);
    pixel += roc_auc(pixel_distance_scores(t.positives, t.query), t.labels) / tasks;
    embedding += roc_auc(embedding_distance_scores(encoder, t.positives, t.query), t.labels) / tasks;
    ScratchConfig config;
    config.seed = static_cast<std::uint64_t>(k);
    scratch += roc_auc(scratch_scores(t.positives, t.negatives, t.query, config), t.labels) / tasks;
  }
  EXPECT_GT(pixel, 0.95);
  EXPECT_GT(embedding, 0.9);
  EXPECT_GT(scratch, 0.8);
}

TEST(Baselines, ThePretrainedTrunkSeparatesNearCopiesByDistanceAndByAFittedHead) {
  const GoalClassifier pretrained =
      GoalClassifier::load(std::string(INTENT_SOURCE_DIR) + "/data/goals/flo.pt.pretrained.pt");
  double distance = 0, head = 0;
  const int tasks = 3;
  for (int k = 0; k < tasks; ++k) {
    const EasyTask t = near_copies(20 + k);
    distance +=
        roc_auc(nearest_positive_scores(pretrained.embeddings(t.positives), pretrained.embeddings(t.query)), t.labels) /
        tasks;
    head +=
        roc_auc(pretrained.head_fitted(t.positives, t.negatives, 100, 0.03).probabilities(t.query), t.labels) / tasks;
  }
  EXPECT_GT(distance, 0.9);
  EXPECT_GT(head, 0.9);
  EXPECT_THROW(pretrained.head_fitted(near_copies(1).positives, {}, 10, 0.03), Error);
}

TEST(Baselines, RefuseNoPositivesAndMismatchedSizes) {
  const EasyTask t = near_copies(1);
  EXPECT_THROW(pixel_distance_scores({}, t.query), Error);
  EXPECT_THROW(pixel_distance_scores(t.positives, {cv::Mat(32, 32, CV_8UC3, cv::Scalar::all(0))}), Error);
}

}  // namespace
}  // namespace intent::goals
