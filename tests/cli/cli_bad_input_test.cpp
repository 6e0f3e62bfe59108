// The `intent` executable on what a user gets wrong or pushes to the edge: a hand-written MDP, bad MDPs,
// demos, rewards and arguments (exit 2, a message naming the field, nothing written), damaged or foreign
// model files, extreme rewards and horizons; model info's digests and the bench verbs' tables.

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "cli/verbs.hpp"
#include "intent/worlds/tabletop.hpp"
#include "intent/worlds/world_io.hpp"
#include "tests/cli/cli_run.hpp"
#include "tests/support/temp_dir.hpp"
#include "tests/support/time_scale.hpp"
#include "tests/support/wait_for_file.hpp"

namespace intent {
namespace {

using testing::exists;
using testing::slurp;
using testing::TempDir;

const char* kCorridorMdp = R"({
  "format": "intent.mdp", "version": 1, "n_states": 3, "n_actions": 2,
  "transitions": [[0,0,0,1], [0,1,1,1], [1,0,0,1], [1,1,2,1], [2,0,1,1], [2,1,2,0.8], [2,1,1,0.2]],
  "start": [1, 0, 0], "horizon": 6, "discount": 0.95,
  "features": [[1, 0], [1, 0], [0, 1]], "feature_names": ["floor", "goal"],
  "reward": [0, 0, 1], "grid": [1, 3]
})";

TEST(Cli, HandWrittenMdpGoesThroughInferAndScore) {
  TempDir dir;
  const std::string m = dir.write("m.json", kCorridorMdp), d = dir.file("d.json"), r = dir.file("r.json");
  ASSERT_EQ(intent("demos --mdp " + m + " --count 6 --seed 1 --out " + d).code, 0);
  for (const char* model : {"tabular", "linear"}) {
    const Outcome infer = intent("infer --mdp " + m + " --demos " + d + " --model " + model + " --out " + r +
                                 " --png " + dir.file("r.png"));
    ASSERT_EQ(infer.code, 0) << infer.output;
    const Outcome score = intent("score --mdp " + m + " --reward " + r + " --demos " + d);
    ASSERT_EQ(score.code, 0) << score.output;
    const nlohmann::json j = nlohmann::json::parse(score.output);
    EXPECT_NEAR(j.at("evd").get<double>(), 0.0, 1e-9) << model;
    EXPECT_FALSE(j.contains("success"));  // an MDP defines no goal cells
  }
  const nlohmann::json reward = nlohmann::json::parse(slurp(r));
  EXPECT_GT(reward.at("weights")[1].get<double>(), reward.at("weights")[0].get<double>());
}

// Bad input: exit 2, one line naming the file and field, and no output file.
struct BadInput {
  const char* name;
  const char* contents;  // the file given as --mdp
  const char* field;     // must appear in the message
};

void PrintTo(const BadInput& bad, std::ostream* os) { *os << bad.name; }

class CliBadMdp : public ::testing::TestWithParam<BadInput> {};

TEST_P(CliBadMdp, ExitsTwoNamingTheFieldAndWritesNothing) {
  TempDir dir;
  const BadInput& bad = GetParam();
  const std::string m = dir.write("bad.json", bad.contents), good = dir.write("good.json", kCorridorMdp);
  ASSERT_EQ(intent("demos --mdp " + good + " --count 2 --out " + dir.file("d.json")).code, 0);
  const std::string out = dir.file("r.json");
  const Outcome run = intent("infer --mdp " + m + " --demos " + dir.file("d.json") + " --out " + out);
  EXPECT_EQ(run.code, 2) << run.output;
  EXPECT_NE(run.output.find("bad.json"), std::string::npos) << run.output;
  EXPECT_NE(run.output.find(bad.field), std::string::npos) << run.output;
  EXPECT_EQ(std::count(run.output.begin(), run.output.end(), '\n'), 1) << run.output;
  EXPECT_FALSE(exists(out));
}

