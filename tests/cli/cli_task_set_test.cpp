// Task sets from the command line: `intent tasks` exports that meta-train the
// family's prior bit for bit, sets a user writes by hand (worlds with and
// without a reward, recorded demonstrations), and sets that are refused.

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "intent/worlds/grid_world.hpp"
#include "intent/worlds/mdp_io.hpp"
#include "intent/worlds/world_io.hpp"
#include "tests/cli/cli_run.hpp"
#include "tests/support/temp_dir.hpp"

namespace intent {
namespace {

using testing::exists;
using testing::slurp;
using testing::TempDir;

std::string digest(const std::string& model) {
  const Outcome info = intent("model info " + model);
  EXPECT_EQ(info.code, 0) << info.output;
  return info.code == 0 ? nlohmann::json::parse(info.output).at("digest").get<std::string>() : "";
}

TEST(CliTaskSet, AnExportInTrainingOrderMetaTrainsTheFamilysPriorBitForBit) {
  TempDir dir;
  struct Case {
    std::string family, size, model;  // the options of the export and of both runs
  };
  const std::string run = "--iterations 3 --meta-batch 2 --validation-tasks 2 --validate-every 3 --seed 5 ";
  for (const Case& c : {Case{"grid", "--size 5 ", ""}, Case{"grid", "--size 5 ", "--model typed --outer implicit "},
                        Case{"sprite", "", "--model cnn "}}) {
    const std::string set = dir.file(c.family + "-set"), stream = "--family " + c.family + " " + c.size;
    const Outcome exported =
        intent("tasks " + stream + "--count 6 --meta-batch 2 --validation 2 --seed 5 --out-dir " + set);
    ASSERT_EQ(exported.code, 0) << exported.output;
    const Outcome family = intent("meta-train " + stream + c.model + run + "--out " + dir.file("family.pt"));
    ASSERT_EQ(family.code, 0) << family.output;
    const Outcome trained =
        intent("meta-train --task-set " + set + " " + c.model + run + "--out " + dir.file("set.pt"));
    ASSERT_EQ(trained.code, 0) << trained.output;
    EXPECT_EQ(digest(dir.file("family.pt")), digest(dir.file("set.pt"))) << c.family << " " << c.model;
    // Six tasks of one batch are other tasks than meta-training's three batches of two: another prior.
    ASSERT_EQ(intent("tasks " + stream + "--count 6 --validation 2 --seed 5 --out-dir " + set + "-one").code, 0);
    ASSERT_EQ(intent("meta-train --task-set " + set + "-one " + c.model + run + "--out " + dir.file("one.pt")).code, 0);
    EXPECT_NE(digest(dir.file("one.pt")), digest(dir.file("family.pt"))) << c.family << " " << c.model;
  }
}

TEST(CliTaskSet, ATypedPriorReadsTheObjectColumnsOfMdpsAsItReadsTheWorldsTheyCameFrom) {
  // The grid family exported, and the same tasks as intent.mdp files (each world's MDP, its object-type
  // columns named "object:K"): the typed head meta-trains the same prior on both, up to the order in which an
  // MDP read from a file sums its transitions (an mlp prior differs by as much).
  TempDir dir;
  const std::string worlds = dir.file("worlds"), mdps = dir.file("mdps");
  ASSERT_EQ(
      intent("tasks --family grid --size 5 --count 6 --meta-batch 2 --validation 2 --seed 5 --out-dir " + worlds).code,
      0);
  nlohmann::json index = nlohmann::json::parse(slurp(worlds + "/tasks.json"));
  std::filesystem::create_directories(mdps);
  for (auto& task : index.at("tasks"))
    for (const char* side : {"support", "query"}) {
      const std::string world = task.at(side).get<std::string>(), file = world + ".mdp.json";
      worlds::write_mdp(mdps + "/" + file, worlds::grid_mdp(worlds::read_world(worlds + "/" + world)));
      task[side] = file;
    }
  std::ofstream(mdps + "/tasks.json") << index.dump(1);
  const std::string run =
      " --model typed --outer implicit --iterations 3 --meta-batch 2 --validation-tasks 2 --validate-every 3 --seed 5 ";
  const Outcome from_worlds = intent("meta-train --task-set " + worlds + run + "--out " + dir.file("worlds.pt"));
  ASSERT_EQ(from_worlds.code, 0) << from_worlds.output;
  const Outcome from_mdps = intent("meta-train --task-set " + mdps + run + "--out " + dir.file("mdps.pt"));
  ASSERT_EQ(from_mdps.code, 0) << from_mdps.output;
  const auto evd = [](const Outcome& o) {  // the summary line after the progress
    return nlohmann::json::parse(o.output.substr(o.output.rfind("{\"iterations\""))).at("validation_evd").get<double>();
  };
  EXPECT_NEAR(evd(from_mdps), evd(from_worlds), 1e-6 * evd(from_worlds));
  // The world set's prior adapted to the same demonstrations in the world and in its MDP: the same reward.
  const std::string world = index.at("tasks").at(0).at("support").get<std::string>();
  const std::string a = mdps + "/" + world;
  ASSERT_EQ(intent("demos --mdp " + a + " --count 2 --out " + dir.file("d.json")).code, 0);
  const Outcome on_mdp = intent("infer --mdp " + a + " --demos " + dir.file("d.json") + " --prior " +
                                dir.file("worlds.pt") + " --out " + dir.file("r-mdp.json"));
  ASSERT_EQ(on_mdp.code, 0) << on_mdp.output;
  const Outcome on_world =
      intent("infer --world " + worlds + "/" + world.substr(0, world.size() - 9) + " --demos " + dir.file("d.json") +
             " --prior " + dir.file("worlds.pt") + " --adaptation steps --out " + dir.file("r-world.json"));
  ASSERT_EQ(on_world.code, 0) << on_world.output;
  const auto r_mdp = nlohmann::json::parse(slurp(dir.file("r-mdp.json"))).at("values").get<std::vector<double>>();
  const auto r_world = nlohmann::json::parse(slurp(dir.file("r-world.json"))).at("values").get<std::vector<double>>();
  ASSERT_EQ(r_mdp.size(), r_world.size());
  for (std::size_t s = 0; s < r_mdp.size(); ++s) EXPECT_NEAR(r_mdp[s], r_world[s], 1e-6) << "state " << s;
  // An MDP whose object columns are not last is refused, naming the column.
  nlohmann::json shuffled = nlohmann::json::parse(slurp(a));
  std::swap(shuffled["feature_names"][2], shuffled["feature_names"][3]);  // object:0 before terrain:sand
  std::ofstream(dir.file("shuffled.json")) << shuffled.dump();
  const Outcome refused = intent("infer --mdp " + dir.file("shuffled.json") + " --demos " + dir.file("d.json") +
                                 " --prior " + dir.file("mdps.pt") + " --out " + dir.file("r2.json"));
  EXPECT_EQ(refused.code, 2) << refused.output;
  EXPECT_NE(refused.output.find("feature_names[3]"), std::string::npos) << refused.output;
  EXPECT_FALSE(exists(dir.file("r2.json")));
}

// A 5×5 room as a user writes it: floor (terrain reward -0.1) everywhere, a
// charger (type 0) that is the goal, stairs (1) and a puddle (2) to avoid and
// a lamp (3) that does not matter, at the given cells; with_task false leaves
// out the reward (a world nobody scored, only demonstrated in).
nlohmann::json room(int charger, int stairs, int puddle, int lamp, bool with_task) {
  nlohmann::json objects = nlohmann::json::array();
  for (const auto& [cell, type] : std::vector<std::pair<int, int>>{{charger, 0}, {stairs, 1}, {puddle, 2}, {lamp, 3}})
    objects.push_back({{"row", cell / 5}, {"col", cell % 5}, {"type", type}});
  nlohmann::json world = {{"format", "intent.world"},
                          {"version", 1},
                          {"family", "grid"},
                          {"size", 5},
                          {"horizon", 10},
                          {"discount", 0.99},
                          {"terrain_types", {"floor"}},
                          {"object_types", 4},
                          {"objects", objects},
                          {"terrain", std::vector<std::vector<int>>(5, std::vector<int>(5, 0))}};
  if (with_task)
    world["task"] = {{"goal", 0}, {"obstacles", {1, 2}}, {"preferred_terrain", 0}, {"terrain_reward", {-0.1}}};
  return world;
}

TEST(CliTaskSet, AHandWrittenTwoTaskSetTeachesAPriorWhereAHeldOutRoomsGoalIs) {
  TempDir dir;
  // Task 1 has its reward; task 2 only the demonstrations a user recorded in it (made here by the expert of a
  // copy that has the reward, then the reward left out of the world files).
  std::ofstream(dir.file("one-a.json")) << room(2, 7, 12, 22, true);
  std::ofstream(dir.file("one-b.json")) << room(20, 16, 3, 9, true);
  std::ofstream(dir.file("scored-two-a.json")) << room(14, 8, 13, 0, true);
  std::ofstream(dir.file("scored-two-b.json")) << room(5, 11, 18, 24, true);
  for (const char* side : {"a", "b"}) {
    const std::string world = dir.file(std::string("scored-two-") + side + ".json");
    ASSERT_EQ(intent("demos --world " + world + " --count 6 --seed 2 --out " +
                     dir.file(std::string("two-") + side + "-demos.json"))
                  .code,
              0);
  }
  std::ofstream(dir.file("two-a.json")) << room(14, 8, 13, 0, false);
  std::ofstream(dir.file("two-b.json")) << room(5, 11, 18, 24, false);
  std::ofstream(dir.file("held-out.json")) << room(21, 6, 17, 3, true);
  std::ofstream(dir.file("tasks.json")) << R"({"format": "intent.tasks", "version": 1, "tasks": [
      {"support": "one-a.json", "query": "one-b.json"},
      {"support": "two-a.json", "query": "two-b.json", "support_demos": "two-a-demos.json",
       "query_demos": "two-b-demos.json"}]})";
  const Outcome trained = intent("meta-train --task-set " + dir.path() +
                                 " --iterations 200 --meta-batch 2 --seed 0 --out " + dir.file("prior.pt"));
  ASSERT_EQ(trained.code, 0) << trained.output;
  EXPECT_NE(trained.output.find("no validation task"), std::string::npos) << trained.output;
  const Outcome applied = intent("infer --world " + dir.file("held-out.json") + " --model " + dir.file("prior.pt") +
                                 " --out " + dir.file("reward.json"));
  ASSERT_EQ(applied.code, 0) << applied.output;
  const std::vector<double> reward = nlohmann::json::parse(slurp(dir.file("reward.json"))).at("values");
  EXPECT_EQ(std::max_element(reward.begin(), reward.end()) - reward.begin(), 21);  // the charger's cell
  EXPECT_LT(std::max(reward[6], reward[17]), reward[3]);                           // stairs and puddle below the lamp

  // Evaluated where A has only recorded demonstrations: linear IRL reads them; oracle-roles, which reads the
  // roles from A's task, is refused.
  std::filesystem::create_directories(dir.file("test-set"));
  std::ofstream(dir.file("test-set/tasks.json")) << R"({"format": "intent.tasks", "version": 1, "tasks": [
      {"split": "test", "support": "../two-a.json", "query": "../held-out.json", "support_demos": "../two-a-demos.json"},
      {"split": "test", "support": "../one-a.json", "query": "../held-out.json"}]})";
  const std::string eval =
      "eval irl --task-set " + dir.file("test-set") + " --shots 1 --out " + dir.file("eval") + " --methods ";
  const Outcome linear = intent(eval + "linear");
  EXPECT_EQ(linear.code, 0) << linear.output;
  const Outcome oracle = intent(eval + "oracle-roles");
  EXPECT_EQ(oracle.code, 2);
  EXPECT_NE(oracle.output.find("oracle-roles reads the roles from A's task"), std::string::npos) << oracle.output;
}

