// The `intent` executable end to end: help and the LibTorch-free split, the grid and sprite pipelines,
// meta-training (killed and resumed), determinism. Goals and planning: cli_goals_and_plans_test.cpp; bad
// input (exit 2, a message naming the field, no output): cli_bad_input_test.cpp.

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

TEST(Cli, VersionAndHelp) {
  EXPECT_EQ(intent("--version").code, 0);
  const Outcome help = intent("--help");
  EXPECT_EQ(help.code, 0);
  for (const char* verb :
       {"world", "demos", "infer", "score", "sprites", "tasks", "scenes", "meta-train", "eval", "goal", "bench"})
    EXPECT_NE(help.output.find(verb), std::string::npos);
  const Outcome infer_help = intent("infer --help");
  EXPECT_EQ(infer_help.code, 0);
  EXPECT_NE(infer_help.output.find("--l2"), std::string::npos);
  EXPECT_NE(infer_help.output.find("0.01"), std::string::npos);  // defaults are shown
  EXPECT_EQ(intent("").code, 2);                                 // a verb is required
}

// intent runs the verbs that need no LibTorch itself and hands the others to
// intent-torch beside it: alone in a directory, it still makes worlds, fits
// rewards and plans, and a verb that needs LibTorch fails with one line that
// says what is missing (exit 1: an installation fault, not bad input).
TEST(Cli, WithoutIntentTorchBesideItTheLibTorchFreeVerbsStillRunAndTheOthersSayWhatIsMissing) {
  TempDir dir;
  const std::string alone = dir.file("bin/intent");
  std::filesystem::create_directories(dir.file("bin"));
  std::filesystem::copy_file(INTENT_BINARY, alone);
  const auto run = [&](const std::string& args) { return run_binary(alone, args); };
  const std::string w = dir.file("w.json"), d = dir.file("d.json"), r = dir.file("r.json");
  EXPECT_EQ(run("--version").code, 0);
  ASSERT_EQ(run("-q world --size 8 --seed 7 --out " + w + " --mdp-out " + dir.file("m.json")).code, 0);
  ASSERT_EQ(run("-q demos --world " + w + " --count 8 --seed 1 --out " + d).code, 0);
  const Outcome linear = run("-q infer --mdp " + dir.file("m.json") + " --demos " + d + " --model linear --out " + r);
  ASSERT_EQ(linear.code, 0) << linear.output;
  EXPECT_EQ(run("-q plan --world " + w + " --reward " + r + " --out " + dir.file("p.json")).code, 0);
  for (const std::string& needs_torch : std::vector<std::string>{
           "model info x.pt", "--help", "infer --world " + w + " --demos " + d + " --prior p.pt --out " + r}) {
    const Outcome o = run(needs_torch);
    EXPECT_EQ(o.code, 1) << needs_torch << "\n" << o.output;
    EXPECT_NE(o.output.find("intent-torch"), std::string::npos) << o.output;
    EXPECT_EQ(std::count(o.output.begin(), o.output.end(), '\n'), 1) << o.output;
  }
}

// The verbs intent runs itself take the same options in both binaries.
TEST(Cli, TheLibTorchFreeVerbsHaveTheSameOptionsInIntentAndIntentTorch) {
  const std::string torch = std::filesystem::path(INTENT_BINARY).parent_path() / "intent-torch";
  for (const char* verb : cli::kTorchFreeVerbs) {
    const Outcome here = intent(std::string(verb) + " --help");
    const Outcome there = run_binary(torch, std::string(verb) + " --help");
    // The usage line names the binary; everything after it must agree.
    const auto options = [](const std::string& help) { return help.substr(help.find("\n", help.find("Usage:"))); };
    ASSERT_EQ(here.code, 0) << here.output;
    EXPECT_EQ(options(here.output), options(there.output)) << verb;
  }
}

