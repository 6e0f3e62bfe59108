// The `intent` executable end to end: the grid pipeline, a hand-written MDP,
// determinism, and bad input (exit 2, a message naming the field, no output).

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
#include "tests/support/temp_dir.hpp"
#include "tests/support/time_scale.hpp"
#include "tests/support/wait_for_file.hpp"
#include "worlds/tabletop.hpp"
#include "worlds/world_io.hpp"

namespace intent {
namespace {

using testing::exists;
using testing::slurp;
using testing::TempDir;

struct Outcome {
  int code;
  std::string output;  // stdout and stderr together
};

Outcome run_binary(const std::string& binary, const std::string& args) {
  const std::string command = binary + " " + args + " 2>&1 </dev/null";
  FILE* pipe = ::popen(command.c_str(), "r");
  std::string output;
  char buf[4096];
  std::size_t n;
  while ((n = std::fread(buf, 1, sizeof buf, pipe)) > 0) output.append(buf, n);
  const int status = ::pclose(pipe);
  return {WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status), output};
}

Outcome intent(const std::string& args) { return run_binary(INTENT_BINARY, args); }

bool is_png(const std::string& path) { return slurp(path).rfind("\x89PNG\r\n\x1a\n", 0) == 0; }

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

TEST(Cli, ScenesThenLearnAGoalFromPositivesAndScoreFreshScenes) {
  TempDir dir;
  const std::string prior = std::string(INTENT_SOURCE_DIR) + "/data/goals/flo.pt";
  // A held-out concept (blue square, a held-out type, in the pale yellow zone):
  // support positives, and fresh positives and negatives to score.
  ASSERT_EQ(
      intent("scenes --concept 'zone(18,3)' --positives 5 --negatives 0 --seed 1 --out " + dir.file("support")).code,
      0);
  ASSERT_EQ(
      intent("scenes --concept 'zone(18,3)' --positives 10 --negatives 10 --seed 2 --out " + dir.file("fresh")).code,
      0);
  EXPECT_TRUE(is_png(dir.file("support/sheet.png")));
  const nlohmann::json scene = nlohmann::json::parse(slurp(dir.file("fresh/negatives/negative-000.json")));
  EXPECT_EQ(scene.at("kind"), "hard negative");
  const Outcome learn = intent("goal learn --prior " + prior + " --positives-dir " + dir.file("support/positives") +
                               " --out " + dir.file("g.pt"));
  ASSERT_EQ(learn.code, 0) << learn.output;
  double mean_p[2] = {0, 0};  // negatives, positives
  for (int label : {0, 1}) {
    const Outcome score = intent("goal score --model " + dir.file("g.pt") + " --images-dir " +
                                 dir.file(label ? "fresh/positives" : "fresh/negatives"));
    ASSERT_EQ(score.code, 0) << score.output;
    const nlohmann::json scores = nlohmann::json::parse(score.output);  // outlives the loop over its array
    for (const auto& s : scores.at("scores")) mean_p[label] += s.at("p_success").get<double>() / 10;
  }
  const double positive = mean_p[1], negative = mean_p[0];
  EXPECT_GT(positive, negative + 0.2) << "mean p on positives " << positive << ", on negatives " << negative;

  // Odd images: converted with a notice, or exit 2 naming the file.
  const std::string odd = dir.file("odd");
  std::filesystem::create_directories(odd);
  cv::Mat grey = cv::imread(dir.file("support/positives/positive-000.png"), cv::IMREAD_GRAYSCALE), big;
  cv::imwrite(odd + "/grey.png", grey);
  cv::resize(cv::imread(dir.file("support/positives/positive-001.png")), big, cv::Size(200, 150));
  cv::imwrite(odd + "/big.jpg", big);
  const Outcome converted =
      intent("goal score --model " + dir.file("g.pt") + " " + odd + "/grey.png " + odd + "/big.jpg");
  ASSERT_EQ(converted.code, 0) << converted.output;
  EXPECT_NE(converted.output.find("grey to 3 channels"), std::string::npos) << converted.output;
  EXPECT_NE(converted.output.find("centre-cropped"), std::string::npos) << converted.output;
  const std::string png = slurp(dir.file("support/positives/positive-002.png"));
  std::ofstream(odd + "/cut.png", std::ios::binary) << png.substr(0, png.size() / 3);
  const Outcome truncated =
      intent("goal learn --prior " + prior + " --positives " + odd + "/cut.png --out " + dir.file("x.pt"));
  EXPECT_EQ(truncated.code, 2);
  EXPECT_NE(truncated.output.find("cut.png"), std::string::npos) << truncated.output;
  EXPECT_FALSE(exists(dir.file("x.pt")));
  EXPECT_EQ(intent("goal learn --prior " + prior + " --out " + dir.file("x.pt")).code, 2);  // no positives
  EXPECT_EQ(intent("scenes --concept 'near(1,1,14)' --out " + dir.file("bad")).code, 2);
}

TEST(Cli, PlanInANav2dWorldAndReportUnreachableGoalsAndBlockedStarts) {
  TempDir dir;
  ASSERT_EQ(intent("world --family sprite --split test-seen --seed 3 --out " + dir.file("w.json")).code, 0);
  const Outcome walls = intent("world --family nav2d --from " + dir.file("w.json") + " --walls 4 --seed 1 --out " +
                               dir.file("n.json") + " --png " + dir.file("n.png"));
  ASSERT_EQ(walls.code, 0) << walls.output;
  nlohmann::json world = nlohmann::json::parse(slurp(dir.file("n.json")));
  ASSERT_EQ(world.at("solids").size(), 4u);
  const Outcome plan =
      intent("plan --world " + dir.file("n.json") + " --true-reward" + testing::planner_budget_args(5000) + " --out " +
             dir.file("p.json") + " --png " + dir.file("p.png"));
  ASSERT_EQ(plan.code, 0) << plan.output;
  EXPECT_TRUE(is_png(dir.file("p.png")));
  const nlohmann::json path = nlohmann::json::parse(slurp(dir.file("p.json")));
  EXPECT_EQ(path.at("format"), "intent.path");
  EXPECT_TRUE(path.at("solved").get<bool>());
  EXPECT_GE(path.at("waypoints").size(), 2u);
  // Checked here without FCL: the path ends at the goal, and no waypoint lies
  // within the robot's radius (default disc 0.25) of a wall box (rotated boxes
  // measured in their own frame).
  const auto points = path.at("waypoints");
  const std::vector<double> end = points.back().get<std::vector<double>>(),
                            aim = path.at("goal").get<std::vector<double>>();
  EXPECT_LE(std::hypot(end[0] - aim[0], end[1] - aim[1]), path.at("goal_tolerance").get<double>() + 1e-9);
  for (const auto& solid : world.at("solids")) {
    const double cx = solid.at("center").at(0), cy = solid.at("center").at(1), angle = solid.at("angle");
    const double hw = 0.5 * solid.at("size").at(0).get<double>(), hh = 0.5 * solid.at("size").at(1).get<double>();
    for (const auto& p : points) {
      const double dx = p.at(0).get<double>() - cx, dy = p.at(1).get<double>() - cy;
      const double u = std::cos(angle) * dx + std::sin(angle) * dy, v = -std::sin(angle) * dx + std::cos(angle) * dy;
      const double outside = std::hypot(std::max(0.0, std::abs(u) - hw), std::max(0.0, std::abs(v) - hh));
      EXPECT_GE(outside, 0.25 - 1e-6) << "waypoint " << p << " touches the wall at " << solid.at("center");
    }
  }
  // The same plan for a box robot (SE(2)): to the same goal, with headings.
  ASSERT_EQ(intent("plan --world " + dir.file("n.json") + " --true-reward --robot box:0.5x0.3" +
                   testing::planner_budget_args(5000) + " --out " + dir.file("b.json"))
                .code,
            0);
  const nlohmann::json box = nlohmann::json::parse(slurp(dir.file("b.json")));
  EXPECT_TRUE(box.at("solved").get<bool>());
  EXPECT_EQ(box.at("robot"), "box:0.5x0.3");
  EXPECT_EQ(box.at("goal"), path.at("goal"));
  for (const auto& p : box.at("waypoints")) EXPECT_EQ(p.size(), 3u) << "[x, y, theta]";

  // A goal inside a wall, a start inside a wall, a goal walled in: exit 1, a message, a path file that says so.
  const auto& wall = world.at("solids").at(0).at("center");
  const std::string inside = std::to_string(wall.at(0).get<double>()) + "," + std::to_string(wall.at(1).get<double>());
  Outcome none = intent("plan --world " + dir.file("n.json") + " --true-reward" + testing::planner_budget_args(2000) +
                        " --goal " + inside + " --out " + dir.file("x.json"));
  EXPECT_EQ(none.code, 1);
  EXPECT_NE(none.output.find("goal is inside an obstacle"), std::string::npos) << none.output;
  EXPECT_FALSE(nlohmann::json::parse(slurp(dir.file("x.json"))).at("solved").get<bool>());
  none = intent("plan --world " + dir.file("n.json") + " --true-reward" + testing::planner_budget_args(2000) +
                " --start " + inside + " --out " + dir.file("x.json"));
  EXPECT_EQ(none.code, 1);
  EXPECT_NE(none.output.find("start is inside an obstacle"), std::string::npos) << none.output;
  const std::vector<double> goal = path.at("goal").get<std::vector<double>>();
  for (int side = 0; side < 4; ++side) {
    const bool horizontal = side < 2;
    const double x = goal[0] + (horizontal  ? 0
                                : side == 2 ? -0.5
                                            : 0.5),
                 y = goal[1] + (horizontal ? (side == 0 ? -0.5 : 0.5) : 0);
    world["solids"].push_back({{"shape", "box"},
                               {"center", {x, y}},
                               {"size", {horizontal ? 1.2 : 0.2, horizontal ? 0.2 : 1.2}},
                               {"angle", 0}});
  }
  std::ofstream(dir.file("closed.json")) << world.dump();
  none = intent("plan --world " + dir.file("closed.json") + " --true-reward" + testing::planner_budget_args(2000) +
                " --out " + dir.file("x.json") + " --png " + dir.file("x.png"));
  EXPECT_EQ(none.code, 1);
  EXPECT_NE(none.output.find("no path"), std::string::npos) << none.output;
  EXPECT_TRUE(is_png(dir.file("x.png")));
  // Bad input: exit 2.
  EXPECT_EQ(
      intent("plan --world " + dir.file("n.json") + " --true-reward --robot disc:-1 --out " + dir.file("y.json")).code,
      2);
  EXPECT_EQ(
      intent("plan --world " + dir.file("n.json") + " --true-reward --start '1;2' --out " + dir.file("y.json")).code,
      2);
  EXPECT_EQ(
      intent("plan --world " + dir.file("n.json") + " --true-reward --start 9,2 --out " + dir.file("y.json")).code, 2);
  EXPECT_EQ(
      intent("plan --world " + dir.file("n.json") + " --true-reward --planner astar --out " + dir.file("y.json")).code,
      2);
  EXPECT_EQ(intent("plan --world " + dir.file("n.json") + " --out " + dir.file("y.json")).code, 2);  // no reward
  EXPECT_FALSE(exists(dir.file("y.json")));
  EXPECT_EQ(intent("world --family nav2d --walls 3 --out " + dir.file("y.json")).code, 2);  // no --from
}

TEST(Cli, PlanMovesAnObjectToWhereTheGoalClassifierSaysSuccessIs) {
  TempDir dir;
  const std::string prior = std::string(INTENT_SOURCE_DIR) + "/data/goals/flo.pt";
  ASSERT_EQ(intent("scenes --concept 'zone(18,3)' --positives 5 --negatives 4 --seed 1 --out " + dir.file("s")).code,
            0);
  ASSERT_EQ(intent("goal learn --prior " + prior + " --positives-dir " + dir.file("s/positives") + " --out " +
                   dir.file("g.pt"))
                .code,
            0);
  const worlds::Concept concept = worlds::parse_concept("zone(18,3)");
  int moved = 0;
  for (int k = 0; k < 4; ++k) {
    char name[64];
    std::snprintf(name, sizeof name, "s/negatives/negative-%03d.json", k);
    const nlohmann::json before = nlohmann::json::parse(slurp(dir.file(name)));
    if (before.at("kind") != "hard negative") continue;
    const Outcome plan =
        intent("plan --scene " + dir.file(name) + " --goal " + dir.file("g.pt") + " --movable-type 18" +
               testing::planner_budget_args(2000) + " --out " + dir.file("p.json") + " --png " + dir.file("p.png"));
    ASSERT_EQ(plan.code, 0) << plan.output;
    const nlohmann::json path = nlohmann::json::parse(slurp(dir.file("p.json")));
    EXPECT_TRUE(path.at("solved").get<bool>());
    EXPECT_FALSE(worlds::concept_holds(concept, worlds::scene_from_json(before, name)));
    EXPECT_TRUE(worlds::concept_holds(concept, worlds::scene_from_json(path.at("goal_scene"), "goal_scene")))
        << "after " << plan.output;
    EXPECT_TRUE(is_png(dir.file("p.png")));
    ++moved;
  }
  EXPECT_GE(moved, 1);
  EXPECT_EQ(intent("plan --scene " + dir.file("s/negatives/negative-000.json") + " --out " + dir.file("y.json")).code,
            2);  // no model
}

TEST(Cli, GoalMetaTrainWritesThePriorCheckpointAndCurves) {
  TempDir dir;
  const Outcome train = intent(
      "goal meta-train --family tabletop --iterations 2 --meta-batch 1 --shots 1 --query 1 "
      "--channels 4 --hidden 4 --validate-every 2 --validation-concepts 1 --out " +
      dir.file("g.pt"));
  ASSERT_EQ(train.code, 0) << train.output;
  const nlohmann::json summary = nlohmann::json::parse(train.output.substr(train.output.rfind("{\"")));
  const double auc = summary.at("validation_auc");
  EXPECT_TRUE(auc >= 0 && auc <= 1) << auc;
  for (const char* f : {"g.pt", "g.pt.ckpt", "g.pt.curves.csv", "g.pt.curves.png"})
    EXPECT_TRUE(exists(dir.file(f))) << f;
  // The curves: a row per iteration, the validation's columns filled where it ran (iteration 2).
  std::istringstream csv(slurp(dir.file("g.pt.curves.csv")));
  std::vector<std::string> rows;
  for (std::string row; std::getline(csv, row);) rows.push_back(row);
  ASSERT_EQ(rows.size(), 3u);
  EXPECT_EQ(rows[1].substr(rows[1].size() - 2), ",,") << rows[1];
  EXPECT_NE(rows[2].substr(rows[2].size() - 2), ",,") << rows[2];
  // The prior itself says what it is and what it was trained with.
  const nlohmann::json info = nlohmann::json::parse(intent("model info " + dir.file("g.pt")).output);
  EXPECT_EQ(info.at("metadata").at("kind"), "goal-prior");
  EXPECT_EQ(info.at("metadata").at("training").at("iterations"), 2);
  const Outcome bad = intent("goal meta-train --families present,nearby --out " + dir.file("h.pt"));
  EXPECT_EQ(bad.code, 2);
  EXPECT_NE(bad.output.find("nearby"), std::string::npos) << bad.output;
}

TEST(Cli, GoalEvalWritesTablesAndPlots) {
  TempDir dir;
  const Outcome eval = intent("goal eval --prior " + std::string(INTENT_SOURCE_DIR) +
                              "/data/goals/flo.pt --concepts 2 "
                              "--shots 1,5 --query 4 --methods flo,pixel,oracle --out " +
                              dir.file("r"));
  ASSERT_EQ(eval.code, 0) << eval.output;
  for (const char* f : {"r/results.csv", "r/summary.md", "r/accuracy.png"}) EXPECT_TRUE(exists(dir.file(f))) << f;
  const std::string csv = slurp(dir.file("r/results.csv"));
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'),
            1 + 3 * 4 * 2 * 2);  // header + methods x families x shots x concepts
  EXPECT_NE(slurp(dir.file("r/summary.md")).find("| all | oracle | 5 | 1.000"), std::string::npos);
  const Outcome no_prior = intent("goal eval --methods flo --out " + dir.file("r2"));
  EXPECT_EQ(no_prior.code, 2);
  EXPECT_NE(no_prior.output.find("--prior"), std::string::npos);
}

