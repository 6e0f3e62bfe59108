// The goal protocol's families: each draws goals whose positives satisfy
// them, on streams of their own; the foreign families' pictures are their
// scenes seen through another camera.

#include <set>

#include <gtest/gtest.h>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "intent/common/error.hpp"
#include "intent/eval/goal_families.hpp"

namespace intent::eval {
namespace {

const std::vector<std::string> kFamilies = {"present",    "zone",       "near",         "offset", "zone-colour",
                                            "near-shape", "between",    "left-of",      "pair",   "noise",
                                            "blurred",    "recoloured", "near-and-zone"};

TEST(GoalFamilies, EveryFamilyDrawsGoalsItsPositivesSatisfyOnAStreamOfItsOwn) {
  std::set<std::uint64_t> streams;
  for (const std::string& family : kFamilies) {
    streams.insert(goal_family_stream(family));
    Rng rng(3);
    const DrawnGoal g = draw_goal(family, worlds::ConceptSplit::Test, 0, rng);
    if (family == "noise") continue;  // no scene to satisfy
    for (int k = 0; k < 3; ++k) EXPECT_TRUE(g.holds(g.positive(rng))) << family;
    EXPECT_FALSE(g.holds(g.hard_negative(rng))) << family;
  }
  EXPECT_EQ(streams.size(), kFamilies.size());
  EXPECT_THROW(check_goal_family("blurry"), Error);
}

// The mean absolute Laplacian: how much fine detail a picture holds.
double detail(const cv::Mat& picture) {
  cv::Mat grey, laplacian;
  cv::cvtColor(picture, grey, cv::COLOR_BGR2GRAY);
  cv::Laplacian(grey, laplacian, CV_64F);
  return cv::mean(cv::abs(laplacian))[0];
}

TEST(GoalFamilies, ForeignPositivesAreTheirScenesBlurredOrWithChannelsPermuted) {
  for (const std::string family : {"blurred", "recoloured"}) {
    Rng rng(5);
    const DrawnGoal g = draw_goal(family, worlds::ConceptSplit::Test, 0, rng);
    ASSERT_TRUE(g.picture) << family;
    EXPECT_TRUE(g.truth.empty()) << family << ": no goal of the renderer's to name";
    EXPECT_EQ(g.spec.rfind(family + "(", 0), 0u) << g.spec;
    const worlds::TabletopScene scene = g.positive(rng);
    const cv::Mat plain = worlds::render_tabletop(scene), seen = g.picture(scene, rng);
    ASSERT_EQ(seen.size(), plain.size());
    if (family == "blurred") {
      EXPECT_LT(detail(seen), 0.5 * detail(plain));
      continue;
    }
    // Each channel of the picture is one of the render's, and not all in place.
    cv::Mat plain_channels[3], seen_channels[3];
    cv::split(plain, plain_channels);
    cv::split(seen, seen_channels);
    int in_place = 0;
    for (int c = 0; c < 3; ++c) {
      bool found = false;
      for (int d = 0; d < 3; ++d) found = found || cv::norm(seen_channels[c], plain_channels[d], cv::NORM_INF) == 0;
      EXPECT_TRUE(found) << "channel " << c;
      in_place += cv::norm(seen_channels[c], plain_channels[c], cv::NORM_INF) == 0;
    }
    EXPECT_LT(in_place, 3);
  }
}

}  // namespace
}  // namespace intent::eval