// Deep MaxEnt IRL from the CLI: an mlp reward on an MDP file's features, early
// stopped on held-out demonstrations, recorded in the reward file; bad
// settings exit 2 naming the option.
TEST(Cli, InferFitsAnMlpRewardOnAnMdpFileAndStopsOnHeldOutDemos) {
  TempDir dir;
  const std::string w = dir.file("w.json"), m = dir.file("m.json"), d = dir.file("d.json"), h = dir.file("h.json");
  ASSERT_EQ(intent("-q world --size 8 --seed 7 --out " + w + " --mdp-out " + m).code, 0);
  ASSERT_EQ(intent("-q demos --world " + w + " --count 8 --seed 1 --out " + d).code, 0);
  ASSERT_EQ(intent("-q demos --world " + w + " --count 4 --seed 2 --out " + h).code, 0);
  const std::string r = dir.file("r.json");
  const Outcome fit = intent("-q infer --mdp " + m + " --demos " + d + " --model mlp --hidden 16,8 --seed 3 " +
                             "--validation-demos " + h + " --patience 5 --out " + r);
  ASSERT_EQ(fit.code, 0) << fit.output;
  const nlohmann::json reward = nlohmann::json::parse(slurp(r));
  EXPECT_EQ(reward["model"], "mlp");
  EXPECT_EQ(reward["info"]["mlp"]["hidden"], nlohmann::json::array({16, 8}));
  const nlohmann::json& validation = reward["info"]["validation"];
  const std::vector<double> curve = validation["loss_curve"];
  const int best = validation["best_iteration"];
  ASSERT_LT(best, static_cast<int>(curve.size()));
  EXPECT_EQ(curve[best], *std::min_element(curve.begin(), curve.end()));
  // The world's true reward is linear in its features, so the mlp must find the goal the demos went to.
  const Outcome score = intent("score --world " + w + " --reward " + r + " --demos " + h);
  ASSERT_EQ(score.code, 0) << score.output;
  EXPECT_GT(nlohmann::json::parse(score.output)["success"].get<double>(), 0.9) << score.output;
  for (const auto& [args, option] : {std::pair{std::string("--model mlp --hidden 16,0"), "--hidden"},
                                     {"--model mlp --uncertainty", "--uncertainty"},
                                     {"--model mlp --patience 0", "--patience"}}) {
    const Outcome bad = intent("-q infer --mdp " + m + " --demos " + d + " " + args + " --out " + dir.file("x.json"));
    EXPECT_EQ(bad.code, 2) << args << "\n" << bad.output;
    EXPECT_NE(bad.output.find(option), std::string::npos) << bad.output;
    EXPECT_FALSE(exists(dir.file("x.json")));
  }
}

// eval deep-irl writes its tables and plots, one row per method, K and test
// world, with a transfer EVD for every method but tabular; bad settings exit 2.
TEST(Cli, EvalDeepIrlWritesEveryMethodsEvdInItsOwnWorldAndInANewLayout) {
  TempDir dir;
  const Outcome run = intent(
      "-q eval deep-irl --size 8 --objects 6 --worlds 2 --train-worlds 1 --demos 4 "
      "--l2-grid 0.1 --hidden 8 --steps 20 --out " +
      dir.file("e"));
  ASSERT_EQ(run.code, 0) << run.output;
  std::istringstream csv(slurp(dir.file("e/results.csv")));
  std::string line;
  std::getline(csv, line);
  EXPECT_EQ(line, "method,demos,world,l2,evd,transfer_evd");
  std::map<std::string, int> rows;
  std::map<std::string, double> evd_sum;  // per method, over the test worlds
  while (std::getline(csv, line)) {
    const std::string method = line.substr(0, line.find(','));
    ++rows[method];
    const bool transferred = line.back() != ',';
    EXPECT_EQ(transferred, method != "tabular") << line;
    std::vector<std::string> cells;
    std::istringstream fields(line);
    for (std::string f; std::getline(fields, f, ',');) cells.push_back(f);
    const double evd = std::stod(cells.at(4));
    EXPECT_TRUE(std::isfinite(evd) && evd >= -1e-9) << line;  // no reward beats the true one's policy
    evd_sum[method] += evd;
  }
  EXPECT_EQ(rows, (std::map<std::string, int>{{"linear", 2}, {"mlp", 2}, {"mlp+val", 2}, {"tabular", 2}}));
  // The table is the rows' statistics: each method's mean EVD, to the 3 decimals it shows (the rows keep 6).
  const std::string summary = slurp(dir.file("e/summary.md"));
  EXPECT_NE(summary.find("transferred: mlp - linear"), std::string::npos);
  for (const auto& [method, sum] : evd_sum) {
    const std::string head = "| 4 | " + method + " | ";
    const std::size_t at = summary.find(head);
    ASSERT_NE(at, std::string::npos) << head << "\n" << summary;
    EXPECT_NEAR(std::stod(summary.substr(at + head.size())), sum / 2, 5e-4 + 1e-6) << method;
  }
  EXPECT_TRUE(is_png(dir.file("e/evd.png")) && is_png(dir.file("e/transfer.png")));
  for (const char* bad : {"--demos 0", "--l2-grid -1", "--size 2", "--hidden 0"}) {
    const Outcome o = intent(std::string("-q eval deep-irl --worlds 1 --train-worlds 1 --steps 1 --demos 1 ") + bad +
                             " --out " + dir.file("bad"));
    EXPECT_EQ(o.code, 2) << bad << "\n" << o.output;
  }
}

