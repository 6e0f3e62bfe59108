// The `intent` executable end to end, goals and plans: a goal learned from positives, plans in nav2d
// worlds (clear of the walls; unreachable goals and blocked starts as outcomes), a goal classifier driving
// a plan, goal meta-training and evaluation, eval plan and eval goal-plan.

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
  // The shipped prior is calibrated (goal calibrate): five positives take the map fitted for five.
  const std::size_t calibration = learn.output.find("\"calibration\"");
  ASSERT_NE(calibration, std::string::npos) << learn.output;
  EXPECT_NE(learn.output.find("\"shots\": 5", calibration), std::string::npos) << learn.output;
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

// A sprite world with 4 walls added (nav2d), written to dir/n.json; its JSON.
nlohmann::json nav2d_world(const TempDir& dir) {
  EXPECT_EQ(intent("world --family sprite --split test-seen --seed 3 --out " + dir.file("w.json")).code, 0);
  const Outcome walls = intent("world --family nav2d --from " + dir.file("w.json") + " --walls 4 --seed 1 --out " +
                               dir.file("n.json") + " --png " + dir.file("n.png"));
  EXPECT_EQ(walls.code, 0) << walls.output;
  nlohmann::json world = nlohmann::json::parse(slurp(dir.file("n.json")));
  EXPECT_EQ(world.at("solids").size(), 4u);
  return world;
}

TEST(Cli, PlanInANav2dWorldReachesTheGoalClearOfTheWallsForADiscAndABox) {
  TempDir dir;
  const nlohmann::json world = nav2d_world(dir);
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
}