std::map<std::string, double> mean_evd_at_k1(const std::string& csv_path) {
  std::istringstream csv(slurp(csv_path));
  std::string line;
  std::getline(csv, line);  // header: method,shots,task,evd,...
  std::map<std::string, std::pair<double, int>> sums;
  while (std::getline(csv, line)) {
    std::vector<std::string> cells;
    std::stringstream row(line);
    for (std::string cell; std::getline(row, cell, ',');) cells.push_back(cell);
    if (cells.size() < 4 || cells[1] != "1") continue;
    sums[cells[0]].first += std::stod(cells[3]), ++sums[cells[0]].second;
  }
  std::map<std::string, double> means;
  for (const auto& [method, s] : sums) means[method] = s.first / s.second;
  return means;
}

TEST(CliTaskSet, TheExampleSetTrainsAPriorThatBeatsLinearIrlFromScratchOnItsTestTasks) {
  TempDir dir;
  const std::string set = std::string(INTENT_SOURCE_DIR) + "/examples/task-set";
  const Outcome trained = intent("meta-train --task-set " + set +
                                 " --iterations 300 --validate-every 50 --seed 0 --out " + dir.file("prior.pt"));
  ASSERT_EQ(trained.code, 0) << trained.output;
  const Outcome evaluated = intent("eval irl --task-set " + set + " --prior " + dir.file("prior.pt") +
                                   " --methods mandril,linear --shots 1 --out " + dir.file("eval"));
  ASSERT_EQ(evaluated.code, 0) << evaluated.output;
  EXPECT_NE(slurp(dir.file("eval/summary.md")).find("task set"), std::string::npos);
  const auto means = mean_evd_at_k1(dir.file("eval/results.csv"));
  ASSERT_EQ(means.count("mandril") + means.count("linear"), 2u);
  EXPECT_LT(means.at("mandril"), 0.5 * means.at("linear"));
  // The set's test worlds, with walls added, are planned in too: a plan per task and reward (true, inferred).
  const Outcome planned = intent("eval plan --task-set " + set + " --prior " + dir.file("prior.pt") +
                                 " --tasks 3 --walls 2 --time 0.3 --out " + dir.file("plan"));
  ASSERT_EQ(planned.code, 0) << planned.output;
  EXPECT_NE(planned.output.find("test tasks of task set"), std::string::npos) << planned.output;
  const std::string rows = slurp(dir.file("plan/results.csv"));
  EXPECT_EQ(std::count(rows.begin(), rows.end(), '\n'), 1 + 3 * 2) << rows;
}