TEST(Cli, GridPipelineInfersAUsefulReward) {
  TempDir dir;
  const std::string w = dir.file("w.json"), d = dir.file("d.json"), h = dir.file("h.json"), r = dir.file("r.json");
  ASSERT_EQ(intent("world --family grid --size 8 --seed 7 --out " + w + " --png " + dir.file("w.png")).code, 0);
  ASSERT_EQ(intent("demos --world " + w + " --count 16 --seed 1 --out " + d + " --png " + dir.file("d.png")).code, 0);
  ASSERT_EQ(intent("demos --world " + w + " --count 8 --seed 2 --out " + h).code, 0);  // held out, same expert
  const Outcome infer = intent("infer --world " + w + " --demos " + d + " --out " + r + " --png " + dir.file("r.png"));
  ASSERT_EQ(infer.code, 0) << infer.output;
  const Outcome score = intent("score --world " + w + " --reward " + r + " --demos " + h);
  ASSERT_EQ(score.code, 0) << score.output;
  const nlohmann::json j = nlohmann::json::parse(score.output);
  // Against the uninformed reward (zero everywhere: a uniform soft policy),
  // the inferred one loses less value and explains held-out demos of the same
  // expert better (measured: EVD 0.30 vs 18.4, NLL 4.4 vs 32.6). Not demos of
  // the soft expert: a tabular reward from 16 optimal demos is sharper than the
  // soft expert, so its noisy actions cost more than under a uniform policy.
  nlohmann::json zero{{"format", "intent.reward"},
                      {"version", 1},
                      {"model", "tabular"},
                      {"n_states", 64},
                      {"values", std::vector<double>(64, 0.0)}};
  std::ofstream(dir.file("zero.json")) << zero.dump();
  const Outcome baseline = intent("score --world " + w + " --reward " + dir.file("zero.json") + " --demos " + h);
  ASSERT_EQ(baseline.code, 0) << baseline.output;
  const nlohmann::json z = nlohmann::json::parse(baseline.output);
  EXPECT_LT(j.at("evd").get<double>(), 0.5 * z.at("evd").get<double>());
  EXPECT_LT(j.at("nll").get<double>(), z.at("nll").get<double>());
  EXPECT_GE(j.at("success").get<double>(), 0.8);
  for (const char* png : {"w.png", "d.png", "r.png"}) EXPECT_TRUE(is_png(dir.file(png))) << png;
}

TEST(Cli, SameSeedGivesByteIdenticalOutputs) {
  TempDir dir;
  for (const char* k : {"a", "b"}) {
    const std::string p = dir.file(k);
    ASSERT_EQ(intent("world --size 6 --seed 3 --slip 0.1 --out " + p + ".json --png " + p + ".png").code, 0);
    ASSERT_EQ(intent("demos --world " + p + ".json --count 5 --policy soft --seed 4 --out " + p + "-d.json").code, 0);
  }
  EXPECT_EQ(slurp(dir.file("a.json")), slurp(dir.file("b.json")));
  EXPECT_EQ(slurp(dir.file("a.png")), slurp(dir.file("b.png")));
  // The demos name their world file, which differs; the trajectories must not.
  auto trajectories = [&](const char* k) { return nlohmann::json::parse(slurp(dir.file(k))).at("trajectories"); };
  EXPECT_EQ(trajectories("a-d.json"), trajectories("b-d.json"));
}