TEST(Cli, PlanReportsUnreachableGoalsAndBlockedStartsAndRefusesBadInput) {
  TempDir dir;
  nlohmann::json world = nav2d_world(dir);
  ASSERT_EQ(intent("plan --world " + dir.file("n.json") + " --true-reward" + testing::planner_budget_args(2000) +
                   " --out " + dir.file("p.json"))
                .code,
            0);
  const nlohmann::json path = nlohmann::json::parse(slurp(dir.file("p.json")));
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
  // A posterior model names the object its goal is about: without --movable it moves the type-18 object.
  ASSERT_EQ(intent("goal learn --prior " + std::string(INTENT_SOURCE_DIR) +
                   "/data/goals/posterior.pt --positives-dir " + dir.file("s/positives") + " --out " + dir.file("q.pt"))
                .code,
            0);
  std::string negative;  // the first negative that holds the type-18 object
  for (int k = 0; k < 4 && negative.empty(); ++k) {
    char name[64];
    std::snprintf(name, sizeof name, "s/negatives/negative-%03d.json", k);
    if (worlds::scene_from_json(nlohmann::json::parse(slurp(dir.file(name))), name).find(18)) negative = dir.file(name);
  }
  ASSERT_FALSE(negative.empty());
  const Outcome own = intent("plan --scene " + negative + " --goal " + dir.file("q.pt") +
                             testing::planner_budget_args(2000) + " --out " + dir.file("q.json"));
  ASSERT_EQ(own.code, 0) << own.output;
  const worlds::TabletopScene start = worlds::scene_from_json(nlohmann::json::parse(slurp(negative)), negative);
  EXPECT_EQ(nlohmann::json::parse(slurp(dir.file("q.json"))).at("movable").get<int>(),
            static_cast<int>(start.find(18) - start.objects.data()));
  EXPECT_EQ(
      intent("plan --scene " + negative + " --goal " + dir.file("q.pt") + " --movable 9 --out " + dir.file("y.json"))
          .code,
      2);                                                                                  // no object 9
  EXPECT_EQ(intent("plan --scene " + negative + " --out " + dir.file("y.json")).code, 2);  // no model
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
  // The anchored head keeps a trunk: without one, or with one that is no goal model, nothing is written.
  const Outcome no_trunk = intent("goal meta-train --head anchored --out " + dir.file("a.pt"));
  EXPECT_EQ(no_trunk.code, 2);
  EXPECT_NE(no_trunk.output.find("head"), std::string::npos) << no_trunk.output;
  const std::string reward_prior = std::string(INTENT_SOURCE_DIR) + "/data/priors/sprite.pt";
  const Outcome foreign =
      intent("goal meta-train --head anchored --trunk " + reward_prior + " --out " + dir.file("a.pt"));
  EXPECT_EQ(foreign.code, 2);
  EXPECT_NE(foreign.output.find("sprite.pt"), std::string::npos) << foreign.output;
  EXPECT_FALSE(exists(dir.file("a.pt")));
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

// The detection benchmark of the shipped posterior prior's trunk: held-out
// types are read at the accuracy the trunk was shipped for, and the gate
// fails (exit 1) where they are not read perfectly.
TEST(Cli, DetectEvalReadsHeldOutTypesAndGatesOnTheirAccuracy) {
  // What the shipped trunk must keep: it reads 0.94 of the held-out types on these 256 scenes (0.96 on 1,024;
  // data/goals/README.md), the trunk before colour-invariant shapes 0.52.
  const std::string kShippedHeldOutTypeAccuracy = "0.90";
  TempDir dir;
  const std::string prior = std::string(INTENT_SOURCE_DIR) + "/data/goals/posterior.pt";
  const Outcome run = intent("goal detect-eval --prior " + prior + " --scenes-per-type 4 --require-held-out-accuracy " +
                             kShippedHeldOutTypeAccuracy + " --out " + dir.file("d"));
  ASSERT_EQ(run.code, 0) << run.output;
  for (const char* f : {"d/per_type.csv", "d/confusions.csv", "d/summary.md", "d/summary.json"})
    EXPECT_TRUE(exists(dir.file(f))) << f;
  const nlohmann::json summary = nlohmann::json::parse(slurp(dir.file("d/summary.json")));
  EXPECT_EQ(summary.at("scenes"), 4 * worlds::kTabletopTypes);
  EXPECT_GE(summary.at("training").at("type_accuracy").get<double>(), 0.95);
  EXPECT_LT(summary.at("held_out").at("mean_position_error_px").get<double>(), 1.0);
  const Outcome gate = intent("goal detect-eval --prior " + prior +
                              " --scenes-per-type 4 --require-held-out-accuracy 1 --out " + dir.file("e"));
  EXPECT_EQ(gate.code, 1) << gate.output;
  EXPECT_NE(gate.output.find("below the required"), std::string::npos) << gate.output;
  const Outcome bad = intent("goal detect-eval --prior " + prior + " --scenes-per-type 0 --out " + dir.file("f"));
  EXPECT_EQ(bad.code, 2);
  EXPECT_NE(bad.output.find("scenes-per-type"), std::string::npos) << bad.output;
  EXPECT_FALSE(exists(dir.file("f")));
}

// A 3 x 1 corridor written by hand: reward at the right end, two features.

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
  EXPECT_EQ(rows[0],
            "task,reward,risk,solved,failure,success,feasible,cost,unrefined_cost,refine_iterations,refine_converged,"
            "message");
  for (std::size_t k = 1; k < rows.size(); ++k) {
    const bool known = std::regex_search(rows[k], std::regex(",(success|no path|wrong goal|obstacle cell|collision),"));
    EXPECT_TRUE(known) << rows[k];
    // success is 1 exactly when the failure column says "success", and only on a feasible task.
    EXPECT_EQ(rows[k].find(",success,1,1,") != std::string::npos, rows[k].find(",success,") != std::string::npos)
        << rows[k];
  }
  const std::string summary = slurp(dir.file("plan/summary.md"));
  EXPECT_NE(
      summary.find("| reward | success | success on feasible | no path | wrong goal | obstacle cell | collision |"),
      std::string::npos)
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

}  // namespace
}  // namespace intent
