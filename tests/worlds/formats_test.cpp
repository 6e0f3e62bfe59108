// Readers and writers: round trips, and every kind of bad input gives one
// intent::Error naming the file, the field and what was expected.

#include <filesystem>

#include <gtest/gtest.h>

#include "intent/common/atomic_file.hpp"
#include "intent/common/error.hpp"
#include "intent/common/json_reader.hpp"
#include "intent/worlds/demonstrations.hpp"
#include "intent/worlds/grid_world.hpp"
#include "intent/worlds/mdp_io.hpp"
#include "intent/worlds/reward_io.hpp"
#include "intent/worlds/world_io.hpp"
#include "tests/support/temp_dir.hpp"

namespace intent::worlds {
namespace {

using testing::TempDir;

// Expects `f` to throw intent::Error whose message names `file` and contains every fragment.
template <class F>
void expect_error(F&& f, const std::string& file, std::initializer_list<std::string> fragments) {
  try {
    f();
    ADD_FAILURE() << "no error thrown";
  } catch (const Error& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find(file), std::string::npos) << what;
    for (const std::string& fragment : fragments) EXPECT_NE(what.find(fragment), std::string::npos) << what;
  }
}

// A 2-state, 2-action MDP as text (action 0 stays, 1 switches), fields replaceable.
std::string mdp_text(const std::string& transitions = "[[0,0,0,1],[0,1,1,1],[1,0,1,1],[1,1,0,1]]",
                     const std::string& start = "[0.5,0.5]", const std::string& horizon = "3",
                     const std::string& discount = "0.9", const std::string& extra = "") {
  return R"({"format":"intent.mdp","version":1,"n_states":2,"n_actions":2,"transitions":)" + transitions +
         R"(,"start":)" + start + R"(,"horizon":)" + horizon + R"(,"discount":)" + discount + extra + "}";
}

TEST(MdpFile, RoundTripsAGridMdp) {
  TempDir dir;
  GridWorldConfig config;
  config.size = 4;
  config.slip = 0.2;
  const TabularMdp mdp = grid_mdp(generate_grid_world(config));
  write_mdp(dir.file("m.json"), mdp);
  const TabularMdp back = read_mdp(dir.file("m.json"));
  EXPECT_EQ(back.n_states, mdp.n_states);
  EXPECT_EQ(back.transitions.col, mdp.transitions.col);
  EXPECT_EQ(back.transitions.value, mdp.transitions.value);
  EXPECT_EQ(back.start, mdp.start);
  EXPECT_EQ(back.features, mdp.features);
  EXPECT_EQ(back.reward, mdp.reward);
  EXPECT_EQ(back.feature_names, mdp.feature_names);
  EXPECT_EQ(back.grid_rows, 4);
}

TEST(MdpFile, ReadsAHandWrittenMdp) {
  TempDir dir;
  const TabularMdp mdp = read_mdp(dir.write("m.json", mdp_text()));
  EXPECT_EQ(mdp.probability(0, 1, 1), 1.0);
  EXPECT_EQ(mdp.probability(1, 1, 0), 1.0);
  EXPECT_EQ(mdp.probability(1, 1, 1), 0.0);
}

TEST(MdpFile, RejectsEachKindOfBadInput) {
  TempDir dir;
  struct Case {
    std::string text;
    std::vector<std::string> fragments;
  };
  const std::vector<Case> cases = {
      {"{\"format\": \"intent.mdp\", ", {"malformed JSON", "line 1"}},
      {R"({"format":"intent.world","version":1})", {"format", "intent.mdp"}},
      {R"({"format":"intent.mdp","version":7})", {"version", "expected 1"}},
      {R"({"format":"intent.mdp","version":1,"n_states":2})", {"n_actions", "missing"}},
      {mdp_text("[[0,0,0,1],[0,1,1,1],[1,0,1,1],[1,1,0,1]]", "[1]"), {"start", "array of 2"}},
      {mdp_text("[[0,0,0,1],[0,1,1,1],[1,0,1,1],[1,1,0,0.5]]"), {"transitions", "sum to 0.5", "state 1, action 1"}},
      {mdp_text("[[0,0,0,1],[0,1,1,1],[1,0,1,1],[2,1,0,1]]"), {"transitions[3][0]", "[0, 1]"}},
      {mdp_text("[[0,0,0,1],[0,1,1,1],[1,0,1,1],[1,5,0,1]]"), {"transitions[3][1]", "[0, 1]"}},
      {mdp_text("[[0,0,0,1],[0,1,1,1],[1,0,1,1],[1,1,0,-1]]"), {"transitions[3][3]", "[0, 1]"}},
      {mdp_text("[[0,0,0,1],[0,1,1,1],[1,0,1,1]]"), {"transitions", "state 1, action 1"}},
      {mdp_text("[[0,0,0,1],[0,1,1,1],[1,0,1,1],[1,1,0,1],[1,1,0,1]]"), {"transitions[4]", "duplicate"}},
      {mdp_text("[[0,0,0,1],[0,1,1,1],[1,0,1,1],[1,1,0]]"), {"transitions[3]", "array of 4"}},
  };
  for (std::size_t i = 0; i < cases.size(); ++i) {
    const std::string path = dir.write("bad" + std::to_string(i) + ".json", cases[i].text);
    try {
      read_mdp(path);
      ADD_FAILURE() << "accepted case " << i;
    } catch (const Error& e) {
      const std::string what = e.what();
      EXPECT_NE(what.find(path), std::string::npos) << what;
      for (const auto& f : cases[i].fragments)
        EXPECT_NE(what.find(f), std::string::npos) << "case " << i << ": " << what;
    }
  }
  const auto t = "[[0,0,0,1],[0,1,1,1],[1,0,1,1],[1,1,0,1]]";
  expect_error([&] { read_mdp(dir.write("h0.json", mdp_text(t, "[0.5,0.5]", "0"))); }, "h0.json",
               {"horizon", "[1,", "got 0"});
  expect_error([&] { read_mdp(dir.write("h-.json", mdp_text(t, "[0.5,0.5]", "-4"))); }, "h-.json", {"horizon"});
  expect_error([&] { read_mdp(dir.write("g-.json", mdp_text(t, "[0.5,0.5]", "3", "-0.1"))); }, "g-.json",
               {"discount", "[0, 1]"});
  EXPECT_EQ(read_mdp(dir.write("g0.json", mdp_text(t, "[0.5,0.5]", "3", "0"))).discount, 0.0);  // a myopic expert
  expect_error([&] { read_mdp(dir.write("g2.json", mdp_text(t, "[0.5,0.5]", "3", "1.5"))); }, "g2.json", {"discount"});
  expect_error([&] { read_mdp(dir.write("p0.json", mdp_text(t, "[0.7,0.5]"))); }, "p0.json", {"start", "summing to 1"});
  expect_error([&] { read_mdp(dir.write("inf.json", mdp_text(t, "[0.5,0.5]", "3", "0.9", R"(,"reward":[1e999,0])"))); },
               "inf.json", {"malformed JSON", "number overflow"});
  expect_error(
      [&] { read_mdp(dir.write("f.json", mdp_text(t, "[0.5,0.5]", "3", "0.9", R"(,"features":[[1,2],[3]])"))); },
      "f.json", {"features[1]", "array of 2"});
  expect_error([&] { read_mdp(dir.file("missing.json")); }, "missing.json", {"cannot open"});
}

TEST(WorldFile, RoundTripsAndRejectsInconsistentScenes) {
  TempDir dir;
  GridWorldConfig config;
  config.seed = 9;
  const GridScene scene = generate_grid_world(config);
  write_world(dir.file("w.json"), scene);
  const GridScene back = read_world(dir.file("w.json"));
  EXPECT_EQ(world_to_json(back), world_to_json(scene));

  nlohmann::json j = world_to_json(scene);
  auto bad = [&](const std::string& name, const std::function<void(nlohmann::json&)>& edit,
                 std::initializer_list<std::string> fragments) {
    nlohmann::json copy = j;
    edit(copy);
    const std::string path = dir.write(name, copy.dump());
    expect_error([&] { read_world(path); }, name, fragments);
  };
  bad("family.json", [](auto& w) { w["family"] = "maze"; }, {"family", "\"grid\""});
  bad("terrain.json", [](auto& w) { w["terrain"][2][3] = 9; }, {"terrain[2][3]", "[0, 2]"});
  bad("rows.json", [](auto& w) { w["terrain"].erase(0); }, {"terrain", "array of 8"});
  bad("twice.json", [](auto& w) { w["objects"].push_back(w["objects"][0]); }, {"objects[", "already holds"});
  bad("goal.json", [](auto& w) { w["task"]["goal"] = 99; }, {"task.goal", "[0, 7]"});
  bad("noskip.json", [](auto& w) { w["slip"] = 1.0; }, {"slip", "[0, 1)"});
  bad("goalless.json",
      [&](auto& w) {
        nlohmann::json kept = nlohmann::json::array();
        for (const auto& o : w["objects"])
          if (o["type"] != scene.task->goal_type) kept.push_back(o);
        w["objects"] = kept;
      },
      {"task.goal", "no object of the goal type"});
  bad("solid.json",
      [](auto& w) {
        w["solids"] = {{{"shape", "box"}, {"center", {1, 2}}, {"size", {0, 1}}}};
      },
      {"solids[0].size", "positive"});
}

TEST(DemosFile, RoundTripsAndChecksFitAgainstTheMdp) {
  TempDir dir;
  Demonstrations demos;
  demos.world = "w.json";
  demos.n_states = 2;
  demos.n_actions = 2;
  demos.trajectories = {{{0, 1, 0}, {1, 1, 0}}, {{1}, {}}};
  write_demos(dir.file("d.json"), demos);
  const Demonstrations back = read_demos(dir.file("d.json"));
  ASSERT_EQ(back.trajectories.size(), 2u);
  EXPECT_EQ(back.trajectories[0].states, demos.trajectories[0].states);
  EXPECT_EQ(back.trajectories[1].actions.size(), 0u);

  const TabularMdp mdp = read_mdp(dir.write("m.json", mdp_text()));
  check_demos_fit(back, mdp, "d.json");
  Demonstrations impossible = back;
  impossible.trajectories[0].actions[0] = 0;  // stay in 0, but the demo moves to 1
  expect_error([&] { check_demos_fit(impossible, mdp, "d.json"); }, "d.json", {"trajectories[0]", "probability 0"});
  Demonstrations too_long = back;
  too_long.trajectories[0].states = {0, 1, 0, 1};
  too_long.trajectories[0].actions = {1, 1, 1};
  expect_error([&] { check_demos_fit(too_long, mdp, "d.json"); }, "d.json", {"trajectories[0].states", "horizon 3"});

  const std::string head = R"({"format":"intent.demos","version":1,"n_states":2,"n_actions":2,"trajectories":)";
  expect_error([&] { read_demos(dir.write("e.json", head + "[]}")); }, "e.json", {"trajectories", "at least one"});
  expect_error([&] { read_demos(dir.write("s.json", head + R"([{"states":[0,2],"actions":[0]}]})")); }, "s.json",
               {"trajectories[0].states[1]", "[0, 1]"});
  expect_error([&] { read_demos(dir.write("a.json", head + R"([{"states":[0,1],"actions":[0,1,1]}]})")); }, "a.json",
               {"trajectories[0].actions", "2 or 1 actions"});
  expect_error([&] { read_demos(dir.write("z.json", head + R"([{"states":[],"actions":[]}]})")); }, "z.json",
               {"trajectories[0].states", "at least one state"});
}

TEST(RewardFile, RoundTripsAndValidatesSizes) {
  TempDir dir;
  RewardFile reward;
  reward.model = "linear";
  reward.values = Eigen::Vector4d(1, 2, 3, 4);
  reward.grid_rows = reward.grid_cols = 2;
  reward.weights = Eigen::Vector2d(0.5, -1);
  reward.feature_names = {"a", "b"};
  reward.sd = Eigen::Vector4d(0.1, 0.0, 2.5, 1.0);
  write_reward(dir.file("r.json"), reward);
  const RewardFile back = read_reward(dir.file("r.json"));
  EXPECT_EQ(back.values, reward.values);
  EXPECT_EQ(back.sd, reward.sd);
  EXPECT_EQ(back.weights, reward.weights);
  EXPECT_EQ(back.feature_names, reward.feature_names);
  const std::string head = R"({"format":"intent.reward","version":1,"model":"tabular",)";
  expect_error([&] { read_reward(dir.write("n.json", head + R"("n_states":3,"values":[1,2]})")); }, "n.json",
               {"values", "array of 3 numbers"});
  expect_error([&] { read_reward(dir.write("g.json", head + R"("n_states":2,"values":[1,2],"grid":[2,2]})")); },
               "g.json", {"grid", "rows * cols == n_states"});
  expect_error([&] { read_reward(dir.write("s.json", head + R"("n_states":2,"values":[1,2],"sd":[0.5]})")); }, "s.json",
               {"sd", "array of 2 numbers"});
  expect_error([&] { read_reward(dir.write("m.json", head + R"("n_states":2,"values":[1,2],"sd":[0.5,-1]})")); },
               "m.json", {"sd", ">= 0"});
}

TEST(AtomicFile, ReplacesWholeFilesAndLeavesNothingBehindOnFailure) {
  TempDir dir;
  const std::string path = dir.file("out.txt");
  write_file_atomic(path, "first");
  write_file_atomic(path, "second");
  EXPECT_EQ(read_file(path), "second");
  expect_error([&] { write_file_atomic(dir.file("no/such/dir/out.txt"), "x"); }, "no/such/dir/out.txt",
               {"cannot write"});
  // A write that fails after its temporary file exists: the target is a
  // directory, so the rename fails. The directory stays, and no temporary is left.
  std::filesystem::create_directory(dir.file("taken"));
  expect_error([&] { write_file_atomic(dir.file("taken"), "x"); }, "taken", {"cannot rename into place"});
  EXPECT_TRUE(std::filesystem::is_directory(dir.file("taken")));
  int entries = 0;
  for (const auto& e : std::filesystem::directory_iterator(dir.path())) entries += e.is_regular_file();
  EXPECT_EQ(entries, 1);  // out.txt alone: no temporary files left
}

TEST(JsonField, IntegersMayBeWrittenAsWholeFloats) {
  const nlohmann::json j = nlohmann::json::parse(R"({"a": 3.0, "b": 3.5, "c": -1})");
  const JsonField root(j, "f.json", "");
  EXPECT_EQ(root.at("a").integer(0, 5), 3);
  expect_error([&] { root.at("b").integer(0, 5); }, "f.json", {"field 'b'", "integer in [0, 5]", "3.5"});
  expect_error([&] { root.at("c").integer(0, 5); }, "f.json", {"field 'c'"});
  expect_error([&] { root.at("d"); }, "f.json", {"field 'd'", "missing"});
}

}  // namespace
}  // namespace intent::worlds