const std::string kHead = R"({"format":"intent.mdp","version":1,"n_states":3,"n_actions":2,)";
const std::string kRows = R"("transitions":[[0,0,0,1],[0,1,1,1],[1,0,0,1],[1,1,2,1],[2,0,1,1],[2,1,2,1]],)";
const std::string kTail = R"("start":[1,0,0],"horizon":6,"discount":0.95})";
const std::string kCases[] = {
    "{\"format\": \"intent.mdp\"",                                    // malformed
    R"({"format":"intent.demos","version":1})",                       // wrong format
    R"({"format":"intent.mdp","version":2})",                         // wrong version
    kHead + kRows + R"("start":[1,0],"horizon":6,"discount":0.95})",  // sizes disagree
    kHead + R"("transitions":[[0,0,0,1],[0,1,1,1],[1,0,0,1],[1,1,2,1],[2,0,1,1],[2,1,2,0.9]],)" + kTail,  // row sum
    kHead + R"("transitions":[[0,0,0,1],[0,1,1,1],[1,0,0,1],[1,1,3,1],[2,0,1,1],[2,1,2,1]],)" + kTail,    // state
    kHead + R"("transitions":[[0,0,0,1],[0,1,1,1],[1,0,0,1],[1,2,2,1],[2,0,1,1],[2,1,2,1]],)" + kTail,    // action
    kHead + kRows + R"("start":[1,0,0],"horizon":0,"discount":0.95})",                                    // horizon
    kHead + kRows + R"("start":[1,0,0],"horizon":-3,"discount":0.95})",                      // negative horizon
    kHead + kRows + R"("start":[1,0,0],"horizon":6,"discount":1.01})",                       // discount
    kHead + kRows + R"("start":[1,0,0],"horizon":6,"discount":0.95,"reward":[0,1e400,0]})",  // inf
};
INSTANTIATE_TEST_SUITE_P(Files, CliBadMdp,
                         ::testing::Values(BadInput{"malformed", kCases[0].c_str(), "malformed JSON"},
                                           BadInput{"format", kCases[1].c_str(), "format"},
                                           BadInput{"version", kCases[2].c_str(), "version"},
                                           BadInput{"sizes", kCases[3].c_str(), "start"},
                                           BadInput{"row_sum", kCases[4].c_str(), "sum to 0.9"},
                                           BadInput{"state", kCases[5].c_str(), "transitions[3][2]"},
                                           BadInput{"action", kCases[6].c_str(), "transitions[3][1]"},
                                           BadInput{"horizon", kCases[7].c_str(), "horizon"},
                                           BadInput{"negative_horizon", kCases[8].c_str(), "horizon"},
                                           BadInput{"discount", kCases[9].c_str(), "discount"},
                                           BadInput{"infinite", kCases[10].c_str(), "number overflow"}),
                         [](const auto& info) { return std::string(info.param.name); });

TEST(Cli, BadDemosRewardsAndArgumentsExitTwo) {
  TempDir dir;
  const std::string m = dir.write("m.json", kCorridorMdp), out = dir.file("out.json");
  const std::string head = R"({"format":"intent.demos","version":1,"n_states":3,"n_actions":2,"trajectories":)";
  struct Case {
    std::string args, field;
  };
  const std::vector<Case> cases = {
      {"infer --mdp " + m + " --demos " + dir.write("d1.json", head + R"([{"states":[0,5],"actions":[1]}]})"),
       "trajectories[0].states[1]"},
      {"infer --mdp " + m + " --demos " + dir.write("d2.json", head + R"([{"states":[0,2],"actions":[1]}]})"),
       "probability 0"},
      {"infer --mdp " + m + " --demos " + dir.write("d3.json", head + "[]}"), "trajectories"},
      {"score --mdp " + m + " --reward " +
           dir.write("r.json", R"({"format":"intent.reward","version":1,"model":"x","n_states":4,"values":[1,2,3,4]})"),
       "n_states"},
      {"world --size 1", "--size"},
      {"world --size 8 --seed 1 --out /no/such/dir/w.json", "does not exist"},
      {"demos --mdp " + m + " --count 0", "--count"},
      {"infer --mdp " + m + " --demos " + dir.file("missing.json"), "cannot open"},
      {"infer --mdp " + m + " --world " + m, "excludes"},
      {"world --bogus", "bogus"},
      {"world --split train --counts many", "--counts"},
  };
  for (const Case& c : cases) {
    // Every verb but score writes a file; give it one that must not appear.
    const bool writes = c.args.rfind("score", 0) != 0 && c.args.find("--out") == std::string::npos;
    const Outcome run = intent(c.args + (writes ? " --out " + out : ""));
    EXPECT_EQ(run.code, 2) << c.args << "\n" << run.output;
    EXPECT_NE(run.output.find(c.field), std::string::npos) << c.args << "\n" << run.output;
    EXPECT_FALSE(exists(out)) << c.args;
  }
  // MAP adaptation asked of a prior that is not linear in what it adapts: refused before any task is scored.
  const Outcome map = intent("eval irl --prior " + std::string(INTENT_SOURCE_DIR) +
                             "/data/priors/grid8.pt --methods mandril-map --tasks 2 --out " + dir.file("eval"));
  EXPECT_EQ(map.code, 2) << map.output;
  EXPECT_NE(map.output.find("MAP adaptation needs a reward linear"), std::string::npos) << map.output;
}

