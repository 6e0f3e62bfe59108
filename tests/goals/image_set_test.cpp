// Image sets: a user's folders of pictures become concepts, malformed sets
// are refused naming the file and field, and FLO meta-trained on them learns
// a held-out concept from its positives alone.

#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>

#include "intent/common/error.hpp"
#include "intent/goals/flo.hpp"
#include "intent/goals/image_set.hpp"
#include "intent/goals/metrics.hpp"
#include "tests/support/image_sets.hpp"
#include "tests/support/temp_dir.hpp"

namespace intent::goals {
namespace {

using testing::BrightnessConcept;
using worlds::TaskSetSplit;

// What read_image_set says of `root`: its message, or "" when it reads.
std::string refusal(const std::string& root) {
  try {
    read_image_set(root, 16, nullptr);
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

TEST(ImageSet, ReadsEveryFolderConvertedAndFallsBackToOtherConceptsForNegatives) {
  testing::TempDir dir;
  Rng rng(1);
  // Any size and grey: converted to 16 px BGR.
  testing::write_textures(dir.file("a/positives"), true, 0, 40, 3, rng);
  std::filesystem::create_directories(dir.file("b/positives"));
  cv::imwrite(dir.file("b/positives/grey.png"), cv::Mat(8, 8, CV_8UC1, cv::Scalar(30)));
  cv::imwrite(dir.file("b/positives/wide.png"), cv::Mat(10, 30, CV_8UC3, cv::Scalar(1, 2, 3)));
  testing::write_textures(dir.file("c/positives"), false, 1, 16, 4, rng);
  testing::write_textures(dir.file("shared"), false, 2, 16, 2, rng);
  dir.write("images.json", R"({"format": "intent.image-set", "version": 1, "concepts": [
    {"dir": "a", "name": "bright blue"}, {"dir": "b"},
    {"dir": "c", "split": "test", "negatives": ["shared", "a/positives"]}]})");
  std::string notice;
  const ImageSet set = read_image_set(dir.path(), 16, &notice);
  ASSERT_EQ(set.concepts.size(), 3u);
  EXPECT_EQ(set.concepts[0].name, "bright blue");
  EXPECT_EQ(set.concepts[1].name, "b");
  EXPECT_EQ(set.concepts[2].split, TaskSetSplit::Test);
  EXPECT_EQ(set.of(TaskSetSplit::Train), (std::vector<std::size_t>{0, 1}));
  for (const ImageConcept& c : set.concepts)
    for (const cv::Mat& m : c.positives) EXPECT_TRUE(m.rows == 16 && m.cols == 16 && m.type() == CV_8UC3);
  EXPECT_NE(notice.find("resized 40x40 to 16x16 (and 4 more images converted)"), std::string::npos) << notice;
  // a has no negatives: b's positives serve; c's are the folders its entry names, in order.
  EXPECT_EQ(set.negatives_of(0).size(), 2u);
  EXPECT_EQ(set.negatives_of(0)[0]->at<cv::Vec3b>(0, 0), cv::Vec3b(30, 30, 30)) << "b's grey image, replicated";
  EXPECT_EQ(set.negatives_of(0)[1]->at<cv::Vec3b>(0, 0), cv::Vec3b(1, 2, 3)) << "b's wide image, cropped";
  EXPECT_EQ(set.negatives_of(2).size(), 5u);
  EXPECT_EQ(set.concepts[2].negative_files.front(), dir.file("shared/100.png"));
}

TEST(ImageSet, MalformedSetsAreRefusedNamingTheFileAndField) {
  testing::TempDir dir;
  Rng rng(2);
  testing::write_textures(dir.file("a/positives"), true, 0, 16, 3, rng);
  testing::write_textures(dir.file("b/positives"), false, 0, 16, 3, rng);
  testing::write_textures(dir.file("c/positives"), false, 1, 16, 3, rng);
  std::filesystem::create_directories(dir.file("empty/positives"));
  std::filesystem::create_directories(dir.file("nopositives"));
  std::ofstream(dir.file("b/positives/broken.png")) << "\x89PNG\r\n\x1a\n truncated";
  const std::string index = dir.file("images.json");
  struct Case {
    std::string json, expected;
  };
  const std::string head = R"({"format": "intent.image-set", "version": 1, "concepts": )";
  const Case cases[] = {
      {R"({"format": "intent.tasks", "version": 1, "concepts": []})", "format"},
      {head + "[]}", "concepts"},
      {head + R"([{"dir": "a"}, {"dir": "b"}]})", dir.file("b/positives/broken.png")},
      {head + R"([{"dir": "a"}, {"dir": "nopositives"}]})", "concepts[1].dir"},
      {head + R"([{"dir": "a"}, {"dir": "empty"}]})", dir.file("empty/positives")},
      {head + R"([{"dir": "a"}, {"dir": "./a"}]})", "concepts[1].dir"},
      {head + R"([{"dir": "a", "split": "test"}, {"dir": "c", "negatives": "a/positives"}]})", "concepts[0].dir"},
      {head + R"([{"dir": "a", "negatives": "missing"}]})", dir.file("missing")},
      {head + R"([{"dir": "a", "negatives": []}]})", "concepts[0].negatives"},
      {head + R"([{"dir": "a", "split": "holdout"}]})", "concepts[0].split"},
  };
  for (const Case& c : cases) {
    std::ofstream(index) << c.json;
    const std::string message = refusal(dir.path());
    EXPECT_NE(message.find(c.expected), std::string::npos) << c.json << "\n -> " << message;
    // A field is named with the index it is in; a folder or image by its own path.
    if (c.expected.find('/') == std::string::npos) {
      EXPECT_EQ(message.rfind(index, 0), 0u) << message;
    }
  }
  std::filesystem::remove(index);
  EXPECT_NE(refusal(dir.path()).find(index), std::string::npos);
}

TEST(ImageTask, DrawsDisjointPositivesAndTheConceptsNegativesDeterministically) {
  testing::TempDir dir;
  testing::write_brightness_set(dir.path(), {{"a", "train", true, 0}, {"b", "train", false, 0}}, 16, 6, 3);
  const ImageSet set = read_image_set(dir.path(), 16, nullptr);
  Rng rng(4), again(4);
  const ConceptTask task = image_task(set, 0, 2, 8, rng);
  EXPECT_EQ(task.support.size(), 2u);
  // 4 positives are left for the query (fewer than 8); 8 negatives, drawn again once the 6 run out.
  EXPECT_EQ(std::count(task.labels.begin(), task.labels.end(), 1), 4);
  EXPECT_EQ(std::count(task.labels.begin(), task.labels.end(), 0), 8);
  for (std::size_t q = 0; q < task.query.size(); ++q)
    EXPECT_EQ(cv::mean(task.query[q])[1] > 100, task.labels[q] == 1) << "positives are bright, negatives dark";
  for (const cv::Mat& s : task.support)
    for (std::size_t q = 0; q < 4; ++q) EXPECT_GT(cv::norm(s, task.query[q]), 0.0) << "support and query disjoint";
  const ConceptTask same = image_task(set, 0, 2, 8, again);
  for (std::size_t q = 0; q < task.query.size(); ++q) EXPECT_EQ(cv::norm(task.query[q], same.query[q]), 0.0);
  Rng more(5);
  try {
    image_task(set, 0, 6, 8, more);
    ADD_FAILURE() << "6 positives cannot give K = 6 and a query";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("concepts[0].dir"), std::string::npos) << e.what();
  }
}

TEST(ImageSet, DihedralConceptsAreTurnedAndMirroredWithTheirNegativesAlike) {
  testing::TempDir dir;
  // A picture with a bright top-left corner, so that every transform moves it somewhere else.
  for (const char* concept : {"a", "b", "held-out"})
    std::filesystem::create_directories(dir.file(concept) + "/positives");
  cv::Mat corner(16, 16, CV_8UC3, cv::Scalar(0, 0, 0));
  corner(cv::Rect(0, 0, 4, 2)) = cv::Scalar(255, 255, 255);
  cv::imwrite(dir.file("a/positives/1.png"), corner);
  cv::Mat bottom(16, 16, CV_8UC3, cv::Scalar(9, 9, 9));  // b's: a bright bottom-right corner
  bottom(cv::Rect(12, 14, 4, 2)) = cv::Scalar(200, 200, 200);
  cv::imwrite(dir.file("b/positives/1.png"), bottom);
  cv::imwrite(dir.file("held-out/positives/1.png"), corner);
  dir.write("images.json", R"({"format": "intent.image-set", "version": 1, "concepts": [
    {"dir": "a"}, {"dir": "b"}, {"dir": "held-out", "split": "test", "negatives": "b/positives"}]})");
  const ImageSet set = with_dihedral_concepts(read_image_set(dir.path(), 16, nullptr));
  ASSERT_EQ(set.concepts.size(), 3u + 2u * 7u);
  EXPECT_EQ(set.of(TaskSetSplit::Train).size(), 16u);
  EXPECT_EQ(set.of(TaskSetSplit::Test), (std::vector<std::size_t>{2}));
  EXPECT_EQ(set.concepts[3].name, "a (turned 90)");
  EXPECT_EQ(set.concepts[9].name, "a (mirrored, turned 270)");
  cv::Mat turned;
  cv::rotate(corner, turned, cv::ROTATE_90_CLOCKWISE);
  EXPECT_EQ(cv::norm(set.concepts[3].positives[0], turned), 0.0);
  // Eight distinct pictures of a's corner, one per transform.
  std::vector<cv::Mat> seen{set.concepts[0].positives[0]};
  for (std::size_t c = 3; c < 10; ++c) {
    for (const cv::Mat& m : seen) EXPECT_GT(cv::norm(m, set.concepts[c].positives[0]), 0.0) << set.concepts[c].name;
    seen.push_back(set.concepts[c].positives[0]);
  }
  // a's negatives stay b's pictures alone, not the transformed concepts'; a turned's are b's turned.
  ASSERT_EQ(set.negatives_of(0).size(), 1u);
  EXPECT_EQ(cv::norm(*set.negatives_of(0)[0], set.concepts[1].positives[0]), 0.0);
  ASSERT_EQ(set.negatives_of(3).size(), 1u);
  cv::Mat b_turned;
  cv::rotate(bottom, b_turned, cv::ROTATE_90_CLOCKWISE);
  EXPECT_EQ(cv::norm(*set.negatives_of(3)[0], b_turned), 0.0) << "a task never tells concepts apart by orientation";
}