// A 3 x 1 corridor written by hand: reward at the right end, two features.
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

TEST(Cli, EvalPlanAndGoalPlanWriteTheirTablesWithFailureCauses) {
  TempDir dir;
  const std::string data = std::string(INTENT_SOURCE_DIR) + "/data/";
  const Outcome plan = intent("eval plan --prior " + data + "priors/sprite.pt --tasks 2 --shots 2 --walls 2" +
                              testing::planner_budget_args(5000) +
                              " --refine none --risk 0,10 --tuning-tasks 2 --out " + dir.file("plan"));
  ASSERT_EQ(plan.code, 0) << plan.output;
  std::istringstream csv(slurp(dir.file("plan/results.csv")));
  std::vector<std::string> rows;
  for (std::string row; std::getline(csv, row);) rows.push_back(row);
  ASSERT_EQ(rows.size(), 1u + 2 * 3);  // header + tasks x {inferred at risk 0 and 10, true}
  EXPECT_EQ(rows[0], "task,reward,risk,solved,failure,success,cost,message");
  for (std::size_t k = 1; k < rows.size(); ++k) {
    const bool known = std::regex_search(rows[k], std::regex(",(success|no path|wrong goal|obstacle cell|collision),"));
    EXPECT_TRUE(known) << rows[k];
    // success is 1 exactly when the failure column says "success".
    EXPECT_EQ(rows[k].find(",success,1,") != std::string::npos, rows[k].find(",success,") != std::string::npos)
        << rows[k];
  }
  const std::string summary = slurp(dir.file("plan/summary.md"));
  EXPECT_NE(summary.find("| reward | success | no path | wrong goal | obstacle cell | collision |"), std::string::npos)
      << summary;
  EXPECT_NE(summary.find("(chosen)"), std::string::npos) << summary;  // the risk the tuning tasks chose
  EXPECT_NE(summary.find("| inferred, risk 10"), std::string::npos) << summary;
  const Outcome goal = intent("eval goal-plan --prior " + data + "goals/flo.pt --concepts 2 --shots 2 --population 8 " +
                              "--elites 2 --iterations 1 --families zone,present --out " + dir.file("goal"));
  ASSERT_EQ(goal.code, 0) << goal.output;
  const std::string goal_csv = slurp(dir.file("goal/results.csv"));
  EXPECT_EQ(std::count(goal_csv.begin(), goal_csv.end(), '\n'), 3);  // header + 2 concepts
  // The present concept (the second) has no start scene: not started, not a success.
  EXPECT_NE(goal_csv.find("\"present("), std::string::npos) << goal_csv;
  EXPECT_NE(goal_csv.find("\",0,"), std::string::npos) << goal_csv;
  EXPECT_NE(slurp(dir.file("goal/summary.md")).find("no start scene"), std::string::npos);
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
             " --posterior-prior " + std::string(INTENT_SOURCE_DIR) + "/data/goals/posterior.pt");
  ASSERT_EQ(adapt.code, 0) << adapt.output;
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