TEST(Cli, SpriteWorldsRearrangementsAndTheSpriteSheet) {
  TempDir dir;
  for (const char* k : {"a", "b"}) {
    const std::string p = dir.file(k);
    ASSERT_EQ(
        intent("world --family sprite --split test-unseen --seed 5 --out " + p + ".json --png " + p + ".png").code, 0);
  }
  EXPECT_EQ(slurp(dir.file("a.json")), slurp(dir.file("b.json")));
  EXPECT_EQ(slurp(dir.file("a.png")), slurp(dir.file("b.png")));
  const nlohmann::json a = nlohmann::json::parse(slurp(dir.file("a.json")));
  EXPECT_EQ(a.at("family"), "sprite");
  EXPECT_EQ(a.at("split"), "test-unseen");
  EXPECT_GE(a.at("task").at("goal").get<int>(), 80);

  const std::string b = dir.file("r.json");
  ASSERT_EQ(
      intent("world --rearrange " + dir.file("a.json") + " --seed 9 --out " + b + " --png " + dir.file("r.png")).code,
      0);
  const nlohmann::json r = nlohmann::json::parse(slurp(b));
  EXPECT_EQ(r.at("task"), a.at("task"));
  EXPECT_NE(r.at("objects"), a.at("objects"));
  ASSERT_EQ(
      intent("demos --world " + b + " --count 4 --out " + dir.file("d.json") + " --png " + dir.file("d.png")).code, 0);
  ASSERT_EQ(intent("infer --world " + b + " --demos " + dir.file("d.json") + " --out " + dir.file("rw.json")).code, 0);
  // Tabular IRL on 4 demonstrations puts the reward's maximum on the goal object's cell.
  {
    const std::vector<double> values =
        nlohmann::json::parse(slurp(dir.file("rw.json"))).at("values").get<std::vector<double>>();
    const int best = static_cast<int>(std::max_element(values.begin(), values.end()) - values.begin()),
              size = r.at("size");
    bool on_goal = false;
    for (const auto& o : r.at("objects"))
      on_goal |=
          o.at("type") == r.at("task").at("goal") && o.at("row").get<int>() * size + o.at("col").get<int>() == best;
    EXPECT_TRUE(on_goal) << "argmax cell " << best;
  }

  ASSERT_EQ(intent("sprites --png " + dir.file("sheet.png")).code, 0);
  ASSERT_EQ(intent("tasks --split train --count 2 --seed 1 --out-dir " + dir.file("tasks")).code, 0);
  for (const char* png : {"a.png", "r.png", "d.png", "sheet.png", "tasks/sheet.png", "tasks/task-001-b.png"})
    EXPECT_TRUE(is_png(dir.file(png))) << png;
  EXPECT_EQ(nlohmann::json::parse(slurp(dir.file("tasks/tasks.json"))).at("tasks").size(), 2u);
  const Outcome bad = intent("world --family sprite --split validation --out " + dir.file("x.json"));
  EXPECT_EQ(bad.code, 2);
  EXPECT_NE(bad.output.find("--split"), std::string::npos);
}

TEST(Cli, AFeatureRewardTravelsByItsModelAndItsValuesAreRefusedElsewhere) {
  // Tried as a new user would: a linear reward inferred in A, then scored in
  // the rearranged B. A's per-state values once scored there silently (EVD
  // 12.8, success 0); the weights on B's features are what carries.
  TempDir dir;
  const std::string a = dir.file("a.json"), b = dir.file("b.json"), d = dir.file("d.json");
  const std::string ra = dir.file("ra.json"), rb = dir.file("rb.json"), t = dir.file("t.json");
  ASSERT_EQ(intent("world --size 8 --seed 3 --out " + a).code, 0);
  ASSERT_EQ(intent("world --rearrange " + a + " --seed 4 --out " + b).code, 0);
  ASSERT_EQ(intent("demos --world " + a + " --count 4 --out " + d).code, 0);
  ASSERT_EQ(intent("infer --world " + a + " --demos " + d + " --model linear --out " + ra).code, 0);
  const Outcome stale = intent("score --world " + b + " --reward " + ra);
  EXPECT_EQ(stale.code, 2);
  EXPECT_NE(stale.output.find(ra + ": field 'states_digest'"), std::string::npos) << stale.output;
  EXPECT_EQ(intent("plan --world " + b + " --reward " + ra + " --out " + dir.file("p.json")).code, 2);
  const Outcome applied = intent("infer --world " + b + " --model " + ra + " --out " + rb);
  ASSERT_EQ(applied.code, 0) << applied.output;
  const Outcome in_a = intent("score --world " + a + " --reward " + ra),
                in_b = intent("score --world " + b + " --reward " + rb);
  ASSERT_EQ(in_a.code, 0) << in_a.output;
  ASSERT_EQ(in_b.code, 0) << in_b.output;
  // What the weights learned in A they do in B: about as well (the worlds differ in layout only).
  const double success_a = nlohmann::json::parse(in_a.output).at("success"),
               success_b = nlohmann::json::parse(in_b.output).at("success");
  EXPECT_GT(success_b, success_a - 0.15) << in_a.output << " " << in_b.output;
  // A tabular reward's values name A's cells: nothing to apply.
  ASSERT_EQ(intent("infer --world " + a + " --demos " + d + " --out " + t).code, 0);
  const Outcome tabular = intent("infer --world " + b + " --model " + t + " --out " + dir.file("x.json"));
  EXPECT_EQ(tabular.code, 2);
  EXPECT_NE(tabular.output.find(t + ": field 'model'"), std::string::npos) << tabular.output;
}

