// Meta-training: it learns, it resumes bit for bit, and its files are checked.

#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>
#include <torch/torch.h>

#include "intent/common/error.hpp"
#include "intent/common/test_steps.hpp"
#include "intent/irl/mandril/mandril.hpp"
#include "intent/irl/mandril/reward_model.hpp"
#include "intent/worlds/grid_world.hpp"
#include "tests/support/temp_dir.hpp"

namespace intent::irl::mandril {
namespace {

MetaTrainConfig small_linear_grid(int iterations) {
  MetaTrainConfig c;
  c.family = TaskFamily::Grid;
  c.architecture = "linear";
  c.iterations = iterations;
  c.meta_batch = 4;
  c.inner_lr = 0.5;
  c.validation_every = 0;
  c.seed = 3;
  return c;
}

std::vector<torch::Tensor> parameters_of(const std::string& path) { return load_model(path).model.parameters(); }

class MetaTrainQuery : public ::testing::TestWithParam<const char*> {};

TEST_P(MetaTrainQuery, LowersTheValidationEvdOfAdaptedRewards) {
  // An MLP on grid features: one inner step from a random init barely helps
  // (median validation EVD 2.2, mean ~19); from the meta-learned init it
  // finds the goal more often (median 1.5), with sampled query
  // demonstrations or the expert's expected visitation.
  testing::TempDir dir;
  MetaTrainConfig c = small_linear_grid(150);
  c.architecture = "mlp";
  c.hidden = 16;
  c.validation_every = 150;
  c.validation_tasks = 16;
  c.query = parse_query_loss(GetParam());
  MetaTrainConfig untrained = c;
  untrained.outer_lr = 1e-12;  // one step that changes nothing measurable
  untrained.iterations = 1;
  untrained.validation_every = 1;
  const MetaTrainSummary before = meta_train(untrained, dir.file("before.pt"), false);
  const MetaTrainSummary after = meta_train(c, dir.file("after.pt"), false);
  EXPECT_LT(after.validation_evd, 0.75 * before.validation_evd)
      << "validation EVD " << before.validation_evd << " -> " << after.validation_evd;
  EXPECT_GT(after.validation_success, before.validation_success)
      << "validation success " << before.validation_success << " -> " << after.validation_success;
  for (const char* suffix : {".ckpt", ".curves.csv", ".curves.png"})
    EXPECT_TRUE(testing::exists(dir.file("after.pt") + suffix));
}

INSTANTIATE_TEST_SUITE_P(QueryLoss, MetaTrainQuery, ::testing::Values("demos", "expected"));

TEST(MetaTrain, ResumingFromACheckpointIsBitIdenticalToAnUninterruptedRun) {
  testing::TempDir dir;
  for (int order : {1, 2}) {
    MetaTrainConfig c = small_linear_grid(12);
    c.architecture = "mlp";
    c.hidden = 8;
    c.order = order;
    c.learn_alpha = true;
    c.inner_steps = 2;
    const std::string whole = dir.file("whole.pt"), parts = dir.file("parts.pt");
    meta_train(c, whole, false);
    MetaTrainConfig first_half = c;
    first_half.iterations = 5;
    EXPECT_EQ(meta_train(first_half, parts, false).resumed_from, 0);
    // Training is deterministic: the resumed run must have begun at the checkpoint, not merely ended equal.
    EXPECT_EQ(meta_train(c, parts, true).resumed_from, 5) << "order " << order;
    const auto a = parameters_of(whole), b = parameters_of(parts);
    ASSERT_EQ(a.size(), b.size());
    for (std::size_t i = 0; i < a.size(); ++i)
      EXPECT_TRUE(torch::equal(a[i], b[i])) << "order " << order << " tensor " << i;
    std::filesystem::remove(whole + ".ckpt");
    std::filesystem::remove(parts + ".ckpt");
  }
}

TEST(MetaTrain, ResultsAreBitIdenticalForAnyNumberOfWorkerThreads) {
  // Tasks of a meta-batch run on worker threads; their gradients are summed
  // in task order, so the thread count (3 leaves the threads uneven loads)
  // must not change a bit of the prior. Second order and learned step sizes
  // exercise the HVP bridge and every trained tensor from several threads.
  testing::TempDir dir;
  MetaTrainConfig c = small_linear_grid(6);
  c.architecture = "mlp";
  c.hidden = 8;
  c.meta_batch = 5;
  c.learn_alpha = true;
  c.inner_steps = 2;
  std::vector<std::vector<torch::Tensor>> runs;
  for (int threads : {1, 2, 3}) {
    c.threads = threads;
    const std::string out = dir.file("t" + std::to_string(threads) + ".pt");
    meta_train(c, out, false);
    runs.push_back(parameters_of(out));
  }
  for (std::size_t r = 1; r < runs.size(); ++r)
    for (std::size_t i = 0; i < runs[0].size(); ++i)
      EXPECT_TRUE(torch::equal(runs[0][i], runs[r][i])) << (r + 1) << " threads, tensor " << i;
  // And training moved the parameters: equal runs of an idle trainer prove nothing.
  const auto init = RewardModel(load_model(dir.file("t1.pt")).model.spec(), c.seed).parameters();
  EXPECT_FALSE(torch::equal(init[0], runs[0][0]));
}

TEST(MetaTrain, AResumedRunShipsTheBestValidationOfTheWholeRun) {
  // The best snapshot travels in the checkpoint: a run interrupted after its
  // best validation still writes that prior, as an uninterrupted run does.
  testing::TempDir dir;
  MetaTrainConfig c = small_linear_grid(8);
  c.architecture = "mlp";
  c.hidden = 8;
  c.validation_every = 2;
  c.validation_tasks = 4;
  c.outer_lr = 0.2;  // large steps: the best validation (measured: iteration 6) comes before the interruption
  const std::string whole = dir.file("whole.pt"), parts = dir.file("parts.pt");
  meta_train(c, whole, false);
  ASSERT_LE(load_model(whole).metadata.at("training").at("best_iteration").get<int>(), 6)
      << "the test needs a best validation before the interruption at 6";
  MetaTrainConfig first_half = c;
  first_half.iterations = 6;
  meta_train(first_half, parts, false);
  EXPECT_EQ(meta_train(c, parts, true).resumed_from, 6);
  const auto a = parameters_of(whole), b = parameters_of(parts);
  for (std::size_t i = 0; i < a.size(); ++i) EXPECT_TRUE(torch::equal(a[i], b[i])) << "tensor " << i;
  EXPECT_EQ(load_model(whole).metadata.at("training").at("best_iteration"),
            load_model(parts).metadata.at("training").at("best_iteration"));
  // The test-time steps by the one rule: the candidates scored, the count kept among them, the prior's default.
  const nlohmann::json meta = load_model(whole).metadata;
  const nlohmann::json& scores = meta.at("training").at("test_step_choice");
  ASSERT_EQ(scores.size(), test_step_candidates(c.inner_steps, 50).size());
  bool kept = false;
  for (const auto& s : scores) kept |= s.at("steps") == meta.at("test_steps");
  EXPECT_TRUE(kept) << meta.at("training").at("test_step_choice").dump();
  EXPECT_EQ(RewardPrior::load(whole).inner_steps(), meta.at("test_steps").get<int>());
}

TEST(MetaTrain, InitStartsFromAnotherPriorsParametersAndStepSizesOnAnotherGridSize) {
  // A curriculum: a prior of 8x8 grids continued on 5x5 ones starts exactly
  // where the prior is (one step of a negligible learning rate moves nothing
  // measurable), step sizes included; a model of another width is refused.
  testing::TempDir dir;
  MetaTrainConfig c = small_linear_grid(5);
  c.architecture = "mlp";
  c.hidden = 8;
  c.learn_alpha = c.alpha_per_element = true;
  c.adapt = AdaptedTensors::Head;
  meta_train(c, dir.file("a.pt"), false);
  MetaTrainConfig continued = c;
  continued.grid = 5;
  continued.iterations = 1;
  continued.outer_lr = 1e-12;
  continued.seed = 9;  // another random initialisation, which --init must replace
  continued.init = dir.file("a.pt");
  meta_train(continued, dir.file("b.pt"), false);
  const LoadedModel a = load_model(dir.file("a.pt")), b = load_model(dir.file("b.pt"));
  ASSERT_EQ(a.model.parameters().size(), b.model.parameters().size());
  for (std::size_t j = 0; j < a.model.parameters().size(); ++j)
    EXPECT_LT((a.model.parameters()[j] - b.model.parameters()[j]).abs().max().item<double>(), 1e-9) << "tensor " << j;
  ASSERT_EQ(a.extra.size(), b.extra.size());
  for (std::size_t k = 0; k < a.extra.size(); ++k) {
    EXPECT_EQ(a.extra[k].first, b.extra[k].first);
    EXPECT_LT((a.extra[k].second - b.extra[k].second).abs().max().item<double>(), 1e-9) << a.extra[k].first;
  }
  EXPECT_EQ(b.metadata.at("model").at("grid"), 5);
  // Without --init the same configuration starts elsewhere: the check above can fail.
  continued.init.clear();
  meta_train(continued, dir.file("c.pt"), false);
  EXPECT_GT((a.model.parameters()[0] - load_model(dir.file("c.pt")).model.parameters()[0]).abs().max().item<double>(),
            1e-3);
  MetaTrainConfig narrower = continued;
  narrower.hidden = 4;
  narrower.init = dir.file("a.pt");
  try {
    meta_train(narrower, dir.file("d.pt"), false);
    FAIL() << "a prior of another width was accepted";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("a.pt"), std::string::npos) << e.what();
  }
}

TEST(MetaTrain, RefusesACheckpointOfOtherSettings) {
  testing::TempDir dir;
  const std::string out = dir.file("p.pt");
  meta_train(small_linear_grid(2), out, false);
  MetaTrainConfig other = small_linear_grid(4);
  other.inner_lr = 0.25;
  EXPECT_THROW(meta_train(other, out, true), Error);
  other = small_linear_grid(4);
  other.query = QueryLoss::Expected;
  EXPECT_THROW(meta_train(other, out, true), Error);
}

TEST(RewardPrior, RoundTripsAndRejectsDamagedFiles) {
  testing::TempDir dir;
  const std::string out = dir.file("p.pt");
  meta_train(small_linear_grid(2), out, false);
  const RewardPrior prior = RewardPrior::load(out);
  worlds::GridWorldConfig world;
  world.seed = 5;
  const worlds::GridScene scene = worlds::generate_grid_world(world);
  const std::string copy = dir.file("copy.pt");
  prior.save(copy, {{"note", "copy"}});
  EXPECT_EQ(RewardPrior::load(copy).reward(scene), prior.reward(scene));
  EXPECT_EQ(RewardPrior::load(copy).metadata().at("note"), "copy");

  std::string bytes;
  {
    std::ifstream in(out, std::ios::binary);
    bytes.assign(std::istreambuf_iterator<char>(in), {});
  }
  std::ofstream(dir.file("truncated.pt"), std::ios::binary) << bytes.substr(0, bytes.size() / 2);
  std::ofstream(dir.file("text.pt")) << "not a model";
  for (const char* bad : {"truncated.pt", "text.pt", "missing.pt"}) {
    try {
      RewardPrior::load(dir.file(bad));
      ADD_FAILURE() << bad;
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find(bad), std::string::npos) << e.what();
    }
  }
  // A grid-feature model cannot score a sprite scene's 102 features.
  worlds::GridWorldConfig bigger;
  bigger.n_object_types = 12;
  EXPECT_THROW(prior.reward(worlds::generate_grid_world(bigger)), Error);
}

}  // namespace
}  // namespace intent::irl::mandril