TEST(Cli, DamagedOrForeignModelFilesExitTwoNamingTheFileAndTheMismatch) {
  TempDir dir;
  const std::string data = std::string(INTENT_SOURCE_DIR) + "/data/";
  const std::string prior = data + "priors/sprite.pt", goal = data + "goals/flo.pt";
  // A fresh prior (with the tensor digest every model written now records) to damage.
  const std::string fresh = dir.file("fresh.pt");
  ASSERT_EQ(
      intent("meta-train --family sprite --hidden 4 --iterations 1 --meta-batch 1 --validate-every 0 --out " + fresh)
          .code,
      0);
  const std::string bytes = slurp(fresh);
  std::string corrupted = bytes;
  for (std::size_t i = bytes.size() / 3; i < bytes.size() / 3 + 64; ++i)
    corrupted[i] = static_cast<char>(corrupted[i] ^ 0x5a);
  const std::string truncated = dir.write("truncated.pt", bytes.substr(0, bytes.size() / 2));
  const std::string flipped = dir.write("corrupted.pt", corrupted);
  const std::string empty = dir.write("empty.pt", "");
  const std::string text = dir.write("text.pt", "{\"format\": \"intent.model\"}");
  const std::string w = dir.file("w.json"), d = dir.file("d.json"), grid_w = dir.file("g.json");
  ASSERT_EQ(intent("world --family sprite --seed 3 --out " + w).code, 0);
  ASSERT_EQ(intent("demos --world " + w + " --count 2 --out " + d).code, 0);
  ASSERT_EQ(intent("world --family grid --seed 3 --out " + grid_w).code, 0);
  const std::string positives = data + "goals/examples";
  struct Case {
    std::string args, file, says;
  };
  const std::vector<Case> cases = {
      {"infer --world " + w + " --demos " + d + " --prior " + truncated, truncated, "truncated or corrupted"},
      {"infer --world " + w + " --demos " + d + " --prior " + flipped, flipped, "corrupted"},
      {"infer --world " + w + " --demos " + d + " --prior " + empty, empty, "not a readable LibTorch archive"},
      {"infer --world " + w + " --demos " + d + " --prior " + text, text, "LibTorch archive"},
      // A goal classifier where a reward prior belongs, and the reverse.
      {"infer --world " + w + " --demos " + d + " --prior " + goal, goal, "expected a reward model"},
      {"goal learn --prior " + prior + " --positives-dir " + positives, prior, "expected a goal model"},
      // Calibration is a flo prior's: the posterior's log-odds are its own fitted scalars'.
      {"goal calibrate --prior " + data + "goals/posterior.pt", data + "goals/posterior.pt", "expected a flo prior"},
      {"goal calibrate --prior " + prior, prior, "expected a goal model"},
      // A sprite (pixel CNN) prior on a grid world, which has no pixels.
      {"infer --world " + grid_w + " --demos " + d + " --prior " + prior, prior, "reads the pictures of sprite worlds"},
      {"model info " + truncated, truncated, "truncated or corrupted"},
  };
  for (const Case& c : cases) {
    const std::string out = dir.file("out.json");
    const bool writes = c.args.rfind("model info", 0) != 0;
    const Outcome run = intent(c.args + (writes ? " --out " + out : ""));
    EXPECT_EQ(run.code, 2) << c.args << "\n" << run.output;
    EXPECT_NE(run.output.find(c.file), std::string::npos) << c.args << "\n" << run.output;
    EXPECT_NE(run.output.find(c.says), std::string::npos) << c.args << "\n" << run.output;
    EXPECT_EQ(run.output.find("internal error"), std::string::npos) << run.output;
    EXPECT_FALSE(exists(out)) << c.args;
  }
}

TEST(Cli, ExtremeRewardsHorizonsAndDiscountsGiveFiniteOutputs) {
  TempDir dir;
  // The corridor with rewards of ±1e3, horizon 1000 and discount 1, then horizon 1.
  for (const std::string& shape :
       {std::string(R"("horizon": 1000, "discount": 1.0)"), std::string(R"("horizon": 1, "discount": 1.0)")}) {
    std::string mdp = kCorridorMdp;
    mdp.replace(mdp.find(R"("horizon": 6, "discount": 0.95)"), std::string(R"("horizon": 6, "discount": 0.95)").size(),
                shape);
    mdp.replace(mdp.find(R"("reward": [0, 0, 1])"), std::string(R"("reward": [0, 0, 1])").size(),
                R"("reward": [-1000, -1000, 1000])");
    const std::string m = dir.write("m.json", mdp), d = dir.file("d.json"), r = dir.file("r.json");
    ASSERT_EQ(intent("demos --mdp " + m + " --count 4 --out " + d).code, 0) << shape;
    const Outcome infer = intent("infer --mdp " + m + " --demos " + d + " --out " + r);
    ASSERT_EQ(infer.code, 0) << shape << "\n" << infer.output;
    const Outcome score = intent("score --mdp " + m + " --reward " + r);
    ASSERT_EQ(score.code, 0) << shape << "\n" << score.output;
    // JSON writes NaN and infinities as null; printf as nan and inf.
    const std::regex non_finite(R"(\bnull\b|\bnan\b|\binf\b)", std::regex::icase);
    for (const std::string& text : {slurp(r), score.output})
      EXPECT_FALSE(std::regex_search(text, non_finite)) << shape << "\n" << text;
  }
}