TEST(Cli, InferWithUncertaintyAndPlanOnTheRewardsLowerBound) {
  // The shipped prior adapted to 4 demonstrations with --uncertainty: σ beside
  // the reward, kept by the adapted model for another world, and a plan on
  // r - κσ there; a reward without σ cannot be planned at a risk.
  TempDir dir;
  const std::string prior = std::string(INTENT_SOURCE_DIR) + "/data/priors/sprite.pt";
  const std::string a = dir.file("a.json"), b = dir.file("b.json"), d = dir.file("d.json");
  ASSERT_EQ(intent("world --family sprite --split test-seen --seed 4 --out " + a).code, 0);
  ASSERT_EQ(intent("world --rearrange " + a + " --seed 5 --out " + b).code, 0);
  ASSERT_EQ(intent("demos --world " + a + " --count 4 --out " + d).code, 0);
  const Outcome infer =
      intent("infer --world " + a + " --demos " + d + " --prior " + prior + " --uncertainty --model-out " +
             dir.file("adapted.pt") + " --out " + dir.file("ra.json") + " --sd-png " + dir.file("sd.png"));
  ASSERT_EQ(infer.code, 0) << infer.output;
  EXPECT_TRUE(exists(dir.file("sd.png")));
  const auto sd_a = nlohmann::json::parse(slurp(dir.file("ra.json"))).at("sd").get<std::vector<double>>();
  ASSERT_EQ(sd_a.size(), 64u);
  EXPECT_GT(*std::max_element(sd_a.begin(), sd_a.end()), 0.0);
  ASSERT_EQ(intent("infer --world " + b + " --model " + dir.file("adapted.pt") + " --uncertainty --out " +
                   dir.file("rb.json"))
                .code,
            0);
  ASSERT_EQ(intent("infer --world " + b + " --model " + dir.file("adapted.pt") + " --out " + dir.file("rb0.json")).code,
            0);
  const std::string nav = dir.file("nav.json");
  ASSERT_EQ(intent("world --family nav2d --from " + b + " --walls 2 --seed 3 --out " + nav).code, 0);
  const Outcome plan = intent("plan --world " + nav + " --reward " + dir.file("rb.json") + " --risk 10" +
                              testing::planner_budget_args(5000) + " --refine none --out " + dir.file("path.json"));
  ASSERT_EQ(plan.code, 0) << plan.output;
  EXPECT_EQ(nlohmann::json::parse(slurp(dir.file("path.json"))).at("risk"), 10.0);
  const Outcome no_sd = intent("plan --world " + nav + " --reward " + dir.file("rb0.json") + " --risk 10" +
                               testing::planner_budget_args(5000) + " --out " + dir.file("p2.json"));
  EXPECT_EQ(no_sd.code, 2);
  EXPECT_NE(no_sd.output.find("--uncertainty"), std::string::npos) << no_sd.output;
  // A model adapted without --uncertainty holds no posterior to apply elsewhere.
  ASSERT_EQ(intent("infer --world " + a + " --demos " + d + " --prior " + prior + " --model-out " +
                   dir.file("plain.pt") + " --out " + dir.file("r.json"))
                .code,
            0);
  EXPECT_EQ(
      intent("infer --world " + b + " --model " + dir.file("plain.pt") + " --uncertainty --out " + dir.file("x.json"))
          .code,
      2);
  EXPECT_EQ(intent("infer --world " + a + " --demos " + d + " --model tabular --sd-png " + dir.file("y.png") +
                   " --out " + dir.file("y.json"))
                .code,
            2);
  const Outcome tabular =
      intent("infer --world " + a + " --demos " + d + " --model tabular --uncertainty --out " + dir.file("t.json"));
  ASSERT_EQ(tabular.code, 0) << tabular.output;
  EXPECT_EQ(nlohmann::json::parse(slurp(dir.file("t.json"))).at("sd").size(), 64u);
}