FloConfig brightness_config(const std::string& set) {
  FloConfig c;
  c.architecture = GoalArchitecture::Convnet;
  c.image_set = set;
  c.image_px = 16;
  c.iterations = 150;
  c.meta_batch = 4;
  c.shots = {1, 3};
  c.query = 6;
  c.channels = 8;
  c.hidden = 16;
  c.validation_every = 0;
  c.threads = 1;
  c.seed = 3;
  return c;
}

TEST(FloImageSet, MetaTrainsOnBrightAndDarkConceptsToAucOneOnAHeldOutOne) {
  testing::TempDir dir;
  testing::write_brightness_set(dir.path(), testing::bright_dark_concepts(), 16, 12, 6);
  const FloConfig config = brightness_config(dir.path());
  flo_meta_train(config, dir.file("prior.pt"), false);
  const GoalClassifier prior = GoalClassifier::load(dir.file("prior.pt"));
  EXPECT_EQ(prior.image_px(), 16);
  EXPECT_EQ(prior.metadata().at("family"), "image-set");
  // bright blue, never trained on: 3 positives, then its other positives against its negatives (dark blue).
  const ImageSet set = read_image_set(dir.path(), 16, nullptr);
  const ImageConcept& held_out = set.concepts.at(set.of(TaskSetSplit::Test).at(0));
  const std::vector<cv::Mat> support(held_out.positives.begin(), held_out.positives.begin() + 3);
  std::vector<cv::Mat> query(held_out.positives.begin() + 3, held_out.positives.end());
  std::vector<int> labels(query.size(), 1);
  for (const cv::Mat& m : held_out.negatives) query.push_back(m), labels.push_back(0);
  EXPECT_EQ(roc_auc(prior.adapted(support).log_odds(query), labels), 1.0);
  // And a dark concept: the prior adapts to what the positives show, not to brightness as such.
  std::vector<cv::Mat> dark_query(held_out.negatives.begin() + 3, held_out.negatives.end());
  std::vector<int> dark_labels(dark_query.size(), 1);
  for (const cv::Mat& m : held_out.positives) dark_query.push_back(m), dark_labels.push_back(0);
  const std::vector<cv::Mat> dark_support(held_out.negatives.begin(), held_out.negatives.begin() + 3);
  EXPECT_EQ(roc_auc(prior.adapted(dark_support).log_odds(dark_query), dark_labels), 1.0);
  // Fresh pictures of a training concept look like the training images; uniform noise does not.
  Rng rng(9);
  std::vector<cv::Mat> fresh;
  for (int k = 0; k < 3; ++k) fresh.push_back(testing::texture(true, 2, 16, rng));
  const std::optional<FamiliarityCheck> familiar = prior.familiarity(fresh);
  ASSERT_TRUE(familiar);
  EXPECT_FALSE(familiar->warns()) << familiar->text();
  const std::vector<cv::Mat> noise = testing::noise_pictures(3, 16, 9);
  const FamiliarityCheck unfamiliar = *prior.familiarity(noise);
  EXPECT_TRUE(unfamiliar.warns()) << unfamiliar.text();
  EXPECT_LT(unfamiliar.confidence, kUnfamiliarConfidence) << unfamiliar.text();
}