TEST(Cli, ModelInfoDigestsTellEqualParametersFromDifferentOnes) {
  TempDir dir;
  const std::string train =
      "meta-train --family grid --model mlp --hidden 8 --iterations 3 --meta-batch 3 --validate-every 0 ";
  ASSERT_EQ(intent(train + "--seed 1 --threads 1 --out " + dir.file("a.pt")).code, 0);
  ASSERT_EQ(intent(train + "--seed 1 --threads 2 --out " + dir.file("b.pt")).code, 0);  // same run on 2 threads
  ASSERT_EQ(intent(train + "--seed 2 --out " + dir.file("c.pt")).code, 0);
  auto info = [&](const std::string& args) {
    const Outcome run = intent("model info " + args);
    EXPECT_EQ(run.code, 0) << run.output;
    return nlohmann::json::parse(run.output);
  };
  const nlohmann::json a = info(dir.file("a.pt") + " --tensors"), b = info(dir.file("b.pt")),
                       c = info(dir.file("c.pt"));
  EXPECT_EQ(a.at("digest"), b.at("digest"));
  EXPECT_NE(a.at("digest"), c.at("digest"));
  EXPECT_EQ(a.at("metadata").at("kind"), "prior");
  EXPECT_EQ(a.at("tensor_list").size(), a.at("tensors").get<std::size_t>());
  bool has_param = false;
  for (const auto& t : a.at("tensor_list")) has_param |= t.at("name").get<std::string>().rfind("param.", 0) == 0;
  EXPECT_TRUE(has_param);
  // A checkpoint is inspected too: no model metadata, a digest of its own.
  const nlohmann::json ckpt = info(dir.file("a.pt.ckpt"));
  EXPECT_TRUE(ckpt.at("metadata").is_null());
  EXPECT_NE(ckpt.at("digest"), a.at("digest"));
}

TEST(Cli, BenchVerbsPrintTheirTables) {
  // The figures are timings (not asserted); the tables and their rows must be there.
  TempDir dir;
  const Outcome solver = intent("bench solver --sizes 8 --repeat 1");
  ASSERT_EQ(solver.code, 0) << solver.output;
  EXPECT_NE(solver.output.find("|     8 |"), std::string::npos) << solver.output;
  EXPECT_NE(solver.output.find("grad/limit"), std::string::npos) << solver.output;
  const Outcome meta = intent("bench meta --iterations 1");
  ASSERT_EQ(meta.code, 0) << meta.output;
  for (const char* row : {"| MandRIL | 2 | 2 |", "| MandRIL | 1 | 2 |", "| FLO | 2 | 2 |", "| 32 | 64 | 1024 |"})
    EXPECT_NE(meta.output.find(row), std::string::npos) << row << "\n" << meta.output;
  const Outcome adapt =
      intent("bench adapt --images 8 --prior " + std::string(INTENT_SOURCE_DIR) +
             "/data/priors/sprite.pt --goal-prior " + std::string(INTENT_SOURCE_DIR) + "/data/goals/flo.pt" +
             " --posterior-prior " + std::string(INTENT_SOURCE_DIR) + "/data/goals/posterior.pt" +
             " --grid-typed-prior " + std::string(INTENT_SOURCE_DIR) + "/data/priors/grid8-implicit.pt" +
             " --sprite-typed-prior " + std::string(INTENT_SOURCE_DIR) + "/data/priors/sprite-implicit.pt");
  ASSERT_EQ(adapt.code, 0) << adapt.output;
  EXPECT_NE(adapt.output.find("| MAP reward of a typed prior from K=4 soft demos, grid 32x32"), std::string::npos)
      << adapt.output;
  EXPECT_NE(adapt.output.find("| goal classifier from 5 positives"), std::string::npos) << adapt.output;
  EXPECT_NE(adapt.output.find("| concept posterior from 5 positives"), std::string::npos) << adapt.output;
  const Outcome plan =
      intent("bench plan --worlds 1 --planners rrtstar,bitstar --time 0.2 --log " + dir.file("plan.log"));
  ASSERT_EQ(plan.code, 0) << plan.output;
  EXPECT_NE(plan.output.find("bitstar"), std::string::npos) << plan.output;
  EXPECT_NE(slurp(dir.file("plan.log")).find("geometric_rrtstar"), std::string::npos);
  EXPECT_EQ(intent("bench plan --worlds 1 --planners grid-soft").code, 2);  // not an OMPL planner
}

}  // namespace
}  // namespace intent