TEST(Cli, MetaTrainInferWithThePriorApplyTheAdaptedModelAndEvaluate) {
  TempDir dir;
  const std::string prior = dir.file("prior.pt");
  const Outcome train = intent(
      "meta-train --family sprite --model linear --iterations 3 --meta-batch 2 --inner-lr 0.5 "
      "--validate-every 3 --validation-tasks 2 --out " +
      prior);
  ASSERT_EQ(train.code, 0) << train.output;
  EXPECT_NE(train.output.find("\"validation_evd\""), std::string::npos);
  for (const char* f : {"prior.pt", "prior.pt.ckpt", "prior.pt.curves.csv", "prior.pt.curves.png"})
    EXPECT_TRUE(exists(dir.file(f))) << f;

  const std::string a = dir.file("a.json"), b = dir.file("b.json"), d = dir.file("d.json");
  ASSERT_EQ(intent("world --family sprite --split test-unseen --seed 4 --out " + a).code, 0);
  ASSERT_EQ(intent("world --rearrange " + a + " --seed 5 --out " + b).code, 0);
  ASSERT_EQ(intent("demos --world " + a + " --count 2 --out " + d).code, 0);
  const Outcome infer =
      intent("infer --world " + a + " --demos " + d + " --prior " + prior + " --model-out " + dir.file("adapted.pt") +
             " --out " + dir.file("ra.json") + " --png " + dir.file("ra.png"));
  ASSERT_EQ(infer.code, 0) << infer.output;
  ASSERT_EQ(intent("infer --world " + b + " --model " + dir.file("adapted.pt") + " --out " + dir.file("rb.json")).code,
            0);
  const Outcome score = intent("score --world " + b + " --reward " + dir.file("rb.json"));
  ASSERT_EQ(score.code, 0) << score.output;
  EXPECT_TRUE(nlohmann::json::parse(score.output).contains("evd"));
  // --model-out kept the adapted model itself: applied to A again, it gives A's adapted reward exactly.
  ASSERT_EQ(intent("infer --world " + a + " --model " + dir.file("adapted.pt") + " --out " + dir.file("ra2.json")).code,
            0);
  EXPECT_EQ(nlohmann::json::parse(slurp(dir.file("ra.json"))).at("values"),
            nlohmann::json::parse(slurp(dir.file("ra2.json"))).at("values"));

  const Outcome eval = intent("eval irl --prior " + prior +
                              " --setting test-unseen --shots 1,2 --tasks 2 --methods mandril,linear "
                              "--out " +
                              dir.file("results"));
  ASSERT_EQ(eval.code, 0) << eval.output;
  for (const char* f : {"results/results.csv", "results/summary.md", "results/evd.png", "results/success.png"})
    EXPECT_TRUE(exists(dir.file(f))) << f;
  const std::string csv = slurp(dir.file("results/results.csv"));
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 1 + 2 * 2 * 2);  // header + methods x shots x tasks

  // Bad model files and mismatched uses exit 2 naming what is wrong.
  std::ofstream(dir.file("broken.pt")) << "not an archive";
  const Outcome broken = intent("infer --world " + a + " --demos " + d + " --prior " + dir.file("broken.pt") +
                                " --out " + dir.file("x.json"));
  EXPECT_EQ(broken.code, 2);
  EXPECT_NE(broken.output.find("broken.pt"), std::string::npos) << broken.output;
  const Outcome no_world =
      intent("infer --mdp " + a + " --demos " + d + " --prior " + prior + " --out " + dir.file("x.json"));
  EXPECT_EQ(no_world.code, 2);
  EXPECT_NE(intent("eval irl --setting test-seen --methods mandril --out " + dir.file("r2")).output.find("--prior"),
            std::string::npos);
  EXPECT_FALSE(exists(dir.file("x.json")));
}

