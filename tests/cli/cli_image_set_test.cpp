// The `intent` executable on a user's folders of pictures: goal meta-train,
// learn, score and eval on an image set, the familiarity warning, and what
// is refused (a broken picture, options of generated goals).

#include <cmath>
#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "tests/cli/cli_run.hpp"
#include "tests/support/image_sets.hpp"

namespace intent {
namespace {

const std::string kTiny =
    " --image-px 16 --iterations 150 --meta-batch 4 --shots 1,3 --query 6 --channels 8 --hidden 16 --threads 1 "
    "--seed 3";

nlohmann::json last_json(const std::string& output) {
  return nlohmann::json::parse(output.substr(output.rfind("\n{") + 1));
}

// The largest difference between the numbers of two JSON documents of the same shape (infinity when the
// shapes differ): builds of other flags (the sanitized one) compute a record to rounding, not to the bit.
double largest_difference(const nlohmann::json& a, const nlohmann::json& b) {
  if (a.is_number() && b.is_number()) return std::abs(a.get<double>() - b.get<double>());
  if (a.type() != b.type() || a.size() != b.size()) return HUGE_VAL;
  if (!a.is_structured()) return a == b ? 0.0 : HUGE_VAL;
  double largest = 0.0;
  for (auto ia = a.begin(), ib = b.begin(); ia != a.end(); ++ia, ++ib) {
    if (a.is_object() && ia.key() != ib.key()) return HUGE_VAL;
    largest = std::max(largest, largest_difference(*ia, *ib));
  }
  return largest;
}

TEST(CliImageSet, MetaTrainLearnScoreAndEvalOnFoldersOfPictures) {
  testing::TempDir dir;
  testing::write_brightness_set(dir.file("set"), testing::bright_dark_concepts(), 16, 12, 6);
  const std::string prior = dir.file("prior.pt");
  const Outcome train = intent("goal meta-train --image-set " + dir.file("set") + kTiny + " --out " + prior);
  ASSERT_EQ(train.code, 0) << train.output;
  EXPECT_NE(train.output.find("has no validation concepts"), std::string::npos) << train.output;

  // The held-out concept from its positives: its other pictures score above its negatives.
  const std::string held_out = dir.file("set/bright-blue");
  const Outcome learn =
      intent("goal learn --prior " + prior + " --positives-dir " + held_out + "/positives --out " + dir.file("m.pt"));
  ASSERT_EQ(learn.code, 0) << learn.output;
  EXPECT_TRUE(last_json(learn.output).contains("familiarity")) << learn.output;
  const Outcome positives =
      intent("goal score --model " + dir.file("m.pt") + " --images-dir " + held_out + "/positives");
  const Outcome negatives =
      intent("goal score --model " + dir.file("m.pt") + " --images-dir " + held_out + "/negatives");
  ASSERT_EQ(positives.code, 0) << positives.output;
  ASSERT_EQ(negatives.code, 0) << negatives.output;
  // Parsed into locals: a range-for over a member of a temporary reads freed memory.
  const nlohmann::json positive_scores = nlohmann::json::parse(positives.output);
  const nlohmann::json negative_scores = nlohmann::json::parse(negatives.output);
  double lowest_positive = 1e9, highest_negative = -1e9;
  for (const auto& s : positive_scores.at("scores"))
    lowest_positive = std::min(lowest_positive, s.at("log_odds").get<double>());
  for (const auto& s : negative_scores.at("scores"))
    highest_negative = std::max(highest_negative, s.at("log_odds").get<double>());
  EXPECT_GT(lowest_positive, highest_negative);
  EXPECT_TRUE(positive_scores.contains("support_familiarity"));

  // Uniform noise as positives: a goal is still learned, with a warning that says it is a guess.
  testing::write_pictures(dir.file("noise"), testing::noise_pictures(3, 16, 4));
  const Outcome noise =
      intent("goal learn --prior " + prior + " --positives-dir " + dir.file("noise") + " --out " + dir.file("n.pt"));
  ASSERT_EQ(noise.code, 0) << noise.output;
  EXPECT_NE(noise.output.find("warning: the positives do not look like the images the prior was trained on"),
            std::string::npos)
      << noise.output;
  EXPECT_TRUE(last_json(noise.output).at("familiarity").at("warns").get<bool>());

  // No --pretrained: without trunk pretraining, the trunk methods read the prior's own trunk.
  const Outcome eval = intent("goal eval --image-set " + dir.file("set") + " --prior " + prior +
                              " --shots 1,3 --episodes 3 --query 6 --out " + dir.file("eval"));
  ASSERT_EQ(eval.code, 0) << eval.output;
  const std::string summary = testing::slurp(dir.file("eval/summary.md"));
  EXPECT_NE(summary.find("| bright-blue | flo | 3 |"), std::string::npos) << summary;
  EXPECT_NE(summary.find("| bright-blue | pixel | 3 |"), std::string::npos) << summary;
  EXPECT_NE(summary.find("| bright-blue | trunk-distance | 3 |"), std::string::npos) << summary;
  EXPECT_TRUE(is_png(dir.file("eval/accuracy.png")));
}

TEST(CliImageSet, ABrokenPictureOrAnOptionOfGeneratedGoalsIsRefusedWithNothingWritten) {
  testing::TempDir dir;
  testing::write_brightness_set(dir.file("set"), testing::bright_dark_concepts(), 16, 6, 1);
  const std::string set = dir.file("set"), prior = dir.file("prior.pt");
  std::ofstream(set + "/dark-red/positives/999.png") << "\x89PNG\r\n\x1a\n cut short";
  const Outcome broken = intent("goal meta-train --image-set " + set + kTiny + " --out " + prior);
  EXPECT_EQ(broken.code, 2) << broken.output;
  EXPECT_NE(broken.output.find(set + "/dark-red/positives/999.png"), std::string::npos) << broken.output;
  EXPECT_FALSE(testing::exists(prior));
  std::filesystem::remove(set + "/dark-red/positives/999.png");
  for (const std::string& args :
       {"goal meta-train --image-set " + set + " --families present --out " + prior,
        "goal meta-train --image-set " + set + " --curriculum ladder --out " + prior,
        "goal meta-train --image-set " + set + " --architecture cells --out " + prior,
        "goal meta-train --image-px 32 --out " + prior,
        "goal eval --image-set " + set + " --methods posterior --out " + dir.file("e"),
        "goal eval --image-set " + set + " --methods pixel --split validation --out " + dir.file("e"),
        "goal eval --image-set " + set + " --methods pixel --concepts 3 --out " + dir.file("e"),
        "goal eval --image-set " + dir.file("missing") + " --methods pixel --out " + dir.file("e")}) {
    const Outcome o = intent(args);
    EXPECT_EQ(o.code, 2) << args << "\n" << o.output;
    EXPECT_EQ(o.output.find("Segmentation"), std::string::npos) << o.output;
  }
  EXPECT_FALSE(testing::exists(prior));
  EXPECT_FALSE(testing::exists(dir.file("e/summary.md")));
}

TEST(CliImageSet, APriorWithoutTheRecordGetsItAndThenWarnsOnNoiseButNotOnAHeldOutConcept) {
  testing::TempDir dir;
  const std::string shipped = std::string(INTENT_SOURCE_DIR) + "/data/goals/posterior.pt", prior = dir.file("p.pt");
  // The shipped prior holds the record already; the record made anew is the same, and the parameters stay.
  const Outcome made = intent("goal familiarity --prior " + shipped + " --out " + prior);
  ASSERT_EQ(made.code, 0) << made.output;
  const auto info = [](const std::string& model) {
    return nlohmann::json::parse(intent("model info " + model).output);
  };
  EXPECT_EQ(info(prior).at("digest"), info(shipped).at("digest"));
  // The bank's entries are rounded to 0.001: an entry at a rounding boundary may move by one step.
  EXPECT_LE(
      largest_difference(info(prior).at("metadata").at("familiarity"), info(shipped).at("metadata").at("familiarity")),
      1.5e-3);
  ASSERT_EQ(
      intent("scenes --concept-family near --split test --positives 5 --negatives 0 --seed 7 --out " + dir.file("s"))
          .code,
      0);
  const Outcome held_out =
      intent("goal learn --prior " + prior + " --positives-dir " + dir.file("s/positives") + " --out " + dir.file("m"));
  ASSERT_EQ(held_out.code, 0) << held_out.output;
  EXPECT_FALSE(last_json(held_out.output).at("familiarity").at("warns").get<bool>()) << held_out.output;
  testing::write_pictures(dir.file("noise"), testing::noise_pictures(5, 64, 5));
  const Outcome noise =
      intent("goal learn --prior " + prior + " --positives-dir " + dir.file("noise") + " --out " + dir.file("n"));
  // The posterior may refuse noise outright (nothing detected); when it learns a goal, it says it is a guess.
  if (noise.code == 0) {
    EXPECT_TRUE(last_json(noise.output).at("familiarity").at("warns").get<bool>()) << noise.output;
  }
  // A learned classifier is not a prior: its trunk may have moved.
  EXPECT_EQ(intent("goal familiarity --prior " + dir.file("m") + " --out " + dir.file("x.pt")).code, 2);
}

#ifdef INTENT_SANITIZED_BUILD
// Instrumented, 600 iterations took 439 s (the longest test of the sanitized suite): the sanitizers
// look at the code paths, which a short run covers; the accuracy is the uninstrumented build's check.
constexpr const char* kDigitTraining = "60 --validate-every 20";  // iterations, then validations
constexpr bool kChecksAccuracy = false;
#else
constexpr const char* kDigitTraining = "600 --validate-every 200";
constexpr bool kChecksAccuracy = true;
#endif

TEST(CliImageSet, ADigitsSliceTrainsAPriorThatLearnsUnseenDigitsAndFlagsPicturesFromElsewhere) {
  // A slice of scripts/digits-benchmark.sh: 40 UCI digits of each kind (from Debian's python3-sklearn; no
  // generator of intent wrote them), digits 0-5 turned and mirrored to train on, 7-9 held out.
  testing::TempDir dir;
  const std::string set = dir.file("digits"), prior = dir.file("prior.pt");
  const Outcome built = run_binary(
      "/usr/bin/python3", std::string(INTENT_SOURCE_DIR) + "/scripts/digits-image-set.py " + set + " --per-digit 40");
  ASSERT_EQ(built.code, 0) << built.output;
  const Outcome train = intent("goal meta-train --image-set " + set +
                               " --image-px 32 --dihedral-concepts --pooled --shots 1,5 --iterations " +
                               kDigitTraining + " --validation-concepts 8 --seed 0 --out " + prior);
  ASSERT_EQ(train.code, 0) << train.output;
  const Outcome eval = intent("goal eval --image-set " + set + " --prior " + prior +
                              " --methods flo,pixel --shots 5 --episodes 4 --query 10 --out " + dir.file("eval"));
  ASSERT_EQ(eval.code, 0) << eval.output;
  const std::string summary = testing::slurp(dir.file("eval/summary.md"));
  const std::string row = "| all | flo | 5 | ";
  const std::size_t at = summary.find(row);
  ASSERT_NE(at, std::string::npos) << summary;
  // accuracy, then ROC-AUC: the second cell.
  const std::size_t auc_at = summary.find("| ", summary.find("] ", at + row.size())) + 2;
  if (kChecksAccuracy) {
    EXPECT_GT(std::stod(summary.substr(auc_at)), 0.9) << summary;  // measured 0.97
  }
  // An unseen digit looks like the training pictures; tabletop scenes do not.
  const Outcome seven = intent("goal learn --prior " + prior + " --positives-dir " + set + "/digit-7/positives --out " +
                               dir.file("seven.pt"));
  ASSERT_EQ(seven.code, 0) << seven.output;
  if (kChecksAccuracy) {
    EXPECT_FALSE(last_json(seven.output).at("familiarity").at("warns").get<bool>()) << seven.output;
  }
  ASSERT_EQ(intent("scenes --concept-family zone --positives 3 --negatives 0 --out " + dir.file("scenes")).code, 0);
  const Outcome scenes = intent("goal learn --prior " + prior + " --positives-dir " + dir.file("scenes/positives") +
                                " --out " + dir.file("scenes.pt"));
  ASSERT_EQ(scenes.code, 0) << scenes.output;
  if (kChecksAccuracy) {
    EXPECT_TRUE(last_json(scenes.output).at("familiarity").at("warns").get<bool>()) << scenes.output;
  }
}

}  // namespace
}  // namespace intent