TEST(CliTaskSet, AnObjectworldSetOfMdpsTrainsAPriorThatBeatsLinearAndDeepIrlFromScratchAtOneDemonstration) {
  // A slice of scripts/objectworld-benchmark.sh: Objectworld as intent.mdp files that no generator of intent
  // wrote, rewards nonlinear in the features, 10x10 layouts.
  TempDir dir;
  const std::string set = dir.file("objectworld");
  const std::string script = std::string(INTENT_SOURCE_DIR) + "/scripts/objectworld-tasks.py";
  ASSERT_EQ(run_binary("/usr/bin/python3",
                       script + " " + set + " --size 10 --objects 10 --train 64 --validation 8 --test 24 --seed 2")
                .code,
            0);
  const Outcome trained =
      intent("meta-train --task-set " + set + " --model mlp --iterations 400 --validate-every 100 " + "--out " +
             dir.file("prior.pt"));
  ASSERT_EQ(trained.code, 0) << trained.output;
  const Outcome evaluated = intent("eval irl --task-set " + set + " --prior " + dir.file("prior.pt") +
                                   " --methods mandril,scratch,linear --shots 1 --out " + dir.file("eval"));
  ASSERT_EQ(evaluated.code, 0) << evaluated.output;
  const auto means = mean_evd_at_k1(dir.file("eval/results.csv"));
  EXPECT_LT(means.at("mandril"), 0.6 * means.at("linear"));  // measured 1.00 against 3.24 and 3.36
  EXPECT_LT(means.at("mandril"), 0.6 * means.at("scratch"));
  // A prior of MDPs adapts from --mdp as well; methods that read worlds are refused on MDPs.
  const std::string a = set + "/test-000-a.json";
  ASSERT_EQ(intent("demos --mdp " + a + " --count 2 --out " + dir.file("d.json")).code, 0);
  const Outcome inferred = intent("infer --mdp " + a + " --demos " + dir.file("d.json") + " --prior " +
                                  dir.file("prior.pt") + " --out " + dir.file("r.json"));
  EXPECT_EQ(inferred.code, 0) << inferred.output;
  const Outcome tied = intent("eval irl --task-set " + set + " --prior " + dir.file("prior.pt") +
                              " --methods tied-linear --shots 1 --out " + dir.file("eval2"));
  EXPECT_EQ(tied.code, 2);
  EXPECT_NE(tied.output.find("on MDP tasks use"), std::string::npos) << tied.output;
}