TEST(Cli, TheShippedGridPriorFindsTheGoalFromFourDemosOnAGridWorldAndIsEvaluatedOnGridTasks) {
  TempDir dir;
  const std::string prior = std::string(INTENT_SOURCE_DIR) + "/data/priors/grid8.pt";
  // Worlds of held-out combinations as a user makes them: 4 demonstrations,
  // adapt, and the reward must put its maximum on the goal and rank the
  // obstacles below the free cells.
  for (int seed : {3, 7, 11}) {
    const std::string w = dir.file("w.json"), d = dir.file("d.json"), r = dir.file("r.json");
    ASSERT_EQ(
        intent("world --family grid --split test-seen --size 8 --seed " + std::to_string(seed) + " --out " + w).code,
        0);
    ASSERT_EQ(intent("demos --world " + w + " --count 4 --seed 1 --out " + d).code, 0);
    const Outcome infer = intent("infer --world " + w + " --demos " + d + " --prior " + prior + " --out " + r);
    ASSERT_EQ(infer.code, 0) << infer.output;
    const std::vector<double> reward = nlohmann::json::parse(slurp(r)).at("values").get<std::vector<double>>();
    const worlds::GridScene scene = worlds::read_world(w);
    const std::vector<int> goals = worlds::goal_cells(scene), obstacles = worlds::obstacle_cells(scene);
    const int best = static_cast<int>(std::max_element(reward.begin(), reward.end()) - reward.begin());
    EXPECT_NE(std::find(goals.begin(), goals.end(), best), goals.end()) << "seed " << seed;
    double obstacle = 0, free = 0;
    for (int c : obstacles) obstacle += reward[c] / obstacles.size();
    const std::vector<int> starts = worlds::start_cells(scene);
    for (int c : starts) free += reward[c] / starts.size();
    EXPECT_LT(obstacle, free) << "seed " << seed;
  }
  // The protocol on grid tasks: the family and size come from the prior.
  const Outcome eval = intent("eval irl --prior " + prior +
                              " --setting test-seen --shots 4 --tasks 3 --methods mandril,linear --tuning-tasks 2 "
                              "--out " +
                              dir.file("eval"));
  ASSERT_EQ(eval.code, 0) << eval.output;
  const std::string csv = slurp(dir.file("eval/results.csv"));
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 1 + 2 * 3);  // header + methods x tasks
  EXPECT_NE(slurp(dir.file("eval/summary.md")).find("grid 8×8, test-seen"), std::string::npos);
  const Outcome wrong =
      intent("eval irl --prior " + prior + " --family sprite --methods mandril --out " + dir.file("x"));
  EXPECT_EQ(wrong.code, 2);
  EXPECT_NE(wrong.output.find("meta-trained on grid tasks"), std::string::npos) << wrong.output;
}

TEST(Cli, EvalIrlOnSoftDemonstratorsAndSlippingWorldsEvaluatesOtherDemonstrations) {
  // The same tasks (seed) demonstrated by a soft expert in slipping worlds: the table says so, and its
  // rows differ from the optimal expert's; a rationality that is not positive is refused before any output.
  TempDir dir;
  const std::string prior = std::string(INTENT_SOURCE_DIR) + "/data/priors/grid8-typed.pt";
  const std::string common =
      "eval irl --prior " + prior + " --setting test-unseen --shots 4 --tasks 3 --methods linear --tuning-tasks 2 ";
  ASSERT_EQ(intent(common + "--out " + dir.file("optimal")).code, 0);
  const Outcome soft = intent(common + "--demo-policy soft --rationality 0.5 --slip 0.1 --out " + dir.file("soft"));
  ASSERT_EQ(soft.code, 0) << soft.output;
  EXPECT_NE(slurp(dir.file("soft/summary.md")).find("soft demonstrators (β = 0.5), slip 0.1"), std::string::npos);
  EXPECT_NE(slurp(dir.file("soft/results.csv")), slurp(dir.file("optimal/results.csv")));
  const Outcome bad = intent(common + "--demo-policy soft --rationality 0 --out " + dir.file("bad"));
  EXPECT_EQ(bad.code, 2);
  EXPECT_NE(bad.output.find("--rationality"), std::string::npos) << bad.output;
  EXPECT_FALSE(exists(dir.file("bad")));
  // The demos verb's rationality is the soft expert's alone.
  const std::string world = std::string(INTENT_SOURCE_DIR) + "/data/examples/grid8-world.json";
  EXPECT_EQ(intent("demos --world " + world + " --rationality 2 --out " + dir.file("d.json")).code, 2);
  EXPECT_EQ(intent("demos --world " + world + " --policy soft --rationality 2 --out " + dir.file("d.json")).code, 0);
}