TEST(FloImageSet, ASetOfAHandfulOfPicturesTrainsAPriorWithoutAFamiliarityRecord) {
  testing::TempDir dir;
  Rng rng(8);
  testing::write_textures(dir.file("a/positives"), true, 0, 16, 2, rng);
  testing::write_textures(dir.file("b/positives"), false, 0, 16, 2, rng);
  dir.write("images.json", R"({"format": "intent.image-set", "version": 1, "concepts": [{"dir": "a"}, {"dir": "b"}]})");
  FloConfig config = brightness_config(dir.path());
  config.iterations = 3;
  config.shots = {1};
  flo_meta_train(config, dir.file("prior.pt"), false);
  const GoalClassifier prior = GoalClassifier::load(dir.file("prior.pt"));
  EXPECT_FALSE(prior.familiarity({testing::texture(true, 0, 16, rng)}).has_value());
  EXPECT_THROW(prior.with_familiarity(dir.path(), 0), Error) << "4 pictures are too few to rank against";
}

TEST(FloImageSet, RefusesWhatNeedsTheGeneratorsScenes) {
  FloConfig c = brightness_config("set");
  c.architecture = GoalArchitecture::Cells;
  EXPECT_THROW(c.validate(), Error);
  c = brightness_config("set");
  c.curriculum = Curriculum::Ladder;
  EXPECT_THROW(c.validate(), Error);
  c = brightness_config("set");
  c.image_px = 8;
  EXPECT_THROW(c.validate(), Error);
  c = brightness_config("");
  EXPECT_THROW(c.validate(), Error) << "tabletop scenes are 64 px";
}

}  // namespace
}  // namespace intent::goals
