// FLO meta-training runs, resumes bit for bit and checks its files; the
// shipped prior learns a held-out concept from 5 positives.

#include <algorithm>
#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>

#include "intent/common/error.hpp"
#include "intent/common/test_steps.hpp"
#include "intent/common/torch/model_archive.hpp"
#include "intent/goals/concept_tasks.hpp"
#include "intent/goals/flo.hpp"
#include "intent/goals/goal_net.hpp"
#include "intent/goals/metrics.hpp"
#include "intent/goals/posterior_prior.hpp"
#include "tests/support/image_sets.hpp"
#include "tests/support/temp_dir.hpp"

namespace intent::goals {
namespace {

FloConfig tiny(int iterations) {
  FloConfig c;
  c.iterations = iterations;
  c.meta_batch = 2;
  c.shots = {2};
  c.query = 2;
  c.channels = 4;
  c.hidden = 6;
  c.validation_every = 0;
  c.seed = 5;
  return c;
}

std::vector<torch::Tensor> parameters_of(const std::string& path) {
  ModelFile f = load_model_file(path, "goal");
  std::vector<torch::Tensor> out;
  for (const std::string& key : f.archive.keys())
    if (key.rfind("param.", 0) == 0 || key.rfind("extra.", 0) == 0) out.push_back(read_tensor(f.archive, key, path));
  return out;
}

TEST(FloMetaTrain, ResumingIsBitIdenticalToAnUninterruptedRun) {
  testing::TempDir dir;
  for (int order : {1, 2}) {
    FloConfig c = tiny(6);
    c.order = order;
    c.pretrain_trunk = 2;
    const std::string whole = dir.file("whole.pt"), parts = dir.file("parts.pt");
    flo_meta_train(c, whole, false);
    FloConfig first = c;
    first.iterations = 3;
    EXPECT_EQ(flo_meta_train(first, parts, false).resumed_from, 0);
    // Training is deterministic, so equal tensors alone would not show that the checkpoint was used: the resumed
    // run must also have begun at its iteration.
    EXPECT_EQ(flo_meta_train(c, parts, true).resumed_from, 3) << "order " << order;
    const auto a = parameters_of(whole), b = parameters_of(parts);
    ASSERT_EQ(a.size(), b.size());
    for (std::size_t i = 0; i < a.size(); ++i)
      EXPECT_TRUE(torch::equal(a[i], b[i])) << "order " << order << " tensor " << i;
    for (const char* suffix : {".ckpt", ".curves.csv", ".curves.png"}) EXPECT_TRUE(testing::exists(whole + suffix));
    std::filesystem::remove(whole + ".ckpt");
    std::filesystem::remove(parts + ".ckpt");
  }
  FloConfig other = tiny(8);
  flo_meta_train(tiny(2), dir.file("p.pt"), false);
  other.inner_lr = 0.3;
  EXPECT_THROW(flo_meta_train(other, dir.file("p.pt"), true), Error);
}

TEST(FloMetaTrain, ResultsAreBitIdenticalForAnyNumberOfWorkerThreads) {
  // Concepts of a meta-batch run on worker threads, summed in task order.
  testing::TempDir dir;
  FloConfig c = tiny(3);
  c.meta_batch = 3;
  std::vector<std::vector<torch::Tensor>> runs;
  for (int threads : {1, 2}) {
    c.threads = threads;
    const std::string out = dir.file("t" + std::to_string(threads) + ".pt");
    flo_meta_train(c, out, false);
    runs.push_back(parameters_of(out));
  }
  ASSERT_EQ(runs[0].size(), runs[1].size());
  for (std::size_t i = 0; i < runs[0].size(); ++i) EXPECT_TRUE(torch::equal(runs[0][i], runs[1][i])) << "tensor " << i;
  // And training moved the parameters: equal runs of an idle trainer prove nothing.
  GoalNetSpec spec;
  spec.architecture = c.architecture, spec.channels = c.channels, spec.hidden = c.hidden;
  const GoalNet init(spec, c.seed);
  const GoalClassifier trained = GoalClassifier::load(dir.file("t1.pt"));
  std::size_t moved = 0;
  const std::vector<std::string> names = init.parameter_names();
  ModelFile f = load_model_file(dir.file("t1.pt"), "goal");
  for (std::size_t j = 0; j < names.size(); ++j)
    moved += !torch::equal(init.parameters()[j], read_tensor(f.archive, "param." + names[j], dir.file("t1.pt")));
  EXPECT_GT(moved, names.size() / 2) << "tensors moved by training: " << moved << " of " << names.size();
  EXPECT_EQ(trained.method(), "flo");
}

TEST(FloMetaTrain, AnAnchoredPriorKeepsItsGivenTrunkAndAdaptsWithItsTrainingSteps) {
  // From the shipped posterior's trunk: meta-training moves the head's scalars and step sizes, never the trunk;
  // the background means are set; the prior adapts with the steps it was trained with, and after a few
  // meta-iterations already separates held-out relations from their hard negatives.
  testing::TempDir dir;
  const std::string trunk = std::string(INTENT_SOURCE_DIR) + "/data/goals/posterior.pt";
  FloConfig c;
  c.head = CellHead::Anchored;
  c.trunk = trunk;
  c.iterations = 12;
  c.inner_steps = 2;
  c.meta_batch = 4;
  c.validation_every = 0;
  const std::string out = dir.file("anchored.pt");
  EXPECT_EQ(flo_meta_train(c, out, false).test_steps, 2);
  const GoalClassifier prior = GoalClassifier::load(out);
  EXPECT_EQ(prior.test_steps(), 2);
  EXPECT_EQ(prior.metadata().at("model").at("head"), "anchored");
  ModelFile given = load_model_file(trunk, "goal"), made = load_model_file(out, "goal");
  for (const char* name : {"param.conv1.w", "param.conv4.ln_shift", "param.readout.w"})
    EXPECT_TRUE(torch::equal(read_tensor(given.archive, name, trunk), read_tensor(made.archive, name, out))) << name;
  EXPECT_GT(read_tensor(made.archive, "param.head.background.unary_type", out).abs().sum().item<double>(), 0.0);
  EXPECT_NE(read_tensor(made.archive, "param.head.bias", out).item<double>(), -1.0);
  EXPECT_EQ(read_tensor(made.archive, "extra.alpha.head.pair_bumps", out).numel(), 2);  // one per inner step
  double auc = 0.0;
  const int concepts = 8;
  for (int i = 0; i < concepts; ++i) {
    const ConceptTask task = concept_task(99, worlds::ConceptSplit::Test,
                                          {worlds::ConceptFamily::Near, worlds::ConceptFamily::Offset}, 5, 20, 0, i);
    auc += roc_auc(prior.adapted(task.support).probabilities(task.query), task.labels) / concepts;
  }
  // The shipped pooled prior scores 0.76 on these families (data/goals/README.md).
  EXPECT_GT(auc, 0.85);
}

TEST(GoalClassifier, RoundTripsAndRejectsDamagedOrForeignFiles) {
  testing::TempDir dir;
  FloConfig c = tiny(2);
  c.validation_every = 1;
  c.validation_concepts = 2;
  const FloSummary s = flo_meta_train(c, dir.file("p.pt"), false);
  EXPECT_GE(s.validation_auc, 0.0);
  const GoalClassifier prior = GoalClassifier::load(dir.file("p.pt"));
  // The test-time steps by the one rule (intent/common/test_steps.hpp), recorded as MandRIL records them.
  EXPECT_EQ(prior.test_steps(), s.test_steps);
  EXPECT_EQ(prior.metadata().at("test_steps"), s.test_steps);
  EXPECT_EQ(prior.metadata().at("training").at("test_step_choice").size(),
            test_step_candidates(c.inner_steps, 10).size());
  Rng rng(1);
  const ConceptTask task = concept_task(worlds::parse_concept("present(3)"), worlds::ConceptSplit::Train, 3, 4, rng);
  const GoalClassifier adapted = prior.adapted(task.support, 2);
  adapted.save(dir.file("a.pt"), {{"note", "x"}});
  const GoalClassifier again = GoalClassifier::load(dir.file("a.pt"));
  EXPECT_EQ(again.probabilities(task.query), adapted.probabilities(task.query));
  EXPECT_EQ(again.metadata().at("note"), "x");
  EXPECT_THROW(prior.adapted({}), Error);
  EXPECT_THROW(prior.probabilities({cv::Mat(32, 32, CV_8UC3)}), Error);

  std::string bytes;
  {
    std::ifstream in(dir.file("p.pt"), std::ios::binary);
    bytes.assign(std::istreambuf_iterator<char>(in), {});
  }
  std::ofstream(dir.file("truncated.pt"), std::ios::binary) << bytes.substr(0, bytes.size() / 2);
  std::ofstream(dir.file("text.pt")) << "not a model";
  for (const char* bad : {"truncated.pt", "text.pt", "missing.pt"}) {
    try {
      GoalClassifier::load(dir.file(bad));
      ADD_FAILURE() << bad;
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find(bad), std::string::npos) << e.what();
    }
  }
  // A reward prior is not a goal classifier.
  EXPECT_THROW(GoalClassifier::load(std::string(INTENT_SOURCE_DIR) + "/data/priors/sprite.pt"), Error);
}

TEST(ShippedFloPrior, LearnsHeldOutRelationsFromFivePositivesAndNamesTheirObjects) {
  // Held-out near and offset concepts (unseen object types, unseen lengths), against negatives half of which
  // are near misses, mirrored offsets and look-alikes: the families the pooled head ranked at 0.74-0.76.
  const GoalClassifier prior = GoalClassifier::load(std::string(INTENT_SOURCE_DIR) + "/data/goals/flo.pt");
  double auc = 0.0;
  const int concepts = 12;
  for (int i = 0; i < concepts; ++i) {
    const ConceptTask task = concept_task(99, worlds::ConceptSplit::Test,
                                          {worlds::ConceptFamily::Near, worlds::ConceptFamily::Offset}, 5, 20, 0, i);
    const GoalClassifier model = prior.adapted(task.support);
    auc += roc_auc(model.log_odds(task.query), task.labels) / concepts;
    // The objects it names in a fresh positive (query_scenes[0]): the concept's two come first.
    const worlds::TabletopScene& scene = task.query_scenes.front();
    const std::vector<int> named = model.subject_objects(scene);
    ASSERT_GE(named.size(), 2u) << task.concept.spec();
    const std::vector<int> first_two{named[0], named[1]};
    for (int descriptor : {task.concept.a, task.concept.b}) {
      const int index = static_cast<int>(scene.find(descriptor) - scene.objects.data());
      EXPECT_NE(std::find(first_two.begin(), first_two.end(), index), first_two.end())
          << task.concept.spec() << ": object " << index;
    }
  }
  // 0.90, the target for the hard negatives alone, which the AUC over all negatives must clear.
  // (Measured 0.975; the pooled head, flo-pooled.pt, would fail it.)
  EXPECT_GT(auc, 0.90) << auc;
}

TEST(GoalClassifier, ACalibratedPriorsModelsMapTheirLogOddsByTheNearestKAndKeepTheMapInTheirFile) {
  testing::TempDir dir;
  const GoalClassifier prior = GoalClassifier::load(std::string(INTENT_SOURCE_DIR) + "/data/goals/flo.pt");
  // The shipped prior's own table replaced by the identity: the raw logit is what the table below maps.
  const GoalClassifier raw = prior.with_calibration({{1}, {{1.0, 0.0}}}, nullptr);
  const CalibrationTable table{{1, 5}, {{0.5, 1.0}, {2.0, -1.0}}};
  const GoalClassifier calibrated = raw.with_calibration(table, {{"note", "test"}});
  EXPECT_EQ(calibrated.metadata().at("calibration").at("note"), "test");
  Rng rng(2);
  const ConceptTask task = concept_task(worlds::parse_concept("present(3)"), worlds::ConceptSplit::Train, 4, 6, rng);
  for (const auto& [positives, map] : {std::pair{2, table.maps[0]}, std::pair{4, table.maps[1]}}) {
    const std::vector<cv::Mat> support(task.support.begin(), task.support.begin() + positives);
    const std::vector<double> z = raw.adapted(support).log_odds(task.query);
    const GoalClassifier model = calibrated.adapted(support);
    const std::vector<double> mapped = model.log_odds(task.query);
    for (std::size_t i = 0; i < z.size(); ++i) EXPECT_NEAR(mapped[i], map(z[i]), 1e-9 * (1 + std::abs(z[i])));
    model.save(dir.file("m.pt"), nullptr);
    const GoalClassifier again = GoalClassifier::load(dir.file("m.pt"));
    EXPECT_EQ(again.log_odds(task.query), mapped);
    EXPECT_EQ(again.metadata().at("adapted").at("calibration").at("shots"), positives == 2 ? 1 : 5);
    EXPECT_THROW(model.with_calibration(table, nullptr), Error) << "an adapted model";
  }
  // A head trained against negatives is no adaptation of the prior: no map.
  const GoalClassifier fitted = calibrated.head_fitted(task.support, {task.query.back()}, 1, 0.01);
  EXPECT_EQ(fitted.calibration().scale, 1.0);
  EXPECT_FALSE(fitted.metadata().contains("calibration"));
  EXPECT_THROW(raw.with_calibration({{1}, {{-1.0, 0.0}}}, nullptr), Error);
  const GoalClassifier posterior = GoalClassifier::load(std::string(INTENT_SOURCE_DIR) + "/data/goals/posterior.pt");
  EXPECT_THROW(posterior.with_calibration(table, nullptr), Error);
}

TEST(ShippedPosteriorPrior, LearnsHeldOutRelationsFromFivePositivesAndSavesItsHypotheses) {
  // Held-out near and offset concepts through the shipped trunk's detections, against query sets half of whose
  // negatives are hard (near misses, mirrored offsets, look-alikes).
  const GoalClassifier prior = GoalClassifier::load(std::string(INTENT_SOURCE_DIR) + "/data/goals/posterior.pt");
  ASSERT_EQ(prior.method(), "posterior");
  testing::TempDir dir;
  double auc = 0.0;
  const int concepts = 8;
  for (int i = 0; i < concepts; ++i) {
    const ConceptTask task =
        concept_task(77, worlds::ConceptSplit::Test, {worlds::ConceptFamily::Near, worlds::ConceptFamily::Offset}, 5,
                     20, 0, static_cast<std::uint64_t>(i));
    const GoalClassifier model = prior.adapted(task.support);
    ASSERT_NE(model.posterior(), nullptr);
    auc += roc_auc(model.log_odds(task.query), task.labels) / concepts;
    if (i > 0) continue;
    // What it believes, in words, is the concept's family; and the saved model scores as the one in memory.
    const HypothesisSummary top = model.posterior()->summary(1).front();
    EXPECT_EQ(top.mean.family, task.concept.family) << top.text << " for " << task.concept.describe();
    model.save(dir.file("m.pt"), {});
    EXPECT_EQ(GoalClassifier::load(dir.file("m.pt")).log_odds(task.query), model.log_odds(task.query));
    // A broken hypothesis table is refused, naming the field.
    nlohmann::json broken = model.metadata().at("posterior");
    broken["hypotheses"][0]["concept"] = "near(5,5,14)";
    model.save(dir.file("broken.pt"), {{"posterior", broken}});
    try {
      GoalClassifier::load(dir.file("broken.pt"));
      ADD_FAILURE() << "a broken hypothesis table was accepted";
    } catch (const Error& e) {
      EXPECT_EQ(e.field(), "metadata.posterior.hypotheses[0].concept") << e.what();
      EXPECT_NE(e.file().find("broken.pt"), std::string::npos) << e.what();
    }
  }
  // The target for these families is a mean ROC-AUC of 0.95 (FLO's learned head: 0.74-0.76). Per-concept AUCs
  // spread with an sd near 0.05, so an 8-concept mean has a standard error near 0.018: 0.95 - 2 × 0.018 ≈ 0.91.
  EXPECT_GT(auc, 0.91);
}

TEST(PosteriorPrior, RecordsHowItsTrainingScenesLookSoThatGoalLearnCanWarnOnPicturesFromElsewhere) {
  const GoalClassifier trunk = GoalClassifier::load(std::string(INTENT_SOURCE_DIR) + "/data/goals/posterior.pt");
  PosteriorPriorConfig config;
  config.concepts = 1;
  config.query = 2;
  config.fit.rounds = 0;
  config.start = trunk.posterior_scalars();
  const GoalClassifier prior = make_posterior_prior(trunk, config).prior;
  const ConceptTask task = concept_task(5, worlds::ConceptSplit::Test, {worlds::ConceptFamily::Zone}, 5, 1, 0, 0);
  const std::optional<FamiliarityCheck> held_out = prior.familiarity(task.support);
  ASSERT_TRUE(held_out.has_value());
  EXPECT_FALSE(held_out->warns()) << held_out->text();
  EXPECT_TRUE(prior.familiarity(testing::noise_pictures(5, 64, 3))->warns());
}

}  // namespace
}  // namespace intent::goals
