// The detection benchmark's scoring: a perfect detector scores 1 everywhere;
// a misread, a displaced or a faint detection is counted where it belongs.

#include <gtest/gtest.h>

#include "intent/common/error.hpp"
#include "intent/eval/detection_eval.hpp"

namespace intent::eval {
namespace {

std::vector<worlds::TabletopScene> benchmark_scenes() {
  DetectionEvalConfig config;
  config.prior = "unused";
  config.scenes_per_type = 2;
  return detection_eval_scenes(config);
}

std::vector<goals::SceneDetections> exact(const std::vector<worlds::TabletopScene>& scenes) {
  std::vector<goals::SceneDetections> out;
  for (const worlds::TabletopScene& s : scenes) out.push_back(goals::exact_detections(s));
  return out;
}

TEST(DetectionEval, ScenesCoverEveryTypeAsTheirFirstObject) {
  const std::vector<worlds::TabletopScene> scenes = benchmark_scenes();
  ASSERT_EQ(scenes.size(), 2u * worlds::kTabletopTypes);
  for (std::size_t i = 0; i < scenes.size(); ++i) EXPECT_EQ(scenes[i].objects.front().type, static_cast<int>(i / 2));
}

TEST(DetectionEval, TheGeneratorsOwnObjectsScoreOneEverywhere) {
  const std::vector<worlds::TabletopScene> scenes = benchmark_scenes();
  DetectionEvalReport report;
  score_detections(scenes, exact(scenes), 4.0, report);
  const DetectionTally held_out = report.pooled(true), training = report.pooled(false);
  for (const DetectionTally* t : {&held_out, &training}) {
    EXPECT_GT(t->objects, 0);
    EXPECT_EQ(t->found, t->objects);
    EXPECT_EQ(t->type_accuracy(), 1.0);
    EXPECT_EQ(t->zone_accuracy(), 1.0);
    EXPECT_EQ(t->mean_position_error(), 0.0);
  }
  EXPECT_TRUE(report.top_confusions(10).empty());
  EXPECT_EQ(report.false_detections, 0);
}

TEST(DetectionEval, AMisreadShapeIsAConfusionOfThatPair) {
  std::vector<worlds::TabletopScene> scenes = benchmark_scenes();
  std::vector<goals::SceneDetections> found = exact(scenes);
  // The first object of every scene about the held-out orange hexagon, read as an orange circle.
  const int hexagon = 6 * worlds::kTabletopColours + 6, circle = 0 * worlds::kTabletopColours + 6;
  ASSERT_TRUE(worlds::is_held_out_type(hexagon));
  int misread = 0;
  for (std::size_t i = 0; i < scenes.size(); ++i)
    if (scenes[i].objects.front().type == hexagon) {
      goals::Detection& d = found[i].front();
      d.type.fill(0.0);
      d.type[circle] = 0.9, d.type[hexagon] = 0.1;
      ++misread;
    }
  DetectionEvalReport report;
  score_detections(scenes, found, 4.0, report);
  const DetectionTally& t = report.per_type[hexagon];
  EXPECT_EQ(t.found, t.objects);
  EXPECT_EQ(t.type_right, t.objects - misread);
  EXPECT_EQ(t.colour_right, t.objects);
  EXPECT_NEAR(t.type_probability, 0.1 * misread + (t.objects - misread), 1e-12);
  const auto top = report.top_confusions(1);
  ASSERT_EQ(top.size(), 1u);
  EXPECT_EQ(top[0].truth, hexagon);
  EXPECT_EQ(top[0].read_as, circle);
  EXPECT_EQ(top[0].count, misread);
  EXPECT_LT(report.pooled(true).type_accuracy(), 1.0);
  EXPECT_EQ(report.pooled(false).type_accuracy(), 1.0);
}

TEST(DetectionEval, DisplacedAndFaintDetectionsFindNothing) {
  const std::vector<worlds::TabletopScene> scenes{benchmark_scenes().front()};
  std::vector<goals::SceneDetections> found = exact(scenes);
  ASSERT_GE(found[0].size(), 2u);
  found[0][0].x += 5.0;      // beyond 4 px: a false detection, and its object is missed
  found[0][1].weight = 0.3;  // too faint to count for anything
  DetectionEvalReport report;
  score_detections(scenes, found, 4.0, report);
  const int objects = static_cast<int>(scenes[0].objects.size());
  const DetectionTally held_out = report.pooled(true), training = report.pooled(false);
  EXPECT_EQ(held_out.objects + training.objects, objects);
  EXPECT_EQ(held_out.found + training.found, objects - 2);
  EXPECT_EQ(report.false_detections, 1);
  // Within 4 px it is found, with its error measured.
  found[0][0].x -= 2.0;
  DetectionEvalReport near;
  score_detections(scenes, found, 4.0, near);
  EXPECT_EQ(near.pooled(true).found + near.pooled(false).found, objects - 1);
  EXPECT_EQ(near.false_detections, 0);
  EXPECT_NEAR(near.pooled(true).position_error + near.pooled(false).position_error, 3.0, 1e-12);
}

TEST(DetectionEval, RefusesMismatchedInputAndBadOptions) {
  DetectionEvalReport report;
  EXPECT_THROW(score_detections(benchmark_scenes(), {}, 4.0, report), Error);
  DetectionEvalConfig config;
  EXPECT_THROW(config.validate(), Error);  // no prior
  config.prior = "x.pt";
  config.scenes_per_type = 0;
  EXPECT_THROW(config.validate(), Error);
  config.scenes_per_type = 4;
  config.match_px = 0;
  EXPECT_THROW(config.validate(), Error);
}

}  // namespace
}  // namespace intent::eval