// DIR/tasks.json listing `tasks` (entries as the index holds them) and, when not null, `feature_names`; returns DIR.
std::string set_of(const TempDir& dir, const std::string& name, const nlohmann::json& tasks,
                   const nlohmann::json& feature_names) {
  const std::string set = dir.file(name);
  std::filesystem::create_directories(set);
  nlohmann::json index{{"format", "intent.tasks"}, {"version", 1}, {"tasks", tasks}};
  if (!feature_names.is_null()) index["feature_names"] = feature_names;
  std::ofstream(set + "/tasks.json") << index;
  return set;
}

// `world` (a file of the example set) as a file of `dir` named `name`, with `change` applied.
template <class Change>
std::string changed_world(const TempDir& dir, const std::string& world, const std::string& name, Change change) {
  nlohmann::json document = nlohmann::json::parse(slurp(world));
  change(document);
  std::ofstream(dir.file(name)) << document;
  return dir.file(name);
}

TEST(CliTaskSet, AMalformedSetIsRefusedNamingTheFileAndTheFieldAndNothingIsWritten) {
  TempDir dir;
  const std::string example = std::string(INTENT_SOURCE_DIR) + "/examples/task-set";
  const std::string a = example + "/train-00-a.json", b = example + "/train-00-b.json";
  const std::string big = changed_world(dir, a, "big.json", [](nlohmann::json& w) {
    w["size"] = 6;
    w["terrain"] = std::vector<std::vector<int>>(6, std::vector<int>(6, 0));
  });
  const std::string slippery = changed_world(dir, a, "slippery.json", [](nlohmann::json& w) { w["slip"] = 0.2; });
  const std::string unscored = changed_world(dir, a, "unscored.json", [](nlohmann::json& w) { w.erase("task"); });
  std::ofstream(dir.file("demos.json"))
      << R"({"format": "intent.demos", "version": 1, "n_states": 25, "n_actions": 9, "world": "",
            "trajectories": [{"states": [0, 24], "actions": [0, 0]}]})";
  using json = nlohmann::json;
  const json task = {{"support", a}, {"query", b}};
  const std::string corridor = std::string(INTENT_SOURCE_DIR) + "/data/examples/corridor.mdp.json";
  const json corridor_task = json::array({{{"support", corridor}, {"query", corridor}}});
  auto with = [&](const std::string& key, const std::string& value) {
    json t = task;
    t[key] = value;
    return json::array({t});
  };
  struct Case {
    std::string name;
    json tasks;
    std::string expected;
    json feature_names = nullptr;  // the index's, when not null
  };
  const std::vector<Case> cases{
      {"no-tasks", json::array(), "field 'tasks': expected at least one task"},
      {"split", with("split", "holdout"), "tasks[0].split"},
      {"missing-world", with("support", dir.file("nowhere.json")), "nowhere.json"},
      {"size", with("query", big), "tasks[0].query"},
      {"unscored", with("support", unscored), "tasks[0].support"},
      {"unscored-validation", json::array({{{"support", a}, {"query", unscored}, {"split", "validation"}}}),
       "tasks[0].query"},
      {"demos", with("support_demos", dir.file("demos.json")), "demos.json"},
      {"no-train", with("split", "test"), "split train"},
      {"maml-slip", json::array({task, {{"support", slippery}, {"query", b}}}), "tasks[1].support"},
      {"mixed", with("query", corridor), "field 'tasks[0].query': expected an intent.world file"},
      {"features", corridor_task, "field 'tasks[0].support': expected an MDP with the features [\"speed\"]", {"speed"}},
  };
  for (const Case& c : cases) {
    const std::string set = set_of(dir, c.name, c.tasks, c.feature_names);
    const Outcome refused =
        intent("meta-train --task-set " + set + " --iterations 2 --meta-batch 2 --out " + dir.file("prior.pt"));
    EXPECT_EQ(refused.code, 2) << c.name << ": " << refused.output;
    EXPECT_NE(refused.output.find(c.expected), std::string::npos) << c.name << ": " << refused.output;
    EXPECT_FALSE(exists(dir.file("prior.pt"))) << c.name;
  }
  std::filesystem::create_directories(dir.file("not-json"));
  std::ofstream(dir.file("not-json/tasks.json")) << "{\"tasks\": [";
  const Outcome not_json = intent("meta-train --task-set " + dir.file("not-json") + " --out " + dir.file("prior.pt"));
  EXPECT_EQ(not_json.code, 2);
  EXPECT_NE(not_json.output.find("not-json/tasks.json"), std::string::npos) << not_json.output;

  // Options the set decides are refused beside it, and evaluation asks no more test tasks than a set holds.
  EXPECT_EQ(intent("meta-train --task-set " + example + " --family grid --out " + dir.file("prior.pt")).code, 2);
  const std::string prior = std::string(INTENT_SOURCE_DIR) + "/data/priors/grid8.pt";
  const Outcome wrong_size = intent("eval irl --task-set " + example + " --prior " + prior + " --out " + dir.file("e"));
  EXPECT_EQ(wrong_size.code, 2);
  EXPECT_NE(wrong_size.output.find("5x5"), std::string::npos) << wrong_size.output;
  ASSERT_EQ(
      intent("meta-train --task-set " + example + " --iterations 2 --meta-batch 2 --out " + dir.file("p.pt")).code, 0);
  const Outcome too_many = intent("eval irl --task-set " + example + " --prior " + dir.file("p.pt") +
                                  " --methods mandril --tasks 17 --out " + dir.file("e"));
  EXPECT_EQ(too_many.code, 2);
  EXPECT_NE(too_many.output.find("holds 16 test tasks"), std::string::npos) << too_many.output;
  EXPECT_FALSE(exists(dir.file("e/results.csv")));
}

}  // namespace
}  // namespace intent