TEST(Cli, AnImplicitPriorTrainsOnNoisyDemonstratorsAndSlippingWorldsAndAdaptsByMapByDefault) {
  TempDir dir;
  const std::string data = std::string(INTENT_SOURCE_DIR) + "/data/";
  const std::string train = "meta-train --family grid --iterations 3 --meta-batch 2 --validate-every 0 ";
  const Outcome trained =
      intent(train + "--model typed --outer implicit --query return --init " + data +
             "priors/grid8-typed.pt --demonstrators optimal,soft:1 --slips 0,0.1 --out " + dir.file("p.pt"));
  ASSERT_EQ(trained.code, 0) << trained.output;
  // A user's soft demonstrations of held-out types: MAP is the rule, and it finds the goal.
  const std::string w = dir.file("w.json"), d = dir.file("d.json"), r = dir.file("r.json");
  ASSERT_EQ(intent("world --family grid --split test-unseen --seed 5 --out " + w).code, 0);
  ASSERT_EQ(intent("demos --world " + w + " --policy soft --rationality 1 --count 8 --seed 2 --out " + d).code, 0);
  const std::string infer = "infer --world " + w + " --demos " + d + " --prior " + dir.file("p.pt") + " --out " + r;
  const Outcome map = intent(infer);
  ASSERT_EQ(map.code, 0) << map.output;
  const nlohmann::json reward = nlohmann::json::parse(slurp(r));
  EXPECT_EQ(reward.at("info").at("adaptation"), "map");
  const std::vector<double> values = reward.at("values").get<std::vector<double>>();
  const std::vector<int> goals = worlds::goal_cells(worlds::read_world(w));
  const int best = static_cast<int>(std::max_element(values.begin(), values.end()) - values.begin());
  EXPECT_NE(std::find(goals.begin(), goals.end(), best), goals.end());
  ASSERT_EQ(intent(infer + " --adaptation steps").code, 0);
  EXPECT_EQ(nlohmann::json::parse(slurp(r)).at("info").at("adaptation"), "steps");
  // What does not fit is refused, naming the flag.
  for (const auto& [args, flag] : std::vector<std::pair<std::string, std::string>>{
           {"infer --world " + w + " --demos " + d + " --adaptation map --out " + dir.file("x.json"), "--adaptation"},
           {train + "--model typed --slips 0.1 --out " + dir.file("x.pt"), "--slips"},
           {train + "--model typed --outer implicit --demonstrators soft:0 --out " + dir.file("x.pt"),
            "--demonstrators"},
           {train + "--outer implicit --model mlp --out " + dir.file("x.pt"), "--outer"},
           {train + "--model typed --query return --out " + dir.file("x.pt"), "--query"}}) {
    const Outcome bad = intent(args);
    EXPECT_EQ(bad.code, 2) << args << "\n" << bad.output;
    EXPECT_NE(bad.output.find(flag), std::string::npos) << bad.output;
  }
  EXPECT_FALSE(exists(dir.file("x.pt")));
}

TEST(Cli, MetaTrainKilledWithSigkillResumesToTheSameRun) {
  TempDir dir;
  const std::string train =
      "meta-train --family grid --model mlp --hidden 16 --meta-batch 4 "
      "--inner-lr 0.5 --validate-every 0 --seed 2 --checkpoint-every 0.2 --out ";
  const std::string whole = dir.file("whole.pt"), killed = dir.file("killed.pt");
  ASSERT_EQ(intent(train + whole + " --iterations 300").code, 0);

  // Killed as soon as its first checkpoint exists. The killed run is asked for
  // far more iterations than it can do before that (the iteration count is not
  // part of what a resume must match), so however fast the machine, it is
  // still running when killed; it then resumes to the whole run's 300.
  const pid_t pid = ::fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    ::execl("/bin/sh", "sh", "-c",
            ("exec " + std::string(INTENT_BINARY) + " -q " + train + killed + " --iterations 1000000 >/dev/null 2>&1")
                .c_str(),
            static_cast<char*>(nullptr));
    ::_exit(127);
  }
  int status = 0;
  const testing::FileWait waited = testing::wait_for_file(killed + ".ckpt", pid, status);
  ASSERT_NE(waited, testing::FileWait::ChildEnded) << "the run ended before it could be killed";
  ASSERT_EQ(::kill(pid, SIGKILL), 0);
  ::waitpid(pid, &status, 0);
  ASSERT_EQ(waited, testing::FileWait::Appeared) << "no checkpoint within the ceiling";
  EXPECT_FALSE(exists(killed)) << "a killed run must not leave a prior";

  const Outcome resumed = intent(train + killed + " --iterations 300 --resume");
  ASSERT_EQ(resumed.code, 0) << resumed.output;
  EXPECT_NE(resumed.output.find("resuming"), std::string::npos) << resumed.output;
  EXPECT_EQ(slurp(whole + ".curves.csv"), slurp(killed + ".curves.csv"));
  // The priors give bit-identical rewards.
  const std::string w = dir.file("w.json");
  ASSERT_EQ(intent("world --family grid --seed 7 --out " + w).code, 0);
  for (const std::string& prior : {whole, killed})
    ASSERT_EQ(intent("infer --world " + w + " --model " + prior + " --out " + prior + ".reward.json").code, 0);
  EXPECT_EQ(nlohmann::json::parse(slurp(whole + ".reward.json")).at("values"),
            nlohmann::json::parse(slurp(killed + ".reward.json")).at("values"));
}

}  // namespace
}  // namespace intent
